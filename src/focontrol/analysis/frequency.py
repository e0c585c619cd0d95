"""Frequency response of FO models (Book §2.3.3.2, §13.2.5).

:func:`frequency_response` evaluates G(j omega) of an FOTF, a FOSS or a
python-control LTI system exactly (principal branch, (j omega)**a =
omega**a exp(j a pi/2), delays as exp(-j omega tau)) and returns a
``control.FrequencyResponseData``, so that ``mag, phase, omega =
frequency_response(G, w)`` unpacks as in python-control. Every evaluation
goes through :meth:`FOTF.__call__` / :meth:`FOSS.__call__` (and so through
:meth:`FPoly.__call__`): one evaluation engine for every model.

This module also holds the private frequency-grid and bracketed
root-finding helpers shared by :mod:`~focontrol.analysis.margins`,
:mod:`~focontrol.analysis.norms` and :mod:`~focontrol.analysis.stability`.
The plot functions ``bode_plot``, ``nyquist_plot`` and ``nichols_plot``
live in :mod:`focontrol.plot` (matplotlib is imported only there, inside
the functions) and are re-exported here.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .._errors import FocontrolWarning
from .._typing import ArrayLike, ComplexArray, FloatArray, IntArray
from .._validation import as_float_array, check_int
from ..lti._causality import noncausal_reason
from ..lti._coerce import _is_control_lti, as_fotf, as_model, is_implicit_model
from ..lti.foss import FOSS
from ..lti.fotf import FOTF, _asymptote_at_zero
from ..lti.fpoly import ORDER_TOL, FPoly
from ..plot import bode_plot, nichols_plot, nyquist_plot

__all__ = ["bode_plot", "frequency_response", "nichols_plot", "nyquist_plot"]

#: Bisections in x = ln(omega) search [-700, 700] (exp stays finite).
_LN_OMEGA_MAX = 700.0


# --------------------------------------------------------------------- models
# one coercion for every entry point (model strings, numbers, python-control)
_coerce_model = as_model
_siso_fotf = as_fotf


def _response(model: FOTF | FOSS, w: FloatArray) -> ComplexArray:
    """G(j w): shape (N,) for SISO FOTF/FOSS, (p, m, N) for MIMO FOSS."""
    s = 1j * w
    if isinstance(model, FOTF):
        return np.asarray(model(s), dtype=complex)
    H = np.asarray(model(s), dtype=complex)
    if model.issiso():
        return H
    return np.moveaxis(H, 0, -1)


# ------------------------------------------------------------ frequency grids
def _poly_breaks(p: FPoly) -> list[float]:
    """Frequencies where two terms of p have equal magnitude, and 1/delay."""
    out: list[float] = []
    c, a = np.abs(p.coeffs), p.orders
    for i in range(c.size):
        for j in range(i + 1, c.size):
            da = a[i] - a[j]
            if abs(da) > ORDER_TOL:
                out.append(float((c[j] / c[i]) ** (1.0 / da)))
    out.extend(1.0 / float(d) for d in np.unique(p.delays) if d > 0)
    return [x for x in out if math.isfinite(x) and x > 0]


def _lead(p: FPoly, high: bool) -> tuple[float, float]:
    """Magnitude and order of the dominant term of p as omega -> inf or 0."""
    a = p.orders
    ext = float(np.max(a)) if high else float(np.min(a))
    sel = np.abs(a - ext) <= ORDER_TOL
    return float(np.sum(np.abs(p.coeffs[sel]))), ext


def _asymptotic_gain_crossings(g: FOTF) -> list[float]:
    """Frequencies where the low/high-frequency asymptotes of |G| equal 1."""
    out: list[float] = []
    if g.num.is_zero():
        return out
    for high in (True, False):
        cn, an = _lead(g.num, high)
        cd, ad = _lead(g.den, high)
        r = an - ad
        if abs(r) > ORDER_TOL and cn > 0 and cd > 0:
            out.append(float((cd / cn) ** (1.0 / r)))
    return [x for x in out if math.isfinite(x) and x > 0]


def _dominance_edge(p: FPoly, high: bool, tol: float) -> float | None:
    """Frequency beyond which the lead term of p dominates the rest by 1/tol."""
    if p.nterms < 2:
        return None
    lead, ext = _lead(p, high)
    sel = np.abs(p.orders - ext) > ORDER_TOL
    if not np.any(sel):
        return None
    c = np.abs(p.coeffs[sel]) / lead
    d = p.orders[sel] - ext  # < 0 for high, > 0 for low

    def ratio(x: float) -> float:
        return float(np.sum(c * np.exp(d * x)))

    # bisection in x = ln(omega) on ratio(x) = tol (decreasing for high)
    edge = _LN_OMEGA_MAX if high else -_LN_OMEGA_MAX
    if ratio(edge) > tol:
        return math.exp(edge)
    return math.exp(_solve_monotone(ratio, tol, increasing=not high))


def _solve_monotone(fn: Callable[[float], float], target: float, increasing: bool) -> float:
    """x = ln(omega) in [-700, 700] with fn(x) = target for a monotone fn (bisection)."""
    lo, hi = -_LN_OMEGA_MAX, _LN_OMEGA_MAX
    for _ in range(90):
        mid = 0.5 * (lo + hi)
        above = fn(mid) > target
        if above == increasing:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def _features(model: FOTF | FOSS) -> list[float]:
    if isinstance(model, FOSS):
        lam = np.abs(np.linalg.eigvals(model.A)) if model.nstates else np.zeros(0)
        lam = lam[lam > 0]
        return [float(x) for x in lam ** (1.0 / model.alpha)]
    f = _poly_breaks(model.num) + _poly_breaks(model.den) + _asymptotic_gain_crossings(model)
    if model.delay > 0:
        f.append(1.0 / model.delay)
    return f


def _default_omega(
    model: FOTF | FOSS, omega_limits: tuple[float, float] | None, omega_num: int
) -> FloatArray:
    """python-control-like default grid: features +- 1 decade, log spaced."""
    if omega_limits is not None:
        return np.geomspace(omega_limits[0], omega_limits[1], omega_num)
    return _default_omega_from(_features(model), None, omega_num)


def _default_omega_from(
    feats: list[float], omega_limits: tuple[float, float] | None, omega_num: int
) -> FloatArray:
    """Log grid from feature frequencies +- 1 decade (or the given limits)."""
    if omega_limits is not None:
        return np.geomspace(omega_limits[0], omega_limits[1], omega_num)
    if not feats:
        feats = [1.0]
    lo = math.floor(math.log10(min(feats))) - 1
    hi = math.ceil(math.log10(max(feats))) + 1
    return np.logspace(lo, hi, omega_num)


def _analysis_range(g: FOTF, tol: float = 1e-6, span: float = 1e6) -> tuple[float, float]:
    """Frequency interval outside which G(j w) follows its asymptotes.

    Below ``lo`` and above ``hi`` the lowest/highest-order terms of num and
    den dominate the other terms by 1/tol (so the phase is within ~tol of
    its constant asymptote and |G| is monotone), capped at ``span`` beyond
    the outermost break frequency.
    """
    feats = _features(g)
    if not feats:
        feats = [1.0]
    bmin, bmax = min(feats), max(feats)
    lo, hi = bmin / 10.0, bmax * 10.0
    for p in (g.num, g.den):
        if p.is_zero():
            continue
        e_hi = _dominance_edge(p, True, tol)
        e_lo = _dominance_edge(p, False, tol)
        if e_hi is not None:
            hi = max(hi, min(e_hi, bmax * span))
        if e_lo is not None:
            lo = min(lo, max(e_lo, bmin / span))
    T = _max_delay(g)
    if T > 0:
        # the delay phase must be resolved point by point: stop where only
        # delay-induced crossings remain (|G| follows its asymptote there)
        hi = max(min(hi, max(1000.0 / T, 100.0 * bmax)), 10.0 * bmax)
    return lo, hi


def _max_delay(g: FOTF) -> float:
    d = g.delay
    for p in (g.num, g.den):
        if p.nterms and p.has_delays():
            d += float(np.max(p.delays))
    return d


def _analysis_grid(
    g: FOTF,
    lo: float,
    hi: float,
    *,
    ppd: int = 100,
    extra: Sequence[float] = (),
    max_linear: int = 400_000,
) -> FloatArray:
    """Dense log grid on [lo, hi], linear where delays rotate the phase.

    With a total delay T the phase turns by T d omega; points are added
    with spacing pi/(4 T) (at most ``max_linear`` of them) so that the
    unwrapped phase is resolved. ``extra`` frequencies (pole hints) get a
    local cluster of points.
    """
    ndec = max(math.log10(hi / lo), 1e-3)
    parts = [np.geomspace(lo, hi, max(int(ppd * ndec) + 1, 16))]
    T = _max_delay(g)
    if T > 0:
        step = math.pi / (4.0 * T)
        wmax = min(hi, lo + step * max_linear)
        if wmax > lo:
            parts.append(np.arange(lo, wmax, step))
    for w0 in extra:
        if lo < w0 < hi:
            parts.append(w0 * (1.0 + np.geomspace(1e-6, 1e-1, 40) * np.r_[-1, 1][:, None]).ravel())
            parts.append(np.array([w0]))
    w = np.unique(np.concatenate(parts))
    return w[(w >= lo) & (w <= hi)]


def _refine_phase(
    g: FOTF | FPoly, w: FloatArray, H: ComplexArray, max_step: float = math.pi / 4, levels: int = 12
) -> tuple[FloatArray, ComplexArray]:
    """Insert midpoints where the phase or log-gain jumps between samples."""
    for _ in range(levels):
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.angle(H[1:] / H[:-1])
            dm = np.abs(np.log(np.abs(H[1:]) / np.abs(H[:-1])))
        bad = (np.abs(d) > max_step) | (dm > 1.0)
        bad &= w[1:] > w[:-1] * (1 + 1e-12)
        if not np.any(bad):
            break
        mid = np.sqrt(w[:-1][bad] * w[1:][bad])
        Hm = np.asarray(g(1j * mid), dtype=complex)
        w = np.concatenate([w, mid])
        H = np.concatenate([H, Hm])
        idx = np.argsort(w)
        w, H = w[idx], H[idx]
    return w, H


# ---------------------------------------------------------------- exact phase
def _continuous_arg(p: FPoly, w: FloatArray) -> FloatArray:
    """arg p(j w) continuous in w > 0, anchored at its w -> 0 asymptote.

    As w -> 0, p(j w) ~ c0 (j w)**m (term delays expanded), whose argument
    is m pi/2 + arg c0 (principal: 0 or pi). The ratio p/(c0 (j w)**m) is
    followed on a log grid from a frequency where it is within 0.1 of 1 up
    to max(w), refined until its phase moves < pi/4 between samples, and
    unwrapped.
    """
    c0, m = _asymptote_at_zero(p)
    anchor = m * math.pi / 2 + (math.pi if c0 < 0 else 0.0)

    def ratio(x: FloatArray) -> ComplexArray:
        with np.errstate(all="ignore"):
            return np.asarray(p(1j * x) / (c0 * (1j * x) ** m), dtype=complex)

    w_top = float(np.max(w))
    w0 = float(np.min(w))
    for _ in range(60):  # decades down to where the lowest-order term dominates
        if abs(complex(ratio(np.array([w0]))[0]) - 1.0) < 0.1:
            break
        w0 /= 10.0
    base = np.geomspace(w0, w_top, max(int(50 * math.log10(w_top / w0)) + 2, 2))
    grid = np.unique(np.concatenate([base, w]))
    R = ratio(grid)
    grid, R = _refine_phase(p, grid, R * (c0 * (1j * grid) ** m))
    with np.errstate(all="ignore"):
        R = R / (c0 * (1j * grid) ** m)
    ph = np.unwrap(np.angle(R))
    out: FloatArray = anchor + np.interp(w, grid, ph)
    return out


def _implicit_phase(g: Any, w: FloatArray) -> FloatArray:
    """Continuous phase of an implicit model without an exact phase method.

    G(j w) is sampled on a log grid (50 points per decade plus ``w``),
    refined until the phase moves < pi/4 between samples, and unwrapped
    from the principal argument at min(w).
    """
    lo, hi = float(np.min(w)), float(np.max(w))
    base = np.geomspace(lo, hi, max(int(50 * math.log10(hi / lo)) + 2, 2)) if hi > lo else w
    grid = np.unique(np.concatenate([base, w]))
    H = np.asarray(g(1j * grid), dtype=complex)
    grid, H = _refine_phase(g, grid, H)
    out: FloatArray = np.interp(w, grid, np.unwrap(np.angle(H)))
    return out


def _model_phase(g: Any, w: FloatArray) -> FloatArray:
    """Continuous phase (rad) of an FOTF or an implicit model (see ``is_implicit_model``)."""
    if isinstance(g, FOTF):
        return _exact_phase(g, w)
    exact = getattr(g, "_exact_phase", None)
    if callable(exact):
        return np.asarray(exact(w), dtype=float)
    return _implicit_phase(g, w)


def _exact_phase(g: FOTF, w: FloatArray) -> FloatArray:
    """Principal-branch phase of G(j w) in radians, continuous in w.

    arg N - arg D - w tau, each argument anchored at its low-frequency
    asymptote, so the phase starts at (p - q) pi/2 + arg(b0/a0) for
    G ~ b0 s^p / (a0 s^q) as w -> 0 (s^0.5: +45 deg, not -315 deg).
    """
    if g.is_zero():
        return np.zeros(w.shape)
    out: FloatArray = _continuous_arg(g.num, w) - _continuous_arg(g.den, w) - w * g.delay
    return out


# -------------------------------------------------------------- root finding
def _bracket_solve(
    f: Callable[[FloatArray], FloatArray],
    a: FloatArray,
    b: FloatArray,
    *,
    rtol: float = 4e-16,
    maxiter: int = 200,
) -> FloatArray:
    """Vectorized bracketed root finder (Illinois regula falsi + bisection).

    ``f(a)`` and ``f(b)`` must have opposite signs elementwise; returns x
    with |x - root| <= rtol |x| (or f(x) == 0). One vectorized evaluation
    of ``f`` per iteration for all brackets together.
    """
    a = np.asarray(a, dtype=float).copy()
    b = np.asarray(b, dtype=float).copy()
    if a.size == 0:
        return a
    fa, fb = f(a), f(b)
    side = np.zeros(a.size, dtype=int)
    x = 0.5 * (a + b)
    for it in range(maxiter):
        with np.errstate(divide="ignore", invalid="ignore"):
            xs = (a * fb - b * fa) / (fb - fa)
        bis = ~np.isfinite(xs) | (xs <= np.minimum(a, b)) | (xs >= np.maximum(a, b))
        if it % 4 == 3:  # interleaved bisection guarantees progress
            bis[:] = True
        x = np.where(bis, 0.5 * (a + b), xs)
        fx = f(x)
        if np.all((np.abs(b - a) <= rtol * np.abs(x)) | (fx == 0)):
            break
        left = np.sign(fx) == np.sign(fa)
        a, fa_n = np.where(left, x, a), np.where(left, fx, fa)
        b, fb_n = np.where(left, b, x), np.where(left, fb, fx)
        # Illinois: halve the retained end value when one side is kept twice
        fb = np.where(left & (side == 1), 0.5 * fb_n, fb_n)
        fa = np.where(~left & (side == -1), 0.5 * fa_n, fa_n)
        side = np.where(left, 1, -1)
    return np.asarray(x, dtype=float)


def _sign_changes(y: FloatArray) -> IntArray:
    """Indices i where y changes sign between samples i and i+1.

    An exact zero y[i] = 0 counts as positive, so a crossing through a grid
    point is bracketed by an interval with that point as one end.
    """
    s = np.where(y == 0, 1.0, np.sign(y))
    return np.asarray(np.flatnonzero(s[:-1] * s[1:] < 0), dtype=np.int64)


# ----------------------------------------------------------------- public API
def _model_name(sysdata: Any, model: Any) -> str:
    """Label of a model: python-control's name, else the model string."""
    if _is_control_lti(sysdata):
        nm = str(getattr(sysdata, "name", "") or "")
        if nm:
            return nm
    if is_implicit_model(model):
        own = getattr(model, "name", None)
        return own if isinstance(own, str) and own else repr(model)
    if isinstance(model, FOTF):
        return repr(model)
    if model.issiso():
        g = model.to_fotf()
        if isinstance(g, FOTF):
            return repr(g)
    return f"FOSS(alpha={model.alpha:g}, {model.nstates} states)"


