"""focontrol.sim: sampled-data and nonlinear FO simulation on python-control (Book §13.3).

Blocks are discrete-time :class:`control.NonlinearIOSystem` objects with
named signals; compose them with :func:`control.interconnect` and run them
with :func:`control.input_output_response` (python-control's interconnection,
no block-diagram engine of our own).
"""

from __future__ import annotations

from .blocks import (
    backlash,
    dead_zone,
    fo_block,
    quantizer,
    relay,
    sampled_plant,
    saturation,
    unit_delay,
)

__all__: list[str] = [
    "backlash",
    "dead_zone",
    "fo_block",
    "quantizer",
    "relay",
    "sampled_plant",
    "saturation",
    "unit_delay",
]
