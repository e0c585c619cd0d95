"""Roots of a pseudo-polynomial on the principal Riemann sheet, in O(terms x roots).

The companion route (roots of the dense lambda-polynomial, lambda = s**q) costs
O(d**3) in the lambda-degree d and finds d roots of which only a handful lie on
the principal sheet when q is small (q = 0.01 gives d = 600 for a sixth-order
loop with six principal-sheet poles). Here only the principal-sheet roots are
computed, for any real orders (commensurate or not).

Method. With z = ln s (principal branch), the delay-free pseudo-polynomial
p(s) = sum_i c_i s**a_i becomes the exponential sum F(z) = sum_i c_i exp(a_i z),
an entire function of z; the principal sheet -pi < arg s <= pi is the strip
-pi < Im z <= pi (Book §2.3.2.1: the structural roots of interest).

1. *Counting* (argument principle, Delves & Lyness 1967): the number of zeros
   in a rectangle [X1, X2] x [y_lo, y_hi] is the winding of F along its
   boundary. X1 and X2 are chosen in closed form so that the lowest- and the
   highest-order term dominate the sum of all the others by a factor 2 on the
   whole vertical line; there the winding is exact from the end values (no
   sampling), and no zero lies outside [X1, X2]. Along the horizontal edges
   the phase of each term is constant and only the moduli change, so the
   phase of F is sampled adaptively in x until consecutive steps are below
   pi/4. Values are scaled by the largest term (no overflow at s**1e5).
2. *Locating*: the upper convex hull (Newton polygon) of the points
   (a_i, ln|c_i|) gives the asymptotic zero chains of an exponential sum
   (Bellman & Cooke 1963, Ch. 12): along an edge from term i to term j the
   zeros are close to the roots of c_i + c_j exp((a_j - a_i) z), i.e.
   ln|s| = ln|c_i/c_j| / (a_j - a_i), arg s = (arg(-c_i/c_j) + 2 pi k)/(a_j - a_i).
   Newton's method on F in z starts from these points (conjugate symmetry:
   only Im z >= 0). If fewer distinct roots than counted are found, Newton
   with implicit deflation of the known roots (Maehly's correction,
   Stoer & Bulirsch §5.5) is run from a grid of further starts.

The count certifies the result: a mismatch that persists ends in
:class:`focontrol.NumericalError` (the caller may then fall back to the
companion route). Cost: O(n_terms x (n_roots x Newton iterations + edge
samples)); independent of the lambda-degree.

References
----------
L. M. Delves and J. N. Lyness, A numerical method for locating the zeros of
an analytic function, Math. Comp. 21 (1967) 543-560.
R. Bellman and K. L. Cooke, Differential-Difference Equations, Academic
Press, 1963, Ch. 12 (asymptotic location of the zeros of exponential
polynomials).
J. Stoer and R. Bulirsch, Introduction to Numerical Analysis, 3rd ed.,
Springer, 2002, §5.5 (Newton's method with implicit deflation, Maehly).
Book §2.3.2.1, eqs. (2.57)-(2.60) (principal-sheet roots).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .._errors import NumericalError
from .._typing import ComplexArray, FloatArray
from .._validation import check_int
from .fpoly import FPoly

__all__ = ["COMPANION_DEGREE", "MAX_SHEET_ROOTS", "SheetCount", "count_sheet_roots", "sheet_roots"]

#: Default bound on the number of principal-sheet roots located (about the
#: largest order of the pseudo-polynomial); ``max_roots`` raises it.
MAX_SHEET_ROOTS = 5000

#: Largest lambda-degree for which "auto" root finding prefers the companion
#: matrix (a 64 x 64 eigenproblem costs well under a millisecond).
COMPANION_DEGREE = 64

_RHO = 0.5  # dominance factor of the end lines
_DELTA = 1e-7  # half-width of the thin rectangle around a ray arg s = const
_MAX_EDGE_POINTS = 400_000
_SNAP = 1e-9  # |arg s - pi| below this is the negative real axis


@dataclass(frozen=True)
class SheetCount:
    """Zeros counted by :func:`count_sheet_roots`.

    Attributes
    ----------
    inside : int
        Zeros with |arg s| < phi (open sector; multiplicity counted).
    on_rays : int
        Zeros within an angle min(1e-7 phi, 1e-3/A) of the rays
        arg s = +-phi (A the span of the orders; widened 30 or 1000 times
        when a zero lies on the first contour), both rays together; for
        phi = pi/2 the imaginary axis, for phi = pi the negative real axis
        (counted once).
    message : str
        How the count was obtained.
    """

    inside: int
    on_rays: int
    message: str


class _Terms:
    """Exponential sum F(z) = sum c_i exp(a_i z), orders shifted to min 0."""

    def __init__(self, p: FPoly) -> None:
        if p.has_delays():
            raise ValueError("the pseudo-polynomial must be delay-free (no term delays)")
        if p.is_zero() or p.nterms < 1:
            raise ValueError("the pseudo-polynomial must not be zero")
        a = p.orders - p.min_order
        idx = np.argsort(a)
        self.a: FloatArray = np.asarray(a[idx], dtype=float)
        self.c: FloatArray = np.asarray(p.coeffs[idx], dtype=float)
        self.logc: FloatArray = np.log(np.abs(self.c))
        self.sgn: FloatArray = np.sign(self.c)
        self.A = float(self.a[-1])
        self.integer = p.is_integer_order()

    def weights(self, z: ComplexArray) -> ComplexArray:
        """Terms c_i exp(a_i z) / max_i |c_i exp(a_i z)|, shape z.shape + (n,)."""
        x = z.real[..., None]
        y = z.imag[..., None]
        L = self.logc + self.a * x
        M = np.max(L, axis=-1, keepdims=True)
        return np.asarray(self.sgn * np.exp(L - M) * np.exp(1j * self.a * y), dtype=complex)

    def values(self, z: ComplexArray, nder: int = 0) -> list[ComplexArray]:
        """Scaled F, F', ... F^(nder) and the scaled modulus sum, at z."""
        w = self.weights(z)
        out = [np.sum(w, axis=-1)]
        ak = np.ones_like(self.a)
        for _ in range(nder):
            ak = ak * self.a
            out.append(np.sum(w * ak, axis=-1))
        out.append(np.sum(np.abs(w), axis=-1) + 0j)
        return out

    def end_lines(self) -> tuple[float, float]:
        """X1 < X2 with the constant term (x <= X1) / top term (x >= X2) dominant."""
        n = self.a.size
        if n == 1:
            return -1.0, 1.0
        r0 = self.logc[1:] - self.logc[0]  # ln|c_i/c_0|, a_i > 0
        x1 = float(np.min((math.log(_RHO / (n - 1)) - r0) / self.a[1:]))
        rA = self.logc[:-1] - self.logc[-1]
        x2 = float(np.max((rA - math.log(_RHO / (n - 1))) / (self.A - self.a[:-1])))
        if x2 <= x1:
            x1, x2 = min(x1, x2) - 1.0, max(x1, x2) + 1.0
        return x1 - 0.5, x2 + 0.5

    def hull(self) -> list[tuple[int, int]]:
        """Edges (i, j) of the upper convex hull of (a_i, ln|c_i|), left to right."""
        pts: list[int] = []
        for k in range(self.a.size):
            while len(pts) >= 2:
                i, j = pts[-2], pts[-1]
                cross = (self.a[j] - self.a[i]) * (self.logc[k] - self.logc[i]) - (
                    self.logc[j] - self.logc[i]
                ) * (self.a[k] - self.a[i])
                if cross >= 0:
                    pts.pop()
                else:
                    break
            pts.append(k)
        return list(itertools.pairwise(pts))


