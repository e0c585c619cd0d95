"""Carlson, Matsuda and Charef approximations (Book §12.1.1).

Three classical rational approximations named in Book §12.1.1 (Example 1)
and its ref. [160]:

* Carlson's method: a Newton-type (Halley) iteration for the q-th root,
  ``H = G**(1/q)`` with ``G = s**(+-1)`` (alpha = +-1/q), started at
  ``H0 = 1``;
* Matsuda's method: rational interpolation of s**alpha at 2N + 1
  logarithmically spaced points of a band, through Thiele's continued
  fraction of inverted differences;
* Charef's method: a pole-zero zigzag approximation of the fractional pole
  (or zero) ``(1 + s/p)**alpha`` with a prescribed maximum error in dB.

All return continuous ``control.TransferFunction`` objects.
"""

from __future__ import annotations

import math
from fractions import Fraction

import control
import numpy as np

from .._typing import FloatArray
from .._validation import check_int, check_real
from ._tf import check_band, monomial, split_order, tf_from_coeffs, times_monomial

__all__ = [
    "carlson",
    "charef",
    "matsuda",
]

_CARLSON_MAX_Q = 10
_CARLSON_MAX_DEGREE = 40


def carlson(alpha: float, w0: float = 1.0, N: int = 2) -> control.TransferFunction:
    """Carlson's iterative approximation of s**alpha.

    Parameters
    ----------
    alpha : float
        Order ``n +- 1/q`` with integers n and ``2 <= q <= 10`` (e.g. -0.5,
        1/3, 1.25). The integer part ``n = trunc(alpha)`` is realized
        exactly; integer orders are returned exactly. (The iteration for
        ``p/q`` with ``|p| > 1`` converges to another branch of the root and
        is rejected.)
    w0 : float, default 1.0
        Frequency in rad/s (> 0) about which the approximation is accurate;
        the result is exact at s = w0.
    N : int, default 2
        Number of iterations, ``N >= 1``. The degree grows as
        ``d_{k+1} = (q + 1) d_k + 1`` (1, 4, 13, 40 for q = 2; 1, 5, 21 for
        q = 3; 1, 6, 31 for q = 4).

    Returns
    -------
    G : control.TransferFunction
        Continuous, biproper; stable and minimum phase.

    Raises
    ------
    ValueError
        If alpha is not ``n +- 1/q`` with ``q <= 10``, ``w0 <= 0``, ``N < 1``,
        or the degree would exceed 40.

    Notes
    -----
    The iteration ``H_{k+1} = H_k ((q-1) H_k**q + (q+1) G) / ((q+1) H_k**q +
    (q-1) G)`` converges (third order) to ``G**(1/q)`` near s = w0. For
    alpha = -1/2, N = 2 it gives the book's H3 exactly, which equals the
    centred CFE :func:`focontrol.cfe` with N = 4 (Book §12.1.1).

    Measured bands (w0 = 1; they scale with w0) where the error against
    (j omega)**alpha is at most 0.5 dB and 5 deg: q = 2, N = 2 (degree 4)
    [0.077, 12.9], with 0.19 dB / 2.0 deg on [0.1, 10]; q = 2, N = 3
    (degree 13) [0.0084, 119]; q = 3, N = 2 (degree 5) [0.081, 12.4];
    q = 4, N = 2 (degree 6) [0.075, 13.4]. N = 1 (degree 1) meets that
    bound nowhere for q <= 3. Cost O(N d**2) with d the final degree.

    References
    ----------
    Book §12.1.1, Example 1 (H3). G.E. Carlson,
    C.A. Halijak, "Approximation of fractional capacitors (1/s)^(1/n) by a
    regular Newton process", IEEE Trans. Circuit Theory 11 (1964).

    Examples
    --------
    >>> import focontrol as foc
    >>> H = foc.carlson(-0.5)  # book Example 1, H3
    >>> [round(float(c), 6) for c in H.num[0][0] / H.num[0][0][0]]
    [1.0, 36.0, 126.0, 84.0, 9.0]
    """
    a = check_real("alpha", alpha)
    w = check_real("w0", w0, gt=0.0)
    iters = check_int("N", N, ge=1)
    n, f = split_order(a)
    if f == 0.0:
        return monomial(n)
    frac = Fraction(f).limit_denominator(_CARLSON_MAX_Q)
    if abs(float(frac) - f) > 1e-12 or abs(frac.numerator) != 1:
        raise ValueError(
            f"alpha must be n +- 1/q with an integer n and 2 <= q <= {_CARLSON_MAX_Q} for "
            f"Carlson's method, got {a:g}"
        )
    p, q = frac.numerator, frac.denominator
    deg = 0
    for _ in range(iters):
        deg = (q + 1) * deg + abs(p)
    if deg > _CARLSON_MAX_DEGREE:
        raise ValueError(
            f"N must be small enough for a degree <= {_CARLSON_MAX_DEGREE}; N={iters} "
            f"with alpha={a:g} gives degree {deg}"
        )
    num, den = _carlson_polys(p, q, iters)
    # H(s) = w0**f * Hu(s/w0); descending coefficients of degree d in u
    d = num.size - 1
    scale_pow = w ** np.arange(d, -1, -1, dtype=float)
    return times_monomial(tf_from_coeffs(w**f * num / scale_pow, den / scale_pow), n)


