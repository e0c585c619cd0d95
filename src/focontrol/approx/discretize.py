"""Discretization of fractional-order operators s^alpha (Book §12.2, the paper §3, §5.4).

:func:`discretize` is the entry point; it keeps the registry of methods
(``_METHODS``), each a frozen dataclass of parameters with ``name``,
``order`` and a private ``_discretize``. Every method returns a
:class:`~focontrol.approx.DiscreteFilter`.

========================  ======================================================
method                    what it is
========================  ======================================================
``"gl"``                  Grünwald–Letnikov FIR, short memory (Book §12.2.1)
``"lubich"``              Lubich order-p FIR (fractional BDF-p weights)
``"sts"``                 the paper's sampling-time-scaling FIR, eqs. (23)–(34)
``"tustin-cfe"``          CFE of the (prewarped) Tustin operator (Book §12.2.2)
``"al-alaoui-cfe"``       CFE of the Al-Alaoui operator
``"irid"``                impulse-response-invariant Prony fit (Book §12.2.3)
``"srid"``                step-response-invariant Steiglitz–McBride fit
``"oustaloup-matched"``   Oustaloup filter mapped by z = exp(sT)
``"oustaloup-tustin"``    Oustaloup filter + prewarped Tustin (Book Example 4)
========================  ======================================================
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .._errors import AccuracyWarning, NumericalError
from .._typing import FloatArray
from .._validation import as_float_array, check_real
from ..lti import FOTF
from ._discrete_methods._base import DiscretizationMethod
from ._discrete_methods.cfe import AlAlaouiCFE, TustinCFE
from ._discrete_methods.fir import GL, STS, Lubich
from ._discrete_methods.invariant import IRID, SRID, irid_folpf
from ._discrete_methods.oustaloup import OustaloupMatched, OustaloupTustin
from ._filter_checks import pole_verdict
from .discrete_filter import DiscreteFilter

__all__ = [
    "GL",
    "IRID",
    "SRID",
    "STS",
    "AlAlaouiCFE",
    "DiscretizationMethod",
    "Lubich",
    "OustaloupMatched",
    "OustaloupTustin",
    "TustinCFE",
    "discretize",
    "discretize_methods",
    "irid_folpf",
]

_METHODS: dict[str, type[DiscretizationMethod]] = {
    cls.name: cls
    for cls in (
        GL,
        Lubich,
        STS,
        TustinCFE,
        AlAlaouiCFE,
        IRID,
        SRID,
        OustaloupMatched,
        OustaloupTustin,
    )
}

#: discretize() keyword -> dataclass field
_KW_TO_FIELD = {
    "memory": "memory",
    "N": "N",
    "prewarp": "prewarp",
    "order": "p",
    "wb": "wb",
    "wh": "wh",
    "L": "L",
}

#: orders above which the stability check (polynomial roots) is skipped
_MAX_ROOT_ORDER = 1200


def discretize_methods() -> tuple[str, ...]:
    """Names of the registered discretization methods, sorted.

    Returns
    -------
    tuple of str
        Keys accepted by ``discretize(..., method=...)``.

    References
    ----------
    Book §12.2.
    """
    return tuple(sorted(_METHODS))


def _make_method(method: Any, kwargs: dict[str, Any]) -> DiscretizationMethod:
    given = {k: v for k, v in kwargs.items() if v is not None}
    if isinstance(method, DiscretizationMethod):
        if given:
            names = ", ".join(sorted(given))
            raise ValueError(
                f"{names} must be set on the method instance, not passed to discretize "
                f"together with method={method!r}"
            )
        return method
    names = ", ".join(repr(n) for n in sorted(_METHODS))
    if not isinstance(method, str):
        raise TypeError(f"method must be one of {names} or a method instance; got {method!r}")
    if method not in _METHODS:
        raise ValueError(f"method must be one of {names}; got {method!r}")
    cls = _METHODS[method]
    fields = {}
    for key, value in given.items():
        field = _KW_TO_FIELD[key]
        if field not in cls.options:
            opts = ", ".join(k for k, f in _KW_TO_FIELD.items() if f in cls.options)
            raise ValueError(
                f"{key} is not an option of method {method!r} (its options: {opts or 'none'})"
            )
        fields[field] = value
    return cls(**fields)


def discretize(
    op: Any,
    dt: float,
    *,
    method: str | DiscretizationMethod,
    memory: float | None = None,
    N: int | None = None,
    prewarp: float | None = None,
    order: int | None = None,
    wb: float | None = None,
    wh: float | None = None,
    L: int | None = None,
    band: tuple[float, float] | None = None,
    rtol: float = 0.1,
) -> DiscreteFilter:
    """Discretize s^alpha (alpha > 0: D^alpha; alpha < 0: I^-alpha).

    Parameters
    ----------
    op : float, FOTF, model string or control.TransferFunction
        Order alpha of the operator s^alpha (alpha != 0), or a SISO FOTF
        b(s)/a(s) e^(-tau s): every term s^beta is discretized with the
        method (integer parts of beta by the method's own first-order
        operator: backward difference, Tustin or Al-Alaoui) and the terms
        are combined into one rational filter; the delay becomes
        z^-round(tau/dt).
    dt : float
        Sampling period T in seconds, dt > 0.
    method : str or DiscretizationMethod
        One of "al-alaoui-cfe", "gl", "irid", "lubich", "oustaloup-matched",
        "oustaloup-tustin", "srid", "sts", "tustin-cfe" (see the module
        table), or a method instance such as ``STS(memory=0.1)``.
    memory : float, optional
        FIR methods ("gl", "lubich", "sts"): memory length L in seconds,
        M = [L/dt] past samples (paper eq. (33)); must be >= dt.
    N : int, optional
        FIR methods: number M of past samples (default 1000) instead of
        ``memory``. IIR methods: order of the fit / continued fraction /
        Oustaloup filter, N >= 1 (defaults 5, 5, 5, 5, 8, 8).
    prewarp : float, optional
        "tustin-cfe", "al-alaoui-cfe", "oustaloup-tustin": prewarping
        frequency in rad/s, below the Nyquist frequency pi/dt.
    order : int, optional
        "lubich": order p = 1..6 of the generating function (default 2).
    wb, wh : float, optional
        ``"oustaloup-*"``: band edges in rad/s (defaults pi/(2 dt) * 1e-4 and
        pi/(2 dt)).
    L : int, optional
        "irid", "srid": number of response samples fitted (default 200).
    band : tuple of float, optional
        (w_lo, w_hi) in rad/s, 0 <= w_lo < w_hi, where the filter must be
        accurate: an AccuracyWarning is issued when the filter's
        ``valid_band`` does not cover it.
    rtol : float, default 0.1
        Relative tolerance |H(e^{j w dt}) / G(j w) - 1| <= rtol that defines
        the filter's ``valid_band`` (0.1: about 0.8 dB and 5.7 degrees).

    Returns
    -------
    DiscreteFilter
        Causal filter with sampling period dt; its ``target`` is alpha or
        the FOTF, and ``valid_band`` the measured band where it is accurate
        (for "tustin-cfe", N = 5, dt = 0.01, rtol = 0.1: (7.34, 141.9)
        rad/s for alpha = 0.5 and (7.86, 148.1) rad/s for alpha = -0.5,
        whose error at 0.1 rad/s is 84 %).

    Raises
    ------
    TypeError
        If ``op`` is not a real number or ``method`` not a string/instance.
    ValueError
        If dt <= 0, alpha is outside the method's range, an option does not
        belong to the method, memory < dt, N < 1, the prewarp frequency is
        not below Nyquist, wb >= wh, ``band`` is not 0 <= w_lo < w_hi or
        rtol is not in (0, 1).

    Warns
    -----
    AccuracyWarning
        If the produced filter is unstable (the pole outside the unit
        circle, its distance |z| - 1 and the growth time of its mode) or
        marginally stable with a pole on the unit circle other than z = 1;
        if ``band`` is not inside the filter's ``valid_band`` (with the
        largest error in ``band``); if an Oustaloup band reaches above
        Nyquist or an FOTF delay is not a multiple of dt. Poles at z = 1
        are integral action (integer integrators of the operator, exact in
        every method) and are never reported; poles cancelled by zeros
        (common factors of a combined FOTF) neither.
    NumericalError
        (raised) If an FOTF's combined coefficient form deviates by more
        than 1e-3 from the term-wise response (pole clusters of Oustaloup
        filters).

    Notes
    -----
    Ranges and accuracy: "gl" any alpha, order 1; "lubich" any alpha,
    order p; "sts" alpha in [-1, 1], order 1 (derivative, eqs. (33)–(34))
    and trapezoidal integral (eq. (23)); "tustin-cfe", "al-alaoui-cfe"
    alpha in [-1, 1]; "irid" |alpha| < 1; "srid" alpha in (-1, 0);
    ``"oustaloup-*"`` any alpha. FIR filters flatten below ~1/L rad/s
    (short memory); each method's band where it follows (j omega)^alpha is
    ``method.band(alpha, dt)``. Cost: O(M) for FIR weights, O(N^2) for
    the CFE, O(L N^2) per iteration for the fits.

    References
    ----------
    Book §12.2.1–§12.2.3, eq. (12.6), Table 12.1; the paper eqs. (23),
    (24), (32)–(34); docs/errata.md E12.1, E12.7, E12.8 and
    docs/errata.md P-14–P-16 (index j in eq. (34),
    0^0 := 0 at alpha = 1).

    Examples
    --------
    >>> f = discretize(0.5, 0.001, method="sts", memory=0.005)
    >>> f.length
    6
    """
    meth = _make_method(
        method,
        {"memory": memory, "N": N, "prewarp": prewarp, "order": order, "wb": wb, "wh": wh, "L": L},
    )
    d = check_real("dt", dt, gt=0.0)
    need = _check_band(band)
    tol = check_real("rtol", rtol, gt=0.0, lt=1.0)
    if isinstance(op, str) or type(op).__module__.startswith("control"):
        from ..lti._coerce import as_fotf

        op = as_fotf(op, "op")
    if isinstance(op, FOTF):
        meth.validate(d)
        filt = _discretize_fotf(op, meth, d)
        _report_stability(filt, meth)
        filt._set_target(op, tol)
        _report_band(filt, need)
        return filt
    if isinstance(op, (bool, np.bool_)) or not isinstance(
        op, (int, float, np.integer, np.floating)
    ):
        raise TypeError(f"op must be a real order alpha or an FOTF, got {type(op).__name__}")
    alpha = check_real("alpha", op)
    if not meth.alpha_ok(alpha):
        raise ValueError(
            f"alpha must be in {meth.describe_range()} for method {meth.name!r}, got {alpha:g}"
        )
    meth.validate(d)
    filt = meth._discretize(alpha, d)
    _report_stability(filt, meth)
    filt._set_target(alpha, tol)
    _report_band(filt, need)
    return filt


def _check_band(band: Any) -> tuple[float, float] | None:
    if band is None:
        return None
    b = as_float_array("band", band, ndim=1)
    if b.size != 2 or not 0.0 <= b[0] < b[1]:
        raise ValueError(
            f"band must be (w_lo, w_hi) in rad/s with 0 <= w_lo < w_hi, got {b.tolist()}"
        )
    return float(b[0]), float(b[1])


def _report_band(filt: DiscreteFilter, need: tuple[float, float] | None) -> None:
    """Warn when the requested band is not inside the measured valid band."""
    if need is None:
        return
    have = filt.valid_band
    lo, hi = need
    if have is not None and have[0] <= lo and hi <= have[1]:
        return
    wn = math.pi / filt.dt
    top = min(hi, wn)
    w = np.geomspace(max(lo, 1e-8 * wn), max(top, max(lo, 1e-8 * wn)), 200)
    err = filt.relative_error(w)
    k = int(np.argmax(err))
    got = "nowhere" if have is None else f"on {have[0]:.4g}–{have[1]:.4g} rad/s"
    above = f"; {hi:g} rad/s is above the Nyquist frequency {wn:.4g} rad/s" if hi > wn else ""
    warnings.warn(
        f"discretized filter ({filt.method}) is accurate to rtol = {filt.band_rtol:g} only "
        f"{got}, not on the requested band {lo:g}–{hi:g} rad/s: relative error "
        f"{err[k]:.3g} at {w[k]:.4g} rad/s{above}",
        AccuracyWarning,
        stacklevel=3,
    )


def _poly_power(p: FloatArray, n: int) -> FloatArray:
    out = np.ones(1)
    for _ in range(n):
        out = np.convolve(out, p)
    return out


def _term_filter(
    meth: DiscretizationMethod, beta: float, dt: float
) -> tuple[FloatArray, FloatArray, Any]:
    """(b, a) in z^-1 of the method's s^beta (any real beta) and a robust evaluator."""
    if beta == 0.0:
        return np.ones(1), np.ones(1), lambda z: np.ones_like(z)
    n, f = meth.split(beta)
    b = np.ones(1)
    a = np.ones(1)
    frac: DiscreteFilter | None = None
    if f != 0.0:
        frac = meth._discretize(f, dt)
        b, a = np.asarray(frac.b, dtype=float), np.asarray(frac.a, dtype=float)
    gb, ga = (np.asarray(v, dtype=float) for v in meth._generating(dt))
    if n:
        pb, pa = (ga, gb) if n < 0 else (gb, ga)
        b = np.convolve(b, _poly_power(pb, abs(n)))
        a = np.convolve(a, _poly_power(pa, abs(n)))

    def evaluate(z: Any) -> Any:
        zi = 1.0 / z
        g = np.polyval(gb[::-1], zi) / np.polyval(ga[::-1], zi)
        out = g**n if n else np.ones_like(z)
        return out * frac(z) if frac is not None else out

    return b, a, evaluate


