"""Multi-term linear FODEs with Caputo initial conditions (Book §2.2.2, §13.1.3).

Solves sum_i a_i D^{b_i} y = sum_j c_j D^{g_j} u on a uniform grid. The book's
``fode_sol`` (eq. (13.20), spec ch13 §1.4) runs an O(N^2) GL recursion with
zero initial conditions; here the equation is discretized with Lubich's
order-p convolution quadrature, Caputo initial conditions enter through the
Taylor polynomial (spec ch01-03 §1.11), and the discrete problem is one
lower-triangular Toeplitz system solved with the shared O(N log N) kernel.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._errors import NumericalError
from .._typing import ArrayLike, FloatArray
from .._validation import as_float_array, check_int, check_uniform_grid
from ..special.convolution import causal_convolve, toeplitz_lower_solve
from ..special.weights import lubich_weights
from ._starting import _merge_exponents, starting_weights
from .solve import FodeResult

__all__ = [
    "solve_linear_fode",
]

_MAX_ORDER = 6


def _merge_terms(coef: FloatArray, orders: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Sum the coefficients of equal orders; drop zero terms; sort descending."""
    keys: dict[float, float] = {}
    for c, o in zip(coef.tolist(), orders.tolist(), strict=True):
        keys[o] = keys.get(o, 0.0) + c
    items = sorted(((o, c) for o, c in keys.items() if c != 0.0), reverse=True)
    return (
        np.array([c for _, c in items], dtype=np.float64),
        np.array([o for o, _ in items], dtype=np.float64),
    )


def _closure(seeds: list[float], steps: list[float], upper: float) -> list[float]:
    """All e + sum n_i s_i (n_i >= 0) below ``upper`` for e in seeds, s_i > 0."""
    found: set[float] = set()
    todo = [e for e in seeds if e < upper]
    while todo and len(found) < 200:
        e = todo.pop()
        key = round(e, 9)
        if key in found:
            continue
        found.add(key)
        todo.extend(e + s for s in steps if e + s < upper)
    return sorted(found)


def _coefficient_pair(
    name: str, coef: Any, orders: Any, default: tuple[list[float], list[float]] | None
) -> tuple[FloatArray, FloatArray]:
    oname = f"{name}_orders"
    if coef is None and orders is None and default is not None:
        return np.array(default[0]), np.array(default[1])
    if coef is None or orders is None:
        raise ValueError(f"{name} and {oname} must be given together")
    c = as_float_array(name, np.atleast_1d(np.asarray(coef, dtype=float)))
    o = as_float_array(oname, np.atleast_1d(np.asarray(orders, dtype=float)))
    if c.shape != o.shape:
        raise ValueError(
            f"{name} and {oname} must have the same length, got {c.shape[0]} and {o.shape[0]}"
        )
    if c.size == 0:
        raise ValueError(f"{name} must have at least one term, got none")
    if np.any(o < 0):
        raise ValueError(f"{oname} must be >= 0, got {o.tolist()}")
    return c, o