def matsuda(
    alpha: float, wb: float = 1e-2, wh: float = 1e2, N: int = 4
) -> control.TransferFunction:
    """Matsuda's interpolation approximation of s**alpha.

    Parameters
    ----------
    alpha : float
        Order; negative gives an integrator. Orders with ``|alpha| > 1`` are
        split as ``s**n * s**f`` (``n = trunc(alpha)`` exact); integer orders
        are returned exactly.
    wb, wh : float
        Band in rad/s, ``0 < wb < wh``; the 2N + 1 interpolation points are
        logarithmically spaced from wb to wh.
    N : int, default 4
        Degree of numerator and denominator, ``N >= 1``.

    Returns
    -------
    G : control.TransferFunction
        Continuous, biproper, degree N, with ``G(w_i) = w_i**alpha`` at the
        real interpolation points; stable and minimum phase.

    Raises
    ------
    ValueError
        If ``wb <= 0``, ``wb >= wh`` or ``N < 1``.
    NumericalError
        If an inverted difference is singular (should not happen for
        s**alpha with distinct points).

    Notes
    -----
    Inverted differences ``phi_{k+1}(s_i) = (s_i - s_k) / (phi_k(s_i) -
    phi_k(s_k))`` of ``f(s) = s**alpha`` at the points (real s, equivalently
    the magnitude ``omega**alpha``) give Thiele's continued fraction
    ``a_0 + (s - s_0)/(a_1 + (s - s_1)/(a_2 + ...))``, collapsed to one
    rational function. The computation is done in the normalized variable
    ``s/sqrt(wb wh)``. Cost O(N**2).

    Measured error against (j omega)**alpha, all fractional parts
    ``0 < |f| < 1``: with ``wb = 0.1, wh = 10, N = 4`` (book Example 1),
    <= 0.2 dB and 1.0 deg on [0.1, 10]; with one degree per decade
    (``N = log10(wh/wb)``), <= 0.41 dB and 2.6 deg on ``[10 wb, wh/10]``,
    and with two per decade <= 0.014 dB and 0.08 deg there.

    References
    ----------
    Book §12.1.1, Example 1 (H4: nine points on [0.1, 10], reproduced to
    4e-4 relative). K. Matsuda, H. Fujii, "H-infinity
    optimized wave-absorbing control: analytical and experimental results",
    J. Guidance Control Dyn. 16 (1993).

    Examples
    --------
    >>> import focontrol as foc
    >>> H = foc.matsuda(-0.5, 0.1, 10, N=4)  # book Example 1, H4
    >>> round(float(H.num[0][0][0] / H.den[0][0][0]), 4)
    0.0855
    """
    a = check_real("alpha", alpha)
    lo, hi = check_band(wb, wh)
    deg = check_int("N", N, ge=1)
    n, f = split_order(a)
    if f == 0.0:
        return monomial(n)
    wc = math.sqrt(lo * hi)
    u = np.logspace(math.log10(lo / wc), math.log10(hi / wc), 2 * deg + 1)
    coef = _thiele(u, u**f)
    num, den = _thiele_rational(coef, u)
    # G(s) = wc**f * Hu(s/wc); normalize and rescale the variable
    dn = num.size - 1
    sp = wc ** np.arange(dn, -1, -1, dtype=float)
    dd = den.size - 1
    sq = wc ** np.arange(dd, -1, -1, dtype=float)
    num = wc**f * num / sp
    den = den / sq
    lead = den[0]
    return times_monomial(tf_from_coeffs(num / lead, den / lead), n)


