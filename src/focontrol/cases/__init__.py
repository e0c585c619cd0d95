"""focontrol.cases: case-study plants of the book and the paper, with their parameters.

* :func:`buck_converter` -- the DC/DC buck converter of Book Ch. 18 (switched,
  exact sampled PWM and w-plane models), with its linear and sliding-mode
  designs in :mod:`focontrol.cases.buck_designs` and
  :mod:`focontrol.cases.buck_sliding`.
* :func:`torsional_three_inertia` -- the paper's three-inertia torsional
  plant with gear backlash (Table 1, corrected eq. (30), CDM gains (31)).
* :func:`lab_canal`, :func:`pk8_canal` -- the hydraulic canals of Book
  Ch. 16; :func:`lab_canal_study`, :func:`pk8_canal_study` reproduce the
  FPI/PI/PID designs, Table 16.1 and the Smith-predictor family.
* :func:`flexible_arm` -- the single-link flexible robot of Book Ch. 15;
  :func:`flexible_arm_study` reproduces its FO derivative design, the
  Lemma 15.1 spillover test and the digital s^0.85.
* :func:`randles_circuit`, :func:`piezo_beam` -- the identification cases
  of Book §14.3-§14.4; :func:`randles_study`, :func:`piezo_beam_study` fit
  them with :func:`focontrol.ident.fit_fotf_frequency`.
* :mod:`focontrol.cases.paper_pidk` -- the paper's PID^k backlash
  experiment (§5.5, Figs. 12-19): ``run_experiment``.
* :func:`position_servo`, :func:`velocity_servo` -- the servo platform of
  Book Chapter 17, with its FOLLC designs (:func:`position_servo_design`,
  :func:`velocity_servo_design`) and the relay auto-tuning of §17.3
  (:func:`servo_relay_autotuning`).
"""

from __future__ import annotations

from .buck import (
    BuckConverter,
    BuckParams,
    buck_converter,
    fit_inductor_resistance,
    printed_state_matrix,
)
from .buck_designs import (
    BuckLinearDesign,
    BuckLinearDesigns,
    bode_ideal_parameters,
    buck_linear_designs,
)
from .buck_sim import BuckSimulation, simulate_buck
from .buck_sliding import (
    TABLE_18_1,
    ExistenceBound,
    SlidingSurface,
    existence_region,
    sliding_dynamics,
)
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
from .flexible_arm import (
    PRINTED_RD,
    FlexibleArm,
    FlexibleArmStudy,
    beam_mode_frequencies,
    flexible_arm,
    flexible_arm_study,
)
from .piezo_beam import PiezoBeamStudy, piezo_beam, piezo_beam_study
from .randles import RandlesCircuit, RandlesStudy, randles_circuit, randles_study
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
    "PRINTED_RD",
    "TABLE_18_1",
    "BuckConverter",
    "BuckLinearDesign",
    "BuckLinearDesigns",
    "BuckParams",
    "BuckSimulation",
    "CanalPlants",
    "ExistenceBound",
    "FlexibleArm",
    "FlexibleArmStudy",
    "LabCanalStudy",
    "PK8CanalStudy",
    "PiezoBeamStudy",
    "RandlesCircuit",
    "RandlesStudy",
    "RelayAutotuning",
    "ServoDesign",
    "SlidingSurface",
    "TorsionalParams",
    "TorsionalPlant",
    "beam_mode_frequencies",
    "bode_ideal_parameters",
    "buck_converter",
    "buck_linear_designs",
    "canal_plant",
    "existence_region",
    "fit_inductor_resistance",
    "flexible_arm",
    "flexible_arm_study",
    "lab_canal",
    "lab_canal_study",
    "piezo_beam",
    "piezo_beam_study",
    "pk8_canal",
    "pk8_canal_study",
    "position_servo",
    "position_servo_design",
    "printed_state_matrix",
    "randles_circuit",
    "randles_study",
    "servo_relay_autotuning",
    "simulate_buck",
    "simulate_canal_loop",
    "sliding_dynamics",
    "torsional_three_inertia",
    "velocity_servo",
    "velocity_servo_design",
]
