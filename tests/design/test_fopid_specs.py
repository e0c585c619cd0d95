"""PI^lambda D^mu from five frequency specifications (Book Chapter 7)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.design import fopid, tune_fopid_specs
from focontrol.design.fopid_specs import _Design

PLANT = "3.13*exp(-50s)/(433.33s+1)"  # Book (7.6)
WC, PM = 0.008, 60.0
NOISE, DIST = (10.0, -20.0), (0.001, -20.0)


def _dense_specs(L: foc.FOTF, wc: float) -> dict[str, float]:
    """Specs of L by brute force on dense grids (no analysis module)."""
    h = 1e-6
    lw = np.log(wc) + np.array([-h, 0.0, h])
    v = L(1j * np.exp(lw))
    ph = np.unwrap(np.angle(v))
    wt = NOISE[0] * np.logspace(0, 5, 200001)
    ws = DIST[0] * np.logspace(-5, 0, 200001)
    Lt, Ls = L(1j * wt), L(1j * ws)
    return {
        "mag_db": 20 * math.log10(abs(v[1])),
        "pm": math.degrees(ph[1]) + 180.0,
        "flat": (ph[2] - ph[0]) / (2 * h),
        "t_db": float(np.max(20 * np.log10(np.abs(Lt / (1 + Lt))))),
        "s_db": float(np.max(20 * np.log10(np.abs(1 / (1 + Ls))))),
    }


def test_book_controller_7_7_meets_its_specs() -> None:
    # Book eq. (7.7), recomputed on the exact response: -0.018 dB, 60.08 deg, flat to -0.0003 rad,
    # |S(j0.001)| = -23.0 dB, |T(j10)| = -40.1 dB
    C = fopid(0.6152, 0.0100, 4.3867, 0.8968, 0.4773)
    L = C * foc.fotf(PLANT)
    d = _dense_specs(L, WC)
    assert d["mag_db"] == pytest.approx(-0.018, abs=2e-3)
    assert d["pm"] == pytest.approx(60.08, abs=0.01)
    assert d["flat"] == pytest.approx(-0.0003, abs=5e-5)
    assert d["s_db"] == pytest.approx(-23.0, abs=0.05)
    assert d["t_db"] == pytest.approx(-40.1, abs=0.05)
    assert foc.is_stable(foc.feedback(L))


def test_linear_solve_at_book_orders_gives_book_gains() -> None:
    # the three equalities are linear in the gains for fixed orders
    d = _Design(foc.fotf(PLANT), WC, PM, True, None, None)
    kp, ki, kd, _lam, _mu = d.gains(np.array([0.8968, 0.4773]))
    assert kp == pytest.approx(0.6152, rel=3e-3)
    assert ki == pytest.approx(0.0100, rel=5e-3)
    assert kd == pytest.approx(4.3867, rel=3e-3)


def test_tune_fopid_specs_cold_start_meets_book_specs() -> None:
    r = tune_fopid_specs(PLANT, WC, PM, noise=NOISE, disturbance=DIST)
    assert r.success, r.message
    d = _dense_specs(r.controller * foc.fotf(PLANT), WC)
    assert d["mag_db"] == pytest.approx(0.0, abs=1e-9)
    assert d["pm"] == pytest.approx(PM, abs=1e-8)
    assert abs(d["flat"]) < 1e-6
    assert d["t_db"] <= NOISE[1] + 1e-3
    assert d["s_db"] <= DIST[1] + 1e-3
    # the analysis re-measurement agrees with the brute force
    # (the refined maximum is never below a sampled one)
    assert d["t_db"] - 1e-9 <= r.achieved["t_db"] <= d["t_db"] + 1e-3
    assert d["s_db"] - 1e-9 <= r.achieved["s_db"] <= d["s_db"] + 1e-3
    assert r.achieved["wcp"] == pytest.approx(WC, rel=1e-9)
    assert r.achieved["stable"]
    assert min(r.params["Kp"], r.params["Ki"], r.params["Kd"]) >= 0
    assert fopid(**r.params).isclose(r.controller)


def test_tune_fopid_specs_fractional_plant_own_case() -> None:
    g = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    r = tune_fopid_specs(g, 1.0, 50.0, noise=(20.0, -15.0))
    assert r.success, r.message
    L = r.controller * g
    v = complex(L(1j))
    assert abs(v) == pytest.approx(1.0, rel=1e-10)
    assert math.degrees(math.atan2(v.imag, v.real)) + 180 == pytest.approx(50.0, abs=1e-8)
    wt = 20.0 * np.logspace(0, 5, 100001)
    Lt = L(1j * wt)
    assert np.max(20 * np.log10(np.abs(Lt / (1 + Lt)))) <= -15.0 + 1e-3
    assert foc.is_stable(foc.feedback(L))


def test_tune_fopid_specs_without_flat_phase() -> None:
    r = tune_fopid_specs(PLANT, WC, PM, flat_phase=False, noise=NOISE, disturbance=DIST)
    assert r.success, r.message
    assert r.achieved["pm"] == pytest.approx(PM, abs=1e-6)
    assert r.achieved["t_db"] <= NOISE[1] + 1e-3


def test_tune_fopid_specs_infeasible_reports_reason() -> None:
    r = tune_fopid_specs(PLANT, WC, PM, noise=(10.0, -60.0), disturbance=(0.001, -60.0))
    assert not r.success
    assert "cannot all be met" in r.message
    assert "dB" in r.message


def test_tune_fopid_specs_rejects_plant() -> None:
    with pytest.raises(ValueError, match="proper"):
        tune_fopid_specs("s^2+1", 1.0, 60.0)


def test_tune_fopid_specs_rejects_noise() -> None:
    with pytest.raises(TypeError, match="noise"):
        tune_fopid_specs(PLANT, WC, PM, noise=10.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="noise"):
        tune_fopid_specs(PLANT, WC, PM, noise=(-1.0, -20.0))


def test_tune_fopid_specs_rejects_wc() -> None:
    with pytest.raises(ValueError, match="wc must be > 0"):
        tune_fopid_specs(PLANT, 0.0, PM)
    with pytest.raises(ValueError, match="mu_bounds"):
        tune_fopid_specs(PLANT, WC, PM, mu_bounds=(1.5, 1.9))
