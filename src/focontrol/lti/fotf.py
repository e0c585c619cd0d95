"""Fractional-order transfer functions (Book §2.3, §13.2).

:class:`FOTF` is the SISO model G(s) = b(s)/a(s) exp(-delay s) of Book
eqs. (13.43)-(13.44), with b and a :class:`~focontrol.lti.fpoly.FPoly`
pseudo-polynomials whose terms may carry their own delays, so that loops
with dead time are exact: feedback(G exp(-Ls)) = G e^{-Ls}/(1 + G e^{-Ls}).

Internal representation
-----------------------
``G.num`` and ``G.den`` are canonical FPoly objects (terms
``(coeff, order, delay)``; see :mod:`focontrol.lti.fpoly`), ``G.delay`` a
float >= 0. After construction the delays are normalized: the smallest term
delay of ``num`` is 0 (it was moved into ``delay``), and the smallest term
delay of ``den`` is 0 unless the model is non-causal (a positive power of
exp(s), e.g. after dividing by a delayed model), in which case ``delay`` is 0
and ``den`` keeps the excess delay. The orders are kept as given by the
constructor; every operator returns a simplified model (:meth:`FOTF.simplify`:
the common factor s**min_order removed from num and den, proportional num and
den cancelled). So

    G(s) = num(s) / den(s) * exp(-delay * s),

evaluated with the principal branch by :meth:`FOTF.__call__`.

Differences from MATLAB's FOTF toolbox (docs/errata.md E13), deliberately:
``feedback`` uses N1 D2 / (D1 D2 + N1 N2) with the orders of D2 (item 14)
and is exact with delays; ``+`` accepts different delays; ``inv``/``/`` keep
an exact exp(+T s) factor rather than a negative delay (items 15, 17);
``**`` with a real exponent checks that the base is a monomial and keeps its
coefficient (item 16); equal orders merge with a tolerance (item 18); the
string display has a real fraction bar (item 13).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, ClassVar, overload

import numpy as np

from .._errors import NumericalError
from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_float_array, check_int, check_option, check_real
from .commensurate import (
    MAX_LAMBDA_DEGREE,
    CommensurateForm,
    commensurate_base,
    lambda_polynomial,
    principal_sheet_roots,
)
from .fpoly import ORDER_TOL, FPoly, _is_real_scalar, _vector
from .sheet_roots import COMPANION_DEGREE, MAX_SHEET_ROOTS, sheet_roots

if TYPE_CHECKING:
    from .foss import FOSS

__all__ = ["FOTF", "fotf"]

_ONE = FPoly._raw(np.ones(1), np.zeros(1), np.zeros(1))
_PROP_RTOL = 1e-12
_EPS_F = float(np.finfo(float).eps)
_ROOT_METHODS = ("auto", "companion", "principal-sheet")


def _is_scalar(x: object) -> bool:
    return _is_real_scalar(x)


def _const(v: float) -> FPoly:
    if not math.isfinite(v):
        raise ValueError(f"scalar operand must be finite, got {v}")
    return FPoly._raw(np.array([v]), np.zeros(1), np.zeros(1))


def _ratio(p: FPoly, q: FPoly) -> tuple[float, float] | None:
    """Return (k, m) with p = k s**m q exactly (to 1e-12), else None."""
    if p.nterms != q.nterms or p.nterms == 0:
        return None
    if not np.array_equal(p.delays, q.delays):
        return None
    m = p.orders - q.orders
    if np.any(np.abs(m - m[0]) > ORDER_TOL):
        return None
    k = p.coeffs / q.coeffs
    if np.any(np.abs(k - k[0]) > _PROP_RTOL * abs(k[0])):
        return None
    return float(k[0]), float(m[0])


def _asymptote_at_zero(p: FPoly, nexp: int = 24) -> tuple[float, float]:
    """Leading behaviour c s**a of p(s) as s -> 0 (delays expanded)."""
    cs: list[FloatArray] = []
    os_: list[FloatArray] = []
    for c, a, d in p.terms():
        if d == 0.0:
            cs.append(np.array([c]))
            os_.append(np.array([a]))
        else:
            k = np.arange(nexp)
            coef = np.asarray(c * np.cumprod(np.r_[1.0, -d / k[1:]]), dtype=float)
            cs.append(coef)
            os_.append(a + k.astype(float))
    low = FPoly._raw(np.concatenate(cs), np.concatenate(os_), np.zeros(sum(x.size for x in cs)))
    if low.is_zero():  # pragma: no cover - cannot vanish identically
        raise NumericalError("polynomial vanishes identically near s = 0")
    return float(low.coeffs[-1]), float(low.orders[-1])


class FOTF:
    """SISO fractional-order transfer function b(s)/a(s) e^{-delay s}.

    Parameters
    ----------
    num : array_like of float, float or FPoly
        Numerator coefficients b_i (or an FPoly, then ``num_orders`` is None).
    num_orders : array_like of float, optional
        Orders of the numerator terms. None: the orders of an FPoly ``num``,
        or integer powers in descending order (python-control's convention:
        ``FOTF([1, 2], None, [1, 3, 2])`` is (s + 2)/(s^2 + 3s + 2)).
    den : array_like of float, float or FPoly, optional
        Denominator coefficients a_i (default 1).
    den_orders : array_like of float, optional
        Orders of the denominator terms, as for ``num_orders``.
    delay : float, default 0
        Input-output delay tau >= 0 of the factor exp(-tau s).

    Returns
    -------
    FOTF
        The model (immutable).

    Raises
    ------
    ValueError
        If the denominator is zero, a coefficient or order is NaN or
        infinite, the lengths of coefficients and orders differ, or the
        delay is negative or not finite.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    Operators ``+ - * /``, unary minus and ``**`` (integer powers; any real
    power of a monomial such as ``s**0.5``) work between models and real
    scalars and return simplified models. ``G == H`` is structural equality
    of the simplified forms (:meth:`simplify`): the same orders and delays
    and coefficients equal to 16 ulp, so rounding differences between
    equivalent computations do not matter but a common scale does
    (2/(2s+2) != 1/(s+1)); :meth:`isclose` compares with a tolerance and up
    to a common scale.
    Construction costs O(n log n) in the number of terms.

    References
    ----------
    Book §13.2, eqs. (13.43)-(13.47); Book §2.3.1, eq. (2.52); errata
    docs/errata.md E13.13-18.

    Examples
    --------
    >>> G = FOTF([1, 1], [0.5, 0], [0.8, 0.5, 1], [2.2, 0.9, 0])
    >>> G
    (s^0.5 + 1)/(0.8s^2.2 + 0.5s^0.9 + 1)
    """

    __slots__ = ("_delay", "_den", "_num")

    #: numpy defers binary operators to FOTF (``np.float64(2) * G`` works).
    __array_ufunc__ = None

    s: ClassVar[FOTF]

    _num: FPoly
    _den: FPoly
    _delay: float

    def __init__(
        self,
        num: ArrayLike | float | FPoly,
        num_orders: ArrayLike | None = None,
        den: ArrayLike | float | FPoly | None = None,
        den_orders: ArrayLike | None = None,
        delay: float = 0.0,
    ) -> None:
        n = self._poly_arg("num", num, num_orders)
        d = _ONE if den is None and den_orders is None else self._poly_arg("den", den, den_orders)
        tau = check_real("delay", delay, ge=0.0)
        if d.is_zero():
            raise ValueError(f"den must not be zero, got den={den!r}")
        self._init(*self._normalize(n, d, tau))

    @staticmethod
    def _poly_arg(name: str, p: Any, orders: Any) -> FPoly:
        if isinstance(p, FPoly):
            if orders is not None:
                raise ValueError(f"{name}_orders must be None when {name} is an FPoly")
            return p
        if p is None:
            raise TypeError(f"{name} must be coefficients or an FPoly, got None")
        c = _vector(name, p)
        if orders is None:
            o = np.arange(c.size - 1, -1, -1, dtype=float)
        else:
            o = _vector(f"{name}_orders", orders)
            if o.size != c.size:
                raise ValueError(
                    f"{name} and {name}_orders must have the same length, got {c.size} and {o.size}"
                )
        return FPoly(c, o)

    def _init(self, num: FPoly, den: FPoly, delay: float) -> None:
        object.__setattr__(self, "_num", num)
        object.__setattr__(self, "_den", den)
        object.__setattr__(self, "_delay", delay)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("FOTF is immutable")

    @staticmethod
    def _normalize(num: FPoly, den: FPoly, delay: float) -> tuple[FPoly, FPoly, float]:
        """Move common term delays into the overall delay (see module doc)."""
        if num.is_zero():
            return num, den.shift(delay=-den.min_delay), 0.0
        dn, dd = num.min_delay, den.min_delay
        if dn:
            num = num.shift(delay=-dn)
        if dd:
            den = den.shift(delay=-dd)
        total = delay + dn - dd
        if abs(total) <= ORDER_TOL:
            total = 0.0
        if total < 0:
            den = den.shift(delay=-total)
            total = 0.0
        return num, den, total

    @classmethod
    def _make(cls, num: FPoly, den: FPoly, delay: float = 0.0, simplify: bool = True) -> FOTF:
        if den.is_zero():
            raise ZeroDivisionError("the denominator of the result is zero")
        if not math.isfinite(delay):
            raise ValueError(f"delay must be finite, got {delay}")
        obj = cls.__new__(cls)
        obj._init(*cls._normalize(num, den, delay))
        return obj._simplified() if simplify else obj

    # ------------------------------------------------------------------ access
    @property
    def num(self) -> FPoly:
        """Numerator pseudo-polynomial b(s)."""
        return self._num

    @property
    def den(self) -> FPoly:
        """Denominator pseudo-polynomial a(s)."""
        return self._den

    @property
    def delay(self) -> float:
        """Input-output delay tau (the factor exp(-tau s))."""
        return self._delay

    @property
    def ioDelay(self) -> float:
        """Alias of :attr:`delay` (MATLAB's ``ioDelay``)."""
        return self._delay

    @property
    def ninputs(self) -> int:
        """Number of inputs (1)."""
        return 1

    @property
    def noutputs(self) -> int:
        """Number of outputs (1)."""
        return 1

    def has_loop_delay(self) -> bool:
        """Return True if num or den has terms with their own delay.

        Such a model is not rational in any s**q; analysis uses methods that
        need no commensurate order for it.
        """
        return self._num.has_delays() or self._den.has_delays()

    def is_integer_order(self) -> bool:
        """Return True if every order of num and den is an integer."""
        return self._num.is_integer_order() and self._den.is_integer_order()

    def is_causal(self) -> bool:
        """Return False if the model contains a factor exp(+T s), T > 0."""
        return not (self._den.has_delays() and self._den.min_delay > 0)

    def relative_order(self) -> float:
        """Order of den minus order of num (inf for the zero model).

        Returns
        -------
        float
            Positive for strictly proper models, 0 for biproper ones.
        """
        if self._num.is_zero():
            return math.inf
        return self._den.degree - self._num.degree

    def is_proper(self) -> bool:
        """Return True if the relative order is >= 0."""
        return self.relative_order() >= -ORDER_TOL

    def is_strictly_proper(self) -> bool:
        """Return True if the relative order is > 0."""
        return self.relative_order() > ORDER_TOL

    def is_zero(self) -> bool:
        """Return True for the zero model."""
        return self._num.is_zero()

    # -------------------------------------------------------------- simplify
    def _simplified(self) -> FOTF:
        num, den, tau = self._num, self._den, self._delay
        if num.is_zero():
            obj = FOTF.__new__(FOTF)
            obj._init(num, _ONE, 0.0)
            return obj
        r = _ratio(num, den) if num.nterms > 1 else None
        if r is not None:
            k, m = r
            num, den = FPoly._raw(np.array([k]), np.array([m]), np.zeros(1)), _ONE
        shift = min(num.min_order, den.min_order)
        if shift != 0.0:
            num, den = num.shift(-shift), den.shift(-shift)
        if den.is_monomial() and den.coeffs[0] != 1.0:
            k = float(den.coeffs[0])
            num = num.scale(1.0 / k)
            den = FPoly._raw(np.ones(1), den.orders.copy(), np.zeros(1))
        obj = FOTF.__new__(FOTF)
        obj._init(num, den, tau)
        return obj

    def simplify(self) -> FOTF:
        """Merge equal orders and cancel common factors.

        Returns
        -------
        FOTF
            The same transfer function with the common monomial factor
            s**min(order) removed from num and den, num/den replaced by a
            monomial when they are proportional up to a power of s, and a
            monomial denominator c s**a replaced by s**a (num divided by c).

        Notes
        -----
        Equal orders are merged with the tolerance ``ORDER_TOL`` at every
        construction (MATLAB's ``polyuniq`` uses ``==``, docs/errata.md
        E13.18). Common non-monomial factors are cancelled only when num
        and den are proportional; no polynomial GCD is attempted. Cost
        O(n log n).

        References
        ----------
        Book §13.2 (``simple``); docs/errata.md E13.18.
        """
        return self._simplified()

    # -------------------------------------------------------------- coercion
    @staticmethod
    def _coerce(other: object) -> FOTF | None:
        if isinstance(other, FOTF):
            return other
        if _is_scalar(other):
            return FOTF._make(_const(float(other)), _ONE, 0.0, simplify=False)  # type: ignore[arg-type]
        if isinstance(other, FPoly):
            return FOTF._make(other, _ONE, 0.0, simplify=False)
        mod = type(other).__module__
        if mod.startswith("control") and type(other).__name__ == "TransferFunction":
            return FOTF.from_control(other)
        return None

    # -------------------------------------------------------------- arithmetic
    def __neg__(self) -> FOTF:
        return FOTF._make(-self._num, self._den, self._delay)

    def __pos__(self) -> FOTF:
        return self

    def __add__(self, other: object) -> FOTF:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return _add(self, o)

    def __radd__(self, other: object) -> FOTF:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return _add(o, self)

    def __sub__(self, other: object) -> FOTF:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return _add(self, -o)

    def __rsub__(self, other: object) -> FOTF:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return _add(o, -self)

    def __mul__(self, other: object) -> FOTF:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return _mul(self, o)

    def __rmul__(self, other: object) -> FOTF:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return _mul(o, self)

    def __truediv__(self, other: object) -> FOTF:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return _mul(self, o.inv())

    def __rtruediv__(self, other: object) -> FOTF:
        o = self._coerce(other)
        if o is None:
            return NotImplemented
        return _mul(o, self.inv())

    def inv(self) -> FOTF:
        """Return 1/G.

        Returns
        -------
        FOTF
            den/num exp(+delay s); a delay becomes an exact exp(+T s) factor
            kept in the denominator terms (non-causal), not a negative delay.

        Raises
        ------
        ZeroDivisionError
            If G is the zero model.

        References
        ----------
        Book §13.2 (``inv``); docs/errata.md E13.15.
        """
        if self._num.is_zero():
            raise ZeroDivisionError("cannot invert the zero model")
        return FOTF._make(self._den, self._num.shift(delay=self._delay), 0.0)

    def __pow__(self, n: object) -> FOTF:
        if isinstance(n, bool) or not (_is_scalar(n)):
            return NotImplemented
        p = float(n)  # type: ignore[arg-type]
        if not math.isfinite(p):
            raise ValueError(f"exponent must be finite, got {p}")
        if p == round(p) and abs(p) < 2**31:
            k = round(p)
            if k == 0:
                return FOTF._make(_ONE, _ONE, 0.0)
            base = self if k > 0 else self.inv()
            k = abs(k)
            return FOTF._make(base._num**k, base._den**k, base._delay * k)
        g = self._simplified()
        ok = (
            g._num.is_monomial()
            and g._den.is_monomial()
            and g._num.coeffs[0] > 0
            and g._den.coeffs[0] > 0
        )
        if not ok:
            raise ValueError(
                f"a non-integer power ({p!r}) is only defined for a monomial k*s^a with k > 0, "
                f"got {g!r}"
            )
        with np.errstate(over="ignore", under="ignore"):
            c = float(np.float64(g._num.coeffs[0] / g._den.coeffs[0]) ** p)
        a = float((g._num.orders[0] - g._den.orders[0]) * p)
        if not (math.isfinite(c) and c != 0.0 and math.isfinite(a)):
            raise ValueError(f"the power {p!r} of {g!r} is out of the floating-point range")
        num = FPoly._raw(np.array([c]), np.array([a]), np.zeros(1))
        if g._delay and p < 0:
            return FOTF._make(num, FPoly._raw(np.ones(1), np.zeros(1), np.array([-g._delay * p])))
        return FOTF._make(num, _ONE, g._delay * p)

    # -------------------------------------------------------------- comparison
    def __eq__(self, other: object) -> bool:
        try:
            o = self._coerce(other)
        except (ValueError, TypeError):
            return False
        if o is None:
            return NotImplemented
        a, b = self._simplified(), o._simplified()
        return (
            a._num == b._num
            and a._den == b._den
            and abs(a._delay - b._delay) <= 16 * _EPS_F * a._delay
        )

    def __hash__(self) -> int:
        g = self._simplified()
        return hash((g._num, g._den))

    def isclose(self, other: FOTF | float, rtol: float = 1e-9) -> bool:
        """Compare two models with a tolerance, up to a common scale.

        Parameters
        ----------
        other : FOTF or float
            Model to compare with.
        rtol : float, default 1e-9
            Relative tolerance on the coefficients (after scaling both so
            that the first denominator coefficient is 1).

        Returns
        -------
        bool
            True if both simplified models have the same orders and delays
            and coefficients within the tolerance.

        Raises
        ------
        TypeError
            If ``other`` is not a model or a real number.

        References
        ----------
        Book §13.2.
        """
        o = self._coerce(other)
        if o is None:
            raise TypeError(f"other must be an FOTF or a real number, got {type(other).__name__}")
        rtol = check_real("rtol", rtol, ge=0.0)
        a, b = self._simplified(), o._simplified()
        if abs(a._delay - b._delay) > ORDER_TOL * max(1.0, a._delay):
            return False
        ka, kb = a._den.coeffs[0], b._den.coeffs[0]
        return a._num.scale(1 / ka).isclose(b._num.scale(1 / kb), rtol) and a._den.scale(
            1 / ka
        ).isclose(b._den.scale(1 / kb), rtol)

    # -------------------------------------------------------------- evaluation
    @overload
    def __call__(self, s: complex) -> complex: ...  # type: ignore[overload-overlap]
    @overload
    def __call__(self, s: ArrayLike) -> ComplexArray: ...

    def __call__(self, s: ArrayLike | complex) -> ComplexArray | complex:
        """Evaluate G(s) at complex points (principal branch).

        Parameters
        ----------
        s : complex or array_like of complex
            Finite points, any shape.

        Returns
        -------
        complex or numpy.ndarray of complex
            G(s); ``inf`` or ``nan`` at poles and 0/0 points.

        Raises
        ------
        ValueError
            If ``s`` is not finite.
        TypeError
            If ``s`` is not numeric.

        Notes
        -----
        num(s)/den(s) exp(-delay s) with s**a = exp(a Log s),
        -pi < arg s <= pi. Cost O(n_terms) array operations.

        References
        ----------
        Book §2.3.3.2; Book §13.2.5 (``freqresp``, with the listing's
        errata, docs/errata.md E13.23).
        """
        scalar = np.ndim(s) == 0
        z = np.asarray(self._num(s))  # validates s
        zs = np.asarray(s, dtype=complex) + 0j
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            out = z / self._den._eval(zs)
            if self._delay:
                out = out * np.exp(-self._delay * zs)
        at0 = zs == 0
        if np.any(at0):
            out = np.where(at0, complex(self.dcgain(), 0.0), out)
        if scalar:
            return complex(out.reshape(()))
        return np.asarray(out, dtype=complex)

    def frequency_response(self, omega: ArrayLike) -> ComplexArray:
        """Complex response G(j omega) at real frequencies.

        Parameters
        ----------
        omega : array_like of float
            Frequencies in rad/s (finite, >= 0), any shape.

        Returns
        -------
        numpy.ndarray of complex
            G(j omega), same shape as ``omega``.

        Raises
        ------
        ValueError
            If a frequency is negative or not finite.

        Notes
        -----
        Low-level; ``focontrol.frequency_response`` wraps it into a
        ``control.FrequencyResponseData``. (j omega)**a = omega**a
        exp(j a pi/2) exactly. Cost O(n_terms len(omega)).

        References
        ----------
        Book §2.3.3.2, §13.2.5.
        """
        w = as_float_array("omega", omega, ndim=None)
        if np.any(w < 0):
            raise ValueError(f"omega must be >= 0, got {float(np.min(w)):g}")
        return np.asarray(self(1j * w), dtype=complex)

    # ------------------------------------------------------------ commensurate
    def commensurate_order(
        self, tol: float = 1e-9, max_denominator: int = 1000, max_degree: int = MAX_LAMBDA_DEGREE
    ) -> CommensurateForm:
        """Base order q and the polynomials in lambda = s**q.

        Parameters
        ----------
        tol : float, default 1e-9
            Relative tolerance when rationalizing order ratios.
        max_denominator : int, default 1000
            Largest denominator tried for each order ratio.
        max_degree : int, default 2000
            Largest lambda-degree built; above it ``success`` is False.

        Returns
        -------
        CommensurateForm
            ``success``, ``q``, ``num``/``den`` (highest power first),
            ``shift``, ``delay`` and ``message``. Not successful for
            non-commensurate orders, loop delays, or too high a degree.

        Raises
        ------
        ValueError
            If an argument is out of range.

        Notes
        -----
        q is the largest number with every order an integer multiple of it
        (the orders of num and den together, after removing the common
        factor s**shift). Cost O(n log max_denominator + degree).

        References
        ----------
        Book §2.3.1 eq. (2.55); Book §13.1.4 eqs. (13.27)-(13.29); errata
        docs/errata.md E13.21-22 (rounding with tolerance, not ``fix``).
        """
        max_degree = check_int("max_degree", max_degree, ge=1)
        g = self._simplified()
        if g.has_loop_delay():
            return CommensurateForm(
                False,
                None,
                None,
                None,
                0.0,
                g._delay,
                "the model has terms with their own delays (a loop delay), so it is not a "
                "rational function of s**q",
            )
        orders = np.concatenate([g._num.orders, g._den.orders])
        q, msg = commensurate_base(orders, tol, max_denominator)
        if q is None:
            return CommensurateForm(False, None, None, None, 0.0, g._delay, msg)
        deg = round(float(np.max(orders)) / q) if orders.size else 0
        if deg > max_degree:
            return CommensurateForm(
                False,
                q,
                None,
                None,
                0.0,
                g._delay,
                f"the lambda-degree would be {deg} (base order q={q!r}), above "
                f"max_degree={max_degree}",
            )
        return CommensurateForm(
            True,
            q,
            lambda_polynomial(g._num, q),
            lambda_polynomial(g._den, q),
            0.0,
            g._delay,
            "ok",
        )

    def _roots(
        self, p: FPoly, what: str, max_degree: int, method: str, max_roots: int
    ) -> ComplexArray:
        max_degree = check_int("max_degree", max_degree, ge=1)
        max_roots = check_int("max_roots", max_roots, ge=1)
        method = check_option("method", method, _ROOT_METHODS)
        if p.has_delays():
            raise ValueError(
                f"{what}() needs a delay-free {'denominator' if what == 'poles' else 'numerator'}"
                "; this model has a quasi-polynomial (loop delay) with infinitely many roots; "
                "use focontrol.stability for a stability verdict"
            )
        if p.is_zero():
            return np.zeros(0, dtype=complex)
        q, msg = commensurate_base(p.orders)
        shift = p.min_order
        deg = round((p.degree - shift) / q) if q is not None else -1
        integer = p.is_integer_order()
        # s-roots the lambda-roots map to (q > 1 gives up to ceil(q) per lambda-root)
        n_mapped = deg * max(q, 1.0) if q is not None else math.inf
        if method == "auto":
            small = q is not None and (integer or deg <= COMPANION_DEGREE)
            method = "companion" if small and n_mapped <= max_roots else "principal-sheet"
        roots: ComplexArray | None = None
        if method == "principal-sheet":
            try:
                roots = sheet_roots(p, max_roots=max_roots)
            except NumericalError as e:
                if q is None or deg > max_degree:
                    raise NumericalError(f"{what}(): {e}") from None
        if roots is None:
            if q is None:
                raise NumericalError(
                    f"{what}(): {msg}; no lambda-polynomial exists (method='principal-sheet' "
                    "needs none)"
                )
            if deg > max_degree:
                raise NumericalError(
                    f"{what}(): lambda-degree {deg} (q={q!r}) exceeds max_degree={max_degree} "
                    "of the companion route; pass a larger max_degree or "
                    "method='principal-sheet'"
                )
            if n_mapped > max_roots:
                raise NumericalError(
                    f"{what}(): the {deg} lambda-root(s) (q={q!r}) map to about {n_mapped:.6g} "
                    f"s-roots, above max_roots={max_roots}; pass a larger max_roots"
                )
            lam = np.roots(lambda_polynomial(p, q, shift)) if deg > 0 else np.zeros(0, complex)
            roots = _polish(p, principal_sheet_roots(lam, q, integer=integer))
        if shift > 0:
            if q is None:
                nzero = 1
            else:
                nzero = principal_sheet_roots(np.zeros(1), q, integer=integer).size
                nzero *= round(shift / q) if integer else 1
            roots = np.concatenate([roots, np.zeros(nzero, dtype=complex)])
        idx = np.lexsort((roots.imag, roots.real))
        return np.asarray(roots[idx], dtype=complex)

    def poles(
        self,
        max_degree: int = MAX_LAMBDA_DEGREE,
        *,
        method: str = "auto",
        max_roots: int = MAX_SHEET_ROOTS,
    ) -> ComplexArray:
        """Poles on the principal Riemann sheet.

        Parameters
        ----------
        max_degree : int, default 2000
            Largest lambda-degree accepted by the companion route (O(d^3)).
        method : {"auto", "principal-sheet", "companion"}, default "auto"
            "principal-sheet" finds only the principal-sheet roots, for any
            real orders (:func:`focontrol.lti.sheet_roots.sheet_roots`);
            "companion" takes all roots of the lambda-polynomial and maps
            them. "auto": companion for integer orders and lambda-degree
            <= 64, principal-sheet otherwise (companion as fallback within
            ``max_degree``).
        max_roots : int, default 5000
            Largest number of principal-sheet roots located.

        Returns
        -------
        numpy.ndarray of complex
            Roots of den(s) with -pi < arg s < pi (arg s = pi included for
            integer-order models), sorted by real then imaginary part; a
            factor s**a of den gives s = 0.

        Raises
        ------
        ValueError
            If the denominator has loop delays (infinitely many roots), or
            an option is invalid.
        focontrol.NumericalError
            If neither route applies: the principal-sheet count is not met
            or exceeds ``max_roots`` and the orders are not commensurate
            within ``max_degree``.

        Notes
        -----
        Principal-sheet route: Newton in ln s from the Newton-polygon
        asymptotics, certified by an argument-principle count; cost
        O(n_terms x n_roots), independent of the lambda-degree (a few
        milliseconds for the paper's PID^0.99 loop, lambda-degree 600),
        accuracy about 1e-13 relative. Companion route: roots lambda_i of
        the lambda-polynomial (``numpy.roots``, O(d^3): about 1 s at d = 200
        and 2 min at d = 2000 on a shared 2-core machine), mapped to
        s = |lambda|**(1/q) exp(j arg(lambda)/q) on every admissible branch
        and polished by Newton steps on den(s). Like
        ``control.TransferFunction.poles``, no cancellation with the
        numerator is done.

        References
        ----------
        Book §2.3.2.1 (structural roots), §3.1.1 eq. (3.9); errata
        docs/errata.md E1.3, E1.5; Delves and Lyness, Math. Comp. 21
        (1967) 543-560 (argument principle).
        """
        return self._roots(self._den, "poles", max_degree, method, max_roots)

    def zeros(
        self,
        max_degree: int = MAX_LAMBDA_DEGREE,
        *,
        method: str = "auto",
        max_roots: int = MAX_SHEET_ROOTS,
    ) -> ComplexArray:
        """Zeros on the principal Riemann sheet.

        Parameters
        ----------
        max_degree : int, default 2000
            Largest lambda-degree accepted by the companion route.
        method : {"auto", "principal-sheet", "companion"}, default "auto"
            Root finder, as for :meth:`poles`.
        max_roots : int, default 5000
            Largest number of principal-sheet roots located.

        Returns
        -------
        numpy.ndarray of complex
            Roots of num(s), as for :meth:`poles`.

        Raises
        ------
        ValueError
            If the numerator has loop delays.
        focontrol.NumericalError
            If the orders are not commensurate or the degree is too high.

        Notes
        -----
        Same algorithm and cost as :meth:`poles`.

        References
        ----------
        Book §2.3.2.1, §2.3.3.2.
        """
        return self._roots(self._num, "zeros", max_degree, method, max_roots)

    def dcgain(self) -> float:
        """Steady-state gain lim_{s -> 0+} G(s).

        Returns
        -------
        float
            The finite limit; 0.0 for a differentiating model; +-inf (sign of
            the leading low-order coefficients) for an integrating one.

        Notes
        -----
        Uses the lowest-order terms of num and den; term delays are expanded
        as exp(-tau s) = sum (-tau s)**k/k!, so 1 - exp(-s) behaves like s.
        Cost O(n).

        References
        ----------
        Book §2.3.3.3, eqs. (2.75)-(2.81) (Kp = lim K s**-gamma).
        """
        if self._num.is_zero():
            return 0.0
        cn, an = _asymptote_at_zero(self._num)
        cd, ad = _asymptote_at_zero(self._den)
        e = an - ad
        if e > ORDER_TOL:
            return 0.0
        if e < -ORDER_TOL:
            return math.copysign(math.inf, cn / cd)
        return cn / cd

    def is_stable(self) -> bool:
        """Return True if the model is BIBO stable.

        Returns
        -------
        bool
            ``focontrol.analysis.is_stable(self)``.

        Notes
        -----
        Delegates to :func:`focontrol.analysis.is_stable` (Matignon's test
        for commensurate models, argument principle otherwise).

        References
        ----------
        Book §2.3.2.2, eq. (2.62) (Matignon).
        """
        from ..analysis import is_stable  # lazy: analysis is above lti

        return bool(is_stable(self))

    # --------------------------------------------------------- interconnect
    def feedback(self, other: Any = 1, sign: int = -1) -> Any:
        """Closed loop self/(1 - sign self other).

        Parameters
        ----------
        other : FOTF, float, FactorTF or ImplicitTF, default 1
            Feedback path.
        sign : {-1, 1}, default -1
            -1 for negative feedback.

        Returns
        -------
        FOTF or ImplicitTF
            See :func:`focontrol.lti.feedback` (an ImplicitTF when ``other``
            is irrational).

        References
        ----------
        Book §13.2, eq. (13.47).
        """
        from .interconnect import feedback

        return feedback(self, other, sign)

    def series(self, *others: Any) -> Any:
        """Series connection with further systems (Book eq. (13.45)).

        Parameters
        ----------
        *others : FOTF, float, FactorTF or ImplicitTF
            Systems after ``self``.

        Returns
        -------
        FOTF, FactorTF or ImplicitTF
            The product (of the most general kind among the factors).

        References
        ----------
        Book §13.2, eq. (13.45).
        """
        from .interconnect import series

        return series(self, *others)

    def parallel(self, *others: Any) -> Any:
        """Parallel connection with further systems (Book eq. (13.46)).

        Parameters
        ----------
        *others : FOTF, float, FactorTF or ImplicitTF
            Systems added to ``self``.

        Returns
        -------
        FOTF or ImplicitTF
            The sum (an ImplicitTF when a term is irrational).

        References
        ----------
        Book §13.2, eq. (13.46).
        """
        from .interconnect import parallel

        return parallel(self, *others)

    # ---------------------------------------------------------- conversions
    def to_dict(self) -> dict[str, Any]:
        """JSON-compatible dictionary of the model.

        Returns
        -------
        dict
            ``{"type": "FOTF", "version": 1, "num": {...}, "den": {...},
            "delay": float}``, each polynomial as coeffs/orders/delays lists.

        References
        ----------
        Book §13.2 (the four vectors plus delay describe the model).
        """
        from .serialize import fotf_to_dict

        return fotf_to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FOTF:
        """Rebuild a model written by :meth:`to_dict`.

        Parameters
        ----------
        data : dict
            Output of :meth:`to_dict` (for instance after a JSON round trip).

        Returns
        -------
        FOTF
            The model.

        Raises
        ------
        ValueError
            If a key is missing or a value is invalid.
        TypeError
            If ``data`` is not a dict.

        References
        ----------
        Book §13.2.
        """
        from .serialize import fotf_from_dict

        return fotf_from_dict(data)

    def to_control(self) -> Any:
        """Convert an integer-order model to ``control.TransferFunction``.

        Returns
        -------
        control.TransferFunction
            The same rational function (continuous time).

        Raises
        ------
        ValueError
            If an order is not an integer, or the model has a delay (use
            ``control.pade`` or :func:`focontrol.approximate`).

        Notes
        -----
        Negative integer orders are removed by multiplying num and den by
        s**k. Cost O(degree).

        References
        ----------
        python-control 0.10 ``TransferFunction``; Book §13.2.
        """
        import control

        g = self._simplified()
        if not g.is_integer_order():
            raise ValueError(
                f"to_control() needs integer orders, got {g!r}; approximate first "
                "(focontrol.approximate)"
            )
        if g._delay or g.has_loop_delay():
            raise ValueError(
                f"to_control() cannot represent the delay of {g!r}; use control.pade or "
                "focontrol.approximate"
            )
        num = lambda_polynomial(g._num, 1.0) if not g._num.is_zero() else np.zeros(1)
        den = lambda_polynomial(g._den, 1.0)
        return control.tf(num, den)

    @classmethod
    def from_control(cls, sys: Any) -> FOTF:
        """Build an FOTF from a SISO continuous ``control.TransferFunction``.

        Parameters
        ----------
        sys : control.TransferFunction or control.StateSpace
            SISO, continuous-time system.

        Returns
        -------
        FOTF
            The same model with integer orders.

        Raises
        ------
        TypeError
            If ``sys`` is not a python-control LTI system.
        ValueError
            If ``sys`` is MIMO or discrete-time.

        References
        ----------
        python-control 0.10 ``TransferFunction``; Book §13.2.
        """
        import control

        if isinstance(sys, control.StateSpace):
            sys = control.ss2tf(sys)
        if not isinstance(sys, control.TransferFunction):
            raise TypeError(f"sys must be a control.TransferFunction, got {type(sys).__name__}")
        if sys.ninputs != 1 or sys.noutputs != 1:
            raise ValueError(
                f"sys must be SISO, got {sys.noutputs} outputs and {sys.ninputs} inputs"
            )
        if sys.dt not in (0, None):
            raise ValueError(f"sys must be continuous-time, got dt={sys.dt}")
        num = np.atleast_1d(np.asarray(sys.num[0][0], dtype=float))
        den = np.atleast_1d(np.asarray(sys.den[0][0], dtype=float))
        return cls(num, None, den, None)

    def to_foss(self, form: str = "controllable") -> FOSS:
        """Commensurate state-space realization.

        Parameters
        ----------
        form : {"controllable", "observable", "modal"}
            Canonical form of Book §3.1.2.

        Returns
        -------
        FOSS
            D^alpha x = A x + B u, y = C x + D u with alpha the base order
            (alpha <= 1; a base order q > 1 is split as q/ceil(q)).

        Raises
        ------
        ValueError
            If the model is improper, has a delay, is not commensurate, or
            ``form`` is unknown.

        Notes
        -----
        See :func:`focontrol.lti.foss.realize`. Cost O(n^3) for modal.

        References
        ----------
        Book §3.1.2, eqs. (3.12)-(3.26); docs/errata.md E1.12.
        """
        from .foss import realize

        return realize(self, form)

    # ----------------------------------------------------------------- display
    def _text(self) -> str:
        num = self._num._text()
        den = self._den._text()
        if self._num.nterms > 1 or (self._num.nterms == 1 and self._num.has_delays()):
            num = f"({num})"
        out = num if self._den.is_constant() and self._den.coeffs[0] == 1.0 else f"{num}/({den})"
        if self._delay:
            out = f"{out}*exp(-{_fmt(self._delay)}s)"
        return out

    def __repr__(self) -> str:
        return self._text()

    def __str__(self) -> str:
        num = self._num._text()
        den = self._den._text()
        if self._den.is_constant() and self._den.coeffs[0] == 1.0:
            out = num
        else:
            width = max(len(num), len(den))
            out = f"{num.center(width)}\n{'-' * width}\n{den.center(width)}"
        if self._delay:
            out += f"\n* exp(-{_fmt(self._delay)}s)"
        return out

    def _repr_latex_(self) -> str:
        num = self._num._text(latex=True)
        den = self._den._text(latex=True)
        if self._den.is_constant() and self._den.coeffs[0] == 1.0:
            body = num
        else:
            body = rf"\frac{{{num}}}{{{den}}}"
        if self._delay:
            body += rf" e^{{-{_fmt(self._delay)} s}}"
        return f"${body}$"


def _fmt(x: float) -> str:
    from .fpoly import _fmt_num

    return _fmt_num(x)


def _polish(p: FPoly, roots: ComplexArray, steps: int = 3) -> ComplexArray:
    """Newton-polish roots of p(s) on the principal sheet (keep if better)."""
    nz = roots != 0
    if not np.any(nz):
        return roots
    dp = p.derivative()
    r = roots[nz].copy()
    with np.errstate(all="ignore"):
        f = p._eval(r)
        for _ in range(steps):
            step = f / dp._eval(r)
            cand = r - step
            fc = p._eval(cand)
            ok = (
                np.isfinite(cand)
                & (np.abs(fc) < np.abs(f))
                & (np.abs(step) <= 1e-3 * np.abs(r))
                & (np.abs(np.angle(cand)) < math.pi)
            )
            r = np.where(ok, cand, r)
            f = np.where(ok, fc, f)
    # keep real roots real and conjugate pairs exact
    r = np.where(np.abs(r.imag) <= 1e-14 * np.abs(r), r.real + 0j, r)
    out = roots.copy()
    out[nz] = r
    return out


def _add(g: FOTF, h: FOTF) -> FOTF:
    if g.is_zero():
        return h._simplified()
    if h.is_zero():
        return g._simplified()
    r = _ratio(h._den, g._den)
    if r is not None and r[1] >= -ORDER_TOL:
        # h.den = k s^m g.den: common denominator h.den
        k, m = r
        num = g._num.shift(m).scale(k).shift(delay=g._delay) + h._num.shift(delay=h._delay)
        return FOTF._make(num, h._den, 0.0)
    if r is not None:
        k, m = r
        num = g._num.shift(delay=g._delay) + h._num.shift(-m).scale(1 / k).shift(delay=h._delay)
        return FOTF._make(num, g._den, 0.0)
    num = (g._num * h._den).shift(delay=g._delay) + (h._num * g._den).shift(delay=h._delay)
    return FOTF._make(num, g._den * h._den, 0.0)


def _mul(g: FOTF, h: FOTF) -> FOTF:
    if g.is_zero() or h.is_zero():
        return FOTF._make(FPoly(), _ONE, 0.0)
    nums = [g._num, h._num]
    dens = [g._den, h._den]
    scale = 1.0
    mono = 0.0
    # cancel proportional numerator/denominator factors (cheap, exact)
    for i in range(2):
        for j in range(2):
            if nums[i].nterms < 2 or dens[j].nterms < 2:
                continue  # monomials are handled by simplify's shift
            r = _ratio(nums[i], dens[j])
            if r is not None:
                scale *= r[0]
                mono += r[1]
                nums[i] = _ONE
                dens[j] = _ONE
    num = nums[0] * nums[1]
    if scale != 1.0 or mono != 0.0:
        num = num.scale(scale).shift(mono)
    return FOTF._make(num, dens[0] * dens[1], g._delay + h._delay)


def fotf(*args: Any) -> FOTF:
    """Build an FOTF from a string, a number, a model or vectors.

    Parameters
    ----------
    *args
        One of: a model string such as ``"(s^0.5+1)/(0.8s^2.2+0.5s^0.9+1)"``
        or ``"exp(-0.5s)/(s+1)"`` (see :func:`focontrol.lti.parse_fotf`);
        ``"s"``; a real number (a gain); an FOTF (returned unchanged); a
        ``control.TransferFunction``; or the vectors
        ``num, num_orders, den, den_orders[, delay]`` of :class:`FOTF`.

    Returns
    -------
    FOTF
        The model.

    Raises
    ------
    ValueError
        If the string is not a model (the message shows a caret under the
        offending position) or a value is invalid.
    TypeError
        If the arguments have the wrong types.

    Notes
    -----
    With vectors the numerator comes first, as in :class:`FOTF`;
    MATLAB's ``fotf(a, na, b, nb, T)`` lists the denominator first.
    Parsing is O(len(text)) plus the cost of the algebra it implies.

    References
    ----------
    Book §13.2 (``fotf`` constructor, ``fotf('s')``).

    Examples
    --------
    >>> fotf("2/(s^(1/3)+1)")
    2/(s^0.3333333333333333 + 1)
    """
    if len(args) == 1:
        x = args[0]
        if isinstance(x, str):
            from .parser import parse_fotf

            return parse_fotf(x)
        if isinstance(x, FOTF):
            return x
        if _is_scalar(x):
            return FOTF(float(x))
        o = FOTF._coerce(x)
        if o is not None:
            return o
        raise TypeError(
            f"fotf() takes a string, a number, an FOTF or a control.TransferFunction, "
            f"got {type(x).__name__}"
        )
    if len(args) in (4, 5):
        return FOTF(*args)
    raise TypeError(
        f"fotf() takes 1 argument or (num, num_orders, den, den_orders[, delay]), "
        f"got {len(args)} arguments"
    )


FOTF.s = FOTF._make(FPoly._raw(np.ones(1), np.ones(1), np.zeros(1)), _ONE, 0.0, simplify=False)
