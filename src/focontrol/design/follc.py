"""Fractional-order lead-lag compensator (FOLLC) and its analytic tuning (Book Chapter 8).

C(s) = k' ((lambda s + 1)/(x lambda s + 1))^alpha, 0 < x < 1 (8.1):
alpha > 0 is a fractional lead, alpha < 0 a fractional lag. The design of
§8.2 fixes k' from the error constant (8.5), then solves the crossover
condition (8.6) in closed form (8.7) for (x, lambda) at a chosen alpha; the
feasible alphas of the lead region are alpha >= alpha_min, the root of
rho cos^alpha(delta/alpha) = 1 (8.10). A lag is designed as the inverse of
a lead for the inverse target (docs/errata.md E8.5), which keeps K_ss; the
book's literal variant with K_lag = 1/(k'|G|)^2 (8.12) is available behind
``lag="literal"``. The principal branch of the complex power is guarded:
every solution is checked by evaluating C'(j omega_cg) again.
"""

from __future__ import annotations

import cmath
import math
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._validation import check_option, check_real
from ._factor_loop import loop_phase, measure_factor_loop, plant_low_frequency
from ._specs import as_plant
from .factor_tf import FactorTF
from .result import TuningResult

__all__ = ["follc", "follc_alpha_min", "follc_characteristics", "follc_from_point", "tune_follc"]


def follc(k: float, lam: float, x: float, alpha: float) -> FactorTF:
    """FO lead-lag compensator k ((lam s + 1)/(x lam s + 1))^alpha.

    Parameters
    ----------
    k : float
        The gain k' = K_c x^alpha (finite, non-zero); k = C(0).
    lam : float
        Time constant of the zero, lam > 0 (omega_zero = 1/lam).
    x : float
        Ratio of the pole to the zero time constant, 0 < x < 1
        (omega_pole = 1/(x lam)).
    alpha : float
        Order, non-zero, |alpha| <= 4: > 0 lead, < 0 lag.

    Returns
    -------
    FactorTF
        The exact compensator (8.1); ``C(s)`` evaluates it.

    Raises
    ------
    ValueError
        If an argument is out of range.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    Exact (no approximation); evaluation O(1) per frequency. For an integer
    order it equals the rational lead-lag network.

    References
    ----------
    Book §8.1, eq. (8.1).

    Examples
    --------
    >>> C = follc(10.0, 0.6404, 0.005, 0.5)
    >>> round(abs(C(0.0)), 12)
    10.0
    """
    kk = check_real("k", k)
    la = check_real("lam", lam, gt=0.0)
    xx = check_real("x", x, gt=0.0, lt=1.0)
    a = check_real("alpha", alpha, ge=-4.0, le=4.0)
    if kk == 0.0 or a == 0.0:
        raise ValueError(f"k and alpha must be non-zero, got k={kk!r}, alpha={a!r}")
    return FactorTF(kk, ((la, 1.0, xx * la, 1.0, a),))


def follc_characteristics(lam: float, x: float, alpha: float) -> dict[str, float]:
    """Zero, pole and mid frequencies, maximum phase and mid gain of a FOLLC.

    Parameters
    ----------
    lam : float
        Zero time constant, lam > 0.
    x : float
        Pole/zero time-constant ratio, 0 < x < 1.
    alpha : float
        Order (non-zero; negative for a lag).

    Returns
    -------
    dict of str to float
        ``w_zero`` = 1/lam, ``w_pole`` = 1/(x lam), ``w_m`` = 1/(lam sqrt x)
        (their geometric mean, where the phase is extreme), ``phi_m`` (deg)
        = alpha asin((1 - x)/(1 + x)) (8.3) and ``gain_m`` = x^(-alpha/2),
        the gain of ((lam s + 1)/(x lam s + 1))^alpha at w_m (8.2).

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    The book prints omega_m = sqrt(x)/lam; (8.2) and (8.3) hold only at
    1/(lam sqrt x) (docs/errata.md E8.1). Closed forms, O(1).

    References
    ----------
    Book §8.1, eqs. (8.2)-(8.3).
    """
    la = check_real("lam", lam, gt=0.0)
    xx = check_real("x", x, gt=0.0, lt=1.0)
    a = check_real("alpha", alpha)
    if a == 0.0:
        raise ValueError("alpha must be non-zero")
    return {
        "w_zero": 1.0 / la,
        "w_pole": 1.0 / (xx * la),
        "w_m": 1.0 / (la * math.sqrt(xx)),
        "phi_m": math.degrees(a * math.asin((1.0 - xx) / (1.0 + xx))),
        "gain_m": xx ** (-a / 2.0),
    }


