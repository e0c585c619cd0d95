"""Impulse- and step-response-invariant IIR fits of s^alpha (Book §12.2.3, Table 12.1).

The book gives only the calling syntax of ``irid_fod``, ``srid_fod`` and
``irid_folpf``; the algorithms follow the published algorithms (the public 2009
MATLAB versions, re-derived, no code copied):

* irid: the first L = 200 samples of T h(nT), h(t) = t^(rho-1)/Gamma(rho)
  the impulse response of s^-rho (rho = |alpha| < 1), with the singular
  sample replaced by h_0 = (7T/8)^rho, fitted by Prony's method N/N; the
  result is the fit for alpha < 0 and its reciprocal for alpha > 0.
* srid: the step response (nT)^rho/Gamma(rho+1), n = 0..L-1, fitted by
  Steiglitz–McBride with a unit-step input (100 iterations, started from
  Prony's all-pole fit); alpha in (-1, 0).
* irid_folpf: (tau s + 1)^-alpha, L = 4 tau/T samples of
  T tau^-alpha t^(alpha-1) exp(-t/tau)/Gamma(alpha), Prony N/N.

Errata used (docs/errata.md E12.8): the book's printed Example 5
numerators are the correct ones times sqrt(T); the printed, rounded srid
G2(z) is unstable while the full-precision fit is not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import scipy.linalg as sla

from ..._errors import NumericalError
from ..._typing import FloatArray
from ..._validation import check_int, check_real
from ..discrete_filter import DiscreteFilter
from ._base import DiscretizationMethod

__all__ = [
    "IRID",
    "SRID",
    "irid_folpf",
    "prony",
    "stmcb",
]


def prony(h: FloatArray, nb: int, na: int) -> tuple[FloatArray, FloatArray]:
    """Prony's method: b (nb+1), monic a (na+1) matching the impulse response h.

    The denominator solves the linear-prediction equations
    h_n + sum_k a_k h_{n-k} = 0 for n = nb+1..len(h)-1 in least squares; the
    numerator then matches h_0..h_nb exactly (as MATLAB's ``prony``).
    """
    m = h.size
    rows = np.arange(nb + 1, m)
    if na > 0:
        col = h[nb : m - 1] if nb + 1 <= m - 1 else h[:0]
        first_row = h[nb::-1][:na] if nb >= 0 else h[:0]
        first_row = np.concatenate([first_row, np.zeros(na - first_row.size)])
        h2 = sla.toeplitz(col, first_row)
        coef, *_ = sla.lstsq(h2, -h[rows])
        a = np.concatenate([[1.0], coef])
    else:
        a = np.array([1.0])
    b = np.convolve(a, h)[: nb + 1]
    return b, a


def _convmtx(v: FloatArray, ncol: int) -> FloatArray:
    """len(v) x ncol matrix whose column k is v delayed by k samples."""
    first_row = np.zeros(ncol)
    first_row[0] = v[0]
    out: FloatArray = sla.toeplitz(v, first_row)
    return out


def stmcb(
    y: FloatArray, u: FloatArray, nb: int, na: int, niter: int, a0: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Steiglitz–McBride iteration for b/a with y = (b/a) u (as MATLAB ``stmcb``)."""
    import scipy.signal as ssig
    a = a0.copy()
    b = np.zeros(nb + 1)
    for _ in range(niter):
        v = ssig.lfilter([1.0], a, u)
        w = ssig.lfilter([1.0], a, y)
        c1 = _convmtx(v, nb + 1)
        c2 = _convmtx(w, na + 1)[:, 1:]
        mat = np.hstack([-c1, c2])
        coef, *_ = sla.lstsq(mat, -w)
        b = coef[: nb + 1]
        a = np.concatenate([[1.0], coef[nb + 1 :]])
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise NumericalError("Steiglitz-McBride iteration diverged")
    return b, a


def _irid_samples(rho: float, dt: float, length: int) -> FloatArray:
    n = np.arange(1, length, dtype=float)
    h0 = (7.0 * dt / 8.0) ** rho
    return np.concatenate([[h0], dt**rho * n ** (rho - 1.0) / math.gamma(rho)])


@dataclass(frozen=True)
class _InvariantMethod(DiscretizationMethod):
    N: int = 5
    L: int = 200

    options: ClassVar[tuple[str, ...]] = ("N", "L")

    def __post_init__(self) -> None:
        check_int("N", self.N, ge=1)
        check_int("L", self.L, ge=2 * self.N + 2)


@dataclass(frozen=True)
class IRID(_InvariantMethod):
    """Impulse-response-invariant N/N fit of s^alpha (``irid_fod``, Table 12.1).

    Parameters
    ----------
    N : int, default 5
        Numerator and denominator order, N >= 1.
    L : int, default 200
        Number of impulse-response samples fitted (>= 2N + 2).

    Notes
    -----
    |alpha| < 1, alpha != 0. Prony fit of the integrator s^-|alpha|;
    differentiators are the reciprocal, so their poles are the integrator
    fit's zeros (stability is checked by the caller and reported).
    Within 1 dB / 5 deg of (j w)^alpha for
    max(0.16/N^2, 2/(pi L)) < w/w_Nyquist < 0.05.
    """

    name: ClassVar[str] = "irid"
    alpha_range: ClassVar[tuple[float, float, bool, bool]] = (-1.0, 1.0, False, False)

    def _discretize(self, alpha: float, dt: float) -> DiscreteFilter:
        rho = abs(alpha)
        h = _irid_samples(rho, dt, self.L)
        b, a = prony(h, self.N, self.N)
        if alpha < 0:
            return DiscreteFilter(b, a, dt, method=self.name)
        return DiscreteFilter(a, b, dt, method=self.name)

    def band(self, alpha: float, dt: float) -> tuple[float, float] | None:
        wn = math.pi / dt
        lo = max(0.16 / self.N**2, 2.0 / (math.pi * self.L)) * wn
        hi = 0.05 * wn
        return (lo, hi) if lo < hi else None


@dataclass(frozen=True)
class SRID(_InvariantMethod):
    """Step-response-invariant N/N fit of s^alpha (``srid_fod``, Table 12.1).

    Parameters
    ----------
    N : int, default 5
        Numerator and denominator order, N >= 1.
    L : int, default 200
        Number of step-response samples fitted (>= 2N + 2).

    Notes
    -----
    alpha in (-1, 0) (integrators, as the published ``srid_fod``).
    Steiglitz–McBride fit; the fit may be non-minimum-phase (Book Example 5
    has a zero near z = -4.7e4), which is harmless for an integrator.
    Within 1 dB / 5 deg for max(0.007/N, 2/(pi L)) < w/w_Nyquist < 0.04.
    """

    name: ClassVar[str] = "srid"
    alpha_range: ClassVar[tuple[float, float, bool, bool]] = (-1.0, 0.0, False, False)

    def _discretize(self, alpha: float, dt: float) -> DiscreteFilter:
        rho = -alpha
        t = np.arange(self.L, dtype=float) * dt
        y = t**rho / math.gamma(rho + 1.0)
        _, a0 = prony(y, 0, self.N)
        b, a = stmcb(y, np.ones(self.L), self.N, self.N, 100, a0)
        return DiscreteFilter(b, a, dt, method=self.name)

    def band(self, alpha: float, dt: float) -> tuple[float, float] | None:
        wn = math.pi / dt
        lo = max(0.007 / self.N, 2.0 / (math.pi * self.L)) * wn
        hi = 0.04 * wn
        return (lo, hi) if lo < hi else None


def irid_folpf(tau: float, alpha: float, dt: float, N: int = 4) -> DiscreteFilter:
    """Impulse-invariant IIR fit of (tau s + 1)^-alpha (``irid_folpf``).

    Parameters
    ----------
    tau : float
        Time constant in seconds, tau > 0.
    alpha : float
        Order, 0 < alpha < 1.
    dt : float
        Sampling period in seconds, dt > 0.
    N : int, default 4
        Numerator and denominator order, N >= 1.

    Returns
    -------
    DiscreteFilter
        N/N IIR filter.

    Raises
    ------
    ValueError
        If an argument is out of range or 4 tau/dt < 2N + 2 samples.

    Notes
    -----
    Prony fit of L = round(4 tau/dt) samples of T h(nT),
    h(t) = tau^-alpha t^(alpha-1) exp(-t/tau)/Gamma(alpha), with
    h_0 = (7T/8)^alpha (tau + 7T/8)^-alpha. Cost O(L N^2). Reproduces
    Book Example 6 to the printed 4 digits.

    References
    ----------
    Book §12.3.2, Table 12.1, Example 6; docs/errata.md E12.8.

    Examples
    --------
    >>> G = irid_folpf(1.5, 0.4, 0.1, 4)
    >>> round(float(2 ** -0.4 * G.b[0]), 4)
    0.2377
    """
    t_c = check_real("tau", tau, gt=0.0)
    al = check_real("alpha", alpha, gt=0.0, lt=1.0)
    d = check_real("dt", dt, gt=0.0)
    n = check_int("N", N, ge=1)
    length = round(4.0 * t_c / d)
    if length < 2 * n + 2:
        raise ValueError(
            f"tau must be >= (2N+2) dt/4 = {(2 * n + 2) * d / 4:g} s for an N = {n} fit, "
            f"got {t_c:g}"
        )
    k = np.arange(1, length, dtype=float)
    h0 = (7.0 * d / 8.0) ** al * (t_c + 7.0 * d / 8.0) ** (-al)
    hk = d * t_c ** (-al) * (k * d) ** (al - 1.0) * np.exp(-k * d / t_c) / math.gamma(al)
    b, a = prony(np.concatenate([[h0], hk]), n, n)
    return DiscreteFilter(b, a, d, method="irid-folpf")
