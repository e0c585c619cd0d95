"""focontrol.analysis: stability, frequency and time responses of FO models."""

from __future__ import annotations

from .discrete_foss import DiscreteFOSS, DiscreteStability
from .exact_response import MLPartialFractions, ml_partial_fractions, ml_response
from .frequency import bode_plot, frequency_response, nichols_plot, nyquist_plot
from .margins import margin, stability_margins
from .ml_matrix import mittag_leffler_matrix
from .norms import h2norm, hinfnorm
from .root_locus import RootLocusData, root_locus
from .stability import StabilityReport, is_stable, stability
from .step_info import step_info
from .time_response import (
    DelayInterpolationWarning,
    forced_response,
    impulse_response,
    initial_response,
    step_response,
)

__all__: list[str] = [
    "DelayInterpolationWarning",
    "DiscreteFOSS",
    "DiscreteStability",
    "MLPartialFractions",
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
    "ml_partial_fractions",
    "ml_response",
    "nichols_plot",
    "nyquist_plot",
    "root_locus",
    "stability",
    "stability_margins",
    "step_info",
    "step_response",
]
