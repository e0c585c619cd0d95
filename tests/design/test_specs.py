"""Shared re-measurement of loop specifications (design/_specs.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.design import fopi
from focontrol.design._specs import (
    band_max_db,
    closed_loops,
    flatness,
    ise_setpoint,
    measure_loop,
)


@pytest.mark.parametrize("k", [0.3, 1.0, 7.0])
def test_ise_setpoint_first_order_closed_form(k: float) -> None:
    # L = k/s: e(t) = exp(-k t), ISE = 1/(2k)
    L = foc.fotf(f"{k}/s")
    assert ise_setpoint(L, k) == pytest.approx(1 / (2 * k), rel=1e-9)


def test_ise_setpoint_second_order_closed_form() -> None:
    # L = wn^2/(s(s + 2 z wn)): ISE of the unit-step error = (1 + 4 z^2)/(4 z wn)
    z, wn = 0.4, 2.0
    L = foc.fotf(f"{wn**2}/(s*(s+{2 * z * wn}))")
    assert ise_setpoint(L, wn) == pytest.approx((1 + 4 * z * z) / (4 * z * wn), rel=1e-9)


def test_ise_setpoint_infinite_without_enough_integral_action() -> None:
    g = foc.fotf("1/(s+1)^3")
    assert math.isinf(ise_setpoint(fopi(0.5, 0.2, 0.4) * g, 0.5))
    assert math.isinf(ise_setpoint(0.5 * g, 0.5))
    assert math.isfinite(ise_setpoint(fopi(0.5, 0.2, 0.7) * g, 0.5))


def test_flatness_matches_finite_difference() -> None:
    L = foc.fotf("(0.6s^0.9 + 0.01 + 4.4s^1.37)/s^0.9") * foc.fotf("3.13*exp(-50s)/(433.33s+1)")
    for w in (0.002, 0.008, 0.05):
        h = 1e-5
        ph = np.unwrap(np.angle(L(1j * w * np.exp([-h, 0.0, h]))))
        assert flatness(L, w) == pytest.approx((ph[2] - ph[0]) / (2 * h), abs=1e-8)


def test_band_max_db_matches_dense_grid_with_delay_ripple() -> None:
    L = foc.fotf("(1.0s^0.98+0.0057+16s^1.88)/s^0.98") * foc.fotf("3.13*exp(-50s)/(433.33s+1)")
    _S, T = closed_loops(L)
    val, _w = band_max_db(lambda x: T(1j * x), 10.0, "above", tau=50.0)
    ww = 10.0 * np.logspace(0, 3, 600001)
    ref = float(np.max(20 * np.log10(np.abs(T(1j * ww)))))
    assert val >= ref - 1e-9
    assert val == pytest.approx(ref, abs=1e-4)


def test_measure_loop_against_brute_force() -> None:
    g = foc.fotf("exp(-1s)/(0.05s+1)")
    L = fopi(0.32, 0.53, 1.1) * g
    m = measure_loop(L, ise=True)
    w = np.union1d(np.logspace(-3, 3, 400001), np.linspace(1e-3, 200.0, 400001))
    v = L(1j * w)
    assert m["ms"] == pytest.approx(1 / np.min(np.abs(1 + v)), rel=1e-6)
    assert m["mt"] == pytest.approx(np.max(np.abs(v / (1 + v))), rel=1e-6)
    i = int(np.argmin(np.abs(np.abs(v) - 1)))
    assert m["wcp"] == pytest.approx(w[i], rel=1e-4)
    assert m["pm"] == pytest.approx(math.degrees(np.angle(v[i])) + 180, abs=0.01)
    assert m["stable"]
    # Table 5.3's F-MIGO G1 gains: Ms 1.54 exactly (printed 1.4, docs/errata.md E4.19)
    assert m["ms"] == pytest.approx(1.539, abs=1e-3)
    t = np.linspace(0, 60, 60001)
    e = foc.step_response(closed_loops(L)[0], t, method="gl").outputs
    assert m["ise"] == pytest.approx(np.trapezoid(e**2, t), rel=2e-3)
