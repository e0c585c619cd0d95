"""focontrol: fractional-order systems and control.

The toolbox of Monje, Chen, Vinagre, Xue and Feliu, *Fractional-order Systems
and Controls* (2010), and the sampling-time-scaling discretization of discrete
FO controllers, in Python with python-control's conventions. See docs/index.md
and docs/conventions.md for the layout; every name listed in ``__all__`` is public API.

HOW TO EXPORT A NAME (developers): ``special``, ``calculus`` and ``fode`` do
not import python-control or matplotlib and are imported eagerly below. Every
other subpackage is loaded lazily on first attribute access (scipy's
module-level ``__getattr__``), so ``import focontrol.special`` stays light:
add the name to ``_LAZY`` under its subpackage AND to the matching import in
the ``TYPE_CHECKING`` block (for mypy); ``__all__`` is built from both tables.
A subpackage that is itself callable (``sweep``: ``foc.sweep(...)`` and
``foc.sweep.latin_hypercube``) goes in ``_CALLABLE_PACKAGES`` instead: the
attribute is the package module, whichever way it was first imported.
"""

from __future__ import annotations

import importlib
import logging
from typing import TYPE_CHECKING, Any

from ._errors import AccuracyWarning, FocontrolWarning, NumericalError
from .calculus import fderiv
from .fode import FodeResult, solve_fode, solve_linear_fode
from .special import gl_weights, lubich_weights, mittag_leffler, mittag_leffler_deriv

__version__ = "0.1.0"

logging.getLogger(__name__).addHandler(logging.NullHandler())

_EAGER: tuple[str, ...] = (
    "AccuracyWarning",
    "FocontrolWarning",
    "FodeResult",
    "NumericalError",
    "fderiv",
    "gl_weights",
    "lubich_weights",
    "mittag_leffler",
    "mittag_leffler_deriv",
    "solve_fode",
    "solve_linear_fode",
)

#: subpackage -> public names loaded from it on first access
_LAZY: dict[str, tuple[str, ...]] = {
    "analysis": (
        "DelayInterpolationWarning",
        "DiscreteFOSS",
        "RootLocusData",
        "StabilityReport",
        "bode_plot",
        "forced_response",
        "frequency_response",
        "h2norm",
        "hinfnorm",
        "impulse_response",
        "initial_response",
        "is_stable",
        "margin",
        "mittag_leffler_matrix",
        "nichols_plot",
        "nyquist_plot",
        "root_locus",
        "stability",
        "stability_margins",
        "step_info",
        "step_response",
    ),
    "approx": (
        "DiscreteFilter",
        "ReductionResult",
        "approximate",
        "carlson",
        "cfe",
        "charef",
        "discretize",
        "fit_frequency",
        "irid_folpf",
        "matsuda",
        "oustaloup",
        "oustaloup_refined",
        "reduce_h2",
    ),
    "cases": ("TorsionalPlant", "position_servo", "torsional_three_inertia", "velocity_servo"),
    "codegen": ("CCode", "to_c"),
    "design": (
        "FactorTF",
        "OptimizationProgress",
        "PlantSet",
        "QFTSpecs",
        "RelayResult",
        "StandardForm",
        "TuningResult",
        "amigo",
        "autotune_fopid",
        "crone1",
        "crone2",
        "crone3",
        "fmigo_rule",
        "follc",
        "fopd",
        "fopi",
        "fopid",
        "fopid_lead_lag",
        "fpi",
        "from_standard_form",
        "ideal_loop",
        "ms_circle",
        "qft_bounds",
        "relay_test",
        "smith_predictor",
        "standard_form",
        "tid",
        "tune_fmigo",
        "tune_follc",
        "tune_fopd_motion",
        "tune_fopi_margins",
        "tune_fopid_specs",
        "tune_optimal",
        "tune_qft",
        "tune_smith_predictor",
        "uncertain_plant",
        "ziegler_nichols",
    ),
    "ident": (
        "IdentResult",
        "ImplicitTF",
        "ModelSelection",
        "fit_fotf_frequency",
        "fit_fotf_orders",
        "fit_fotf_time",
        "select_model",
    ),
    "lti": (
        "FOSS",
        "FOTF",
        "FOTFMatrix",
        "CommensurateForm",
        "FPoly",
        "ctrb",
        "feedback",
        "fotf",
        "is_controllable",
        "is_observable",
        "obsv",
        "parallel",
        "parse_fotf",
        "series",
    ),
    "nonlinear": (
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
    ),
    "plot": ("nichols_bounds_plot", "root_locus_plot"),
    "realtime": ("FOPIDController",),
}

