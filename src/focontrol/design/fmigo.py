"""F-MIGO: Ms-constrained PI^lambda tuning and its FOPDT rule (Book Chapter 5).

:func:`tune_fmigo` is the optimization of §5.2 itself, for any stable or
integrating plant given as an FOTF: maximize K_i (minimum IE = 1/K_i for a
load step) subject to the Nyquist curve of L = (K_p + K_i s^-lam) G staying
outside the circle of centre -c and radius R (the Ms circle, c = 1,
R = 1/Ms, which is what Tables 5.1, 5.4, 5.5 used; optionally the corrected
combined Ms/Mp circle of (5.6)-(5.7)). It is solved on the exact frequency
response, not by Newton on the tangency equation (5.22): for fixed K_p and
omega the constraint (5.14) is a quadratic in K_i, so the largest feasible
K_i in the connected (stable) component is the smallest positive root over
a dense frequency grid, refined locally; the outer maximization over K_p is
a grid search refined by Brent's method. This also covers the corner case
of [101] that the book's method does not. :func:`fmigo_rule` is the FOPDT
rule (5.27) with FOMCON's order selection.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._typing import ComplexArray, FloatArray
from .._validation import check_real
from ..lti.fotf import FOTF
from ..lti.fpoly import ORDER_TOL
from ._specs import (
    as_plant,
    closed_loops,
    design_grid,
    fopdt_params,
    ise_setpoint,
    loop_response,
    measure_loop,
    reference_frequency,
    require_stable,
)
from .controllers import fopi
from .result import TuningResult

__all__ = ["fmigo_rule", "ms_circle", "tune_fmigo"]

#: orders scanned when lam is None (Book §5.3.3: [0.1:0.1:1.9])
_LAM_SCAN = tuple(round(0.1 * k, 10) for k in range(1, 20))


def ms_circle(ms: float, mp: float | None = None) -> tuple[float, float]:
    """Centre -c and radius R of the F-MIGO robustness circle.

    Parameters
    ----------
    ms : float
        Maximum sensitivity, ms > 1.
    mp : float, optional
        Maximum complementary sensitivity, ms - 1 <= mp <= ms + 1, mp > 1.
        None: the Ms circle only (centre -1, radius 1/ms).

    Returns
    -------
    c : float
        The circle is centred at -c on the real axis.
    R : float
        Its radius.

    Raises
    ------
    ValueError
        If ms <= 1, mp <= 1, or mp is outside [ms - 1, ms + 1] (then the
        combined circle does not enclose both circles).
    TypeError
        If an argument is not a real number.

    Notes
    -----
    The combined circle is the smallest one centred on the real axis through
    -mp/(mp - 1) and -(ms - 1)/ms: c = (2 Ms Mp^2 + Ms Mp - Ms - Mp^2 + 1)
    / (2 Ms (Mp^2 - 1)), R = (Ms + Mp - 1)/(2 Ms (Mp - 1)) -- the corrected
    (5.6)-(5.7). Closed form, O(1).

    References
    ----------
    Book §5.2, eqs. (5.5)-(5.7); docs/errata.md E4.8-9.

    Examples
    --------
    >>> [round(v, 6) for v in ms_circle(1.4, 1.4)]
    [1.892857, 1.607143]
    """
    s = check_real("ms", ms, gt=1.0)
    if mp is None:
        return 1.0, 1.0 / s
    p = check_real("mp", mp, gt=1.0)
    if not (s - 1.0 <= p <= s + 1.0):
        raise ValueError(
            f"mp must be in [ms - 1, ms + 1] = [{s - 1:g}, {s + 1:g}] for the combined circle, "
            f"got {p:g}"
        )
    c = (2 * s * p * p + s * p - s - p * p + 1) / (2 * s * (p * p - 1))
    r = (s + p - 1) / (2 * s * (p - 1))
    return c, r


class _Problem:
    """Ki_max(Kp) for a fixed order on a fixed frequency grid."""

    def __init__(self, g: FOTF, lam: float, c: float, r: float, w: FloatArray) -> None:
        self.g, self.lam, self.c, self.r = g, lam, c, r
        self.w = w
        self.G = loop_response(g, w)
        self.Q = self.G * np.exp(-lam * np.log(1j * w))
        # high-frequency bound for biproper plants with a delay: Kp |G(inf)| <= c - R
        self.kp_hf = math.inf
        if g.relative_order() <= ORDER_TOL:
            ginf = float(np.max(np.abs(self.G[-max(10, w.size // 50) :])))
            if ginf > 0:
                self.kp_hf = (c - r) / ginf

    def _kp_limit(self) -> float:
        G, c, r = self.G, self.c, self.r
        a = np.abs(G) ** 2
        b = c * G.real
        cc = c * c - r * r
        disc = b * b - a * cc
        ok = (disc > 0) & (b < 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            k1 = cc / (-b + np.sqrt(np.where(ok, disc, 0.0)))
        lim = float(np.min(k1[ok])) if np.any(ok) else math.inf
        return min(lim, self.kp_hf)

    @staticmethod
    def _r1(P: ComplexArray, Q: ComplexArray, r: float) -> FloatArray:
        a = np.abs(Q) ** 2
        b = (P * np.conj(Q)).real
        cc = np.abs(P) ** 2 - r * r
        disc = b * b - a * cc
        ok = (disc > 0) & (b < 0) & (cc >= 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            r1 = cc / (-b + np.sqrt(np.where(ok, disc, 0.0)))
        out = np.where(ok, r1, np.inf)
        # a point already inside the circle at Ki = 0: infeasible
        out = np.where(cc < 0, -np.inf, out)
        return np.asarray(out, dtype=float)

    def ki_grid(self, kp: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Grid values of Ki_max and their argmin index, for an array of Kp."""
        P = self.c + kp[:, None] * self.G[None, :]
        r1 = self._r1(P, self.Q[None, :], self.r)
        idx = np.argmin(r1, axis=1)
        return r1[np.arange(kp.size), idx], idx

    def _r1_at(self, kp: float, w: float) -> float:
        G = complex(self.g(1j * w))
        Q = G * complex(np.exp(-self.lam * np.log(1j * w)))
        v = float(self._r1(np.array([self.c + kp * G]), np.array([Q]), self.r)[0])
        return min(max(v, -1e300), 1e300)

    def ki_max(self, kp: float) -> tuple[float, float]:
        """Refined Ki_max(Kp) and the tangency frequency.

        Every local minimum of the grid values within 2 % of the smallest is
        refined by a bounded Brent search (two lobes can be nearly equal at
        the optimum Kp, the corner case).
        """
        P = self.c + kp * self.G
        r1 = self._r1(P, self.Q, self.r)
        i0 = int(np.argmin(r1))
        v = float(r1[i0])
        if not math.isfinite(v) or v <= 0:
            return v, float(self.w[i0])
        w = self.w
        inner = (r1[1:-1] <= r1[:-2]) & (r1[1:-1] <= r1[2:])
        cand = np.flatnonzero(inner) + 1
        cand = cand[r1[cand] <= v * 1.02]
        best, wbest = v, float(w[i0])
        for i in cand.tolist() or [i0]:
            lo = math.log(w[max(i - 1, 0)])
            hi = math.log(w[min(i + 1, w.size - 1)])
            if hi <= lo:
                continue
            res = sopt.minimize_scalar(
                lambda x: self._r1_at(kp, math.exp(x)),
                bounds=(lo, hi),
                method="bounded",
                options={"xatol": 1e-12},
            )
            if float(res.fun) < best:
                best, wbest = float(res.fun), math.exp(float(res.x))
        return best, wbest


