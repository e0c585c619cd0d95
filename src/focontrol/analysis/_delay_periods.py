"""Per-period crossings of a delayed loop L = L0 exp(-T s) where L0 is slow.

Far above the break frequencies of a delay-free L0 = N/D the delay turns
the phase by 2 pi every 2 pi/T while L0(j w) hardly changes over one
period. Where the log-derivative kappa(w) >= |d log L0(j w)/dw| (it bounds
both d arg L0/dw and d log|L0|/dw) satisfies kappa (1 + |L0|) <= 0.05 T,
the phase theta(w) = arg L0(j w) - w T decreases at a rate within 5 % of T,
so there is exactly one phase crossover theta = -pi - 2 pi k per period,
|L| there is |L0(w_k)|, and |1 + L| has exactly one local minimum per
period, within a quarter period of it. The crossovers are then predicted
period by period from any frequency p: the first one at or after p is near
p + (arg L(j p) + pi)/T, the m-th next or previous near that plus
m 2 pi/T, with a phase error of at most 0.05 x 2 pi per period between p
and the estimate (54 degrees for the 3 on either side): well inside the
bracket of a quarter period (85 degrees or more of phase) on each side,
which holds no phase-0 point (at most 149 degrees from -pi).

Only a few of these crossovers can be selected: |L(j w_k)| = |L0(j w_k)|
samples the smooth |L0|, which is monotone between its local extrema, its
crossings of 1 and the ends of the interval, and so are |log|L(j w_k)||
(gain margin) and, up to a relative O(kappa^2/T^2), the |1 + L| minima
|1 - |L0(j w_k)|| (stability margin). The smallest of each therefore lies
next to one of those frequencies.

The bound on kappa is rigorous on each cell [w1, w2] of a grid: for
P(s) = sum c_i s^a_i, |P(j w) - P(j w1)| <= sum |c_i| |w2^a_i - w1^a_i| and
|d P(j w)/dw| <= sum |c_i a_i| max(w1^(a_i - 1), w2^(a_i - 1)) on the cell,
so |P(j w)| and |d log P(j w)/dw| are bounded from the sampled |P(j w1)|.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._typing import FloatArray
from ..lti.fotf import FOTF
from ..lti.fpoly import FPoly
from .frequency import _bracket_solve

#: kappa (1 + |L0|) <= _SLOW T on a cell makes it slowly varying.
_SLOW = 0.05

#: Crossovers predicted on each side of a candidate frequency.
_BEFORE, _AFTER = 3, 3


def _poly_cell_bounds(p: FPoly, w: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per cell [w_i, w_i+1]: lower and upper bounds of |p(j w)|, bound of |dp(j w)/dw|."""
    w1, w2 = w[:-1], w[1:]
    c = np.abs(p.coeffs)[:, None]
    a = p.orders[:, None]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        spread = np.sum(c * np.abs(w2**a - w1**a), axis=0)
        slope = np.sum(c * np.abs(a) * np.maximum(w1 ** (a - 1.0), w2 ** (a - 1.0)), axis=0)
    mag = np.abs(np.asarray(p(1j * w1), dtype=complex))
    return mag - spread, mag + spread, slope


def slow_cells(r: FOTF, w: FloatArray, delay: float) -> Any:
    """Boolean per cell of the grid ``w``: L0 = ``r`` provably slow there.

    True where the rigorous cell bound kappa on |d log r(j w)/dw| and the
    bound M on |r(j w)| satisfy kappa (1 + M) <= 0.05 ``delay`` (rounding
    absorbed by a factor 1 + 1e-9 on the bounds).
    """
    if w.size < 2 or r.num.has_delays() or r.den.has_delays():
        return np.zeros(max(w.size - 1, 0), dtype=bool)
    n_lo, n_hi, n_sl = _poly_cell_bounds(r.num, w)
    d_lo, _, d_sl = _poly_cell_bounds(r.den, w)
    safe = 1.0 + 1e-9
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        kappa = safe * (n_sl / n_lo + d_sl / d_lo)
        mag = safe * n_hi / d_lo
        ok = (n_lo > 0) & (d_lo > 0) & (kappa * (1.0 + mag) <= _SLOW * delay)
    return np.asarray(ok & np.isfinite(kappa) & np.isfinite(mag), dtype=bool)


def period_crossings(
    g: FOTF, points: FloatArray, w_a: float, w_b: float, f_phase: Any, f_stab: Any
) -> tuple[FloatArray, FloatArray] | None:
    """Phase crossovers and |1 + L| minima of ``g`` in (w_a, w_b] next to ``points``.

    ``g`` = L0 exp(-T s) must be slowly varying (:func:`slow_cells`) on
    [w_a, w_b]. For each candidate frequency p the 3 crossovers before and
    the 3 after it are bracketed a quarter period either side of their
    prediction and refined by the bracketed solver on ``f_phase``
    (-Im L/|L|); each |1 + L| minimum by the solver on ``f_stab``
    (d|1 + L|^2/dw / 2) in the quarter periods around its crossover.
    Returns None if a bracket does not show the sign pattern the bound
    guarantees (the caller then searches densely).
    """
    T = g.delay
    period = 2.0 * math.pi / T
    p = np.unique(np.clip(points, w_a, w_b))
    psi = np.angle(np.asarray(g(1j * p), dtype=complex))
    first = p + (psi + math.pi) / T
    m = np.arange(-_BEFORE, _AFTER, dtype=float)
    est = (first[:, None] + period * m[None, :]).ravel()
    est = np.unique(est[(est + 0.25 * period > w_a) & (est - 0.25 * period <= w_b)])
    empty = np.zeros(0)
    if est.size == 0:
        return empty, empty
    a, b = est - 0.25 * period, est + 0.25 * period
    fa, fb = f_phase(a), f_phase(b)
    if not np.all(fa * fb < 0):
        return None
    x = _bracket_solve(f_phase, a, b)
    if not np.all(np.asarray(g(1j * x), dtype=complex).real < 0):
        return None
    x = x[(x > w_a) & (x <= w_b)]
    if x.size == 0:
        return empty, empty
    # one crossover per period: drop the copies found from nearby candidates
    x = np.sort(x)
    x = x[np.r_[True, np.diff(x) > 0.5 * period]]
    a, b = x - 0.25 * period, x + 0.25 * period
    sa, sb = f_stab(a), f_stab(b)
    if not (np.all(sa < 0) and np.all(sb > 0)):
        return None
    ws = _bracket_solve(f_stab, a, b)
    ws = ws[(ws > w_a) & (ws <= w_b)]
    return x, ws
