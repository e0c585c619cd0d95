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


# |L0| of this loop rises to its maximum near 2e8 rad/s, 6e6 delay periods out
SLOW_PEAK = "0.0805s^0.73/(0.2422s^0.8 + 62.01s^0.44 + 1.965s^0.39)*exp(-0.192s)"


def _mp_slow_peak(w: mpmath.mpf, delay: bool = True) -> mpmath.mpc:
    s = mpmath.mpc(0, w)
    c = [mpmath.mpf(x) for x in ("0.0805", "0.2422", "62.01", "1.965", "0.192")]
    a = [mpmath.mpf(x) for x in ("0.73", "0.8", "0.44", "0.39")]
    h = c[0] * s ** a[0] / (c[1] * s ** a[1] + c[2] * s ** a[2] + c[3] * s ** a[3])
    return h * mpmath.exp(-c[4] * s) if delay else h


def test_stability_margins_crossover_next_to_a_far_gain_peak() -> None:
    """The selected crossover of a loop whose |L0| peaks 6e6 delay periods out.

    Reference at 30 digits, independent of the library: the maximum of
    |L0(j w)| (root of d log|L0|/d log w from a log-grid maximum) and
    every -180 deg crossing within 8 periods either side of it (roots of
    Im L); the gain margin is 1/max|L| over them, the stability margin
    1 - max|L0|. The dense search used to reach only a sampled subset of the
    6e6 crossovers (it picked one 9778 periods away, gm 2.7e-8 too large).
    """
    L = foc.fotf(SLOW_PEAK)
    gm, pm, sm, wpc, wgc, wms = foc.stability_margins(L)
    assert pm == math.inf and math.isnan(wgc)  # |L| < 0.071 everywhere
    T = 0.192
    period = 2 * math.pi / T
    with mpmath.workdps(30):
        grid = np.logspace(6, 10, 401)
        w0 = grid[int(np.argmax([abs(_mp_slow_peak(mpmath.mpf(x), False)) for x in grid]))]
        dlog = mpmath.diff  # d log|L0| / d log w
        lw = mpmath.findroot(
            lambda t: dlog(lambda u: mpmath.log(abs(_mp_slow_peak(mpmath.e**u, False))), t),
            mpmath.log(w0),
        )
        wp, rmax = mpmath.e**lw, abs(_mp_slow_peak(mpmath.e**lw, False))
        first = wp + (mpmath.arg(_mp_slow_peak(wp)) + mpmath.pi) / T
        cross = []
        for m in range(-8, 8):
            x = mpmath.findroot(lambda v: mpmath.im(_mp_slow_peak(v)), first + m * period)
            assert mpmath.re(_mp_slow_peak(x)) < 0
            cross.append((abs(_mp_slow_peak(x)), x))
        best = max(cross)[0]
        assert gm == pytest.approx(float(1 / best), rel=1e-13)
        assert gm == pytest.approx(float(1 / rmax), rel=1e-13)
        # wpc is a true -180 deg crossing next to the peak
        h = _mp_slow_peak(mpmath.mpf(wpc))
        assert mpmath.re(h) < 0 and abs(mpmath.im(h) / h) < 1e-6
        assert abs(wpc - float(wp)) < period
        assert min(abs(wpc - float(x)) for _, x in cross) < 1e-12 * wpc
        assert sm == pytest.approx(float(1 - rmax), rel=1e-13)
        assert sm == pytest.approx(float(abs(1 + _mp_slow_peak(mpmath.mpf(wms)))), rel=1e-13)
        assert abs(wms - float(wp)) < 4 * period


def test_stability_margins_returnall_far_crossovers_are_crossovers() -> None:
    """returnall: every crossover up to 1000/T, then the selectable ones beyond.

    Each listed wpc has phase -180 deg (the dense search listed phase-0
    points far out as well), each wms is a local minimum of |1 + L|.
    """
    L = foc.fotf(SLOW_PEAK)
    _, _, _, wpc, _, wms = foc.stability_margins(L, returnall=True)
    h = L(1j * wpc)
    np.testing.assert_allclose(np.abs(np.angle(h)), math.pi, rtol=1e-6)
    assert np.all(np.diff(wpc) > 0.9 * 2 * math.pi / 0.192)
    dense = wpc[wpc <= 1000 / 0.192]
    np.testing.assert_allclose(np.diff(dense), 2 * math.pi / 0.192, rtol=3e-2)
    assert wpc.size < dense.size + 40
    dw = 1e-6 * (2 * math.pi / 0.192)
    lo, mid, hi = (np.abs(1 + L(1j * (wms + d))) for d in (-dw, 0.0, dw))
    assert np.all(mid <= lo) and np.all(mid <= hi)


