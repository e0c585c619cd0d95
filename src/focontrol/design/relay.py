"""Relay test with an artificial delay (Book §9.2, Fig. 9.1, eqs. (9.4)-(9.6)).

A relay of amplitude d (hysteresis epsilon) followed by a delay theta_a,
in negative feedback with the plant, oscillates near the frequency where
arg G(j w) = -pi + w theta_a (+ arcsin(epsilon/a) with hysteresis). The
describing function gives |G(j w_u)| = pi a/(4 d) from the output
amplitude a (9.5) and arg G(j w_u) from the delay (9.4); iterating the
delay by the secant step (9.6) moves w_u to a target frequency.

Simulation. For an FOTF plant the loop is simulated by superposition: the
relay output is piecewise constant, so the plant output is
y(t) = sum_k du_k h(t - tau_k) with h the plant's step response
(:func:`focontrol.analysis.step_response`, computed once) and tau_k the
delayed switching instants, located by linear interpolation of the
crossing; this is exact up to the step-response accuracy and the O(dt^2)
interpolation, and costs O(N K) for N samples and K switches, far less
than a block-diagram run. A nonlinear plant given as a discrete
:mod:`focontrol.sim` block (``control.NonlinearIOSystem``) is simulated with
:func:`focontrol.sim.relay`, :func:`focontrol.sim.unit_delay`,
:func:`control.interconnect` and :func:`control.input_output_response`
(the delay rounded to whole samples).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._errors import NumericalError
from .._typing import FloatArray
from .._validation import check_int, check_real
from ..lti.fotf import FOTF
from ._factor_loop import loop_phase
from ._specs import as_plant
from .factor_tf import FactorTF

__all__ = ["RelayResult", "relay_estimate", "relay_test"]


@dataclass(frozen=True, eq=False)
class RelayResult:
    """Outcome of a (possibly iterated) relay test.

    Attributes
    ----------
    wu : float
        Measured oscillation frequency 2 pi/T_u, rad/s.
    period : float
        Oscillation period T_u, s.
    amplitude : float
        Output amplitude a (half the peak-to-peak value over the last
        periods).
    gain : float
        Describing-function estimate of |G(j wu)| (9.5).
    phase : float
        Describing-function estimate of arg G(j wu), degrees (9.4).
    delay : float
        The artificial delay theta_a of the last experiment, s.
    history : tuple of (float, float, float, float)
        (theta, w, gain, phase in degrees) of every experiment, in order.
    t, u, y : numpy.ndarray
        Time, relay output after the delay, plant output of the last
        experiment.
    success : bool
        True when a steady oscillation was found (and, with a target
        frequency, reached within the tolerance).
    message : str
        What was done, or why it failed.
    """

    wu: float
    period: float
    amplitude: float
    gain: float
    phase: float
    delay: float
    history: tuple[tuple[float, float, float, float], ...]
    t: FloatArray = field(repr=False)
    u: FloatArray = field(repr=False)
    y: FloatArray = field(repr=False)
    success: bool
    message: str


def relay_estimate(
    amplitude: float, w: float, d: float, delay: float, hysteresis: float = 0.0
) -> tuple[float, float]:
    """Describing-function estimate of G(j w) from a relay oscillation.

    Parameters
    ----------
    amplitude : float
        Output amplitude a > 0 (half peak to peak).
    w : float
        Oscillation frequency, rad/s, w > 0.
    d : float
        Relay amplitude (output +-d), d > 0.
    delay : float
        Artificial delay theta_a >= 0, s.
    hysteresis : float, default 0
        Relay hysteresis epsilon, 0 <= epsilon < a.

    Returns
    -------
    (float, float)
        |G(j w)| = pi a/(4 d) and arg G(j w) = -180 + w theta_a + arcsin(epsilon/a)
        in degrees.

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    First-harmonic (describing-function) approximation: its error depends
    on how well the plant filters the square wave's harmonics (a few
    percent on |G| and about a degree for a third-order lag). O(1).

    References
    ----------
    Book §9.2, eqs. (9.4)-(9.5).
    """
    a = check_real("amplitude", amplitude, gt=0.0)
    ww = check_real("w", w, gt=0.0)
    dd = check_real("d", d, gt=0.0)
    th = check_real("delay", delay, ge=0.0)
    h = check_real("hysteresis", hysteresis, ge=0.0, lt=a)
    return math.pi * a / (4.0 * dd), -180.0 + math.degrees(ww * th + math.asin(h / a))


def _predicted_w(g: FOTF, theta: float) -> float:
    """Frequency where arg G(j w) - w theta first reaches -pi (describing function)."""
    L = FactorTF(1.0, (), g)
    w = np.logspace(-6, 6, 2401)
    f = loop_phase(L, w) - w * theta + math.pi
    idx = np.flatnonzero(f <= 0)
    if idx.size == 0 or idx[0] == 0:
        raise ValueError(
            "the relay loop does not oscillate: the phase of G(j w) exp(-j w delay) never "
            "reaches -180 deg (add an artificial delay)"
        )
    i = int(idx[0])

    def fn(x: float) -> float:
        return float(loop_phase(L, np.array([x]))[0] - x * theta + math.pi)

    return float(sopt.brentq(fn, w[i - 1], w[i], xtol=1e-14 * w[i]))


def _simulate_fotf(
    g: FOTF, d: float, eps: float, theta: float, dt: float, n: int
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, Any]:
    from ..analysis import step_response

    t = np.arange(n + 1) * dt
    # the input delay is added to the switching instants (exact), so the
    # interpolated step response has no kink at t = delay
    g0 = FOTF(g.num, None, g.den)
    theta = theta + g.delay
    h = np.asarray(step_response(g0, t).outputs, dtype=float).reshape(-1)
    taus = [theta]
    dus = [d]
    y = np.zeros(n + 1)

    def add(tau: float, du: float) -> None:
        i = int(np.searchsorted(t, tau, side="right"))
        y[i:] += du * np.interp(t[i:] - tau, t, h)

    # event-driven: each switch adds a shifted step response to the future
    # output (vectorized); the next switch is the first sample past the
    # threshold, its instant interpolated linearly between the two samples
    add(theta, d)
    state, k = 1.0, 1  # the relay starts at +d
    while k <= n:
        cond = y[k:] >= eps if state > 0 else y[k:] <= -eps
        j = int(np.argmax(cond))
        if not cond[j]:
            break
        j += k
        level = eps if state > 0 else -eps
        y0, y1 = y[j - 1], y[j]
        frac = min(max((level - y0) / (y1 - y0), 0.0), 1.0) if y1 != y0 else 1.0
        ts = t[j - 1] + frac * dt
        if not math.isfinite(y1) or abs(y1) > 1e12:
            raise NumericalError(f"the relay loop diverged at t = {t[j]:.6g} s")
        state = -state
        taus.append(ts + theta)
        dus.append(2.0 * d * state)
        add(ts + theta, 2.0 * d * state)
        k = j + 1
    tau_arr = np.array(taus)
    du_arr = np.array(dus)
    u = np.asarray((t[:, None] >= tau_arr[None, :]).astype(float) @ du_arr, dtype=float)
    if not np.all(np.isfinite(y)) or float(np.max(np.abs(y))) > 1e12:
        raise NumericalError("the relay loop diverged")
    ups = np.array([ta - theta for ta, du in zip(taus[1:], dus[1:], strict=True) if du > 0])

    def y_at(tt: FloatArray) -> FloatArray:
        lag = tt[:, None] - tau_arr[None, :]
        hv = np.where(lag > 0, np.interp(np.maximum(lag, 0.0), t, h), 0.0)
        return np.asarray(hv @ du_arr, dtype=float)

    return np.asarray(t, dtype=float), u, y, np.asarray(ups, dtype=float), y_at


def _simulate_sim(
    plant: Any, d: float, eps: float, theta: float, tfinal: float
) -> tuple[FloatArray, FloatArray, FloatArray, float]:
    import control

    from ..sim import relay, unit_delay

    dt = float(plant.dt)
    if plant.ninputs != 1 or plant.noutputs != 1:
        raise ValueError(
            f"plant must have one input and one output, got {plant.ninputs} and {plant.noutputs}"
        )
    uin, yout = plant.input_labels[0], plant.output_labels[0]
    m = round(theta / dt)
    blocks = [plant]
    if m >= 1:
        blocks.append(relay(-d, d, dt, upper=eps, lower=-eps, inputs=yout, outputs="_relay"))
        blocks.append(unit_delay(dt, samples=m, inputs="_relay", outputs=uin))
    else:
        blocks.append(relay(-d, d, dt, upper=eps, lower=-eps, inputs=yout, outputs=uin))
    sys = control.interconnect(blocks, inplist=[], outlist=[yout, uin], dt=dt)
    n = math.ceil(tfinal / dt)
    t = np.arange(n + 1) * dt
    resp = control.input_output_response(sys, t)
    y = np.asarray(resp.outputs[0], dtype=float)
    u = np.asarray(resp.outputs[1], dtype=float)
    return np.asarray(t, dtype=float), u.astype(float), y.astype(float), m * dt


def _measure(
    t: FloatArray,
    u: FloatArray,
    y: FloatArray,
    n_periods: int,
    ups: FloatArray | None = None,
    y_at: Any = None,
) -> tuple[float, float, bool]:
    """(period, amplitude, converged) from the last n_periods of the oscillation.

    ``ups`` are the exact upward switching instants (else read off u on the
    grid); ``y_at`` evaluates the output between samples to refine the peaks.
    """
    if ups is None:
        ups = t[np.flatnonzero((u[1:] > 0) & (u[:-1] <= 0)) + 1]
    if ups.size < n_periods + 3:
        raise NumericalError(
            f"no steady relay oscillation: {ups.size} switching cycles in {t[-1]:.4g} s"
        )
    periods = np.diff(ups)[-n_periods:]
    period = float(np.mean(periods))
    i0 = int(np.searchsorted(t, ups[-n_periods - 1]))
    seg = y[i0:]

    def peak(i: int, sign: float) -> float:
        v = float(seg[i])
        if y_at is None or i == 0 or i == seg.size - 1:
            return v
        tt = np.linspace(t[i0 + i - 1], t[i0 + i + 1], 201)
        return float(sign * np.max(sign * y_at(tt)))

    amp = 0.5 * (peak(int(np.argmax(seg)), 1.0) - peak(int(np.argmin(seg)), -1.0))
    # convergence: the last two periods agree
    j1, j2 = (int(np.searchsorted(t, ups[k])) for k in (-3, -2))
    a1 = 0.5 * float(np.ptp(y[j1:j2]))
    a2 = 0.5 * float(np.ptp(y[j2:]))
    conv = abs(a1 - a2) <= 5e-3 * max(a1, a2) and float(np.ptp(periods)) <= 2e-2 * period
    return period, amp, conv


def _experiment(
    plant: Any, d: float, eps: float, theta: float, samples: int, periods: int, tfinal: float | None
) -> tuple[float, float, float, FloatArray, FloatArray, FloatArray, bool]:
    """One relay experiment: (theta used, period, amplitude, t, u, y, converged)."""
    if isinstance(plant, FOTF):
        wp = _predicted_w(plant, theta)
        P = 2 * math.pi / wp
        dt = P / samples
        n = math.ceil((tfinal if tfinal is not None else periods * P) / dt)
        t, u, y, ups, y_at = _simulate_fotf(plant, d, eps, theta, dt, n)
        period, amp, conv = _measure(t, u, y, 4, ups, y_at)
        return theta, period, amp, t, u, y, conv
    else:
        if tfinal is None:
            raise ValueError("tfinal is required for a focontrol.sim (NonlinearIOSystem) plant")
        t, u, y, used = _simulate_sim(plant, d, eps, theta, tfinal)
    period, amp, conv = _measure(t, u, y, 4)
    return used, period, amp, t, u, y, conv


def _is_sim_block(p: Any) -> bool:
    try:
        import control
    except ImportError:  # pragma: no cover - core dependency
        return False
    return isinstance(p, control.NonlinearIOSystem) and bool(p.isdtime(strict=True))


def relay_test(
    plant: Any,
    *,
    d: float = 1.0,
    hysteresis: float = 0.0,
    delay: float | tuple[float, float] = 0.0,
    wc: float | None = None,
    tol: float = 1e-3,
    max_iter: int = 12,
    samples_per_period: int = 400,
    periods: int = 25,
    tfinal: float | None = None,
) -> RelayResult:
    """Simulated relay test with an artificial delay, optionally iterated to wc.

    Parameters
    ----------
    plant : FOTF, str, control.TransferFunction or control.NonlinearIOSystem
        The plant: a linear FO model, or a discrete one-input one-output
        :mod:`focontrol.sim` block (e.g. :func:`focontrol.sim.sampled_plant`).
    d : float, default 1
        Relay amplitude (output +-d), d > 0.
    hysteresis : float, default 0
        Relay hysteresis epsilon >= 0 (switch at e = +-epsilon).
    delay : float or (float, float), default 0
        The artificial delay theta_a >= 0 (s); with ``wc``, the two starting
        delays (theta(-1), theta(0)) of the iteration (9.6), which must differ.
    wc : float, optional
        Target oscillation frequency, rad/s: the delay is iterated by the
        secant step (9.6) until |w_u - wc| <= tol wc.
    tol : float, default 1e-3
        Relative tolerance of the iteration, 0 < tol < 1.
    max_iter : int, default 12
        Largest number of experiments of the iteration, >= 2.
    samples_per_period : int, default 400
        Time step (FOTF plants): the describing-function period over this,
        >= 50.
    periods : int, default 25
        Simulated length in describing-function periods (FOTF plants),
        >= 8; the last 4 periods are measured.
    tfinal : float, optional
        Simulated time, s; required for a sim block plant.

    Returns
    -------
    RelayResult
        The oscillation of the last experiment and the estimates of
        |G(j w_u)| (ratio) and arg G(j w_u) (degrees) read from it with
        (9.4)-(9.5), the history of the iteration, and the signals.

    Raises
    ------
    ValueError
        If an argument is out of range, or the loop cannot oscillate (the
        phase of G e^(-j w theta) never reaches -180 deg).
    TypeError
        If the plant is of an unsupported type.
    focontrol.NumericalError
        If the simulated loop diverges or shows no steady oscillation.

    Notes
    -----
    The simulation methods are described in the module docstring. The
    secant step is guarded (docs/errata.md E8.10): it stops with
    ``success=False`` when two experiments give the same frequency, a
    negative delay is halved towards 0 instead, and a step is limited to
    one oscillation period. Accuracy: w_u to about (dt/T)^2 and the
    step-response tolerance; the describing-function estimates carry the
    first-harmonic error (for 1/(s+1)^3 about 2 % on |G| and 1.5 deg).
    Cost per experiment: one step response on ~periods x samples points
    and O(N K) superposition (0.1-0.5 s).

    References
    ----------
    Book §9.2, Fig. 9.1, eqs. (9.4)-(9.6); §17.3 (the experiment with
    d = 6, theta(-1) = 0.1 s, theta(0) = 0.04 s).
    """
    sim_block = _is_sim_block(plant)
    g: Any = plant if sim_block else as_plant(plant)
    dd = check_real("d", d, gt=0.0)
    eps = check_real("hysteresis", hysteresis, ge=0.0)
    spp = check_int("samples_per_period", samples_per_period, ge=50)
    npr = check_int("periods", periods, ge=8)
    tf = None if tfinal is None else check_real("tfinal", tfinal, gt=0.0)
    if wc is None:
        if isinstance(delay, tuple):
            raise TypeError(
                "delay must be a number when wc is not given (a pair starts wc's iteration)"
            )
        thetas = [check_real("delay", delay, ge=0.0)]
        target = None
        tl, mi = 0.0, 1
    else:
        target = check_real("wc", wc, gt=0.0)
        tl = check_real("tol", tol, gt=0.0, lt=1.0)
        mi = check_int("max_iter", max_iter, ge=2)
        if not isinstance(delay, tuple) or len(delay) != 2:
            raise TypeError(f"with wc, delay must be a pair (theta(-1), theta(0)), got {delay!r}")
        thetas = [
            check_real("delay[0]", delay[0], ge=0.0),
            check_real("delay[1]", delay[1], ge=0.0),
        ]
        if thetas[0] == thetas[1]:
            raise ValueError(f"the two starting delays must differ, got {delay!r}")
    history: list[tuple[float, float, float, float]] = []
    last: tuple[float, float, float, FloatArray, FloatArray, FloatArray, bool] | None = None
    msg = ""
    ok = True
    k = 0
    while True:
        th = thetas[k]
        last = _experiment(g, dd, eps, th, spp, npr, tf)
        used, period, amp, _t, _u, _y, conv = last
        w = 2 * math.pi / period
        gain, ph = relay_estimate(amp, w, dd, used, min(eps, 0.999 * amp))
        history.append((used, w, gain, ph))
        if not conv:
            ok, msg = False, "the oscillation had not settled (raise periods)"
        k += 1
        if target is None:
            break
        if k < 2:
            continue
        if abs(w - target) <= tl * target:
            msg = msg or f"w_u within {tl:g} of wc after {k} experiments"
            break
        if k >= mi:
            ok, msg = (
                False,
                f"w_u = {w:.6g} is not within {tl:g} of wc = {target:g} after {k} experiments",
            )
            break
        (t1, w1), (t2, w2) = (history[-2][0], history[-2][1]), (used, w)
        if abs(w2 - w1) <= 1e-12 * target:
            ok, msg = (
                False,
                "two experiments gave the same frequency: the secant step (9.6) is undefined",
            )
            break
        nxt = (target - w2) / (w2 - w1) * (t2 - t1) + t2
        cap = 2 * math.pi / w2
        nxt = min(max(nxt, t2 - cap), t2 + cap)
        if nxt < 0:
            nxt = 0.5 * t2
        thetas.append(nxt)
    used, period, amp, t, u, y, _conv = last
    w = 2 * math.pi / period
    gain, ph = history[-1][2], history[-1][3]
    if not msg:
        msg = f"steady oscillation at {w:.6g} rad/s"
    return RelayResult(w, period, amp, gain, ph, used, tuple(history), t, u, y, ok, msg)
