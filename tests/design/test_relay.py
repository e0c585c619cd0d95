"""Relay test with an artificial delay (Book §9.2): closed-form limit cycles, DF estimates."""

from __future__ import annotations

import math

import numpy as np
import pytest

from focontrol import NumericalError
from focontrol.design import relay_estimate, relay_test
from focontrol.lti import fotf


def test_fopdt_limit_cycle_matches_the_exact_one() -> None:
    # K e^{-Ls}/(Ts+1) under an ideal relay: half period L + T ln(2 - e^{-L/T}),
    # amplitude K d (1 - e^{-L/T}) (exact, by following the exponentials)
    K, L, T, d = 2.0, 0.5, 3.0, 1.5
    r = relay_test(fotf(f"{K}*exp(-{L}s)/({T}s+1)"), d=d)
    half = L + T * math.log(2 - math.exp(-L / T))
    assert r.success
    assert r.period == pytest.approx(2 * half, rel=2e-4)
    assert r.amplitude == pytest.approx(K * d * (1 - math.exp(-L / T)), rel=2e-3)


def test_integrator_with_delay_and_artificial_delay() -> None:
    # k e^{-Ls}/s with artificial delay theta: triangle wave, period 4(L + theta),
    # amplitude k d (L + theta)
    k, L, th = 0.8, 0.2, 0.3
    r = relay_test(fotf(f"{k}*exp(-{L}s)/s"), d=2.0, delay=th)
    assert r.period == pytest.approx(4 * (L + th), rel=2e-4)
    assert r.amplitude == pytest.approx(k * 2.0 * (L + th), rel=2e-3)
    assert r.delay == th


def test_third_order_estimates_near_the_ultimate_point() -> None:
    # 1/(s+1)^3: ultimate point w = sqrt 3, |G| = 1/8; DF error ~ 1.5 % in w, 2.5 % in |G|
    G = fotf("1/(s+1)^3")
    r = relay_test(G)
    assert r.wu == pytest.approx(math.sqrt(3), rel=0.02)
    assert r.gain == pytest.approx(1 / 8, rel=0.03)
    Gt = complex(G(1j * r.wu))
    assert r.phase == -180.0
    ph = (math.degrees(math.atan2(Gt.imag, Gt.real)) + 360.0) % 360.0 - 180.0  # from -180
    assert abs(ph) <= 1.5


def test_fractional_integrator_dead_time_df_point() -> None:
    # k/s^a e^{-Ls}: DF ultimate frequency (pi - a pi/2)/L in closed form
    k, a, L, th = 1.0, 1.5, 0.3, 0.1
    G = fotf(f"{k}*exp(-{L}s)/s^{a}")
    r = relay_test(G, delay=th)
    w_df = (math.pi - a * math.pi / 2) / (L + th)
    # weak harmonic filtering by s^-1.5: the oscillation is 8 % below the DF point
    assert r.wu == pytest.approx(w_df, rel=0.1)
    Gt = complex(G(1j * r.wu))
    assert r.gain == pytest.approx(abs(Gt), rel=0.02)
    ph_true = -a * 90.0 - math.degrees(r.wu * L)
    assert r.phase == pytest.approx(ph_true, abs=4.0)


def test_hysteresis_adds_the_arcsin_lag() -> None:
    G = fotf("1/(s+1)^3")
    r = relay_test(G, hysteresis=0.02)
    _g, ph = relay_estimate(r.amplitude, r.wu, 1.0, 0.0, 0.02)
    assert ph == pytest.approx(-180 + math.degrees(math.asin(0.02 / r.amplitude)))
    assert r.phase == pytest.approx(ph)
    assert r.wu < relay_test(G).wu  # extra lag lowers the frequency


def test_iteration_reaches_the_target_frequency() -> None:
    G = fotf("1/(s+1)^3")
    r = relay_test(G, delay=(0.1, 0.3), wc=1.2, tol=1e-3)
    assert r.success, r.message
    assert abs(r.wu - 1.2) <= 1e-3 * 1.2
    assert len(r.history) >= 3
    thetas = [h[0] for h in r.history]
    assert all(t >= 0 for t in thetas)


def test_book_relay_estimates_from_the_measured_oscillation() -> None:
    # Book §17.3: d = 6, theta_a = 0.2326 s, a = 1.8701, T_u = 2.7571 s
    wu = 2 * math.pi / 2.7571
    g, ph = relay_estimate(1.8701, wu, 6.0, 0.2326)
    assert wu == pytest.approx(2.2789, abs=1e-4)
    assert 20 * math.log10(g) == pytest.approx(-12.2239, abs=1e-3)
    assert ph == pytest.approx(-149.63, abs=0.01)


@pytest.mark.slow
def test_sim_block_plant_matches_the_fotf_path() -> None:
    from focontrol.sim import sampled_plant

    # 1/(s+1)^3 as a sampled ODE
    def rhs(t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        return np.array([-x[0] + u[0], -x[1] + x[0], -x[2] + x[1]])

    P = sampled_plant(rhs, 0.01, states=3, inputs="u", outputs="y", output=lambda t, x: x[2:3])
    r = relay_test(P, delay=0.2, tfinal=40.0)
    ref = relay_test(fotf("1/(s+1)^3"), delay=0.2)
    assert r.wu == pytest.approx(ref.wu, rel=5e-3)
    # the sampled relay switches up to one 10 ms sample late
    assert r.amplitude == pytest.approx(ref.amplitude, rel=2e-2)


def test_relay_bad_input() -> None:
    G = fotf("1/(s+1)^3")
    with pytest.raises(ValueError, match="d"):
        relay_test(G, d=0.0)
    with pytest.raises(ValueError, match="does not oscillate"):
        relay_test(fotf("1/(s+1)"))
    with pytest.raises(TypeError, match="pair"):
        relay_test(G, wc=1.0, delay=0.1)
    with pytest.raises(ValueError, match="differ"):
        relay_test(G, wc=1.0, delay=(0.1, 0.1))
    with pytest.raises(ValueError, match="hysteresis"):
        relay_estimate(1.0, 1.0, 1.0, 0.0, hysteresis=2.0)
    with pytest.raises(NumericalError):
        relay_test(G, periods=8, samples_per_period=50, tfinal=1.0)


def test_unreachable_target_stops_with_the_reason() -> None:
    # 1/(s+1)^3 oscillates at most at ~1.71 rad/s (theta = 0); the guarded secant
    # step halves the delay instead of making it negative and gives up at max_iter
    G = fotf("1/(s+1)^3")
    r = relay_test(G, delay=(0.1, 0.05), wc=3.0, max_iter=5, periods=12, samples_per_period=100)
    assert not r.success and "after 5 experiments" in r.message
    assert [h[0] for h in r.history][2:] == pytest.approx([0.025, 0.0125, 0.00625])
