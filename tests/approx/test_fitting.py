"""Tests of focontrol.approx.fitting.fit_frequency (Book §12.3)."""

from __future__ import annotations

import control
import numpy as np
import pytest

import focontrol as foc
from tests.approx._helpers import monic


@pytest.mark.parametrize("iterations", [0, 20])
@pytest.mark.parametrize(
    ("num", "den"),
    [
        pytest.param([2.0, 3.0, 5.0], [1.0, 4.0, 6.0, 4.0], id="3rd order"),
        pytest.param([1.0, 0.0, 4.0, 1.0], [1.0, 2.0, 3.0, 2.0, 1.0], id="lightly damped"),
        pytest.param([0.5, 10.0], [1.0, 101.0, 100.0], id="two decades apart"),
        pytest.param([3.0, 1.0, 7.0], [1.0, 0.5, 2.0], id="biproper"),
    ],
)
def test_fit_frequency_recovers_rational_tf(num: list, den: list, iterations: int) -> None:
    G0 = control.tf(num, den)
    w = np.logspace(-2, 3, 60)
    G = foc.fit_frequency(w, G0(1j * w), len(num) - 1, len(den) - 1, iterations=iterations)
    assert G.dt == 0
    n, d = monic(G)
    # exact up to rounding times the conditioning of the monomial basis (the
    # double pole pair of "lightly damped" costs about 1e-8)
    np.testing.assert_allclose(n, num, rtol=1e-7, atol=1e-8)
    np.testing.assert_allclose(d, den, rtol=1e-7, atol=1e-8)
    np.testing.assert_allclose(G(1j * w), G0(1j * w), rtol=1e-7)


