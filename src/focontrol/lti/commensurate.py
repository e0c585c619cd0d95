"""Commensurate-order tools: base order, lambda-polynomials, sheet mapping.

A model is commensurate when every order is an integer multiple of one base
order q (Book §2.3.1, eq. (2.50); §13.1.4, eqs. (13.27)-(13.29)). With
lambda = s**q it becomes a rational function of lambda, whose roots map back
to s = lambda**(1/q) on the principal Riemann sheet (Book §2.3.2.1).

MATLAB's ``isstable`` truncates ``fix(a/a0)`` and so turns 0.29 into 28
multiples of 0.01 (docs/errata.md E13.21); here every order is rationalized
with :class:`fractions.Fraction` and checked against a tolerance, so an order
is either represented exactly or the model is reported non-commensurate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_complex_array, check_int, check_real
from .fpoly import ORDER_TOL, FPoly

__all__ = [
    "MAX_LAMBDA_DEGREE",
    "CommensurateForm",
    "commensurate_base",
    "lambda_polynomial",
    "principal_sheet_roots",
]

#: Largest lambda-degree built by default; above it the dense polynomial and
#: its O(d^3) roots are refused and analysis uses non-commensurate methods.
MAX_LAMBDA_DEGREE = 2000

# |arg s| within this of pi counts as on the negative real axis
_BOUNDARY_TOL = 1e-9


@dataclass(frozen=True)
class CommensurateForm:
    """Result of :meth:`FOTF.commensurate_order`.

    Attributes
    ----------
    success : bool
        True if a base order was found and the degree is within the bound.
    q : float or None
        Base order; every order of the model is an integer multiple of q.
    num, den : numpy.ndarray or None
        Coefficients of the numerator and denominator polynomials in
        lambda = s**q, highest power first (``numpy.polyval`` convention),
        after removing the common factor s**shift.
    shift : float
        Order of the common monomial factor removed from num and den.
    delay : float
        Overall input-output delay; G(s) = num(l)/den(l) exp(-delay s).
    message : str
        Why the form could not be built, or ``"ok"``.
    """

    success: bool
    q: float | None
    num: FloatArray | None = field(repr=False)
    den: FloatArray | None = field(repr=False)
    shift: float
    delay: float
    message: str

    @property
    def num_degree(self) -> int:
        """Degree of the numerator lambda-polynomial (-1 if unavailable)."""
        return -1 if self.num is None else int(self.num.size - 1)

    @property
    def den_degree(self) -> int:
        """Degree of the denominator lambda-polynomial (-1 if unavailable)."""
        return -1 if self.den is None else int(self.den.size - 1)

    def __repr__(self) -> str:
        return (
            f"CommensurateForm(success={self.success}, q={self.q!r}, "
            f"num_degree={self.num_degree}, den_degree={self.den_degree}, "
            f"shift={self.shift!r}, delay={self.delay!r}, message={self.message!r})"
        )


def commensurate_base(
    orders: ArrayLike, tol: float = 1e-9, max_denominator: int = 1000
) -> tuple[float | None, str]:
    """Largest q such that every order is an integer multiple of q.

    Parameters
    ----------
    orders : array_like of float
        Real orders (any sign; zeros are ignored).
    tol : float, default 1e-9
        Relative tolerance of each rationalized ratio a_i / a_min.
    max_denominator : int, default 1000
        Largest denominator tried for each ratio.

    Returns
    -------
    q : float or None
        The base order (1.0 if all orders are 0), None if not commensurate.
    message : str
        ``"ok"`` or the reason for None.

    Raises
    ------
    ValueError
        If ``tol`` is not in (0, 0.1) or ``max_denominator`` < 1.

    Notes
    -----
    Each ratio r_i = |a_i| / a_ref (a_ref the smallest non-zero |a_i|) is
    rationalized as p_i/d_i (continued fractions); with L = lcm(d_i) and
    g = gcd(p_i L / d_i), q = a_ref g / L. This covers rational orders
    (q = 1/lcm of denominators, Book §2.3.2.3 eq. (2.67)) and irrational
    commensurate ones (q = pi/4). Cost O(n log max_denominator).

    References
    ----------
    Book §2.3.1 eq. (2.50), §2.3.2.3 eqs. (2.66)-(2.67); docs/errata.md
    E1.5, E1.23; docs/errata.md E13.21 (no truncation).
    """
    tol = check_real("tol", tol, gt=0.0, lt=0.1)
    max_denominator = check_int("max_denominator", max_denominator, ge=1)
    a = np.abs(np.asarray(orders, dtype=float).ravel())
    a = a[a > ORDER_TOL]
    if a.size == 0:
        return 1.0, "ok"
    a_ref = float(np.min(a))
    fracs: list[Fraction] = []
    for ai in np.unique(a):
        r = float(ai) / a_ref
        f = Fraction(r).limit_denominator(max_denominator)
        if abs(r - float(f)) > tol * max(1.0, r):
            return None, (
                f"orders are not commensurate: the ratio {float(ai)!r}/{a_ref!r} = {r!r} is "
                f"not a fraction with denominator <= {max_denominator} within tol={tol:g}"
            )
        fracs.append(f)
    lcm = 1
    for f in fracs:
        lcm = lcm * f.denominator // math.gcd(lcm, f.denominator)
    g = 0
    for f in fracs:
        g = math.gcd(g, f.numerator * (lcm // f.denominator))
    # prefer an exact rational base when a_ref itself is a small fraction
    fa = Fraction(a_ref).limit_denominator(max_denominator)
    q = float(fa * g / lcm) if abs(float(fa) - a_ref) <= ORDER_TOL else a_ref * g / lcm
    return q, "ok"


def lambda_polynomial(p: FPoly, q: float, shift: float = 0.0) -> FloatArray:
    """Dense coefficients of p(s) s**(-shift) as a polynomial in s**q.

    Parameters
    ----------
    p : FPoly
        Delay-free pseudo-polynomial whose orders minus ``shift`` are
        non-negative integer multiples of ``q``.
    q : float
        Base order, > 0.
    shift : float, default 0
        Order subtracted from every term first.

    Returns
    -------
    numpy.ndarray
        Coefficients, highest power of lambda first.

    Raises
    ------
    ValueError
        If ``p`` has delays, or an order is not a non-negative multiple of q.

    Notes
    -----
    Cost O(degree).

    References
    ----------
    Book §13.1.4, eq. (13.29); Book §2.3.1, eq. (2.55).
    """
    if p.has_delays():
        raise ValueError("p must be delay-free to have a lambda-polynomial")
    if p.is_zero():
        return np.zeros(1)
    k = (p.orders - shift) / q
    kr = np.round(k)
    if np.any(np.abs(k - kr) > 1e-6) or np.any(kr < 0):
        raise ValueError(f"orders {p.orders.tolist()} minus shift {shift} are not multiples of {q}")
    ki = kr.astype(np.int64)
    deg = int(np.max(ki))
    out = np.zeros(deg + 1)
    np.add.at(out, deg - ki, p.coeffs)
    return out


def principal_sheet_roots(
    lam_roots: ArrayLike, q: float, *, integer: bool | None = None
) -> ComplexArray:
    """Map lambda-roots to the s-roots on the principal Riemann sheet.

    Parameters
    ----------
    lam_roots : array_like of complex
        Roots of a polynomial in lambda = s**q.
    q : float
        Base order, > 0.
    integer : bool, optional
        Whether the underlying model has integer orders only (then the
        negative real s-axis belongs to the plane, not to a branch cut).
        Default: ``q`` is an integer.

    Returns
    -------
    numpy.ndarray of complex
        All s = |lambda|^(1/q) exp(j (arg lambda + 2 pi k)/q) with
        -pi < arg s <= pi, k integer. arg s = pi (within 1e-9) is the
        negative real axis, where the principal branch (docs/conventions.md) is
        still defined (s**1.5 + s**0.5 vanishes at s = -1); it is reported
        once as a real root. A root lambda = 0 gives s = 0 once per
        admissible branch.

    Raises
    ------
    ValueError
        If ``q`` is not > 0 or the roots are not finite.

    Notes
    -----
    For q < 1 each lambda gives at most one s (k = 0, kept iff
    |arg lambda| < q pi, Book §2.3.2.1); for q > 1 a lambda-root gives up to
    ceil(q) s-roots (e.g. s**2 + 1 with q = 2: lambda = -1 gives s = +-j).
    Cost O(n q).

    References
    ----------
    Book §2.3.2.1, eqs. (2.57)-(2.60) with docs/errata.md E1.3
    and E1.5 (lambda = s**(1/q) ... arg(-b)); Book §3.1.1 eq. (3.9).
    """
    q = check_real("q", q, gt=0.0)
    lr = as_complex_array("lam_roots", lam_roots, ndim=None).ravel() + 0j
    if integer is None:
        integer = abs(q - round(q)) <= ORDER_TOL
    btol = _BOUNDARY_TOL
    out: list[complex] = []
    for lam in lr:
        r = abs(lam)
        th = 0.0 if r == 0 else float(np.angle(lam))
        kmin = math.ceil((-q * math.pi - th) / (2 * math.pi)) - 1
        kmax = math.floor((q * math.pi - th) / (2 * math.pi)) + 1
        phis: list[float] = []
        has_pi = False  # the branches are 2 pi / q apart: only arg s = pi can repeat
        for k in range(kmin, kmax + 1):
            phi = (th + 2 * math.pi * k) / q
            if abs(phi - math.pi) <= btol or (integer and abs(phi + math.pi) <= btol):
                phi = math.pi  # on the negative real axis (arg s = pi, docs/conventions.md)
            elif abs(phi) >= math.pi - btol:
                continue
            if phi != math.pi or not has_pi:
                phis.append(phi)
                has_pi = has_pi or phi == math.pi
        if r == 0:
            out.extend(0j for _ in phis)
            continue
        mag = r ** (1.0 / q)
        for phi in phis:
            if phi == math.pi:
                out.append(complex(-mag, 0.0))
            else:
                out.append(complex(mag * math.cos(phi), mag * math.sin(phi)))
    return np.asarray(out, dtype=complex)
