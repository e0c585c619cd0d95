"""Tests of focontrol.lti.fotf: construction, algebra, evaluation, poles (Book §13.2)."""

from __future__ import annotations

import json
import math

import control
import numpy as np
import pytest
from hypothesis import given, settings

import focontrol
from focontrol import NumericalError
from focontrol.lti import FOTF, FPoly, feedback, fotf

from .strategies import S_POINTS, fotfs


def _pow(s: np.ndarray, a: float) -> np.ndarray:
    return np.exp(a * np.log(np.asarray(s, dtype=complex)))


# ----------------------------------------------------------------- Book Ch. 13
def test_book_ex10_display_has_fraction_bar_and_delay() -> None:
    # Book Example 13.10; the listing printed spaces for the bar (docs/errata.md E13.13)
    G = FOTF([0.8, 2], [1.2, 0], [1.1, 1.9, 0.4], [1.8, 0.5, 0], 0.5)
    lines = str(G).split("\n")
    assert lines[0].strip() == "0.8s^1.2 + 2"
    assert set(lines[1]) == {"-"}
    assert lines[2].strip() == "1.1s^1.8 + 1.9s^0.5 + 0.4"
    assert lines[3] == "* exp(-0.5s)"
    assert repr(G) == "(0.8s^1.2 + 2)/(1.1s^1.8 + 1.9s^0.5 + 0.4)*exp(-0.5s)"


def test_book_ex11_fopid_algebra() -> None:
    # Book Example 13.11: 5 + 2 s^-0.2 + 3 s^0.6 = (3s^0.8 + 5s^0.2 + 2)/s^0.2
    s = fotf("s")
    Gc = 5 + 2 * s ** (-0.2) + 3 * s**0.6
    assert Gc.num == FPoly([3, 5, 2], [0.8, 0.2, 0])
    assert Gc.den == FPoly([1], [0.2])
    assert repr(Gc) == "(3s^0.8 + 5s^0.2 + 2)/(s^0.2)"


def test_book_ex12_product_of_factors() -> None:
    # Book Example 13.12, with s = fotf('s') (the book writes tf('s'), docs/errata.md E13.19)
    s = FOTF.s
    G = (s**0.3 + 3) ** 2 / (s**0.2 + 2) / (s**0.4 + 4) / (s**0.4 + 3)
    assert G.num.isclose(FPoly([1, 6, 9], [0.6, 0.3, 0]), rtol=1e-15)
    assert G.den.isclose(FPoly([1, 2, 7, 14, 12, 24], [1, 0.8, 0.6, 0.4, 0.2, 0]), rtol=1e-15)
    assert G.den.orders.tolist() == [1.0, 0.8, 0.6, 0.4, 0.2, 0.0]


def test_book_ex13_feedback() -> None:
    # Book Example 13.13; MATLAB's fotf(a, na, b, nb) lists the denominator first
    G = FOTF([0.8, 2], [1.2, 0], [1.1, 0.8, 1.9, 0.4], [1.8, 1.3, 0.5, 0])
    Gc = FOTF([1.2, 1.5], [0.72, 0.33], [3], [0.8])
    GG = feedback(G * Gc, 1)
    assert GG.num.isclose(FPoly([0.96, 1.2, 2.4, 3], [1.59, 1.2, 0.39, 0]), rtol=1e-14)
    assert GG.den.isclose(
        FPoly(
            [3.3, 2.4, 0.96, 1.2, 5.7, 1.2, 2.4, 3], [2.27, 1.77, 1.59, 1.2, 0.97, 0.47, 0.39, 0]
        ),
        rtol=1e-14,
    )
    g = G(S_POINTS) * Gc(S_POINTS)
    np.testing.assert_allclose(GG(S_POINTS), g / (1 + g), rtol=1e-12)


# ---------------------------------------------------- MATLAB bugs not copied
def test_plus_accepts_different_delays() -> None:
    # MATLAB plus: 'cannot handle different delays'
    G = fotf("exp(-0.5s)/(s+1)") + fotf("exp(-0.2s)/(s^0.5+2)")
    s = S_POINTS
    ref = np.exp(-0.5 * s) / (s + 1) + np.exp(-0.2 * s) / (_pow(s, 0.5) + 2)
    np.testing.assert_allclose(G(s), ref, rtol=1e-13)
    assert G.delay == pytest.approx(0.2)


