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

__all__ = ["cq_step_response"]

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
    ``h_max`` the caller's bound from a known resonance),
    halved until the Richardson estimate |y_h - y_(h/2)|/3 at t (linear
    interpolation between the nodes, O(h^2) as the quadrature) is at most
    ``rtol`` times the response's scale (its largest value at t, or
    ``scale`` if larger) *and* the differences shrink at least 2.5x per
    halving, so that an under-resolved grid whose numerical damping has
    flattened an oscillation is not taken for a converged one. At most
    ``max_n`` samples. Returns (y at t, Richardson-extrapolated once in the
    asymptotic regime; the estimated error relative to the scale: the
    smaller of that of the finest unextrapolated values and the difference
    of the last two extrapolations; inf when the asymptotic regime was not
    reached).
    """
    tt = np.asarray(t, dtype=float)
    top = float(np.max(tt))
    K = G if kind == "step" else (lambda s: s * G(s))
    n = max(1001, int(np.ceil(25.0 * top / float(np.min(tt)))) + 1)
    if np.isfinite(h_max) and h_max > 0:
        n = max(n, int(np.ceil(top / h_max)) + 1)
    prev: FloatArray | None = None
    best: FloatArray | None = None
    last = np.inf
    est = np.inf
    cur = np.full(tt.shape, np.nan)
    while n <= max_n:
        h = top / (n - 1)
        cur = np.interp(tt, np.arange(n) * h, cq_step_response(K, h, n))
        if prev is not None:
            ok = np.isfinite(cur) & np.isfinite(prev)
            size = max(float(np.max(np.abs(cur[ok]))) if np.any(ok) else 0.0, scale)
            diff = float(np.max(np.abs(cur - prev))) if np.all(ok) else np.inf
            est = diff / 3.0 / max(size, 1e-300)
            asymptotic = diff == 0.0 or (np.isfinite(last) and last >= 2.5 * diff)
            if asymptotic:
                new_best = cur + (cur - prev) / 3.0  # Richardson: the h^2 term removed
                if best is not None:  # two extrapolations in a row: their difference
                    est = min(est, float(np.max(np.abs(new_best - best))) / max(size, 1e-300))
                best = new_best
                if est <= rtol:
                    return best, est
            else:
                best = None
            last = diff
        prev = cur
        n = 2 * n - 1
    return (best if np.isfinite(est) and best is not None else cur), float(est)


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
    response to that interpolant, as ``method="exact"`` of FOTF models) with
    the same acceptance as :func:`cq_response_at`. Returns (y on t, estimated
    relative error).
    """
    from ..special.convolution import causal_convolve

    tt = np.asarray(t, dtype=float)
    uu = np.asarray(u, dtype=float)
    n = tt.size
    top = float(tt[-1])
    prev: FloatArray | None = None
    best: FloatArray | None = None
    last = np.inf
    est = np.inf
    cur = np.zeros(n)
    k = 1
    while (n - 1) * k + 1 <= max_n:
        m = (n - 1) * k + 1
        h = top / (m - 1)
        tf = np.arange(m) * h
        uf = np.interp(tf, tt, uu)
        yf = uf[0] * cq_step_response(G, h, m)
        yf = yf + causal_convolve(cq_weights(G, h, m), uf - uf[0], m)
        cur = np.asarray(yf[::k], dtype=float)
        if prev is not None:
            size = float(np.max(np.abs(cur)))
            diff = float(np.max(np.abs(cur - prev)))
            est = diff / 3.0 / max(size, 1e-300)
            asymptotic = diff == 0.0 or (np.isfinite(last) and last >= 2.5 * diff)
            if asymptotic:
                new_best = cur + (cur - prev) / 3.0
                if best is not None:
                    est = min(est, float(np.max(np.abs(new_best - best))) / max(size, 1e-300))
                best = new_best
                if est <= rtol:
                    return best, est
            else:
                best = None
            last = diff
        prev = cur
        k *= 2
    return (best if best is not None and np.isfinite(est) else cur), float(est)
