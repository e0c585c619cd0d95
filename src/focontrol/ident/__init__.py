"""focontrol.ident: identification of FO models from frequency and time data (Book Ch. 14).

* :func:`fit_fotf_frequency` -- commensurate models in s^q by Levy, Vinagre's
  weighting or Sanathanan–Koerner, in an Arnoldi-orthogonalized basis; q fixed
  or estimated.
* :func:`fit_fotf_orders` -- non-commensurate orders estimated by variable
  projection.
* :func:`fit_fotf_time` -- output-error fits of templates (FO-FOPDT, FO-IPDT,
  two-pole FO, generalized Randles) or any parametrized FOTF on the fast
  exact/Lubich simulation, with Caputo initial values.
* :func:`select_model` -- AIC/BIC over a set of fits.
* :class:`ImplicitTF` -- irrational models such as (1 + s/w)^nu
  (:func:`binomial_factor`), the bounded Warburg element (Book eq. (14.19)) or
  the piezo beam (Book eq. (14.17), corrected: :func:`piezo_beam_tf`), with
  frequency responses, FOTF fits and Talbot time responses.

Every fit returns an :class:`IdentResult` with Jacobian-based standard errors
and confidence intervals.
"""

from __future__ import annotations

from ._result import IdentResult
from .frequency import fit_fotf_frequency
from .implicit import (
    ImplicitTF,
    binomial_factor,
    bounded_warburg,
    piezo_beam_tf,
    rc_line_impedance,
)
from .orders import fit_fotf_orders
from .time_domain import ModelSelection, fit_fotf_time, select_model

__all__: list[str] = [
    "IdentResult",
    "ImplicitTF",
    "ModelSelection",
    "binomial_factor",
    "bounded_warburg",
    "fit_fotf_frequency",
    "fit_fotf_orders",
    "fit_fotf_time",
    "piezo_beam_tf",
    "rc_line_impedance",
    "select_model",
]
