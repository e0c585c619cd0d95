"""Mittag-Leffler functions with one, two and three parameters (Book §13.1.1).

``mittag_leffler(z, alpha, beta, gamma)`` evaluates the Prabhakar function
E^gamma_{alpha,beta}(z) of Book eq. (13.5) (eqs. (13.1)-(13.3) and (2.28),
(2.32) as special cases) and ``mittag_leffler_deriv`` its derivatives in z,
eqs. (13.9)-(13.10). The power series of the book's ``ml_func`` loses every
digit for moderate |z| (docs/errata.md E13.4-5); here the series is
used only for small |z| where its rounding error is negligible, and every
other point goes through Garrappa's optimal parabolic contour inversion of
the Laplace transform (see :mod:`focontrol.special._ml_opc`).
"""

from __future__ import annotations

import math
import warnings
from typing import Any, overload

import numpy as np

from .._errors import AccuracyWarning, NumericalError
from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import check_int, check_real
from ._ml_asym import asym_applies, asym_eval
from ._ml_opc import OpcSettings, opc_eval
from ._ml_series import series_coefficients, series_eval

__all__ = [
    "mittag_leffler",
    "mittag_leffler_deriv",
]

_OPC = OpcSettings(max_nodes=1500)
#: closed form exp(z) / Gamma(gamma) for alpha = 1, beta = gamma while Gamma(gamma) is finite
_GAMMA_MAX = 170.0
_EXP_SHIFT = 700.0
#: the contour aims at 1e-15; a warning is due only when the node budget forces a
#: tolerance looser than the documented accuracy (1e-13 relative)
_NOMINAL_TOL = 1e-15
_EPS = float(np.finfo(np.float64).eps)
_WARN_TOL = 1e-13


def _series_radius(alpha: float) -> float:
    """Largest |z| tried with the power series (accepted only without cancellation)."""
    return 1.0 if alpha < 1.0 else 3.0


def _as_z(z: Any) -> tuple[np.ndarray, bool, bool]:
    """Return (z as a complex array, was it a scalar, was it real)."""
    if isinstance(z, bool):
        raise TypeError(f"z must be a real or complex number or array, got bool {z}")
    try:
        arr = np.asarray(z)
    except Exception as exc:  # pragma: no cover - numpy raises many kinds
        raise TypeError(f"z must be array-like, got {type(z).__name__}") from exc
    if arr.dtype == object or arr.dtype.kind not in "iufc":
        raise TypeError(f"z must be a real or complex number or array, got dtype {arr.dtype}")
    return arr.astype(np.complex128), arr.ndim == 0, arr.dtype.kind != "c"


def _finish(values: ComplexArray, shape: tuple[int, ...], scalar: bool, real: bool) -> Any:
    out: np.ndarray = values.real.copy() if real else values
    out = out.reshape(shape)
    if scalar:
        return float(out[()]) if real else complex(out[()])
    return out


