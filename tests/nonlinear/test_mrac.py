"""FO MRAC (Book §11.2): frozen-coefficient thresholds, divergence, step-size convergence."""

from __future__ import annotations

import numpy as np
import pytest

from focontrol.nonlinear import (
    mit_feedforward,
    mit_fractional_model,
    mit_frozen_stability,
    mit_threshold,
    mrac_first_order,
)
from tests._eoc import observed_order


@pytest.mark.parametrize(
    ("alpha", "kmax"), [(1.0, 1.0), (0.9, 1.177), (0.75, 1.551), (0.5, 2.911), (0.25, 9.358)]
)
def test_threshold_values(alpha: float, kmax: float) -> None:
    assert mit_threshold(1.0, 1.0, alpha)[0] == pytest.approx(kmax, abs=6e-4)


def test_threshold_alpha_one_is_routh() -> None:
    for a1, a2 in ((1.0, 1.0), (2.0, 0.5), (0.3, 4.0)):
        assert mit_threshold(a1, a2)[0] == pytest.approx(a1 * a2, rel=1e-12)  # (11.37)


@pytest.mark.parametrize("alpha", [0.75, 0.5, 0.25])
def test_threshold_against_commensurate_roots(alpha: float) -> None:
    # independent check: s = lam^(1/q); s^alpha (s^2 + s + 1) + K stable iff |arg lam| > q pi/2
    q = 0.25
    m = round(alpha / q)
    n = round(1 / q)
    kmax = mit_threshold(1.0, 1.0, alpha)[0]

    def stable(k: float) -> bool:
        c = np.zeros(2 * n + m + 1)
        for deg in (2 * n + m, n + m, m):
            c[-1 - deg] += 1.0
        c[-1] += k
        lam = np.roots(c)
        return bool(np.all(np.abs(np.angle(lam)) > q * np.pi / 2))

    assert stable(0.99 * kmax) and not stable(1.01 * kmax)


def test_book_thresholds_corrected() -> None:
    # E11.5: gamma uc0^2 > a1 a2, uc0 > 3.162 at alpha = 1 (the book prints (uc0)^2 > 0.1)
    s = mit_frozen_stability(1.0, 1.0, 1.0, 0.1, 3.5)
    assert s.uc_max == pytest.approx(np.sqrt(10.0), rel=1e-12) and not s.stable
    assert mit_frozen_stability(1.0, 1.0, 1.0, 0.1, 1.0).stable
    # E11.10: alpha = 0.75 is unstable at uc0 = 5 (threshold 3.94), stable at 3.5
    s = mit_frozen_stability(1.0, 1.0, 1.0, 0.1, 5.0, 0.75)
    assert s.uc_max == pytest.approx(3.9386, abs=1e-4) and not s.stable
    assert mit_frozen_stability(1.0, 1.0, 1.0, 0.1, 3.5, 0.75).stable


@pytest.mark.parametrize(
    ("uc", "alpha", "diverges"),
    [(1.0, 1.0, False), (3.5, 1.0, True), (3.5, 0.75, False), (5.0, 0.75, True)],
)
def test_simulation_agrees_with_frozen_analysis(uc: float, alpha: float, diverges: bool) -> None:
    r = mit_feedforward(uc, alpha, t_final=200.0, h=0.05)
    assert r.diverged is diverges
    assert np.all(np.isfinite(r.y)) and np.all(np.isfinite(r.theta))
    if not diverges:
        assert r.success and r.theta[0, -1] == pytest.approx(1.0, abs=0.02)


def test_divergence_stops_with_success_false() -> None:
    r = mit_feedforward(5.0, 0.75, t_final=200.0, h=0.05, divergence_limit=1e3)
    assert not r.success and r.diverged and "diverged" in r.message
    assert r.t[-1] < 200.0 and np.max(np.abs(r.theta)) <= 1e3


@pytest.mark.parametrize("alpha", [0.75, 1.0])
def test_feedforward_converges_second_order(alpha: float) -> None:
    ref = mit_feedforward(1.0, alpha, t_final=5.0, h=0.0025).theta[0, -1]
    hs = [0.04, 0.02, 0.01]
    errs = [abs(mit_feedforward(1.0, alpha, t_final=5.0, h=h).theta[0, -1] - ref) for h in hs]
    assert observed_order(hs, errs) == pytest.approx(2.0, abs=0.25)


def test_first_order_mrac_converges_second_order() -> None:
    ref = mrac_first_order(alpha=1.25, period=None, t_final=4.0, h=0.0025).theta[:, -1]
    hs = [0.04, 0.02, 0.01]
    errs = [
        float(
            np.max(
                np.abs(
                    mrac_first_order(alpha=1.25, period=None, t_final=4.0, h=h).theta[:, -1] - ref
                )
            )
        )
        for h in hs
    ]
    assert observed_order(hs, errs) == pytest.approx(2.0, abs=0.25)


def test_first_order_mrac_book_case() -> None:
    # Fig. 11.8: a = 1, b = 0.5, am = bm = 2, gamma = 3; ideal theta = (4, 2) by (11.27)
    r1 = mrac_first_order(alpha=1.0, t_final=200.0, h=0.05)
    r2 = mrac_first_order(alpha=1.25, t_final=200.0, h=0.05)
    for r in (r1, r2):
        assert r.success and not r.diverged
        assert r.theta[:, -1] == pytest.approx([4.0, 2.0], abs=0.6)
    # the higher order adapts faster: theta_1 first reaches 3 earlier
    first = [r.t[np.argmax(r.theta[0] > 3.0)] for r in (r1, r2)]
    assert first[1] < first[0]


def test_fractional_reference_model_transient() -> None:
    # Fig. 11.12: (gamma, alpha) = (15, 0.25) has a much smaller transient than (0.2, 1)
    r1 = mit_fractional_model(0.2, 1.0, h=0.04)
    r2 = mit_fractional_model(15.0, 0.25, h=0.04)
    rms = [float(np.sqrt(np.mean(r.e**2))) for r in (r1, r2)]
    assert r1.success and r2.success
    assert rms[1] < 0.3 * rms[0]


def test_bad_input() -> None:
    with pytest.raises(ValueError, match="alpha"):
        mit_threshold(1.0, 1.0, 1.5)
    with pytest.raises(ValueError, match="a1"):
        mit_threshold(-1.0, 1.0)
    with pytest.raises(ValueError, match="gamma"):
        mit_feedforward(1.0, gamma=0.0)
    with pytest.raises(ValueError, match="period"):
        mrac_first_order(period=-1.0)
    with pytest.raises(ValueError, match="model_order"):
        mit_fractional_model(1.0, 0.5, model_order=1.5)
    with pytest.raises(ValueError, match="h"):
        mit_feedforward(1.0, h=0.0)
