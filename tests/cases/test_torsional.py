"""Tests of the paper's three-inertia torsional plant (paper §5.2, Table 1, eqs. (30)-(31))."""

from __future__ import annotations

import math

import numpy as np
import pytest

from focontrol.cases import torsional_three_inertia

JM, JG, JL, KG, KS = 0.0007, 0.0034, 0.0029, 3000.0, 198.49


def _eq30(s: complex) -> complex:
    """Corrected eq. (30) written out independently (docs/errata.md P-11)."""
    num = JG * JL * s**4 + ((KS + KG) * JL + KS * JG) * s**2 + KG * KS
    den = s * (
        JM * JG * JL * s**4 + (KS * (JG + JL) * JM + KG * (JM * JL + JG * JL)) * s**2
        + (JM + JG + JL) * KS * KG
    )  # fmt: skip
    return num / den


def _newton_chain(s: complex) -> complex:
    """omega_m / T_m from the three Newton equations (linear, gear engaged)."""
    # [Jm s^2 + Kg, -Kg, 0; -Kg, Jg s^2 + Kg + Ks, -Ks; 0, -Ks, Jl s^2 + Ks] theta = [T, 0, 0]
    M = np.array(
        [[JM * s**2 + KG, -KG, 0], [-KG, JG * s**2 + KG + KS, -KS], [0, -KS, JL * s**2 + KS]],
        dtype=complex,
    )
    theta = np.linalg.solve(M, np.array([1.0, 0.0, 0.0], dtype=complex))
    return complex(s * theta[0])


def test_resonances_and_antiresonances() -> None:
    p = torsional_three_inertia()
    # independent: roots in omega^2 of the biquadratics (numpy.roots)
    den = [JM * JG * JL, -(KS * (JG + JL) * JM + KG * JL * (JM + JG)), (JM + JG + JL) * KS * KG]
    num = [JG * JL, -((KS + KG) * JL + KS * JG), KG * KS]
    assert np.allclose(p.resonances(), np.sqrt(np.sort(np.roots(den).real)), rtol=1e-12)
    assert np.allclose(p.antiresonances(), np.sqrt(np.sort(np.roots(num).real)), rtol=1e-12)
    # values recomputed from the corrected eq. (30)
    assert np.allclose(p.resonances(), [341.507, 2275.580], rtol=1e-5)
    assert np.allclose(p.antiresonances(), [252.760, 972.260], rtol=1e-5)
    # |G| vanishes / blows up there
    for w in p.antiresonances():
        assert abs(_eq30(1j * w)) < 1e-9
    for w in p.resonances():
        assert abs(p.linear_model()(1j * w * (1 + 1e-9))) > 1e6


@pytest.mark.parametrize(
    ("w", "mag"),
    [(10, 14.2744), (100, 1.30655), (500, 0.562484), (1500, 0.434831), (5000, 0.347464)],
)
def test_linear_model_magnitude(w: float, mag: float) -> None:
    G = torsional_three_inertia().linear_model()
    g = G(1j * w)
    assert g == pytest.approx(_eq30(1j * w), rel=1e-12)
    assert g == pytest.approx(_newton_chain(1j * w), rel=1e-10)
    assert abs(g) == pytest.approx(mag, rel=1e-5)  # recomputed test values


def test_linear_model_phase_between_modes() -> None:
    g = torsional_three_inertia().linear_model()(1500j)
    assert math.degrees(np.angle(g)) == pytest.approx(90.0, abs=1e-9)


def test_damped_linear_model_reduces_to_eq30() -> None:
    p = torsional_three_inertia(c_g=0.0, b_m=0.0, b_l=0.0)
    G = p.linear_model(damping=True)
    for w in (10.0, 300.0, 3000.0):
        assert G(1j * w) == pytest.approx(_eq30(1j * w), rel=1e-7)
    Gd = torsional_three_inertia().linear_model(damping=True)
    # damping caps the gear resonance peak
    assert abs(Gd(1j * p.resonances()[1])) < 50.0


