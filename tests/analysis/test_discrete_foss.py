"""Tests of focontrol.analysis.DiscreteFOSS (Book §3.5-3.9)."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

import focontrol as foc
from focontrol.analysis import DiscreteFOSS
from focontrol.special import gl_weights
from tests._eoc import observed_order
from tests.analysis._refs import ml_mp


def _scalar(a: float, alpha: float, T: float) -> DiscreteFOSS:
    return DiscreteFOSS([[a]], [[1.0]], [[1.0]], [[0.0]], alpha, T)


def _loop(A, B, x0, u, alpha, T, semantics):
    """Book eq. (3.109) sample by sample (Caputo: GL sum on x - x0)."""
    n, N = A.shape[0], u.shape[1]
    c = gl_weights(alpha, N + 1)
    x = np.zeros((n, N))
    x[:, 0] = x0
    ta = T**alpha
    for k in range(N - 1):
        if semantics == "rl":
            mem = sum(c[i] * x[:, k + 1 - i] for i in range(2, k + 2))
            x[:, k + 1] = (A * ta + alpha * np.eye(n)) @ x[:, k] - mem + B @ u[:, k] * ta
        else:
            z = x - x0[:, None]
            mem = sum(c[i] * z[:, k + 1 - i] for i in range(1, k + 2))
            x[:, k + 1] = x0 + ta * A @ x[:, k] - mem + ta * B @ u[:, k]
    return x


@pytest.mark.parametrize(
    ("T", "semantics", "expected", "tol"),
    [
        pytest.param(1e-2, "caputo", 0.42676, 5e-6, id="caputo-1e-2"),
        pytest.param(1e-3, "caputo", 0.42750, 5e-6, id="caputo-1e-3"),
        pytest.param(1e-2, "rl", 0.01354, 5e-6, id="rl-1e-2"),
        pytest.param(1e-3, "rl", 0.004316, 5e-7, id="rl-1e-3"),
    ],
)
def test_simulate_scalar_free_response_spec_values(T, semantics, expected, tol) -> None:
    # spec ch01-03 §0 caveat 1: a = -1, alpha = 0.5, t = 1; Caputo value 0.42758
    sys = _scalar(-1.0, 0.5, T)
    n = round(1.0 / T) + 1
    r = sys.simulate(np.zeros(n), x0=[1.0], semantics=semantics)
    assert r.time[-1] == pytest.approx(1.0)
    assert r.outputs[-1] == pytest.approx(expected, abs=tol)


def test_simulate_caputo_converges_to_mittag_leffler_first_order() -> None:
    exact = ml_mp(-1.0, 0.5)
    hs, errs = [], []
    for T in (0.02, 0.01, 0.005, 0.0025):
        y = _scalar(-1.0, 0.5, T).simulate(np.zeros(round(1 / T) + 1), x0=[1.0]).outputs
        hs.append(T)
        errs.append(abs(y[-1] - exact))
    assert observed_order(hs, errs) >= 0.75


@pytest.mark.parametrize("semantics", ["caputo", "rl"])
def test_simulate_equals_book_recursion_mimo(semantics: str) -> None:
    rng = np.random.default_rng(1)
    A = rng.normal(size=(3, 3)) - 2 * np.eye(3)
    B = rng.normal(size=(3, 2))
    C = rng.normal(size=(2, 3))
    D = rng.normal(size=(2, 2))
    alpha, T, N = 0.7, 0.05, 200
    u = rng.normal(size=(2, N))
    x0 = rng.normal(size=3)
    sys = DiscreteFOSS(A, B, C, D, alpha, T)
    r = sys.simulate(u, x0, semantics=semantics)
    ref = _loop(A, B, x0, u, alpha, T, semantics)
    np.testing.assert_allclose(r.states, ref, atol=1e-12 * np.max(np.abs(ref)))
    np.testing.assert_allclose(r.outputs, C @ ref + D @ u, atol=1e-11)
    assert isinstance(r, control.TimeResponseData)


def test_transition_matrices_closed_forms_and_solution_formula() -> None:
    rng = np.random.default_rng(4)
    A = rng.normal(size=(3, 3)) - np.eye(3)
    B = rng.normal(size=(3, 1))
    alpha, T, N = 0.6, 0.1, 40
    sys = DiscreteFOSS(A, B, np.ones((1, 3)), 0.0, alpha, T)
    phi = sys.transition_matrices(N)
    G = sys.G
    c = gl_weights(alpha, 4)
    np.testing.assert_allclose(phi[0], np.eye(3), atol=1e-15)
    np.testing.assert_allclose(phi[1], G, atol=1e-14)
    # Book (3.121)-(3.122): Phi(2) = G^2 - c_2 I, Phi(3) = G^3 - 2 c_2 G - c_3 I
    np.testing.assert_allclose(phi[2], G @ G - c[2] * np.eye(3), atol=1e-13)
    np.testing.assert_allclose(phi[3], G @ G @ G - 2 * c[2] * G - c[3] * np.eye(3), atol=1e-13)
    for k in (5, 17, N):
        np.testing.assert_allclose(A @ phi[k], phi[k] @ A, atol=1e-12)  # polynomial in A
    # (3.130), with the corrected order Phi(.) B T^alpha u (docs/errata.md E1.18)
    u = rng.normal(size=(1, N + 1))
    x0 = rng.normal(size=3)
    xs = sys.simulate(u, x0, semantics="rl").states
    for k in (1, 7, N):
        ref = phi[k] @ x0 + sum(phi[k - 1 - i] @ B[:, 0] * T**alpha * u[0, i] for i in range(k))
        np.testing.assert_allclose(xs[:, k], ref, atol=1e-12)
    psi = sys.caputo_transition_matrices(N)
    xc = sys.simulate(np.zeros((1, N + 1)), x0).states
    np.testing.assert_allclose(np.einsum("kij,j->ik", psi, x0), xc, atol=1e-12)


def test_caputo_transition_approaches_matrix_mittag_leffler() -> None:
    pytest.importorskip("focontrol.special.mittag_leffler")
    A = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-0.5, 0, 0, -0.5]], dtype=float)
    E = foc.mittag_leffler_matrix(A, 0.5, t=[2.0])[0]
    hs, errs = [], []
    for T in (0.02, 0.01, 0.005):
        sys = DiscreteFOSS(A, np.zeros((4, 1)), np.eye(4), np.zeros((4, 1)), 0.5, T)
        K = round(2.0 / T)
        hs.append(T)
        errs.append(np.max(np.abs(sys.caputo_transition_matrices(K)[K] - E)))
    assert observed_order(hs, errs) >= 0.75


def test_stability_criterion1_is_ill_conditioned_as_documented() -> None:
    # spec ch01-03 §0 caveat 2: rho(A~_L) = 0.706, 0.894, 0.969, 0.990
    sys = _scalar(-1.0, 0.5, 0.1)
    radii = [sys.stability(L).criterion1_radius for L in (5, 20, 100)]
    np.testing.assert_allclose(radii, [0.706, 0.894, 0.969], atol=5e-4)
    rep = sys.stability()
    assert rep.stable and rep.criterion3 and rep.radius == 0.5
    assert "ill-conditioned" in rep.message


@pytest.mark.slow
def test_stability_criterion1_at_l400() -> None:
    rho = _scalar(-1.0, 0.5, 0.1).stability(400).criterion1_radius
    assert rho == pytest.approx(0.990, abs=5e-4)


def test_stability_exact_test() -> None:
    # Book §3.7, recomputed: a = -3, T = 1, alpha = 0.5 is unstable (rho = 2.541)
    rep = _scalar(-3.0, 0.5, 1.0).stability(L=50)
    assert not rep.stable
    assert rep.criterion1_radius == pytest.approx(2.541, abs=1e-3)
    # alpha = 1: forward Euler, stable iff |a T + 1| < 1
    assert _scalar(-1.9, 1.0, 1.0).is_stable()
    assert not _scalar(-2.1, 1.0, 1.0).is_stable()
    # the boundary of the fractional case crosses the real axis at -2^alpha
    assert _scalar(-(2**0.5) + 0.01, 0.5, 1.0).is_stable()
    assert not _scalar(-(2**0.5) - 0.01, 0.5, 1.0).is_stable()


@pytest.mark.parametrize("a", [-1.35, -1.45])
def test_stability_verdict_matches_long_simulation(a: float) -> None:
    sys = _scalar(a, 0.5, 1.0)
    y = sys.simulate(np.zeros(3000), x0=[1.0]).outputs
    decays = abs(y[-1]) < 0.05
    assert decays == sys.is_stable()


def test_reachability_controllability_observability() -> None:
    A = np.array([[-1.0, 1.0, 0.0], [0.0, -2.0, 1.0], [0.0, 0.0, -3.0]])
    B = np.array([[0.0], [0.0], [1.0]])
    C = np.array([[1.0, 0.0, 0.0]])
    alpha, T = 0.6, 0.2
    sys = DiscreteFOSS(A, B, C, 0.0, alpha, T)
    R = sys.reachability_matrix()
    K = sys.reachability_matrix(kind="kalman")
    # derived identity: det [Phi(0)B..Phi(n-1)B] = T^(alpha n (n-1)/2) det [B AB A^2B]
    assert np.linalg.det(R) == pytest.approx(T ** (alpha * 3) * np.linalg.det(K), rel=1e-10)
    assert sys.is_reachable() and sys.is_controllable() and sys.is_observable()
    O1 = sys.observability_matrix()
    O2 = sys.observability_matrix(kind="kalman")
    assert np.linalg.matrix_rank(O1) == np.linalg.matrix_rank(O2) == 3
    # an unreachable mode; an unobservable one
    B2 = np.array([[1.0], [0.0], [0.0]])
    assert not DiscreteFOSS(A, B2, C, 0.0, alpha, T).is_reachable(N=5)
    C2 = np.array([[0.0, 0.0, 1.0]])
    assert not DiscreteFOSS(A, B, C2, 0.0, alpha, T).is_observable(N=5)


def test_is_controllable_dead_beat_without_full_rank() -> None:
    # spec ch01-03 §4 item 26: alpha = 1, A T + I = 0 gives Phi(N) = 0, so every
    # x(0) reaches 0 although the reachability matrix is rank deficient
    sys = DiscreteFOSS([[-2.0, 0.0], [0.0, -2.0]], [[1.0], [0.0]], [[1.0, 1.0]], 0.0, 1.0, 0.5)
    assert not sys.is_reachable()
    assert sys.is_controllable()


def test_from_foss_and_repr() -> None:
    cont = foc.FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5)
    sys = DiscreteFOSS.from_foss(cont, 0.01)
    assert sys.alpha == 0.5 and sys.T == sys.dt == 0.01
    assert "DiscreteFOSS(nstates=1" in repr(sys)
    with pytest.raises(AttributeError):
        sys.T = 1.0  # type: ignore[misc]
    assert math.isclose(sys.G[0, 0], -(0.01**0.5) + 0.5)


def test_discrete_foss_rejects_arguments() -> None:
    with pytest.raises(ValueError, match="alpha must be <= 2"):
        DiscreteFOSS([[1.0]], [[1.0]], [[1.0]], [[0.0]], 2.5, 0.1)
    with pytest.raises(ValueError, match="T must be > 0"):
        DiscreteFOSS([[1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5, 0.0)
    with pytest.raises(ValueError, match="B must have 2 rows"):
        DiscreteFOSS(np.eye(2), [[1.0]], [[1.0, 0.0]], [[0.0]], 0.5, 0.1)
    with pytest.raises(TypeError, match="A must be real"):
        DiscreteFOSS([[1j]], [[1.0]], [[1.0]], [[0.0]], 0.5, 0.1)
    with pytest.raises(TypeError, match="sys must be a FOSS"):
        DiscreteFOSS.from_foss(foc.fotf("1/(s+1)"), 0.1)  # type: ignore[arg-type]
    sys = _scalar(-1.0, 0.5, 0.1)
    with pytest.raises(ValueError, match="inputs must have shape"):
        sys.simulate(np.zeros((2, 5)))
    with pytest.raises(ValueError, match=r"x0 must have shape \(1,\)"):
        sys.simulate(np.zeros(5), x0=[1.0, 2.0])
    with pytest.raises(ValueError, match="semantics must be one of"):
        sys.simulate(np.zeros(5), semantics="gl")
    with pytest.raises(ValueError, match="L must be >= 2"):
        sys.stability(L=1)
    with pytest.raises(ValueError, match="K must be >= 0"):
        sys.transition_matrices(-1)
    with pytest.raises(ValueError, match="N must be >= 1"):
        sys.reachability_matrix(0)
    with pytest.raises(ValueError, match="kind must be one of"):
        sys.observability_matrix(kind="gramian")
