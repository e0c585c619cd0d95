"""PI^lambda D^mu design from up to five frequency specifications (Book Chapter 7).

Specifications (7.2)-(7.5): gain crossover omega_c and phase margin phi_m,
a flat phase at omega_c (iso-damping), |T(j omega)| <= A dB for
omega >= omega_t (noise) and |S(j omega)| <= B dB for omega <= omega_s
(output disturbances). The book hands all five to ``fmincon`` from an
unstated initial point. Here the structure of the problem is used: for
fixed orders (lambda, mu) the crossover, phase and flat-phase conditions
are *linear* in (K_p, K_i, K_d) --

    K_p + K_i s^-lam + K_d s^mu = X := -e^{j phi_m}/G(j omega_c),
    Im[(-lam K_i s^-lam + mu K_d s^mu)/X] = d arg G/d ln omega |_(omega_c) * (-1),

at s = j omega_c -- so they are met exactly by a 3x3 solve, and only the
orders are searched: a coarse grid of (lambda, mu) picks starting points,
then SLSQP (scipy) minimizes the peak sensitivity Ms subject to the band
constraints on |T| and |S| (one constraint per frequency of a fixed grid)
and K_p, K_i, K_d >= 0, from the best few starts (multi-start). The result
is re-measured on the exact response and checked for closed-loop stability.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._typing import FloatArray
from .._validation import check_real
from ..lti.fotf import FOTF
from ._specs import (
    as_plant,
    band_grid,
    design_grid,
    flatness,
    max_delay,
    measure_loop,
    require_proper,
)
from .controllers import fopid
from .result import TuningResult

__all__ = ["tune_fopid_specs"]


class _Design:
    """Gains from the orders, and the constraint/objective vectors."""

    def __init__(
        self,
        g: FOTF,
        wc: float,
        pm: float,
        flat: bool,
        noise: tuple[float, float] | None,
        dist: tuple[float, float] | None,
    ) -> None:
        self.g, self.wc, self.flat = g, wc, flat
        G = complex(g(1j * wc))
        self.X = -complex(math.cos(math.radians(pm)), math.sin(math.radians(pm))) / G
        self.sigma = -flatness(g, wc)
        self.scale = abs(self.X)
        wms = design_grid(g, wc, lo=1e-2, hi=1e2, hi_lin=20.0)
        self.w_ms = wms
        self.G_ms = np.asarray(g(1j * wms), dtype=complex)
        self.noise, self.dist = noise, dist
        # tightening (dB) of the sampled band constraints, raised when the
        # re-measurement finds a peak between the samples
        self.tighten_t = 0.02
        self.tighten_s = 0.02
        tau = max_delay(g)
        if noise is not None:
            self.w_t = band_grid(noise[0], "above", 4.0, 40, tau)
            self.G_t = np.asarray(g(1j * self.w_t), dtype=complex)
        if dist is not None:
            self.w_s = band_grid(dist[0], "below", 4.0, 40, tau)
            self.G_s = np.asarray(g(1j * self.w_s), dtype=complex)

    def gains(self, z: FloatArray) -> tuple[float, float, float, float, float]:
        lam, mu = float(z[0]), float(z[1])
        wc, X = self.wc, self.X
        p = wc**-lam * complex(math.cos(lam * math.pi / 2), -math.sin(lam * math.pi / 2))
        q = wc**mu * complex(math.cos(mu * math.pi / 2), math.sin(mu * math.pi / 2))
        if self.flat:
            a = np.array([[p.imag, q.imag], [(-lam * p / X).imag, (mu * q / X).imag]])
            b = np.array([X.imag, self.sigma])
            try:
                ki, kd = np.linalg.solve(a, b)
            except np.linalg.LinAlgError:
                return math.nan, math.nan, math.nan, lam, mu
        else:
            kd = float(z[2]) * self.scale / abs(q)
            ki = (X.imag - kd * q.imag) / p.imag
        kp = X.real - ki * p.real - kd * q.real
        return float(kp), float(ki), float(kd), lam, mu

    def _L(self, k: tuple[float, float, float, float, float], w: FloatArray, G: Any) -> Any:
        kp, ki, kd, lam, mu = k
        lw = np.log(1j * w)
        C = kp + ki * np.exp(-lam * lw) + kd * np.exp(mu * lw)
        return C * G

    def objective(self, z: FloatArray) -> float:
        k = self.gains(z)
        if not math.isfinite(k[0]):
            return 1e6
        S = 1.0 / (1.0 + self._L(k, self.w_ms, self.G_ms))
        return float(np.max(np.abs(S)))

    def constraints(self, z: FloatArray) -> FloatArray:
        """Vector of constraint values, >= 0 when met (dB for the bands)."""
        k = self.gains(z)
        if not math.isfinite(k[0]):
            return np.full(self.n_constraints(), -1e3)
        kp, ki, kd, lam, mu = k
        wc, sc = self.wc, self.scale
        parts = [np.array([kp / sc, ki * wc**-lam / sc, kd * wc**mu / sc])]
        if self.noise is not None:
            L = self._L(k, self.w_t, self.G_t)
            with np.errstate(divide="ignore"):
                t_db = 20.0 * np.log10(np.abs(L / (1.0 + L)))
            parts.append(self.noise[1] - self.tighten_t - t_db)
        if self.dist is not None:
            L = self._L(k, self.w_s, self.G_s)
            with np.errstate(divide="ignore"):
                s_db = 20.0 * np.log10(np.abs(1.0 / (1.0 + L)))
            parts.append(self.dist[1] - self.tighten_s - s_db)
        out = np.concatenate(parts)
        return np.asarray(np.where(np.isfinite(out), out, -1e3), dtype=float)

    def n_constraints(self) -> int:
        n = 3
        if self.noise is not None:
            n += self.w_t.size
        if self.dist is not None:
            n += self.w_s.size
        return n

    def violation(self, z: FloatArray) -> float:
        return float(max(0.0, -float(np.min(self.constraints(z)))))


def _spec_pair(name: str, x: Any) -> tuple[float, float] | None:
    if x is None:
        return None
    try:
        w, db = x
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be a pair (omega, dB) or None, got {x!r}") from exc
    return check_real(f"{name}[0] (frequency)", w, gt=0.0), check_real(f"{name}[1] (dB)", db)


def tune_fopid_specs(
    plant: Any,
    wc: float,
    pm: float,
    *,
    flat_phase: bool = True,
    noise: tuple[float, float] | None = None,
    disturbance: tuple[float, float] | None = None,
    lam_bounds: tuple[float, float] = (0.05, 1.95),
    mu_bounds: tuple[float, float] = (0.05, 1.95),
    n_starts: int = 4,
) -> TuningResult:
    """PI^lambda D^mu meeting crossover, margin, flatness, |T|, |S| specs.

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction
        Proper plant G(s) (delays allowed), e.g.
        ``"3.13*exp(-50s)/(433.33s+1)"``.
    wc : float
        Gain-crossover frequency in rad/s, wc > 0 (7.2).
    pm : float
        Phase margin in degrees, 0 < pm < 180 (7.2).
    flat_phase : bool, default True
        Require d arg L / d omega = 0 at ``wc`` (7.3).
    noise : (float, float), optional
        (omega_t, A): |T(j omega)| <= A dB for all omega >= omega_t (7.4).
    disturbance : (float, float), optional
        (omega_s, B): |S(j omega)| <= B dB for all omega <= omega_s (7.5).
    lam_bounds, mu_bounds : (float, float), default (0.05, 1.95)
        Search intervals of the orders, inside (0, 2); mu is further kept
        0.02 below the plant's relative order so that C G stays strictly
        proper.
    n_starts : int, default 4
        Number of starting points polished by SLSQP (the best of a 9 x 9
        grid of orders), n_starts >= 1.

    Returns
    -------
    TuningResult
        ``controller = fopid(Kp, Ki, Kd, lam, mu)``; ``params`` keys ``Kp``,
        ``Ki``, ``Kd``, ``lam``, ``mu``; ``achieved`` re-measured on the exact
        response: ``stable``, ``gm``, ``pm``, ``wcg``, ``wcp``, ``flatness``
        (at ``wc``), ``ms``, ``mt``, ``t_db`` (max |T| over omega >= omega_t)
        with ``noise``, ``s_db`` (max |S| over omega <= omega_s) with
        ``disturbance``. ``success`` when the loop is stable, ``wc`` is its
        gain crossover and the phase margin (1e-6 deg), flatness (1e-7 rad),
        gains (>= 0) and bands (1e-3 dB) hold; otherwise the message names
        the specification that failed.

    Raises
    ------
    ValueError
        If the plant is improper or an argument is out of range.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    The three equalities are solved exactly for each (lam, mu) (see the
    module docstring), so crossover, phase margin and flat phase hold to
    rounding whatever the optimizer does; SLSQP only moves the orders (and
    K_d when ``flat_phase=False``) to satisfy the band constraints, which
    are sampled on 40 log-spaced frequencies per decade over four decades
    beyond omega_t / below omega_s (plus pi/(12 T) spacing over 40 ripple
    periods next to the band edge when the loop has a delay T), and to
    minimize Ms (sampled on 60 points per decade over [wc/100, 100 wc],
    with pi/(12 T) spacing for a delay T); the sampled bands are tightened
    by 0.02 dB, and by the excess found when the re-measurement (which
    refines every band maximum) sees a peak between samples. Cost: about 100
    grid evaluations plus n_starts SLSQP runs of O(100) evaluations, each
    O(n_terms N) with N ~ 500 frequencies -- typically 0.2-2 s.
    The book's controller (7.7) meets its specifications (|L(j 0.008)| =
    -0.018 dB, PM 60.08 deg, |S(j 0.001)| = -23.0 dB, |T(j 10)| = -40.1 dB;
    recomputed on the exact response).

    References
    ----------
    Book §7.2, eqs. (7.1)-(7.5) and the fmincon formulation; §7.3,
    eqs. (7.6)-(7.7); docs/errata.md E4.33-36.
    """
    g = as_plant(plant)
    require_proper(g, "tune_fopid_specs")
    w = check_real("wc", wc, gt=0.0)
    p = check_real("pm", pm, gt=0.0, lt=180.0)
    if not isinstance(flat_phase, (bool, np.bool_)):
        raise TypeError(f"flat_phase must be a bool, got {type(flat_phase).__name__}")
    nz = _spec_pair("noise", noise)
    ds = _spec_pair("disturbance", disturbance)
    lb = _bounds("lam_bounds", lam_bounds)
    mb = _bounds("mu_bounds", mu_bounds)
    if isinstance(n_starts, bool) or not isinstance(n_starts, int) or n_starts < 1:
        raise ValueError(f"n_starts must be an int >= 1, got {n_starts!r}")
    if not math.isfinite(abs(complex(g(1j * w)))) or complex(g(1j * w)) == 0:
        raise ValueError(f"the plant has no finite, non-zero response at wc = {w:g}")

    r = g.relative_order()
    if mb[1] > r - 0.02:
        # keep the loop strictly proper: |L| -> 0 at high frequency
        if mb[0] >= r - 0.02:
            raise ValueError(
                f"mu_bounds {mb} leave no order below the plant's relative order {r:g}; "
                "the loop C G would not be strictly proper"
            )
        mb = (mb[0], r - 0.02)
    d = _Design(g, w, p, bool(flat_phase), nz, ds)
    bounds = [lb, mb] + ([] if flat_phase else [(0.0, 10.0)])
    starts = _starts(d, lb, mb, bool(flat_phase), n_starts)
    cons = {"type": "ineq", "fun": d.constraints}
    best: tuple[tuple[bool, float], float, FloatArray] | None = None
    for z0 in starts:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            res = sopt.minimize(
                d.objective,
                z0,
                method="SLSQP",
                bounds=bounds,
                constraints=[cons],
                options={"maxiter": 200, "ftol": 1e-10},
            )
        for z in (np.asarray(res.x, dtype=float), z0):
            viol = d.violation(z)
            key = (viol > 1e-6, viol if viol > 1e-6 else d.objective(z))
            if best is not None and key >= best[0]:
                continue
            if viol <= 1e-6 and not _stable(fopid(*d.gains(z)) * g):
                continue
            best = (key, viol, z)
    if best is None:
        return TuningResult(
            fopid(0.0, 0.0, 0.0),
            {"Kp": math.nan, "Ki": math.nan, "Kd": math.nan, "lam": math.nan, "mu": math.nan},
            {},
            False,
            "no start gave a stable loop meeting the constraints",
        )
    z = best[2]
    for _ in range(4):
        kp, ki, kd, lam, mu = d.gains(z)
        C = fopid(kp, ki, kd, lam, mu)
        ach = measure_loop(C * g, wc=w, noise=nz, disturbance=ds)
        over_t = ach["t_db"] - nz[1] if nz is not None else -1.0
        over_s = ach["s_db"] - ds[1] if ds is not None else -1.0
        if max(over_t, over_s) <= 1e-3 or best[1] > 1e-6:
            break
        # a band peak fell between the samples: tighten and polish again
        if over_t > 1e-3:
            d.tighten_t += over_t + 0.02
        if over_s > 1e-3:
            d.tighten_s += over_s + 0.02
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            res = sopt.minimize(
                d.objective,
                z,
                method="SLSQP",
                bounds=bounds,
                constraints=[cons],
                options={"maxiter": 200, "ftol": 1e-10},
            )
        zn = np.asarray(res.x, dtype=float)
        if d.violation(zn) > 1e-6 or not _stable(fopid(*d.gains(zn)) * g):
            break
        z = zn
    reasons = _check(ach, kp, ki, kd, w, p, bool(flat_phase), nz, ds)
    params = {"Kp": kp, "Ki": ki, "Kd": kd, "lam": lam, "mu": mu}
    if reasons:
        msg = "the specifications cannot all be met: " + "; ".join(reasons)
        if best[1] > 1e-6:
            msg += " (the least-violating design is returned)"
        return TuningResult(C, params, ach, False, msg)
    return TuningResult(
        C, params, ach, True, f"all specifications met; Ms = {ach['ms']:.4g} minimized"
    )


def _bounds(name: str, b: Any) -> tuple[float, float]:
    try:
        lo, hi = b
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be a pair (low, high), got {b!r}") from exc
    lo = check_real(f"{name}[0]", lo, gt=0.0, lt=2.0)
    hi = check_real(f"{name}[1]", hi, gt=0.0, lt=2.0)
    if not lo < hi:
        raise ValueError(f"{name} must have low < high, got {b!r}")
    return lo, hi


def _stable(L: FOTF) -> bool:
    from ..analysis import stability
    from ._specs import closed_loops

    try:
        return bool(stability(closed_loops(L)[1]).stable)
    except ArithmeticError:
        return False


def _starts(
    d: _Design, lb: tuple[float, float], mb: tuple[float, float], flat: bool, n: int
) -> list[FloatArray]:
    lams = np.linspace(lb[0], lb[1], 11)[1:-1]
    mus = np.linspace(mb[0], mb[1], 11)[1:-1]
    kds = [0.5] if flat else [0.05, 0.5, 2.0]
    scored = []
    for la in lams:
        for m in mus:
            for kd in kds:
                z = np.array([la, m] + ([] if flat else [kd]))
                v = d.violation(z)
                scored.append(((v > 1e-9, v if v > 1e-9 else d.objective(z)), z))
    scored.sort(key=lambda t: t[0])
    out: list[FloatArray] = []
    for _, z in scored[: 8 * n]:
        if _stable(fopid(*d.gains(z)) * d.g):
            out.append(z)
            if len(out) == n:
                break
    return out or [z for _, z in scored[:n]]


def _check(
    ach: dict[str, float],
    kp: float,
    ki: float,
    kd: float,
    wc: float,
    pm: float,
    flat: bool,
    noise: tuple[float, float] | None,
    dist: tuple[float, float] | None,
) -> list[str]:
    out = []
    if not ach["stable"]:
        out.append("the closed loop is not stable")
    if min(kp, ki, kd) < -1e-12:
        out.append(f"a gain is negative (Kp={kp:.4g}, Ki={ki:.4g}, Kd={kd:.4g})")
    if not abs(ach["wcp"] - wc) <= 1e-6 * wc:
        out.append(f"the gain crossover is {ach['wcp']:.6g} rad/s, not {wc:g}")
    elif abs(ach["pm"] - pm) > 1e-6:
        out.append(f"the phase margin is {ach['pm']:.6g} deg, not {pm:g}")
    if flat and abs(ach["flatness"]) > 1e-7:
        out.append(f"the phase is not flat at wc (slope {ach['flatness']:.3g} rad)")
    if noise is not None and ach["t_db"] > noise[1] + 1e-3:
        out.append(f"max |T| over omega >= {noise[0]:g} is {ach['t_db']:.4g} dB > {noise[1]:g} dB")
    if dist is not None and ach["s_db"] > dist[1] + 1e-3:
        out.append(f"max |S| over omega <= {dist[0]:g} is {ach['s_db']:.4g} dB > {dist[1]:g} dB")
    return out
