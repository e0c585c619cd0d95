"""Principal-sheet root finder vs the companion route, mpmath and closed forms."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

import focontrol as foc
from focontrol import NumericalError
from focontrol.cases.paper_pidk import closed_loop_model
from focontrol.lti.commensurate import lambda_polynomial, principal_sheet_roots
from focontrol.lti.fpoly import FPoly
from focontrol.lti.sheet_roots import count_sheet_roots, sheet_roots


def _companion(p: FPoly, q: float) -> np.ndarray:
    lam = np.roots(lambda_polynomial(p, q, p.min_order))
    return principal_sheet_roots(lam, q, integer=False)


def _match(a: np.ndarray, b: np.ndarray) -> float:
    """Largest relative distance from each root of a to the nearest of b (same sizes)."""
    assert a.size == b.size
    return max((float(np.min(np.abs(b - x)) / abs(x)) for x in a), default=0.0)


def _random_sparse(rng: np.random.Generator) -> tuple[FPoly, float]:
    q = float(rng.choice([0.1, 0.05, 0.2, 0.3, 0.7, 0.9, 1.5]))
    deg = int(rng.integers(2, 50))
    ks = np.unique(np.r_[0, deg, rng.integers(1, deg, int(rng.integers(0, 5)))])
    c = rng.standard_normal(ks.size) * 10.0 ** rng.uniform(-3, 3, ks.size)
    p = FPoly(c, ks * q)
    if p.is_integer_order():
        p = FPoly(c, ks * q + np.where(ks > 0, 0.5 * q, 0.0))  # keep it fractional
        q = 0.5 * q
    return p, q


def test_random_sparse_commensurate_agree_with_companion() -> None:
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(60):
        p, q = _random_sparse(rng)
        fast = sheet_roots(p)
        ref = _companion(p, q)
        # every fast root is a root: backward error at rounding level
        scale = np.abs(p.coeffs)[None, :] * np.abs(fast)[:, None] ** p.orders[None, :]
        assert np.all(np.abs(p(fast)) <= 1e-11 * np.sum(scale, axis=1))
        worst = max(worst, _match(fast, ref), _match(ref, fast))
    # the companion roots themselves are only good to ~1e-10 on these
    assert worst < 1e-9


def test_random_subset_against_mpmath_polyroots() -> None:
    rng = np.random.default_rng(3)
    for _ in range(2):
        q = 0.25
        deg = int(rng.integers(16, 30))
        ks = np.unique(np.r_[0, deg, rng.integers(1, deg, 3)])
        c = rng.standard_normal(ks.size)
        p = FPoly(c, ks * q + 0.0)
        if p.is_integer_order():
            continue
        P = lambda_polynomial(p, q)
        with mp.workdps(50):
            lam = mp.polyroots(
                [mp.mpf(float(x)) for x in P[::-1]], maxsteps=300, extraprec=300, asc=True
            )
        ref = principal_sheet_roots(np.array([complex(x) for x in lam]), q, integer=False)
        fast = sheet_roots(p)
        assert _match(fast, ref) < 1e-12 and _match(ref, fast) < 1e-12


def test_paper_pidk_099_loop_lambda_degree_600() -> None:
    """k = 0.99: lambda = s^0.01, degree 600, six principal-sheet poles, one at 8.4e59."""
    g = closed_loop_model(0.99)
    fast = g.poles()
    assert fast.size == 6
    assert fast[-1].real == pytest.approx(8.376645e59, rel=1e-6)
    # the huge pole: the two leading terms balance, s^0.01 = -c(5.99)/c(6)
    c = dict(zip(g.den.orders, g.den.coeffs, strict=True))
    assert fast[-1].real == pytest.approx((-c[5.99] / c[6.0]) ** 100, rel=1e-9)
    for z in fast:
        with mp.workdps(40):
            f = sum(mp.mpf(float(ci)) * mp.mpc(z) ** mp.mpf(float(ai)) for ai, ci in c.items())
            fd = sum(
                mp.mpf(float(ci * ai)) * mp.mpc(z) ** mp.mpf(float(ai - 1)) for ai, ci in c.items()
            )
            # one Newton step at 40 digits moves the root by < 1e-12 relative
            assert abs(f / fd) / abs(z) < 1e-12
    rep = foc.stability(g)
    assert rep.method == "principal-sheet" and rep.n_unstable == 2 and not rep.stable
    assert rep.q == pytest.approx(0.01)


@pytest.mark.slow
def test_paper_pidk_099_loop_companion_cross_check() -> None:
    g = closed_loop_model(0.99)
    ref = g.poles(method="companion")
    assert _match(g.poles(), ref) < 1e-10
    old = foc.stability(g, method="matignon")
    assert old.n_unstable == foc.stability(g).n_unstable == 2


def test_lambda_degree_2000_and_non_commensurate() -> None:
    g = foc.fotf("1/(s^2+1.2s^0.999+1)")  # q = 0.001, lambda-degree 2000
    p = g.poles()
    assert p.size == 2
    np.testing.assert_allclose(g.den(p), 0, atol=1e-13)
    # no base order at all: s^sqrt(2) + 2 s^0.3 + 1
    d = FPoly([1.0, 2.0, 1.0], [math.sqrt(2), 0.3, 0.0])
    r = sheet_roots(d)
    with mp.workdps(40):
        for z in r:
            f = lambda s: mp.power(s, mp.sqrt(2)) + 2 * mp.power(s, mp.mpf(0.3)) + 1  # noqa: E731
            z_ref = complex(mp.findroot(f, mp.mpc(z)))
            assert abs(z - z_ref) <= 1e-14 * abs(z_ref)
    assert count_sheet_roots(d).inside == r.size == 2


def test_closed_forms_binomials_cut_and_multiple_roots() -> None:
    # s^2.3 + 1: s = exp(+-j pi/2.3) only (|arg s| < pi)
    r = sheet_roots(FPoly([1.0, 1.0], [2.3, 0.0]))
    np.testing.assert_allclose(r, np.exp([-1j * math.pi / 2.3, 1j * math.pi / 2.3]), rtol=1e-14)
    # s^1.5 + s^0.5 = s^0.5 (s + 1): the root s = -1 on the negative real axis
    np.testing.assert_allclose(sheet_roots(FPoly([1.0, 1.0], [1.5, 0.5])), [-1.0], rtol=1e-14)
    # s^6.5 + 1: 6 roots exp(j (2k+1) pi / 6.5) with |arg| < pi (k = -3..2)
    r = sheet_roots(FPoly([1.0, 1.0], [6.5, 0.0]))
    ref = np.exp(1j * np.pi * (2 * np.arange(-3, 3) + 1) / 6.5)
    assert _match(r, ref) < 1e-14 and r.size == 6
    # (s^0.5 + 2)^2 (s^0.5 + ...): a double root s = 4 e^{...}: (s^0.5 - (1+j))(conj) squared
    p = FPoly([1.0, -2.0, 2.0], [1.0, 0.5, 0.0]) ** 2  # double roots at s = (1 +- j)^2 = +-2j
    r = sheet_roots(p)
    assert r.size == 4
    # a double root is ill-conditioned: ~sqrt(eps) times the coefficient scale
    np.testing.assert_allclose(np.sort_complex(r), [-2j, -2j, 2j, 2j], atol=1e-5)


def test_huge_orders_are_counted_fast_or_refused_with_the_option() -> None:
    d = FPoly([1.0, 1.0], [1e5, 0.0])
    c = count_sheet_roots(d, math.pi / 2)
    assert c.inside == 50000 and c.on_rays == 0  # exp(j (2k+1) pi / 1e5), |arg| < pi/2
    with pytest.raises(NumericalError, match="max_roots=5000"):
        sheet_roots(d)
    rep = foc.stability(foc.fotf("1/(s^100000+1)"))
    assert not rep.stable and rep.n_unstable == 50000 and "max_roots" in rep.message
    assert foc.stability(foc.fotf("1/(s^1000000+1)")).n_unstable == 500000
    with pytest.raises(NumericalError, match="max_roots"):
        foc.fotf("1/(s^100000+1)").poles()
    # the bound is the option: s^2000.5 + 1 has 2000 principal-sheet roots
    d2 = FPoly([1.0, 1.0], [2000.5, 0.0])
    with pytest.raises(NumericalError, match="max_roots=1000"):
        sheet_roots(d2, max_roots=1000)
    r = sheet_roots(d2)
    assert r.size == 2000
    np.testing.assert_allclose(np.abs(r), 1.0, rtol=1e-13)


def test_stability_routes_agree_on_marginal_and_boundary_cases() -> None:
    # imaginary-axis pair: s^1.5 ... (s^0.5)^4 + 1 = s^2 + 1 written fractionally
    g = foc.fotf("1/(s^2.01 + s^0.01 + 1)")
    fast = foc.stability(g)
    slow = foc.stability(g, method="argument-principle")
    assert fast.method == "principal-sheet" and fast.stable == slow.stable
    g0 = foc.fotf("1/(s^0.01*(s^1.2+1))")
    assert foc.stability(g0).marginal
    with pytest.raises(ValueError, match="principal-sheet"):
        foc.stability(foc.fotf("1/(s+exp(-s))"), method="principal-sheet")


def test_bad_input() -> None:
    with pytest.raises(ValueError, match="delay-free"):
        sheet_roots(FPoly([1.0, 1.0], [1.5, 0.0], [1.0, 0.0]))
    with pytest.raises(ValueError, match="max_roots"):
        sheet_roots(FPoly([1.0, 1.0], [1.5, 0.0]), max_roots=0)
    with pytest.raises(ValueError, match="phi"):
        count_sheet_roots(FPoly([1.0, 1.0], [1.5, 0.0]), phi=4.0)
    with pytest.raises(ValueError, match="method"):
        foc.fotf("1/(s^0.5+1)").poles(method="eig")


@pytest.mark.parametrize(
    "model",
    [
        "1/(s^(2/3)-s^(1/2)+1/2)",
        "1/(s^(2/3)-s^(1/2)+3/2)",
        "1/(0.8s^2.2+0.5s^0.9+1)",
        "(s^0.5+1)/(s^2.3+2s^1.1+0.5)",
        "1/(s^1.5-2s^0.5+3)",
        "1/(s^2.3+1)",
        "1/(s^0.7*(s^1.3+2))",
        "1/(s^3-s^2.5+0.2)",
    ],
)
def test_stability_decisions_agree_across_routes(model: str) -> None:
    g = foc.fotf(model)
    fast = foc.stability(g, method="principal-sheet")
    comp = foc.stability(g, method="matignon")
    assert fast.method == "principal-sheet"
    assert (fast.stable, fast.marginal, fast.n_unstable) == (
        comp.stable,
        comp.marginal,
        comp.n_unstable,
    )
    if fast.poles[fast.poles != 0].size:
        assert fast.min_angle_margin == pytest.approx(comp.min_angle_margin, abs=1e-9)
    else:  # no principal-sheet root: the fast route reports the bound q pi/2
        assert fast.min_angle_margin == pytest.approx(fast.q * math.pi / 2, rel=1e-15)
        assert fast.min_angle_margin <= comp.min_angle_margin


@pytest.mark.parametrize("k", [0.2, 0.4, 0.6, 0.8, 0.99])
def test_paper_loops_fast_route_agrees_with_matignon(k: float) -> None:
    g = closed_loop_model(k)
    fast = foc.stability(g, method="principal-sheet")
    if k == 0.99:
        assert not fast.stable and fast.n_unstable == 2  # companion: see the slow test
        return
    comp = foc.stability(g, method="matignon")
    assert fast.stable == comp.stable and fast.n_unstable == comp.n_unstable
    assert _match(fast.poles, comp.poles) < 1e-10


def test_forced_argument_principle_on_huge_orders_is_bounded() -> None:
    rep = foc.stability(foc.fotf("1/(s^100000+1)"), method="argument-principle")
    assert rep.method == "argument-principle" and rep.n_unstable == 50000
    with pytest.raises(ValueError, match="max_roots"):
        foc.stability(foc.fotf("1/(s^1e9+1)"), method="matignon")


def test_dense_products_of_random_lambda_roots() -> None:
    """Dense coefficients (products of random lambda-factors): duplicates of an
    ill-conditioned root are merged, the count is met, the roots match."""
    rng = np.random.default_rng(5)
    for _ in range(12):
        q = float(rng.choice([0.3, 0.45, 0.7]))
        n = int(rng.integers(3, 25))
        lam = rng.uniform(-3, 1, n // 2) + 1j * rng.uniform(0, 3, n // 2)
        lam = np.concatenate([lam, lam.conj(), rng.uniform(-3, 2, n % 2 + 1)])
        P = np.real(np.poly(lam))
        p = FPoly(P, np.arange(P.size - 1, -1, -1) * q)
        if p.is_integer_order():
            continue
        fast = sheet_roots(p)
        ref = principal_sheet_roots(lam, q, integer=False)
        assert _match(fast, ref) < 1e-8 and _match(ref, fast) < 1e-8