def _prabhakar(
    z: ComplexArray, alpha: float, beta: float, gamma: float, real: bool
) -> tuple[ComplexArray, FloatArray, FloatArray]:
    """E^gamma_{alpha,beta} on a flat complex array (parameters already checked).

    Returns the values, per point the tolerance met (1e-15 nominal; the
    contour integration reports a looser one where its node budget ran out),
    and an estimated bound on the absolute error.
    """
    out = np.empty(z.shape, dtype=np.complex128)
    tol = np.full(z.shape, _NOMINAL_TOL)
    err = np.zeros(z.shape)
    nan = np.isnan(z)
    out[nan] = np.nan
    inf = np.isinf(z) & ~nan
    if inf.any():
        out[inf] = _at_infinity(z[inf], alpha, beta, gamma)
    todo = np.nonzero(~(nan | inf))[0]
    if todo.size == 0:
        return out, tol, err
    zz = z[todo]
    if alpha == 1.0 and beta == gamma and gamma <= _GAMMA_MAX:
        # E^gamma_{1,gamma}(z) = exp(z) / Gamma(gamma), as (gamma)_k / Gamma(k + gamma) =
        # 1 / Gamma(gamma); near the overflow of exp the division goes into the exponent
        late = zz.real > _EXP_SHIFT
        with np.errstate(over="ignore", invalid="ignore"):
            val = np.exp(zz - np.where(late, math.lgamma(gamma), 0.0))
        scale = np.where(late, 1.0, 1.0 / math.gamma(gamma))
        val.real *= scale  # part by part: a complex product turns inf + 0j into inf + nan j
        val.imag *= scale
        out[todo] = val
        err[todo] = 2.0 * _EPS * np.abs(val)
        return out, tol, err
    # huge |z|: asymptotic expansions, evaluated in logarithms (no overflow)
    huge = asym_applies(zz, alpha)
    if huge.any():
        hidx = np.nonzero(huge)[0]
        val_h, ok_h = asym_eval(zz[hidx], alpha, beta, gamma)
        out[todo[hidx[ok_h]]] = val_h[ok_h]
        err[todo[hidx[ok_h]]] = _NOMINAL_TOL * np.abs(val_h[ok_h])
        keep = np.ones(zz.shape, dtype=bool)
        keep[hidx[ok_h]] = False
        todo, zz = todo[keep], zz[keep]
        if todo.size == 0:
            return out, tol, err
    # power series where it is both convergent enough and free of cancellation
    radius = _series_radius(alpha)
    small = np.abs(zz) <= radius
    rest = np.ones(zz.shape, dtype=bool)
    if small.any():
        coeffs = series_coefficients(alpha, beta, gamma, radius)
        val, s_err = series_eval(zz[small], coeffs)
        ok = s_err <= 4e-14 * np.abs(val) + 1e-17
        idx = np.nonzero(small)[0][ok]
        out[todo[idx]] = val[ok]
        err[todo[idx]] = s_err[ok]
        rest[idx] = False
    ridx = np.nonzero(rest)[0]
    if ridx.size:
        val, achieved = opc_eval(zz[ridx], alpha, beta, gamma, real, _OPC)
        if np.isnan(achieved).any():
            bad = zz[ridx][np.isnan(achieved)][0]
            raise NumericalError(
                "mittag_leffler: the contour integration found no admissible contour "
                f"for z={bad}, alpha={alpha}, beta={beta}, gamma={gamma}"
            )
        out[todo[ridx]] = val
        tol[todo[ridx]] = np.exp(achieved)
        err[todo[ridx]] = np.exp(achieved) * (1.0 + np.abs(val))
    return out, tol, err


def _warn_loose(tol: FloatArray) -> None:
    """AccuracyWarning where the node budget forced a tolerance looser than documented."""
    loose = tol > _WARN_TOL * (1.0 + 1e-9)
    if loose.any():
        warnings.warn(
            f"mittag_leffler: at {int(loose.sum())} point(s) the contour integration "
            f"met only a tolerance of {float(tol.max()):.1e} (node budget reached)",
            AccuracyWarning,
            stacklevel=3,
        )


def _at_infinity(z: ComplexArray, alpha: float, beta: float, gamma: float) -> ComplexArray:
    """Limits at infinite arguments: 0 towards -inf for alpha < 2, inf towards +inf."""
    out = np.full(z.shape, np.nan + 0j)
    real_axis = z.imag == 0
    out[real_axis & (z.real > 0)] = np.inf
    if alpha < 2.0:
        out[real_axis & (z.real < 0)] = 0.0
    if np.isnan(out.real).any():
        raise NumericalError(
            f"mittag_leffler: no limit at this infinite argument (alpha={alpha}); pass finite z"
        )
    return out


