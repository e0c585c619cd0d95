"""Rational fits to frequency-response data (Book §12.3).

``fit_frequency`` is the focontrol counterpart of MATLAB's ``invfreqs`` and
``invfreqz`` as the book uses them (§12.3.1-§12.3.3): Levy's linearized
(equation-error) least squares, followed by Sanathanan-Koerner iterations
that turn it into the output-error criterion (12.7). Continuous-time fits use
s = j omega, discrete-time fits z = exp(j omega dt).
"""

from __future__ import annotations

import math
from typing import Any

import control
import numpy as np

from .._errors import NumericalError
from .._typing import ComplexArray, FloatArray
from .._validation import as_complex_array, as_float_array, check_int, check_real

__all__ = [
    "fit_frequency",
]


def fit_frequency(
    omega: Any,
    H: Any,
    nb: int,
    na: int,
    *,
    dt: float | None = None,
    weights: Any = None,
    iterations: int = 20,
    stable: bool = False,
) -> control.TransferFunction:
    """Fit a rational transfer function to frequency-response data.

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, 1-D, finite and > 0 (for ``dt`` given also
        ``<= pi/dt``). Only positive frequencies are needed: the fitted
        coefficients are real.
    H : array_like
        Complex response at ``omega``, same shape.
    nb, na : int
        Numerator and denominator orders, ``>= 0``. Continuous: degrees in s
        (``B(s) = b_nb s**nb + ... + b_0``, ``A`` monic of degree na).
        Discrete: lengths - 1 of ``b(z**-1)`` and ``a(z**-1)`` with
        ``a_0 = 1``, as in ``invfreqz``.
    dt : float, optional
        Sampling period in s (> 0) for a discrete-time fit; None (default)
        fits in continuous time.
    weights : array_like, optional
        Non-negative weights W_i of the criterion, same shape as omega
        (default all ones).
    iterations : int, default 20
        Maximum number of Sanathanan-Koerner iterations after the Levy
        solve, ``>= 0``. ``iterations=0`` is Levy's method alone, i.e. the
        default (non-iterative) ``invfreqs`` / ``invfreqz``.
    stable : bool, default False
        If True, unstable poles are reflected into the stable region
        (``s -> -conj(s)``, ``z -> 1/conj(z)``) after every solve and the
        numerator is refitted for that denominator.

    Returns
    -------
    G : control.TransferFunction
        Continuous (``dt=0``) or discrete (``dt`` given) model. Among the Levy
        solution and the SK iterates, the one with the smallest output error
        ``sum W_i |H_i - G(j omega_i)|**2`` is returned.

    Raises
    ------
    ValueError
        If omega is not 1-D, finite and > 0 (or above Nyquist with dt), H
        has another shape, nb or na is negative, weights are negative or
        of another shape, iterations < 0, dt <= 0, or there are fewer real
        equations (2 len(omega)) than unknowns (nb + na + 1).
    NumericalError
        If the least-squares solve produces non-finite coefficients.

    Notes
    -----
    Levy's method minimizes the equation error ``sum W_i |B(s_i) - H_i
    A(s_i)|**2``, a linear least-squares problem (docs/errata.md E12.13: this,
    not (12.7), is what the non-iterative ``invfreqs`` solves, and it
    reproduces the book's numbers). Sanathanan-Koerner iteration k reweights
    by ``1/|A_{k-1}(s_i)|**2``; at a fixed point it minimizes the output
    error. A rational G of orders (nb, na) is recovered exactly (to rounding)
    from its own samples by the Levy step alone. Continuous fits are solved
    in the variable ``s / omega_c`` (``omega_c`` the geometric mean of
    omega) with column scaling; beyond orders of about 8 over many decades
    the monomial basis becomes ill-conditioned. Cost O(M (nb + na)**2) per
    iteration for M frequencies.

    References
    ----------
    Book §12.3.1-§12.3.3, criterion (12.7), ``invfreqs`` example and
    Example 7; errata: docs/errata.md E12.13 (equation error vs
    output error). E.C. Levy, "Complex-curve fitting", IRE Trans. Automat.
    Control 4 (1959); C.K. Sanathanan, J. Koerner, "Transfer function
    synthesis as a ratio of two complex polynomials", IEEE Trans. Automat.
    Control 8 (1963).

    Examples
    --------
    >>> import numpy as np, control
    >>> import focontrol as foc
    >>> w = np.logspace(-1, 2, 40)
    >>> G0 = control.tf([2.0, 1.0], [1.0, 3.0, 2.0])
    >>> G = foc.fit_frequency(w, G0(1j * w), 1, 2)
    >>> np.allclose(G.den[0][0], [1.0, 3.0, 2.0])
    True
    """
    w = as_float_array("omega", omega)
    if w.size == 0:
        raise ValueError("omega must contain at least one frequency")
    if np.any(w <= 0):
        raise ValueError(f"omega must be > 0, got min {float(np.min(w)):g}")
    h = as_complex_array("H", H, ndim=None)
    if h.shape != w.shape:
        raise ValueError(f"H must have shape {w.shape} like omega, got {h.shape}")
    n_b = check_int("nb", nb, ge=0)
    n_a = check_int("na", na, ge=0)
    n_it = check_int("iterations", iterations, ge=0)
    if not isinstance(stable, (bool, np.bool_)):
        raise TypeError(f"stable must be a bool, got {type(stable).__name__}")
    if weights is None:
        wt = np.ones_like(w)
    else:
        wt = as_float_array("weights", weights, ndim=None)
        if wt.shape != w.shape:
            raise ValueError(f"weights must have shape {w.shape} like omega, got {wt.shape}")
        if np.any(wt < 0):
            raise ValueError(f"weights must be >= 0, got min {float(np.min(wt)):g}")
    if n_b + n_a + 1 > 2 * w.size:
        raise ValueError(
            f"nb + na + 1 = {n_b + n_a + 1} unknowns need at least that many real equations; "
            f"omega has {w.size} points (2 equations each)"
        )
    if dt is None:
        wc = math.exp(float(np.mean(np.log(w))))
        x: ComplexArray = (1j * w / wc).astype(np.complex128)
        b, a = _fit(x, h, wt, n_b, n_a, n_it, bool(stable), discrete=False)
        # undo s = wc x: coefficient of s**k is c_k / wc**k (ascending)
        b = b / wc ** np.arange(n_b + 1)
        a = a / wc ** np.arange(n_a + 1)
        lead = a[-1]
        return control.TransferFunction(b[::-1] / lead, a[::-1] / lead, 0)
    step = check_real("dt", dt, gt=0.0)
    nyq = math.pi / step
    if np.any(w > nyq * (1 + 1e-12)):
        raise ValueError(
            f"omega must be <= pi/dt = {nyq:g} (Nyquist) for a discrete fit, "
            f"got max {float(np.max(w)):g}"
        )
    zinv: ComplexArray = np.exp(-1j * w * step).astype(np.complex128)
    b, a = _fit(zinv, h, wt, n_b, n_a, n_it, bool(stable), discrete=True)
    b = b / a[0]
    a = a / a[0]
    m = max(n_b, n_a)
    num = np.r_[b, np.zeros(m - n_b)]
    den = np.r_[a, np.zeros(m - n_a)]
    return control.TransferFunction(num, den, step)