def _edge_phase(t: _Terms, y: float, x1: float, x2: float, hull_x: FloatArray) -> float:
    """Phase change of F(x + i y) for x from x1 to x2 (adaptive sampling)."""
    base = [np.linspace(x1, x2, 129)]
    for xe, width in hull_x:
        base.append(np.clip(xe + width * np.linspace(-12.0, 12.0, 49), x1, x2))
    x = np.unique(np.concatenate(base))
    H, g = _phase_rate(t, np.asarray(x + 1j * y, dtype=complex))
    for _ in range(200):
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.angle(H[1:] / H[:-1])
        gap = x[1:] - x[:-1]
        # a step is resolved when the chord phase is small and the log-derivative
        # (~ m / distance to a zero of order m) is small on the step's scale
        bad = ~(np.abs(d) <= math.pi / 4) | ~(gap * np.maximum(g[1:], g[:-1]) <= 1.0)
        if not np.any(bad):
            return float(np.sum(d))
        if np.any(bad & (gap <= 1e-15 * np.maximum(1.0, np.abs(x[1:])))):
            raise NumericalError(
                f"a zero lies on the counting contour Im ln s = {y:.12g} "
                f"(near ln|s| = {float(x[1:][bad][0]):.12g}); the count is not defined there"
            )
        mid = 0.5 * (x[:-1][bad] + x[1:][bad])
        Hm, gm = _phase_rate(t, np.asarray(mid + 1j * y, dtype=complex))
        x = np.concatenate([x, mid])
        H = np.concatenate([H, Hm])
        g = np.concatenate([g, gm])
        order = np.argsort(x)
        x, H, g = x[order], H[order], g[order]
        if x.size > _MAX_EDGE_POINTS:
            break
    raise NumericalError(
        f"the phase of the pseudo-polynomial along Im ln s = {y:.6g} needs more than "
        f"{_MAX_EDGE_POINTS} samples; the count is not attempted"
    )