def solve_linear_fode(
    den: ArrayLike,
    den_orders: ArrayLike,
    u: ArrayLike,
    t: ArrayLike,
    *,
    num: ArrayLike | None = None,
    num_orders: ArrayLike | None = None,
    y0: ArrayLike | None = None,
    order: int = 1,
) -> FodeResult:
    """Solve sum a_i D^b_i y = sum c_j D^g_j u with Caputo initial values.

    Parameters
    ----------
    den, den_orders : array_like, shape (k,)
        Coefficients a_i and orders b_i >= 0 of the left-hand side (equal
        orders are merged; the highest order must have a non-zero coefficient).
    u : array_like, shape (N,)
        Input samples u(t_k); u_0 = u(0) counts (u_0 = 1 for a unit step). The
        input is taken as zero before t = 0, so D^g u is the RL derivative.
    t : array_like, shape (N,)
        Uniform grid t_k = k h starting at 0.
    num, num_orders : array_like, optional
        Coefficients c_j and orders g_j >= 0 of the right-hand side; default
        the input itself (c = [1], g = [0]).
    y0 : array_like, shape (m,), optional
        Caputo initial values y(0), y'(0), ..., y^(m-1)(0) with
        m = ceil(max b_i); default zero.
    order : int, default 1
        Order p of Lubich's formula, 1 <= p <= 6 (p = 1 is Grünwald–Letnikov).

    Returns
    -------
    FodeResult
        ``t``, ``y`` of shape (1, N), ``method`` ("gl" or "lubich-p"),
        ``success``, ``message``, ``nfev = 0``.

    Raises
    ------
    TypeError
        If an argument is not numeric or ``order`` not an integer.
    ValueError
        If ``t`` is not a uniform increasing grid from 0, ``u`` has another
        length, the coefficient arrays mismatch, an order is negative,
        ``y0`` has a length other than ceil(max den_orders), or ``order`` is
        outside 1..6.

    Notes
    -----
    Multiplying by I^beta (beta = max b_i) gives the integral form

        a z + sum_i a_i I^(beta - b_i) z = sum_j c_j I^(beta - g_j) u - IC(t),

    with z = y - T, T(t) = sum_k y0_k t^k / k! and IC the image of the Taylor
    terms under the same quadrature (Caputo semantics, spec ch01-03 §1.11). Each I^d is Lubich's
    order-p convolution quadrature; the whole system is one lower-triangular
    Toeplitz solve (:func:`focontrol.special.toeplitz_lower_solve`), O(N log N).
    For p = 1 this is the GL scheme of Book eq. (2.35) (implicit, not the lagged
    (2.38)) and agrees with ``solve_fode(method="gl")`` on one-term equations.

    For proper equations (max g_j < beta) z(0) = 0 is imposed, so y(0) equals
    the given y0 exactly, while u_0 still enters every later row through the
    input quadrature (a discrete impulse u_0 = 1/h acts as a delta).

    For p >= 2 starting weights (own helper :mod:`focontrol.fode._starting`)
    make the quadratures exact for the powers t^gamma, gamma < p - 1, that the
    solution carries near 0 (gamma = k + beta - g_j + sum n_i (beta - b_i)) and
    for 1, t, ..., t^(p-2) in the input: the error is then O(h^p) at fixed
    t > 0 for inputs in C^p[0, T] (a step included), with at most 10 starting
    terms (more exponents, e.g. many close orders with p >= 3, lose some
    order). The input starting weights interpolate u_0 .. u_(p-2), so
    impulse-like or non-smooth inputs need ``order=1`` (first order; order
    beta - max g_j when the impulse response is singular at 0). When some
    g_j >= beta (improper equation) z(0) may jump: the full system is solved
    without starting weights, first order only.

    References
    ----------
    Book §2.2.2, eqs. (2.33)–(2.36) and §13.1.3, eqs. (13.15)–(13.20) (spec
    ch13 §1.4; §4 item 7), Caputo initial conditions per spec ch01-03 §1.11
    and §4 item 14. C. Lubich, "Discretized fractional calculus", SIAM J.
    Math. Anal. 17 (1986) 704-719.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 1001)
    >>> res = solve_linear_fode([1.0, 1.0], [0.5, 0.0], np.ones_like(t), t, order=2)
    >>> round(float(res.y[0, -1]), 4)  # 1 - E_0.5(-1) = 0.5724
    0.5724
    """
    grid, h = check_uniform_grid("t", t)
    n = grid.shape[0]
    uu = as_float_array("u", u)
    if uu.shape[0] != n:
        raise ValueError(f"u must have the same length as t ({n}), got {uu.shape[0]}")
    p = check_int("order", order, ge=1, le=_MAX_ORDER)
    a_raw, b_raw = _coefficient_pair("den", den, den_orders, None)
    c_raw, g_raw = _coefficient_pair("num", num, num_orders, ([1.0], [0.0]))
    a, b = _merge_terms(a_raw, b_raw)
    c, g = _merge_terms(c_raw, g_raw)
    if a.size == 0:
        raise ValueError("den must have a non-zero coefficient, got all zeros")
    if b[0] != float(np.max(b_raw)):
        raise ValueError(
            f"den must have a non-zero coefficient for its highest order {np.max(b_raw):g}"
        )
    beta = float(b[0])
    m = math.ceil(beta)
    if y0 is None:
        init = np.zeros(m)
    else:
        init = as_float_array("y0", np.atleast_1d(np.asarray(y0, dtype=float)))
        if init.shape != (m,):
            raise ValueError(
                f"y0 must have shape ({m},) (y(0) .. y^({m - 1})(0) for max order "
                f"{beta:g}), got {init.shape}"
            )
    if c.size == 0:
        y = np.zeros((1, n))
        y[0] += _taylor(init, grid)
        return FodeResult(grid, y, _name(p), True, "zero right-hand side", 0)

    deltas = [beta - bi for bi in b[1:]]
    # left-hand Toeplitz column and the right-hand side
    col = np.zeros(n)
    col[0] = a[0]
    lhs_w: list[tuple[float, float, FloatArray]] = []
    with np.errstate(over="ignore", invalid="ignore"):  # checked just below
        for ai, d in zip(a[1:], deltas, strict=True):
            w = lubich_weights(-d, n, p)
            col += ai * h**d * w
            lhs_w.append((ai, d, w))
    if not np.all(np.isfinite(col)) or col[0] == 0.0:
        worst = max(deltas, key=abs) if deltas else beta
        return FodeResult(
            grid[:1], init[:1].reshape(1, 1), _name(p), False,
            f"the order span {worst:g} of the equation is too large for step h = {h:g}: "
            f"h**{worst:g} and the convolution weights of that order are not representable "
            "in double precision (orders above a few hundred overflow or underflow)",
            0,
        )
    rhs = np.zeros(n)
    proper = bool(np.max(g) < beta)
    u_exps = _merge_exponents(range(p - 1), p - 1.0)
    known = {d: w for _, d, w in lhs_w}  # the same weights often serve both sides
    for cj, gj in zip(c, g, strict=True):
        d = beta - gj
        rhs += cj * h**d * _lubich_integral(d, uu, n, p, u_exps, known.get(d))
    rhs -= _initial_terms(a[1:], b[1:], init, grid, beta, p, u_exps)

    try:
        if proper:
            z = np.zeros(n)
            seeds = [k + beta - gj for gj in g for k in range(p)]
            seeds += [k + d for d, bi in zip(deltas, b[1:], strict=True)
                      for k in range(math.ceil(bi), m) if init[k] != 0.0]
            exps = _merge_exponents(
                [e for e in _closure(seeds, [d for d in deltas if d > 0], p - 1.0) if e > 0],
                p - 1.0,
            )
            z[1:] = _solve_with_start(col, rhs[1:], lhs_w, h, exps, n, p)
        else:
            z = toeplitz_lower_solve(col, rhs)
    except NumericalError as exc:
        return FodeResult(grid[:1], init[:1].reshape(1, 1), _name(p), False,
                          f"the Toeplitz solve failed: {exc}", 0)
    y = (z + _taylor(init, grid)).reshape(1, n)
    finite = np.isfinite(y[0])
    if not np.all(finite):
        k = int(np.argmin(finite))
        return FodeResult(grid[:k].copy(), y[:, :k].copy(), _name(p), False,
                          f"the solution is not finite from step {k} (t = {grid[k]:.6g}) on", 0)
    return FodeResult(grid, y, _name(p), True, "Toeplitz solve completed.", 0)


