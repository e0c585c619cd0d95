"""Figures of the ready sweep studies (the paper's PID^k heat map, robustness histograms).

matplotlib is imported inside the functions; they return ``(fig, ax)`` and
never call ``show()``.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["pidk_heatmap", "robustness_histograms"]


def pidk_heatmap(table: Any, *, index: str = "k", columns: str = "memory", ax: Any = None) -> Any:
    """Heat map of the PID^k residual-vibration ratio to the integer PID.

    Parameters
    ----------
    table : pandas.DataFrame
        Result of :func:`focontrol.sweep.paper_pidk_study`.
    index, columns : str
        Study parameters on the vertical and horizontal axes (default k
        and L/T); cells show the median over the other parameters.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (default: a new figure).

    Returns
    -------
    tuple
        ``(fig, ax)``.

    Raises
    ------
    ValueError
        As :func:`focontrol.sweep.pidk_ratio_table`.

    Notes
    -----
    Colours are log2 of the ratio on a diverging scale centred on 1 (blue:
    PID^k vibrates less than PID, red: more); diverged cells are grey and
    marked "div". Every cell carries its value.

    References
    ----------
    The paper §5.5, Figs. 16-19 (residual vibration of PID^k vs PID).
    """
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.colors import TwoSlopeNorm

    from ..sweep._paper import pidk_ratio_table

    tab = pidk_ratio_table(table, index=index, columns=columns)
    vals = np.asarray(tab.to_numpy(dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        logv = np.log2(vals)
    finite = logv[np.isfinite(logv)]
    span = max(1.0, float(np.max(np.abs(finite)))) if finite.size else 1.0
    if ax is None:
        fig, ax = plt.subplots(figsize=(1.2 * len(tab.columns) + 3.0, 0.6 * len(tab.index) + 2.0))
    else:
        fig = ax.figure
    cmap = plt.get_cmap("RdBu_r").with_extremes(bad="0.8")
    im = ax.imshow(np.ma.masked_invalid(logv), cmap=cmap, aspect="auto",
                   norm=TwoSlopeNorm(vcenter=0.0, vmin=-span, vmax=span))  # fmt: skip
    for i in range(vals.shape[0]):
        for j in range(vals.shape[1]):
            v = vals[i, j]
            dark = math.isfinite(logv[i, j]) and abs(logv[i, j]) > 0.6 * span
            ax.text(j, i, "div" if not math.isfinite(v) else f"{v:.3g}", ha="center",
                    va="center", fontsize=8, color="white" if dark else "black")  # fmt: skip
    ax.set_xticks(range(len(tab.columns)), [f"{c:g}" for c in tab.columns])
    ax.set_yticks(range(len(tab.index)), [f"{r:g}" for r in tab.index])
    names = {"k": "order k", "memory": "memory L/T (samples)", "damping": "mesh damping c_g",
             "backlash": "backlash (deg)", "delay": "delay (samples)",
             "encoder": "encoder (pulses/rev)"}  # fmt: skip
    ax.set_xlabel(names.get(columns, columns))
    ax.set_ylabel(names.get(index, index))
    ax.set_title("residual RMS of PID^k / PID (k = 1), median over the other axes")
    fig.colorbar(im, ax=ax, label="log2 ratio")
    return fig, ax


def robustness_histograms(table: Any, *, bins: int = 30) -> Any:
    """Histograms of overshoot, settling time and phase margin of a Monte-Carlo study.

    Parameters
    ----------
    table : pandas.DataFrame
        Result of :func:`focontrol.sweep.fopid_robustness_study`.
    bins : int, default 30
        Number of histogram bins.

    Returns
    -------
    tuple
        ``(fig, axes)`` with three axes.

    Raises
    ------
    ValueError
        If a column of the study is missing.

    Notes
    -----
    Only stable, finite rows are counted; the title gives the share of
    unstable plants.

    References
    ----------
    Book §10 and §15 (robustness over a set of uncertain plants).
    """
    import matplotlib.pyplot as plt
    import numpy as np

    cols = (("overshoot", "overshoot (%)"), ("settling_time", "settling time (s)"),
            ("pm", "phase margin (deg)"))  # fmt: skip
    from ..sweep._table import require_study_table

    require_study_table(table, [c for c, _ in cols] + ["stable"], "fopid_robustness_study")
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.5))
    ok = table["stable"].fillna(False).astype(bool)
    for ax, (c, label) in zip(axes, cols, strict=True):
        v = np.asarray(table.loc[ok, c], dtype=float)
        v = v[np.isfinite(v)]
        ax.hist(v, bins=bins, color="C0", alpha=0.8)
        ax.set_xlabel(label)
    axes[0].set_ylabel("plants")
    fig.suptitle(f"{len(table)} plants, {int((~ok).sum())} unstable")
    fig.tight_layout()
    return fig, axes