@pytest.mark.parametrize("iterations", [0, 10])
def test_fit_frequency_recovers_discrete_tf(iterations: int) -> None:
    dt = 0.05
    b = np.array([0.2, -0.1, 0.05])
    a = np.array([1.0, -1.2, 0.5])
    G0 = control.tf(b, a, dt)
    w = np.linspace(0.1, np.pi / dt, 80)
    G = foc.fit_frequency(w, G0(np.exp(1j * w * dt)), 2, 2, dt=dt, iterations=iterations)
    assert G.dt == dt
    np.testing.assert_allclose(G.num[0][0], b, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(G.den[0][0], a, rtol=1e-9, atol=1e-12)


def test_fit_frequency_discrete_unequal_orders() -> None:
    # invfreqz convention: b(z^-1) of length nb+1, a(z^-1) of length na+1
    dt = 0.1
    G0 = control.tf([0.3, 0.0, 0.0], [1.0, -0.7, 0.0], dt)  # 0.3 / (1 - 0.7 z^-1)
    w = np.linspace(0.05, np.pi / dt, 40)
    G = foc.fit_frequency(w, G0(np.exp(1j * w * dt)), 0, 1, dt=dt)
    np.testing.assert_allclose(G(np.exp(1j * w * dt)), G0(np.exp(1j * w * dt)), rtol=1e-10)
    np.testing.assert_allclose(G.poles(), [0.7], rtol=1e-10)


def test_fit_frequency_book_invfreqs_example() -> None:
    # Book §12.3.1: s**-0.5, w = logspace(-2, 2, 100), orders 4/4, invfreqs
    # (Levy, non-iterative; docs/errata.md E12.13)
    w = np.logspace(-2, 2, 100)
    H = 1.0 / (1j * w) ** 0.5
    G = foc.fit_frequency(w, H, 4, 4, iterations=0)
    n, d = monic(G)
    np.testing.assert_allclose(n, [0.02889, 17.08, 1102, 1.027e4, 4567], rtol=6e-4)
    np.testing.assert_allclose(d, [1, 172.1, 4378, 1.148e4, 459.8], rtol=6e-4)
    # unweighted equation error favours high frequencies (docs/errata.md E12.13)
    ratio = G(1j * w) / H
    assert np.angle(ratio[0], deg=True) == pytest.approx(32.3, abs=0.1)
    assert np.max(np.abs(20 * np.log10(np.abs(ratio[w > 10])))) < 0.11


def test_fit_frequency_book_example_7() -> None:
    # Book Example 7: QFT controller (10.20) fitted on logspace(-4, 0), 4/4
    w = np.logspace(-4, 0, 50)
    s = 1j * w
    h = (
        1.8393
        * ((s + 0.011) / s) ** 0.96
        * ((8.8e-5 * s + 1) / (8.096e-5 * s + 1)) ** 1.76
        / (1 + s / 0.29) ** 2
    )
    G = foc.fit_frequency(w, h, 4, 4, iterations=0)
    n, d = monic(G)
    np.testing.assert_allclose(n, [2.213e-7, 1.732e-6, 0.1547, 0.001903, 2.548e-6], rtol=6e-4)
    np.testing.assert_allclose(d, [1, 0.5817, 0.08511, 0.000147, 1.075e-9], rtol=6e-4)
    assert np.all(G.poles().real < 0)


def test_fit_frequency_sk_lowers_output_error() -> None:
    w = np.logspace(-2, 2, 100)
    H = 1.0 / (1j * w) ** 0.5
    errs = []
    for it in (0, 20):
        G = foc.fit_frequency(w, H, 4, 4, iterations=it)
        errs.append(float(np.sum(np.abs(H - G(1j * w)) ** 2)))
    assert errs[1] < 0.5 * errs[0]


def test_fit_frequency_relative_weights() -> None:
    # weights = 1/|H|^2 turn the criterion into a relative one: much better
    # low-frequency fit of s**-0.5 than the unweighted fit
    w = np.logspace(-2, 2, 100)
    H = 1.0 / (1j * w) ** 0.5
    G = foc.fit_frequency(w, H, 4, 4, weights=1 / np.abs(H) ** 2)
    ratio = G(1j * w) / H
    assert np.max(np.abs(20 * np.log10(np.abs(ratio)))) < 0.9
    assert np.max(np.abs(np.angle(ratio, deg=True))) < 7.2
    assert np.all(G.poles().real < 0)


def test_fit_frequency_stable_option() -> None:
    # data of an unstable system: stable=True reflects the pole
    w = np.logspace(-1, 2, 50)
    G0 = control.tf([1.0], [1.0, -1.0])
    G = foc.fit_frequency(w, G0(1j * w), 0, 1, iterations=0)
    np.testing.assert_allclose(G.poles(), [1.0], rtol=1e-10)
    Gs = foc.fit_frequency(w, G0(1j * w), 0, 1, stable=True)
    assert np.all(Gs.poles().real < 0)
    # with the pole reflected, the numerator is the output-error optimum
    err = np.sum(np.abs(G0(1j * w) - Gs(1j * w)) ** 2)
    for b0 in (0.9, 1.1):
        Gp = control.tf([b0 * Gs.num[0][0][-1]], Gs.den[0][0])
        assert err <= np.sum(np.abs(G0(1j * w) - Gp(1j * w)) ** 2)


def test_fit_frequency_stable_discrete() -> None:
    dt = 0.1
    G0 = control.tf([1.0, 0.0], [1.0, -1.25], dt)
    w = np.linspace(0.05, np.pi / dt, 40)
    Gs = foc.fit_frequency(w, G0(np.exp(1j * w * dt)), 0, 1, dt=dt, stable=True)
    assert np.all(np.abs(Gs.poles()) < 1)


def test_fit_frequency_rejects_omega() -> None:
    with pytest.raises(ValueError, match="omega must be > 0"):
        foc.fit_frequency([0.0, 1.0], [1.0, 1.0], 0, 0)
    with pytest.raises(ValueError, match="omega must be 1-dimensional"):
        foc.fit_frequency([[1.0, 2.0]], [[1.0, 1.0]], 0, 0)
    with pytest.raises(ValueError, match="omega must contain only finite"):
        foc.fit_frequency([1.0, np.inf], [1.0, 1.0], 0, 0)
    with pytest.raises(ValueError, match=r"omega must be <= pi/dt"):
        foc.fit_frequency([1.0, 40.0], [1.0, 1.0], 0, 0, dt=0.1)


def test_fit_frequency_rejects_H() -> None:
    with pytest.raises(ValueError, match="H must have shape"):
        foc.fit_frequency([1.0, 2.0], [1.0, 1.0, 1.0], 0, 0)


def test_fit_frequency_rejects_nb_na() -> None:
    with pytest.raises(ValueError, match="nb must be >= 0"):
        foc.fit_frequency([1.0, 2.0], [1.0, 1.0], -1, 0)
    with pytest.raises(ValueError, match="na must be >= 0"):
        foc.fit_frequency([1.0, 2.0], [1.0, 1.0], 0, -2)
    with pytest.raises(ValueError, match="unknowns need at least"):
        foc.fit_frequency([1.0, 2.0], [1.0, 1.0], 2, 2)


def test_fit_frequency_rejects_weights() -> None:
    with pytest.raises(ValueError, match="weights must be >= 0"):
        foc.fit_frequency([1.0, 2.0], [1.0, 1.0], 0, 0, weights=[1.0, -1.0])
    with pytest.raises(ValueError, match="weights must have shape"):
        foc.fit_frequency([1.0, 2.0], [1.0, 1.0], 0, 0, weights=[1.0])


def test_fit_frequency_rejects_dt_and_iterations() -> None:
    with pytest.raises(ValueError, match="dt must be > 0"):
        foc.fit_frequency([1.0, 2.0], [1.0, 1.0], 0, 0, dt=0.0)
    with pytest.raises(ValueError, match="iterations must be >= 0"):
        foc.fit_frequency([1.0, 2.0], [1.0, 1.0], 0, 0, iterations=-1)