def _name(p: int) -> str:
    return "gl" if p == 1 else f"lubich-{p}"


def _taylor(init: FloatArray, t: FloatArray) -> FloatArray:
    out = np.zeros_like(t)
    for k, v in enumerate(init):
        if v != 0.0:
            out += v * t**k / math.factorial(k)
    return out


def _initial_terms(
    a: FloatArray, b: FloatArray, init: FloatArray, t: FloatArray, beta: float, p: int,
    u_exps: list[float],
) -> FloatArray:
    """sum_i a_i I^(beta - b_i) (T - T_i) over the lower terms, by the same quadrature.

    T - T_i = sum_{k >= ceil(b_i)} y0_k t^k / k!; using the discrete operator (not
    the exact t^(k + d) / Gamma(k + 1 + d)) makes y = T an exact discrete solution
    whenever it is an exact one (spec ch01-03 §1.11: the GL sum acts on y - T).
    """
    n = t.shape[0]
    h = float(t[1] - t[0])
    out = np.zeros(n)
    m = init.shape[0]
    for ai, bi in zip(a, b, strict=True):
        d = beta - bi
        poly = np.zeros(n)
        for k in range(math.ceil(bi), m):
            if init[k] != 0.0:
                poly += init[k] * t**k / math.factorial(k)
        if not np.any(poly):
            continue
        out += ai * h**d * _lubich_integral(d, poly, n, p, u_exps)
    return out


def _lubich_integral(
    d: float, x: FloatArray, n: int, p: int, exps: list[float], w: FloatArray | None = None
) -> FloatArray:
    """h^-d times the order-p Lubich integral of order d of x (n samples).

    Starting weights for the exponents ``exps`` are added when p > 1 and
    d > 0 (the correction of the non-smooth start, Lubich 1986). ``w`` are
    the weights ``lubich_weights(-d, n, p)`` when the caller has them.
    """
    if w is None:
        w = lubich_weights(-d, n, p)
    q: FloatArray = causal_convolve(w, x, n)
    if p > 1 and exps and d > 0.0:
        nodes, sw = starting_weights(w, d, exps, n)
        q += sw @ x[nodes]
    return q


def _solve_with_start(
    col: FloatArray,
    rhs: FloatArray,
    lhs_w: list[tuple[float, float, FloatArray]],
    h: float,
    exps: list[float],
    n: int,
    p: int,
) -> FloatArray:
    """Solve rows 1..n-1 (z_0 = 0) with starting-weight terms on z_1..z_s."""
    if p == 1 or not exps or not lhs_w or len(exps) >= n - 1:
        out: FloatArray = toeplitz_lower_solve(col, rhs)
        return out
    s = len(exps)
    corr = np.zeros((n, s))
    nodes = np.arange(1, s + 1)
    for ai, d, w in lhs_w:
        nd, sw = starting_weights(w, d, exps, n)
        corr += ai * h**d * sw
        nodes = nd
    # unknowns z_1 .. z_{n-1}; correction rows 1.. act on z[nodes] (nodes >= 1)
    base = toeplitz_lower_solve(col, rhs)
    basis = toeplitz_lower_solve(col, np.ascontiguousarray(corr[1:].T))  # (s, n-1)
    sel = nodes - 1
    small = np.eye(s) + basis[:, sel].T
    zs = np.linalg.solve(small, base[sel])
    out = base - zs @ basis
    return out
