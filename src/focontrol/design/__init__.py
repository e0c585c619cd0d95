"""FO PID-type controllers and their tuning (Book Chapters 4-7, §13.4, §15.5, §16.4-16.7).

Controllers as exact FOTFs (:func:`fopid`, :func:`fopi`, :func:`fpi`,
:func:`fopd`, :func:`tid`, Bode's :func:`ideal_loop`, the standard forms of
§4.3) and tuning methods returning :class:`TuningResult`: F-MIGO
(:func:`tune_fmigo`, :func:`fmigo_rule`), the PD^mu rule for motion systems
(:func:`tune_fopd_motion`), spec-based PI^lambda D^mu design
(:func:`tune_fopid_specs`), FO PI from crossover and phase margin with the
Smith-predictor variants (:func:`tune_fopi_margins`,
:func:`tune_smith_predictor`), optimal design (:func:`tune_optimal`), and the
classical rules the book compares against (:func:`ziegler_nichols`,
:func:`amigo`); the FO lead-lag compensator (:func:`follc`, :func:`tune_follc`,
Book Ch. 8) and relay auto-tuning (:func:`relay_test`,
:func:`autotune_fopid`, Book Ch. 9), whose controllers are exact
:class:`FactorTF` models (real powers of binomials); the CRONE controllers
of the three generations (:func:`crone1`, :func:`crone2`, :func:`crone3`,
Book §10.1) and QFT on a set of uncertain plants (:func:`uncertain_plant`,
:func:`qft_bounds`, :func:`tune_qft`, Book §10.2). Frequency-domain specs
are evaluated on the exact response.
"""

from __future__ import annotations

from .autotune import autotune_fopid, fopid_lead_lag, fopid_standard, lead_lag_standard_form
from .classical import amigo, ziegler_nichols
from .controllers import (
    StandardForm,
    fopd,
    fopi,
    fopid,
    fpi,
    from_standard_form,
    ideal_loop,
    standard_form,
    tid,
)
from .crone import crone1, crone2, nichols_damping
from .crone3 import CroneController, GeneralizedTemplate, crone3
from .factor_tf import FactorTF
from .fmigo import fmigo_rule, ms_circle, tune_fmigo
from .follc import (
    follc,
    follc_alpha_min,
    follc_characteristics,
    follc_from_point,
    tune_follc,
)
from .fopd_motion import tune_fopd_motion
from .fopi_margins import smith_predictor, tune_fopi_margins, tune_smith_predictor
from .fopid_specs import tune_fopid_specs
from .optimal import OptimizationProgress, tune_optimal
from .plant_set import PlantSet, uncertain_plant
from .qft import QFTBounds, QFTSpecs, qft_bounds, qft_slack
from .qft_tune import measure_qft, tune_qft
from .relay import RelayResult, relay_estimate, relay_test
from .result import TuningResult

__all__: list[str] = [
    "CroneController",
    "FactorTF",
    "GeneralizedTemplate",
    "OptimizationProgress",
    "PlantSet",
    "QFTBounds",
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
    "follc_alpha_min",
    "follc_characteristics",
    "follc_from_point",
    "fopd",
    "fopi",
    "fopid",
    "fopid_lead_lag",
    "fopid_standard",
    "fpi",
    "from_standard_form",
    "ideal_loop",
    "lead_lag_standard_form",
    "measure_qft",
    "ms_circle",
    "nichols_damping",
    "qft_bounds",
    "qft_slack",
    "relay_estimate",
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
]
