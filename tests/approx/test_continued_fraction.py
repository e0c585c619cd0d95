"""Tests of focontrol.approx.continued_fraction (Book §12.1.1)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.interpolate import pade

import focontrol as foc
from focontrol.approx.continued_fraction import _pade_binomial
from tests.approx._helpers import monic, ratio_errors


def _errors(G: object, alpha: float, w: np.ndarray) -> tuple[float, float]:
    return ratio_errors(G(1j * w) / (1j * w) ** alpha)  # type: ignore[operator]


@pytest.mark.parametrize("beta", [-0.5, 0.3, 0.77, -0.91])
@pytest.mark.parametrize("n", [1, 3, 5])
def test_pade_binomial_matches_scipy_pade(beta: float, n: int) -> None:
    # independent reference: scipy's Padé from the binomial Taylor series
    from scipy.special import binom

    taylor = [binom(beta, k) for k in range(2 * n + 1)]
    p_ref, q_ref = pade(taylor, n, n)
    p, q = _pade_binomial(beta, n)
    np.testing.assert_allclose(p, p_ref.coeffs[::-1] / q_ref.coeffs[-1], rtol=1e-7)
    np.testing.assert_allclose(q, q_ref.coeffs[::-1] / q_ref.coeffs[-1], rtol=1e-7)


def test_cfe_book_example_1_h1() -> None:
    # Book Example 1, "low-frequency CFE" H1 (0.478 read 0.480: docs/errata.md
    # E12.11); it is the high-frequency CFE of (s + 0.1)**-0.5
    num, den = monic(foc.cfe(-0.5, w0=0.1, N=4, kind="high"))
    np.testing.assert_allclose(num, [0.351, 1.405, 0.843, 0.157, 0.009], rtol=2e-3, atol=5e-4)
    np.testing.assert_allclose(den, [1, 1.333, 0.480, 0.064, 0.002844], rtol=1e-3)


def test_cfe_book_example_1_h2() -> None:
    # Book Example 1, "high-frequency CFE" H2: the same approximant for
    # (1 + 10 s)**-0.5 ~ (10 s)**-0.5, i.e. 10**-0.5 times ours
    G = foc.cfe(-0.5, w0=0.1, N=4, kind="high")
    num = np.asarray(G.num[0][0]) * 10**-0.5
    den = np.asarray(G.den[0][0])
    scale = 1.0 / num[0]
    np.testing.assert_allclose(num * scale, [1, 4, 2.4, 0.448, 0.0256], rtol=1e-12)
    np.testing.assert_allclose(den * scale, [9, 12, 4.32, 0.576, 0.0256], rtol=1e-12)


def test_cfe_center_equals_carlson_for_half() -> None:
    # Book §12.1.1: Padé of (1 + y)**-0.5 with y = s - 1 is Carlson's H3
    G = foc.cfe(-0.5, 1.0, 4, kind="center")
    H = foc.carlson(-0.5, 1.0, 2)
    s = 1j * np.logspace(-3, 3, 31)
    np.testing.assert_allclose(G(s), H(s), rtol=1e-12)


@pytest.mark.parametrize("alpha", [-0.8, -0.3, 0.25, 0.6])
def test_cfe_low_is_mirror_of_high(alpha: float) -> None:
    w0 = 3.0
    lo = foc.cfe(alpha, w0, 5, kind="low")
    hi = foc.cfe(alpha, w0, 5, kind="high")
    s = 1j * np.logspace(-3, 3, 25)
    np.testing.assert_allclose(lo(s), w0 ** (2 * alpha) / hi(w0**2 / s), rtol=1e-10)


@pytest.mark.parametrize("kind", ["center", "high", "low"])
@pytest.mark.parametrize("alpha", [-0.9, -0.45, 0.2, 0.75])
@pytest.mark.parametrize("N", [1, 4, 7])
def test_cfe_stable_minimum_phase(kind: str, alpha: float, N: int) -> None:
    G = foc.cfe(alpha, 2.0, N, kind=kind)
    for r in (G.poles(), G.zeros()):
        assert len(r) == N
        assert np.all(r.real < 0) and np.all(np.abs(r.imag) < 1e-9 * np.abs(r.real))


# documented bands (w0 = 1) where the error is <= 0.5 dB and 5 deg
_BANDS = {
    ("center", 2): (0.27, 3.8),
    ("center", 4): (0.077, 12.9),
    ("center", 6): (0.037, 27),
    ("center", 8): (0.022, 47),
    ("center", 10): (0.014, 72),
    ("high", 4): (11, 13.2),
    ("high", 6): (11.2, 27.8),
    ("high", 8): (11.3, 47.5),
    ("high", 10): (11.3, 72.6),
    ("low", 4): (0.076, 0.091),
    ("low", 6): (0.036, 0.089),
    ("low", 8): (0.022, 0.089),
    ("low", 10): (0.014, 0.089),
}


@pytest.mark.parametrize(("kind", "N"), list(_BANDS), ids=[f"{k}-{n}" for k, n in _BANDS])
def test_cfe_documented_bands(kind: str, N: int) -> None:
    lo, hi = _BANDS[(kind, N)]
    w0 = 5.0  # bands scale with w0
    w = np.logspace(np.log10(lo * w0), np.log10(hi * w0), 200)
    for alpha in np.linspace(0.02, 0.98, 9):
        for a in (alpha, -alpha):
            mag, ph = _errors(foc.cfe(a, w0, N, kind=kind), a, w)
            assert mag <= 0.5 and ph <= 5.0, (a, mag, ph)


def test_cfe_center_error_decreases_with_N() -> None:
    w = np.logspace(-1, 1, 201)
    errs = [_errors(foc.cfe(0.5, 1.0, N), 0.5, w)[0] for N in (2, 4, 6, 8)]
    assert all(b < a / 3 for a, b in itertools.pairwise(errs))
    assert errs[-1] < errs[0] / 300
    mag, ph = _errors(foc.cfe(0.5, 1.0, 4), 0.5, w)
    assert mag <= 0.2 and ph <= 2.0


@pytest.mark.parametrize("alpha", [1.5, -1.25, 2.4])
def test_cfe_splits_integer_part(alpha: float) -> None:
    n = int(np.trunc(alpha))
    s = 1j * np.logspace(-1, 1, 9)
    G = foc.cfe(alpha, 1.0, 5)
    np.testing.assert_allclose(G(s), foc.cfe(alpha - n, 1.0, 5)(s) * s**n, rtol=1e-10)


def test_cfe_rejects_w0() -> None:
    with pytest.raises(ValueError, match="w0 must be > 0"):
        foc.cfe(0.5, w0=0.0)


def test_cfe_rejects_N() -> None:
    with pytest.raises(ValueError, match="N must be >= 1"):
        foc.cfe(0.5, N=0)


def test_cfe_rejects_kind() -> None:
    with pytest.raises(ValueError, match="kind must be one of 'center', 'high', 'low'"):
        foc.cfe(0.5, kind="middle")
