"""Stability verdict from the principal-sheet poles (no lambda-polynomial).

The fast route of :func:`focontrol.analysis.stability` for delay-free
denominators of any real orders: the poles off s = 0 come from
:func:`focontrol.lti.sheet_roots.sheet_roots` (Newton in ln s, certified by
the argument principle) and are classified by arg s; when there are too many
to locate (s**1e5 + 1), only the right-half-plane zeros are counted
(:func:`focontrol.lti.sheet_roots.count_sheet_roots` with phi = pi/2).
"""

from __future__ import annotations

import math

import numpy as np

from .._errors import NumericalError
from ..lti.fpoly import FPoly
from ..lti.sheet_roots import _estimate, count_sheet_roots, sheet_roots
from .stability import (
    _INTEGRATOR_NOTE,
    StabilityReport,
    _axis_note,
    _closed_loop_advice,
    _fmt_c,
    _fmt_order,
    _marginal_message,
)

__all__: list[str] = []


def sheet_report(
    D: FPoly, q: float | None, tol: float, what: str, max_roots: int
) -> StabilityReport | None:
    """Verdict on the delay-free denominator D; None if the route fails."""
    shift = D.min_order
    has_zero = shift > 0
    integer = D.is_integer_order()
    n_zero = (round(shift / q) if q is not None else 1) if has_zero else 0
    if D.nterms > 1 and _estimate(D) > max_roots:
        return _count_report(D, q, has_zero, what, max_roots)
    try:
        poles = sheet_roots(D, max_roots=max_roots) if D.nterms > 1 else np.zeros(0, complex)
    except NumericalError:
        return None
    qe = q if q is not None else 1.0
    phi = np.angle(poles)
    dev = np.abs(phi) - math.pi / 2
    unst = dev < -tol / qe
    n_unst = int(np.count_nonzero(unst))
    axis = ~unst & (dev <= tol / qe)
    boundary = sorted({round(float(abs(z)), 12) for z in poles[axis]})
    if q is not None:
        lam = np.exp(q * np.log(poles.astype(complex))) if poles.size else poles
        roots = np.concatenate([lam, np.zeros(n_zero, dtype=complex)])
        margins = list(q * dev) + ([0.0] if has_zero else [])
        mam: float | None = float(min(margins)) if margins else q * math.pi / 2
    else:
        roots = np.zeros(0, dtype=complex)
        mam = None
    allp = poles
    if has_zero:
        allp = np.concatenate([poles, np.zeros(1 if not integer else n_zero, dtype=complex)])
    allp = allp[np.lexsort((allp.imag, allp.real))] if allp.size else allp
    marginal = n_unst == 0 and (has_zero or bool(boundary))
    stable = n_unst == 0 and not marginal
    base = f" (lambda = s^{_fmt_order(q)})" if q is not None else " (any real orders)"
    basis = (
        f"principal-sheet poles of {what}{base}: {poles.size} pole(s) with |arg s| <= pi "
        "located by Newton in ln s and certified by the argument principle"
    )
    if stable:
        msg = f"stable: {basis}, all with |arg s| > pi/2; no pole in Re s >= 0"
        if not poles.size:
            msg = f"stable: {what} has no zeros on the principal sheet (no poles)"
    elif n_unst:
        ex = ", ".join(_fmt_c(complex(s)) for s in sorted(poles[unst], key=lambda z: -z.real)[:4])
        msg = f"unstable: {n_unst} pole(s) in the right half-plane Re s > 0 (s = {ex}); {basis}"
    else:
        parts = [_INTEGRATOR_NOTE] if has_zero else []
        if boundary:
            parts.append(_axis_note(boundary))
        msg = _marginal_message(parts, f". {basis}. {_closed_loop_advice()}")
    return StabilityReport(stable, marginal, "principal-sheet", q, roots, allp, n_unst, mam, msg)


def _count_report(
    D: FPoly, q: float | None, has_zero: bool, what: str, max_roots: int
) -> StabilityReport:
    """Right-half-plane count only (too many poles to locate)."""
    empty = np.zeros(0, dtype=complex)
    cnt = count_sheet_roots(D, math.pi / 2)
    n = cnt.inside
    marginal = n == 0 and (has_zero or cnt.on_rays > 0)
    stable = n == 0 and not marginal
    basis = (
        f"argument principle in ln s on {what} (about {_estimate(D)} principal-sheet poles, "
        f"more than max_roots={max_roots}, so they are counted, not located)"
    )
    if stable:
        msg = f"stable: no zero of {what} in Re s >= 0; {basis}"
    elif n:
        msg = f"unstable: {n} pole(s) in the right half-plane Re s > 0; {basis}"
    else:
        parts = (["a pole at s = 0 (an integrator)"] if has_zero else []) + (
            [f"{cnt.on_rays} pole(s) on the imaginary axis"] if cnt.on_rays else []
        )
        msg = _marginal_message(parts, f"; {basis}")
    poles = np.zeros(1, dtype=complex) if has_zero else empty
    return StabilityReport(stable, marginal, "argument-principle", q, empty, poles, n, None, msg)
