"""Tests of focontrol.analysis.stability (Book §2.3.2, §3.1.1, §13.2.3)."""

from __future__ import annotations

import dataclasses
import math

import control as ct
import numpy as np
import pytest

import focontrol as foc
from focontrol import FOTF, NumericalError

S = foc.fotf("s")


def _both(G: object) -> tuple[foc.StabilityReport, foc.StabilityReport]:
    return foc.stability(G, method="matignon"), foc.stability(G, method="argument-principle")


# --------------------------------------------------------------- Chapter 2
def test_stability_chapter2_example1_roots_and_verdict() -> None:
    """Book Ex. 1: Q = l^4 - l^3 + 3/2 (K = 1), l = s^(1/6): no structural root."""
    G = foc.fotf("1/(s^(2/3)-s^(1/2)+1/2)")
    rep = foc.stability(foc.feedback(G))
    assert rep.method == "matignon" and rep.q == pytest.approx(1 / 6)
    lam = rep.roots[np.argsort(-rep.roots.real)]
    np.testing.assert_allclose(
        np.sort_complex(lam[:2]), [1.0891 - 0.6923j, 1.0891 + 0.6923j], atol=1e-4
    )
    np.testing.assert_allclose(np.abs(lam[:2]), 1.2905, atol=1e-4)
    np.testing.assert_allclose(np.abs(np.angle(lam[2:])), 2.2404, atol=1e-4)
    # book: s = lambda^6 has |arg s| > pi, so none lies on the principal sheet
    assert np.all(np.abs(6 * np.angle(lam)) > math.pi)
    assert rep.poles.size == 0 and rep.stable


@pytest.mark.parametrize("K", [0.01, 0.5, 1.0, 10.0, 1e3])
def test_stability_chapter2_example1_stable_for_every_gain(K: float) -> None:
    G = foc.fotf("1/(s^(2/3)-s^(1/2)+1/2)")
    a, b = _both(foc.feedback(K * G))
    assert a.stable and b.stable


def test_stability_chapter2_example2_corrected_poles() -> None:
    """Book Ex. 2 with docs/errata.md E1.1: s = -0.25 +- j2.2361 (K = 1)."""
    G = foc.fotf("1/(s-2s^0.5+1.25)")
    assert not foc.is_stable(G)  # two unstable open-loop lambda-poles 1 +- 0.5j
    np.testing.assert_allclose(np.sort_complex(foc.stability(G).roots), [1 - 0.5j, 1 + 0.5j])
    rep = foc.stability(foc.feedback(G))
    np.testing.assert_allclose(np.sort_complex(rep.roots), [1 - 1.1180j, 1 + 1.1180j], atol=1e-4)
    np.testing.assert_allclose(
        np.sort_complex(rep.poles), [-0.25 - 2.2361j, -0.25 + 2.2361j], atol=1e-4
    )
    np.testing.assert_allclose(np.abs(np.angle(rep.poles)), 1.6821, atol=1e-4)
    assert rep.stable and rep.min_angle_margin == pytest.approx(
        math.atan(math.sqrt(1.25)) - math.pi / 4, rel=1e-12
    )


@pytest.mark.parametrize(("K", "stable"), [(0.5, False), (0.74, False), (0.76, True), (2.0, True)])
def test_stability_chapter2_example2_threshold(K: float, stable: bool) -> None:
    """Closed loop stable iff K > 0.75 (lambda = 1 +- j sqrt(0.25 + K), |arg| > pi/4)."""
    a, b = _both(foc.feedback(K * foc.fotf("1/(s-2s^0.5+1.25)")))
    assert a.stable is stable and b.stable is stable
    assert a.n_unstable == b.n_unstable == (0 if stable else 2)


def test_stability_chapter2_example2_boundary_is_marginal() -> None:
    a, b = _both(foc.feedback(0.75 * foc.fotf("1/(s-2s^0.5+1.25)")))
    assert a.marginal and b.marginal and not a.stable
    np.testing.assert_allclose(np.sort(np.abs(b.poles.imag)), [2.0, 2.0], rtol=1e-6)
    assert "imaginary axis" in a.message and "2j" in b.message


# ------------------------------------------ Matignon vs argument principle
_Q = 0.5
AGREEMENT = [
    ("1/(s^0.5+1)", True, False, 0),
    ("1/(s^0.5-1)", False, False, 1),
    ("1/(s^1.5+1)", True, False, 0),
    ("1/(s^2.3+1)", False, False, 2),
    ("1/(s^1.4+1.2s^0.7+1)", True, False, 0),
    ("1/(s^1.4-1.5s^0.7+1)", False, False, 2),
    ("(s+1)/(s^1.2+0.2s^0.6+1)", True, False, 0),
    ("1/(s^(2/3)-s^(1/2)+1.5)", True, False, 0),
    ("1/(s^3+2s^2+2s+1)", True, False, 0),
    ("1/(s^3+s^2+2s+8)", False, False, 2),
    ("1/(s^2.2+3s^1.1+0.5)", True, False, 0),
    ("1/(s^0.6*(s^0.6+1))", False, True, 0),
    ("1/(s*(s+1))", False, True, 0),
    ("1/(s^2+1)", False, True, 0),
    ("1/(s-2s^0.5+2)", False, True, 0),
    ("1/((s^0.5+2)*(s^0.5-0.5)*(s^0.5+0.1))", False, False, 1),
]