@overload
def mittag_leffler(
    z: float, alpha: float, beta: float = ..., gamma: float = ...
) -> float | complex: ...
@overload
def mittag_leffler(
    z: ArrayLike, alpha: float, beta: float = ..., gamma: float = ...
) -> FloatArray | ComplexArray | float | complex: ...
def mittag_leffler(
    z: ArrayLike, alpha: float, beta: float = 1.0, gamma: float = 1.0
) -> FloatArray | ComplexArray | float | complex:
    """Mittag-Leffler function E^gamma_{alpha,beta}(z), 1-3 parameters.

    Parameters
    ----------
    z : array_like of float or complex
        Arguments, any shape. A Python or numpy scalar gives a scalar.
    alpha : float
        First parameter, alpha > 0.
    beta : float, default 1.0
        Second parameter, any real value (beta <= 0 included).
    gamma : float, default 1.0
        Third (Prabhakar) parameter, gamma > 0; gamma = 1 is the two-parameter
        function E_{alpha,beta} and beta = gamma = 1 the one-parameter E_alpha.

    Returns
    -------
    E : numpy.ndarray or float or complex
        Values with the shape of ``z``; real (float64) when ``z`` is real (the
        function has real Taylor coefficients), complex otherwise. NaN in ``z``
        gives NaN at that position only; values beyond the double range are
        ``inf`` (complex ``z``: the components that overflow are +-inf with
        the signs of the computed phase), and values below it are the
        correctly rounded subnormal or 0 -- never an overflow warning.

    Raises
    ------
    TypeError
        If ``z`` is not numeric or a parameter is not a real number.
    ValueError
        If ``alpha <= 0``, ``gamma <= 0`` or a parameter is not finite.
    NumericalError
        If no admissible integration contour exists for some point (not seen
        in the tested range) or an infinite ``z`` has no limit.

    Warns
    -----
    AccuracyWarning
        If the node budget forced a looser tolerance than 1e-15 somewhere.

    Notes
    -----
    Series (13.5), ``sum_k (gamma)_k z^k / (k! Gamma(alpha k + beta))``, for
    ``|z| <= 1`` (``|z| <= 3`` for alpha >= 1) where its estimated rounding
    error is below 4e-14 relative;
    elsewhere the inverse Laplace transform of
    ``s^(alpha gamma - beta) / (s^alpha - z)^gamma`` at t = 1 on Garrappa's
    optimal parabolic contour (target ``|error| <= 1e-15 (1 + |E|)``), plus
    the residues of the poles ``s_j = z^(1/alpha) e^(2 pi i j / alpha)`` on
    the principal sheet to the right of the contour (gamma integer: poles of
    order gamma), or, for non-integer gamma, the integrals along their branch
    cuts moved onto parabolic arcs. Points with the same contour share nodes,
    so the cost is O(N) for N points with a small constant (about 60-150
    nodes per point, one matrix-vector product per group). Closed form
    ``exp(z) / Gamma(gamma)`` for alpha = 1, beta = gamma (Prabhakar:
    ``(gamma)_k / Gamma(k + gamma) = 1 / Gamma(gamma)``), ``exp(z)`` for
    alpha = beta = gamma = 1.

    Huge arguments, ``|z|^(1/alpha) >= 1e3`` (up to the largest double):
    the asymptotic expansion ``sum_j X_j(z) + A(z)`` (Watson's lemma on the
    Laplace transform at its singularities; for gamma = 1 the classical
    expansion of Podlubny, Thms. 1.3-1.4), with the algebraic tail ``A(z) =
    (-z)^(-gamma) sum_k (gamma)_k / k! z^(-k) / Gamma(beta - alpha (gamma +
    k))`` (for gamma = 1: ``-sum_k z^(-k) / Gamma(beta - alpha k)``) and the
    exponential terms ``X_j ~ alpha^(-gamma) e^(s_j) s_j^(gamma - beta) /
    Gamma(gamma)`` (residues for integer gamma, a short series in 1/s_j
    otherwise), combined without intermediate overflow. The tail is
    accurate to a few ulps; where an exponential term dominates, the error
    is the function's own conditioning, about ``|s_j| eps`` relative (the
    phase of e^(s_j)).

    For gamma > 1 on and next to the rays arg z = +-alpha pi, where a root
    s_j sits on or near the branch cut (on the principal sheet or just
    beyond the cut) and the integrand has a pole (branch point) of order
    gamma there: Garrappa's bounds admit no contour to the right of a
    singularity of strength gamma > 1 with small ``phi_j = (Re s_j +
    |s_j|) / 2``, and the region to its left shrinks to nothing as s_j
    approaches the cut. Roots with ``phi_j <= 0.5`` are then kept inside the
    contour (no residue; on the parabola they lie beside the cut, where
    e^s damps them) wherever it can pass well to their right, the contour
    is designed for the other singularities (the origin alone for
    alpha <= 1), and
    wherever a root has ``phi_j <= 2`` the trapezoidal step is halved until
    two successive sums agree to 1e-14 relative (3-7 times the plain
    number of nodes); there, and wherever for gamma > 1 the integrand
    sampled beyond the last node shows a tail above a tenth of the
    tolerance (small alpha), the truncation range is extended until it
    does not.

    Tested accuracy against mpmath at 40 digits, ``|error| <= 1e-13 |E| +
    1e-15``, for alpha in [0.1, 2.5], beta in {alpha, 0.5, 1, 2}, gamma in
    {0.5, 1, 2, 3}, real z in [-60, 10] and complex |z| <= 50 on all rays,
    and next to the cut rays for gamma in {1.5, 2, 2.5, 3}: ``arg z =
    +-(alpha pi + d)``, ``|d| <= 0.2``, |z| in {1, 4, 15} with
    ``|z|^(1/alpha) < 150``, alpha in [0.2, 1.5] (worst error 0.08 of that
    bound); see ``tests/special/test_mittag_leffler.py`` and BENCHMARKS.md
    for the errors by region.

    References
    ----------
    Book §13.1.1, eqs. (13.1)-(13.8); Book §2.2.1, eqs. (2.28), (2.32);
    docs/errata.md E13.3-5 (the series fails in double precision,
    so it is not used for large |z|). R. Garrappa, "Numerical evaluation of
    two and three parameter Mittag-Leffler functions", SIAM J. Numer. Anal.
    53 (2015) 1350-1369. I. Podlubny, Fractional Differential Equations,
    Academic Press (1999), §1.2.7 (asymptotic expansions).

    Examples
    --------
    >>> round(mittag_leffler(-10.0, 0.5), 12)
    0.056140992744
    >>> mittag_leffler([0.0, 1.0], 1.0, 2.0)
    array([1.        , 1.71828183])
    """
    a = check_real("alpha", alpha, gt=0.0)
    b = check_real("beta", beta)
    g = check_real("gamma", gamma, gt=0.0)
    zc, scalar, real = _as_z(z)
    flat = zc.reshape(-1)
    vals, tol, _ = _prabhakar(flat, a, b, g, real)
    _warn_loose(tol)
    return _finish(vals, zc.shape, scalar, real)  # type: ignore[no-any-return]