def test_division_by_delayed_model_is_exact() -> None:
    # MATLAB mrdivide gives a negative delay with a wrong warning (docs/errata.md E13.17)
    G = fotf("1/(s+1)") / fotf("exp(-0.5s)/(s+2)")
    np.testing.assert_allclose(
        G(S_POINTS), (S_POINTS + 2) / (S_POINTS + 1) * np.exp(0.5 * S_POINTS)
    )
    assert G.delay == 0.0 and not G.is_causal()


def test_real_power_of_monomial_keeps_coefficient() -> None:
    # MATLAB mpower turns (2s)^0.5 into s^0.5 (docs/errata.md E13.16)
    G = (2 * FOTF.s) ** 0.5
    assert FOTF([math.sqrt(2)], [0.5]) == G
    with pytest.raises(ValueError, match="non-integer power"):
        (FOTF.s + 1) ** 0.5


# ---------------------------------------------------------- evaluation
def test_fotf_call_matches_closed_form() -> None:
    G = fotf("(s^0.5+1)/(0.8s^2.2+0.5s^0.9+1)")
    ref = (_pow(S_POINTS, 0.5) + 1) / (0.8 * _pow(S_POINTS, 2.2) + 0.5 * _pow(S_POINTS, 0.9) + 1)
    np.testing.assert_allclose(G(S_POINTS), ref, rtol=1e-14)


def test_fotf_call_at_zero_uses_limit() -> None:
    assert fotf("1/s")(0.0) == complex(math.inf, 0)
    assert fotf("(s+2)/(s+1)")(0.0) == 2.0
    assert fotf("s^0.5/(s+1)")(0.0) == 0.0


def test_fotf_frequency_response() -> None:
    G = fotf("1/(s^1.5+1)")
    w = np.logspace(-2, 2, 7)
    ref = 1 / ((w**1.5) * np.exp(1j * 1.5 * np.pi / 2) + 1)
    np.testing.assert_allclose(G.frequency_response(w), ref, rtol=1e-14)


def test_fotf_frequency_response_rejects_omega() -> None:
    with pytest.raises(ValueError, match="omega must be >= 0"):
        fotf("s").frequency_response([-1.0, 1.0])
    with pytest.raises(ValueError, match="omega"):
        fotf("s").frequency_response([math.nan])


# -------------------------------------------------------- python-control parity
INTEGER_SYSTEMS = [
    ([1, 2], [1, 4, 5, 2]),
    ([2, 0, 1], [1, 3, 3, 1]),
    ([1], [1, 0.4, 1]),
    ([3, -1], [1, 2, 0]),
    ([1, 1, 1], [1, 0, 0, 0]),
]


@pytest.mark.parametrize(("num", "den"), INTEGER_SYSTEMS)
def test_fotf_parity_with_control(num: list[float], den: list[float]) -> None:
    G = FOTF(num, None, den, None)
    T = control.tf(num, den)
    s = S_POINTS
    np.testing.assert_allclose(G(s), T(s), rtol=1e-12)
    # a triple pole is only accurate to ~eps^(1/3) in both libraries
    tol = 1e-4 if num == [2, 0, 1] else 1e-7
    np.testing.assert_allclose(np.sort_complex(G.poles()), np.sort_complex(T.poles()), atol=tol)
    np.testing.assert_allclose(np.sort_complex(G.zeros()), np.sort_complex(T.zeros()), atol=1e-7)
    dc = float(np.real(T.dcgain()))
    assert G.dcgain() == pytest.approx(dc, rel=1e-12) or (math.isinf(dc) and math.isinf(G.dcgain()))
    H = FOTF([1, 3], None, [1, 5], None)
    F = feedback(G, H)
    Tf = control.feedback(T, control.tf([1, 3], [1, 5]))
    np.testing.assert_allclose(F(s), Tf(s), rtol=1e-11)
    np.testing.assert_allclose(np.sort_complex(F.poles()), np.sort_complex(Tf.poles()), atol=1e-6)
    assert FOTF.from_control(G.to_control()) == G.simplify()


def test_fotf_to_control_rejects_fractional_and_delay() -> None:
    with pytest.raises(ValueError, match="integer orders"):
        fotf("1/(s^0.5+1)").to_control()
    with pytest.raises(ValueError, match="delay"):
        fotf("exp(-s)/(s+1)").to_control()


