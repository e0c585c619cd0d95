"""Oustaloup recursive approximations of s**alpha (Book §12.1.2-§12.1.3).

The generalized Oustaloup filter (Book eqs. (12.2)-(12.3)) and the modified
("refined") filter of Xue, Zhao and Chen (Book eqs. (12.4)-(12.5) with the
product range corrected to k = 1..N, docs/errata.md E12.1). Both return
continuous ``control.TransferFunction`` objects. Band checks, order
splitting and transfer-function construction come from the private
``focontrol.approx._tf``, shared with the other continuous approximations;
the zero/pole formula at the bottom is shared with the discrete Oustaloup
methods.
"""

from __future__ import annotations

import math

import control
import numpy as np

from .._typing import FloatArray
from .._validation import check_int, check_real
from ._tf import check_band, monomial, split_order, tf_from_coeffs, tf_from_zpk, times_monomial

__all__ = [
    "oustaloup",
    "oustaloup_refined",
]


def oustaloup(
    alpha: float, wb: float = 1e-3, wh: float = 1e3, N: int = 5
) -> control.TransferFunction:
    """Oustaloup recursive approximation of s**alpha.

    Parameters
    ----------
    alpha : float
        Order; negative gives an integrator. Orders with ``|alpha| > 1`` are
        split as ``s**n * s**f`` with ``n = trunc(alpha)`` realized exactly and
        only ``f`` approximated; integer orders are returned exactly.
    wb, wh : float
        Band edges in rad/s, ``0 < wb < wh``.
    N : int, default 5
        Number of zero/pole pairs, ``N >= 1`` (odd or even).

    Returns
    -------
    G : control.TransferFunction
        Continuous, stable and minimum-phase (all zeros and poles real and
        negative). For ``|alpha| <= 1`` it is biproper of degree N with
        ``G(0) = wb**alpha``, ``G(inf) = wh**alpha`` and
        ``|G(j*sqrt(wb*wh))| = (wb*wh)**(alpha/2)`` exactly.

    Raises
    ------
    ValueError
        If ``wb <= 0``, ``wb >= wh`` or ``N < 1``.
    TypeError
        If ``alpha``, ``wb`` or ``wh`` is not real, or ``N`` is not an integer.

    Notes
    -----
    Zeros ``-wb*wu**((2k-1-f)/N)`` and poles ``-wb*wu**((2k-1+f)/N)``,
    ``k = 1..N``, ``wu = sqrt(wh/wb)``, gain ``wh**f``.

    Error against (j omega)**alpha (measured on a dense grid, for every
    fractional part ``0 < |f| < 1``; it is symmetric in the sign of f):

    * inner band ``[10 wb, wh/10]`` with at least one pair per decade
      (``N >= log10(wh/wb)``): magnitude <= 0.25 dB, phase <= 6 deg;
      with 1.5 pairs per decade: <= 0.05 dB and <= 6 deg (the phase error
      there is the edge roll-off, about ``|f| * 5.7`` deg at 10 wb);
    * defaults (``wb=1e-3, wh=1e3, N=5``, 0.83 pairs per decade), inner band:
      0.49 dB / 4.7 deg for ``|f| = 0.5``, 0.49 dB / 5.7 deg for every f;
    * whole band ``[wb, wh]``: the phase falls to about half its ideal value
      at the edges (error up to ``50 |f|`` deg; 2.9 dB, 44 deg over all f).

    Away from the edges the ripple decays geometrically with the number of
    pairs per decade (about a factor 10 in dB per extra 0.5 pair per
    decade). Cost O(N) to build; evaluating the returned polynomials is O(N) per
    frequency. For large N prefer a zpk or state-space realization of the
    returned model to avoid coefficient growth.

    References
    ----------
    Book §12.1.2, eqs. (12.2)-(12.3) and the listing ``ousta_fod``.

    Examples
    --------
    >>> import focontrol as foc
    >>> G = foc.oustaloup(0.5, 1e-2, 1e2, N=4)
    >>> round(float(abs(G(1j))), 12)  # |G(j sqrt(wb wh))| = 1
    1.0
    """
    a = check_real("alpha", alpha)
    lo, hi = check_band(wb, wh)
    n_pairs = check_int("N", N, ge=1)
    n, f = split_order(a)
    if f == 0.0:
        return monomial(n)
    z, p, k = _oustaloup_zpk(f, lo, hi, n_pairs)
    return times_monomial(tf_from_zpk(z, p, k), n)


