"""ImplicitTF: closed forms, Talbot inversion against closed forms and FOTF responses."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest
import scipy.special as sps

import focontrol as foc
from focontrol.ident import (
    ImplicitTF,
    binomial_factor,
    bounded_warburg,
    piezo_beam_tf,
    rc_line_impedance,
)

matplotlib.use("Agg")


def test_binomial_step_response_is_incomplete_gamma() -> None:
    """L^-1[(1+s)^-a / s] = P(a, t) (regularized lower incomplete gamma)."""
    t = np.linspace(0.0, 20.0, 201)
    for a in (0.5, 0.3, 1.7):
        r = binomial_factor(1.0, -a).step_response(t)
        np.testing.assert_allclose(r.outputs, sps.gammainc(a, t), atol=2e-12)
    # corner frequency scaling: P(a, omega t)
    r = binomial_factor(4.0, -0.5, gain=3.0).step_response(t)
    np.testing.assert_allclose(r.outputs, 3.0 * sps.gammainc(0.5, 4.0 * t), atol=1e-11)


def test_impulse_response_closed_form() -> None:
    t = np.linspace(0.1, 10.0, 50)
    r = binomial_factor(1.0, -0.5).impulse_response(t)
    ref = t**-0.5 * np.exp(-t) / sps.gamma(0.5)
    np.testing.assert_allclose(r.outputs, ref, rtol=1e-10, atol=1e-12)


def test_talbot_matches_fotf_exact_responses() -> None:
    t = np.linspace(0.0, 15.0, 151)
    for text in ("1/(s^0.5+1)", "1/(s^1.5+0.5s^0.5+1)", "(s^0.3+2)/(s^1.2+s^0.6+2)"):
        G = foc.fotf(text)
        ref = foc.step_response(G, t, method="exact").outputs
        got = ImplicitTF(G, text).step_response(t).outputs
        np.testing.assert_allclose(got, ref, atol=1e-9)


def test_piezo_beam_matches_corrected_reference_values() -> None:
    """Book eq. (14.17) as corrected (docs/errata.md E14.6, E14.7)."""
    G = piezo_beam_tf()
    f = np.array([0.1, 1.0, 10.0, 100.0])
    H = G.frequency_response(2 * np.pi * f)
    assert np.all(np.abs(H.imag) <= 1e-12 * np.abs(H.real))
    np.testing.assert_allclose(H.real, [-8.0026e-7, -1.2902e-4, 1.0105e-2, 0.26355], rtol=1e-4)
    # natural frequencies: sign changes of 1/G along the j omega axis
    fr = np.linspace(0.5, 110.0, 200_001)
    inv = 1.0 / G.frequency_response(2 * np.pi * fr).real
    idx = np.flatnonzero(np.sign(inv[:-1]) != np.sign(inv[1:]))
    poles = fr[idx][np.abs(inv[idx]) < 1e3]
    np.testing.assert_allclose(poles[:5], [1.672, 10.618, 30.015, 59.285, 98.638], atol=2e-3)


def test_undamped_beam_time_response_warns() -> None:
    with pytest.warns(foc.AccuracyWarning, match="Talbot inversion"):
        piezo_beam_tf().step_response(np.linspace(0.0, 1.0, 20))


def test_warburg_and_rc_line() -> None:
    W = bounded_warburg(10.0, 2.0)
    assert W(0.0) == pytest.approx(10.0)
    s = 1e6j
    assert W(s) == pytest.approx(10.0 / np.sqrt(2.0 * s), rel=1e-12)
    Z = rc_line_impedance(4.0, 1.0)
    assert Z.isclose(foc.fotf("2/s^0.5"))
    # Warburg step response (voltage for a current step) is finite and monotone
    y = W.step_response(np.linspace(0.0, 5.0, 51)).outputs
    assert y[0] == pytest.approx(0.0, abs=1e-6) and np.all(np.diff(y) > 0)


def test_algebra_fit_and_plot() -> None:
    G = foc.fotf("1/(s^0.5+1)")
    B = binomial_factor(10.0, -0.5)
    P = B * G
    s = np.array([0.5j, 3.0j])
    np.testing.assert_allclose(P(s), B(s) * G(s))
    np.testing.assert_allclose((G * B)(s), P(s))
    np.testing.assert_allclose((2.0 - B)(s), 2.0 - B(s))
    np.testing.assert_allclose((B / G)(s), B(s) / G(s))
    np.testing.assert_allclose(B.feedback(G)(s), B(s) / (1 + B(s) * G(s)))
    w = np.logspace(-2, 2, 80)
    r = B.fit(w, q=0.5, n=4)
    assert r.success, r.message
    assert np.max(np.abs(r.model.frequency_response(w) / B.frequency_response(w) - 1)) < 1e-3
    tf = B.approximate(w, 4, 4)
    err = np.abs(tf(1j * w) / B.frequency_response(w) - 1)
    assert np.max(err) < 1e-2
    frd = B.to_frd(w)
    np.testing.assert_allclose(frd.frdata[0, 0], B.frequency_response(w))
    B.bode_plot(w)
    with pytest.raises(TypeError, match="func must be callable"):
        ImplicitTF(3.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="omega must be > 0"):
        binomial_factor(0.0, 0.5)
    with pytest.raises(ValueError, match="t must be increasing"):
        B.step_response([1.0, 0.5])
    with pytest.raises(AttributeError):
        B.x = 1  # type: ignore[attr-defined]