def test_fotf_from_control_rejects_sys() -> None:
    with pytest.raises(TypeError, match=r"sys must be a control\.TransferFunction"):
        FOTF.from_control(1.0)
    with pytest.raises(ValueError, match="SISO"):
        FOTF.from_control(control.tf([[[1], [1]]], [[[1, 1], [1, 2]]]))
    with pytest.raises(ValueError, match="continuous-time"):
        FOTF.from_control(control.tf([1], [1, 0.5], 0.1))


def test_fotf_from_control_statespace() -> None:
    ss = control.ss([[-1.0]], [[1.0]], [[2.0]], [[0.0]])
    assert FOTF.from_control(ss) == fotf("2/(s+1)")


def test_fotf_operators_accept_control_tf() -> None:
    G = fotf("1/s^0.5") * control.tf([1], [1, 1])
    assert fotf("1/(s^1.5+s^0.5)") == G


# ------------------------------------------------------------------- dcgain
@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(s+2)/(s^2+3s+4)", 0.5),
        ("1/s", math.inf),
        ("-1/s^0.5", -math.inf),
        ("2/(s^1.5 - s^0.5)", -math.inf),
        ("s^0.3/(s+1)", 0.0),
        ("(1-exp(-s))/s", 1.0),  # 1 - exp(-s) ~ s near 0
        ("(1-exp(-2s))/(s^2+s)", 2.0),
        ("3exp(-0.5s)/(s^0.5+2)", 1.5),
    ],
)
def test_fotf_dcgain(text: str, expected: float) -> None:
    assert fotf(text).dcgain() == pytest.approx(expected, rel=1e-12)


def test_fotf_dcgain_zero_model() -> None:
    assert FOTF(0.0).dcgain() == 0.0


# ------------------------------------------------------ poles and zeros
def test_poles_book_ch2_ex1_no_structural_roots() -> None:
    # Book §2.3.2.3 Example 1: closed loop of 1/(s^(2/3) - s^(1/2) + 1/2) with K = 1,
    # Q(lambda) = lambda^4 - lambda^3 + 3/2, lambda = s^(1/6): no principal-sheet root
    F = feedback(FOTF([1.0], [0.0], [1, -1, 0.5], [2 / 3, 0.5, 0]))
    cf = F.commensurate_order()
    assert cf.success and cf.q == pytest.approx(1 / 6, rel=1e-15)
    np.testing.assert_allclose(cf.den, [1, -1, 0, 0, 1.5], atol=1e-15)
    lam = np.roots(cf.den)
    # book: 1.0891 +- j0.6923 and -0.5891 +- j0.7441
    np.testing.assert_allclose(np.sort(np.abs(lam)), [0.9491, 0.9491, 1.2905, 1.2905], atol=1e-4)
    assert F.poles().size == 0


def test_poles_book_ch2_ex2_corrected() -> None:
    # Book §2.3.2.3 Example 2 with the errata (docs/errata.md E1.1):
    # closed-loop poles (1 +- j1.1180)^2 = -0.25 +- j2.2361, open loop (1 +- j0.5)^2
    G = FOTF([1.0], [0.0], [1, -2, 1.25], [1, 0.5, 0])
    np.testing.assert_allclose(G.poles(), [0.75 - 1j, 0.75 + 1j], atol=1e-13)
    P = feedback(G).poles()
    np.testing.assert_allclose(
        P, [-0.25 - 1j * math.sqrt(5), -0.25 + 1j * math.sqrt(5)], atol=1e-13
    )
    np.testing.assert_allclose(np.abs(P), 2.25, atol=1e-13)
    np.testing.assert_allclose(np.abs(np.angle(P)), 1.6821, atol=1e-4)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1/(s^0.5+1)", []),  # lambda = -1, |arg| = pi > q pi: no structural root
        ("1/(s^2+1)", [-1j, 1j]),  # q = 2: one lambda-root, two s-roots
        ("1/(s^1.5+1)", [np.exp(-2j * np.pi / 3), np.exp(2j * np.pi / 3)]),
        # s^0.5 (s + 1): lambda = +-j maps to arg s = +-pi, the root s = -1 on the cut
        ("1/(s^1.5 + s^0.5)", [-1, 0]),
        ("1/(s^3 + s^2)", [-1, 0, 0]),
        ("1/(s^3 + 1)", [-1, np.exp(-1j * np.pi / 3), np.exp(1j * np.pi / 3)]),
        ("1/(s^(2/3) + 1)", []),  # lambda = s^(1/3) = +-j: arg s = +-3pi/2
    ],
)
def test_poles_branch_mapping(text: str, expected: list[complex]) -> None:
    G = fotf(text)
    got = G.poles()
    np.testing.assert_allclose(
        np.sort_complex(got), np.sort_complex(np.array(expected, complex)), atol=1e-12
    )
    # independent check: every pole is a root of the denominator
    nz = got[got != 0]
    if nz.size:
        assert np.all(np.abs(G.den(nz)) < 1e-10)


