"""Tests of focontrol.analysis.norms (Book §13.2.5.1, Example 17)."""

from __future__ import annotations

import math

import control as ct
import mpmath
import numpy as np
import pytest

import focontrol as foc
from focontrol import FOTF

EX14 = FOTF([-2, -4], [0.63, 0], [2, 3.8, 2.6, 2.5, 1.5], [3.501, 2.42, 1.798, 1.31, 0])


def _h2_mpmath(G: FOTF, breaks: list[float]) -> float:
    """Independent reference: mpmath quad of (1/pi) int_0^inf |G(jw)|^2 on split intervals."""
    c_n, o_n = G.num.coeffs, G.num.orders
    c_d, o_d = G.den.coeffs, G.den.orders

    def f(w: mpmath.mpf) -> mpmath.mpf:
        s = mpmath.mpc(0, w)
        n = sum(
            mpmath.mpf(float(c)) * s ** mpmath.mpf(float(a)) for c, a in zip(c_n, o_n, strict=True)
        )
        d = sum(
            mpmath.mpf(float(c)) * s ** mpmath.mpf(float(a)) for c, a in zip(c_d, o_d, strict=True)
        )
        return abs(n / d) ** 2

    with mpmath.workdps(25):
        val = mpmath.quad(f, [0, *breaks, mpmath.inf], maxdegree=10)
        return math.sqrt(float(val / mpmath.pi))


def test_h2norm_chapter13_example17_is_the_norm_not_its_square() -> None:
    """Book Ex. 17 prints 7.3808 = ||G||_2^2 (docs/errata.md E13.24): ||G||_2 = 2.71676."""
    val = foc.h2norm(EX14)
    assert val == pytest.approx(2.71676, abs=5e-6)
    assert val**2 == pytest.approx(7.3808, abs=5e-5)
    ref = _h2_mpmath(EX14, [0.1, 0.3, 0.474, 0.7, 1.0, 2.0, 10.0, 100.0])
    assert val == pytest.approx(ref, rel=1e-9)


def test_hinfnorm_chapter13_example17_global() -> None:
    """Book Ex. 17: ||G||_inf = 8.6115; checked against a dense brute-force grid."""
    val, wpk = foc.hinfnorm(EX14)
    assert val == pytest.approx(8.6115, abs=5e-5)
    w = np.linspace(0.45, 0.50, 200_001)
    brute = np.abs(EX14(1j * w))
    assert val >= brute.max() * (1 - 1e-15)
    assert val == pytest.approx(brute.max(), rel=1e-10)
    assert wpk == pytest.approx(w[np.argmax(brute)], abs=1e-6)


@pytest.mark.parametrize("alpha", [0.6, 0.75, 0.8, 1.25, 1.5, 1.9])
def test_h2norm_first_order_fo_closed_form(alpha: float) -> None:
    """||1/(s^a+1)||_2^2 = sin((1-mu) th)/(a sin(mu pi) sin th), mu = 1/a, th = a pi/2.

    From int_0^inf x^(mu-1)/(x^2 + 2x cos th + 1) dx = pi sin((1-mu) th)/(sin(mu pi) sin th).
    """
    mu, th = 1 / alpha, alpha * math.pi / 2
    ref = math.sqrt(math.sin((1 - mu) * th) / (alpha * math.sin(mu * math.pi) * math.sin(th)))
    G = FOTF([1.0], [0.0], [1.0, 1.0], [alpha, 0.0])
    assert foc.h2norm(G) == pytest.approx(ref, rel=1e-9)


@pytest.mark.parametrize(
    "sys",
    [
        ct.tf(1, [1, 1]),
        ct.tf([1, 2], [1, 0.1, 4]),
        ct.tf([1, 0, 3], [1, 2, 3, 1]),
        ct.tf(1, [1, 0.02, 1]),
    ],
    ids=["1st", "resonant", "zeros", "sharp"],
)
def test_h2norm_matches_python_control(sys: object) -> None:
    assert foc.h2norm(sys) == pytest.approx(ct.norm(sys, 2), rel=1e-9)


