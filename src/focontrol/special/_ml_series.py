"""Power series of the Prabhakar function for small arguments (Book §13.1.1).

Evaluates eq. (13.5), ``E^gamma_{alpha,beta}(z) = sum_k (gamma)_k z^k /
(k! Gamma(alpha k + beta))``, by Horner's rule on all points at once, together
with a bound on its rounding error, so that the caller can keep the series
only where it is accurate (little cancellation) and send the other points to
the Laplace-transform inversion.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import special as sc

from .._typing import ComplexArray, FloatArray

__all__ = [
    "series_coefficients",
    "series_eval",
]

_EPS = float(np.finfo(np.float64).eps)


def series_coefficients(alpha: float, beta: float, gamma: float, radius: float) -> FloatArray:
    """Coefficients c_k = (gamma)_k / (k! Gamma(alpha k + beta)) of the series.

    The list stops once ``|c_k| radius^k`` is below 1e-18 of the largest
    term bound seen so far and the bounds decrease, so that the tail left off
    is negligible for every ``|z| <= radius``.
    """
    out: list[float] = []
    poch = 1.0  # (gamma)_k / k!
    peak = 0.0
    prev = np.inf
    k = 0
    while True:
        ck = poch * float(sc.rgamma(alpha * k + beta))
        if ck == 0.0 and k > 0 and alpha * k + beta > 171.0:
            break  # 1/Gamma underflows here and for every later term (huge alpha)
        out.append(ck)
        log_rk = k * math.log(radius) if radius > 0.0 else -math.inf
        bound = abs(ck) * math.exp(log_rk) if log_rk < 700.0 else math.inf
        peak = max(peak, bound)
        # a zero of 1/Gamma (alpha k + beta a non-positive integer) is no sign of
        # convergence: only a small non-zero term below its predecessor is
        if (
            ck != 0.0
            and k > 2
            and bound < 1e-18 * peak
            and bound <= prev
            and math.log(poch) + log_rk < 690.0
        ):
            break
        prev = bound if ck != 0.0 else prev
        poch *= (gamma + k) / (k + 1.0)
        k += 1
        if k > 5000:  # pragma: no cover - radius is always small
            break
    return np.asarray(out, dtype=np.float64)


def series_eval(z: ComplexArray, coeffs: FloatArray) -> tuple[ComplexArray, FloatArray]:
    """Sum the series at the points z (Horner) and bound its rounding error.

    Returns
    -------
    value : numpy.ndarray of complex
        sum_k c_k z^k.
    err : numpy.ndarray of float
        An estimate of the rounding error, ``4 eps sum_k |c_k z^k|`` (the
        worst-case Horner bound grows with the number of terms, but the
        observed error stays at a few eps times the sum of moduli).
    """
    acc = np.full(z.shape, coeffs[-1], dtype=np.complex128)
    az = np.abs(z)
    absacc = np.full(z.shape, abs(coeffs[-1]), dtype=np.float64)
    for c in coeffs[-2::-1]:
        acc = acc * z + c
        absacc = absacc * az + abs(c)
    err = 4.0 * _EPS * absacc
    return acc, err