def test_poles_are_roots_on_principal_sheet_for_low_q() -> None:
    G = fotf("1/(s^2.3 + 0.7s^1.1 + 2s^0.4 + 0.3)")  # q = 0.1, degree 23
    P = G.poles()
    assert P.size > 0
    assert np.all(np.abs(np.angle(P)) < np.pi)
    np.testing.assert_allclose(G.den(P), 0, atol=1e-11)


def test_zeros_principal_sheet() -> None:
    G = fotf("(s - 2s^0.5 + 1.25)/(s^2+1)")
    np.testing.assert_allclose(G.zeros(), [0.75 - 1j, 0.75 + 1j], atol=1e-13)


def test_poles_rejects_loop_delay_and_noncommensurate() -> None:
    with pytest.raises(ValueError, match="loop delay"):
        feedback(fotf("exp(-s)/(s+1)")).poles()
    g = FOTF([1.0], [0.0], [1, 1, 1], [math.sqrt(2), 1, 0])
    with pytest.raises(NumericalError, match="not commensurate"):
        g.poles(method="companion")
    # the principal-sheet route needs no base order: s^sqrt(2) + s + 1 = 0
    p = g.poles()
    assert p.size == 2 and p[0] == np.conj(p[1])
    np.testing.assert_allclose(g.den(p), 0, atol=1e-13)


def test_poles_ignore_overall_delay() -> None:
    np.testing.assert_allclose(fotf("exp(-2s)/(s+3)").poles(), [-3.0])


# ------------------------------------------------------ commensurate order
def test_commensurate_order_rounds_not_truncates() -> None:
    # MATLAB isstable: fix(0.29/0.01) = 28 (docs/errata.md E13.21)
    G = FOTF([1.0], [0.0], [1, 1, 1, 1], [1.13, 0.57, 0.29, 0])
    cf = G.commensurate_order()
    assert cf.success and cf.q == pytest.approx(0.01, rel=1e-15)
    assert cf.den_degree == 113
    assert cf.den[113 - 57] == 1.0 and cf.den[113 - 29] == 1.0


def test_commensurate_order_irrational_base() -> None:
    G = FOTF([1.0], [0.0], [1, 2, 1], [math.pi / 2, math.pi / 4, 0])
    cf = G.commensurate_order()
    assert cf.success and cf.q == pytest.approx(math.pi / 4, rel=1e-14)
    np.testing.assert_array_equal(cf.den, [1.0, 2.0, 1.0])


def test_commensurate_order_failures_have_reasons() -> None:
    nc = FOTF([1.0], [0.0], [1, 1, 1], [math.sqrt(2), 1, 0]).commensurate_order()
    assert not nc.success and nc.q is None and "not commensurate" in nc.message
    deg = FOTF([1.0], [0.0], [1, 1, 1], [2.001, 1, 0]).commensurate_order()
    assert not deg.success and "2001" in deg.message and "max_degree" in deg.message
    ld = feedback(fotf("exp(-s)/(s+1)")).commensurate_order()
    assert not ld.success and "delay" in ld.message
    ok = fotf("exp(-s)/(s^0.5+1)").commensurate_order()
    assert ok.success and ok.delay == 1.0


def test_commensurate_order_rejects_args() -> None:
    G = fotf("1/(s^0.5+1)")
    with pytest.raises(ValueError, match="tol"):
        G.commensurate_order(tol=-1.0)
    with pytest.raises(ValueError, match="max_denominator"):
        G.commensurate_order(max_denominator=0)
    with pytest.raises(TypeError, match="max_degree"):
        G.commensurate_order(max_degree=1.5)  # type: ignore[arg-type]


