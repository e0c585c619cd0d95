"""Gain, phase and stability margins of FO loops (Book §2.3.4, §4.1, §13.2.5).

:func:`stability_margins` and :func:`margin` follow python-control's return
conventions exactly (``control.stability_margins`` / ``control.margin``:
gain margin as a ratio, phase margin in degrees, ``wcg`` the
phase-crossover and ``wcp`` the gain-crossover frequency). The crossovers
of the FO loop L(j omega) are located by root finding on the exact
response, not read off a grid: a dense logarithmic grid (linear where a
delay turns the phase) brackets every sign change of the unwrapped phase
around odd multiples of 180 degrees, of log|L| and of d|1 + L|^2/d omega,
and a vectorized bracketed solver (Illinois regula falsi with bisection
safeguard, the brentq family) refines all of them to machine precision.
For integer-order loops the results agree with python-control's polynomial
method to ~1e-12.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .._errors import AccuracyWarning
from .._typing import ComplexArray, FloatArray
from .._validation import check_real
from ..lti._causality import advanced_loop_reason, noncausal_reason
from ..lti._coerce import is_implicit_model
from ..lti.fotf import FOTF
from ..lti.fpoly import ORDER_TOL
from ._delay_periods import period_crossings, slow_cells
from .frequency import (
    _analysis_grid,
    _analysis_range,
    _bracket_solve,
    _refine_phase,
    _sign_changes,
    _siso_fotf,
)

__all__ = ["margin", "stability_margins"]


def _derivative_fn(g: FOTF) -> Any:
    """s -> G'(s) for G = N/D exp(-tau s), evaluated through FPoly.__call__."""
    N, D, tau = g.num, g.den, g.delay
    dN, dD = N.derivative(), D.derivative()

    def dG(s: ComplexArray) -> ComplexArray:
        n, d = N(s), D(s)
        with np.errstate(all="ignore"):
            out = ((dN(s) * d - n * dD(s)) / (d * d) - tau * n / d) * np.exp(-tau * s)
        return np.asarray(out, dtype=complex)

    return dG


def _phase_fn(g: FOTF) -> Any:
    """w -> -Im G(j w)/|G(j w)|: zero at the phase crossovers (and at phase 0)."""

    def f_phase(x: FloatArray) -> FloatArray:
        h = np.asarray(g(1j * x), dtype=complex)
        return np.asarray(-h.imag / np.abs(h), dtype=float)

    return f_phase


def _stab_fn(g: FOTF) -> Any:
    """w -> Re(conj(1 + G) d G(j w)/dw) = d|1 + G(j w)|^2/dw / 2."""
    dG = _derivative_fn(g)

    def f_stab(x: FloatArray) -> FloatArray:
        h = np.asarray(g(1j * x), dtype=complex)
        return np.asarray(np.real(np.conj(1.0 + h) * 1j * dG(1j * x)), dtype=float)

    return f_stab


