"""Tests of focontrol.lti.interconnect: feedback, series, parallel (Book §13.2)."""

from __future__ import annotations

import control
import numpy as np
import pytest
from hypothesis import given, settings

from focontrol.lti import FOTF, FPoly, feedback, fotf, parallel, series

from .strategies import S_POINTS, fotfs


@settings(max_examples=80, deadline=None)
@given(fotfs(delays=True), fotfs(delays=True))
@np.errstate(all="ignore")
def test_feedback_identity_pointwise(G: FOTF, H: FOTF) -> None:
    s = S_POINTS
    g, h = G(s), H(s)
    ok = np.abs(1 + g * h) > 1e-6 * (1 + np.abs(g * h))
    np.testing.assert_allclose(feedback(G, H)(s)[ok], (g / (1 + g * h))[ok], rtol=1e-8, atol=1e-12)
    try:
        Fp = feedback(G, H, sign=1)
    except ZeroDivisionError:  # G H = 1 identically
        assert np.allclose(g * h, 1.0)
        return
    okp = np.abs(1 - g * h) > 1e-6 * (1 + np.abs(g * h))
    np.testing.assert_allclose(Fp(s)[okp], (g / (1 - g * h))[okp], rtol=1e-7, atol=1e-12)


def test_feedback_loop_delay_is_exact_quasi_polynomial() -> None:
    # G e^{-Ls}/(1 + G e^{-Ls}) with G = K/(s^0.5 + 1): den = s^0.5 + 1 + K e^{-Ls}
    K, L = 2.0, 0.7
    F = feedback(fotf(f"{K}exp(-{L}s)/(s^0.5+1)"))
    assert F.num == FPoly([K], [0.0]) and F.delay == L
    assert F.den == FPoly([1.0, 1.0, K], [0.5, 0.0, 0.0], [0.0, 0.0, L])
    assert F.has_loop_delay()
    g = K * np.exp(-L * S_POINTS) / (S_POINTS**0.5 + 1)
    np.testing.assert_allclose(F(S_POINTS), g / (1 + g), rtol=1e-13)
    assert F.dcgain() == pytest.approx(K / (1 + K), rel=1e-14)


def test_feedback_uses_denominator_orders_of_h() -> None:
    # MATLAB's feedback adds H.nb instead of H.na (docs/errata.md E13.14)
    G = fotf("1/(s^0.5+1)")
    H = fotf("(s^0.3+2)/(s^1.2+3)")
    F = feedback(G, H)
    assert F.num == FPoly([1.0, 3.0], [1.2, 0.0])
    g, h = G(S_POINTS), H(S_POINTS)
    np.testing.assert_allclose(F(S_POINTS), g / (1 + g * h), rtol=1e-13)


def test_feedback_delays_in_both_paths() -> None:
    G = fotf("exp(-0.2s)/(s+1)")
    H = fotf("exp(-0.3s)/(s+2)")
    F = feedback(G, H)
    g, h = G(S_POINTS), H(S_POINTS)
    np.testing.assert_allclose(F(S_POINTS), g / (1 + g * h), rtol=1e-13)
    assert F.delay == pytest.approx(0.2)
    assert sorted(set(F.den.delays.tolist())) == pytest.approx([0.0, 0.5])


@pytest.mark.parametrize("sign", [-1, 1])
def test_feedback_parity_with_control(sign: int) -> None:
    G, H = control.tf([1, 2], [1, 3, 1]), control.tf([2], [1, 4])
    F = feedback(FOTF.from_control(G), FOTF.from_control(H), sign)
    T = control.feedback(G, H, sign)
    np.testing.assert_allclose(F(S_POINTS), T(S_POINTS), rtol=1e-12)
    np.testing.assert_allclose(np.sort_complex(F.poles()), np.sort_complex(T.poles()), atol=1e-10)
    Tn = control.tf(*[np.atleast_1d(np.squeeze(x)) for x in (T.num, T.den)])
    assert F.to_control().num[0][0] == pytest.approx(Tn.num[0][0])


def test_series_parallel() -> None:
    G1, G2, G3 = fotf("1/(s^0.5+1)"), fotf("(s+2)/(s^1.5+1)"), 2.0
    s = S_POINTS
    np.testing.assert_allclose(series(G1, G2, G3)(s), G1(s) * G2(s) * 2, rtol=1e-13)
    np.testing.assert_allclose(parallel(G1, G2, G3)(s), G1(s) + G2(s) + 2, rtol=1e-13)
    assert G1.series(G2) == series(G1, G2)
    assert G1.parallel(G2) == parallel(G1, G2)
    assert G1.feedback(G2) == feedback(G1, G2)
    assert series(G1) == G1


def test_feedback_of_scalars_and_control_tf() -> None:
    assert feedback(2.0) == FOTF(2.0 / 3.0)
    assert feedback(control.tf([1], [1, 0])) == fotf("1/(s+1)")


def test_feedback_rejects_sign() -> None:
    with pytest.raises(ValueError, match="sign must be -1 or 1, got 0"):
        feedback(fotf("s"), 1, 0)
    with pytest.raises(ValueError, match="sign must be -1 or 1"):
        feedback(fotf("s"), 1, True)  # type: ignore[arg-type]


def test_feedback_rejects_sys() -> None:
    with pytest.raises(TypeError, match="sys1 must be an FOTF"):
        feedback(None)
    with pytest.raises(TypeError, match="sys2 must be an FOTF"):
        feedback(fotf("s"), [1])


def test_feedback_identically_singular_loop() -> None:
    with pytest.raises(ZeroDivisionError, match="identically zero"):
        feedback(1.0, 1.0, sign=1)


def test_series_parallel_reject_sys() -> None:
    with pytest.raises(TypeError, match="sys2 must be an FOTF"):
        series(fotf("s"), object())
    with pytest.raises(TypeError, match="sys1 must be an FOTF"):
        parallel(None)
