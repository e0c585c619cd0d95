"""Hydraulic canals of Book Chapter 16: plants, Table 16.1, Smith predictors."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.cases import (
    PK8CanalStudy,
    canal_plant,
    lab_canal,
    lab_canal_study,
    pk8_canal,
    pk8_canal_study,
    simulate_canal_loop,
)
from focontrol.cases.canal import PRINTED_FPI, PRINTED_PI, _settling


def test_lab_canal_plants() -> None:
    lc = lab_canal()
    g = lc.nominal
    ref = foc.fotf("0.6*exp(-2.6s)/((1+10s)*(1+s))")
    for w in (0.01, 0.2, 3.0):
        assert complex(g(1j * w)) == pytest.approx(complex(ref(1j * w)), rel=1e-14)
    ext = dict(lc.extremes)
    assert ext["min_gain"].dcgain() == pytest.approx(0.2)
    assert ext["max_gain"].dcgain() == pytest.approx(1.1)
    assert lc.sample_time == 0.1
    # F(s) = (8/(s+8))^2 is a low-pass: -6 dB at 8 rad/s (E14.21)
    assert lc.noise_filter is not None
    assert abs(complex(lc.noise_filter(8j))) == pytest.approx(0.5, rel=1e-14)
    pk = pk8_canal()
    assert pk.nominal.delay == 550.0
    assert [p.delay for _, p in pk.extremes] == [500.0, 1450.0]


def test_lab_canal_designs_and_margins() -> None:
    r = lab_canal_study(simulate=False)
    assert r.lam == pytest.approx(0.37, abs=0.01)
    assert r.fpi_gm == pytest.approx(3.108, abs=0.02)
    assert r.fpi_wcg == pytest.approx(0.536, abs=0.005)
    assert r.pi_kp == pytest.approx(3.66304, rel=5e-3)
    assert r.pi_ki == pytest.approx(0.202638, rel=5e-3)
    assert r.pi_gm == pytest.approx(2.402, abs=0.02)
    assert r.pi_wcg == pytest.approx(0.4705, abs=0.005)
    assert r.pid_ki == pytest.approx(0.366, rel=5e-3)
    assert r.pid_kd == pytest.approx(4.084, rel=5e-3)
    assert r.pid_gm == pytest.approx(3.058, abs=0.02)
    assert r.pid_wcg == pytest.approx(0.640, abs=0.005)
    assert r.noise_db_fpi == pytest.approx(-55.36, abs=0.02)
    assert r.noise_db_pid == pytest.approx(-41.96, abs=0.02)
    assert r.delay_limit == pytest.approx(math.pi / 3 / 0.2 + 2.6, rel=1e-14)
    assert r.settling_pi == ()
    # GL FPI, T = 0.1 s, N = 500, against the continuous one (Book L7665-L7667)
    err = {w: (db, deg) for w, db, deg in r.gl_errors}
    assert err[0.2] == pytest.approx((-0.14, -4.93), abs=0.01)
    assert err[10.0][1] == pytest.approx(-17.6, abs=0.1)  # the phase error grows
    assert r.gl_dc_gain == pytest.approx(4.78, abs=0.01)
    # independent: the truncated D^-0.37 gain is T^0.37 sum of its weights
    assert r.gl_dc_gain == pytest.approx(
        0.1**0.37 * float(np.sum(foc.special.gl_weights(-0.37, 501))), rel=1e-12
    )
    worst = dict(r.worst_distance)
    assert worst["PI"] == pytest.approx(0.050, abs=0.002)
    assert worst["FPI"] == pytest.approx(0.209, abs=0.002)
    assert worst["PID"] == pytest.approx(0.229, abs=0.002)
    assert worst["FPI-PI"] == pytest.approx(0.181, abs=0.002)


def test_simulate_canal_loop_matches_continuous_pi_at_small_dt() -> None:
    # second method: the sampled PI loop tends to the continuous loop as dt -> 0
    g = lab_canal().nominal
    resp = simulate_canal_loop(g, PRINTED_PI, dt=0.01, horizon=60.0, substeps=1)
    t, y = resp.time, resp.outputs[0]
    assert resp.output_labels == ["y", "u"]
    C = foc.fotf("3.62 + 0.2/s")
    ref = foc.step_response(C * g / (1 + C * g), t)
    err = np.max(np.abs(y - np.asarray(ref.outputs)))
    assert err < 0.01


def test_table_16_1_nominal_and_memory_effect() -> None:
    g = lab_canal().nominal
    assert _settling(simulate_canal_loop(g, PRINTED_PI)) == pytest.approx(28.4, abs=0.3)
    resp = simulate_canal_loop(g, PRINTED_FPI, eta=0.02)
    assert _settling(resp) == pytest.approx(28.4, abs=0.3)
    # GL memory N = 500: D^-0.37 has a finite DC gain and the FPI stalls
    y5 = simulate_canal_loop(g, PRINTED_FPI, memory=500).outputs[0]
    assert y5[-1] == pytest.approx(0.853, abs=2e-3)


@pytest.mark.slow
def test_table_16_1_all_plants() -> None:
    r = lab_canal_study()
    assert r.settling_pi == pytest.approx((79.4, 28.4, 71.6), abs=0.3)
    assert r.settling_fpi_pi == pytest.approx((56.1, 28.4, 25.1), abs=0.3)
    # the experimental memory does not reproduce the table
    assert r.settling_fpi_pi_n500 == pytest.approx((112.9, 69.2, 70.5), abs=0.3)
    assert r.final_fpi_n500 == pytest.approx((0.659, 0.853, 0.914), abs=2e-3)
    assert r.final_fpi_full == pytest.approx((0.844, 0.944, 0.969), abs=2e-3)


@pytest.fixture(scope="module")
def pk8() -> PK8CanalStudy:
    return pk8_canal_study()


def test_pk8_designs(pk8: PK8CanalStudy) -> None:
    r = pk8
    assert r.pi_kp == pytest.approx(2.277031, rel=5e-3)
    assert r.pi_ki < 0
    assert r.x_sp == pytest.approx(-2.261167 + 1.939400j, rel=1e-5)
    assert r.sp_pi_ki == pytest.approx(0.0048485, rel=5e-3)
    assert r.sp_fi_lam == pytest.approx(0.451330, rel=5e-3)
    assert r.sp_fi_ki == pytest.approx(0.199378, rel=5e-3)
    assert r.sp_fpi_kp == pytest.approx(-3.71, abs=0.01)
    assert r.sp_fpi_ki == pytest.approx(1.89, abs=0.01)


def test_pk8_delay_limits_and_steps(pk8: PK8CanalStudy) -> None:
    r = pk8
    assert r.sp_pi_tau_hat == pytest.approx(1230.0, rel=0.01)
    assert r.sp_fi_m_tau_hat == pytest.approx(1408.0, rel=0.01)
    assert r.sp_fpi_m_tau_hat == pytest.approx(1450.0, rel=0.01)
    assert r.sp_pi_overshoot == pytest.approx(15.2, abs=0.5)
    assert r.sp_pi_settling == pytest.approx(2615.0, rel=0.01)
    assert r.sp_pi_u_max == pytest.approx(2.46, abs=0.02)
    assert r.sp_fi_m_overshoot == pytest.approx(8.3, abs=0.5)
    assert r.sp_fi_m_settling == pytest.approx(1980.0, rel=0.01)
    assert r.sp_fi_m_u_max == pytest.approx(2.347, abs=0.02)
    assert r.sp_fpi_m_overshoot == pytest.approx(8.35, abs=0.5)
    assert r.sp_fpi_m_u_max == pytest.approx(2.48, abs=0.02)
    # the printed 1871 s is not reproduced: the response dips below 0.95 (E14.29)
    assert r.sp_fpi_m_settling > 3000.0
    _lams, taus = zip(*r.tau_hat_curve, strict=True)
    assert np.all(np.diff(taus) < 0)  # strictly decreasing (Fig. 16.34)
    assert dict(r.tau_hat_curve)[0.55] == pytest.approx(1405.2, abs=0.2)


def test_pk8_sp_pid_not_reproducible(pk8: PK8CanalStudy) -> None:
    r = pk8
    # derivative on the measurement reproduces u_max = 3.19
    assert r.sp_pid_dm_u_max == pytest.approx(3.19, abs=0.02)
    assert r.sp_pid_dm_settling == pytest.approx(2675.0, rel=0.01)
    # the delay limit is ~700 s, not 1410 s (E14.28)
    assert r.sp_pid_tau_hat == pytest.approx(699.5, abs=0.5)
    cr = r.sp_pid_crossings
    for tau in (338.0, 363.0, 394.1, 699.5):
        assert min(abs(c - tau) for c in cr) < 0.5
    rhp = dict(r.sp_pid_rhp_roots)
    assert rhp[550.0] == 0 and rhp[650.0] == 0
    assert rhp[350.0] == 4
    # 2 roots below the first crossing (338 s): 2 + 2 = 4 after it, as counted
    assert rhp[200.0] == 2
    assert rhp[750.0] > 0 and rhp[1410.0] > 0


def test_canal_bad_input() -> None:
    with pytest.raises(ValueError, match="K"):
        canal_plant(-1.0, 10.0, 1.0, 2.6)
    with pytest.raises(ValueError, match="tau"):
        canal_plant(1.0, 10.0, 1.0, -2.6)
    g = lab_canal().nominal
    with pytest.raises(ValueError, match="dt"):
        simulate_canal_loop(g, PRINTED_PI, dt=0.0)
    with pytest.raises(ValueError, match="memory"):
        simulate_canal_loop(g, PRINTED_PI, memory=0)
    with pytest.raises(TypeError, match="terms"):
        simulate_canal_loop(g, ((1.0,),))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="plant"):
        simulate_canal_loop("0.6/(s+1)", PRINTED_PI)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="rational"):
        simulate_canal_loop(foc.fotf("1/(s^0.5+1)"), PRINTED_PI)
    with pytest.raises(ValueError, match="horizon"):
        lab_canal_study(horizon=-1.0)
    with pytest.raises(TypeError, match="simulate"):
        pk8_canal_study(simulate=1)  # type: ignore[arg-type]
