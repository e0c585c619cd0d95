"""Hydraulic canals of Book Chapter 16: the laboratory canal and the PK8 pool.

Plants: the second-order-plus-delay model (16.6)
G(s) = K e^{-tau s} / ((1 + T_1 s)(1 + T_2 s)) of

* the laboratory canal of §16.2-§16.5 (K = 0.6, T_1 = 10 s, T_2 = 1 s,
  tau = 2.6 s; extreme plants of the range (16.7); T = 0.1 s; noise filter
  F(s) = (8/(s + 8))^2 of (16.1), a low-pass with a double pole at 8 rad/s,
  not the "band-pass" of the text, docs/errata.md E14.21);
* the pool PK8 of the Aragon Imperial Main Canal of §16.8-§16.9 (K = 1.11,
  T_1 = 1250 s, T_2 = 50 s, tau = 550 s, delay range 500-1450 s, T = 60 s).

Studies: :func:`lab_canal_study` designs the FPI, PI and PID of §16.4-§16.5
with :func:`focontrol.design.tune_fopi_margins` and simulates Table 16.1
with :func:`simulate_canal_loop` (controller sampled at T = 0.1 s with a ZOH,
Grünwald-Letnikov operators of full memory, no noise filter in the loop --
the only conditions under which the table reproduces, docs/errata.md
E14.26); the experimental N = 500 memory removes the FPI's integral action.
:func:`pk8_canal_study` runs the Smith-predictor family of §16.7-§16.9
with :func:`focontrol.design.tune_smith_predictor` and shows that the
printed SP-PID's delay limit tau_hat = 1410 s is not reproducible
(docs/errata.md E14.28).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._typing import FloatArray
from .._validation import check_int, check_real
from ..lti import FOTF

__all__ = [
    "CanalPlants",
    "LabCanalStudy",
    "PK8CanalStudy",
    "canal_plant",
    "lab_canal",
    "lab_canal_study",
    "pk8_canal",
    "pk8_canal_study",
    "simulate_canal_loop",
]


@dataclass(frozen=True)
class CanalPlants:
    """A canal pool's nominal model, its extreme plants and its sampling.

    Attributes
    ----------
    name : str
        "laboratory canal" or "PK8 pool".
    nominal : FOTF
        G_0(s) = K_0 e^{-tau_0 s}/((1 + T_10 s)(1 + T_20 s)) (16.6).
    params : tuple of (str, float)
        ``K``, ``T1``, ``T2``, ``tau`` of the nominal model (seconds).
    extremes : tuple of (str, FOTF)
        Named extreme plants of the operating range: ("min_gain", ...),
        ("max_gain", ...) for the laboratory canal (Book L7599),
        ("tau_min", ...), ("tau_max", ...) for PK8 (delay 500 / 1450 s).
    sample_time : float
        Controller sampling period in seconds (0.1 / 60).
    noise_filter : FOTF or None
        Level-measurement filter F(s) (16.1) of the laboratory canal.
    source : str
        Where the numbers are printed and which corrections apply.
    """

    name: str
    nominal: FOTF
    params: tuple[tuple[str, float], ...]
    extremes: tuple[tuple[str, FOTF], ...]
    sample_time: float
    noise_filter: FOTF | None
    source: str


def canal_plant(K: float, T1: float, T2: float, tau: float) -> FOTF:
    """Second-order-plus-delay canal model (16.6).

    Parameters
    ----------
    K : float
        Static gain (m/m), K > 0.
    T1, T2 : float
        Time constants in seconds, > 0.
    tau : float
        Pool delay in seconds (16.4), tau >= 0.

    Returns
    -------
    FOTF
        K e^{-tau s} / ((1 + T1 s)(1 + T2 s)), exact.

    Raises
    ------
    ValueError
        If a parameter is out of range or not finite.
    TypeError
        If a parameter is not a real number.

    References
    ----------
    Book §16.3, eqs. (16.5)-(16.6).
    """
    k = check_real("K", K, gt=0.0)
    t1 = check_real("T1", T1, gt=0.0)
    t2 = check_real("T2", T2, gt=0.0)
    d = check_real("tau", tau, ge=0.0)
    den = np.polymul([t1, 1.0], [t2, 1.0])
    return FOTF([k], None, [float(v) for v in den], [2.0, 1.0, 0.0], delay=d)


def lab_canal() -> CanalPlants:
    """The laboratory canal of UCLM (Book §16.2-§16.5) with its extremes.

    Parameters
    ----------
    None

    Returns
    -------
    CanalPlants
        Nominal K = 0.6, T1 = 10 s, T2 = 1 s, tau = 2.6 s (Book L7485);
        ``min_gain`` (0.2, 12.4, 1.6, 2.6) and ``max_gain`` (1.1, 7.9, 0.3,
        2.6) of the range (16.7); T = 0.1 s; F(s) = (8/(s + 8))^2.

    References
    ----------
    Book §16.2-§16.3, eqs. (16.1), (16.6), (16.7); docs/errata.md E14.21.
    """
    return CanalPlants(
        name="laboratory canal",
        nominal=canal_plant(0.6, 10.0, 1.0, 2.6),
        params=(("K", 0.6), ("T1", 10.0), ("T2", 1.0), ("tau", 2.6)),
        extremes=(
            ("min_gain", canal_plant(0.2, 12.4, 1.6, 2.6)),
            ("max_gain", canal_plant(1.1, 7.9, 0.3, 2.6)),
        ),
        sample_time=0.1,
        noise_filter=FOTF([64.0], None, [1.0, 16.0, 64.0], [2.0, 1.0, 0.0]),
        source=(
            "Book §16.3 (nominal model, range (16.7)) and §16.4.3 (extreme plants); "
            "F(s) of (16.1) is a low-pass (docs/errata.md E14.21)"
        ),
    )


def pk8_canal() -> CanalPlants:
    """Pool PK8 of the Aragon Imperial Main Canal (Book §16.8-§16.9).

    Parameters
    ----------
    None

    Returns
    -------
    CanalPlants
        Nominal K = 1.11, T1 = 1250 s, T2 = 50 s, tau = 550 s at 14 m^3/s
        (Book L7957); ``tau_min`` (500 s) and ``tau_max`` (1450 s) for
        discharges 10-25 m^3/s (the other parameters stay nominal); T = 60 s;
        no noise filter.

    References
    ----------
    Book §16.8, L7953-L7968.
    """
    return CanalPlants(
        name="PK8 pool",
        nominal=canal_plant(1.11, 1250.0, 50.0, 550.0),
        params=(("K", 1.11), ("T1", 1250.0), ("T2", 50.0), ("tau", 550.0)),
        extremes=(
            ("tau_min", canal_plant(1.11, 1250.0, 50.0, 500.0)),
            ("tau_max", canal_plant(1.11, 1250.0, 50.0, 1450.0)),
        ),
        sample_time=60.0,
        noise_filter=None,
        source="Book §16.8 (nominal model and delay range)",
    )


def _rational(plant: FOTF) -> tuple[FloatArray, FloatArray, float]:
    """Numerator, denominator (descending powers) and input delay of G' e^{-tau s}."""
    if plant.has_loop_delay() or not plant.is_integer_order() or not plant.is_strictly_proper():
        raise ValueError(
            f"plant must be a strictly proper rational G'(s) times exp(-tau s), got {plant}"
        )
    tf = FOTF(plant.num, None, plant.den).to_control()
    return (
        np.asarray(tf.num[0][0], dtype=float),
        np.asarray(tf.den[0][0], dtype=float),
        float(plant.delay),
    )


