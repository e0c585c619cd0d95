"""solve_linear_fode: Lubich orders against closed forms and Laplace inversion."""

from __future__ import annotations

import math
import warnings

import mpmath as mp
import numpy as np
import pytest

import focontrol as foc
from focontrol.fode import solve_fode, solve_linear_fode

from .._eoc import observed_order


def _ml(alpha: float, beta: float, z: float) -> float:
    """E_{alpha,beta}(z) by its power series at 40 digits (|z| small here)."""
    with mp.workdps(40):
        return float(mp.nsum(lambda k: mp.mpf(z) ** k / mp.gamma(alpha * k + beta), [0, mp.inf]))


def _talbot(transform: object, t: float) -> float:
    """Inverse Laplace transform at 30 digits (mpmath Talbot contour)."""
    with mp.workdps(30):
        return float(mp.invertlaplace(transform, t, method="talbot"))


def _orders(den, den_orders, ref, *, t_end=1.0, steps=(50, 100, 200, 400), u=None, **kw):  # type: ignore[no-untyped-def]
    errs = []
    for n in steps:
        t = np.linspace(0.0, t_end, n + 1)
        inp = np.ones(n + 1) if u is None else u(t)
        res = solve_linear_fode(den, den_orders, inp, t, **kw)
        assert res.success, res.message
        errs.append(abs(res.y[0, -1] - ref))
    return observed_order([t_end / n for n in steps], errs), errs


@pytest.mark.parametrize("p", [1, 2, 3])
@pytest.mark.parametrize("alpha", [0.5, 1.5])
def test_solve_linear_fode_relaxation_step(alpha: float, p: int) -> None:
    # D^a y + y = 1 (step), zero ICs: y = 1 - E_a(-t^a) (Book eq. (13.24))
    order, errs = _orders([1.0, 1.0], [alpha, 0.0], 1.0 - _ml(alpha, 1.0, -1.0), order=p)
    assert order >= p - 0.25, errs


@pytest.mark.parametrize("p", [1, 2, 3])
def test_solve_linear_fode_caputo_initial_value(p: int) -> None:
    # D^0.5 y = -y, y(0) = 1: y = E_0.5(-t^0.5)
    order, errs = _orders(
        [1.0, 1.0], [0.5, 0.0], _ml(0.5, 1.0, -1.0), u=np.zeros_like, y0=[1.0], order=p
    )
    assert order >= p - 0.25, errs


@pytest.mark.parametrize("p", [1, 2, 3])
def test_solve_linear_fode_initial_derivative(p: int) -> None:
    # D^1.5 y + y = 0, y(0) = 1, y'(0) = 1: y = E_1.5(-t^1.5) + t E_1.5,2(-t^1.5)
    ref = _ml(1.5, 1.0, -1.0) + _ml(1.5, 2.0, -1.0)
    order, errs = _orders([1.0, 1.0], [1.5, 0.0], ref, u=np.zeros_like, y0=[1.0, 1.0], order=p)
    assert order >= p - 0.25, errs


@pytest.mark.parametrize("p", [1, 2, 3])
def test_solve_linear_fode_bagley_torvik_step(p: int) -> None:
    # y'' + A D^1.5 y + B y = 8 (step), zero ICs; reference by Talbot inversion
    a, b = 1.0, 0.5
    ref = _talbot(lambda s: 8.0 / (s * (s**2 + a * s**1.5 + b)), 1.0)
    order, errs = _orders([1.0, a, b], [2.0, 1.5, 0.0], ref, u=lambda t: 8.0 * np.ones_like(t),
                          order=p)
    assert order >= p - 0.25, errs
    assert errs[-1] < 2e-2


def test_solve_linear_fode_bagley_torvik_initial_conditions_exact() -> None:
    # y = 1 + t solves y'' + D^1.5 y + y = 1 + t with y(0) = 1, y'(0) = 1 (Caputo:
    # D^1.5 of a linear function is 0), for every step and order
    t = np.linspace(0.0, 2.0, 201)
    for p in [1, 2, 3]:
        res = solve_linear_fode([1.0, 1.0, 1.0], [2.0, 1.5, 0.0], 1.0 + t, t, y0=[1.0, 1.0],
                                order=p)
        np.testing.assert_allclose(res.y[0], 1.0 + t, atol=1e-12)


@pytest.mark.parametrize("p", [1, 2, 3])
def test_solve_linear_fode_three_term_book_example(p: int) -> None:
    # Step response of 1/(0.8 s^2.2 + 0.5 s^0.9 + 1) at t = 5 (issue 4 system)
    ref = _talbot(lambda s: 1.0 / (s * (0.8 * s**2.2 + 0.5 * s**0.9 + 1.0)), 5.0)
    order, errs = _orders([0.8, 0.5, 1.0], [2.2, 0.9, 0.0], ref, t_end=5.0,
                          steps=(100, 200, 400, 800), order=p)
    assert order >= p - 0.25, errs


@pytest.mark.parametrize("p", [1, 2])
def test_solve_linear_fode_numerator_derivative(p: int) -> None:
    # y' + y = D^0.5 u, u a step: Y = s^-0.5/(s + 1), y = t^0.5 E_{1,1.5}(-t)
    ref = _ml(1.0, 1.5, -1.0)
    order, errs = _orders([1.0, 1.0], [1.0, 0.0], ref, num=[1.0], num_orders=[0.5], order=p)
    assert order >= p - 0.25, errs


