"""FO lead-lag compensator (Book Ch. 8): closed forms, design, re-measurement, errata."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from focontrol.design import (
    FactorTF,
    follc,
    follc_alpha_min,
    follc_characteristics,
    follc_from_point,
    tune_follc,
)
from focontrol.design._factor_loop import measure_factor_loop
from focontrol.design._specs import measure_loop
from focontrol.lti import fotf

G_E1 = fotf("2/(s*(0.5s+1))")


def test_follc_is_the_power_of_the_rational_network() -> None:
    C = follc(3.0, 0.7, 0.2, 0.6)
    w = np.logspace(-2, 2, 9)
    ref = 3.0 * ((0.7j * w + 1) / (0.14j * w + 1)) ** 0.6
    np.testing.assert_allclose(C.frequency_response(w), ref, rtol=1e-14)
    # integer order: the rational lead network
    C1 = follc(2.0, 0.5, 0.1, 1.0)
    R = 2.0 * fotf("(0.5s+1)/(0.05s+1)")
    np.testing.assert_allclose(C1(1j * w), R(1j * w), rtol=1e-14)


def test_characteristics_use_the_corrected_mid_frequency() -> None:
    lam, x, a = 0.6404, 0.005, 0.5
    ch = follc_characteristics(lam, x, a)
    assert ch["w_m"] == pytest.approx(1 / (lam * math.sqrt(x)), rel=1e-15)
    Cp = follc(1.0, lam, x, a)
    v = complex(Cp(1j * ch["w_m"]))
    assert abs(v) == pytest.approx(x ** (-a / 2), rel=1e-13)  # (8.2)
    assert math.degrees(cmath.phase(v)) == pytest.approx(ch["phi_m"], abs=1e-11)  # (8.3)
    # w_m is where the phase is largest; the printed sqrt(x)/lam is not
    w = ch["w_m"] * np.array([0.9, 1.1])
    assert np.all(np.angle(Cp(1j * w)) < cmath.phase(v))
    assert math.degrees(cmath.phase(complex(Cp(1j * math.sqrt(x) / lam)))) < ch["phi_m"] - 20


def test_closed_form_reproduces_the_point_and_alpha_min_is_the_boundary() -> None:
    z = 2.0 + 1.5j
    am = follc_alpha_min(z)
    rho, d = abs(z), cmath.phase(z)
    assert rho * math.cos(d / am) ** am == pytest.approx(1.0, abs=1e-12)
    for a in (am * 1.01, 1.0, 1.7):
        x, lam = follc_from_point(z, 3.0, a)
        assert 0 < x < 1 and lam > 0
        assert complex(follc(1.0, lam, x, a)(3j)) == pytest.approx(z, rel=1e-12)
    with pytest.raises(ValueError, match="alpha_min"):
        follc_from_point(z, 3.0, am * 0.99)
    assert follc_alpha_min(0.5 + 0.1j) == math.inf  # a lead cannot lower the gain


def test_book_example_e1_with_the_printed_plant_data() -> None:
    # Book §8.3: |G(j10)| = -28.1188 dB, arg = -169.65 deg as printed (erratum E8.4)
    Gb = 10 ** (-28.1188 / 20) * cmath.exp(1j * math.radians(-169.65))
    z = cmath.exp(1j * math.radians(230.0)) / (10.0 * Gb)
    x, lam = follc_from_point(z, 10.0, 0.5)
    assert x == pytest.approx(0.0050, abs=5e-5)  # printed x = 0.0050
    assert lam == pytest.approx(0.6404, rel=2e-3)  # printed 0.6404 (rounded input data)


def test_book_example_e1_on_the_true_plant_remeasured() -> None:
    r = tune_follc(G_E1, 20.0, 10.0, 50.0, alpha=0.5)
    assert r.success, r.message
    assert r.params["x"] == pytest.approx(0.0102898, rel=1e-5)
    assert r.params["lam"] == pytest.approx(0.643703, rel=1e-5)
    a = r.achieved
    assert a["wcp"] == pytest.approx(10.0, rel=1e-9)
    assert a["pm"] == pytest.approx(50.0, abs=1e-7)
    assert a["Kss"] == pytest.approx(20.0, rel=1e-12)
    assert a["stable"]
    C = r.controller
    assert isinstance(C, FactorTF)
    L = C * G_E1
    assert abs(complex(L(10j))) == pytest.approx(1.0, rel=1e-10)


def test_integer_order_loop_measured_like_an_fotf() -> None:
    C = follc(10.0, 0.6404, 0.005, 1.0)
    R = 10.0 * fotf("(0.6404s+1)/(0.003202s+1)")
    a = measure_factor_loop(C * G_E1, 10.0)
    b = measure_loop(R * G_E1, wc=10.0)
    for k in ("pm", "wcp", "flatness", "ms", "mt"):
        assert a[k] == pytest.approx(b[k], rel=1e-8), k
    assert a["stable"] == b["stable"]


def test_free_alpha_minimizes_high_frequency_gain() -> None:
    r = tune_follc(G_E1, 20.0, 10.0, 50.0)
    assert r.success, r.message
    hf = r.achieved["hf_gain"]
    for a in (0.5, 1.0, 1.5):
        other = tune_follc(G_E1, 20.0, 10.0, 50.0, alpha=a)
        assert other.success
        assert hf <= other.achieved["hf_gain"] * (1 + 1e-9)
    flat = tune_follc(G_E1, 20.0, 10.0, 50.0, alpha="flat")
    assert flat.success and flat.params["x"] == pytest.approx(1e-4, rel=1e-8)
    assert flat.params["alpha"] == pytest.approx(flat.achieved["alpha_min"], rel=1e-2)


def test_lag_inverse_target_keeps_kss_and_meets_margin() -> None:
    # derived example (erratum E8.5): plant of E-1, wc = 1, pm = 50, k' = 10
    for a, lam in ((1.0, 72.8), (0.5, 706.0)):
        r = tune_follc(G_E1, 20.0, 1.0, 50.0, alpha=a)
        assert r.success, r.message
        assert r.params["alpha"] == -a
        assert r.params["lam"] == pytest.approx(lam, rel=2e-3)
        assert r.achieved["pm"] == pytest.approx(50.0, abs=1e-7)
        assert r.achieved["wcp"] == pytest.approx(1.0, rel=1e-9)
        assert r.achieved["Kss"] == pytest.approx(20.0, rel=1e-12)
    amin = tune_follc(G_E1, 20.0, 1.0, 50.0).achieved["alpha_min"]
    assert amin == pytest.approx(0.1493, abs=1e-4)


def test_literal_lag_variant() -> None:
    # needs k'|G| < 1: not here (17.9)
    r = tune_follc(G_E1, 20.0, 1.0, 50.0, lag="literal")
    assert not r.success and "k'|G(j wc)| < 1" in r.message
    # a case where it exists: crossover kept, K_ss changed by K_lag
    r = tune_follc(G_E1, 0.5, 1.0, 50.0, lag="literal", alpha=1.0)
    Gw = complex(G_E1(1j))
    assert r.params["k"] == pytest.approx(0.25 / (0.25 * abs(Gw)) ** 2, rel=1e-12)
    assert r.achieved["pm"] == pytest.approx(50.0, abs=1e-7)
    assert not r.success and "K_ss" in r.message
    # the inverse-target lag cannot raise the gain (|C'(j wc)| = 1/(k'|G|) > 1)
    ri = tune_follc(G_E1, 0.5, 1.0, 50.0, alpha=1.0)
    assert not ri.success and "no lead of any order" in ri.message


def test_infeasible_phase_margin_for_the_order() -> None:
    r = tune_follc(G_E1, 20.0, 10.0, 50.0, alpha=0.3)
    assert not r.success
    assert "alpha_min = 0.471" in r.message
    r = tune_follc(G_E1, 20.0, 10.0, 175.0, alpha_max=1.0)
    assert not r.success and "alpha_max" in r.message


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"k": 0.0}, "non-zero"),
        ({"lam": -1.0}, "lam"),
        ({"x": 1.5}, "x"),
        ({"alpha": 0.0}, "non-zero"),
    ],
)
def test_follc_bad_input(kw: dict[str, float], match: str) -> None:
    args = {"k": 1.0, "lam": 1.0, "x": 0.1, "alpha": 0.5} | kw
    with pytest.raises(ValueError, match=match):
        follc(**args)


def test_tune_follc_bad_input() -> None:
    with pytest.raises(ValueError, match="wc"):
        tune_follc(G_E1, 20.0, -1.0, 50.0)
    with pytest.raises(ValueError, match="pm"):
        tune_follc(G_E1, 20.0, 10.0, 190.0)
    with pytest.raises(ValueError, match="Kss must have the sign"):
        tune_follc(G_E1, -20.0, 10.0, 50.0)
    with pytest.raises(ValueError, match="lag"):
        tune_follc(G_E1, 20.0, 10.0, 50.0, lag="book")
    with pytest.raises(ValueError, match="alpha"):
        tune_follc(G_E1, 20.0, 10.0, 50.0, alpha="smallest")
    with pytest.raises(TypeError):
        FactorTF(1.0, ((1.0, 2.0),))