def simulate_canal_loop(
    plant: FOTF,
    terms: tuple[tuple[float, float], ...],
    *,
    dt: float = 0.1,
    memory: int | None = None,
    eta: float = 0.0,
    horizon: float = 500.0,
    substeps: int = 10,
) -> Any:
    """Unit-step response of a sampled GL controller on a canal plant.

    Parameters
    ----------
    plant : FOTF
        Rational plant times an input delay, G'(s) e^{-tau s}; tau is
        rounded to a multiple of ``dt``.
    terms : tuple of (gain, order)
        Controller u = sum gain * D^order e, each D^order the
        Grünwald-Letnikov difference (16.17) T^-order sum w_j e_{k-j}
        (order 0: the error itself; order -1: the rectangular integral
        T sum e_j). The printed FPI (16.16) is ((2, -0.37), (3.2, 0.63));
        the printed PI 0.2(1 + 18.1 s)/s is ((3.62, 0), (0.2, -1)).
    dt : float, default 0.1
        Controller sampling period in seconds (ZOH on its output).
    memory : int, optional
        GL memory N in samples (16.17); None: full memory.
    eta : float, default 0
        PI factor (s + eta)/s implemented as û = u + eta T sum u_j (16.18).
    horizon : float, default 500
        Simulated time in seconds.
    substeps : int, default 10
        Output samples per controller period (the plant is discretized
        exactly, ZOH, at dt/substeps).

    Returns
    -------
    control.TimeResponseData
        ``time`` on the grid of step dt/substeps; ``outputs`` of shape
        (2, N) labelled "y" (the level, reference r = 1 applied at t = 0 to
        the error e = 1 - y) and "u" (the held control signal at the plant
        input, after the delay); ``inputs`` the reference.

    Raises
    ------
    ValueError
        If an argument is out of range or the plant is not rational times a
        delay.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    Exact for the sampled-data loop (the plant is integrated exactly under
    the ZOH); the FO operators cost O(n^2) for full memory over n samples,
    O(n N) with memory N.

    References
    ----------
    Book §16.4.3, eqs. (16.16)-(16.18), Table 16.1; docs/errata.md E14.26.
    """
    import scipy.signal as ssig

    from ..special import gl_weights

    if not isinstance(plant, FOTF):
        raise TypeError(f"plant must be an FOTF, got {type(plant).__name__}")
    T = check_real("dt", dt, gt=0.0)
    hz = check_real("horizon", horizon, gt=0.0)
    sub = check_int("substeps", substeps, ge=1)
    e_pi = check_real("eta", eta, ge=0.0)
    mem = None if memory is None else check_int("memory", memory, ge=1)
    if not isinstance(terms, tuple) or not terms:
        raise TypeError(f"terms must be a non-empty tuple of (gain, order) pairs, got {terms!r}")
    tl = []
    for i, pair in enumerate(terms):
        if not (isinstance(pair, tuple) and len(pair) == 2):
            raise TypeError(f"terms[{i}] must be a (gain, order) pair, got {pair!r}")
        tl.append((check_real(f"terms[{i}][0]", pair[0]), check_real(f"terms[{i}][1]", pair[1])))
    npoly, dpoly, tau = _rational(plant)
    A, B, C, D = ssig.tf2ss(npoly, dpoly)
    h = T / sub
    Ah, Bh, *_ = ssig.cont2discrete((A, B, C, D), h, method="zoh")
    Cv = np.asarray(C, dtype=float)[0]
    nx = A.shape[0]
    # outputs inside one period: y(kT + j h) = P_j x_k + q_j u_k
    P = np.empty((sub, nx))
    q = np.empty(sub)
    Aj = np.eye(nx)
    Sj = np.zeros(nx)
    for j in range(sub):
        P[j] = Cv @ Aj
        q[j] = float(Cv @ Sj)
        Sj = Ah @ Sj + Bh[:, 0]
        Aj = Ah @ Aj
    AT, BT = Aj, Sj
    n = round(hz / T)
    d = round(tau / T)
    M = n + 1 if mem is None else mem + 1
    ws = [(g * T ** (-a), gl_weights(a, M)[::-1]) for g, a in tl]
    e = np.zeros(n + 1)
    uh = np.zeros(n + 1)
    x = np.zeros(nx)
    y = np.empty(n * sub + 1)
    uo = np.empty(n * sub + 1)
    acc = 0.0
    for k in range(n + 1):
        e[k] = 1.0 - float(Cv @ x)
        lo = max(0, k + 1 - M)
        v = 0.0
        for g, w in ws:
            v += g * float(w[M - (k + 1 - lo) :] @ e[lo : k + 1])
        acc += T * v
        uh[k] = v + e_pi * acc
        if k == n:
            break
        uin = uh[k - d] if k >= d else 0.0
        y[k * sub : (k + 1) * sub] = P @ x + q * uin
        uo[k * sub : (k + 1) * sub] = uin
        x = AT @ x + BT * uin
    y[-1] = float(Cv @ x)
    uo[-1] = uh[n - d] if n >= d else 0.0
    import control

    tt: FloatArray = np.arange(n * sub + 1, dtype=float) * h
    return control.TimeResponseData(
        tt,
        np.vstack([y, uo]),
        inputs=np.ones_like(tt),
        output_labels=["y", "u"],
        input_labels=["r"],
        title="sampled GL loop",
    )