def _point(z: Any) -> complex:
    try:
        zz = complex(z)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"z must be a complex number, got {z!r}") from exc
    if not (math.isfinite(zz.real) and math.isfinite(zz.imag)) or zz == 0:
        raise ValueError(f"z must be finite and non-zero, got {z!r}")
    return zz


def _g(alpha: float, rho: float, delta: float) -> float:
    c = math.cos(delta / alpha)
    return math.log(rho) + alpha * math.log(c) if c > 0 else -math.inf


def follc_alpha_min(z: complex) -> float:
    """Smallest lead order that can produce the design point z at one frequency.

    Parameters
    ----------
    z : complex
        Required value of ((lam j w + 1)/(x lam j w + 1))^alpha, the design
        point a_1 + j b_1 of (8.6).

    Returns
    -------
    float
        alpha_min, the root of rho cos^alpha(delta/alpha) = 1 on
        (2 delta/pi, inf) with z = rho e^(j delta) (8.10); ``inf`` if no
        lead reaches z (rho <= 1 or delta outside (0, pi)).

    Raises
    ------
    ValueError
        If z is zero or not finite.
    TypeError
        If z is not a number.

    Notes
    -----
    Every alpha > alpha_min gives 0 < x < 1 and lam > 0 by (8.7); at
    alpha_min, x = 0. Brent's method to 1e-14 relative; O(50) evaluations.

    References
    ----------
    Book §8.2, eqs. (8.8)-(8.10), Fig. 8.3.
    """
    zz = _point(z)
    rho, delta = abs(zz), cmath.phase(zz)
    if rho <= 1.0 or not 0.0 < delta < math.pi:
        return math.inf
    lo = 2.0 * delta / math.pi * (1.0 + 1e-13)
    hi = 2.0 * lo
    while _g(hi, rho, delta) <= 0.0:
        hi *= 2.0
        if hi > 1e8:  # pragma: no cover - rho > 1 guarantees a root
            return math.inf
    if _g(lo, rho, delta) >= 0.0:
        return lo
    return float(sopt.brentq(lambda a: _g(a, rho, delta), lo, hi, xtol=1e-15, rtol=1e-14))


