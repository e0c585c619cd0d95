"""The paper's PID^k backlash-vibration experiment, simulated (paper §5.3-§5.5, Figs. 12-19).

Set-point-I PID^k speed control of the three-inertia torsional plant
(:func:`~focontrol.cases.torsional_three_inertia`), paper Fig. 13 as read
from the paper's §5.3 (the block diagram itself is not in the text):

    u = K_i/s (omega_r - omega) - K_p omega - K_d D^k omega,
    T_m = sat(u, +-3.84 N m),

with the integral on the error (trapezoidal rule), P and D^k on the measured
motor speed, and D^k realized by the paper's sampling-time-scaling FIR
(eqs. (33)-(34), corrected; :func:`focontrol.discretize` with
``method="sts"``) of memory L/T samples. K_p and K_d come from the CDM
design (31) with the lumped motor-side inertia (docs/errata.md P-9), K_i is the
paper's reduced 18.032 (§5.5).

Two engines run the same loop:

* ``engine="interconnect"`` -- the block diagram of :mod:`focontrol.sim`
  blocks composed with :func:`control.interconnect` and run by
  :func:`control.input_output_response` (about 1 ms of Python overhead per
  sample in python-control, so ~2 s per simulated second);
* ``engine="fast"`` (default) -- the same equations in one tight loop
  (plain floats, the same RK4 sub-steps, the same filter taps), about ten
  times faster; the test suite checks that both agree to rounding on a
  short run. The demo uses it to stay within its time budget.

Integer orders: k = 1 is the integer PID with the backward difference
(1 - z^-1)/T (``integer_realization="backward"``, the usual
implementation) or the k -> 1 limit of eq. (33), the central difference
(1 - z^-2)/(2T) (``"sts"``; docs/errata.md P-16); k = 0 is D^0 = identity
(P-only with gain K_p + K_d) or the k -> 0 limit (1 + z^-1)/2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.linalg import expm

from .._errors import NumericalError
from .._typing import FloatArray
from .._validation import check_int, check_option, check_real
from ..lti import FOTF
from .torsional import TorsionalPlant, torsional_three_inertia

__all__ = [
    "METRIC_KEYS",
    "PAPER_KI",
    "ExperimentResult",
    "closed_loop_model",
    "compute_metrics",
    "d_filter",
    "minor_loop",
    "pidk_loop",
    "run_experiment",
    "sampled_spectral_radius",
    "sts_matrix",
]

#: K_i reduced by trial and error to avoid saturation overshoot (paper §5.5)
PAPER_KI = 18.032

#: keys of ExperimentResult.metrics, in table order
METRIC_KEYS: tuple[str, ...] = (
    "rise_time",
    "overshoot",
    "settling_time",
    "residual_rms",
    "residual_p2p",
    "vibration_hz",
    "peak_torque",
    "saturation_time",
)

_DIVERGENCE = 1e9


@dataclass(frozen=True)
class ExperimentResult:
    """One simulated run of the PID^k experiment.

    Attributes
    ----------
    k : float
        Order of the D^k term.
    memory_samples : int or None
        STS memory L/T in samples (None for an integer-order D).
    t : numpy.ndarray
        Sample times t_i = i dt in seconds.
    omega_m, omega_l : numpy.ndarray
        Motor and load speed (true values) at t_i, rad/s.
    omega_meas : numpy.ndarray
        Measured motor speed used by the controller, rad/s.
    torque : numpy.ndarray
        Motor torque T_m applied over [t_i, t_i + dt), N m.
    metrics : dict
        ``rise_time`` (s, 10-90 %), ``overshoot`` (%), ``settling_time``
        (s, 5 % band), ``residual_rms`` and ``residual_p2p`` (rad/s, speed
        oscillation about its mean in the residual window),
        ``vibration_hz`` (dominant frequency of that oscillation, FFT),
        ``peak_torque`` (N m), ``saturation_time`` (s at the torque
        limit), plus ``mean_speed`` (rad/s in the residual window). A
        time that is never reached is ``inf``.
    success : bool
        False if the simulation diverged (arrays end there).
    message : str
        "ok" or the divergence message with its time.
    engine : str
        "fast" or "interconnect".
    config : dict
        The run's settings (dt, duration, gains, load, plant parameters).
    """

    k: float
    memory_samples: int | None
    t: FloatArray = field(repr=False)
    omega_m: FloatArray = field(repr=False)
    omega_l: FloatArray = field(repr=False)
    omega_meas: FloatArray = field(repr=False)
    torque: FloatArray = field(repr=False)
    metrics: dict[str, float] = field(repr=False)
    success: bool = True
    message: str = "ok"
    engine: str = "fast"
    config: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def label(self) -> str:
        """Short run label: "k=0.6, L/T=100", "k=1 (backward)", "k=1 (STS limit)"."""
        if self.memory_samples is None:
            return f"k={self.k:g} (backward)" if self.k == 1.0 else f"k={self.k:g} (D^0 = 1)"
        if self.k in (0.0, 1.0):
            return f"k={self.k:g} (STS limit)"
        return f"k={self.k:g}, L/T={self.memory_samples}"


# --------------------------------------------------------------------- filters
def d_filter(
    k: float,
    memory_samples: int,
    dt: float,
    *,
    integer_realization: str = "backward",
) -> Any:
    """Discrete D^k of the experiment (STS FIR, or the integer limits).

    Parameters
    ----------
    k : float
        Order, 0 <= k <= 1.
    memory_samples : int
        STS memory L/T >= 1 (unused for integer k with "backward").
    dt : float
        Sampling period T > 0.
    integer_realization : {"backward", "sts"}, default "backward"
        k = 1: (1 - z^-1)/T or the central difference (1 - z^-2)/(2T);
        k = 0: 1 or (1 + z^-1)/2.

    Returns
    -------
    DiscreteFilter
        FIR filter of D^k.

    Raises
    ------
    ValueError
        If k is outside [0, 1], memory_samples < 1 or dt <= 0.

    Notes
    -----
    O(L/T) taps.

    References
    ----------
    The paper eqs. (33)-(34) with docs/errata.md P-14-P-16.
    """
    from ..approx.discrete_filter import DiscreteFilter
    from ..approx.discretize import discretize

    kk = check_real("k", k, ge=0.0, le=1.0)
    m = check_int("memory_samples", memory_samples, ge=1)
    d = check_real("dt", dt, gt=0.0)
    how = check_option("integer_realization", integer_realization, ("backward", "sts"))
    if kk == 1.0 and how == "backward":
        return DiscreteFilter([1.0 / d, -1.0 / d], [1.0], d, method="backward-difference")
    if kk == 0.0:
        if how == "backward":
            return DiscreteFilter([1.0], [1.0], d, method="identity")
        return DiscreteFilter([0.5, 0.5], [1.0], d, method="sts")
    return discretize(kk, d, method="sts", N=m)


def sts_matrix(alpha: float, n: int, dt: float) -> FloatArray:
    """The paper's operator matrix [F] of D^alpha, eq. (24), entry by entry.

    Parameters
    ----------
    alpha : float
        Order, 0 < alpha <= 1.
    n : int
        Size (steps k, l = 1..n), n >= 1.
    dt : float
        Sampling period t_s > 0.

    Returns
    -------
    numpy.ndarray, shape (n, n)
        f(k, l) of eq. (24) (with 0^beta := 0), zero above the diagonal.

    Raises
    ------
    ValueError
        If alpha is outside (0, 1], n < 1 or dt <= 0.

    Notes
    -----
    Built from the printed element formulas, independently of
    :func:`focontrol.discretize`, so that the claims of §3.2 can be
    checked: [F] is lower triangular (causal) and constant along its
    diagonals (Toeplitz: a time-invariant convolution), and its last row
    reversed equals the STS taps of eq. (33). O(n^2).

    References
    ----------
    The paper eqs. (21)-(24), §3.2; docs/errata.md P-16.
    """
    a = check_real("alpha", alpha, gt=0.0, le=1.0)
    size = check_int("n", n, ge=1)
    ts = check_real("dt", dt, gt=0.0)
    beta = 1.0 - a
    scale = ts ** (-a) / (2.0 * math.gamma(2.0 - a))

    def pw(x: int) -> float:
        return 0.0 if x <= 0 else float(x) ** beta

    F = np.zeros((size, size))
    for k in range(1, size + 1):
        for l in range(1, k + 1):
            if l == k:
                F[k - 1, l - 1] = scale
            elif l == k - 1:
                F[k - 1, l - 1] = (2.0**beta - 1.0) * scale
            else:
                m = k - l
                F[k - 1, l - 1] = ((pw(m + 1) - pw(m)) - (pw(m - 1) - pw(m - 2))) * scale
    return F


# --------------------------------------------------------------------- continuous models
def _gains(
    plant: TorsionalPlant, Kp: float | None, Ki: float | None, Kd: float | None
) -> tuple[float, float, float]:
    kp0, _, kd0 = plant.cdm_pid_gains()
    kp = kp0 if Kp is None else check_real("Kp", Kp)
    ki = PAPER_KI if Ki is None else check_real("Ki", Ki)
    kd = kd0 if Kd is None else check_real("Kd", Kd)
    return kp, ki, kd


def minor_loop(
    k: float,
    plant: TorsionalPlant | None = None,
    *,
    Kp: float | None = None,
    Kd: float | None = None,
) -> FOTF:
    """Minor-loop transfer function (K_p + K_d s^k) G(s) of Fig. 15.

    Parameters
    ----------
    k : float
        D order, 0 <= k <= 1.
    plant : TorsionalPlant, optional
        Plant (default: Table 1); G is its corrected eq. (30).
    Kp, Kd : float, optional
        Gains (default: the CDM values of eq. (31), lumped inertia).

    Returns
    -------
    FOTF
        Open loop of the P + D^k feedback around the plant.

    Raises
    ------
    ValueError
        If k is outside [0, 1].

    References
    ----------
    The paper §5.3, Fig. 15.
    """
    kk = check_real("k", k, ge=0.0, le=1.0)
    p = plant if plant is not None else torsional_three_inertia()
    kp, _, kd = _gains(p, Kp, None, Kd)
    ctrl = FOTF([kp + kd], [0.0]) if kk == 0.0 else FOTF([kd, kp], [kk, 0.0])
    return ctrl * p.linear_model()


def closed_loop_model(
    k: float,
    plant: TorsionalPlant | None = None,
    *,
    Kp: float | None = None,
    Ki: float | None = None,
    Kd: float | None = None,
) -> FOTF:
    """Continuous closed loop omega_r -> omega_m of the set-point-I PID^k.

    Parameters
    ----------
    k : float
        D order, 0 <= k <= 1.
    plant : TorsionalPlant, optional
        Plant (default: Table 1); its friction-free eq. (30) is used.
    Kp, Ki, Kd : float, optional
        Gains (defaults: CDM K_p, K_d of eq. (31) and K_i = 18.032).

    Returns
    -------
    FOTF
        K_i N(s) / (s^2 D(s) + (K_d s^(k+1) + K_p s + K_i) N(s)) with
        G = N/(s D) the corrected eq. (30).

    Raises
    ------
    ValueError
        If k is outside [0, 1].

    Notes
    -----
    Pass the result to ``focontrol.analysis.stability``: for k = 1 the
    leading coefficient (J_m + K_d) J_g J_l is negative (K_d < -J_m), so the
    loop has a real right-half-plane pole (docs/errata.md P-18: s = +1127 rad/s at
    K_i = 18.032); k in {0.2, 0.4, 0.6, 0.8} are stable. O(1).

    References
    ----------
    The paper §5.3, Fig. 13, eq. (30); docs/errata.md P-18.
    """
    kk = check_real("k", k, ge=0.0, le=1.0)
    p = plant if plant is not None else torsional_three_inertia()
    kp, ki, kd = _gains(p, Kp, Ki, Kd)
    num, den = p._eq30_coefficients()
    n_ord = np.array([4.0, 3.0, 2.0, 1.0, 0.0])
    coeffs = [den, kp * num, ki * num]
    orders = [n_ord + 2.0, n_ord + 1.0, n_ord]
    if kk == 0.0:
        coeffs[1] = (kp + kd) * num
    else:
        coeffs.append(kd * num)
        orders.append(n_ord + kk + 1.0)
    c = np.concatenate(coeffs)
    o = np.concatenate(orders)
    keep = c != 0.0
    return FOTF(ki * num[num != 0.0], n_ord[num != 0.0], c[keep], o[keep])


# --------------------------------------------------------------------- sampled linear analysis
def sampled_spectral_radius(
    k: float,
    memory_samples: int = 100,
    plant: TorsionalPlant | None = None,
    *,
    dt: float = 1e-3,
    Kp: float | None = None,
    Ki: float | None = None,
    Kd: float | None = None,
    engaged: bool = True,
    integer_realization: str = "backward",
) -> tuple[float, float]:
    """Spectral radius of the linear sampled closed loop (ZOH, no saturation).

    Parameters
    ----------
    k : float
        D order, 0 <= k <= 1.
    memory_samples : int, default 100
        STS memory L/T.
    plant : TorsionalPlant, optional
        Plant (default: the damped default); its damping, viscous
        friction, encoder (speed as the backward difference of the motor
        angle, without quantization) and computation delay are included.
    dt : float, default 1e-3
        Sampling period.
    Kp, Ki, Kd : float, optional
        Gains (defaults as :func:`run_experiment`).
    engaged : bool, default True
        True: gear in contact (linear stiffness K_g); False: gear floating
        inside the backlash gap (the motor alone).
    integer_realization : {"backward", "sts"}, default "backward"
        As :func:`d_filter`.

    Returns
    -------
    tuple of float
        (rho, f) -- the largest |eigenvalue| of the closed-loop transition
        matrix (stable iff rho < 1) and the frequency in Hz of that
        eigenvalue (500 Hz = z = -1 at 1 ms).

    Raises
    ------
    ValueError
        On bad arguments (as :func:`d_filter`).

    Notes
    -----
    Exact ZOH discretization (matrix exponential) of the linear plant and
    the exact controller recursion; O((n + L/T)^3). Modes that the loop
    cannot see (the absolute motor angle, the floating gear and load when
    ``engaged=False``) are left out.

    References
    ----------
    The paper §5.4-§5.5 (the z = -1 instability of the undamped plant at
    T = 1 ms for every k is recomputed here, not stated in the paper).
    """
    p = plant if plant is not None else torsional_three_inertia()
    T = check_real("dt", dt, gt=0.0)
    kp, ki, kd = _gains(p, Kp, Ki, Kd)
    b = np.asarray(d_filter(k, memory_samples, T, integer_realization=integer_realization).b)
    prm = p.params
    if engaged:
        A6, B6, _ = p.state_space(damping=True)
        A = A6[:5, :5]
        B = B6[:5, 0]
        theta_row = A6[5, :5]  # d theta_m / dt = omega_m
        iw = 1
    else:
        A = np.array([[-prm.b_m / prm.J_m]])
        B = np.array([1.0 / prm.J_m])
        theta_row = np.array([1.0])
        iw = 0
    n = A.shape[0]
    E = expm(_aug(A, B, theta_row, T))
    Ad = E[:n, :n]
    Bd = E[:n, n + 1]
    Td = E[n, :n]  # theta increment over the period from x
    Tu = E[n, n + 1]
    encoder = prm.encoder_ppr is not None
    m = b.size - 1
    dly = prm.delay_samples
    # state layout: x (n), [dtheta] (encoder), hist (m), I_prev, e_prev, queue (dly)
    i_dth = n
    i_hist = n + (1 if encoder else 0)
    i_I = i_hist + m
    i_e = i_I + 1
    i_q = i_e + 1
    N = i_q + dly
    w = np.zeros(N)
    if encoder:
        w[i_dth] = 1.0 / T
    else:
        w[iw] = 1.0
    e = -w
    I_k = np.zeros(N)
    I_k[i_I] = 1.0
    I_k += 0.5 * T * e
    I_k[i_e] += 0.5 * T
    d = b[0] * w
    for j in range(1, m + 1):
        d = d.copy()
        d[i_hist + j - 1] += b[j]
    v = ki * I_k - kp * w - kd * d
    u_app = v if dly == 0 else np.eye(N)[i_q + dly - 1]
    Phi = np.zeros((N, N))
    Phi[:n, :n] = Ad
    Phi[:n, :] += np.outer(Bd, u_app)
    if encoder:
        Phi[i_dth, :n] = Td
        Phi[i_dth, :] += Tu * u_app
    if m:
        Phi[i_hist, :] = w
        for j in range(1, m):
            Phi[i_hist + j, i_hist + j - 1] = 1.0
    Phi[i_I, :] = I_k
    Phi[i_e, :] = e
    if dly:
        Phi[i_q, :] = v
        for j in range(1, dly):
            Phi[i_q + j, i_q + j - 1] = 1.0
    ev = np.linalg.eigvals(Phi)
    i = int(np.argmax(np.abs(ev)))
    return float(abs(ev[i])), float(abs(np.angle(ev[i])) / (2.0 * math.pi * T))


def _aug(A: FloatArray, B: FloatArray, theta_row: FloatArray, T: float) -> FloatArray:
    """Block matrix whose exponential gives (Ad, theta increment, Bd) for a ZOH input."""
    n = A.shape[0]
    M = np.zeros((n + 2, n + 2))
    M[:n, :n] = A * T
    M[n, :n] = theta_row * T
    M[:n, n + 1] = B * T
    return M


# --------------------------------------------------------------------- metrics
def compute_metrics(
    t: Any,
    omega: Any,
    torque: Any,
    *,
    omega_ref: float,
    torque_limit: float,
    step_end: float | None = None,
    residual_window: tuple[float, float] | None = None,
    smoothing: float = 0.01,
    settling_band: float = 0.05,
) -> dict[str, float]:
    """Step-response and residual-vibration metrics of one run.

    Parameters
    ----------
    t, omega, torque : array_like
        Uniform sample times, motor speed and applied torque.
    omega_ref : float
        Speed reference (step at t = 0), != 0.
    torque_limit : float
        Torque limit (saturation counted at >= limit (1 - 1e-9)).
    step_end : float, optional
        End of the step-response part (e.g. the load-step time); default
        the end of the run.
    residual_window : tuple of float, optional
        (t0, t1) of the residual oscillation; default the last 40 % of
        the run.
    smoothing : float, default 0.01
        Length in seconds of the centred moving average applied before
        the transient metrics (rise, overshoot, settling), so that they
        describe the transient and not the vibration or the encoder
        noise, which the residual metrics measure on the raw speed;
        0 disables it.
    settling_band : float, default 0.05
        Relative band of the settling time (5 %: the encoder's speed
        quantum 0.785 rad/s is 8 % of the default 10 rad/s step).

    Returns
    -------
    dict
        Keys of :data:`METRIC_KEYS` plus ``mean_speed``; unreached times
        are inf.

    Raises
    ------
    ValueError
        If the arrays differ in length, omega_ref == 0, or the residual
        window holds fewer than 8 samples.

    Notes
    -----
    The dominant frequency is the largest bin of the Hann-windowed FFT of
    the residual (resolution 1/window length); 0.0 when the residual RMS
    is below 1e-4 |omega_ref| (no vibration). O(n log n).

    References
    ----------
    The paper §5.5 (Figs. 16-19 show these qualities; the paper gives no
    numbers).
    """
    tt = np.asarray(t, dtype=float)
    w = np.asarray(omega, dtype=float)
    u = np.asarray(torque, dtype=float)
    if not (tt.shape == w.shape == u.shape) or tt.ndim != 1 or tt.size < 2:
        raise ValueError(
            f"t, omega and torque must be 1-D of equal length >= 2, got {tt.shape}, "
            f"{w.shape}, {u.shape}"
        )
    ref = check_real("omega_ref", omega_ref)
    if ref == 0.0:
        raise ValueError("omega_ref must be non-zero, got 0")
    lim = check_real("torque_limit", torque_limit, gt=0.0, finite=False)
    h = float(tt[1] - tt[0])
    t_end = float(tt[-1])
    s_end = t_end if step_end is None else min(float(step_end), t_end)
    part = tt <= s_end
    nav = round(check_real("smoothing", smoothing, ge=0.0) / h)
    if nav > 1:
        from scipy.ndimage import uniform_filter1d

        wsm = uniform_filter1d(w[part], nav, mode="nearest")
    else:
        wsm = w[part]
    ws, ts = wsm / ref, tt[part]

    def first(level: float) -> float:
        idx = np.flatnonzero(ws >= level)
        return float(ts[idx[0]]) if idx.size else math.inf

    t10, t90 = first(0.1), first(0.9)
    rise = t90 - t10 if math.isfinite(t90) else math.inf
    overshoot = max(0.0, float(np.max(ws)) - 1.0) * 100.0
    band = check_real("settling_band", settling_band, gt=0.0)
    outside = np.flatnonzero(np.abs(ws - 1.0) > band)
    if outside.size == 0:
        settle = 0.0
    elif outside[-1] == ws.size - 1:
        settle = math.inf
    else:
        settle = float(ts[outside[-1] + 1])
    if residual_window is None:
        w0, w1 = tt[0] + 0.6 * (t_end - tt[0]), t_end
    else:
        w0, w1 = float(residual_window[0]), float(residual_window[1])
    win = (tt >= w0 - 1e-12) & (tt <= w1 + 1e-12)
    if int(np.count_nonzero(win)) < 8:
        raise ValueError(
            f"residual_window must hold at least 8 samples, got ({w0:g}, {w1:g}) with "
            f"{int(np.count_nonzero(win))}"
        )
    seg = w[win]
    mean = float(np.mean(seg))
    res = seg - mean
    rms = float(np.sqrt(np.mean(res**2)))
    p2p = float(np.ptp(res))
    if rms <= 1e-4 * abs(ref):
        f_dom = 0.0
    else:
        spec = np.abs(np.fft.rfft(res * np.hanning(res.size)))
        freqs = np.fft.rfftfreq(res.size, h)
        spec[0] = 0.0
        f_dom = float(freqs[int(np.argmax(spec))])
    return {
        "rise_time": rise,
        "overshoot": overshoot,
        "settling_time": settle,
        "residual_rms": rms,
        "residual_p2p": p2p,
        "vibration_hz": f_dom,
        "peak_torque": float(np.max(np.abs(u))) if u.size else 0.0,
        "saturation_time": float(np.count_nonzero(np.abs(u) >= lim * (1.0 - 1e-9))) * h
        if math.isfinite(lim)
        else 0.0,
        "mean_speed": mean,
    }


# --------------------------------------------------------------------- the two engines
def _fast(
    plant: TorsionalPlant,
    d_stream: Any,
    gains: tuple[float, float, float],
    dt: float,
    n: int,
    omega_ref: float,
    load: FloatArray,
    substeps: int,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, int | None]:
    p = plant.params
    jm, jg, jl = p.J_m, p.J_g, p.J_l
    kgs, kss, cg, cs = p.K_g, p.K_s, p.c_g, p.c_s
    bm, bg, bl, tauc, vc = p.b_m, p.b_g, p.b_l, p.tau_c, p.coulomb_speed
    dz = plant.delta
    lim = p.torque_limit
    q = plant.encoder_step
    dly = p.delay_samples
    kp, ki, kd = gains
    tanh = math.tanh
    d_step = d_stream.step
    queue = [0.0] * dly
    x0 = x1 = x2 = x3 = x4 = x5 = 0.0
    h = dt / substeps
    h2, h6 = 0.5 * h, h / 6.0
    wm_out = np.zeros(n)
    wl_out = np.zeros(n)
    wmeas_out = np.zeros(n)
    u_out = np.zeros(n)
    integ = 0.0
    e_prev = 0.0
    th_prev = 0.0

    def f(
        a0: float, a1: float, a2: float, a3: float, a4: float, u: float, tl: float
    ) -> tuple[float, float, float, float, float]:
        slip = a1 - a3
        if a0 > dz:
            tg = kgs * (a0 - dz) + cg * slip
        elif a0 < -dz:
            tg = kgs * (a0 + dz) + cg * slip
        elif dz == 0.0:
            tg = cg * slip
        else:
            tg = 0.0
        tsh = kss * a2 + cs * (a3 - a4)
        fr = tauc * tanh(a4 / vc) if tauc else 0.0
        return (
            slip,
            (u - tg - bm * a1) / jm,
            a3 - a4,
            (tg - tsh - bg * a3) / jg,
            (tsh - tl - bl * a4 - fr) / jl,
        )

    for i in range(n):
        wm_out[i] = x1
        wl_out[i] = x4
        if q is not None:
            thq = q * math.floor(x5 / q)
            wmeas = (thq - th_prev) / dt
            th_prev = thq
        else:
            wmeas = x1
        wmeas_out[i] = wmeas
        e = omega_ref - wmeas
        integ += 0.5 * dt * (e + e_prev)
        e_prev = e
        v = ki * integ - kp * wmeas - kd * d_step(wmeas)
        uc = lim if v > lim else -lim if v < -lim else v
        if dly:
            queue.append(uc)
            ua = queue.pop(0)
        else:
            ua = uc
        u_out[i] = ua
        tl = float(load[i])
        for _ in range(substeps):
            k1 = f(x0, x1, x2, x3, x4, ua, tl)
            k2 = f(
                x0 + h2 * k1[0], x1 + h2 * k1[1], x2 + h2 * k1[2], x3 + h2 * k1[3],
                x4 + h2 * k1[4], ua, tl,
            )  # fmt: skip
            k3 = f(
                x0 + h2 * k2[0], x1 + h2 * k2[1], x2 + h2 * k2[2], x3 + h2 * k2[3],
                x4 + h2 * k2[4], ua, tl,
            )  # fmt: skip
            k4 = f(
                x0 + h * k3[0], x1 + h * k3[1], x2 + h * k3[2], x3 + h * k3[3],
                x4 + h * k3[4], ua, tl,
            )  # fmt: skip
            x5 += h6 * (x1 + 2.0 * (x1 + h2 * k1[1]) + 2.0 * (x1 + h2 * k2[1]) + (x1 + h * k3[1]))
            x0 += h6 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
            x1 += h6 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
            x2 += h6 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
            x3 += h6 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
            x4 += h6 * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])
        lim_x = _DIVERGENCE
        if not (
            abs(x0) <= lim_x
            and abs(x1) <= lim_x
            and abs(x2) <= lim_x
            and abs(x3) <= lim_x
            and abs(x4) <= lim_x
        ):  # fmt: skip  (also catches NaN)
            return wm_out[: i + 1], wl_out[: i + 1], wmeas_out[: i + 1], u_out[: i + 1], i + 1
    return wm_out, wl_out, wmeas_out, u_out, None


def pidk_loop(
    k: float,
    memory_samples: int = 100,
    plant: TorsionalPlant | None = None,
    *,
    dt: float = 1e-3,
    Kp: float | None = None,
    Ki: float | None = None,
    Kd: float | None = None,
    substeps: int = 20,
    integer_realization: str = "backward",
) -> Any:
    """The experiment's block diagram as one python-control system.

    Parameters
    ----------
    k : float
        D order, 0 <= k <= 1.
    memory_samples : int, default 100
        STS memory L/T >= 1.
    plant : TorsionalPlant, optional
        Plant (default: the damped default of
        :func:`torsional_three_inertia`).
    dt : float, default 1e-3
        Sampling period T > 0.
    Kp, Ki, Kd : float, optional
        Gains (defaults: CDM K_p, K_d, K_i = 18.032).
    substeps : int, default 20
        RK4 sub-steps of the plant per period.
    integer_realization : {"backward", "sts"}, default "backward"
        Realization of integer k (see :func:`d_filter`).

    Returns
    -------
    control.InterconnectedSystem
        Discrete system with inputs ``omega_r``, ``T_l`` and outputs
        ``omega_m``, ``omega_l``, ``omega_meas``, ``T_m``: plant
        (:func:`focontrol.sim.sampled_plant`), encoder (quantizer and
        backward difference) or ideal sensor, trapezoidal integrator of
        the error, D^k (:func:`focontrol.sim.fo_block`), the PID^k law,
        saturation and the computation delay.

    Raises
    ------
    ValueError
        On bad arguments.

    Notes
    -----
    Built with :func:`control.interconnect` (signals connected by name);
    run with :func:`control.input_output_response` on t_i = i dt. Cost per
    sample: python-control's interconnection overhead (~1 ms) plus
    4 * substeps plant evaluations.

    References
    ----------
    The paper Fig. 13, §5.3-§5.5; Book §13.3.
    """
    import control

    from ..approx.discrete_filter import DiscreteFilter
    from ..sim.blocks import fo_block, quantizer, saturation, unit_delay

    p = plant if plant is not None else torsional_three_inertia()
    T = check_real("dt", dt, gt=0.0)
    kp, ki, kd = _gains(p, Kp, Ki, Kd)
    filt = d_filter(k, memory_samples, T, integer_realization=integer_realization)
    q = p.encoder_step
    outs = ("omega_m", "theta_m", "omega_l") if q is not None else ("omega_m", "omega_l")
    blocks: list[Any] = [p.block(T, substeps=substeps, outputs=outs, name="plant")]
    if q is not None:
        blocks.append(quantizer(q, mode="floor", inputs="theta_m", outputs="theta_q", name="enc"))
        blocks.append(
            fo_block(
                DiscreteFilter([1.0 / T, -1.0 / T], [1.0], T),
                inputs="theta_q",
                outputs="omega_meas",
                name="speed",
            )
        )
    else:
        blocks.append(
            control.nlsys(
                None,
                lambda t, x, u, prm: np.array([u[0]]),
                inputs=["omega_m"],
                outputs=["omega_meas"],
                dt=None,
                name="tacho",
            )
        )
    blocks.append(control.summing_junction(["omega_r", "-omega_meas"], "e", dt=None, name="err"))
    blocks.append(
        fo_block(
            DiscreteFilter([0.5 * T, 0.5 * T], [1.0, -1.0], T),
            inputs="e",
            outputs="i_e",
            name="integrator",
        )
    )
    blocks.append(fo_block(filt, inputs="omega_meas", outputs="d_w", name="Dk"))
    blocks.append(
        control.nlsys(
            None,
            lambda t, x, u, prm: np.array([ki * u[0] - kp * u[1] - kd * u[2]]),
            inputs=["i_e", "omega_meas", "d_w"],
            outputs=["v"],
            dt=None,
            name="law",
        )
    )
    lim = p.params.torque_limit
    dly = p.params.delay_samples
    blocks.append(saturation(-lim, lim, inputs="v", outputs="u_c" if dly else "T_m", name="sat"))
    if dly:
        blocks.append(unit_delay(T, samples=dly, inputs="u_c", outputs="T_m", name="delay"))
    return control.interconnect(
        blocks,
        inplist=["omega_r", "T_l"],
        outlist=["omega_m", "omega_l", "omega_meas", "T_m"],
        inputs=["omega_r", "T_l"],
        outputs=["omega_m", "omega_l", "omega_meas", "T_m"],
        name="pidk_loop",
    )


def run_experiment(
    k: float,
    memory_samples: int = 100,
    *,
    plant: TorsionalPlant | None = None,
    dt: float = 1e-3,
    duration: float = 1.0,
    omega_ref: float = 10.0,
    Kp: float | None = None,
    Ki: float | None = None,
    Kd: float | None = None,
    load_torque: float = 0.0,
    load_time: float = 0.5,
    substeps: int = 20,
    integer_realization: str = "backward",
    engine: str = "fast",
    residual_window: tuple[float, float] | None = None,
    ignore_errors: bool = False,
) -> ExperimentResult:
    """Simulate one run of the paper's PID^k speed-control experiment.

    Parameters
    ----------
    k : float
        Order of D^k, 0 <= k <= 1 (0 and 1 are the integer limits, see
        ``integer_realization``).
    memory_samples : int, default 100
        STS memory L/T in samples, >= 1 (paper: 5 and 100).
    plant : TorsionalPlant, optional
        Plant; default ``torsional_three_inertia()`` (Table 1 with mesh
        damping, friction and the 8000 pulse/rev encoder).
    dt : float, default 1e-3
        Sampling period T in seconds, > 0 (paper: 1 ms).
    duration : float, default 1.0
        Simulated time in seconds, >= 10 dt.
    omega_ref : float, default 10.0
        Speed step at t = 0 in rad/s (not stated in the paper).
    Kp, Ki, Kd : float, optional
        Gains; defaults K_p, K_d from eq. (31) (lumped inertia) and
        K_i = 18.032 (paper §5.5).
    load_torque : float, default 0.0
        Load (disturbance) torque step in N m.
    load_time : float, default 0.5
        Time of the load step in seconds.
    substeps : int, default 20
        RK4 sub-steps per sampling period, >= 1.
    integer_realization : {"backward", "sts"}, default "backward"
        D at k = 1 and k = 0 (see :func:`d_filter`).
    engine : {"fast", "interconnect"}, default "fast"
        Tight loop, or the python-control block diagram of
        :func:`pidk_loop` (same results, ~10x slower).
    residual_window : tuple of float, optional
        Window of the residual-oscillation metrics; default the last 40 %
        of the run.
    ignore_errors : bool, default False
        If the simulation diverges: False raises NumericalError; True
        returns the run up to that point with ``success=False``.

    Returns
    -------
    ExperimentResult
        ``t``, ``omega_m``, ``omega_l``, ``omega_meas``, ``torque`` and
        ``metrics`` (keys :data:`METRIC_KEYS`).

    Raises
    ------
    ValueError
        If k is outside [0, 1], memory_samples < 1, dt <= 0, duration <
        10 dt, substeps < 1 or an option is unknown.
    focontrol.NumericalError
        If the loop diverges (|state| > 1e9) and ``ignore_errors`` is
        False; the message gives the time.

    Notes
    -----
    Cost O(n (4 substeps + L/T)) for n = duration/dt samples: about
    0.3 s per simulated second with the defaults ("fast"). The plant is
    integrated with the input held over each period (ZOH); the measured
    speed is sampled at t_i and the torque computed from it is applied
    over [t_i, t_i + dt) (plus ``delay_samples`` of the plant).

    References
    ----------
    The paper §5.3-§5.5, eqs. (31)-(35), Figs. 13, 16-19; docs/errata.md
    P-9-P-18.

    Examples
    --------
    >>> r = run_experiment(0.6, 100, duration=0.1)
    >>> sorted(r.metrics)[:3]
    ['mean_speed', 'overshoot', 'peak_torque']
    """
    kk = check_real("k", k, ge=0.0, le=1.0)
    m = check_int("memory_samples", memory_samples, ge=1)
    T = check_real("dt", dt, gt=0.0)
    dur = check_real("duration", duration, gt=0.0)
    if dur < 10.0 * T:
        raise ValueError(f"duration must be >= 10 dt = {10 * T:g} s, got {dur:g}")
    ref = check_real("omega_ref", omega_ref)
    tl = check_real("load_torque", load_torque)
    tlt = check_real("load_time", load_time, ge=0.0)
    nsub = check_int("substeps", substeps, ge=1)
    how = check_option("integer_realization", integer_realization, ("backward", "sts"))
    eng = check_option("engine", engine, ("fast", "interconnect"))
    p = plant if plant is not None else torsional_three_inertia()
    if not isinstance(p, TorsionalPlant):
        raise TypeError(f"plant must be a TorsionalPlant, got {type(p).__name__}")
    gains = _gains(p, Kp, Ki, Kd)
    filt = d_filter(kk, m, T, integer_realization=how)
    n = round(dur / T)
    t: FloatArray = np.arange(n, dtype=float) * T
    load = np.where(t >= tlt - 1e-12, tl, 0.0)
    integer = kk in (0.0, 1.0) and how == "backward"
    config: dict[str, Any] = {
        "dt": T,
        "duration": dur,
        "omega_ref": ref,
        "Kp": gains[0],
        "Ki": gains[1],
        "Kd": gains[2],
        "load_torque": tl,
        "load_time": tlt,
        "substeps": nsub,
        "integer_realization": how,
        "d_filter": filt.method,
        "d_taps": int(filt.length),
        "plant": p.params.as_dict(),
        "preset": p.preset,
    }
    diverged_at: int | None = None
    if eng == "fast":
        wm, wl, wmeas, u, diverged_at = _fast(p, filt.stream(), gains, T, n, ref, load, nsub)
    else:
        import control

        sys = pidk_loop(
            kk, m, p, dt=T, Kp=gains[0], Ki=gains[1], Kd=gains[2], substeps=nsub,
            integer_realization=how,
        )  # fmt: skip
        inputs = np.vstack([np.full(n, ref), load])
        try:
            resp = control.input_output_response(sys, t, inputs)
            out = np.asarray(resp.outputs)
            wm, wl, wmeas, u = out[0], out[1], out[2], out[3]
        except NumericalError as exc:
            if not ignore_errors:
                raise
            msg = str(exc)
            empty: FloatArray = np.zeros(0)
            return ExperimentResult(
                kk, None if integer else m, empty, empty, empty, empty, empty,
                dict.fromkeys((*METRIC_KEYS, "mean_speed"), math.nan),
                success=False, message=msg, engine=eng, config=config,
            )  # fmt: skip
    tt: FloatArray = t[: wm.size]
    success = diverged_at is None
    message = "ok"
    if not success:
        message = (
            f"PID^k loop (k={kk:g}) diverged at t = {tt[-1] + T:.6g} s "
            f"(|state| > {_DIVERGENCE:g}); the closed loop is unstable"
        )
        if not ignore_errors:
            raise NumericalError(message)
    step_end = tlt if (tl != 0.0 and tlt < dur) else None
    if success:
        metrics = compute_metrics(
            tt, wm, u, omega_ref=ref, torque_limit=p.params.torque_limit,
            step_end=step_end, residual_window=residual_window,
        )  # fmt: skip
    else:
        metrics = dict.fromkeys((*METRIC_KEYS, "mean_speed"), math.nan)
    return ExperimentResult(
        k=kk,
        memory_samples=None if integer else m,
        t=tt,
        omega_m=wm,
        omega_l=wl,
        omega_meas=wmeas,
        torque=u,
        metrics=metrics,
        success=success,
        message=message,
        engine=eng,
        config=config,
    )