# ---------------------------------------------------------- algebra
@settings(max_examples=80, deadline=None)
@given(fotfs(delays=True), fotfs(delays=True))
@np.errstate(all="ignore")
def test_fotf_algebra_pointwise(G: FOTF, H: FOTF) -> None:
    s = S_POINTS
    g, h = G(s), H(s)
    for res, ref in [(G * H, g * h), (G + H, g + h), (G - H, g - h), (G / H, g / h)]:
        np.testing.assert_allclose(res(s), ref, rtol=1e-8, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(fotfs(delays=True))
def test_fotf_to_dict_roundtrip(G: FOTF) -> None:
    d = json.loads(json.dumps(G.to_dict()))
    assert FOTF.from_dict(d) == G
    assert repr(FOTF.from_dict(d)) == repr(G)


def test_fotf_scalar_operators() -> None:
    G = fotf("1/(s+1)")
    assert 2 * G == G * 2 == fotf("2/(s+1)")
    assert G + 1 == 1 + G == fotf("(s+2)/(s+1)")
    assert fotf("s/(s+1)") == 1 - G
    assert fotf("s+1") == 1 / G
    assert fotf("-1/(s+1)") == -G
    assert np.float64(2) * G == 2 * G
    assert fotf("1/(s^2+2s+1)") == G**2
    assert fotf("s+1") == G**-1
    assert G**0 == 1


def test_fotf_operators_return_notimplemented() -> None:
    G = fotf("s")
    for bad in ["a", [1, 2], object(), 1j]:
        with pytest.raises(TypeError):
            G + bad  # type: ignore[operator]
        with pytest.raises(TypeError):
            bad * G  # type: ignore[operator]


def test_fotf_division_by_zero_model() -> None:
    with pytest.raises(ZeroDivisionError):
        fotf("s") / FOTF(0.0)
    with pytest.raises(ZeroDivisionError):
        1 / FOTF(0.0)
    with pytest.raises(ZeroDivisionError):
        FOTF(0.0) ** -1


def test_fotf_equality_semantics() -> None:
    s = FOTF.s
    assert s * s / s == s  # structural after simplify
    assert FOTF([1.0], [1.3], [1.0, 1.0], [2.3, 0.3]) == fotf("s/(s^2+1)")
    assert fotf("2") == 2 and fotf("2") != 3
    assert fotf("exp(-s)/(s+1)") != fotf("1/(s+1)")
    assert hash(s * s / s) == hash(s)
    assert fotf("1/(s+1)") != "1/(s+1)"
    # scale matters for ==, not for isclose
    G = FOTF([2.0], [0.0], [2.0, 2.0], [1.0, 0.0])
    assert fotf("1/(s+1)") != G and G.isclose(fotf("1/(s+1)"))
    assert not G.isclose(fotf("1/(s+2)"))


def test_fotf_simplify_cancels_proportional_factors() -> None:
    G = fotf("(s^0.5+1)/(s^1.5+2)")
    H = G * (1 / G)
    assert H == 1
    assert (G * fotf("s^1.5+2")) == fotf("s^0.5+1")


def test_fotf_latex() -> None:
    assert fotf("(s^0.5+1)/(s^1.5+2)")._repr_latex_() == r"$\frac{s^{0.5} + 1}{s^{1.5} + 2}$"
    assert fotf("exp(-0.5s)/s")._repr_latex_() == r"$\frac{1}{s} e^{-0.5 s}$"


def test_fotf_is_stable_delegates_to_analysis(monkeypatch: pytest.MonkeyPatch) -> None:
    import focontrol.analysis as an

    seen = []

    def fake(sys: object) -> bool:
        seen.append(sys)
        return True

    monkeypatch.setattr(an, "is_stable", fake, raising=False)
    G = fotf("1/(s+1)")
    assert G.is_stable() is True
    assert seen == [G]


def test_fotf_properties() -> None:
    G = fotf("(s^0.5+1)/(s^1.5+2)*exp(-0.3s)")
    assert G.delay == G.ioDelay == 0.3
    assert G.relative_order() == 1.0 and G.is_strictly_proper() and G.is_proper()
    assert not G.is_integer_order() and not G.has_loop_delay() and G.is_causal()
    assert G.ninputs == G.noutputs == 1
    with pytest.raises(AttributeError):
        G.delay = 1.0  # type: ignore[misc]


def test_fotf_top_level_exports() -> None:
    assert focontrol.fotf is fotf and focontrol.FOTF is FOTF and focontrol.feedback is feedback


def test_python_control_style_constructor() -> None:
    assert FOTF([1, 2], None, [1, 3, 2]) == fotf("(s+2)/(s^2+3s+2)")
    assert FOTF(FPoly([1.0], [0.5])) == fotf("s^0.5")


# ---------------------------------------------------------- bad input
def test_fotf_rejects_num() -> None:
    with pytest.raises(ValueError, match="num must not contain NaN"):
        FOTF([math.nan], [0.0])
    with pytest.raises(ValueError, match="num must be finite"):
        FOTF([math.inf], [0.0])
    with pytest.raises(TypeError, match="num"):
        FOTF(["a"], [0.0])
    with pytest.raises(TypeError, match="num must be coefficients"):
        FOTF(None)  # type: ignore[arg-type]


def test_fotf_rejects_num_orders() -> None:
    with pytest.raises(ValueError, match="num_orders must not contain NaN"):
        FOTF([1.0], [math.nan])
    with pytest.raises(ValueError, match="num and num_orders must have the same length"):
        FOTF([1.0, 2.0], [0.0])
    with pytest.raises(ValueError, match="num_orders must be None"):
        FOTF(FPoly([1.0], [0.0]), [0.0])


def test_fotf_rejects_den() -> None:
    with pytest.raises(ValueError, match="den must not be zero"):
        FOTF([1.0], [0.0], [0.0], [0.0])
    with pytest.raises(ValueError, match="den must not contain NaN"):
        FOTF([1.0], [0.0], [math.nan], [0.0])


def test_fotf_rejects_den_orders() -> None:
    with pytest.raises(ValueError, match="den_orders must not contain NaN"):
        FOTF([1.0], [0.0], [1.0], [math.nan])
    with pytest.raises(ValueError, match="den and den_orders must have the same length"):
        FOTF([1.0], [0.0], [1.0, 1.0], [1.0])


def test_fotf_rejects_delay() -> None:
    with pytest.raises(ValueError, match=r"delay must be >= 0, got -0\.5"):
        FOTF([1.0], [0.0], delay=-0.5)
    with pytest.raises(ValueError, match="delay must be finite"):
        FOTF([1.0], [0.0], delay=math.nan)
    with pytest.raises(TypeError, match="delay must be a real number"):
        FOTF([1.0], [0.0], delay="1")  # type: ignore[arg-type]


def test_fotf_call_rejects_s() -> None:
    with pytest.raises(ValueError, match="s must contain only finite values"):
        fotf("s")(math.inf)


def test_fotf_pow_rejects_exponent() -> None:
    with pytest.raises(ValueError, match="exponent must be finite"):
        FOTF.s**math.inf
    with pytest.raises(TypeError):
        FOTF.s ** "2"  # type: ignore[operator]


def test_fotf_from_dict_rejects_data() -> None:
    with pytest.raises(TypeError, match="data must be a dict"):
        FOTF.from_dict("x")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="type"):
        FOTF.from_dict({"type": "FOSS", "version": 1})
    with pytest.raises(ValueError, match="version"):
        FOTF.from_dict({"type": "FOTF", "version": 99})
    with pytest.raises(ValueError, match="'den'"):
        FOTF.from_dict({"type": "FOTF", "version": 1, "num": {"coeffs": [1], "orders": [0]}})
    d = fotf("1/(s+1)").to_dict()
    d["delay"] = -1.0
    with pytest.raises(ValueError, match="delay must be >= 0"):
        FOTF.from_dict(d)


def test_fotf_isclose_rejects_other() -> None:
    with pytest.raises(TypeError, match="other must be an FOTF"):
        fotf("s").isclose("s")  # type: ignore[arg-type]


def test_poles_rejects_max_degree() -> None:
    G = FOTF([1.0], [0.0], [1, 1, 1], [0.3, 0.1, 0])  # q = 0.1, degree 3
    with pytest.raises(NumericalError, match="exceeds max_degree=2"):
        G.poles(max_degree=2)
    with pytest.raises(ValueError, match="max_degree must be >= 1"):
        G.zeros(max_degree=0)
