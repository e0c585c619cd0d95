"""High-precision references for the fderiv tests (mpmath, computed here).

Closed forms of Book §2.1 and §13.1.4: D^alpha t^nu = Gamma(nu+1) /
Gamma(nu+1-alpha) t^(nu-alpha); the RL derivative of e^t is t^-alpha
E_{1,1-alpha}(t) and its Caputo derivative t^(m-alpha) E_{1,m+1-alpha}(t)
(m = ceil(alpha)); the RL derivative of sin t is t^(1-alpha)/Gamma(2-alpha)
1F2(1; (2-alpha)/2, (3-alpha)/2; -t^2/4).
"""

from __future__ import annotations

import math
from functools import cache

import mpmath as mp

__all__ = [
    "mittag_leffler_mp",
    "ref_exp",
    "ref_power",
    "ref_power_exp",
    "ref_sin",
    "ref_sqrt_exp",
]

_DPS = 40


def mittag_leffler_mp(a: float, b: float, z: float) -> mp.mpf:
    """E_{a,b}(z) by its power series at 40 digits (|z| <= 2 here)."""
    with mp.workdps(_DPS):
        return mp.nsum(lambda k: mp.mpf(z) ** k * mp.rgamma(a * k + b), [0, mp.inf])


def _m(alpha: float, kind: str) -> int:
    return math.ceil(alpha) if (kind == "caputo" and alpha > 0) else 0


@cache
def ref_exp(alpha: float, t: float, kind: str = "rl") -> float:
    """D^alpha e^t: t^(m-alpha) E_{1, m+1-alpha}(t) (m = 0 for RL)."""
    m = _m(alpha, kind)
    with mp.workdps(_DPS):
        tt = mp.mpf(t)
        return float(tt ** (m - alpha) * mittag_leffler_mp(1.0, m + 1 - alpha, t))


@cache
def ref_sin(alpha: float, t: float, kind: str = "rl") -> float:
    """D^alpha sin t through 1F2; Caputo subtracts the t^(1-alpha) term when m >= 2."""
    with mp.workdps(_DPS):
        tt = mp.mpf(t)
        a = mp.mpf(alpha)
        rl = tt ** (1 - a) * mp.rgamma(2 - a) * mp.hyp1f2(1, (2 - a) / 2, (3 - a) / 2, -(tt**2) / 4)
        if _m(alpha, kind) >= 2:  # sin(0) = 0, sin'(0) = 1 (Book eq. (2.12))
            rl -= tt ** (1 - a) * mp.rgamma(2 - a)
        return float(rl)


@cache
def ref_power(nu: float, alpha: float, t: float, kind: str = "rl") -> float:
    """D^alpha t^nu = Gamma(nu+1)/Gamma(nu+1-alpha) t^(nu-alpha) (Caputo: 0 for integer nu < m)."""
    if float(nu).is_integer() and nu < _m(alpha, kind):
        return 0.0
    with mp.workdps(_DPS):
        return float(mp.gamma(nu + 1) * mp.rgamma(nu + 1 - alpha) * mp.mpf(t) ** (nu - alpha))


@cache
def ref_power_exp(nu: float, alpha: float, t: float) -> float:
    """RL D^alpha (t^nu e^t) = sum_k Gamma(k+nu+1)/(k! Gamma(k+nu+1-alpha)) t^(k+nu-alpha)."""
    with mp.workdps(_DPS):
        tt = mp.mpf(t)
        return float(
            mp.nsum(
                lambda k: (
                    mp.gamma(k + nu + 1)
                    * mp.rgamma(k + 1)
                    * mp.rgamma(k + nu + 1 - alpha)
                    * tt ** (k + nu - alpha)
                ),
                [0, mp.inf],
            )
        )


def ref_sqrt_exp(alpha: float, t: float) -> float:
    """RL D^alpha (t^0.5 e^t)."""
    return ref_power_exp(0.5, alpha, t)
