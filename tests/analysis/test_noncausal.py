"""Non-causal and improper models in the analyses (issue 10 item 10).

A net factor exp(+T s) makes a model non-causal: stability is "not
defined" (never "stable"), margins and norms raise ValueError, the frequency
response is computed with a warning. A loop that is improper *with a delay*
closes into an advanced quasi-polynomial (unstable for every gain): margins
raise. Improper loops without delay are analysed normally.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

import focontrol as foc

NONCAUSAL = ["exp(0.5s)/(s+1)", "(s+2)/(s+1)*exp(0.3s)", "1/(s^0.5+1)/exp(-1s)"]


@pytest.mark.parametrize("text", NONCAUSAL)
def test_stability_of_noncausal_model_is_not_defined(text: str) -> None:
    rep = foc.stability(foc.fotf(text))
    assert rep.stable is False and rep.marginal is False
    assert rep.method == "not-defined" and math.isnan(rep.n_unstable)
    assert rep.message.startswith("not defined") and "non-causal" in rep.message
    assert not foc.is_stable(text)


@pytest.mark.parametrize("text", NONCAUSAL)
def test_margins_and_norms_of_noncausal_model_raise(text: str) -> None:
    for f in (foc.margin, foc.stability_margins):
        with pytest.raises(ValueError, match=r"margins are not defined: .* non-causal"):
            f(text)
    for f in (foc.hinfnorm, foc.h2norm):
        with pytest.raises(ValueError, match=r"norms are not defined: .* non-causal"):
            f(text)


def test_frequency_response_of_noncausal_model_warns_and_is_exact() -> None:
    w = np.logspace(-1, 1, 5)
    with pytest.warns(foc.FocontrolWarning, match="non-causal"):
        frd = foc.frequency_response("exp(0.5s)/(s+1)", w)
    ref = [cmath.exp(0.5j * x) / (1j * x + 1) for x in w]
    np.testing.assert_allclose(frd.frdata[0, 0], ref, rtol=1e-14)


@pytest.mark.parametrize("text", ["(s+1)*exp(-1s)", "(0.5s^1.3+1)*exp(-0.2s)/(s^0.5+1)"])
def test_margins_of_improper_loop_with_delay_raise(text: str) -> None:
    """1 + L has a delayed leading term: advanced type, unstable for every gain."""
    with pytest.raises(ValueError, match="advanced type"):
        foc.margin(text)
    # the closed loop itself is reported unstable with infinitely many poles
    rep = foc.stability(foc.feedback(foc.fotf(text)))
    assert not rep.stable and rep.n_unstable == math.inf


def test_margins_of_improper_loop_without_delay() -> None:
    """L = s^0.5: |L| = 1 at omega = 1, phase +45 deg, pm = 45 - 180 = -135."""
    gm, pm, wcg, wcp = foc.margin("s^0.5")
    assert wcp == pytest.approx(1.0, rel=1e-14)
    assert pm == pytest.approx(-135.0, rel=1e-12)
    assert gm == math.inf and math.isnan(wcg)
    # a PD^0.7 controller on 1/(s+1)^2 (improper C, proper loop) and with a delay
    L = foc.fotf("(1 + 0.5s^0.7)/(s+1)^2")
    assert math.isfinite(foc.margin(L)[1])
    assert math.isfinite(foc.margin(L * foc.fotf("exp(-0.1s)"))[0])


def test_stability_of_improper_model_notes_it() -> None:
    rep = foc.stability("(s+1)/(s^0.5+2)")
    assert rep.stable and "improper" in rep.message


@pytest.mark.parametrize("text", NONCAUSAL[:2])
def test_other_model_analyses_reject_noncausal_models(text: str) -> None:
    """Root locus, rational approximation, reduction and time responses say so too."""
    with pytest.raises(ValueError, match="non-causal"):
        foc.root_locus(text)
    with pytest.raises(ValueError, match=r"cannot approximate: .* non-causal"):
        foc.approximate(text)
    with pytest.raises(ValueError, match=r"cannot reduce: .* non-causal"):
        foc.reduce_h2(text, 0, 1)
    with pytest.raises(ValueError, match="causal"):
        foc.step_response(text)
