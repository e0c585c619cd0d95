"""Default time grids of the time responses: horizon and step from the model's dynamics.

The final time comes from the slowest mode (7/|Re s| for a principal-sheet
pole, 10/|lambda|^(1/q) for a lambda-root without one, 20 pi/|Im s| for an
undamped oscillation), the step from the fastest time scale (1/20 of it) and
from the lightly damped modes (25 samples per period, as python-control's
default grids). Poles come from the commensurate lambda-polynomial when its
degree is small enough for ``numpy.roots``; otherwise (non-commensurate
orders, loop delays, very fine base orders) the scales are read off the
frequency response: the band where |G(j w)| changes, and the frequency and
half-power width of a resonance peak; for a delay-free denominator the
principal-sheet poles (:func:`focontrol.lti.sheet_roots`) are added, so a
pole next to the imaginary axis sets the horizon whatever the orders.

The grid never has more than ``MAX_DEFAULT_N`` samples: a delay is made a
multiple of the step only when that keeps the sample count under the cap
(otherwise the response is shifted by interpolation). When the cap leaves
fewer than 25 samples per period of a lightly damped mode an
:class:`~focontrol.AccuracyWarning` says so.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._errors import AccuracyWarning, NumericalError
from .._typing import FloatArray
from ..lti import FOTF, principal_sheet_roots, sheet_roots

#: Default number of samples and the cap of the default grid.
DEFAULT_N = 1001
MAX_DEFAULT_N = 20001
#: Samples per period of the fastest lightly damped mode.
PTS_PER_CYCLE = 25
#: A pole with damping ratio |Re s|/|s| below this counts as lightly damped.
_LIGHT_DAMPING = 0.5
#: Largest lambda-degree whose roots are computed (numpy.roots is O(d^3)).
_MAX_ROOT_DEGREE = 200
#: Largest number of principal-sheet poles located for a grid without lambda-roots.
_MAX_GRID_SHEET_ROOTS = 500


@dataclass(frozen=True)
class Scales:
    """Time scales of a model: horizon, fastest scale, fastest oscillation."""

    slow: float
    fast: float
    omega: float  # rad/s of the fastest lightly damped mode, 0 if none


_FALLBACK = Scales(10.0, 0.01, 0.0)


def _pole_scales(g: FOTF) -> Scales | None:
    """Scales from the lambda-roots, or None when they are not cheap."""
    form = g.commensurate_order(max_degree=_MAX_ROOT_DEGREE)
    if not form.success or form.den is None or form.q is None:
        return None
    den = np.trim_zeros(np.asarray(form.den, dtype=float), "f")
    if den.size < 2:
        return _FALLBACK
    lam = np.roots(den)
    lam = lam[np.abs(lam) > 1e-12 * max(1.0, float(np.max(np.abs(lam))))]
    if lam.size == 0:
        return _FALLBACK
    q = form.q
    rates = np.abs(lam) ** (1.0 / q)
    slow: list[float] = []
    omega = 0.0
    for lr in lam:
        poles = principal_sheet_roots(np.array([lr]), q, integer=g.is_integer_order())
        rate = abs(lr) ** (1.0 / q)
        if poles.size == 0:
            slow.append(10.0 / rate)  # algebraic (Mittag-Leffler) tail only
            continue
        for s in poles:
            if abs(s.real) > 1e-6 * abs(s):
                slow.append((7.0 if s.real < 0 else 5.0) / abs(s.real))
            else:
                slow.append(20.0 * math.pi / max(abs(s.imag), 1e-300))
            if abs(s.real) < _LIGHT_DAMPING * abs(s):
                omega = max(omega, abs(s.imag))
    return Scales(float(max(slow)), float(1.0 / np.max(rates)), omega)


def _frequency_scales(g: Any) -> Scales:
    """Scales read off |G(j w)| on a log grid (any model evaluated as g(s), O(grid)).

    fast: 1/w above which |G| stays 3 dB below its peak (a low-pass
    model), else above which its log-log slope stays within 0.05 of the
    high-frequency one; slow: 10/w below which the slope is that of the
    low-frequency asymptote, and 7/sigma for a resonance of half-power
    half-width sigma that rises 2x (6 dB) above its surroundings.
    """
    w = np.logspace(-5.0, 5.0, 1001)
    with np.errstate(all="ignore"):
        mag = np.abs(np.asarray(g(1j * w), dtype=complex))
    ok = np.isfinite(mag) & (mag > 0)
    if np.count_nonzero(ok) < 10:
        return _FALLBACK
    w, lm = w[ok], np.log(mag[ok])
    slope = np.gradient(lm, np.log(w))
    lo_active = np.flatnonzero(np.abs(slope - slope[0]) > 0.05)
    hi_active = np.flatnonzero(np.abs(slope - slope[-1]) > 0.05)
    if lo_active.size == 0 or hi_active.size == 0:
        return _FALLBACK  # a pure power of s over the whole band
    top = float(np.max(lm))
    above = np.flatnonzero(lm >= top - 0.5 * math.log(2.0))
    # low-pass: the -3 dB band ends inside the grid; else where the slope settles
    low_pass = above[-1] < lm.size - 1
    w_hi = float(w[above[-1]]) if low_pass else float(w[hi_active[-1]])
    slow, fast, omega = 10.0 / float(w[lo_active[0]]), 1.0 / w_hi, 0.0
    peaks = np.flatnonzero((lm[1:-1] > lm[:-2]) & (lm[1:-1] >= lm[2:])) + 1
    for i in peaks:
        prominence = lm[i] - max(float(np.min(lm[: i + 1])), float(np.min(lm[i:])))
        if prominence < math.log(2.0) or lm[i] < top - math.log(10.0):
            continue
        half = lm[i] - 0.5 * math.log(2.0)
        lo = i
        while lo > 0 and lm[lo] > half:
            lo -= 1
        hi = i
        while hi < lm.size - 1 and lm[hi] > half:
            hi += 1
        sigma = max(0.5 * float(w[hi] - w[lo]), 1e-12)
        slow = max(slow, 7.0 / sigma)
        omega = max(omega, float(w[i]))
    return Scales(slow, fast, omega)


def _sheet_scales(g: FOTF) -> Scales | None:
    """Scales from the principal-sheet poles of any delay-free denominator, or None.

    The poles come from :func:`focontrol.lti.sheet_roots` (no common base
    order needed, cost independent of the lambda-degree); without a
    lambda-polynomial the algebraic tail is left to the frequency scales.
    """
    if g.den.delays.size and np.any(g.den.delays != 0.0):
        return None
    try:
        poles = sheet_roots(g.den, max_roots=_MAX_GRID_SHEET_ROOTS)
    except (NumericalError, ValueError):
        return None
    poles = poles[np.abs(poles) > 0]
    if poles.size == 0:
        return None
    slow, omega = 0.0, 0.0
    for s in poles:
        if abs(s.real) > 1e-6 * abs(s):
            slow = max(slow, (7.0 if s.real < 0 else 5.0) / abs(s.real))
        else:
            slow = max(slow, 20.0 * math.pi / max(abs(s.imag), 1e-300))
        if abs(s.real) < _LIGHT_DAMPING * abs(s):
            omega = max(omega, abs(s.imag))
    return Scales(slow, float(1.0 / np.max(np.abs(poles))), omega)


def model_scales(g: FOTF) -> Scales:
    """Scales of one FOTF: from its poles when cheap, else from |G(j w)| and the
    principal-sheet poles (the slower horizon, the finer step)."""
    sc = _pole_scales(g)
    if sc is not None:
        return sc
    fs = _frequency_scales(g)
    ss = _sheet_scales(g)
    if ss is None:
        return fs
    return Scales(max(fs.slow, ss.slow), min(fs.fast, ss.fast), max(fs.omega, ss.omega))


def default_grid(tfs: list[list[FOTF]], tfinal: float | None, stacklevel: int) -> FloatArray:
    """Uniform grid t_k = k h from 0 for the models ``tfs`` (see the module notes)."""
    slow, fast, omega = 0.0, math.inf, 0.0
    delays: list[float] = []
    for row in tfs:
        for g in row:
            sc = model_scales(g)
            slow, fast, omega = max(slow, sc.slow), min(fast, sc.fast), max(omega, sc.omega)
            delays += [g.delay, *g.den.delays.tolist(), *g.num.delays.tolist()]
    delay = max(delays, default=0.0)
    if tfinal is None:
        tfinal = min(max(slow, 1e-6), 1e6) + delay
    h = min(tfinal / (DEFAULT_N - 1), fast / 20.0)
    h_osc = 2.0 * math.pi / (PTS_PER_CYCLE * omega) if omega > 0 else math.inf
    h = min(h, h_osc)
    h_cap = tfinal / (MAX_DEFAULT_N - 1)
    if h < h_cap:
        h = h_cap
        if h > h_osc * (1.0 + 1e-9):
            warnings.warn(
                f"the default grid ({MAX_DEFAULT_N} samples up to t = {tfinal:.4g}) has only "
                f"{2.0 * math.pi / (omega * h):.3g} samples per period of the lightly damped "
                f"mode at {omega:.4g} rad/s (the values are accurate, the plot may alias it); "
                "pass a shorter final time or an explicit grid to resolve it",
                AccuracyWarning,
                stacklevel=stacklevel,
            )
    if delay > 0.0:  # make the largest delay a multiple of the step if the cap allows it
        k = math.ceil(delay / h - 1e-9)
        for kk in (k, k - 1):
            if kk >= 1 and math.ceil(tfinal * kk / delay - 1e-9) + 1 <= MAX_DEFAULT_N:
                h = delay / kk
                break
    n = math.ceil(tfinal / h - 1e-9) + 1
    return np.asarray(np.arange(n) * h, dtype=np.float64)
