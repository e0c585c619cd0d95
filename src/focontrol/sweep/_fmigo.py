"""Ready study: regenerate the F-MIGO tuning rule (5.27) from a FOPDT batch (Book §5.3).

Every plant e^(-Ls)/(Ts + 1) of the batch (T = L (1 - tau)/tau, Book
§5.3.2: L = 20, 10, 1 and tau = L/(L + T) from 0.009 to 0.99) is tuned with
:func:`focontrol.tune_fmigo` (Ms = 1.4, order scanned 0.1..1.9 and chosen by
the set-point ISE), and the gain rules

    K K_p* = a / (tau + b),    T_i*/T = c / (tau^2 + d tau + e)       (5.27)

are fitted to the normalized optimal gains. The book prints a = 0.2978,
b = 0.000307, c = 0.8578, d = -3.402, e = 2.405 with K_i = K_p/T_i (the
book does not say the latter; it is what reproduces Table 5.3).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._run import sweep
from ._study_grid import Axis, real_axis, study_points

__all__ = ["FMIGO_AXES", "PRINTED_527", "FmigoFit", "fit_fmigo_rule", "fmigo_point",
           "fmigo_rule_study"]  # fmt: skip

#: Book §5.3.2 batch
_TAUS = [0.009, 0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.99]

FMIGO_AXES: dict[str, Axis] = {
    "tau": real_axis(_TAUS, 0.5, "relative dead time L/(L+T), 0 < tau < 1", gt=0.0),
    "L": real_axis([20.0, 10.0, 1.0], 1.0, "dead time L in s, > 0", gt=0.0),
}

#: constants of (5.27) as printed (a, b, c, d, e)
PRINTED_527: dict[str, float] = {"a": 0.2978, "b": 0.000307, "c": 0.8578, "d": -3.402, "e": 2.405}


def fmigo_point(
    tau: float, L: float, *, ms: float = 1.4, lam: float | None = None
) -> dict[str, Any]:
    """F-MIGO optimum of one FOPDT plant and the rule's gains there.

    Parameters
    ----------
    tau : float
        Relative dead time L/(L + T), 0 < tau < 1.
    L : float
        Dead time in s, > 0 (T = L (1 - tau)/tau, K = 1).
    ms : float, default 1.4
        Maximum-sensitivity bound.
    lam : float, optional
        Fixed order (0 < lam < 2); None scans 0.1..1.9 (Book §5.3.3).

    Returns
    -------
    dict
        ``T``, the optimum ``lam``, ``Kp``, ``Ki``, ``Ti`` = Kp/Ki, the
        normalized ``kp_norm`` = K Kp, ``ti_norm`` = Ti/T (the book's
        normalization) and ``ti_scaled`` = Ti/T^lam, ``ise``,
        ``ms_achieved``, ``success``; and the rule (5.27) at the same tau:
        ``lam_rule``, ``kp_rule``, ``ti_rule`` (normalized).

    Raises
    ------
    ValueError
        If tau is not in (0, 1).

    References
    ----------
    Book §5.2-§5.3, eqs. (5.24)-(5.27), Table 5.3.
    """
    from .._validation import check_real
    from ..design.fmigo import fmigo_rule, tune_fmigo
    from ..lti import FOTF

    t = check_real("tau", tau, gt=0.0, lt=1.0)
    dead = check_real("L", L, gt=0.0)
    T = dead * (1.0 - t) / t
    g = FOTF([1.0], [0.0], [T, 1.0], [1.0, 0.0], delay=dead)
    r = tune_fmigo(g, ms, lam)
    kp, ki, lam = r.params["Kp"], r.params["Ki"], r.params["lam"]
    ti = kp / ki if ki > 0 else math.nan
    rule = fmigo_rule(1.0, dead, T)
    kpr, kir = rule.params["Kp"], rule.params["Ki"]
    return {
        "T": T,
        "lam": lam,
        "Kp": kp,
        "Ki": ki,
        "Ti": ti,
        "kp_norm": kp,
        "ti_norm": ti / T,
        "ti_scaled": ti / T**lam,
        "ise": float(r.achieved.get("ise", math.nan)),
        "ms_achieved": float(r.achieved.get("ms", math.nan)),
        "success": bool(r.success),
        "lam_rule": rule.params["lam"],
        "kp_rule": kpr,
        "ti_rule": kpr / kir / T,
    }


@dataclass(frozen=True)
class FmigoFit:
    """Constants of the F-MIGO rule (5.27) refitted to a batch of optimal gains.

    Attributes
    ----------
    constants : dict
        Fitted ``a``, ``b`` (K Kp = a/(tau + b)) and ``c``, ``d``, ``e``
        (Ti/T = c/(tau^2 + d tau + e)).
    printed : dict
        The book's values (:data:`PRINTED_527`).
    relative_change : dict
        (fitted - printed)/|printed| per constant.
    kp_rms, ti_rms : float
        Relative RMS misfit of the fitted curves to the optimal gains.
    printed_kp_rms, printed_ti_rms : float
        The same for the printed constants.
    n : int
        Number of plants used (successful tunings).
    normalize : str
        "T" (Ti/T, as printed) or "T^lam" (Ti/T^lam).
    taus : tuple of float
        Their tau values.
    """

    constants: dict[str, float]
    printed: dict[str, float]
    relative_change: dict[str, float]
    kp_rms: float
    ti_rms: float
    printed_kp_rms: float
    printed_ti_rms: float
    n: int
    normalize: str
    taus: tuple[float, ...] = field(repr=False)


def _kp_model(tau: Any, a: float, b: float) -> Any:
    return a / (tau + b)


def _ti_model(tau: Any, c: float, d: float, e: float) -> Any:
    return c / (tau * tau + d * tau + e)


def _rel_rms(model: Any, y: Any) -> float:
    return float(np.sqrt(np.mean(((model - y) / y) ** 2)))


def fit_fmigo_rule(table: Any, *, normalize: str = "T") -> FmigoFit:
    """Refit the constants of the F-MIGO rule (5.27) to tuned gains.

    Parameters
    ----------
    table : pandas.DataFrame
        Rows with ``tau``, ``kp_norm`` (K Kp) and ``ti_norm`` (Ti/T) or
        ``ti_scaled`` (Ti/T^lam), e.g. from :func:`fmigo_rule_study`; rows
        with an error or ``success`` False are left out.
    normalize : {"T", "T^lam"}, default "T"
        Integral time of the fit: Ti/T as printed in (5.27), or Ti/T^lam,
        the dimensionless form for a fractional integrator (Ki s^-lam has
        Ti = Kp/Ki in s^lam), which depends on tau only.

    Returns
    -------
    FmigoFit
        Fitted and printed constants, their relative changes and the
        misfit of both curves.

    Raises
    ------
    ValueError
        If the table lacks the columns, or fewer than 5 usable rows remain
        (5 constants).
    focontrol.NumericalError
        If the least-squares fit does not converge.

    Notes
    -----
    Nonlinear least squares on the relative residuals (scipy
    ``curve_fit`` with sigma = y), started at the printed constants, as a
    stand-in for the Curve Fitting Toolbox of §5.3.4.2. O(n) per
    iteration.

    References
    ----------
    Book §5.3.4-§5.3.5, eq. (5.27).
    """
    from scipy.optimize import curve_fit

    from .._errors import NumericalError
    from .._validation import check_option

    how = check_option("normalize", normalize, ("T", "T^lam"))
    ti_col = "ti_norm" if how == "T" else "ti_scaled"
    missing = [c for c in ("tau", "kp_norm", ti_col) if c not in table.columns]
    if missing:
        errors = list(table["error"].dropna()) if "error" in table.columns else []
        why = f"; first error: {errors[0]}" if errors else ""
        raise ValueError(f"table must hold F-MIGO tunings; it lacks the columns {missing}{why}")
    ok = np.ones(len(table), dtype=bool)
    if "error" in table.columns:
        ok &= table["error"].isna().to_numpy()
    if "success" in table.columns:
        ok &= table["success"].fillna(False).astype(bool).to_numpy()
    tau = np.asarray(table["tau"], dtype=float)[ok]
    kp = np.asarray(table["kp_norm"], dtype=float)[ok]
    ti = np.asarray(table[ti_col], dtype=float)[ok]
    good = np.isfinite(tau) & np.isfinite(kp) & np.isfinite(ti) & (kp > 0) & (ti > 0)
    tau, kp, ti = tau[good], kp[good], ti[good]
    if tau.size < 5:
        raise ValueError(f"table must hold at least 5 successful tunings, got {tau.size}")
    p = PRINTED_527
    try:
        (a, b), _ = curve_fit(_kp_model, tau, kp, p0=[p["a"], p["b"]], sigma=kp, maxfev=20000)
        (c, d, e), _ = curve_fit(_ti_model, tau, ti, p0=[p["c"], p["d"], p["e"]], sigma=ti,
                                 maxfev=20000)  # fmt: skip
    except RuntimeError as exc:
        raise NumericalError(f"the (5.27) refit did not converge: {exc}") from exc
    fitted = {"a": float(a), "b": float(b), "c": float(c), "d": float(d), "e": float(e)}
    return FmigoFit(
        constants=fitted,
        printed=dict(p),
        relative_change={k: (fitted[k] - p[k]) / abs(p[k]) for k in p},
        kp_rms=_rel_rms(_kp_model(tau, a, b), kp),
        ti_rms=_rel_rms(_ti_model(tau, c, d, e), ti),
        printed_kp_rms=_rel_rms(_kp_model(tau, p["a"], p["b"]), kp),
        printed_ti_rms=_rel_rms(_ti_model(tau, p["c"], p["d"], p["e"]), ti),
        n=int(tau.size),
        normalize=how,
        taus=tuple(float(x) for x in tau),
    )


def fmigo_rule_study(
    grid: Mapping[str, Sequence[Any]] | Sequence[Mapping[str, Any]] | None = None,
    *,
    ms: float = 1.4,
    lam: float | None = None,
    scheduler: Any = None,
    store: str | os.PathLike[str] | None = None,
    resume: bool = True,
    seed: int = 0,
    progress: bool = True,
) -> Any:
    """Tune a FOPDT batch with F-MIGO (the data behind rule (5.27)).

    Parameters
    ----------
    grid : dict or list of dict, optional
        Values of ``tau`` (L/(L + T), 0 < tau < 1) and ``L`` (s); default
        the Book §5.3.2 batch: tau = 0.009, 0.01, 0.05, 0.1, 0.2, ..., 0.9,
        0.99 and L = 20, 10, 1 (39 plants).
    ms : float, default 1.4
        Maximum-sensitivity bound of every tuning.
    lam : float, optional
        Fixed order for every plant (19 times cheaper); None: scan 0.1..1.9
        and keep the best set-point ISE, as the book's rule (5.26)-(5.27).
    scheduler, store, resume, seed, progress
        As :func:`focontrol.sweep`.

    Returns
    -------
    pandas.DataFrame
        One row per plant with the outputs of :func:`fmigo_point`; pass
        it to :func:`fit_fmigo_rule` for the constants.

    Raises
    ------
    ValueError
        Before any work: an unknown parameter name, an empty or non-list
        value list, tau outside (0, 1), L <= 0 or ms <= 1.

    Notes
    -----
    A tuning scans 19 orders (about 2-8 s per plant on a loaded 2-core
    machine; ``lam`` fixed: 0.1-0.5 s). Time scaling: K Kp and Ti/T^lam
    depend on tau only, so the three L types of the book give the same
    values; Ti/T, the book's normalization, does so only for lam = 1
    (it scales as L^(lam - 1)), so the T-scaled form of (5.27) cannot fit
    the three L types at once for fractional orders
    (``fit_fmigo_rule(table, normalize="T^lam")`` fits the consistent form).

    References
    ----------
    Book §5.3.2-§5.3.5, eqs. (5.24)-(5.27), Table 5.3.
    """
    from functools import partial

    from .._validation import check_real

    pts = study_points("fmigo_rule_study", grid, FMIGO_AXES)
    for p in pts:
        if not p["tau"] < 1.0:
            raise ValueError(f"fmigo_rule_study tau must be < 1, got {p['tau']:g}")
    lm = None if lam is None else check_real("lam", lam, gt=0.0, lt=2.0)
    func = partial(fmigo_point, ms=check_real("ms", ms, gt=1.0), lam=lm)
    return sweep(func, pts, scheduler=scheduler, store=store, resume=resume, seed=seed,
                 progress=progress)  # fmt: skip
