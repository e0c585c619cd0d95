"""FPI/PID canal designs and Smith-predictor FO designs (Book Chapter 16)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.design import fopi, smith_predictor, tune_fopi_margins, tune_smith_predictor

CANAL = "0.6*exp(-2.6s)/((1+10s)*(1+s))"  # lab canal, Book §16.3
IMCP = "1.11*exp(-550s)/((1+1250s)*(1+50s))"  # main canal pool, Book §16.8
IMCP_RATIONAL = "1.11/((1+1250s)*(1+50s))"


def _gm_dense(L: foc.FOTF) -> float:
    """Smallest gain margin > 1 from a dense grid (independent check)."""
    w = np.logspace(-3, 2, 400001)
    v = L(1j * w)
    ph = np.unwrap(np.angle(v))
    k = np.floor((ph - np.pi) / (2 * np.pi))
    idx = np.flatnonzero(k[1:] != k[:-1])
    gms = 1 / np.abs(v[idx])
    return float(np.min(gms[gms > 1]))


def test_tune_fopi_margins_canal_fpi() -> None:
    # Book §16.4-§16.5, recomputed: lam* = 0.373, GM 3.108 at 0.536 rad/s
    r = tune_fopi_margins(CANAL, 0.2, 60.0)
    assert r.success, r.message
    assert r.params["lam"] == pytest.approx(0.373, abs=0.01)
    assert r.achieved["gm"] == pytest.approx(3.108, abs=0.005)
    assert r.achieved["wcg"] == pytest.approx(0.536, abs=0.005)
    assert r.achieved["pm"] == pytest.approx(60.0, abs=1e-9)
    assert r.achieved["wcp"] == pytest.approx(0.2, rel=1e-12)
    assert r.achieved["gm"] == pytest.approx(_gm_dense(r.controller * foc.fotf(CANAL)), rel=1e-4)


@pytest.mark.parametrize(
    ("lam", "gm"),
    [
        pytest.param(0.05, 1.864, marks=pytest.mark.slow),
        (0.2, 2.560),
        (0.3, 3.005),
        (0.35, 3.100),
        (0.4, 3.096),
        (0.5, 2.939),
        (0.7, 2.607),
        (1.0, 2.402),
    ],
)
def test_tune_fopi_margins_gm_curve_fig_16_9(lam: float, gm: float) -> None:
    r = tune_fopi_margins(CANAL, 0.2, 60.0, lam=lam)
    assert r.achieved["gm"] == pytest.approx(gm, abs=1.5e-3)


def test_tune_fopi_margins_closed_form_gains() -> None:
    # (16.12) at the book's lam = 0.37 and the PI (lam = 1)
    r = tune_fopi_margins(CANAL, 0.2, 60.0, lam=0.37)
    assert r.params["Kp"] == pytest.approx(3.20924, rel=1e-5)
    assert r.params["Ki"] == pytest.approx(1.99450, rel=1e-5)
    r1 = tune_fopi_margins(CANAL, 0.2, 60.0, lam=1.0)
    assert r1.params["Kp"] == pytest.approx(3.66304, rel=1e-5)
    assert r1.params["Ki"] == pytest.approx(0.202638, rel=1e-5)
    assert r1.achieved["wcg"] == pytest.approx(0.4705, abs=5e-4)
    # the GM improvement of the FPI over the PI: 29 %
    assert r.achieved["gm"] / r1.achieved["gm"] == pytest.approx(1.294, abs=2e-3)
    # noise attenuation at pi/T = 31.4 rad/s (without F(s)) of the printed
    # 2(1 + 1.6 s)/s^0.37: -55.36 dB
    L = foc.fotf("(3.2s + 2)/s^0.37") * foc.fotf(CANAL)
    assert 20 * math.log10(abs(complex(L(31.4j)))) == pytest.approx(-55.36, abs=0.02)


def test_tune_fopi_margins_pid_16_5() -> None:
    r = tune_fopi_margins(CANAL, 0.2, 60.0, structure="pid")
    assert r.success, r.message
    assert r.params["Kp"] == pytest.approx(3.66304, rel=1e-5)
    assert r.params["Ki"] == pytest.approx(0.366, abs=2e-3)
    assert r.params["Kd"] == pytest.approx(4.084, abs=0.01)
    assert r.achieved["gm"] == pytest.approx(3.058, abs=2e-3)
    assert r.achieved["wcg"] == pytest.approx(0.640, abs=2e-3)
    assert r.params["Ki"] - 0.04 * r.params["Kd"] == pytest.approx(0.202638, rel=1e-5)


def test_tune_fopi_margins_standard_loop_pi_fails_for_imcp() -> None:
    # (16.44)-(16.45): Kp = 2.277, Ki = -9.565e-4 < 0, unstable
    r = tune_fopi_margins(IMCP, 0.0019, 60.0, lam=1.0)
    assert r.params["Kp"] == pytest.approx(2.277031, rel=1e-5)
    assert r.params["Ki"] == pytest.approx(-9.5654e-4, rel=1e-4)
    assert not r.success
    assert "integral gain" in r.message


def _stable_with_delay(C: foc.FOTF, tau: float) -> bool:
    plant = foc.fotf(IMCP_RATIONAL) * foc.FOTF(1.0, None, 1.0, None, delay=tau)
    return foc.stability(smith_predictor(C, IMCP, plant)).stable


@pytest.mark.parametrize(
    ("structure", "lam", "eta", "kp", "ki", "lam_ref"),
    [
        pytest.param("pi", None, 0.0, 2.261167, 0.0048485, 1.0, id="SP-PI"),
        pytest.param("fi", None, 0.0, 0.0, 0.199378, 0.451330, id="SP-FI"),
        pytest.param("fpi", 0.2, 0.0, -3.707693, 1.893534, 0.2, id="SP-FPI"),
        pytest.param("fi", None, 7e-5, 0.0, 0.199378, 0.451330, id="SP-FI-M"),
    ],
)
def test_tune_smith_predictor_imcp(
    structure: str, lam: float | None, eta: float, kp: float, ki: float, lam_ref: float
) -> None:
    r = tune_smith_predictor(IMCP, 0.0025, 60.0, structure=structure, lam=lam, eta=eta)
    assert r.success, r.message
    assert r.params["Kp"] == pytest.approx(kp, rel=1e-5, abs=1e-12)
    assert r.params["Ki"] == pytest.approx(ki, rel=1e-5)
    assert r.params["lam"] == pytest.approx(lam_ref, rel=1e-5)
    tau_hat = r.achieved["delay_limit"]
    # independent: the mismatched predictor loop is stable just below tau_hat
    # and unstable just above (argument principle on the exact quasi-polynomial)
    assert _stable_with_delay(r.controller, 0.995 * tau_hat)
    assert not _stable_with_delay(r.controller, 1.005 * tau_hat)


@pytest.mark.parametrize(
    ("lam", "tau_hat"), [(0.15, 1536.7), (0.2, 1520.0), (0.3, 1487.2), (0.5, 1421.8), (1.0, 1235.8)]
)
def test_tune_smith_predictor_delay_limit_curve(lam: float, tau_hat: float) -> None:
    # Book §16.9, recomputed: tau_hat(lam) of the SP-FPI (Fig. 16.34)
    r = tune_smith_predictor(IMCP, 0.0025, 60.0, structure="fpi", lam=lam)
    assert r.achieved["delay_limit"] == pytest.approx(tau_hat, abs=0.15)


def test_tune_smith_predictor_rounded_book_gains() -> None:
    # tau_hat of the printed (rounded) SP-FI-M and SP-FPI-M controllers:
    # 1411.1 s and 1449.8 s (book 1408 and 1450)
    from focontrol.design.fopi_margins import _delay_limit

    g0p = foc.fotf(IMCP_RATIONAL)
    assert _delay_limit(fopi(0.0, 0.2, 0.45, eta=7e-5), g0p, 550.0, 0.0025) == pytest.approx(
        1411.1, abs=0.1
    )
    assert _delay_limit(fopi(-3.71, 1.89, 0.2, eta=1.52e-4), g0p, 550.0, 0.0025) == pytest.approx(
        1449.8, abs=0.1
    )


def test_tune_smith_predictor_step_metrics_sp_pi() -> None:
    # overshoot 15.16 %, settling 2617 s (delay included), u_max 2.464
    r = tune_smith_predictor(IMCP, 0.0025, 60.0, structure="pi", tfinal=8000.0)
    assert r.achieved["overshoot"] == pytest.approx(15.16, abs=0.5)
    assert r.achieved["settling_time"] == pytest.approx(2617.0, rel=0.01)
    assert r.achieved["u_max"] == pytest.approx(2.464, abs=0.02)


def test_tune_smith_predictor_order_scan_prefers_small_lam() -> None:
    # tau_hat decreases with lam, so without a settling constraint the scan
    # takes the smallest order
    r = tune_smith_predictor(IMCP, 0.0025, 60.0, structure="fpi", lam_range=(0.15, 0.6))
    assert r.params["lam"] == pytest.approx(0.15, abs=1e-9)


def test_smith_predictor_nominal_closed_loop() -> None:
    C = fopi(2.261167, 0.0048485)
    M = smith_predictor(C, IMCP)
    g0p = foc.fotf(IMCP_RATIONAL)
    for w in (1e-4, 2.5e-3, 1e-2):
        ref = complex((C * g0p / (1 + C * g0p))(1j * w)) * np.exp(-550j * w)
        assert complex(M(1j * w)) == pytest.approx(ref, rel=1e-12)


def test_tune_fopi_margins_rejects_structure() -> None:
    with pytest.raises(ValueError, match="structure"):
        tune_fopi_margins(CANAL, 0.2, 60.0, structure="pd")


def test_tune_fopi_margins_rejects_pm() -> None:
    with pytest.raises(ValueError, match="pm"):
        tune_fopi_margins(CANAL, 0.2, 0.0)
    with pytest.raises(ValueError, match="lam_range"):
        tune_fopi_margins(CANAL, 0.2, 60.0, lam_range=(0.8, 0.2))


def test_tune_smith_predictor_rejects_plant() -> None:
    with pytest.raises(ValueError, match="loop delays"):
        tune_smith_predictor(foc.fotf("1/(s+exp(-1s))"), 0.1, 60.0)


def test_tune_smith_predictor_infeasible_fi_specs() -> None:
    # a margin the FO integrator cannot give: arg X outside (0, pi]
    r = tune_smith_predictor("exp(-1s)/(s+1)", 1.0, 170.0, structure="fi")
    assert not r.success
    assert "FO integrator cannot meet" in r.message


def test_tune_smith_predictor_rejects_structure() -> None:
    with pytest.raises(ValueError, match="structure"):
        tune_smith_predictor(IMCP, 0.0025, 60.0, structure="pid")
    with pytest.raises(ValueError, match="eta"):
        tune_smith_predictor(IMCP, 0.0025, 60.0, eta=-1.0)


def test_tune_smith_predictor_step_metrics_do_not_depend_on_tfinal() -> None:
    # issue 10 item 22: the fixed 4001-point first-order simulation read
    # 15.07 / 14.94 / 14.72 % at tfinal = 8000 / 20000 / 40000 (exact 15.161 %,
    # u_max 2.4638); the default (accurate) response does not drift
    vals = [
        tune_smith_predictor(IMCP, 0.0025, 60.0, structure="pi", tfinal=tf).achieved
        for tf in (8000.0, 40000.0)
    ]
    for a in vals:
        assert a["overshoot"] == pytest.approx(15.161, abs=0.01)
        assert a["u_max"] == pytest.approx(2.4638, abs=1e-3)
    assert vals[0]["settling_time"] == pytest.approx(vals[1]["settling_time"], rel=1e-3)
