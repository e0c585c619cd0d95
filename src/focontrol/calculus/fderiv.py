"""Fractional derivatives and integrals of sampled signals (Book Ch. 2, §13.1.2).

:func:`fderiv` evaluates the Riemann–Liouville (Grünwald–Letnikov) and Caputo
derivatives of order alpha > 0, and the Riemann–Liouville integrals (alpha < 0),
of samples on the uniform grid t_k = k h: Lubich's fractional BDF formulas of
order p = 1..6 (p = 1 is the GL formula of Book eqs. (2.33)–(2.36), (13.11)),
with Lubich's starting weights, the Caputo correction of Book eq. (2.13), the
L1 scheme, and the short-memory principle of Book eqs. (2.39)–(2.41). Every
sum goes through the shared FFT kernel :func:`focontrol.special.causal_convolve`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.special as sps

from .._errors import AccuracyWarning
from .._typing import ComplexArray, FloatArray
from .._validation import _numeric_array, check_int, check_option, check_real
from ..special.convolution import causal_convolve
from ..special.weights import _lubich_mixed
from . import _starting

__all__ = [
    "fderiv",
]

_KINDS = ("caputo", "l1", "rl")
_STARTING = ("lubich", "none")
_MAX_ORDER = 6
#: Condition number of the starting system above which AccuracyWarning is raised.
_COND_WARN = 1e8
#: Largest |alpha|: beyond it the weights (about 2^|alpha|) cancel or overflow.
_MAX_ALPHA = 50.0
#: Largest |log10(h**-alpha)| (the step factor must stay a normal double).
_MAX_LOG10_SCALE = 300.0


def fderiv(
    y: Any,
    h: float,
    alpha: float,
    *,
    kind: str = "rl",
    order: int = 1,
    memory: float | None = None,
    starting: str = "lubich",
    exponents: Any = None,
    y0: Any = None,
) -> FloatArray | ComplexArray:
    """Fractional derivative or integral of uniformly sampled data.

    Parameters
    ----------
    y : array_like, shape (N,) or (..., N)
        Samples y_k = y(k h), k = 0..N-1, along the last axis; real or complex,
        finite. The sample at t_0 = 0 counts (docs/conventions.md).
    h : float
        Step, h > 0.
    alpha : float
        Order: alpha > 0 a derivative, alpha < 0 the integral of order
        -alpha, alpha = 0 returns a copy of y. Finite, ``|alpha| <= 50``,
        and ``|alpha log10(h)| <= 300`` so that h**-alpha is a double.
    kind : {"rl", "caputo", "l1"}, default "rl"
        ``"rl"``: Riemann–Liouville (= Grünwald–Letnikov) operator with lower
        terminal 0. ``"caputo"``: Caputo derivative, computed as the RL
        derivative of y minus its Taylor polynomial of degree ceil(alpha) - 1
        at 0 (Book eq. (2.13)); for alpha < 0 identical to "rl". ``"l1"``: the
        L1 scheme for the Caputo derivative, 0 < alpha < 1 only, order 2 -
        alpha (``order`` must be 1, ``starting``/``exponents``/``y0`` are not
        used).
    order : int, default 1
        Order p of Lubich's fractional BDF formula, 1 <= p <= 6; p = 1 is the
        plain GL formula (Book eq. (2.34)).
    memory : float, optional
        Short-memory length L in seconds (Book eq. (2.39)): at t_n the sum
        runs over the window [t_n - L, t_n] only, i.e. the weights
        w_0..w_M with M = round(L / h) (L1: the M intervals of the window).
        ``memory >= h`` is required. None (default) keeps the full memory.
    starting : {"lubich", "none"}, default "lubich"
        ``"lubich"`` adds Lubich's starting weights so that the formula is
        exact for 1, t, ..., t^(p-2) (and for t^nu, nu in ``exponents``); this
        is what makes order p > 1 hold for smooth y with y(0) != 0. ``"none"``
        uses the plain convolution quadrature. Has no effect for p = 1
        without ``exponents``.
    exponents : sequence of float, optional
        Extra powers nu > 0 (distinct from each other and from 0..p-2) for
        which the starting weights make the formula exact, e.g. ``[0.5]`` for
        y = sqrt(t) g(t). Needs ``starting="lubich"``. With ``order=1`` the
        constant joins the basis (every t^nu vanishes at t_0, so it alone
        could not be fitted to the first samples). Keep the set small: the
        starting system is a Vandermonde-like matrix whose conditioning grows
        quickly (AccuracyWarning above cond 1e8; e.g. 2e8 for p = 6 with
        four extra exponents).
    y0 : array_like, optional
        For ``kind="caputo"`` only: the initial values y^(k)(0), k = 0..m-1
        with m = ceil(alpha), along the last axis (shape (k,) or y.shape[:-1]
        + (k,), k >= m; only the first m are used; a scalar when m = 1).
        Default: y^(0)(0) = y[..., 0], and for m >= 2 the derivatives are
        estimated from the interpolant in 1, t, ..., t^(m-2+p) and the
        powers listed in ``exponents`` through as many first samples
        (accuracy O(h^p) for the highest one when every power below
        m - 1 + p is listed or an integer).

    Returns
    -------
    d : numpy.ndarray, shape like y
        Approximations of D^alpha y(t_k); float64 for real y, complex128 for
        complex y. Value at t_0: 0 for integrals (alpha < 0, exact); for
        non-integer alpha > 0 the formula's own value ``h^-alpha w_0 z_0``
        (z = y for "rl", z = y - Taylor polynomial for "caputo", so 0 for
        Caputo with the default y0). The true RL value there is infinite when
        y(0) != 0; use d[..., 1:] when that matters. For integer alpha with
        the starting correction active the value at t_0 is a one-sided
        difference, exact for polynomials of degree <= p - 2.

    Raises
    ------
    TypeError
        If y is not numeric, or h, alpha, memory, order, kind, starting,
        exponents or y0 has the wrong type.
    ValueError
        If alpha, h or memory is not finite, ``|alpha| > 50`` or h**-alpha is
        outside the double range, h <= 0, memory < h, order is
        outside 1..6, kind or starting is unknown, y is 0-D or contains
        non-finite values, kind="l1" with alpha outside (0, 1) or order != 1,
        exponents are not > 0 or not distinct, or y0 has the wrong shape or is
        given for another kind.

    Notes
    -----
    Accuracy (error at fixed t > 0, h -> 0; constants grow as t -> 0):

    * ``"rl"``/``"caputo"``, order p, ``starting="lubich"``: O(h^p) for y
      smooth on [0, T] (any Taylor series at 0), whatever y(0), y'(0), ...;
      for y = sum_i c_i t^(nu_i) + smooth with the non-integer nu_i listed in
      ``exponents``, also O(h^p). A non-integer power t^nu that is not listed
      limits the error to O(h^(nu + 1)) (Lubich 1986, Thm. 2.4). Observed in
      the tests for alpha in {0.3, 0.5, 0.7, 1.5, -0.5, -1.5} and p = 1..6.
    * ``starting="none"``: O(h^min(p, nu + 1)) where y ~ t^nu at 0, so O(h)
      when y(0) != 0 and O(h^p) only when y vanishes to order p - 1 at 0.
    * ``"caputo"`` with estimated derivatives (alpha > 1): the estimate of
      y^(m-1)(0) is O(h^p), so the order p is kept (an unlisted power
      t^nu, m - 1 < nu < m - 1 + p, limits it to O(h^(nu - m + 1))); pass
      exact values in ``y0`` when they are known.
    * ``"l1"``: O(h^(2 - alpha)) for y in C^2[0, T].
    * Short memory: the truncation error of the continuous operator obeys
      Book eq. (2.40), ``|error| <= M_y L^-alpha / |Gamma(1 - alpha)|`` for
      |y| <= M_y and t >= L (the discrete GL tail obeys it exactly for
      0 < alpha < 1); choose L by eq. (2.41). Full order p holds for
      t_n <= L.

    Round-off: the GL sum cancels, so the result carries about eps h^-alpha
    sum_j |w_j| max|y| (as any GL code; FFT adds a factor of order
    sqrt(log N)). The starting residuals are differences of numbers of size
    n^(q-alpha); where they drop below their rounding level they are set to
    zero, so noise in the first samples is not amplified (measured, y = e^t,
    alpha = +-0.5: error 4e-12 at N = 10^6 for p = 6). Noisy first samples
    (beyond rounding) still enter the correction through the interpolant of
    y_0..y_s: high p with noisy data is not advisable.

    Complexity: O(N log N) time and O(N) memory (the starting correction adds
    p - 1 (+ len(exponents)) convolutions of length N).

    References
    ----------
    Book §2.1.3–§2.1.5, eqs. (2.9)–(2.15) (RL, Caputo, GL; (2.15) with the
    denominator Gamma(k+1-alpha), docs/errata.md E1.2); §2.2.2, eqs.
    (2.33)–(2.36), (2.39)–(2.42); §13.1.2, eqs. (13.11)–(13.13) (Caputo
    (13.13) corrected per docs/errata.md E13.1; unlike ``glfdiff`` the value
    at t_0 is not forced to 0). C. Lubich, "Discretized fractional calculus",
    SIAM J. Math. Anal. 17 (1986) 704–719 (order-p formulas and starting
    weights). L1 scheme: K. Oldham and J. Spanier, The Fractional Calculus
    (1974), §8.2.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 1001)
    >>> d = fderiv(t, t[1], 0.5, order=3)   # exact for 1 and t: D^0.5 t = t^0.5 / Gamma(1.5)
    >>> bool(abs(d[-1] - 1 / 0.886226925452758) < 1e-12)
    True
    """
    a = check_real("alpha", alpha)
    step = check_real("h", h, gt=0.0)
    _check_order_range(a, step)
    knd = check_option("kind", kind, _KINDS)
    p = check_int("order", order, ge=1, le=_MAX_ORDER)
    st = check_option("starting", starting, _STARTING)
    mem = _check_memory(memory, step)
    exps = _check_exponents(exponents, p)
    if exps and st == "none":
        raise ValueError("exponents need starting='lubich', got starting='none'")
    arr = _check_samples(y)
    if knd == "l1":
        if not (0.0 < a < 1.0) and a != 0.0:
            raise ValueError(f"alpha must be in (0, 1) for kind='l1', got {a:g}")
        if p != 1:
            raise ValueError(f"order must be 1 for kind='l1' (order 2 - alpha), got {p}")
        if exps:
            raise ValueError("exponents are not used by kind='l1'")
    if y0 is not None and knd != "caputo":
        raise ValueError(f"y0 is only used with kind='caputo', got kind={knd!r}")
    n = arr.shape[-1]
    if a == 0.0 or n == 0:
        out0: FloatArray | ComplexArray = arr.copy()
        return out0
    m_taylor = math.ceil(a) if (knd == "caputo" and a > 0) else 0
    d0 = _check_y0(y0, arr, m_taylor) if y0 is not None else None
    if knd == "l1":
        res_l1: FloatArray | ComplexArray = _l1(arr, step, a, mem)
        return res_l1
    z = arr
    if m_taylor > 0:
        coef = d0 if d0 is not None else _taylor_estimate(arr, step, m_taylor, p, exps)
        tt = np.arange(n, dtype=np.float64) * step
        poly = np.zeros_like(arr)
        for k in range(m_taylor - 1, -1, -1):  # Horner in t
            poly = poly * tt + coef[..., k : k + 1]
        z = arr - poly
    res: FloatArray | ComplexArray = _lubich(z, step, a, p, mem, exps, use_start=st == "lubich")
    return res


def _check_order_range(a: float, h: float) -> None:
    """Reject orders whose weights or step factor h**-alpha leave the double range."""
    if abs(a) > _MAX_ALPHA:
        raise ValueError(
            f"alpha must satisfy |alpha| <= {_MAX_ALPHA:g}, got {a:g}: the weights of an "
            "order-alpha formula grow like 2^|alpha| (alternating in sign for derivatives), "
            "so larger orders cancel to round-off or overflow"
        )
    log10_scale = -a * math.log10(h)
    if abs(log10_scale) > _MAX_LOG10_SCALE:
        raise ValueError(
            f"alpha = {a:g} with h = {h:g}: the step factor h**-alpha = 10^{log10_scale:.0f} "
            f"is outside the double range; |alpha * log10(h)| must be <= {_MAX_LOG10_SCALE:g}"
        )


def _check_memory(memory: Any, h: float) -> int | None:
    """Number M of past steps kept (weights w_0..w_M), or None for full memory."""
    if memory is None:
        return None
    L = check_real("memory", memory, gt=0.0)
    if h * (1.0 - 1e-12) > L:
        raise ValueError(f"memory must be >= h = {h:g} (one step), got {L:g}")
    return max(1, round(L / h))


def _check_exponents(exponents: Any, order: int) -> list[float]:
    if exponents is None:
        return []
    try:
        raw = np.asarray(exponents)
    except Exception as exc:  # pragma: no cover - numpy raises many kinds
        raise TypeError("exponents must be a sequence of real numbers") from exc
    if raw.dtype == object or raw.dtype.kind not in "iuf":
        raise TypeError(f"exponents must be a sequence of real numbers, got dtype {raw.dtype}")
    arr = np.atleast_1d(raw).astype(np.float64)
    if arr.ndim != 1:
        raise ValueError(f"exponents must be 1-dimensional, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"exponents must be finite and > 0, got {arr.tolist()}")
    allv = np.concatenate([np.arange(max(order - 1, 1), dtype=np.float64), arr])
    diffs = np.abs(allv[:, None] - allv[None, :]) + np.eye(allv.size)
    if allv.size > 1 and np.min(diffs) < 1e-6:
        raise ValueError(
            "exponents must be distinct from each other and from the integer powers "
            f"0..{order - 2} already corrected, got {arr.tolist()}"
        )
    return [float(e) for e in arr]


def _check_samples(y: Any) -> Any:
    arr = _numeric_array("y", y)
    if arr.ndim < 1:
        raise ValueError(
            f"y must be at least 1-dimensional (samples along the last axis), got shape {arr.shape}"
        )
    arr = arr.astype(np.complex128 if arr.dtype.kind == "c" else np.float64)
    if not np.all(np.isfinite(arr)):
        raise ValueError("y must contain only finite values")
    return arr


def _check_y0(y0: Any, y: Any, m: int) -> Any:
    """Taylor coefficients y^(k)(0) / k!, k < m, shape y.shape[:-1] + (m,)."""
    raw = np.asarray(y0)
    if raw.dtype == object or raw.dtype.kind not in "biufc":
        raise TypeError(f"y0 must be numeric, got array of dtype {raw.dtype}")
    if m == 0:
        return np.zeros((*y.shape[:-1], 0), dtype=y.dtype)
    arr = np.atleast_1d(raw).astype(np.result_type(raw, y.dtype, np.float64))
    if not np.all(np.isfinite(arr)):
        raise ValueError("y0 must contain only finite values")
    lead = y.shape[:-1]
    ok = arr.shape[-1] >= m and (arr.ndim == 1 or arr.shape[:-1] == lead)
    if not ok:
        raise ValueError(
            f"y0 must have shape ({m},) or {(*lead, m)} (m = ceil(alpha) initial "
            f"values y^(k)(0)), got {arr.shape}"
        )
    arr = np.broadcast_to(arr[..., :m], (*lead, m))
    fact = np.array([math.factorial(k) for k in range(m)], dtype=np.float64)
    return arr / fact


def _taylor_estimate(y: Any, h: float, m: int, p: int, exps: list[float]) -> Any:
    """Estimated y^(k)(0)/k!, k < m, from the first samples.

    Fits 1, t, ..., t^(m-2+p) and the listed non-integer powers t^nu through
    as many samples (a generalized Taylor expansion at 0), so that a t^nu term
    does not leak into the integer coefficients: the highest one is O(h^p).
    """
    n = y.shape[-1]
    powers = [float(k) for k in range(m - 1 + p)]
    powers += [e for e in exps if min(abs(e - q) for q in powers) > 1e-6]
    npts = max(1, min(n, len(powers)))
    nodes = np.arange(npts, dtype=np.float64)
    pw = np.asarray(powers[:npts])
    with np.errstate(divide="ignore"):
        V = np.where(pw[None, :] == 0.0, 1.0, nodes[:, None] ** pw[None, :])  # 0^0 = 1
    c = np.linalg.solve(V, np.moveaxis(y[..., :npts], -1, 0).reshape(npts, -1))
    c = np.moveaxis(c.reshape((npts, *y.shape[:-1])), 0, -1)
    out = np.zeros((*y.shape[:-1], m), dtype=y.dtype)
    k = min(m, npts)
    out[..., :k] = c[..., :k] / h ** np.arange(k)
    out[..., 0] = y[..., 0]
    return out


def _lubich(
    z: Any,
    h: float,
    a: float,
    p: int,
    mem: int | None,
    exps: list[float] | None,
    *,
    use_start: bool,
) -> Any:
    """Lubich order-p RL operator of the samples z with optional starting weights."""
    n = z.shape[-1]
    w = _lubich_mixed(a, a, n, p)
    wk = w if mem is None else w[: mem + 1]
    u = causal_convolve(wk, z, n)
    extra = exps or []
    size = min(_starting.basis_size(p, extra), n) if use_start else 0
    if size > 0:
        V, R = _starting.starting_system(a, p, n, extra, w, size)
        cond = np.linalg.cond(V)
        if cond > _COND_WARN:
            import warnings

            warnings.warn(
                f"starting-weight system is ill-conditioned (cond = {cond:.2e}); "
                "use fewer or better separated exponents",
                AccuracyWarning,
                stacklevel=3,
            )
        first = z[..., :size].reshape(-1, size)
        g = np.linalg.solve(V.T, first.T).T  # coefficients of the interpolant
        corr = (g @ R).reshape(z.shape)
        if mem is not None:
            corr[..., mem + 1 :] = 0.0
        u = u + corr
    out = u * h ** (-a)
    if a < 0:
        out[..., 0] = 0.0
    return out


def _l1(y: Any, h: float, a: float, mem: int | None) -> Any:
    """L1 scheme for the Caputo derivative, 0 < a < 1."""
    n = y.shape[-1]
    j = np.arange(n, dtype=np.float64)
    b = (j + 1.0) ** (1.0 - a) - j ** (1.0 - a)
    if mem is not None:
        b = b[:mem]
    dy = np.zeros_like(y)
    dy[..., 1:] = np.diff(y, axis=-1)
    out = causal_convolve(b, dy, n) * (h ** (-a) * float(sps.rgamma(2.0 - a)))
    return out