def _combine(
    terms: list[tuple[float, FloatArray, FloatArray, int]],
) -> tuple[FloatArray, FloatArray]:
    """sum_i c_i z^-k_i b_i/a_i as one fraction P/Q (polynomials in z^-1)."""
    dens: list[FloatArray] = []
    for _, _, a, _ in terms:
        if not any(a.shape == d.shape and np.array_equal(a, d) for d in dens):
            dens.append(a)
    q = np.ones(1)
    for d in dens:
        q = np.convolve(q, d)
    p = np.zeros(1)
    for c, b, a, k in terms:
        rest = np.ones(1)
        used = False
        for d in dens:
            if not used and d.shape == a.shape and np.array_equal(d, a):
                used = True
                continue
            rest = np.convolve(rest, d)
        t = c * np.concatenate([np.zeros(k), np.convolve(b, rest)])
        if t.size > p.size:
            p = np.concatenate([p, np.zeros(t.size - p.size)])
        p[: t.size] += t
    return p, q


def _delay_steps(tau: float, dt: float) -> int:
    k = round(tau / dt)
    if abs(tau / dt - k) > 1e-9 * max(1.0, tau / dt):
        warnings.warn(
            f"delay {tau:g} s is not a multiple of dt = {dt:g} s; rounded to {k} samples",
            AccuracyWarning,
            stacklevel=4,
        )
    return int(k)


