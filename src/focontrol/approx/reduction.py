"""Sub-optimal H2 reduction of FO models to low-order rational ones (Book §12.4).

``reduce_h2`` fits ``R(s) exp(-tau s)`` with a rational R of orders (nb, na)
to a fractional-order transfer function (or to a high-order rational model,
as the book does with its Oustaloup approximations) by minimizing an H2
criterion evaluated by quadrature of the *exact* frequency response
(``FOTF.__call__``), with the delay kept exact on the imaginary axis. The
book's ``opt_app`` minimizes the same kind of criterion with Nelder-Mead and
stops early (its Example 8 models are not optima, docs/errata.md E12.5); here the
numerator is eliminated by linear least squares (variable projection), the
denominator is parametrized to be stable, and the remaining few parameters
are refined with ``scipy.optimize.least_squares`` to convergence from
several starting models.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import control
import numpy as np
from scipy.optimize import least_squares, minimize_scalar

from .._typing import ComplexArray, FloatArray
from .._validation import check_int, check_option, check_real
from .fitting import fit_frequency

__all__ = [
    "ReductionResult",
    "reduce_h2",
]

_CRITERIA = ("h2", "step")
_PANELS_PER_DECADE = 4
_NODES = 8
_LOG_BOUND = 60.0


@dataclass(frozen=True)
class ReductionResult:
    """Result of :func:`reduce_h2`.

    Attributes
    ----------
    model : control.TransferFunction
        Rational part R(s) of the reduced model (denominator monic, stable).
    delay : float
        Delay tau >= 0 of the reduced model ``R(s) exp(-tau s)``, including
        any delay of the original model; 0 when ``delay=False``.
    h2_error : float
        Value of the criterion at the result (a norm, not its square):
        ``||G - R e^{-tau s}||_2`` ("h2") or ``||(G - R e^{-tau s})/s||_2``
        ("step", the L2 norm of the step-response error).
    criterion : str
        "h2" or "step".
    success : bool
        True if the optimizer reported convergence and the criterion is
        finite.
    message : str
        The optimizer's message and the first-order optimality measure.
    nfev : int
        Number of criterion evaluations over all starts.
    """

    model: control.TransferFunction
    delay: float
    h2_error: float
    criterion: str
    success: bool
    message: str
    nfev: int

    def __repr__(self) -> str:
        num = np.asarray(self.model.num[0][0], dtype=float)
        den = np.asarray(self.model.den[0][0], dtype=float)
        return (
            f"ReductionResult(model=tf({np.array2string(num, precision=5)}, "
            f"{np.array2string(den, precision=5)}), delay={self.delay:.6g}, "
            f"h2_error={self.h2_error:.6g}, criterion={self.criterion!r}, "
            f"success={self.success}, message={self.message!r}, nfev={self.nfev})"
        )


def reduce_h2(
    sys: Any,
    nb: int,
    na: int,
    *,
    delay: bool = False,
    criterion: str = "h2",
    omega_range: tuple[float, float] = (1e-8, 1e8),
) -> ReductionResult:
    """Sub-optimal H2 rational (plus delay) approximation of a model.

    Parameters
    ----------
    sys : FOTF, str or control.TransferFunction
        Model to reduce: an FOTF (or a string parsed by
        :func:`focontrol.fotf`), evaluated exactly, or a continuous SISO
        rational model (e.g. an :func:`focontrol.approximate` result, to
        reproduce the book's setting).
    nb, na : int
        Numerator and denominator degrees of R, ``0 <= nb < na``.
    delay : bool, default False
        Also fit a delay ``tau >= 0`` (the book's ``key = 1``).
    criterion : {"h2", "step"}, default "h2"
        "h2": ``||G - R e^{-tau s}||_2`` (impulse-response error; needs G
        strictly proper with relative order > 1/2 and a finite DC gain).
        "step": ``||(G - R e^{-tau s})/s||_2`` with the DC gain matched,
        ``R(0) = G(0)`` (the step-response error; this is what the book's
        ``opt_app`` minimizes, docs/errata.md E12.4).
    omega_range : (float, float), default (1e-8, 1e8)
        Quadrature range in rad/s; the integrand beyond it is added by
        power-law extrapolation.

    Returns
    -------
    ReductionResult
        ``model`` (control.TransferFunction), ``delay``, ``h2_error`` (the
        criterion value), ``criterion``, ``success``, ``message``, ``nfev``.

    Raises
    ------
    TypeError
        If ``sys`` is not an FOTF, string or continuous SISO TransferFunction.
    ValueError
        If nb < 0, na < 1, nb >= na, the criterion is unknown, the range is
        invalid, or the criterion is infinite for this model (G not
        strictly proper enough, or an infinite DC gain), or ``sys`` is
        non-causal (a net factor exp(+T s)).

    Notes
    -----
    The criterion ``(1/pi) int_0^inf |E(j w)|**2 W(w) dw`` (``W = 1`` or
    ``1/w**2``) is evaluated with 8-point Gauss-Legendre panels in log
    frequency on ``omega_range``, bisected adaptively (from 4 per decade)
    until each panel's rule and the rules on its halves agree to 1e-11 of
    the total, plus analytic tails ``f0 exp(-p |u|)/p`` of the power law
    fitted at each edge (the slow algebraic tails of FO models). Against a
    60-digit Åström recursion on rational models the value agrees to about
    1e-12. The grid is refined for G before the optimization and once more
    for the final error G - R (re-optimizing if the value moved by more than
    1e-6). G is evaluated once per grid, so a criterion evaluation costs
    O(M (nb + na)) for M nodes (about 550 for the book's examples).

    For fixed denominator and delay the optimal numerator is a linear
    least-squares solution (variable projection); the denominator is a
    product of quadratics ``s**2 + e**p s + e**q`` (and one ``s + e**p``),
    hence always stable, refined by ``scipy.optimize.least_squares`` (TRF,
    tolerances 1e-12..1e-14). Starting denominators: the weighted
    Sanathanan-Koerner fit :func:`fit_frequency` of the same orders, the
    book's default ``(s + 1)**na`` and ``(s + c)**na`` for c = 0.1 and 10.
    With ``delay=True`` the delay is found by a scalar search (13-point grid
    on ``[0, 4/w3]``, w3 the -3 dB frequency of G, then a bounded Brent
    search) over the best denominator fit for each delay, because the
    impulse-response error jumps at t = tau and a joint Gauss-Newton step in
    tau is ill-posed. The best result is returned; the optimization is local.
    It reaches the book's criterion values or lower: Example 8, "step" on
    the Oustaloup model, 1.19773 (2/3), 0.22759 (3/4) and 0.016082 (4/5)
    against the book's 1.19781, 1.04166 and 0.32306; Example 9 FOLPD
    ``K = 0.99523, T = 3.5017, L = 0.6338``.

    References
    ----------
    Book §12.4, eqs. (12.8)-(12.12), listings ``opt_app``/``opt_fun``/
    ``geth2`` and Examples 8-9; errata: docs/errata.md E12.2-6
    (criterion is the step-response error with the DC gain fixed; optimizer
    is Nelder-Mead; early stops), item 9 (Example 9 delay 0.634).

    Examples
    --------
    >>> import focontrol as foc
    >>> G = foc.fotf("1/(s^2.3+3.2s^1.4+2.4s^0.9+1)")
    >>> r = foc.reduce_h2(G, 0, 1, delay=True, criterion="step")
    >>> r.success
    True
    """
    from ..lti import FOTF
    from ..lti._coerce import as_fotf

    if not isinstance(sys, FOTF):
        sys = as_fotf(sys, "sys")
    from ..lti._causality import noncausal_reason

    reason = noncausal_reason(sys)
    if reason is not None:
        raise ValueError(f"cannot reduce: {reason}")
    n_b = check_int("nb", nb, ge=0)
    n_a = check_int("na", na, ge=1)
    if not n_b < n_a:
        raise ValueError(f"nb must be < na (strictly proper model), got nb={n_b}, na={n_a}")
    crit = check_option("criterion", criterion, _CRITERIA)
    if not isinstance(delay, (bool, np.bool_)):
        raise TypeError(f"delay must be a bool, got {type(delay).__name__}")
    if not (isinstance(omega_range, tuple) and len(omega_range) == 2):
        raise TypeError("omega_range must be a tuple (lo, hi)")
    lo = check_real("omega_range[0]", omega_range[0], gt=0.0)
    hi = check_real("omega_range[1]", omega_range[1], gt=0.0)
    if not hi > lo * 10:
        raise ValueError(f"omega_range must span more than a decade, got ({lo:g}, {hi:g})")

    if isinstance(sys, FOTF):
        evaluate = sys.__call__
        dc = float(sys.dcgain())
        rel_order = float(sys.relative_order())
    elif isinstance(sys, control.TransferFunction):
        if sys.ninputs != 1 or sys.noutputs != 1 or not sys.isctime(strict=False):
            raise TypeError("sys must be a continuous SISO control.TransferFunction")
        if sys.dt is not None and sys.dt != 0:
            raise TypeError("sys must be continuous (dt = 0)")
        evaluate = sys.__call__
        dc = float(np.real(sys.dcgain()))
        num = np.trim_zeros(np.asarray(sys.num[0][0], dtype=float), "f")
        den = np.trim_zeros(np.asarray(sys.den[0][0], dtype=float), "f")
        rel_order = float(den.size - num.size)
    else:
        raise TypeError(
            f"sys must be an FOTF, a model string or a control.TransferFunction, "
            f"got {type(sys).__name__}"
        )
    if not math.isfinite(dc):
        raise ValueError(f"sys must have a finite DC gain for an H2 reduction, got {dc}")
    if crit == "h2" and not rel_order > 0.5:
        raise ValueError(
            f"sys must have a relative order > 0.5 for criterion 'h2' (finite H2 norm), "
            f"got {rel_order:g}; use criterion='step'"
        )
    return _reduce(evaluate, dc, n_b, n_a, bool(delay), crit, lo, hi)


# ---------------------------------------------------------------------------
# private implementation


@dataclass(frozen=True)
class _Quadrature:
    w: FloatArray  # nodes (rad/s)
    u: FloatArray  # log nodes
    du: FloatArray  # Gauss-Legendre weights in u = log(w)
    weight: FloatArray  # du * W(w) * w / pi: the criterion body is sum weight |E|**2
    u_lo: float
    u_hi: float


_GX, _GW = np.polynomial.legendre.leggauss(_NODES)


def _panel_nodes(edges: FloatArray) -> tuple[FloatArray, FloatArray]:
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    u = mid[:, None] + half[:, None] * _GX[None, :]
    du = half[:, None] * _GW[None, :]
    return u, du


def _jac(w: FloatArray, crit: str) -> FloatArray:
    # dw = w du; W = 1 ("h2") or 1/w**2 ("step")
    return (w if crit == "h2" else 1.0 / w) / math.pi


def _quadrature(
    lo: float, hi: float, crit: str, err: Any = None, max_panels: int = 4000
) -> _Quadrature:
    """Gauss-Legendre panels in log frequency, 4 per decade.

    With ``err`` (a callable w -> E(j w) on arrays) the panels are bisected
    adaptively until one 8-point rule and the two 8-point rules on its halves
    agree to 1e-11 of the total (sharp resonances, slow tails).
    """
    n_panels = max(1, math.ceil(_PANELS_PER_DECADE * math.log10(hi / lo)))
    edges = np.linspace(math.log(lo), math.log(hi), n_panels + 1)
    if err is not None:
        for _ in range(40):
            mids = 0.5 * (edges[1:] + edges[:-1])
            fine = np.sort(np.r_[edges, mids])
            u1, du1 = _panel_nodes(edges)
            u2, du2 = _panel_nodes(fine)
            w1, w2 = np.exp(u1), np.exp(u2)
            f1 = np.abs(err(w1.ravel())).reshape(w1.shape) ** 2 * _jac(w1, crit)
            f2 = np.abs(err(w2.ravel())).reshape(w2.shape) ** 2 * _jac(w2, crit)
            i1 = np.sum(f1 * du1, axis=1)
            i2 = np.sum(f2 * du2, axis=1).reshape(-1, 2).sum(axis=1)
            total = float(np.sum(i2))
            bad = np.abs(i1 - i2) > 1e-11 * max(total, 1e-300)
            if not np.any(bad) or edges.size - 1 + np.count_nonzero(bad) > max_panels:
                break
            edges = np.sort(np.r_[edges, mids[bad]])
    u, du = _panel_nodes(edges)
    u, du = u.ravel(), du.ravel()
    w = np.exp(u)
    return _Quadrature(
        w=w, u=u, du=du, weight=du * _jac(w, crit), u_lo=float(edges[0]), u_hi=float(edges[-1])
    )


def _criterion(q: _Quadrature, err: ComplexArray, scale: float = 0.0) -> tuple[float, bool]:
    """Criterion (a norm) including power-law tails; returns (value, finite).

    Beyond each end of the range the integrand in u = log w is extrapolated
    as ``f0 exp(-p |u - u_node|)`` from the two outermost nodes and
    integrated from the range edge to infinity (``p <= 0.02``: reported as
    not finite, unless the integrand there is negligible against its peak
    or against ``scale``, the peak of the model's own integrand).
    """
    e2 = np.abs(err) ** 2
    body = float(np.sum(e2 * q.weight))
    dens = e2 * q.weight / q.du  # integrand in u
    peak = max(float(np.max(dens)) if dens.size else 0.0, scale)
    tails = 0.0
    finite = True
    for i0, i1, edge in ((0, 1, q.u_lo), (-1, -2, q.u_hi)):
        f0, f1 = float(dens[i0]), float(dens[i1])
        if f0 <= 1e-15 * peak or f0 <= 1e-300:
            continue  # negligible at this end
        if f1 <= 1e-300:
            finite = False
            continue
        slope = math.log(f1 / f0) / abs(float(q.u[i1] - q.u[i0]))
        if slope <= 0.02:
            finite = False
            continue
        tails += f0 * math.exp(-slope * abs(float(q.u[i0]) - edge)) / slope
    return math.sqrt(max(body + tails, 0.0)), finite


def _den_from_params(theta: FloatArray, na: int) -> FloatArray:
    """Monic stable denominator (descending) from log-parameters."""
    den = np.array([1.0])
    k = 0
    for _ in range(na // 2):
        den = np.polymul(den, [1.0, math.exp(theta[k]), math.exp(theta[k + 1])])
        k += 2
    if na % 2:
        den = np.polymul(den, [1.0, math.exp(theta[k])])
    return den


def _params_from_den(den: FloatArray, na: int) -> FloatArray | None:
    """Log-parameters of a stable monic denominator (None if not stable)."""
    roots = np.roots(den)
    if roots.size != na or np.any(roots.real >= 0):
        return None
    cplx = sorted((r for r in roots if r.imag > 1e-12 * abs(r)), key=lambda r: abs(r))
    real = sorted(-r.real for r in roots if abs(r.imag) <= 1e-12 * abs(r))
    theta: list[float] = []
    quads: list[tuple[float, float]] = [(-2.0 * r.real, abs(r) ** 2) for r in cplx]
    if na % 2:
        lone = real.pop(0)
    while len(real) >= 2:
        r1, r2 = real.pop(0), real.pop(0)
        quads.append((r1 + r2, r1 * r2))
    for a, b in quads:
        theta += [math.log(a), math.log(b)]
    if na % 2:
        theta.append(math.log(lone))
    return np.asarray(theta, dtype=float)


def _reduce(
    evaluate: Any, dc: float, nb: int, na: int, fit_delay: bool, crit: str, lo: float, hi: float
) -> ReductionResult:
    shift = dc if crit == "step" else 0.0

    def g_minus(w: FloatArray) -> ComplexArray:
        out: ComplexArray = np.asarray(evaluate(1j * w), dtype=np.complex128) - shift
        return out

    q = _quadrature(lo, hi, crit, g_minus)
    g = g_minus(q.w) + shift
    if not np.all(np.isfinite(g)):
        raise ValueError("sys must be finite on the imaginary axis (no poles on it)")
    g_dens = np.abs(g - shift) ** 2 * q.weight / q.du
    scale = float(np.max(g_dens))
    _, finite0 = _criterion(q, g - shift)
    if crit == "h2" and not finite0:
        raise ValueError("sys has an infinite H2 norm on omega_range's tails; use 'step'")
    nfev = 0
    starts = _starts(q, g, nb, na, crit, dc)
    theta, res, msg, n = _optimize(q, g, dc, nb, na, fit_delay, crit, starts)
    nfev += n
    # re-check the criterion on a grid refined for the error itself; if the
    # optimum moved the error's features off the grid, optimize once more
    num, den, tau = _solve(q, g, dc, nb, na, fit_delay, crit, theta)
    value, _ = _criterion(q, g - _response(num, den, tau, 1j * q.w))

    def e_of(w: FloatArray) -> ComplexArray:
        out: ComplexArray = np.asarray(evaluate(1j * w), dtype=np.complex128)
        return out - _response(num, den, tau, 1j * w)

    q2 = _quadrature(lo, hi, crit, e_of)
    value2, _ = _criterion(q2, e_of(q2.w))
    if abs(value2 - value) > 1e-6 * max(value2, 1e-300):
        q = q2
        g = np.asarray(evaluate(1j * q.w), dtype=complex)
        den_th = theta[:-1] if fit_delay else theta
        theta, res, msg, n = _optimize(q, g, dc, nb, na, fit_delay, crit, [den_th, *starts])
        nfev += n
        num, den, tau = _solve(q, g, dc, nb, na, fit_delay, crit, theta)
    err = g - _response(num, den, tau, 1j * q.w)
    value, finite = _criterion(q, err, scale)
    success = bool(res.status > 0) and finite and math.isfinite(value)
    if not finite:
        msg += "; the criterion does not converge at the edges of omega_range"
    model = control.TransferFunction(num[::-1], den, 0)
    return ReductionResult(
        model=model,
        delay=tau,
        h2_error=value,
        criterion=crit,
        success=success,
        message=msg,
        nfev=nfev,
    )


def _solve(
    q: _Quadrature,
    g: ComplexArray,
    dc: float,
    nb: int,
    na: int,
    fit_delay: bool,
    crit: str,
    theta: FloatArray,
) -> tuple[FloatArray, FloatArray, float]:
    """Optimal ascending numerator for the denominator (and delay) in theta."""
    s = 1j * q.w
    sw = np.sqrt(q.weight)
    den = _den_from_params(theta, na)
    tau = float(theta[-1]) if fit_delay else 0.0
    a = np.polyval(den, s)
    ph = np.exp(-tau * s) if fit_delay else 1.0
    cols = s[:, None] ** np.arange(nb + 1) * (ph / a)[:, None]
    target = g
    if crit == "step":
        # DC gain matched: constant coefficient fixed to G(0) a(0)
        target = g - dc * den[-1] * cols[:, 0]
        cols = cols[:, 1:]
    if cols.shape[1]:
        mat = cols * sw[:, None]
        m = np.vstack([mat.real, mat.imag])
        r = np.r_[(target * sw).real, (target * sw).imag]
        coef, *_ = np.linalg.lstsq(m, r, rcond=None)
    else:
        coef = np.empty(0)
    num = np.r_[dc * den[-1], coef] if crit == "step" else np.asarray(coef, dtype=float)
    return num, den, tau


def _optimize(
    q: _Quadrature,
    g: ComplexArray,
    dc: float,
    nb: int,
    na: int,
    fit_delay: bool,
    crit: str,
    starts: list[FloatArray],
) -> tuple[FloatArray, Any, str, int]:
    """Local least-squares fits from every start; best (theta, res, msg, nfev)."""
    s = 1j * q.w
    sw = np.sqrt(q.weight)
    nfev = 0

    def residual(theta: FloatArray) -> FloatArray:
        num, den, tau = _solve(q, g, dc, nb, na, fit_delay, crit, theta)
        e = (g - _response(num, den, tau, s)) * sw
        return np.asarray(np.r_[e.real, e.imag], dtype=float)

    def fit_den(tau: float | None, th_starts: list[FloatArray]) -> tuple[float, FloatArray, Any]:
        nonlocal nfev
        best: tuple[float, FloatArray, Any] | None = None
        for th0 in th_starts:
            # log-parameters within exp(+-60): corners 1e-26..1e26 rad/s
            lb = np.full(th0.size, -_LOG_BOUND)
            ub = np.full(th0.size, _LOG_BOUND)

            def fun(th: FloatArray) -> FloatArray:
                return residual(th if tau is None else np.r_[th, tau])

            res = least_squares(
                fun,
                np.clip(th0, lb + 1e-9, ub - 1e-9),
                bounds=(lb, ub),
                method="trf",
                xtol=1e-12,
                ftol=1e-14,
                gtol=1e-12,
                max_nfev=200 * (th0.size + 1),
                x_scale="jac",
            )
            nfev += int(res.nfev)
            val = float(np.sum(res.fun**2))
            if best is None or val < best[0]:
                best = (val, np.asarray(res.x, dtype=float), res)
        assert best is not None
        return best

    if not fit_delay:
        _, theta, res = fit_den(None, starts)
        msg = f"{res.message} (first-order optimality {res.optimality:.2e})"
        return theta, res, msg, nfev
    # The delay is searched by a scalar minimization over tau of the best
    # denominator fit: the impulse-response error jumps at t = tau, so a
    # joint Gauss-Newton step in tau is ill-posed for "h2".
    tau_max = _delay_scale(q, g)
    grid = np.linspace(0.0, tau_max, 13)
    table = [fit_den(float(t), starts) for t in grid]
    i = int(np.argmin([row[0] for row in table]))
    warm = [table[i][1]]
    cache: dict[float, tuple[float, FloatArray, Any]] = {}

    def outer(t: float) -> float:
        row = fit_den(float(t), warm)
        cache[float(t)] = row
        return row[0]

    sol = minimize_scalar(
        outer,
        bounds=(grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]),
        method="bounded",
        options={"xatol": 1e-10 * tau_max},
    )
    t_best = float(sol.x)
    row = cache.get(t_best) or fit_den(t_best, warm)
    if row[0] > table[i][0]:
        t_best, row = float(grid[i]), table[i]
    _, th, res = row
    msg = (
        f"{res.message} (first-order optimality {res.optimality:.2e}); delay search: "
        f"{'converged' if sol.success else sol.message}"
    )
    if not sol.success:
        res.status = 0
    return np.r_[th, t_best], res, msg, nfev


def _delay_scale(q: _Quadrature, g: ComplexArray) -> float:
    """Largest delay searched: 4 / w3 with w3 the -3 dB frequency of |G|."""
    mag = np.abs(g)
    ref = mag[0] if mag[0] > 0 else float(np.max(mag))
    below = np.flatnonzero(mag < ref / math.sqrt(2.0))
    w3 = float(q.w[below[0]]) if below.size else 1.0
    return 4.0 / w3


def _response(num: FloatArray, den: FloatArray, tau: float, s: Any) -> ComplexArray:
    r = np.polynomial.polynomial.polyval(s, num) / np.polyval(den, s)
    if tau:
        r = r * np.exp(-tau * s)
    return np.asarray(r, dtype=complex)


def _starts(
    q: _Quadrature, g: ComplexArray, nb: int, na: int, crit: str, dc: float
) -> list[FloatArray]:
    dens: list[FloatArray] = []
    # weighted SK fit of the same orders (stable reflection) on the nodes
    # where the integrand matters
    dens_w = np.abs(g - (dc if crit == "step" else 0.0)) ** 2 * q.weight
    keep = dens_w > 1e-12 * np.max(dens_w)
    if np.count_nonzero(keep) >= nb + na + 1:
        try:
            fit = fit_frequency(
                q.w[keep], g[keep], nb, na, weights=q.weight[keep], iterations=30, stable=True
            )
            den = np.asarray(fit.den[0][0], dtype=float)
            dens.append(den / den[0])
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            pass
    for c in (1.0, 0.1, 10.0):
        dens.append(np.asarray(np.poly(np.full(na, -c)).real, dtype=float))
    thetas = []
    for den in dens:
        th = _params_from_den(den, na)
        if th is not None:
            thetas.append(th)
    return thetas