def test_stability_margins_selects_a_far_crossover_near_gain_crossing() -> None:
    """A crossover beyond 1000/T next to the gain crossover (|L| = 1 at 8917 rad/s).

    Reference: all -180 deg crossings on [1000/T, 4 wgc] from sign changes of
    Im L on a grid of 32 points per delay period; the 8 with |L| closest to 1
    on the grid are refined by brentq.
    """
    from scipy.optimize import brentq

    L = foc.fotf("(30.57s^0.51)/(0.01726s^1.32 + 0.3552s^0.79)*exp(-0.225s)")
    gm, _, _, wpc, wgc, _ = foc.stability_margins(L)
    T = 0.225
    w = np.arange(1000 / T, 4 * wgc, 2 * math.pi / T / 32)
    h = L(1j * w)
    idx = np.flatnonzero((np.sign(h.imag[:-1]) != np.sign(h.imag[1:])) & (h.real[:-1] < 0))
    idx = idx[np.argsort(np.abs(np.log(np.abs(h[idx]))))[:8]]
    roots = np.array(
        [brentq(lambda x: float(L(1j * x).imag), w[i], w[i + 1], xtol=1e-13) for i in idx]
    )
    lg = np.abs(np.log(np.abs(L(1j * roots))))
    k = int(np.argmin(lg))
    assert wpc == pytest.approx(roots[k], rel=1e-13)
    assert gm == pytest.approx(1 / abs(L(1j * roots[k])), rel=1e-12)
    assert wpc > 1000 / T and abs(gm - 1) < 1e-4


def test_stability_margins_far_gain_crossover_of_a_slowly_decaying_loop() -> None:
    """|L0| = 2 w^0.97/|1 + j w| falls through 1 near 1.08e10 rad/s (w T ~ 5e8).

    The selected phase crossover is the -180 deg one next to that gain
    crossover (reference: the gain crossover and the 8 crossovers around it
    by mpmath at 30 digits); the dense search listed a phase-0 point there.
    """
    L = foc.fotf("2s^0.97/(s+1)*exp(-0.05s)")
    gm, _, sm, wpc, wgc, wms = foc.stability_margins(L)
    _, _, _, _, wgc_all, _ = foc.stability_margins(L, returnall=True)
    T = 0.05
    period = 2 * math.pi / T

    def mp_L(w: mpmath.mpf) -> mpmath.mpc:
        s = mpmath.mpc(0, w)
        return 2 * s ** mpmath.mpf("0.97") / (s + 1) * mpmath.exp(-mpmath.mpf("0.05") * s)

    with mpmath.workdps(30):
        wg = mpmath.findroot(lambda w: abs(mp_L(w)) - 1, mpmath.mpf(2) ** (1 / mpmath.mpf("0.03")))
        assert wgc_all.size == 2 and wgc_all[1] == pytest.approx(float(wg), rel=1e-12)
        first = wg + (mpmath.arg(mp_L(wg)) + mpmath.pi) / T
        cross = []
        for m in range(-4, 4):
            x = mpmath.findroot(lambda v: mpmath.im(mp_L(v)), first + m * period)
            assert mpmath.re(mp_L(x)) < 0
            cross.append((abs(mpmath.log(abs(mp_L(x)))), x))
        best, wbest = min(cross)
        assert abs(wpc - float(wbest)) < 1e-12 * wpc
        assert abs(math.log(gm)) == pytest.approx(float(best), rel=1e-3)  # |log gm| ~ 1e-10
        h = mp_L(mpmath.mpf(wpc))
        assert mpmath.re(h) < 0 and abs(mpmath.im(h) / h) < 1e-6
        # |1 + L| ~ 1e-8 there: the double phase w T carries eps w T = 6e-8 rad
        ref = float(abs(1 + mp_L(mpmath.mpf(wms))))
        assert abs(sm - ref) < 4 * np.finfo(float).eps * wms * T
        assert sm < 1e-7 and abs(wms - float(wg)) < 4 * period
    assert wgc == pytest.approx(float(wgc_all[0]), rel=1e-15)


def test_dense_search_past_its_linear_grid_lists_no_phase_zero_points(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Past the pi/(4T)-spaced points a grid cell spans many delay periods.

    Its bracket can hold a phase-0 root of Im L; only Re L < 0 roots are
    phase crossovers (with the linear grid cut to 1000 points, 60 of 2725
    roots of 2e^{-s}/(s+1) on [1e3, 1e5] were phase-0 points).
    """
    import functools

    from focontrol.analysis import margins
    from focontrol.analysis.frequency import _analysis_grid

    monkeypatch.setattr(
        margins, "_analysis_grid", functools.partial(_analysis_grid, max_linear=1000)
    )
    g = foc.fotf("2exp(-1s)/(s+1)")
    w180, _, _ = margins._crossings_on(g, 1e3, 1e5, gain=False)
    assert w180.size > 2000
    h = g(1j * w180)
    # phase -180 deg up to the rounding of w T (eps w T <= 2e-11 rad here)
    np.testing.assert_allclose(np.abs(np.angle(h)), math.pi, rtol=0, atol=1e-9)


def test_stability_margins_warns_where_the_delay_phase_is_unresolved() -> None:
    """|L0| = 3|1 + (jw)^0.98|/|jw + 2| falls through 1 only near 7e23 rad/s.

    There w T ~ 7e22 rad: double precision has no phase left. The search
    stops where w T = 1e13 (at 1e14 rad/s) with an AccuracyWarning; the
    selected phase crossover is a -180 deg one next to that frequency.
    """
    L = foc.fotf("3(s^0.98+1)/(s+2)*exp(-0.1s)")
    with pytest.warns(foc.AccuracyWarning, match="does not resolve the phase"):
        gm, _, _, wpc, _, _ = foc.stability_margins(L)
    assert 1e14 - 2 * math.pi / 0.1 < wpc <= 1e14
    h = L(1j * wpc)
    assert h.real < 0 and abs(h.imag / h) < 1e-2  # eps w T = 2e-3 rad
    assert gm == pytest.approx(1 / abs(h), rel=1e-14)
