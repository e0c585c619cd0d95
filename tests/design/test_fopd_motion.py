"""PD^mu tuning for motion systems (Book Chapter 6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.design import fopd, tune_fopd_motion

# Book §6.3-§6.4 recomputed (exact intersection; the book's values are rounded
# or read graphically): (tau, wc, pm, mu, Kd, Kp)
BOOK = [
    pytest.param(0.05, 60.0, 70.0, 0.8593, 0.05340, 84.56, id="simulation-6.4"),
    pytest.param(0.4, 10.0, 70.0, 0.8350, 0.3686, 14.02, id="experiment-6.5"),
]


def _phase(L: foc.FOTF, w: np.ndarray) -> np.ndarray:
    return np.unwrap(np.angle(L(1j * w)))


@pytest.mark.parametrize(("tau", "wc", "pm", "mu", "kd", "kp"), BOOK)
def test_tune_fopd_motion_book_cases(
    tau: float, wc: float, pm: float, mu: float, kd: float, kp: float
) -> None:
    r = tune_fopd_motion(1.0, tau, wc, pm)
    assert r.success, r.message
    assert r.params["mu"] == pytest.approx(mu, abs=1e-4)
    assert r.params["Kd"] == pytest.approx(kd, rel=2e-4)
    assert r.params["Kp"] == pytest.approx(kp, rel=2e-4)
    assert r.params["form"] == "series"
    assert fopd(**r.params).isclose(r.controller)


@pytest.mark.parametrize(
    ("tau", "wc", "pm"),
    [(0.05, 60.0, 70.0), (0.4, 10.0, 70.0), (0.1, 20.0, 65.0), (0.3, 10.0, 80.0)],
)
def test_tune_fopd_motion_specs_by_dense_grid(tau: float, wc: float, pm: float) -> None:
    r = tune_fopd_motion(2.5, tau, wc, pm)
    g = foc.fotf(f"2.5/(s*({tau}s+1))")
    L = r.controller * g
    # crossover, phase margin and flatness from a dense grid, independent of
    # the root finder and of the analysis module
    w = wc * np.logspace(-0.01, 0.01, 20001)
    mag = np.abs(L(1j * w))
    i = int(np.argmin(np.abs(mag - 1)))
    assert w[i] == pytest.approx(wc, rel=2e-6)
    ph = _phase(L, w)
    assert math.degrees(ph[10000]) + 180 == pytest.approx(pm, abs=1e-9)
    slope = np.gradient(ph, np.log(w))
    assert abs(slope[10000]) < 1e-6
    # and with the analysis module
    assert r.achieved["pm"] == pytest.approx(pm, abs=1e-9)
    assert r.achieved["wcp"] == pytest.approx(wc, rel=1e-12)
    assert abs(r.achieved["flatness"]) < 1e-10
    # the PD^mu flat phase is the iso-damping property: +-20 % gain moves
    # the phase margin by much less than for a P controller
    pms = [foc.margin(k * L)[1] for k in (0.8, 1.2)]
    assert max(abs(p - pm) for p in pms) < 1.5


def test_tune_fopd_motion_integer_pd_cannot_flatten_generic_margin() -> None:
    # §6.2.1: with mu = 1 the flat-phase condition fixes Kd = 1/(tau wc^2)
    # and hence the margin; the FO design needs mu < 1 for 70 deg
    r = tune_fopd_motion(1.0, 0.05, 60.0, 70.0)
    assert r.params["mu"] < 1.0


def test_tune_fopd_motion_iso_damping_step() -> None:
    # overshoot of the unit step nearly constant under +-20 % gain (Fig. 6.4)
    r = tune_fopd_motion(1.0, 0.05, 60.0, 70.0)
    g = foc.fotf("1/(s*(0.05s+1))")
    t = np.linspace(0.0, 1.5, 3001)

    def spread(c: foc.FOTF) -> float:
        over = []
        for k in (0.8, 1.0, 1.2):
            y = foc.step_response(foc.feedback(k * c * g), t, method="gl", order=2).outputs
            over.append(float(np.max(y)) - 1.0)
        return max(over) - min(over)

    # the ITAE P controller K = 1/(2 tau) = 10 (Fig. 6.3) for comparison
    sp_pd, sp_p = spread(r.controller), spread(foc.fotf("10"))
    assert sp_pd < 0.011
    assert sp_p > 0.05
    assert sp_pd < 0.25 * sp_p


@pytest.mark.parametrize(
    ("tau", "wc", "pm", "word"),
    [
        pytest.param(1.0, 1.0, 70.0, "flat", id="slope-unreachable"),
        pytest.param(0.05, 60.0, 5.0, "lead", id="needs-lag"),
        pytest.param(0.05, 60.0, 179.0, "lead", id="needs-too-much-lead"),
    ],
)
def test_tune_fopd_motion_infeasible_specs(tau: float, wc: float, pm: float, word: str) -> None:
    r = tune_fopd_motion(1.0, tau, wc, pm)
    assert not r.success
    assert word in r.message
    assert math.isnan(r.params["mu"])


def test_tune_fopd_motion_rejects_pm() -> None:
    with pytest.raises(ValueError, match="pm"):
        tune_fopd_motion(1.0, 0.05, 60.0, 180.0)


def test_tune_fopd_motion_rejects_tau() -> None:
    with pytest.raises(ValueError, match="tau must be > 0"):
        tune_fopd_motion(1.0, 0.0, 60.0, 70.0)
    with pytest.raises(TypeError, match="wc"):
        tune_fopd_motion(1.0, 0.05, "60", 70.0)  # type: ignore[arg-type]
