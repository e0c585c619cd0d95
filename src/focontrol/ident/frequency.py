"""Frequency-domain identification of commensurate FO models (Book §14.2).

The model (14.3) is H(s) = sum_k a_k s^{k q} / sum_k b_k s^{k q} with b_m = 1,
a rational function of lambda = s^q. For a fixed q the coefficients are a
(re-weighted) linear least-squares problem: Levy's equation error and the
Sanathanan–Koerner iteration that turns it into the output error.

Basis. The unknowns are solved in the scaled variable x = (s / omega_c)^q
(omega_c the geometric mean of the frequencies) and in the orthonormal
basis of real polynomials in x that the Arnoldi process builds on the
sample points (Vandermonde with Arnoldi, see ``_basis``), not in the
monomials x^k: frequency scaling alone leaves columns that span 10^{k q D}
over D decades, while the Arnoldi columns are orthonormal, so the
conditioning of the least-squares matrix is that of the fitting problem, not
of the basis. Measured on a 20/20 model in s^0.5 over six decades (400
points, relative weights): the Levy/SK solve reproduces the response to
5e-11 in the Arnoldi basis and only to 7e-4 in the scaled monomials. The
solution is converted to the monomial coefficients of the FOTF once, at the
end, by a backward-stable fit of the basis polynomial's values; at such
degrees the FOTF's own sum of terms then carries about 1e-6 relative error
(rounding in sum a_k s^{kq}), the price of the monomial representation.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.optimize

from .._errors import NumericalError
from .._typing import ComplexArray, FloatArray
from .._validation import as_complex_array, as_float_array, check_int, check_option, check_real
from ..lti import FOTF
from ._basis import ArnoldiBasis
from ._result import IdentResult, jacobian_statistics

__all__ = ["fit_fotf_frequency"]

_METHODS = ("sk", "levy", "vinagre")
#: condition number of the scaled LS matrix above which the fit is singular
_SINGULAR_COND = 1e13


def fit_fotf_frequency(
    w: Any,
    H: Any,
    *,
    q: float | None,
    n: int,
    m: int | None = None,
    method: str = "sk",
    weights: Any = None,
    iterations: int = 30,
    level: float = 0.95,
    q_bounds: tuple[float, float] = (0.05, 2.0),
) -> IdentResult:
    """Fit a commensurate FO transfer function to frequency-response data.

    Parameters
    ----------
    w : array_like
        Frequencies in rad/s, 1-D, finite, > 0 and distinct.
    H : array_like
        Complex response at ``w``, same shape.
    q : float or None
        Base order, 0 < q <= 2. None: q is estimated too (variable
        projection: for each trial q the coefficients are the linear
        least-squares solution, and the output error is minimized over q
        inside ``q_bounds``, first on a grid of 40 values, then by Brent's
        method).
    n : int
        Numerator degree in s^q (book's n in (14.3)), >= 0.
    m : int, optional
        Denominator degree in s^q, >= 0 (default ``n``); n <= m gives a
        proper model (docs/errata.md E14.1).
    method : {"sk", "levy", "vinagre"}, default "sk"
        ``"levy"``: one equation-error solve, min sum W_k |N_k - H_k D_k|^2.
        ``"vinagre"``: the same solve weighted by the discretized cost
        (14.5), W_k Delta omega_k / omega_k^2 (Parseval's form of the
        step-response error energy). ``"sk"``: Levy followed by
        Sanathanan–Koerner iterations, weights W_k / |D_{i-1}(j omega_k)|^2,
        which converge to the output error sum W_k |H_k - N_k/D_k|^2.
    weights : array_like, optional
        Non-negative weights W_k of the squared errors, same shape as w
        (default 1). ``1 / abs(H)**2`` fits relative errors.
    iterations : int, default 30
        Largest number of SK iterations (``"sk"`` only), >= 0.
    level : float, default 0.95
        Confidence level of the intervals, 0 < level < 1.
    q_bounds : (float, float), default (0.05, 2.0)
        Search interval of q when ``q`` is None.

    Returns
    -------
    IdentResult
        ``model`` the FOTF; ``params`` ``a0..an`` (numerator coefficients of
        s^{k q}), ``b0..b(m-1)`` (denominator; b_m = 1 is fixed) and ``q``
        when estimated; ``stderr``/``ci`` from the Jacobian of the weighted
        output error; ``cost`` = sum W_k |H_k - model(j omega_k)|^2;
        ``residuals`` the weighted errors stacked [Re; Im]; ``cond`` the
        condition number of the final column-scaled LS matrix (Arnoldi
        basis). ``success`` is False with a ``message`` when that matrix is
        numerically singular (cond > 1e13: over-parametrized orders,
        pole-zero cancellations) or the model is not finite at the data.

    Raises
    ------
    ValueError
        If ``w`` is not 1-D, finite, positive and distinct, ``H`` or
        ``weights`` have another shape, a weight is negative, ``q``, ``n``,
        ``m``, ``method``, ``iterations``, ``level`` or ``q_bounds`` are out
        of range, or there are fewer than p + 1 real equations for the p
        unknowns (too few points).
    NumericalError
        If the least-squares solve produces non-finite coefficients.

    Notes
    -----
    Basis: Vandermonde with Arnoldi on x = (j omega / omega_c)^q with the
    real inner product (module docstring); the book asks for QR or SVD on
    column-scaled stacked equations, which this refines, and its condition
    numbers (5.39e21 for q = 1 ...) depend on grid and scaling and are not
    reproduced. ``"sk"`` ends with a few Levenberg–Marquardt steps on the
    output error (analytic Jacobian, kept only if the cost decreases): the
    SK fixed point is not the output-error minimizer for noisy data, and the
    intervals are those of the minimizer. A model of the class is recovered from its own samples to
    rounding error (about 1e-13 relative for the Randles circuit at q = 0.25,
    n = m = 5). The intervals assume independent errors of equal variance
    in the weighted residuals; they are asymptotic (exact for a
    linear-in-parameters model, m = 0). Cost O(M (n + m)^2) per iteration
    for M frequencies.

    References
    ----------
    Book §14.2, eqs. (14.3)-(14.5); docs/errata.md E14.1, E14.2.
    C.K. Sanathanan, J. Koerner, IEEE Trans. Automat. Control 8 (1963);
    E.C. Levy, IRE Trans. Automat. Control 4 (1959); B.M. Vinagre et al.,
    frequency-domain identification of FO systems (the cost (14.5));
    P.D. Brubeck, Y. Nakatsukasa, L.N. Trefethen, "Vandermonde with
    Arnoldi", SIAM Review 63 (2021).

    Examples
    --------
    >>> import numpy as np, focontrol as foc
    >>> w = np.logspace(-2, 2, 60)
    >>> G = foc.fotf("(s^0.5 + 2)/(s + 3 s^0.5 + 1)")
    >>> r = foc.fit_fotf_frequency(w, G.frequency_response(w), q=0.5, n=1, m=2)
    >>> round(r.params["a1"], 10), round(r.params["b1"], 10)
    (1.0, 3.0)
    """
    om = as_float_array("w", w)
    if om.size == 0:
        raise ValueError("w must contain at least one frequency")
    if np.any(om <= 0):
        raise ValueError(f"w must be > 0, got min {float(np.min(om)):g}")
    if np.unique(om).size != om.size:
        raise ValueError("w must not contain repeated frequencies")
    h = as_complex_array("H", H, ndim=None)
    if h.shape != om.shape:
        raise ValueError(f"H must have shape {om.shape} like w, got {h.shape}")
    nn = check_int("n", n, ge=0)
    mm = nn if m is None else check_int("m", m, ge=0)
    meth = check_option("method", method, _METHODS)
    n_it = check_int("iterations", iterations, ge=0)
    lev = check_real("level", level, gt=0.0, lt=1.0)
    wt = _weights(weights, om)
    if meth == "vinagre":
        wt = wt * _parseval_weights(om)
    free_q = q is None
    nunk = nn + 1 + mm + (1 if free_q else 0)
    if 2 * int(np.count_nonzero(wt > 0)) <= nunk:
        raise ValueError(
            f"too few points: {nunk} unknowns (n={nn}, m={mm}"
            f"{', q' if free_q else ''}) need more than {nunk} real equations, "
            f"got {2 * int(np.count_nonzero(wt > 0))} (2 per frequency with a non-zero weight)"
        )
    if free_q:
        lo, hi = _bounds(q_bounds)
        qq = _search_q(om, h, wt, nn, mm, meth, n_it, lo, hi)
    else:
        qq = check_real("q", q, gt=0.0, le=2.0)
    wc = math.exp(float(np.mean(np.log(om))))
    fit = _fit_fixed_q(om, h, wt, qq, nn, mm, meth, n_it, wc)
    if meth == "sk" and fit.cond <= _SINGULAR_COND:
        fit = _polish(om, h, wt, qq, nn, mm, fit, wc)
    return _result(om, h, wt, qq, nn, mm, fit, free_q, lev, meth, n_it)


# ---------------------------------------------------------------------------
# private implementation


def _weights(weights: Any, om: FloatArray) -> FloatArray:
    if weights is None:
        return np.ones_like(om)
    wt = as_float_array("weights", weights, ndim=None)
    if wt.shape != om.shape:
        raise ValueError(f"weights must have shape {om.shape} like w, got {wt.shape}")
    if np.any(wt < 0):
        raise ValueError(f"weights must be >= 0, got min {float(np.min(wt)):g}")
    return wt


def _bounds(b: Any) -> tuple[float, float]:
    if not isinstance(b, (tuple, list)) or len(b) != 2:
        raise ValueError(f"q_bounds must be a pair (low, high), got {b!r}")
    lo = check_real("q_bounds[0]", b[0], gt=0.0)
    hi = check_real("q_bounds[1]", b[1], gt=lo, le=2.0)
    return lo, hi


def _parseval_weights(om: FloatArray) -> FloatArray:
    """Discretized d omega / omega^2 of (14.5) (trapezoidal cell widths)."""
    order = np.argsort(om)
    ws = om[order]
    if ws.size == 1:
        cell = np.ones(1)
    else:
        edges = np.r_[ws[0], 0.5 * (ws[1:] + ws[:-1]), ws[-1]]
        cell = np.diff(edges)
    out = np.empty_like(om)
    out[order] = cell / ws**2
    return out / float(np.max(out))


class _Fit:
    """Coefficients in s^{kq} (ascending), b_m = 1, and the LS diagnostics."""

    def __init__(
        self, a: FloatArray, b: FloatArray, cond: float, its: int, polished: bool = False
    ) -> None:
        self.a = a
        self.b = b
        self.cond = cond
        self.its = its
        self.polished = polished


def _fit_fixed_q(
    om: FloatArray,
    h: ComplexArray,
    wt: FloatArray,
    q: float,
    n: int,
    m: int,
    meth: str,
    n_it: int,
    wc: float,
) -> _Fit:
    x: ComplexArray = ((1j * om / wc) ** q).astype(np.complex128)
    basis = ArnoldiBasis.build(x, max(n, m))
    qn = basis.q[:, : n + 1]
    qd = basis.q[:, : m + 1]
    den_w = np.ones_like(om)
    best: tuple[float, FloatArray, FloatArray, float] | None = None
    its = 0
    prev = math.inf
    floor = 1e-26 * float(np.sum(wt * np.abs(h) ** 2))
    for it in range(1 + (n_it if meth == "sk" else 0)):
        cn, cd, cond = _levy_step(qn, qd, h, wt / den_w**2)
        nv = qn @ cn
        dv = qd @ cd
        with np.errstate(divide="ignore", invalid="ignore"):
            err = float(np.sum(wt * np.abs(h - nv / dv) ** 2))
        if not math.isfinite(err):
            err = math.inf
        if best is None or err < best[0]:
            best = (err, cn, cd, cond)
        its = it
        if np.any(dv == 0) or not np.all(np.isfinite(dv)):
            break
        den_w = np.abs(dv)
        if abs(prev - err) <= 1e-10 * max(err, 1e-300) or err <= floor:
            break
        prev = err
    assert best is not None
    _, cn, cd, cond = best
    ax = _to_monomials(x, qn @ cn, n)
    bx = _to_monomials(x, qd @ cd, m)
    # x^k = s^{kq} / wc^{kq}
    a = ax / wc ** (q * np.arange(n + 1))
    b = bx / wc ** (q * np.arange(m + 1))
    lead = b[-1]
    if lead == 0 or not math.isfinite(lead):
        raise NumericalError("fit_fotf_frequency: the fitted denominator has no leading term")
    a = a / lead
    b = b / lead
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise NumericalError("fit_fotf_frequency: non-finite coefficients")
    return _Fit(a, b, cond, its)


def _to_monomials(x: ComplexArray, values: ComplexArray, deg: int) -> FloatArray:
    """Real monomial coefficients c (ascending in x) with sum c_k x^k = values.

    Least squares on rows scaled to relative error and columns to unit norm
    (backward stable: the *values* are reproduced to about eps times the
    row-wise growth, which is what the model's response needs; the
    coefficients themselves may be ill-determined at high degree). Exact
    conversion through the Arnoldi recurrence amplifies rounding by the
    condition number of the monomial basis instead.
    """
    mag = np.abs(values)
    rw = 1.0 / np.where(mag > 0, mag, max(float(np.max(mag)), 1e-300))
    v = x[:, None] ** np.arange(deg + 1) * rw[:, None]
    real = np.vstack([v.real, v.imag])
    scale = np.linalg.norm(real, axis=0)
    scale[scale == 0] = 1.0
    rhs = values * rw
    sol = np.linalg.lstsq(real / scale, np.r_[rhs.real, rhs.imag], rcond=None)[0]
    return np.asarray(sol / scale, dtype=float)


def _levy_step(
    qn: ComplexArray, qd: ComplexArray, h: ComplexArray, wt: FloatArray
) -> tuple[FloatArray, FloatArray, float]:
    """Equation error with the top denominator basis coefficient fixed to 1."""
    m = qd.shape[1] - 1
    sw = np.sqrt(wt)
    mat = np.hstack([qn, -h[:, None] * qd[:, :m]]) * sw[:, None]
    rhs = h * qd[:, m] * sw
    real = np.vstack([mat.real, mat.imag])
    r = np.r_[rhs.real, rhs.imag]
    scale = np.linalg.norm(real, axis=0)
    scale[scale == 0] = 1.0
    sol, _, _, sv = np.linalg.lstsq(real / scale, r, rcond=None)
    cond = float(sv[0] / sv[-1]) if sv.size and sv[-1] > 0 else math.inf
    c = sol / scale
    if not np.all(np.isfinite(c)):
        raise NumericalError("fit_fotf_frequency: least-squares solve gave non-finite values")
    nb = qn.shape[1]
    return c[:nb], np.r_[c[nb:], 1.0], cond


def _polish(
    om: FloatArray,
    h: ComplexArray,
    wt: FloatArray,
    q: float,
    n: int,
    m: int,
    fit: _Fit,
    wc: float,
) -> _Fit:
    """Gauss-Newton on the output error from the SK fixed point.

    SK's fixed point is not the output-error minimizer when the data are
    noisy; a few trust-region steps (in the scaled variable, analytic
    Jacobian) make it one, so the Jacobian intervals apply. Kept only if the
    cost decreases.
    """
    x = (1j * om / wc) ** q
    sw = np.sqrt(wt)
    kn = wc ** (q * np.arange(n + 1))
    kd = wc ** (q * np.arange(m + 1))
    p0 = np.r_[fit.a * kn, fit.b[:m] * kd[:m]] / kd[m]

    def model(p: FloatArray) -> tuple[ComplexArray, ComplexArray]:
        nv = np.polynomial.polynomial.polyval(x, p[: n + 1])
        dv = np.polynomial.polynomial.polyval(x, np.r_[p[n + 1 :], 1.0])
        return nv, dv

    def res(p: FloatArray) -> FloatArray:
        nv, dv = model(p)
        with np.errstate(all="ignore"):
            e = sw * (nv / dv - h)
        r = np.r_[e.real, e.imag]
        return np.where(np.isfinite(r), r, 1e150)

    def jac(p: FloatArray) -> FloatArray:
        nv, dv = model(p)
        with np.errstate(all="ignore"):
            g = nv / dv
            cols = [x**k / dv for k in range(n + 1)] + [-g * x**k / dv for k in range(m)]
            jc = np.column_stack(cols) * sw[:, None]
        out = np.vstack([jc.real, jc.imag])
        return np.where(np.isfinite(out), out, 0.0)

    r0 = res(p0)
    try:
        sol = scipy.optimize.least_squares(
            res, p0, jac=jac, method="lm", x_scale="jac", xtol=1e-15, ftol=1e-15, gtol=1e-15,
            max_nfev=50 * (p0.size + 1),
        )  # fmt: skip
    except (ValueError, np.linalg.LinAlgError):
        return fit
    if not (np.all(np.isfinite(sol.x)) and 2.0 * sol.cost < float(r0 @ r0)):
        return fit
    a = sol.x[: n + 1] * kd[m] / kn
    b = np.r_[sol.x[n + 1 :], 1.0] * kd[m] / kd
    return _Fit(a, b, fit.cond, fit.its, polished=True)


def _search_q(
    om: FloatArray,
    h: ComplexArray,
    wt: FloatArray,
    n: int,
    m: int,
    meth: str,
    n_it: int,
    lo: float,
    hi: float,
) -> float:
    wc = math.exp(float(np.mean(np.log(om))))

    def cost(qv: float, polish: bool = False) -> float:
        try:
            f = _fit_fixed_q(om, h, wt, qv, n, m, meth, n_it, wc)
            if polish and f.cond <= _SINGULAR_COND:
                f = _polish(om, h, wt, qv, n, m, f, wc)
        except NumericalError:
            return math.inf
        e = _model_error(om, h, f.a, f.b, qv)
        return float(np.sum(wt * np.abs(e) ** 2))

    # grid on the SK cost (cheap), then Brent on the profile of the output
    # error (SK + polish for "sk"), so q and the coefficients minimize it jointly
    grid = np.linspace(lo, hi, 40)
    vals = np.array([cost(float(g)) for g in grid])
    k = int(np.argmin(vals))
    a = grid[max(k - 1, 0)]
    b = grid[min(k + 1, grid.size - 1)]
    pol = meth == "sk"
    res = scipy.optimize.minimize_scalar(
        lambda qv: cost(qv, pol), bounds=(a, b), method="bounded", options={"xatol": 1e-10}
    )
    return float(res.x) if res.fun <= cost(float(grid[k]), pol) else float(grid[k])


def _model_error(
    om: FloatArray, h: ComplexArray, a: FloatArray, b: FloatArray, q: float
) -> ComplexArray:
    lam = (1j * om) ** q
    nv = np.polynomial.polynomial.polyval(lam, a)
    dv = np.polynomial.polynomial.polyval(lam, b)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.asarray(h - nv / dv, dtype=complex)


def _result(
    om: FloatArray,
    h: ComplexArray,
    wt: FloatArray,
    q: float,
    n: int,
    m: int,
    fit: _Fit,
    free_q: bool,
    level: float,
    meth: str,
    n_it: int,
) -> IdentResult:
    a, b = fit.a, fit.b
    orders_n = q * np.arange(n + 1)
    orders_d = q * np.arange(m + 1)
    model = FOTF(a[::-1], orders_n[::-1], b[::-1], orders_d[::-1])
    s = 1j * om
    lam = s**q
    nv = np.polynomial.polynomial.polyval(lam, a)
    dv = np.polynomial.polynomial.polyval(lam, b)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        g = nv / dv
        e = h - g
    sw = np.sqrt(wt)
    res = np.r_[(sw * e).real, (sw * e).imag]
    finite = bool(np.all(np.isfinite(res)))
    names = [f"a{k}" for k in range(n + 1)] + [f"b{k}" for k in range(m)]
    values = np.r_[a, b[:m]]
    cols = [lam**k / dv for k in range(n + 1)] + [-g * lam**k / dv for k in range(m)]
    if free_q:
        ln = np.log(s)
        # d/dq sum c_k lam^k = sum k c_k lam^k ln s
        dn = np.polynomial.polynomial.polyval(lam, a * np.arange(n + 1)) * ln
        dd = np.polynomial.polynomial.polyval(lam, b * np.arange(m + 1)) * ln
        cols.append((dn - g * dd) / dv)
        names.append("q")
        values = np.r_[values, q]
    params = {k: float(v) for k, v in zip(names, values, strict=True)}
    if not finite:
        inf = dict.fromkeys(names, math.inf)
        return IdentResult(
            model, params, inf, dict.fromkeys(names, (-math.inf, math.inf)), math.inf,
            res, fit.cond, False, "the fitted model is not finite at the data (a pole on "
            "the frequency axis)", level, res.size, meth,
        )  # fmt: skip
    # residual r = sw (h - g): dr/dtheta = -sw dg/dtheta
    jc = np.column_stack(cols) * sw[:, None]
    jac = -np.vstack([jc.real, jc.imag])
    stderr, ci, _, rank = jacobian_statistics(names, values, jac, res, level)
    cost = float(res @ res)
    ok = True
    msg = f"{meth}: linear least-squares solve"
    if meth == "sk":
        msg = (
            f"sk: stopped at the iteration limit ({fit.its})"
            if fit.its >= n_it and n_it > 0
            else f"sk: converged after {fit.its} iteration(s)"
        )
        if fit.polished:
            msg += ", then Levenberg-Marquardt on the output error"
    with np.errstate(divide="ignore", invalid="ignore"):
        relerr = float(np.max(np.where(np.abs(h) > 0, np.abs(e) / np.abs(h), np.abs(e))))
    msg += f"; max relative error of the response {relerr:.3g}"
    if fit.cond > _SINGULAR_COND:
        ok = False
        msg = (
            f"the least-squares problem is numerically singular (cond {fit.cond:.3g} > "
            f"{_SINGULAR_COND:g}): the data do not determine the coefficients of n={n}, "
            f"m={m} (pole-zero cancellations or more terms than the data need; the "
            f"response still fits to max relative error {relerr:.3g}); lower n and m"
        )
    elif rank < len(names):
        ok = False
        msg = (
            f"the parameters are not identifiable (Jacobian rank {rank} < {len(names)}): "
            "their standard errors are infinite"
        )
    return IdentResult(
        model, params, stderr, ci, cost, res, fit.cond, ok, msg, level, res.size,
        meth if not free_q else f"{meth}, q estimated",
    )  # fmt: skip
