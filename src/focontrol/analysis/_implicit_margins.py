"""Crossovers of an irrational loop (FactorTF, ImplicitTF) for the stability margins.

The margins of python-control are defined by three kinds of frequencies:
phase crossovers (L(j w) real and negative), gain crossovers (|L(j w)| = 1)
and the local minima of |1 + L(j w)|. An FOTF loop is searched between
bounds that come from its terms (:mod:`focontrol.analysis.margins`); an
irrational loop (Book §8.1, §9.1: real powers of binomials; Book §14.5:
formulas in s) is known by its evaluation, so the search runs on a
logarithmic grid over a band, 100 points per decade, refined until the
angle of L turns by less than pi/8 between neighbours (so no crossing of
the negative real axis is skipped), plus pi/(8 T)-spaced points up to
1000/T for a loop delay T. Every crossing is then refined by Brent's
method (about 1e-14 relative), every minimum by a bounded scalar search.

The band is [1e-6 w_lo, 1e6 w_hi] around the break frequencies of a
FactorTF (beyond them every factor is a power law, so the loop is
monotone in gain and phase) and [1e-6, 1e6] rad/s for an ImplicitTF, whose
time scales are not known; when |L| is still above 1 at the top of that
band a gain crossover may lie beyond it, and an AccuracyWarning says so.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .._errors import AccuracyWarning
from .._typing import ComplexArray, FloatArray

__all__: list[str] = []

_PER_DECADE = 100
_MAX_POINTS = 400_000
_TURN = math.pi / 8


def _band(L: Any) -> tuple[float, float, float]:
    """(w_lo, w_hi, T): the search band and the loop delay (0 if none or unknown)."""
    from ..design.factor_tf import FactorTF

    if isinstance(L, FactorTF):
        from ..design._specs import max_delay

        br = [w for w in L._break_frequencies() if math.isfinite(w) and w > 0]
        lo, hi = (min(br), max(br)) if br else (1.0, 1.0)
        tau = max_delay(L.rest) if L.rest is not None else 0.0
        return lo * 1e-6, hi * 1e6, tau
    loop = getattr(L, "loop", None)
    if isinstance(loop, FactorTF):  # a closed loop: the band of its loop
        return _band(loop)
    return 1e-6, 1e6, 0.0


def dc_value(L: Any) -> complex:
    """L(0), read at j 1e-6 w_lo (the bottom of the band) when L(0) itself is 0/0 or
    inf/inf (a loop closed around an integrator); may be inf (an open integrator)."""
    with np.errstate(all="ignore"):
        v = complex(L(0.0))
    if not np.isfinite(v):
        w = _band(L)[0] * 1e-6
        v2 = complex(_eval(L, np.array([w]))[0])
        if np.isfinite(v2) or not (np.isinf(v.real) or np.isinf(v.imag)):
            v = v2
    return v


def _eval(L: Any, w: FloatArray) -> ComplexArray:
    with np.errstate(all="ignore"):
        return np.asarray(L(1j * w), dtype=complex)


def _grid(L: Any, lo: float, hi: float, tau: float) -> tuple[FloatArray, ComplexArray]:
    """The refined grid and L(j w) on it (see the module docstring)."""
    n = int(_PER_DECADE * math.log10(hi / lo)) + 1
    w = np.geomspace(lo, hi, n)
    if tau > 0:
        dw = math.pi / (8.0 * tau)
        top = min(hi, 1000.0 / tau)
        w = np.union1d(w, np.arange(1, int(top / dw) + 1) * dw)
    H = _eval(L, w)
    for _ in range(16):
        with np.errstate(all="ignore"):
            turn = np.abs(np.angle(H[1:] / H[:-1]))
        bad = ~(turn <= _TURN) & (w[1:] > w[:-1] * (1 + 1e-13))
        if not np.any(bad) or w.size > _MAX_POINTS:
            break
        mid = np.sqrt(w[:-1][bad] * w[1:][bad])
        w = np.concatenate([w, mid])
        H = np.concatenate([H, _eval(L, mid)])
        order = np.argsort(w)
        w, H = w[order], H[order]
    return w, H


def _roots(f: Any, w: FloatArray, idx: Any) -> FloatArray:
    """Roots of the vectorized f on the brackets [w_i, w_i+1], i in idx, all at once."""
    from .frequency import _bracket_solve

    idx = np.asarray(idx, dtype=int)
    if idx.size == 0:
        return np.zeros(0)
    a, b = w[idx], w[idx + 1]
    with np.errstate(all="ignore"):
        fa, fb = f(a), f(b)
    good = np.isfinite(fa) & np.isfinite(fb) & (np.sign(fa) * np.sign(fb) < 0)
    out = [a[fa == 0.0], b[fb == 0.0]]  # a crossing exactly at a node
    if np.any(good):
        with np.errstate(all="ignore"):
            out.append(_bracket_solve(f, a[good], b[good]))
    return np.unique(np.concatenate(out))


def _derivative(L: Any) -> Any:
    """w -> d L(j w)/d w on arrays: exact for a FactorTF, a central difference otherwise."""
    from ..design.factor_tf import FactorTF

    if isinstance(L, FactorTF):
        from .margins import _derivative_fn

        rest = L.rest
        dG = None if rest is None else _derivative_fn(rest)

        def exact(w: FloatArray) -> ComplexArray:
            s = 1j * np.asarray(w, dtype=float)
            d = L.log_derivative(s) / s  # H'/H of the factors
            if rest is not None and dG is not None:
                d = d + dG(s) / np.asarray(rest(s), dtype=complex)
            return np.asarray(1j * _eval(L, w) * d, dtype=complex)

        return exact

    def central(w: FloatArray, h: float = 1e-6) -> ComplexArray:
        w = np.asarray(w, dtype=float)
        return (_eval(L, w * (1 + h)) - _eval(L, w * (1 - h))) / (2 * h * w)

    return central


def _extrema(L: Any, w: FloatArray, H: ComplexArray, offset: float, maximum: bool) -> FloatArray:
    """Local minima (or maxima) of |offset + L(j w)| on the grid w (H = L(j w)).

    Each grid extremum is refined by the root of d|offset + L|^2/dw on
    [w_(i-1), w_(i+1)] (all brackets at once); one whose bracket shows no
    sign change (rounding at a flat extremum) keeps its node.
    """
    d = np.abs(offset + H)
    ok = np.isfinite(d)
    if maximum:
        sel = (d[1:-1] >= d[:-2]) & (d[1:-1] > d[2:])
    else:
        sel = (d[1:-1] <= d[:-2]) & (d[1:-1] < d[2:])
    mi = np.flatnonzero(sel & ok[1:-1]) + 1
    if mi.size == 0:
        return np.zeros(0)
    dL = _derivative(L)

    def slope(x: FloatArray) -> FloatArray:
        return np.asarray((np.conj(offset + _eval(L, x)) * dL(x)).real, dtype=float)

    # bracket [w_(i-1), w_(i+1)] around each grid extremum, as two-point grids
    lo_hi = np.column_stack([w[mi - 1], w[mi + 1]]).ravel()
    found = _roots(slope, lo_hi, np.arange(0, lo_hi.size, 2))
    near = np.searchsorted(found, w[mi])
    have = np.zeros(mi.size, dtype=bool)
    for j, (i, k) in enumerate(zip(mi, near, strict=True)):
        for kk in (k - 1, k):
            if 0 <= kk < found.size and w[i - 1] <= found[kk] <= w[i + 1]:
                have[j] = True
    return np.unique(np.concatenate([found, w[mi][~have]]))


def _minima(L: Any, w: FloatArray, H: ComplexArray) -> FloatArray:
    """Local minima of |1 + L(j w)| (the stability-margin candidates)."""
    return _extrema(L, w, H, 1.0, False)


def _phase_crossings(L: Any, w: FloatArray, H: ComplexArray) -> FloatArray:
    """Where L(j w) crosses the negative real axis (Im L = 0, Re L < 0)."""
    ok = np.isfinite(H)
    neg = H.real < 0
    up = H.imag > 0
    idx = np.flatnonzero(ok[:-1] & ok[1:] & neg[:-1] & neg[1:] & (up[:-1] != up[1:]))
    w180 = _roots(lambda x: _eval(L, x).imag, w, idx)
    return w180[_eval(L, w180).real < 0] if w180.size else w180


def _gain_crossings(L: Any, w: FloatArray, H: ComplexArray) -> FloatArray:
    ok = np.isfinite(H)
    with np.errstate(divide="ignore"):
        up = np.log(np.abs(H)) > 0
    idx = np.flatnonzero(ok[:-1] & ok[1:] & (up[:-1] != up[1:]))
    with np.errstate(divide="ignore"):
        return _roots(lambda x: np.log(np.abs(_eval(L, x))), w, idx)


def _selectable_beyond(
    L: Any, w_end: float, hi: float, w180: FloatArray, wstab: FloatArray
) -> bool:
    """Whether a phase crossover or |1 + L| minimum above w_end could still be selected.

    Bound: twice the sup of |L| sampled on [w_end, hi] (|L| of a loop with an
    input delay does not depend on the delay; the factor 2 covers the ripple
    of delays inside the FOTF part between samples). A crossing there has
    |log gm| >= -log(m) and |1 + L| >= 1 - m.
    """
    ws = np.geomspace(w_end, hi, int(_PER_DECADE * math.log10(hi / w_end)) + 2)
    m = 2.0 * float(np.nanmax(np.abs(_eval(L, ws))))
    if m >= 1.0:
        return True
    with np.errstate(divide="ignore"):
        best_g = float(np.min(np.abs(np.log(np.abs(_eval(L, w180)))))) if w180.size else math.inf
    best_s = float(np.min(np.abs(1.0 + _eval(L, wstab)))) if wstab.size else math.inf
    return -math.log(m) < best_g or 1.0 - m < best_s


def implicit_crossings(L: Any, epsw: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(phase crossovers, gain crossovers, |1 + L| minima) of an irrational loop, rad/s.

    A phase crossover at w = 0 is included when L(0) is finite, real and
    negative (python-control's convention), as for an FOTF loop. With a
    delay T the phase crossovers and minima repeat every ~2 pi/T: they are
    listed up to w_end = 1000/T, extended x4 while a bound on |L| beyond
    does not exclude a better-selected one (as for an FOTF loop).
    """
    lo, hi, tau = _band(L)
    w, H = _grid(L, lo, hi, 0.0)
    wc = _gain_crossings(L, w, H)
    if bool(np.isfinite(H[-1])) and abs(H[-1]) >= 1.0:
        warnings.warn(
            f"|L(j omega)| = {abs(H[-1]):.3g} >= 1 at the top of the search band "
            f"({hi:.3g} rad/s) of {L!r}: a gain crossover may lie beyond it",
            AccuracyWarning,
            stacklevel=4,
        )
    w_end = hi if tau == 0.0 else min(hi, 1000.0 / tau)
    while True:
        if tau > 0.0:
            w, H = _grid(L, lo, w_end, tau)
        w180, wstab = _phase_crossings(L, w, H), _minima(L, w, H)
        if w_end >= hi or not _selectable_beyond(L, w_end, hi, w180, wstab):
            break
        if w.size > _MAX_POINTS:
            warnings.warn(
                f"the phase crossovers of the delayed loop {L!r} were searched up to "
                f"{w_end:.3g} rad/s only ({w.size} points); a later one with |L| near 1 "
                "may be missing",
                AccuracyWarning,
                stacklevel=4,
            )
            break
        w_end = min(hi, 4.0 * w_end)
    if epsw == 0.0:
        with np.errstate(all="ignore"):
            l0 = complex(L(0.0))
        if math.isfinite(abs(l0)) and abs(l0.imag) <= 1e-14 * abs(l0) and l0.real < 0:
            w180 = np.r_[0.0, w180]
    if epsw > 0.0:
        w180, wc, wstab = w180[w180 >= epsw], wc[wc >= epsw], wstab[wstab >= epsw]
    return w180, wc, wstab
