"""FactorTF loops: Nyquist stability and margins against the FOTF tools, FRD export."""

from __future__ import annotations

import numpy as np
import pytest

from focontrol.design import FactorTF, follc
from focontrol.design._factor_loop import measure_factor_loop, nyquist_unstable
from focontrol.design._specs import measure_loop
from focontrol.lti import fotf


@pytest.mark.parametrize(
    ("g", "k", "z"),
    [
        ("1/(s-1)", 0.5, 1),
        ("1/(s-1)", 2.0, 0),
        ("exp(-0.2s)/(s^1.5*(s+1))", 0.3, 0),
        ("exp(-0.2s)/(s^1.5*(s+1))", 3.0, 2),
        ("(s+2)/((s-1)*(s^0.5+3))", 1.0, 1),
        ("(s+2)/((s-1)*(s^0.5+3))", 20.0, 0),
        ("1/(s^2*(s+1))", 1.0, 2),
    ],
)
def test_nyquist_count_matches_fotf_stability(g: str, k: float, z: int) -> None:
    G = fotf(g)
    L = FactorTF(k, (), G)
    assert nyquist_unstable(L, 1.0) == z
    a, b = measure_factor_loop(L, 1.0), measure_loop(k * G)
    assert a["stable"] == b["stable"] == (z == 0)
    if b["stable"]:
        keys = ["pm", "wcp", "ms", "mt"] + (["gm", "wcg"] if b["wcg"] > 0 else [])
        for key in keys:
            # Ms of a loop ~ s^-0.5 is the limit |S| -> 1, sampled at 1e14 wc
            assert a[key] == pytest.approx(b[key], rel=1e-7 if key[0] != "m" else 1e-5), key


def test_fractional_controller_destabilizes_like_its_gain_says() -> None:
    # lead of order 0.5 on 1/(s(s+1)^2): larger k crosses the stability limit
    G = fotf("1/(s*(s+1)^2)")
    assert measure_factor_loop(follc(0.5, 1.0, 0.1, 0.5) * G, 1.0)["stable"]
    assert not measure_factor_loop(follc(5.0, 1.0, 0.1, 0.5) * G, 1.0)["stable"]


def test_to_frd_and_algebra() -> None:
    C = follc(2.0, 0.5, 0.1, 0.7)
    w = np.logspace(-1, 2, 7)
    frd = C.to_frd(w)
    np.testing.assert_allclose(np.asarray(frd.frdata).ravel(), C.frequency_response(w))
    D = 3.0 * C * fotf("1/s") * C
    np.testing.assert_allclose(D(1j * w), 3 * C(1j * w) ** 2 / (1j * w), rtol=1e-13)
    assert "FactorTF(" in repr(D)
    assert D.to_dict()["type"] == "FactorTF"
