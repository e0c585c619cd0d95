"""Figures of FO systems: Bode, Nyquist, Nichols, root locus (Book §2.3, §13.2.5).

The frequency-response plots compute the exact response with
:func:`focontrol.frequency_response` and delegate the drawing to
python-control (``control.bode_plot``, ``control.nyquist_plot``,
``control.nichols_plot``), returning its ``ControlPlot``; the FO root locus
is drawn here and returns ``(fig, ax)``, as do the figures of the sweep
studies (:func:`pidk_heatmap`, :func:`robustness_histograms`). matplotlib
(and python-control) are imported only inside the functions, so
``import focontrol.plot`` is light.
No function calls ``show()``.
"""

from __future__ import annotations

from ._freq import bode_plot, nichols_plot, nyquist_plot
from ._rlocus import root_locus_plot
from ._sigma import singular_values_plot
from .qft_nichols import nichols_bounds_plot
from .sweep_figures import pidk_heatmap, robustness_histograms

__all__ = [
    "bode_plot",
    "nichols_bounds_plot",
    "nichols_plot",
    "nyquist_plot",
    "pidk_heatmap",
    "robustness_histograms",
    "root_locus_plot",
    "singular_values_plot",
]