def follc_from_point(z: complex, wc: float, alpha: float) -> tuple[float, float]:
    """(x, lam) of the lead ((lam s + 1)/(x lam s + 1))^alpha equal to z at j wc.

    Parameters
    ----------
    z : complex
        The design point a_1 + j b_1 of (8.6), e.g.
        exp(j(pi + phi_m))/(k' G(j wc)).
    wc : float
        The frequency, rad/s, wc > 0.
    alpha : float
        The order, alpha > 0.

    Returns
    -------
    (float, float)
        x and lam from (8.7) with a + j b = z^(1/alpha) (principal branch).

    Raises
    ------
    ValueError
        If z is outside the lead region of order alpha (alpha <=
        alpha_min, the branch of z^(1/alpha) wraps, or (8.7) gives x or
        lam outside 0 < x < 1, lam > 0); the message gives alpha_min.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    The result is verified by evaluating the compensator at j wc again
    (relative error <= 1e-9), which catches the wrapped-angle solutions of
    the literal formulas (docs/errata.md E8.7). O(1).

    References
    ----------
    Book §8.2, eqs. (8.6)-(8.7).
    """
    zz = _point(z)
    w = check_real("wc", wc, gt=0.0)
    a = check_real("alpha", alpha, gt=0.0)
    delta = cmath.phase(zz)
    amin = follc_alpha_min(zz)
    why = f"(alpha_min = {amin:.6g} for this point)"
    if not 0.0 < delta / a < math.pi / 2:
        raise ValueError(
            f"the design point {zz:.6g} is not in the lead region of order alpha = {a:g}: "
            f"its angle {math.degrees(delta):.4g} deg over alpha is not in (0, 90) deg {why}"
        )
    ab = cmath.exp(cmath.log(zz) / a)
    ar, bi = ab.real, ab.imag
    den = ar * (ar - 1.0) + bi * bi
    x = (ar - 1.0) / den if den != 0 else math.nan
    lam = den / (bi * w) if bi != 0 else math.nan
    if not (0.0 < x < 1.0 and lam > 0.0 and math.isfinite(lam)):
        raise ValueError(
            f"alpha = {a:g} is outside the lead region of the design point {zz:.6g}: "
            f"(8.7) gives x = {x:.4g}, lam = {lam:.4g} {why}"
        )
    back = complex(follc(1.0, lam, x, a)(1j * w))
    if abs(back - zz) > 1e-9 * abs(zz):
        raise ValueError(  # pragma: no cover - guarded by the angle test above
            f"the closed form for alpha = {a:g} does not reproduce the design point {why}"
        )
    return float(x), float(lam)


def _hf(alpha: float, z: complex, wc: float, sign: float) -> float:
    """log of the high-frequency gain factor x^(-sign alpha) (sign +1 lead, -1 lag)."""
    try:
        x, _lam = follc_from_point(z, wc, alpha)
    except ValueError:
        return math.inf
    return -sign * alpha * math.log(x)


def _choose_alpha(
    z: complex, wc: float, sign: float, alpha: Any, alpha_max: float, x_min: float
) -> tuple[float, str]:
    """The order: given, the flattest ("flat") or the least high-frequency gain (None)."""
    amin = follc_alpha_min(z)
    if not math.isfinite(amin):
        return math.nan, (
            "no lead of any order reaches the design point "
            "(|z| <= 1 or its angle is not in (0, 180) deg)"
        )
    if isinstance(alpha, str):
        check_option("alpha", alpha, ("flat",))
    elif alpha is not None:
        a = check_real("alpha", alpha, gt=0.0, le=4.0)
        if a <= amin:
            return math.nan, (
                f"no FOLLC of order {a:g} meets the specifications: the order must exceed "
                f"alpha_min = {amin:.6g}"
            )
        return a, ""
    if amin >= alpha_max:
        return math.nan, (
            f"no FOLLC of order <= alpha_max = {alpha_max:g} meets the specifications "
            f"(alpha_min = {amin:.6g})"
        )

    def xs(a: float) -> float:
        try:
            return follc_from_point(z, wc, a)[0] - x_min
        except ValueError:
            return -math.inf

    # the smallest order with x >= x_min (x grows with alpha on the lead region)
    lo, hi = amin * (1 + 1e-12), alpha_max
    if xs(hi) < 0:
        return math.nan, (f"x >= x_min = {x_min:g} needs an order above alpha_max = {alpha_max:g}")
    a_flat = lo if xs(lo) >= 0 else float(sopt.brentq(xs, lo, hi, xtol=1e-14, rtol=1e-13))
    if alpha == "flat" or sign < 0:
        # a lag's high-frequency gain k' x^alpha falls with x: the flattest
        # admissible order is also the one of least high-frequency gain
        return a_flat, ""
    r = sopt.minimize_scalar(
        lambda a: _hf(a, z, wc, sign),
        bounds=(a_flat, alpha_max),
        method="bounded",
        options={"xatol": 1e-10},
    )
    best = float(r.x)
    for cand in (a_flat, alpha_max):
        if _hf(cand, z, wc, sign) < _hf(best, z, wc, sign):
            best = cand
    return best, ""


