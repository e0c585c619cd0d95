"""focontrol.cases: case-study plants of the book and the paper, with their parameters.

* :func:`torsional_three_inertia` -- the paper's three-inertia torsional
  plant with gear backlash (Table 1, corrected eq. (30), CDM gains (31)).
* :mod:`focontrol.cases.paper_pidk` -- the paper's PID^k backlash
  experiment (§5.5, Figs. 12-19): ``run_experiment``.
* :func:`position_servo`, :func:`velocity_servo` -- the servo platform of
  Book Chapter 17, with its FOLLC designs (:func:`position_servo_design`,
  :func:`velocity_servo_design`) and the relay auto-tuning of §17.3
  (:func:`servo_relay_autotuning`).
"""

from __future__ import annotations

from .servo import (
    RelayAutotuning,
    ServoDesign,
    position_servo,
    position_servo_design,
    servo_relay_autotuning,
    velocity_servo,
    velocity_servo_design,
)
from .torsional import TorsionalParams, TorsionalPlant, torsional_three_inertia

__all__: list[str] = [
    "RelayAutotuning",
    "ServoDesign",
    "TorsionalParams",
    "TorsionalPlant",
    "position_servo",
    "position_servo_design",
    "servo_relay_autotuning",
    "torsional_three_inertia",
    "velocity_servo",
    "velocity_servo_design",
]
