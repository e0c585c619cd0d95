"""Tests of focontrol.analysis.exact_response (Mittag-Leffler partial fractions)."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

import focontrol as foc
from focontrol.analysis import MLPartialFractions, ml_partial_fractions, ml_response
from tests._eoc import observed_order
from tests.analysis._refs import ml_mp, talbot

pytest.importorskip("focontrol.special.mittag_leffler")

EX7 = "(s^1.2 + 3s^0.4 + 5)/(s^1.6 + 10s^1.2 + 35s^0.8 + 50s^0.4 + 24)"
EX8 = "1/(s^1.2 + 5s^0.9 + 9s^0.6 + 7s^0.3 + 2)"
EX9 = "1/(s^0.8 + 0.75s^0.4 + 0.9)"


def _terms(pf: MLPartialFractions) -> dict[tuple[float, int], complex]:
    return {
        (round(p.real, 8), int(k)): complex(r)
        for r, p, k in zip(pf.residues, pf.poles, pf.powers, strict=True)
    }


def test_ml_partial_fractions_book_example7() -> None:
    # Book §13.1.4 Example 7: 71/6/(l+4) - 31/2/(l+3) + 9/2/(l+2) + 1/6/(l+1)
    pf = ml_partial_fractions(foc.fotf(EX7))
    assert pf.q == pytest.approx(0.4)
    terms = _terms(pf)
    expected = {(-4.0, 1): 71 / 6, (-3.0, 1): -31 / 2, (-2.0, 1): 9 / 2, (-1.0, 1): 1 / 6}
    for key, r in expected.items():
        assert terms[key] == pytest.approx(r, abs=1e-10)
    assert pf.direct.size == 0


def test_ml_partial_fractions_book_example8_corrected() -> None:
    # spec ch13 §4 item 9: -1/(l+2) (book prints +), + 1/(l+1) - 1/(l+1)^2 + 1/(l+1)^3
    pf = ml_partial_fractions(foc.fotf(EX8))
    terms = _terms(pf)
    expected = {(-2.0, 1): -1.0, (-1.0, 1): 1.0, (-1.0, 2): -1.0, (-1.0, 3): 1.0}
    assert set(terms) == set(expected)
    for key, r in expected.items():
        assert terms[key] == pytest.approx(r, abs=1e-8)
    assert "max_power=3" in repr(pf)


def test_ml_partial_fractions_direct_part() -> None:
    pf = ml_partial_fractions(foc.fotf("(s + 3s^0.5 + 4)/(s^0.5 + 1)"))
    # (l^2 + 3 l + 4)/(l + 1) = l + 2 + 2/(l + 1)
    np.testing.assert_allclose(pf.direct, [2.0, 1.0], atol=1e-13)
    assert complex(pf.residues[0]) == pytest.approx(2.0)


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.8, 1.0, 1.5])
def test_ml_response_step_closed_form(alpha: float) -> None:
    G = foc.FOTF([1.0], [0.0], [1.0, 1.0], [alpha, 0.0])
    t = np.array([0.0, 0.25, 1.0, 3.0])
    y = ml_response(G, t)
    ref = [0.0] + [1.0 - ml_mp(-(x**alpha), alpha) for x in t[1:]]  # Book eq. (13.24)
    np.testing.assert_allclose(y, ref, atol=1e-12)
    yi = ml_response(G, t, kind="impulse")
    refi = [x ** (alpha - 1) * ml_mp(-(x**alpha), alpha, alpha) for x in t[1:]]
    np.testing.assert_allclose(yi[1:], refi, rtol=1e-11)
    assert yi[0] == (math.inf if alpha < 1 else (1.0 if alpha == 1.0 else 0.0))


@pytest.mark.parametrize("model", [EX7, EX8, EX9], ids=["ex7", "ex8-repeated", "ex9-complex"])
@pytest.mark.parametrize("kind", ["step", "impulse", "ramp"])
def test_ml_response_book_examples_against_talbot(model: str, kind: str) -> None:
    G = foc.fotf(model)
    m = {"impulse": 0, "step": 1, "ramp": 2}[kind]
    t = np.array([0.3, 1.0, 2.0])
    y = ml_response(G, t, kind=kind)
    g = _g(model)
    ref = talbot(lambda s: g(s) / s**m, t)
    np.testing.assert_allclose(y, ref, rtol=1e-10, atol=1e-13)


def _g(model: str):  # mpmath-evaluable model (principal branch)
    import mpmath as mp

    table = {
        EX7: lambda s: (s**1.2 + 3 * s**0.4 + 5)
        / (s**1.6 + 10 * s**1.2 + 35 * s**0.8 + 50 * s**0.4 + 24),
        EX8: lambda s: 1 / (s**1.2 + 5 * s**0.9 + 9 * s**0.6 + 7 * s**0.3 + 2),
        EX9: lambda s: 1 / (s**0.8 + 0.75 * s**0.4 + 0.9),
    }
    f = table[model]
    return lambda s: f(mp.mpmathify(s))


def test_ml_response_book_example9_corrected_series() -> None:
    # spec ch13 §4 item 11: y = sum (-0.9)^k/k! t^{0.8(k+1)} E^{(k)}_{0.4, 1.8+0.4k}(-0.75 t^0.4)
    import mpmath as mp

    t = 1.5
    with mp.workdps(40):
        x = mp.mpf(-0.75) * mp.mpf(t) ** 0.4
        total = mp.mpf(0)
        for k in range(45):
            # k-th derivative of E_{0.4, b}: sum_j (j+1)_k x^j / Gamma(0.4 (j + k) + b)
            b = 1.8 + 0.4 * k
            dk = mp.fsum(
                mp.rf(j + 1, k) * x**j / mp.gamma(0.4 * (j + k) + b) for j in range(120)
            )
            total += (-0.9) ** k / mp.factorial(k) * mp.mpf(t) ** (0.8 * (k + 1)) * dk
    y = ml_response(foc.fotf(EX9), [t])
    assert y[0] == pytest.approx(float(total), abs=1e-12)


def test_ml_response_integer_orders_match_python_control() -> None:
    sys = control.tf([1, 3], [1, 4, 5, 2])  # (s+3)/((s+1)^2 (s+2)): a repeated pole
    G = foc.FOTF.from_control(sys)
    t = np.linspace(0, 6, 61)
    np.testing.assert_allclose(ml_response(G, t), control.step_response(sys, t).outputs, atol=1e-12)
    np.testing.assert_allclose(
        ml_response(G, t, kind="impulse"), control.impulse_response(sys, t).outputs, atol=1e-12
    )


def test_ml_response_exact_vs_gl_observed_order() -> None:
    G = foc.fotf(EX8)
    tf = 2.0
    exact = ml_response(G, [tf])[0]
    hs, errs = [], []
    for n in (101, 201, 401):
        t = np.linspace(0.0, tf, n)
        y = foc.step_response(G, t, method="gl", order=2).outputs
        hs.append(t[1])
        errs.append(abs(y[-1] - exact))
    assert observed_order(hs, errs) >= 1.75


def test_ml_response_delay_and_direct_term() -> None:
    G = foc.fotf("(s^0.5 + 2)/(s^0.5 + 1)") * foc.fotf("exp(-0.5s)")
    t = np.array([0.0, 0.4, 0.5, 1.5])
    y = ml_response(G, t)
    # 1 + 1/(s(s^0.5 + 1)) shifted by 0.5
    assert y[0] == 0.0 and y[1] == 0.0
    assert y[2] == pytest.approx(1.0)
    assert y[3] == pytest.approx(2.0 - ml_mp(-1.0, 0.5), abs=1e-12)


def test_ml_response_warns_for_delta() -> None:
    with pytest.warns(foc.FocontrolWarning, match="Dirac delta"):
        y = ml_response(foc.fotf("(s + 2)/(s + 1)"), [0.0, 1.0], kind="impulse")
    assert y[1] == pytest.approx(math.exp(-1.0), abs=1e-14)


def test_ml_partial_fractions_rejects_sys() -> None:
    with pytest.raises(TypeError, match="sys must be an FOTF"):
        ml_partial_fractions("1/(s+1)")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="sys must be commensurate"):
        ml_partial_fractions(foc.fotf("1/(s^1.41421356 + s^0.5 + 1)"))
    with pytest.raises(ValueError, match="sys must be commensurate"):
        ml_partial_fractions(foc.feedback(foc.fotf("exp(-1s)/(s + 1)")))


def test_ml_response_rejects_kind_and_timepts() -> None:
    G = foc.fotf("1/(s + 1)")
    with pytest.raises(ValueError, match="kind must be one of"):
        ml_response(G, [1.0], kind="pulse")
    with pytest.raises(ValueError, match="timepts must be >= 0"):
        ml_response(G, [-1.0])
    with pytest.raises(ValueError, match="timepts must contain only finite"):
        ml_response(G, [np.nan])


@pytest.mark.parametrize(
    ("model", "value"),
    [
        pytest.param("1/(0.8s^2.2 + 0.5s^0.9 + 1)", 0.0, id="relorder-2.2-q0.1"),
        pytest.param("1/(s^2.2 + s^0.1 + 1)", 0.0, id="relorder-2.2"),
        pytest.param("1/(s^0.5 + 1)^3", 0.0, id="relorder-1.5-repeated"),
        pytest.param("(s^0.5 + 1)/(s^1.5 + 0.5s^0.5 + 1)", 1.0, id="relorder-1"),
        pytest.param("(3s^0.2 + 2)/(2s^1.2 + 1)", 1.5, id="relorder-1-q0.2"),
        pytest.param("1/(s^0.5 + 1)", math.inf, id="relorder-0.5"),
        pytest.param("-1/(s^0.5 + 1)^2 - 1/(s^0.3 + 2)", -math.inf, id="relorder-0.3"),
    ],
)
def test_ml_response_impulse_value_at_zero(model: str, value: float) -> None:
    # issue 10 item 2: g(0+) = kappa t^(rho-1)/Gamma(rho) at 0: 0 for relative
    # order rho > 1, kappa for rho = 1, +-inf below; the cancelling singular
    # terms of the partial fractions must not leave inf behind
    G = foc.fotf(model)
    y = ml_response(G, [0.0, 1e-12], kind="impulse")
    if math.isfinite(value):
        assert y[0] == pytest.approx(value, rel=1e-12, abs=1e-300)
        assert y[1] == pytest.approx(value, abs=0.01)  # continuous from the right
    else:
        assert y[0] == value