def _settling(resp: Any) -> float:
    """5 % settling time about 1 (last exit from the band, Book L7630)."""
    from ..analysis import step_info

    t = np.asarray(resp.time, dtype=float)
    y = np.asarray(resp.outputs[0], dtype=float)
    info = step_info(y, t, final_output=1.0, SettlingTimeThreshold=0.05)
    assert isinstance(info, dict)
    return float(info["SettlingTime"])


@dataclass(frozen=True)
class LabCanalStudy:
    """Reproduced numbers of the laboratory-canal study (Book §16.4-§16.6).

    Attributes
    ----------
    lam, fpi_kp, fpi_ki, fpi_gm, fpi_wcg : float
        Max-GM FPI (16.12): order, gains, gain margin and its phase
        crossover (rad/s). Book: 0.37, 3.2, 2, 3.1, 0.54.
    pi_kp, pi_ki, pi_gm, pi_wcg : float
        PI (lam = 1). Book: 3.62, 0.2, 2.4, 0.47.
    pid_kp, pid_ki, pid_kd, pid_gm, pid_wcg : float
        Max-GM PID (16.22). Book: 3.67, 0.37, 4.18, 3.1, 0.645.
    noise_db_fpi, noise_db_pid : float
        |L(j pi/T)| in dB of the printed FPI and PID (no F(s)). Book: -55.4,
        -42.
    delay_limit : float
        tau_hat = phi_m/w_cg + tau_0 (16.24), s.
    plants : tuple of str
        Column order of the tables: ("min_gain", "nominal", "max_gain").
    settling_pi, settling_fpi_pi : tuple of float
        Table 16.1, s (full-memory GL, T = 0.1 s ZOH, no F(s)). Empty when
        not simulated.
    settling_fpi_pi_n500 : tuple of float
        The same FPI-PI with the GL memory N = 500 (does not match the table).
    final_fpi_n500, final_fpi_full : tuple of float
        y(horizon) of the FPI (16.16) without PI factor, N = 500 (integral
        action lost) and full memory (still creeping).
    horizon : float
        Simulated time, s.
    gl_errors : tuple of (float, float, float)
        (omega, dB, degrees): error of the discrete FPI (16.16), T = 0.1 s,
        N = 500, against 2(1 + 1.6 s)/s^0.37 (book: < 1 dB and < 5 deg
        within a decade of omega_cg; true only near omega_cg).
    gl_dc_gain : float
        DC gain of the truncated D^-0.37 (finite: no integral action).
    worst_distance : tuple of (str, float)
        min |1 + L(j omega)| over a 10 x 6 x 6 grid of the range (16.7) for
        the designed PI and the printed FPI, PID and FPI-PI (Nichols
        robustness, Figs. 16.12-16.13).
    """

    lam: float
    fpi_kp: float
    fpi_ki: float
    fpi_gm: float
    fpi_wcg: float
    pi_kp: float
    pi_ki: float
    pi_gm: float
    pi_wcg: float
    pid_kp: float
    pid_ki: float
    pid_kd: float
    pid_gm: float
    pid_wcg: float
    noise_db_fpi: float
    noise_db_pid: float
    delay_limit: float
    plants: tuple[str, ...]
    settling_pi: tuple[float, ...]
    settling_fpi_pi: tuple[float, ...]
    settling_fpi_pi_n500: tuple[float, ...]
    final_fpi_n500: tuple[float, ...]
    final_fpi_full: tuple[float, ...]
    horizon: float
    gl_errors: tuple[tuple[float, float, float], ...]
    gl_dc_gain: float
    worst_distance: tuple[tuple[str, float], ...]