def _phase_rate(t: _Terms, z: ComplexArray) -> tuple[ComplexArray, FloatArray]:
    """Scaled F(z) and |F'/F - a_dom| (a_dom: order of the largest term at z)."""
    w = t.weights(z)
    F = np.sum(w, axis=-1)
    F1 = np.sum(w * t.a, axis=-1)
    a_dom = t.a[np.argmax(np.abs(w), axis=-1)]
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.abs(F1 / F - a_dom)
    return F, np.where(np.isfinite(g), g, np.inf)


def _hull_x(t: _Terms) -> FloatArray:
    rows = []
    for i, j in t.hull():
        d = float(t.a[j] - t.a[i])
        rows.append(((t.logc[i] - t.logc[j]) / d, 1.0 / d))
    return np.asarray(rows, dtype=float).reshape(-1, 2)


def _count_rect(t: _Terms, y_lo: float, y_hi: float) -> float:
    """Winding number of F on [X1, X2] x [y_lo, y_hi] (real value, ~ integer)."""
    x1, x2 = t.end_lines()
    hx = _hull_x(t)
    corners = t.values(np.array([x1 + 1j * y_lo, x2 + 1j * y_lo, x2 + 1j * y_hi, x1 + 1j * y_hi]))[
        0
    ]
    # scaled values: the dominant term is (sign c) exp(i a y) at the end lines
    lead_r = t.sgn[-1] * np.exp(1j * t.A * np.array([y_lo, y_hi]))
    lead_l = t.sgn[0] * np.exp(1j * t.a[0] * np.array([y_hi, y_lo]))
    right = t.A * (y_hi - y_lo) + float(
        np.angle(corners[2] / lead_r[1]) - np.angle(corners[1] / lead_r[0])
    )
    left = float(t.a[0]) * (y_lo - y_hi) + float(
        np.angle(corners[0] / lead_l[1]) - np.angle(corners[3] / lead_l[0])
    )
    bottom = _edge_phase(t, y_lo, x1, x2, hx)
    top = -bottom if y_hi == -y_lo else _edge_phase(t, y_hi, x1, x2, hx)
    return float(bottom + right - top + left) / (2 * math.pi)


