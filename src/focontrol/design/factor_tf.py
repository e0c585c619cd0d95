"""Products of real powers of first-order factors (Book §8.1, §9.1, eqs. (8.1), (9.1)).

The FO lead-lag compensator k'((lambda s + 1)/(x lambda s + 1))^alpha of
(8.1) and the auto-tuned PI^lambda D^mu of (9.1), with the factor
((lambda_1 s + 1)/s)^lambda, are not ratios of pseudo-polynomials: a real
power of a binomial has no finite expansion in powers of s. :class:`FactorTF`
keeps them exact,

    H(s) = k * prod_i ((a_i s + b_i)/(c_i s + d_i))^(e_i) * G(s),

with a_i, b_i, c_i, d_i >= 0 and an optional FOTF G (the plant, when H is an
open loop). Each binomial is raised with the principal logarithm; since
a s + b has a non-negative real part on the closed right half-plane this is
the analytic branch there, cut along the negative real axis (where the
factors' branch points -b/a, -d/c lie), so the frequency response, its phase
and the Nyquist test of :mod:`focontrol.design._factor_loop` are exact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._typing import ArrayLike, ComplexArray
from .._validation import as_float_array, check_real
from ..lti.fotf import FOTF

__all__ = ["FactorTF"]

Factor = tuple[float, float, float, float, float]


def _is_exact_factor(x: object) -> bool:
    """A number or an FOTF: what a FactorTF absorbs exactly in products and quotients."""
    if isinstance(x, FOTF):
        return True
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)


def _check_factor(f: Any) -> Factor:
    try:
        a, b, c, d, e = (float(v) for v in f)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"a factor must be 5 numbers (a, b, c, d, e), got {f!r}") from exc
    for nm, v in (("a", a), ("b", b), ("c", c), ("d", d)):
        if not (math.isfinite(v) and v >= 0.0):
            raise ValueError(f"factor coefficient {nm} must be finite and >= 0, got {v!r} in {f!r}")
    if (a == 0.0 and b == 0.0) or (c == 0.0 and d == 0.0):
        raise ValueError(f"a factor's numerator and denominator must not vanish, got {f!r}")
    if not math.isfinite(e):
        raise ValueError(f"factor exponent must be finite, got {e!r}")
    return a, b, c, d, e


@dataclass(frozen=True, eq=False)
class FactorTF:
    """Exact k prod((a s + b)/(c s + d))^e G(s) with real exponents.

    Parameters
    ----------
    gain : float
        The constant k (finite, non-zero).
    factors : tuple of (a, b, c, d, e)
        Each factor ((a s + b)/(c s + d))^e with a, b, c, d >= 0 and a real
        exponent e; (lambda, 1, x lambda, 1, alpha) is the FO lead-lag
        term of (8.1), (lambda_1, 1, 1, 0, lambda) the PI^lambda term of
        (9.2).
    rest : FOTF, optional
        An FOTF multiplying the factors (the plant, for an open loop).

    Attributes
    ----------
    gain, factors, rest
        As given.

    Returns
    -------
    FactorTF
        The (immutable) model; ``H(s)`` evaluates it.

    Raises
    ------
    ValueError
        If a coefficient is negative or not finite, or the gain is zero.
    TypeError
        If a factor is not five numbers or ``rest`` is not an FOTF.

    Notes
    -----
    Evaluation costs O(number of factors + terms of ``rest``) per
    frequency and is exact to rounding. Products and quotients with a
    number, an FOTF or another FactorTF give a FactorTF; sums, differences,
    closed loops (:meth:`feedback`, :func:`focontrol.feedback`) and products
    with an :class:`focontrol.ident.ImplicitTF` are not of this form and give
    an ImplicitTF (exact evaluation, time responses by numerical Laplace
    inversion). :meth:`approximate` fits an integer-order model to the
    exact frequency response.

    References
    ----------
    Book §8.1, eq. (8.1); §9.1, eqs. (9.1)-(9.3).

    Examples
    --------
    >>> C = FactorTF(10.0, ((0.6404, 1.0, 0.0032, 1.0, 0.5),))
    >>> round(abs(C(0.0)), 12)
    10.0
    """

    gain: float
    factors: tuple[Factor, ...] = ()
    rest: FOTF | None = None

    def __post_init__(self) -> None:
        k = check_real("gain", self.gain)
        if k == 0.0:
            raise ValueError("gain must be non-zero")
        if not isinstance(self.factors, (tuple, list)):
            raise TypeError(f"factors must be a tuple of (a, b, c, d, e), got {self.factors!r}")
        fs = tuple(_check_factor(f) for f in self.factors)
        if self.rest is not None and not isinstance(self.rest, FOTF):
            raise TypeError(f"rest must be an FOTF or None, got {type(self.rest).__name__}")
        object.__setattr__(self, "gain", k)
        object.__setattr__(self, "factors", fs)

    # ------------------------------------------------------------ evaluation
    def log_factors(self, s: ComplexArray) -> ComplexArray:
        """sum_i e_i (log(a_i s + b_i) - log(c_i s + d_i)), principal logs."""
        out = np.zeros(np.shape(s), dtype=complex)
        for a, b, c, d, e in self.factors:
            out = out + e * (np.log(a * s + b) - np.log(c * s + d))
        return out

    def __call__(self, s: ArrayLike | complex) -> Any:
        arr = np.asarray(s, dtype=complex)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            v = self.gain * np.exp(self.log_factors(arr))
            if self.rest is not None:
                v = v * np.asarray(self.rest(arr), dtype=complex)
        return complex(v) if arr.ndim == 0 else v

    def frequency_response(self, omega: ArrayLike) -> ComplexArray:
        """H(j omega) at the frequencies omega (rad/s)."""
        w = as_float_array("omega", omega, ndim=None)
        out: ComplexArray = np.asarray(self(1j * w), dtype=complex)
        return out

    def to_frd(self, omega: ArrayLike) -> Any:
        """python-control FrequencyResponseData at omega (for its Bode/Nyquist/Nichols plots)."""
        import control

        w = as_float_array("omega", omega)
        return control.frd(self.frequency_response(w), w)

    def factor_phase(self, omega: ArrayLike) -> Any:
        """Continuous phase (rad) of k prod(...)^e at j omega, omega >= 0."""
        w = np.asarray(omega, dtype=float)
        ph = np.zeros(w.shape) + (math.pi if self.gain < 0 else 0.0)
        for a, b, c, d, e in self.factors:
            ph = ph + e * (np.arctan2(a * w, b) - np.arctan2(c * w, d))
        return ph

    def _exact_phase(self, omega: ArrayLike) -> Any:
        """Continuous phase (rad) of H(j omega), omega > 0, anchored at omega -> 0.

        The factors' phase plus the exact phase of ``rest``: the protocol
        method the Bode and Nichols plots use.
        """
        from ._factor_loop import loop_phase

        return loop_phase(self, np.asarray(omega, dtype=float))

    def _encirclements(self) -> int | None:
        """Clockwise encirclements of -1 by H(j omega): Z - P (argument principle).

        Z from the Nyquist count of :func:`~focontrol.design._factor_loop.nyquist_unstable`
        (reference frequency: the geometric mean of the break frequencies),
        P the right-half-plane poles of ``rest``; None when either is not
        decided. The protocol method of the Nyquist plot.
        """
        from ..analysis.stability import stability
        from ._factor_loop import nyquist_unstable

        br = self._break_frequencies()
        wref = math.exp(sum(math.log(x) for x in br) / len(br)) if br else 1.0
        z = nyquist_unstable(self, wref)
        p = 0.0 if self.rest is None else float(stability(self.rest).n_unstable)
        if not (math.isfinite(z) and math.isfinite(p)):
            return None
        return int(z) - int(p)

    def _break_frequencies(self) -> list[float]:
        """Corner frequencies b/a, d/c of the factors and the break frequencies of ``rest``."""
        out = [
            x / y for a, b, c, d, _e in self.factors for x, y in ((b, a), (d, c)) if x > 0 and y > 0
        ]
        if self.rest is not None:
            from ..analysis.frequency import _features

            out.extend(_features(self.rest))
        return out

    def log_derivative(self, s: Any) -> Any:
        """s H'(s)/H(s) of the factors (the FOTF part excluded), at a point or an array."""
        out: Any = 0j
        for a, b, c, d, e in self.factors:
            out = out + e * (a * s / (a * s + b) - c * s / (c * s + d))
        return out

    def low_frequency(self) -> tuple[float, float]:
        """(n, k0) with H(s) ~ k0 s^(-n) as s -> 0 (factors only)."""
        n, k0 = 0.0, self.gain
        for a, b, c, d, e in self.factors:
            if b == 0.0:
                n -= e
                k0 *= a**e
            else:
                k0 *= b**e
            if d == 0.0:
                n += e
                k0 /= c**e
            else:
                k0 /= d**e
        return n, k0

    def high_frequency_gain(self) -> float:
        """lim |H(j omega)| omega^(sum of the factor orders) as omega -> inf (factors only)."""
        v = abs(self.gain)
        for a, _b, c, _d, e in self.factors:
            v *= (a / c) ** e if a > 0 and c > 0 else math.nan
        return v

    # --------------------------------------------------------------- algebra
    def __mul__(self, other: object) -> FactorTF:
        if isinstance(other, FactorTF):
            if self.rest is not None and other.rest is not None:
                rest: FOTF | None = self.rest * other.rest
            else:
                rest = self.rest if self.rest is not None else other.rest
            return FactorTF(self.gain * other.gain, self.factors + other.factors, rest)
        if isinstance(other, FOTF):
            return FactorTF(
                self.gain, self.factors, other if self.rest is None else self.rest * other
            )
        if isinstance(other, (int, float, np.integer, np.floating)) and not isinstance(other, bool):
            return FactorTF(self.gain * float(other), self.factors, self.rest)
        return NotImplemented

    __rmul__ = __mul__

    def inverse(self) -> FactorTF:
        """1/H: the gain inverted, every exponent negated, ``rest`` inverted.

        Returns
        -------
        FactorTF
            The exact inverse (the FOTF part through FOTF division).

        References
        ----------
        Book §8.1, eq. (8.1).
        """
        rest = None if self.rest is None else FOTF(1.0) / self.rest
        fs = tuple((a, b, c, d, -e) for a, b, c, d, e in self.factors)
        return FactorTF(1.0 / self.gain, fs, rest)

    def __truediv__(self, other: object) -> Any:
        if isinstance(other, FactorTF):
            return self * other.inverse()
        if isinstance(other, FOTF):
            return self * (FOTF(1.0) / other)
        if isinstance(other, (int, float, np.integer, np.floating)) and not isinstance(other, bool):
            return self * (1.0 / float(other))
        return self._implicit()._binary(other, "/", False)

    def __rtruediv__(self, other: object) -> Any:
        return self.inverse() * other if _is_exact_factor(other) else NotImplemented

    def __neg__(self) -> FactorTF:
        return FactorTF(-self.gain, self.factors, self.rest)

    def _implicit(self) -> Any:
        """The same model as an :class:`focontrol.ident.ImplicitTF` (for sums and loops)."""
        from ..ident import ImplicitTF

        return ImplicitTF(self, ImplicitTF._text(self))

    def approximate(self, omega: ArrayLike, nb: int, na: int) -> Any:
        """Integer-order rational fit of the exact response on the band ``omega``.

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s, > 0 (the band of the approximation).
        nb, na : int
            Numerator and denominator degrees in s.

        Returns
        -------
        control.TransferFunction
            Levy + Sanathanan-Koerner fit with relative weights 1/|H|^2
            (:meth:`focontrol.ident.ImplicitTF.approximate`).

        Raises
        ------
        ValueError
            If omega is not positive, the degrees are out of range, or H is
            not finite and non-zero on omega.

        References
        ----------
        Book §12.3 (``invfreqs``-type fits of FO responses); Book §8.1.
        """
        return self._implicit().approximate(omega, nb, na)

    def __add__(self, other: object) -> Any:
        return self._implicit() + other

    def __radd__(self, other: object) -> Any:
        return self._implicit().__radd__(other)

    def __sub__(self, other: object) -> Any:
        return self._implicit() - other

    def __rsub__(self, other: object) -> Any:
        return self._implicit().__rsub__(other)

    def feedback(self, other: Any = 1, sign: int = -1) -> Any:
        """Closed loop H / (1 - sign H K), evaluated exactly.

        A sum of real powers of binomials is not of the product form, so
        the closed loop is an :class:`focontrol.ident.ImplicitTF` (exact
        evaluation, time responses by numerical Laplace inversion); it
        remembers this loop, so :func:`focontrol.stability` decides it by
        the Nyquist criterion.

        Parameters
        ----------
        other : FactorTF, FOTF, ImplicitTF or float, default 1
            Feedback path K.
        sign : {-1, 1}, default -1
            Feedback sign.

        Returns
        -------
        ImplicitTF
            The closed loop.

        Raises
        ------
        TypeError
            If ``other`` is not a model or a number.
        ValueError
            If ``sign`` is not -1 or 1.

        References
        ----------
        Book §8.1 (FO lead-lag loops), §13.2 (``feedback``).
        """
        from ..ident import ImplicitTF

        return ImplicitTF._closed_loop(self, other, sign)

    def __repr__(self) -> str:
        parts = [f"{self.gain:.6g}"]
        for a, b, c, d, e in self.factors:
            num = f"{a:.6g}s + {b:.6g}" if b else f"{a:.6g}s"
            den = f"{c:.6g}s + {d:.6g}" if d else f"{c:.6g}s"
            parts.append(f"(({num})/({den}))^{e:.6g}")
        if self.rest is not None:
            parts.append(f"({self.rest!r})")
        return f"FactorTF({' * '.join(parts)})"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description (the FOTF part through ``FOTF.to_dict``)."""
        return {
            "type": "FactorTF",
            "gain": self.gain,
            "factors": [list(f) for f in self.factors],
            "rest": None if self.rest is None else self.rest.to_dict(),
        }