def _solve_order(
    g: FOTF, lam: float, c: float, r: float, w: FloatArray, n_kp: int = 240
) -> tuple[float, float, float, str]:
    """(Kp, Ki, omega_o, message) for one order; Ki <= 0 or nan on failure."""
    pb = _Problem(g, lam, c, r, w)
    kp_max = pb._kp_limit()
    if not math.isfinite(kp_max):
        msg = "no proportional gain limit: the plant never approaches the circle"
        return math.nan, math.nan, math.nan, msg
    kp = np.linspace(0.0, kp_max, n_kp + 1)[:-1]
    vals, _ = pb.ki_grid(kp)
    vals = np.where(np.isfinite(vals), vals, np.where(vals > 0, np.inf, -np.inf))
    if np.all(np.isinf(vals) & (vals > 0)):
        msg = f"K_i is unbounded for lam = {lam:g}: the circle constraint never binds"
        return math.nan, math.nan, math.nan, msg
    i = int(np.argmax(np.where(np.isfinite(vals), vals, -np.inf)))
    if not np.isfinite(vals[i]) or vals[i] <= 0:
        msg = f"no K_p > 0, K_i > 0 meets the circle for lam = {lam:g}"
        return math.nan, math.nan, math.nan, msg
    lo = float(kp[max(i - 2, 0)])
    hi = float(kp[i + 2]) if i + 2 < kp.size else kp_max

    def neg_ki(x: float) -> float:
        v = pb.ki_max(x)[0]
        return -min(max(v, -1e300), 1e300)

    res = sopt.minimize_scalar(neg_ki, bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
    kbest = float(res.x)
    if -float(res.fun) < -neg_ki(float(kp[i])):
        kbest = float(kp[i])
    ki, wo = pb.ki_max(kbest)
    return kbest, ki, wo, "ok"


def tune_fmigo(
    plant: Any,
    ms: float = 1.4,
    lam: float | None = None,
    *,
    mp: float | None = None,
) -> TuningResult:
    """F-MIGO: maximize Ki of a PI^lambda under an Ms constraint.

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction
        Stable or integrating plant G(s) (delays allowed), e.g.
        ``"exp(-15s)/(s+1)^3"``.
    ms : float, default 1.4
        Maximum sensitivity bound, ms > 1 (typically 1.3-2).
    lam : float, optional
        Order of the integrator, 0 < lam < 2. None: scan lam = 0.1, 0.2, ...,
        1.9 (Book §5.3.3) and keep the feasible order with the smallest
        set-point ISE (exact, by Parseval; infinite for lam <= 0.5 on a
        type-0 plant, whose error decays like t^-lam).
    mp : float, optional
        Also bound the complementary sensitivity with the corrected combined
        circle (5.6)-(5.7) (see :func:`ms_circle`); None: Ms circle only, as
        in the book's tables.

    Returns
    -------
    TuningResult
        ``controller = fopi(Kp, Ki, lam)`` (Kp + Ki s^-lam); ``params`` keys
        ``Kp``, ``Ki``, ``lam``; ``achieved``: ``stable``, ``gm``, ``pm``,
        ``wcg``, ``wcp``, ``flatness``, ``ms``, ``mt`` and ``ise`` re-measured
        (:mod:`focontrol.analysis`), ``omega_o`` (the frequency where the
        Nyquist curve touches the circle) and, with ``lam=None``, the ISE of
        every scanned order as ``ise_lam=<order>``. ``success`` when Kp >= 0,
        Ki > 0, the loop is stable and the re-measured Ms is within 1e-6 of
        ``ms`` (Ms circle).

    Raises
    ------
    ValueError
        If the plant is unstable (poles in Re s > 0, or imaginary-axis poles
        other than s = 0), ``ms`` <= 1 or ``lam`` is outside (0, 2).
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    For fixed Kp and omega, |c + L(j omega)|^2 >= R^2 is a quadratic in Ki
    (5.14), so the feasible Ki of the component containing Ki = 0 (the
    stable one: the Nyquist curve cannot cross -1 without entering the
    circle) is [0, Ki_1(Kp, omega)]; Ki_max(Kp) = min_omega Ki_1 on a grid of
    150 points per decade over 7 decades around the plant's -135 degree
    frequency (plus pi/(12 T) spacing for a delay T), refined by a bounded
    Brent search in omega; then max_Kp Ki_max on a 240-point grid over
    [0, Kp_max] refined by Brent. Corner solutions are found as well as
    smooth ones. Accuracy ~1e-8 relative in Ki; cost O(240 N) complex
    operations per order, N ~ 1000-20000 frequencies (tens of ms).
    For delay-dominant plants the optimum is very flat in Kp (Book
    Table 5.3, delay-dominant rows): compare Ki tightly, Kp loosely.

    References
    ----------
    Book §5.2, eqs. (5.3)-(5.23) and the algorithm of §5.2.2; §5.4.1,
    Table 5.1 (alpha = 1 reproduces MIGO); docs/errata.md E4.8-13
    and E4.18 (Table 5.1's "K_i" column is T_i).

    Examples
    --------
    >>> r = tune_fmigo("1/(s+1)^3", ms=1.4, lam=1.0)
    >>> round(r.params["Kp"], 3), round(r.params["Ki"], 4)
    (0.633, 0.3253)
    """
    g = as_plant(plant)
    s = check_real("ms", ms, gt=1.0)
    c, r = ms_circle(s, mp)
    require_stable(g, "tune_fmigo", allow_integrator=True)
    wref = reference_frequency(g)
    w = design_grid(g, wref)
    if lam is not None:
        lm = check_real("lam", lam, gt=0.0, lt=2.0)
        kp, ki, wo, msg = _solve_order(g, lm, c, r, w)
        return _result(g, kp, ki, lm, wo, s, mp, msg, {})
    best: tuple[float, float, float, float, float] | None = None
    scan: dict[str, float] = {}
    for lm in _LAM_SCAN:
        kp, ki, wo, msg = _solve_order(g, lm, c, r, w)
        if not (math.isfinite(ki) and ki > 0 and kp >= 0):
            continue
        L = fopi(kp, ki, lm) * g
        if not _stable(L):
            continue
        ise = ise_setpoint(L, wo)
        scan[f"ise_lam={lm:g}"] = ise
        if best is None or ise < best[0]:
            best = (ise, kp, ki, lm, wo)
    if best is None or not math.isfinite(best[0]):
        return TuningResult(
            fopi(0.0, 0.0, 1.0),
            {"Kp": math.nan, "Ki": math.nan, "lam": math.nan},
            scan,
            False,
            "no order in 0.1..1.9 gives a stable PI^lambda with a finite ISE under the circle",
        )
    _, kp, ki, lm, wo = best
    return _result(g, kp, ki, lm, wo, s, mp, "ok", scan)


def _result(
    g: FOTF,
    kp: float,
    ki: float,
    lam: float,
    wo: float,
    ms: float,
    mp: float | None,
    msg: str,
    extra: dict[str, float],
) -> TuningResult:
    if not (math.isfinite(ki) and ki > 0 and math.isfinite(kp) and kp >= 0):
        return TuningResult(
            fopi(0.0, 0.0, lam),
            {"Kp": math.nan, "Ki": math.nan, "lam": lam},
            dict(extra),
            False,
            msg if msg != "ok" else f"no feasible PI^lambda for lam = {lam:g}",
        )
    C = fopi(kp, ki, lam)
    ach = measure_loop(C * g, ise=True)
    ach["omega_o"] = wo
    ach.update(extra)
    ok = bool(ach["stable"])
    reasons = []
    if not ok:
        reasons.append("the closed loop is not stable")
    if mp is None and ok and abs(ach["ms"] - ms) > 1e-6 * ms:
        reasons.append(f"re-measured Ms = {ach['ms']:.8g} differs from the bound {ms:g}")
        ok = False
    message = (
        f"max Ki = {ki:.6g} at Kp = {kp:.6g}, lam = {lam:g}; the Nyquist curve touches the "
        f"circle at omega = {wo:.6g} rad/s"
    )
    if reasons:
        message += "; but " + "; ".join(reasons)
    return TuningResult(C, {"Kp": kp, "Ki": ki, "lam": lam}, ach, ok, message)


def _stable(L: FOTF) -> bool:
    from ..analysis import stability

    try:
        return bool(stability(closed_loops(L)[1]).stable)
    except ArithmeticError:
        return False


def _fmigo_order(tau: float) -> float:
    """FOMCON fmigotune's order rule (see fmigo_rule Notes)."""
    if tau >= 0.6:
        return 1.1
    if tau >= 0.4:
        return 1.0
    if tau >= 0.1:
        return 0.9
    return 0.7


def fmigo_rule(
    K: Any, L: float | None = None, T: float | None = None, *, lam: float | None = None
) -> TuningResult:
    """F-MIGO tuning rule (5.27) for a FOPDT model K e^(-Ls)/(Ts+1).

    Parameters
    ----------
    K : float or FOPDT plant
        Static gain, K > 0; or the plant K exp(-L s)/(T s + 1) itself (an
        FOTF, a model string or a python-control system), with L and T
        omitted.
    L : float, optional
        Dead time, L > 0 (required with a numeric K).
    T : float, optional
        Time constant, T > 0 (required with a numeric K).
    lam : float, optional
        Order override, 0 < lam < 2. None: the order rule in Notes.

    Returns
    -------
    TuningResult
        ``controller = fopi(Kp, Ki, lam)``; ``params`` keys ``Kp``, ``Ki``,
        ``lam`` with Kp = (1/K) 0.2978/(tau + 0.000307),
        T_i = T 0.8578/(tau^2 - 3.402 tau + 2.405), Ki = Kp/T_i; ``achieved``
        re-measured on the FOPDT loop (``stable``, ``gm``, ``pm``, ``wcg``,
        ``wcp``, ``flatness``, ``ms``, ``mt``, ``ise``) plus ``tau``.
        ``success`` is False outside the fitted range 0.009 <= tau <= 0.99 or
        if the loop is unstable.

    Raises
    ------
    ValueError
        If K, L or T is not positive, ``lam`` is outside (0, 2), or a plant
        is not FOPDT.
    TypeError
        If an argument is not a real number or a model, or L/T are missing
        with a numeric K or given with a plant.

    Notes
    -----
    tau = L/(L + T) (5.25). The order rule (5.26) is missing from the book
    text (docs/errata.md E4.15). We use the rule of FOMCON's
    ``fmigotune`` (the toolbox implementation of Chen, Bhaskaran and Xue's
    rule): lam = 0.7 for tau < 0.1, 0.9 for 0.1 <= tau < 0.4, 1.0 for
    0.4 <= tau < 0.6, 1.1 for tau >= 0.6. It agrees with every point of
    Table 5.3 except G4 (tau = 0.44), where the book used 0.9 (confirmed by
    its ISE); the book itself finds no advantage of either order for such
    balanced plants (§5.4.2.2), and a documented, published rule is
    preferable to a guess fitted to one point. Pass ``lam=0.9`` to
    reproduce that row. The gains use the book's 0.000307 (FOMCON prints
    0.00307), which reproduces Table 5.3;
    K_i = K_p/T_i (docs/errata.md E4.16). The book recommends a +-15 % band around
    the rule. Closed form plus the re-measurement (O(ms)).

    References
    ----------
    Book §5.3.4-5.3.5, eqs. (5.24)-(5.27), Table 5.3;
    docs/errata.md E4.14-16; FOMCON ``fmigotune``.

    Examples
    --------
    >>> r = fmigo_rule(1.0, 1.0, 0.09)
    >>> r.params["lam"], round(r.params["Kp"], 2), round(r.params["Ki"], 2)
    (1.1, 0.32, 0.53)
    """
    K, L, T = fopdt_params(K, L, T)
    k = check_real("K", K, gt=0.0)
    dead = check_real("L", L, gt=0.0)
    tc = check_real("T", T, gt=0.0)
    tau = dead / (dead + tc)
    lm = _fmigo_order(tau) if lam is None else check_real("lam", lam, gt=0.0, lt=2.0)
    kp = (1.0 / k) * (0.2978 / (tau + 0.000307))
    ti = tc * (0.8578 / (tau * tau - 3.402 * tau + 2.405))
    ki = kp / ti
    C = fopi(kp, ki, lm)
    g = FOTF([k], None, [tc, 1.0], None, delay=dead)
    ach = measure_loop(C * g, ise=True)
    ach["tau"] = tau
    ok = bool(ach["stable"]) and 0.009 <= tau <= 0.99
    msg = f"tau = {tau:.4g}, lam = {lm:g}, T_i = {ti:.6g}"
    if not 0.009 <= tau <= 0.99:
        msg += "; tau is outside [0.009, 0.99], where the rule was fitted"
    if not ach["stable"]:
        msg += "; the closed loop with the FOPDT model is not stable"
    return TuningResult(C, {"Kp": kp, "Ki": ki, "lam": lm}, ach, ok, msg)