def _as_count(v: float, what: str) -> int:
    n = round(v)
    if abs(v - n) > 0.05 or n < 0:
        raise NumericalError(f"the winding number {what} is not an integer ({v:.4g})")
    return int(n)


def count_sheet_roots(p: FPoly, phi: float = math.pi) -> SheetCount:
    """Count the zeros of p(s) with |arg s| < phi on the principal sheet.

    Parameters
    ----------
    p : FPoly
        Non-zero delay-free pseudo-polynomial with real coefficients and
        any real orders.
    phi : float, default pi
        Half-opening of the sector, 0 < phi <= pi; pi/2 counts the zeros in
        the right half-plane Re s > 0.

    Returns
    -------
    SheetCount
        Zeros inside the open sector and on (within 1e-7 rad of) its rays.
        A factor s**a (a = min order) is not a zero here.

    Raises
    ------
    ValueError
        If ``p`` is zero, has delays or ``phi`` is out of range.
    focontrol.NumericalError
        If the winding number is not an integer (contour too close to a
        zero) or the phase needs too many samples.

    Notes
    -----
    Argument principle in z = ln s on [X1, X2] x [-phi, phi] (module
    docstring): the end lines are exact, the horizontal edges are sampled
    until every phase step is < pi/4. Cost O(n_terms x n_samples), with
    n_samples ~ 150 + 50 per Newton-polygon edge plus the refinement, and
    independent of the orders' size (s**1e5 + 1 costs as much as s**5 + 1).

    References
    ----------
    Delves and Lyness, Math. Comp. 21 (1967) 543-560; Book §2.3.2.3,
    eqs. (2.64)-(2.69) (argument principle on the principal sheet).
    """
    if not 0.0 < phi <= math.pi:
        raise ValueError(f"phi must be in (0, pi], got {phi!r}")
    t = _Terms(p)
    if t.a.size == 1:
        return SheetCount(0, 0, "a monomial has no zeros off s = 0")
    inside, on_rays, delta = _count(t, phi)
    return SheetCount(
        inside,
        on_rays,
        f"argument principle in ln s on |arg s| < {phi:.6g} "
        f"(exact end lines, adaptive edges, rays widened by {delta:.1g} rad): "
        f"{inside} inside, {on_rays} on the rays",
    )


def _count(t: _Terms, phi: float) -> tuple[int, int, float]:
    """(inside, on the rays, sliver half-width); the contour moves off a zero."""
    err: NumericalError | None = None
    # the sliver must be thin next to the spacing 2 pi / A of the densest chain
    d0 = min(_DELTA * phi, 1e-3 / max(t.A, 1.0))
    for grow in (1.0, 30.0, 1000.0):
        d = d0 * grow
        try:
            inside = _as_count(_count_rect(t, -(phi - d), phi - d), "of the sector")
            ray = _as_count(_count_rect(t, phi - d, phi + d), "of the ray sliver")
        except NumericalError as e:
            err = e
            continue
        return inside, (ray if phi == math.pi else 2 * ray), d
    assert err is not None
    raise err


def _newton(t: _Terms, z: ComplexArray, known: ComplexArray, iters: int = 80) -> ComplexArray:
    """Newton on F from starts z (Maehly's deflation of ``known``)."""
    z = z.copy()
    active = np.ones(z.shape, dtype=bool)
    for _ in range(iters):
        if not np.any(active):
            break
        za = z[active]
        F, F1, _mag = t.values(za, 1)
        with np.errstate(all="ignore"):
            ratio = F1 / F
            if known.size:
                ratio = ratio - np.sum(1.0 / (za[:, None] - known[None, :]), axis=1)
            step = 1.0 / ratio
        step = np.where(np.isfinite(step), step, 0.0)
        big = np.abs(step) > 2.0
        step = np.where(big, 2.0 * step / np.abs(np.where(big, step, 1.0)), step)
        za = za - step
        z[active] = za
        done = np.abs(step) <= 1e-14 * np.maximum(1.0, np.abs(za))
        idx = np.flatnonzero(active)
        active[idx[done]] = False
    return z