def oustaloup_refined(
    alpha: float,
    wb: float = 1e-3,
    wh: float = 1e3,
    N: int = 5,
    b: float = 10.0,
    d: float = 9.0,
) -> control.TransferFunction:
    """Modified (refined) Oustaloup approximation of s**alpha.

    Parameters
    ----------
    alpha : float
        Order, ``0 < alpha < 1`` (the filter is unstable outside; split
        other orders as ``s**n * s**f`` yourself or use
        :func:`focontrol.approximate`).
    wb, wh : float
        Band edges in rad/s, ``0 < wb < wh``.
    N : int, default 5
        Number of zero/pole pairs of the Oustaloup part, ``N >= 1``.
    b, d : float, default 10 and 9
        Weights of the second-order correction factor (the book recommends
        ``b = 10, d = 9``), both > 0.

    Returns
    -------
    G : control.TransferFunction
        Continuous, proper, of degree N + 2, stable; minimum phase apart
        from a zero at s = 0 (so ``G(0) = 0`` as for s**alpha).

    Raises
    ------
    ValueError
        If alpha is not in (0, 1), ``wb <= 0``, ``wb >= wh``, ``N < 1``,
        ``b <= 0`` or ``d <= 0``.

    Notes
    -----
    ``G(s) = (d wh / b)**alpha * (d s**2 + b wh s) /
    (d (1 - alpha) s**2 + b wh s + d alpha) * prod_k (s + w'_k)/(s + w_k)``
    with the zeros and poles of :func:`oustaloup` but without its gain
    (``k = 1..N``, the book's printed ``k = -N..N`` is a misprint). The
    high-frequency gain is ``(d wh / b)**alpha / (1 - alpha)``.

    Error against (j omega)**alpha (measured on a dense grid over every
    alpha in (0, 1)): with the defaults, <= 1.21 dB and 6.4 deg over the
    *whole* band ``[wb, wh]`` (Oustaloup: 2.9 dB, 44 deg) and <= 1.04 dB,
    3.3 deg over ``[10 wb, wh/10]``; with at least one pair per decade,
    <= 1.25 dB and 5.6 deg over ``[wb, wh]`` and 1.6 deg inside. For
    alpha = 0.5, N = 4 on [1e-3, 1e3]: 1.48 dB / 8.0 deg against
    Oustaloup's 1.01 dB / 25.8 deg (recomputed). Its advantage is the
    phase near the band edges; the magnitude error does not shrink with N
    (about 1 dB, from the second-order factor). Cost O(N).

    References
    ----------
    Book §12.1.3, eqs. (12.4)-(12.5) and the listing ``new_fod``; errata:
    docs/errata.md E12.1 (product over k = 1..N); Book §12.1.3.

    Examples
    --------
    >>> import focontrol as foc
    >>> G = foc.oustaloup_refined(0.5, 1e-3, 1e3, N=4)
    >>> len(G.poles())
    6
    """
    a = check_real("alpha", alpha)
    if not 0.0 < a < 1.0:
        raise ValueError(f"alpha must be in (0, 1) for the refined Oustaloup filter, got {a:g}")
    lo, hi = check_band(wb, wh)
    n_pairs = check_int("N", N, ge=1)
    bw = check_real("b", b, gt=0.0)
    dw = check_real("d", d, gt=0.0)
    z, p, _ = _oustaloup_zpk(a, lo, hi, n_pairs)
    gain = (dw * hi / bw) ** a
    num = gain * np.polymul(np.poly(z).real, [dw, bw * hi, 0.0])
    den = np.polymul(np.poly(p).real, [dw * (1.0 - a), bw * hi, dw * a])
    return tf_from_coeffs(num, den)


# ---------------------------------------------------------------------------
# private helpers (the zero/pole formula is shared with the discrete Oustaloup methods)


def _oustaloup_zpk(f: float, wb: float, wh: float, n: int) -> tuple[FloatArray, FloatArray, float]:
    k = np.arange(1, n + 1, dtype=float)
    wu = math.sqrt(wh / wb)
    zeros = -wb * wu ** ((2.0 * k - 1.0 - f) / n)
    poles = -wb * wu ** ((2.0 * k - 1.0 + f) / n)
    return zeros, poles, wh**f