def mittag_leffler_deriv(
    z: ArrayLike, alpha: float, beta: float = 1.0, k: int = 1
) -> FloatArray | ComplexArray | float | complex:
    """k-th derivative in z of the Mittag-Leffler function E_{alpha,beta}.

    Parameters
    ----------
    z : array_like of float or complex
        Arguments, any shape. A scalar gives a scalar.
    alpha : float
        First parameter, alpha > 0.
    beta : float, default 1.0
        Second parameter, any real value.
    k : int, default 1
        Order of the derivative, k >= 0 (k = 0 gives E_{alpha,beta}).

    Returns
    -------
    dE : numpy.ndarray or float or complex
        ``d^k/dz^k E_{alpha,beta}(z)``, real for real ``z``.

    Raises
    ------
    TypeError
        If ``z`` is not numeric, ``k`` not an integer or a parameter not real.
    ValueError
        If ``alpha <= 0``, ``k < 0`` or a parameter is not finite.
    NumericalError
        As in :func:`mittag_leffler`.

    Notes
    -----
    Uses ``d^k/dz^k E_{alpha,beta}(z) = k! E^{k+1}_{alpha, alpha k + beta}(z)``
    (Book eq. (13.9) with gamma = q = 1; Garrappa & Popolizio 2018), i.e. the
    Prabhakar function with an integer third parameter, whose Laplace
    transform ``s^(alpha - beta) / (s^alpha - z)^(k+1)`` has poles of order
    k + 1 (closed-form residues). Same O(N) cost as :func:`mittag_leffler`
    and the same accuracy, also on the rays arg z = +-alpha pi where the
    pole of order k + 1 sits on the branch cut (see :func:`mittag_leffler`).
    For alpha = beta = 1 the closed form ``E^{k+1}_{1,k+1}(z) = exp(z) / k!``
    gives ``exp(z)`` to a few ulps, relative, for every k.

    References
    ----------
    Book §13.1.1, eqs. (13.9)-(13.10); docs/errata.md E13.3 (the
    derivative is in z, not t). R. Garrappa, M. Popolizio, "Computing the
    matrix Mittag-Leffler function with applications to fractional calculus",
    J. Sci. Comput. 77 (2018) 129-153.

    Examples
    --------
    >>> round(mittag_leffler_deriv(0.5, 1.0, 1.0, k=2), 12)  # exp(0.5)
    1.6487212707
    """
    a = check_real("alpha", alpha, gt=0.0)
    b = check_real("beta", beta)
    kk = check_int("k", k, ge=0)
    zc, scalar, real = _as_z(z)
    flat = zc.reshape(-1)
    vals, tol, _ = _prabhakar(flat, a, a * kk + b, float(kk + 1), real)
    _warn_loose(tol)
    if kk:
        fact = float(math.factorial(kk))
        vals.real *= fact  # part by part: a complex product turns inf + 0j into inf + nan j
        vals.imag *= fact
    return _finish(vals, zc.shape, scalar, real)  # type: ignore[no-any-return]