def _accept(t: _Terms, z: ComplexArray) -> ComplexArray:
    """Converged points: small backward error, on or near the principal strip."""
    if z.size == 0:
        return z
    F, mag = t.values(z)
    with np.errstate(all="ignore"):
        rel = np.abs(F) / mag.real
    ok = np.isfinite(z) & (rel <= 1e-9) & (np.abs(z.imag) <= math.pi * 1.001)
    return z[ok]


def _merge(z: ComplexArray, tol: float = 1e-7) -> ComplexArray:
    """Distinct points of z (|dz| > tol), with the conjugates of each."""
    z = np.concatenate([z, np.conj(z)])
    z = np.where(np.abs(z.imag) <= 1e-13, z.real + 0j, z)
    z = np.where(np.abs(np.abs(z.imag) - math.pi) <= _SNAP, z.real + 1j * math.pi, z)
    if z.size == 0:
        return z
    z = z[np.lexsort((z.imag, z.real))]
    out: list[complex] = []
    for v in z:
        if all(abs(v - u) > tol * max(1.0, abs(u)) for u in out[-64:]):
            out.append(complex(v))
    arr = np.asarray(out, dtype=complex)
    # a second pass for far-apart duplicates in the sort order
    keep = np.ones(arr.size, dtype=bool)
    for i in range(arr.size):
        if keep[i]:
            close = np.abs(arr[i + 1 :] - arr[i]) <= tol * max(1.0, abs(arr[i]))
            keep[i + 1 :] &= ~close
    return arr[keep]


def _multiplicity(t: _Terms, z: ComplexArray) -> np.ndarray:
    """Multiplicity of each root: derivatives that vanish relative to their scale."""
    m = np.ones(z.size, dtype=int)
    if z.size == 0:
        return m
    vals = t.values(z, 4)
    w = t.weights(z)
    for k in range(1, 5):
        scale = np.sum(np.abs(w) * t.a**k, axis=-1)
        small = np.abs(vals[k]) <= 1e-6 * scale
        m = np.where((m == k) & small, k + 1, m)
    return m


def _chains(t: _Terms) -> list[tuple[float, float, float, int, int]]:
    """(ln|s|, arg(-c_i/c_j), order gap, kmin, kmax) of each Newton-polygon edge."""
    out = []
    for i, j in t.hull():
        d = float(t.a[j] - t.a[i])
        r = -t.c[i] / t.c[j]
        th = 0.0 if r > 0 else math.pi
        kmin = math.ceil(-th / (2 * math.pi) - 1e-12)
        kmax = math.floor((math.pi * d - th) / (2 * math.pi) + 1e-9)
        out.append((math.log(abs(r)) / d, th, d, kmin, kmax))
    return out


def _estimate(p: FPoly) -> int:
    """Asymptotic number of zeros of p on the principal sheet (both half-planes)."""
    if p.nterms < 2:
        return 0
    n = 0
    for _x, th, _d, kmin, kmax in _chains(_Terms(p)):
        k = max(kmax - kmin + 1, 0)
        n += 2 * k - (1 if k and kmin <= 0 and th == 0.0 else 0)
    return n


