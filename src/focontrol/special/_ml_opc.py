"""Optimal parabolic contour (OPC) inversion for Mittag-Leffler functions.

Private engine of :mod:`focontrol.special.mittag_leffler` (Book §13.1.1).
E^gamma_{alpha,beta}(lam) is the inverse Laplace transform at t = 1 of

    F(s) = s^(alpha*gamma - beta) / (s^alpha - lam)^gamma
         = s^(-beta) (1 - lam s^(-alpha))^(-gamma),

integrated by the trapezoidal rule on the parabola s(u) = mu (1 + i u)^2,
with the parameters (mu, h, N) that Garrappa (SIAM J. Numer. Anal. 53 (2015)
1350-1369) derives for the region between two consecutive singularities; the
singularities s_j (the roots of s^alpha = lam on the principal sheet) to the
right of the contour are added separately:

* gamma integer: residues of the poles of order gamma (closed form, a
  polynomial in s_j times exp(s_j) s_j^(1 - beta));
* gamma not integer: the s_j are branch points. Their cut is moved onto the
  arc of the parabola through s_j that runs from s_j to infinity, and the
  contribution of each cut is an integral along that arc (double-exponential
  quadrature); for gamma > 1 the arc integrals come from gamma - floor(gamma)
  by the three-term recurrence in gamma.

gamma > 1 next to the cut: Garrappa's bounds admit no contour to the right of
a singularity of strength gamma > 1 with small phi (the right-unbounded design
fails for p >= 2 at 1e-15), and the region to its left shrinks to nothing as
the root approaches the negative real axis (the rays arg lam = +-alpha pi).
Roots with phi <= 0.5 are kept inside the contour instead; in the variable u
of s = mu (1 + iu)^2 they sit at Im u = 1 - sqrt(phi/mu), beside the image
Im u = 1 of the cut (near the cut e^s is about e^(-|s_j|) there, which damps
them). The contour is designed for the remaining singularities (the origin
alone for alpha <= 1), and for every point with a root of phi <= 2 (either
side of the cut) the trapezoidal step is halved until two successive sums
agree (the error decays geometrically in 1/h, so the finer sum is far better
than their difference). Garrappa's truncation assumes F = O(1) on the far
contour; for small alpha a root next to the cut keeps (1 - lam s^-alpha)^-gamma
large there, so for gamma > 1 the integrand is sampled beyond the last node
and the range extended (the refined way) where the estimated tail exceeds a
tenth of the tolerance.

Vectorization: the contour parameters depend on a point only through the
quantities phi(s_j) = (Re s_j + |s_j|)/2 that bound its region. They are
rounded onto a geometric grid (outwards from the contour, which keeps the
error bounds valid), points with equal rounded bounds share one set of nodes,
and each group is a matrix-vector product.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .._typing import ComplexArray, FloatArray

__all__ = [
    "OpcSettings",
    "expansion_coeffs",
    "opc_eval",
]

_LOG_EPS = math.log(float(np.finfo(np.float64).eps))
_TWO_PI = 2.0 * math.pi
_GRID = math.log(2.0) / 32.0  # quantization step of log(phi)
_IDX_ZERO = -(10**6)  # grid index standing for phi = 0 (the origin)
_IDX_INF = 10**6  # grid index standing for phi = +inf (right-unbounded)
_CHUNK = 4096  # points per block in the matrix kernels
#: gamma > 1: the step is refined where a root of s^alpha = lam has phi <= _GUARD_BAND
#: (either side of the cut), and roots with phi <= _GUARD_PHI are kept inside the contour
_GUARD_BAND = 2.0
_GUARD_PHI = 0.5
#: ... if they lie at Im u >= _GUARD_YMIN in the variable u of s = mu (1 + iu)^2
_GUARD_YMIN = 0.3
#: step halvings at most, and the agreement of successive sums that ends them
_GUARD_LEVELS = 3
_GUARD_RTOL = 1e-14
_GUARD_ATOL = 1e-16
#: the guarded sums run until e^(Re s) < eps e^(-_GUARD_TAIL): results far below 1
_GUARD_TAIL = 12.0
#: truncation check: the neglected tail, estimated from |integrand| beyond the last
#: node, must stay below _TAIL_RTOL |sum| + _TAIL_ATOL (else the range grows by
#: _TAIL_GROW, at most _TAIL_STEPS times); the plain sums of gamma > 1 whose tail
#: exceeds _TAIL_SHARE of their tolerance tol (1 + |sum|) are redone the guarded way
#: (small alpha: (1 - lam s^-alpha)^-gamma stays large far along the contour when a
#: root lies next to the cut, beyond the range of Garrappa's truncation)
_TAIL_RTOL = 1e-15
_TAIL_ATOL = 1e-17
_TAIL_SHARE = 0.1
_TAIL_GROW = 1.25
_TAIL_STEPS = 6
_TAIL_PROBE = np.array([1.0, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0])


@dataclass(frozen=True)
class OpcSettings:
    """Tolerances of the contour integration."""

    log_tol: float = math.log(1e-15)
    max_nodes: int = 600


# ---------------------------------------------------------------------------
# Optimal parameters (Garrappa 2015, Sect. 3; vectorized over regions)
# ---------------------------------------------------------------------------


def _param_rb(
    phi_l: FloatArray, phi_r: FloatArray, p: FloatArray, q: FloatArray, log_tol: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Parameters for a region bounded on the right: phi_l < Re-part < phi_r."""
    fac = 1.01
    f_max = math.exp(log_tol - _LOG_EPS)
    thr = 2.0 * math.sqrt(log_tol - _LOG_EPS)
    with np.errstate(all="ignore"):
        sj = np.sqrt(phi_l)
        sj1 = np.minimum(np.sqrt(phi_r), thr - sj)
        ok = sj1 > sj
        width = np.where(ok, sj1 - sj, 1.0)
        p_small = p < 1e-14
        # --- p == 0 (left bound is the origin with a weak singularity)
        fmin_a = np.where(sj > 0, fac * (sj / width) ** q, fac)
        fbar_a = fmin_a + fmin_a / f_max * (f_max - fmin_a)
        fq_a = fbar_a ** (-1.0 / q)
        sbj_a = sj
        sbj1_a = (2.0 * sj1 - fq_a * sj) / (2.0 + fq_a)
        # --- p > 0 and q > 0
        pq = np.maximum(p, q)
        fmin_b = fac * (sj + sj1) / width**pq
        ok_b = fmin_b < f_max
        fmin_b = np.maximum(fmin_b, 1.5)
        fbar_b = fmin_b + fmin_b / f_max * (f_max - fmin_b)
        fp = fbar_b ** (-1.0 / np.where(p_small, 1.0, p))
        fq = fbar_b ** (-1.0 / q)
        w = -phi_r / log_tol
        den = 2.0 + w - (1.0 + w) * fp + fq
        sbj_b = ((2.0 + w + fq) * sj + fp * sj1) / den
        sbj1_b = (-(1.0 + w) * fq * sj + (2.0 + w - (1.0 + w) * fp) * sj1) / den

        ok = ok & np.where(p_small, fmin_a < f_max, ok_b)
        fbar = np.where(p_small, fbar_a, fbar_b)
        sbj = np.where(p_small, sbj_a, sbj_b)
        sbj1 = np.where(p_small, sbj1_a, sbj1_b)

        le = log_tol - np.log(fbar)
        w2 = -(sbj1**2) / le
        mu = (((1.0 + w2) * sbj + sbj1) / (2.0 + w2)) ** 2
        h = -_TWO_PI / le * (sbj1 - sbj) / ((1.0 + w2) * sbj + sbj1)
        n = np.ceil(np.sqrt(1.0 - le / mu) / h)
        ok = ok & np.isfinite(n) & (n > 0) & (h > 0) & (mu > 0)
    inf = np.inf
    return (
        np.where(ok, mu, 0.0),
        np.where(ok, h, 0.0),
        np.where(ok, n, inf),
    )


