"""Irrational models (FactorTF, ImplicitTF) through the public front doors.

The FO lead-lag of ``follc`` and the auto-tuned controllers are FactorTFs;
a user closes the loop with ``foc.feedback`` and asks for its stability and
step response as for an FOTF. References: the same loops with integer
exponents, which are FOTFs (exact algebra, Matignon's test, Mittag-Leffler
responses), and Routh-Hurwitz for the unstable gains.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.design import FactorTF
from focontrol.ident import ImplicitTF, binomial_factor

G = foc.fotf("1/(s*(s+1)*(s+2))")
S = np.array([0.3j, 2.0 + 1.0j, 0.5 - 4.0j, 7.0j])
# ((0.5 s + 1)/(0.05 s + 1))^1: the lead term of follc with alpha = 1, rational
LEAD = FactorTF(1.0, ((0.5, 1.0, 0.05, 1.0, 1.0),))
LEAD_FOTF = foc.fotf("(0.5s+1)/(0.05s+1)")


def test_factor_tf_algebra_is_exact() -> None:
    C = foc.follc(2.0, 0.5, 0.1, 0.8)
    I = binomial_factor(1.0, -0.5)
    cs, gs, is_ = C(S), G(S), I(S)
    cases = {
        "C*G": (C * G, cs * gs, FactorTF),
        "G/C": (G / C, gs / cs, FactorTF),
        "C/G": (C / G, cs / gs, FactorTF),
        "C/C": (C / C, np.ones_like(cs), FactorTF),
        "2/C": (2 / C, 2 / cs, FactorTF),
        "-C": (-C, -cs, FactorTF),
        "C+G": (C + G, cs + gs, ImplicitTF),
        "G-C": (G - C, gs - cs, ImplicitTF),
        "1-C": (1 - C, 1 - cs, ImplicitTF),
        "C*I": (C * I, cs * is_, ImplicitTF),
        "I/C": (I / C, is_ / cs, ImplicitTF),
        "series": (foc.series(C, G), cs * gs, FactorTF),
        "parallel": (foc.parallel(C, G, 1.0), cs + gs + 1, ImplicitTF),
    }
    for name, (model, ref, kind) in cases.items():
        assert isinstance(model, kind), name
        np.testing.assert_allclose(model(S), ref, rtol=1e-14, err_msg=name)
    with pytest.raises(TypeError):
        C + object()


def test_feedback_of_an_irrational_loop() -> None:
    C = foc.follc(2.0, 0.5, 0.1, 0.8)
    L = C * G
    ls = L(S)
    T = foc.feedback(L)
    assert isinstance(T, ImplicitTF)
    assert repr(T).startswith("ImplicitTF(feedback(2 * ((0.5s + 1)/(0.05s + 1))^0.8")
    np.testing.assert_allclose(T(S), ls / (1 + ls), rtol=1e-14)
    np.testing.assert_allclose(L.feedback()(S), ls / (1 + ls), rtol=1e-14)
    np.testing.assert_allclose(foc.feedback(G, C)(S), G(S) / (1 + ls), rtol=1e-14)
    np.testing.assert_allclose(foc.feedback(G, C, sign=1)(S), G(S) / (1 - ls), rtol=1e-14)
    assert isinstance(T.loop, FactorTF)
    np.testing.assert_allclose(T.loop(S), ls, rtol=1e-14)
    np.testing.assert_allclose(foc.feedback(G, C, sign=1).loop(S), -ls, rtol=1e-14)
    with pytest.raises(ValueError, match="sign"):
        foc.feedback(L, 1, sign=2)
    with pytest.raises(TypeError, match="other"):
        L.feedback(object())


def test_closed_loop_step_response_matches_the_rational_reference() -> None:
    """feedback(k LEAD G) with the FactorTF lead (Talbot inversion) against the FOTF loop."""
    for k, tf in ((1.0, 10.0), (3.0, 5.0)):
        t = np.linspace(0.0, tf, 41)
        r = foc.step_response(foc.feedback(k * LEAD * G), t)
        ref = foc.step_response(foc.feedback(k * LEAD_FOTF * G), t, method="exact")
        np.testing.assert_allclose(r.outputs, ref.outputs, rtol=0, atol=1e-11)
    # poles -0.46 +- 1.13j seen up to t = 15 lie outside the fixed Talbot contour (it
    # warned "not reliable"): those times come from the convolution quadrature
    t = np.linspace(0.0, 15.0, 61)
    r = foc.step_response(foc.feedback(3.0 * LEAD * G), t)
    ref = foc.step_response(foc.feedback(3.0 * LEAD_FOTF * G), t, method="exact")
    np.testing.assert_allclose(r.outputs, ref.outputs, rtol=0, atol=3e-6)
    r = foc.impulse_response(foc.feedback(3.0 * LEAD * G), t)
    ref = foc.impulse_response(foc.feedback(3.0 * LEAD_FOTF * G), t[1:], method="exact")
    np.testing.assert_allclose(r.outputs[1:], ref.outputs, rtol=0, atol=3e-6)


def test_book_fo_lead_loop_step_response_by_convolution_quadrature() -> None:
    """The Book §8.3 design (alpha = 0.5, wc = 10, pm = 50): every Talbot value past
    t ~ 0.2 was 'not reliable'. The default 1001 samples to 5 s against the same
    response on a 4x finer grid (the quadrature is O(h^2); both far below 1e-3), and
    against Talbot where the contour holds the poles (t <= 0.05)."""
    plant = foc.fotf("2/(s(0.5s+1))")
    C = foc.tune_follc(plant, Kss=20, wc=10, pm=50, alpha=0.5).controller
    T = foc.feedback(C * plant)
    r = foc.step_response(T, 5.0)
    assert r.outputs[-1] == pytest.approx(1.0, abs=1e-5)
    fine = foc.step_response(T, np.linspace(0.0, 5.0, 4001)).outputs[::4]
    np.testing.assert_allclose(r.outputs, fine, rtol=0, atol=5e-6)
    from focontrol.ident import talbot

    early = np.linspace(0.001, 0.05, 11)  # the contour holds the poles at these times
    ref = talbot.talbot_inverse(lambda s: T(s) / s, early, 20)
    np.testing.assert_allclose(foc.step_response(T, early).outputs, ref, rtol=0, atol=1e-10)


def test_undamped_implicit_model_over_many_periods_warns() -> None:
    """An undamped mode at 10 rad/s over 1600 periods: out of reach of both methods."""
    G2 = ImplicitTF(lambda s: 100.0 / (s**2 + 1e-6 * s + 100.0), "100/(s^2 + 1e-6 s + 100)")
    with pytest.warns(foc.AccuracyWarning, match="not reliable"):
        G2.step_response(np.linspace(0.0, 1000.0, 101))


@pytest.mark.parametrize("k", [0.5, 3.0, 5.9, 6.1, 20.0])
def test_closed_loop_stability_by_nyquist_matches_routh(k: float) -> None:
    """k/(s(s+1)(s+2)): s^3 + 3 s^2 + 2 s + k is Hurwitz iff 0 < k < 6 (Routh)."""
    one = FactorTF(1.0, ((1.0, 1.0, 1.0, 1.0, 0.7),))  # ((s+1)/(s+1))^0.7 = 1, irrational form
    rep = foc.stability(foc.feedback(k * one * G))
    assert rep.method == "nyquist"
    assert rep.stable is (k < 6.0)
    assert rep.stable == foc.stability(foc.feedback(k * G)).stable
    if k > 6.0:
        assert rep.n_unstable == 2


def test_closed_loop_stability_of_an_fo_lead_lag() -> None:
    """The FO lead (alpha = 0.8) lies between the gain and the alpha = 1 lead; the
    verdicts against the FOTF loops with alpha = 1 and with the bare gain."""
    for k in (2.0, 5.0, 12.0):
        fo = foc.stability(foc.feedback(k * foc.follc(1.0, 0.5, 0.1, 0.8) * G))
        integer = foc.stability(foc.feedback(k * LEAD_FOTF * G))
        assert fo.method == "nyquist"
        if integer.stable and foc.stability(foc.feedback(k * G)).stable:
            assert fo.stable, k


def test_open_loop_factor_tf_stability() -> None:
    C = foc.follc(2.0, 0.5, 0.1, 0.8)
    rep = foc.stability(C)
    assert rep.stable and rep.method == "factor-poles"
    rep = foc.stability(C * G)  # the plant's integrator
    assert rep.marginal and not rep.stable
    # the PI^lambda factor ((s + 1)/s)^0.5 of Book eq. (9.2) is singular at s = 0
    rep = foc.stability(FactorTF(1.0, ((1.0, 1.0, 1.0, 0.0, 0.5),)))
    assert rep.marginal and not rep.stable and "singular at s = 0" in rep.message
    rep = foc.stability(C * foc.fotf("1/(s-1)"))
    assert not rep.stable and not rep.marginal and rep.n_unstable == 1


def test_implicit_model_without_a_loop_is_not_decided() -> None:
    rep = foc.stability(binomial_factor(1.0, -0.5))
    assert rep.method == "not-decided"
    assert not rep.stable and not rep.marginal and math.isnan(rep.n_unstable)
    assert "poles are not known" in rep.message
    assert not foc.is_stable(binomial_factor(1.0, -0.5))


@pytest.mark.parametrize("k", [1.0, 3.0, 10.0])
def test_margins_of_a_factor_tf_loop_match_the_rational_loop(k: float) -> None:
    """The FactorTF lead with exponent 1 is rational: every margin and frequency agrees."""
    got = foc.stability_margins(k * LEAD * G)
    ref = foc.stability_margins(k * LEAD_FOTF * G)
    np.testing.assert_allclose(got, ref, rtol=1e-13)
    assert foc.margin(k * LEAD * G) == pytest.approx(foc.margin(k * LEAD_FOTF * G), rel=1e-13)


def test_margins_of_a_delayed_factor_tf_loop_list_the_same_crossovers() -> None:
    Gd = foc.fotf("exp(-0.3s)/(s+1)")
    got = foc.stability_margins(2.0 * LEAD * Gd, returnall=True)
    ref = foc.stability_margins(2.0 * LEAD_FOTF * Gd, returnall=True)
    for a, b in zip(got, ref, strict=True):
        assert a.shape == b.shape
        np.testing.assert_allclose(a, b, rtol=1e-13)


def test_margins_of_the_fo_lead_lag_loop_match_the_design_measurement() -> None:
    """foc.margin(follc(...) * G) and the design module's re-measurement (which now
    shares its crossings) report the same margins and frequencies."""
    from focontrol.design._factor_loop import measure_factor_loop

    L = foc.follc(2.0, 0.5, 0.1, 0.8) * G
    gm, pm, wcg, wcp = foc.margin(L)
    m = measure_factor_loop(L)
    assert (gm, pm, wcg, wcp) == pytest.approx((m["gm"], m["pm"], m["wcg"], m["wcp"]), rel=1e-12)


def test_margins_of_an_implicit_tf_loop() -> None:
    """(1 + s)^-1 as an ImplicitTF times 3/(s (s+2)) is 3/(s (s+1)(s+2))."""
    L = binomial_factor(1.0, -1.0) * foc.fotf("3/(s*(s+2))")
    got = foc.stability_margins(L)
    ref = foc.stability_margins(foc.fotf("3/(s*(s+1)*(s+2))"))
    np.testing.assert_allclose(got[:5], ref[:5], rtol=1e-13)
    assert got[5] == pytest.approx(ref[5], rel=1e-9)  # the minimum by a central difference
    assert foc.stability_margins(L, epsw=10.0)[0] == math.inf
    with pytest.warns(foc.AccuracyWarning, match="gain crossover may lie beyond"):
        foc.stability_margins(binomial_factor(1.0, -1.0) * foc.fotf("1e8"))


@pytest.mark.parametrize("k", [1.0, 10.0, 40.0])
def test_norms_of_irrational_closed_loops_match_the_rational_ones(k: float) -> None:
    """T, S of k LEAD / (s (0.5 s + 1)) with the FactorTF lead against the FOTF loop."""
    plant = foc.fotf("2/(s(0.5s+1))")
    pairs = [
        (foc.feedback(k * LEAD * plant), foc.feedback(k * LEAD_FOTF * plant)),
        (foc.feedback(1, k * LEAD * plant), foc.feedback(1, k * LEAD_FOTF * plant)),
    ]
    for got, ref in pairs:
        v, w = foc.hinfnorm(got)
        rv, rw = foc.hinfnorm(ref)
        assert v == pytest.approx(rv, rel=1e-12)
        assert w == pytest.approx(rw, rel=1e-9, abs=1e-12)
    assert foc.h2norm(pairs[0][0]) == pytest.approx(foc.h2norm(pairs[0][1]), rel=1e-9)
    assert foc.h2norm(pairs[1][0]) == math.inf  # S -> 1 at high frequency


def test_norms_of_factor_tf_models() -> None:
    assert foc.hinfnorm(LEAD) == pytest.approx((10.0, math.inf), rel=1e-12)
    C = foc.follc(2.0, 0.5, 0.1, 0.8)  # high-frequency gain 2 x^-0.8
    assert foc.hinfnorm(C)[0] == pytest.approx(2.0 * 0.1**-0.8, rel=1e-12)
    half = FactorTF(1.0, ((0.0, 1.0, 1.0, 1.0, 0.5),))  # (s + 1)^-0.5: H2 = inf
    assert foc.h2norm(half) == math.inf
    one = FactorTF(1.0, ((0.0, 1.0, 1.0, 1.0, 1.0),))  # 1/(s + 1): H2^2 = 1/2
    assert foc.h2norm(one) == pytest.approx(math.sqrt(0.5), rel=1e-10)
    v, w = foc.hinfnorm(one * foc.fotf("1/(s-1)"))  # a pole in Re s > 0
    assert v == math.inf and math.isnan(w)
    with pytest.raises(ValueError, match="not decided"):
        foc.hinfnorm(binomial_factor(1.0, -0.5))


def test_forced_response_of_an_irrational_closed_loop() -> None:
    """sin 3t plus a step at t = 2 through feedback(10 LEAD plant): the convolution
    quadrature of the FactorTF loop against the exact FOH response of the rational twin."""
    plant = foc.fotf("2/(s(0.5s+1))")
    t = np.linspace(0.0, 5.0, 1001)
    u = np.sin(3.0 * t) + (t > 2.0)
    r = foc.forced_response(foc.feedback(10.0 * LEAD * plant), t, u)
    ref = foc.forced_response(foc.feedback(10.0 * LEAD_FOTF * plant), t, u, method="exact")
    assert r.method == "cq"
    np.testing.assert_allclose(r.outputs, ref.outputs, rtol=0, atol=2e-6)
    with pytest.raises(ValueError, match="method must be 'auto'"):
        foc.forced_response(foc.feedback(LEAD * plant), t, u, method="gl")
    with pytest.raises(ValueError, match="inputs must have shape"):
        foc.forced_response(foc.feedback(LEAD * plant), t, u[:-1])


def test_step_info_of_an_irrational_closed_loop() -> None:
    plant = foc.fotf("2/(s(0.5s+1))")
    got = foc.step_info(foc.feedback(10.0 * LEAD * plant), 3.0)
    ref = foc.step_info(foc.feedback(10.0 * LEAD_FOTF * plant), np.linspace(0.0, 3.0, 1001))
    assert got["SteadyStateValue"] == pytest.approx(1.0, abs=1e-12)
    for key in ("Overshoot", "Peak", "PeakTime", "RiseTime", "SettlingTime"):
        assert got[key] == pytest.approx(ref[key], rel=1e-4, abs=1e-5), key
    with pytest.raises(ValueError, match="timepts is required"):
        foc.step_info(foc.feedback(LEAD * plant))


def test_functions_that_need_an_fotf_say_so_for_irrational_models() -> None:
    L = foc.follc(1.0, 0.5, 0.1, 0.8) * G
    for fn in (foc.root_locus, foc.approximate):
        with pytest.raises(TypeError, match="irrational model FactorTF: this function needs"):
            fn(L)


def test_factor_tf_approximate_recovers_a_rational_factor() -> None:
    """2 (0.5 s + 1)/(0.05 s + 1) = (20 s + 40)/(s + 20) from the exact response."""
    tf = FactorTF(2.0, ((0.5, 1.0, 0.05, 1.0, 1.0),)).approximate(np.logspace(-2, 3, 200), 1, 1)
    num, den = tf.num[0][0], tf.den[0][0]
    np.testing.assert_allclose(num / den[0], [20.0, 40.0], rtol=1e-9)
    np.testing.assert_allclose(den / den[0], [1.0, 20.0], rtol=1e-9)
    C = foc.follc(2.0, 0.5, 0.1, 0.8)  # irrational: a 4th-order fit on a band, to ~1e-5
    w = np.logspace(-1, 2, 200)
    fit = C.approximate(w, 4, 4)
    import control

    rel = np.abs(np.asarray(control.evalfr(fit, 1j * w[100])) / C(1j * w[100]) - 1.0)
    assert rel < 1e-4
    with pytest.raises(ValueError):
        C.approximate(np.array([-1.0, 1.0]), 1, 1)


def test_a_gain_crossover_exactly_on_a_grid_node_is_found() -> None:
    """1/s as a FactorTF: |L(j 1)| = 1 at the grid node w = 1 (log|L| = 0 there gave
    no sign change and the crossover was lost: pm inf instead of 90)."""
    integ = FactorTF(1.0, ((0.0, 1.0, 1.0, 0.0, 1.0),))
    gm, pm, _wcg, wcp = foc.margin(integ)
    assert gm == math.inf and pm == pytest.approx(90.0, rel=1e-14) and wcp == 1.0