def _merge_noise(t: _Terms, z: ComplexArray) -> ComplexArray:
    """Merge close points joined by a segment at the rounding level of F.

    An ill-conditioned root (dense coefficients, a cluster) is only defined up
    to the region where |F| is below its rounding error; Newton copies of it
    land anywhere in that region.
    """
    if z.size < 2:
        return z
    F, mag = t.values(z)
    rel = np.abs(F) / mag.real
    keep = np.ones(z.size, dtype=bool)
    for i in np.argsort(rel):
        if not keep[i]:
            continue
        near = np.flatnonzero(keep & (np.abs(z - z[i]) <= 1e-3 * max(1.0, abs(z[i]))))
        near = near[near != i]
        if near.size == 0:
            continue
        pts = z[i] + np.linspace(0.0, 1.0, 7)[None, 1:-1] * (z[near] - z[i])[:, None]
        Fm, mm = t.values(pts)
        flat = np.all(np.abs(Fm) / mm.real <= 1e-9, axis=1)
        keep[near[flat]] = False
    return z[keep]


def _merge_multiple(t: _Terms, z: ComplexArray) -> tuple[ComplexArray, np.ndarray]:
    """Refine multiple roots (Newton with multiplicity) and merge their copies."""
    z = _merge_noise(t, z)
    m = _multiplicity(t, z)
    if not np.any(m > 1):
        return z, m
    z = z.copy()
    for k in np.flatnonzero(m > 1):
        zk = complex(z[k])
        F, F1, _mag = t.values(np.array([zk]), 1)
        for _ in range(8):
            if F1[0] == 0:
                break
            step = complex(m[k] * F[0] / F1[0])
            if not abs(step) < 0.1:
                break
            Fn, F1n, _mag = t.values(np.array([zk - step]), 1)
            if not abs(Fn[0]) < abs(F[0]):
                break  # at the rounding level of F: keep the better point
            zk, F, F1 = zk - step, Fn, F1n
        z[k] = zk
    keep = np.ones(z.size, dtype=bool)
    for k in np.argsort(-m):
        if keep[k] and m[k] > 1:
            close = np.abs(z - z[k]) <= 1e-5 * max(1.0, abs(z[k]))
            close[k] = False
            keep &= ~close
    z = z[keep]
    return z, _multiplicity(t, z)


def _starts(t: _Terms, max_roots: int) -> ComplexArray:
    """Asymptotic zeros of each Newton-polygon edge with Im z >= 0."""
    chains = _chains(t)
    total = sum(max(kmax - kmin + 1, 0) for *_r, kmin, kmax in chains)
    if 2 * total > max_roots + 1:
        raise NumericalError(
            f"the pseudo-polynomial has about {2 * total} roots on the principal sheet "
            f"(its orders span {t.A:.6g}), above max_roots={max_roots}; pass a larger "
            "max_roots to locate them all"
        )
    out: list[ComplexArray] = []
    for x, th, d, kmin, kmax in chains:
        if kmax >= kmin:
            k = np.arange(kmin, kmax + 1, dtype=float)
            out.append(x + 1j * np.minimum((th + 2 * math.pi * k) / d, math.pi))
    return np.concatenate(out) if out else np.zeros(0, dtype=complex)


def _extra_starts(t: _Terms, n: int, rnd: int) -> ComplexArray:
    """Grid of starts around the Newton-polygon radii (round ``rnd`` shifts it)."""
    hx = _hull_x(t)
    xe, wid = hx[:, 0], hx[:, 1]
    off = np.array([-1.5, -0.5, 0.0, 0.5, 1.5]) * (1.0 + rnd)
    xs = [(xe[:, None] + wid[:, None] * off[None, :]).ravel()]
    if xe.size > 1:
        xs.append(0.5 * (xe[1:] + xe[:-1]))
    x = np.unique(np.concatenate(xs))
    ny = max(8, min(256, 2 * n + 4)) * (1 + rnd)
    ys = (np.arange(ny) + 0.5 + 0.37 * rnd) * math.pi / ny
    return (x[:, None] + 1j * np.minimum(ys, math.pi)[None, :]).ravel()