@pytest.mark.parametrize(
    ("model", "stable", "marginal", "n_unstable"), AGREEMENT, ids=[a[0] for a in AGREEMENT]
)
def test_stability_methods_agree_on_commensurate_systems(
    model: str, stable: bool, marginal: bool, n_unstable: int
) -> None:
    a, b = _both(foc.fotf(model))
    for rep in (a, b):
        assert (rep.stable, rep.marginal, rep.n_unstable) == (stable, marginal, n_unstable), rep


@pytest.mark.parametrize("q", [0.3, 0.5, 0.9, 1.5])
def test_stability_methods_agree_on_the_matignon_boundary(q: float) -> None:
    """lambda = e^{+-j q pi/2}: poles exactly at s = +-j, marginal for both tests."""
    G = FOTF([1.0], [0.0], [1.0, -2 * math.cos(q * math.pi / 2), 1.0], [2 * q, q, 0.0])
    a, b = _both(G)
    assert a.marginal and b.marginal and a.n_unstable == b.n_unstable == 0
    assert abs(a.min_angle_margin) < 1e-12
    np.testing.assert_allclose(np.sort(b.poles.imag), [-1.0, 1.0], rtol=1e-7)


@pytest.mark.parametrize(
    "den",
    [[1, 2, 3, 4, 5], [1, 0.5, 2, 0.3], [1, 6, 11, 6], [1, -1, 2], [2, 1, 1, 3, 1, 1]],
)
def test_stability_integer_order_matches_poles(den: list[float]) -> None:
    """q = 1: the count of RHP poles equals numpy's roots (python-control's poles)."""
    sys = ct.tf([1], den)
    n_ref = int(np.sum(ct.poles(sys).real > 0))
    a, b = _both(sys)
    assert a.n_unstable == b.n_unstable == n_ref
    assert a.stable is b.stable is (n_ref == 0)


# ------------------------------------------------------------- marginal
def test_stability_fopi_open_loop_is_marginal_closed_loop_stable() -> None:
    """FOMCON says 'always unstable' for FOPI loops; the open loop is marginal only."""
    C = 1 + 0.5 * S ** (-0.6)
    G = foc.fotf("1/(s^1.2+0.8s^0.6+1)")
    L = C * G
    rep = foc.stability(L)
    assert rep.marginal and not rep.stable and rep.n_unstable == 0
    assert "s = 0" in rep.message and "integrator" in rep.message
    assert "closed loop" in rep.message
    assert foc.is_stable(foc.feedback(L))
    assert foc.stability(1 / S**0.5).marginal


# ------------------------------------------------------------- Chapter 13
EX14 = FOTF([-2, -4], [0.63, 0], [2, 3.8, 2.6, 2.5, 1.5], [3.501, 2.42, 1.798, 1.31, 0])


def test_stability_chapter13_example14_exact_orders() -> None:
    """Ex. 14: orders 3.501, 2.42, ... (no base order within the default denominator
    bound): principal-sheet poles and the argument principle agree."""
    rep = foc.stability(EX14)
    assert rep.method == "principal-sheet" and rep.stable
    assert rep.q is None and rep.min_angle_margin is None
    assert 0 < rep.poles.size <= 4 and np.all(rep.poles.real < 0)
    np.testing.assert_allclose(EX14.den(rep.poles), 0, atol=1e-12)
    ap = foc.stability(EX14, method="argument-principle")
    assert ap.method == "argument-principle" and ap.stable
    assert EX14.is_stable()


def test_stability_chapter13_example14_with_alpha_001_base() -> None:
    """MATLAB's isstable with a0 = 0.01 truncates the orders (docs/errata.md E13.22)."""
    G = FOTF([-2, -4], [0.63, 0], [2, 3.8, 2.6, 2.5, 1.5], [3.50, 2.42, 1.79, 1.31, 0])
    a, b = _both(G)
    assert a.q == pytest.approx(0.01) and a.roots.size == 350
    assert a.stable and b.stable and a.min_angle_margin > 0
    # the principal-sheet poles (at most 4) are all in the left half-plane
    assert 0 < a.poles.size <= 4 and np.all(a.poles.real < 0)


# ---------------------------------------------------------------- delays
LOOP = foc.fotf("exp(-1s)/(s^0.5+1)")


