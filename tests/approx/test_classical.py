"""Tests of focontrol.approx.classical: Carlson, Matsuda, Charef (Book §12.1.1)."""

from __future__ import annotations

import numpy as np
import pytest

import focontrol as foc
from tests.approx._helpers import ratio_errors


def _errors(G: object, target: object, w: np.ndarray) -> tuple[float, float]:
    return ratio_errors(G(1j * w) / target(1j * w))  # type: ignore[operator]


def _stable_min_phase(G: object) -> bool:
    return bool(np.all(G.poles().real < 0) and np.all(G.zeros().real < 0))  # type: ignore[attr-defined]


# -- Carlson -------------------------------------------------------------------


def test_carlson_book_example_1_h3() -> None:
    G = foc.carlson(-0.5)
    num = np.asarray(G.num[0][0]) / G.num[0][0][0]
    den = np.asarray(G.den[0][0]) / G.num[0][0][0]
    np.testing.assert_allclose(num, [1, 36, 126, 84, 9], rtol=1e-13)
    np.testing.assert_allclose(den, [9, 84, 126, 36, 1], rtol=1e-13)


@pytest.mark.parametrize(
    ("alpha", "N", "degree", "band"),
    [
        (0.5, 2, 4, (0.077, 12.9)),
        (-0.5, 2, 4, (0.077, 12.9)),
        (0.5, 3, 13, (0.0084, 119)),
        (1 / 3, 2, 5, (0.081, 12.4)),
        (-1 / 3, 2, 5, (0.081, 12.4)),
        (0.25, 2, 6, (0.075, 13.4)),
        (-0.25, 2, 6, (0.075, 13.4)),
    ],
)
def test_carlson_documented_band(alpha: float, N: int, degree: int, band: tuple) -> None:
    w0 = 0.2
    G = foc.carlson(alpha, w0, N)
    assert len(G.poles()) == degree
    assert _stable_min_phase(G)
    w = w0 * np.logspace(np.log10(band[0]), np.log10(band[1]), 300)
    mag, ph = _errors(G, lambda s: s**alpha, w)
    assert mag <= 0.5 and ph <= 5.0
    np.testing.assert_allclose(G(w0), w0**alpha, rtol=1e-12)  # exact at s = w0


def test_carlson_converges_fast() -> None:
    w = np.logspace(-1, 1, 101)
    errs = [_errors(foc.carlson(0.5, 1.0, N), lambda s: s**0.5, w)[0] for N in (1, 2, 3)]
    assert errs[0] > 1.5 and errs[1] < 0.2 and errs[2] < 2e-4


def test_carlson_splits_integer_part() -> None:
    s = 1j * np.logspace(-1, 1, 7)
    np.testing.assert_allclose(foc.carlson(1.5)(s), foc.carlson(0.5)(s) * s, rtol=1e-12)


@pytest.mark.parametrize("alpha", [2 / 3, 0.45, -0.6, 1 / 11])
def test_carlson_rejects_alpha(alpha: float) -> None:
    with pytest.raises(ValueError, match="alpha must be n"):
        foc.carlson(alpha)


def test_carlson_rejects_N() -> None:
    with pytest.raises(ValueError, match="N must be >= 1"):
        foc.carlson(0.5, N=0)
    with pytest.raises(ValueError, match="N must be small enough"):
        foc.carlson(0.5, N=5)


def test_carlson_rejects_w0() -> None:
    with pytest.raises(ValueError, match="w0 must be > 0"):
        foc.carlson(0.5, w0=-1.0)


# -- Matsuda -------------------------------------------------------------------


def test_matsuda_book_example_1_h4() -> None:
    # Book Example 1, H4; nine points on [0.1, 10] (Book §12.1.1)
    G = foc.matsuda(-0.5, 0.1, 10, N=4)
    num = np.asarray(G.num[0][0]) / G.den[0][0][0]
    den = np.asarray(G.den[0][0]) / G.den[0][0][0]
    np.testing.assert_allclose(num, [0.08549, 4.877, 20.84, 12.99, 1], rtol=5e-4)
    np.testing.assert_allclose(den, [1, 13, 20.84, 4.876, 0.08551], rtol=5e-4)


@pytest.mark.parametrize("alpha", [-0.7, 0.3, 0.5, 1.6])
def test_matsuda_interpolates(alpha: float) -> None:
    wb, wh, N = 0.01, 100.0, 5
    G = foc.matsuda(alpha, wb, wh, N)
    pts = np.logspace(-2, 2, 2 * N + 1)
    np.testing.assert_allclose(G(pts).real, pts**alpha, rtol=1e-9)


