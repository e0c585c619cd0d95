"""Tests of focontrol.analysis.margins (Book §2.3.4, §4.1, §13.2.5)."""

from __future__ import annotations

import math

import control as ct
import mpmath
import numpy as np
import pytest

import focontrol as foc

# integer-order loops: python-control's polynomial method is the reference
PARITY = [
    pytest.param(ct.tf(1, [1, 2, 1, 0]), id="type1-3rd"),
    pytest.param(ct.tf([1, 1], [1, 0, 0]), id="double-integrator-lead"),
    pytest.param(ct.tf(1, [1, 1, 0]), id="type1-2nd"),
    pytest.param(ct.tf(-1, [1, 1]), id="negative-dc"),
    pytest.param(ct.tf(10, [1, 3, 3, 1]), id="unstable-cl"),
    pytest.param(ct.tf([1, 0.5], [1, 2, 3, 4, 0]), id="multi-crossing"),
    pytest.param(ct.tf(50, [1, 9, 30, 40]), id="3rd-order"),
    pytest.param(ct.tf([0.5, 1], [1, 0.2, 1, 0]), id="resonant"),
    pytest.param(ct.tf(2, [1, 0.1, 1]) * ct.tf(1, [1, 1]), id="lightly-damped"),
    pytest.param(
        ct.ss([[0, 1, 0], [0, 0, 1], [-6, -11, -6]], [[0], [0], [1]], [[10, 0, 0]], [[0]]),
        id="statespace",
    ),
]


@pytest.mark.parametrize("sys", PARITY)
def test_stability_margins_matches_python_control(sys: object) -> None:
    ours = foc.stability_margins(sys)
    ref = ct.stability_margins(sys)
    np.testing.assert_allclose(np.array(ours, float), np.array(ref, float), rtol=1e-6)
    allo = foc.stability_margins(sys, returnall=True)
    allr = ct.stability_margins(sys, returnall=True)
    for a, b in zip(allo, allr, strict=True):
        assert a.shape == b.shape
        np.testing.assert_allclose(a, b, rtol=1e-6)


@pytest.mark.parametrize("sys", PARITY)
def test_margin_matches_python_control(sys: object) -> None:
    np.testing.assert_allclose(
        np.array(foc.margin(sys), float), np.array(ct.margin(sys), float), rtol=1e-6
    )


def test_margin_1_over_s15_plus_1() -> None:
    """G = 1/(s^1.5+1): |G| = 1 at w^1.5 = sqrt(2) with phase -90 deg; no -180 crossing."""
    gm, pm, wcg, wcp = foc.margin(foc.fotf("1/(s^1.5+1)"))
    assert gm == math.inf and math.isnan(wcg)
    assert wcp == pytest.approx(2 ** (1 / 3), rel=1e-14)
    assert pm == pytest.approx(90.0, rel=1e-12)


@pytest.mark.parametrize("alpha", [0.4, 0.8, 1.0, 1.3, 1.7])
@pytest.mark.parametrize("wcg", [0.5, 4.0])
def test_margin_bode_ideal_loop(alpha: float, wcg: float) -> None:
    """L = (wcg/s)^alpha: pm = pi - alpha pi/2 exactly, wcp = wcg, gm = inf (§4.1)."""
    L = wcg**alpha * foc.fotf("s") ** (-alpha)
    gm, pm, wpc, wgc = foc.margin(L)
    assert gm == math.inf and math.isnan(wpc)
    assert pm == pytest.approx(180.0 - 90.0 * alpha, rel=1e-12)
    assert wgc == pytest.approx(wcg, rel=1e-13)


def test_margin_integer_loop_with_delay_closed_form() -> None:
    """L = e^{-s}/(s+1): w_pc solves w + atan(w) = pi, gm = sqrt(1 + w^2)."""
    gm, pm, wcg, _wcp = foc.margin(foc.fotf("exp(-1s)/(s+1)"))
    w = float(mpmath.findroot(lambda x: x + mpmath.atan(x) - mpmath.pi, 2.0))
    assert wcg == pytest.approx(w, rel=1e-13)
    assert gm == pytest.approx(math.sqrt(1 + w * w), rel=1e-13)
    assert pm == math.inf  # |L| < 1 for all w > 0


def test_margin_fo_loop_with_delay_closed_form() -> None:
    """L = e^{-s}/(s^0.5+1): w_pc solves w + arg(1 + sqrt(w) e^{j pi/4}) = pi."""
    gm, _pm, wcg, _ = foc.margin(foc.fotf("exp(-1s)/(s^0.5+1)"))

    def arg(x: mpmath.mpf) -> mpmath.mpf:
        r = mpmath.sqrt(x) / mpmath.sqrt(2)
        return x + mpmath.atan2(r, 1 + r) - mpmath.pi

    w = float(mpmath.findroot(arg, 2.6))
    assert wcg == pytest.approx(w, rel=1e-13)
    ref = abs(1 + math.sqrt(w) * complex(math.cos(math.pi / 4), math.sin(math.pi / 4)))
    assert gm == pytest.approx(ref, rel=1e-13)


