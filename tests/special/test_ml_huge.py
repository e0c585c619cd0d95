"""Mittag-Leffler functions at huge arguments (|z|^(1/alpha) >= 1e3, up to the double range).

References: mpmath at 40 digits through closed forms that mpmath evaluates by its
own asymptotics (E^gamma_{1,beta}(z) = 1F1(gamma; beta; z) / Gamma(beta),
E_{1/2}(z) = exp(z^2) erfc(-z), E_{2,1}(z) = cosh(sqrt z), E_{2,2}(z) = sinh(sqrt z)
/ sqrt z), the Hankel-keyhole integral (slow), and the contour method where both
apply. Overflow must come out as inf and underflow as the correctly rounded
algebraic tail -sum_k z^-k / Gamma(beta - alpha k) (or 0), with no numpy warnings.
"""

from __future__ import annotations

import math
import warnings

import mpmath as mp
import numpy as np
import pytest

from focontrol.special import mittag_leffler, mittag_leffler_deriv

RTOL = 1e-13
_BIG = mp.mpf(2) ** 1024


def _to_complex(v: mp.mpc) -> complex:
    def part(x: mp.mpf) -> float:
        if abs(x) >= _BIG:
            return math.copysign(math.inf, float(mp.sign(x)))
        return float(x)

    return complex(part(mp.re(v)), part(mp.im(v)))


def _quiet(fn, *args):  # type: ignore[no-untyped-def]
    """Call fn with every numpy/Python warning turned into an error."""
    with warnings.catch_warnings(), np.errstate(over="raise", divide="raise", invalid="raise"):
        warnings.simplefilter("error")
        return fn(*args)


def _close(got: complex, ref: complex, rtol: float = RTOL) -> bool:
    if math.isinf(abs(ref)):
        # overflow: infinite where the reference is, with its sign; a finite
        # component next to an infinite one only has to be finite too
        return all(
            (math.isinf(r) and g == r) or (not math.isinf(r) and not math.isinf(g))
            for g, r in ((got.real, ref.real), (got.imag, ref.imag))
        )
    return abs(got - ref) <= rtol * abs(ref)


def test_issue_values_overflow_and_underflow() -> None:
    """Issue 10 item 3: E_0.5(1e154) was -5.6e-155, 0.0 with overflow warnings above."""
    for x in (1e20, 1e154, 1e155, 1e200, 1e308):
        assert _quiet(mittag_leffler, x, 0.5) == math.inf
        tail = 1.0 / (math.sqrt(math.pi) * x)  # -1/(x Gamma(1 - 1/2)) at z = -x
        assert _quiet(mittag_leffler, -x, 0.5) == pytest.approx(tail, rel=1e-15)
    for a in (0.3, 0.9, 1.5, 2.5):
        for g in (0.5, 1.0, 2.0, 3.0):
            assert _quiet(mittag_leffler, 1e300, a, 1.0, g) == math.inf
    # -1/(x Gamma(1 - alpha)), alpha = 1.5: representable far beyond 1e155
    assert _quiet(mittag_leffler, -1e300, 1.5) == pytest.approx(
        -1e-300 / math.gamma(-0.5), rel=1e-15
    )
    # subnormal and underflowing tails are rounded, not flushed or garbage:
    # E^2_{1/2,2}(-x) = x^-2 (1 + O(1/x)) (first coefficient 1/Gamma(2 - 1) = 1)
    assert abs(_quiet(mittag_leffler, -1e155, 0.5, 2.0, 2.0) - 1e-310) <= 5e-324
    assert _quiet(mittag_leffler, -1e200, 0.5, 1.0, 3.0) == 0.0  # |E| ~ 1e-800


@pytest.mark.parametrize("gamma", [0.5, 1.0, 2.0, 3.0, 1.7])
def test_huge_alpha1_matches_hyp1f1(gamma: float) -> None:
    """E^gamma_{1,beta}(z) = 1F1(gamma; beta; z)/Gamma(beta), overflow and algebraic sectors."""
    for beta in (1.0, 0.5, -0.7):
        for lz in (4.0, 16.0, 154.5, 307.0):
            for ang in (math.pi, 2.2, -1.9, 1.2, 0.0):
                r = 10.0**lz
                z = complex(r * math.cos(ang), r * math.sin(ang))
                real = ang in (0.0, math.pi)
                if real:
                    z = complex(math.copysign(r, math.cos(ang)), 0.0)
                with mp.workdps(40):
                    ref = _to_complex(mp.hyp1f1(gamma, beta, mp.mpc(z)) * mp.rgamma(beta))
                got = complex(_quiet(mittag_leffler, z.real if real else z, 1.0, beta, gamma))
                # the exponential sector is conditioned like |z| eps (phase of e^z)
                tol = RTOL if abs(ang) > 2.0 or lz > 20 else RTOL + 8e-16 * r
                assert _close(got, ref, tol), (z, beta, gamma, got, ref)


