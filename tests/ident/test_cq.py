"""Lubich's convolution quadrature (BDF2) of transfer functions known by their values.

References: exact Mittag-Leffler responses of FOTFs (rational and fractional),
observed orders of convergence, and the refinement's error estimate.
"""

from __future__ import annotations

import numpy as np
import pytest

import focontrol as foc
from focontrol.ident._cq import cq_response_at, cq_step_response, cq_weights

from .._eoc import observed_order

OSC = foc.fotf("4/(s^2 + 0.4s + 4)")  # poles -0.2 +- 1.99j


def _errors(g: foc.FOTF, tf: float, ns: tuple[int, ...], t_from: float) -> list[float]:
    out = []
    for n in ns:
        t = np.linspace(0.0, tf, n)
        ref = foc.step_response(g, t, method="exact").outputs
        y = cq_step_response(g, t[1], n)
        out.append(float(np.max(np.abs(y - ref)[t >= t_from])))
    return out


def test_step_response_converges_at_order_two() -> None:
    ns = (1001, 2001, 4001, 8001)
    err = _errors(OSC, 20.0, ns, 0.0)
    assert observed_order([20.0 / (n - 1) for n in ns], err) == pytest.approx(2.0, abs=0.1)
    assert err[-1] < 5e-5


def test_fractional_step_response_is_second_order_away_from_zero() -> None:
    """1/(s^0.5 + 1): O(h^2) for t >= 1, the t^-1.5 h^2 start-up term near t = 0."""
    g = foc.fotf("1/(s^0.5 + 1)")
    ns = (1001, 2001, 4001)
    err = _errors(g, 10.0, ns, 1.0)
    assert observed_order([10.0 / (n - 1) for n in ns], err) >= 1.9
    assert err[-1] < 1e-6


def test_weights_of_an_integrator_are_the_bdf2_weights() -> None:
    """G = 1/s: sum w_k z^k = h/delta(z), delta = 3/2 - 2z + z^2/2, i.e. w_k = h (1 - 3^-(k+1)),
    from the partial fractions of 2/((1 - z)(3 - z))."""
    h, n = 0.1, 40
    w = cq_weights(lambda s: 1.0 / s, h, n)
    k = np.arange(n)
    # the FFT on the circle rho^(2N) = eps gives the weights to about sqrt(eps) = 1.5e-8
    np.testing.assert_allclose(w, h * (1.0 - 3.0 ** -(k + 1.0)), rtol=0, atol=3e-8 * h)


def test_refined_response_estimates_its_error() -> None:
    t = np.linspace(0.5, 30.0, 60)
    ref = foc.step_response(OSC, t, method="exact").outputs
    y, est = cq_response_at(OSC, t, "step", rtol=1e-7, max_n=2**17 + 1)
    assert est <= 1e-7
    assert np.max(np.abs(y - ref)) <= 10 * est * np.max(np.abs(ref))
    refi = foc.impulse_response(OSC, t, method="exact").outputs
    yi, est = cq_response_at(OSC, t, "impulse", rtol=1e-7, max_n=2**17 + 1)
    assert np.max(np.abs(yi - refi)) <= max(10 * est, 1e-7) * np.max(np.abs(refi))


def test_an_unresolved_oscillation_is_not_taken_for_converged() -> None:
    """An undamped mode at 10 rad/s over 1000 s: coarse grids damp it into a flat,
    self-consistent line; the 2.5x-per-halving test refuses that."""
    g = foc.fotf("100/(s^2 + 1e-6s + 100)")
    t = np.linspace(10.0, 1000.0, 50)
    _y, est = cq_response_at(g, t, "step", rtol=1e-6, max_n=2**15 + 1)
    assert est > 1e-2
