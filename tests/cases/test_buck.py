"""Buck converter of Book Ch. 18: models, linear designs, sliding surfaces, PWM simulation."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate

from focontrol.cases import buck_converter, fit_inductor_resistance, printed_state_matrix

# ---------------------------------------------------------------- (a) models


def test_printed_matrix_needs_inductor_resistance() -> None:
    # e^(AT) with the stated R_L = 0 is not (18.15) ...
    phi0 = buck_converter(R_L=0.0).Phi
    np.testing.assert_allclose(phi0, [[0.31810, -0.11116], [7.50313, 0.25397]], atol=6e-6)
    assert np.max(np.abs(phi0 - printed_state_matrix())) > 0.07
    # ... but with the fitted R_L it is, to the 4 printed decimals.
    rl = fit_inductor_resistance()
    assert rl == pytest.approx(0.13593, abs=2e-5)
    phi = buck_converter(R_L=rl).Phi
    np.testing.assert_allclose(phi, printed_state_matrix(), atol=5e-5)
    np.testing.assert_allclose(buck_converter().Phi, phi, atol=1e-8)


def test_w_plane_coefficients_closed_form() -> None:
    m = buck_converter()
    assert m.p == 4e3
    np.testing.assert_allclose(m.b_w, [471.0, 8.2684e7], rtol=1e-9)
    np.testing.assert_allclose(m.a_w, [2.4613e4, 8.336e6, 2.12848e11], rtol=1e-9)


def test_all_pass_factorization_matches_g_of_z() -> None:
    # G(z) on the unit circle equals A(w) G_mp(w) at w = p (z - 1)/(z + 1).
    m = buck_converter()
    z = np.exp(1j * np.linspace(0.01, 3.0, 50))
    zi = 1 / z
    g = m.k * (m.c[0] * zi + m.c[1] * zi**2) / (m.d[0] + m.d[1] * zi + m.d[2] * zi**2)
    w = m.p * (z - 1) / (z + 1)
    a_w = (m.p - w) / (m.p + w)
    gmp = m.k * (w + m.p) * (m.b_w[0] * w + m.b_w[1]) / (m.a_w[0] * w**2 + m.a_w[1] * w + m.a_w[2])
    np.testing.assert_allclose(a_w * gmp, g, rtol=1e-12)
    np.testing.assert_allclose(a_w, zi, rtol=1e-12)


def test_sampled_step_matches_ode_integration() -> None:
    m = buck_converter()
    x0 = np.array([0.1, 5.0])
    d = 0.37
    t1, t2 = m.params.T * (1 - d) / 2, m.params.T * (1 + d) / 2
    vg = m.params.V_g

    def rhs(u: float):
        return lambda t, x: m.A @ x + m.B[:, 0] * vg * u

    x = x0
    for a, b, u in ((0.0, t1, 0.0), (t1, t2, 1.0), (t2, m.params.T, 0.0)):
        x = scipy.integrate.solve_ivp(rhs(u), (a, b), x, rtol=1e-12, atol=1e-14).y[:, -1]
    np.testing.assert_allclose(m.sampled_step(x0, d), x, rtol=1e-9)
    # vectorized form agrees with the scalar one
    xs = m.sampled_step(np.tile(x0[:, None], 3), np.array([0.0, d, 1.0]))
    np.testing.assert_allclose(xs[:, 1], x, rtol=1e-9)
    np.testing.assert_allclose(xs[:, 0], m.Phi @ x0, rtol=1e-13)


@pytest.mark.parametrize(
    ("kw", "name"), [({"R_L": -1.0}, "R_L"), ({"L": 0.0}, "L"), ({"V_g": float("nan")}, "V_g")]
)
def test_bad_model_arguments(kw: dict[str, float], name: str) -> None:
    with pytest.raises(ValueError, match=name):
        buck_converter(**kw)


def test_bad_duty() -> None:
    with pytest.raises(ValueError, match="duty"):
        buck_converter().sampled_step(np.zeros(2), 1.5)


# ---------------------------------------------------------------- (b) linear designs


def test_bode_ideal_design_numbers() -> None:
    from focontrol.cases.buck_designs import bode_ideal_parameters, buck_linear_designs

    kc, lam = bode_ideal_parameters(64.0, 1360.0)
    assert lam == pytest.approx(1.28889, abs=1e-5)
    assert kc == pytest.approx(1.1e4, rel=0.01)
    r = buck_linear_designs()
    assert r.allpass_phase == pytest.approx(-37.55, abs=0.01)
    assert r.phi_m_lag == pytest.approx(101.55, abs=0.01)
    kc2, lam2 = bode_ideal_parameters(r.phi_m_lag, 1360.0)
    assert lam2 == pytest.approx(0.87, abs=2e-3)
    assert pytest.approx(532.0, rel=0.01) == 1360.0**0.87
    assert kc2 == pytest.approx(538.5, rel=1e-3)
    # w-plane design loops (closed form, tolerance 0.3 deg)
    assert r.D_o.pm_w == pytest.approx(26.40, abs=0.02)  # printed 26.21 (E18.5)
    assert r.D_o.wc_w == pytest.approx(1357.9, abs=0.1)
    assert r.D_1.pm_w == pytest.approx(63.9, abs=1e-9)
    assert r.D_2.pm_w == pytest.approx(64.17, abs=0.01)  # printed 64.01
    assert r.D_2.wc_w == pytest.approx(1359.0, abs=0.1)
    assert r.D_z.pm_w == pytest.approx(63.92, abs=0.03)
    assert r.D_z.wc_w == pytest.approx(1.31e3, rel=0.005)
    exact = buck_linear_designs(printed=False)
    assert exact.D_o.pm_w == pytest.approx(26.44, abs=0.01)
    assert exact.D_2.pm_w == pytest.approx(64.0, abs=1e-9)


def test_digital_loops_equal_their_closed_forms() -> None:
    # D_o G = K_c s^-lam z^-1 and D_2 G = K_c2 s^-lam2 z^-1 (all-pass = z^-1 under
    # Tustin); the digital margins stay within 0.1 deg of the design loops at
    # the warped crossover; D_1's closed loop is L0 z^-1 / (1 + L0).
    from focontrol.cases.buck_designs import buck_linear_designs

    r = buck_linear_designs()
    assert r.D_o.pm_z == pytest.approx(r.D_o.pm_w, abs=0.1)
    assert r.D_2.pm_z == pytest.approx(r.D_2.pm_w, abs=0.1)
    assert r.D_o.wc_z == pytest.approx(4e3 * np.arctan(r.D_o.wc_w / 4e3), rel=2e-3)
    # forward-rectangular integrator of D(z): extra lag omega T/2
    assert r.D_z.pm_z == pytest.approx(r.D_z.pm_w - np.degrees(r.D_z.wc_z * 0.5e-3 / 2), abs=0.5)
    w = np.geomspace(10.0, 6000.0, 40)
    lo = r.D_o.loop.frequency_response(w)
    l1 = r.D_1.loop.frequency_response(w)
    q = np.exp(-1j * w * 0.5e-3)
    l0 = lo / q
    np.testing.assert_allclose(l1, l0 * q / (1 + l0 * (1 - q)), rtol=1e-8)


def test_linear_design_bad_input() -> None:
    from focontrol.cases.buck_designs import bode_ideal_parameters, buck_linear_designs

    with pytest.raises(ValueError, match="phi_m"):
        bode_ideal_parameters(190.0, 1.0)
    with pytest.raises(ValueError, match="omega_c"):
        buck_linear_designs(omega_c=1e5)
    with pytest.raises(TypeError, match="model"):
        buck_linear_designs("buck")  # type: ignore[arg-type]


# ---------------------------------------------------------------- (c) sliding surfaces


def test_table_18_1_and_sliding_dynamics() -> None:
    import focontrol as foc
    from focontrol.cases.buck_sliding import TABLE_18_1, sliding_dynamics

    assert (TABLE_18_1["PIlDm"].K_d, TABLE_18_1["PIlDm"].lam, TABLE_18_1["PIlDm"].mu) == (
        1.25e-5,
        1.06,
        0.9,
    )
    # PID: s^2 + 4000 s + 80000 (poles -20.10, -3979.9); PI: -73.16, -4271.6
    pid = sliding_dynamics("PID")
    np.testing.assert_allclose(
        np.array(pid.den.coeffs) / 0.25e-3, [1.0, 4000.0, 80000.0], rtol=1e-12
    )
    np.testing.assert_allclose(
        np.sort(np.roots([1.0, 4000.0, 80000.0])), [-3979.898, -20.101], rtol=1e-5
    )
    pi = sliding_dynamics("PI")
    poles = np.sort(np.roots(pi.den.coeffs))
    np.testing.assert_allclose(poles, [-4271.6, -73.16], rtol=2e-4)
    for key in TABLE_18_1:
        g = sliding_dynamics(key)
        assert foc.stability(g).stable
        assert complex(g(1e-9j)) == pytest.approx(1.0, abs=1e-6)  # v_c -> v_r
    # the fractional surfaces tend to the integer ones as the orders tend to 1
    from focontrol.cases.buck_sliding import SlidingSurface

    near = SlidingSurface("PIlDm", 1.0, 20.0, 0.25e-3, 1.0, 1.0)
    w = np.array([10.0, 1e3])
    np.testing.assert_allclose(sliding_dynamics(near)(1j * w), pid(1j * w), rtol=1e-12)


def test_existence_regions_both_readings() -> None:
    from focontrol.cases.buck_sliding import SlidingSurface, existence_region

    pid = existence_region("PID", v_r=10.0)
    assert [b.holds for b in pid] == [True, True]
    assert pid[0].bound[0] == pytest.approx(1.286e7, rel=1e-3)
    assert pid[1].bound[0] == pytest.approx(3.629e4, rel=1e-3)
    pi = existence_region("PI", v_r=10.0)
    assert pi[0].bound[0] == pytest.approx(617.3, rel=1e-4)
    assert pi[1].bound[0] == pytest.approx(1.7333, rel=1e-4)
    assert not existence_region("PI", v_r=18.0)[1].holds  # K_p bound only for v_r < 17.93 V
    # PI^lambda D^mu: void under Caputo, violated by > 2 decades under RL
    cap = existence_region("PIlDm", reading="caputo")
    assert all(b.holds and np.all(np.isinf(b.bound)) for b in cap)
    rl = existence_region("PIlDm", reading="rl", t=[1e-3, 1.0])
    assert not rl[0].holds
    np.testing.assert_allclose(rl[0].bound, [1.9436e4, 3.878e4], rtol=1e-3)
    assert rl[0].value / rl[0].bound.max() > 100
    # orders 1: (18.45)-(18.46) reduce to (18.35) under both readings
    unit = SlidingSurface("PIlDm", 1.0, 20.0, 0.25e-3, 1.0, 1.0)
    for rd in ("rl", "caputo"):
        got = existence_region(unit, reading=rd)
        np.testing.assert_allclose(
            sorted(b.bound[0] for b in got), sorted(b.bound[0] for b in pid), rtol=1e-12
        )
    # PI^lambda, lambda > 1: D^(1 - lambda) is an integral, identical in both readings
    a = existence_region("PIl", reading="rl")[1].bound
    np.testing.assert_allclose(existence_region("PIl", reading="caputo")[1].bound, a, rtol=0)


def test_sliding_bad_input() -> None:
    from focontrol.cases.buck_sliding import existence_region, sliding_dynamics

    with pytest.raises(ValueError, match="surface"):
        sliding_dynamics("PD")
    with pytest.raises(ValueError, match="v_r"):
        existence_region("PID", v_r=25.0)
    with pytest.raises(ValueError, match="reading"):
        existence_region("PID", reading="gl")
    with pytest.raises(ValueError, match="t must"):
        existence_region("PIlDm", reading="rl", t=[0.0])


# ---------------------------------------------------------------- (d) PWM-level simulation


def _designs():
    from focontrol.cases.buck_designs import buck_linear_designs

    return buck_linear_designs()


def test_linear_loops_at_pwm_level() -> None:
    from focontrol.cases.buck_sim import simulate_buck

    r = _designs()
    res = {d.name: simulate_buck(d, t_end=0.03) for d in (r.D_o, r.D_1, r.D_2, r.D_z)}
    for s in res.values():
        assert s.success and np.all(np.isfinite(s.v_c))
        assert np.all((s.duty >= 0) & (s.duty <= 1))
    assert res["D_1"].v_c[-1] == pytest.approx(10.0, abs=0.03)
    assert res["D_z"].v_c[-1] == pytest.approx(10.0, abs=0.05)
    assert res["D_o"].v_c.max() > 14.0  # 26 deg of phase margin: large overshoot
    assert res["D_1"].v_c.max() < res["D_o"].v_c.max()


@pytest.mark.parametrize("key", ["PID", "PI", "PIlDm", "PIl"])
def test_sliding_loops_reach_and_track(key: str) -> None:
    from focontrol.cases.buck_sim import simulate_buck
    from focontrol.cases.buck_sliding import TABLE_18_1

    s = simulate_buck(TABLE_18_1[key], t_end=0.2)
    assert s.success
    assert s.v_c[-1] == pytest.approx(10.0, abs=0.01)
    assert np.ptp(s.duty[-20:]) < 1e-3  # no chattering at the sampling rate
    # the discrete reaching law: S(k+1) = exp(-T/tau_r) S(k) while the duty is free
    free = (s.duty[:-1] > 0) & (s.duty[:-1] < 1)
    prev, nxt = s.S[:-1][free], s.S[1:][free]
    head = np.abs(prev) > 1e-6 * abs(s.S[0])
    assert head.sum() >= 10
    np.testing.assert_allclose(nxt[head] / prev[head], np.exp(-0.5e-3 / 1e-3), rtol=1e-7)
    assert abs(s.S[-1]) < 1e-9 * max(1.0, abs(s.S[0]))


def test_book_equivalent_control_chatters_at_2khz() -> None:
    from focontrol.cases.buck_sim import simulate_buck
    from focontrol.cases.buck_sliding import TABLE_18_1

    s = simulate_buck(TABLE_18_1["PI"], t_end=0.1, law="equivalent")
    assert s.success
    np.testing.assert_array_equal(s.duty[-6:], [1.0, 0.0, 1.0, 0.0, 1.0, 0.0])


def test_substep_simulation_converges_first_order() -> None:
    from focontrol.cases.buck_sim import simulate_buck
    from tests._eoc import observed_order

    d2 = _designs().D_2
    # switching instants rounded to the substep grid: first order in 1/M
    ref = simulate_buck(d2, t_end=0.005)
    hs, errs = [], []
    for m in (64, 256, 1024):
        s = simulate_buck(d2, t_end=0.005, substeps=m, edge_rounding=True)
        assert s.t_fine.size == 10 * m + 1
        np.testing.assert_allclose(s.v_c_fine[::m], s.v_c, rtol=1e-13)
        hs.append(1.0 / m)
        errs.append(np.max(np.abs(s.v_c - ref.v_c)))
    assert errs[-1] < 0.05
    assert observed_order(hs, errs) == pytest.approx(1.0, abs=0.35)
    # the exact waveform (edges split) reproduces the exact samples
    ex = simulate_buck(d2, t_end=0.005, substeps=7)
    np.testing.assert_allclose(ex.v_c, ref.v_c, rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(ex.i_L_fine[::7], ref.i_L, rtol=1e-11, atol=1e-11)


def test_divergence_is_reported() -> None:
    import dataclasses

    from focontrol.approx import DiscreteFilter
    from focontrol.cases.buck_sim import simulate_buck

    d = _designs().D_o
    hot = dataclasses.replace(
        d, controller=DiscreteFilter(5.0 * d.controller.b, d.controller.a, dt=d.controller.dt)
    )
    s = simulate_buck(hot, t_end=0.2, saturate=False)
    assert not s.success and "diverged" in s.message
    assert np.all(np.isfinite(s.v_c)) and np.all(np.isfinite(s.duty))
    assert s.t.size == s.v_c.size == s.duty.size + 1


def test_simulation_bad_input() -> None:
    from focontrol.cases.buck_sim import simulate_buck
    from focontrol.cases.buck_sliding import TABLE_18_1

    with pytest.raises(TypeError, match="controller"):
        simulate_buck("PID")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="v_r"):
        simulate_buck(TABLE_18_1["PI"], v_r=30.0)
    with pytest.raises(ValueError, match="t_end"):
        simulate_buck(TABLE_18_1["PI"], t_end=1e-5)
    with pytest.raises(ValueError, match="law"):
        simulate_buck(TABLE_18_1["PI"], law="bang")
    with pytest.raises(ValueError, match="substeps"):
        simulate_buck(TABLE_18_1["PI"], substeps=0)
