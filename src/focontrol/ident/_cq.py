"""Time responses of a transfer function known by its values: Lubich's convolution quadrature.

For a causal G(s) analytic for Re s > 0 and bounded by a power of |s| there
(an FO model, a real power of binomials, a closed loop of such), the response
y = G(d/dt) u at t_n = n h is approximated by

    y_n = sum_{k=0}^{n} w_k u_{n-k},   sum_k w_k z^k = G(delta(z)/h),

delta(z) = (1 - z) + (1 - z)^2/2 the generating polynomial of BDF2 (Lubich,
Numer. Math. 52 (1988) 129-145 and 413-425). The weights are read off a
circle of radius rho by the FFT (Lubich's recipe: rho^(2N) = eps for N
weights from 2N points, weights accurate to about sqrt(eps) relative to their
size). The step response is y = sum of the weights (u = 1); the impulse
response is the step response of s G(s). BDF2 is A-stable: lightly damped
poles anywhere in the left half-plane give no spurious growth on any grid,
which makes this the robust alternative to the Talbot contour when poles lie
outside it (Book §13.1 uses the same Grünwald-Letnikov-type quadratures for
FOTF models). The error is O(h^2) away from t = 0 (O(h^(1+a)) next to a
t^a singularity); the caller refines h and estimates the error by
Richardson extrapolation.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .._typing import ComplexArray, FloatArray

__all__: list[str] = []

_EPS = float(np.finfo(float).eps)


def cq_weights(G: Callable[[ComplexArray], ComplexArray], h: float, n: int) -> FloatArray:
    """The first n convolution-quadrature weights of G for the step h (BDF2), by FFT."""
    m = 2 * n
    rho = _EPS ** (1.0 / (2.0 * m))
    z = rho * np.exp(2j * np.pi * np.arange(m) / m)
    delta = (1.0 - z) + 0.5 * (1.0 - z) ** 2
    with np.errstate(all="ignore"):
        vals = np.asarray(G((delta / h).astype(np.complex128)), dtype=np.complex128)
    coef = np.fft.fft(vals)[:n] / m  # sum_j vals_j z_j^-k / m, z_j = rho e^(2 pi i j/m)
    return np.asarray(np.real(coef) * rho ** (-np.arange(n, dtype=float)), dtype=float)


def cq_step_response(
    G: Callable[[ComplexArray], ComplexArray], h: float, n: int
) -> FloatArray:
    """Step response of G at t_k = k h, k = 0..n-1.

    Computed as (s G)(d/dt) applied to the ramp u = t, whose value at t = 0
    vanishes: applied to the step itself the quadrature loses an order
    (an O(h t^(mu - 1)) error for G ~ s^-mu).
    """
    w = cq_weights(lambda s: s * G(s), h, n)
    ramp = np.arange(n, dtype=float) * h
    from ..special.convolution import causal_convolve

    return np.asarray(causal_convolve(w, ramp, n), dtype=float)


def _refined(
    values: Callable[[int], FloatArray], n: int, max_n: int, rtol: float, scale: float
) -> tuple[FloatArray, float]:
    """Richardson refinement of an O(h^2) quadrature: ``values(n)`` on n = n0, 2 n0 - 1, ...

    Accepted when the estimate |y_h - y_(h/2)|/3 (or, after two
    extrapolations in a row, their difference) is at most ``rtol`` times the
    scale (the largest value, or ``scale`` if larger) *and* the differences
    shrink at least 2.5x per halving, so that an under-resolved grid whose
    numerical damping has flattened an oscillation is not taken for a
    converged one. Returns (values extrapolated once, y_(h/2) + (y_(h/2) -
    y_h)/3, in the asymptotic regime, else the finest ones; the relative
    error estimate, inf when the asymptotic regime was not reached).
    """
    prev: FloatArray | None = None
    best: FloatArray | None = None
    last = np.inf
    est = np.inf
    cur = values(n)
    while True:
        if prev is not None:
            ok = np.isfinite(cur) & np.isfinite(prev)
            size = max(float(np.max(np.abs(cur[ok]))) if np.any(ok) else 0.0, scale)
            diff = float(np.max(np.abs(cur - prev))) if np.all(ok) else np.inf
            est = diff / 3.0 / max(size, 1e-300)
            if diff == 0.0 or (np.isfinite(last) and last >= 2.5 * diff):
                new_best = cur + (cur - prev) / 3.0  # the h^2 term removed
                if best is not None:
                    est = min(est, float(np.max(np.abs(new_best - best))) / max(size, 1e-300))
                best = new_best
                if est <= rtol:
                    return best, est
            else:
                best = None
            last = diff
        n = 2 * n - 1
        if n > max_n:
            break
        prev, cur = cur, values(n)
    return (best if best is not None and np.isfinite(est) else cur), float(est)


def cq_response_at(
    G: Callable[[ComplexArray], ComplexArray],
    t: FloatArray,
    kind: str,
    *,
    rtol: float,
    max_n: int,
    scale: float = 0.0,
    h_max: float = np.inf,
) -> tuple[FloatArray, float]:
    """Step (kind "step") or impulse response of G at the times t > 0, with an error estimate.

    The quadrature runs on uniform grids over [0, max t], from a step of
    min(max t/1000, min t/25, h_max) (the first time the caller could not
    resolve is a lower bound of the period of the fastest oscillation there;
    ``h_max`` the caller's bound from a known resonance), halved as
    :func:`_refined` says, the values at t by linear interpolation between
    the nodes (O(h^2), as the quadrature). ``scale`` is a lower bound of the
    response's scale. Returns (y at t, estimated relative error).
    """
    tt = np.asarray(t, dtype=float)
    top = float(np.max(tt))
    K = G if kind == "step" else (lambda s: s * G(s))
    n = max(1001, int(np.ceil(25.0 * top / float(np.min(tt)))) + 1)
    if np.isfinite(h_max) and h_max > 0:
        n = max(n, int(np.ceil(top / h_max)) + 1)
    n = min(n, max_n)  # beyond: one try on the finest grid, estimate inf

    def values(m: int) -> FloatArray:
        h = top / (m - 1)
        return np.asarray(np.interp(tt, np.arange(m) * h, cq_step_response(K, h, m)))

    return _refined(values, n, max_n, rtol, scale)


def cq_forced_response(
    G: Callable[[ComplexArray], ComplexArray],
    t: FloatArray,
    u: FloatArray,
    *,
    rtol: float,
    max_n: int,
) -> tuple[FloatArray, float]:
    """Response of G to the piecewise-linear interpolant of the samples u on the uniform t.

    u = u_0 (a step, through :func:`cq_step_response`) + (u - u_0), which
    vanishes at t = 0 and is convolved with the weights of G; the grid is
    refined by 2, 4, ... (u interpolated linearly, so the limit is the
    response to that interpolant, as ``method="exact"`` of FOTF models) as
    :func:`_refined` says. Returns (y on t, estimated relative error).
    """
    from ..special.convolution import causal_convolve

    tt = np.asarray(t, dtype=float)
    uu = np.asarray(u, dtype=float)
    top = float(tt[-1])

    def values(m: int) -> FloatArray:
        k = (m - 1) // (tt.size - 1)
        h = top / (m - 1)
        uf = np.interp(np.arange(m) * h, tt, uu)
        yf = uf[0] * cq_step_response(G, h, m)
        yf = yf + causal_convolve(cq_weights(G, h, m), uf - uf[0], m)
        return np.asarray(yf[::k], dtype=float)

    return _refined(values, tt.size, max_n, rtol, 0.0)
