"""Tests of focontrol.approx.oustaloup (Book §12.1.2-§12.1.3)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import focontrol as foc
from tests.approx._helpers import monic, ratio_errors


def _errors(G: object, alpha: float, w: np.ndarray) -> tuple[float, float]:
    """Max |magnitude error| in dB and |phase error| in deg against (jw)**alpha."""
    return ratio_errors(G(1j * w) / (1j * w) ** alpha)  # type: ignore[operator]


@pytest.mark.parametrize(
    ("args", "num", "den"),
    [
        pytest.param(
            (-0.45, 1e-2, 1e3, 4),
            [0.04467, 21.45, 548.2, 783.2, 59.57],
            [1, 131.5, 920.3, 360.1, 7.499],
            id="Book Example 2, G1",
        ),
        pytest.param(
            (-0.45, 1e-2, 1e3, 5),
            [0.04467, 26.35, 1413, 7500, 3942, 188.4],
            [1, 209.3, 3982, 7500, 1399, 23.71],
            id="Book Example 2, G2",
        ),
        pytest.param(
            (-0.5, 1e-2, 1e2, 4),
            [0.1, 6.248, 35.45, 19.76, 1],
            [1, 19.76, 35.45, 6.248, 0.1],
            id="Book Example 4, H1",
        ),
    ],
)
def test_oustaloup_book_examples(args: tuple, num: list, den: list) -> None:
    n, d = monic(foc.oustaloup(*args))
    np.testing.assert_allclose(n, num, rtol=1.5e-3)
    np.testing.assert_allclose(d, den, rtol=1.5e-3)


@pytest.mark.parametrize("alpha", [-0.9, -0.5, -0.1, 0.1, 0.37, 0.5, 0.9])
@pytest.mark.parametrize(("wb", "wh", "N"), [(1e-3, 1e3, 5), (1e-2, 1e2, 3), (0.5, 2e4, 8)])
def test_oustaloup_invariants(alpha: float, wb: float, wh: float, N: int) -> None:
    G = foc.oustaloup(alpha, wb, wh, N)
    assert G.dt == 0
    assert len(G.poles()) == N and len(G.zeros()) == N
    np.testing.assert_allclose(abs(G(0.0)), wb**alpha, rtol=1e-10)
    num, _ = monic(G)
    np.testing.assert_allclose(num[0], wh**alpha, rtol=1e-10)  # G(inf)
    wc = np.sqrt(wb * wh)
    np.testing.assert_allclose(abs(G(1j * wc)), wc**alpha, rtol=1e-10)
    for r in (G.poles(), G.zeros()):
        assert np.all(np.abs(r.imag) == 0) and np.all(r.real < 0)


@pytest.mark.parametrize("alpha", np.linspace(0.02, 0.98, 13).tolist())
@pytest.mark.parametrize("sign", [1, -1])
def test_oustaloup_documented_error(alpha: float, sign: int) -> None:
    a = sign * alpha
    # one pair per decade: <= 0.25 dB, 6 deg in [10 wb, wh/10]
    w = np.logspace(-2, 2, 801)
    mag, ph = _errors(foc.oustaloup(a, 1e-3, 1e3, 6), a, w)
    assert mag <= 0.25 and ph <= 6.0
    # 1.5 pairs per decade: <= 0.05 dB
    mag, ph = _errors(foc.oustaloup(a, 1e-3, 1e3, 9), a, w)
    assert mag <= 0.05 and ph <= 6.0
    # defaults: 0.49 dB, 5.7 deg inside; 2.9 dB, 44 deg on the whole band
    mag, ph = _errors(foc.oustaloup(a), a, w)
    assert mag <= 0.5 and ph <= 5.8
    mag, ph = _errors(foc.oustaloup(a), a, np.logspace(-3, 3, 1201))
    assert mag <= 2.95 and ph <= 50.0 * alpha


def test_oustaloup_error_shrinks_with_pairs_per_decade() -> None:
    w = np.logspace(-1, 1, 401)  # far inside [1e-4, 1e4]: edge effects negligible
    n_pairs = [4, 6, 8, 12, 16]
    errs = [_errors(foc.oustaloup(0.5, 1e-4, 1e4, N), 0.5, w)[0] for N in n_pairs]
    assert all(b < a for a, b in itertools.pairwise(errs))
    # the ripple decays geometrically in the pairs per decade, N/8 here:
    # about a factor 10 per extra 0.5 pair per decade
    rate = np.polyfit(n_pairs, np.log10(errs), 1)[0]
    assert rate < -0.2
    assert errs[-1] < 5e-3


@pytest.mark.parametrize("alpha", [1.5, 2.3, -1.4, -2.7])
def test_oustaloup_splits_integer_part(alpha: float) -> None:
    G = foc.oustaloup(alpha, 1e-3, 1e3, 6)
    n = int(np.trunc(alpha))
    H = foc.oustaloup(alpha - n, 1e-3, 1e3, 6)
    w = np.logspace(-2, 2, 50)
    np.testing.assert_allclose(G(1j * w), H(1j * w) * (1j * w) ** n, rtol=1e-9)
    mag, ph = _errors(G, alpha, w)
    assert mag <= 0.25 and ph <= 6.0


@pytest.mark.parametrize("alpha", [0, 1, 2, -1, -3])
def test_oustaloup_integer_order_is_exact(alpha: int) -> None:
    G = foc.oustaloup(float(alpha))
    w = np.array([1e-3, 1.0, 7.0, 1e3])
    np.testing.assert_allclose(G(1j * w), (1j * w) ** alpha, rtol=1e-14)


# -- refined (modified) filter ------------------------------------------------


@pytest.mark.parametrize("alpha", [0.1, 0.2, 0.5, 0.7, 0.9])
def test_oustaloup_refined_structure(alpha: float) -> None:
    wb, wh, N, b, d = 1e-3, 1e3, 5, 10.0, 9.0
    G = foc.oustaloup_refined(alpha, wb, wh, N)
    assert len(G.poles()) == N + 2
    assert np.all(G.poles().real < 0)
    z = G.zeros()
    assert np.sum(np.abs(z) < 1e-12) == 1  # zero at s = 0
    assert np.all(z[np.abs(z) >= 1e-12].real < 0)
    assert abs(G(0.0)) < 1e-300 or abs(G(0.0)) == 0.0
    num, den = np.asarray(G.num[0][0]), np.asarray(G.den[0][0])
    hf = num[0] / den[0]
    np.testing.assert_allclose(hf, (d * wh / b) ** alpha / (1 - alpha), rtol=1e-10)
    # equals (d/b)**alpha * second-order factor * Oustaloup (Book §12.1.3)
    s = 1j * np.logspace(-4, 4, 17)
    fac = (d * s**2 + b * wh * s) / (d * (1 - alpha) * s**2 + b * wh * s + d * alpha)
    ref = (d / b) ** alpha * fac * foc.oustaloup(alpha, wb, wh, N)(s)
    np.testing.assert_allclose(G(s), ref, rtol=1e-9)


def test_oustaloup_refined_spec_figures() -> None:
    # Book §12.1.3, recomputed: s**0.5, N = 4, [1e-3, 1e3]: 1.48 dB / 8.0 deg
    # against Oustaloup's 1.01 dB / 25.8 deg (phase 38.4 deg at the centre)
    w = np.logspace(-3, 3, 3001)
    mag_r, ph_r = _errors(foc.oustaloup_refined(0.5, 1e-3, 1e3, 4), 0.5, w)
    mag_o, ph_o = _errors(foc.oustaloup(0.5, 1e-3, 1e3, 4), 0.5, w)
    assert mag_r == pytest.approx(1.48, abs=0.01) and ph_r == pytest.approx(8.0, abs=0.1)
    assert mag_o == pytest.approx(1.01, abs=0.01) and ph_o == pytest.approx(25.8, abs=0.1)
    centre = np.angle(foc.oustaloup(0.5, 1e-3, 1e3, 4)(1j), deg=True)
    assert centre == pytest.approx(38.4, abs=0.05)


@pytest.mark.parametrize("alpha", np.linspace(0.02, 0.98, 13).tolist())
def test_oustaloup_refined_documented_error(alpha: float) -> None:
    full = np.logspace(-3, 3, 1201)
    mag, ph = _errors(foc.oustaloup_refined(alpha), alpha, full)
    assert mag <= 1.22 and ph <= 6.45
    mag, ph = _errors(foc.oustaloup_refined(alpha), alpha, np.logspace(-2, 2, 801))
    assert mag <= 1.05 and ph <= 3.3
    mag, ph = _errors(foc.oustaloup_refined(alpha, 1e-3, 1e3, 6), alpha, full)
    assert mag <= 1.25 and ph <= 5.6


# -- bad input ---------------------------------------------------------------


@pytest.mark.parametrize("func", [foc.oustaloup, foc.oustaloup_refined])
def test_oustaloup_rejects_wb(func: object) -> None:
    with pytest.raises(ValueError, match="wb must be > 0"):
        func(0.5, 0.0, 1e3, 5)  # type: ignore[operator]
    with pytest.raises(ValueError, match="wh must be > wb"):
        func(0.5, 1e3, 1e3, 5)  # type: ignore[operator]
    with pytest.raises(ValueError, match="wh must be > wb"):
        func(0.5, 10.0, 1.0, 5)  # type: ignore[operator]


@pytest.mark.parametrize("func", [foc.oustaloup, foc.oustaloup_refined])
def test_oustaloup_rejects_N(func: object) -> None:
    with pytest.raises(ValueError, match="N must be >= 1"):
        func(0.5, 1e-3, 1e3, 0)  # type: ignore[operator]
    with pytest.raises(TypeError, match="N must be an integer"):
        func(0.5, 1e-3, 1e3, 4.0)  # type: ignore[operator]


def test_oustaloup_rejects_alpha() -> None:
    with pytest.raises(ValueError, match="alpha must be finite"):
        foc.oustaloup(float("nan"))
    with pytest.raises(TypeError, match="alpha must be a real number"):
        foc.oustaloup("0.5")  # type: ignore[arg-type]


@pytest.mark.parametrize("alpha", [0.0, 1.0, -0.5, 1.5])
def test_oustaloup_refined_rejects_alpha(alpha: float) -> None:
    with pytest.raises(ValueError, match=r"alpha must be in \(0, 1\)"):
        foc.oustaloup_refined(alpha, 1e-3, 1e3, 5)


def test_oustaloup_refined_rejects_b_d() -> None:
    with pytest.raises(ValueError, match="b must be > 0"):
        foc.oustaloup_refined(0.5, 1e-3, 1e3, 5, b=0.0)
    with pytest.raises(ValueError, match="d must be > 0"):
        foc.oustaloup_refined(0.5, 1e-3, 1e3, 5, d=-9.0)