@pytest.mark.parametrize(
    ("factor", "stable"), [(0.5, True), (0.98, True), (1.02, False), (3.0, False)]
)
def test_stability_delay_loop_boundary_is_the_gain_margin(factor: float, stable: bool) -> None:
    """K G e^{-s}/(1 + K G e^{-s}), G = 1/(s^0.5+1): the boundary is K = gm.

    Independent count (Nyquist): a pair of zeros enters Re s > 0 each time K
    exceeds the gain margin 1/|L(j w_k)| of one more phase crossover w_k.
    """
    gm, _, _wcg, _ = foc.margin(LOOP)
    K = factor * gm
    rep = foc.stability(foc.feedback(K * LOOP))
    assert rep.method == "argument-principle"
    assert rep.stable is stable
    gms = foc.stability_margins(LOOP, returnall=True)[0]
    assert rep.n_unstable == 2 * int(np.sum(gms < K))
    assert rep.n_unstable == (0 if stable else 2 if factor < 2 else 14)


def test_stability_delay_loop_at_the_gain_margin_is_marginal() -> None:
    gm, _, wcg, _ = foc.margin(LOOP)
    rep = foc.stability(foc.feedback(gm * LOOP))
    assert rep.marginal
    np.testing.assert_allclose(np.sort(rep.poles.imag), [-wcg, wcg], rtol=1e-6)


@pytest.mark.parametrize(("a", "n"), [(0.5, 0), (1.5, 0), (1.6, 2), (5.0, 2), (8.0, 4)])
def test_stability_retarded_quasi_polynomial_hayes(a: float, n: int) -> None:
    """s + a e^{-s}: stable iff 0 < a < pi/2; 2 more RHP roots past each 2 pi k + pi/2."""
    G = 1 / (S + a * foc.fotf("exp(-1s)"))
    rep = foc.stability(G)
    assert rep.n_unstable == n and rep.stable is (n == 0)


def test_stability_hayes_boundary_marginal() -> None:
    rep = foc.stability(1 / (S + (math.pi / 2) * foc.fotf("exp(-1s)")))
    assert rep.marginal
    np.testing.assert_allclose(np.sort(rep.poles.imag), [-math.pi / 2, math.pi / 2], rtol=1e-6)


def test_stability_neutral_quasi_polynomials() -> None:
    """(s + c)(1 + b e^{-s}): zeros -c and the chain Re s = ln|b| (neutral type)."""
    E = foc.fotf("exp(-1s)")
    stable = foc.stability(1 / ((S + 1) * (1 + 0.5 * E)))
    assert stable.stable and "neutral" in stable.message
    one = foc.stability(1 / ((S - 1) * (1 + 0.5 * E)))
    assert one.n_unstable == 1
    chain = foc.stability(1 / ((S + 1) * (1 + 2 * E)))
    assert chain.n_unstable == math.inf and "chain" in chain.message
    with pytest.raises(NumericalError, match="neutral"):
        foc.stability(1 / ((S + 1) * (1 + E)))


def test_stability_advanced_quasi_polynomial() -> None:
    rep = foc.stability(1 / (1 + S * foc.fotf("exp(-1s)")))
    assert rep.n_unstable == math.inf and "advanced" in rep.message


def test_stability_io_delay_keeps_matignon() -> None:
    """An input-output delay does not move poles: Matignon still applies."""
    rep = foc.stability(foc.fotf("exp(-2s)/(s^0.5+1)"))
    assert rep.method == "matignon" and rep.stable
    with pytest.raises(ValueError, match="loop delays"):
        foc.stability(foc.feedback(LOOP), method="matignon")


# ------------------------------------------------------------------ FOSS
def test_stability_foss_matignon_on_eigenvalues() -> None:
    A = np.array([[0.0, 1.0], [-2.0, -0.2]])
    for alpha, stable in ((0.5, True), (0.95, True), (1.2, False)):
        sys = foc.FOSS(A, [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]], alpha)
        rep = foc.stability(sys)
        assert rep.stable is stable and rep.stable is sys.is_stable()
        np.testing.assert_allclose(
            np.sort_complex(rep.roots), np.sort_complex(np.linalg.eigvals(A))
        )
        b = foc.stability(sys, method="argument-principle")
        assert b.stable is stable
        assert foc.stability(sys.to_fotf()).stable is stable


def test_stability_control_statespace_input() -> None:
    sys = ct.ss([[-1, 2], [0, 0.5]], [[1], [1]], [[1, 0]], [[0]])
    rep = foc.stability(sys)
    assert rep.n_unstable == 1 and rep.q == 1.0


def test_stability_report_is_frozen_and_readable() -> None:
    rep = foc.stability(foc.fotf("1/(s^0.5+1)"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        rep.stable = False  # type: ignore[misc]
    text = repr(rep)
    assert text.startswith("StabilityReport(stable=True") and "n_unstable=0" in text


def test_stability_rejects_method() -> None:
    with pytest.raises(ValueError, match="method must be one of 'argument-principle', 'auto'"):
        foc.stability(foc.fotf("1/(s+1)"), method="routh")


def test_stability_rejects_tol() -> None:
    with pytest.raises(ValueError, match="tol must be >= 0"):
        foc.stability(foc.fotf("1/(s+1)"), tol=-1.0)


def test_stability_rejects_sys() -> None:
    with pytest.raises(TypeError, match="sys must be an FOTF, a FOSS"):
        foc.stability([1, 2, 3])
