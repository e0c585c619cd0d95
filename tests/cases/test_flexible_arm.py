"""Single-link flexible arm of Book Chapter 15."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.cases import (
    PRINTED_RD,
    FlexibleArmStudy,
    beam_mode_frequencies,
    flexible_arm,
    flexible_arm_study,
)


@pytest.fixture(scope="module")
def study() -> FlexibleArmStudy:
    return flexible_arm_study()


def test_flexible_arm_model() -> None:
    a = flexible_arm()
    assert a.omega0 == pytest.approx(17.7, rel=5e-3)
    assert a.omega0**2 == pytest.approx(311.31, abs=0.01)
    # (15.8)/(15.7) is the link G_b (15.5); (15.7) at s -> j w against a direct
    # evaluation of the motor equation (15.2) with the coupling torque (15.4)
    for w in (0.5, 10.0, 40.0):
        s = 1j * w
        gb = complex(a.link(s))
        assert complex(a.tip_tf(s)) / complex(a.motor_tf(s)) == pytest.approx(gb, rel=1e-12)
        n = a.n
        motor = a.J * n * n * s * s + a.nu * n * n * s + a.c * (1 - gb)
        assert complex(a.motor_tf(s)) == pytest.approx(a.K * n / motor, rel=1e-12)
        # P = G_b M / (1 - G_b M)
        gm = gb * complex(a.inner_loop(s))
        assert complex(a.outer_plant(s)) == pytest.approx(gm / (1 - gm), rel=1e-12)
    # P(s) is type 1 with velocity gain 1/(2 gamma)
    assert complex(a.outer_plant(1e-6j)) * 1e-6j == pytest.approx(1 / (2 * 0.022), rel=1e-6)
    # (15.13)-(15.14) vs Table 15.1 (E14.11)
    assert a.pd_gains == pytest.approx((1.473, 0.0633), abs=1e-3)
    assert a.pd_gains_table == (1.0, 0.025)
    # independent: the compensated motor J s^2 + nu s = K V closed by the PD of
    # (15.13)-(15.14) is exactly M(s) = 1/(1 + gamma s)^2; the table's PD is not
    kp, kv = a.pd_gains
    for w in (1.0, 45.0, 300.0):
        s = 1j * w
        m_pd = a.K * kp / (a.J * s * s + (a.nu + a.K * kv) * s + a.K * kp)
        assert m_pd == pytest.approx(complex(a.inner_loop(s)), rel=1e-12)
    den = np.asarray(a.inner_loop_table.den.coeffs, dtype=float)
    zeta = den[1] / (2 * np.sqrt(den[0] * den[2]))
    assert zeta == pytest.approx(0.50, abs=0.01)


def test_ideal_loop_design(study: FlexibleArmStudy) -> None:
    r = study
    assert r.alpha == 0.85
    assert r.kc == pytest.approx(6**1.15 / r.omega0**2, rel=1e-14)
    assert r.kc == pytest.approx(0.0252, abs=1e-4)
    assert round(r.kc_printed_rule, 2) == 0.02
    assert r.wcg_book_kc == pytest.approx(4.905, abs=1e-3)
    assert r.pm_ideal == pytest.approx(76.5, abs=0.01)
    # the corrected K_c gives the crossover 6 rad/s (E14.13)
    L = foc.FOTF(r.kc * r.omega0**2, -1.15, 1.0)
    assert foc.margin(L)[3] == pytest.approx(6.0, rel=1e-9)
    assert r.omega0_by_mass == pytest.approx((31.40, 17.64, 13.60, 9.93), abs=0.01)


def test_ideal_overshoot_is_4_92_percent(study: FlexibleArmStudy) -> None:
    r = study
    assert r.overshoot_ideal == pytest.approx(4.918, abs=0.01)
    assert r.tn_peak == pytest.approx(3.8684, abs=1e-3)
    assert r.tn_10 == pytest.approx(0.1492, abs=1e-3)
    assert r.tn_90 == pytest.approx(1.7899, abs=1e-3)
    # payload invariance (the time-scaling law (15.26))
    assert max(r.peak_by_mass) - min(r.peak_by_mass) < 1e-6
    # independent: numerical step response of the ideal closed loop (15.24)
    a = flexible_arm()
    k = 0.02 * a.omega0**2
    F = foc.FOTF(k, None, [1.0, k], [1.15, 0.0])
    y = foc.step_response(F, np.linspace(0.0, 1.5, 1501))
    assert float(np.max(np.asarray(y.outputs))) == pytest.approx(1.04918, abs=2e-3)


def test_pd_and_final_controller_margins(study: FlexibleArmStudy) -> None:
    r = study
    assert r.pd_ideal == pytest.approx((10.17, 23.4), abs=0.05)
    assert r.pd_real == pytest.approx((7.09, 72.0), abs=0.05)
    fr = {m: (w, p) for m, w, p in r.final_real}
    assert fr[0.6] == pytest.approx((6.74, 96.5), abs=0.05)
    assert fr[1.9][0] == pytest.approx(6.46, abs=0.05)
    assert fr[1.9][1] == pytest.approx(77.6, abs=0.2)
    assert fr[3.2] == pytest.approx((5.77, 64.8), abs=0.05)
    assert r.final_ideal == pytest.approx((9.9, 25.7), abs=0.05)
    st = {m: (o, t90) for m, o, t90 in r.final_steps}
    assert st[0.6][0] < 0.1 and st[1.9][0] < 0.1
    assert st[3.2][0] == pytest.approx(3.2, abs=0.1)
    assert (st[0.6][1], st[1.9][1], st[3.2][1]) == pytest.approx((0.43, 0.30, 0.30), abs=0.015)
    assert r.fo_only_at_10 == pytest.approx(0.41, abs=0.005)


def test_interlacing_and_spillover(study: FlexibleArmStudy) -> None:
    assert all(ok for _, ok in study.interlacing)
    sp = dict(study.spillover)
    assert sp[1.0] and sp[1.5]  # Lemma 15.1: c_hat >= c
    assert not sp[0.5]
    # clamped-free beam without tip mass: beta_1 = 1.8751, beta_2 = 4.6941
    p, z = beam_mode_frequencies(0.0, 2)
    assert np.sqrt(p) == pytest.approx([1.8751041, 4.6940911], abs=1e-6)
    # pinned-free: tan b = tanh b, beta_1 = 3.9266
    assert math.sqrt(z[0]) == pytest.approx(3.9266023, abs=1e-6)


def test_digital_s085(study: FlexibleArmStudy) -> None:
    import scipy.signal as ssig

    b, a = (np.asarray(v) for v in PRINTED_RD)
    # second method: the printed filter's impulse response grows like 1.0204^k
    h = ssig.lfilter(b, a, np.r_[1.0, np.zeros(3000)])
    assert abs(h[-1]) > 1e20
    assert study.printed_rd_max_pole == pytest.approx(1.02036, abs=1e-5)  # unstable
    assert study.printed_rd_gain_1 == pytest.approx(497, abs=1)
    assert float(np.sum(b)) == pytest.approx(-1e-4, abs=1e-9)
    assert study.rd_max_pole < 1.0
    assert study.rd_rounded_max_pole > 1.0
    assert study.rd_max_rel_error < 0.05
    assert study.controller_rel_error_wcg < 0.01


def test_flexible_arm_bad_input() -> None:
    with pytest.raises(ValueError, match="m"):
        flexible_arm(0.0)
    with pytest.raises(ValueError, match="gamma"):
        flexible_arm(gamma=-1.0)
    with pytest.raises(ValueError, match="mn"):
        beam_mode_frequencies(-1.0)
    with pytest.raises(ValueError, match="modes"):
        beam_mode_frequencies(1.0, 0)