def charef(
    alpha: float, p: float = 1.0, wh: float = 1e3, max_error_db: float = 1.0
) -> control.TransferFunction:
    """Charef's approximation of the fractional pole (1 + s/p)**alpha.

    Parameters
    ----------
    alpha : float
        Exponent; negative gives a fractional pole, positive a fractional
        zero. ``|alpha| > 1`` is split as ``(1 + s/p)**n * (1 + s/p)**f``
        (``n = trunc(alpha)`` exact); integer exponents are exact.
    p : float, default 1.0
        Corner frequency in rad/s, > 0.
    wh : float, default 1e3
        Upper edge of the band in rad/s, ``wh > p``; the approximation holds
        on [0, wh].
    max_error_db : float, default 1.0
        Design ripple y in dB, ``0 < y``; it sets the pole-zero spacing and,
        with wh, the order.

    Returns
    -------
    G : control.TransferFunction
        Continuous; stable and minimum phase (real negative zeros and poles
        in a geometric sequence). For ``alpha < 0`` it has one more pole
        than zeros (strictly proper), for ``alpha > 0`` one more zero
        (improper by one, like the fractional zero itself at high
        frequency); ``G(0) = 1``.

    Raises
    ------
    ValueError
        If ``p <= 0``, ``wh <= p`` or ``max_error_db <= 0``.

    Notes
    -----
    For ``alpha = -m``, ``0 < m < 1``: ``a = 10**(y/(10(1-m)))``,
    ``b = 10**(y/(10 m))``, poles ``p_i = p sqrt(b) (ab)**i``, zeros
    ``z_i = a p_i``, ``i = 0..K`` with ``K = ceil(log(w_max/p_0)/log(ab))``
    (``K`` zeros, ``K + 1`` poles), here with ``10 wh`` in place of wh. A
    positive exponent uses the reciprocal
    of the design for ``-alpha``. Cost O(K).

    Measured error against the exact (1 + j omega/p)**alpha on the whole
    band [0, wh] (all ``0 < |f| < 1``, ``0.25 <= y <= 8``): magnitude below
    0.95 y dB, phase below ``max(5, 5.2 y)`` deg; y = 1 gives 0.71 dB and
    4.9 deg with 11 poles for wh/p = 1000. The singularities are placed up to
    10 wh (so the error holds up to wh); the remaining phase error near wh,
    about 5.7 |f| deg, comes from that truncation and does not shrink with y.

    References
    ----------
    Book §12.1.1 (the CFE-family approximations of ref. [160]); A. Charef,
    H.H. Sun, Y.Y. Tsao, B. Onaral, "Fractal system as represented by
    singularity function", IEEE Trans. Automat. Control 37 (1992).

    Examples
    --------
    >>> import focontrol as foc
    >>> G = foc.charef(-0.5, p=1.0, wh=1e3, max_error_db=1.0)
    >>> round(float(abs(G(0j))), 12)
    1.0
    """
    a = check_real("alpha", alpha)
    pc = check_real("p", p, gt=0.0)
    hi = check_real("wh", wh, gt=0.0)
    if not hi > pc:
        raise ValueError(f"wh must be > p, got p={pc:g}, wh={hi:g}")
    y = check_real("max_error_db", max_error_db, gt=0.0)
    n, f = split_order(a)
    base = tf_from_coeffs([1.0 / pc, 1.0], [1.0])
    if f == 0.0:
        return _tf_power(base, n)
    zeros, poles = _charef_singularity(abs(f), pc, hi, y)
    if f > 0:
        zeros, poles = poles, zeros
    num = np.real(np.poly(-zeros)) / np.prod(zeros)
    den = np.real(np.poly(-poles)) / np.prod(poles)  # G(0) = 1
    return _tf_power(base, n) * tf_from_coeffs(num, den) if n else tf_from_coeffs(num, den)


