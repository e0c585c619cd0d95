"""Series, parallel and feedback connections of FO models (Book §13.2).

The formulas are exact for quasi-polynomials: a loop delay stays a term
delay of the closed-loop denominator, e.g. feedback(K exp(-L s)/(s + 1)) =
K exp(-L s) / (s + 1 + K exp(-L s)). MATLAB's FOTF ``feedback`` adds the
numerator orders of H instead of its denominator orders and is wrong with
delays (docs/errata.md E13.14); FOMCON refuses delayed loops.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from typing import Any

from .fotf import FOTF

__all__ = ["feedback", "parallel", "series"]


def _as_fotf(name: str, x: Any) -> Any:
    """``x`` as an FOTF, or unchanged when it is an implicit (irrational) model."""
    from ._coerce import as_fotf, is_implicit_model

    return x if is_implicit_model(x) else as_fotf(x, name)


def _fold(op: Callable[[Any, Any], Any], sys1: Any, sysn: tuple[Any, ...]) -> Any:
    """``op``-combine sys1, sys2, ... left to right, coercing each (named sys<i>)."""
    out = _as_fotf("sys1", sys1)
    for i, s in enumerate(sysn, start=2):
        out = op(out, _as_fotf(f"sys{i}", s))
    return out


def feedback(sys1: Any, sys2: Any = 1, sign: int = -1) -> Any:
    """Closed loop of sys1 with sys2 in the feedback path.

    Parameters
    ----------
    sys1 : FOTF, model string, float, python-control system, FactorTF or ImplicitTF
        Forward path G = N1/D1 exp(-T1 s).
    sys2 : FOTF, model string, float, python-control system, FactorTF or ImplicitTF, default 1
        Feedback path H = N2/D2 exp(-T2 s).
    sign : {-1, 1}, default -1
        -1 for negative feedback (python-control's convention).

    Returns
    -------
    FOTF or ImplicitTF
        G/(1 - sign G H) = N1 D2 exp(-T1 s) /
        (D1 D2 - sign N1 N2 exp(-(T1 + T2) s)). With an irrational path
        (:class:`focontrol.design.FactorTF`, e.g. the FO lead-lag of
        :func:`focontrol.follc`, or :class:`focontrol.ident.ImplicitTF`) the
        closed loop is an ImplicitTF, evaluated exactly; when both paths are
        FactorTFs, FOTFs or numbers it keeps the loop (``.loop``) so that
        :func:`focontrol.stability` decides it by the Nyquist criterion.

    Raises
    ------
    TypeError
        If a system has an unsupported type.
    ValueError
        If ``sign`` is not -1 or 1.
    ZeroDivisionError
        If the closed-loop denominator vanishes identically (G H = 1 with
        positive feedback).

    Notes
    -----
    Exact, including loop delays (the closed-loop denominator is a
    quasi-polynomial). Cost O(n1 n2) terms.

    References
    ----------
    Book §13.2, eq. (13.47); docs/errata.md E13.14.

    Examples
    --------
    >>> from focontrol.lti import fotf
    >>> feedback(fotf("1/s^0.5"))
    1/(s^0.5 + 1)
    """
    g = _as_fotf("sys1", sys1)
    h = _as_fotf("sys2", sys2)
    if isinstance(sign, bool) or sign not in (-1, 1):
        raise ValueError(f"sign must be -1 or 1, got {sign!r}")
    if not (isinstance(g, FOTF) and isinstance(h, FOTF)):
        from ..ident.implicit import ImplicitTF

        return ImplicitTF._closed_loop(g, h, sign)
    num = (g.num * h.den).shift(delay=g.delay)
    den = g.den * h.den - (g.num * h.num).shift(delay=g.delay + h.delay).scale(float(sign))
    if den.is_zero():
        raise ZeroDivisionError("the closed-loop denominator is identically zero (G*H = 1)")
    return FOTF._make(num, den, 0.0)


def series(sys1: Any, *sysn: Any) -> Any:
    """Series connection sys1 * sys2 * ... (Book eq. (13.45)).

    Parameters
    ----------
    sys1 : FOTF, model string, float, python-control system, FactorTF or ImplicitTF
        First system.
    *sysn : FOTF, model string, float, python-control system, FactorTF or ImplicitTF
        Further systems.

    Returns
    -------
    FOTF, FactorTF or ImplicitTF
        The product, simplified (a FactorTF when one factor is, an
        ImplicitTF when one is).

    Raises
    ------
    TypeError
        If a system has an unsupported type.

    Notes
    -----
    Cost O(product of term counts).

    References
    ----------
    Book §13.2, eq. (13.45).
    """
    return _fold(operator.mul, sys1, sysn)


def parallel(sys1: Any, *sysn: Any) -> Any:
    """Parallel connection sys1 + sys2 + ... (Book eq. (13.46)).

    Parameters
    ----------
    sys1 : FOTF, model string, float, python-control system, FactorTF or ImplicitTF
        First system.
    *sysn : FOTF, model string, float, python-control system, FactorTF or ImplicitTF
        Further systems; the delays may differ (exact quasi-polynomial
        numerator), unlike MATLAB's ``plus``.

    Returns
    -------
    FOTF or ImplicitTF
        The sum, simplified (an ImplicitTF when a term is irrational).

    Raises
    ------
    TypeError
        If a system has an unsupported type.

    Notes
    -----
    Cost O(product of term counts).

    References
    ----------
    Book §13.2, eq. (13.46).
    """
    return _fold(operator.add, sys1, sysn)
