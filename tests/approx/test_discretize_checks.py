"""Accuracy band and stability verdicts of discretize (issue 10 item 16; Book §12.2)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

import focontrol as foc
from focontrol.approx import DiscreteFilter, discretize
from focontrol.approx._filter_checks import pole_verdict


def _independent_error(f: DiscreteFilter, alpha: float, w: float) -> float:
    """|H - (jw)^alpha| / |(jw)^alpha| with H from the expanded polynomials (Horner in z)."""
    z = np.exp(1j * w * f.dt)
    h = np.polyval(f.b[::-1], 1 / z) / np.polyval(f.a[::-1], 1 / z)
    g = (1j * w) ** alpha
    return float(abs(h - g) / abs(g))


def test_tustin_cfe_default_band_at_dt_0p01() -> None:
    f = discretize(0.5, 0.01, method="tustin-cfe")
    assert f.target == 0.5 and f.band_rtol == 0.1
    lo, hi = f.valid_band  # type: ignore[misc]
    # independent edges: where the error crosses rtol = 0.1
    ref_lo = brentq(lambda w: _independent_error(f, 0.5, w) - 0.1, 1.0, 50.0)
    ref_hi = brentq(lambda w: _independent_error(f, 0.5, w) - 0.1, 50.0, 300.0)
    assert lo == pytest.approx(ref_lo, rel=2e-3) and hi == pytest.approx(ref_hi, rel=2e-3)
    assert lo == pytest.approx(7.34, abs=0.01) and hi == pytest.approx(141.9, abs=0.1)
    w = np.geomspace(lo * 1.01, hi * 0.99, 50)
    assert np.all(f.relative_error(w) <= 0.1)
    assert f.relative_error([0.1])[0] == pytest.approx(_independent_error(f, 0.5, 0.1), rel=1e-9)
    assert f.relative_error([0.1])[0] > 3.0  # the CFE flattens far below its band


def test_band_request_outside_the_valid_band_warns() -> None:
    with pytest.warns(foc.AccuracyWarning, match=r"only on 7\.33.*–141\.9 rad/s, not on the"):
        discretize(0.5, 0.01, method="tustin-cfe", band=(0.1, 100.0))
    with pytest.warns(foc.AccuracyWarning, match="above the Nyquist frequency 314.2"):
        discretize(0.5, 0.01, method="tustin-cfe", band=(10.0, 400.0))
    f = discretize(0.5, 0.01, method="tustin-cfe", band=(10.0, 100.0))  # covered: silent
    assert f.valid_band is not None
    # a stricter tolerance narrows the band
    g = discretize(0.5, 0.01, method="tustin-cfe", rtol=0.01)
    assert g.band_rtol == 0.01
    assert g.valid_band[0] > f.valid_band[0] and g.valid_band[1] < f.valid_band[1]  # type: ignore[index]


def test_band_of_an_fotf_and_of_an_fir() -> None:
    G = foc.fotf("(s^0.5+1)/s")
    f = discretize(G, 0.01, method="tustin-cfe")
    assert f.target is G
    lo, hi = f.valid_band  # type: ignore[misc]
    w = np.geomspace(max(lo, 1e-3), hi, 20)
    ref = np.abs(f.frequency_response(w) / G.frequency_response(w) - 1)
    np.testing.assert_allclose(f.relative_error(w), ref, rtol=1e-12)
    assert np.all(ref <= 0.1)
    # short-memory FIR: flat below ~1/L, so the band starts near 10/(M T)
    h = discretize(0.5, 0.01, method="gl", N=1000)
    assert 0.05 < h.valid_band[0] < 0.5  # type: ignore[index]


def test_integrator_poles_are_not_reported_and_cancelled_factors_neither() -> None:
    # (s+1)/(s^1.5+s) with Tustin: a common (1 + z^-1)^2 factor gave "max |pole| = 1"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        f = discretize(foc.fotf("(s+1)/(s^1.5+s)"), 0.01, method="tustin-cfe")
        discretize(foc.fotf("(s^0.5+1)/s"), 0.01, method="sts", N=100)
        discretize(1.0, 0.01, method="tustin-cfe")  # the exact Tustin pole at z = -1
    assert np.max(np.abs(f.poles())) > 1.0  # the roots are off the circle by rounding


def test_sts_nyquist_pole_is_reported_where_it_is() -> None:
    G = foc.fopid(1.0, 0.5, 0.1, 0.8, 0.6)
    with pytest.warns(foc.AccuracyWarning) as rec:
        f = discretize(G, 0.01, method="sts", N=50)
    msg = str(rec[0].message)
    assert "unstable: pole at z = -1.0000768" in msg and "integral action" in msg
    p = f.poles()
    worst = p[np.argmax(np.abs(p))]
    assert worst.real < -1.0 and abs(worst.imag) < 1e-12
    growth = 1.0 / math.log(abs(worst))
    assert f"every {growth:.3g} samples" in msg


def test_pole_verdict_marginal_and_unstable() -> None:
    marginal = DiscreteFilter([1.0], [1.0, 0.0, 1.0], 0.1, method="x")  # poles +-j
    assert "marginally stable: pole on the unit circle" in pole_verdict(marginal)  # type: ignore[operator]
    assert "15.71 rad/s" in pole_verdict(marginal)  # type: ignore[operator]
    unstable = DiscreteFilter([1.0], [1.0, -2.2, 1.21], 0.1)  # double pole at 1.1
    assert "unstable: pole at z = 1.1" in pole_verdict(unstable)  # type: ignore[operator]
    assert pole_verdict(DiscreteFilter([1.0], [1.0, -1.0], 0.1)) is None  # integrator
    assert pole_verdict(DiscreteFilter([1.0], [1.0, -0.5], 0.1)) is None


def test_band_bad_input() -> None:
    with pytest.raises(ValueError, match="band must be"):
        discretize(0.5, 0.01, method="gl", band=(10.0, 1.0))
    with pytest.raises(ValueError, match="band must be"):
        discretize(0.5, 0.01, method="gl", band=(1.0, 2.0, 3.0))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="rtol must be"):
        discretize(0.5, 0.01, method="gl", rtol=0.0)
    plain = DiscreteFilter([1.0, -1.0], [1.0], 0.01)
    assert plain.valid_band is None and plain.target is None and plain.band_rtol is None
    assert plain.accurate_band() is None
    with pytest.raises(ValueError, match=r"not built by focontrol\.discretize"):
        plain.relative_error([1.0])
    with pytest.raises(ValueError, match="rtol must be"):
        plain.accurate_band(1.5)


def test_issue_repro_integrator_84_percent_at_0p1() -> None:
    # the default I^0.5 by tustin-cfe at T = 0.01: 84 % error at 0.1 rad/s, silent before
    f = discretize(-0.5, 0.01, method="tustin-cfe")
    assert f.relative_error([0.1])[0] == pytest.approx(_independent_error(f, -0.5, 0.1), rel=1e-9)
    assert f.relative_error([0.1])[0] == pytest.approx(0.840, abs=1e-3)
    lo, hi = f.valid_band  # type: ignore[misc]
    assert lo == pytest.approx(7.86, abs=0.01) and hi == pytest.approx(148.1, abs=0.1)
    with pytest.warns(foc.AccuracyWarning, match=r"relative error 0\.84 at 0\.1 rad/s"):
        discretize(-0.5, 0.01, method="tustin-cfe", band=(0.1, 100.0))
