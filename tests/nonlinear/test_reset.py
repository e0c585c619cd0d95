"""Reset integrators (Book §11.3): closed-form and measured describing functions, reset instants."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from focontrol.nonlinear import (
    GRI_MAX_LAG_DEG,
    GRI_MAX_LAG_THETA,
    clegg_df,
    clegg_integrator,
    describing_function,
    fractional_reset_df,
    fractional_reset_integrator,
    generalized_reset_df,
    generalized_reset_integrator,
    reset_response,
)
from tests._eoc import observed_order


def test_clegg_closed_form_book_numbers() -> None:
    n = clegg_df(1.0)
    assert abs(n) == pytest.approx(1.61899, abs=1e-5)  # (11.43)
    assert math.degrees(np.angle(n)) == pytest.approx(-38.146, abs=1e-3)
    assert abs(clegg_df(10.0)) == pytest.approx(abs(n) / 10.0, rel=1e-14)  # -20 dB/dec


def test_clegg_df_is_the_quadrature_of_11_42() -> None:
    from scipy.integrate import quad

    w, a = 2.5, 3.0
    re = quad(lambda p: a / w * (1 - np.cos(p)) * np.cos(p), 0, np.pi)[0]
    im = quad(lambda p: -a / w * (1 - np.cos(p)) * np.sin(p), 0, np.pi)[0]
    assert 2j / (np.pi * a) * complex(re, im) == pytest.approx(clegg_df(w), rel=1e-12)


def test_generalized_lag_range() -> None:
    # E11.8: 0 deg at theta -> +-pi/2, 38.15 deg at 0 (Clegg), 51.76 deg at -arcsin(pi/4)
    assert pytest.approx(51.7575, abs=1e-4) == GRI_MAX_LAG_DEG
    assert generalized_reset_df(1.0, 0.0) == pytest.approx(clegg_df(1.0), rel=1e-15)
    th = np.linspace(-np.pi / 2 + 1e-9, np.pi / 2 - 1e-9, 2001)
    lag = np.array([-np.degrees(np.angle(generalized_reset_df(1.0, x))) for x in th])
    assert lag.max() == pytest.approx(GRI_MAX_LAG_DEG, abs=1e-4)
    assert th[lag.argmax()] == pytest.approx(GRI_MAX_LAG_THETA, abs=2e-3)
    assert lag[0] == pytest.approx(0.0, abs=1e-6) and lag[-1] == pytest.approx(0.0, abs=1e-6)
    assert np.all(lag >= -1e-9)


def test_generalized_phase_matches_book_formula() -> None:
    for th in (-1.0, -0.3, 0.2, 1.1):
        q = np.pi / 4
        book = -np.arctan(q * np.sin(th + np.pi / 2) / (1 - q * np.cos(th + np.pi / 2)))
        assert np.angle(generalized_reset_df(3.0, th)) == pytest.approx(book, abs=1e-14)


def test_fractional_closed_form() -> None:
    q = np.pi / 4
    for a in (0.3, 0.75, 1.0, 1.5):
        n = fractional_reset_df(2.0, a)
        h = a * np.pi / 2
        assert np.angle(n) == pytest.approx(
            -np.arctan(q / (1 + q / np.tan(h))), abs=1e-14
        )  # (11.50) with E11.10
        assert abs(n) * 2.0**a == pytest.approx(abs(fractional_reset_df(1.0, a)), rel=1e-14)
    assert fractional_reset_df(1.0, 1.0) == pytest.approx(clegg_df(1.0), rel=1e-14)
    assert -np.degrees(np.angle(fractional_reset_df(1.0, 1.5))) == pytest.approx(74.72, abs=0.01)


def test_fractional_df_is_the_quadrature_of_11_48() -> None:
    from scipy.integrate import quad

    a, amp, w = 0.6, 2.0, 1.0  # (11.48) with its factor A (E11.9)
    h = a * np.pi / 2
    y = lambda p: amp * w**-a * (np.sin(p - h) + np.sin(h))  # noqa: E731
    re = quad(lambda p: y(p) * np.cos(p), 0, np.pi)[0]
    im = quad(lambda p: -y(p) * np.sin(p), 0, np.pi)[0]
    assert 2j / (np.pi * amp) * complex(re, im) == pytest.approx(
        fractional_reset_df(w, a), rel=1e-12
    )


@pytest.mark.parametrize("theta", [0.0, 0.6, GRI_MAX_LAG_THETA, -1.3])
def test_measured_df_generalized(theta: float) -> None:
    kind = "clegg" if theta == 0.0 else "generalized"
    for amp, w in ((1.0, 1.0), (5.0, 7.0)):  # amplitude independent
        n = describing_function(kind, w, amp, theta=theta)
        assert n == pytest.approx(generalized_reset_df(w, theta), rel=5e-5)


def test_measured_df_converges_second_order() -> None:
    m = [40, 80, 160]
    err = [abs(describing_function("clegg", 1.0, samples_per_period=k) - clegg_df(1.0)) for k in m]
    assert observed_order([1 / k for k in m], err) == pytest.approx(2.0, abs=0.3)


@pytest.mark.parametrize(("alpha", "tol_deg"), [(0.5, 0.05), (1.0, 0.01), (1.5, 0.1)])
def test_measured_df_fractional(alpha: float, tol_deg: float) -> None:
    # Oustaloup N = 5 on [1e-2, 1e2] as Book §11.3.4: phase to its ripple, magnitude to 0.1 %
    n = describing_function("fractional", 1.0, alpha=alpha)
    ref = fractional_reset_df(1.0, alpha)
    assert np.degrees(abs(np.angle(n / ref))) < tol_deg
    assert abs(n) == pytest.approx(abs(ref), rel=1e-3)


def test_reset_instants_converge_third_order() -> None:
    w, ph = 1.3, 0.4
    exact = lambda r: (np.round((w * r + ph) / np.pi) * np.pi - ph) / w  # noqa: E731
    hs, errs = [0.1, 0.05, 0.025], []
    for h in hs:
        t = np.arange(0.0, 12.0, h)
        r = reset_response(t, np.sin(w * t + ph)).reset_times
        assert r.size == np.floor((w * 12.0 + ph) / np.pi)
        errs.append(float(np.max(np.abs(r - exact(r)))))
    assert observed_order(hs, errs) == pytest.approx(3.0, abs=0.4)
    assert errs[-1] < 1e-5


def test_reset_between_samples_exact_for_quadratic_input() -> None:
    # the crossing is the closed-form root of the interpolant: exact for a quadratic input
    t = np.arange(0.0, 2.0, 0.1)
    r = reset_response(t, (t - 0.5) * (t - 1.537)).reset_times
    assert r == pytest.approx([0.5, 1.537], abs=1e-12)


def test_clegg_output_between_resets_is_the_integral() -> None:
    t = np.arange(0.0, 10.0, 0.01)
    res = reset_response(t, np.sin(t))
    sel = (t > np.pi + 0.05) & (t < 2 * np.pi - 0.05)
    assert res.y[sel] == pytest.approx(-(1 + np.cos(t[sel])), abs=1e-6)


@pytest.mark.parametrize(
    ("blk", "kind", "opts"),
    [
        (clegg_integrator(0.02), "clegg", {}),
        (generalized_reset_integrator(0.5, 0.02), "generalized", {"theta": 0.5}),
        (fractional_reset_integrator(0.5, 0.02), "fractional", {"alpha": 0.5}),
    ],
)
def test_block_equals_array_response(blk: object, kind: str, opts: dict[str, float]) -> None:
    t = np.arange(0.0, 20.0, 0.02)
    u = np.sin(1.1 * t) + 0.3 * np.sin(2.9 * t)
    out = control.input_output_response(blk, t, u).outputs
    assert np.asarray(out) == pytest.approx(reset_response(t, u, kind, **opts).y, abs=1e-12)


def test_bad_input() -> None:
    with pytest.raises(ValueError, match="theta"):
        generalized_reset_df(1.0, 1.6)
    with pytest.raises(ValueError, match="theta"):
        generalized_reset_integrator(-np.pi / 2, 0.01)
    with pytest.raises(ValueError, match="alpha"):
        fractional_reset_df(1.0, 2.0)
    with pytest.raises(ValueError, match="omega"):
        clegg_df(0.0)
    with pytest.raises(ValueError, match="dt"):
        clegg_integrator(-1.0)
    with pytest.raises(ValueError, match="wh"):
        fractional_reset_integrator(0.5, 0.1, wh=100.0)
    with pytest.raises(ValueError, match="samples_per_period"):
        describing_function("clegg", 1.0, samples_per_period=41)
    with pytest.raises(ValueError, match="kind"):
        describing_function("bogus", 1.0)
    with pytest.raises(ValueError, match="uniform"):
        reset_response([0.0, 0.1, 0.3], [1.0, 0.0, -1.0])


def test_clegg_block_in_a_feedback_loop() -> None:
    # the block composes with focontrol.sim: Clegg controller on the plant 1/s (Book §11.3.5)
    from focontrol.sim import sampled_plant

    dt = 0.01
    ctrl = clegg_integrator(dt, inputs="e", outputs="u", name="clegg")
    plant = sampled_plant(lambda t, x, u: u, dt, states=1, inputs="u", outputs="y", name="p")
    err = control.summing_junction(["r", "-y"], "e", dt=dt)
    loop = control.interconnect([ctrl, plant, err], inplist=["r"], outlist=["y", "u"])
    t = np.arange(0.0, 10.0, dt)
    out = np.asarray(control.input_output_response(loop, t, np.ones_like(t)).outputs)
    assert np.all(np.isfinite(out))
    assert abs(out[0, -1] - 1.0) < 0.05  # the integrator plant reaches the set point
