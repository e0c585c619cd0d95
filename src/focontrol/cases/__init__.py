"""focontrol.cases: case-study plants of the book and the paper, with their parameters.

* :func:`torsional_three_inertia` -- the paper's three-inertia torsional
  plant with gear backlash (Table 1, corrected eq. (30), CDM gains (31)).
* :func:`lab_canal`, :func:`pk8_canal` -- the hydraulic canals of Book
  Ch. 16; :func:`lab_canal_study`, :func:`pk8_canal_study` reproduce the
  FPI/PI/PID designs, Table 16.1 and the Smith-predictor family.
* :mod:`focontrol.cases.paper_pidk` -- the paper's PID^k backlash
  experiment (§5.5, Figs. 12-19): ``run_experiment``.
* :func:`position_servo`, :func:`velocity_servo` -- the servo platform of
  Book Chapter 17, with its FOLLC designs (:func:`position_servo_design`,
  :func:`velocity_servo_design`) and the relay auto-tuning of §17.3
  (:func:`servo_relay_autotuning`).
"""

from __future__ import annotations

from .canal import (
    CanalPlants,
    LabCanalStudy,
    PK8CanalStudy,
    canal_plant,
    lab_canal,
    lab_canal_study,
    pk8_canal,
    pk8_canal_study,
    simulate_canal_loop,
)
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
    "CanalPlants",
    "LabCanalStudy",
    "PK8CanalStudy",
    "RelayAutotuning",
    "ServoDesign",
    "TorsionalParams",
    "TorsionalPlant",
    "canal_plant",
    "lab_canal",
    "lab_canal_study",
    "pk8_canal",
    "pk8_canal_study",
    "position_servo",
    "position_servo_design",
    "servo_relay_autotuning",
    "simulate_canal_loop",
    "torsional_three_inertia",
    "velocity_servo",
    "velocity_servo_design",
]
