"""Continued-fraction (CFE) approximations of s**alpha (Book §12.1.1).

The book names the high- and low-frequency continued-fraction expansions
without formulas (it points to ref. [160] and the N-Integer toolbox). The
formulas used here are those that reproduce the book's Example 1
(Book §12.1.1): the 2N-th convergent of Gauss's continued fraction of
(1 + y)**beta, which is the diagonal Padé approximant [N/N] of the binomial
series at y = 0, with three substitutions:

* ``kind="high"``: s**alpha = (s + w0)**alpha (1 + ...) for omega >> w0,
  i.e. ``w0**alpha * (1 + s/w0)**alpha`` expanded in ``y = s/w0``
  (Vinagre et al.'s high-frequency approximation ``(1 + s T)**alpha`` with
  ``T = 1/w0``, normalized so that it tends to s**alpha, not (sT)**alpha);
* ``kind="low"``: s**alpha = w0**alpha (s/(s + w0))**alpha (1 + ...) for
  omega << w0, expanded in ``x = w0/s`` (the mirror image of "high" about
  w0 on the log-frequency axis);
* ``kind="center"``: s**alpha = w0**alpha (1 + y)**alpha exactly with
  ``y = s/w0 - 1``; the expansion point is s = w0, the band is symmetric about
  w0 on a log axis and the widest of the three (equal to Carlson's method
  for alpha = -1/2, Book §12.1.1).
"""

from __future__ import annotations

import control
import numpy as np
from numpy.polynomial import polynomial as P

from .._typing import FloatArray
from .._validation import check_int, check_option, check_real
from ._tf import monomial, split_order, tf_from_coeffs, times_monomial

__all__ = [
    "cfe",
]

_KINDS = ("center", "high", "low")


def cfe(
    alpha: float, w0: float = 1.0, N: int = 4, kind: str = "center"
) -> control.TransferFunction:
    """Continued-fraction (Padé) approximation of s**alpha.

    Parameters
    ----------
    alpha : float
        Order; negative gives an integrator. Orders with ``|alpha| > 1`` are
        split as ``s**n * s**f`` (``n = trunc(alpha)`` exact); integer orders
        are returned exactly.
    w0 : float, default 1.0
        Corner (``"high"``, ``"low"``) or centre (``"center"``) frequency in
        rad/s, > 0.
    N : int, default 4
        Degree of numerator and denominator (2N continued-fraction terms),
        ``N >= 1``.
    kind : {"center", "high", "low"}, default "center"
        Expansion: about s = w0, the high-frequency CFE (valid above w0) or
        the low-frequency CFE (valid below w0); see the module docstring.

    Returns
    -------
    G : control.TransferFunction
        Continuous, biproper, degree N; stable and minimum phase (all zeros
        and poles are real, negative and interlaced).

    Raises
    ------
    ValueError
        If ``w0 <= 0``, ``N < 1`` or ``kind`` is unknown.

    Notes
    -----
    The Padé approximant of (1 + y)**beta has the closed form
    ``2F1(-N, -beta-N; -2N; -y) / 2F1(-N, beta-N; -2N; -y)``, evaluated with a
    two-term coefficient recurrence (O(N)). Its error at y behaves like
    ``|(sqrt(1+y) - 1)/(sqrt(1+y) + 1)|**(2N)``, so the useful band grows only
    slowly with N ("the fitting ranges are rather small", Book §12.1.1).

    Measured bands (w0 = 1, every fractional part ``0 < |f| < 1``) where the
    error against (j omega)**alpha is at most 0.5 dB and 5 deg:

    ====  ================  ===============  ================
    N     center            high             low
    ====  ================  ===============  ================
    2     [0.27, 3.8]       (none)           (none)
    4     [0.077, 12.9]     [11, 13.2]       [0.076, 0.091]
    6     [0.037, 27]       [11.2, 27.8]     [0.036, 0.089]
    8     [0.022, 47]       [11.3, 47.5]     [0.022, 0.089]
    10    [0.014, 72]       [11.3, 72.6]     [0.014, 0.089]
    ====  ================  ===============  ================

    The bands scale with w0. The lower edge of "high" and the upper edge
    of "low" (about ``11 w0`` and ``w0/11``) are set by the factor
    ``(1 + w0/s)**f`` itself, not by N; "low" is the mirror image of "high"
    (``G_low(s) = w0**(2f) / G_high(w0**2/s)``). Inside ``[w0/10, 10 w0]``
    the centred CFE with N = 4 has errors below 0.2 dB and 2.0 deg for
    |f| = 0.5.

    References
    ----------
    Book §12.1.1, eq. (12.1) and Example 1; formulas and identification of
    the book's H1, H2 (and its misprinted 0.478, read 0.480): docs/errata.md
    E12.11. B.M. Vinagre, I. Podlubny, A. Hernández, V. Feliu,
    "Some approximations of fractional order operators used in control
    theory and applications", Fract. Calc. Appl. Anal. 3 (2000) (the book's
    ref. [160]).

    Examples
    --------
    >>> import focontrol as foc
    >>> H = foc.cfe(-0.5, w0=0.1, N=4, kind="high")  # book Example 1, H1
    >>> [round(float(c), 3) for c in H.den[0][0] / H.den[0][0][0]]
    [1.0, 1.333, 0.48, 0.064, 0.003]
    """
    a = check_real("alpha", alpha)
    w = check_real("w0", w0, gt=0.0)
    n_deg = check_int("N", N, ge=1)
    k = check_option("kind", kind, _KINDS)
    n, f = split_order(a)
    if f == 0.0:
        return monomial(n)
    num, den = _cfe_polys(f, w, n_deg, k)
    return times_monomial(tf_from_coeffs(num, den), n)


