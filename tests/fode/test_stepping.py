"""solve_fode stepping paths: float/array paths, ensembles, Jacobian reuse, PECE blow-up."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import erfcx

from focontrol.fode import PECE, PITrapz, solve_fode
from focontrol.fode._weights import rectangle_weights, trapezoid_start, trapezoid_weights


def _naive_pece(fun, y0: float, alpha: float, h: float, n_steps: int) -> np.ndarray:
    """PECE straight from its formulas with O(N^2) sums (Diethelm-Ford-Freed 2002)."""
    size = n_steps + 1
    b = rectangle_weights(alpha, size)
    a = trapezoid_weights(alpha, size)
    start = trapezoid_start(alpha, size)
    ha = h**alpha
    y = np.zeros(size)
    f = np.zeros(size)
    y[0] = y0
    f[0] = fun(0.0, y0)
    for n in range(1, size):
        t = n * h
        pred = y0 + ha * sum(b[n - j] * f[j] for j in range(n))
        hist = start[n] * f[0] + sum(a[n - j] * f[j] for j in range(1, n))
        y[n] = y0 + ha * (hist + a[0] * fun(t, pred))
        f[n] = fun(t, y[n])
    return y


def test_scalar_pece_matches_naive_formulas() -> None:
    def fun(t: float, y: float) -> float:
        return math.cos(t) - y**3

    n_steps = 300  # several leaves and far-field levels, dense and FFT
    ref = _naive_pece(fun, 0.5, 0.6, 0.01, n_steps)
    res = solve_fode(lambda t, y: np.cos(t) - y**3, (0.0, 3.0), [0.5], 0.6, h=0.01,
                     method="pece")
    np.testing.assert_allclose(res.y[0], ref, rtol=0, atol=1e-14)
    assert res.nfev == 1 + 2 * n_steps
    res3 = solve_fode(lambda t, y: -y, (0.0, 1.0), [1.0], 0.5, h=0.01,
                      method=PECE(corrector_iterations=3))
    assert res3.nfev == 1 + 4 * 100


def _naive_pi_trapz(fun, dfun, y0: float, alpha: float, h: float, n_steps: int) -> np.ndarray:
    """Implicit product trapezoid with O(N^2) sums, each step solved by full Newton."""
    size = n_steps + 1
    a = trapezoid_weights(alpha, size)
    start = trapezoid_start(alpha, size)
    ha = h**alpha
    y = np.zeros(size)
    f = np.zeros(size)
    y[0] = y0
    f[0] = fun(0.0, y0)
    for n in range(1, size):
        t = n * h
        rhs = y0 + ha * (start[n] * f[0] + sum(a[n - j] * f[j] for j in range(1, n)))
        yn = y[n - 1]
        for _ in range(50):  # exact Jacobian, iterated to rounding level
            step = (yn - rhs - ha * a[0] * fun(t, yn)) / (1.0 - ha * a[0] * dfun(t, yn))
            yn -= step
            if abs(step) <= 1e-17 * (1.0 + abs(yn)):
                break
        y[n] = yn
        f[n] = fun(t, yn)
    return y


def test_scalar_implicit_step_reuses_the_newton_iterates() -> None:
    # the scalar path takes f at the accepted iterate from the secant of the last
    # two iterates (no extra call): 2 calls per step, same solution as an exact
    # evaluation (array path) and as an O(N^2) reference solved to rounding level
    def fun(t: float, y: float) -> float:
        return math.cos(t) - y**3

    n_steps = 300
    ref = _naive_pi_trapz(fun, lambda t, y: -3.0 * y**2, 0.5, 0.6, 0.01, n_steps)
    for tol in (1e-10, 1e-14):
        res = solve_fode(lambda t, y: np.cos(t) - y**3, (0.0, 3.0), [0.5], 0.6, h=0.01,
                         method=PITrapz(tol=tol))
        arr = solve_fode(lambda t, y: np.cos(t) - y**3, (0.0, 3.0), [[0.5]], 0.6, h=0.01,
                         method=PITrapz(tol=tol), vectorized=True)
        assert res.success and arr.success
        np.testing.assert_allclose(res.y[0], arr.y[0, 0], rtol=0, atol=1e-15)
        np.testing.assert_allclose(res.y[0], ref, rtol=0, atol=2.0 * tol)
    # a fine grid: every step after the first accepts its second update by the secant
    fine = solve_fode(lambda t, y: np.cos(t) - y**3, (0.0, 1.0), [0.5], 0.6, h=1e-4,
                      method="pi-trapz")
    assert fine.success and fine.nfev <= 2 * 10_000 + 5


def test_implicit_guess_extrapolates_f() -> None:
    # Newton starts from f extrapolated over two steps: on a fine grid a system
    # takes 2 calls per step and lands closer to the converged step equation
    def fun(t: float, y: np.ndarray) -> np.ndarray:
        return np.array([y[1], -y[0] + (1.0 - y[0] ** 2) * y[1]])

    res = solve_fode(fun, (0.0, 1.0), [2.0, 0.0], 0.8, h=1e-4, method="pi-trapz")
    tight = solve_fode(fun, (0.0, 1.0), [2.0, 0.0], 0.8, h=1e-4, method=PITrapz(tol=1e-15))
    assert res.success and res.nfev <= 2.1 * 10_000  # a few steps take 3
    np.testing.assert_allclose(res.y, tight.y, rtol=0, atol=1e-13)


@pytest.mark.parametrize("n", [1, 2])
def test_failure_in_a_later_leaf_keeps_the_steps_before(n: int) -> None:
    def fun(t: float, y: np.ndarray) -> np.ndarray:
        return -y if t < 0.37 - 1e-9 else np.full(n, np.nan)

    for method in ["pece", "pi-trapz", "gl", "l1"]:
        res = solve_fode(fun, (0.0, 1.0), np.ones(n), 0.5, h=0.01, method=method)
        ref = solve_fode(lambda t, y: -y, (0.0, 0.36), np.ones(n), 0.5, h=0.01, method=method)
        assert not res.success and "step 37" in res.message and "non-finite" in res.message
        assert res.y.shape == (n, 37) and res.nfev >= ref.nfev
        np.testing.assert_allclose(res.y, ref.y, rtol=0, atol=1e-14)


@pytest.mark.parametrize("method", ["pece", "pi-trapz", "gl", "l1"])
def test_float_path_matches_array_path(method: str) -> None:
    # n <= 8 steps on Python floats, an ensemble of one member on arrays
    lam = np.array([1.0, 2.0, 0.5])

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        return -lam * y + np.sin(t) * y[::-1] ** 2

    def fun_batch(t: float, y: np.ndarray) -> np.ndarray:
        return -lam[:, None] * y + np.sin(t) * y[::-1] ** 2

    y0 = np.array([1.0, 0.5, -0.3])
    alpha = [0.6, 0.8, 0.6]
    one = solve_fode(fun, (0.0, 2.0), y0, alpha, h=0.005, method=method)
    arr = solve_fode(fun_batch, (0.0, 2.0), y0[:, None], alpha, h=0.005, method=method,
                     vectorized=True)
    assert one.success and arr.success
    np.testing.assert_allclose(arr.y[:, 0], one.y, rtol=0, atol=1e-13)
    # and the scalar path against the array path
    s1 = solve_fode(lambda t, y: -2.0 * y + 1.0, (0.0, 2.0), [0.0], 0.7, h=0.005, method=method)
    s2 = solve_fode(lambda t, y: -2.0 * y + 1.0, (0.0, 2.0), [[0.0]], 0.7, h=0.005,
                    method=method, vectorized=True)
    np.testing.assert_allclose(s2.y[:, 0], s1.y, rtol=0, atol=1e-13)


# --- ensembles ------------------------------------------------------------------


@pytest.mark.parametrize("method", ["pece", "pi-trapz", "gl", "l1"])
def test_vectorized_ensemble_matches_separate_solves(method: str) -> None:
    k = 6
    lam = np.linspace(0.5, 3.0, k)  # one parameter per member
    y0 = np.vstack([np.linspace(0.2, 1.0, k), np.zeros(k)])

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        return np.array([y[1] - lam * y[0], -y[0] + 0.1 * np.sin(t) * y[1] ** 2])

    res = solve_fode(fun, (0.0, 2.0), y0, [0.6, 0.9], h=0.01, method=method, vectorized=True)
    assert res.success and res.y.shape == (2, k, 201)
    for j in range(k):
        def one(t: float, y: np.ndarray, lj: float = float(lam[j])) -> np.ndarray:
            return np.array([y[1] - lj * y[0], -y[0] + 0.1 * np.sin(t) * y[1] ** 2])

        ref = solve_fode(one, (0.0, 2.0), y0[:, j], [0.6, 0.9], h=0.01, method=method)
        np.testing.assert_allclose(res.y[:, j], ref.y, rtol=0, atol=1e-13)


def test_vectorized_with_initial_derivatives_and_jacobian() -> None:
    # D^1.5 y = -c y, y(0) = 1, y'(0) = v: members differ in c and v
    c = np.array([1.0, 2.0, 4.0])
    v = np.array([0.0, 1.0, -1.0])
    y0 = np.stack([np.ones(3), v])[None]  # (n=1, m=2, k=3)
    calls = []

    def jac(t: float, y: np.ndarray) -> np.ndarray:
        calls.append(y.shape)
        return (-c)[None, None, :] * np.ones((1, 1, 3))

    res = solve_fode(lambda t, y: -c * y, (0.0, 2.0), y0, 1.5, h=0.01, jac=jac,
                     vectorized=True)
    assert res.success and res.y.shape == (1, 3, 201)
    assert calls and all(s == (1, 3) for s in calls)
    for j in range(3):
        ref = solve_fode(lambda t, y, cj=c[j]: -cj * y, (0.0, 2.0), [[1.0, v[j]]], 1.5, h=0.01)
        np.testing.assert_allclose(res.y[:, j], ref.y, rtol=0, atol=1e-9)


def test_vectorized_rejects_bad_input() -> None:
    f = lambda t, y: -y  # noqa: E731
    with pytest.raises(ValueError, match=r"vectorized=True, y0 must have shape \(n, k\)"):
        solve_fode(f, (0.0, 1.0), [1.0, 2.0], 0.5, h=0.1, vectorized=True)
    with pytest.raises(TypeError, match="vectorized must be True or False"):
        solve_fode(f, (0.0, 1.0), [1.0], 0.5, h=0.1, vectorized="yes")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"fun \(vectorized\) must return .* shape \(2, 3\)"):
        solve_fode(lambda t, y: y[0], (0.0, 1.0), np.ones((2, 3)), 0.5, h=0.1, vectorized=True)
    with pytest.raises(ValueError, match=r"jac \(vectorized\) must return"):
        solve_fode(f, (0.0, 1.0), np.ones((1, 3)), 0.5, h=0.1, vectorized=True,
                   jac=lambda t, y: np.ones(3))


def test_vectorized_failure_stops_the_ensemble() -> None:
    def fun(t: float, y: np.ndarray) -> np.ndarray:
        out = -y
        if t >= 0.5:
            out[0, 1] = np.nan
        return out

    res = solve_fode(fun, (0.0, 1.0), np.ones((1, 3)), 0.5, h=0.1, vectorized=True)
    assert not res.success and "step 5" in res.message and "non-finite" in res.message
    assert res.y.shape == (1, 3, 5) and np.all(np.isfinite(res.y))


# --- scalar path: what fun may return ---------------------------------------------


@pytest.mark.parametrize(
    "ret",
    [
        lambda y: -y,
        lambda y: float(-y[0]),
        lambda y: np.float64(-y[0]),
        lambda y: [-y[0]],
        lambda y: -y.reshape(1, 1),
    ],
    ids=["array", "float", "float64", "list", "2d"],
)
def test_scalar_path_accepts_size_one_returns(ret) -> None:
    for method in ["pece", "pi-trapz"]:
        res = solve_fode(lambda t, y: ret(y), (0.0, 1.0), [1.0], 0.5, h=0.05, method=method)
        ref = solve_fode(lambda t, y: -y, (0.0, 1.0), [1.0], 0.5, h=0.05, method=method)
        assert res.success
        np.testing.assert_allclose(res.y, ref.y, rtol=1e-6)


def test_scalar_path_rejects_wrong_shape() -> None:
    for method in ["pece", "pi-trapz"]:
        with pytest.raises(ValueError, match=r"fun must return an array of shape \(1,\)"):
            solve_fode(lambda t, y: np.ones(2), (0.0, 1.0), [1.0], 0.5, h=0.1, method=method)


# --- Jacobian reuse (issue: a user jac made every step slower) ---------------------


@pytest.mark.parametrize("n", [1, 2])
def test_user_jacobian_is_called_only_on_refresh(n: int) -> None:
    calls = [0]

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        return np.cos(t) - y**3

    def jac(t: float, y: np.ndarray) -> np.ndarray:
        calls[0] += 1
        return np.diag(-3.0 * y**2)

    res = solve_fode(fun, (0.0, 10.0), np.full(n, 0.5), 0.6, h=0.01, jac=jac)
    ref = solve_fode(fun, (0.0, 10.0), np.full(n, 0.5), 0.6, h=0.01)
    assert res.success
    assert calls[0] <= 10  # 1000 steps: the matrix is kept, refreshed on a stall
    np.testing.assert_allclose(res.y, ref.y, rtol=0, atol=1e-9)


# --- PECE outside its stability region -----------------------------------------------


@pytest.mark.parametrize("h", [0.01, 0.0055, 0.05])
def test_pece_spurious_growth_is_reported(h: float) -> None:
    # D^0.4 y = -10 y decays; PECE is unstable for h^0.4 * 10 above about 1.2
    res = solve_fode(lambda t, y: -10.0 * y, (0.0, 10.0), [1.0], 0.4, h=h, method="pece")
    assert not res.success
    assert "outside the stability region" in res.message and "'pi-trapz'" in res.message
    assert res.t[-1] < 10.0 and res.y.shape == (1, res.t.size)
    assert np.all(np.isfinite(res.y)) and np.max(np.abs(res.y)) < 1e30
    # the implicit method is fine on the same grid
    ok = solve_fode(lambda t, y: -10.0 * y, (0.0, 10.0), [1.0], 0.4, h=h)
    assert ok.success and np.max(np.abs(ok.y)) <= 1.0 + 1e-12


def test_pece_spurious_growth_in_a_system() -> None:
    mat = np.array([[-10.0, 1.0], [0.0, -20.0]])
    res = solve_fode(lambda t, y: mat @ y, (0.0, 5.0), [1.0, 1.0], 0.5, h=0.01, method="pece")
    assert not res.success and "stability region" in res.message


def test_pece_stable_step_is_not_flagged() -> None:
    res = solve_fode(lambda t, y: -10.0 * y, (0.0, 10.0), [1.0], 0.4, h=0.004, method="pece")
    assert res.success and np.max(np.abs(res.y)) <= 1.0 + 1e-12


def test_pece_genuine_growth_is_not_flagged() -> None:
    # D^0.5 y = y, y(0) = 1: y = E_0.5(t^0.5) = erfcx(-t^0.5), about 2 e^t
    res = solve_fode(lambda t, y: y, (0.0, 20.0), [1.0], 0.5, h=0.005, method="pece")
    assert res.success, res.message
    exact = erfcx(-np.sqrt(res.t))
    assert exact[-1] > 1e8
    assert np.max(np.abs(res.y[0] / exact - 1.0)) < 1e-2


def test_pece_forced_growth_is_not_flagged() -> None:
    # D^0.5 y = -y + g(t) with y = e^{3t} - 1: a decaying linearization, a growing solution
    def g(t: float) -> float:
        # D^0.5 (e^{3t} - 1) = sqrt(3) e^{3t} erf(sqrt(3t))
        return math.sqrt(3.0) * math.exp(3.0 * t) * math.erf(math.sqrt(3.0 * t)) + math.exp(
            3.0 * t
        ) - 1.0

    res = solve_fode(lambda t, y: -y + g(t), (0.0, 6.0), [0.0], 0.5, h=0.002, method="pece")
    assert res.success, res.message
    exact = np.exp(3.0 * res.t) - 1.0
    assert np.max(np.abs(res.y[0] - exact)) / exact[-1] < 1e-3


@pytest.mark.parametrize("alpha", [0.5, 1.0, 1.8])
def test_pece_coarse_grid_on_a_growing_solution_is_not_flagged(alpha: float) -> None:
    # D^alpha y = 2 y + 1 grows by itself; on h = 0.1 predictor and corrector differ by
    # more than 5 % of |y|, but the linearization (lambda = +2) explains the growth
    res = solve_fode(lambda t, y: 2.0 * y + 1.0, (0.0, 8.0), [0.0], alpha, h=0.1, method="pece")
    assert res.success, res.message
    if alpha == 1.0:  # Heun's method: relative error ~ (2h)^2 / 6 * 2 t
        exact = (np.exp(2.0 * res.t[-1]) - 1.0) / 2.0
        assert abs(res.y[0, -1] / exact - 1.0) < 0.3


def test_pece_growing_oscillation_of_a_system_is_not_flagged() -> None:
    # D^1.8 y = A y, eigenvalues of A 0.15 +- 0.99i: a genuinely growing oscillation
    mat = np.array([[0.0, 1.0], [-1.0, 0.3]])
    res = solve_fode(lambda t, y: mat @ y, (0.0, 10.0), [0.0, 1.0], 1.8, h=0.1, method="pece")
    fine = solve_fode(lambda t, y: mat @ y, (0.0, 10.0), [0.0, 1.0], 1.8, h=0.001)
    assert res.success, res.message
    assert np.max(np.abs(fine.y)) > 100.0
