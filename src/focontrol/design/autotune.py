"""Relay auto-tuning of a PI^lambda D^mu built from FO lead-lag terms (Book Chapter 9).

The controller (9.1) is C(s) = k' ((lambda_1 s + 1)/s)^lambda
((lambda_2 s + 1)/(x lambda_2 s + 1))^mu. The procedure of §9.3-9.4:

1. relay tests with an artificial delay, iterated (9.6) until the
   oscillation is at the target crossover omega_cg (:func:`relay_test`);
   |G| and arg G at each oscillation from (9.4)-(9.5);
2. the plant's phase slope v from the last two relay points (9.7);
3. the lag part PI^lambda cancels that slope: lambda_1 = 1/omega (9.11,
   with the sign of (9.10) corrected) and lambda = -2 v omega (9.12);
4. the lead part PD^mu with k' = 1 meets crossover and phase margin on
   G_flat = G PI^lambda (9.13) with the smallest order giving x > 0,
   found by the root of rho cos^mu(delta/mu) = 1 instead of the book's
   fixed-step scan, with branch and positivity guards (docs/errata.md E8.7).

The designed loop is then re-measured on the plant's exact response, and
the gap between the relay estimates and the true G(j omega_u) is reported.
"""

from __future__ import annotations

import cmath
import math
from typing import Any

import numpy as np

from .._validation import check_real
from ..lti.fotf import FOTF
from ._factor_loop import loop_phase, measure_factor_loop
from ._specs import as_plant
from .factor_tf import FactorTF
from .follc import _choose_alpha, follc_from_point
from .relay import RelayResult, relay_test
from .result import TuningResult

__all__ = ["autotune_fopid", "fopid_lead_lag", "fopid_standard", "lead_lag_standard_form"]


def fopid_lead_lag(k: float, lam1: float, lam: float, lam2: float, x: float, mu: float) -> FactorTF:
    """PI^lambda D^mu in the FO lead-lag form of Book (9.1).

    k ((lam1 s + 1)/s)^lam ((lam2 s + 1)/(x lam2 s + 1))^mu.

    Parameters
    ----------
    k : float
        Gain k' = K_c x^mu (non-zero).
    lam1 : float
        Time constant of the PI^lambda zero, lam1 > 0.
    lam : float
        Integral order, 0 <= lam <= 2.
    lam2 : float
        Time constant of the PD^mu zero, lam2 > 0.
    x : float
        Pole/zero ratio of the lead term, 0 < x < 1.
    mu : float
        Derivative order, 0 <= mu <= 2.

    Returns
    -------
    FactorTF
        The exact controller (9.1).

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    Exact; O(1) per frequency.

    References
    ----------
    Book §9.1, eqs. (9.1)-(9.3).
    """
    kk = check_real("k", k)
    l1 = check_real("lam1", lam1, gt=0.0)
    la = check_real("lam", lam, ge=0.0, le=2.0)
    l2 = check_real("lam2", lam2, gt=0.0)
    xx = check_real("x", x, gt=0.0, lt=1.0)
    m = check_real("mu", mu, ge=0.0, le=2.0)
    if kk == 0.0:
        raise ValueError("k must be non-zero")
    return FactorTF(kk, ((l1, 1.0, 1.0, 0.0, la), (l2, 1.0, xx * l2, 1.0, m)))


def fopid_standard(Kp: float, Ti: float, lam: float, Td: float, N: float, mu: float) -> FactorTF:
    """Standard PI^lambda D^mu Kp (1 + 1/(Ti s))^lam (1 + Td s/(1 + Td s/N))^mu.

    Parameters
    ----------
    Kp : float
        Proportional gain (non-zero).
    Ti : float
        Integral time, Ti > 0.
    lam : float
        Integral order, 0 <= lam <= 2.
    Td : float
        Derivative time, Td > 0.
    N : float
        Derivative filter ratio, N > 0.
    mu : float
        Derivative order, 0 <= mu <= 2.

    Returns
    -------
    FactorTF
        The exact controller (9.14), as
        Kp ((Ti s + 1)/(Ti s))^lam ((Td (1 + 1/N) s + 1)/(Td s/N + 1))^mu.

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    Exact; O(1) per frequency.

    References
    ----------
    Book §9.5, eqs. (9.14)-(9.15).
    """
    kp = check_real("Kp", Kp)
    ti = check_real("Ti", Ti, gt=0.0)
    la = check_real("lam", lam, ge=0.0, le=2.0)
    td = check_real("Td", Td, gt=0.0)
    n = check_real("N", N, gt=0.0)
    m = check_real("mu", mu, ge=0.0, le=2.0)
    if kp == 0.0:
        raise ValueError("Kp must be non-zero")
    return FactorTF(kp, ((ti, 1.0, ti, 0.0, la), (td * (1 + 1 / n), 1.0, td / n, 1.0, m)))