def _gl_response(terms: tuple[tuple[float, float], ...], w: FloatArray, T: float, N: int) -> Any:
    """Frequency response of sum gain * GL difference with N past samples."""
    from ..special import gl_weights

    z = np.exp(-1j * np.outer(w, np.arange(N + 1)) * T)
    return sum(g * T ** (-a) * (z @ gl_weights(a, N + 1)) for g, a in terms)


def _worst_distance(controller: Any) -> float:
    """min |1 + C G| over the 10 x 6 x 6 grid of the canal range (16.7)."""
    w = np.logspace(-2, 1, 4000)
    s = 1j * w
    c = controller(s)
    best = math.inf
    for K in np.linspace(0.2, 1.1, 10):
        for T1 in np.linspace(7.9, 12.4, 6):
            for T2 in np.linspace(0.3, 1.6, 6):
                L = c * K * np.exp(-2.6 * s) / ((1 + T1 * s) * (1 + T2 * s))
                best = min(best, float(np.min(np.abs(1 + L))))
    return best


#: the printed controllers of the laboratory canal as GL terms (16.16)
PRINTED_PI: tuple[tuple[float, float], ...] = ((3.62, 0.0), (0.2, -1.0))
PRINTED_FPI: tuple[tuple[float, float], ...] = ((2.0, -0.37), (3.2, 0.63))