def test_cdm_gains() -> None:
    p = torsional_three_inertia()
    kp, ki, kd = p.cdm_pid_gains()
    assert kp == pytest.approx(10 * math.sqrt(2) / 11 * math.sqrt(JL * KS), rel=1e-14)
    assert kp == pytest.approx(0.975418, abs=1e-6)
    assert ki == pytest.approx(72.178, abs=1e-3)  # printed (35)
    assert kd == pytest.approx(-0.003, abs=5e-4)  # printed (35), lumped J_M
    assert kd == pytest.approx(5 / 11 * JL - (JM + JG), rel=1e-14)
    assert p.cdm_pid_gains(lumped=False)[2] == pytest.approx(0.000618, abs=1e-6)
    # CDM indices of the two-inertia I-PD loop: gamma = (2.5, 2, 2) (the paper §5.3)
    jM = JM + JG
    a = [KS * ki, KS * kp, (jM + JL + kd) * KS + JL * ki, JL * kp, JL * (jM + kd)]
    gam = [a[i] ** 2 / (a[i + 1] * a[i - 1]) for i in (1, 2, 3)]
    assert np.allclose(gam, [2.5, 2.0, 2.0], rtol=1e-12)


def test_two_inertia_model() -> None:
    G = torsional_three_inertia().two_inertia_model()
    s = 100j
    jM = JM + JG
    assert G(s) == pytest.approx((JL * s**2 + KS) / (s * (jM * JL * s**2 + (jM + JL) * KS)))


def test_presets_and_params() -> None:
    p = torsional_three_inertia(preset="paper")
    assert p.params.c_g == 0.0 and p.params.encoder_ppr is None and p.params.tau_c == 0.0
    d = torsional_three_inertia()
    assert d.params.c_g == 0.5 and d.params.encoder_ppr == 8000 and d.params.delay_samples == 0
    assert d.gear_damping_ratio == pytest.approx(0.5 / (2 * math.sqrt(KG * JM * JG / (JM + JG))))
    assert d.delta == pytest.approx(math.radians(0.5))
    assert torsional_three_inertia(encoder_ppr=None).params.encoder_ppr is None
    assert d.params.as_dict()["K_s"] == KS


def test_rhs_dead_zone() -> None:
    p = torsional_three_inertia(preset="paper")
    x = np.zeros(6)
    x[0] = 0.5 * p.delta  # inside the gap: no mesh torque
    assert p.rhs(0.0, x, np.array([1.0, 0.0]))[1] == pytest.approx(1.0 / JM)
    x[0] = 2 * p.delta
    assert p.rhs(0.0, x, np.zeros(2))[1] == pytest.approx(-KG * p.delta / JM)


@pytest.mark.parametrize("name", ["J_m", "J_g", "J_l"])
def test_torsional_three_inertia_rejects_inertia(name: str) -> None:
    with pytest.raises(ValueError, match=f"{name} must be > 0"):
        torsional_three_inertia(**{name: -0.001})


@pytest.mark.parametrize("name", ["K_g", "K_s"])
def test_torsional_three_inertia_rejects_stiffness(name: str) -> None:
    with pytest.raises(ValueError, match=f"{name} must be > 0"):
        torsional_three_inertia(**{name: -1.0})


def test_torsional_three_inertia_rejects_backlash_width() -> None:
    with pytest.raises(ValueError, match="delta_deg must be >= 0"):
        torsional_three_inertia(delta_deg=-0.1)


def test_torsional_three_inertia_rejects_damping_and_preset() -> None:
    with pytest.raises(ValueError, match="c_g must be >= 0"):
        torsional_three_inertia(c_g=-1.0)
    with pytest.raises(ValueError, match="preset"):
        torsional_three_inertia(preset="rig")
    with pytest.raises(ValueError, match="encoder_ppr must be >= 1"):
        torsional_three_inertia(encoder_ppr=0)
    with pytest.raises(ValueError, match="delay_samples must be >= 0"):
        torsional_three_inertia(delay_samples=-1)
