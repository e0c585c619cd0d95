"""The result of an identification and its Jacobian-based statistics."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.stats

from .._typing import FloatArray

__all__ = ["IdentResult"]


@dataclass(frozen=True)
class IdentResult:
    """Fitted model with parameter estimates, standard errors and intervals.

    Attributes
    ----------
    model : FOTF or ImplicitTF
        The identified model.
    params : dict of str to float
        Estimated parameters, by name (fixed normalizations are not listed).
    stderr : dict of str to float
        Standard errors s sqrt(diag((J^T J)^-1)) from the Jacobian J of the
        residuals at the solution, s^2 = RSS / (N - p); ``inf`` for a
        parameter the data do not determine.
    ci : dict of str to (float, float)
        Two-sided intervals params +- t_{(1+level)/2, N-p} stderr
        (Student t quantile with N - p degrees of freedom).
    level : float
        Confidence level of ``ci`` (default 0.95).
    cost : float
        Residual sum of squares RSS = sum r_k^2 of the (weighted) residuals.
    residuals : ndarray
        Residual vector r (real; a frequency fit stacks the real and
        imaginary parts).
    cond : float
        2-norm condition number of the final (column-scaled) least-squares
        matrix: the linear problem of a frequency fit, the Jacobian of a
        nonlinear one.
    success : bool
        True if the fit converged and every parameter is identifiable.
    message : str
        What happened.
    nobs : int
        Number N of real residuals.
    method : str
        How the model was fitted.

    References
    ----------
    Book §14.2 (identification cost and the LS fit); standard nonlinear
    regression asymptotics: G.A.F. Seber, C.J. Wild, *Nonlinear
    Regression*, Wiley (1989), §2.1 and §5.1.
    """

    model: Any
    params: dict[str, float]
    stderr: dict[str, float]
    ci: dict[str, tuple[float, float]]
    cost: float
    residuals: FloatArray = field(repr=False)
    cond: float
    success: bool
    message: str
    level: float = 0.95
    nobs: int = 0
    method: str = ""

    @property
    def nparams(self) -> int:
        """Number p of estimated parameters."""
        return len(self.params)

    @property
    def aic(self) -> float:
        """Akaike's criterion N ln(RSS/N) + 2 p (Gaussian errors, unknown variance)."""
        return _loglik_term(self.cost, self.nobs) + 2.0 * self.nparams

    @property
    def bic(self) -> float:
        """Schwarz's criterion N ln(RSS/N) + p ln N."""
        return _loglik_term(self.cost, self.nobs) + self.nparams * math.log(max(self.nobs, 1))

    def __repr__(self) -> str:
        rows = ", ".join(
            f"{k}={v:.6g}±{self.stderr.get(k, math.nan):.2g}" for k, v in self.params.items()
        )
        return (
            f"IdentResult(model={self.model!r}, {rows}, cost={self.cost:.3g}, "
            f"cond={self.cond:.3g}, success={self.success}, message={self.message!r})"
        )


def _loglik_term(cost: float, n: int) -> float:
    if n <= 0:
        return math.inf
    # a perfect fit: bounded below so that criteria stay comparable and finite
    return n * math.log(max(cost, 1e-300) / n)


def jacobian_statistics(
    names: list[str],
    values: FloatArray,
    jac: FloatArray,
    residuals: FloatArray,
    level: float,
    *,
    rtol: float | None = None,
) -> tuple[dict[str, float], dict[str, tuple[float, float]], float, int]:
    """Standard errors, intervals, Jacobian condition number and rank.

    Column-scaled SVD of J; singular values below ``rtol sigma_max`` (default
    ``N eps``) count as rank deficiency and give infinite standard errors for
    the parameters they involve, as do parameters whose column, times the
    parameter's size, is below 1e-10 of the largest such effect.
    """
    n, p = jac.shape
    norms = np.linalg.norm(jac, axis=0)
    # a parameter whose whole effect (column norm times its size) is
    # negligible next to the others' is not determined by the data (column
    # scaling alone would blow such a column up to unit norm)
    effect = norms * np.maximum(np.abs(values), 1.0)
    dead = effect <= 1e-10 * (float(np.max(effect)) if effect.size else 0.0)
    scale = np.where(norms > 0, norms, 1.0)
    js = np.where(dead, 0.0, jac / scale)
    sv_u, sv, vt = np.linalg.svd(js, full_matrices=False)
    del sv_u
    rel = max(n, p) * np.finfo(float).eps if rtol is None else rtol
    tol = rel * (sv[0] if sv.size else 0.0)
    keep = sv > tol
    rank = int(np.count_nonzero(keep))
    cond = float(sv[0] / sv[-1]) if sv.size and sv[-1] > 0 else math.inf
    dof = n - p
    rss = float(residuals @ residuals)
    s2 = rss / dof if dof > 0 else math.inf
    # diag((Js^T Js)^-1) = sum_k V_ik^2 / sigma_k^2
    var = np.full(p, math.inf)
    if rank == p:
        var = np.sum((vt.T / sv) ** 2, axis=1) * s2 / scale**2
    else:
        null = vt[~keep]
        involved = np.any(np.abs(null) > 1e-8, axis=0) | dead
        inv = np.sum((vt[keep].T / sv[keep]) ** 2, axis=1) * s2 / scale**2
        var = np.where(involved, math.inf, inv)
    se = np.sqrt(var)
    tq = float(scipy.stats.t.ppf(0.5 + level / 2.0, dof)) if dof > 0 else math.inf
    stderr = {k: float(e) for k, e in zip(names, se, strict=True)}
    ci: dict[str, tuple[float, float]] = {}
    for k, v, e in zip(names, values, se, strict=True):
        half = tq * float(e) if np.isfinite(e) else math.inf
        ci[k] = (float(v) - half, float(v) + half)
    return stderr, ci, cond, rank
