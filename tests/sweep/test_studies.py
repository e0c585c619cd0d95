"""Ready studies: the paper's PID^k sweep, the F-MIGO rule refit, FOPID Monte-Carlo robustness."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import focontrol as foc
from focontrol.sweep._fmigo import PRINTED_527, fmigo_point

pytest.importorskip("pandas")


# --------------------------------------------------------------------- paper PID^k
def test_paper_study_rows_match_direct_runs() -> None:
    from focontrol.cases.paper_pidk import run_experiment

    df = foc.sweep.paper_pidk_study(
        {"k": [0.6], "memory": [5, 100], "backlash": [0.25]}, duration=0.1, progress=False
    )
    # two fractional runs plus one k = 1 reference (its D ignores L/T)
    assert sorted(zip(df["k"], df["memory"], strict=True)) == [(0.6, 5), (0.6, 100), (1.0, 5)]
    plant = foc.torsional_three_inertia(delta_deg=0.25)
    for _, row in df.iterrows():
        r = run_experiment(row["k"], int(row["memory"]), plant=plant, duration=0.1,
                           load_time=0.05)  # fmt: skip
        assert row["residual_rms"] == r.metrics["residual_rms"]
        assert row["overshoot"] == r.metrics["overshoot"]
    ref = float(df.loc[df["k"] == 1.0, "residual_rms"].iloc[0])
    np.testing.assert_allclose(df["rms_ratio"], df["residual_rms"] / ref, rtol=0, atol=0)
    tab = foc.sweep.pidk_ratio_table(df)
    assert list(tab.index) == [0.6] and list(tab.columns) == [5, 100]


def test_paper_study_heatmap() -> None:
    from focontrol.plot import pidk_heatmap

    df = foc.sweep.paper_pidk_study({"k": [0.4, 0.8], "memory": [5]}, duration=0.05,
                                    progress=False)  # fmt: skip
    _fig, ax = pidk_heatmap(df)
    texts = [t.get_text() for t in ax.texts]
    assert len(texts) == 2 and all(t == "div" or float(t) > 0 for t in texts)


@pytest.mark.parametrize(
    ("grid", "match"),
    [
        pytest.param({"order": [0.5]}, "has no parameter 'order'", id="unknown"),
        pytest.param({"k": [1.5]}, "k must be <= 1", id="k-range"),
        pytest.param({"k": 0.5}, "must be a list of values", id="not-list"),
        pytest.param({"memory": []}, "is empty", id="empty"),
        pytest.param({"memory": [2.5]}, "memory must be an integer", id="memory-float"),
    ],
)
def test_paper_study_rejects_bad_grid(grid: Any, match: str) -> None:
    with pytest.raises((ValueError, TypeError), match=match):
        foc.sweep.paper_pidk_study(grid, progress=False)
    with pytest.raises(ValueError, match="index must be one of 'k', 'memory'"):
        foc.sweep.pidk_ratio_table(None, index="x")


# --------------------------------------------------------------------- F-MIGO rule
def test_fmigo_normalized_gains_depend_on_tau_only() -> None:
    # time scaling: G(s) = e^(-Ls)/(Ts+1) with L, T scaled by 10 has K Kp and Ti/T unchanged
    a = fmigo_point(0.3, 1.0, lam=1.0)
    b = fmigo_point(0.3, 10.0, lam=1.0)
    assert a["success"] and b["success"]
    assert b["T"] == pytest.approx(10 * a["T"], rel=1e-12)
    assert b["kp_norm"] == pytest.approx(a["kp_norm"], rel=1e-6)
    assert b["ti_norm"] == pytest.approx(a["ti_norm"], rel=1e-6)
    # the rule's columns are (5.27) itself
    tau = 0.3
    assert a["kp_rule"] == pytest.approx(0.2978 / (tau + 0.000307), rel=1e-12)
    assert a["ti_rule"] == pytest.approx(0.8578 / (tau**2 - 3.402 * tau + 2.405), rel=1e-12)


def test_fit_fmigo_rule_recovers_the_printed_constants() -> None:
    pd = pytest.importorskip("pandas")
    tau = np.array([0.009, 0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.99])
    p = PRINTED_527
    rows = pd.DataFrame({
        "tau": tau,
        "kp_norm": p["a"] / (tau + p["b"]),
        "ti_norm": p["c"] / (tau**2 + p["d"] * tau + p["e"]),
        "success": True,
        "error": None,
    })  # fmt: skip
    fit = foc.sweep.fit_fmigo_rule(rows)
    assert fit.normalize == "T"
    for k, v in p.items():
        assert fit.constants[k] == pytest.approx(v, rel=1e-6), k
    assert fit.printed_kp_rms < 1e-12 and fit.kp_rms < 1e-8 and fit.n == 13
    # 10 % larger gains: a scales by 1.1, b is unchanged
    rows["kp_norm"] *= 1.1
    fit = foc.sweep.fit_fmigo_rule(rows)
    assert fit.constants["a"] == pytest.approx(1.1 * p["a"], rel=1e-6)
    assert fit.relative_change["a"] == pytest.approx(0.1, rel=1e-5)
    with pytest.raises(ValueError, match="at least 5 successful"):
        foc.sweep.fit_fmigo_rule(rows.iloc[:4])
    with pytest.raises(ValueError, match="lacks the columns"):
        foc.sweep.fit_fmigo_rule(rows, normalize="T^lam")
    with pytest.raises(ValueError, match="normalize must be one of"):
        foc.sweep.fit_fmigo_rule(rows, normalize="L")


def test_fmigo_study_runs_and_rejects_bad_grid() -> None:
    df = foc.sweep.fmigo_rule_study({"tau": [0.2, 0.6], "L": [1.0]}, lam=1.0, progress=False)
    assert len(df) == 2 and df["success"].all() and df["error"].isna().all()
    assert (df["lam"] == 1.0).all()
    with pytest.raises(ValueError, match="has no parameter 'K'"):
        foc.sweep.fmigo_rule_study({"K": [1.0]}, progress=False)
    with pytest.raises(ValueError, match="tau must be < 1"):
        foc.sweep.fmigo_rule_study({"tau": [1.0]}, progress=False)
    with pytest.raises(ValueError, match="lam must be < 2"):
        foc.sweep.fmigo_rule_study({"tau": [0.5]}, lam=2.0, progress=False)


# --------------------------------------------------------------------- FOPID robustness
def test_robustness_nominal_plant_meets_the_book_margin() -> None:
    df = foc.sweep.fopid_robustness_study({"K": [3.13]}, progress=False)
    row = df.iloc[0]
    assert row["stable"] and row["T"] == 433.33 and row["L"] == 50.0
    assert row["pm"] == pytest.approx(60.08, abs=0.01)  # (7.7) evaluated exactly
    # overshoot and settling from an independent GL run at half the step
    from focontrol.analysis import step_response

    cl = foc.feedback(foc.fopid(0.6152, 0.01, 4.3867, 0.8968, 0.4773)
                      * foc.fotf("3.13*exp(-50s)/(433.33s+1)"), 1)  # fmt: skip
    t = np.arange(0.0, 4833.5, 0.5)
    y = np.asarray(step_response(cl, t, order=2).outputs)
    assert row["overshoot"] == pytest.approx((y.max() - 1) * 100, rel=1e-3)
    assert math.isfinite(row["settling_time"]) and 600 < row["settling_time"] < 900


def test_robustness_study_default_design_and_summary() -> None:
    df = foc.sweep.fopid_robustness_study(n=3, seed=5, progress=False)
    assert len(df) == 3 and df["stable"].all()
    assert df["K"].between(2.75, 3.75).all() and df["L"].between(45, 55).all()
    again = foc.sweep.fopid_robustness_study(n=3, seed=5, progress=False)
    assert df["K"].tolist() == again["K"].tolist()
    s = foc.sweep.robustness_summary(df)
    assert list(s.index) == ["overshoot", "settling_time", "pm", "gm"]
    assert s.loc["pm", "count"] == 3 and s.attrs["stable_fraction"] == 1.0
    assert s.loc["pm", "min"] <= s.loc["pm", "median"] <= s.loc["pm", "max"]
    from focontrol.plot import robustness_histograms

    _fig, axes = robustness_histograms(df)
    assert len(axes) == 3


def test_robustness_study_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="has no parameter 'Kp'"):
        foc.sweep.fopid_robustness_study({"Kp": [1.0]}, progress=False)
    with pytest.raises(ValueError, match="K must be > 0"):
        foc.sweep.fopid_robustness_study({"K": [-1.0]}, progress=False)
    with pytest.raises(ValueError, match="controller must have exactly the keys"):
        foc.sweep.fopid_robustness_study(controller={"Kp": 1.0}, progress=False)
    with pytest.raises(ValueError, match="has no parameter 'Kp'"):
        foc.sweep.fopid_robustness_study(foc.sweep.monte_carlo({"Kp": (1, 2)}, 2),
                                         progress=False)  # fmt: skip


def test_fmigo_integral_time_scales_as_l_to_lam_minus_1() -> None:
    # Ti = Kp/Ki of Kp + Ki s^-lam has units s^lam: Ti/T^lam is scale free, Ti/T is not
    a = fmigo_point(0.6, 1.0, lam=1.2)
    b = fmigo_point(0.6, 10.0, lam=1.2)
    assert b["kp_norm"] == pytest.approx(a["kp_norm"], rel=1e-6)
    assert b["ti_scaled"] == pytest.approx(a["ti_scaled"], rel=1e-6)
    assert b["ti_norm"] == pytest.approx(a["ti_norm"] * 10**0.2, rel=1e-6)