def lab_canal_study(*, simulate: bool = True, horizon: float = 500.0) -> LabCanalStudy:
    """Run the laboratory-canal study: FPI/PI/PID designs and Table 16.1.

    Parameters
    ----------
    simulate : bool, default True
        Also simulate Table 16.1 and the N = 500 memory effect (18 sampled
        loops, about 10 s); False: designs and margins only (about 2 s).
    horizon : float, default 500
        Simulated time in seconds, > 0.

    Returns
    -------
    LabCanalStudy
        The reproduced numbers (see its attributes).

    Raises
    ------
    ValueError
        If ``horizon`` is not positive.

    Notes
    -----
    Specifications w_cg = 0.2 rad/s, phi_m = 60 deg (Book L7541-L7543). The
    designs are :func:`focontrol.design.tune_fopi_margins`; the simulations
    :func:`simulate_canal_loop` with the printed controllers
    0.2(1 + 18.1 s)/s and 2(1 + 1.6 s)/s^0.37 times (s + 0.02)/s. Reproduced:
    Table 16.1 PI 79.36 / 28.40 / 71.59 s (book 79.4 / 28.4 / 71.6) and
    FPI-PI 56.11 / 28.42 / 25.07 s (book 56.1 / 28.4 / 25.1).

    References
    ----------
    Book §16.4-§16.6, eqs. (16.9)-(16.24), Table 16.1; docs/errata.md
    E14.24-E14.26.
    """
    from ..design import fopid, tune_fopi_margins

    hz = check_real("horizon", horizon, gt=0.0)
    if not isinstance(simulate, bool):
        raise TypeError(f"simulate must be a bool, got {simulate!r}")
    lc = lab_canal()
    g = lc.nominal
    wc, pm = 0.2, 60.0
    f = tune_fopi_margins(g, wc, pm)
    p = tune_fopi_margins(g, wc, pm, lam=1.0)
    d = tune_fopi_margins(g, wc, pm, structure="pid")
    wn = math.pi / lc.sample_time
    from ..design import fpi

    lf = fpi(3.2, 2.0, 0.37) * g
    lp = fopid(3.67, 0.37, 4.18) * g
    ndb_f = 20.0 * math.log10(abs(complex(lf(1j * wn))))
    ndb_p = 20.0 * math.log10(abs(complex(lp(1j * wn))))
    plants = (lc.extremes[0][1], g, lc.extremes[1][1])
    wq = np.array([0.02, 0.2, 0.54, 2.0, 10.0])
    ratio = _gl_response(PRINTED_FPI, wq, 0.1, 500) / ((3.2j * wq + 2.0) / (1j * wq) ** 0.37)
    gl_err = tuple(
        (float(x), float(20 * np.log10(abs(r))), float(np.degrees(np.angle(r))))
        for x, r in zip(wq, ratio, strict=True)
    )
    s_pi: tuple[float, ...] = ()
    s_fp: tuple[float, ...] = ()
    s_fn: tuple[float, ...] = ()
    f_n: tuple[float, ...] = ()
    f_f: tuple[float, ...] = ()
    if simulate:
        T = lc.sample_time
        s_pi = tuple(
            _settling(simulate_canal_loop(q, PRINTED_PI, dt=T, horizon=hz)) for q in plants
        )
        s_fp = tuple(
            _settling(simulate_canal_loop(q, PRINTED_FPI, dt=T, eta=0.02, horizon=hz))
            for q in plants
        )
        s_fn = tuple(
            _settling(simulate_canal_loop(q, PRINTED_FPI, dt=T, eta=0.02, memory=500, horizon=hz))
            for q in plants
        )
        f_n = tuple(
            float(simulate_canal_loop(q, PRINTED_FPI, dt=T, memory=500, horizon=hz).outputs[0, -1])
            for q in plants
        )
        f_f = tuple(
            float(simulate_canal_loop(q, PRINTED_FPI, dt=T, horizon=hz).outputs[0, -1])
            for q in plants
        )
    return LabCanalStudy(
        lam=float(f.params["lam"]),
        fpi_kp=float(f.params["Kp"]),
        fpi_ki=float(f.params["Ki"]),
        fpi_gm=float(f.achieved["gm"]),
        fpi_wcg=float(f.achieved["wcg"]),
        pi_kp=float(p.params["Kp"]),
        pi_ki=float(p.params["Ki"]),
        pi_gm=float(p.achieved["gm"]),
        pi_wcg=float(p.achieved["wcg"]),
        pid_kp=float(d.params["Kp"]),
        pid_ki=float(d.params["Ki"]),
        pid_kd=float(d.params["Kd"]),
        pid_gm=float(d.achieved["gm"]),
        pid_wcg=float(d.achieved["wcg"]),
        noise_db_fpi=ndb_f,
        noise_db_pid=ndb_p,
        delay_limit=math.radians(pm) / wc + g.delay,
        plants=("min_gain", "nominal", "max_gain"),
        settling_pi=s_pi,
        settling_fpi_pi=s_fp,
        settling_fpi_pi_n500=s_fn,
        final_fpi_n500=f_n,
        final_fpi_full=f_f,
        horizon=hz,
        gl_errors=gl_err,
        gl_dc_gain=float(np.real(_gl_response(((1.0, -0.37),), np.array([0.0]), 0.1, 500)[0])),
        worst_distance=(
            ("PI", _worst_distance(lambda s: p.params["Kp"] + p.params["Ki"] / s)),
            ("FPI", _worst_distance(lambda s: (3.2 * s + 2.0) / s**0.37)),
            ("PID", _worst_distance(lambda s: 3.67 + 0.37 / s + 4.18 * s)),
            ("FPI-PI", _worst_distance(lambda s: (3.2 * s + 2.0) / s**0.37 * (s + 0.02) / s)),
        ),
    )


