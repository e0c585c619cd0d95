"""Front doors of focontrol for the implicit models ImplicitTF and FactorTF (Book §8.1, §14.5).

frequency_response, the Bode/Nyquist/Nichols plots and the step/impulse
responses accept an ImplicitTF or a FactorTF (also in a list); references
are the closed forms evaluated here with numpy/scipy, and FOTFs still take
the old path.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest
import scipy.special as sps

import focontrol as foc
from focontrol.analysis.frequency import _exact_phase
from focontrol.design import follc
from focontrol.design.factor_tf import FactorTF
from focontrol.ident import ImplicitTF, binomial_factor

W = np.logspace(-3, 3, 241)
PLANT = foc.fotf("1/(s^2 + 2s + 1)")


def _factor() -> FactorTF:
    """((s + 1)/(0.1 s + 1))^0.5 / (s + 1)^2: open-loop stable, exact."""
    return FactorTF(1.0, ((1.0, 1.0, 0.1, 1.0, 0.5),), PLANT)


def _factor_ref(w: np.ndarray) -> np.ndarray:
    s = 1j * w
    return np.asarray(((s + 1) / (0.1 * s + 1)) ** 0.5 / (s + 1) ** 2)


def _factor_phase_ref(w: np.ndarray) -> np.ndarray:
    return np.asarray(0.5 * (np.arctan(w) - np.arctan(0.1 * w)) - 2.0 * np.arctan(w))


def _legend_texts(cp: ct.ControlPlot) -> list[str]:
    out: list[str] = []
    legs = [*np.ravel(np.asarray(cp.legend, dtype=object))]
    legs += [ax.get_legend() for ax in cp.axes.ravel()]
    for item in legs:
        if item is not None:
            out.extend(t.get_text() for t in item.get_texts())
    return out


# ------------------------------------------------------------- frequency
def test_frd_of_implicit_tf_equals_direct_evaluation() -> None:
    G = binomial_factor(1.0, -0.5)
    r = foc.frequency_response(G, W)
    assert isinstance(r, ct.FrequencyResponseData)
    np.testing.assert_allclose(r.complex, (1.0 + 1j * W) ** -0.5, rtol=1e-14, atol=0)
    assert r.sysname == G.name
    mag, phase, omega = r
    np.testing.assert_allclose(mag, np.abs(1.0 + 1j * W) ** -0.5, rtol=1e-14)
    np.testing.assert_array_equal(omega, W)
    np.testing.assert_allclose(phase, -0.5 * np.arctan(W), rtol=1e-13, atol=1e-15)


def test_frd_of_factor_tf_equals_direct_evaluation() -> None:
    H = _factor()
    r = foc.frequency_response(H, W)
    np.testing.assert_allclose(r.complex, _factor_ref(W), rtol=1e-14, atol=0)
    assert r.sysname == repr(H)


def test_frd_list_mixes_models_and_default_grids() -> None:
    H, G = _factor(), binomial_factor(2.0, -0.5)
    rs = foc.frequency_response([H, G, PLANT])
    assert isinstance(rs, ct.FrequencyResponseList) and len(rs) == 3
    # FactorTF: corners 1, 10 rad/s and the plant's breaks (0.5, 1, 2) +- 1 decade
    np.testing.assert_allclose(rs[0].omega[[0, -1]], [0.01, 100.0])
    assert FactorTF(1.0, ((1.0, 1.0, 0.1, 1.0, 0.5),))._break_frequencies() == [1.0, 10.0]
    # ImplicitTF: no known scales, 1e-3..1e3
    np.testing.assert_allclose(rs[1].omega[[0, -1]], [1e-3, 1e3])
    np.testing.assert_allclose(rs[1].complex, (1.0 + 1j * rs[1].omega / 2.0) ** -0.5, rtol=1e-14)
    assert rs[2].sysname == repr(PLANT)


def test_fotf_frd_and_phase_unchanged() -> None:
    G = foc.fotf("exp(-0.2s)/(s^1.5 + 0.7s^0.5 + 1)")
    r = foc.frequency_response(G, W)
    assert np.array_equal(r.complex, np.asarray(G(1j * W), dtype=complex))  # bit for bit
    cp = foc.bode_plot(G, W)
    ph = np.asarray(cp.lines[1, 0][0].get_ydata(), dtype=float)
    assert np.array_equal(ph, np.degrees(_exact_phase(G, W)))


# ----------------------------------------------------------------- plots
def test_bode_plot_uses_exact_and_unwrapped_phases_with_names() -> None:
    H = _factor()
    G = binomial_factor(1.0, -3.0)  # phase -3 atan(w) passes -180 deg: needs unwrapping
    cp = foc.bode_plot([H, G], W)
    ph_h = np.asarray(cp.lines[1, 0][0].get_ydata(), dtype=float)
    ph_g = np.asarray(cp.lines[1, 0][1].get_ydata(), dtype=float)
    np.testing.assert_allclose(np.radians(ph_h), _factor_phase_ref(W), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.radians(ph_g), -3.0 * np.arctan(W), rtol=0, atol=1e-12)
    texts = _legend_texts(cp)
    assert repr(H) in texts and G.name in texts


def test_bode_plot_single_implicit_model_starts_at_its_phase() -> None:
    cp = foc.bode_plot(binomial_factor(1.0, -0.5), W)
    ph = np.asarray(cp.lines[1, 0][0].get_ydata(), dtype=float)
    np.testing.assert_allclose(np.radians(ph), -0.5 * np.arctan(W), rtol=0, atol=1e-12)


def test_nyquist_plot_of_implicit_models_draws_the_exact_curve() -> None:
    H, G = _factor(), binomial_factor(1.0, -0.5)
    cp = foc.nyquist_plot([H, G], W)
    x = np.asarray(cp.lines[0, 0][0].get_xdata(), dtype=float)  # response 0, omega > 0 branch
    y = np.asarray(cp.lines[0, 0][0].get_ydata(), dtype=float)
    ref = _factor_ref(W)
    # python-control may drop/insert points; every drawn point lies on the curve
    d = np.min(np.abs((x + 1j * y)[:, None] - ref[None, :]), axis=1)
    assert float(np.max(d)) < 0.05
    texts = _legend_texts(cp)
    assert any(repr(H) in t for t in texts) and any(G.name in t for t in texts)


def test_nichols_plot_of_implicit_models() -> None:
    H, G = _factor(), binomial_factor(1.0, -3.0)
    cp = foc.nichols_plot([H, G], W, plot_kwargs={"grid": False})
    lines = np.atleast_1d(cp.lines)
    np.testing.assert_allclose(
        np.radians(np.asarray(lines[0][0].get_xdata(), float)), _factor_phase_ref(W), atol=1e-12
    )
    np.testing.assert_allclose(
        np.radians(np.asarray(lines[1][0].get_xdata(), float)), -3.0 * np.arctan(W), atol=1e-12
    )
    texts = _legend_texts(cp)
    assert repr(H) in texts and G.name in texts


# ---------------------------------------------------------- time responses
def test_step_response_of_implicit_tf_is_erf_sqrt_t() -> None:
    t = np.linspace(0.0, 10.0, 101)
    r = foc.step_response(binomial_factor(1.0, -0.5), t)
    assert isinstance(r, ct.TimeResponseData)
    # (1 + s)^-0.5 / s  <->  P(1/2, t) = erf(sqrt(t))
    np.testing.assert_allclose(r.outputs, sps.erf(np.sqrt(t)), rtol=0, atol=1e-12)
    assert r.output_labels == ["y[0]"] and r.input_labels == ["u[0]"]
    assert r.method == "talbot" and r.sysname == "1*(1 + s/1)^-0.5"
    assert r.title == "Step response of 1*(1 + s/1)^-0.5 (method=talbot)"
    np.testing.assert_allclose(r.dcgain, [[1.0]])


def test_impulse_response_of_implicit_tf() -> None:
    t = np.linspace(0.0, 4.0, 41)
    r = foc.impulse_response(binomial_factor(1.0, -0.5), t)
    ref = np.exp(-t[1:]) / np.sqrt(math.pi * t[1:])  # t^-1/2 e^-t / Gamma(1/2)
    np.testing.assert_allclose(r.outputs[1:], ref, rtol=0, atol=2e-12)  # ~1e-12 of the scale 1.6
    assert float(r.outputs[0]) == math.inf  # t^-1/2 at t = 0 (relative order 1/2)
    # initial-value limits lim s G(s): 0 for relative order > 1, finite for 1
    assert float(foc.impulse_response(binomial_factor(1.0, -1.5), t).outputs[0]) == 0.0
    G1 = ImplicitTF(lambda s: 2.0 / (s + 3.0), "first order")
    r1 = foc.impulse_response(G1, t)
    np.testing.assert_allclose(r1.outputs, 2.0 * np.exp(-3.0 * t), rtol=0, atol=1e-12)


def test_step_response_of_factor_tf_matches_implicit_tf() -> None:
    C = follc(1.0, 1.0, 0.1, 0.5)  # ((s + 1)/(0.1 s + 1))^0.5
    L = C * PLANT
    assert isinstance(L, FactorTF)
    t = np.linspace(0.0, 30.0, 121)
    r = foc.step_response(L, t)
    G = ImplicitTF(lambda s: ((s + 1) / (0.1 * s + 1)) ** 0.5 / (s + 1) ** 2, "direct")
    ref = G.step_response(t).outputs
    np.testing.assert_allclose(r.outputs, ref, rtol=0, atol=1e-12)
    assert abs(float(r.outputs[-1]) - 1.0) < 1e-9  # final value L(0) = 1
    assert r.sysname == repr(L) and r.output_labels == ["y[0]"]
    ri = foc.impulse_response(L, 30.0)
    assert ri.time.size == 1001 and ri.time[-1] == 30.0
    np.testing.assert_allclose(ri.outputs[1:], G.impulse_response(ri.time[1:]).outputs, atol=1e-12)


def test_time_response_of_implicit_model_rejects_bad_arguments() -> None:
    G = binomial_factor(1.0, -0.5)
    with pytest.raises(ValueError, match="timepts is required"):
        foc.step_response(G)
    with pytest.raises(ValueError, match="method must be 'auto'"):
        foc.step_response(G, 1.0, method="gl")
    with pytest.raises(ValueError, match="order must be None"):
        foc.impulse_response(G, 1.0, order=2)
    with pytest.raises(ValueError, match="increasing"):
        foc.step_response(G, [1.0, 0.5])


def test_step_response_of_lightly_damped_implicit_model() -> None:
    """Poles -0.005 +- 20j: outside the Talbot contour past t ~ 0.8 (where both node
    counts agree on a wrong value: it once warned, or not at all). The convolution
    quadrature there matches the exact response over 64 periods; over 640 periods
    it cannot, and says so."""
    G = ImplicitTF(lambda s: 1.0 / (s**2 + 0.01 * s + 400.0), "resonance")
    t = np.linspace(0.0, 20.0, 21)
    ref = foc.step_response(foc.fotf("1/(s^2 + 0.01s + 400)"), t, method="exact").outputs
    got = foc.step_response(G, t).outputs
    np.testing.assert_allclose(got, ref, rtol=0, atol=5e-5 * np.max(np.abs(ref)))
    with pytest.warns(foc.AccuracyWarning, match="Talbot"):
        foc.step_response(G, np.linspace(0.0, 200.0, 21))


@pytest.mark.parametrize("k", [0.5, 3.0])
def test_nyquist_count_of_factor_tf_matches_the_fotf_argument_principle(k: float) -> None:
    from focontrol.plot._freq import _nyquist_responses

    P = foc.fotf("exp(-s)/(s^2 + 2s + 1)")
    H = FactorTF(k, ((1.0, 1.0, 0.1, 1.0, 1.0),), P)  # exponent 1: an FOTF too
    G = k * foc.fotf("(s + 1)/(0.1s + 1)") * P
    rs = _nyquist_responses([H, G, binomial_factor(1.0, -0.5)], W, None, 1000)
    assert rs[0].count == rs[1].count == (0 if k < 1 else 2)
    assert rs[2].count is None  # an ImplicitTF has no count of its own