def lead_lag_standard_form(
    k: float, lam1: float, lam: float, lam2: float, x: float, mu: float
) -> dict[str, float]:
    """Parameters of the standard form (9.14) equal to the lead-lag form (9.1).

    Parameters
    ----------
    k, lam1, lam, lam2, x, mu : float
        The arguments of :func:`fopid_lead_lag`.

    Returns
    -------
    dict of str to float
        ``Kp`` = k lam1^lam, ``Ti`` = lam1, ``lam``, ``Td`` = lam2 (1 - x),
        ``N`` = (1 - x)/x, ``mu``: the arguments of :func:`fopid_standard`.

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    The book prints K_p = k' lam1^(-lam); matching (9.15) with (9.1) gives
    k' lam1^(+lam) (docs/errata.md E8.8), which the tests confirm by
    evaluating both forms. O(1).

    References
    ----------
    Book §9.5, eqs. (9.14)-(9.15).
    """
    fopid_lead_lag(k, lam1, lam, lam2, x, mu)  # validates
    return {
        "Kp": float(k) * float(lam1) ** float(lam),
        "Ti": float(lam1),
        "lam": float(lam),
        "Td": float(lam2) * (1.0 - float(x)),
        "N": (1.0 - float(x)) / float(x),
        "mu": float(mu),
    }


def _fail(msg: str, relay: RelayResult | None) -> TuningResult:
    params = dict.fromkeys(("k", "lam1", "lam", "lam2", "x", "mu"), math.nan)
    ach: dict[str, float] = {}
    if relay is not None:
        ach = {"wu": relay.wu, "relay_gain": relay.gain, "relay_phase": relay.phase}
    return TuningResult(FactorTF(1.0), params, ach, False, msg)


def autotune_fopid(
    plant: Any,
    wc: float,
    pm: float,
    *,
    d: float = 1.0,
    delays: tuple[float, float] | None = None,
    hysteresis: float = 0.0,
    tol: float = 1e-3,
    zero_at: str = "wu",
    mu: float | None = None,
    x_min: float = 1e-4,
    pm_tol: float = 5.0,
    wc_tol: float = 0.1,
) -> TuningResult:
    """Relay auto-tuning of PI^lambda D^mu for crossover wc and phase margin pm.

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction
        The plant (simulated in the relay tests, and its exact response used
        to re-measure the design).
    wc : float
        Target gain crossover omega_cg, rad/s, wc > 0.
    pm : float
        Phase margin, degrees, 0 < pm < 180.
    d : float, default 1
        Relay amplitude, d > 0.
    delays : (float, float), optional
        Starting artificial delays (theta(-1), theta(0)) of the iteration
        (9.6); default (0, 0.2/wc).
    hysteresis : float, default 0
        Relay hysteresis, >= 0.
    tol : float, default 1e-3
        Relative tolerance on the oscillation frequency, 0 < tol < 1.
    zero_at : {"wu", "wc"}, default "wu"
        Frequency omega used in lambda_1 = 1/omega and (9.12): the measured
        oscillation (Book §9.3) or the specification (what Book §17.3 does).
    mu : float, optional
        Fixed derivative order; default the smallest order with x >= x_min
        (the flattest phase, §9.4).
    x_min : float, default 1e-4
        Smallest admissible x of the lead term, 0 < x_min < 1.
    pm_tol : float, default 5
        Largest deviation (degrees) of the exact loop's phase margin from
        ``pm`` for ``success``.
    wc_tol : float, default 0.1
        Largest relative deviation of the exact loop's crossover from
        ``wc`` for ``success``.

    Returns
    -------
    TuningResult
        ``controller = fopid_lead_lag(k, lam1, lam, lam2, x, mu)`` (k = 1);
        ``params`` with those keys (:func:`lead_lag_standard_form` converts them);
        ``achieved``: the exact loop's ``stable``, ``gm``, ``pm``, ``wcg``,
        ``wcp``, ``flatness`` (at w_u), ``ms``, ``mt``; the relay's ``wu``,
        ``delay``, ``slope`` (v, s), ``relay_gain``/``relay_phase`` (the
        estimates of |G| and arg G at w_u, ratio and degrees),
        ``gain_error_db`` and ``phase_error_deg`` (estimate minus the true
        value), and ``pm_relay`` (the margin the design gives on the relay
        data, pm by construction). ``success`` when the relay iteration
        converged, the loop is stable and the exact margin and crossover are
        within ``pm_tol`` and ``wc_tol``.

    Raises
    ------
    ValueError
        If an argument is out of range or the relay loop cannot oscillate.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    The design equations are met exactly on the relay data; the exact loop
    differs by the describing-function error of the estimates (reported)
    and by the finite-difference slope (9.7). Guards (docs/errata.md E8.6,
    E8.7): v >= 0 (no phase slope to cancel) and lambda > 2 are reported as
    failures; the lead order is the root of the region boundary, so the
    wrapped-angle solution with x ~ 1e-17 the literal step-scan finds is
    excluded, and the lead solution is checked by evaluating it again.
    Cost: the relay iteration (a few experiments of ~0.3 s) and one
    re-measurement.

    References
    ----------
    Book §9.2-9.5, eqs. (9.4)-(9.15); §17.3; docs/errata.md E8.6-E8.10.
    """
    g = as_plant(plant)
    w = check_real("wc", wc, gt=0.0)
    p = check_real("pm", pm, gt=0.0, lt=180.0)
    xm = check_real("x_min", x_min, gt=0.0, lt=1.0)
    ptol = check_real("pm_tol", pm_tol, gt=0.0)
    wtol = check_real("wc_tol", wc_tol, gt=0.0)
    if zero_at not in ("wu", "wc"):
        raise ValueError(f"zero_at must be 'wu' or 'wc', got {zero_at!r}")
    if mu is not None:
        check_real("mu", mu, gt=0.0, le=2.0)
    start = (0.0, 0.2 / w) if delays is None else delays
    r = relay_test(g, d=d, hysteresis=hysteresis, delay=start, wc=w, tol=tol)
    if not r.success:
        return _fail(f"relay iteration: {r.message}", r)
    (_t1, w1, _g1, p1), (_t2, wu, gu, pu) = r.history[-2], r.history[-1]
    if abs(wu - w1) <= 1e-9 * wu:
        return _fail("the last two relay frequencies coincide: the slope (9.7) is undefined", r)
    v = math.radians(pu - p1) / (wu - w1)
    return design_from_relay(
        g,
        wu,
        gu,
        pu,
        v,
        w,
        p,
        zero_at=zero_at,
        mu=mu,
        x_min=xm,
        pm_tol=ptol,
        wc_tol=wtol,
        relay=r,
    )