def _discretize_fotf(sys: FOTF, meth: DiscretizationMethod, dt: float) -> DiscreteFilter:
    cache: dict[float, tuple[FloatArray, FloatArray, Any]] = {}
    zgrid = np.exp(1j * np.logspace(-4, 0, 200) * 0.9 * math.pi)

    def side(poly: Any) -> tuple[FloatArray, FloatArray, Any]:
        terms = []
        ref = np.zeros(zgrid.shape, dtype=complex)
        for c, beta, tau in poly.terms():
            if beta not in cache:
                cache[beta] = _term_filter(meth, beta, dt)
            b, a, ev = cache[beta]
            k = _delay_steps(tau, dt) if tau else 0
            terms.append((c, b, a, k))
            ref += c * ev(zgrid) * zgrid ** (-k)
        p, q = _combine(terms)
        return p, q, ref

    pn, qn, ref_n = side(sys.num)
    pd, qd, ref_d = side(sys.den)
    k = _delay_steps(sys.delay, dt) if sys.delay else 0
    num = np.concatenate([np.zeros(k), np.convolve(pn, qd)])
    den = np.convolve(pd, qn)
    scale = float(np.max(np.abs(den)))
    if not abs(den[0]) > 1e-13 * scale:
        raise ValueError(
            "op must be a proper FOTF whose discretization is causal "
            "(the denominator's z^0 coefficient vanishes)"
        )
    filt = DiscreteFilter(num, den, dt, method=meth.name)
    ref = ref_n / ref_d * zgrid ** (-k)
    got = filt(zgrid)
    err = float(np.max(np.abs(got - ref) / np.maximum(np.abs(ref), 1e-300)))
    if not err <= 1e-3:
        raise NumericalError(
            f"discretize: the combined rational filter of this FOTF with method {meth.name!r} "
            f"is ill-conditioned (relative deviation {err:.1e} from the term-wise response); "
            "use a FIR method ('gl', 'lubich', 'sts') or fewer/lower-order terms"
        )
    return filt


def _report_stability(filt: DiscreteFilter, meth: DiscretizationMethod) -> None:
    if filt.is_fir or filt.order > _MAX_ROOT_ORDER:
        return
    a = filt.a
    if 2.0 * abs(a[0]) > float(np.sum(np.abs(a))):
        return  # diagonally dominant denominator: stable without root finding
    # poles of the method's first-order operator s ~ gb(z^-1)/ga(z^-1) (Tustin: z = -1)
    ga = np.asarray(meth._generating(filt.dt)[1], dtype=float)
    own = tuple(complex(r) for r in np.roots(ga)) if ga.size > 1 else ()
    msg = pole_verdict(filt, own) if filt.order else None
    if msg is not None:
        warnings.warn(msg, AccuracyWarning, stacklevel=3)
