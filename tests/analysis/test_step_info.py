"""Tests of focontrol.analysis.step_info (python-control's step_info for FO models)."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

import focontrol as foc

KEYS = {
    "RiseTime", "SettlingTime", "SettlingMin", "SettlingMax", "Overshoot", "Undershoot",
    "Peak", "PeakTime", "SteadyStateValue",
}


def test_step_info_matches_python_control_on_samples() -> None:
    # the same definitions as control.step_info on the same samples
    sys = control.tf([-1, 1], [1, 1, 1])
    t = np.linspace(0.0, 20.0, 2001)
    r = control.step_response(sys, t)
    ours = foc.step_info(r.outputs, t, final_output=1.0)
    ref = control.step_info(r.outputs, t, final_output=1.0)
    assert set(ours) == KEYS == set(ref)
    for k in KEYS:
        assert ours[k] == pytest.approx(ref[k], rel=1e-12), k
    # a python-control response object (control.step_info raises ValueError
    # on it): the last sample is the final value, as for data
    ours_r = foc.step_info(r)
    assert ours_r["SteadyStateValue"] == pytest.approx(float(r.outputs[-1]))


def test_step_info_of_fo_model_uses_exact_dc_gain() -> None:
    # issue 10 item 13: control.step_info(resp) raises ValueError; ours takes
    # the response and the model. Second-order closed form: overshoot
    # 100 exp(-pi zeta / sqrt(1 - zeta^2)) = 16.303 % for zeta = 0.5
    G = foc.fotf("1/(s^2 + s + 1)")
    S = foc.step_info(G, 20.0)
    assert S["Overshoot"] == pytest.approx(100 * math.exp(-math.pi / math.sqrt(3)), abs=1e-3)
    assert S["PeakTime"] == pytest.approx(2 * math.pi / math.sqrt(3), abs=0.03)
    assert S["SteadyStateValue"] == 1.0
    # an FO model: its slow tail is not at the final value at t_final
    H = foc.fotf("2/(s^0.5 + 1)")
    r = foc.step_response(H, 50.0)
    with pytest.raises(ValueError):
        control.step_info(r)
    S2 = foc.step_info(r)
    assert S2["SteadyStateValue"] == 2.0 and float(r.outputs[-1]) < 1.9
    assert math.isnan(S2["SettlingTime"])  # not within 2 % of 2 by t = 50
    S3 = foc.step_info(H, 50.0)
    assert all(S3[k] == S2[k] for k in KEYS if not math.isnan(S2[k]))


def test_step_info_mimo_and_degenerate_channels() -> None:
    A = np.array([[-1.0, 0.5], [0.0, -2.0]])
    C = np.array([[1.0, 0.0], [0.0, 2.0]])
    mimo = foc.FOSS(A, np.eye(2), C, np.zeros((2, 2)), 1.0)
    S = foc.step_info(mimo, 15.0)
    assert len(S) == 2 and len(S[0]) == 2
    assert S[1][1]["SteadyStateValue"] == pytest.approx(1.0)
    # input 0 does not reach output 1: no relative measures, no IndexError
    assert S[1][0]["SteadyStateValue"] == 0.0 and math.isnan(S[1][0]["RiseTime"])
    # an integrator has no final value: NaN as in python-control
    Si = foc.step_info(foc.fotf("1/s^0.5"), 5.0)
    assert math.isnan(Si["Overshoot"]) and math.isinf(Si["SteadyStateValue"])


def test_step_info_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="timepts must be the sample times"):
        foc.step_info([0.0, 0.5, 1.0])
    with pytest.raises(ValueError, match="to match timepts"):
        foc.step_info([0.0, 0.5, 1.0], [0.0, 1.0])
    with pytest.raises(ValueError, match="SettlingTimeThreshold"):
        foc.step_info(foc.fotf("1/(s+1)"), 1.0, SettlingTimeThreshold=1.5)
    with pytest.raises(ValueError, match="RiseTimeLimits"):
        foc.step_info(foc.fotf("1/(s+1)"), 1.0, RiseTimeLimits=(0.9, 0.1))
    with pytest.raises(TypeError, match="RiseTimeLimits"):
        foc.step_info(foc.fotf("1/(s+1)"), 1.0, RiseTimeLimits=0.5)  # type: ignore[arg-type]


def test_step_info_of_transfer_matrix() -> None:
    from focontrol.lti.fotf_matrix import FOTFMatrix

    M = FOTFMatrix(
        [[foc.fotf("1/(s + 1)"), foc.fotf("1/(s^0.5 + 2)")],
         [foc.fotf("2/(s^2 + s + 1)"), foc.fotf("1/(s + 3)")]]
    )
    S = foc.step_info(M, 10.0)
    assert S[1][0]["Overshoot"] == pytest.approx(100 * math.exp(-math.pi / math.sqrt(3)), abs=1e-3)
    assert S[0][1]["SteadyStateValue"] == pytest.approx(0.5)
