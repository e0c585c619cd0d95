"""Relay auto-tuning of PI^lambda D^mu (Book Ch. 9): design equations, standard form, guards."""

from __future__ import annotations

import math

import numpy as np
import pytest

from focontrol.design import (
    autotune_fopid,
    fopid_lead_lag,
    fopid_standard,
    lead_lag_standard_form,
)
from focontrol.design.autotune import design_from_relay
from focontrol.lti import fotf

G1 = fotf("1.4*exp(-0.05s)/(s*(0.7s+1))")  # Book (17.1)


def test_standard_form_needs_the_corrected_kp() -> None:
    p = {"k": 1.7, "lam1": 0.43, "lam": 0.85, "lam2": 4.0, "x": 0.01, "mu": 0.8}
    C = fopid_lead_lag(**p)
    std = lead_lag_standard_form(**p)
    assert std["Kp"] == pytest.approx(1.7 * 0.43**0.85)  # k' lam1^(+lam), erratum E8.8
    Cs = fopid_standard(**std)
    s = np.array([0.3j, 1 + 2j, 10j, 0.01 + 50j])
    np.testing.assert_allclose(Cs(s), C(s), rtol=1e-13)
    printed = fopid_standard(**(std | {"Kp": 1.7 * 0.43**-0.85}))
    assert abs(complex(printed(1j)) / complex(C(1j))) == pytest.approx(0.43**-1.7)


def test_lag_part_cancels_the_slope_and_zero_is_optimal() -> None:
    # (9.9) with lam1 = 1/w: psi' = lam lam1/(1 + (lam1 w)^2) = -v, and that lam1
    # maximizes the slope for a given lam (the corrected (9.10))
    w, v = 2.0, -0.3
    r = design_from_relay(None, w, 0.3, -150.0, v, w, 60.0)
    lam, lam1 = r.params["lam"], r.params["lam1"]
    assert lam1 == pytest.approx(1 / w) and lam == pytest.approx(-2 * v * w)
    C = fopid_lead_lag(1.0, lam1, lam, 1.0, 0.5, 0.0)
    h = 1e-6
    ph = [np.angle(complex(C(1j * (w + e * h)))) for e in (-1, 1)]
    assert (ph[1] - ph[0]) / (2 * h) == pytest.approx(-v, rel=1e-6)
    slope = [lam * l1 / (1 + (l1 * w) ** 2) for l1 in (0.9 / w, 1 / w, 1.1 / w)]
    assert slope[1] > max(slope[0], slope[2])


def test_book_section_17_3_numbers_from_the_printed_relay_data() -> None:
    # Book §17.3: w_u = 2 pi/2.7571, |G| = -12.2239 dB, arg G = -149.6328 deg; the
    # book's lam = 0.8468 (not (9.12), erratum E17.5) and lam1 = 1/2.3
    wu = 2 * math.pi / 2.7571
    g = 10 ** (-12.2239 / 20)
    r = design_from_relay(
        G1, wu, g, -149.6328, -0.2568, 2.3, 60.0, zero_at="wc", lam=0.8468, mu=0.8160
    )
    p = r.params
    assert p["lam1"] == pytest.approx(0.4348, abs=1e-4)
    assert p["lam2"] == pytest.approx(4.0350, abs=2e-4)  # printed (17.4)
    assert p["x"] * p["lam2"] == pytest.approx(0.0039, abs=5e-5)
    C = r.controller
    c = complex(C(1j * wu))
    assert 20 * math.log10(abs(c)) == pytest.approx(12.2239, abs=0.01)  # (17.5)
    assert math.degrees(math.atan2(c.imag, c.real)) == pytest.approx(29.6315, abs=0.01)
    assert r.achieved["pm_relay"] == pytest.approx(60.0, abs=1e-9)
    # on the model (17.1) (not the experiment's plant, erratum E17.9): PM 54.4, wc 2.83
    assert r.achieved["pm"] == pytest.approx(54.41, abs=0.05)
    assert r.achieved["wcp"] == pytest.approx(2.827, abs=0.005)
    assert r.achieved["gain_error_db"] == pytest.approx(-2.496, abs=0.01)
    assert not r.success


def test_full_procedure_on_the_servo_model_remeasured() -> None:
    r = autotune_fopid(G1, 2.3, 60.0, d=6.0, delays=(0.1, 0.04))
    assert r.success, r.message
    a = r.achieved
    assert abs(a["wu"] - 2.3) <= 2.3e-3
    assert a["pm_relay"] == pytest.approx(60.0, abs=1e-9)
    assert a["stable"]
    assert abs(a["pm"] - 60.0) < 3.0 and abs(a["wcp"] - 2.3) < 0.02
    # the relay estimate and the true response at w_u
    Gt = complex(G1(1j * a["wu"]))
    assert a["gain_error_db"] == pytest.approx(20 * math.log10(a["relay_gain"] / abs(Gt)))
    assert abs(a["gain_error_db"]) < 0.2 and abs(a["phase_error_deg"]) < 4.0
    assert 0 < r.params["x"] < 1 and r.params["lam2"] > 0


def test_guards() -> None:
    r = design_from_relay(None, 1.0, 0.5, -150.0, 0.1, 1.0, 60.0)
    assert not r.success and "not negative" in r.message
    r = design_from_relay(None, 1.0, 0.5, -150.0, -1.5, 1.0, 60.0)
    assert not r.success and "lambda = 3 > 2" in r.message
    # the literal mu-scan stops at mu = 0.05 with a wrapped angle; the guard does not
    wu = 2 * math.pi / 2.7571
    r = design_from_relay(
        None,
        wu,
        10 ** (-12.2239 / 20),
        -149.6328,
        -0.2568,
        2.3,
        60.0,
        zero_at="wc",
        lam=0.8468,
        mu=0.05,
    )
    assert not r.success and "alpha_min" in r.message


def test_autotune_bad_input() -> None:
    with pytest.raises(ValueError, match="zero_at"):
        autotune_fopid(G1, 2.3, 60.0, zero_at="w")
    with pytest.raises(ValueError, match="pm"):
        autotune_fopid(G1, 2.3, 200.0)
    with pytest.raises(ValueError, match="mu"):
        fopid_lead_lag(1.0, 1.0, 0.5, 1.0, 0.1, 3.0)
