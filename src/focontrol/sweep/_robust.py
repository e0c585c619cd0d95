"""Ready study: Monte-Carlo robustness of a FOPID design over an uncertain FOPDT plant.

The plant is K e^(-L s)/(T s + 1) with uncertain gain, time constant and
dead time; the controller is fixed, by default the book's PI^lambda D^mu
(7.7) for the liquid-level plant 3.13 e^(-50 s)/(433.33 s + 1) of Book
§7.3 (the book checks it at K = 2.75, 3.13 and 3.75, Fig. 7.3). Each point
measures the closed loop: stability, phase and gain margins, and the unit
set-point step's overshoot and 2 % settling time.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any

import numpy as np

from ._grid import monte_carlo
from ._run import sweep
from ._study_grid import Axis, real_axis, study_points

__all__ = ["BOOK_FOPID_77", "ROBUST_AXES", "fopid_robustness_study", "robustness_point",
           "robustness_summary"]  # fmt: skip

#: the book's FOPID (7.7): Kp, Ki, Kd, lam, mu (Book §7.3)
BOOK_FOPID_77: dict[str, float] = {"Kp": 0.6152, "Ki": 0.0100, "Kd": 4.3867, "lam": 0.8968,
                                   "mu": 0.4773}  # fmt: skip

_K0, _T0, _L0 = 3.13, 433.33, 50.0

ROBUST_AXES: dict[str, Axis] = {
    "K": real_axis([_K0], _K0, "plant gain K, > 0", gt=0.0),
    "T": real_axis([_T0], _T0, "plant time constant T in s, > 0", gt=0.0),
    "L": real_axis([_L0], _L0, "plant dead time L in s, >= 0", ge=0.0),
}

_OUTPUTS = ("overshoot", "settling_time", "pm", "gm", "wcp")


def robustness_point(
    K: float,
    T: float,
    L: float,
    *,
    Kp: float,
    Ki: float,
    Kd: float,
    lam: float,
    mu: float,
    settling_band: float = 0.02,
) -> dict[str, Any]:
    """Closed-loop quality of one plant K e^(-Ls)/(Ts+1) under a FOPID.

    Parameters
    ----------
    K, T, L : float
        Plant gain, time constant (s) and dead time (s).
    Kp, Ki, Kd, lam, mu : float
        Controller Kp + Ki s^-lam + Kd s^mu.
    settling_band : float, default 0.02
        Relative band of the settling time.

    Returns
    -------
    dict
        ``stable``; ``pm`` (deg), ``gm`` (ratio), ``wcp`` (rad/s) from
        :func:`focontrol.margin`; ``overshoot`` (%) and ``settling_time``
        (s, inf if not settled within the simulated 10 (T + L)) of the unit
        set-point step. Unstable loops give NaN for the step metrics.

    References
    ----------
    Book §7.3, eq. (7.7), Fig. 7.3; Book §10, §15 (robustness).
    """
    import control

    from ..analysis import is_stable, margin, step_response
    from ..design.controllers import fopid
    from ..lti import FOTF, feedback

    g = FOTF([K], [0.0], [T, 1.0], [1.0, 0.0], delay=L)
    loop = fopid(Kp, Ki, Kd, lam, mu) * g
    cl = feedback(loop, 1)
    gm, pm, _wcg, wcp = margin(loop)
    stable = bool(is_stable(cl))
    out: dict[str, Any] = {"stable": stable, "pm": float(pm), "gm": float(gm), "wcp": float(wcp)}
    if not stable:
        return {**out, "overshoot": math.nan, "settling_time": math.nan}
    # step h with the delay an exact number of steps (no interpolation)
    n_delay = 50
    h = L / n_delay if L > 0 else T / 100.0
    n = math.ceil(10.0 * (T + L) / h)
    t = np.arange(n + 1) * h
    y = np.asarray(step_response(cl, t, order=2).outputs, dtype=float)
    info = control.step_info(y, t, final_output=1.0, SettlingTimeThreshold=settling_band)
    ts = float(info["SettlingTime"])
    return {**out, "overshoot": float(info["Overshoot"]),
            "settling_time": ts if math.isfinite(ts) else math.inf}  # fmt: skip


def fopid_robustness_study(
    grid: Any = None,
    *,
    controller: Mapping[str, float] | None = None,
    n: int = 200,
    scheduler: Any = None,
    store: str | os.PathLike[str] | None = None,
    resume: bool = True,
    seed: int = 0,
    progress: bool = True,
) -> Any:
    """Monte-Carlo robustness of a FOPID design over an uncertain plant.

    Parameters
    ----------
    grid : dict, list of dict or Design, optional
        Plant parameters ``K``, ``T``, ``L`` (a dict of lists is a
        Cartesian grid; a :func:`focontrol.sweep.monte_carlo` or
        :func:`focontrol.sweep.latin_hypercube` design is random).
        Default: ``monte_carlo({"K": (2.75, 3.75), "T": (346.66, 520.0),
        "L": (45.0, 55.0)}, n, seed=seed)``, the book's gain range and
        +-20 % / +-10 % on T and L. Parameters not named are nominal
        (3.13, 433.33, 50).
    controller : dict, optional
        ``Kp``, ``Ki``, ``Kd``, ``lam``, ``mu`` of Kp + Ki s^-lam + Kd s^mu;
        default the book's (7.7).
    n : int, default 200
        Number of plants of the default design.
    scheduler, store, resume, seed, progress
        As :func:`focontrol.sweep`.

    Returns
    -------
    pandas.DataFrame
        One row per plant: ``K``, ``T``, ``L``, ``stable``, ``overshoot``,
        ``settling_time``, ``pm``, ``gm``, ``wcp``, ...; summarize with
        :func:`robustness_summary`.

    Raises
    ------
    ValueError
        Before any work: an unknown parameter name, a bad value list, a
        non-positive K or T, a negative L, or a controller missing a gain.

    Notes
    -----
    About 0.2 s per plant: exact margins and stability test, and a
    second-order Lubich (GL) step response over 10 (T + L) with h = L/50
    (the delay an exact number of steps), which gives the overshoot to
    about 1e-4 relative (h-convergence at the nominal plant: 12.4770 %,
    12.4768 %, 12.4767 % at h = 1, 0.5, 0.25 s) and the settling time to
    one step h. Statistics converge as n^-1/2.

    References
    ----------
    Book §7.3, eq. (7.7), Fig. 7.3 (the K = 2.75..3.75 family); Book §10,
    §15 (robustness over uncertain plants).
    """
    from functools import partial

    from .._validation import check_int, check_real

    gains = dict(BOOK_FOPID_77 if controller is None else controller)
    missing = [k for k in BOOK_FOPID_77 if k not in gains]
    extra = [k for k in gains if k not in BOOK_FOPID_77]
    if missing or extra:
        raise ValueError(
            f"controller must have exactly the keys {list(BOOK_FOPID_77)}; "
            f"missing {missing}, unknown {extra}"
        )
    gains = {k: check_real(f"controller[{k!r}]", v) for k, v in gains.items()}
    if grid is None:
        grid = monte_carlo({"K": (2.75, 3.75), "T": (0.8 * _T0, 1.2 * _T0),
                            "L": (0.9 * _L0, 1.1 * _L0)}, check_int("n", n, ge=1),
                           seed=seed)  # fmt: skip
    pts = study_points("fopid_robustness_study", grid, ROBUST_AXES)
    func = partial(robustness_point, **gains)
    return sweep(func, pts, scheduler=scheduler, store=store, resume=resume, seed=seed,
                 progress=progress)  # fmt: skip


def robustness_summary(table: Any) -> Any:
    """Distribution statistics of a robustness study.

    Parameters
    ----------
    table : pandas.DataFrame
        Result of :func:`fopid_robustness_study`.

    Returns
    -------
    pandas.DataFrame
        Rows ``overshoot``, ``settling_time``, ``pm``, ``gm``; columns
        ``count`` (stable, finite values), ``mean``, ``std``, ``min``,
        ``p05``, ``median``, ``p95``, ``max``; its ``attrs`` hold
        ``stable_fraction``.

    Raises
    ------
    ValueError
        If the table lacks a study column.

    References
    ----------
    Book §10, §15 (robustness over uncertain plants).
    """
    from ._table import require_pandas, require_study_table

    pd = require_pandas()
    require_study_table(table, (*_OUTPUTS, "stable"), "fopid_robustness_study")
    ok = table["stable"].fillna(False).astype(bool)
    rows = {}
    for c in ("overshoot", "settling_time", "pm", "gm"):
        v = np.asarray(table.loc[ok, c], dtype=float)
        v = v[np.isfinite(v)]
        if v.size:
            q = np.quantile(v, [0.05, 0.5, 0.95])
            rows[c] = [v.size, v.mean(), v.std(ddof=1) if v.size > 1 else 0.0, v.min(), *q,
                       v.max()]  # fmt: skip
        else:
            rows[c] = [0, *([math.nan] * 7)]
    out = pd.DataFrame.from_dict(
        rows, orient="index",
        columns=["count", "mean", "std", "min", "p05", "median", "p95", "max"],
    )  # fmt: skip
    out.attrs["stable_fraction"] = float(ok.mean()) if len(ok) else math.nan
    return out