# ---------------------------------------------------------------------------
# private implementation (trusted input)


def _fit(
    x: ComplexArray,
    h: ComplexArray,
    wt: FloatArray,
    nb: int,
    na: int,
    iterations: int,
    stable: bool,
    *,
    discrete: bool,
) -> tuple[FloatArray, FloatArray]:
    """Levy + SK in the variable x; ascending coefficients (b, a).

    Continuous: A monic in x (a[na] = 1). Discrete (x = z**-1): a[0] = 1.
    """
    b, a = _levy(x, h, wt, nb, na, discrete=discrete)
    if stable:
        a = _stabilize(a, discrete=discrete)
        b = _numerator_for(x, h, wt, a, nb)
    best = (_output_error(x, h, wt, b, a), b, a)
    for _ in range(iterations):
        den = np.abs(np.polynomial.polynomial.polyval(x, a))
        if not np.all(np.isfinite(den)) or np.any(den == 0):
            break
        b_new, a_new = _levy(x, h, wt / den**2, nb, na, discrete=discrete)
        if stable:
            a_new = _stabilize(a_new, discrete=discrete)
            b_new = _numerator_for(x, h, wt, a_new, nb)
        err = _output_error(x, h, wt, b_new, a_new)
        change = float(np.linalg.norm(a_new - a)) / max(float(np.linalg.norm(a)), 1e-300)
        b, a = b_new, a_new
        if err < best[0]:
            best = (err, b, a)
        if change < 1e-12:
            break
    return best[1], best[2]


