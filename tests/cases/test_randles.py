"""Generalized Randles circuit of Book §14.3."""

from __future__ import annotations

import math

import numpy as np
import pytest

from focontrol.cases import randles_circuit, randles_study

R2 = math.sqrt(2.0)


def _exact(w: np.ndarray) -> np.ndarray:
    s = 1j * w
    num = 100 * s**1.25 + R2 * s**0.75 + 10010 * s**0.5 + 100 * R2
    return num / (s**1.25 + R2 / 100 * s**0.75 + 0.1 * s**0.5)


def test_randles_circuit_impedance_reading() -> None:
    c = randles_circuit()
    w = np.logspace(-4, 6, 50)
    # independent: the circuit evaluated element by element
    s = 1j * w
    z1, z2, z3, z4 = 100.0, 1e4 * s**-0.75, 1e5, R2 * 1e3 * s**-0.5
    direct = z1 + z2 * (z3 + z4) / (z2 + z3 + z4)
    got = c.impedance.frequency_response(w)
    assert np.max(np.abs(got / direct - 1)) < 1e-12
    assert np.max(np.abs(got / _exact(w) - 1)) < 1e-12
    # Z -> 100 ohm at high frequency, ~ s^-0.5 (Warburg) at low frequency
    assert abs(c.impedance.frequency_response(np.array([1e12]))[0]) == pytest.approx(100, rel=1e-3)
    # the admittance reading of (14.7) gives 1/100 ohm at high frequency (E14.3)
    a = randles_circuit("admittance")
    assert abs(a.impedance.frequency_response(np.array([1e12]))[0]) == pytest.approx(0.01, rel=1e-3)


def test_randles_sk_recovers_exact_coefficients() -> None:
    r = randles_study()
    assert r.max_rel_error < 1e-4
    assert max(r.max_spurious) < 1e-6
    p = dict(r.params)
    assert p["b3"] == pytest.approx(0.0141421, rel=1e-5)
    assert p["a2"] == pytest.approx(1.001e4, rel=1e-3)  # printed digits
    # the printed Z differs from the exact one by the rounding of 0.0141
    assert r.printed_rel_error == pytest.approx(1.1e-4, abs=0.1e-4)
    fits = {q: (err, ok) for q, _n, err, _c, ok in r.fits}
    assert fits[0.25][0] < 1e-10 and fits[0.25][1]
    # the integer-order (q = 1, 4th order) fit is far worse (and ill-posed)
    assert fits[1.0][0] > 1e8 * fits[0.25][0]
    assert fits[1.0][0] > 0.1
    assert fits[0.5][0] > 1e-3


def test_randles_bad_input() -> None:
    with pytest.raises(ValueError, match="convention"):
        randles_circuit("resistance")
    with pytest.raises(ValueError, match="points"):
        randles_study(points=5)