def test_huge_closed_forms_alpha_half_and_two() -> None:
    with mp.workdps(40):
        for x in (1e6, 1e30, 1e154):
            ref = _to_complex(mp.exp(mp.mpf(x) ** 2) * mp.erfc(mp.mpf(x)))
            assert _quiet(mittag_leffler, -x, 0.5) == pytest.approx(ref.real, rel=RTOL)
            # E_{1/2,3/2}(z) = (E_{1/2}(z) - 1)/z
            e32 = (mp.exp(mp.mpf(x) ** 2) * mp.erfc(mp.mpf(x)) - 1) / (-mp.mpf(x))
            assert _quiet(mittag_leffler, -x, 0.5, 1.5) == pytest.approx(float(e32), rel=RTOL)
        for x in (1e6, 1e10, 1e15):
            sq = mp.sqrt(mp.mpf(x))
            # E_{2,1}(-x) = cos(sqrt x), E_{2,2}(-x) = sin(sqrt x)/sqrt x; phase ~ sqrt(x) eps
            tol = RTOL + 2e-16 * float(sq)
            assert abs(_quiet(mittag_leffler, -x, 2.0) - float(mp.cos(sq))) <= tol
            got = _quiet(mittag_leffler, -x, 2.0, 2.0)
            assert abs(got - float(mp.sin(sq) / sq)) <= tol / float(sq)
            assert _quiet(mittag_leffler, x, 2.0) == pytest.approx(float(mp.cosh(sq)), rel=tol)


def test_huge_agrees_with_contour_method() -> None:
    """Second method: where |z|^(1/alpha) is 1e3..1e4 the contour integration still applies."""
    from focontrol.special._ml_opc import OpcSettings, opc_eval

    rng = np.random.default_rng(7)
    for alpha, beta, gamma in ((0.3, 1.0, 0.5), (0.8, 0.8, 2.0), (1.3, 2.0, 1.0), (2.5, 0.5, 3.0)):
        mod = 10.0 ** (alpha * rng.uniform(3.05, 4.0, 40))
        z = mod * np.exp(1j * rng.uniform(-math.pi, math.pi, 40))
        got = _quiet(mittag_leffler, z, alpha, beta, gamma)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ref, _ = opc_eval(z, alpha, beta, gamma, False, OpcSettings(max_nodes=1500))
        ok = np.isfinite(ref) & np.isfinite(got)
        cond = np.abs(z) ** (1.0 / alpha) / alpha * 2.3e-16  # phase of e^(s_j)
        err = np.abs(got[ok] - ref[ok])
        assert np.all(err <= (RTOL + 4 * cond[ok]) * np.abs(ref[ok]) + 1e-15)
        # where the contour method overflows the expansion does too
        assert np.all(np.isinf(np.abs(got[~np.isfinite(ref)])))


def test_huge_deriv() -> None:
    """d^k/dz^k E_{1,beta}(z) = k! 1F1(k+1; k+beta; z)/Gamma(k+beta); overflow stays inf."""
    for beta in (1.0, 0.5):
        for k in (1, 2):
            for x in (-1e20, -1e200, -1e300):
                with mp.workdps(40):
                    ref = float(
                        mp.factorial(k) * mp.hyp1f1(k + 1, k + beta, x) * mp.rgamma(k + beta)
                    )
                got = _quiet(mittag_leffler_deriv, x, 1.0, beta, k)
                assert got == pytest.approx(ref, rel=RTOL, abs=0.0)
    for a in (0.5, 1.5):
        assert _quiet(mittag_leffler_deriv, 1e200, a, 1.0, 2) == math.inf
        # alpha E'_alpha(z) = E_{alpha,alpha}(z) ~ -1/(z^2 Gamma(-alpha))
        lhs = a * _quiet(mittag_leffler_deriv, -1e150, a, 1.0, 1)
        rhs = _quiet(mittag_leffler, -1e150, a, a)
        assert lhs == pytest.approx(rhs, rel=RTOL)
        assert rhs == pytest.approx(-1e-300 / math.gamma(-a), rel=1e-15)


def _keyhole(z: float, alpha: float, beta: float, gamma: float) -> float:
    """Hankel keyhole |s| = 1 plus the negative axis, by mpmath.quad (no roots contribute)."""
    with mp.workdps(40 + int(2 * math.log10(abs(z)))):
        zz, a, b, g = mp.mpf(z), mp.mpf(alpha), mp.mpf(beta), mp.mpf(gamma)

        def side(r: mp.mpf, sgn: int) -> mp.mpc:
            lr = mp.log(r) + sgn * 1j * mp.pi
            return mp.exp(-b * lr) * mp.power(1 - zz * mp.exp(-a * lr), -g)

        def circ(t: mp.mpf) -> mp.mpc:
            s = mp.expj(t)
            return mp.exp(s) * mp.power(s, -b) * mp.power(1 - zz * mp.power(s, -a), -g) * 1j * s

        ray = mp.quad(lambda r: mp.exp(-r) * (side(r, -1) - side(r, 1)), [1, 10, 40, mp.inf])
        tot = (ray + mp.quad(circ, [-mp.pi, 0, mp.pi])) / (2j * mp.pi)
        return float(mp.re(tot))


@pytest.mark.slow
@pytest.mark.parametrize(
    ("x", "alpha", "beta", "gamma"),
    [
        (-1e20, 0.5, 1.0, 1.0),
        (-1e10, 0.5, 1.0, 2.0),
        (-1e154, 0.8, 0.5, 2.0),
        (-1e200, 1.5, 1.0, 1.0),
        (-1e300, 1.5, 0.5, 3.0),
        (-1e40, 0.3, 2.0, 0.5),
    ],
)
def test_huge_negative_axis_keyhole(x: float, alpha: float, beta: float, gamma: float) -> None:
    ref = _keyhole(x, alpha, beta, gamma)
    got = _quiet(mittag_leffler, x, alpha, beta, gamma)
    assert got == pytest.approx(ref, rel=RTOL, abs=0.0)
