"""Nonlinear and adaptive fractional-order control (Book Chapter 11).

Why a sibling of :mod:`focontrol.design` and not a part of it:
``design`` tunes linear FO controllers (FOTFs) from frequency-domain specs
and returns a :class:`focontrol.design.TuningResult`; every method here is a
nonlinear law (a reset, an adaptation rule, a switching relay) whose
behaviour is only defined in the time domain. They are simulated, not
tuned, so they sit next to ``design`` with their own results, and reuse
:mod:`focontrol.sim` (python-control blocks), :mod:`focontrol.fode`
(nonlinear Caputo solvers) and :mod:`focontrol.approx` (Oustaloup).

One module per method of the chapter:

* :mod:`~focontrol.nonlinear.reset` -- Clegg, generalized and fractional
  reset integrators (Book §11.3) as ``focontrol.sim``-style blocks, their
  closed-form describing functions and the describing function measured on
  the simulated periodic response.
* :mod:`~focontrol.nonlinear.mrac` -- model-reference adaptive control with
  integer and fractional MIT rules (Book §11.2).
* :mod:`~focontrol.nonlinear.smc` -- sliding-mode control of the double
  integrator with integer and fractional switching functions (Book §11.1).

The errata applied are listed in docs/errata.md under E11.
"""

from __future__ import annotations

from .mrac import (
    FrozenStability,
    MRACResult,
    mit_feedforward,
    mit_fractional_model,
    mit_frozen_stability,
    mit_threshold,
    mrac_first_order,
)
from .reset import (
    GRI_MAX_LAG_DEG,
    GRI_MAX_LAG_THETA,
    ResetResponse,
    clegg_df,
    clegg_integrator,
    describing_function,
    fractional_reset_df,
    fractional_reset_integrator,
    generalized_reset_df,
    generalized_reset_integrator,
    reset_response,
)
from .smc import (
    SMCResult,
    fractional_reaching_time,
    fractional_surface_margins,
    integer_reaching_time,
    simulate_smc,
    sliding_dynamics,
)

__all__ = [
    "GRI_MAX_LAG_DEG",
    "GRI_MAX_LAG_THETA",
    "FrozenStability",
    "MRACResult",
    "ResetResponse",
    "SMCResult",
    "clegg_df",
    "clegg_integrator",
    "describing_function",
    "fractional_reaching_time",
    "fractional_reset_df",
    "fractional_reset_integrator",
    "fractional_surface_margins",
    "generalized_reset_df",
    "generalized_reset_integrator",
    "integer_reaching_time",
    "mit_feedforward",
    "mit_fractional_model",
    "mit_frozen_stability",
    "mit_threshold",
    "mrac_first_order",
    "reset_response",
    "simulate_smc",
    "sliding_dynamics",
]
