"""Lubich's starting weights for the fractional BDF convolution quadratures.

Private helper of :mod:`focontrol.calculus.fderiv` (Book §2.2.2, eqs.
(2.33)–(2.36) generalized to Lubich's order-p formulas). The convolution
quadrature ``h^-alpha sum_k w_{n-k} y_k`` of order p is exact to O(h^p) only
for functions that vanish to order p - 1 at t = 0; adding starting terms
``h^-alpha sum_{j=0}^{s} S_{n,j} y_j`` chosen so that the formula is exact for
a small set of basis functions (1, t, ..., t^(p-2) and optional non-integer
powers t^nu) restores order p for functions of the form
``sum c_i t^(e_i) + O(t^(p-1))`` (C. Lubich, SIAM J. Math. Anal. 17 (1986),
Theorem 2.4 and §4).

Everything here works in units of h (t = k h, the node k): the system matrix
``V[i, j] = phi_i(j)`` is independent of n, so one small solve of ``V^T g =
y[:s+1]`` gives the coefficients of the interpolant of the first samples, and
the correction at t_n is ``sum_i g_i R[i, n]`` with the residuals ``R[i, n] =
D^alpha phi_i(n) - sum_k w_{n-k} phi_i(k)`` of the plain formula on each basis
function.

Integer powers use the binomial basis ``phi_q(t) = binom(t + q, q)`` (a
polynomial of degree q): its convolution with the weights is the coefficient
sequence of ``(1 - z)^(alpha - q - 1) Q_p(z)^alpha`` (no FFT error, every
sample computed to a few ulps), and V is the symmetric Pascal matrix
(determinant 1, exact integer inverse). The residual itself is a difference of
two numbers of size n^(q - alpha); its rounding error, about eps * n^q *
n^(-alpha) per unit coefficient, is harmless for smooth data (whose
coefficient g_q is O(h^q)) but is amplified for rough or noisy first samples.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.special as sps

from ..special.convolution import causal_convolve
from ..special.weights import _bdf_factor_power, gl_weights

__all__: list[str] = []


def _binomial_poly(q: int) -> Any:
    """Ascending power coefficients of binom(t + q, q) = prod_{r=1}^q (t + r) / q!."""
    c = np.polynomial.polynomial.polyfromroots([-float(r) for r in range(1, q + 1)])
    return np.asarray(c, dtype=np.float64) / math.factorial(q)


def _power_derivative_coefficient(e: float, alpha: float) -> float:
    """Gamma(e + 1) / Gamma(e + 1 - alpha): D^alpha t^e = this * t^(e - alpha)."""
    return float(sps.gamma(e + 1.0) * sps.rgamma(e + 1.0 - alpha))


def n_integer(order: int, exponents: Any) -> int:
    """Number of integer powers in the basis: 0..order-2, and the constant for
    order 1 with exponents (every t^nu vanishes at t_0, so without the constant
    the first sample carries no information and the system is singular; the
    constant belongs to Lubich's exponent set {q <= p - 1} anyway)."""
    return max(order - 1, 1 if len(exponents) else 0)


def basis_size(order: int, exponents: Any) -> int:
    """Number of basis functions: the integer powers plus the exponents."""
    return n_integer(order, exponents) + len(exponents)


def starting_system(
    alpha: float, order: int, n: int, exponents: Any, weights: Any, size: int
) -> tuple[Any, Any]:
    """The matrix V (size, size) and the residuals R (size, n) of the plain formula.

    ``weights`` are the first n Lubich weights of (alpha, order); only the first
    ``size`` basis functions are used (integers first, then ``exponents``).
    """
    n_int = min(n_integer(order, exponents), size)
    exps = [float(e) for e in exponents][: size - n_int]
    nodes = np.arange(size, dtype=np.float64)
    kk = np.arange(n, dtype=np.float64)
    V = np.zeros((size, size), dtype=np.float64)
    R = np.zeros((size, n), dtype=np.float64)
    exact0 = np.zeros(size, dtype=np.float64)
    phi0 = np.zeros(size, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        npow = kk ** (-alpha)  # n^(-alpha); inf at n = 0 when alpha > 0
    if n_int:
        tail = _bdf_factor_power(alpha, n, order)
        G = np.stack([gl_weights(alpha - q - 1.0, n) for q in range(n_int)])
        conv = causal_convolve(tail, G, n)
        for q in range(n_int):
            a = _binomial_poly(q)
            V[q] = np.polynomial.polynomial.polyval(nodes, a)
            g = np.array([_power_derivative_coefficient(i, alpha) for i in range(q + 1)])
            b = a * g  # D^alpha phi_q(t) = sum_i b_i t^(i - alpha)
            exact = np.polynomial.polynomial.polyval(kk, b)
            with np.errstate(invalid="ignore"):
                R[q, 1:] = exact[1:] * npow[1:] - conv[q, 1:]
                size_q = np.polynomial.polynomial.polyval(kk, np.abs(b))[1:] * npow[1:]
            _drop_noise(R[q, 1:], size_q + np.abs(conv[q, 1:]))
            exact0[q] = _value_at_zero(b, alpha)
            phi0[q] = 1.0
    for i, e in enumerate(exps):
        row = n_int + i
        V[row] = nodes**e
        g_e = _power_derivative_coefficient(e, alpha)
        conv_e = causal_convolve(weights, kk**e, n)
        with np.errstate(divide="ignore", invalid="ignore"):
            exact = g_e * kk ** (e - alpha)
        R[row, 1:] = exact[1:] - conv_e[1:]
        _drop_noise(R[row, 1:], np.abs(exact[1:]) + np.abs(conv_e[1:]))
        exact0[row] = _value_at_zero(np.array([g_e]), alpha - e)
        phi0[row] = 0.0  # exponents are > 0
    # t_0: the correction is applied only where every exact value is finite.
    if n and np.all(np.isfinite(exact0)):
        R[:, 0] = exact0 - weights[0] * phi0
    return V, R


def _drop_noise(r: Any, size: Any) -> None:
    """Zero the residuals that are below their own rounding level (in place).

    The residual is a difference of two numbers of magnitude ``size``. Once
    the true residual (which decays like n^(-alpha-1) while ``size`` grows like
    n^(q-alpha)) falls below the rounding level of that difference, taken as
    ``4096 eps size`` (the blockwise FFT sums carry about sqrt(block) eps),
    the computed value is noise; keeping it would multiply the rounding noise
    of the first samples (the coefficient g_q is then eps-sized, not O(h^q))
    by a huge number. Zero is the better value there: the error left is below
    1e-12 of that basis function's own contribution.
    """
    r[np.abs(r) <= 4096.0 * np.finfo(np.float64).eps * size] = 0.0


def _value_at_zero(b: Any, alpha: float) -> float:
    """Value at t = 0 of sum_i b_i t^(i - alpha) (inf where a negative power survives)."""
    total = 0.0
    for i, bi in enumerate(b):
        if bi == 0.0:
            continue
        e = i - alpha
        if e > 0:
            continue
        if e == 0:
            total += float(bi)
        else:
            return math.inf
    return total
