"""Re-measurement of loop specifications for the tuning methods (Book Ch. 5-7).

Every tuning function reports the specifications it claims, measured again
on the tuned loop L = C G: margins and crossovers with
:func:`focontrol.analysis.stability_margins` (root finding on the exact
response), Ms and Mt with :func:`focontrol.analysis.hinfnorm`, closed-loop
stability with :func:`focontrol.analysis.stability`, the phase flatness
d arg L / d ln omega from the exact derivative of the quasi-polynomials, band
maxima of |T| and |S| by a dense logarithmic grid refined by a bounded
scalar search, and the set-point ISE by Parseval's theorem on the exact
response. Every evaluation at complex s goes through ``FOTF.__call__`` or
``FPoly.__call__``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._errors import NumericalError
from .._typing import ComplexArray, FloatArray
from ..lti.fotf import FOTF
from ..lti.fpoly import ORDER_TOL

__all__: list[str] = []

# Gauss-Legendre nodes on [-1, 1] for the Parseval quadrature
_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)


def loop_response(L: FOTF, w: FloatArray) -> ComplexArray:
    """L(j w) through FOTF.__call__."""
    return np.asarray(L(1j * np.asarray(w, dtype=float)), dtype=complex)


def flatness(L: FOTF, w: float) -> float:
    """d arg L(j w) / d ln w at w (radians), from the exact derivative.

    s L'(s)/L(s) = s N'/N - s D'/D - tau s; the phase slope in ln w is its
    imaginary part at s = j w. Exact to rounding; O(n_terms).
    """
    s = 1j * float(w)
    n, d = L.num, L.den
    val = s * n.derivative()(s) / n(s) - s * d.derivative()(s) / d(s) - L.delay * s
    return float(complex(val).imag)


def closed_loops(L: FOTF) -> tuple[FOTF, FOTF]:
    """S = 1/(1 + L) and T = L/(1 + L) as FOTFs (exact algebra)."""
    den = L.den.shift(delay=0.0) + L.num.shift(delay=L.delay)
    S = FOTF(L.den, None, den)
    T = FOTF(L.num.shift(delay=L.delay), None, den)
    return S, T


def max_delay(g: FOTF) -> float:
    """Largest delay in g (input-output plus term delays)."""
    tau = g.delay
    if g.num.nterms:
        tau = max(tau, g.delay + float(np.max(g.num.delays)))
    if g.den.nterms:
        tau = max(tau, float(np.max(g.den.delays)))
    return tau


def band_grid(w0: float, side: str, decades: float, per_decade: int, tau: float) -> FloatArray:
    """Log grid over the band, plus pi/(12 tau) spacing near w0 for a delay tau.

    A delay makes |T| and |S| ripple with period 2 pi/tau in omega, which a
    log grid misses far from the origin; 40 ripple periods next to the band
    edge are sampled linearly (the ripple is largest there).
    """
    n = int(per_decade * decades) + 1
    span = (0.0, decades) if side == "above" else (-decades, 0.0)
    w = w0 * np.logspace(span[0], span[1], n)
    if tau > 0:
        dw = math.pi / (12.0 * tau)
        k = np.arange(1, 961, dtype=float) * dw
        lin = w0 + k if side == "above" else w0 - k[k < w0 * (1 - 1e-9)]
        w = np.union1d(w, lin)
    return np.asarray(w, dtype=float)


def band_max_db(
    H: Any, w0: float, side: str, decades: float = 6.0, tau: float = 0.0
) -> tuple[float, float]:
    """max 20 log10 |H(j w)| over w >= w0 (side "above") or w <= w0 ("below").

    ``H`` is a callable w -> H(j w) (vectorized). A 120-points-per-decade
    logarithmic grid over ``decades`` decades (plus linear points near w0
    when the loop has a delay ``tau``, see :func:`band_grid`) and a bounded
    Brent search around the largest sample; the far end of the band is
    included through its last sample (|T| and |S| are flat there). Returns
    (value_db, w_max).
    """
    w = band_grid(w0, side, decades, 120, tau)
    n = w.size
    with np.errstate(divide="ignore"):
        m = 20.0 * np.log10(np.abs(H(w)))
    m = np.where(np.isnan(m), -np.inf, m)
    i = int(np.argmax(m))
    best, wbest = float(m[i]), float(w[i])
    if 0 < i < n - 1:
        lo, hi = math.log(w[i - 1]), math.log(w[i + 1])

        def f(x: float) -> float:
            v = abs(complex(H(np.array([math.exp(x)]))[0]))
            return -20.0 * math.log10(v) if v > 0 else math.inf

        r = sopt.minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
        if -float(r.fun) > best:
            best, wbest = -float(r.fun), math.exp(float(r.x))
    return best, wbest


def ise_setpoint(L: FOTF, wref: float) -> float:
    """ISE of the unit set-point step error, (1/pi) int |S(jw)|^2/w^2 dw.

    Parseval's theorem on the exact response (Book §5.2, ISE);
    ``inf`` when the error does not decay fast enough (|S| ~ w^p near 0
    with p <= 1/2, e.g. a PI^lam with lam <= 1/2 on a type-0 plant, or no
    integral action). Gauss-Legendre panels of width 0.05 in ln w over
    [wref 1e-7, wref 1e6] with power-law tails; relative accuracy ~1e-8 for
    well-damped loops. Caller checks closed-loop stability first.
    """
    xlo, xhi = math.log(wref * 1e-7), math.log(wref * 1e6)
    npan = math.ceil((xhi - xlo) / 0.05)
    edges = np.linspace(xlo, xhi, npan + 1)
    a, b = edges[:-1, None], edges[1:, None]
    x = (0.5 * (b - a) * _GL_X[None, :] + 0.5 * (a + b)).ravel()
    wts = (0.5 * (b - a) * _GL_W[None, :]).ravel()
    w = np.exp(x)
    S = 1.0 / (1.0 + loop_response(L, w))
    f = np.abs(S) ** 2 / w  # integrand in ln w
    if not np.all(np.isfinite(f)):
        raise NumericalError("the sensitivity is not finite on the imaginary axis")
    body = float(np.sum(f * wts))
    # low tail: |S| ~ c w^p
    w1, w2 = math.exp(xlo), math.exp(xlo + 0.5)
    s1, s2 = np.abs(1.0 / (1.0 + loop_response(L, np.array([w1, w2]))))
    if s1 == 0.0:
        low = 0.0
    else:
        p = math.log(s2 / s1) / 0.5
        if p <= 0.5 + 1e-3:
            return math.inf
        low = s1**2 / w1 / (2.0 * p - 1.0)
    # high tail: |S| -> |S(inf)|
    wh = math.exp(xhi)
    sh = float(np.abs(1.0 / (1.0 + loop_response(L, np.array([wh * 10.0]))))[0])
    high = sh**2 / wh
    return float((body + low + high) / math.pi)


def measure_loop(
    L: FOTF,
    *,
    wc: float | None = None,
    noise: tuple[float, float] | None = None,
    disturbance: tuple[float, float] | None = None,
    ise: bool = False,
    upper_gm: bool = False,
) -> dict[str, float]:
    """Re-measure the specifications of the loop L (see module docstring).

    ``gm`` follows python-control's selection (closest to 1), or with
    ``upper_gm`` the smallest gain margin above 1 over all phase crossovers
    (the one that matters when a delay makes the phase cross -180 deg many
    times).

    Keys: ``stable``, ``gm`` (ratio), ``pm`` (deg), ``wcg`` (phase
    crossover), ``wcp`` (gain crossover), ``flatness`` (at ``wc`` if given,
    else at ``wcp``), ``ms``, ``mt``; ``t_db`` (max |T| in dB over w >= w_t)
    with ``noise``; ``s_db`` (max |S| in dB over w <= w_s) with
    ``disturbance``; ``ise`` (unit set-point step) with ``ise=True``.
    """
    from ..analysis import hinfnorm, stability, stability_margins

    S, T = closed_loops(L)
    out: dict[str, float] = {}
    try:
        st = bool(stability(T).stable)
    except NumericalError:
        st = False
    out["stable"] = st
    gms, pms, _sm, wpcs, wgcs, _wms = (
        np.asarray(x, dtype=float) for x in stability_margins(L, returnall=True)
    )
    gm, wpc = math.inf, math.nan
    if upper_gm:
        # the smallest gain margin above 1 over every phase crossover
        ok = gms > 1.0
        if np.any(ok):
            i = int(np.argmin(np.where(ok, gms, np.inf)))
            gm, wpc = float(gms[i]), float(wpcs[i])
    elif gms.size and not np.all(np.isinf(gms)):
        # python-control's selection: closest to 1 in |log gm|
        with np.errstate(divide="ignore"):
            i = int(np.argmin(np.abs(np.log(gms))))
        gm, wpc = float(gms[i]), float(wpcs[i])
    pm, wgc = math.inf, math.nan
    if pms.size:
        j = int(np.argmin(np.abs(pms)))
        pm, wgc = float(pms[j]), float(wgcs[j])
    out["gm"] = gm
    out["pm"] = pm
    out["wcg"] = wpc
    out["wcp"] = wgc
    wf = wc if wc is not None else (float(wgc) if math.isfinite(wgc) else None)
    out["flatness"] = flatness(L, wf) if wf is not None else math.nan
    if st:
        out["ms"] = float(hinfnorm(S)[0])
        out["mt"] = float(hinfnorm(T)[0])
    else:
        out["ms"] = math.inf
        out["mt"] = math.inf
    tau = max_delay(L)
    if noise is not None:
        out["t_db"] = band_max_db(lambda w: T(1j * w), noise[0], "above", tau=tau)[0]
    if disturbance is not None:
        out["s_db"] = band_max_db(lambda w: S(1j * w), disturbance[0], "below", tau=tau)[0]
    if ise:
        wref = float(wgc) if math.isfinite(wgc) and wgc > 0 else 1.0
        out["ise"] = ise_setpoint(L, wref) if st else math.inf
    return out


def as_plant(plant: Any, name: str = "plant") -> FOTF:
    """Coerce a plant with the one model coercion (FOTF, string, number, LTI)."""
    from ..lti._coerce import as_fotf

    g = as_fotf(plant, name)
    if g.is_zero():
        raise ValueError(f"{name} must not be zero")
    if not g.is_causal():
        raise ValueError(f"{name} must be causal (no exp(+T s) factor), got {g}")
    return g


def fopdt_params(K: Any, L: Any, T: Any, name: str = "plant K") -> tuple[Any, Any, Any]:
    """(K, L, T) of K exp(-L s)/(T s + 1): explicit, or read off a FOPDT plant given as K.

    A plant (FOTF, model string, python-control system) passed as ``K`` with
    ``L`` and ``T`` omitted must have a constant numerator, a denominator
    a1 s + a0 (or a0), no delays inside num/den and an input delay; then
    K = b0/a0, T = a1/a0, L = delay. Range checks are the caller's.
    """
    from ..lti.fotf import _is_scalar

    if _is_scalar(K) or isinstance(K, (bool, np.bool_, np.ndarray)):
        if L is None or T is None:
            raise TypeError(
                "L and T are required with a numeric K (or pass the FOPDT plant as the first "
                "argument, e.g. ziegler_nichols(fotf('2exp(-0.5s)/(4s+1)')))"
            )
        return K, L, T
    if L is not None or T is not None:
        raise TypeError(
            f"{name} is a plant, so L and T must be omitted (they are read off the model); "
            f"got L={L!r}, T={T!r}"
        )
    g = as_plant(K, name).simplify()
    num, den = g.num, g.den
    a = den.orders
    ok = (
        not g.has_loop_delay()
        and num.is_constant()
        and den.nterms <= 2
        and bool(np.all((np.abs(a) <= ORDER_TOL) | (np.abs(a - 1.0) <= ORDER_TOL)))
        and bool(np.any(np.abs(a) <= ORDER_TOL))
    )
    if not ok:
        raise ValueError(
            f"{name} must be a FOPDT model K exp(-L s)/(T s + 1) (constant numerator, "
            f"denominator a1 s + a0, an input delay), got {g!r}"
        )
    a0 = float(den.coeffs[np.abs(a) <= ORDER_TOL][0])
    a1 = float(den.coeffs[np.abs(a - 1.0) <= ORDER_TOL][0]) if den.nterms == 2 else 0.0
    return float(num.coeffs[0]) / a0, g.delay, a1 / a0


def require_stable(g: FOTF, method: str, *, allow_integrator: bool) -> None:
    """ValueError unless g is stable (or has only poles at s = 0 if allowed)."""
    from ..analysis import stability

    try:
        rep = stability(g)
    except NumericalError as exc:  # pragma: no cover - depends on the plant
        raise ValueError(f"{method} needs a stable plant; stability undecided: {exc}") from exc
    if rep.stable:
        return
    if allow_integrator and rep.marginal and rep.n_unstable == 0:
        b = rep.poles[np.abs(rep.poles.real) <= 1e-8 * np.maximum(1.0, np.abs(rep.poles))]
        if b.size == 0 or np.all(np.abs(b) <= 1e-8):
            return
        raise ValueError(
            f"{method} needs a stable or integrating plant (poles at s = 0 only), "
            f"but the plant has imaginary-axis poles {b.tolist()}"
        )
    what = "a stable or integrating plant" if allow_integrator else "a stable plant"
    raise ValueError(f"{method} needs {what}; {rep.message}")


def require_proper(g: FOTF, method: str) -> None:
    """ValueError unless g is proper."""
    if not g.is_proper():
        raise ValueError(
            f"{method} needs a proper plant (relative order >= 0), got relative order "
            f"{g.relative_order():g}"
        )


def reference_frequency(g: FOTF) -> float:
    """A characteristic frequency of g: where its phase first reaches -135 deg.

    Falls back to -90 deg, then -45 deg, then 1 rad/s. Coarse log scan on
    [1e-6, 1e6] rad/s with the exact response; O(n_terms 1200).
    """
    w = np.logspace(-6, 6, 1201)
    ph = np.unwrap(np.angle(loop_response(g, w)))
    ph = ph - 2 * math.pi * round(float(ph[0]) / (2 * math.pi))
    for level in (-0.75 * math.pi, -0.5 * math.pi, -0.25 * math.pi):
        idx = np.flatnonzero(ph <= level)
        if idx.size:
            return float(w[idx[0]])
    return 1.0


def design_grid(
    g: FOTF, wref: float, lo: float = 1e-4, hi: float = 1e3, hi_lin: float = 50.0
) -> FloatArray:
    """Frequency grid for constraint checks: log grid, plus a linear one for a delay.

    150 points per decade over [lo wref, hi wref]; with an input or loop
    delay T, also points spaced pi/(12 T) up to hi_lin wref (at most 20000),
    so the turning phase exp(-j w T) is resolved where the loop gain matters.
    """
    w = wref * np.logspace(math.log10(lo), math.log10(hi), int(150 * math.log10(hi / lo)) + 1)
    tau = max_delay(g)
    if tau > 0:
        dw = math.pi / (12.0 * tau)
        n = min(int(hi_lin * wref / dw), 20000)
        if n > 1:
            w = np.union1d(w, np.linspace(dw, n * dw, n))
    return np.asarray(w, dtype=float)
