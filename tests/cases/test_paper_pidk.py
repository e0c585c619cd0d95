"""Tests of the paper's PID^k backlash experiment (paper §5.3-§5.5; docs/errata.md P-9-P-18)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.special import gamma

import focontrol as foc
from focontrol.approx import discretize
from focontrol.cases import torsional_three_inertia
from focontrol.cases.paper_pidk import (
    METRIC_KEYS,
    PAPER_KI,
    closed_loop_model,
    compute_metrics,
    d_filter,
    minor_loop,
    run_experiment,
    sampled_spectral_radius,
    sts_matrix,
)
from tests._eoc import observed_order

T = 1e-3


def _stable(g: foc.FOTF) -> tuple[bool, np.ndarray]:
    try:
        from focontrol.analysis.stability import stability
    except ImportError:  # until analysis.stability lands: principal-sheet poles
        poles = g.poles()
        return bool(np.all(poles.real < 0)), poles
    rep = stability(g)
    return bool(rep.stable), np.asarray(rep.poles)


# ---------------------------------------------------------------- STS realization, eqs. (21)-(34)
@pytest.mark.parametrize(
    ("alpha", "c", "pref"),
    [
        (0.2, [1, 0.74110113, -0.33287644, -0.11789268, -0.07465837, -0.05414405], 2.1371812),
        (0.5, [1, 0.41421356, -0.68216275, -0.14626437, -0.08176927, -0.05452743], 17.841241),
        (0.8, [1, 0.14869835, -0.90296742, -0.07492138, -0.03681083, -0.02253755], 136.78784),
    ],
)
def test_sts_coefficients_spec_vectors(alpha: float, c: list[float], pref: float) -> None:
    """Hand-computed eq. (34) vectors, index j (docs/errata.md P-15), and the eq. (33) prefactor."""
    b = np.asarray(d_filter(alpha, 5, T).b)
    assert T ** (-alpha) / (2 * gamma(2 - alpha)) == pytest.approx(pref, rel=1e-7)
    assert np.allclose(b / b[0], c, atol=1e-8)
    assert b[0] == pytest.approx(pref, rel=1e-7)


@pytest.mark.parametrize(
    ("alpha", "n", "dc"),
    [
        (0.2, 5, 2.4824),
        (0.2, 100, 1.3613),
        (0.5, 5, 8.0195),
        (0.5, 100, 1.7841),
        (0.8, 100, 1.3744),
    ],
)
def test_sts_dc_gain_telescopes(alpha: float, n: int, dc: float) -> None:
    b = np.asarray(d_filter(alpha, n, T).b)
    exact = (
        T ** (-alpha) * ((n + 1) ** (1 - alpha) - (n - 1) ** (1 - alpha)) / (2 * gamma(2 - alpha))
    )
    assert b.sum() == pytest.approx(exact, rel=1e-12)
    assert b.sum() == pytest.approx(dc, rel=1e-4)


@pytest.mark.parametrize("alpha", [0.2, 0.5, 0.8, 1.0])
def test_sts_matrix_causal_toeplitz(alpha: float) -> None:
    n = 30
    F = sts_matrix(alpha, n, T)
    assert np.all(np.triu(F, 1) == 0.0)  # causal (eq. (22))
    for j in range(n):
        d = np.diag(F, -j)
        assert np.all(d == d[0])  # constant along diagonals: LTI
    taps = np.asarray(d_filter(alpha, n - 1, T, integer_realization="sts").b)
    row = F[-1, ::-1]
    assert np.allclose(row[: taps.size], taps, rtol=1e-12, atol=0)
    # shifting the input shifts the output (time invariance, §3.2)
    v = np.random.default_rng(0).standard_normal(n)
    vs = np.concatenate([[0.0], v[:-1]])
    assert np.allclose(F @ vs, np.concatenate([[0.0], (F @ v)[:-1]]), atol=1e-9 * np.max(np.abs(F)))


def test_sts_integer_limits() -> None:
    """alpha -> 1: central difference (1 - z^-2)/(2T) with 0^0 := 0 (docs/errata.md P-16)."""
    b1 = np.asarray(d_filter(1.0, 10, T, integer_realization="sts").b)
    assert np.allclose(b1, [0.5 / T, 0.0, -0.5 / T])
    assert np.allclose(d_filter(1.0, 10, T).b, [1 / T, -1 / T])
    assert np.allclose(d_filter(0.0, 10, T).b, [1.0])
    assert np.allclose(d_filter(0.0, 10, T, integer_realization="sts").b, [0.5, 0.5])
    b99 = np.asarray(discretize(0.999999, T, method="sts", N=10).b)
    assert np.allclose(b99, np.concatenate([b1, np.zeros(8)]), atol=1e-3 / T)


# ---------------------------------------------------------------- continuous-time claims
def test_closed_loop_k1_unstable_printed_gains() -> None:
    """docs/errata.md P-18: k = 1, real RHP root s = +1127.39 (Ki 18.032), +1145.23 (Ki 72.178)."""
    for ki, root in ((18.032, 1127.39), (72.178, 1145.23)):
        g = closed_loop_model(1.0, Kp=0.979, Ki=ki, Kd=-0.003)
        stable, poles = _stable(g)
        assert not stable
        rhp = poles[poles.real > 0]
        assert rhp.size == 1 and abs(rhp[0].imag) < 1e-6
        assert rhp[0].real == pytest.approx(root, abs=0.01)
    p = torsional_three_inertia()
    assert p.params.J_m + p.cdm_pid_gains()[2] < 0  # J_m + K_d < 0: the mechanism (P-18)


@pytest.mark.parametrize("k", [0.2, 0.4, 0.5, 0.6, 0.8])
@pytest.mark.parametrize("gains", [{}, {"Kp": 0.979, "Kd": -0.003}], ids=["table1", "printed"])
def test_closed_loop_fractional_orders_stable(k: float, gains: dict) -> None:
    stable, _ = _stable(closed_loop_model(k, **gains))
    assert stable


def test_closed_loop_model_dc_gain_and_two_inertia() -> None:
    g = closed_loop_model(0.6)
    assert g.dcgain() == pytest.approx(1.0, rel=1e-12)  # integral action
    # on the two-inertia design model the integer PID is stable (roots of a quartic)
    p = torsional_three_inertia()
    kp, _, kd = p.cdm_pid_gains()
    jM = p.params.J_m + p.params.J_g
    jl, ks = p.params.J_l, p.params.K_s
    a = [jl * (jM + kd), jl * kp, (jM + jl + kd) * ks + jl * PAPER_KI, ks * kp, ks * PAPER_KI]
    assert np.all(np.roots(a).real < 0)


def test_minor_loop_gain_at_5000() -> None:
    """The paper §5.5 minor-loop gains |(Kp + Kd (j w)^k) G(j w)| at 5000 rad/s (printed gains)."""
    p = torsional_three_inertia()
    for k, mag in ((1.0, 5.22), (0.8, 0.904), (0.6, 0.277), (0.4, 0.315), (0.2, 0.335)):
        g = minor_loop(k, p, Kp=0.979, Kd=-0.003)
        assert abs(g(5000j)) == pytest.approx(mag, rel=5e-3)


# ---------------------------------------------------------------- sampled-data claims
def test_sampled_spectral_radius_conditions() -> None:
    """Recomputed: the undamped engaged plant at 1 ms is unstable at z = -1 for every k."""
    paper = torsional_three_inertia(preset="paper")
    for k in (0.99, 0.8, 0.6, 0.4, 0.2, 0.01):
        rho, f = sampled_spectral_radius(k, 100, paper)
        assert rho > 1.05 and f == pytest.approx(500.0, abs=1.0)
    assert sampled_spectral_radius(1.0, 100, paper)[0] > 1.5
    default = torsional_three_inertia()
    assert sampled_spectral_radius(1.0, 100, default)[0] > 1.1
    for k in (0.8, 0.6, 0.4, 0.2):
        for m in (5, 100):
            assert sampled_spectral_radius(k, m, default)[0] < 0.99
            assert sampled_spectral_radius(k, m, default, engaged=False)[0] < 0.99
    assert sampled_spectral_radius(1.0, 100, default, engaged=False)[0] > 1.5
    assert sampled_spectral_radius(0.99, 100, default, engaged=False)[0] > 1.3


# ---------------------------------------------------------------- simulations (0.3 s per run)
CONFIGS = [(k, m) for m in (5, 100) for k in (0.2, 0.4, 0.6, 0.8)]


@pytest.fixture(scope="module")
def integer_run() -> object:
    return run_experiment(1.0, 100, duration=0.3)


@pytest.mark.parametrize(("k", "m"), CONFIGS, ids=[f"k{k}-LT{m}" for k, m in CONFIGS])
def test_pidk_suppresses_backlash_vibration(integer_run: object, k: float, m: int) -> None:
    """Default conditions: k = 1 residual RMS >= 10x that of every fractional configuration."""
    r = run_experiment(k, m, duration=0.3)
    r1 = integer_run
    assert r.success and set(METRIC_KEYS) <= set(r.metrics)
    assert r1.metrics["residual_rms"] > 10.0  # rad/s: severe vibration, torque saturating
    assert r1.metrics["residual_rms"] >= 10.0 * r.metrics["residual_rms"]
    assert r.metrics["residual_rms"] < 1.0
    assert r.metrics["overshoot"] < 10.0 and r.metrics["rise_time"] < 0.15
    assert r.metrics["saturation_time"] < 0.01 < r1.metrics["saturation_time"]
    assert abs(r.metrics["mean_speed"] - 10.0) < 0.2


def test_pidk_interpolation_property(integer_run: object) -> None:
    r99 = run_experiment(0.99, 100, duration=0.3)
    r01 = run_experiment(0.01, 100, duration=0.3)
    r0 = run_experiment(0.0, 100, duration=0.3)
    ratio1 = r99.metrics["residual_rms"] / integer_run.metrics["residual_rms"]
    ratio0 = r01.metrics["residual_rms"] / r0.metrics["residual_rms"]
    assert 0.5 < ratio1 < 2.0 and 0.5 < ratio0 < 2.0


def test_paper_model_unloaded_and_loaded() -> None:
    """Undamped paper model: clean without load (gear floats), 500 Hz chatter with a load."""
    paper = torsional_three_inertia(preset="paper")
    free = run_experiment(0.6, 100, plant=paper, duration=0.6)
    assert free.metrics["residual_rms"] < 1e-2  # slow creep of the floating gear, no vibration
    loaded = run_experiment(0.6, 100, plant=paper, duration=0.4, load_torque=0.2, load_time=0.1)
    assert 0.2 < loaded.metrics["residual_rms"] < 1.0
    assert loaded.metrics["vibration_hz"] == pytest.approx(500.0, abs=5.0)


def test_engines_agree() -> None:
    """The tight loop equals the python-control interconnect to rounding."""
    ideal = torsional_three_inertia(encoder_ppr=None, delay_samples=1)
    a = run_experiment(0.6, 100, plant=ideal, duration=0.15)
    b = run_experiment(0.6, 100, plant=ideal, duration=0.15, engine="interconnect")
    assert b.engine == "interconnect"
    assert np.max(np.abs(a.omega_m - b.omega_m)) < 1e-9
    assert np.max(np.abs(a.torque - b.torque)) < 1e-9
    enc = torsional_three_inertia()
    a = run_experiment(0.8, 5, plant=enc, duration=0.1)
    b = run_experiment(0.8, 5, plant=enc, duration=0.1, engine="interconnect")
    assert np.max(np.abs(a.omega_meas[:50] - b.omega_meas[:50])) < 1e-9


def _linear_reference(k: float, m: int, substeps_ref: int, n: int) -> np.ndarray:
    """Exact ZOH recursion of the linear sub-case (no backlash, no limit, ideal sensor)."""
    jm, jg, jl, kg, ks, cg = 0.0007, 0.0034, 0.0029, 3000.0, 198.49, 0.5
    A = np.array(
        [
            [0, 1, 0, -1, 0],
            [-kg / jm, -cg / jm, 0, cg / jm, 0],
            [0, 0, 0, 1, -1],
            [kg / jg, cg / jg, -ks / jg, -cg / jg, 0],
            [0, 0, ks / jl, 0, 0],
        ],
        dtype=float,
    )
    B = np.array([0, 1 / jm, 0, 0, 0])
    M = np.zeros((6, 6))
    M[:5, :5], M[:5, 5] = A * T, B * T
    E = expm(M)
    kp, _, kd = torsional_three_inertia().cdm_pid_gains()
    b = np.asarray(discretize(k, T, method="sts", N=m).b)
    x = np.zeros(5)
    hist = np.zeros(b.size)
    integ, e_prev = 0.0, 0.0
    out = np.zeros(n)
    for i in range(n):
        w = x[1]
        out[i] = w
        e = 10.0 - w
        integ += 0.5 * T * (e + e_prev)
        e_prev = e
        hist = np.concatenate([[w], hist[:-1]])
        u = PAPER_KI * integ - kp * w - kd * float(b @ hist)
        x = E[:5, :5] @ x + E[:5, 5] * u
    return out


def test_sampled_simulation_matches_continuous_reference() -> None:
    plant = torsional_three_inertia(preset="paper", c_g=0.5, delta_deg=0.0, torque_limit=math.inf)
    n = 150
    ref = _linear_reference(0.6, 5, 0, n)
    errs, hs = [], []
    for sub in (1, 2, 4):
        r = run_experiment(0.6, 5, plant=plant, duration=n * T, substeps=sub)
        errs.append(float(np.max(np.abs(r.omega_m - ref))))
        hs.append(T / sub)
    r20 = run_experiment(0.6, 5, plant=plant, duration=n * T)
    assert np.max(np.abs(r20.omega_m - ref)) < 1e-6  # RK4, h = 50 us on the 2276 rad/s mode
    assert observed_order(hs, errs) >= 3.5


def test_run_experiment_divergence_message() -> None:
    plant = torsional_three_inertia(preset="paper", torque_limit=math.inf)
    with pytest.raises(foc.NumericalError, match=r"diverged at t = 0\.0\d+ s"):
        run_experiment(1.0, 100, plant=plant, duration=0.5)
    r = run_experiment(1.0, 100, plant=plant, duration=0.5, ignore_errors=True)
    assert not r.success and "diverged at t =" in r.message and r.t.size < 500


def test_compute_metrics_closed_forms() -> None:
    t = np.arange(20000) * 1e-4
    tau = 0.05
    w = 10.0 * (1 - np.exp(-t / tau)) + 0.3 * np.sin(2 * np.pi * 100 * t) * (t > 1.0)
    u = np.where(t < 0.01, 3.84, 1.0)
    m = compute_metrics(t, w, u, omega_ref=10.0, torque_limit=3.84, smoothing=0.0)
    assert m["rise_time"] == pytest.approx(tau * math.log(9.0), abs=2e-4)
    assert m["overshoot"] == pytest.approx(3.0, abs=1e-3)
    assert m["residual_rms"] == pytest.approx(0.3 / math.sqrt(2), rel=1e-3)
    assert m["residual_p2p"] == pytest.approx(0.6, rel=1e-3)
    assert m["vibration_hz"] == pytest.approx(100.0, abs=1.5)
    assert m["saturation_time"] == pytest.approx(0.01, abs=2e-4)
    assert m["peak_torque"] == 3.84


def test_run_experiment_rejects_k() -> None:
    for k in (-0.1, 1.5):
        with pytest.raises(ValueError, match="k must be"):
            run_experiment(k, 100, duration=0.02)


def test_run_experiment_rejects_memory_samples() -> None:
    with pytest.raises(ValueError, match="memory_samples must be >= 1"):
        run_experiment(0.5, 0, duration=0.02)


def test_run_experiment_rejects_dt() -> None:
    for dt in (0.0, -1e-3):
        with pytest.raises(ValueError, match="dt must be > 0"):
            run_experiment(0.5, 5, dt=dt)


def test_run_experiment_rejects_options() -> None:
    with pytest.raises(ValueError, match="duration must be >= 10 dt"):
        run_experiment(0.5, 5, duration=0.005)
    with pytest.raises(ValueError, match="engine"):
        run_experiment(0.5, 5, duration=0.02, engine="simulink")
    with pytest.raises(ValueError, match="substeps must be >= 1"):
        run_experiment(0.5, 5, duration=0.02, substeps=0)
    with pytest.raises(TypeError, match="plant must be a TorsionalPlant"):
        run_experiment(0.5, 5, duration=0.02, plant="rig")  # type: ignore[arg-type]


def test_sts_matrix_rejects_order() -> None:
    for a in (0.0, 1.2):
        with pytest.raises(ValueError, match="alpha must be"):
            sts_matrix(a, 5, T)