def _crossings(g: FOTF, epsw: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """All phase crossovers, gain crossovers and |1+L| minima (omega > epsw)."""
    lo, hi = _analysis_range(g)
    if g.delay > 0 and not g.has_loop_delay():
        return _crossings_io_delay(g, lo, hi, epsw)
    w180, wc, wstab = _crossings_on(g, lo, hi)
    return _above(w180, epsw, True), _above(wc, epsw), _above(wstab, epsw)


def _above(w: FloatArray, epsw: float, closed: bool = False) -> FloatArray:
    return w[w >= epsw] if closed else w[w > epsw]


def _sampled(g: FOTF, lo: float, hi: float) -> tuple[FloatArray, ComplexArray]:
    """Dense phase-resolved samples of G(j w) on [lo, hi] (finite, non-zero)."""
    w = _analysis_grid(g, lo, hi)
    H = np.asarray(g(1j * w), dtype=complex)
    w, H = _refine_phase(g, w, H)
    ok = np.isfinite(H) & (H != 0)
    return w[ok], H[ok]


def _crossings_on(
    g: FOTF, lo: float, hi: float, gain: bool = True
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Phase crossovers, gain crossovers (if ``gain``) and |1+L| minima on [lo, hi]."""
    w, H = _sampled(g, lo, hi)
    empty = np.zeros(0)
    if w.size < 2:
        return empty, empty, empty

    # phase crossovers: unwrapped phase through odd multiples of pi
    phi = np.unwrap(np.angle(H))
    u = (phi - math.pi) / (2 * math.pi)
    ur = np.round(u)
    u = np.where(np.abs(u - ur) <= 1e-12, ur, u)
    idx = np.flatnonzero(np.floor(u[1:]) != np.floor(u[:-1]))
    w180 = _solve_brackets(_phase_fn(g), w, idx)
    # a bracket wider than a delay period (past the linear grid) may hold a
    # phase-0 root of Im L instead: not a phase crossover
    w180 = w180[np.real(np.asarray(g(1j * w180), dtype=complex)) < 0]

    # gain crossovers: log|L| = 0
    wc = _gain_crossings(g, w, H) if gain else empty

    # stability margin: local minima of |1 + L|, i.e. d|1+L|^2/dw from - to +
    f_stab = _stab_fn(g)
    fs = f_stab(w)
    fs = np.where(np.isfinite(fs), fs, 0.0)
    sidx = np.flatnonzero((fs[:-1] < 0) & (fs[1:] >= 0))
    wstab = _solve_brackets(f_stab, w, sidx)
    return w180, wc, wstab


def _gain_crossings(g: FOTF, w: FloatArray, H: ComplexArray) -> FloatArray:
    """Roots of log|G(j w)| = 0 bracketed by the samples (w, H)."""

    def f_gain(x: FloatArray) -> FloatArray:
        return np.asarray(np.log(np.abs(np.asarray(g(1j * x), dtype=complex))), dtype=float)

    return _solve_brackets(f_gain, w, _sign_changes(np.log(np.abs(H))))


#: Largest w_end * T reached by growing the window (x4 per pass); beyond,
#: the next pass searches up to the full ``hi`` directly.
_MAX_GROWTH = 64_000.0

#: Largest w T where the phase of a delayed loop is resolved in double
#: precision (the ulp of w T is then 2e-3 rad); beyond, no crossover is
#: searched and stability_margins warns if one could be selected there.
_RESOLVED_WT = 1e13

#: Safety factor on the sampled sup of |R(j w)| (the samples resolve the
#: phase to pi/4 and the log-gain to 1 between neighbours).
_ENVELOPE_SAFETY = 2.0


def _tail_bound(r: FOTF, w: float) -> float:
    """Rigorous sup of |R(j w')| over w' >= w for a delay-free R (inf if unknown).

    With A the order of den's leading term, |R(j w')| <= sum|b_i| w'^(b_i-A)
    / (|a_A| - sum_{j != A} |a_j| w'^(a_j-A)); for a proper R both parts are
    monotone in w', so the bound at w holds for every w' >= w.
    """
    N, D = r.num, r.den
    A = D.degree
    if N.degree > A + ORDER_TOL:
        return math.inf
    lead = np.abs(D.orders - A) <= ORDER_TOL
    with np.errstate(over="ignore", under="ignore"):
        den = abs(float(np.sum(D.coeffs[lead]))) - float(
            np.sum(np.abs(D.coeffs[~lead]) * w ** (D.orders[~lead] - A))
        )
        num = float(np.sum(np.abs(N.coeffs) * w ** (N.orders - A)))
    return num / den if den > 0 else math.inf


def _crossings_io_delay(
    g: FOTF, lo: float, hi: float, epsw: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Crossings of L = R exp(-T s) (R delay-free) on a gain-bounded window.

    |L(j w)| = |R(j w)| does not depend on T, so the gain crossovers come
    from a log grid of R over its whole analysis range. The phase turns by
    T per rad/s for ever, so phase crossovers and |1+L| minima repeat every
    ~2 pi/T; they are searched on [lo, w_end], w_end = 1000/T first and
    then the frequency where E falls below the needed value (at least x4;
    past 64000/T, ``hi`` at once) until the sup E of |L| beyond w_end
    (sampled sup of |R| times a safety factor, and a rigorous asymptotic
    bound beyond R's range) proves that no later crossing can be selected:
    E < 1 (no later gain crossover), the best |log gm| found is below
    -log E, and the smallest |1+L| minimum found is below 1 - E. Where R
    provably varies slowly over a delay period on [w_end, w_cut] (w_cut:
    where E falls below the needed value), the crossings there that can be
    selected are predicted period by period (:func:`_slow_tail`) instead.
    """
    r = FOTF._make(g.num, g.den, 0.0, simplify=False)
    lo_r, hi_r = _analysis_range(r)
    hi_r = max(hi_r, hi)
    wr, Hr = _sampled(r, min(lo, lo_r), hi_r)
    wc = _gain_crossings(r, wr, Hr) if wr.size >= 2 else np.zeros(0)
    mag = np.abs(Hr)
    sup = np.maximum.accumulate(mag[::-1])[::-1] * _ENVELOPE_SAFETY
    beyond = _tail_bound(r, float(wr[-1])) if wr.size else math.inf

    def envelope(w_end: float) -> float:
        i = int(np.searchsorted(wr, w_end))
        return max(float(sup[i]) if i < sup.size else 0.0, beyond)

    T = g.delay
    slow: Any = None
    w_res = _RESOLVED_WT / T
    unresolved = False
    w_end = min(hi, max(1000.0 / T, 10.0 * lo))
    while True:
        w180, _, wstab = _crossings_on(g, lo, w_end, gain=False)
        w180, wstab = _above(w180, epsw, True), _above(wstab, epsw)
        if w_end >= hi:
            break
        # a later crossing can be selected only where E >= target
        target = 1.0
        if w180.size and wstab.size:
            with np.errstate(divide="ignore"):
                best_gm = float(np.min(np.abs(np.log(np.abs(g(1j * w180))))))
            best_sm = float(np.min(np.abs(1.0 + g(1j * wstab))))
            target = min(target, math.exp(-best_gm), 1.0 - best_sm)
        else:
            target = 0.0
        if envelope(w_end) < target:
            break
        # beyond w_cut the envelope is below the target
        i = int(np.searchsorted(-sup, -target, side="right")) if beyond < target else sup.size
        w_cut = min(hi, float(wr[i])) if i < wr.size else hi
        # where L0 = R is slow over a delay period, the crossovers in
        # (w_end, w_cut] that can be selected are predicted, not searched
        if slow is None:
            slow = slow_cells(r, wr, T)
        tail = _slow_tail(g, r, wr, slow, wc, w_end, min(w_cut, w_res))
        if tail is not None:
            w180 = np.r_[w180, _above(tail[0], epsw, True)]
            wstab = np.r_[wstab, _above(tail[1], epsw)]
            unresolved = w_cut > w_res
            break
        # next window: where the envelope drops below the target (x4 at
        # least); past 64000/T, search the whole range at once
        w_next = max(4.0 * w_end, w_cut)
        w_end = min(hi, w_next) if w_next * T <= _MAX_GROWTH else hi
    far_gain = bool(np.any(wc > w_res))
    if unresolved or far_gain:
        what = []
        if unresolved:
            what.append(
                "phase crossovers were searched up to there only (|L| allows a "
                "better-selected one beyond)"
            )
        if far_gain:
            what.append("the phase margin at a gain crossover beyond is not resolved")
        warnings.warn(
            f"the delay phase w T of {g!r} reaches {_RESOLVED_WT:.0e} rad at {w_res:.3g} "
            f"rad/s, beyond which double precision does not resolve the phase: " + "; ".join(what),
            AccuracyWarning,
            stacklevel=4,
        )
    return w180, _above(wc, epsw), wstab


def _slow_tail(
    g: FOTF, r: FOTF, wr: FloatArray, slow: Any, wc: FloatArray, w_a: float, w_b: float
) -> tuple[FloatArray, FloatArray] | None:
    """Selectable phase crossovers and |1+L| minima of g = r exp(-T s) in (w_a, w_b].

    None unless every cell of the delay-free samples ``wr`` meeting
    [w_a, w_b] is slow (``slow``, from :func:`slow_cells`); otherwise the
    crossovers next to w_a, w_b, the gain crossovers ``wc`` and the local
    extrema of |r(j w)| in between (sign changes of d log|r|/dw on ``wr``,
    refined) come from :func:`period_crossings`.
    """
    i0 = max(int(np.searchsorted(wr, w_a, side="right")) - 1, 0)
    i1 = int(np.searchsorted(wr, w_b, side="left"))
    if w_b <= w_a:
        return np.zeros(0), np.zeros(0)
    if wr.size < 2 or wr[0] > w_a or i1 >= wr.size or not np.all(slow[i0:i1]):
        return None
    dR = _derivative_fn(r)

    def f_dlog(x: FloatArray) -> FloatArray:
        s = 1j * x
        with np.errstate(all="ignore"):
            return np.asarray(np.real(1j * dR(s) / np.asarray(r(s), dtype=complex)), dtype=float)

    ws = wr[i0 : i1 + 1]
    ext = _solve_brackets(f_dlog, ws, _sign_changes(f_dlog(ws)))
    pts = np.r_[w_a, w_b, wc[(wc > w_a) & (wc < w_b)], ext[(ext > w_a) & (ext < w_b)]]
    return period_crossings(g, pts, w_a, w_b, _phase_fn(g), _stab_fn(g))


def _solve_brackets(f: Any, w: FloatArray, idx: Any) -> FloatArray:
    idx = np.asarray(idx, dtype=int)
    if idx.size == 0:
        return np.zeros(0)
    a, b = w[idx], w[idx + 1]
    fa, fb = f(a), f(b)
    good = np.sign(fa) * np.sign(fb) < 0
    # an end point that is itself a root (|f| tiny) is taken as is
    at_a = ~good & (np.abs(fa) <= np.abs(fb))
    roots = np.where(at_a, a, b)
    if np.any(good):
        roots[good] = _bracket_solve(f, a[good], b[good])
    return np.unique(roots)


def stability_margins(sys: Any, returnall: bool = False, epsw: float = 0.0) -> tuple[Any, ...]:
    """Gain, phase and stability margins of an FO loop.

    Parameters
    ----------
    sys : FOTF, SISO FOSS, SISO control.TransferFunction/StateSpace, FactorTF or ImplicitTF
        Loop transfer function L(s) (delays allowed, also inside num/den).
        An irrational loop (:class:`focontrol.design.FactorTF`, e.g.
        ``follc(...) * G``, or :class:`focontrol.ident.ImplicitTF`) is
        searched on a refined grid over a band around its break
        frequencies (1e-6..1e6 rad/s for an ImplicitTF; an AccuracyWarning
        when |L| is still >= 1 at its top), crossings refined to ~1e-14.
    returnall : bool, default False
        If True, return every margin found; otherwise the smallest ones,
        selected exactly as ``control.stability_margins`` does.
    epsw : float, default 0
        Frequencies below ``epsw`` are not returned (python-control's
        static-gain cut-off).

    Returns
    -------
    gm : float or numpy.ndarray
        Gain margin 1/|L(j wpc)| (a ratio; inf if there is no phase
        crossover).
    pm : float or numpy.ndarray
        Phase margin in degrees, in [-180, 180) (inf if no gain crossover).
    sm : float or numpy.ndarray
        Stability margin min |1 + L(j omega)| over the local minima (inf if
        there is none, as in python-control).
    wpc : float or numpy.ndarray
        Phase-crossover frequency (rad/s), nan if none.
    wgc : float or numpy.ndarray
        Gain-crossover frequency (rad/s), nan if none.
    wms : float or numpy.ndarray
        Frequency of the stability margin, nan if none.

    Raises
    ------
    TypeError
        If ``sys`` is not a supported system type.
    ValueError
        If ``sys`` is MIMO or discrete-time, or ``epsw`` < 0; if ``sys`` is
        non-causal (a net factor exp(+T s)) or the loop is improper with a
        delay (D + N exp(-tau s) of advanced type: unstable for every gain),
        where margins are not defined. An improper loop without delay (e.g.
        a PD controller times s^-0.5) is analysed normally.

    Warns
    -----
    AccuracyWarning
        If a delayed loop (delay T) could have a selectable phase crossover
        or has a gain crossover above 1e13/T rad/s, where the double-precision
        delay phase w T is no longer resolved (crossovers are searched below).

    Notes
    -----
    Selection as python-control: the gain margin closest to 1 in |log gm|,
    the phase margin smallest in absolute value, the smallest stability
    margin. A phase crossover at omega = 0 is reported when L(0) is finite
    and negative (python-control's convention). Crossovers are searched on
    [w_lo, w_hi], outside which the lowest/highest-order terms dominate by
    1e6 (capped at 6 decades beyond the outermost break frequency). With an
    input-output delay T the phase turns for ever and the phase crossovers
    and |1+L| minima repeat every ~2 pi/T: they are listed up to
    w_end = 1000/T, extended (to where the bound below drops under what a
    later crossing would need, at least x4; past 64000/T at once to
    max(1000/T, 100 w_break)) until a bound on |L| beyond w_end (the
    sampled sup of |L|, doubled, and the rigorous asymptotic
    bound sum|b_i| w^(b_i-A) / (|a_A| - sum|a_j| w^(a_j-A)) beyond the
    sampled range) proves that no later one can be selected. Where
    L0 = L exp(T s) provably varies slowly over a delay period beyond w_end
    (a rigorous bound kappa on |d log L0(j w)/dw| with
    kappa (1 + |L0|) <= 0.05 T), there is one phase crossover per period
    and |L| there is |L0|, so only those next to w_end, to the local
    extrema and unit crossings of |L0| and to the end of the bounded range
    can be selected: they are predicted from arg L, bracketed a quarter
    period either side and refined (3 on each side of each such frequency;
    the ``returnall`` lists hold only these beyond w_end). The gain
    crossovers, which do not depend on T, are searched over the whole range.
    Loops with delays inside num/den are searched up to max(1000/T,
    100 w_break). Every crossover is refined to ~1e-15 relative by a
    bracketed solver; far out, the double-precision delay phase w T carries
    an absolute error ~eps w T, which bounds the accuracy of |1 + L| there
    (1e-7 at w T = 5e8). Cost O(n_terms N) with N ~ 100 points per decade plus
    pi/(4T)-spaced points up to w_end (about 1300 for w_end = 1000/T), plus
    O(n_terms) per point of the delay-free grid for the slow tail.

    References
    ----------
    Book §2.3.4 and §4.1 (Bode's ideal loop, phase margin pi - alpha
    pi/2); Book §13.2.5; python-control 0.10 ``stability_margins``.

    Examples
    --------
    >>> import focontrol as foc
    >>> gm, pm, sm, wpc, wgc, wms = foc.stability_margins(foc.fotf("2/s^1.5"))
    >>> round(pm, 9)
    45.0
    """
    if not isinstance(returnall, (bool, np.bool_)):
        raise TypeError(f"returnall must be a bool, got {type(returnall).__name__}")
    epsw = check_real("epsw", epsw, ge=0.0)
    if is_implicit_model(sys):
        from ._implicit_margins import implicit_crossings

        g: Any = sys
        w180, wc, wstab = implicit_crossings(sys, epsw)
        with np.errstate(all="ignore"):
            h180 = np.asarray(g(1j * w180), dtype=complex)
    else:
        g = _siso_fotf(sys)
        reason = noncausal_reason(g) or advanced_loop_reason(g)
        if reason is not None:
            raise ValueError(f"stability margins are not defined: {reason}")
        if g.is_zero():
            w180 = wc = wstab = np.zeros(0)
        else:
            w180, wc, wstab = _crossings(g, epsw)
            if epsw == 0.0:
                k0 = g.dcgain()
                if math.isfinite(k0) and k0 < 0:
                    w180 = np.r_[0.0, w180]
        h180 = np.asarray(g(1j * w180), dtype=complex)
        if w180.size and w180[0] == 0.0:
            h180[0] = g.dcgain()
    hc = np.asarray(g(1j * wc), dtype=complex)
    hs = np.asarray(g(1j * wstab), dtype=complex)
    with np.errstate(divide="ignore"):
        GM = 1.0 / np.abs(h180)
    PM = np.remainder(np.angle(hc, deg=True), 360.0) - 180.0
    SM = np.abs(hs + 1.0)
    if returnall:
        return GM, PM, SM, w180, wc, wstab
    if GM.size and not np.all(np.isinf(GM)):
        with np.errstate(divide="ignore"):
            lg = np.abs(np.log(GM))
        i = int(np.flatnonzero(lg == np.min(lg))[0])
        gm, wpc = float(GM[i]), float(w180[i])
    else:
        gm, wpc = math.inf, math.nan
    if PM.size:
        j = int(np.flatnonzero(np.abs(PM) == np.min(np.abs(PM)))[0])
        pm, wgc = float(PM[j]), float(wc[j])
    else:
        pm, wgc = math.inf, math.nan
    if SM.size:
        k = int(np.argmin(SM))
        sm, wms = float(SM[k]), float(wstab[k])
    else:
        sm, wms = math.inf, math.nan
    return gm, pm, sm, wpc, wgc, wms


def margin(sys: Any) -> tuple[float, float, float, float]:
    """Gain and phase margins of an FO loop (python-control's margin).

    Parameters
    ----------
    sys : FOTF, SISO FOSS, SISO control.TransferFunction/StateSpace, FactorTF or ImplicitTF
        Loop transfer function L(s) (irrational loops as in
        :func:`stability_margins`).

    Returns
    -------
    gm : float
        Gain margin (ratio, not dB); inf without phase crossover.
    pm : float
        Phase margin in degrees; inf without gain crossover.
    wcg : float
        Phase-crossover frequency (where the phase crosses -180 deg),
        associated with ``gm``; nan if none.
    wcp : float
        Gain-crossover frequency (where |L| crosses 1), associated with
        ``pm``; nan if none.

    Raises
    ------
    TypeError
        If ``sys`` is not a supported system type.
    ValueError
        If ``sys`` is MIMO or discrete-time, non-causal, or improper with a
        delay (see :func:`stability_margins`).

    Notes
    -----
    ``(gm, pm, wcg, wcp)`` are entries 0, 1, 3, 4 of
    :func:`stability_margins`, exactly as ``control.margin``. Accuracy
    ~1e-15 relative in the crossover frequencies. Cost as
    :func:`stability_margins`.

    References
    ----------
    Book §2.3.4, eqs. (2.84)-(2.85) and §4.1 (phase margin of Bode's ideal
    loop); Book §13.2.5; python-control 0.10 ``margin``.

    Examples
    --------
    >>> import focontrol as foc
    >>> gm, pm, wcg, wcp = foc.margin(foc.fotf("1/(s^1.5+1)"))
    >>> round(pm, 6), round(wcp, 6)
    (90.0, 1.259921)
    """
    m = stability_margins(sys)
    return float(m[0]), float(m[1]), float(m[3]), float(m[4])
