"""Tests of the per-period crossings of slowly varying delayed loops."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.analysis._delay_periods import _poly_cell_bounds, period_crossings, slow_cells
from focontrol.analysis.margins import _phase_fn, _stab_fn


@pytest.mark.parametrize(
    "text",
    [
        "0.0805s^0.34/(0.2422s^0.41 + 62.01s^0.05 + 1.965)",
        "(0.1685s^0.07 + 70.05)/(0.05439s^0.81 + 0.01768s^0.79 + 0.4427s^0.43)",
        "1/(s^2 + 0.05s + 1)",
        "(s^1.5 - 2s^0.3 + 0.5)/(3s^-0.2 + s^0.7)",
    ],
)
def test_cell_bounds_hold_inside_each_cell(text: str) -> None:
    """|p(j w)| and |dp(j w)/dw| stay within the cell bounds at 9 points per cell."""
    r = foc.fotf(text)
    w = np.geomspace(1e-2, 1e6, 81)
    t = np.linspace(0.0, 1.0, 9)
    x = w[:-1, None] * (w[1:, None] / w[:-1, None]) ** t[None, :]
    for p in (r.num, r.den):
        lo, hi, slope = _poly_cell_bounds(p, w)
        mag = np.abs(p(1j * x))
        dp = p.derivative()
        dmag = np.abs(1j * dp(1j * x))  # d p(j w)/dw = j p'(j w)
        assert np.all(mag >= lo[:, None] * (1 - 1e-12) - 1e-300)
        assert np.all(mag <= hi[:, None] * (1 + 1e-12))
        assert np.all(dmag <= slope[:, None] * (1 + 1e-12))


def test_slow_cells_exclude_a_resonance() -> None:
    """Around the resonance of 1/(s^2 + 0.01 s + 1) the log-derivative is ~1/0.005."""
    r = foc.fotf("1/(s^2 + 0.01s + 1)")
    w = np.geomspace(1e-2, 1e8, 1001)
    ok = slow_cells(r, w, 0.01)
    mid = 0.5 * (w[:-1] + w[1:])
    assert not np.any(ok[(mid > 0.5) & (mid < 2.0)])
    # far above: kappa ~ 2/w, so slow once 2/w (1 + 1/w^2) <= 5e-4
    assert np.all(ok[mid > 1e4]) and not np.any(ok[mid < 3e3])


def test_period_crossings_closed_form() -> None:
    """L = 2 e^{-s}/(s + 1): crossings solve w + atan(w) = (2k + 1) pi."""
    g = foc.fotf("2exp(-1s)/(s+1)")
    w_a, w_b = 1000.0, 1.0e4
    x, ws = period_crossings(g, np.array([5000.0]), w_a, w_b, _phase_fn(g), _stab_fn(g))
    assert x.size == 6 and ws.size == 6
    k = np.round((x + np.arctan(x) - math.pi) / (2 * math.pi))
    np.testing.assert_allclose(x + np.arctan(x), (2 * k + 1) * math.pi, rtol=1e-15, atol=0)
    np.testing.assert_array_equal(np.diff(k), 1.0)
    assert x[2] < 5000.0 < x[3]
    # |1 + L| is smallest within a quarter period of each crossover, near it
    np.testing.assert_allclose(ws, x, atol=1e-3)
    # the ends clip the list: nothing outside (w_a, w_b]
    x2, _ = period_crossings(g, np.array([w_a, w_b]), w_a, w_b, _phase_fn(g), _stab_fn(g))
    assert x2.size == 6 and x2.min() > w_a and x2.max() <= w_b
