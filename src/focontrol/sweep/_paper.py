"""Ready study: the paper's PID^k backlash experiment over its design and plant axes.

Runs :func:`focontrol.cases.paper_pidk.run_experiment` (the fast engine of
``focontrol demo``) over order k x STS memory L/T x gear-mesh damping x
backlash half-width x computation delay x encoder resolution, and measures
each run's residual vibration against the integer PID (k = 1, backward
difference) of the same plant: ``rms_ratio`` < 1 is where PID^k damps the
backlash vibration better (the paper's claim, §5.5, Figs. 16-19).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

from ._run import sweep
from ._study_grid import Axis, int_axis, real_axis, study_points

__all__ = ["PIDK_AXES", "paper_pidk_point", "paper_pidk_study", "pidk_ratio_table"]

#: grid parameters of the study: default value lists (a dict grid) and nominal values
PIDK_AXES: dict[str, Axis] = {
    "k": real_axis([0.2, 0.4, 0.6, 0.8], 0.6, "order of D^k, 0 <= k <= 1", ge=0.0, le=1.0),
    "memory": int_axis([5, 100], 100, "STS memory L/T in samples, >= 1", ge=1),
    "damping": real_axis([0.5], 0.5, "gear-mesh damping c_g in N m s/rad, >= 0", ge=0.0),
    "backlash": real_axis([0.5], 0.5, "backlash half-width in degrees, >= 0", ge=0.0),
    "delay": int_axis([0], 0, "computation delay in samples, >= 0", ge=0),
    "encoder": int_axis([8000], 8000, "encoder pulses/rev, 0 = ideal speed sensor", ge=0),
}

_PLANT_AXES = ("damping", "backlash", "delay", "encoder")


def paper_pidk_point(
    k: float,
    memory: int,
    damping: float,
    backlash: float,
    delay: int,
    encoder: int,
    *,
    duration: float = 1.0,
    dt: float = 1e-3,
    omega_ref: float = 10.0,
    load_torque: float = 0.0,
    load_time: float = 0.5,
) -> dict[str, float]:
    """Metrics of one run of the paper's PID^k experiment.

    Parameters
    ----------
    k : float
        Order of D^k, 0 <= k <= 1 (k = 1: the integer PID, backward
        difference).
    memory : int
        STS memory L/T in samples, >= 1.
    damping : float
        Gear-mesh damping c_g in N m s/rad, >= 0.
    backlash : float
        Backlash half-width in degrees, >= 0.
    delay : int
        Computation delay in samples, >= 0.
    encoder : int
        Encoder pulses per revolution; 0 = ideal speed sensor.
    duration, dt, omega_ref, load_torque, load_time : float
        As :func:`focontrol.cases.paper_pidk.run_experiment`.

    Returns
    -------
    dict
        The run's metrics (``rise_time``, ``overshoot``, ``settling_time``,
        ``residual_rms``, ``residual_p2p``, ``vibration_hz``,
        ``peak_torque``, ``saturation_time``, ``mean_speed``).

    Raises
    ------
    focontrol.NumericalError
        If the loop diverges (recorded in the sweep's ``error`` column).

    References
    ----------
    The paper §5.3-§5.5, eqs. (31)-(35), Figs. 13, 16-19.
    """
    from ..cases.paper_pidk import METRIC_KEYS, run_experiment
    from ..cases.torsional import torsional_three_inertia

    plant = torsional_three_inertia(
        c_g=damping,
        delta_deg=backlash,
        delay_samples=delay,
        encoder_ppr=None if encoder == 0 else encoder,
    )
    r = run_experiment(
        k, memory, plant=plant, dt=dt, duration=duration, omega_ref=omega_ref,
        load_torque=load_torque, load_time=load_time,
    )  # fmt: skip
    return {m: float(r.metrics[m]) for m in (*METRIC_KEYS, "mean_speed")}


def _points(grid: Any) -> list[dict[str, Any]]:
    """Study points plus the k = 1 reference of every plant (its L/T does not matter)."""
    pts = study_points("paper_pidk_study", grid, PIDK_AXES)
    mem0 = min(p["memory"] for p in pts)
    out: list[dict[str, Any]] = []
    seen: set[tuple[Any, ...]] = set()
    for p in pts:
        if p["k"] == 1.0:
            p = {**p, "memory": mem0}
        key = tuple(p[a] for a in PIDK_AXES)
        if key not in seen:
            seen.add(key)
            out.append(p)
        ref = {**p, "k": 1.0, "memory": mem0}
        rkey = tuple(ref[a] for a in PIDK_AXES)
        if rkey not in seen:
            seen.add(rkey)
            out.append(ref)
    return out


def paper_pidk_study(
    grid: Mapping[str, Sequence[Any]] | Sequence[Mapping[str, Any]] | None = None,
    *,
    duration: float = 1.0,
    dt: float = 1e-3,
    omega_ref: float = 10.0,
    load_torque: float = 0.0,
    scheduler: Any = None,
    store: str | os.PathLike[str] | None = None,
    resume: bool = True,
    seed: int = 0,
    progress: bool = True,
) -> Any:
    """The paper's PID^k experiment over k, L/T and the plant's non-idealities.

    Parameters
    ----------
    grid : dict or list of dict, optional
        Values of any of ``k``, ``memory`` (L/T), ``damping`` (c_g),
        ``backlash`` (degrees), ``delay`` (samples), ``encoder`` (pulses/rev,
        0 = ideal); a dict replaces the default lists (k = 0.2, 0.4, 0.6,
        0.8; L/T = 5, 100; the default plant otherwise) and the study runs
        the Cartesian product. The integer PID k = 1 of every plant is added
        as the reference (once per plant: its D ignores L/T).
    duration, dt, omega_ref, load_torque : float
        Run settings (as ``focontrol demo``); the load step is at
        duration/2.
    scheduler, store, resume, seed, progress
        As :func:`focontrol.sweep`.

    Returns
    -------
    pandas.DataFrame
        The sweep table (parameters, metrics, ``seed``, ``wall_time``,
        ``error``) plus ``rms_ratio``: residual RMS over that of the k = 1
        run of the same plant (NaN where either run diverged).

    Raises
    ------
    ValueError
        Before any work: an unknown parameter name, an empty or non-list
        value list, or a value out of range.

    Notes
    -----
    One run costs about 0.2 s per simulated second (fast engine). A
    diverged run (|state| > 1e9) is recorded with its message in
    ``error``; at T = 1 ms the undamped engaged plant is unstable for
    every k (z = -1), so ``damping=0`` rows diverge by design.

    References
    ----------
    The paper §5.3-§5.5, Figs. 16-19; Book §13.3.

    Examples
    --------
    >>> import focontrol as foc
    >>> df = foc.sweep.paper_pidk_study(
    ...     {"k": [0.6], "memory": [100]}, duration=0.1, progress=False)
    >>> sorted(df["k"])
    [0.6, 1.0]
    """
    from functools import partial

    from .._validation import check_real

    T = check_real("dt", dt, gt=0.0)
    dur = check_real("duration", duration, gt=0.0)
    if dur < 20.0 * T:
        raise ValueError(f"duration must be >= 20 dt = {20 * T:g} s, got {dur:g}")
    func = partial(
        paper_pidk_point,
        duration=dur,
        dt=T,
        omega_ref=check_real("omega_ref", omega_ref),
        load_torque=check_real("load_torque", load_torque),
        load_time=0.5 * dur,
    )
    df = sweep(func, _points(grid), scheduler=scheduler, store=store, resume=resume,
               seed=seed, progress=progress)  # fmt: skip
    ref = df[df["k"] == 1.0].set_index(list(_PLANT_AXES))["residual_rms"]
    base = df.join(ref.rename("_ref"), on=list(_PLANT_AXES))["_ref"]
    df["rms_ratio"] = df["residual_rms"] / base
    return df


def pidk_ratio_table(table: Any, *, index: str = "k", columns: str = "memory") -> Any:
    """Median residual-RMS ratio to k = 1 as an index x columns table.

    Parameters
    ----------
    table : pandas.DataFrame
        Result of :func:`paper_pidk_study`.
    index, columns : str
        Two study parameters (default rows k, columns L/T); the median is
        taken over the other parameters.

    Returns
    -------
    pandas.DataFrame
        Median ``rms_ratio`` of the fractional rows (k < 1), NaN where
        every run diverged.

    Raises
    ------
    ValueError
        If ``index`` or ``columns`` is not a study parameter, or they are
        equal.

    References
    ----------
    The paper §5.5 (residual vibration of PID^k against PID).
    """
    for name, v in (("index", index), ("columns", columns)):
        if v not in PIDK_AXES:
            raise ValueError(f"{name} must be one of {', '.join(map(repr, PIDK_AXES))}; got {v!r}")
    if index == columns:
        raise ValueError(f"index and columns must differ, got {index!r} twice")
    from ._table import require_study_table

    require_study_table(table, (*PIDK_AXES, "rms_ratio"), "paper_pidk_study")
    frac = table[table["k"] < 1.0]
    return frac.pivot_table(values="rms_ratio", index=index, columns=columns, aggfunc="median",
                            dropna=False)  # fmt: skip
