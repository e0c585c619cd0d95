"""Time-domain (output-error) identification of FO models (Book §14.2).

The parameters minimize sum_k (y_k - yhat_k(theta))^2, yhat the simulated
response to the measured input. The simulation is Lubich's convolution
quadrature of the model's FODE solved as one lower-triangular Toeplitz system
(:func:`focontrol.fode.solve_linear_fode`, O(N log N) per simulation,
error O(h^p) for smooth or step inputs), the dead time a linear-interpolation
shift of the response.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize

from .._errors import NumericalError
from .._typing import FloatArray
from .._validation import as_float_array, check_int, check_option, check_real, check_uniform_grid
from ..fode import solve_linear_fode
from ..lti import FOTF
from ._result import IdentResult, jacobian_statistics
from .templates import TEMPLATES, Parts

__all__ = ["ModelSelection", "fit_fotf_time", "select_model", "simulate_parts"]

_INITIAL = ("zero", "caputo", "offset")
#: relative singular value of the column-scaled finite-difference Jacobian
#: below which a parameter direction counts as not identifiable
_RANK_RTOL = 1e-7

Simulator = Callable[[Parts, FloatArray, FloatArray, float, int], FloatArray]


def simulate_parts(parts: Parts, t: FloatArray, u: FloatArray, h: float, order: int) -> FloatArray:
    """Response d u + (num/den) e^{-L s} u on the uniform grid t (zero state)."""
    nc, no = parts.num
    dc, do = parts.den
    res = solve_linear_fode(dc, do, u, t, num=nc, num_orders=no, order=order)
    if not res.success:
        raise NumericalError(f"simulation failed: {res.message}")
    y = np.asarray(res.y[0], dtype=float)
    if parts.delay > 0:
        y = np.interp(t - parts.delay, t, y, left=0.0)
    return y + parts.direct * u


def _free_response(parts: Parts, t: FloatArray, order: int) -> FloatArray:
    """Response to the Caputo initial value y(0) = 1 (higher derivatives 0), u = 0.

    Y = (den(s) - den_0) / (s den(s)): 1 - den_0 * step response of 1/den.
    """
    dc, do = parts.den
    a0 = float(np.sum(dc[do == 0.0]))
    if a0 == 0.0:
        return np.ones_like(t)
    res = solve_linear_fode(dc, do, np.ones_like(t), t, order=order)
    return np.asarray(1.0 - a0 * res.y[0], dtype=float)


def _parts_of(model: FOTF) -> Parts:
    num, den = model.num, model.den
    nc, no = np.asarray(num.coeffs, float), np.asarray(num.orders, float)
    dc, do = np.asarray(den.coeffs, float), np.asarray(den.orders, float)
    top = float(np.max(do))
    d = 0.0
    if no.size and float(np.max(no)) > top + 1e-12:
        raise ValueError(f"structure must return proper models, got {model!r}")
    at_top = np.abs(no - top) <= 1e-12
    if np.any(at_top):
        d = float(np.sum(nc[at_top])) / float(np.sum(dc[np.abs(do - top) <= 1e-12]))
        # num - d den, without the top term
        allo = np.r_[no[~at_top], do]
        allc = np.r_[nc[~at_top], -d * dc]
        keep = np.abs(allo - top) > 1e-12
        allo, allc = allo[keep], allc[keep]
        uo = np.unique(allo)
        nc = np.array([allc[allo == o].sum() for o in uo])
        no = uo
        if nc.size == 0:
            nc, no = np.zeros(1), np.zeros(1)
    return Parts(d, (nc, no), (dc, do), float(model.delay))


def _model_of(parts: Parts) -> FOTF:
    nc, no = parts.num
    dc, do = parts.den
    g = FOTF(nc, no, dc, do, delay=parts.delay)
    return g + parts.direct if parts.direct != 0.0 else g


@dataclass(frozen=True)
class _Problem:
    names: tuple[str, ...]
    x0: FloatArray
    lower: FloatArray
    upper: FloatArray
    parts: Callable[[FloatArray], Parts]
    label: str


def _problem(
    structure: Any,
    p0: Mapping[str, float] | None,
    bounds: Mapping[str, tuple[float, float]] | None,
    t: FloatArray,
    u: FloatArray,
    y: FloatArray,
) -> _Problem:
    if isinstance(structure, str):
        tpl = TEMPLATES.get(structure.strip().lower())
        if tpl is None:
            raise ValueError(
                f"structure must be one of {sorted(TEMPLATES)} or a callable returning an "
                f"FOTF, got {structure!r}"
            )
        x0 = tpl.start(t, u, y)
        if not p0 and tpl.name in _GRID_START and not _step_like(u):
            x0 = _grid_start(tpl.name, t, u, y, x0)
        names = tpl.names
        lo = np.array(tpl.lower, float)
        hi = np.array(tpl.upper, float)
        parts_fn = tpl.parts
        label = tpl.name
    elif callable(structure):
        if not p0:
            raise ValueError(
                "p0 (a dict of named starting values) is required with a callable structure"
            )
        names = tuple(p0)
        x0 = np.zeros(len(names))
        lo = np.full(len(names), -math.inf)
        hi = np.full(len(names), math.inf)
        fn = structure

        def parts_fn(x: FloatArray) -> Parts:
            g = fn(dict(zip(names, (float(v) for v in x), strict=True)))
            if not isinstance(g, FOTF):
                raise TypeError(f"structure must return an FOTF, got {type(g).__name__}")
            return _parts_of(g)

        label = getattr(structure, "__name__", "custom")
    else:
        raise TypeError(
            f"structure must be a template name or a callable, got {type(structure).__name__}"
        )
    if p0:
        for k, v in p0.items():
            if k not in names:
                raise ValueError(f"p0 has an unknown parameter {k!r}; parameters are {list(names)}")
            x0[names.index(k)] = check_real(f"p0[{k!r}]", v)
    if bounds:
        for k, (a, b) in bounds.items():
            if k not in names:
                raise ValueError(
                    f"bounds has an unknown parameter {k!r}; parameters are {list(names)}"
                )
            i = names.index(k)
            lo[i] = check_real(f"bounds[{k!r}][0]", a, finite=False)
            hi[i] = check_real(f"bounds[{k!r}][1]", b, finite=False)
            if not lo[i] <= hi[i]:
                raise ValueError(f"bounds[{k!r}] must have low <= high, got ({a}, {b})")
    span = np.maximum(np.abs(x0), 1e-8) * 1e-9
    open_lo = np.isfinite(lo) & (lo < hi)
    open_hi = np.isfinite(hi) & (lo < hi)
    x0 = np.clip(x0, lo + np.where(open_lo, span, 0.0), hi - np.where(open_hi, span, 0.0))
    x0 = np.where(lo == hi, lo, x0)
    return _Problem(names, x0, lo, hi, parts_fn, label)


#: templates whose default start is searched on a grid for non-step inputs
_GRID_START = ("fofopdt", "foipdt")


def _step_like(u: FloatArray) -> bool:
    return bool(np.all(u[1:] == u[1])) if u.size > 1 else True


def _grid_start(
    name: str, t: FloatArray, u: FloatArray, y: FloatArray, x0: FloatArray
) -> FloatArray:
    """Coarse grid over the nonlinear parameters, gain by linear least squares.

    For a general input the step heuristics of the templates do not apply;
    the response is linear in K, so each grid point costs one simulation.
    """
    span = float(t[-1] - t[0]) or 1.0
    h = float(t[1] - t[0])
    best = (math.inf, x0)
    lags = (0.0, 0.02 * span, 0.06 * span, 0.15 * span)
    alphas = (0.5, 0.8, 1.0, 1.3)
    taus = tuple(span * f for f in (0.003, 0.01, 0.03, 0.1, 0.3)) if name == "fofopdt" else (1.0,)
    for lag in lags:
        for al in alphas:
            for tc in taus:
                x = np.array([1.0, lag, tc, al]) if name == "fofopdt" else np.array([1.0, lag, al])
                try:
                    yh = simulate_parts(TEMPLATES[name].parts(x), t, u, h, 1)
                except (NumericalError, ValueError):
                    continue
                den = float(yh @ yh)
                if den <= 0 or not math.isfinite(den):
                    continue
                k = float(yh @ y) / den
                cost = float(np.sum((k * yh - y) ** 2))
                if cost < best[0]:
                    x[0] = k
                    best = (cost, x)
    return best[1]


def fit_fotf_time(
    t: Any,
    u: Any,
    y: Any,
    *,
    structure: Any = "fofopdt",
    p0: Mapping[str, float] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    initial: str = "zero",
    order: int = 2,
    level: float = 0.95,
    max_nfev: int = 2000,
    simulator: Simulator | None = None,
) -> IdentResult:
    """Fit an FO model to sampled input/output data by output error.

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniform time grid t_k = k h from 0.
    u, y : array_like, shape (N,)
        Measured input and output samples (u_0 counts: a step is u = 1
        from t = 0).
    structure : str or callable, default "fofopdt"
        A template: ``"fofopdt"`` K e^{-Ls}/(T s^alpha + 1) (params K, L,
        T, alpha); ``"foipdt"`` K e^{-Ls}/s^alpha (K, L, alpha);
        ``"fotwopole"`` K e^{-Ls}/(T2 s^beta + T1 s^alpha + 1) (K, T1,
        alpha, T2, beta, L); ``"randles"`` the generalized Randles
        impedance Rs + 1/(Q s^alpha + 1/(Rct + sigma s^-nu)) (CPE Q, alpha;
        Warburg sigma, nu), input current, output voltage. Or a callable
        mapping a dict of parameters to a proper FOTF (orders may be
        parameters), with ``p0`` naming them.
    p0 : dict, optional
        Starting values by name (templates: default from the data's gain,
        dead time and 63 % time for step data; for other inputs the
        ``fofopdt`` and ``foipdt`` starts are the best point of a coarse grid
        of orders, time constants and dead times with the gain by linear
        least squares; required for a callable).
    bounds : dict, optional
        ``{name: (low, high)}`` replacing the template's bounds
        (templates keep gains free, times and L >= 0, orders in (0.01, 2]).
    initial : {"zero", "caputo", "offset"}, default "zero"
        ``"zero"``: the system is at rest at t = 0. ``"caputo"``: adds the
        parameter ``y0``, the Caputo initial value y(0) of the output (higher
        derivatives zero), whose free response y0 (1 - den_0 s_{1/den}(t))
        decays as a Mittag-Leffler function. ``"offset"``: adds a constant
        output offset ``y0`` (an operating point).
    order : int, default 2
        Order p of the Lubich quadrature of the simulation, 1..6.
    level : float, default 0.95
        Confidence level of the intervals.
    max_nfev : int, default 2000
        Largest number of simulations of the optimizer.
    simulator : callable, optional
        Replacement ``simulator(parts, t, u, h, order) -> y`` of the
        zero-state simulation (for comparisons; default the O(N log N)
        Toeplitz engine).

    Returns
    -------
    IdentResult
        ``params`` by name; ``stderr`` and ``ci`` from the Jacobian at the
        solution (t quantiles with N - p degrees of freedom); ``cost`` the
        residual sum of squares; ``cond`` the condition number of the
        column-scaled Jacobian. ``success`` is False with a ``message`` if
        the optimizer did not converge or a parameter is not identifiable
        from the data (Jacobian rank deficient: e.g. a dead time with a
        flat response, or two orders of a model the data cannot separate).

    Raises
    ------
    ValueError
        If ``t`` is not a uniform grid from 0, ``u``/``y`` differ in length,
        ``y`` is constant or ``u`` is identically zero,
        there are no more samples than parameters, ``structure`` is unknown,
        ``p0``/``bounds`` name unknown parameters, or an option is out of
        range.
    TypeError
        If ``structure`` is neither a name nor a callable.
    NumericalError
        If the simulation fails at the starting point.

    Notes
    -----
    Trust-region reflective least squares (``scipy.optimize.least_squares``)
    with forward-difference Jacobians: each iteration costs p + 1
    simulations of O(N log N). The simulation error O(h^p) biases the
    estimates by the same order; intervals are the usual asymptotic ones
    for independent errors of equal variance (coverage close to nominal
    when the noise dominates the simulation error).

    References
    ----------
    Book §14.2 (identification cost (14.5) in the time domain, output
    error); templates as in FOMCON's process models (A. Tepljakov et al.,
    "FOMCON: fractional-order modeling and control toolbox for MATLAB",
    MIXDES 2011); Book §14.3, Fig. 14.4 (Randles circuit with CPE and
    Warburg elements). Seber and Wild, *Nonlinear Regression* (1989), §5.1.

    Examples
    --------
    >>> import numpy as np, focontrol as foc
    >>> t = np.linspace(0.0, 10.0, 1001)
    >>> G = foc.fotf("2/(1.5 s^0.8 + 1)")
    >>> y = foc.step_response(G, t, method="exact").outputs
    >>> r = foc.fit_fotf_time(t, np.ones_like(t), y, structure="fofopdt",
    ...                       bounds={"L": (0.0, 0.0)})
    >>> round(r.params["alpha"], 3), r.success
    (0.8, True)
    """
    tt, h = check_uniform_grid("t", t)
    uu = as_float_array("u", u)
    yy = as_float_array("y", y)
    if uu.shape != tt.shape or yy.shape != tt.shape:
        raise ValueError(
            f"t, u and y must have the same length, got {tt.size}, {uu.size} and {yy.size}"
        )
    init = check_option("initial", initial, _INITIAL)
    p = check_int("order", order, ge=1, le=6)
    lev = check_real("level", level, gt=0.0, lt=1.0)
    nfev = check_int("max_nfev", max_nfev, ge=1)
    prob = _problem(structure, p0, bounds, tt, uu, yy)
    names = list(prob.names)
    x0, lo, hi = prob.x0, prob.lower, prob.upper
    # a fixed parameter: bounds (v, v) -- removed from the optimization
    fixed = lo == hi
    if init != "zero":
        names.append("y0")
        y0s = float(yy[0]) if p0 is None or "y0" not in p0 else float(p0["y0"])
        x0 = np.r_[x0, y0s]
        lo = np.r_[lo, -math.inf]
        hi = np.r_[hi, math.inf]
        fixed = np.r_[fixed, False]
    free = ~fixed
    npar = int(np.count_nonzero(free))
    if tt.size <= npar:
        raise ValueError(f"too few samples: {tt.size} for {npar} free parameters")
    if np.ptp(yy) == 0.0 or not np.any(uu):
        what = "y (the output)" if np.ptp(yy) == 0.0 else "u (the input)"
        raise ValueError(
            f"{what} is constant ({yy[0] if np.ptp(yy) == 0.0 else 0.0:g}): there is nothing "
            "to identify; the arguments are (t, u, y), input before output"
        )
    sim = simulate_parts if simulator is None else simulator
    nbase = len(prob.names)

    def full(xf: FloatArray) -> FloatArray:
        x = x0.copy()
        x[free] = xf
        return x

    def predict(x: FloatArray) -> FloatArray:
        parts = prob.parts(x[:nbase])
        yh = sim(parts, tt, uu, h, p)
        if init == "caputo":
            yh = yh + x[nbase] * _free_response(parts, tt, p)
        elif init == "offset":
            yh = yh + x[nbase]
        return yh

    def resid(xf: FloatArray) -> FloatArray:
        try:
            r = predict(full(xf)) - yy
        except (NumericalError, ValueError, ZeroDivisionError, FloatingPointError):
            return np.full(tt.size, 1e150)
        return np.where(np.isfinite(r), r, 1e150)

    r0 = predict(x0)
    if not np.all(np.isfinite(r0)):
        raise NumericalError("the model's response at the starting point is not finite")
    sol = scipy.optimize.least_squares(
        resid,
        x0[free],
        bounds=(lo[free], hi[free]),
        x_scale="jac",
        max_nfev=nfev,
        xtol=1e-12,
        ftol=1e-12,
        gtol=1e-12,
    )
    xb = full(sol.x)
    r = np.asarray(sol.fun, dtype=float)
    jac = np.asarray(sol.jac, dtype=float)
    free_names = [k for k, f in zip(names, free, strict=True) if f]
    stderr, ci, cond, rank = jacobian_statistics(free_names, sol.x, jac, r, lev, rtol=_RANK_RTOL)
    params = {k: float(v) for k, v in zip(names, xb, strict=True)}
    for k, f in zip(names, free, strict=True):
        if not f:
            stderr[k] = 0.0
            ci[k] = (params[k], params[k])
    stderr = {k: stderr[k] for k in names}
    ci = {k: ci[k] for k in names}
    model = _model_of(prob.parts(xb[:nbase]))
    ok = bool(sol.success) and float(np.max(np.abs(r))) < 1e149
    msg = str(sol.message)
    if ok and rank < npar:
        ok = False
        bad = [k for k in free_names if not math.isfinite(stderr[k])]
        msg = (
            f"not identifiable from these data: the Jacobian has rank {rank} < {npar} "
            f"(parameters {bad} are undetermined; fix them with bounds=(v, v) or use a "
            "simpler structure)"
        )
    at_bound = [
        k
        for k, v, a, b in zip(free_names, sol.x, lo[free], hi[free], strict=True)
        if (math.isfinite(a) and abs(v - a) <= 1e-9 * max(1.0, abs(a)))
        or (math.isfinite(b) and abs(v - b) <= 1e-9 * max(1.0, abs(b)))
    ]
    if ok and at_bound:
        msg += f"; at a bound (interval not valid there): {at_bound}"
    return IdentResult(
        model, params, stderr, ci, float(r @ r), r, cond, ok, msg, lev, tt.size,
        f"output error ({prob.label}, Lubich order {p})",
    )  # fmt: skip


@dataclass(frozen=True)
class ModelSelection:
    """Information criteria of candidate fits and the selected one.

    Attributes
    ----------
    best : str
        Key of the candidate with the smallest criterion among the
        successful fits.
    criterion : str
        ``"aic"`` or ``"bic"``.
    scores : dict of str to float
        Criterion of every candidate (inf for failed fits).
    results : dict of str to IdentResult
        The candidates.

    References
    ----------
    H. Akaike, IEEE Trans. Automat. Control 19 (1974); G. Schwarz, Ann.
    Statist. 6 (1978).
    """

    best: str
    criterion: str
    scores: dict[str, float]
    results: dict[str, IdentResult]

    @property
    def result(self) -> IdentResult:
        """The selected fit."""
        return self.results[self.best]


def select_model(
    results: Mapping[str, IdentResult] | list[IdentResult] | tuple[IdentResult, ...],
    *,
    criterion: str = "bic",
) -> ModelSelection:
    """Select a structure or order by AIC or BIC over a user-given set of fits.

    Parameters
    ----------
    results : mapping of str to IdentResult, or a sequence of IdentResult
        Fits of the same data (same residual count N), e.g.
        ``{s: fit_fotf_time(t, u, y, structure=s) for s in ("fofopdt", "fotwopole")}``
        or frequency fits at several (n, m); the fits of a list are named
        "0", "1", ... by position.
    criterion : {"aic", "bic"}, default "bic"
        AIC = N ln(RSS/N) + 2p, BIC = N ln(RSS/N) + p ln N (Gaussian errors
        of unknown variance; p the number of estimated parameters).

    Returns
    -------
    ModelSelection
        The scores and the best successful candidate.

    Raises
    ------
    ValueError
        If ``results`` is empty, the fits have different residual counts,
        none succeeded, or ``criterion`` is unknown.
    TypeError
        If ``results`` is neither a mapping nor a list, or a value is not an
        IdentResult.

    Notes
    -----
    O(len(results)). Failed fits (``success`` False) are scored inf.

    References
    ----------
    Akaike (1974); Schwarz (1978); K.P. Burnham, D.R. Anderson, *Model
    Selection and Multimodel Inference*, Springer (2002), §2.
    """
    crit = check_option("criterion", criterion, ("aic", "bic"))
    if isinstance(results, (list, tuple)):
        results = {str(i): v for i, v in enumerate(results)}  # named by position
    if not isinstance(results, Mapping):
        raise TypeError(
            "results must be a mapping of names to IdentResult (or a list of them), "
            f"got {type(results).__name__}"
        )
    if not results:
        raise ValueError("results must contain at least one fit")
    for k, v in results.items():
        if not isinstance(v, IdentResult):
            raise TypeError(f"results[{k!r}] must be an IdentResult, got {type(v).__name__}")
    sizes = {v.nobs for v in results.values()}
    if len(sizes) > 1:
        raise ValueError(f"the fits must use the same data (residual counts {sorted(sizes)})")
    scores = {k: (getattr(v, crit) if v.success else math.inf) for k, v in results.items()}
    ok = [k for k in scores if math.isfinite(scores[k])]
    if not ok:
        raise ValueError("no candidate fit succeeded: nothing to select")
    best = min(ok, key=lambda k: scores[k])
    return ModelSelection(best, crit, scores, dict(results))