def _levy(
    x: ComplexArray, h: ComplexArray, wt: FloatArray, nb: int, na: int, *, discrete: bool
) -> tuple[FloatArray, FloatArray]:
    vb = x[:, None] ** np.arange(nb + 1)
    if discrete:
        # sum b_k x**k - h sum_{k>=1} a_k x**k = h
        va = -h[:, None] * x[:, None] ** np.arange(1, na + 1)
        rhs = h
    else:
        # sum b_k x**k - h sum_{k<na} a_k x**k = h x**na
        va = -h[:, None] * x[:, None] ** np.arange(na)
        rhs = h * x**na
    mat = np.hstack([vb, va])
    sw = np.sqrt(wt)
    coef = _real_lstsq(mat * sw[:, None], rhs * sw)
    b = coef[: nb + 1]
    a = np.r_[1.0, coef[nb + 1 :]] if discrete else np.r_[coef[nb + 1 :], 1.0]
    return b, a


def _numerator_for(
    x: ComplexArray, h: ComplexArray, wt: FloatArray, a: FloatArray, nb: int
) -> FloatArray:
    """Output-error optimal numerator for a fixed denominator (linear LS)."""
    av = np.polynomial.polynomial.polyval(x, a)
    mat = x[:, None] ** np.arange(nb + 1) / av[:, None]
    sw = np.sqrt(wt)
    return _real_lstsq(mat * sw[:, None], h * sw)


def _real_lstsq(mat: ComplexArray, rhs: ComplexArray) -> FloatArray:
    """Real least-squares solution of the complex system mat @ c = rhs."""
    m = np.vstack([mat.real, mat.imag])
    r = np.r_[rhs.real, rhs.imag]
    if m.shape[1] == 0:
        return np.empty(0)
    scale = np.linalg.norm(m, axis=0)
    scale[scale == 0] = 1.0
    sol, *_ = np.linalg.lstsq(m / scale, r, rcond=None)
    out = np.asarray(sol / scale, dtype=float)
    if not np.all(np.isfinite(out)):
        raise NumericalError("fit_frequency: least-squares solve gave non-finite coefficients")
    return out


def _output_error(
    x: ComplexArray, h: ComplexArray, wt: FloatArray, b: FloatArray, a: FloatArray
) -> float:
    pb = np.polynomial.polynomial.polyval(x, b)
    pa = np.polynomial.polynomial.polyval(x, a)
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.sum(wt * np.abs(h - pb / pa) ** 2)
    return float(e) if np.isfinite(e) else math.inf


def _stabilize(a: FloatArray, *, discrete: bool) -> FloatArray:
    """Reflect unstable roots; ascending coefficients, normalization kept."""
    if a.size <= 1:
        return a
    if discrete:
        # roots in z**-1 = x: the pole in z is 1/x; unstable if |1/x| > 1
        roots = np.polynomial.polynomial.polyroots(a)
        bad = np.abs(roots) < 1.0
        if not np.any(bad):
            return a
        roots[bad] = 1.0 / np.conj(roots[bad])
        new = np.real(np.polynomial.polynomial.polyfromroots(roots))
        return np.asarray(new / new[0], dtype=float)
    roots = np.polynomial.polynomial.polyroots(a)
    bad = roots.real > 0
    if not np.any(bad):
        return a
    roots[bad] = -np.conj(roots[bad])
    new = np.real(np.polynomial.polynomial.polyfromroots(roots))
    return np.asarray(new / new[-1], dtype=float)
