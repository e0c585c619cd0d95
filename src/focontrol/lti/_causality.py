"""Causality of FO models and of the loops they close (Book §2.3.2.3, §13.2).

Two ways a quasi-polynomial model stops describing a realizable system:

* **Non-causal model.** G(s) = b(s)/a(s) exp(-tau s) with a net factor
  exp(+T s), T > 0 (a negative delay: ``exp(0.5s)/(s+1)``, or the result of
  dividing by a delayed model). Its output at t depends on the input after
  t; stability, margins and norms are not defined for it.
* **Advanced loop.** Closing a unity-feedback loop around L = N/D exp(-tau s)
  gives the characteristic quasi-polynomial D(s) + N(s) exp(-tau s). When a
  delayed term has a higher order than every delay-free term (L improper
  with a delay, e.g. a PD controller on a dead-time plant without roll-off),
  it is of advanced type and has infinitely many zeros in Re s > 0 for
  *every* loop gain k > 0: the loop cannot be stabilized by any gain, and
  gain/phase margins, which measure the distance to instability, are not
  defined. An improper loop without delay (D + N has a delay-free leading
  term) is fine: its margins are computed.
"""

from __future__ import annotations

from .fotf import FOTF
from .fpoly import ORDER_TOL, FPoly

__all__ = ["advanced_loop_reason", "noncausal_reason"]


def noncausal_reason(g: FOTF, name: str = "sys") -> str | None:
    """Why ``g`` is not causal (None if it is).

    Parameters
    ----------
    g : FOTF
        The model.
    name : str, default "sys"
        Name used in the message.

    Returns
    -------
    str or None
        A sentence naming the factor exp(+T s), or None for a causal model.

    References
    ----------
    Book §13.2 (delays of ``fotf`` objects).
    """
    if g.is_causal():
        return None
    lead = g.den.min_delay
    return (
        f"{name} = {g!r} is non-causal: it has a net factor exp(+{lead:.6g}s) (a negative "
        "delay), so its output would depend on future inputs"
    )


def _advanced(p: FPoly) -> tuple[float, float] | None:
    """(delayed order, delay-free order) if p is of advanced type, else None."""
    if p.is_zero() or not p.has_delays():
        return None
    p = p.shift(delay=-p.min_delay)
    und = p.delays == 0.0
    a_free = float(p.orders[und].max())
    a_del = float(p.orders[~und].max()) if (~und).any() else a_free
    return (a_del, a_free) if a_del > a_free + ORDER_TOL else None


def advanced_loop_reason(g: FOTF, name: str = "sys") -> str | None:
    """Why closing a unity loop around ``g`` gives an advanced quasi-polynomial.

    Parameters
    ----------
    g : FOTF
        Loop transfer function L = N/D exp(-tau s), causal.
    name : str, default "sys"
        Name used in the message.

    Returns
    -------
    str or None
        A sentence with the orders involved, or None if D + N exp(-tau s)
        has a delay-free leading term (retarded or neutral type).

    References
    ----------
    Book §2.3.2.3 (argument principle for quasi-polynomials).
    """
    if g.is_zero():
        return None
    char = g.den + g.num.shift(delay=g.delay)
    kinds = _advanced(char)
    if kinds is None:
        return None
    return (
        f"closing the loop around {name} = {g!r} gives D(s) + N(s) exp(-tau s) of advanced "
        f"type (a delayed term of order {kinds[0]:.6g} above the highest delay-free order "
        f"{kinds[1]:.6g}, as for an improper loop with a delay), which has infinitely many "
        "zeros in Re s > 0 for every loop gain k > 0"
    )
