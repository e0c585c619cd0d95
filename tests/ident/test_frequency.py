"""fit_fotf_frequency and fit_fotf_orders: recovery, conditioning, intervals, ill-posed fits."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.ident import IdentResult, fit_fotf_frequency, fit_fotf_orders
from focontrol.ident.frequency import _levy_step


def _randles(w: np.ndarray) -> np.ndarray:
    """Book §14.3 impedance, exact coefficients (docs/errata.md E14.3 convention)."""
    s = 1j * w
    r2 = math.sqrt(2.0)
    num = 100 * s**1.25 + r2 * s**0.75 + 10010 * s**0.5 + 100 * r2
    return num / (s**1.25 + r2 / 100 * s**0.75 + 0.1 * s**0.5)


def test_recovers_commensurate_model_to_rounding() -> None:
    w = np.logspace(-2, 2, 60)
    G = foc.fotf("(s^0.5 + 2)/(s + 3 s^0.5 + 1)")
    for method in ("levy", "sk", "vinagre"):
        r = fit_fotf_frequency(w, G.frequency_response(w), q=0.5, n=1, m=2, method=method)
        assert isinstance(r, IdentResult) and r.success, r.message
        got = [r.params[k] for k in ("a0", "a1", "b0", "b1")]
        np.testing.assert_allclose(got, [2.0, 1.0, 1.0, 3.0], rtol=1e-12)
        assert r.cost < 1e-24 and r.cond < 1e4
        assert r.model.isclose(G, rtol=1e-11)


def test_randles_q025_recovers_exact_coefficients() -> None:
    """Book §14.3: SK at q = 0.25, n = m = 5 on 201 points over 1e-5..1e5 Hz."""
    w = 2 * np.pi * np.logspace(-5, 5, 201)
    Z = _randles(w)
    r = fit_fotf_frequency(w, Z, q=0.25, n=5, weights=1 / np.abs(Z) ** 2)
    assert r.success, r.message
    r2 = math.sqrt(2.0)
    a_true = {"a0": 100 * r2, "a2": 10010.0, "a3": r2, "a5": 100.0}
    b_true = {"b2": 0.1, "b3": r2 / 100}
    # the book's tolerance is 1e-4 (non-zero) and 1e-6 max|coef| (spurious);
    # SK + the output-error polish reach rounding level
    for k, v in {**a_true, **b_true}.items():
        assert r.params[k] == pytest.approx(v, rel=1e-10), k
    amax = max(abs(r.params[f"a{k}"]) for k in range(6))
    for k in ("a1", "a4"):
        assert abs(r.params[k]) <= 1e-13 * amax
    for k in ("b0", "b1", "b4"):
        assert abs(r.params[k]) <= 1e-13
    assert "max relative error of the response" in r.message
    # q = 1 (integer order) is far worse at the same complexity
    r1 = fit_fotf_frequency(w, Z, q=1.0, n=4, weights=1 / np.abs(Z) ** 2)
    assert r1.cost > 1e6 * r.cost


def test_high_order_stays_accurate_where_monomials_fail() -> None:
    """n = m = 20 in s^0.5 over six decades: Arnoldi basis vs scaled monomials."""
    w = np.logspace(-3, 3, 400)
    b = np.real(np.poly(-np.logspace(-1.4, 1.4, 20)))[::-1]
    a = np.real(np.poly(-np.logspace(-1.3, 1.5, 20)))[::-1]
    lam = (1j * w) ** 0.5
    H = np.polynomial.polynomial.polyval(lam, a) / np.polynomial.polynomial.polyval(lam, b)
    wt = 1 / np.abs(H) ** 2
    r = fit_fotf_frequency(w, H, q=0.5, n=20, weights=wt, iterations=3)
    rel = np.max(np.abs(r.model.frequency_response(w) / H - 1))
    assert rel < 1e-4
    # the same Levy solve in the scaled monomial basis
    x = (1j * w / np.exp(np.mean(np.log(w)))) ** 0.5
    v = x[:, None] ** np.arange(21)
    cn, cd, _ = _levy_step(v, v, H, wt)
    mono = np.max(np.abs((v @ cn) / (v @ cd) / H - 1))
    assert mono > 100 * rel
    # Arnoldi-basis response itself (before the monomial conversion) is far better
    assert "max relative error" in r.message


def test_free_q_is_estimated() -> None:
    w = np.logspace(-2, 2, 80)
    G = foc.fotf("1/(s^1.4 + 2 s^0.7 + 1)")
    r = fit_fotf_frequency(w, G.frequency_response(w), q=None, n=0, m=2)
    assert r.success, r.message
    assert r.params["q"] == pytest.approx(0.7, abs=1e-7)
    assert r.params["b1"] == pytest.approx(2.0, rel=1e-6)
    assert "q" in r.ci


def test_overparametrized_fit_is_flagged() -> None:
    w = np.logspace(-2, 2, 60)
    G = foc.fotf("(s^0.5 + 2)/(s + 3 s^0.5 + 1)")
    r = fit_fotf_frequency(w, G.frequency_response(w), q=0.5, n=3, m=3)
    assert not r.success
    assert "numerically singular" in r.message and "lower n and m" in r.message


def test_too_few_points_and_bad_input() -> None:
    w = np.logspace(-1, 1, 3)
    H = 1 / (1j * w + 1)
    with pytest.raises(ValueError, match="too few points"):
        fit_fotf_frequency(w, H, q=1.0, n=3, m=3)
    with pytest.raises(ValueError, match="w must be > 0"):
        fit_fotf_frequency([-1.0, 1.0], [1, 1], q=1.0, n=0, m=0)
    with pytest.raises(ValueError, match="repeated"):
        fit_fotf_frequency([1.0, 1.0, 2.0], [1, 1, 1], q=1.0, n=0, m=0)
    with pytest.raises(ValueError, match="H must have shape"):
        fit_fotf_frequency(w, H[:2], q=1.0, n=0, m=1)
    with pytest.raises(ValueError, match="method"):
        fit_fotf_frequency(w, H, q=1.0, n=0, m=1, method="prony")
    with pytest.raises(ValueError, match="q must be"):
        fit_fotf_frequency(w, H, q=-0.5, n=0, m=1)
    with pytest.raises(ValueError, match="weights must be >= 0"):
        fit_fotf_frequency(w, H, q=1.0, n=0, m=1, weights=[1, -1, 1])
    with pytest.raises(ValueError, match="q_bounds"):
        fit_fotf_frequency(w, H, q=None, n=0, m=1, q_bounds=(1.0,))


def _coverage_linear(trials: int, seed: int) -> float:
    """Linear-in-parameters model (m = 0): exact t intervals."""
    rng = np.random.default_rng(seed)
    w = np.logspace(-1, 1, 30)
    lam = (1j * w) ** 0.5
    a = np.array([1.0, -0.5, 0.25])
    H0 = np.polynomial.polynomial.polyval(lam, a)
    hits = 0
    total = 0
    for _ in range(trials):
        noise = 0.01 * (rng.standard_normal(w.size) + 1j * rng.standard_normal(w.size))
        r = fit_fotf_frequency(w, H0 + noise, q=0.5, n=2, m=0, method="levy")
        for k in range(3):
            lo, hi = r.ci[f"a{k}"]
            hits += lo <= a[k] <= hi
            total += 1
    return hits / total


def test_interval_coverage_linear_case() -> None:
    assert abs(_coverage_linear(100, 1) - 0.95) < 0.04


@pytest.mark.slow
def test_interval_coverage_linear_case_large() -> None:
    assert abs(_coverage_linear(2000, 2) - 0.95) < 0.01


def _coverage_sk(trials: int, seed: int) -> float:
    """Rational model, SK + Gauss-Newton polish: asymptotic intervals."""
    rng = np.random.default_rng(seed)
    w = np.logspace(-2, 2, 50)
    H0 = foc.fotf("(s^0.5 + 2)/(s + 3 s^0.5 + 1)").frequency_response(w)
    true = {"a0": 2.0, "a1": 1.0, "b0": 1.0, "b1": 3.0}
    hits = total = 0
    for _ in range(trials):
        e = 0.002 * (rng.standard_normal(w.size) + 1j * rng.standard_normal(w.size))
        r = fit_fotf_frequency(w, H0 * (1 + e), q=0.5, n=1, m=2, weights=1 / np.abs(H0) ** 2)
        for k, v in true.items():
            lo, hi = r.ci[k]
            hits += lo <= v <= hi
            total += 1
    return hits / total


def test_interval_coverage_sk() -> None:
    # 100 trials of 4 correlated intervals: sampling std about 2.2 %
    assert abs(_coverage_sk(100, 7) - 0.95) < 0.07


@pytest.mark.slow
def test_interval_coverage_sk_large() -> None:
    assert abs(_coverage_sk(1000, 8) - 0.95) < 0.015


def test_orders_recovered_by_variable_projection() -> None:
    w = np.logspace(-2, 3, 100)
    G = foc.fotf("(0.5s^0.7+2)/(0.8s^2.2+0.5s^0.9+1)")
    r = fit_fotf_orders(w, G.frequency_response(w), num_orders=[0.6, 0], den_orders=[2, 1, 0])
    assert r.success, r.message
    assert r.params["beta0"] == pytest.approx(0.7, abs=1e-10)
    assert r.params["gamma0"] == pytest.approx(2.2, abs=1e-10)
    assert r.params["gamma1"] == pytest.approx(0.9, abs=1e-10)
    assert r.model.isclose(G, rtol=1e-9)


def _coverage_orders(trials: int, seed: int) -> float:
    rng = np.random.default_rng(seed)
    w = np.logspace(-2, 2, 60)
    G = foc.fotf("2/(0.8s^1.6+0.5s^0.7+1)")
    H = G.frequency_response(w)
    true = {"a0": 2.5, "b1": 0.625, "b2": 1.25, "gamma0": 1.6, "gamma1": 0.7}
    hits = total = 0
    for _ in range(trials):
        e = 0.01 * (rng.standard_normal(w.size) + 1j * rng.standard_normal(w.size))
        r = fit_fotf_orders(w, H * (1 + e), num_orders=[0], den_orders=[1.5, 0.8, 0],
                            weights=1 / np.abs(H) ** 2)  # fmt: skip
        for k, v in true.items():
            lo, hi = r.ci[k]
            hits += lo <= v <= hi
            total += 1
    return hits / total


def test_interval_coverage_free_orders() -> None:
    assert abs(_coverage_orders(30, 3) - 0.95) < 0.06


@pytest.mark.slow
def test_interval_coverage_free_orders_large() -> None:
    assert abs(_coverage_orders(400, 4) - 0.95) < 0.02


def test_orders_bad_input() -> None:
    w = np.logspace(-1, 1, 20)
    H = 1 / (1j * w + 1)
    with pytest.raises(ValueError, match="den_orders must be distinct"):
        fit_fotf_orders(w, H, num_orders=[0], den_orders=[1, 1])
    with pytest.raises(ValueError, match="num_orders must be >= 0"):
        fit_fotf_orders(w, H, num_orders=[-1], den_orders=[1, 0])
    with pytest.raises(TypeError, match="free must be a bool"):
        fit_fotf_orders(w, H, num_orders=[0], den_orders=[1, 0], free=1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="too few points"):
        fit_fotf_orders(w[:1], H[:1], num_orders=[0], den_orders=[1, 0])


def test_indistinguishable_orders_are_not_identifiable() -> None:
    w = np.logspace(-2, 2, 40)
    G = foc.fotf("1/(s^0.5+1)")
    r = fit_fotf_orders(w, G.frequency_response(w), num_orders=[0], den_orders=[0.5, 0.4, 0])
    # the data need one non-constant term: the second's coefficient is 0 and
    # its order then has no effect at all
    assert not r.success and "not identifiable" in r.message
    assert r.stderr["gamma1"] == float("inf")
    assert abs(r.params["b1"]) < 1e-12


def _coverage_free_q(trials: int, seed: int) -> float:
    rng = np.random.default_rng(seed)
    w = np.logspace(-2, 2, 80)
    H0 = foc.fotf("1/(s^1.4 + 2 s^0.7 + 1)").frequency_response(w)
    true = {"a0": 1.0, "b0": 1.0, "b1": 2.0, "q": 0.7}
    hits = total = 0
    for _ in range(trials):
        e = 0.003 * (rng.standard_normal(w.size) + 1j * rng.standard_normal(w.size))
        r = fit_fotf_frequency(w, H0 * (1 + e), q=None, n=0, m=2, weights=1 / np.abs(H0) ** 2)
        for k, v in true.items():
            lo, hi = r.ci[k]
            hits += lo <= v <= hi
            total += 1
    return hits / total


@pytest.mark.slow
def test_interval_coverage_free_q() -> None:
    assert abs(_coverage_free_q(300, 9) - 0.95) < 0.025