def _pade_binomial(beta: float, n: int) -> tuple[FloatArray, FloatArray]:
    """Ascending coefficients of the [n/n] Padé approximant of (1+y)**beta."""
    p = np.empty(n + 1)
    q = np.empty(n + 1)
    p[0] = q[0] = 1.0
    for k in range(n):
        # c_{k+1}/c_k = -(k - n)(k - n - beta) / ((k - 2n)(k + 1))
        p[k + 1] = -p[k] * (k - n) * (k - n - beta) / ((k - 2 * n) * (k + 1))
        q[k + 1] = -q[k] * (k - n) * (k - n + beta) / ((k - 2 * n) * (k + 1))
    return p, q


def _cfe_polys(f: float, w0: float, n: int, kind: str) -> tuple[FloatArray, FloatArray]:
    """Descending numerator and denominator of the CFE approximant of s**f."""
    p, q = _pade_binomial(f, n)
    scale = w0**f
    powers = w0 ** np.arange(n + 1, dtype=float)
    if kind == "high":
        # w0**f * P(s/w0)/Q(s/w0); ascending in s: p_k / w0**k
        num = scale * (p / powers)[::-1]
        den = (q / powers)[::-1]
    elif kind == "low":
        # w0**f * (1 + w0/s)**(-f) ~ w0**f * Q(w0/s)/P(w0/s); times s**n:
        # descending in s: q_k * w0**k
        num = scale * q * powers
        den = p * powers
    else:
        # w0**f * P(u - 1)/Q(u - 1) with u = s/w0
        shift = np.array([-1.0, 1.0])
        pu = _compose(p, shift)
        qu = _compose(q, shift)
        num = scale * (pu / powers)[::-1]
        den = (qu / powers)[::-1]
    return num, den


def _compose(c: FloatArray, inner: FloatArray) -> FloatArray:
    """Ascending coefficients of c(inner(u)) (Horner in polynomial arithmetic)."""
    out = np.array([c[-1]])
    for ck in c[-2::-1]:
        out = P.polyadd(P.polymul(out, inner), [ck])
    return np.asarray(out, dtype=float)
