"""Frequency-domain fit of non-commensurate FO models with free orders.

H(s) = sum_i a_i s^{beta_i} / sum_j b_j s^{gamma_j}, the b of the highest
gamma fixed to 1. Variable projection: for given orders the coefficients are
the Sanathanan–Koerner (weighted linear least-squares) solution, and the
outer optimizer moves only the orders; a final Gauss–Newton polish on all
parameters makes the estimate the output-error minimizer, whose analytic
Jacobian gives the intervals.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.optimize

from .._typing import ComplexArray, FloatArray
from .._validation import as_complex_array, as_float_array, check_real
from ..lti import FOTF
from ._result import IdentResult, jacobian_statistics
from .frequency import _weights

__all__ = ["fit_fotf_orders"]


def fit_fotf_orders(
    w: Any,
    H: Any,
    *,
    num_orders: Any,
    den_orders: Any,
    weights: Any = None,
    free: bool = True,
    level: float = 0.95,
    order_bounds: tuple[float, float] = (0.0, 4.0),
) -> IdentResult:
    """Fit a non-commensurate FOTF, its orders estimated by variable projection.

    Parameters
    ----------
    w : array_like
        Frequencies in rad/s, 1-D, > 0, distinct.
    H : array_like
        Complex response at ``w``.
    num_orders, den_orders : array_like
        Orders beta_i of the numerator and gamma_j of the denominator terms
        (starting values when ``free``); distinct within each. Orders equal
        to 0 stay 0 (the constant terms).
    weights : array_like, optional
        Weights W_k of the squared errors (default 1).
    free : bool, default True
        Estimate the non-zero orders; False fits the coefficients only.
    level : float, default 0.95
        Confidence level.
    order_bounds : (float, float), default (0, 4)
        Range of the estimated orders.

    Returns
    -------
    IdentResult
        ``params``: ``a{i}`` (coefficient of s^{beta_i}), ``b{j}`` (of
        s^{gamma_j}; the one of the largest gamma is fixed to 1 and not
        listed), ``beta{i}``, ``gamma{j}`` (estimated orders); intervals from
        the analytic Jacobian of the weighted output error. ``success`` is
        False when the Jacobian is rank deficient (orders that the data
        cannot tell apart, e.g. two orders converging to the same value).

    Raises
    ------
    ValueError
        If the data or orders are invalid (repeated orders, negative
        orders, fewer real equations than unknowns).
    TypeError
        If ``free`` is not a bool.

    Notes
    -----
    Outer: trust-region least squares over the orders, residual = weighted
    output error at the SK coefficients (each evaluation O(M K^2) for K
    terms). Polish: Levenberg–Marquardt-type least squares on all
    parameters with the analytic Jacobian. A model of the class is
    recovered from noise-free samples to about 1e-10 (the orders) when the
    start is in its basin of attraction.

    References
    ----------
    Book §14.2, eq. (14.3) generalized to non-commensurate orders; G.H.
    Golub, V. Pereyra, "The differentiation of pseudo-inverses and
    nonlinear least squares problems whose variables separate", SIAM J.
    Numer. Anal. 10 (1973) (variable projection).
    """
    om = as_float_array("w", w)
    if om.size == 0 or np.any(om <= 0):
        raise ValueError("w must contain frequencies > 0")
    if np.unique(om).size != om.size:
        raise ValueError("w must not contain repeated frequencies")
    h = as_complex_array("H", H, ndim=None)
    if h.shape != om.shape:
        raise ValueError(f"H must have shape {om.shape} like w, got {h.shape}")
    beta = as_float_array("num_orders", num_orders)
    gamma = as_float_array("den_orders", den_orders)
    for nm, o in (("num_orders", beta), ("den_orders", gamma)):
        if o.size == 0:
            raise ValueError(f"{nm} must not be empty")
        if np.any(o < 0):
            raise ValueError(f"{nm} must be >= 0, got {o.tolist()}")
        if np.unique(o).size != o.size:
            raise ValueError(f"{nm} must be distinct, got {o.tolist()}")
    if not isinstance(free, (bool, np.bool_)):
        raise TypeError(f"free must be a bool, got {type(free).__name__}")
    lev = check_real("level", level, gt=0.0, lt=1.0)
    if not isinstance(order_bounds, (tuple, list)) or len(order_bounds) != 2:
        raise ValueError(f"order_bounds must be a pair (low, high), got {order_bounds!r}")
    olo = check_real("order_bounds[0]", order_bounds[0], ge=0.0)
    ohi = check_real("order_bounds[1]", order_bounds[1], gt=olo)
    wt = _weights(weights, om)
    sw = np.sqrt(wt)
    s = 1j * om
    lead = int(np.argmax(gamma))
    fb = [i for i in range(beta.size) if beta[i] != 0.0] if free else []
    fg = [j for j in range(gamma.size) if gamma[j] != 0.0] if free else []
    ncoef = beta.size + gamma.size - 1
    nunk = ncoef + len(fb) + len(fg)
    if 2 * om.size <= nunk:
        raise ValueError(
            f"too few points: {nunk} unknowns need more than {nunk} real equations, "
            f"got {2 * om.size}"
        )

    def coefs(bt: FloatArray, gm: FloatArray) -> tuple[FloatArray, FloatArray]:
        vn = s[:, None] ** bt
        vd = s[:, None] ** gm
        others = [j for j in range(gm.size) if j != lead]
        dw = np.ones(om.size)
        best: tuple[float, FloatArray, FloatArray] | None = None
        for _ in range(30):
            ws = sw / dw
            mat = np.hstack([vn, -h[:, None] * vd[:, others]]) * ws[:, None]
            rhs = h * vd[:, lead] * ws
            real = np.vstack([mat.real, mat.imag])
            scale = np.linalg.norm(real, axis=0)
            scale[scale == 0] = 1.0
            sol = np.linalg.lstsq(real / scale, np.r_[rhs.real, rhs.imag], rcond=None)[0] / scale
            a = sol[: bt.size]
            b = np.ones(gm.size)
            b[others] = sol[bt.size :]
            dv = vd @ b
            e = float(np.sum(wt * np.abs(h - (vn @ a) / dv) ** 2))
            if best is not None and e >= best[0] * (1 - 1e-10):
                if e < best[0]:
                    best = (e, a, b)
                break
            if best is None or e < best[0]:
                best = (e, a, b)
            dw = np.abs(dv)
            if not np.all(np.isfinite(dw)) or np.any(dw == 0):
                break
        assert best is not None
        return best[1], best[2]

    def split(x: FloatArray) -> tuple[FloatArray, FloatArray]:
        bt, gm = beta.copy(), gamma.copy()
        bt[fb] = x[: len(fb)]
        gm[fg] = x[len(fb) :]
        return bt, gm

    def outer(x: FloatArray) -> FloatArray:
        bt, gm = split(x)
        a, b = coefs(bt, gm)
        with np.errstate(all="ignore"):
            e = sw * ((s[:, None] ** bt) @ a / ((s[:, None] ** gm) @ b) - h)
        r = np.r_[e.real, e.imag]
        return np.where(np.isfinite(r), r, 1e150)

    x0 = np.r_[beta[fb], gamma[fg]]
    if x0.size:
        sol = scipy.optimize.least_squares(
            outer, x0, bounds=(olo, ohi), xtol=1e-14, ftol=1e-14, gtol=1e-14
        )
        bt, gm = split(sol.x)
    else:
        bt, gm = beta, gamma
    a, b = coefs(bt, gm)
    others = [j for j in range(gamma.size) if j != lead]
    names = (
        [f"a{i}" for i in range(beta.size)]
        + [f"b{j}" for j in others]
        + [f"beta{i}" for i in fb]
        + [f"gamma{j}" for j in fg]
    )

    def unpack(p: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        aa = p[: beta.size]
        bb = np.ones(gamma.size)
        bb[others] = p[beta.size : ncoef]
        btt, gmm = bt.copy(), gm.copy()
        btt[fb] = p[ncoef : ncoef + len(fb)]
        gmm[fg] = p[ncoef + len(fb) :]
        return aa, bb, btt, gmm

    def parts(p: FloatArray) -> tuple[ComplexArray, list[ComplexArray]]:
        aa, bb, btt, gmm = unpack(p)
        vn = s[:, None] ** btt
        vd = s[:, None] ** gmm
        nv, dv = vn @ aa, vd @ bb
        g = nv / dv
        ln = np.log(s)
        cols = [vn[:, i] / dv for i in range(beta.size)]
        cols += [-g * vd[:, j] / dv for j in others]
        cols += [aa[i] * vn[:, i] * ln / dv for i in fb]
        cols += [-g * bb[j] * vd[:, j] * ln / dv for j in fg]
        return g, cols

    def full_res(p: FloatArray) -> FloatArray:
        with np.errstate(all="ignore"):
            g, _ = parts(p)
            e = sw * (g - h)
        r = np.r_[e.real, e.imag]
        return np.where(np.isfinite(r), r, 1e150)

    def full_jac(p: FloatArray) -> FloatArray:
        with np.errstate(all="ignore"):
            _, cols = parts(p)
            jc = np.column_stack(cols) * sw[:, None]
        jac = np.vstack([jc.real, jc.imag])
        return np.where(np.isfinite(jac), jac, 0.0)

    p0 = np.r_[a, b[others], bt[fb], gm[fg]]
    lo = np.r_[np.full(ncoef, -np.inf), np.full(len(fb) + len(fg), olo)]
    hi = np.r_[np.full(ncoef, np.inf), np.full(len(fb) + len(fg), ohi)]
    p0 = np.clip(p0, lo, hi)
    pol = scipy.optimize.least_squares(
        full_res, p0, jac=full_jac, bounds=(lo, hi), x_scale="jac",
        xtol=1e-15, ftol=1e-15, gtol=1e-15,
    )  # fmt: skip
    p = pol.x if pol.cost <= 0.5 * float(full_res(p0) @ full_res(p0)) else p0
    r = full_res(p)
    jac = full_jac(p)
    stderr, ci, cond, rank = jacobian_statistics(names, p, jac, r, lev)
    aa, bb, btt, gmm = unpack(p)
    model = FOTF(aa, btt, bb, gmm)
    params = {k: float(v) for k, v in zip(names, p, strict=True)}
    ok = bool(np.all(np.isfinite(r)) and float(np.max(np.abs(r))) < 1e149)
    msg = "variable projection over the orders, then Gauss-Newton on all parameters"
    if not free:
        msg = "coefficients by Sanathanan-Koerner and Gauss-Newton (orders fixed)"
    if not ok:
        msg = "the fitted model is not finite at the data"
    elif rank < len(names):
        ok = False
        bad = [k for k in names if not math.isfinite(stderr[k])]
        msg = (
            f"not identifiable: the Jacobian has rank {rank} < {len(names)} "
            f"(undetermined: {bad}); use fewer terms or fix the orders"
        )
    return IdentResult(
        model, params, stderr, ci, float(r @ r), r, cond, ok, msg, lev, r.size,
        "variable projection" if free else "sk + gauss-newton",
    )  # fmt: skip
