"""FIR discretizations of s^alpha: Grünwald–Letnikov, Lubich, sampling-time scaling.

Book §12.2.1 (FIR filter of the GL expansion, ``dfod2``), Book §2.2.2 /
Lubich (1986) for the order-p generating functions, and the paper's
sampling-time-scaling (STS) realization, eqs. (23)–(24) and (33)–(34) with
the corrections of docs/errata.md (P-14, P-15, P-16):
the index of c_j is j (not i), and every power with a zero base is zero,
0^0 included (alpha = 1).

All three keep the last M samples (short memory, Book eq. (2.40); paper
eq. (32)), M = [memory/dt] or N.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..._typing import FloatArray
from ..._validation import check_int, check_real
from ...special.weights import gl_weights, lubich_weights
from ..discrete_filter import DiscreteFilter
from ._base import DiscretizationMethod

__all__ = [
    "GL",
    "STS",
    "Lubich",
    "sts_coefficients",
]

#: number of past samples when neither memory nor N is given
DEFAULT_TAPS = 1000


def _pow_increment(beta: float, m: Any) -> FloatArray:
    """(m+1)^beta - m^beta for integers m >= 0, with 0^beta := 0 (0^0 := 0 too).

    Uses m^beta * expm1(beta * log1p(1/m)) for m >= 1 to avoid cancellation.
    """
    out = np.empty(m.shape, dtype=float)
    zero = m == 0
    out[zero] = 1.0  # 1^beta - 0^beta with 0^beta := 0
    mm = m[~zero].astype(float)
    out[~zero] = mm**beta * np.expm1(beta * np.log1p(1.0 / mm))
    return out


def sts_coefficients(alpha: float, M: int) -> FloatArray:
    """Normalized STS taps c_0..c_M (paper eqs. (23)/(34), corrected).

    For alpha in (0, 1] (derivative) the taps of eq. (34):
    c_j = w_j - w_{j-2} with w_m = (m+1)^(1-alpha) - m^(1-alpha), so that
    c_0 = 1, c_1 = 2^(1-alpha) - 1 and
    c_j = (j+1)^(1-alpha) - j^(1-alpha) - (j-1)^(1-alpha) + (j-2)^(1-alpha).
    For alpha in [-1, 0) (integral of order a = -alpha) the taps of eq. (23):
    d_0 = 1, d_j = (j+1)^a - (j-1)^a = w_j + w_{j-1} with beta = a.
    Zero bases are zero (0^0 := 0).
    """
    j = np.arange(M + 1)
    if alpha > 0:
        w = _pow_increment(1.0 - alpha, j)
        c = w.copy()
        c[2:] -= w[:-2]
        return c
    a = -alpha
    w = _pow_increment(a, j)
    c = w.copy()
    c[1:] += w[:-1]
    return c


def _all_pole(a: float, m: int, dt: float, p: int, name: str) -> DiscreteFilter:
    """Integrator s^-a as T^a / W(z^-1), W the truncated order-a weights (Book ``dfod2``).

    For a > 1 the integer part n = floor(a) is kept exact: W = B_p(z^-1)^n
    times the M + 1 truncated weights of order a - n, with B_p the BDF-p
    polynomial sum_k (1 - z^-1)^k / k (B_1 = 1 - z^-1). The truncated
    weights of an order in (0, 1] have w_0 = 1 > sum_j |w_j|, so all poles
    lie in the unit disc (a pole at z = 1 for each integer order).
    """
    n = math.floor(a)
    f = a - n
    den = lubich_weights(f, m + 1, order=p) if f > 0 else np.ones(1)
    if n:
        bdf = lubich_weights(1.0, p + 1, order=p)
        for _ in range(n):
            den = np.convolve(den, bdf)
    return DiscreteFilter([dt**a], den, dt, method=name)


def sts_gain(alpha: float, dt: float) -> float:
    """Prefactor of eq. (33) / (23): T^-alpha/(2 Gamma(2-alpha)) or T^a/(2 Gamma(1+a))."""
    if alpha > 0:
        return float(dt ** (-alpha) / (2.0 * math.gamma(2.0 - alpha)))
    a = -alpha
    return float(dt**a / (2.0 * math.gamma(1.0 + a)))


@dataclass(frozen=True)
class _FIRMethod(DiscretizationMethod):
    """Common part of the short-memory FIR methods: memory (s) or N taps."""

    memory: float | None = None
    N: int | None = None

    options: ClassVar[tuple[str, ...]] = ("memory", "N")

    def __post_init__(self) -> None:
        if self.memory is not None and self.N is not None:
            raise ValueError("give memory or N, not both")
        if self.memory is not None:
            check_real("memory", self.memory, gt=0.0)
        if self.N is not None:
            check_int("N", self.N, ge=1)

    def validate(self, dt: float) -> None:
        if self.memory is not None and self.memory < dt * (1.0 - 1e-12):
            raise ValueError(
                f"memory must be >= dt (one sampling step, {dt:g} s), got {self.memory:g}"
            )

    def taps(self, dt: float) -> int:
        """Number M of past samples kept (the filter has M + 1 taps)."""
        if self.N is not None:
            return int(self.N)
        if self.memory is not None:
            return max(1, math.floor(self.memory / dt + 1e-9))
        return DEFAULT_TAPS

    def band(self, alpha: float, dt: float) -> tuple[float, float] | None:
        m = self.taps(dt)
        lo, hi = 10.0 / (m * dt), self._high * math.pi / dt
        return (lo, hi) if lo < hi else None

    _high: ClassVar[float] = 0.03


@dataclass(frozen=True)
class GL(_FIRMethod):
    """Grünwald–Letnikov FIR filter T^-alpha sum_{j<=M} w_j z^-j (Book §12.2.1).

    Parameters
    ----------
    memory : float, optional
        Memory length L in seconds (M = [L/dt] past samples, L >= dt).
    N : int, optional
        Number M of past samples instead of ``memory`` (default 1000).

    Notes
    -----
    Any real alpha != 0. alpha > 0: FIR of the GL weights. alpha < 0: the
    book's ``dfod2`` all-pole form T^|alpha| / sum_j w_j^(|alpha|) z^-j
    (truncating the fast-decaying derivative weights is far more accurate
    than truncating the integral weights); integer parts of |alpha| > 1 are
    exact factors 1/(1 - z^-1).
    First order in dt; the truncated filter has DC gain
    T^-alpha sum_j w_j != 0 (short-memory plateau below ~1/L rad/s).
    """

    name: ClassVar[str] = "gl"

    @property
    def order(self) -> int:
        return 1

    _high: ClassVar[float] = 0.03

    def _discretize(self, alpha: float, dt: float) -> DiscreteFilter:
        m = self.taps(dt)
        if alpha > 0:
            b = gl_weights(alpha, m + 1) * dt ** (-alpha)
            return DiscreteFilter(b, [1.0], dt, method=self.name)
        return _all_pole(-alpha, m, dt, 1, self.name)


@dataclass(frozen=True)
class Lubich(_FIRMethod):
    """Lubich order-p FIR filter of ((sum_k (1-z^-1)^k/k)/T)^alpha.

    Parameters
    ----------
    memory : float, optional
        Memory length in seconds.
    N : int, optional
        Number of past samples (default 1000).
    p : int, default 2
        Order of the generating function, 1..6 (p = 1 is "gl").

    Notes
    -----
    Order p in dt for signals that vanish to order p at t = 0 (no starting
    weights); any real alpha != 0; integrators in the all-pole form as
    for "gl".
    """

    p: int = 2

    name: ClassVar[str] = "lubich"
    options: ClassVar[tuple[str, ...]] = ("memory", "N", "p")

    def __post_init__(self) -> None:
        super().__post_init__()
        check_int("order", self.p, ge=1, le=6)

    @property
    def order(self) -> int:
        return int(self.p)

    _high: ClassVar[float] = 0.1

    def _discretize(self, alpha: float, dt: float) -> DiscreteFilter:
        m = self.taps(dt)
        if alpha > 0:
            b = lubich_weights(alpha, m + 1, order=self.p) * dt ** (-alpha)
            return DiscreteFilter(b, [1.0], dt, method=self.name)
        return _all_pole(-alpha, m, dt, self.p, self.name)


@dataclass(frozen=True)
class STS(_FIRMethod):
    """The paper's sampling-time-scaling FIR of D^alpha / I^alpha, eqs. (23)-(34).

    Parameters
    ----------
    memory : float, optional
        Memory length L in seconds: M = [L/T] past samples (eq. (33)).
    N : int, optional
        Number of past samples instead of ``memory`` (default 1000).

    Notes
    -----
    alpha in (0, 1]: eq. (33)-(34), the backward difference of the
    trapezoidal order-(1-alpha) integral with scaled sampling times; equal to
    (1 - z^-2)/(2T) times trapezoidal order-(1-alpha) integration weights; at
    alpha = 1 the central difference (1 - z^-2)/(2T) (0^0 := 0). alpha in
    (-1, 0): eq. (23), the trapezoidal rule with scaled sampling times of the
    order -alpha integral, an FIR whose truncated weights decay only like
    j^(-alpha-1): usable for -alpha <= 0.5 (no band is promised above).
    First order in dt for the derivative; zero gain at Nyquist and about
    twice the phase lag of GL above omega T ~ 0.3.
    """

    name: ClassVar[str] = "sts"
    alpha_range: ClassVar[tuple[float, float, bool, bool]] = (-1.0, 1.0, False, True)

    @property
    def order(self) -> int:
        return 1

    _high: ClassVar[float] = 0.02

    def band(self, alpha: float, dt: float) -> tuple[float, float] | None:
        if alpha < -0.5:
            # the truncated integration weights decay like j^(a-1): no usable band
            return None
        m = self.taps(dt)
        lo, hi = (10.0 if alpha > 0 else 60.0) / (m * dt), self._high * math.pi / dt
        return (lo, hi) if lo < hi else None

    def _discretize(self, alpha: float, dt: float) -> DiscreteFilter:
        m = self.taps(dt)
        b = sts_coefficients(alpha, m) * sts_gain(alpha, dt)
        return DiscreteFilter(b, [1.0], dt, method=self.name)
