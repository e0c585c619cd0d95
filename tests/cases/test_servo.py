"""Servo platform of Book Ch. 17: plants, FOLLC designs and relay auto-tuning numbers."""

from __future__ import annotations

import math

import pytest

from focontrol.cases import (
    position_servo,
    position_servo_design,
    servo_relay_autotuning,
    velocity_servo,
    velocity_servo_design,
)


def test_plants() -> None:
    G1, G2 = position_servo(), velocity_servo(2.0)
    assert G1.delay == 0.05 and G2.delay == 0.05
    assert complex(G1(1j)) == pytest.approx(1.4 * complex(math.e ** (-0.05j)) / (1j * (0.7j + 1)))
    assert complex(G2(0)) == pytest.approx(2.8)
    with pytest.raises(ValueError, match="gain"):
        position_servo(0.0)


def test_position_servo_follc() -> None:
    c = position_servo_design()
    r = c.design
    assert r.success, r.message
    # (8.7) at alpha = 0.7020 (erratum E17.4): x = 5.15e-3, lambda = 2.006
    assert r.params["x"] == pytest.approx(5.15e-3, rel=2e-3)
    assert r.params["lam"] == pytest.approx(2.006, rel=1e-3)
    assert r.achieved["alpha_min"] == pytest.approx(0.6863, abs=1e-4)
    assert r.achieved["wcp"] == pytest.approx(2.2, rel=1e-9)
    assert r.achieved["pm"] == pytest.approx(80.0, abs=1e-7)
    assert r.achieved["Kss"] == pytest.approx(1.4)  # k' = 1 gives K_v = 1.4 (E17.1)
    b = c.book  # the printed C_1 re-measured (E17.2, E17.3)
    assert b["c_db"] == pytest.approx(9.2803, abs=0.01)
    assert b["c_deg"] == pytest.approx(54.1963, abs=0.01)
    assert b["wcp"] == pytest.approx(2.2073, abs=1e-3)
    assert b["pm"] == pytest.approx(80.74, abs=0.01)
    assert b["stable"]


def test_velocity_servo_follc() -> None:
    c = velocity_servo_design()
    r = c.design
    assert r.success, r.message
    assert r.params["x"] == pytest.approx(1.26e-3, rel=5e-3)
    assert r.params["lam"] == pytest.approx(3.088, rel=1e-3)
    L = r.controller * c.plant
    v = complex(L(4j))
    assert abs(v) == pytest.approx(1.0, rel=1e-9)
    assert math.degrees(math.atan2(v.imag, v.real)) == pytest.approx(-100.0, abs=1e-7)
    b = c.book
    assert b["c_db"] == pytest.approx(6.6622, abs=0.05)
    assert b["c_deg"] == pytest.approx(-18.2873, abs=0.1)
    assert b["l_db"] == pytest.approx(0.12, abs=0.01)
    assert b["l_deg"] == pytest.approx(-100.09, abs=0.01)


@pytest.mark.slow
def test_relay_autotuning_case() -> None:
    c = servo_relay_autotuning()
    e = c.estimates
    assert e["wu"] == pytest.approx(2.2789, abs=1e-4)
    assert e["gain_db"] == pytest.approx(-12.2239, abs=1e-3)
    assert e["phase_deg"] == pytest.approx(-149.63, abs=0.01)
    assert c.pi_slope == pytest.approx(0.1858, abs=1e-4)  # not 0.2568 (E17.5)
    b = c.book_design
    assert b.params["lam2"] == pytest.approx(4.035, abs=1e-3)
    assert b.achieved["pm"] == pytest.approx(54.4, abs=0.1)  # on G_1 (E17.9)
    s = c.simulated
    assert s.success, s.message
    assert abs(s.achieved["pm"] - 60.0) < 3.0
