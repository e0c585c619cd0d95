"""F-MIGO optimization and the FOPDT rule (Book Chapter 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.design import fmigo_rule, fopi, ms_circle, tune_fmigo

# Book Table 5.1 (alpha = 1, MIGO), processes identified in docs/errata.md
# E4.18; the column printed "K_i" is T_i = Kp/Ki. (plant, ms, Kp, Ti, omega_o,
# Kp tolerance) -- Kp loosely where the optimum is flat (spec M5.4).
TABLE_5_1 = [
    pytest.param("1/(s+1)^3", 1.4, 0.633, 1.945, 0.737, 0.01, id="G1"),
    pytest.param(
        "1/((s+1)*(0.2s+1)*(0.04s+1)*(0.008s+1))", 1.4, 1.930, 0.744, 3.378, 0.01, id="G2"
    ),
    pytest.param("exp(-15s)/(s+1)^3", 1.4, 0.156, 5.862, 0.096, 0.06, id="G3"),
    pytest.param("(1-2s)/(s+1)^3", 1.4, 0.177, 1.758, 0.385, 0.02, id="G5"),
    pytest.param("9/((s+1)*(s^2+2s+9))", 1.4, 0.313, 0.373, 1.985, 0.01, id="G6"),
    pytest.param("1/(s+1)^3", 1.6, 0.861, 1.868, 0.787, 0.01, id="G1-Ms1.6"),
    pytest.param("1/(s+1)^3", 1.8, 1.053, 1.816, 0.827, 0.01, id="G1-Ms1.8"),
    pytest.param("1/(s+1)^3", 2.0, 1.218, 1.779, 0.860, 0.01, id="G1-Ms2.0"),
    # Table 5.4 alpha = 1 (pure delay) and Table 5.5 alpha = 1 with the
    # corrected Kp = 0.282 (docs/errata.md E4.21)
    pytest.param("exp(-1s)", 1.4, 0.157, 0.157 / 0.472, 1.73, 0.01, id="delay"),
    pytest.param("exp(-1s)/s", 1.4, 0.282, 0.282 / 0.042, 0.544, 0.01, id="int-delay"),
]


@pytest.mark.parametrize(("plant", "ms", "kp", "ti", "wo", "kp_tol"), TABLE_5_1)
def test_tune_fmigo_reproduces_migo_tables(
    plant: str, ms: float, kp: float, ti: float, wo: float, kp_tol: float
) -> None:
    r = tune_fmigo(plant, ms=ms, lam=1.0)
    assert r.success, r.message
    assert r.params["lam"] == 1.0
    # Ki = Kp/Ti to the book's 3-4 printed digits; Kp and omega_o more loosely
    assert r.params["Ki"] == pytest.approx(kp / ti, rel=5e-3)
    assert r.params["Kp"] == pytest.approx(kp, rel=kp_tol)
    assert r.achieved["omega_o"] == pytest.approx(wo, rel=0.015)
    assert r.achieved["ms"] == pytest.approx(ms, rel=1e-7)
    assert r.achieved["stable"]


def test_tune_fmigo_g4_book_gains_violate_the_bound() -> None:
    # Table 5.1 G4 = 1/(s(s+1)^2): the printed (0.167, 13.64) has Ms = 1.4075,
    # so the exact optimum has a smaller Ki (2.8 %); check both directly.
    g = foc.fotf("1/(s*(s+1)^2)")
    w = np.logspace(-4, 2, 200001)
    L_book = fopi(0.167, 0.167 / 13.64, 1.0)(1j * w) * g(1j * w)
    assert 1 / np.min(np.abs(1 + L_book)) == pytest.approx(1.4075, abs=5e-4)
    r = tune_fmigo(g, 1.4, 1.0)
    assert r.params["Kp"] == pytest.approx(0.167, rel=0.01)
    assert r.params["Ki"] == pytest.approx(0.167 / 13.64, rel=0.03)
    L = r.controller(1j * w) * g(1j * w)
    assert 1 / np.min(np.abs(1 + L)) == pytest.approx(1.4, abs=1e-6)


def _ki_brute_force(g: foc.FOTF, lam: float, ms: float, kps: np.ndarray, kis: np.ndarray) -> float:
    """Largest Ki (connected to Ki = 0) over the Kp grid, dense-grid check."""
    w = np.union1d(np.logspace(-3, 1.5, 3000), np.linspace(0.01, 60.0, 3000))
    G = g(1j * w)
    q = G * np.exp(-lam * np.log(1j * w))
    best = 0.0
    for kp in kps:
        d = np.min(np.abs(1 + kp * G[None, :] + kis[:, None] * q[None, :]), axis=1)
        bad = np.flatnonzero(d < 1 / ms)
        k = bad[0] if bad.size else kis.size
        if k > 0:
            best = max(best, float(kis[k - 1]))
    return best


@pytest.mark.parametrize(
    ("plant", "lam"),
    [
        pytest.param("exp(-1s)", 1.1, id="delay-1.1"),
        pytest.param("1/(s+1)^3", 0.8, id="G1-0.8"),
        pytest.param("exp(-1s)/s", 0.7, id="int-delay-0.7"),
    ],
)
def test_tune_fmigo_fractional_against_brute_force(plant: str, lam: float) -> None:
    g = foc.fotf(plant)
    r = tune_fmigo(g, 1.4, lam)
    assert r.success, r.message
    kp, ki = r.params["Kp"], r.params["Ki"]
    # re-measured Ms equals the bound, also by a dense grid
    w = np.union1d(np.logspace(-4, 2, 100001), np.linspace(0.01, 100.0, 20000))
    L = r.controller(1j * w) * g(1j * w)
    assert 1 / np.min(np.abs(1 + L)) == pytest.approx(1.4, abs=2e-6)
    # no grid point with a larger Ki meets the constraint
    kps = np.linspace(0.0, 1.5 * max(kp, 0.05), 31)
    kis = np.linspace(0.0, 1.2 * ki, 481)
    bf = _ki_brute_force(g, lam, 1.4, kps, kis)
    assert bf <= ki * (1 + 1e-6)
    assert bf >= ki * (1 - 0.01)


def test_tune_fmigo_scan_picks_lowest_ise() -> None:
    r = tune_fmigo("1/(s+1)^3", 1.4)
    assert r.success
    scan = {k: v for k, v in r.achieved.items() if k.startswith("ise_lam=")}
    assert len(scan) >= 10
    assert r.achieved["ise"] == pytest.approx(min(scan.values()), rel=1e-9)
    # type-0 plant: lam <= 0.5 leaves an error ~ t^-lam with infinite ISE
    low = [v for k, v in scan.items() if float(k.split("=")[1]) <= 0.5]
    assert all(math.isinf(v) for v in low)


def test_tune_fmigo_ise_matches_time_domain() -> None:
    # independent check of the Parseval ISE with the exact-order time simulation
    r = tune_fmigo("1/(s+1)^3", 1.4, 1.0)
    S = foc.feedback(1.0, r.controller * foc.fotf("1/(s+1)^3"))
    t = np.linspace(0.0, 80.0, 8001)
    e = foc.step_response(S, t, method="gl", order=3).outputs
    assert np.trapezoid(e**2, t) == pytest.approx(r.achieved["ise"], rel=1e-5)


def test_tune_fmigo_combined_circle_bounds_mt() -> None:
    r = tune_fmigo("1/(s+1)^3", 1.4, 1.0, mp=1.4)
    assert r.achieved["ms"] <= 1.4 + 1e-6
    assert r.achieved["mt"] <= 1.4 + 1e-6
    assert r.params["Ki"] <= tune_fmigo("1/(s+1)^3", 1.4, 1.0).params["Ki"]


def test_ms_circle_corrected_values() -> None:
    # docs/errata.md E4.8-9: corrected (5.6)-(5.7)
    assert ms_circle(1.4, 1.4) == pytest.approx((1.892857142857, 1.607142857143), rel=1e-12)
    assert ms_circle(1.4, 2.0) == pytest.approx((1.142857142857, 0.857142857143), rel=1e-12)
    assert ms_circle(1.4) == (1.0, 1 / 1.4)


# Book Table 5.3 F-MIGO rows: (L, T, lam, Kp, Ki); K = 1 (Book §5.4.2)
TABLE_5_3 = [
    pytest.param(1.0, 0.09, 1.1, 0.32, 0.53, id="G1"),
    pytest.param(16.23, 1.76, 1.1, 0.33, 0.032, id="G2"),
    pytest.param(1.42, 2.90, 0.9, 0.90, 0.51, id="G3"),
    pytest.param(0.59, 0.745, 0.9, 0.67, 1.16, id="G4"),
    pytest.param(0.1436, 2.65, 0.7, 5.76, 5.66, id="G5"),
    pytest.param(0.105, 1.11, 0.7, 3.43, 7.64, id="G6"),
]


@pytest.mark.parametrize(("L", "T", "lam", "kp", "ki"), TABLE_5_3)
def test_fmigo_rule_reproduces_table_5_3(
    L: float, T: float, lam: float, kp: float, ki: float
) -> None:
    r = fmigo_rule(1.0, L, T)
    tau = L / (L + T)
    assert r.achieved["tau"] == pytest.approx(tau, rel=1e-15)
    # FOMCON's order rule; the book used 0.9 at tau = 0.44 (documented choice)
    assert r.params["lam"] == (1.0 if abs(tau - 0.4419) < 1e-3 else lam)
    assert r.params["Kp"] == pytest.approx(kp, rel=0.015, abs=0.005)
    assert r.params["Ki"] == pytest.approx(ki, rel=0.023, abs=0.005)
    assert r.params["Ki"] == pytest.approx(
        r.params["Kp"] / (T * 0.8578 / (tau**2 - 3.402 * tau + 2.405)), rel=1e-14
    )
    assert r.success
    assert fmigo_rule(1.0, L, T, lam=lam).params["lam"] == lam


def test_fmigo_rule_scales_with_gain_and_flags_range() -> None:
    a, b = fmigo_rule(1.0, 1.0, 1.0), fmigo_rule(2.0, 1.0, 1.0)
    assert b.params["Kp"] == pytest.approx(a.params["Kp"] / 2, rel=1e-15)
    r = fmigo_rule(1.0, 1.0, 0.001)  # tau = 0.999 > 0.99
    assert not r.success
    assert "outside" in r.message


def test_tune_fmigo_rejects_plant() -> None:
    with pytest.raises(ValueError, match="stable"):
        tune_fmigo("1/(s-1)", 1.4, 1.0)
    with pytest.raises(ValueError, match="imaginary-axis"):
        tune_fmigo("1/(s^2+1)", 1.4, 1.0)
    with pytest.raises(TypeError, match="plant"):
        tune_fmigo([1, 2], 1.4, 1.0)


def test_tune_fmigo_rejects_ms() -> None:
    with pytest.raises(ValueError, match="ms must be > 1"):
        tune_fmigo("1/(s+1)^3", 1.0)


def test_tune_fmigo_rejects_lam() -> None:
    with pytest.raises(ValueError, match="lam"):
        tune_fmigo("1/(s+1)^3", 1.4, 2.0)


def test_ms_circle_rejects_mp() -> None:
    with pytest.raises(ValueError, match="mp must be in"):
        ms_circle(1.4, 3.0)


def test_fmigo_rule_rejects_L() -> None:
    with pytest.raises(ValueError, match="L must be > 0"):
        fmigo_rule(1.0, 0.0, 1.0)
    with pytest.raises(TypeError, match="K"):
        fmigo_rule("1", 1.0, 1.0)  # type: ignore[arg-type]
