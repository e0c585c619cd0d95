"""Nichols chart with QFT templates, bounds and the nominal loop (Book §10.2, Fig. 10.11).

matplotlib is imported inside the function; nothing calls ``show()``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._typing import ArrayLike

__all__ = ["nichols_bounds_plot"]


def nichols_bounds_plot(
    bounds: Any,
    loop: Any = None,
    *,
    omega: ArrayLike | None = None,
    templates: bool = True,
    ax: Any = None,
) -> tuple[Any, Any]:
    """Draw QFT bounds, the plant templates and a nominal loop on a Nichols chart.

    Parameters
    ----------
    bounds : QFTBounds
        Result of :func:`focontrol.design.qft_bounds`.
    loop : callable, optional
        The nominal loop L_0 (any ``L(s)`` callable, e.g. ``C * G_0`` as a
        FactorTF); drawn over ``omega`` with its design-frequency points marked.
    omega : array_like, optional
        Frequencies for the loop curve; default 400 points over the design
        frequencies' span widened by a decade each side.
    templates : bool, default True
        Also draw each template, shifted to the nominal loop's point when
        ``loop`` is given (else around (0 dB, -180 deg)).
    ax : matplotlib Axes, optional
        Axes to draw on; default a new figure.

    Returns
    -------
    (Figure, Axes)
        The matplotlib figure and axes.

    Raises
    ------
    TypeError
        If ``bounds`` is not a QFTBounds.

    Notes
    -----
    Bound k is drawn as the edge of the union of its forbidden regions
    (``bounds.upper`` solid, ``bounds.lower`` dashed, one colour per design
    frequency; edges on the limits of the gain grid are not drawn).
    Phases are in degrees on [-360, 0]. O(grid) drawing cost.

    References
    ----------
    Book §10.2.1, Fig. 10.11.
    """
    import matplotlib.pyplot as plt

    from ..design.qft import QFTBounds

    if not isinstance(bounds, QFTBounds):
        raise TypeError(f"bounds must be a QFTBounds, got {type(bounds).__name__}")
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 5))
    else:
        fig = ax.figure
    cmap = plt.get_cmap("viridis")
    n = bounds.omega.size
    L0 = None
    if loop is not None:
        L0 = np.asarray(loop(1j * bounds.omega), dtype=complex)
    for k in range(n):
        c = cmap(k / max(n - 1, 1))
        lab = f"ω = {bounds.omega[k]:.3g}"
        # an edge on the grid limit is not a bound (the region continues beyond)
        up = np.where(bounds.upper[k] >= bounds.gain[-1], np.nan, bounds.upper[k])
        lo = np.where(bounds.lower[k] <= bounds.gain[0], np.nan, bounds.lower[k])
        ax.plot(bounds.phase, up, color=c, lw=1.4, label=lab)
        ax.plot(bounds.phase, lo, color=c, lw=1.4, ls="--")
        if templates:
            t = bounds.template[k] / bounds.template[k, 0]
            ref = L0[k] if L0 is not None else -1.0 + 0j
            pts = ref * t
            ph = np.degrees(np.angle(pts))
            ph = np.where(ph > 0, ph - 360.0, ph)
            ax.plot(ph, 20 * np.log10(np.abs(pts)), ".", color=c, ms=3)
    if loop is not None and L0 is not None:
        if omega is None:
            w = np.geomspace(bounds.omega[0] / 10, bounds.omega[-1] * 10, 400)
        else:
            w = np.asarray(omega, dtype=float)
        H = np.asarray(loop(1j * w), dtype=complex)
        ph = np.degrees(np.unwrap(np.angle(H)))
        shift = 360.0 * np.floor((ph.max()) / 360.0) + (360.0 if ph.max() > 0 else 0.0)
        ax.plot(ph - shift if ph.max() > 0 else ph, 20 * np.log10(np.abs(H)), "k-", lw=1.6,
                label="nominal loop")  # fmt: skip
        p0 = np.degrees(np.angle(L0))
        p0 = np.where(p0 > 0, p0 - 360.0, p0)
        ax.plot(p0, 20 * np.log10(np.abs(L0)), "ko", ms=4)
    ax.set_xlim(-360, 0)
    ax.set_xlabel("open-loop phase (deg)")
    ax.set_ylabel("open-loop gain (dB)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    return fig, ax
