"""Tests of the default time grids of the time responses (analysis._time_grid)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.analysis._time_grid import MAX_DEFAULT_N, default_grid, model_scales

RANDOM_DELAYED = (
    "(0.5346s^0.7 + 0.0644s^0.6)/(0.31s^2 + 0.1244s^0.4 + 0.0024s^0.3)*exp(-1.08s)"
)


@pytest.mark.parametrize(
    "model",
    [
        pytest.param("exp(-0.01s)/(s^0.5 + 0.001)", id="small-delay"),
        pytest.param(RANDOM_DELAYED, id="random-delayed"),
    ],
)
def test_default_grid_respects_its_cap_with_a_delay(model: str) -> None:
    # issue 10 item 20: aligning h to the delay ran after the cap (100,000,002
    # and 925,928 samples)
    G = foc.fotf(model)
    if model == RANDOM_DELAYED:
        # a 1e6 s algebraic tail and a lightly damped 0.53 rad/s mode: the
        # capped grid cannot resolve the mode, and says so
        with pytest.warns(foc.AccuracyWarning, match="samples per period"):
            t = default_grid([[G]], None, 2)
    else:
        t = default_grid([[G]], None, 2)
    assert t.size <= MAX_DEFAULT_N
    assert t[0] == 0.0 and np.allclose(np.diff(t), t[1])


def test_default_step_response_with_small_delay_is_bounded() -> None:
    G = foc.fotf("exp(-0.01s)/(s^0.5 + 0.001)")
    r = foc.step_response(G, method="gl")
    assert r.time.size <= MAX_DEFAULT_N
    # the delay (not a multiple of h) is interpolated; the response stays exact
    # enough: it is 1 - E_0.5(-0.001 sqrt(t - 0.01)) shifted
    ref = foc.step_response(G, r.time[1::400], method="exact").outputs
    assert np.max(np.abs(r.outputs[1::400] - ref)) <= 1e-3 * np.max(np.abs(ref))


def test_default_grid_delay_is_a_multiple_of_h_when_the_cap_allows() -> None:
    t = default_grid([[foc.fotf("exp(-2s)/(s + 1)")]], None, 2)
    assert abs(2.0 / t[1] - round(2.0 / t[1])) < 1e-9
    # the cap would be exceeded by rounding h down: it is rounded up instead
    t2 = default_grid([[foc.fotf("exp(-0.3s)/(s^2.1 + 0.001)")]], 3000.0, 2)
    assert t2.size <= MAX_DEFAULT_N
    assert abs(0.3 / t2[1] - round(0.3 / t2[1])) < 1e-9


def test_default_grid_resolves_lightly_damped_modes() -> None:
    # 25 samples per period of the 10 rad/s mode
    G = foc.fotf("100/(s^2 + 0.4s + 100)")
    t = default_grid([[G]], None, 2)
    assert t[1] <= 2 * math.pi / (25 * 10.0) * 1.001
    assert 30.0 <= t[-1] <= 40.0  # 7 / 0.2


def test_default_grid_warns_when_capped_below_a_lightly_damped_mode() -> None:
    # a slow pole (7000 s) and a 10 rad/s mode: 280,000 samples would be needed
    G = foc.fotf("1/((s + 0.001)*(s^2 + 0.02s + 100))")
    with pytest.warns(foc.AccuracyWarning, match="samples per period"):
        t = default_grid([[G]], None, 2)
    assert t.size == MAX_DEFAULT_N


def test_model_scales_from_the_frequency_response() -> None:
    # loop delays and non-commensurate orders have no cheap poles: the
    # resonance is read off |G(jw)| (here 2 rad/s, damping 0.1)
    G = foc.fotf("4/(s^2 + 0.4s + 4)*exp(-0.5s)") / foc.fotf("1 + 0.001*exp(-0.1s)")
    sc = model_scales(G)
    assert sc.omega == pytest.approx(2.0, rel=0.05)
    assert 20.0 <= sc.slow <= 60.0  # 7 / 0.2 = 35
    non_comm = foc.fotf("1/(s^1.41421356 + s^0.5 + 1)")
    assert math.isfinite(model_scales(non_comm).slow)


def test_non_commensurate_horizon_follows_the_principal_sheet_poles() -> None:
    """A FOPID loop with mu = 0.8137 (no small lambda-degree) and poles -0.0023 +- 1.64j:
    the horizon came from |G(j w)| alone (200 s, the response still at 0.72); it now
    follows the slowest principal-sheet pole, 7/|Re p|, as for commensurate models."""
    G = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    T = foc.feedback(foc.fopid(1, 0.5, 0.2, 0.9, 0.8137) * G)
    poles = foc.stability(T).poles  # principal-sheet route: an independent root finder call
    slowest = float(np.min(np.abs(poles.real)))
    assert slowest < 0.01
    sc = model_scales(T)
    assert sc.slow == pytest.approx(7.0 / slowest, rel=1e-9)
    assert sc.omega == pytest.approx(float(np.max(np.abs(poles.imag))), rel=1e-9)
    t = default_grid([[T]], None, 2)
    assert t[-1] == pytest.approx(7.0 / slowest, rel=1e-9)
    assert 2 * np.pi / (sc.omega * t[1]) >= 24.9  # 25 samples per period fit under the cap