@dataclass(frozen=True)
class PK8CanalStudy:
    """Reproduced numbers of the PK8 Smith-predictor study (Book §16.9).

    Attributes
    ----------
    pi_kp, pi_ki : float
        Standard-loop PI at w_cg = 0.0019 (16.44)-(16.45): Ki < 0, unusable.
    x_sp : complex
        X_SP = e^{j phi_m}/G_0'(j w_cg) (16.35) at w_cg = 0.0025.
    sp_pi_kp, sp_pi_ki, sp_pi_tau_hat : float
        SP-PI (16.46); tau_hat (16.47) in s (book 1230).
    sp_pi_overshoot, sp_pi_settling, sp_pi_u_max : float
        Its nominal step: % / s (delay included) / peak control (book 15.2,
        2615, 2.46).
    sp_fi_lam, sp_fi_ki : float
        SP-FI (16.40) (book 0.45, 0.2).
    sp_fi_m_tau_hat, sp_fi_m_overshoot, sp_fi_m_settling, sp_fi_m_u_max : float
        Printed SP-FI-M 0.2/s^0.45 (s + 7e-5)/s (book 1408 s, 8.3 %, 1980 s,
        2.36).
    sp_fpi_kp, sp_fpi_ki : float
        SP-FPI at lam = 0.2 (16.43) (book -3.71, 1.89).
    tau_hat_curve : tuple of (float, float)
        (lam, tau_hat) of the SP-FPI without the factor (Fig. 16.34).
    sp_fpi_m_tau_hat, sp_fpi_m_overshoot, sp_fpi_m_u_max, sp_fpi_m_settling : float
        Printed SP-FPI-M (16.51) (book 1450 s, 8.3 %, 2.5, 1871 s -- the
        settling time is not reproduced, docs/errata.md E14.29).
    sp_pid_crossings : tuple of float
        Printed SP-PID 2.26 + 0.0018/s - 483 s (16.48): every plant delay
        below 2000 s at which the predictor loop (16.47) has a root on the
        imaginary axis.
    sp_pid_rhp_roots : tuple of (float, int)
        (tau, number of right-half-plane roots) by the argument principle.
    sp_pid_tau_hat : float
        Smallest destabilizing delay above tau_0 (book 1410, not
        reproducible, docs/errata.md E14.28).
    sp_pid_dm_settling, sp_pid_dm_u_max : float
        Nominal step with the derivative on the measurement (the reading
        that matches the printed u_max = 3.19).
    """

    pi_kp: float
    pi_ki: float
    x_sp: complex
    sp_pi_kp: float
    sp_pi_ki: float
    sp_pi_tau_hat: float
    sp_pi_overshoot: float
    sp_pi_settling: float
    sp_pi_u_max: float
    sp_fi_lam: float
    sp_fi_ki: float
    sp_fi_m_tau_hat: float
    sp_fi_m_overshoot: float
    sp_fi_m_settling: float
    sp_fi_m_u_max: float
    sp_fpi_kp: float
    sp_fpi_ki: float
    tau_hat_curve: tuple[tuple[float, float], ...]
    sp_fpi_m_tau_hat: float
    sp_fpi_m_overshoot: float
    sp_fpi_m_u_max: float
    sp_fpi_m_settling: float
    sp_pid_crossings: tuple[float, ...]
    sp_pid_rhp_roots: tuple[tuple[float, int], ...]
    sp_pid_tau_hat: float
    sp_pid_dm_settling: float
    sp_pid_dm_u_max: float