def test_h2norm_inf_cases_and_delay_invariance() -> None:
    assert foc.h2norm(foc.fotf("1/(s^0.5+1)")) == math.inf  # relative order 1/2
    assert foc.h2norm(foc.fotf("1/(s^0.5-1)")) == math.inf  # unstable
    assert foc.h2norm(foc.fotf("1/(s*(s+1))")) == math.inf  # marginal (integrator)
    assert foc.h2norm(foc.fotf("(s+1)/(s+2)")) == math.inf  # biproper
    a = foc.h2norm(foc.fotf("1/(s^1.3+0.4s^0.65+1)"))
    b = foc.h2norm(foc.fotf("exp(-3s)/(s^1.3+0.4s^0.65+1)"))
    assert a == pytest.approx(b, rel=1e-12)
    assert foc.h2norm(foc.FOTF(0.0)) == 0.0


@pytest.mark.parametrize("alpha", [1.2, 1.5, 1.8])
@pytest.mark.parametrize("A", [0.5, 2.0])
def test_hinfnorm_bode_ideal_closed_loop(alpha: float, A: float) -> None:
    """G = A/(s^alpha + A): M_r = 1/sin(alpha pi/2) at (-A cos(alpha pi/2))^(1/alpha)."""
    G = foc.feedback(A * foc.fotf("s") ** (-alpha))
    val, w = foc.hinfnorm(G)
    assert val == pytest.approx(1 / math.sin(alpha * math.pi / 2), rel=1e-12)
    assert w == pytest.approx((-A * math.cos(alpha * math.pi / 2)) ** (1 / alpha), rel=1e-7)


def test_hinfnorm_sharp_and_second_peak() -> None:
    """A narrow resonance and a higher peak above a lower one (not a local search)."""
    zeta = 1e-3
    G = foc.fotf(f"1/(s^2+{2 * zeta}s+1)")
    val, w = foc.hinfnorm(G)
    assert val == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-12)
    assert w == pytest.approx(math.sqrt(1 - 2 * zeta**2), rel=1e-9)
    H = foc.fotf("1/(s^1.6+0.5s^0.8+1)") + foc.fotf("3/(0.01s^1.9+0.005s^0.95+1)")
    val, w = foc.hinfnorm(H)
    grid = np.geomspace(1e-3, 1e3, 400_001)
    m = np.abs(H(1j * grid))
    assert val >= m.max() * (1 - 1e-14) and w > 5


def test_hinfnorm_limits_and_unstable() -> None:
    assert foc.hinfnorm(foc.fotf("(s^0.7+2)/(s^0.7+1)")) == (2.0, 0.0)
    val, w = foc.hinfnorm(foc.fotf("(2s^0.7+1)/(s^0.7+1)"))
    assert val == pytest.approx(2.0) and w == math.inf
    assert foc.hinfnorm(foc.fotf("1/(s^0.5*(s+1))")) == (math.inf, 0.0)
    val, w = foc.hinfnorm(foc.fotf("1/(s^2+1)"))
    assert val == math.inf and w == pytest.approx(1.0, rel=1e-9)
    val, w = foc.hinfnorm(foc.fotf("1/(s^0.5-1)"))
    assert val == math.inf and math.isnan(w)
    assert foc.hinfnorm(foc.fotf("s^0.5")) == (math.inf, math.inf)


def test_hinfnorm_rejects_sys() -> None:
    with pytest.raises(TypeError, match="sys must be an FOTF"):
        foc.hinfnorm(np.ones(3))


def test_h2norm_rejects_rtol() -> None:
    with pytest.raises(ValueError, match="rtol must be > 0"):
        foc.h2norm(foc.fotf("1/(s+1)"), rtol=0.0)
    with pytest.raises(TypeError, match="rtol must be a real number"):
        foc.h2norm(foc.fotf("1/(s+1)"), rtol="tight")