# ---------------------------------------------------------------------------
# private helpers


def _carlson_polys(p: int, q: int, iters: int) -> tuple[FloatArray, FloatArray]:
    """Descending numerator/denominator of Carlson's H ~ u**(p/q) in u."""
    if p >= 0:
        gn = np.r_[1.0, np.zeros(p)]
        gd = np.array([1.0])
    else:
        gn = np.array([1.0])
        gd = np.r_[1.0, np.zeros(-p)]
    hn = np.array([1.0])
    hd = np.array([1.0])
    for _ in range(iters):
        hnq = _ipow(hn, q)
        hdq = _ipow(hd, q)
        t1 = np.polymul(hnq, gd)
        t2 = np.polymul(gn, hdq)
        new_n = np.polymul(hn, np.polyadd((q - 1) * t1, (q + 1) * t2))
        new_d = np.polymul(hd, np.polyadd((q + 1) * t1, (q - 1) * t2))
        scale = new_d[0]
        hn, hd = new_n / scale, new_d / scale
    return _pad_equal(hn, hd)


def _ipow(c: FloatArray, k: int) -> FloatArray:
    out = np.array([1.0])
    for _ in range(k):
        out = np.polymul(out, c)
    return out


def _pad_equal(a: FloatArray, b: FloatArray) -> tuple[FloatArray, FloatArray]:
    m = max(a.size, b.size)
    return np.r_[np.zeros(m - a.size), a], np.r_[np.zeros(m - b.size), b]


def _thiele(x: FloatArray, fx: FloatArray) -> FloatArray:
    """Thiele inverted-difference coefficients a_k = phi_k(x_k)."""
    from .._errors import NumericalError

    m = x.size
    phi = fx.astype(float).copy()
    coef = np.empty(m)
    coef[0] = phi[0]
    for k in range(1, m):
        diff = phi[k:] - phi[k - 1]
        if np.any(diff == 0.0):
            raise NumericalError("singular inverted difference in Matsuda's interpolation")
        phi[k:] = (x[k:] - x[k - 1]) / diff
        coef[k] = phi[k]
    return coef


def _thiele_rational(coef: FloatArray, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Collapse a0 + (u-x0)/(a1 + (u-x1)/(... + (u-x_{m-2})/a_{m-1})) to num/den."""
    m = coef.size
    num = np.array([coef[m - 1]])
    den = np.array([1.0])
    for k in range(m - 2, -1, -1):
        # R_k = a_k + (u - x_k)/R_{k+1} = (a_k num + (u - x_k) den) / num
        new_num = np.polyadd(coef[k] * num, np.polymul([1.0, -x[k]], den))
        num, den = new_num, num
    return _pad_equal(np.trim_zeros(num, "f"), np.trim_zeros(den, "f"))


def _charef_singularity(m: float, p: float, wh: float, y: float) -> tuple[FloatArray, FloatArray]:
    """Zeros and poles (positive corner frequencies) for (1 + s/p)**(-m)."""
    a = 10.0 ** (y / (10.0 * (1.0 - m)))
    b = 10.0 ** (y / (10.0 * m))
    ab = a * b
    p0 = p * math.sqrt(b)
    # singularities up to 10 wh, so the stated error holds on all of [0, wh]
    if p0 >= 10.0 * wh:
        # the first corner is beyond the design range: G = 1 is within y dB
        return np.empty(0), np.empty(0)
    k = max(0, math.ceil(math.log(10.0 * wh / p0) / math.log(ab)))
    poles = p0 * ab ** np.arange(k + 1, dtype=float)
    zeros = a * poles[:k]
    return zeros, poles


def _tf_power(g: control.TransferFunction, n: int) -> control.TransferFunction:
    if n >= 0:
        num = _ipow(np.asarray(g.num[0][0], dtype=float), n)
        return tf_from_coeffs(num, [1.0])
    den = _ipow(np.asarray(g.num[0][0], dtype=float), -n)
    return tf_from_coeffs([1.0], den)