if TYPE_CHECKING:
    from .analysis import (
        DelayInterpolationWarning,
        DiscreteFOSS,
        RootLocusData,
        StabilityReport,
        bode_plot,
        forced_response,
        frequency_response,
        h2norm,
        hinfnorm,
        impulse_response,
        initial_response,
        is_stable,
        margin,
        mittag_leffler_matrix,
        nichols_plot,
        nyquist_plot,
        root_locus,
        stability,
        stability_margins,
        step_info,
        step_response,
    )
    from .approx import (
        DiscreteFilter,
        ReductionResult,
        approximate,
        carlson,
        cfe,
        charef,
        discretize,
        fit_frequency,
        irid_folpf,
        matsuda,
        oustaloup,
        oustaloup_refined,
        reduce_h2,
    )
    from .cases import TorsionalPlant, position_servo, torsional_three_inertia, velocity_servo
    from .codegen import CCode, to_c
    from .design import (
        FactorTF,
        OptimizationProgress,
        PlantSet,
        QFTSpecs,
        RelayResult,
        StandardForm,
        TuningResult,
        amigo,
        autotune_fopid,
        crone1,
        crone2,
        crone3,
        fmigo_rule,
        follc,
        fopd,
        fopi,
        fopid,
        fopid_lead_lag,
        fpi,
        from_standard_form,
        ideal_loop,
        ms_circle,
        qft_bounds,
        relay_test,
        smith_predictor,
        standard_form,
        tid,
        tune_fmigo,
        tune_follc,
        tune_fopd_motion,
        tune_fopi_margins,
        tune_fopid_specs,
        tune_optimal,
        tune_qft,
        tune_smith_predictor,
        uncertain_plant,
        ziegler_nichols,
    )
    from .ident import (
        IdentResult,
        ImplicitTF,
        ModelSelection,
        fit_fotf_frequency,
        fit_fotf_orders,
        fit_fotf_time,
        select_model,
    )
    from .lti import (
        FOSS,
        FOTF,
        CommensurateForm,
        FOTFMatrix,
        FPoly,
        ctrb,
        feedback,
        fotf,
        is_controllable,
        is_observable,
        obsv,
        parallel,
        parse_fotf,
        series,
    )
    from .nonlinear import (
        GRI_MAX_LAG_DEG,
        GRI_MAX_LAG_THETA,
        FrozenStability,
        MRACResult,
        ResetResponse,
        SMCResult,
        clegg_df,
        clegg_integrator,
        describing_function,
        fractional_reaching_time,
        fractional_reset_df,
        fractional_reset_integrator,
        fractional_surface_margins,
        generalized_reset_df,
        generalized_reset_integrator,
        integer_reaching_time,
        mit_feedforward,
        mit_fractional_model,
        mit_frozen_stability,
        mit_threshold,
        mrac_first_order,
        reset_response,
        simulate_smc,
        sliding_dynamics,
    )
    from .plot import nichols_bounds_plot, root_locus_plot
    from .realtime import FOPIDController
    from .sweep import sweep

#: public subpackages whose module is callable (resolved to the module itself)
_CALLABLE_PACKAGES: tuple[str, ...] = ("sweep",)

_WHERE = {name: sub for sub, names in _LAZY.items() for name in names}


def _isort_key(name: str) -> tuple[int, str]:
    if name.isupper():
        return (0, name)
    if name[:1].isupper():
        return (1, name)
    return (2, name)


__all__ = sorted([*_EAGER, *_WHERE, *_CALLABLE_PACKAGES, "__version__"], key=_isort_key)


def __getattr__(name: str) -> Any:
    if name in _CALLABLE_PACKAGES:
        return importlib.import_module(f".{name}", __name__)
    sub = _WHERE.get(name)
    if sub is None:
        raise AttributeError(f"module 'focontrol' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{sub}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_WHERE) | set(_CALLABLE_PACKAGES))