def tune_follc(
    plant: Any,
    Kss: float,
    wc: float,
    pm: float,
    *,
    alpha: float | str | None = None,
    lag: str = "inverse",
    alpha_max: float = 2.0,
    x_min: float = 1e-4,
) -> TuningResult:
    """FO lead or lag compensator from error constant, crossover and margin.

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction
        Plant G(s) of type n (n integrators; fractional types allowed),
        e.g. ``"2/(s(0.5s+1))"``.
    Kss : float
        Error constant lim s^n C(s) G(s) (K_p, K_v, K_a for n = 0, 1, 2),
        same sign as the plant's low-frequency gain (8.5).
    wc : float
        Gain-crossover frequency omega_cg, rad/s, wc > 0.
    pm : float
        Phase margin in degrees, 0 < pm < 180.
    alpha : float, "flat" or None, default None
        The order |alpha| (0 < alpha <= 4); ``"flat"``: the smallest order
        with x >= x_min (the book's flat-phase rule); None: the order in
        (alpha_min, alpha_max] that minimizes the compensator's
        high-frequency gain subject to the specifications and x >= x_min.
    lag : {"inverse", "literal"}, default "inverse"
        Lag design: the inverse of a lead for the inverse target (keeps
        K_ss), or the book's (8.11)-(8.12) with K_lag = 1/(k'|G|)^2 (changes
        K_ss; see Notes).
    alpha_max : float, default 2
        Largest order searched when ``alpha`` is not given, > 0.
    x_min : float, default 1e-4
        Smallest admissible x (bounds lam, which grows without bound as
        x -> 0), 0 < x_min < 1.

    Returns
    -------
    TuningResult
        ``controller = follc(k, lam, x, alpha)`` (alpha < 0 for a lag, k
        includes K_lag); ``params`` keys ``k``, ``lam``, ``x``, ``alpha``;
        ``achieved`` re-measured on the exact response of C G: ``stable``,
        ``gm``, ``pm``, ``wcg``, ``wcp``, ``flatness`` (at wc), ``ms``,
        ``mt``, ``Kss`` (lim s^n C G), ``hf_gain`` (|C(j inf)|) and
        ``alpha_min``. ``success`` when the loop is stable, its gain
        crossover is wc (1e-6 relative), the phase margin holds to 1e-6
        deg and K_ss to 1e-9 relative; otherwise the message gives the
        reason (for example the order needed for the phase margin).

    Raises
    ------
    ValueError
        If an argument is out of range, the plant's response at wc is not
        finite or K_ss has the wrong sign.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    k' = K_ss/k with G ~ k s^-n at s -> 0 (8.5); the design point is
    z = e^(j(pi + phi_m))/(k' G(j wc)) (8.6). A lead is used when its
    angle is positive (pi + arg G < phi_m), a lag otherwise (§8.2). With
    ``lag="inverse"`` the lead is designed for 1/z and its order negated:
    exact for every admissible order, K_ss kept. With ``lag="literal"`` the
    auxiliary lead targets magnitude 1/(k'|G(j wc)|) and phase
    pi + arg G - phi_m (8.11), and K_lag restores the crossover (8.12); it
    exists only when k'|G(j wc)| < 1 and gives K_ss = K_lag k' k
    (docs/errata.md E8.5), which the result reports as a failed K_ss
    specification. Cost: closed forms plus a scalar root and minimum
    search over alpha (O(100) evaluations), then the re-measurement
    (~0.1 s).

    References
    ----------
    Book §8.2, eqs. (8.5)-(8.12); §8.3 (example); docs/errata.md E8.1,
    E8.3-E8.5.
    """
    g = as_plant(plant)
    w = check_real("wc", wc, gt=0.0)
    p = check_real("pm", pm, gt=0.0, lt=180.0)
    kss = check_real("Kss", Kss)
    variant = check_option("lag", lag, ("inverse", "literal"))
    amax = check_real("alpha_max", alpha_max, gt=0.0, le=4.0)
    xmin = check_real("x_min", x_min, gt=0.0, lt=1.0)
    if alpha is not None and not isinstance(alpha, str):
        check_real("alpha", alpha, gt=0.0, le=4.0)
    elif isinstance(alpha, str):
        check_option("alpha", alpha, ("flat",))
    Gw = complex(g(1j * w))
    if not (math.isfinite(abs(Gw)) and Gw != 0):
        raise ValueError(f"the plant has no finite, non-zero response at wc = {w:g}")
    _n, k = plant_low_frequency(g)
    kp = kss / k
    if not kp > 0:
        raise ValueError(
            f"Kss must have the sign of the plant's low-frequency gain {k:.6g}, got {kss!r}"
        )
    target = cmath.exp(1j * math.radians(180.0 + p)) / (kp * Gw)
    lead = cmath.phase(target) > 0
    K_lag = 1.0
    if lead:
        zd, sign = target, 1.0
    elif variant == "inverse":
        zd, sign = 1.0 / target, -1.0
    elif kp * abs(Gw) >= 1.0:
        params = {"k": kp, "lam": math.nan, "x": math.nan, "alpha": math.nan}
        why = (
            f"the literal K_lag variant needs k'|G(j wc)| < 1, here {kp * abs(Gw):.6g}; "
            "use lag='inverse'"
        )
        return TuningResult(FactorTF(kp), params, {}, False, f"lag (literal): {why}")
    else:
        phase_lag = (
            math.pi + float(loop_phase(FactorTF(1.0, (), g), np.array([w]))[0]) - math.radians(p)
        )
        zd = cmath.rect(1.0 / (kp * abs(Gw)), phase_lag)
        sign = -1.0
        K_lag = 1.0 / (kp * abs(Gw)) ** 2
    amin = follc_alpha_min(zd)
    a, why = _choose_alpha(zd, w, sign, alpha, amax, xmin)
    kind = "lead" if lead else f"lag ({variant})"
    if not math.isfinite(a):
        params = {"k": kp * K_lag, "lam": math.nan, "x": math.nan, "alpha": math.nan}
        return TuningResult(
            FactorTF(kp * K_lag), params, {"alpha_min": amin}, False, f"{kind}: {why}"
        )
    x, lam = follc_from_point(zd, w, a)
    C = follc(kp * K_lag, lam, x, sign * a)
    ach = measure_factor_loop(C * g, w)
    ach["Kss"] = float(kp * K_lag * k)
    ach["hf_gain"] = float(C.high_frequency_gain())
    ach["alpha_min"] = float(amin)
    params = {"k": kp * K_lag, "lam": lam, "x": x, "alpha": sign * a}
    reasons = _check(ach, C * g, w, p, kss)
    if reasons:
        return TuningResult(C, params, ach, False, f"{kind}: " + "; ".join(reasons))
    return TuningResult(
        C, params, ach, True, f"{kind} compensator of order {a:.6g} (alpha_min = {amin:.6g})"
    )


def _check(ach: dict[str, float], L: FactorTF, wc: float, pm: float, kss: float) -> list[str]:
    out = []
    if not ach["stable"]:
        out.append("the closed loop is not stable")
    mag = abs(complex(L(1j * wc)))
    pm_wc = (math.degrees(float(loop_phase(L, np.array([wc]))[0])) + 360.0) % 360.0 - 180.0
    if abs(mag - 1.0) > 1e-9:
        out.append(f"|L(j wc)| = {mag:.9g}, not 1")
    elif abs(pm_wc - pm) > 1e-6:
        out.append(f"the phase margin at wc is {pm_wc:.6g} deg, not {pm:g}")
    elif not abs(ach["wcp"] - wc) <= 1e-6 * wc:
        out.append(f"another gain crossover ({ach['wcp']:.6g} rad/s) sets the phase margin")
    if abs(ach["Kss"] - kss) > 1e-9 * abs(kss):
        out.append(f"K_ss is {ach['Kss']:.6g}, not {kss:g} (the literal K_lag changes it)")
    return out
