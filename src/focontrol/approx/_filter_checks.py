"""Checks of a discretized filter against its continuous target (Book §12.2).

Two verdicts that :func:`focontrol.discretize` reports:

* :func:`measured_band` -- the frequency band where the filter follows the
  continuous operator, |H(e^{j w T}) / G(j w) - 1| <= rtol, found on a
  logarithmic grid from 1e-8 of the Nyquist frequency up to it and refined
  at both edges.
* :func:`pole_verdict` -- stability of an IIR filter, telling apart the
  poles at z = 1 that realize integer integrators (integral action,
  marginal by construction), poles cancelled by zeros (common factors of a
  combined FOTF), poles on the unit circle elsewhere (marginal) and poles
  outside it (unstable, with the growth rate of their mode).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .._typing import ComplexArray, FloatArray

if TYPE_CHECKING:
    from .discrete_filter import DiscreteFilter

__all__ = [
    "measured_band",
    "pole_verdict",
    "target_response",
]

#: the band search grid spans 10^-_DECADES .. 1 times the Nyquist frequency
_DECADES = 8
_PER_DECADE = 50
#: sub-grid used to refine each band edge between two grid points
_REFINE = 65
#: a pole this close to z = 1 is an integrator pole
_INTEGRATOR_TOL = 1e-6
#: poles this close to the unit circle are checked for a cancelling zero
_CANCEL_TOL = 1e-6
#: |B(1/p)| below this fraction of its coefficient scale: a zero cancels the pole p
_CANCEL_RES = 1e-8
#: |p| within 1 +- this is on the unit circle (root accuracy)
_CIRCLE_TOL = 1e-9


def target_response(target: Any, omega: FloatArray) -> ComplexArray:
    """Continuous response G(j omega) of an order alpha (s^alpha) or an FOTF."""
    if isinstance(target, float):
        out: ComplexArray = np.asarray((1j * omega) ** target, dtype=complex)
        return out
    res: ComplexArray = np.asarray(target.frequency_response(omega), dtype=complex)
    return res


def relative_error(filt: DiscreteFilter, target: Any, omega: FloatArray) -> FloatArray:
    """|H(e^{j w T}) - G(j w)| / |G(j w)| (inf where H or G is not finite or G = 0)."""
    with np.errstate(all="ignore"):
        h = filt.frequency_response(omega)
        g = target_response(target, omega)
        err = np.abs(h - g) / np.abs(g)
    out: FloatArray = np.where(np.isfinite(err), err, np.inf)
    return out


def measured_band(filt: DiscreteFilter, target: Any, rtol: float) -> tuple[float, float] | None:
    """Widest band (w_lo, w_hi) in rad/s with relative error <= rtol, or None.

    w_lo = 0 when the error stays within rtol down to 1e-8 of the Nyquist
    frequency pi/T; w_hi <= pi/T. Cost: about 530 evaluations of H and G.
    """
    wn = math.pi / filt.dt
    w = wn * np.logspace(-_DECADES, 0.0, _DECADES * _PER_DECADE + 1)
    ok = relative_error(filt, target, w) <= rtol
    if not np.any(ok):
        return None
    # longest run of consecutive accepted grid points (log-uniform: length = count)
    edges = np.diff(np.concatenate([[0], ok.astype(np.int8), [0]]))
    starts = np.flatnonzero(edges == 1)
    stops = np.flatnonzero(edges == -1) - 1
    k = int(np.argmax(stops - starts))
    i, j = int(starts[k]), int(stops[k])
    lo = 0.0 if i == 0 else _refine(filt, target, rtol, w[i - 1], w[i], rising=True)
    hi = wn if j == w.size - 1 else _refine(filt, target, rtol, w[j], w[j + 1], rising=False)
    return (lo, hi)


def _refine(
    filt: DiscreteFilter, target: Any, rtol: float, a: float, b: float, *, rising: bool
) -> float:
    """Edge between a and b: first accepted point (rising) or last accepted one."""
    w = np.geomspace(a, b, _REFINE)
    ok = relative_error(filt, target, w) <= rtol
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return float(b if rising else a)
    return float(w[idx[0]] if rising else w[idx[-1]])


def _deflate(a: FloatArray, z0: float) -> tuple[FloatArray, bool]:
    """Divide A(w) = sum a_k w^k by (1 - z0 w) if the pole z0 is a root (w = 1/z0).

    Synthetic division (a cumulative sum for z0 = 1); the remainder must vanish
    to 1e-10 of the coefficient scale, otherwise A is returned unchanged.
    """
    q = np.empty(a.size - 1)
    acc = 0.0
    for k in range(a.size - 1):  # q_k = a_k + z0 q_{k-1}
        acc = a[k] + z0 * acc
        q[k] = acc
    rem = a[-1] + z0 * acc
    if abs(rem) <= 1e-10 * float(np.sum(np.abs(a))):
        return q, True
    return a, False


def schur_cohn_stable(a: FloatArray, known: tuple[float, ...] = (1.0,)) -> bool:
    """True if every pole of 1/A(z^-1) lies strictly inside the unit circle.

    Poles at the real points ``known`` (z = 1 of integrators, z = -1 of the
    Tustin differentiator) are divided out first. The rest is decided by the
    Schur-Cohn (Levinson step-down) recursion: all reflection coefficients
    |k_m| < 1 iff all poles are inside. O(n^2) operations instead of the
    O(n^3) of the roots; a False answer means "not certified" (a pole on or
    outside the circle, or a reflection coefficient within 1e-9 of 1),
    which the caller settles with the roots.

    References
    ----------
    Jury, *Theory and Application of the z-Transform Method* (1964), ch. 3
    (Schur-Cohn test); Book §12.2 (stability of the discretized filters).
    """
    c = np.asarray(a, dtype=float)
    c = np.trim_zeros(c, "b")
    if c.size == 0 or c[0] == 0.0:
        return False
    for z0 in known:
        for _ in range(8):  # a few repeated integrators at most
            if c.size < 2:
                break
            c, hit = _deflate(c, z0)
            if not hit:
                break
    c = c / c[0]
    for m in range(c.size - 1, 0, -1):
        k = c[m]
        if not abs(k) < 1.0 - 1e-9:
            return False
        c = (c[:m] - k * c[m:0:-1]) / (1.0 - k * k)
    return True


def pole_verdict(filt: DiscreteFilter, exact: tuple[complex, ...] = ()) -> str | None:
    """None for a stable or integrator-marginal filter, else the warning text.

    Poles within 1e-6 of z = 1 are the integer integrators of the operator
    (integral action) and are not reported; neither are poles at ``exact``
    (the poles of the method's own first-order operator, e.g. z = -1 of the
    Tustin differentiator, which realize integer-order parts exactly). A pole on or outside the unit
    circle where the numerator vanishes to 1e-8 of its coefficient scale
    has a zero next to it: a cancelled common factor (no root finding of
    the numerator, whose degree can be 1000).
    Remaining poles with |p| within 1 +- 1e-9 are reported as marginal
    (an undamped oscillation), beyond that as unstable with the number of
    samples in which their mode grows by a factor e.
    """
    known = tuple(float(z.real) for z in (1.0, *exact) if abs(complex(z).imag) == 0.0)
    if schur_cohn_stable(np.asarray(filt.a, dtype=float), known):
        return None  # certified stable without the O(n^3) roots
    poles = filt.poles()
    near = poles[np.abs(poles) > 1.0 - _CANCEL_TOL]
    for z0 in (1.0, *exact):
        near = near[np.abs(near - z0) > _INTEGRATOR_TOL]
    if near.size == 0:
        return None
    b = filt.b
    k = np.arange(b.size)
    left = []
    for p in near:
        # a zero of B(z^-1) within ~1e-6 of p leaves |B| at the rounding level there
        x = 1.0 / complex(p)
        scale = float(np.sum(np.abs(b) * np.abs(x) ** k))
        if abs(np.polyval(b[::-1], x)) <= _CANCEL_RES * scale:
            continue
        left.append(complex(p))
    if not left:
        return None
    p = max(left, key=abs)
    rho = abs(p)
    label = filt.method or "user"
    where = f"z = {_fmt(p)}"
    freq = abs(math.atan2(p.imag, p.real)) / filt.dt
    if not math.isfinite(rho) or rho > 1.0 + _CIRCLE_TOL:
        growth = 1.0 / math.log(rho) if math.isfinite(rho) else 0.0
        hint = (
            "; it sits next to z = -1, where the method's operator has a zero that the "
            "denominator inverts (more taps move it closer to the circle; 'gl' and 'lubich' "
            "have no zero there)"
            if abs(p + 1.0) < 1e-3
            else ""
        )
        return (
            f"discretized filter ({label}) is unstable: pole at {where} outside the unit "
            f"circle (|z| - 1 = {rho - 1.0:.2e}; its mode at {freq:.4g} rad/s grows by a "
            f"factor e every {growth:.3g} samples = {growth * filt.dt:.3g} s){hint}; "
            "poles at z = 1 (integral action) are not counted"
        )
    if rho < 1.0 - _CIRCLE_TOL:
        return None
    return (
        f"discretized filter ({label}) is marginally stable: pole on the unit circle at "
        f"{where} (an undamped oscillation at {freq:.4g} rad/s, not integral action)"
    )


def _fmt(p: complex) -> str:
    if abs(p.imag) <= 1e-12 * abs(p):
        return f"{p.real:.10g}"
    return f"{p.real:.8g}{p.imag:+.8g}j"
