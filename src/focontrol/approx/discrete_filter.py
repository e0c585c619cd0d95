"""Discrete-time filters: the result type of every discretization (Book Ch. 12).

A :class:`DiscreteFilter` is a causal rational transfer function in z^-1,

    H(z) = (b_0 + b_1 z^-1 + ... + b_m z^-m) / (1 + a_1 z^-1 + ... + a_n z^-n),

with a sampling period ``dt``. It is what :func:`focontrol.discretize`
returns for every method of Book §12.2 (FIR Grünwald–Letnikov filters, the
paper's sampling-time-scaling FIR, Tustin / Al-Alaoui continued fractions,
impulse- and step-response-invariant IIR fits, pole-zero-matched Oustaloup
filters). Long FIR filters are applied with the shared FFT kernel
:func:`focontrol.special.causal_convolve`; IIR filters with
``scipy.signal.lfilter``. ``stream()`` gives a one-sample-in/one-sample-out
object for real-time use (FIR: preallocated ring buffer; IIR: transposed
direct form II on Python floats), and ``sos()`` gives second-order sections
computed from the poles and zeros, not from the expanded polynomials.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .._errors import AccuracyWarning, NumericalError
from .._typing import ComplexArray, FloatArray
from .._validation import as_complex_array, as_float_array, check_real
from ..special.convolution import causal_convolve
from ._filter_checks import measured_band, relative_error

__all__ = [
    "DiscreteFilter",
    "FilterStream",
]

#: FIR filters longer than this are applied through the shared FFT kernel.
_FFT_TAPS = 48
#: above this order, roots of the expanded polynomials are not trusted for sos()
_SOS_ROOTS_ORDER = 24


def _trim_trailing(c: FloatArray) -> FloatArray:
    nz = np.flatnonzero(c)
    if nz.size == 0:
        return c[:1].copy()
    return c[: nz[-1] + 1].copy()


class DiscreteFilter:
    """Causal discrete-time rational filter H(z) = B(z^-1)/A(z^-1).

    Parameters
    ----------
    b : array_like
        Numerator coefficients in ascending powers of z^-1 (scipy's
        ``lfilter`` convention).
    a : array_like, default 1.0
        Denominator coefficients in ascending powers of z^-1; a[0] != 0.
        Both are divided by a[0], so the stored a[0] is 1.
    dt : float
        Sampling period in seconds, dt > 0.
    method : str, optional
        Label of the discretization that produced the filter (shown in the
        repr).

    Attributes
    ----------
    b, a : numpy.ndarray
        Read-only normalized coefficients (trailing zeros dropped).
    dt : float
        Sampling period.
    method : str or None
        Producing method.
    target : float, FOTF or None
        Continuous operator the filter discretizes: the order alpha of
        s^alpha or the FOTF (set by :func:`focontrol.discretize`; None for
        filters built directly).
    band_rtol : float or None
        Relative tolerance that defines :attr:`valid_band`.
    valid_band : tuple of float or None
        (w_lo, w_hi) in rad/s where |H(e^{j w dt}) / G(j w) - 1| <=
        ``band_rtol`` for the target G (w_lo = 0: accurate down to 1e-8 of
        the Nyquist frequency; None: no target, or accurate nowhere).

    Raises
    ------
    ValueError
        If dt <= 0, a[0] == 0, a coefficient is not finite or b is empty.

    Notes
    -----
    Instances are immutable and compare equal when b, a and dt are equal.
    Filters built with :meth:`from_zpk` keep their poles and zeros, so
    :meth:`poles`, :meth:`zeros`, :meth:`sos` and :meth:`frequency_response`
    use the factored form (accurate for the clustered real poles typical of
    fractional-order approximations); otherwise roots of the polynomials are
    used.

    References
    ----------
    Book §12.2 (discrete-time implementation of FO operators).

    Examples
    --------
    >>> f = DiscreteFilter([0.5, 0.5], [1.0], dt=0.1)
    >>> f.lfilter([1.0, 1.0, 1.0])
    array([0.5, 1. , 1. ])
    """

    __slots__ = ("_a", "_b", "_band", "_dt", "_method", "_rtol", "_sos", "_target", "_zpk")

    _b: FloatArray
    _a: FloatArray
    _dt: float
    _method: str | None
    _zpk: tuple[ComplexArray, ComplexArray, float] | None
    _sos: FloatArray | None
    _target: Any
    _rtol: float | None
    _band: tuple[float, float] | bool | None

    def __init__(
        self,
        b: Any,
        a: Any = 1.0,
        dt: float = 1.0,
        *,
        method: str | None = None,
    ) -> None:
        bb = as_float_array("b", np.atleast_1d(np.asarray(b, dtype=float)))
        aa = as_float_array("a", np.atleast_1d(np.asarray(a, dtype=float)))
        if bb.size == 0:
            raise ValueError("b must have at least one coefficient, got an empty array")
        if aa.size == 0 or aa[0] == 0.0:
            raise ValueError("a[0] must be non-zero (causal filter), got a = " + repr(aa.tolist()))
        d = check_real("dt", dt, gt=0.0)
        bb = _trim_trailing(bb / aa[0])
        aa = _trim_trailing(aa / aa[0])
        bb.setflags(write=False)
        aa.setflags(write=False)
        object.__setattr__(self, "_b", bb)
        object.__setattr__(self, "_a", aa)
        object.__setattr__(self, "_dt", d)
        object.__setattr__(self, "_method", method)
        object.__setattr__(self, "_zpk", None)
        object.__setattr__(self, "_sos", None)
        object.__setattr__(self, "_target", None)
        object.__setattr__(self, "_rtol", None)
        object.__setattr__(self, "_band", False)  # False: not computed yet

    def _set_target(self, target: Any, rtol: float) -> None:
        """Record the continuous operator (discretize); the band is measured lazily."""
        object.__setattr__(self, "_target", target)
        object.__setattr__(self, "_rtol", float(rtol))
        object.__setattr__(self, "_band", False)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_zpk(
        cls,
        z: Any,
        p: Any,
        k: float,
        dt: float,
        *,
        method: str | None = None,
    ) -> DiscreteFilter:
        """Build a filter from its z-plane zeros, poles and gain.

        Parameters
        ----------
        z, p : array_like
            Finite zeros and poles (complex ones in conjugate pairs),
            ``len(z) <= len(p)``.
        k : float
            Gain: H(z) = k prod(z - z_i) / prod(z - p_i).
        dt : float
            Sampling period, dt > 0.
        method : str, optional
            Label shown in the repr.

        Returns
        -------
        DiscreteFilter
            Filter that keeps the factored form for later use.

        Raises
        ------
        ValueError
            If there are more zeros than poles (non-causal) or the roots are
            not conjugate-symmetric.

        References
        ----------
        Book §12.2.2 (pole-zero matched discretization, ``c2d(...,'matched')``).
        """
        zz = as_complex_array("z", np.atleast_1d(np.asarray(z, dtype=complex)))
        pp = as_complex_array("p", np.atleast_1d(np.asarray(p, dtype=complex)))
        kk = check_real("k", k)
        if zz.size > pp.size:
            raise ValueError(
                f"z must not have more entries than p (causal filter), got {zz.size} > {pp.size}"
            )
        bd = kk * np.poly(zz) if zz.size else np.array([kk], dtype=complex)
        ad = np.poly(pp) if pp.size else np.array([1.0], dtype=complex)
        scale = max(1.0, float(np.max(np.abs(bd))), float(np.max(np.abs(ad))))
        if np.max(np.abs(bd.imag)) > 1e-9 * scale or np.max(np.abs(ad.imag)) > 1e-9 * scale:
            raise ValueError("z and p must be closed under complex conjugation")
        b = np.concatenate([np.zeros(pp.size - zz.size), bd.real])
        out = cls(b, ad.real, dt, method=method)
        object.__setattr__(out, "_zpk", (zz.copy(), pp.copy(), kk))
        return out

    @classmethod
    def from_control(cls, sys: Any, *, method: str | None = None) -> DiscreteFilter:
        """Build a filter from a discrete SISO ``control.TransferFunction``.

        Parameters
        ----------
        sys : control.TransferFunction
            Discrete-time (``sys.dt`` a positive number) SISO system in
            powers of z.
        method : str, optional
            Label shown in the repr.

        Returns
        -------
        DiscreteFilter
            The same transfer function in z^-1 form.

        Raises
        ------
        TypeError
            If ``sys`` is not a SISO transfer function.
        ValueError
            If ``sys`` is continuous, has an unspecified sampling time or is
            improper.

        References
        ----------
        python-control 0.10 ``TransferFunction`` (dt convention).
        """
        import control

        if not isinstance(sys, control.TransferFunction) or sys.ninputs != 1 or sys.noutputs != 1:
            raise TypeError(
                f"sys must be a SISO control.TransferFunction, got {type(sys).__name__}"
            )
        dt = sys.dt
        if dt is None or dt is True or not dt or dt <= 0:
            raise ValueError(f"sys must be discrete-time with a numeric dt > 0, got dt={dt!r}")
        num = np.atleast_1d(np.asarray(sys.num[0][0], dtype=float))
        den = np.atleast_1d(np.asarray(sys.den[0][0], dtype=float))
        num = np.trim_zeros(num, "f") if np.any(num) else num[-1:]
        den = np.trim_zeros(den, "f")
        if num.size > den.size:
            raise ValueError(
                "sys must be proper (causal), got numerator degree > denominator degree"
            )
        b = np.concatenate([np.zeros(den.size - num.size), num])
        return cls(b, den, float(dt), method=method)

    # ------------------------------------------------------------------ properties
    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("DiscreteFilter is immutable")

    @property
    def b(self) -> FloatArray:
        """Numerator coefficients in ascending powers of z^-1 (read-only)."""
        return self._b

    @property
    def a(self) -> FloatArray:
        """Denominator coefficients in ascending powers of z^-1, a[0] = 1."""
        return self._a

    @property
    def dt(self) -> float:
        """Sampling period in seconds."""
        return self._dt

    @property
    def method(self) -> str | None:
        """Name of the discretization that produced the filter, if any."""
        return self._method

    @property
    def target(self) -> Any:
        """Continuous operator discretized: order alpha (float), FOTF, or None."""
        return self._target

    @property
    def band_rtol(self) -> float | None:
        """Relative tolerance defining :attr:`valid_band` (None without a target)."""
        return self._rtol

    @property
    def valid_band(self) -> tuple[float, float] | None:
        """(w_lo, w_hi) in rad/s where the filter is within ``band_rtol`` of its target."""
        if self._band is False:
            band = None if self._rtol is None else self.accurate_band(self._rtol)
            object.__setattr__(self, "_band", band)
        return self._band  # type: ignore[return-value]

    @property
    def has_zpk(self) -> bool:
        """True when the filter keeps its poles and zeros (built by from_zpk)."""
        return self._zpk is not None

    @property
    def is_fir(self) -> bool:
        """True when the denominator is 1 (finite impulse response)."""
        return bool(self._a.size == 1)

    @property
    def order(self) -> int:
        """Number of delay elements, max(len(b), len(a)) - 1."""
        return int(max(self._b.size, self._a.size) - 1)

    @property
    def length(self) -> int:
        """Number of numerator taps, len(b) (the FIR length)."""
        return int(self._b.size)

    def __repr__(self) -> str:
        kind = "FIR" if self.is_fir else "IIR"
        lab = f"method={self._method!r}, " if self._method else ""
        return (
            f"DiscreteFilter({lab}{kind}, order={self.order}, dt={self._dt:g}, "
            f"b={_short(self._b)}, a={_short(self._a)})"
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, DiscreteFilter):
            return NotImplemented
        return (
            self._dt == other._dt
            and np.array_equal(self._b, other._b)
            and np.array_equal(self._a, other._a)
        )

    def __hash__(self) -> int:
        return hash((self._dt, self._b.tobytes(), self._a.tobytes()))

    # ------------------------------------------------------------------ analysis
    def zeros(self) -> ComplexArray:
        """Finite zeros in the z-plane.

        Returns
        -------
        numpy.ndarray
            Roots of z^m B(z^-1) (stored zeros for :meth:`from_zpk` filters).

        References
        ----------
        Book §12.2.
        """
        if self._zpk is not None:
            return self._zpk[0].copy()
        b = np.trim_zeros(self._b, "f")
        out: ComplexArray = np.roots(b).astype(complex) if b.size > 1 else np.zeros(0, complex)
        return out

    def poles(self) -> ComplexArray:
        """Poles in the z-plane (FIR filters: ``order`` poles at z = 0).

        Returns
        -------
        numpy.ndarray
            Roots of z^n A(z^-1), padded with poles at the origin up to
            ``order`` entries.

        References
        ----------
        Book §12.2.
        """
        if self._zpk is not None:
            return self._zpk[1].copy()
        p = np.roots(self._a).astype(complex) if self._a.size > 1 else np.zeros(0, complex)
        extra = self.order - p.size
        out: ComplexArray = np.concatenate([p, np.zeros(max(extra, 0), complex)])
        return out

    def gain(self) -> float:
        """Gain k of H(z) = k prod(z - z_i)/prod(z - p_i).

        Returns
        -------
        float
            The leading numerator coefficient over the leading denominator one.

        References
        ----------
        Book §12.2.
        """
        if self._zpk is not None:
            return float(self._zpk[2])
        nz = np.flatnonzero(self._b)
        return float(self._b[nz[0]]) if nz.size else 0.0

    def is_stable(self, *, tol: float = 0.0) -> bool:
        """Whether every pole lies strictly inside the unit circle.

        Parameters
        ----------
        tol : float, default 0.0
            Margin: require |p| < 1 - tol.

        Returns
        -------
        bool
            True for FIR filters and for IIR filters with max |p| < 1 - tol.

        Notes
        -----
        A denominator with |a_0| > sum_{j>=1} |a_j| is stable without root
        finding (the all-pole GL integrators); otherwise the roots are
        computed, O(order^3).

        References
        ----------
        Book §12.2 (stability of discretized operators).
        """
        if self.is_fir:
            return True
        if tol == 0.0 and self._zpk is None and 2.0 * abs(self._a[0]) > np.sum(np.abs(self._a)):
            # |a_0| > sum_{j>=1} |a_j|: A(z^-1) has no root with |z| >= 1 (no roots needed)
            return True
        return bool(np.max(np.abs(self.poles())) < 1.0 - tol)

    def dcgain(self) -> float:
        """Gain at z = 1 (zero frequency).

        Returns
        -------
        float
            sum(b)/sum(a); +-inf for a pole at z = 1.

        References
        ----------
        Book §12.2.
        """
        if self._zpk is not None and not self.is_fir:
            zz, pp, k = self._zpk
            if np.any(pp == 1.0):
                return math.inf
            return float(np.real(k * np.prod(1.0 - zz) / np.prod(1.0 - pp)))
        den = float(np.sum(self._a))
        num = float(np.sum(self._b))
        if den == 0.0:
            return math.copysign(math.inf, num) if num != 0 else math.nan
        return num / den

    def __call__(self, z: Any) -> Any:
        """Evaluate H at complex points z (array in, array out)."""
        zz = np.asarray(z, dtype=complex)
        return self._eval(zz)

    def _eval(self, z: Any) -> Any:
        if self._zpk is not None:
            zz, pp, k = self._zpk
            zc = z[..., None]
            num = np.prod(zc - zz, axis=-1) if zz.size else np.ones_like(z)
            den = np.prod(zc - pp, axis=-1) if pp.size else np.ones_like(z)
            return k * num / den
        zi = 1.0 / z
        return np.polyval(self._b[::-1], zi) / np.polyval(self._a[::-1], zi)

    def frequency_response(self, omega: Any) -> ComplexArray:
        """Complex response H(exp(j omega dt)).

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, >= 0 (values above the Nyquist
            frequency pi/dt alias).

        Returns
        -------
        numpy.ndarray
            Complex array with the shape of ``omega``.

        Raises
        ------
        ValueError
            If a frequency is negative or not finite.

        Notes
        -----
        Factored evaluation for filters with known poles and zeros, Horner
        in z^-1 otherwise: O(len(omega) * order).

        References
        ----------
        Book §12.2 (Bode comparisons of Figs. 12.4–12.5).
        """
        w = as_float_array("omega", omega, ndim=None)
        if np.any(w < 0):
            raise ValueError("omega must be >= 0 rad/s")
        out: ComplexArray = np.asarray(self._eval(np.exp(1j * w * self._dt)), dtype=complex)
        return out

    def relative_error(self, omega: Any) -> FloatArray:
        """Relative error of the frequency response against the target.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, >= 0.

        Returns
        -------
        numpy.ndarray
            |H(e^{j omega dt}) - G(j omega)| / |G(j omega)|, with G the
            continuous target ((j omega)^alpha for an order alpha, the
            FOTF's response otherwise); inf where either is not finite.

        Raises
        ------
        ValueError
            If the filter has no target (not built by
            :func:`focontrol.discretize`) or a frequency is negative.

        Notes
        -----
        Cost O(len(omega) * order) plus the target's evaluation.

        References
        ----------
        Book §12.2 (Bode comparisons of Figs. 12.4–12.5).
        """
        if self._target is None:
            raise ValueError(
                "relative_error needs the continuous target: this filter was not built by "
                "focontrol.discretize"
            )
        w = as_float_array("omega", omega, ndim=None)
        if np.any(w < 0):
            raise ValueError("omega must be >= 0 rad/s")
        return relative_error(self, self._target, w)

    def accurate_band(self, rtol: float = 0.1) -> tuple[float, float] | None:
        """Widest band where the filter follows its continuous target within rtol.

        Parameters
        ----------
        rtol : float, default 0.1
            Relative tolerance on the complex response, |H/G - 1| <= rtol
            (0.1 is about 0.8 dB and 5.7 degrees).

        Returns
        -------
        tuple of float or None
            (w_lo, w_hi) in rad/s; w_lo = 0 when accurate down to 1e-8 of
            the Nyquist frequency pi/dt, w_hi <= pi/dt. None when no
            frequency qualifies or the filter has no target.

        Raises
        ------
        ValueError
            If rtol is not in (0, 1).

        Notes
        -----
        Measured, not predicted: the error is evaluated on 401
        logarithmically spaced frequencies (50 per decade) from
        1e-8 pi/dt to pi/dt, the longest run within rtol is taken and its
        edges are refined to 0.07 % in frequency. Cost about 530
        evaluations of H (O(order) each) and of the target.

        References
        ----------
        Book §12.2 (frequency-domain comparison of discretizations with
        (j omega)^alpha, Figs. 12.4–12.5).
        """
        r = check_real("rtol", rtol, gt=0.0, lt=1.0)
        if self._target is None:
            return None
        return measured_band(self, self._target, r)

    # ------------------------------------------------------------------ conversion
    def to_control(self) -> Any:
        """Convert to a discrete ``control.TransferFunction``.

        Returns
        -------
        control.TransferFunction
            Same H in powers of z, with ``dt`` set.

        References
        ----------
        python-control 0.10 ``TransferFunction``; Book §12.2.2 (``c2d``).
        """
        import control

        n = max(self._b.size, self._a.size)
        num = np.concatenate([self._b, np.zeros(n - self._b.size)])
        den = np.concatenate([self._a, np.zeros(n - self._a.size)])
        return control.TransferFunction(num, den, self._dt)

    def sos(self) -> FloatArray:
        """Second-order sections [b0, b1, b2, 1, a1, a2] from poles and zeros.

        Returns
        -------
        numpy.ndarray, shape (n_sections, 6)
            Sections whose cascade equals H (scipy ``sosfilt`` format).

        Warns
        -----
        AccuracyWarning
            If the cascade differs from the polynomial form by more than
            1e-8 relative on the unit circle, or the poles and zeros would
            come from roots of polynomials of degree > 24 (long FIR or
            all-pole filters: use their direct form instead).

        Notes
        -----
        Poles and zeros come from :meth:`from_zpk` when known, from the
        roots of the polynomials otherwise; they are paired nearest-first by
        ``scipy.signal.zpk2sos``. Cost O(order^3) for the roots.

        References
        ----------
        Book §12.2; scipy.signal.zpk2sos.
        """
        import scipy.signal as ssig
        if self._sos is not None:
            return self._sos.copy()
        z = self.zeros()
        p = self.poles()
        k = self.gain()
        # zpk2sos pads with roots at the origin; all orders are kept consistent.
        n = max(z.size, p.size, 1)
        z = np.concatenate([z, np.zeros(n - z.size)])
        p = np.concatenate([p, np.zeros(n - p.size)])
        sos: FloatArray = np.asarray(ssig.zpk2sos(z, p, k, pairing="nearest"), dtype=float)
        # mid-band points: never exactly z = 1 or z = -1, where integrators and
        # Tustin differentiators put their poles (the check would compare two
        # rounding-level infinities there)
        w = (np.arange(64) + 0.5) * (math.pi / self._dt / 64)
        zz = np.exp(1j * w * self._dt)
        h_ref = self._eval(zz)
        h_sos = np.ones_like(zz)
        zi = 1.0 / zz
        for s in sos:
            h_sos *= (s[0] + s[1] * zi + s[2] * zi**2) / (s[3] + s[4] * zi + s[5] * zi**2)
        err = float(np.max(np.abs(h_sos - h_ref)) / max(float(np.max(np.abs(h_ref))), 1e-300))
        if not np.isfinite(err):
            raise NumericalError("sos(): second-order sections are not finite")
        if self._zpk is None and n > _SOS_ROOTS_ORDER:
            err = max(err, 1.0)
        if err > 1e-8:
            warnings.warn(
                f"sos() cascade differs from the transfer function by {err:.1e} (relative); "
                "the polynomial roots are inaccurate for this filter",
                AccuracyWarning,
                stacklevel=2,
            )
        sos.setflags(write=False)
        object.__setattr__(self, "_sos", sos)
        return sos.copy()

    # ------------------------------------------------------------------ filtering
    def lfilter(self, x: Any) -> FloatArray:
        """Filter a sampled signal (zero initial state).

        Parameters
        ----------
        x : array_like, shape (..., n)
            Input samples at t_k = k dt; filtered along the last axis.

        Returns
        -------
        numpy.ndarray, shape (..., n)
            Output samples.

        Raises
        ------
        ValueError
            If ``x`` contains non-finite values.

        Notes
        -----
        FIR filters longer than 48 taps go through the shared FFT kernel
        :func:`focontrol.special.causal_convolve` (O(n log n)). IIR filters
        with known poles and zeros (:meth:`from_zpk`) run as second-order
        sections: the expanded polynomials of Oustaloup-type filters, whose
        poles cluster near z = 1, lose all accuracy at low frequency (the
        DC gain can even change sign). Other filters use
        ``scipy.signal.lfilter`` (O(n * order)).

        References
        ----------
        Book §12.2.1 (FIR filters), §12.2.3 (IIR filters).
        """
        import scipy.signal as ssig
        xx = as_float_array("x", x, ndim=None)
        if xx.ndim == 0:
            xx = xx.reshape(1)
        if self.is_fir and self._b.size > _FFT_TAPS:
            y: FloatArray = causal_convolve(self._b, xx)
            return y
        if self._zpk is not None and not self.is_fir:
            ys: FloatArray = ssig.sosfilt(self.sos(), xx, axis=-1)
            return ys
        out: FloatArray = ssig.lfilter(self._b, self._a, xx, axis=-1)
        return out

    def sosfilt(self, x: Any) -> FloatArray:
        """Filter a signal with the second-order-section cascade.

        Parameters
        ----------
        x : array_like, shape (..., n)
            Input samples; filtered along the last axis.

        Returns
        -------
        numpy.ndarray
            Output of ``scipy.signal.sosfilt(self.sos(), x)``.

        References
        ----------
        Book §12.2; scipy.signal.sosfilt.
        """
        import scipy.signal as ssig
        xx = as_float_array("x", x, ndim=None)
        out: FloatArray = ssig.sosfilt(self.sos(), xx, axis=-1)
        return out

    def stream(self) -> FilterStream:
        """Streaming realization: one sample in, one sample out.

        Returns
        -------
        FilterStream
            Object with ``step(x) -> y`` and ``reset()``; its output equals
            :meth:`lfilter` on the same samples.

        Notes
        -----
        FIR: doubled ring buffer with precomputed views, one dot product per
        sample, O(length). IIR: transposed direct form II on Python floats,
        O(order), per second-order section for filters with known poles
        and zeros (as :meth:`lfilter`). No array is allocated per call.

        References
        ----------
        Book §12.2.
        """
        return FilterStream(self)


class FilterStream:
    """One-sample-in, one-sample-out realization of a :class:`DiscreteFilter`.

    Parameters
    ----------
    filt : DiscreteFilter
        Filter to realize.

    Notes
    -----
    FIR filters keep their last ``length`` inputs in a buffer of twice that
    size (every sample is written twice), so the current window is always a
    contiguous slice; the slices are created once, at construction. IIR
    filters keep the transposed-direct-form-II state as a list of floats,
    the same recursion as ``scipy.signal.lfilter`` (per second-order
    section, as ``scipy.signal.sosfilt``, for filters with known poles).

    References
    ----------
    Book §12.2.
    """

    __slots__ = (
        "_a",
        "_b",
        "_buf",
        "_fir",
        "_m",
        "_pos",
        "_rev",
        "_sos",
        "_state",
        "_views",
        "filter",
    )

    def __init__(self, filt: DiscreteFilter) -> None:
        self.filter = filt
        self._fir = filt.is_fir
        self._sos: list[tuple[float, ...]] = []
        if self._fir:
            m = filt.length
            self._m = m
            self._rev = np.ascontiguousarray(filt.b[::-1], dtype=float)
            self._buf = np.zeros(2 * m)
            # window ending at position p holds x_{k-m+1} ... x_k
            self._views = [self._buf[p + 1 : p + 1 + m] for p in range(m)]
            self._pos = 0
            self._state: list[float] = []
            self._b: list[float] = []
            self._a: list[float] = []
        elif filt.has_zpk:
            sos = filt.sos()
            self._sos = [tuple(float(v) for v in row) for row in sos]
            self._state = [0.0] * (2 * len(self._sos))
            self._b = []
            self._a = []
            self._m = 0
            self._pos = 0
        else:
            n = filt.order + 1
            self._b = [float(v) for v in np.concatenate([filt.b, np.zeros(n - filt.b.size)])]
            self._a = [float(v) for v in np.concatenate([filt.a, np.zeros(n - filt.a.size)])]
            self._state = [0.0] * (n - 1)
            self._m = n
            self._pos = 0

    def reset(self, x0: float = 0.0) -> None:
        """Clear the state, or set the steady state for a constant input x0.

        Parameters
        ----------
        x0 : float, default 0.0
            Input value assumed held forever before the next call.

        Returns
        -------
        None

        References
        ----------
        scipy.signal.lfilter_zi (steady state of transposed direct form II).
        """
        import scipy.signal as ssig
        v = float(x0)
        if self._fir:
            self._buf[:] = v
            self._pos = 0
            return
        if v == 0.0 or not self._state:
            self._state = [0.0] * len(self._state)
            return
        if self._sos:
            zi = ssig.sosfilt_zi(np.asarray(self._sos)) * v
            self._state = [float(s) for s in zi.ravel()]
            return
        zi = ssig.lfilter_zi(self._b, self._a) * v
        self._state = [float(s) for s in zi]

    def step(self, x: float) -> float:
        """Push one input sample and return the output sample.

        Parameters
        ----------
        x : float
            Input sample.

        Returns
        -------
        float
            Output sample.

        References
        ----------
        Book §12.2.
        """
        if self._fir:
            p = self._pos
            buf = self._buf
            buf[p] = x
            buf[p + self._m] = x
            y = float(self._rev.dot(self._views[p]))
            p += 1
            self._pos = 0 if p == self._m else p
            return y
        if self._sos:
            z = self._state
            y = x
            i = 0
            for b0, b1, b2, _, a1, a2 in self._sos:
                u = y
                y = b0 * u + z[i]
                z[i] = b1 * u - a1 * y + z[i + 1]
                z[i + 1] = b2 * u - a2 * y
                i += 2
            return y
        b = self._b
        a = self._a
        z = self._state
        y = b[0] * x + (z[0] if z else 0.0)
        n = len(z)
        for i in range(n - 1):
            z[i] = b[i + 1] * x + z[i + 1] - a[i + 1] * y
        if n:
            z[n - 1] = b[n] * x - a[n] * y
        return y


def _short(c: FloatArray) -> str:
    if c.size <= 6:
        return "[" + ", ".join(f"{v:.6g}" for v in c) + "]"
    head = ", ".join(f"{v:.6g}" for v in c[:3])
    return f"[{head}, ... ({c.size} coefficients)]"