def test_stability_margins_all_crossovers_of_a_delay_loop() -> None:
    """Every -180 crossing is found: the phase of 2e^{-s}/(s+1) crosses -180 - 360k."""
    L = foc.fotf("2exp(-1s)/(s+1)")
    gm, _, _, wpc, _, _ = foc.stability_margins(L, returnall=True)
    assert wpc.size > 50
    k = np.arange(wpc.size)
    # closed form of each crossing: w + atan(w) = pi (2k+1)
    np.testing.assert_allclose(wpc + np.arctan(wpc), math.pi * (2 * k + 1), rtol=1e-13)
    np.testing.assert_allclose(gm, np.sqrt(1 + wpc**2) / 2, rtol=1e-12)


def test_stability_margins_fo_resonant_loop_two_gain_crossings() -> None:
    """A resonant FO loop crossing |L| = 1 twice: both found, each with |L| = 1."""
    L = foc.fotf("0.5/(s^1.8+0.2s^0.9+1)")  # peak 1.008 > 1 > L(0)
    _, pm, _, _, wgc, _ = foc.stability_margins(L, returnall=True)
    assert wgc.size == 2
    np.testing.assert_allclose(np.abs(L(1j * wgc)), 1.0, rtol=1e-13)
    ph = np.degrees(np.angle(L(1j * wgc)))
    np.testing.assert_allclose(pm, np.remainder(ph, 360) - 180, rtol=1e-12)


def test_stability_margins_epsw_and_types() -> None:
    L = ct.tf(1, [1, 2, 1, 0])
    out = foc.stability_margins(L, epsw=1.5)
    assert out[0] == math.inf  # the phase crossover at w = 1 is below epsw
    assert all(isinstance(x, float) for x in foc.margin(L))


def test_stability_margins_rejects_sys() -> None:
    with pytest.raises(TypeError, match="sys must be an FOTF"):
        foc.stability_margins([1.0, 1.0])
    mimo = foc.FOSS(-np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2)), 0.5)
    with pytest.raises(ValueError, match="sys must be SISO"):
        foc.margin(mimo)


def test_stability_margins_rejects_epsw() -> None:
    with pytest.raises(ValueError, match="epsw must be >= 0"):
        foc.stability_margins(foc.fotf("1/(s+1)"), epsw=-1.0)


def test_stability_margins_rejects_returnall() -> None:
    with pytest.raises(TypeError, match="returnall must be a bool"):
        foc.stability_margins(foc.fotf("1/(s+1)"), returnall="yes")


ITEM21 = "(0.1327s^0.58 + 51.7897s^0.01)/(39.8988s^0.65 + 316.9782)*exp(-1.08s)"


def _mp_L(text: str, w: mpmath.mpf) -> mpmath.mpc:
    s = 1j * w
    num = mpmath.mpf("0.1327") * s ** mpmath.mpf("0.58") + mpmath.mpf("51.7897") * s ** mpmath.mpf(
        "0.01"
    )
    den = mpmath.mpf("39.8988") * s ** mpmath.mpf("0.65") + mpmath.mpf("316.9782")
    return num / den * mpmath.exp(-mpmath.mpf("1.08") * s)


def test_stability_margins_delayed_loop_work_is_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue 10 item 21: a delayed loop whose break frequency is 3.5e4 rad/s.

    The search used to run to 100x that break on a 400k-point linear grid
    refined 12 times (millions of evaluations, 26-80 s); the gain-bounded
    window needs a few thousand. Results against mpmath at 30 digits.
    """
    L = foc.fotf(ITEM21)
    calls = [0]
    orig = foc.FOTF.__call__

    def counting(self: foc.FOTF, s: object) -> object:
        calls[0] += int(np.size(s))
        return orig(self, s)  # type: ignore[arg-type]

    monkeypatch.setattr(foc.FOTF, "__call__", counting)
    gm, pm, sm, wpc, wgc, wms = foc.stability_margins(L)
    monkeypatch.undo()
    assert calls[0] < 100_000
    mpmath.mp.dps = 30
    try:
        w = mpmath.findroot(lambda x: mpmath.arg(_mp_L(ITEM21, x)) + mpmath.pi, 2.75)
        assert wpc == pytest.approx(float(w), rel=1e-12)
        assert gm == pytest.approx(float(1 / abs(_mp_L(ITEM21, w))), rel=1e-12)
        d = mpmath.diff(lambda x: abs(1 + _mp_L(ITEM21, x)) ** 2, mpmath.mpf(wms))
        assert abs(float(d)) < 1e-8
        assert sm == pytest.approx(float(abs(1 + _mp_L(ITEM21, mpmath.mpf(wms)))), rel=1e-13)
    finally:
        mpmath.mp.dps = 15
    assert pm == math.inf and math.isnan(wgc)  # |L| < 1 everywhere
    assert 0.85 < sm < 0.86


def test_stability_margins_delayed_loop_returnall_window() -> None:
    """returnall lists every crossover up to 1000/T, one per 2 pi/T period."""
    L = foc.fotf(ITEM21)
    gm, _, sm, wpc, _, wms = foc.stability_margins(L, returnall=True)
    ph = np.angle(L(1j * wpc))
    np.testing.assert_allclose(np.abs(ph), math.pi, rtol=1e-12)
    np.testing.assert_allclose(np.diff(wpc), 2 * math.pi / 1.08, rtol=3e-2)
    assert wpc[-1] > 0.99 * 1000 / 1.08 - 2 * math.pi / 1.08
    assert np.argmin(np.abs(np.log(gm))) == 0 and np.argmin(sm) == 0
    assert wms.size == wpc.size