def frequency_response(
    sysdata: Any,
    omega: ArrayLike | None = None,
    *,
    omega_limits: tuple[float, float] | None = None,
    omega_num: int = 1000,
    name: str | None = None,
) -> Any:
    """Exact frequency response of FO (and integer-order) systems.

    Parameters
    ----------
    sysdata : FOTF, FOSS, control.TransferFunction, control.StateSpace, ImplicitTF, FactorTF or list
        System, or a list of systems (then a list of responses is returned).
        An implicit model (:class:`focontrol.ident.ImplicitTF`,
        :class:`focontrol.design.FactorTF`) is evaluated by its own
        ``frequency_response``; its default grid spans its corner
        frequencies +- 1 decade (FactorTF) or 1e-3..1e3 rad/s (ImplicitTF).
    omega : array_like of float, optional
        Frequencies in rad/s, 1-D, finite and > 0. Default: ``omega_num``
        log-spaced points one decade beyond the system's break frequencies
        (as python-control does).
    omega_limits : tuple of 2 floats, optional
        ``(wmin, wmax)`` for the default grid, 0 < wmin < wmax.
    omega_num : int, default 1000
        Number of points of the default grid.
    name : str, optional
        Label of the returned FRD (its ``sysname``, which python-control's
        plots put in legends and titles; also its ``name`` when valid there).
        Default: the name of a python-control system, else the model string
        (``repr`` of the FOTF, e.g. ``"1/(s^0.5 + 1)"``; the ``name`` of an
        ImplicitTF, the ``repr`` of a FactorTF).

    Returns
    -------
    control.FrequencyResponseData or control.FrequencyResponseList
        Built with ``return_magphase=True``, so ``mag, phase, omega =
        frequency_response(G, w)`` unpacks as in python-control (phase in
        radians, as python-control returns it); ``resp.complex`` is the
        complex G(j omega). MIMO FOSS give (outputs, inputs, len(omega))
        arrays.

    Raises
    ------
    TypeError
        If a system is not of an allowed type (the message lists them).
    ValueError
        If ``omega`` is not 1-D, not finite or not > 0, if
        ``omega_limits`` is invalid, or a system is discrete-time.

    Notes
    -----
    Exact evaluation, no approximation: (j omega)**a = omega**a
    exp(j a pi/2) and exp(-j omega tau), through ``FOTF.__call__`` (Book
    §13.2.5 ``freqresp`` with the listing's errata). Cost O(n_terms N) for
    an FOTF, O(N n^3) for a FOSS with n states.

    References
    ----------
    Book §2.3.3.2 (direct evaluation on s = j omega); Book §13.2.5,
    ``bode``/``freqresp``; docs/errata.md E13.23.

    Examples
    --------
    >>> import numpy as np, focontrol as foc
    >>> G = foc.fotf("1/(s^1.5+1)")
    >>> mag, phase, omega = foc.frequency_response(G, np.logspace(-2, 2, 5))
    """
    import control

    if isinstance(sysdata, (list, tuple)):
        if not sysdata:
            raise ValueError("sysdata must be a system or a non-empty list of systems")
        out = [
            frequency_response(s, omega, omega_limits=omega_limits, omega_num=omega_num, name=None)
            for s in sysdata
        ]
        return control.FrequencyResponseList(out)
    implicit = is_implicit_model(sysdata)
    model: Any = sysdata if implicit else _coerce_model(sysdata, "sysdata")
    if isinstance(model, FOTF):
        reason = noncausal_reason(model, "sysdata")
        if reason is not None:
            warnings.warn(
                f"{reason}; its frequency response is computed, but it is not the "
                "response of a realizable system",
                FocontrolWarning,
                stacklevel=2,
            )
    omega_num = check_int("omega_num", omega_num, ge=2)
    if omega is None:
        lim: tuple[float, float] | None = None
        if omega_limits is not None:
            lims = as_float_array("omega_limits", omega_limits)
            if lims.size != 2 or not (0 < lims[0] < lims[1]):
                raise ValueError(
                    f"omega_limits must be (wmin, wmax) with 0 < wmin < wmax, got {omega_limits!r}"
                )
            lim = (float(lims[0]), float(lims[1]))
        if implicit:
            brk = getattr(model, "_break_frequencies", None)
            feats = [x for x in (brk() if callable(brk) else []) if math.isfinite(x) and x > 0]
            w = _default_omega_from(feats or [0.01, 100.0], lim, omega_num)
        else:
            w = _default_omega(model, lim, omega_num)
    else:
        w = as_float_array("omega", omega, ndim=None)
        if w.ndim == 0:
            w = w.reshape(1)
        if w.ndim != 1:
            raise ValueError(f"omega must be 1-dimensional, got shape {w.shape}")
        if w.size == 0 or np.any(w <= 0):
            bad = float(np.min(w)) if w.size else "an empty array"
            raise ValueError(f"omega must contain values > 0, got {bad}")
    H = np.asarray(model.frequency_response(w), dtype=complex) if implicit else _response(model, w)
    label = _model_name(sysdata, model) if name is None else name
    kw: dict[str, Any] = {"return_magphase": True}
    if "." not in label:  # python-control's system names cannot contain "."
        kw["name"] = label
    frd = control.FrequencyResponseData(H, w, **kw)
    frd.sysname = label  # python-control's plots and legends label curves by sysname
    return frd