@pytest.mark.parametrize("alpha", np.linspace(0.02, 0.98, 9).tolist())
@pytest.mark.parametrize("sign", [1, -1])
def test_matsuda_documented_error(alpha: float, sign: int) -> None:
    a = sign * alpha
    target = lambda s: s**a  # noqa: E731
    G = foc.matsuda(a, 0.1, 10, 4)
    assert _stable_min_phase(G)
    mag, ph = _errors(G, target, np.logspace(-1, 1, 300))
    assert mag <= 0.2 and ph <= 1.0
    inner = np.logspace(-2, 2, 300)
    mag, ph = _errors(foc.matsuda(a, 1e-3, 1e3, 6), target, inner)
    assert mag <= 0.41 and ph <= 2.6
    mag, ph = _errors(foc.matsuda(a, 1e-3, 1e3, 12), target, inner)
    assert mag <= 0.014 and ph <= 0.08


def test_matsuda_rejects_band() -> None:
    with pytest.raises(ValueError, match="wh must be > wb"):
        foc.matsuda(0.5, 10.0, 1.0)
    with pytest.raises(ValueError, match="wb must be > 0"):
        foc.matsuda(0.5, -1.0, 1.0)


def test_matsuda_rejects_N() -> None:
    with pytest.raises(ValueError, match="N must be >= 1"):
        foc.matsuda(0.5, N=0)


# -- Charef --------------------------------------------------------------------


@pytest.mark.parametrize("y", [0.25, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0])
def test_charef_documented_error(y: float) -> None:
    p, wh = 2.0, 2e3
    w = np.r_[1e-6, np.logspace(-4, np.log10(wh), 800)]
    for alpha in np.linspace(0.02, 0.98, 9):
        for a in (alpha, -alpha):
            G = foc.charef(a, p, wh, max_error_db=y)
            assert _stable_min_phase(G)
            np.testing.assert_allclose(G(0.0).real, 1.0, rtol=1e-12)
            mag, ph = _errors(G, lambda s, a=a: (1 + s / p) ** a, w)
            assert mag <= 0.95 * y and ph <= max(5.0, 5.2 * y), (a, mag, ph)


def test_charef_structure() -> None:
    # alpha = -m: K zeros, K + 1 poles in a geometric sequence with ratios a, b
    m, y, p, wh = 0.4, 1.0, 1.0, 1e3
    G = foc.charef(-m, p, wh, y)
    poles = np.sort(-G.poles().real)
    zeros = np.sort(-G.zeros().real)
    assert len(poles) == len(zeros) + 1
    a = 10 ** (y / (10 * (1 - m)))
    b = 10 ** (y / (10 * m))
    np.testing.assert_allclose(poles[0], p * np.sqrt(b), rtol=1e-10)
    np.testing.assert_allclose(zeros / poles[:-1], a, rtol=1e-10)
    np.testing.assert_allclose(poles[1:] / zeros, b, rtol=1e-10)
    assert poles[-1] >= 10 * wh / (a * b)
    # the positive exponent is the reciprocal design
    s = 1j * np.logspace(-2, 3, 11)
    np.testing.assert_allclose(foc.charef(m, p, wh, y)(s) * G(s), 1.0, rtol=1e-10)


def test_charef_integer_part_exact() -> None:
    s = 1j * np.logspace(-2, 2, 9)
    np.testing.assert_allclose(
        foc.charef(-1.5, 1.0, 1e3)(s), foc.charef(-0.5, 1.0, 1e3)(s) / (1 + s), rtol=1e-10
    )
    np.testing.assert_allclose(foc.charef(2.0, 3.0, 1e3)(s), (1 + s / 3) ** 2, rtol=1e-12)


def test_charef_rejects_p() -> None:
    with pytest.raises(ValueError, match="p must be > 0"):
        foc.charef(-0.5, p=0.0)


def test_charef_rejects_wh() -> None:
    with pytest.raises(ValueError, match="wh must be > p"):
        foc.charef(-0.5, p=10.0, wh=5.0)


def test_charef_rejects_max_error_db() -> None:
    with pytest.raises(ValueError, match="max_error_db must be > 0"):
        foc.charef(-0.5, max_error_db=0.0)