def design_from_relay(
    g: FOTF | None,
    wu: float,
    gain: float,
    phase: float,
    v: float,
    wc: float,
    pm: float,
    *,
    zero_at: str = "wu",
    lam: float | None = None,
    mu: float | None = None,
    x_min: float = 1e-4,
    pm_tol: float = 5.0,
    wc_tol: float = 0.1,
    relay: RelayResult | None = None,
) -> TuningResult:
    """Steps 3-4 of §9.4 from relay data (w_u, |G|, arg G in degrees, slope v)."""
    wz = wu if zero_at == "wu" else wc
    lam1 = 1.0 / wz
    la = -v * (1.0 + (lam1 * wz) ** 2) / lam1 if lam is None else float(lam)
    if not la > 0.0:
        return _fail(
            f"the plant's phase slope v = {v:.4g} s is not negative: PI^lambda has nothing to "
            "cancel (lambda <= 0)",
            relay,
        )
    if la > 2.0:
        return _fail(f"(9.12) gives lambda = {la:.4g} > 2: the plant's phase is too steep", relay)
    Gu = gain * cmath.exp(1j * math.radians(phase))
    pi_part = FactorTF(1.0, ((lam1, 1.0, 1.0, 0.0, la),))
    Gflat = Gu * complex(pi_part(1j * wu))
    z = cmath.exp(1j * math.radians(-180.0 + pm)) / Gflat
    m, why = _choose_alpha(z, wu, 1.0, "flat" if mu is None else mu, 2.0, x_min)
    if not math.isfinite(m):
        return _fail(f"lead part PD^mu: {why}", relay)
    x, lam2 = follc_from_point(z, wu, m)
    C = fopid_lead_lag(1.0, lam1, la, lam2, x, m)
    params = {"k": 1.0, "lam1": lam1, "lam": la, "lam2": lam2, "x": x, "mu": m}
    ach: dict[str, float] = {}
    Lr = complex(C(1j * wu)) * Gu
    ach["pm_relay"] = (math.degrees(cmath.phase(Lr)) + 360.0) % 360.0 - 180.0
    if relay is not None:
        ach.update(wu=relay.wu, delay=relay.delay)
    ach.update(slope=v, relay_gain=gain, relay_phase=phase)
    reasons = []
    if g is not None:
        Gt = complex(g(1j * wu))
        true_ph = math.degrees(float(loop_phase(FactorTF(1.0, (), g), np.array([wu]))[0]))
        ach["gain_error_db"] = 20 * math.log10(gain / abs(Gt))
        ach["phase_error_deg"] = (phase - true_ph + 180.0) % 360.0 - 180.0
        ach.update(measure_factor_loop(C * g, wu))
        if not ach["stable"]:
            reasons.append("the closed loop is not stable")
        if abs(ach["pm"] - pm) > pm_tol:
            reasons.append(
                f"the exact phase margin is {ach['pm']:.4g} deg, not {pm:g} +- {pm_tol:g}"
            )
        if not abs(ach["wcp"] - wc) <= wc_tol * wc:
            reasons.append(f"the exact crossover is {ach['wcp']:.4g} rad/s, not {wc:g}")
    if reasons:
        return TuningResult(C, params, ach, False, "; ".join(reasons))
    return TuningResult(
        C,
        params,
        ach,
        True,
        f"PI^{la:.4g} D^{m:.4g} from relay data at w_u = {wu:.6g} rad/s",
    )
