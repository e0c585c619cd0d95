"""focontrol.realtime: streaming controllers, one sample in, one out.

Book Ch. 12 and the paper §5: fractional-order PID controllers whose
operators are discretized by :func:`focontrol.discretize`.
"""

from __future__ import annotations

from .fopid import FOPIDController

__all__: list[str] = [
    "FOPIDController",
]