def _to_s(z: ComplexArray) -> ComplexArray:
    y = np.where(np.abs(np.abs(z.imag) - math.pi) <= _SNAP, math.pi, z.imag)
    s = np.exp(z.real) * np.exp(1j * y)
    on_cut = y == math.pi
    return np.where(on_cut, -np.exp(z.real) + 0j, s)


def sheet_roots(p: FPoly, *, max_roots: int = MAX_SHEET_ROOTS) -> ComplexArray:
    """Zeros of p(s) off s = 0 on the principal sheet -pi < arg s <= pi.

    Parameters
    ----------
    p : FPoly
        Non-zero delay-free pseudo-polynomial with real coefficients and
        any real orders (no common base order needed).
    max_roots : int, default 5000
        Largest number of roots located (about the span of the orders);
        above it a NumericalError names the bound.

    Returns
    -------
    numpy.ndarray of complex
        The roots with multiplicity, sorted by real then imaginary part;
        roots on the negative real axis (arg s = pi) are real. A factor
        s**a (the smallest order) is not included.

    Raises
    ------
    ValueError
        If ``p`` is zero or has delays, or ``max_roots`` < 1.
    focontrol.NumericalError
        If more than ``max_roots`` roots are expected, or the located
        roots do not match the argument-principle count.

    Notes
    -----
    Newton's method in z = ln s from the Newton-polygon asymptotics,
    certified by the argument-principle count of :func:`count_sheet_roots`
    (module docstring). The roots are accurate to about 1e-13 relative
    (simple roots; eps**(1/m) for a root of multiplicity m). Cost
    O(n_terms x n_roots x iterations) plus the count; a sixth-order loop
    with orders in steps of 0.01 (lambda-degree 600) takes milliseconds.

    References
    ----------
    Delves and Lyness, Math. Comp. 21 (1967) 543-560; Bellman and Cooke,
    Differential-Difference Equations (1963), Ch. 12; Stoer and Bulirsch,
    Introduction to Numerical Analysis (2002), §5.5; Book §2.3.2.1.
    """
    max_roots = check_int("max_roots", max_roots, ge=1)
    t = _Terms(p)
    if t.a.size == 1:
        return np.zeros(0, dtype=complex)
    starts = _starts(t, max_roots)
    c_in, c_ray, sliver = _count(t, math.pi)
    need = c_in + c_ray
    found = _merge(_accept(t, _newton(t, starts, np.zeros(0, dtype=complex))))
    for rnd in range(4):
        found = found[np.abs(found.imag) <= math.pi + sliver]
        found, mult = _merge_multiple(t, found)
        if int(np.sum(mult)) >= need:
            break
        known = found
        more = _newton(t, _extra_starts(t, need - int(np.sum(mult)), rnd), known)
        # polish without deflation: a copy of a known root that the deflation held
        # off converges onto it and is merged below
        more = _accept(t, _newton(t, more, np.zeros(0, dtype=complex), iters=12))
        found = _merge(np.concatenate([found, more]))
    found = found[np.abs(found.imag) <= math.pi + sliver]
    found, mult = _merge_multiple(t, found)
    upper = np.abs(found.imag - math.pi) < sliver
    lower = np.abs(found.imag + math.pi) < sliver
    inside = ~upper & ~lower
    n_in = int(np.sum(mult[inside]))
    n_ray = int(np.sum(mult[upper]))
    if n_in != c_in or n_ray != c_ray:
        raise NumericalError(
            f"the principal-sheet root finder located {n_in} + {n_ray} (cut) roots but the "
            f"argument principle counts {c_in} + {c_ray}; no certified result"
        )
    keep = inside | (upper & (found.imag <= math.pi)) | (lower & (found.imag > -math.pi))
    s = _to_s(np.repeat(found[keep], mult[keep]))
    s = np.where(np.abs(s.imag) <= 1e-14 * np.abs(s), s.real + 0j, s)
    return np.asarray(s[np.lexsort((s.imag, s.real))], dtype=complex)
