"""Root locus of commensurate FO loops (Book §2.3.2.3, L1419).

For a commensurate open loop L(s) = N(lambda)/D(lambda), lambda = s**q,
the closed loop under a gain k has the characteristic polynomial
D(lambda) + k N(lambda): "the root locus technique can be applied to a
commensurate-order system as easily as ... to an integer-order one; only
the interpretation changes" (Book §2.3.2.3). :func:`root_locus` sweeps the
gain, computes the lambda-roots of all gains at once (batched companion
eigenvalues), orders them into continuous branches by optimal matching
between consecutive gains, and maps each lambda to the principal Riemann
sheet (s = lambda**(1/q) when |arg lambda| < q pi; otherwise the closed-loop
root lies on another sheet and is not a pole).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from .._errors import NumericalError
from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_float_array
from ..lti._causality import noncausal_reason
from ..lti.fpoly import ORDER_TOL
from .frequency import _siso_fotf

__all__ = ["RootLocusData", "root_locus"]


@dataclass(frozen=True)
class RootLocusData:
    """Result of :func:`root_locus`.

    Attributes
    ----------
    gains : numpy.ndarray, shape (n_gains,)
        Loop gains k.
    q : float
        Base order of lambda = s**q (q <= 1, so each lambda gives at most
        one principal-sheet pole).
    lambda_roots : numpy.ndarray of complex, shape (n_gains, n)
        Roots of D(lambda) + k N(lambda); column j is one continuous branch.
    poles : numpy.ndarray of complex, shape (n_gains, n)
        Closed-loop poles s = lambda**(1/q) on the principal sheet;
        ``nan + nan j`` where the branch's lambda has |arg lambda| >= q pi
        (the root is on a secondary sheet, not a pole), see ``on_sheet``.
    on_sheet : numpy.ndarray of bool, shape (n_gains, n)
        True where ``poles`` is a principal-sheet pole.
    stable : numpy.ndarray of bool, shape (n_gains,)
        Matignon's verdict at each gain (all |arg lambda| > q pi/2).
    open_loop_poles : numpy.ndarray of complex
        Principal-sheet poles of L (start points, k = 0).
    open_loop_zeros : numpy.ndarray of complex
        Principal-sheet zeros of L (end points, k -> inf).
    """

    gains: FloatArray = field(repr=False)
    q: float
    lambda_roots: ComplexArray = field(repr=False)
    poles: ComplexArray = field(repr=False)
    on_sheet: npt.NDArray[np.bool_] = field(repr=False)
    stable: npt.NDArray[np.bool_] = field(repr=False)
    open_loop_poles: ComplexArray = field(repr=False)
    open_loop_zeros: ComplexArray = field(repr=False)

    def __repr__(self) -> str:
        g = self.gains
        return (
            f"RootLocusData(q={self.q!r}, n_gains={g.size}, n_branches={self.poles.shape[1]}, "
            f"gains=[{g.min():.4g}, {g.max():.4g}], "
            f"stable_fraction={float(np.mean(self.stable)):.3g})"
        )


def _to_s(lam: ComplexArray, q: float) -> tuple[ComplexArray, npt.NDArray[np.bool_]]:
    th = np.angle(lam)
    on = np.isfinite(lam) & (np.abs(th) < q * math.pi - 1e-12)
    if abs(q - 1.0) <= ORDER_TOL:
        on = np.isfinite(lam)
    with np.errstate(invalid="ignore"):
        s = np.abs(lam) ** (1.0 / q) * np.exp(1j * th / q)
    s = np.where(on, s, complex(math.nan, math.nan))
    return np.asarray(s, dtype=complex), np.asarray(on, dtype=bool)


def _batched_roots(D: FloatArray, N: FloatArray, k: FloatArray) -> ComplexArray:
    """Roots of D + k N for every k (rows), via companion eigenvalues."""
    n = D.size - 1
    P = D[None, :] + k[:, None] * N[None, :]
    lead = P[:, 0]
    scale = np.max(np.abs(P), axis=1)
    bad = np.abs(lead) <= 1e-13 * scale
    if n == 0:
        return np.zeros((k.size, 0), dtype=complex)
    lead = np.where(bad, 1.0, lead)
    comp = np.zeros((k.size, n, n))
    comp[:, 0, :] = -P[:, 1:] / lead[:, None]
    if n > 1:
        idx = np.arange(n - 1)
        comp[:, idx + 1, idx] = 1.0
    r = np.linalg.eigvals(comp).astype(complex)
    r[bad] = complex(math.nan, math.nan)
    return np.asarray(r, dtype=complex)


def _match_branches(R: ComplexArray) -> ComplexArray:
    """Reorder the columns of each row to continue the previous row."""
    from scipy.optimize import linear_sum_assignment

    out = R.copy()
    for i in range(1, R.shape[0]):
        prev, cur = out[i - 1], R[i]
        if not (np.all(np.isfinite(prev)) and np.all(np.isfinite(cur))):
            continue
        cost = np.abs(cur[:, None] - prev[None, :])
        rows, cols = linear_sum_assignment(cost)
        row = np.empty_like(cur)
        row[cols] = cur[rows]
        out[i] = row
    return out


def root_locus(sys: Any, gains: ArrayLike | None = None) -> RootLocusData:
    """Closed-loop poles of 1 + k L(s) = 0 for a commensurate FO loop.

    Parameters
    ----------
    sys : FOTF, SISO FOSS or SISO control.TransferFunction/StateSpace
        Proper, delay-free, commensurate open loop L(s).
    gains : array_like of float, optional
        Gains k (finite, 1-D). Default: 0 and 300 log-spaced gains over six
        decades around k0 = |D(0)/N(0)| (or the ratio of the leading
        coefficients when one constant term vanishes).

    Returns
    -------
    RootLocusData
        ``gains``, ``q``, ``lambda_roots`` and ``poles`` of shape
        (n_gains, n) with continuous branches, ``on_sheet``, ``stable`` and
        the open-loop poles and zeros.

    Raises
    ------
    TypeError
        If ``sys`` is not a supported type.
    ValueError
        If L is non-causal, has a delay or loop delays, is improper, or
        ``gains`` is invalid.
    focontrol.NumericalError
        If the orders are not commensurate or the lambda-degree exceeds
        ``MAX_LAMBDA_DEGREE``.

    Notes
    -----
    Roots by batched companion-matrix eigenvalues, O(n_gains d^3) for the
    lambda-degree d; branches matched between consecutive gains by the
    Hungarian algorithm (``scipy.optimize.linear_sum_assignment``),
    O(n_gains d^3). For q > 1 (e.g. a model in s**2) the base order
    q/ceil(q) is used so that every lambda maps to at most one pole.

    References
    ----------
    Book §2.3.2.3 (root locus in the lambda-plane, L1419) and §2.3.2.1
    (principal sheet, eqs. (2.57)-(2.60) with docs/errata.md E1.3,
    E1.5).

    Examples
    --------
    >>> import focontrol as foc
    >>> rl = foc.root_locus(foc.fotf("1/(s-2s^0.5+1.25)"), [0.5, 1.0])
    >>> bool(rl.stable[0]), bool(rl.stable[1])
    (False, True)
    """
    g = _siso_fotf(sys).simplify()
    reason = noncausal_reason(g)
    if reason is not None:
        raise ValueError(f"no root locus: {reason}")
    if g.delay or g.has_loop_delay():
        raise ValueError(
            f"sys must be delay-free for a root locus, got {g!r}; the closed loop with a "
            "delay has infinitely many poles (use focontrol.stability)"
        )
    if not g.is_proper():
        raise ValueError(
            f"sys must be proper for a root locus, got relative order {g.relative_order():.6g}"
        )
    cf = g.commensurate_order()
    if not cf.success or cf.q is None or cf.num is None or cf.den is None:
        raise NumericalError(f"root_locus: {cf.message}")
    q = float(cf.q)
    if q > 1.0 + ORDER_TOL:
        from ..lti.commensurate import lambda_polynomial

        q = q / math.ceil(q - ORDER_TOL)
        Np = lambda_polynomial(g.num, q)
        Dp = lambda_polynomial(g.den, q)
    else:
        Np, Dp = np.asarray(cf.num, dtype=float), np.asarray(cf.den, dtype=float)
    n = max(Np.size, Dp.size)
    Np = np.r_[np.zeros(n - Np.size), Np]
    Dp = np.r_[np.zeros(n - Dp.size), Dp]
    if gains is None:
        d0, n0 = Dp[-1], Np[-1]
        if d0 != 0 and n0 != 0:
            k0 = abs(d0 / n0)
        else:
            nz = Np[np.flatnonzero(Np)[0]] if np.any(Np) else 1.0
            k0 = abs(Dp[0] / nz) if Dp[0] != 0 else 1.0
        k = np.r_[0.0, k0 * np.logspace(-3, 3, 300)]
    else:
        k = as_float_array("gains", gains, ndim=None).ravel()
        if k.size == 0:
            raise ValueError("gains must not be empty")
    lam = _match_branches(_batched_roots(Dp, Np, k))
    poles, on = _to_s(lam, q)
    with np.errstate(invalid="ignore"):
        ok = np.abs(np.angle(lam)) > q * math.pi / 2
    stable = np.all(ok & np.isfinite(lam), axis=1) & ~np.all(lam == 0, axis=1)
    olp, _ = _to_s(np.roots(Dp).astype(complex), q)
    olz, _ = _to_s(np.roots(Np).astype(complex) if np.any(Np) else np.zeros(0, complex), q)
    olp = olp[np.isfinite(olp)]
    olz = olz[np.isfinite(olz)]
    return RootLocusData(k, q, lam, poles, on, stable, olp, olz)
