"""Integer-order approximation of a whole FOTF (Book §12.1.3, §12.4).

``approximate`` replaces every fractional power in a fractional-order
transfer function by a rational approximation of s**f (Oustaloup by
default), keeps integer powers exact, and collapses the result into one
``control.TransferFunction``, as FOMCON's ``oustapp`` and the book's scripts
for Examples 3, 8 and 9 do. Delays become Padé approximants.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import control
import numpy as np
from numpy.polynomial import polynomial as P

from .._typing import FloatArray
from .._validation import check_int, check_option
from ._tf import check_band
from .classical import matsuda
from .continued_fraction import cfe
from .oustaloup import oustaloup, oustaloup_refined

__all__ = [
    "approximate",
]

_Approx = Callable[[float, float, float, int], control.TransferFunction]


def _cfe_center(f: float, wb: float, wh: float, n: int) -> control.TransferFunction:
    return cfe(f, math.sqrt(wb * wh), n, kind="center")


#: method name -> approximation of s**f, 0 < f < 1, on the band (wb, wh)
_METHODS: dict[str, _Approx] = {
    "cfe": _cfe_center,
    "matsuda": matsuda,
    "oustaloup": oustaloup,
    "oustaloup-refined": oustaloup_refined,
}


def approximate(
    sys: Any,
    method: str = "oustaloup",
    wb: float = 1e-3,
    wh: float = 1e3,
    N: int = 5,
    *,
    pade_order: int = 5,
) -> control.TransferFunction:
    """Integer-order model of a whole FOTF.

    Parameters
    ----------
    sys : FOTF or str
        The fractional-order model (a string is parsed by
        :func:`focontrol.fotf`).
    method : {"oustaloup", "oustaloup-refined", "matsuda", "cfe"}
        Approximation of each fractional power: :func:`oustaloup`,
        :func:`oustaloup_refined`, :func:`matsuda` (2N + 1 points on the
        band) or the centred :func:`cfe` about ``sqrt(wb wh)`` (its band is
        set by N, not by wb and wh).
    wb, wh : float
        Band in rad/s, ``0 < wb < wh``.
    N : int, default 5
        Order of each fractional-power approximation, ``N >= 1``.
    pade_order : int, default 5
        Order of the Padé approximant that replaces each delay exp(-T s)
        (the overall delay and any term delays), ``>= 1``.

    Returns
    -------
    G : control.TransferFunction
        Continuous model (denominator monic). Every term ``c s**a
        exp(-T s)`` becomes ``c s**floor(a) R_f(s) P_T(s)`` with ``f = a -
        floor(a)`` in (0, 1), ``R_f`` the approximation of s**f and ``P_T`` the
        Padé approximant; factors shared by numerator and denominator cancel
        exactly, so the degree is ``deg + N * (number of distinct f)``.

    Raises
    ------
    TypeError
        If ``sys`` is not an FOTF or string.
    ValueError
        If the method is unknown, ``wb >= wh``, ``N < 1`` or
        ``pade_order < 1``, or ``sys`` is non-causal (a net factor
        exp(+T s), whose rational approximation would be unstable).

    Notes
    -----
    Each distinct fractional part is approximated once and shared by all
    terms. The arithmetic is done in the normalized variable
    ``s / sqrt(wb wh)``. The error against the exact response
    ``FOTF.__call__`` is that of the single approximations, amplified where
    the exact denominator is small (near resonances); the tests check it
    inside the band for the book's Examples 3, 8 and 9. A Padé approximant
    of order n >= 2 has a phase error below 1 deg for ``omega T < n``
    (n = 5: up to omega T = 6.1, 5 deg at 7.4); above, the delay is not
    represented (the magnitude stays exactly 1).
    For the DC gain: Oustaloup gives ``wb**f`` in place of 0 at s = 0
    (Example 3: 0.304 instead of 1); the refined filter keeps it exact.
    Cost O(n_terms N + deg**2).

    References
    ----------
    Book §12.1.3 Example 3, §12.4 Examples 8 and 9 (the book's scripts build
    these models term by term). FOMCON
    ``oustapp``.

    Examples
    --------
    >>> import focontrol as foc
    >>> G = foc.fotf("(s+1)/(10s^3.2+185s^2.5+288s^0.7+1)")
    >>> H = foc.approximate(G, "oustaloup-refined", 1e-3, 1e3, 4)
    >>> round(float(H.dcgain()), 6)
    1.0
    """
    from ..lti._causality import noncausal_reason
    from ..lti._coerce import as_fotf

    sys = as_fotf(sys, "sys")
    reason = noncausal_reason(sys)
    if reason is not None:
        raise ValueError(f"cannot approximate: {reason}")
    name = check_option("method", method, _METHODS)
    lo, hi = check_band(wb, wh)
    n_approx = check_int("N", N, ge=1)
    n_pade = check_int("pade_order", pade_order, ge=1)
    return _approximate(sys, _METHODS[name], lo, hi, n_approx, n_pade)


# ---------------------------------------------------------------------------
# private implementation

_Atom = tuple[str, float]  # ("f", fractional part) or ("d", delay)


def _approximate(
    sys: Any, approx: _Approx, wb: float, wh: float, n: int, pade_order: int
) -> control.TransferFunction:
    wc = math.sqrt(wb * wh)
    cache: dict[_Atom, tuple[FloatArray, FloatArray]] = {}

    def factor(atom: _Atom) -> tuple[FloatArray, FloatArray]:
        """Ascending num/den in x = s/wc of s**f or exp(-T s), approximated."""
        if atom not in cache:
            kind, value = atom
            if kind == "f":
                g = approx(value, wb, wh, n)
                num = _scaled(np.asarray(g.num[0][0], dtype=float), wc)
                den = _scaled(np.asarray(g.den[0][0], dtype=float), wc)
            else:
                pn, pd = control.pade(value, pade_order)
                num = _scaled(np.asarray(pn, dtype=float), wc)
                den = _scaled(np.asarray(pd, dtype=float), wc)
            scale = den[-1]
            cache[atom] = (num / scale, den / scale)
        return cache[atom]

    pn, kn, atoms_n = _collapse(_terms(sys.num), factor, wc)
    pd, kd, atoms_d = _collapse(_terms(sys.den), factor, wc)
    # G = pn x**kn / prod_{atoms_n} den_a  *  prod_{atoms_d} den_a / (pd x**kd)
    num, den = pn, pd
    for atom in atoms_d - atoms_n:
        num = _pmul(num, factor(atom)[1])
    for atom in atoms_n - atoms_d:
        den = _pmul(den, factor(atom)[1])
    if sys.delay:
        fn, fd = factor(("d", float(sys.delay)))
        num = _pmul(num, fn)
        den = _pmul(den, fd)
    shift = kn - kd
    if shift > 0:
        num = np.r_[np.zeros(shift), num]
    elif shift < 0:
        den = np.r_[np.zeros(-shift), den]
    # back to s: the coefficient of s**k is that of x**k over wc**k
    num = _trim(num)
    den = _trim(den)
    num = num / wc ** np.arange(num.size)
    den = den / wc ** np.arange(den.size)
    lead = den[-1]
    return control.TransferFunction(num[::-1] / lead, den[::-1] / lead, 0)


def _terms(p: Any) -> list[tuple[float, int, frozenset[_Atom]]]:
    """(coefficient, integer part of the order, atoms) of each term."""
    out = []
    for c, a, tau in zip(p.coeffs, p.orders, p.delays, strict=True):
        k = math.floor(a)
        # rounded so that 1.9 - 1 and 2.9 - 2 give the same shared factor
        f = round(float(a - k), 12)
        if f >= 1.0:
            k, f = k + 1, 0.0
        atoms: set[_Atom] = set()
        if f > 1e-12:
            atoms.add(("f", f))
        if tau:
            atoms.add(("d", float(tau)))
        out.append((float(c), int(k), frozenset(atoms)))
    return out


def _collapse(
    terms: list[tuple[float, int, frozenset[_Atom]]],
    factor: Callable[[_Atom], tuple[FloatArray, FloatArray]],
    wc: float,
) -> tuple[FloatArray, int, set[_Atom]]:
    """Sum of c x**k prod(num_a / den_a) over a common denominator.

    Returns the ascending numerator p (in x), the power kmin of x factored
    out, and the set of atoms whose denominators form the common
    denominator ``prod_{atoms} den_a``.
    """
    every: set[_Atom] = set().union(*(atoms for _, _, atoms in terms))
    kmin = min(k for _, k, _ in terms)
    total = np.zeros(1)
    for c, k, atoms in terms:
        poly = np.r_[np.zeros(k - kmin), c * wc**k]
        for atom in every:
            poly = _pmul(poly, factor(atom)[0 if atom in atoms else 1])
        total = np.asarray(P.polyadd(total, poly), dtype=float)
    return np.asarray(total, dtype=float), kmin, every


def _pmul(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.asarray(P.polymul(a, b), dtype=float)


def _scaled(desc: FloatArray, wc: float) -> FloatArray:
    """Descending coefficients in s -> ascending coefficients in x = s/wc."""
    asc = desc[::-1]
    return np.asarray(asc * wc ** np.arange(asc.size), dtype=float)


def _trim(c: FloatArray) -> FloatArray:
    """Drop exactly-zero highest coefficients (ascending order)."""
    nz = np.flatnonzero(c)
    if nz.size == 0:
        return np.zeros(1)
    return np.asarray(c[: nz[-1] + 1], dtype=float)
