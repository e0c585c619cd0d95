"""Implicit (irrational) FO models: transfer functions given by a formula in s.

Factors such as (1 + s/omega)^nu, the bounded Warburg impedance (Book eq.
(14.19)) or the distributed-parameter piezo beam (Book eq. (14.17),
corrected) are not ratios of pseudo-polynomials. :class:`ImplicitTF` wraps
such a function G(s) so that it behaves like an FOTF where that makes sense:
it is evaluated (``G(s)``, ``frequency_response``), combined with FOTFs and
scalars (``* / + -``), plotted (``to_frd`` for python-control's plots,
``bode_plot``), fitted or approximated by a commensurate FOTF
(:meth:`ImplicitTF.fit`, :func:`focontrol.ident.fit_fotf_frequency`), and
has step and impulse responses by numerical Laplace inversion (fixed
Talbot contour, :mod:`focontrol.ident.talbot`, and Lubich's convolution
quadrature, :mod:`focontrol.ident._cq`, where poles lie outside the
contour).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from .._errors import AccuracyWarning
from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_float_array, check_int, check_real
from ..lti import FOTF
from ..lti._coerce import is_implicit_model
from . import _cq, talbot
from ._result import IdentResult

__all__ = [
    "ImplicitTF",
    "binomial_factor",
    "bounded_warburg",
    "piezo_beam_tf",
    "rc_line_impedance",
]

TransferFunc = Callable[[ComplexArray], ComplexArray]

#: Talbot values with M and M + 6 nodes closer than this (relative to the scale) are kept.
_TALBOT_AGREE = 1e-9
#: The convolution quadrature elsewhere is refined to this relative error estimate ...
_CQ_RTOL = 1e-6
#: ... on at most this many samples, and warns above this estimate.
_CQ_MAX_N = 2**17 + 1
_CQ_WARN = 2e-4


class ImplicitTF:
    """SISO transfer function given by a vectorized function of s.

    Parameters
    ----------
    func : callable
        ``func(s)`` for a complex ndarray s returns G(s), same shape
        (principal branches for fractional powers).
    name : str, default "G(s)"
        Text shown by ``repr``.

    Returns
    -------
    ImplicitTF
        The model (immutable).

    Raises
    ------
    TypeError
        If ``func`` is not callable or ``name`` not a string.

    Notes
    -----
    Time responses invert F(s) = G(s)/s (step) or G(s) (impulse) on the
    fixed Talbot contour with M nodes (default 20): about 1e-12 relative
    accuracy when the singularities of G lie on or near the negative real
    axis. Poles with large imaginary parts (lightly damped modes with
    |Im p| t > M pi / 5, e.g. a closed loop) lie outside the contour; the
    same inversion with M + 6 nodes tells those times, which are computed
    instead by the A-stable convolution quadrature (BDF2, O(h^2)) on
    uniform grids refined up to 2^17 samples until its Richardson estimate
    is below 1e-6 of the response's scale (about 1e-6 accuracy); an
    AccuracyWarning says when even that stays above 2e-4 (an undamped mode
    over thousands of periods). Cost O(M N) evaluations of G for N times,
    plus O(n log n) for the quadrature on n samples.

    References
    ----------
    Book §14.5, eqs. (14.17)-(14.19); J. Abate, P.P. Valkó, Int. J. Numer.
    Meth. Eng. 60 (2004) 979-993 (fixed Talbot).

    Examples
    --------
    >>> import numpy as np
    >>> G = binomial_factor(1.0, -0.5)
    >>> round(float(G(0.0).real), 12)
    1.0
    """

    __slots__ = ("_func", "_loop", "_name")

    __array_ufunc__ = None

    _func: TransferFunc
    _name: str
    _loop: Any

    def __init__(self, func: TransferFunc, name: str = "G(s)") -> None:
        if not callable(func):
            raise TypeError(f"func must be callable, got {type(func).__name__}")
        if not isinstance(name, str):
            raise TypeError(f"name must be a str, got {type(name).__name__}")
        object.__setattr__(self, "_func", func)
        object.__setattr__(self, "_name", name)
        object.__setattr__(self, "_loop", None)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("ImplicitTF is immutable")

    @property
    def name(self) -> str:
        """The text shown by repr."""
        return self._name

    def __repr__(self) -> str:
        return f"ImplicitTF({self._name})"

    def __call__(self, s: ArrayLike | complex) -> Any:
        arr = np.asarray(s, dtype=complex)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            out = np.asarray(self._func(arr.ravel()), dtype=complex).reshape(arr.shape)
        return complex(out) if arr.ndim == 0 else out

    def frequency_response(self, omega: ArrayLike) -> ComplexArray:
        """G(j omega) at the frequencies omega (rad/s)."""
        w = as_float_array("omega", omega, ndim=None)
        out: ComplexArray = np.asarray(self(1j * w), dtype=complex)
        return out

    # -------------------------------------------------------------- algebra
    @staticmethod
    def _as_func(other: object) -> TransferFunc | None:
        if isinstance(other, ImplicitTF):
            return other._func
        if isinstance(other, FOTF) or is_implicit_model(other):
            g: Any = other
            return lambda s: np.asarray(g(s), dtype=complex)
        if isinstance(other, (int, float, np.integer, np.floating)) and not isinstance(other, bool):
            c = float(other)
            return lambda s: np.full(s.shape, c, dtype=complex)
        return None

    @staticmethod
    def _text(other: object) -> str:
        """The model's formula: an ImplicitTF's name, a FactorTF's product, an FOTF's repr."""
        if isinstance(other, ImplicitTF):
            return other._name
        text = repr(other)
        head = f"{type(other).__name__}("
        return text[len(head) : -1] if text.startswith(head) and text.endswith(")") else text

    @staticmethod
    def _label(other: object) -> str:
        return other._name if isinstance(other, ImplicitTF) else f"({ImplicitTF._text(other)})"

    @property
    def loop(self) -> Any:
        """The loop L whose 1 + L has the closed-loop poles as zeros, or None.

        Set by :meth:`feedback` (and :func:`focontrol.feedback`) when the
        forward and feedback paths are FOTFs, numbers or
        :class:`focontrol.design.FactorTF` models: L = -sign G H is then a
        FactorTF, and :func:`focontrol.stability` decides the closed loop by
        the Nyquist criterion on it. None for every other model, whose
        stability cannot be decided from its evaluation alone.
        """
        return self._loop

    def _binary(self, other: object, op: str, reflected: bool) -> ImplicitTF | Any:
        g = self._as_func(other)
        if g is None:
            return NotImplemented
        f = self._func
        a, b = (g, f) if reflected else (f, g)
        la, lb = (self._label(other), self._name) if reflected else (self._name, self._label(other))
        ops: dict[str, Callable[[ComplexArray], ComplexArray]] = {
            "*": lambda s: a(s) * b(s),
            "/": lambda s: a(s) / b(s),
            "+": lambda s: a(s) + b(s),
            "-": lambda s: a(s) - b(s),
        }
        return ImplicitTF(ops[op], f"{la} {op} {lb}")

    def __mul__(self, other: object) -> Any:
        return self._binary(other, "*", False)

    def __rmul__(self, other: object) -> Any:
        return self._binary(other, "*", True)

    def __truediv__(self, other: object) -> Any:
        return self._binary(other, "/", False)

    def __rtruediv__(self, other: object) -> Any:
        return self._binary(other, "/", True)

    def __add__(self, other: object) -> Any:
        return self._binary(other, "+", False)

    def __radd__(self, other: object) -> Any:
        return self._binary(other, "+", True)

    def __sub__(self, other: object) -> Any:
        return self._binary(other, "-", False)

    def __rsub__(self, other: object) -> Any:
        return self._binary(other, "-", True)

    def __neg__(self) -> ImplicitTF:
        f = self._func
        return ImplicitTF(lambda s: -f(s), f"-({self._name})")

    def feedback(self, other: Any = 1, sign: int = -1) -> ImplicitTF:
        """Closed loop G / (1 - sign G H) (negative feedback by default).

        Parameters
        ----------
        other : ImplicitTF, FOTF or float, default 1
            Feedback path H.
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
        Book §13.2 (``feedback``).
        """
        return ImplicitTF._closed_loop(self, other, sign)

    @staticmethod
    def _closed_loop(forward: Any, other: Any, sign: int) -> ImplicitTF:
        """G / (1 - sign G H) for implicit, FactorTF, FOTF or numeric G and H.

        The result remembers the loop -sign G H when it is a FactorTF (see
        :attr:`loop`).
        """
        f = ImplicitTF._as_func(forward)
        h = ImplicitTF._as_func(other)
        if f is None:
            raise TypeError(f"sys1 must be a model or a number, got {type(forward).__name__}")
        if h is None:
            raise TypeError(f"other must be a model or a number, got {type(other).__name__}")
        if isinstance(sign, bool) or sign not in (-1, 1):
            raise ValueError(f"sign must be -1 or 1, got {sign!r}")
        sg = float(sign)
        fn, hn = f, h

        def closed(s: ComplexArray) -> ComplexArray:
            g = fn(s)
            return g / (1.0 - sg * g * hn(s))

        label = ImplicitTF._text(forward)
        back = ImplicitTF._text(other)
        if back not in ("1", "1.0") or sign == 1:
            label += f", {back}" + (", sign=1" if sign == 1 else "")
        out = ImplicitTF(closed, f"feedback({label})")
        object.__setattr__(out, "_loop", _factor_loop_of(forward, other, sg))
        return out

    # ------------------------------------------------------------- plotting
    def to_frd(self, omega: ArrayLike) -> Any:
        """python-control FrequencyResponseData at omega (for its plots and margins).

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s, > 0.

        Returns
        -------
        control.FrequencyResponseData
            The sampled response.

        Raises
        ------
        ValueError
            If omega is not finite and positive.

        References
        ----------
        python-control 0.10, ``FrequencyResponseData``.
        """
        import control

        w = as_float_array("omega", omega)
        if np.any(w <= 0):
            raise ValueError(f"omega must be > 0, got min {float(np.min(w)):g}")
        label = self._name.replace(".", "_")  # python-control refuses dots in names
        return control.FrequencyResponseData(self.frequency_response(w), w, name=label)

    def bode_plot(self, omega: ArrayLike) -> Any:
        """Bode plot through python-control (magnitude in dB, phase in degrees).

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s, > 0.

        Returns
        -------
        control.ControlPlot
            python-control's plot object.

        Raises
        ------
        ValueError
            If omega is not finite and positive.

        References
        ----------
        python-control 0.10, ``bode_plot``.
        """
        import control

        return control.bode_plot(self.to_frd(omega), dB=True, deg=True)

    # --------------------------------------------------------------- fitting
    def fit(
        self, omega: ArrayLike, *, q: float | None, n: int, m: int | None = None
    ) -> IdentResult:
        """Commensurate FOTF approximation by :func:`fit_fotf_frequency` (SK, relative error).

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s, > 0.
        q : float or None
            Base order (None: estimated).
        n, m : int
            Numerator and denominator degrees in s^q (m defaults to n).

        Returns
        -------
        IdentResult
            The fit; ``model`` is the FOTF.

        Raises
        ------
        ValueError
            As :func:`fit_fotf_frequency`, or if G is not finite and
            non-zero at omega.

        References
        ----------
        Book §14.4 (rational approximations of the beam in s^0.5, s, s^2).
        """
        from .frequency import fit_fotf_frequency

        w = as_float_array("omega", omega)
        h = self.frequency_response(w)
        if not np.all(np.isfinite(h)) or np.any(h == 0):
            raise ValueError(f"{self!r} is not finite and non-zero at every omega")
        return fit_fotf_frequency(w, h, q=q, n=n, m=m, weights=1.0 / np.abs(h) ** 2)

    def approximate(self, omega: ArrayLike, nb: int, na: int) -> Any:
        """Integer-order rational approximation by :func:`focontrol.fit_frequency`.

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s, > 0 (the band of the approximation).
        nb, na : int
            Numerator and denominator degrees in s.

        Returns
        -------
        control.TransferFunction
            Levy + Sanathanan–Koerner fit with relative weights 1/|G|^2.

        Raises
        ------
        ValueError
            As :func:`focontrol.fit_frequency`, or if G is not finite and
            non-zero at omega.

        References
        ----------
        Book §12.3 (``invfreqs``-type fits of FO responses).
        """
        from ..approx import fit_frequency

        w = as_float_array("omega", omega)
        h = self.frequency_response(w)
        if not np.all(np.isfinite(h)) or np.any(h == 0):
            raise ValueError(f"{self!r} is not finite and non-zero at every omega")
        return fit_frequency(w, h, nb, na, weights=1.0 / np.abs(h) ** 2)

    # ---------------------------------------------------------- time domain
    def _invert(self, t: Any, kind: str, nodes: int | None) -> tuple[FloatArray, FloatArray]:
        tt = as_float_array("t", t)
        if np.any(tt < 0) or np.any(np.diff(tt) <= 0):
            raise ValueError("t must be increasing and >= 0")
        m = talbot.default_nodes() if nodes is None else check_int("nodes", nodes, ge=8, le=40)
        f = self._func
        if kind == "step":

            def F(s: ComplexArray) -> ComplexArray:
                return np.asarray(f(s) / s, dtype=complex)

            at0 = math.nan  # initial value G(inf), at the largest s where G is finite
            for big in (1e150, 1e100, 1e30, 1e12):
                v = complex(self(big)).real
                if math.isfinite(v):
                    at0 = v
                    break
        else:

            def F(s: ComplexArray) -> ComplexArray:
                return np.asarray(f(s), dtype=complex)

            at0 = self._impulse_at_zero()
        pos = tt > 0
        y = np.empty_like(tt)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            y1 = talbot.talbot_inverse(F, tt[pos], m)
            y2 = talbot.talbot_inverse(F, tt[pos], m + 6)
        y[~pos] = at0
        good = np.isfinite(y1) & np.isfinite(y2)
        scale = float(np.max(np.abs(y1[good]))) if np.any(good) else 0.0
        bad = ~good | (np.abs(y1 - y2) > _TALBOT_AGREE * max(scale, 1e-300))
        # a resonance of |G(j w)| at w_r marks poles near +-j w_r, outside the contour
        # once w_r t > M pi / 5 (where both node counts agree on a wrong value)
        omega = self._resonance()
        if omega > 0.0:
            bad |= tt[pos] * omega > 0.5 * m * math.pi / 5.0
        if np.any(bad):
            # singularities outside the contour at these times (lightly damped poles):
            # the A-stable convolution quadrature, refined until it agrees with itself
            ycq, est = _cq.cq_response_at(
                f,
                tt[pos][bad],
                kind,
                rtol=_CQ_RTOL,
                max_n=_CQ_MAX_N,
                scale=scale,
                h_max=2.0 * math.pi / (25.0 * omega) if omega > 0.0 else math.inf,
            )
            y1 = y1.copy()
            y1[bad] = ycq
            if not (est <= _CQ_WARN):
                warnings.warn(
                    f"{kind} response of {self!r}: the Talbot inversion is not reliable at "
                    f"{int(np.count_nonzero(bad))} of the times (singularities outside its "
                    "contour), and the convolution quadrature there reached "
                    f"{_CQ_MAX_N} samples with an estimated error of {est:.2g} of the "
                    "response's scale: the values are not reliable",
                    AccuracyWarning,
                    stacklevel=3,
                )
        y[pos] = y1
        return tt, y

    def _resonance(self) -> float:
        """Frequency (rad/s) of the fastest resonance peak of |G(j w)| on 1e-5..1e5, 0 if none.

        A peak at least 6 dB above its surroundings, as the default time grids
        read it (:mod:`focontrol.analysis._time_grid`).
        """
        from ..analysis._time_grid import _frequency_scales

        return float(_frequency_scales(self).omega)

    def _impulse_at_zero(self) -> float:
        """h(0+) = lim s G(s), s -> +inf (initial value theorem), read off large real s.

        The power p of s G(s) ~ c s^p is measured between s = 1e12 and 1e14:
        p < -0.02 (relative order > 1) gives 0, p > 0.02 (relative order
        < 1) gives +-inf (the impulse response is singular at t = 0), and
        otherwise the limit is the value at s = 1e14. Relative orders within
        0.02 of 1 cannot be told from 1 this way.
        """
        vals = []
        for big in (1e12, 1e14):
            v = complex(self(big)).real * big
            if math.isnan(v):
                return math.nan
            if math.isinf(v):
                return v
            vals.append(v)
        lo, hi = abs(vals[0]), abs(vals[1])
        if hi == 0.0:
            return 0.0
        if lo == 0.0:
            return math.copysign(math.inf, vals[1])
        power = math.log10(hi / lo) / 2.0
        if power < -0.02:
            return 0.0
        if power > 0.02:
            return math.copysign(math.inf, vals[1])
        return vals[1]

    def step_response(self, t: ArrayLike, *, nodes: int | None = None) -> Any:
        """Step response by numerical Laplace inversion of G(s)/s.

        Parameters
        ----------
        t : array_like
            Increasing times >= 0 (any spacing); y(0) is G(inf), the initial
            value.
        nodes : int, optional
            Talbot nodes M, 8..40 (default 20).

        Returns
        -------
        control.TimeResponseData
            ``time``, ``outputs`` (N,), unit-step ``inputs``.

        Raises
        ------
        ValueError
            If t is not increasing and >= 0 or nodes is out of range.

        Warns
        -----
        AccuracyWarning
            If, at times where the Talbot inversions with M and M + 6 nodes
            disagree, the convolution quadrature's error estimate stays
            above 2e-4 of the response's scale.

        Notes
        -----
        About 1e-12 relative accuracy for singularities near the negative
        real axis (2e-13 for (1 + s)^-0.5 against the incomplete gamma
        function), about 1e-6 where lightly damped poles need the
        convolution quadrature (see the class notes). O(M N) evaluations of
        G.

        References
        ----------
        Abate and Valkó (2004), fixed Talbot; C. Lubich, Numer. Math. 52
        (1988) 129-145 (convolution quadrature); Book §14.5.
        """
        import control

        tt, y = self._invert(t, "step", nodes)
        return control.TimeResponseData(tt, y, inputs=np.ones_like(tt), issiso=True)

    def impulse_response(self, t: ArrayLike, *, nodes: int | None = None) -> Any:
        """Impulse response by numerical Laplace inversion of G(s).

        Parameters
        ----------
        t : array_like
            Increasing times >= 0. The value at t = 0 is the initial-value
            limit lim s G(s) as s -> +inf: 0 for relative order > 1, finite
            for relative order 1 and +-inf below (the impulse response of such
            an FO model is singular there).
        nodes : int, optional
            Talbot nodes M, 8..40 (default 20).

        Returns
        -------
        control.TimeResponseData
            ``time`` and ``outputs`` (N,).

        Raises
        ------
        ValueError
            If t is not increasing and >= 0 or nodes is out of range.

        Warns
        -----
        AccuracyWarning
            As :meth:`step_response`.

        Notes
        -----
        Same accuracy and cost as :meth:`step_response`.

        References
        ----------
        Abate and Valkó (2004), fixed Talbot; Lubich (1988), convolution
        quadrature.
        """
        import control

        tt, y = self._invert(t, "impulse", nodes)
        return control.TimeResponseData(tt, y, inputs=np.zeros_like(tt), issiso=True)


def _factor_loop_of(g: Any, h: Any, sign: float) -> Any:
    """-sign G H as a FactorTF when G and H are FactorTFs, FOTFs or numbers, else None."""
    from ..design.factor_tf import FactorTF

    parts = []
    for x in (g, h):
        if isinstance(x, FactorTF):
            parts.append(x)
        elif isinstance(x, FOTF):
            parts.append(FactorTF(1.0, (), x))
        elif isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool):
            if float(x) == 0.0:
                return None
            parts.append(FactorTF(float(x)))
        else:
            return None
    return FactorTF(-sign) * parts[0] * parts[1]


# ----------------------------------------------------------------- models
def binomial_factor(omega: float, nu: float, gain: float = 1.0) -> ImplicitTF:
    """The factor gain (1 + s/omega)^nu (principal branch).

    Parameters
    ----------
    omega : float
        Corner frequency in rad/s, > 0.
    nu : float
        Real exponent (nu = -0.5: the Davidson-Cole / Cole element).
    gain : float, default 1
        Static gain.

    Returns
    -------
    ImplicitTF
        The factor.

    Raises
    ------
    ValueError
        If omega <= 0 or a value is not finite.

    Notes
    -----
    Its step response for nu = -a < 0 is gain P(a, omega t) (regularized
    lower incomplete gamma); the branch cut is (-inf, -omega].

    References
    ----------
    Book §14.1 and §14.5 (irrational FO models); Book §12 (Oustaloup-type
    approximations of such factors).
    """
    w0 = check_real("omega", omega, gt=0.0)
    v = check_real("nu", nu)
    k = check_real("gain", gain)
    return ImplicitTF(lambda s: k * (1.0 + s / w0) ** v, f"{k:g}*(1 + s/{w0:g})^{v:g}")


def bounded_warburg(Rw: float, tau: float) -> ImplicitTF:
    """Finite-length Warburg impedance Rw tanh(sqrt(tau s)) / sqrt(tau s) (Book eq. (14.19)).

    Parameters
    ----------
    Rw : float
        Diffusion resistance, > 0 (the DC impedance).
    tau : float
        Diffusion time constant in s, > 0.

    Returns
    -------
    ImplicitTF
        Z_w(s); even in sqrt(s), so its only singularities are poles on the
        negative real axis at -(k - 1/2)^2 pi^2 / tau.

    Raises
    ------
    ValueError
        If Rw or tau is not finite and > 0.

    Notes
    -----
    For |sqrt(tau s)| -> inf, Z_w ~ Rw / sqrt(tau s) (semi-infinite
    Warburg); at s = 0 it is Rw (the removable singularity is handled).

    References
    ----------
    Book §14.5, eq. (14.19).
    """
    r = check_real("Rw", Rw, gt=0.0)
    tc = check_real("tau", tau, gt=0.0)

    def z(s: ComplexArray) -> ComplexArray:
        x = np.sqrt(tc * s)
        small = np.abs(x) < 1e-4
        safe = np.where(small, 1.0, x)
        out = np.where(small, 1.0 - x**2 / 3.0, np.tanh(safe) / safe)
        return np.asarray(r * out, dtype=complex)

    return ImplicitTF(z, f"{r:g} tanh(sqrt({tc:g} s))/sqrt({tc:g} s)")


def rc_line_impedance(R: float, C: float) -> FOTF:
    """Characteristic impedance sqrt(R/C) / sqrt(s) of a uniform R-C line (Book eq. (14.18)).

    Parameters
    ----------
    R, C : float
        Resistance and capacitance per unit length, > 0.

    Returns
    -------
    FOTF
        sqrt(R/C) s^-0.5 (an FOTF: the line is a half-order integrator).

    Raises
    ------
    ValueError
        If R or C is not finite and > 0.

    Notes
    -----
    The book prints (R/C)/sqrt(s); the square root is missing
    (docs/errata.md E14.8).

    References
    ----------
    Book §14.5, eq. (14.18); docs/errata.md E14.8.
    """
    r = check_real("R", R, gt=0.0)
    c = check_real("C", C, gt=0.0)
    return FOTF([math.sqrt(r / c)], [0.0], [1.0], [0.5])


def piezo_beam_tf(
    *,
    rhoA: float = 0.7245,
    EI: float = 22.2589,
    length: float = 1.3,
    Mt: float = 0.048,
    Ca: float = 1.5947e-3,
    x1: float = 8e-3,
    x2: float = 30e-3,
) -> ImplicitTF:
    """Tip acceleration over piezo voltage of the clamped beam (Book eq. (14.17), corrected).

    Parameters
    ----------
    rhoA : float, default 0.7245
        Mass per unit length in kg/m (Table 14.1's rho is already rho A).
    EI : float, default 22.2589
        Bending stiffness in N m^2.
    length : float, default 1.3
        Beam length L in m.
    Mt : float, default 0.048
        Tip mass in kg (the accelerometer, Table 14.3).
    Ca : float, default 1.5947e-3
        Actuator constant E_a d_31 w (t_a + t_b)/2 in N m/V (Table 14.2).
    x1, x2 : float, default 8e-3, 30e-3
        Ends of the piezo patch in m, 0 <= x1 < x2 <= length.

    Returns
    -------
    ImplicitTF
        G(s) = N(s)/D(s), N = Ca beta^2 [g(x1) - g(x2)],
        D = 2 rhoA [1 + cosh(beta L) cos(beta L)] - 2 beta Mt [cosh(beta L)
        sin(beta L) - cos(beta L) sinh(beta L)], beta^4 = -rhoA s^2 / EI.

    Raises
    ------
    ValueError
        If a parameter is not finite and positive or x1, x2 are not in
        order.

    Notes
    -----
    g(xi) = cosh bL cos b xi + sin bL sin b xi + sinh bL sin b xi - cosh bL
    cosh b xi + sin bL sinh b xi - cos bL cosh b xi + sinh bL sinh b xi +
    cos bL cos b xi (b = beta). N/D does not depend on which fourth root
    beta is taken. The model is undamped: G(j omega) is real, with poles at
    the natural frequencies 1.672, 10.618, 30.015, 59.285, 98.638 Hz, ...;
    |G(j 2 pi 0.1)| = 8.0026e-7 (m/s^2)/V. Its time responses oscillate
    forever: beyond a few periods the inversion warns that it is not
    reliable (use a fitted FOTF with added damping instead). Accurate while |beta L| < 300
    (frequencies below about 1e5 rad/s); beyond, cosh overflows.

    References
    ----------
    Book §14.4, eqs. (14.12)-(14.17) and Tables 14.1-14.3; docs/errata.md
    E14.6, E14.7.
    """
    ra = check_real("rhoA", rhoA, gt=0.0)
    ei = check_real("EI", EI, gt=0.0)
    ln = check_real("length", length, gt=0.0)
    mt = check_real("Mt", Mt, ge=0.0)
    ca = check_real("Ca", Ca)
    a1 = check_real("x1", x1, ge=0.0)
    a2 = check_real("x2", x2, gt=a1, le=ln)

    def g(b: ComplexArray, xi: float) -> ComplexArray:
        bl, bx = b * ln, b * xi
        return np.asarray(
            np.cosh(bl) * np.cos(bx)
            + np.sin(bl) * np.sin(bx)
            + np.sinh(bl) * np.sin(bx)
            - np.cosh(bl) * np.cosh(bx)
            + np.sin(bl) * np.sinh(bx)
            - np.cos(bl) * np.cosh(bx)
            + np.sinh(bl) * np.sinh(bx)
            + np.cos(bl) * np.cos(bx),
            dtype=complex,
        )

    def G(s: ComplexArray) -> ComplexArray:
        b = (-ra * s**2 / ei) ** 0.25
        bl = b * ln
        num = ca * b**2 * (g(b, a1) - g(b, a2))
        den = 2.0 * ra * (1.0 + np.cosh(bl) * np.cos(bl)) - 2.0 * b * mt * (
            np.cosh(bl) * np.sin(bl) - np.cos(bl) * np.sinh(bl)
        )
        return np.asarray(num / den, dtype=complex)

    return ImplicitTF(G, "piezo beam (14.17)")
