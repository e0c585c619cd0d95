"""Nested-FFT memory sums and product-integration weights (private helpers)."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

from focontrol.fode._history import _BLOCK, _direct_sums, _Memory
from focontrol.fode._weights import (
    l1_weights,
    rectangle_weights,
    trapezoid_start,
    trapezoid_weights,
)


@pytest.mark.parametrize("n_steps", [0, 1, 5, _BLOCK - 1, _BLOCK, _BLOCK + 1, 257, 1500])
def test_memory_matches_direct_sums(n_steps: int) -> None:
    rng = np.random.default_rng(n_steps)
    k1 = rng.standard_normal((2, n_steps + 1))
    k2 = rng.standard_normal((2, n_steps + 1))
    sig = rng.standard_normal((3, n_steps + 1))
    mem = _Memory([(np.array([0, 2]), k1), (np.array([1]), k2)], 3, n_steps)
    got = np.zeros((2, 3, n_steps + 1))
    for n in range(n_steps + 1):
        got[:, :, n] = mem.sums(n)
        mem.push(n, sig[:, n])
    for r in range(2):
        np.testing.assert_allclose(got[r, [0, 2]], _direct_sums(k1[r], sig[[0, 2]]), atol=1e-11)
        np.testing.assert_allclose(got[r, 1], _direct_sums(k2[r], sig[1]), atol=1e-11)


@pytest.mark.parametrize("n_steps", [300, 4100])
def test_memory_single_group_matches_direct_sums(n_steps: int) -> None:
    # one group spanning every column (no fancy indexing), decaying PI kernels:
    # dense squares up to 256 lags, FFT squares with the head summed directly beyond
    rng = np.random.default_rng(7)
    ker = np.vstack([rectangle_weights(0.4, n_steps + 1), trapezoid_weights(0.4, n_steps + 1)])
    sig = rng.standard_normal((2, n_steps + 1))
    mem = _Memory([(np.array([0, 1]), ker)], 2, n_steps)
    got = np.zeros((2, 2, n_steps + 1))
    for n in range(n_steps + 1):
        got[:, :, n] = mem.sums(n)
        mem.push(n, sig[:, n])
    for r in range(2):
        ref = _direct_sums(ker[r], sig)
        scale = np.abs(ker[r][1:]).sum() * np.abs(sig).max()
        assert np.max(np.abs(got[r] - ref)) <= 1e-14 * scale


def _mp_weights(alpha: float, m: int) -> tuple[float, float, float, float]:
    p = mp.mpf(alpha) + 1
    g = mp.gamma(p + 1)
    mm = mp.mpf(m)
    trap = ((mm + 1) ** p - 2 * mm**p + (mm - 1) ** p) / g
    start = ((mm - 1) ** p - mm ** (p - 1) * (mm - p)) / g
    rect = (mm ** (p - 1) - (mm - 1) ** (p - 1)) / mp.gamma(p)
    beta = 1 - mp.mpf(min(alpha, 0.9))
    l1 = (mm + 1) ** beta - 2 * mm**beta + (mm - 1) ** beta
    return float(trap), float(start), float(rect), float(l1)


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.9, 1.5])
def test_pi_weights_match_mpmath(alpha: float) -> None:
    mp.mp.dps = 40
    n = 100001
    trap = trapezoid_weights(alpha, n)
    start = trapezoid_start(alpha, n)
    rect = rectangle_weights(alpha, n)
    a1 = min(alpha, 0.9)
    _, l1c = l1_weights(a1, n)
    for m in [1, 2, 7, 15, 16, 100, 100000]:
        ref = _mp_weights(alpha, m)
        ref_l1 = _mp_weights(a1, m)[3]
        assert trap[m] == pytest.approx(ref[0], rel=1e-12)
        assert start[m] == pytest.approx(ref[1], rel=1e-12)
        assert rect[m] == pytest.approx(ref[2], rel=1e-12)
        assert l1c[m] == pytest.approx(ref_l1, rel=1e-12)
    assert trap[0] == pytest.approx(1.0 / math.gamma(alpha + 2.0))
