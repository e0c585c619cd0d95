"""FO PI from crossover and phase margin; Smith-predictor FO designs (Book Ch. 16).

:func:`tune_fopi_margins` is the canal design of §16.4.1: the FPI
C = (K_p s + K_i)/s^lambda meets G(j w_c) C(j w_c) = -e^{j phi_m} (16.10)
in closed form for every lambda (16.12), and lambda is chosen to maximize
the gain margin (Fig. 16.9); ``structure="pid"`` is the PID comparison of
§16.5.1 ((16.21)-(16.22), K_i swept for the largest gain margin).
:func:`tune_smith_predictor` gives the Smith-predictor designs of §16.7 for
a plant G_0' e^{-tau_0 s}: with X = e^{j phi_m}/G_0'(j w_c) (16.35) the
PI (16.34), FO integrator (16.38)-(16.40) and FO PI (16.41)-(16.43) meet
C(j w_c) = -X on the delay-free loop, optionally times the low-frequency
factor (s + eta)/s (the "-M" variants), and the delay limit tau_hat of
(16.47) -- the smallest plant delay above tau_0 that destabilizes the
predictor loop -- is computed exactly (Book §16.7).
:func:`smith_predictor` builds the closed loop (16.30).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._typing import ComplexArray, FloatArray
from .._validation import check_option, check_real
from ..lti.fotf import FOTF
from ._specs import as_plant, closed_loops, design_grid, loop_response, measure_loop
from .controllers import fopi, fopid, fpi
from .result import TuningResult

__all__ = ["smith_predictor", "tune_fopi_margins", "tune_smith_predictor"]


def _gm_rows(L: ComplexArray) -> FloatArray:
    """Smallest upper gain margin of each row of loop samples (grid estimate).

    Phase crossovers of the unwrapped phase through odd multiples of -pi,
    |L| interpolated in log; GM = min 1/|L| over crossovers with |L| < 1.
    """
    ph = np.unwrap(np.angle(L), axis=-1)
    u = (ph - math.pi) / (2 * math.pi)
    f = np.floor(u)
    cross = f[:, 1:] != f[:, :-1]
    mag = np.log(np.abs(L))
    # linear interpolation of log|L| at the crossing
    k = np.where(cross, np.maximum(f[:, 1:], f[:, :-1]), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        th = (k - u[:, :-1]) / (u[:, 1:] - u[:, :-1])
    th = np.clip(np.where(np.isfinite(th), th, 0.5), 0.0, 1.0)
    lm = mag[:, :-1] + th * (mag[:, 1:] - mag[:, :-1])
    gm = np.where(cross & (lm < 0.0), np.exp(-lm), np.inf)
    return np.asarray(np.min(gm, axis=1), dtype=float)


def _upper_gm(L: FOTF) -> tuple[float, float]:
    """Smallest gain margin > 1 of L (exact crossovers) and its frequency."""
    from ..analysis import stability_margins

    gm, _pm, _sm, wpc, _wgc, _wms = stability_margins(L, returnall=True)
    gm = np.asarray(gm, dtype=float)
    wpc = np.asarray(wpc, dtype=float)
    ok = gm > 1.0
    if not np.any(ok):
        return math.inf, math.nan
    i = int(np.argmin(np.where(ok, gm, np.inf)))
    return float(gm[i]), float(wpc[i])


def _stable_loop(L: FOTF) -> bool:
    from ..analysis import stability

    try:
        return bool(stability(closed_loops(L)[1]).stable)
    except ArithmeticError:
        return False


def _fpi_gains(G: complex, wc: float, pm: float, lam: float) -> tuple[float, float]:
    y = complex(np.exp(1j * (lam * math.pi / 2 + math.radians(pm)))) / G
    return -(wc ** (lam - 1.0)) * y.imag, -(wc**lam) * y.real


def tune_fopi_margins(
    plant: Any,
    wc: float,
    pm: float,
    *,
    lam: float | None = None,
    lam_range: tuple[float, float] = (0.01, 1.0),
    structure: str = "fpi",
) -> TuningResult:
    """FO PI (Kp s + Ki)/s^lam from crossover and phase margin, max GM.

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction
        Plant G(s) (delays allowed), e.g. ``"0.6*exp(-2.6s)/((1+10s)*(1+s))"``.
    wc : float
        Gain-crossover frequency in rad/s, wc > 0.
    pm : float
        Phase margin in degrees, 0 < pm < 180.
    lam : float, optional
        Fixed order (``structure="fpi"``), 0 < lam < 2; lam = 1 gives the
        PI of (16.12). None: the order in ``lam_range`` with the largest gain
        margin (Book Fig. 16.9).
    lam_range : (float, float), default (0.01, 1.0)
        Interval searched when ``lam`` is None, inside (0, 2).
    structure : {"fpi", "pid"}, default "fpi"
        "fpi": C = (Kp s + Ki)/s^lam (16.9); "pid": C = Kp + Ki/s + Kd s
        with Kp from (16.22) and Ki >= max(0, Ki_0) swept for the largest
        gain margin (§16.5.1).

    Returns
    -------
    TuningResult
        ``controller = fpi(Kp, Ki, lam)`` with ``params`` keys ``Kp``,
        ``Ki``, ``lam`` ("fpi"), or ``fopid(Kp, Ki, Kd, 1, 1)`` with keys
        ``Kp``, ``Ki``, ``Kd``, ``lam``, ``mu`` ("pid"). ``achieved``:
        ``stable``, ``gm`` (the smallest gain margin above 1 over all phase
        crossovers), ``wcg`` (its frequency), ``pm``, ``wcp``, ``flatness``,
        ``ms``, ``mt``. ``success`` when the loop is stable, the phase margin
        is met at ``wc`` (1e-6 deg) and Ki > 0; otherwise the message says why
        (for instance no order gives a positive integral gain at this
        crossover).

    Raises
    ------
    ValueError
        If an argument is out of range or G(j wc) is zero or infinite.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    (16.12): with Y = e^{j(lam pi/2 + phi_m)}/G(j wc), Ki = -wc^lam Re Y and
    Kp = -wc^(lam-1) Im Y, exact. The gain margin is estimated for all
    orders at once on a grid (100 orders x ~1000 frequencies, unwrapped
    phase through odd multiples of -180 deg, so a delay's repeated
    crossings are all seen), the best stable order is refined by Brent's
    method with the exact margins of :func:`focontrol.analysis.stability_margins`.
    Cost: one vectorized O(100 N) grid plus ~20 exact margin evaluations.
    Canal case (Book §16.4-§16.5, recomputed): lam* = 0.373, Kp = 3.209, Ki = 1.994,
    GM = 3.108 at 0.536 rad/s; the PI (lam = 1): 3.663, 0.2026, GM 2.402.

    References
    ----------
    Book §16.4.1, eqs. (16.8)-(16.12), Fig. 16.9; §16.5.1, eqs.
    (16.20)-(16.22); docs/errata.md E14.24.

    Examples
    --------
    >>> r = tune_fopi_margins("0.6*exp(-2.6s)/((1+10s)*(1+s))", 0.2, 60.0, lam=1.0)
    >>> round(r.params["Kp"], 4), round(r.params["Ki"], 4)
    (3.663, 0.2026)
    """
    g = as_plant(plant)
    w = check_real("wc", wc, gt=0.0)
    p = check_real("pm", pm, gt=0.0, lt=180.0)
    st = check_option("structure", structure, ("fpi", "pid"))
    G = complex(g(1j * w))
    if not (math.isfinite(abs(G)) and G != 0):
        raise ValueError(f"the plant has no finite, non-zero response at wc = {w:g}")
    wg = design_grid(g, w, lo=1e-3, hi=1e3, hi_lin=50.0)
    Gw = loop_response(g, wg)
    if st == "pid":
        return _tune_pid(g, G, w, p, wg, Gw)
    if lam is not None:
        lm = check_real("lam", lam, gt=0.0, lt=2.0)
        kp, ki = _fpi_gains(G, w, p, lm)
        return _fpi_result(g, kp, ki, lm, w, p, "lam fixed")
    try:
        lo, hi = lam_range
    except (TypeError, ValueError) as exc:
        raise TypeError(f"lam_range must be a pair (low, high), got {lam_range!r}") from exc
    lo = check_real("lam_range[0]", lo, gt=0.0, lt=2.0)
    hi = check_real("lam_range[1]", hi, gt=0.0, lt=2.0)
    if not lo < hi:
        raise ValueError(f"lam_range must have low < high, got {lam_range!r}")
    lams = np.linspace(lo, hi, 100)
    kps = np.empty(lams.size)
    kis = np.empty(lams.size)
    for i, lm in enumerate(lams):
        kps[i], kis[i] = _fpi_gains(G, w, p, float(lm))
    lw = np.log(1j * wg)
    C = (kps[:, None] * 1j * wg[None, :] + kis[:, None]) * np.exp(-lams[:, None] * lw[None, :])
    gms = _gm_rows(C * Gw[None, :])
    gms = np.where(kis > 0, gms, -np.inf)
    order = np.argsort(-gms)
    for i in order[:10]:
        if not math.isfinite(gms[i]) or gms[i] <= 0:
            break
        if not _stable_loop(fpi(float(kps[i]), float(kis[i]), float(lams[i])) * g):
            continue
        a, b = float(lams[max(i - 1, 0)]), float(lams[min(i + 1, lams.size - 1)])

        def neg_gm(x: float) -> float:
            kp, ki = _fpi_gains(G, w, p, x)
            if ki <= 0:
                return 0.0
            v = _upper_gm(fpi(kp, ki, x) * g)[0]
            return -min(v, 1e300)

        res = sopt.minimize_scalar(neg_gm, bounds=(a, b), method="bounded", options={"xatol": 1e-6})
        lm = float(res.x)
        if -float(res.fun) < -neg_gm(float(lams[i])):
            lm = float(lams[i])
        kp, ki = _fpi_gains(G, w, p, lm)
        return _fpi_result(g, kp, ki, lm, w, p, f"lam = {lm:.6g} maximizes the gain margin")
    return TuningResult(
        fpi(0.0, 0.0, 1.0),
        {"Kp": math.nan, "Ki": math.nan, "lam": math.nan},
        {},
        False,
        f"no order in [{lo:g}, {hi:g}] gives a positive integral gain and a stable loop "
        f"for wc = {w:g}, pm = {p:g}",
    )


def _fpi_result(
    g: FOTF, kp: float, ki: float, lam: float, wc: float, pm: float, msg: str
) -> TuningResult:
    C = fpi(kp, ki, lam)
    ach = measure_loop(C * g, wc=wc, upper_gm=True)
    reasons = []
    if ki <= 0:
        reasons.append(f"the integral gain is {ki:.4g} <= 0 (no integral action)")
    if not ach["stable"]:
        reasons.append("the closed loop is not stable")
    if not abs(ach["pm"] - pm) <= 1e-6 or not abs(ach["wcp"] - wc) <= 1e-6 * wc:
        reasons.append(
            f"the loop crosses 0 dB at {ach['wcp']:.6g} rad/s with {ach['pm']:.6g} deg "
            f"(the design point {wc:g} rad/s is not the reported crossover)"
        )
    ok = not reasons
    if reasons:
        msg += "; but " + "; ".join(reasons)
    return TuningResult(C, {"Kp": kp, "Ki": ki, "lam": lam}, ach, ok, msg)


def _tune_pid(
    g: FOTF, G: complex, wc: float, pm: float, wg: FloatArray, Gw: ComplexArray
) -> TuningResult:
    v = 1j * complex(np.exp(1j * math.radians(pm))) / G
    kp = -v.imag
    rhs = -wc * v.real  # Ki - wc^2 Kd
    k0 = max(0.0, rhs)
    span = 10.0 * max(abs(rhs), abs(kp) * wc, 1e-12)
    kis = k0 + np.linspace(0.0, span, 401)[1:]
    kds = (kis - rhs) / wc**2
    s = 1j * wg
    L = (kp + kis[:, None] / s[None, :] + kds[:, None] * s[None, :]) * Gw[None, :]
    gms = _gm_rows(L)
    order = np.argsort(-gms)
    for i in order[:10]:
        if not math.isfinite(gms[i]):
            break
        ki, kd = float(kis[i]), float(kds[i])
        if not _stable_loop(fopid(kp, ki, kd) * g):
            continue
        a, b = float(kis[max(i - 1, 0)]), float(kis[min(i + 1, kis.size - 1)])

        def neg_gm(x: float) -> float:
            val = _upper_gm(fopid(kp, x, (x - rhs) / wc**2) * g)[0]
            return -min(val, 1e300)

        res = sopt.minimize_scalar(neg_gm, bounds=(a, b), method="bounded", options={"xatol": 1e-8})
        ki = float(res.x) if -float(res.fun) >= -neg_gm(ki) else ki
        kd = (ki - rhs) / wc**2
        C = fopid(kp, ki, kd)
        ach = measure_loop(C * g, wc=wc, upper_gm=True)
        ok = bool(ach["stable"]) and abs(ach["pm"] - pm) <= 1e-6 and kd >= 0
        msg = f"Ki = {ki:.6g} maximizes the gain margin (Ki - wc^2 Kd = {rhs:.6g} fixed)"
        if not ok:
            msg += "; but the re-measured loop does not meet the specifications"
        params = {"Kp": kp, "Ki": ki, "Kd": kd, "lam": 1.0, "mu": 1.0}
        return TuningResult(C, params, ach, ok, msg)
    return TuningResult(
        fopid(0.0, 0.0, 0.0),
        {"Kp": kp, "Ki": math.nan, "Kd": math.nan, "lam": 1.0, "mu": 1.0},
        {},
        False,
        "no Ki >= 0 gives a stable PID loop with these specifications",
    )


def smith_predictor(controller: Any, model: Any, plant: Any = None) -> FOTF:
    """Closed loop of a Smith predictor, reference to output (16.30).

    Parameters
    ----------
    controller : FOTF or str
        Primary controller C(s).
    model : FOTF or str
        Plant model G_0 = G_0' exp(-tau_0 s) used by the predictor (its
        input-output delay is tau_0; no loop delays).
    plant : FOTF or str, optional
        True plant G = G' exp(-tau s); default: the model (nominal case).

    Returns
    -------
    FOTF
        M = C G / (1 + C (G - G_0 + G_0')); nominally
        C G_0' exp(-tau_0 s)/(1 + C G_0') (16.32).

    Raises
    ------
    ValueError
        If the model has loop delays.
    TypeError
        If an argument is not a model.

    Notes
    -----
    Exact FOTF algebra; a delay mismatch gives a characteristic
    quasi-polynomial with several delays (handled by
    :func:`focontrol.analysis.stability` and the time responses). O(terms).

    References
    ----------
    Book §16.6.2, eqs. (16.29)-(16.33), (16.47).
    """
    c = as_plant(controller, "controller")
    g0 = as_plant(model, "model")
    if g0.has_loop_delay():
        raise ValueError("model must be G_0' exp(-tau_0 s) without loop delays")
    g = g0 if plant is None else as_plant(plant)
    g0p = FOTF(g0.num, None, g0.den)
    if plant is None:
        return c * g0p * FOTF(1.0, None, 1.0, None, delay=g0.delay) / (1 + c * g0p)
    return c * g / (1 + c * (g - g0 + g0p))


def _delay_limit(c: FOTF, g0p: FOTF, tau0: float, wref: float) -> float:
    """Smallest plant delay > tau0 destabilizing the nominal-model predictor (16.47)."""
    w = wref * np.logspace(-5, 4, 9001)

    def z_of(x: FloatArray) -> ComplexArray:
        L = np.asarray(c(1j * x), dtype=complex) * np.asarray(g0p(1j * x), dtype=complex)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.asarray(-(1.0 + L) / L + np.exp(-1j * x * tau0), dtype=complex)

    def f(x: float) -> float:
        return float(np.abs(z_of(np.array([x])))[0]) - 1.0

    vals = np.abs(z_of(w)) - 1.0
    ok = np.isfinite(vals)
    idx = np.flatnonzero(ok[1:] & ok[:-1] & (np.sign(vals[1:]) != np.sign(vals[:-1])))
    best = math.inf
    for i in idx:
        x = float(sopt.brentq(f, w[i], w[i + 1], xtol=1e-15, rtol=1e-14))
        zz = complex(z_of(np.array([x]))[0])
        base = float(np.remainder(-np.angle(zz), 2 * math.pi)) / x
        period = 2 * math.pi / x
        k = max(0, math.ceil((tau0 - base) / period - 1e-12))
        tau = base + k * period
        if tau <= tau0 * (1 + 1e-12):
            tau += period
        best = min(best, tau)
    return best


def _step_metrics(m: FOTF, u: FOTF, tau0: float, tfinal: float) -> tuple[float, float, float]:
    """(overshoot %, settling time (5 %, from the step), u_max) of the SP loop."""
    from ..analysis import step_response

    # the default responses: grid from the loop's dynamics, error <= 1e-3 of the
    # response whatever tfinal (a fixed 4001-point first-order grid drifted with it)
    ry = step_response(m, tfinal)
    t = np.asarray(ry.time, dtype=float)
    y = np.asarray(ry.outputs, dtype=float)
    uu = np.asarray(step_response(u, t).outputs, dtype=float)
    yf = 1.0
    over = max(0.0, float(np.max(y)) - yf) * 100.0
    out = np.flatnonzero(np.abs(y - yf) > 0.05 * abs(yf))
    ts = float(t[out[-1] + 1]) if out.size and out[-1] + 1 < t.size else math.inf
    return over, ts + tau0, float(np.max(np.abs(uu[1:])))


def tune_smith_predictor(
    plant: Any,
    wc: float,
    pm: float,
    *,
    structure: str = "fpi",
    lam: float | None = None,
    eta: float = 0.0,
    lam_range: tuple[float, float] = (0.1, 1.0),
    settling_time: float | None = None,
    tfinal: float | None = None,
) -> TuningResult:
    """Smith-predictor PI, FO integrator or FO PI from wc and pm (§16.7).

    Parameters
    ----------
    plant : FOTF or str
        Model G_0' exp(-tau_0 s) (rational or FO part times an input-output
        delay), e.g. ``"1.11*exp(-550s)/((1+1250s)*(1+50s))"``.
    wc : float
        Gain-crossover frequency of the delay-free loop C G_0', rad/s.
    pm : float
        Phase margin in degrees, 0 < pm < 180.
    structure : {"pi", "fi", "fpi"}, default "fpi"
        "pi": Kp + Ki/s (16.34); "fi": Ki/s^lam with lam fixed by the specs
        (16.40); "fpi": Kp + Ki/s^lam (16.43).
    lam : float, optional
        Order of the "fpi" controller, 0 < lam < 2. None: the order in
        ``lam_range`` with the largest delay limit, subject to
        ``settling_time`` if given.
    eta : float, default 0
        Low-frequency factor (s + eta)/s appended after the design (the
        book's "-M" variants, with mu = eta), eta >= 0.
    lam_range : (float, float), default (0.1, 1.0)
        Orders scanned (step 0.05) when ``lam`` is None.
    settling_time : float, optional
        Largest admissible 5 % settling time (s, from the step, delay
        included) when ``lam`` is None.
    tfinal : float, optional
        Horizon of the nominal step simulation used for ``overshoot``,
        ``settling_time`` and ``u_max``; default 3 * settling_time when that
        is given, else no simulation.

    Returns
    -------
    TuningResult
        ``controller`` = ``fopi(Kp, Ki, lam, eta=eta)`` (keys ``Kp``, ``Ki``,
        ``lam``, ``eta``; Kp = 0 for "fi", lam = 1 for "pi"). ``achieved``
        on the delay-free design loop C G_0' (the nominal predictor's
        characteristic equation): ``stable``, ``gm``, ``pm``, ``wcg``,
        ``wcp``, ``flatness``, ``ms``, ``mt``; ``delay_limit`` (tau_hat, s)
        and, with a simulation, ``overshoot`` (%), ``settling_time`` (s) and
        ``u_max`` of the nominal unit step. ``success`` when the nominal loop
        is stable, the margin holds (without a factor eta) and any settling
        constraint is met.

    Raises
    ------
    ValueError
        If the model has loop delays or the arguments are out of range (an
        impossible "fi" design -- required phase not in (0, pi] -- returns
        ``success=False`` with the reason).
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    X = e^{j phi_m}/G_0'(j wc) (16.35): "pi" Kp = -Re X, Ki = wc Im X;
    "fi" lam = (2/pi)(pi - arg X), Ki = wc^lam |X|; "fpi"
    Kp = -Re X - cot(pi lam/2) Im X, Ki = wc^lam Im X/sin(pi lam/2).
    tau_hat: with L = C G_0', the characteristic equation of (16.47) has a
    root j w when z(w) = -(1 + L)/L + e^{-j w tau_0} has |z| = 1; the
    crossing frequencies are bracketed on a 9001-point log grid and refined
    by Brent's method, and tau = (-arg z + 2 pi k)/w (Book
    eq. (16.47)). IMCP case (Book §16.9, recomputed): SP-PI 2.2612 + 0.004849/s,
    tau_hat 1235.8 s; SP-FI lam 0.4513, Ki 0.1994; SP-FPI (lam 0.2)
    Kp -3.708, Ki 1.894.

    References
    ----------
    Book §16.6.2-16.7, eqs. (16.29)-(16.47); §16.9; docs/errata.md
    E14.28-E14.31.
    """
    g0 = as_plant(plant)
    if g0.has_loop_delay():
        raise ValueError("plant must be G_0' exp(-tau_0 s) without loop delays")
    w = check_real("wc", wc, gt=0.0)
    p = check_real("pm", pm, gt=0.0, lt=180.0)
    st = check_option("structure", structure, ("fi", "fpi", "pi"))
    e = check_real("eta", eta, ge=0.0)
    ts_max = None if settling_time is None else check_real("settling_time", settling_time, gt=0.0)
    tf = None if tfinal is None else check_real("tfinal", tfinal, gt=0.0)
    if tf is None and ts_max is not None:
        tf = 3.0 * ts_max
    tau0 = g0.delay
    g0p = FOTF(g0.num, None, g0.den)
    G = complex(g0p(1j * w))
    if not (math.isfinite(abs(G)) and G != 0):
        raise ValueError(f"the plant has no finite, non-zero response at wc = {w:g}")
    X = complex(np.exp(1j * math.radians(p))) / G

    def build(lm: float) -> tuple[float, float, float]:
        if st == "pi":
            return -X.real, w * X.imag, 1.0
        if st == "fi":
            return 0.0, w**lm * abs(X), lm
        sn = math.sin(math.pi * lm / 2)
        return -X.real - math.cos(math.pi * lm / 2) / sn * X.imag, w**lm * X.imag / sn, lm

    if st == "fi":
        ang = math.atan2(X.imag, X.real)
        if not 0.0 < ang <= math.pi:
            return TuningResult(
                fopi(0.0, 0.0, 1.0, eta=e),
                {"Kp": 0.0, "Ki": math.nan, "lam": math.nan, "eta": e},
                {},
                False,
                f"the FO integrator cannot meet pm = {p:g} at wc = {w:g}: it would need "
                f"arg X = {math.degrees(ang):.4g} deg in (0, 180], i.e. an order in [0, 2)",
            )
        lam_v = 2.0 / math.pi * (math.pi - ang)
    elif st == "pi":
        lam_v = 1.0
    elif lam is not None:
        lam_v = check_real("lam", lam, gt=0.0, lt=2.0)
    else:
        lam_v = _scan_sp(build, g0p, tau0, w, e, lam_range, ts_max, tf)
        if not math.isfinite(lam_v):
            return TuningResult(
                fopi(0.0, 0.0, 1.0, eta=e),
                {"Kp": math.nan, "Ki": math.nan, "lam": math.nan, "eta": e},
                {},
                False,
                "no order in lam_range gives a stable predictor loop"
                + ("" if ts_max is None else f" settling within {ts_max:g} s"),
            )
    kp, ki, lm = build(lam_v)
    C = fopi(kp, ki, lm, eta=e)
    ach = measure_loop(C * g0p, wc=w, upper_gm=True)
    ach["delay_limit"] = _delay_limit(C, g0p, tau0, w) if ach["stable"] else math.nan
    reasons = []
    if tf is not None and ach["stable"]:
        m = C * g0p / (1 + C * g0p)
        u = C / (1 + C * g0p)
        ach["overshoot"], ach["settling_time"], ach["u_max"] = _step_metrics(m, u, tau0, tf)
        if ts_max is not None and ach["settling_time"] > ts_max:
            reasons.append(f"settling time {ach['settling_time']:.5g} s > {ts_max:g} s")
    if not ach["stable"]:
        reasons.append("the nominal predictor loop is not stable")
    if e == 0.0 and not abs(ach["pm"] - p) <= 1e-6:
        reasons.append(f"phase margin {ach['pm']:.6g} deg, not {p:g}")
    msg = f"{st} design, lam = {lm:.6g}, tau_hat = {ach['delay_limit']:.6g} s"
    if reasons:
        msg += "; but " + "; ".join(reasons)
    return TuningResult(C, {"Kp": kp, "Ki": ki, "lam": lm, "eta": e}, ach, not reasons, msg)


def _scan_sp(
    build: Any,
    g0p: FOTF,
    tau0: float,
    wc: float,
    eta: float,
    lam_range: tuple[float, float],
    ts_max: float | None,
    tf: float | None,
) -> float:
    try:
        lo, hi = lam_range
    except (TypeError, ValueError) as exc:
        raise TypeError(f"lam_range must be a pair (low, high), got {lam_range!r}") from exc
    lo = check_real("lam_range[0]", lo, gt=0.0, lt=2.0)
    hi = check_real("lam_range[1]", hi, gt=0.0, lt=2.0)
    if not lo < hi:
        raise ValueError(f"lam_range must have low < high, got {lam_range!r}")
    best, best_tau = math.nan, -math.inf
    for lm in np.arange(lo, hi + 1e-12, 0.05):
        kp, ki, lv = build(float(lm))
        C = fopi(kp, ki, lv, eta=eta)
        if not _stable_loop(C * g0p):
            continue
        tau = _delay_limit(C, g0p, tau0, wc)
        if tau <= best_tau:
            continue
        if ts_max is not None and tf is not None:
            m = C * g0p / (1 + C * g0p)
            u = C / (1 + C * g0p)
            if _step_metrics(m, u, tau0, tf)[1] > ts_max:
                continue
        best, best_tau = float(lv), tau
    return best