@pytest.mark.parametrize("p", [1, 2, 3])
def test_solve_linear_fode_integer_order_ode(p: int) -> None:
    # y'' + 3 y' + 2 y = u (step): y = 1/2 - e^-t + e^-2t / 2
    ref = 0.5 - math.exp(-1.0) + 0.5 * math.exp(-2.0)
    order, errs = _orders([1.0, 3.0, 2.0], [2.0, 1.0, 0.0], ref, order=p)
    assert order >= p - 0.25, errs


def test_solve_linear_fode_first_input_sample_counts() -> None:
    # Discrete impulse u = [1/h, 0, ...] into D^1.5 y + y: y -> t^0.5 E_1.5,1.5(-t^1.5)
    ref = _ml(1.5, 1.5, -1.0)
    errs = []
    steps = [100, 200, 400, 800]
    for n in steps:
        t = np.linspace(0.0, 1.0, n + 1)
        u = np.zeros(n + 1)
        u[0] = n  # 1/h
        res = solve_linear_fode([1.0, 1.0], [1.5, 0.0], u, t)
        errs.append(abs(res.y[0, -1] - ref))
    assert observed_order([1.0 / n for n in steps], errs) >= 0.75, errs
    assert errs[-1] < 5e-3


def test_solve_linear_fode_matches_solve_fode_gl() -> None:
    # order 1 is the GL scheme of solve_fode(method="gl") on one-term equations
    t = np.linspace(0.0, 2.0, 401)
    u = np.cos(3.0 * t)
    lin = solve_linear_fode([2.0, 1.0], [0.7, 0.0], u, t, y0=[0.5])
    non = solve_fode(lambda s, y: (np.cos(3.0 * s) - y) / 2.0, (0.0, 2.0), [0.5], 0.7,
                     h=0.005, method="gl")
    np.testing.assert_allclose(lin.y, non.y, rtol=0, atol=1e-12)
    assert lin.method == "gl" and foc.solve_linear_fode is solve_linear_fode


def test_solve_linear_fode_long_run_is_finite() -> None:
    t = np.arange(200001) * 1e-3
    res = solve_linear_fode([0.8, 0.5, 1.0], [2.2, 0.9, 0.0], np.ones_like(t), t, order=2)
    assert res.success and res.y.shape == (1, t.size)
    assert res.y[0, -1] == pytest.approx(1.0, abs=2e-3)  # unit DC gain, slow tail


# --- bad input ----------------------------------------------------------------


def test_solve_linear_fode_rejects_t() -> None:
    with pytest.raises(ValueError, match="t must be uniformly spaced"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(4), [0.0, 0.1, 0.3, 0.4])
    with pytest.raises(ValueError, match="t must be increasing"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(3), [0.0, -0.1, -0.2])
    with pytest.raises(ValueError, match="t must start at 0"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(3), [1.0, 1.1, 1.2])


def test_solve_linear_fode_rejects_u() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError, match=r"u must have the same length as t \(11\), got 10"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(10), t)


def test_solve_linear_fode_rejects_y0() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError, match=r"y0 must have shape \(2,\)"):
        solve_linear_fode([1.0, 1.0], [1.5, 0.0], np.ones(11), t, y0=[1.0])
    with pytest.raises(ValueError, match=r"y0 must have shape \(1,\)"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(11), t, y0=[1.0, 0.0])


def test_solve_linear_fode_rejects_order() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError, match="order must be <= 6"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(11), t, order=7)
    with pytest.raises(TypeError, match="order must be an integer"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(11), t, order=2.0)  # type: ignore[arg-type]


def test_solve_linear_fode_rejects_den() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError, match="den and den_orders must have the same length"):
        solve_linear_fode([1.0, 1.0], [0.5], np.ones(11), t)
    with pytest.raises(ValueError, match="den_orders must be >= 0"):
        solve_linear_fode([1.0, 1.0], [0.5, -1.0], np.ones(11), t)
    with pytest.raises(ValueError, match="non-zero coefficient for its highest order"):
        solve_linear_fode([0.0, 1.0], [0.5, 0.0], np.ones(11), t)


def test_solve_linear_fode_rejects_num() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError, match="num and num_orders must be given together"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(11), t, num=[1.0])
    with pytest.raises(ValueError, match="num_orders must be >= 0"):
        solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones(11), t, num=[1.0], num_orders=[-0.5])


def test_huge_order_span_fails_with_a_clear_reason() -> None:
    # h**alpha and the order-alpha weights overflow: once a raw "c[0] must be finite"
    from focontrol import NumericalError

    t = np.linspace(0.0, 1.0, 101)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the failure is reported, no numpy RuntimeWarning
        r = foc.solve_linear_fode([1.0, 1.0], [1e5, 0.0], np.ones(101), t)
    assert not r.success and "not representable in double precision" in r.message
    with pytest.raises(NumericalError, match=r"order span 100000 .* too large"):
        foc.step_response(foc.fotf("1/(s^1e5+1)"), t, method="gl")
    # the exact solution t^a E_{a,a+1}(-t^a) is representable: ~0 on [0, 1]
    np.testing.assert_allclose(foc.step_response(foc.fotf("1/(s^1e5+1)"), t).outputs, 0.0)