def _crossing_delays(c: FOTF, g0p: FOTF, tau0: float, tau_max: float) -> tuple[float, ...]:
    """All delays in (0, tau_max] where (16.47) has a root on the imaginary axis."""
    import scipy.optimize as sopt

    def z_of(x: FloatArray) -> FloatArray:
        L = np.asarray(c(1j * x), dtype=complex) * np.asarray(g0p(1j * x), dtype=complex)
        return np.asarray(-(1.0 + L) / L + np.exp(-1j * x * tau0))

    w = np.logspace(-6, 0, 120001)
    v = np.abs(z_of(w)) - 1.0
    out: list[float] = []
    for i in np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1])):
        x = float(
            sopt.brentq(lambda q: float(np.abs(z_of(np.array([q])))[0]) - 1.0, w[i], w[i + 1])
        )
        base = float(np.remainder(-np.angle(z_of(np.array([x]))[0]), 2 * math.pi)) / x
        k = 0
        while base + k * 2 * math.pi / x <= tau_max:
            out.append(base + k * 2 * math.pi / x)
            k += 1
    return tuple(sorted(out))


def pk8_canal_study(*, simulate: bool = True) -> PK8CanalStudy:
    """Run the PK8 Smith-predictor study (Book §16.9).

    Parameters
    ----------
    simulate : bool, default True
        Also compute the nominal step metrics (exact FO responses, about
        10 s); False: NaN for them.

    Returns
    -------
    PK8CanalStudy
        The reproduced numbers (see its attributes).

    Raises
    ------
    TypeError
        If ``simulate`` is not a bool.

    Notes
    -----
    Designs by :func:`focontrol.design.tune_smith_predictor` (w_cg =
    0.0025 rad/s, phi_m = 60 deg); the printed, rounded controllers are
    evaluated for the delay limits and steps. The SP-PID evidence: the
    imaginary-axis crossings of (16.47) on a 120001-point grid refined by
    Brent's method, and the right-half-plane root counts of
    :func:`focontrol.stability` (argument principle on the exact
    quasi-polynomial) at chosen delays.

    References
    ----------
    Book §16.6-§16.9, eqs. (16.34)-(16.51), Figs. 16.33-16.35;
    docs/errata.md E14.28-E14.31.
    """
    from ..analysis import stability
    from ..design import fopi, fopid, smith_predictor, tune_fopi_margins, tune_smith_predictor
    from ..design.fopi_margins import _delay_limit, _step_metrics

    if not isinstance(simulate, bool):
        raise TypeError(f"simulate must be a bool, got {simulate!r}")
    pk = pk8_canal()
    g = pk.nominal
    tau0 = g.delay
    g0p = FOTF(g.num, None, g.den)
    wc, pm = 0.0025, 60.0
    std = tune_fopi_margins(g, 0.0019, pm, lam=1.0)
    x_sp = complex(np.exp(1j * math.radians(pm))) / complex(g0p(1j * wc))
    tf = 8000.0 if simulate else None
    spi = tune_smith_predictor(g, wc, pm, structure="pi", tfinal=tf)
    sfi = tune_smith_predictor(g, wc, pm, structure="fi")
    sfp = tune_smith_predictor(g, wc, pm, structure="fpi", lam=0.2)
    curve = tuple(
        (
            lm,
            float(tune_smith_predictor(g, wc, pm, structure="fpi", lam=lm).achieved["delay_limit"]),
        )
        for lm in (0.15, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.8, 1.0)
    )
    c_fim = fopi(0.0, 0.2, 0.45, eta=7e-5)
    c_fpm = fopi(-3.71, 1.89, 0.2, eta=1.52e-4)
    c_pid = fopid(2.26, 0.0018, -483.0)
    nan = math.nan
    fim = fpm = (nan, nan, nan)
    dm = (nan, nan, nan)
    if simulate:
        fim = _step_metrics(
            c_fim * g0p / (1 + c_fim * g0p), c_fim / (1 + c_fim * g0p), tau0, 8000.0
        )
        fpm = _step_metrics(
            c_fpm * g0p / (1 + c_fpm * g0p), c_fpm / (1 + c_fpm * g0p), tau0, 8000.0
        )
        # derivative on the (predicted) measurement: u = (Kp + Ki/s) e - Kd s y'
        c_pi = fopi(2.26, 0.0018)
        u_dm = c_pi / (1 + c_pid * g0p)
        dm = _step_metrics(u_dm * g0p, u_dm, tau0, 8000.0)
    rhp = []
    for tau in (200.0, 350.0, 500.0, 550.0, 650.0, 750.0, 1000.0, 1410.0):
        rep = stability(smith_predictor(c_pid, g, canal_plant(1.11, 1250.0, 50.0, tau)))
        rhp.append((tau, int(rep.n_unstable)))
    return PK8CanalStudy(
        pi_kp=float(std.params["Kp"]),
        pi_ki=float(std.params["Ki"]),
        x_sp=x_sp,
        sp_pi_kp=float(spi.params["Kp"]),
        sp_pi_ki=float(spi.params["Ki"]),
        sp_pi_tau_hat=float(spi.achieved["delay_limit"]),
        sp_pi_overshoot=float(spi.achieved.get("overshoot", nan)),
        sp_pi_settling=float(spi.achieved.get("settling_time", nan)),
        sp_pi_u_max=float(spi.achieved.get("u_max", nan)),
        sp_fi_lam=float(sfi.params["lam"]),
        sp_fi_ki=float(sfi.params["Ki"]),
        sp_fi_m_tau_hat=_delay_limit(c_fim, g0p, tau0, wc),
        sp_fi_m_overshoot=fim[0],
        sp_fi_m_settling=fim[1],
        sp_fi_m_u_max=fim[2],
        sp_fpi_kp=float(sfp.params["Kp"]),
        sp_fpi_ki=float(sfp.params["Ki"]),
        tau_hat_curve=curve,
        sp_fpi_m_tau_hat=_delay_limit(c_fpm, g0p, tau0, wc),
        sp_fpi_m_overshoot=fpm[0],
        sp_fpi_m_u_max=fpm[2],
        sp_fpi_m_settling=fpm[1],
        sp_pid_crossings=_crossing_delays(c_pid, g0p, tau0, 2000.0),
        sp_pid_rhp_roots=tuple(rhp),
        sp_pid_tau_hat=_delay_limit(c_pid, g0p, tau0, wc),
        sp_pid_dm_settling=dm[1],
        sp_pid_dm_u_max=dm[2],
    )
