"""Asymptotic expansion of the Prabhakar function for huge arguments (Book §13.1.1).

Private helper of :mod:`focontrol.special.mittag_leffler`. For |z| -> inf,

    E^gamma_{alpha,beta}(z) = sum_j X_j(z) + A(z),

the inverse Laplace transform of ``s^(alpha gamma - beta) (s^alpha - z)^(-gamma)``
split into the contributions of the singularities s_j = z^(1/alpha)
e^(2 pi i j / alpha) with |arg s_j| < pi and the Hankel integral around the
origin. Expanding the integrand at s_j and at 0 and inverting term by term
(Watson's lemma) gives

    X_j = alpha^(-gamma) e^(s_j) s_j^(gamma - beta) sum_n g_n s_j^(-n) / Gamma(gamma - n),
    A   = (-z)^(-gamma) sum_k (gamma)_k / k! z^(-k) / Gamma(beta - alpha (gamma + k)),

with g_n the Taylor coefficients of (1 + x)^(alpha gamma - beta) H(x)^(-gamma),
H(x) = ((1 + x)^alpha - 1) / (alpha x) (for integer gamma the X_j sum is the
exact residue; for gamma = 1, A is the classical -sum_k z^(-k) / Gamma(beta -
alpha k)). Both series are asymptotic with errors of relative size
exp(-|s_j|) and are used only where |s_j| = |z|^(1/alpha) >= 1e3 and the
algebraic series has converged to 1e-17 within 60 terms, so that a few terms
reach full double precision and the singularities near the cut arg s = +-pi
(whose share is ambiguous by e^(-|s_j|)) do not matter. Everything is combined in logarithms, so
values beyond the double range come out as correctly rounded infinities,
subnormals or zeros, with no intermediate overflow.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import special as sc

from .._typing import ComplexArray, FloatArray
from ._ml_opc import expansion_coeffs

__all__ = [
    "asym_applies",
    "asym_eval",
]

_LOG_S_MIN = math.log(1e3)
_REL = 1e-17  # truncation target of both series
_K_ALG = 60  # terms of the algebraic series
_N_EXP = 30  # terms of the exponential series (non-integer gamma)


def asym_applies(z: ComplexArray, alpha: float) -> np.ndarray:
    """Points where the expansion is tried: |z|^(1/alpha) >= 1e3.

    There the singularities near the cut contribute e^(-|s_j|) |s_j|^c, far
    below the rounding level of the result, and the exponential series
    converges in a few terms; the algebraic one is checked per point.
    """
    with np.errstate(divide="ignore"):
        lz = np.log(np.abs(z))
    return np.asarray(lz / alpha >= _LOG_S_MIN)


def _pow_scaled(x: FloatArray, p: float) -> tuple[FloatArray, np.ndarray]:
    """x^p = mant * 2^n for x > 0 without overflow, to a few ulps (n integer).

    x = m 2^e (frexp); e p is formed exactly (p split into 40 + 13 bits), so
    only the bounded factors m^p and 2^f, |f| <= 1/2, are rounded.
    """
    m, e = np.frexp(x)
    ef = e.astype(np.float64)
    t = 8193.0 * p  # Veltkamp split, 2^13 + 1
    p_hi = t - (t - p)
    p_lo = p - p_hi
    big = ef * p_hi  # exact: <= 40 + 11 bits
    n = np.round(big)
    f = (big - n) + ef * p_lo
    return np.asarray(m**p * np.exp2(f), dtype=np.float64), n.astype(np.int64)


def _algebraic(
    z: ComplexArray, alpha: float, beta: float, gamma: float
) -> tuple[ComplexArray, np.ndarray]:
    """A(z) as (mantissa, binary exponent); mantissa 0 where every coefficient vanishes."""
    nk = max(2, min(_K_ALG, math.floor((beta + 169.0) / alpha - gamma)))
    k = np.arange(nk, dtype=np.float64)
    poch = np.cumprod(np.concatenate([[1.0], (gamma + k[:-1]) / (k[:-1] + 1.0)]))
    coef = poch * sc.rgamma(beta - alpha * (gamma + k))
    nz = np.nonzero(coef)[0]
    if nz.size == 0:
        return np.zeros(z.shape, dtype=np.complex128), np.zeros(z.shape, dtype=np.int64)
    k0 = int(nz[0])
    c = coef[k0:]
    w = 1.0 / z  # |z| > 1 here; subnormal only beyond 4e307 (harmless)
    acc = np.full(z.shape, c[-1], dtype=np.complex128)
    for ck in c[-2::-1]:
        acc = acc * w + ck
    # (-z)^(-gamma) z^(-k0) = |z|^(-gamma-k0) e^(i phase)
    mant, n = _pow_scaled(np.abs(z), -(gamma + k0))
    phase = -gamma * np.angle(-z) - k0 * np.angle(z)
    return np.asarray(mant * np.exp(1j * phase) * acc, dtype=np.complex128), n


def _algebraic_converged(z: ComplexArray, alpha: float, beta: float, gamma: float) -> np.ndarray:
    """True where the last algebraic term is below _REL of the leading one."""
    nk = max(2, min(_K_ALG, math.floor((beta + 169.0) / alpha - gamma)))
    k = np.arange(nk, dtype=np.float64)
    poch = np.cumprod(np.concatenate([[1.0], (gamma + k[:-1]) / (k[:-1] + 1.0)]))
    coef = np.abs(poch * sc.rgamma(beta - alpha * (gamma + k)))
    nz = np.nonzero(coef)[0]
    if nz.size == 0:
        return np.ones(z.shape, dtype=bool)
    k0 = int(nz[0])
    lw = -np.log(np.abs(z))
    with np.errstate(divide="ignore"):
        last = np.log(coef[-3:]) + (np.arange(nk - 3, nk) - k0)[None, :] * lw[:, None]
    return np.asarray(np.all(last < math.log(_REL * coef[k0]), axis=1))


def _exponential_logs(
    z: ComplexArray, alpha: float, beta: float, gamma: float
) -> tuple[FloatArray, ComplexArray, np.ndarray]:
    """X_j = exp(lmag) unit for every root, shape (n, J), and a convergence flag.

    lmag is -inf for absent roots; unit is 1 + 1j where the phase is beyond
    the double range (|s_j| overflows).
    """
    theta = np.angle(z)
    lr = np.log(np.abs(z)) / alpha  # log |s_j|
    kmin = np.ceil(-alpha / 2.0 - theta / (2.0 * math.pi))
    jmax = math.floor(alpha) + 2
    kk = kmin[:, None] + np.arange(jmax)[None, :]
    th = (theta[:, None] + 2.0 * math.pi * kk) / alpha
    valid = np.abs(th) < math.pi
    integer = gamma == round(gamma)
    nterm = round(gamma) if integer else _N_EXP
    g = expansion_coeffs(alpha, beta, gamma, nterm)
    n = np.arange(nterm, dtype=np.float64)
    coef = g * sc.rgamma(gamma - n)
    with np.errstate(over="ignore", invalid="ignore"):
        r = (np.abs(z) ** (1.0 / alpha))[:, None]  # pow: correctly rounded (or inf)
        cs, sn = np.cos(th), np.sin(th)
        re_s = np.where(cs == 0.0, 0.0, r * cs)
        im_s = np.where(sn == 0.0, 0.0, r * sn)
        if alpha == 1.0:  # the one root is z itself: keep its exact phase
            re_s = np.broadcast_to(z.real[:, None], th.shape)
            im_s = np.broadcast_to(z.imag[:, None], th.shape)
        # sum_n coef_n s^(-n): s^(-1) = exp(-lr - i th), |s| >= 1e3
        inv_s = np.exp(-lr[:, None] - 1j * th)
        acc = np.full(th.shape, coef[-1], dtype=np.complex128)
        for cn in coef[-2::-1]:
            acc = acc * inv_s + cn
        lmag = re_s + (gamma - beta) * lr[:, None] - gamma * math.log(alpha) + np.log(np.abs(acc))
        # e^(i Im s_j) apart from the small phases: Im s_j may be far above 2 pi
        unit = np.exp(1j * im_s) * np.exp(1j * ((gamma - beta) * th + np.angle(acc)))
        last = np.abs(coef[-1]) * np.exp(-(nterm - 1) * lr)
    ok = integer | np.all((last[:, None] <= _REL * np.abs(acc)) | ~valid, axis=1)
    lmag = np.where(valid, lmag, -np.inf)
    unit = np.where(valid & np.isfinite(unit), unit, 1.0 + 1j)
    return np.asarray(lmag, dtype=np.float64), np.asarray(unit, dtype=np.complex128), np.asarray(ok)


def _combine(
    mant_a: ComplexArray, n_a: np.ndarray, lmag: FloatArray, unit: ComplexArray
) -> ComplexArray:
    """A + sum_j exp(lmag_j) unit_j without intermediate overflow or underflow.

    A = mant_a 2^n_a; the exponential terms come as log-magnitudes (their
    size e^(Re s_j) is known only to the condition number of the function
    there, |s_j| eps, anyway) and unit directions.
    """
    ln2 = math.log(2.0)
    low = np.iinfo(np.int64).min
    with np.errstate(invalid="ignore", over="ignore", divide="ignore", under="ignore"):
        # beyond +-1500 the term overflows or vanishes whatever its factors
        lre = np.where(lmag > 1500.0, np.inf, np.where(lmag < -1500.0, -np.inf, lmag))
        hi = np.isposinf(lre)
        fin = np.isfinite(lre)
        lf = np.where(fin, lre, 0.0)
        nx = np.floor(lf / ln2)
        mx = np.where(fin, np.exp(lf - nx * ln2) * unit, 0.0)
        nx = nx.astype(np.int64)
        n_all = np.concatenate(
            [np.where(mant_a != 0, n_a, low)[:, None], np.where(fin, nx, low)], axis=1
        )
        top = np.max(n_all, axis=1)
        top = np.where(top == low, 0, top)
        shift_a = np.clip(n_a - top, -2000, 0)
        shift_x = np.clip(nx - top[:, None], -2000, 0)
        pz = mant_a * np.ldexp(1.0, shift_a) + (mx * np.ldexp(1.0, shift_x)).sum(axis=1)
        # an overflowing exponential term: its direction (+inf parts where the
        # phase is indeterminate)
        over = hi.any(axis=1)
        pz = np.where(over, np.where(hi, unit, 0.0).sum(axis=1), pz)
        top = np.clip(np.where(over, 5000, top), -5000, 5000).astype(np.int32)
        out = np.empty(pz.shape, dtype=np.complex128)
        out.real = np.ldexp(pz.real, top)  # assigned, not multiplied: 1j * inf is nan + inf j
        out.imag = np.ldexp(pz.imag, top)
    return out


def asym_eval(
    z: ComplexArray, alpha: float, beta: float, gamma: float
) -> tuple[ComplexArray, np.ndarray]:
    """E^gamma_{alpha,beta}(z) by the expansions, and where they converged.

    ``z`` must satisfy :func:`asym_applies`. Points flagged False are left for
    the contour method (not seen for alpha <= 10).
    """
    if z.size == 0:
        return np.zeros(0, dtype=np.complex128), np.zeros(0, dtype=bool)
    mant_a, n_a = _algebraic(z, alpha, beta, gamma)
    lmag, unit, ok_x = _exponential_logs(z, alpha, beta, gamma)
    ok = ok_x & _algebraic_converged(z, alpha, beta, gamma)
    return _combine(mant_a, n_a, lmag, unit), ok
