"""Optimal PID / PI^lambda D^mu design by simulation (Book §13.4)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import scipy.optimize as sopt

import focontrol as foc
from focontrol.design import OptimizationProgress, fopid, tune_optimal
from focontrol.design._specs import ise_setpoint
from focontrol.design.optimal import _grid, _Objective

G5 = "1/(s+1)^5"  # Book Example 21


@pytest.fixture(scope="module")
def ise_result() -> foc.TuningResult:
    return tune_optimal(G5, "pid", "ise", tfinal=40.0, dt=0.04, maxfev=400)


def test_tune_optimal_ise_matches_parseval_optimum(ise_result: foc.TuningResult) -> None:
    g = foc.fotf(G5)
    # independent reference: minimize the exact ISE (Parseval on the exact
    # frequency response) with scipy
    res = sopt.minimize(
        lambda x: ise_setpoint(fopid(*x) * g, 0.8),
        [1.5, 0.7, 4.6],
        method="Nelder-Mead",
        options={"xatol": 1e-8, "fatol": 1e-12},
    )
    r = ise_result
    assert r.success, r.message
    got = np.array([r.params["Kp"], r.params["Ki"], r.params["Kd"]])
    assert got == pytest.approx(res.x, rel=2e-3)
    assert r.achieved["ise"] == pytest.approx(res.fun, rel=1e-3)
    # the book's G_c = 1.5644 + 0.6751/s + 4.6666 s is close (and slightly worse)
    assert got == pytest.approx([1.5644, 0.6751, 4.6666], rel=0.03)
    assert ise_setpoint(fopid(1.5644, 0.6751, 4.6666) * g, 0.8) >= res.fun


def test_tune_optimal_perturbing_the_optimum_does_not_lower_cost(
    ise_result: foc.TuningResult,
) -> None:
    g = foc.fotf(G5)
    obj = _Objective(g, "pid", "ise", _grid(g, 40.0, 0.04), False, None)
    x = np.array([ise_result.params[k] for k in ("Kp", "Ki", "Kd")])
    j0 = obj.cost(x)
    assert j0 == pytest.approx(ise_result.achieved["ise"], rel=1e-12)
    for i in range(3):
        for d in (-0.01, 0.01):
            xp = x.copy()
            xp[i] *= 1 + d
            assert obj.cost(xp) >= j0 * (1 - 1e-7)


def test_objective_disturbance_integral_error_is_one_over_ki() -> None:
    # unit load step at the plant input with integral action: int y dt = 1/Ki
    g = foc.fotf("1/(s+1)^2")
    t = _grid(g, 80.0, 0.02)
    obj = _Objective(g, "pi", "iae", t, True, None)
    e = obj.error({"Kp": 1.0, "Ki": 0.4, "Kd": 0.0, "lam": 1.0, "mu": 1.0})
    assert -np.trapezoid(e, t) == pytest.approx(1 / 0.4, rel=1e-4)


def test_objective_saturated_converges_to_linear_with_wide_limits() -> None:
    g = foc.fotf(G5)
    p = np.array([1.2, 0.4, 1.5, 0.9, 0.8])
    diffs = []
    for h in (0.04, 0.02, 0.01):
        t = _grid(g, 30.0, h)
        lin = _Objective(g, "fopid", "itae", t, False, None).cost(p)
        sat = _Objective(g, "fopid", "itae", t, False, (-1e9, 1e9)).cost(p)
        diffs.append(abs(sat - lin))
    # the saturated path is first order in h (GL controller, ZOH plant)
    assert diffs[0] / diffs[1] == pytest.approx(2.0, abs=0.3)
    assert diffs[1] / diffs[2] == pytest.approx(2.0, abs=0.3)
    assert diffs[2] < 0.02 * lin


def test_objective_saturation_limits_the_control() -> None:
    g = foc.fotf(G5)
    t = _grid(g, 30.0, 0.01)
    x = np.array([1.3506, 0.26454, 1.8669])
    j_sat = _Objective(g, "pid", "ft-itae", t, False, (-3.0, 3.0)).cost(x)
    j_lin = _Objective(g, "pid", "ft-itae", t, False, None).cost(x)
    # docs/errata.md E13.28: Table 13.1's tf = 30 row is a saturated design
    # (ITAE 9.98 printed, ~10.1 here; unconstrained the same gains give ~14.5)
    assert j_sat == pytest.approx(10.0, abs=0.3)
    assert j_lin > j_sat + 3.0


def test_tune_optimal_fopid_progress_callback_and_budget() -> None:
    seen: list[OptimizationProgress] = []

    def cb(p: OptimizationProgress) -> bool:
        seen.append(p)
        return p.nfev >= 25

    r = tune_optimal(G5, "fopid", "itae", tfinal=30.0, dt=0.05, callback=cb)
    assert len(seen) == 25
    assert [p.nfev for p in seen] == list(range(1, 26))
    best = [p.best_cost for p in seen]
    assert all(b1 <= b0 for b0, b1 in itertools.pairwise(best))
    assert r.achieved["itae"] == pytest.approx(best[-1], rel=1e-12)
    assert r.achieved["itae"] <= seen[0].cost
    assert "callback" in r.message
    assert set(r.params) == {"Kp", "Ki", "Kd", "lam", "mu"}
    assert r.success
    r2 = tune_optimal(G5, "pi", "iae", tfinal=30.0, dt=0.05, maxfev=15)
    assert not r2.success
    assert "budget" in r2.message
    assert r2.achieved["nfev"] == 15


@pytest.mark.slow
def test_tune_optimal_ft_itae_saturated_beats_book_controllers() -> None:
    # Example 21 with |u| <= 3, t_f = 30: at least as good as the book's
    # G_c3 and the Table 13.1 row, evaluated by the same simulator
    g = foc.fotf(G5)
    r = tune_optimal(g, "pid", "ft-itae", tfinal=30.0, dt=0.02, u_limits=(-3.0, 3.0))
    assert r.success, r.message
    obj = _Objective(g, "pid", "ft-itae", _grid(g, 30.0, 0.02), False, (-3.0, 3.0))
    for x in ([1.3718, 0.2863, 1.7850], [1.3506, 0.26454, 1.8669]):
        assert r.achieved["ft-itae"] <= obj.cost(np.array(x)) + 1e-9
    xb = np.array([r.params[k] for k in ("Kp", "Ki", "Kd")])
    # Table 13.1's t_f = 30 row (1.3506, 0.26454, 1.8669) is this saturated
    # design (docs/errata.md E13.28): the gains agree to ~1 %
    assert xb == pytest.approx([1.3506, 0.26454, 1.8669], rel=0.02)
    for i in range(3):
        for d in (-0.02, 0.02):
            xp = xb.copy()
            xp[i] *= 1 + d
            assert obj.cost(xp) >= r.achieved["ft-itae"] * (1 - 1e-6)


@pytest.mark.slow
def test_tune_optimal_fopid_ex24_not_worse_than_book() -> None:
    # Example 24: |u| <= 2, ITAE over [0, 15]; the book's
    # 0.1138 + 0.5557 s^-0.7807 + 2.1543 s^0.6057 as a benchmark
    g = foc.fotf(G5)
    book = np.array([0.1138, 0.5557, 2.1543, 0.7807, 0.6057])
    r = tune_optimal(g, "fopid", "itae", tfinal=15.0, dt=0.03, u_limits=(-2.0, 2.0), x0=book)
    obj = _Objective(g, "fopid", "itae", _grid(g, 15.0, 0.03), False, (-2.0, 2.0))
    assert r.achieved["itae"] <= obj.cost(book)


def test_tune_optimal_rejects_criterion() -> None:
    with pytest.raises(ValueError, match="criterion"):
        tune_optimal(G5, "pid", "mse")
    with pytest.raises(ValueError, match="ft-itae"):
        tune_optimal(G5, "pid", "ft-itae")


def test_tune_optimal_rejects_structure() -> None:
    with pytest.raises(ValueError, match="structure"):
        tune_optimal(G5, "pd", "ise")


def test_tune_optimal_rejects_u_limits() -> None:
    with pytest.raises(ValueError, match="u_limits"):
        tune_optimal(G5, "pid", "ise", tfinal=10.0, u_limits=(3.0, -3.0))
    with pytest.raises(TypeError, match="u_limits"):
        tune_optimal(G5, "pid", "ise", tfinal=10.0, u_limits=3.0)  # type: ignore[arg-type]


def test_tune_optimal_rejects_x0() -> None:
    with pytest.raises(ValueError, match="x0 must have shape"):
        tune_optimal(G5, "pid", "ise", tfinal=10.0, x0=[1.0, 2.0])
