"""Pseudo- and quasi-polynomials in s with real orders (Book §2.3.1, §13.2).

An :class:`FPoly` is the finite sum

    p(s) = sum_i c_i * s**a_i * exp(-tau_i * s)

with real coefficients ``c_i``, real orders ``a_i`` (any sign) and delays
``tau_i >= 0``. Without delays it is the pseudo-polynomial of Book eq. (2.52);
with delays it is a quasi-polynomial, which is what the characteristic
function of a loop with a dead time, 1 + G(s) exp(-L s), is.

Internal representation (shared with :mod:`focontrol.lti.fotf`)
---------------------------------------------------------------
Three read-only float64 arrays of equal length, ``coeffs``, ``orders`` and
``delays``, in canonical form:

* terms are sorted by delay ascending, then by order descending;
* terms whose orders and delays agree within ``ORDER_TOL`` (1e-10) are merged
  (orders and delays are first clustered in one dimension, so the merge does
  not depend on the order of the terms; MATLAB's ``polyuniq`` compares with
  ``==`` and fails on 0.1 + 0.2 vs 0.3, docs/errata.md E13.18);
* orders within 1e-12 (relative) of a fraction p/q with q <= 1000 are
  snapped to float(p/q), so 0.2 + 0.4 is stored as 0.6 and 1.0000000000000002
  as 1;
* exact zero coefficients are dropped, and so is a merged coefficient that is
  pure cancellation residue (|sum| <= 8 eps sum|c_i|);
* the zero polynomial has no terms.

Evaluation uses the principal branch s**a = exp(a Log s), -pi < arg s <= pi
(a signed zero imaginary part is read as +0), and exact integer powers for
integer orders. Every evaluation of a model at complex s in focontrol goes
through :meth:`FPoly.__call__`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from fractions import Fraction
from numbers import Real
from typing import Any, overload

import numpy as np

from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_complex_array, as_float_array

__all__ = ["ORDER_TOL", "FPoly"]

#: Absolute tolerance under which two orders (or two delays) are the same.
ORDER_TOL = 1e-10

_EPS = float(np.finfo(float).eps)
_SNAP_TOL = 1e-12
_EQ_ULPS = 16.0
_MAX_TERMS = 200_000


def _cluster(x: FloatArray, tol: float) -> FloatArray:
    """Replace values that agree within ``tol`` by one representative."""
    if x.size < 2:
        return x.copy()
    idx = np.argsort(x, kind="stable")
    xs = x[idx]
    new = np.empty(xs.size, dtype=bool)
    new[0] = True
    new[1:] = np.diff(xs) > tol
    grp = np.cumsum(new) - 1
    starts = np.flatnonzero(new)
    # representative: the value of largest magnitude precision-wise, i.e. the
    # first member (values agree to tol anyway)
    rep = xs[starts]
    out = np.empty_like(x)
    out[idx] = rep[grp]
    return out


def _snap_rationals(a: FloatArray) -> FloatArray:
    """Snap orders within 1e-12 of p/q (q <= 1000) to float(p/q).

    Sums of orders such as 0.2 + 0.4 = 0.6000000000000001 then print and
    compare as 0.6; integers are the case q = 1.
    """
    r = np.round(a)
    out = np.where(np.abs(a - r) <= _SNAP_TOL * np.maximum(1.0, np.abs(a)), r, a)
    rest = out != r
    if np.any(rest):
        uniq = np.unique(out[rest])
        snapped = uniq.copy()
        for i, x in enumerate(uniq):
            if abs(x) < 1e6:
                f = float(Fraction(float(x)).limit_denominator(1000))
                if abs(f - x) <= _SNAP_TOL * max(1.0, abs(x)):
                    snapped[i] = f
        out = out.copy()
        out[rest] = snapped[np.searchsorted(uniq, out[rest])]
    return out


def _canonical(
    c: FloatArray, a: FloatArray, d: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Merge, sort and prune terms (see the module docstring)."""
    keep = c != 0.0
    c, a, d = c[keep], a[keep], d[keep]
    if c.size == 0:
        z = np.zeros(0)
        return z, z.copy(), z.copy()
    a = _snap_rationals(_cluster(a, ORDER_TOL))
    d = _cluster(d, ORDER_TOL)
    d = np.where(np.abs(d) <= ORDER_TOL, 0.0, d)
    order = np.lexsort((-a, d))
    c, a, d = c[order], a[order], d[order]
    new = np.empty(c.size, dtype=bool)
    new[0] = True
    new[1:] = (np.diff(a) != 0.0) | (np.diff(d) != 0.0)
    starts = np.flatnonzero(new)
    cs = np.add.reduceat(c, starts)
    cabs = np.add.reduceat(np.abs(c), starts)
    counts = np.diff(np.append(starts, c.size))
    residue = (counts > 1) & (np.abs(cs) <= 8.0 * _EPS * cabs)
    cs = np.where(residue, 0.0, cs)
    a, d = a[starts], d[starts]
    keep = cs != 0.0
    return cs[keep], a[keep], d[keep]


