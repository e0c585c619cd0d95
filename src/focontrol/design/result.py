"""The result object of every tuning method (Book Chapters 5-7, §13.4, §16.4).

:class:`TuningResult` carries the controller as an FOTF, its parameters keyed
by the argument names of the constructor that rebuilds it
(``fopid(**result.params)`` for a PI^lambda D^mu), the specifications
re-measured on the tuned loop with :mod:`focontrol.analysis`, and the
success flag with a plain-language message (see docs/conventions.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..lti.fotf import FOTF
from .factor_tf import FactorTF

if TYPE_CHECKING:
    from .crone3 import CroneController

__all__ = ["TuningResult"]


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, float):
        if math.isfinite(v):
            return f"{v:.6g}"
        return str(v)
    return repr(v)


@dataclass(frozen=True, eq=False)
class TuningResult:
    """Outcome of a controller tuning method.

    Attributes
    ----------
    controller : FOTF, FactorTF or CroneController
        The tuned controller C(s) (a :class:`FactorTF` for the lead-lag and
        relay auto-tuned controllers of Book Chapters 8-9, which are real
        powers of binomials, and for CRONE 2 and QFT; a
        :class:`CroneController` for CRONE 3, Book §10.1.3).
    params : dict
        Its parameters, keyed by the argument names of the constructor named
        in the tuning function's docstring (``Kp``, ``Ki``, ``Kd``, ``lam``,
        ``mu`` for :func:`focontrol.design.fopid`), so that
        ``constructor(**params)`` rebuilds ``controller``.
    achieved : dict of str to float
        The specifications re-measured on the result with
        :mod:`focontrol.analysis` on the exact frequency response (and the
        fast time simulation for time-domain costs): for example ``gm``
        (ratio), ``pm`` (degrees), ``wcp`` (gain crossover, rad/s), ``wcg``
        (phase crossover, rad/s), ``flatness`` (d arg L / d ln omega at the
        crossover, rad), ``ms``, ``mt``, ``ise``, ``stable``. Each tuning
        function documents the keys it fills.
    success : bool
        True if every requested specification is met (within the tolerance
        the function documents) and the closed loop is stable.
    message : str
        What was done, or why the specifications could not be met.
    """

    controller: FOTF | FactorTF | CroneController
    params: dict[str, Any]
    achieved: dict[str, float]
    success: bool
    message: str

    def __repr__(self) -> str:
        p = ", ".join(f"{k}={_fmt(v)}" for k, v in self.params.items())
        a = ", ".join(f"{k}={_fmt(v)}" for k, v in self.achieved.items())
        return (
            f"TuningResult(params={{{p}}}, achieved={{{a}}}, success={self.success}, "
            f"message={self.message!r})"
        )
