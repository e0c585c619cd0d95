"""Tests of focontrol.fderiv against closed forms (Book §2.1, §2.2.2, §13.1.2).

References (tests/calculus/_refs.py, mpmath at 40 digits, computed here):
D^alpha t^nu = Gamma(nu+1)/Gamma(nu+1-alpha) t^(nu-alpha); D^alpha e^t via the
Mittag-Leffler series t^(m-alpha) E_{1,m+1-alpha}(t); D^alpha sin t via 1F2.
Convergence orders are fitted with tests/_eoc.py and must reach p - 0.25.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.special import gamma, rgamma

import focontrol as foc
from focontrol import AccuracyWarning, fderiv

from .._eoc import observed_order
from ._refs import ref_exp, ref_power, ref_power_exp, ref_sin, ref_sqrt_exp

ALPHAS = [0.3, 0.5, 0.7, 1.5, -0.5, -1.5]
ORDERS = [1, 2, 3, 4, 5, 6]
# grids per order: coarse enough to stay above round-off (h^-alpha eps), fine
# enough to be asymptotic
GRIDS = {
    1: [40, 80, 160, 320],
    2: [20, 40, 80, 160],
    3: [20, 40, 80, 160],
    4: [20, 40, 80, 160],
    5: [10, 20, 40, 80],
    6: [10, 20, 40, 80],
}
FUNCS = {
    "exp": (np.exp, ref_exp),
    "sin": (np.sin, ref_sin),
    "t^5": (lambda t: t**5, lambda a, t, k: ref_power(5.0, a, t, k)),
}


def _err_at(d: np.ndarray, n: int, ref: object, alpha: float, kind: str) -> float:
    """max error at t = 0.5 and t = 1 (indices n/2 and n on the grid t_k = k/n)."""
    return max(
        abs(d[n] - ref(alpha, 1.0, kind)),  # type: ignore[operator]
        abs(d[n // 2] - ref(alpha, 0.5, kind)),  # type: ignore[operator]
    )


def _eoc(func: str, alpha: float, kind: str, order: int, **kw: object) -> tuple[float, list[float]]:
    f, ref = FUNCS[func]
    hs, errs = [], []
    for n in GRIDS[order]:
        h = 1.0 / n
        t = np.arange(n + 1) * h
        d = fderiv(f(t), h, alpha, kind=kind, order=order, **kw)  # type: ignore[arg-type]
        hs.append(h)
        errs.append(_err_at(d, n, ref, alpha, "caputo" if kind == "l1" else kind))
    return observed_order(hs, errs), errs


# --- references -----------------------------------------------------------------


def test_references_agree_with_quadrature() -> None:
    """The series/1F2 references equal the Caputo integral (13.13, corrected) by mpmath.quad."""
    with mp.workdps(30):
        for alpha in (0.5, 1.5):
            m = math.ceil(alpha)
            t = mp.mpf(1)
            # Caputo: 1/Gamma(m-alpha) int_0^t f^(m)(s) (t-s)^(m-alpha-1) ds
            q_sin = mp.quad(
                lambda s, m=m, alpha=alpha, t=t: mp.diff(mp.sin, s, m) * (t - s) ** (m - alpha - 1),
                [0, t],
            ) * mp.rgamma(m - alpha)
            q_exp = mp.quad(
                lambda s, m=m, alpha=alpha, t=t: mp.exp(s) * (t - s) ** (m - alpha - 1), [0, t]
            ) * mp.rgamma(m - alpha)
            assert abs(float(q_sin) - ref_sin(alpha, 1.0, "caputo")) < 1e-12
            assert abs(float(q_exp) - ref_exp(alpha, 1.0, "caputo")) < 1e-12
        # RL integral of order 0.5 of sin
        q = mp.quad(lambda s: mp.sin(s) * (1 - s) ** (-0.5), [0, 1]) * mp.rgamma(0.5)
        assert abs(float(q) - ref_sin(-0.5, 1.0)) < 1e-12


# --- observed orders --------------------------------------------------------------


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("func", list(FUNCS))
@pytest.mark.parametrize("kind", ["rl", "caputo"])
@pytest.mark.parametrize("alpha", ALPHAS)
def test_fderiv_observed_order(alpha: float, kind: str, func: str, order: int) -> None:
    """Order p with the default Lubich starting weights, smooth functions, y(0) != 0 allowed."""
    eoc, errs = _eoc(func, alpha, kind, order)
    assert eoc >= order - 0.25, (eoc, errs)


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.7])
@pytest.mark.parametrize("func", ["exp", "sin"])
def test_fderiv_l1_order_two_minus_alpha(alpha: float, func: str) -> None:
    eoc, errs = _eoc(func, alpha, "l1", 1)
    assert eoc >= 2.0 - alpha - 0.25, (eoc, errs)


@pytest.mark.parametrize("order", [2, 3, 4])
@pytest.mark.parametrize("alpha", [0.5, 1.5, -0.5])
def test_fderiv_without_starting_weights_is_first_order(alpha: float, order: int) -> None:
    """starting='none' on e^t (y(0) = 1): only O(h), whatever p (Lubich 1986)."""
    eoc, errs = _eoc("exp", alpha, "rl", order, starting="none")
    assert 0.75 <= eoc <= 1.25, (eoc, errs)


@pytest.mark.parametrize("order", [3, 4])
@pytest.mark.parametrize("alpha", [0.5, -0.5])
def test_fderiv_unlisted_power_limits_order(alpha: float, order: int) -> None:
    """y = t^0.5 without exponents: O(h^1.5) (nu + 1), not O(h^p)."""
    hs, errs = [], []
    for n in [40, 80, 160, 320]:
        h = 1.0 / n
        t = np.arange(n + 1) * h
        d = fderiv(np.sqrt(t), h, alpha, order=order)
        hs.append(h)
        errs.append(abs(d[n] - ref_power(0.5, alpha, 1.0)))
    assert observed_order(hs, errs) == pytest.approx(1.5, abs=0.25)


@pytest.mark.parametrize("order", [2, 3, 4, 6])
@pytest.mark.parametrize("alpha", [0.3, 0.5, 1.5, -0.5, -1.5])
@pytest.mark.parametrize("nu", [0.5, 1.7, 2.5])
def test_fderiv_exponents_make_power_exact(nu: float, alpha: float, order: int) -> None:
    n = 64
    h = 1.0 / n
    t = np.arange(n + 1) * h
    d = fderiv(t**nu, h, alpha, order=order, exponents=[nu])
    ref = gamma(nu + 1) * rgamma(nu + 1 - alpha) * t[1:] ** (nu - alpha)
    assert np.max(np.abs(d[1:] - ref)) < 1e-10 * max(1.0, np.max(np.abs(ref)))


@pytest.mark.parametrize("order", [2, 3, 4])
@pytest.mark.parametrize("alpha", [0.5, -0.5, 1.5])
def test_fderiv_exponents_restore_order_for_sqrt_t_times_smooth(alpha: float, order: int) -> None:
    """y = t^0.5 e^t: listing 0.5, 1.5, 2.5 (all powers below p - 1) gives order p."""
    exps = [e for e in (0.5, 1.5, 2.5) if e < order - 1] or [0.5]
    hs, errs = [], []
    for n in [20, 40, 80, 160]:
        h = 1.0 / n
        t = np.arange(n + 1) * h
        d = fderiv(np.sqrt(t) * np.exp(t), h, alpha, order=order, exponents=exps)
        hs.append(h)
        errs.append(
            max(abs(d[n] - ref_sqrt_exp(alpha, 1.0)), abs(d[n // 2] - ref_sqrt_exp(alpha, 0.5)))
        )
    assert observed_order(hs, errs) >= order - 0.25, errs


@pytest.mark.parametrize("alpha", [0.5, -0.5, 1.5])
def test_fderiv_order_one_with_exponents(alpha: float) -> None:
    """Issue 10 item 6: order=1 with exponents raised LinAlgError (1x1 system at node 0).

    The constant joins the basis (Lubich's set q <= p - 1), so t^0.5 and 1 + t^0.5 are
    exact and t^0.5 e^t converges with order 1.
    """
    n = 64
    h = 1.0 / n
    t = np.arange(n + 1) * h
    for y, ref in (
        (np.sqrt(t), ref_power(0.5, alpha, 1.0) * t[1:] ** (0.5 - alpha)),
        (
            1.0 + np.sqrt(t),
            (ref_power(0.5, alpha, 1.0) * t[1:] ** 0.5 + rgamma(1 - alpha)) * t[1:] ** -alpha,
        ),
    ):
        d = fderiv(y, h, alpha, order=1, exponents=[0.5])
        assert np.max(np.abs(d[1:] - ref)) < 1e-11 * max(1.0, np.max(np.abs(ref)))
    hs, errs = [], []
    for n in GRIDS[1]:
        h = 1.0 / n
        t = np.arange(n + 1) * h
        d = fderiv(np.sqrt(t) * np.exp(t), h, alpha, order=1, exponents=[0.5])
        hs.append(h)
        errs.append(
            max(abs(d[n] - ref_sqrt_exp(alpha, 1.0)), abs(d[n // 2] - ref_sqrt_exp(alpha, 0.5)))
        )
    assert observed_order(hs, errs) >= 0.75, errs


@pytest.mark.parametrize("order", [1, 2, 3])
@pytest.mark.parametrize("alpha", [1.3, 1.5, 1.8])
def test_fderiv_caputo_estimated_slope_uses_exponents(alpha: float, order: int) -> None:
    """Issue 10 item 6: the default y'(0) estimate ignored exponents, so y = t^1.5 with
    exponents=[1.5] stayed O(h^0.5) (1.3e-2 at N = 5e3, p = 1). Now t^1.5 is exact and
    t^1.5 e^t (listing the powers that would leak into y'(0)) converges with order p."""
    n = 1000
    h = 1.0 / n
    t = np.arange(n + 1) * h
    d = fderiv(t**1.5, h, alpha, kind="caputo", order=order, exponents=[1.5])
    ref = gamma(2.5) * rgamma(2.5 - alpha) * t[1:] ** (1.5 - alpha)
    assert np.max(np.abs(d[1:] - ref)[n // 10 :]) < 1e-13 * n**alpha  # round-off, eps h^-alpha
    exps = [1.5, 2.5, 3.5][:order]
    hs, errs = [], []
    for n in GRIDS[order]:
        h = 1.0 / n
        t = np.arange(n + 1) * h
        d = fderiv(t**1.5 * np.exp(t), h, alpha, kind="caputo", order=order, exponents=exps)
        hs.append(h)
        # y(0) = y'(0) = 0: the Caputo derivative is the RL one
        errs.append(
            max(
                abs(d[n] - ref_power_exp(1.5, alpha, 1.0)),
                abs(d[n // 2] - ref_power_exp(1.5, alpha, 0.5)),
            )
        )
    assert observed_order(hs, errs) >= order - 0.25, errs


# --- exactness and identities ----------------------------------------------------------


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("order", [2, 3, 4, 5, 6])
def test_fderiv_exact_on_low_degree_polynomials(alpha: float, order: int) -> None:
    """Starting weights make the formula exact for 1, t, ..., t^(p-2)."""
    n = 50
    h = 0.02
    t = np.arange(n + 1) * h
    for q in range(order - 1):
        d = fderiv(t**q, h, alpha, order=order)
        ref = gamma(q + 1) * rgamma(q + 1 - alpha) * t[1:] ** (q - alpha)
        assert np.max(np.abs(d[1:] - ref)) < 1e-10 * max(1.0, np.max(np.abs(ref))), q


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.7, 1.5, 1.2])
@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_fderiv_rl_minus_caputo_is_initial_terms(alpha: float, order: int) -> None:
    """RL D^a f = C D^a f + sum_k f^(k)(0) t^(k-a)/Gamma(k+1-a)  (Book eq. (2.12))."""
    n = 200
    h = 1.0 / n
    t = np.arange(n + 1) * h
    y = np.exp(0.7 * t) + 0.3 * np.sin(2 * t)
    m = math.ceil(alpha)
    y0 = [1.0 + 0.0, 0.7 + 0.6][:m]  # f(0), f'(0)
    rl = fderiv(y, h, alpha, kind="rl", order=order)
    cap = fderiv(y, h, alpha, kind="caputo", order=order, y0=y0)
    init = sum(y0[k] * t[1:] ** (k - alpha) * rgamma(k + 1 - alpha) for k in range(m))
    diff = rl[1:] - cap[1:] - init
    if order >= m + 1:  # the Taylor polynomial is in the exactly-integrated set
        assert np.max(np.abs(diff)) < 1e-10 * np.max(np.abs(init))
    else:  # it is integrated to the method's own order
        assert np.max(np.abs(diff[n // 2 :])) < 5.0 * h**order


@pytest.mark.parametrize("alpha", [0.5, 1.5])
def test_fderiv_caputo_of_constant_and_estimated_derivative(alpha: float) -> None:
    n = 100
    h = 0.01
    t = np.arange(n + 1) * h
    assert np.max(np.abs(fderiv(np.full(n + 1, 3.0), h, alpha, kind="caputo"))) < 1e-12
    y = np.exp(t)
    est = fderiv(y, h, alpha, kind="caputo", order=3)
    given = fderiv(y, h, alpha, kind="caputo", order=3, y0=[1.0, 1.0])
    assert np.max(np.abs(est[n // 2 :] - given[n // 2 :])) < 1e-5


def test_fderiv_caputo_t0_is_zero_and_rl_t0_documented() -> None:
    n, h = 20, 0.05
    t = np.arange(n + 1) * h
    y = 2.0 + t
    assert fderiv(y, h, 0.5, kind="caputo", order=3)[0] == 0.0
    assert fderiv(y, h, 0.5, kind="rl", order=1)[0] == pytest.approx(h**-0.5 * 2.0)
    assert fderiv(y, h, -0.5, order=1)[0] == 0.0
    assert fderiv(y, h, -1.5, order=4)[0] == 0.0


@pytest.mark.parametrize("order", [2, 3, 4, 5])
def test_fderiv_integer_orders_are_classical(order: int) -> None:
    """alpha = 1, 2: classical derivatives, O(h^p) at fixed t; alpha = -1: running integral."""
    n = 100
    h = 1.0 / n
    t = np.arange(n + 1) * h
    away = t >= 0.2
    d1 = fderiv(np.sin(t), h, 1.0, order=order)
    assert np.max(np.abs(d1 - np.cos(t))[away]) < 2 * h**order
    d2 = fderiv(np.sin(t), h, 2.0, order=order)
    assert np.max(np.abs(d2 + np.sin(t))[away]) < 20 * h**order
    i1 = fderiv(np.cos(t), h, -1.0, order=order)
    assert np.max(np.abs(i1 - np.sin(t))) < 2 * h**order


def test_fderiv_alpha_zero_returns_copy() -> None:
    y = np.array([1.0, 2.0, 3.0])
    out = fderiv(y, 0.1, 0.0)
    np.testing.assert_array_equal(out, y)
    assert out is not y
    out[0] = 9.0
    assert y[0] == 1.0


@pytest.mark.parametrize("kind", ["rl", "caputo", "l1"])
def test_fderiv_batched_equals_rows(kind: str) -> None:
    n, h = 300, 0.01
    t = np.arange(n)[None, None, :] * h
    y = np.concatenate([np.exp(t), np.sin(t), 1 + t**2], axis=1)
    y = np.concatenate([y, 2 * y], axis=0)  # shape (2, 3, n)
    alpha = 0.6
    order = 1 if kind == "l1" else 3
    d = fderiv(y, h, alpha, kind=kind, order=order)
    assert d.shape == y.shape
    for i in range(2):
        for j in range(3):
            np.testing.assert_allclose(
                d[i, j], fderiv(y[i, j], h, alpha, kind=kind, order=order), rtol=1e-13, atol=1e-12
            )


def test_fderiv_batched_caputo_y0_per_row() -> None:
    n, h = 100, 0.01
    t = np.arange(n) * h
    y = np.stack([np.exp(t), np.exp(2 * t)])
    d = fderiv(y, h, 1.5, kind="caputo", order=3, y0=[[1.0, 1.0], [1.0, 2.0]])
    np.testing.assert_allclose(
        d[1], fderiv(y[1], h, 1.5, kind="caputo", order=3, y0=[1.0, 2.0]), rtol=1e-11
    )


def test_fderiv_complex_is_linear() -> None:
    n, h = 400, 0.005
    t = np.arange(n) * h
    yr, yi = np.exp(t), np.cos(3 * t)
    d = fderiv(yr + 1j * yi, h, 0.7, order=4)
    assert d.dtype == np.complex128
    np.testing.assert_allclose(d.real, fderiv(yr, h, 0.7, order=4), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d.imag, fderiv(yi, h, 0.7, order=4), rtol=1e-12, atol=1e-12)


def test_fderiv_empty_and_short_inputs() -> None:
    assert fderiv([], 0.1, 0.5).shape == (0,)
    assert fderiv(np.zeros((3, 0)), 0.1, 0.5, order=3).shape == (3, 0)
    d = fderiv([1.0, 1.5], 0.1, 0.5, order=6, kind="caputo")  # fewer samples than nodes
    assert d.shape == (2,) and np.all(np.isfinite(d))
    assert fderiv([2.0], 0.1, -0.5, order=3)[0] == 0.0


def test_fderiv_is_top_level() -> None:
    assert foc.fderiv is fderiv
    assert "fderiv" in foc.__all__


def test_fderiv_long_signal_runs() -> None:
    n = 200_000
    h = 1.0 / n
    t = np.arange(n + 1) * h
    d = fderiv(np.exp(t), h, 0.5, order=3)
    assert abs(d[-1] - ref_exp(0.5, 1.0)) < 1e-9


# --- short memory ----------------------------------------------------------------


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.7])
@pytest.mark.parametrize("L", [0.05, 0.2, 1.0])
@pytest.mark.parametrize("order", [1, 2, 3])
def test_fderiv_short_memory_error_bound(alpha: float, L: float, order: int) -> None:
    """|short - full| <= M L^-alpha / |Gamma(1 - alpha)| for t >= L (Book eq. (2.40))."""
    n, h = 4000, 1e-3
    t = np.arange(n + 1) * h
    for y, bound_m in ((np.ones(n + 1), 1.0), (np.sin(7 * t) + 0.5 * np.cos(t), 1.5)):
        full = fderiv(y, h, alpha, order=order)
        short = fderiv(y, h, alpha, order=order, memory=L)
        mask = t >= L
        bound = bound_m * L**-alpha / abs(gamma(1 - alpha))
        slack = 1.0 if order == 1 else 1.02
        assert np.max(np.abs(short - full)[mask]) <= slack * bound
        # within the memory window nothing changes
        np.testing.assert_allclose(
            short[t <= L - h / 2], full[t <= L - h / 2], rtol=1e-13, atol=1e-12
        )


def test_fderiv_short_memory_bound_alpha_between_one_and_two() -> None:
    n, h, L, alpha = 3000, 1e-3, 0.3, 1.5
    y = np.ones(n + 1)
    diff = np.abs(fderiv(y, h, alpha, memory=L) - fderiv(y, h, alpha))
    m = round(L / h)
    assert np.max(diff) <= (1 + 1 / m) * L**-alpha / abs(gamma(1 - alpha))


def test_fderiv_short_memory_window_is_round_L_over_h() -> None:
    """The sum at t_n keeps w_0..w_M, M = round(L/h): an impulse at t_0 is forgotten after M."""
    n, h, alpha = 50, 0.1, 0.5
    y = np.zeros(n)
    y[0] = 1.0
    for L, m in ((0.1, 1), (0.74, 7), (1.26, 13)):
        d = fderiv(y, h, alpha, memory=L)
        w = foc.gl_weights(alpha, n) * h**-alpha
        np.testing.assert_allclose(d[: m + 1], w[: m + 1], rtol=1e-14)
        assert np.all(d[m + 1 :] == 0.0)
    long = fderiv(np.exp(np.arange(n) * h), h, alpha, memory=100.0, order=2)
    np.testing.assert_allclose(long, fderiv(np.exp(np.arange(n) * h), h, alpha, order=2))


def test_fderiv_short_memory_l1() -> None:
    n, h, L = 1000, 1e-3, 0.2
    y = np.ones(n)
    y[0] = 0.0  # a jump at the first step, then constant
    full = fderiv(y, h, 0.5, kind="l1")
    short = fderiv(y, h, 0.5, kind="l1", memory=L)
    m = round(L / h)
    np.testing.assert_allclose(short[: m + 1], full[: m + 1])
    assert np.max(np.abs(short[m + 1 :])) < 1e-13


# --- bad input -------------------------------------------------------------------


def test_fderiv_rejects_alpha() -> None:
    for bad in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(ValueError, match="alpha must be finite"):
            fderiv([1.0, 2.0], 0.1, bad)
    with pytest.raises(TypeError, match="alpha must be a real number"):
        fderiv([1.0, 2.0], 0.1, "0.5")  # type: ignore[arg-type]


def test_fderiv_rejects_huge_alpha() -> None:
    """Issue 10 item 5: alpha = 1e6 raised a raw OverflowError (34, 'Numerical result ...')."""
    t = np.linspace(0.0, 1.0, 11)
    for bad in (1e6, -1e6, 50.5, -1e3):
        with pytest.raises(ValueError, match=r"alpha must satisfy \|alpha\| <= 50, got"):
            fderiv(t**2, t[1], bad)
    with pytest.raises(ValueError, match=r"alpha = 40 with h = 1e-08: the step factor"):
        fderiv(t**2, 1e-8, 40.0)
    # the largest accepted orders give finite values
    for a in (50.0, -50.0):
        assert np.all(np.isfinite(fderiv(t**2, t[1], a, order=2)))


def test_fderiv_rejects_h() -> None:
    for bad in (0.0, -0.1):
        with pytest.raises(ValueError, match="h must be > 0"):
            fderiv([1.0, 2.0], bad, 0.5)
    with pytest.raises(ValueError, match="h must be finite"):
        fderiv([1.0, 2.0], float("nan"), 0.5)
    with pytest.raises(TypeError, match="h must be a real number"):
        fderiv([1.0, 2.0], None, 0.5)  # type: ignore[arg-type]


def test_fderiv_rejects_memory() -> None:
    with pytest.raises(ValueError, match="memory must be >= h"):
        fderiv([1.0, 2.0, 3.0], 0.1, 0.5, memory=0.05)
    with pytest.raises(ValueError, match="memory must be > 0"):
        fderiv([1.0, 2.0, 3.0], 0.1, 0.5, memory=-1.0)
    with pytest.raises(ValueError, match="memory must be finite"):
        fderiv([1.0, 2.0, 3.0], 0.1, 0.5, memory=float("inf"))
    with pytest.raises(TypeError, match="memory must be a real number"):
        fderiv([1.0, 2.0, 3.0], 0.1, 0.5, memory="1")  # type: ignore[arg-type]


def test_fderiv_rejects_order() -> None:
    for bad in (0, 7):
        with pytest.raises(ValueError, match="order must be"):
            fderiv([1.0, 2.0], 0.1, 0.5, order=bad)
    with pytest.raises(TypeError, match="order must be an integer"):
        fderiv([1.0, 2.0], 0.1, 0.5, order=2.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="order must be 1 for kind='l1'"):
        fderiv([1.0, 2.0], 0.1, 0.5, kind="l1", order=2)


def test_fderiv_rejects_kind() -> None:
    with pytest.raises(ValueError, match="kind must be one of 'caputo', 'l1', 'rl'"):
        fderiv([1.0, 2.0], 0.1, 0.5, kind="gl")
    with pytest.raises(TypeError, match="kind must be one of"):
        fderiv([1.0, 2.0], 0.1, 0.5, kind=1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="alpha must be in \\(0, 1\\) for kind='l1'"):
        fderiv([1.0, 2.0], 0.1, 1.5, kind="l1")


def test_fderiv_rejects_y() -> None:
    with pytest.raises(TypeError, match="y must be numeric"):
        fderiv(["a", "b"], 0.1, 0.5)
    with pytest.raises(TypeError, match="y must be numeric"):
        fderiv([object()], 0.1, 0.5)
    with pytest.raises(ValueError, match="y must be at least 1-dimensional"):
        fderiv(3.0, 0.1, 0.5)
    with pytest.raises(ValueError, match="y must contain only finite values"):
        fderiv([1.0, float("nan")], 0.1, 0.5)
    with pytest.raises(ValueError, match="y must contain only finite values"):
        fderiv([1.0, float("inf")], 0.1, 0.5)


def test_fderiv_rejects_starting() -> None:
    with pytest.raises(ValueError, match="starting must be one of 'lubich', 'none'"):
        fderiv([1.0, 2.0], 0.1, 0.5, starting="diethelm")
    with pytest.raises(ValueError, match="exponents need starting='lubich'"):
        fderiv([1.0, 2.0], 0.1, 0.5, starting="none", exponents=[0.5])


def test_fderiv_rejects_exponents() -> None:
    y = np.linspace(0, 1, 20)
    with pytest.raises(ValueError, match="exponents must be finite and > 0"):
        fderiv(y, 0.1, 0.5, exponents=[-0.5])
    with pytest.raises(ValueError, match="exponents must be finite and > 0"):
        fderiv(y, 0.1, 0.5, exponents=[0.0])
    with pytest.raises(ValueError, match="exponents must be distinct"):
        fderiv(y, 0.1, 0.5, order=3, exponents=[1.0])
    with pytest.raises(ValueError, match="exponents must be distinct"):
        fderiv(y, 0.1, 0.5, exponents=[0.5, 0.5])
    with pytest.raises(TypeError, match="exponents must be a sequence of real numbers"):
        fderiv(y, 0.1, 0.5, exponents=["a"])
    with pytest.raises(ValueError, match="exponents are not used by kind='l1'"):
        fderiv(y, 0.1, 0.5, kind="l1", exponents=[0.5])


def test_fderiv_warns_on_ill_conditioned_exponents() -> None:
    y = np.linspace(0, 1, 40) ** 0.5
    with pytest.warns(AccuracyWarning, match="ill-conditioned"):
        fderiv(y, 1 / 39, 0.5, order=4, exponents=[0.5, 0.50001, 1.5])


def test_fderiv_rejects_y0() -> None:
    y = np.linspace(0, 1, 20)
    with pytest.raises(ValueError, match="y0 is only used with kind='caputo'"):
        fderiv(y, 0.1, 0.5, y0=[0.0])
    with pytest.raises(ValueError, match=r"y0 must have shape \(2,\)"):
        fderiv(y, 0.1, 1.5, kind="caputo", y0=[0.0])
    with pytest.raises(ValueError, match="y0 must have shape"):
        fderiv(np.zeros((3, 20)), 0.1, 0.5, kind="caputo", y0=np.zeros((2, 1)))
    with pytest.raises(ValueError, match="y0 must contain only finite values"):
        fderiv(y, 0.1, 0.5, kind="caputo", y0=[float("nan")])
    with pytest.raises(TypeError, match="y0 must be numeric"):
        fderiv(y, 0.1, 0.5, kind="caputo", y0=["x"])