def _is_real_scalar(x: object) -> bool:
    """True for int, float and numpy real scalars (bool excluded)."""
    if isinstance(x, bool):
        return False
    return isinstance(x, (Real, np.floating, np.integer))


def _vector(name: str, x: Any) -> FloatArray:
    """Validate a real, finite, 0-D or 1-D argument and return it as 1-D."""
    try:
        arr = np.asarray(x)
    except ValueError as exc:
        raise ValueError(f"{name} must be a 1-D sequence of real numbers ({exc})") from None
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.dtype.kind == "f" and np.any(np.isnan(arr)):
        raise ValueError(f"{name} must not contain NaN, got {arr.tolist()}")
    if arr.dtype.kind == "f" and np.any(np.isinf(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return as_float_array(name, arr, ndim=1)


def _fmt_num(x: float) -> str:
    """Shortest round-tripping text of a float, integers without '.0'."""
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def _spow(s: ComplexArray, a: float) -> ComplexArray:
    """Principal-branch power s**a for a complex array, exact at s = 0."""
    if a == 0.0:
        return np.ones_like(s)
    zero = s == 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        out = np.power(s, int(a)) if a == round(a) and abs(a) <= 64 else np.exp(a * np.log(s))
    if np.any(zero):
        out = np.where(zero, 0.0 if a > 0 else complex(np.inf, 0.0), out)
    return np.asarray(out, dtype=complex)


def _term_text(c: float, a: float, first: bool, *, latex: bool = False) -> str:
    sign = "-" if c < 0 else "+"
    mag = abs(c)
    if a == 0.0:
        body = _fmt_num(mag)
    else:
        if latex:
            sp = "s" if a == 1.0 else f"s^{{{_fmt_num(a)}}}"
        else:
            sp = "s" if a == 1.0 else f"s^{_fmt_num(a)}"
        body = sp if mag == 1.0 else (f"{_fmt_num(mag)} {sp}" if latex else f"{_fmt_num(mag)}{sp}")
    if first:
        return ("-" + body) if sign == "-" else body
    return f" {sign} {body}"


def _group_text(c: FloatArray, a: FloatArray, *, latex: bool = False) -> str:
    return "".join(
        _term_text(float(ci), float(ai), i == 0, latex=latex)
        for i, (ci, ai) in enumerate(zip(c, a, strict=True))
    )


def _delay_text(tau: float, *, latex: bool = False) -> str:
    if latex:
        return f"e^{{-{_fmt_num(tau)} s}}"
    return f"exp(-{_fmt_num(tau)}s)"


class FPoly:
    """Pseudo-polynomial sum c_i s^a_i, optionally with term delays.

    Parameters
    ----------
    coeffs : array_like of float
        Real, finite coefficients c_i.
    orders : array_like of float
        Real, finite orders a_i (any sign), same length as ``coeffs``.
    delays : array_like of float, optional
        Delays tau_i >= 0 of the factors exp(-tau_i s); default all 0.

    Returns
    -------
    FPoly
        The canonical (merged, sorted, pruned) polynomial; immutable.

    Raises
    ------
    ValueError
        If an argument is not 1-D, the lengths differ, a value is NaN or
        infinite, or a delay is negative.
    TypeError
        If an argument is not numeric or is complex.

    Notes
    -----
    Terms with equal order and delay (within ``ORDER_TOL`` = 1e-10) are
    merged, terms are sorted by delay ascending and order descending, and
    zero terms are dropped. Construction costs O(n log n) for n terms;
    evaluation O(n) per point. Arithmetic ``+ - *``, unary minus, integer
    ``**`` and scalars are supported; ``p == q`` compares the canonical term
    lists: identical orders and delays, coefficients equal to 16 ulp (use
    :meth:`isclose` for a looser tolerance).

    References
    ----------
    Book §2.3.1, eq. (2.52) (pseudo-polynomials); Book §13.2, eq. (13.43);
    docs/errata.md E13.18 (merge with a tolerance, not ``==``).

    Examples
    --------
    >>> FPoly([0.8, 0.5, 1.0], [2.2, 0.9, 0.0])
    0.8s^2.2 + 0.5s^0.9 + 1
    """

    __slots__ = ("_a", "_c", "_d")

    #: numpy defers binary operators to FPoly (``np.float64(2) * p`` works).
    __array_ufunc__ = None

    _c: FloatArray
    _a: FloatArray
    _d: FloatArray

    def __init__(
        self,
        coeffs: ArrayLike | float = (),
        orders: ArrayLike | float = (),
        delays: ArrayLike | float | None = None,
    ) -> None:
        c = _vector("coeffs", coeffs)
        a = _vector("orders", orders)
        if c.size != a.size:
            raise ValueError(
                f"coeffs and orders must have the same length, got {c.size} and {a.size}"
            )
        if delays is None:
            d = np.zeros(c.size)
        else:
            d = _vector("delays", delays)
            if d.size != c.size:
                raise ValueError(
                    f"delays must have the same length as coeffs ({c.size}), got {d.size}"
                )
            if np.any(d < 0):
                bad = float(d[d < 0][0])
                raise ValueError(f"delays must be >= 0, got {bad:g}")
        self._set(*_canonical(c, a, d))

    def _set(self, c: FloatArray, a: FloatArray, d: FloatArray) -> None:
        for arr in (c, a, d):
            arr.setflags(write=False)
        object.__setattr__(self, "_c", c)
        object.__setattr__(self, "_a", a)
        object.__setattr__(self, "_d", d)

    @classmethod
    def _raw(cls, c: FloatArray, a: FloatArray, d: FloatArray) -> FPoly:
        """Build from trusted arrays (canonicalized, no validation)."""
        if not (np.all(np.isfinite(c))):
            raise ValueError("coeffs must contain only finite values (overflow in arithmetic)")
        obj = cls.__new__(cls)
        obj._set(*_canonical(np.asarray(c, float), np.asarray(a, float), np.asarray(d, float)))
        return obj

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("FPoly is immutable")

    # ------------------------------------------------------------------ access
    @property
    def coeffs(self) -> FloatArray:
        """Coefficients c_i in canonical order (read-only array)."""
        return self._c

    @property
    def orders(self) -> FloatArray:
        """Orders a_i in canonical order (read-only array)."""
        return self._a

    @property
    def delays(self) -> FloatArray:
        """Delays tau_i in canonical order (read-only array)."""
        return self._d

    @property
    def nterms(self) -> int:
        """Number of terms."""
        return int(self._c.size)

    def __len__(self) -> int:
        return int(self._c.size)

    def terms(self) -> Iterator[tuple[float, float, float]]:
        """Iterate over the ``(coeff, order, delay)`` triples.

        Returns
        -------
        iterator of tuple of float
            The terms in canonical order.
        """
        for c, a, d in zip(self._c, self._a, self._d, strict=True):
            yield float(c), float(a), float(d)

    def is_zero(self) -> bool:
        """Return True for the zero polynomial (no terms)."""
        return self._c.size == 0

    def has_delays(self) -> bool:
        """Return True if some term carries a delay factor."""
        return bool(np.any(self._d > 0))

    def is_constant(self) -> bool:
        """Return True if the polynomial is a constant (possibly zero)."""
        return self._c.size == 0 or (self._c.size == 1 and self._a[0] == 0.0 and self._d[0] == 0.0)

    def is_monomial(self) -> bool:
        """Return True if the polynomial is a single delay-free term c s^a."""
        return self._c.size == 1 and self._d[0] == 0.0

    def is_integer_order(self) -> bool:
        """Return True if every order is an integer."""
        return bool(np.all(self._a == np.round(self._a)))

    @property
    def degree(self) -> float:
        """Largest order (``-inf`` for the zero polynomial)."""
        return float(np.max(self._a)) if self._a.size else -math.inf

    @property
    def min_order(self) -> float:
        """Smallest order (``inf`` for the zero polynomial)."""
        return float(np.min(self._a)) if self._a.size else math.inf

    @property
    def min_delay(self) -> float:
        """Smallest delay (0 for the zero polynomial)."""
        return float(np.min(self._d)) if self._d.size else 0.0

    # -------------------------------------------------------------- evaluation
    @overload
    def __call__(self, s: complex) -> complex: ...  # type: ignore[overload-overlap]
    @overload
    def __call__(self, s: ArrayLike) -> ComplexArray: ...

    def __call__(self, s: ArrayLike | complex) -> ComplexArray | complex:
        """Evaluate at complex points s (principal branch).

        Parameters
        ----------
        s : complex or array_like of complex
            Finite evaluation points, any shape.

        Returns
        -------
        complex or numpy.ndarray of complex
            p(s), a complex scalar for scalar input.

        Raises
        ------
        ValueError
            If ``s`` contains NaN or infinite values.
        TypeError
            If ``s`` is not numeric.

        Notes
        -----
        s**a = exp(a Log s) with -pi < arg s <= pi; integer orders use exact
        integer powers. Cost O(n_terms) array operations.

        References
        ----------
        docs/conventions.md (branch of s^a); Book §2.3.3.2.
        """
        scalar = np.ndim(s) == 0
        z = as_complex_array("s", s, ndim=None) + 0j  # -0.0 imaginary -> +0.0
        out = self._eval(z)
        if scalar:
            return complex(out.reshape(()))
        return out

    def _eval(self, z: ComplexArray) -> ComplexArray:
        out = np.zeros(z.shape, dtype=complex)
        if self._c.size == 0:
            return out
        zero = z == 0
        if np.any(zero):
            out = self._eval(np.where(zero, 1.0 + 0j, z))
            out[zero] = self._at_zero()
            return out
        powers: dict[float, ComplexArray] = {}
        delays: dict[float, ComplexArray] = {}
        with np.errstate(over="ignore", invalid="ignore"):
            for c, a, d in zip(self._c, self._a, self._d, strict=True):
                p = powers.get(a)
                if p is None:
                    p = _spow(z, float(a))
                    powers[float(a)] = p
                if d != 0.0:
                    e = delays.get(d)
                    if e is None:
                        e = np.exp(-float(d) * z)
                        delays[float(d)] = e
                    out += c * (p * e)
                else:
                    out += c * p
        return out

    def _at_zero(self) -> complex:
        """Value at s = 0: the constant terms, or +-inf from the lowest order."""
        a0 = float(np.min(self._a))
        if a0 < 0:
            c = float(np.sum(self._c[self._a == a0]))
            return complex(math.copysign(math.inf, c), 0.0)
        return complex(float(np.sum(self._c[self._a == 0.0])), 0.0)

    # -------------------------------------------------------------- arithmetic
    @staticmethod
    def _coerce(other: object) -> FPoly | None:
        if isinstance(other, FPoly):
            return other
        if _is_real_scalar(other):
            v = float(other)  # type: ignore[arg-type]
            if not math.isfinite(v):
                raise ValueError(f"scalar operand must be finite, got {v}")
            return FPoly._raw(np.array([v]), np.zeros(1), np.zeros(1))
        return None

    def __add__(self, other: object) -> FPoly:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return FPoly._raw(
            np.concatenate([self._c, o._c]),
            np.concatenate([self._a, o._a]),
            np.concatenate([self._d, o._d]),
        )

    __radd__ = __add__

    def __neg__(self) -> FPoly:
        return FPoly._raw(-self._c, self._a.copy(), self._d.copy())

    def __pos__(self) -> FPoly:
        return self

    def __sub__(self, other: object) -> FPoly:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return self + (-o)

    def __rsub__(self, other: object) -> FPoly:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return o + (-self)

    def __mul__(self, other: object) -> FPoly:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        n = self._c.size * o._c.size
        if n > _MAX_TERMS:
            raise ValueError(f"product would have {n} terms before merging (limit {_MAX_TERMS})")
        with np.errstate(over="ignore", invalid="ignore"):
            c = np.multiply.outer(self._c, o._c).ravel()
        return FPoly._raw(
            c,
            np.add.outer(self._a, o._a).ravel(),
            np.add.outer(self._d, o._d).ravel(),
        )

    __rmul__ = __mul__

    def __pow__(self, n: int) -> FPoly:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            if isinstance(n, (float, np.floating)) and float(n).is_integer():
                n = int(n)
            else:
                return NotImplemented
        n = int(n)
        if n < 0:
            raise ValueError(f"FPoly power must be a non-negative integer, got {n}")
        result = FPoly._raw(np.ones(1), np.zeros(1), np.zeros(1))
        base = self
        while n:
            if n & 1:
                result = result * base
            n >>= 1
            if n:
                base = base * base
        return result

    def shift(self, order: float = 0.0, delay: float = 0.0) -> FPoly:
        """Multiply by s**order * exp(-delay s).

        Parameters
        ----------
        order : float, default 0
            Order added to every term.
        delay : float, default 0
            Delay added to every term; the result must keep delays >= 0.

        Returns
        -------
        FPoly
            The shifted polynomial.

        Raises
        ------
        ValueError
            If a resulting delay would be negative.

        References
        ----------
        Book §13.2 (``simple``: removal of common powers of s).
        """
        d = self._d + delay
        if d.size and np.min(d) < -ORDER_TOL:
            raise ValueError(f"delay shift {delay:g} would make a delay negative")
        return FPoly._raw(self._c.copy(), self._a + order, np.maximum(d, 0.0))

    def derivative(self) -> FPoly:
        """Derivative d/ds of the quasi-polynomial.

        Returns
        -------
        FPoly
            sum c_i (a_i s^(a_i - 1) - tau_i s^a_i) exp(-tau_i s).

        Notes
        -----
        Exact term by term; O(n log n).

        References
        ----------
        Book §2.3.2 (Newton refinement of structural roots).
        """
        return FPoly._raw(
            np.concatenate([self._c * self._a, -self._c * self._d]),
            np.concatenate([self._a - 1.0, self._a]),
            np.concatenate([self._d, self._d]),
        )

    def scale(self, k: float) -> FPoly:
        """Multiply every coefficient by the scalar ``k``.

        Parameters
        ----------
        k : float
            Finite factor.

        Returns
        -------
        FPoly
            The scaled polynomial.

        References
        ----------
        Book §13.2.
        """
        return FPoly._raw(self._c * float(k), self._a.copy(), self._d.copy())

    # -------------------------------------------------------------- comparison
    def __eq__(self, other: object) -> bool:
        """Structural equality: same orders and delays, coefficients to 16 ulp.

        The coefficient tolerance (16 eps relative, term by term) absorbs the
        rounding of equivalent computation paths, e.g. ``c/k`` against
        ``c*(1/k)``; use :meth:`isclose` for a looser comparison.
        """
        o = self._coerce(other) if not isinstance(other, FPoly) else other
        if o is None:
            return NotImplemented
        return (
            self._c.size == o._c.size
            and bool(np.array_equal(self._a, o._a))
            and bool(np.array_equal(self._d, o._d))
            and bool(np.all(np.abs(self._c - o._c) <= _EQ_ULPS * _EPS * np.abs(self._c)))
        )

    def __hash__(self) -> int:
        # coefficients are compared with a tolerance, so they are not hashed
        return hash((self._a.tobytes(), self._d.tobytes()))

    def isclose(self, other: FPoly | float, rtol: float = 1e-9, atol: float = 0.0) -> bool:
        """Compare term by term with a tolerance on the coefficients.

        Parameters
        ----------
        other : FPoly or float
            Polynomial to compare with.
        rtol, atol : float
            Relative (to the largest coefficient) and absolute tolerances.

        Returns
        -------
        bool
            True if both have the same orders and delays (within
            ``ORDER_TOL``) and coefficients within the tolerance.

        References
        ----------
        Book §13.2.
        """
        o = self._coerce(other)
        if o is None:
            raise TypeError(f"other must be an FPoly or a real number, got {type(other).__name__}")
        scale = max(
            float(np.max(np.abs(self._c))) if self._c.size else 0.0,
            float(np.max(np.abs(o._c))) if o._c.size else 0.0,
        )
        tol = atol + rtol * scale
        diff = self - o
        return bool(np.all(np.abs(diff._c) <= tol))

    # ----------------------------------------------------------------- display
    def _groups(self) -> Iterable[tuple[float, FloatArray, FloatArray]]:
        if self._c.size == 0:
            return []
        starts = np.flatnonzero(np.r_[True, np.diff(self._d) != 0])
        ends = np.r_[starts[1:], self._c.size]
        return [
            (float(self._d[i]), self._c[i:j], self._a[i:j])
            for i, j in zip(starts, ends, strict=True)
        ]

    def _text(self, *, latex: bool = False) -> str:
        if self._c.size == 0:
            return "0"
        parts: list[str] = []
        for tau, c, a in self._groups():
            if tau == 0.0:
                parts.append(_group_text(c, a, latex=latex))
                continue
            inner = _group_text(c, a, latex=latex)
            mul = " " if latex else "*"
            if c.size == 1 and a[0] == 0.0 and abs(c[0]) == 1.0:
                body = _delay_text(tau, latex=latex)
                neg = c[0] < 0
            elif c.size == 1:
                body = _group_text(np.abs(c), a, latex=latex) + mul + _delay_text(tau, latex=latex)
                neg = c[0] < 0
            else:
                lp, rp = (r"\left(", r"\right)") if latex else ("(", ")")
                body = f"{lp}{inner}{rp}{mul}{_delay_text(tau, latex=latex)}"
                neg = False
            if not parts:
                parts.append(("-" if neg else "") + body)
            else:
                parts.append((" - " if neg else " + ") + body)
        return "".join(parts)

    def __repr__(self) -> str:
        return self._text()

    __str__ = __repr__

    def _repr_latex_(self) -> str:
        return "$" + self._text(latex=True) + "$"

    # ----------------------------------------------------------- serialization
    def to_dict(self) -> dict[str, list[float]]:
        """Return ``{"coeffs": [...], "orders": [...], "delays": [...]}``.

        Returns
        -------
        dict
            JSON-compatible lists of floats.

        References
        ----------
        Book §13.2 (the four vectors plus delay describe a model uniquely).
        """
        return {
            "coeffs": [float(x) for x in self._c],
            "orders": [float(x) for x in self._a],
            "delays": [float(x) for x in self._d],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FPoly:
        """Rebuild a polynomial written by :meth:`to_dict`.

        Parameters
        ----------
        data : dict
            Mapping with keys ``coeffs``, ``orders`` and optionally ``delays``.

        Returns
        -------
        FPoly
            The polynomial.

        Raises
        ------
        ValueError
            If a key is missing or a value is invalid.
        TypeError
            If ``data`` is not a mapping.

        References
        ----------
        Book §13.2.
        """
        if not isinstance(data, dict):
            raise TypeError(f"data must be a dict, got {type(data).__name__}")
        for key in ("coeffs", "orders"):
            if key not in data:
                raise ValueError(f"data must have the key {key!r}; got keys {sorted(data)}")
        return cls(data["coeffs"], data["orders"], data.get("delays"))