def _param_ru(
    phi: FloatArray, p: FloatArray, log_tol: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Parameters for the right-unbounded region Re-part > phi."""
    f_min, f_max, f_tar = 1.0, 10.0, 5.0
    p_small = p < 1e-14
    pp = np.where(p_small, 1.0, p)
    sq = np.sqrt(phi)
    phib = np.where(phi > 0, phi * 1.01, 0.01)
    sqb = np.sqrt(phib)
    n = np.zeros_like(phi)
    a = np.zeros_like(phi)
    sqmu = np.zeros_like(phi)
    todo = np.ones(phi.shape, dtype=bool)
    with np.errstate(all="ignore"):
        for _ in range(60):
            le_phi = log_tol / phib
            n_new = np.ceil(phib / math.pi * (1.0 - 1.5 * le_phi + np.sqrt(1.0 - 2.0 * le_phi)))
            a_new = math.pi * n_new / phib
            sqmu_new = sqb * np.abs(4.0 - a_new) / np.abs(7.0 - np.sqrt(1.0 + 12.0 * a_new))
            fbar = ((sqb - sq) / sqmu_new) ** (-pp)
            stop = p_small | ((f_min < fbar) & (fbar < f_max))
            n = np.where(todo, n_new, n)
            a = np.where(todo, a_new, a)
            sqmu = np.where(todo, sqmu_new, sqmu)
            todo = todo & ~stop
            if not todo.any():
                break
            sqb = np.where(todo, f_tar ** (-1.0 / pp) * sqmu_new + sq, sqb)
            phib = sqb**2
        mu = sqmu**2
        h = (-3.0 * a - 2.0 + 2.0 * np.sqrt(1.0 + 12.0 * a)) / (4.0 - a) / n
        thr = log_tol - _LOG_EPS
        big = mu > thr
        qq = np.where(p_small, 0.0, f_tar ** (-1.0 / pp) * np.sqrt(mu))
        phib2 = (qq + sq) ** 2
        fix_ok = big & (phib2 < thr)
        w = math.sqrt(_LOG_EPS / (_LOG_EPS - log_tol))
        u = np.sqrt(-phib2 / _LOG_EPS)
        n_fix = np.ceil(w * log_tol / _TWO_PI / (u * w - 1.0))
        mu = np.where(fix_ok, thr, mu)
        n = np.where(fix_ok, n_fix, n)
        h = np.where(fix_ok, w / n_fix, h)
        bad = (big & ~fix_ok) | todo | ~np.isfinite(n) | (n <= 0) | ~(h > 0)
    return np.where(bad, 0.0, mu), np.where(bad, 0.0, h), np.where(bad, np.inf, n)


def _quantize(phi: FloatArray, up: bool) -> tuple[FloatArray, np.ndarray]:
    """Round phi onto the geometric grid (up or down); 0 and inf are kept."""
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.log(phi) / _GRID
    idx = np.ceil(x - 1e-9) if up else np.floor(x + 1e-9)
    idx = np.where(phi <= 0, _IDX_ZERO, np.where(np.isinf(phi), _IDX_INF, idx))
    idx = np.clip(idx, _IDX_ZERO, _IDX_INF).astype(np.int64)
    with np.errstate(over="ignore"):
        val = np.where(
            idx == _IDX_ZERO, 0.0, np.where(idx == _IDX_INF, np.inf, np.exp(idx * _GRID))
        )
    return val, idx


# ---------------------------------------------------------------------------
# Singularities and residues
# ---------------------------------------------------------------------------


def _singularities(lam: ComplexArray, alpha: float) -> tuple[ComplexArray, FloatArray, np.ndarray]:
    """Roots s_j of s^alpha = lam on the principal sheet, sorted by phi.

    Returns (s, phi) of shape (n, J), missing entries with phi = inf and s = 0,
    and a flag per point for roots on the negative real axis (phi = 0): they lie
    on the branch cut, inside every contour, and are dropped from (s, phi), but
    the boundary values of the integrand have a pole of order gamma there, which
    the caller accounts for in the strength of the singularity at phi = 0.
    """
    theta = np.angle(lam)
    kmin = np.ceil(-alpha / 2.0 - theta / _TWO_PI)
    kmax = np.floor(alpha / 2.0 - theta / _TWO_PI)
    jmax = math.floor(alpha) + 2
    k = kmin[:, None] + np.arange(jmax)[None, :]
    valid = k <= kmax[:, None]
    r = np.abs(lam) ** (1.0 / alpha)
    with np.errstate(invalid="ignore", over="ignore"):
        arg = (theta[:, None] + _TWO_PI * k) / alpha
        s = r[:, None] * np.exp(1j * arg)
        phi = (s.real + np.abs(s)) / 2.0
    on_cut = valid & ~(phi > 1e-15 * np.maximum(r, 1.0)[:, None])
    valid &= phi > 1e-15 * np.maximum(r, 1.0)[:, None]
    valid &= np.abs(arg) < math.pi
    phi = np.where(valid, phi, np.inf)
    s = np.where(valid, s, 0.0)
    order = np.argsort(phi, axis=1, kind="stable")
    phi = np.take_along_axis(phi, order, axis=1)
    s = np.take_along_axis(s, order, axis=1)
    # drop columns that are never used
    used = np.isfinite(phi).any(axis=0)
    ncol = int(used.sum()) if used.any() else 0
    return s[:, :ncol], phi[:, :ncol], on_cut.any(axis=1)


def _series_pow(p: FloatArray, a: float, n: int) -> FloatArray:
    """First n coefficients of P(x)^a for a power series P with P(0) = 1 (Miller)."""
    q = np.zeros(n)
    q[0] = 1.0
    for m in range(1, n):
        k = np.arange(1, min(m, p.size - 1) + 1)
        q[m] = np.sum(((a + 1.0) * k - m) * p[k] * q[m - k]) / m
    return q


def expansion_coeffs(alpha: float, beta: float, gamma: float, n: int) -> FloatArray:
    """Taylor coefficients g_0..g_{n-1} of G(x) = (1 + x)^(alpha gamma - beta) H(x)^(-gamma).

    H(x) = ((1 + x)^alpha - 1) / (alpha x). With s = s*(1 + x) near a root s* of
    s^alpha = lam, ``s^(alpha gamma - beta) (s^alpha - lam)^(-gamma) = alpha^(-gamma)
    s*^(-beta) x^(-gamma) G(x)``: the g_n give the residues of the poles of order
    gamma (integer gamma) and the expansion at the branch points (any gamma).
    """
    c = alpha * gamma - beta
    # H(x) coefficients binom(alpha, j+1) / alpha, j = 0..n-1
    hser = np.ones(max(n, 1))
    for i in range(1, n):
        hser[i] = hser[i - 1] * (alpha - i) / (i + 1)
    hinv = _series_pow(hser, -float(gamma), n)
    bin_c = np.ones(n)
    for i in range(1, n):
        bin_c[i] = bin_c[i - 1] * (c - i + 1) / i
    return np.asarray(np.convolve(bin_c, hinv)[:n], dtype=np.float64)


def _residue_poly(alpha: float, beta: float, m: int) -> FloatArray:
    """Coefficients d_n (n = 0..m-1) of the residue polynomial for a pole of order m.

    Res_{s=s*} e^s s^(alpha m - beta) (s^alpha - lam)^(-m)
        = e^{s*} s*^(1 - beta) alpha^(-m) sum_{n<m} g_n s*^(m-1-n) / (m-1-n)!,
    with g_n from :func:`expansion_coeffs`.
    Returned as the coefficients of the polynomial in s* (highest power first).
    """
    g = expansion_coeffs(alpha, beta, float(m), m)
    fact = np.array([math.factorial(int(m - 1 - n)) for n in range(m)], dtype=np.float64)
    return g / fact  # coefficient of s*^(m-1-n) for n = 0..m-1 (highest power first)


def _residues(s: ComplexArray, alpha: float, beta: float, m: int) -> ComplexArray:
    """Residues at the poles s (any shape) for integer gamma = m."""
    poly = _residue_poly(alpha, beta, m)
    with np.errstate(all="ignore"):
        ls = np.log(s)
        base = np.exp(s + (1.0 - beta) * ls - m * math.log(alpha))
        pv = np.polyval(poly, s) if m > 1 else 1.0
        out = base * pv
    return np.asarray(out, dtype=np.complex128)


# ---------------------------------------------------------------------------
# Branch bookkeeping for non-integer gamma
# ---------------------------------------------------------------------------


def _branch_count(
    x: ComplexArray, sing: ComplexArray, phis: FloatArray, active: np.ndarray
) -> FloatArray:
    """Signed number of moved cuts D_j that contain the points x.

    x has shape (n, K); sing, phis, active have shape (n, J). The region D_j
    of a singularity s_j in the upper half plane (Im s_j >= 0) is the part of
    the upper half plane inside the parabola through s_j with arg x > arg s_j
    (weight +1); for Im s_j < 0 the mirror image (weight -1).
    """
    cnt = np.zeros(x.shape, dtype=np.float64)
    if sing.shape[1] == 0:
        return cnt
    ax = np.angle(x)
    for j in range(sing.shape[1]):
        sj = sing[:, j : j + 1]
        ph = phis[:, j : j + 1]
        act = active[:, j : j + 1]
        inside = x.real < ph - x.imag**2 / (4.0 * np.where(act, ph, 1.0))
        asj = np.angle(sj)
        upper = sj.imag >= 0
        in_up = upper & (x.imag > 0) & (ax > asj)
        in_lo = (~upper) & (x.imag < 0) & (ax < asj)
        cnt += np.where(act & inside, in_up.astype(float) - in_lo.astype(float), 0.0)
    return cnt


# exp-sinh nodes on (0, inf): tau = exp(pi/2 sinh t), t in [-6.5, 3.6]
#: arcs of branch points with Re s_j above this carry e^(s_j) outside the sum
_ARC_SHIFT = 100.0
_DE_BASE_STEP = 1.0 / 32.0


@functools.lru_cache(maxsize=16)
def _de_nodes(refine: int) -> tuple[FloatArray, FloatArray]:
    step = _DE_BASE_STEP / refine
    t = np.arange(-6.5, 3.6 + 1e-12, step)
    x = np.exp(0.5 * math.pi * np.sinh(t))
    return x, step * 0.5 * math.pi * np.cosh(t) * x


def _de_refinement(ph: FloatArray, uj: FloatArray) -> np.ndarray:
    """Refinement of the exp-sinh step that resolves the oscillation of e^s on the arc.

    Near the vertex the arc is vertical and e^s oscillates with rate 2 phi while it
    decays like exp(-phi tau^2 - 2 phi |u_j| tau): about min(sqrt(40 phi)/pi,
    6.4/|u_j|) oscillations matter.
    """
    with np.errstate(divide="ignore"):
        osc = np.minimum(np.sqrt(40.0 * ph) / math.pi, 6.4 / np.abs(uj))
    ref = np.ceil(osc / 3.0)
    return np.asarray(2.0 ** np.ceil(np.log2(np.clip(ref, 1.0, 64.0))), dtype=np.int64)


def _log1p(x: ComplexArray) -> ComplexArray:
    """Complex log(1 + x), accurate for small |x| (numpy's loses Re for tiny x)."""
    u = 1.0 + x
    d = u - 1.0
    with np.errstate(all="ignore"):
        out = np.where(d == 0, x, np.log(u) * (x / np.where(d == 0, 1.0, d)))
    return np.asarray(out, dtype=np.complex128)


def _arc_integral(
    lam: ComplexArray,
    sing: ComplexArray,
    phis: FloatArray,
    ext: np.ndarray,
    j: int,
    refine: int,
    alpha: float,
    beta: float,
    gamma: float,
) -> ComplexArray:
    """int e^x F_ext(x) dx along the arc of singularity j (one-sided value)."""
    de_x, de_w = _de_nodes(refine)
    sj = sing[:, j]
    ph = phis[:, j]
    uj = sj.imag / (2.0 * ph)
    sgn = np.where(sj.imag >= 0, 1.0, -1.0)
    scale = 1.0 / (1.0 + 2.0 * ph * np.abs(uj) + np.sqrt(ph))
    tau = scale[:, None] * de_x[None, :]
    u = uj[:, None] + sgn[:, None] * tau
    x = ph[:, None] * (1.0 + 1j * u) ** 2
    dx = 2j * ph[:, None] * (1.0 + 1j * u)
    # x - s_j without cancellation: ph [(1 + iu)^2 - (1 + iu_j)^2]
    delta = ph[:, None] * (1j * sgn[:, None] * tau) * (2.0 + 1j * (u + uj[:, None]))
    with np.errstate(all="ignore"):
        lx = np.log(x)
        # w = 1 - lam x^-alpha = 1 - (x/s_j)^-alpha, accurate near s_j
        w = -np.expm1(-alpha * _log1p(delta / sj[:, None]))
        # the other exterior branch points have moved their cuts too
        others = ext.copy()
        others[:, j] = False
        cnt = _branch_count(x, sing, phis, others)
        # far right (Re s_j > _ARC_SHIFT) e^(s_j) is taken out of the sum, which would
        # overflow next to the branch point although the integral is finite
        big = (sj.real > _ARC_SHIFT)[:, None]
        val = np.exp(
            np.where(big, delta, x) - beta * lx - gamma * np.log(w) + 2j * math.pi * gamma * cnt
        )
        val = np.where(np.isfinite(val), val, 0.0)
        out = ((val * dx) @ de_w) * scale
        esj = np.exp(sj)
        out = np.where(
            big[:, 0], np.where(np.isfinite(esj), out * esj, np.exp(np.log(out) + sj)), out
        )
    del lam
    return np.asarray(out, dtype=np.complex128)


def _arc_contrib(
    lam: ComplexArray,
    sing: ComplexArray,
    phis: FloatArray,
    ext: np.ndarray,
    alpha: float,
    beta: float,
    gamma: float,
) -> ComplexArray:
    """Sum over the exterior branch points of their moved-cut integrals (0 < gamma < 1)."""
    n, jn = sing.shape
    total = np.zeros(n, dtype=np.complex128)
    for j in range(jn):
        rows = np.nonzero(ext[:, j])[0]
        if rows.size == 0:
            continue
        uj_all = sing[rows, j].imag / (2.0 * phis[rows, j])
        refine = _de_refinement(phis[rows, j], uj_all)
        integ_all = np.zeros(rows.size, dtype=np.complex128)
        for rf in np.unique(refine):
            sub = np.nonzero(refine == rf)[0]
            integ_all[sub] = _arc_integral(
                lam[rows[sub]],
                sing[rows[sub]],
                phis[rows[sub]],
                ext[rows[sub]],
                j,
                int(rf),
                alpha,
                beta,
                gamma,
            )
        integ = integ_all
        sgn = np.where(sing[rows, j].imag >= 0, 1.0, -1.0)
        jump = 1.0 - np.exp(2j * math.pi * gamma * sgn)
        total[rows] += jump * integ / (2j * math.pi)
    return total


# ---------------------------------------------------------------------------
# Main driver
# ---------------------------------------------------------------------------


def _choose(
    phis: FloatArray, p0: FloatArray, gamma: float, settings: OpcSettings
) -> tuple[np.ndarray, np.ndarray, np.ndarray, FloatArray]:
    """Choose the integration region of every point.

    Returns the region index r (singularities r.. are exterior), the grid
    indices of the rounded left and right bounds, and the number of nodes.
    """
    n = phis.shape[0]
    log_tol = settings.log_tol
    thr = log_tol - _LOG_EPS
    left = np.concatenate([np.zeros((n, 1)), phis], axis=1)  # (n, J+1)
    right = np.concatenate([phis, np.full((n, 1), np.inf)], axis=1)
    lq, li = _quantize(left, up=True)
    rq, ri = _quantize(right, up=False)
    pp = np.full(left.shape, gamma)
    pp[:, 0] = p0
    adm = np.isfinite(left) & (left < thr) & (left < right)
    nn = np.full(left.shape, np.inf)
    ru = np.isinf(right) & adm
    rb = ~np.isinf(right) & adm & (lq < rq)
    if rb.any():
        _, _, nrb = _param_rb(lq[rb], rq[rb], pp[rb], np.full(int(rb.sum()), gamma), log_tol)
        nn[rb] = nrb
    if ru.any():
        _, _, nru = _param_ru(lq[ru], pp[ru], log_tol)
        nn[ru] = nru
    r = np.argmin(nn, axis=1)
    nmin = nn[np.arange(n), r]
    return r, li[np.arange(n), r], ri[np.arange(n), r], nmin


def _group_nodes(
    lidx: int, ridx: int, p: float, gamma: float, log_tol: float
) -> tuple[float, float, int]:
    phi_l = 0.0 if lidx == _IDX_ZERO else math.exp(lidx * _GRID)
    if ridx == _IDX_INF:
        mu, h, n = _param_ru(np.array([phi_l]), np.array([p]), log_tol)
    else:
        phi_r = math.exp(ridx * _GRID)
        mu, h, n = _param_rb(
            np.array([phi_l]), np.array([phi_r]), np.array([p]), np.array([gamma]), log_tol
        )
    return float(mu[0]), float(h[0]), int(n[0])


def _contour_sum(
    lam: ComplexArray,
    real: bool,
    mu: float,
    h: float,
    n: int,
    alpha: float,
    beta: float,
    gamma: float,
    branch: tuple[ComplexArray, FloatArray, np.ndarray] | None,
) -> ComplexArray:
    """Trapezoidal sum on the parabola mu (1 + iu)^2, u = h k, |k| <= n."""
    m_int = gamma == round(gamma)
    half = real and (branch is None)
    k = np.arange(0, n + 1) if half else np.arange(-n, n + 1)
    u = h * k
    s = mu * (1.0 + 1j * u) ** 2
    ds = 2j * mu * (1.0 + 1j * u)
    ls = np.log(s)
    out = np.empty(lam.shape, dtype=np.complex128)
    if m_int:
        m = round(gamma)
        a = np.exp(alpha * ls)
        wgt = (h / (2j * math.pi)) * np.exp(s + (alpha * m - beta) * ls) * ds
        if half:
            wgt[1:] *= 2.0
            if m == 1:
                ar, ai = a.real, a.imag
                ai2 = ai * ai
                wr = wgt.real
                wai = wgt.imag * ai
                lr = lam.real
                res = np.empty(lam.shape, dtype=np.float64)
                for i0 in range(0, lam.size, _CHUNK):
                    d = ar[None, :] - lr[i0 : i0 + _CHUNK, None]
                    inv = 1.0 / (d * d + ai2[None, :])
                    d *= inv
                    res[i0 : i0 + _CHUNK] = d @ wr + inv @ wai
                out[:] = res
                return out
        for i0 in range(0, lam.size, _CHUNK):
            rr = 1.0 / (a[None, :] - lam[i0 : i0 + _CHUNK, None])
            pw = rr
            for _ in range(m - 1):
                pw = pw * rr
            v = pw @ wgt
            out[i0 : i0 + _CHUNK] = v.real if half else v
        return out
    # non-integer gamma: F = s^-beta (1 - lam s^-alpha)^-gamma
    b = np.exp(-alpha * ls)
    wgt = (h / (2j * math.pi)) * np.exp(s - beta * ls) * ds
    if half:
        wgt[1:] *= 2.0
    for i0 in range(0, lam.size, _CHUNK):
        sl = slice(i0, i0 + _CHUNK)
        wv = 1.0 - lam[sl, None] * b[None, :]
        if branch is not None:
            # the node on the positive real axis may lie on a cut [0, s_j]:
            # take the limit from below, where no moved-cut factor applies
            on_cut = (s.imag == 0)[None, :] & (wv.imag == 0) & (wv.real < 0)
            wv = np.where(on_cut, np.conj(wv.real.astype(np.complex128)), wv)
        lg = np.log(wv)
        expo = -gamma * lg
        if branch is not None:
            sing, phis, ext = branch
            cnt = _branch_count(
                np.broadcast_to(s[None, :], (lg.shape[0], s.size)), sing[sl], phis[sl], ext[sl]
            )
            expo = expo + 2j * math.pi * gamma * cnt
        v = np.exp(expo) @ wgt
        out[sl] = v.real if half else v
    return out


def cut_distance(lam: ComplexArray, alpha: float) -> FloatArray:
    """Distance, in arg s, of the root of s^alpha = lam nearest to arg s = +-pi.

    Roots on either side of the cut count (those just beyond it lie on the next
    sheet: the principal branch then has a nearly singular jump on the cut).
    """
    th = np.angle(lam)
    d = np.minimum(
        np.abs(np.remainder(th - alpha * math.pi + math.pi, _TWO_PI) - math.pi),
        np.abs(np.remainder(th + alpha * math.pi + math.pi, _TWO_PI) - math.pi),
    )
    return np.asarray(d / alpha, dtype=np.float64)


def _select(
    phis: FloatArray, p0: FloatArray, gamma: float, st: OpcSettings
) -> tuple[np.ndarray, np.ndarray, np.ndarray, FloatArray]:
    """Region and rounded bounds of every point, loosening the tolerance where needed.

    Returns (r, li, ri, achieved); achieved is NaN where no tolerance up to
    1e-7 fits the node budget.
    """
    n = phis.shape[0]
    r = np.zeros(n, dtype=np.int64)
    li = np.zeros(n, dtype=np.int64)
    ri = np.zeros(n, dtype=np.int64)
    achieved = np.full(n, np.nan)
    log_tol = st.log_tol
    pending = np.arange(n)
    for _attempt in range(8):
        rr, ll, rrr, nmin = _choose(phis[pending], p0[pending], gamma, replace_tol(st, log_tol))
        good = nmin <= st.max_nodes
        idx = pending[good]
        r[idx], li[idx], ri[idx] = rr[good], ll[good], rrr[good]
        achieved[idx] = log_tol
        pending = pending[~good]
        if pending.size == 0:
            break
        log_tol += math.log(10.0)
    return r, li, ri, achieved


def _mu_of(
    li: np.ndarray, ri: np.ndarray, p0: FloatArray, achieved: FloatArray, gamma: float
) -> FloatArray:
    """Parameter mu of the contour of every point (0 where none was found)."""
    mu = np.zeros(li.shape)
    ok = np.isfinite(achieved)
    keys = np.stack([li, ri, np.round(np.where(ok, achieved, 0.0) * 1e6).astype(np.int64)], axis=1)
    uniq, inv = np.unique(keys[ok], axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    vals = np.empty(uniq.shape[0])
    first = np.nonzero(ok)[0][np.unique(inv, return_index=True)[1]]
    for g, i in enumerate(first):
        p = float(p0[i]) if li[i] == _IDX_ZERO else gamma
        vals[g] = _group_nodes(int(li[i]), int(ri[i]), p, gamma, float(achieved[i]))[0]
    mu[ok] = vals[inv]
    return mu


def _drop(
    sing: ComplexArray, phis: FloatArray, mask: np.ndarray
) -> tuple[ComplexArray, FloatArray]:
    """Remove the singularities under mask (they stay inside the contour), keep phi sorted."""
    ph = np.where(mask, np.inf, phis)
    sg = np.where(mask, 0.0, sing)
    order = np.argsort(ph, axis=1, kind="stable")
    return np.take_along_axis(sg, order, axis=1), np.take_along_axis(ph, order, axis=1)


def _tail_estimate(
    lam: ComplexArray, mu: float, umax: float, alpha: float, beta: float, gamma: float
) -> FloatArray:
    """Bound on the part of the contour integral beyond |u| = umax, per point.

    |e^s F(s) s'(u)| / (2 pi) is sampled on both branches at a few u >= umax
    (F may still grow there) and integrated against the Gaussian decay
    e^(-mu u^2): tail ~ max |f| / (2 mu umax). Only magnitudes enter, so the
    branch bookkeeping of non-integer gamma does not matter.
    """
    u = umax * np.concatenate([_TAIL_PROBE, -_TAIL_PROBE])
    x = mu * (1.0 + 1j * u) ** 2
    lx = np.log(x)
    with np.errstate(all="ignore"):
        w = 1.0 - lam[:, None] * np.exp(-alpha * lx)[None, :]
        logf = (x.real - beta * lx.real + np.log(2.0 * mu * np.abs(1.0 + 1j * u)))[None, :]
        logf = logf - gamma * np.log(np.abs(w))
        f = np.exp(logf) / _TWO_PI
    f = np.where(np.isnan(f), np.inf, f)
    return np.asarray(f.max(axis=1) / (2.0 * mu * umax), dtype=np.float64)


def _refined_sum(
    lam: ComplexArray,
    real: bool,
    mu: float,
    h: float,
    alpha: float,
    beta: float,
    gamma: float,
    branch: tuple[ComplexArray, FloatArray, np.ndarray] | None,
) -> tuple[ComplexArray, FloatArray]:
    """Trapezoidal sum with the step halved until two successive sums agree.

    The error of the trapezoidal rule decays geometrically in 1/h, so the sum
    with step h/2 is far more accurate than the difference to the sum with step
    h, which is returned as the (pessimistic) error estimate.
    """
    nodes = math.ceil(math.sqrt(1.0 - (_LOG_EPS - _GUARD_TAIL) / mu) / h)
    out = _contour_sum(lam, real, mu, h, nodes, alpha, beta, gamma, branch)
    for _step in range(_TAIL_STEPS):
        tail = _tail_estimate(lam, mu, h * nodes, alpha, beta, gamma)
        if np.all(tail <= _TAIL_RTOL * np.abs(out) + _TAIL_ATOL):
            break
        nodes = math.ceil(nodes * _TAIL_GROW)
        out = _contour_sum(lam, real, mu, h, nodes, alpha, beta, gamma, branch)
    diff = np.full(lam.shape, np.inf)
    todo = np.arange(lam.size)
    for _level in range(_GUARD_LEVELS):
        h, nodes = h / 2.0, 2 * nodes
        sub = None if branch is None else (branch[0][todo], branch[1][todo], branch[2][todo])
        cur = _contour_sum(lam[todo], real, mu, h, nodes, alpha, beta, gamma, sub)
        diff[todo] = np.abs(cur - out[todo])
        out[todo] = cur
        todo = todo[diff[todo] > _GUARD_RTOL * np.abs(cur) + _GUARD_ATOL]
        if todo.size == 0:
            break
    return out, diff


def opc_eval(
    lam: ComplexArray,
    alpha: float,
    beta: float,
    gamma: float,
    real: bool,
    settings: OpcSettings | None = None,
) -> tuple[ComplexArray, FloatArray]:
    """E^gamma_{alpha,beta}(lam) for nonzero finite lam by contour inversion.

    Returns the values and, per point, the log of the tolerance actually met
    (larger than ``settings.log_tol`` where the node budget forced a looser
    target).

    gamma > 1: roots of s^alpha = lam with phi <= 0.5 stay inside the
    contour, and where a root (either side of the cut) has phi <= 2 the
    step is halved until successive sums agree (see the module docstring).
    """
    st = settings or OpcSettings()
    n = lam.size
    out = np.zeros(n, dtype=np.complex128)
    achieved = np.full(n, st.log_tol)
    if n == 0:
        return out, achieved
    sing0, phis0, _cut_pole = _singularities(lam, alpha)
    m_int = gamma == round(gamma)
    p0 = np.full(n, max(0.0, -2.0 * (alpha * gamma - beta + 1.0)))
    guard = np.zeros(n, dtype=bool)
    inner = np.zeros(phis0.shape, dtype=bool)
    if gamma > 1.0:
        rad = np.abs(lam) ** (1.0 / alpha)
        guard = rad * np.sin(0.5 * cut_distance(lam, alpha)) ** 2 <= _GUARD_BAND
        inner = guard[:, None] & (phis0 <= _GUARD_PHI)
    sing, phis = _drop(sing0, phis0, inner)
    r, li, ri, achieved = _select(phis, p0, gamma, st)
    if inner.any():
        # the dropped roots must lie well inside the chosen contour: Im u = 1 -
        # sqrt(phi/mu) >= _GUARD_YMIN; elsewhere keep them (Garrappa's regions)
        mu_pt = _mu_of(li, ri, p0, achieved, gamma)
        worst = np.max(np.where(inner, phis0, 0.0), axis=1)
        undo = inner.any(axis=1) & ~(mu_pt * (1.0 - _GUARD_YMIN) ** 2 >= worst)
        if undo.any():
            sing[undo], phis[undo] = sing0[undo], phis0[undo]
            r[undo], li[undo], ri[undo], achieved[undo] = _select(phis[undo], p0[undo], gamma, st)
    pending = np.nonzero(np.isnan(achieved))[0]
    done = np.nonzero(~np.isnan(achieved))[0]
    if done.size == 0:
        return out * np.nan, achieved
    jn = sing.shape[1]
    ext = np.arange(jn)[None, :] >= r[:, None] if jn else np.zeros((n, 0), dtype=bool)
    ext &= np.isfinite(phis)
    # group points by (achieved tolerance, rounded bounds, guarded or not)
    keys = np.stack(
        [
            np.round(achieved[done] * 1e6).astype(np.int64),
            li[done],
            ri[done],
            np.round(p0[done] * 1e6).astype(np.int64),
            guard[done].astype(np.int64),
        ],
        axis=1,
    )
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    order = np.argsort(inv, kind="stable")
    bounds = np.searchsorted(inv[order], np.arange(uniq.shape[0] + 1))
    for g in range(uniq.shape[0]):
        pts = done[order[bounds[g] : bounds[g + 1]]]
        lt = float(achieved[pts[0]])
        lidx, ridx = int(uniq[g, 1]), int(uniq[g, 2])
        p = float(p0[pts[0]]) if lidx == _IDX_ZERO else gamma
        mu, h, nn = _group_nodes(lidx, ridx, p, gamma, lt)
        needs_branch = (not m_int) and bool(ext[pts].any())
        branch = (sing[pts], phis[pts], ext[pts]) if needs_branch else None
        real_g = real and not needs_branch
        if uniq[g, 4]:
            refine = np.ones(pts.size, dtype=bool)
        else:
            plain = _contour_sum(lam[pts], real_g, mu, h, nn, alpha, beta, gamma, branch)
            out[pts] = plain
            refine = np.zeros(pts.size, dtype=bool)
            if gamma > 1.0:
                tail = _tail_estimate(lam[pts], mu, h * nn, alpha, beta, gamma)
                refine = tail > _TAIL_SHARE * math.exp(lt) * (1.0 + np.abs(plain))
        if refine.any():
            sel = pts[refine]
            br = None if branch is None else (sing[sel], phis[sel], ext[sel])
            val, diff = _refined_sum(lam[sel], real_g, mu, h, alpha, beta, gamma, br)
            out[sel] = val
            with np.errstate(divide="ignore"):
                achieved[sel] = np.maximum(lt, np.log(diff / (1.0 + np.abs(val))))
    # contributions of the exterior singularities
    if jn and ext.any():
        if m_int:
            m = round(gamma)
            with np.errstate(all="ignore"):
                res = _residues(np.where(ext, sing, 1.0), alpha, beta, m)
            out += np.where(ext, res, 0.0).sum(axis=1)
        else:
            out += _arc_total(lam, sing, phis, ext, alpha, beta, gamma)
    if pending.size:
        out[pending] = np.nan
    return out, achieved


def _arc_total(
    lam: ComplexArray,
    sing: ComplexArray,
    phis: FloatArray,
    ext: np.ndarray,
    alpha: float,
    beta: float,
    gamma: float,
) -> ComplexArray:
    """Moved-cut contributions for any non-integer gamma (recurrence in gamma)."""
    rows = np.nonzero(ext.any(axis=1))[0]
    out = np.zeros(lam.shape, dtype=np.complex128)
    if rows.size == 0:
        return out
    nlev = math.floor(gamma)
    g0 = gamma - nlev
    args = (lam[rows], sing[rows], phis[rows], ext[rows], alpha)
    # C(g0, beta - i), i = 0..nlev
    cvals = [_arc_contrib(*args, beta - i, g0) for i in range(nlev + 1)]
    g = g0
    for _lev in range(nlev):
        # C(g+1, b) = [C(g, b-1) + (1 - b + alpha g) C(g, b)] / (alpha g), b = beta - i
        cvals = [
            (cvals[i + 1] + (1.0 - (beta - i) + alpha * g) * cvals[i]) / (alpha * g)
            for i in range(len(cvals) - 1)
        ]
        g += 1.0
    out[rows] = cvals[0]
    return out


def replace_tol(st: OpcSettings, log_tol: float) -> OpcSettings:
    """Copy of the settings with another tolerance."""
    return OpcSettings(log_tol=log_tol, max_nodes=st.max_nodes)
