"""Figures of the paper's PID^k backlash experiment (the paper Figs. 12, 14-19).

matplotlib is imported inside the functions only; every function returns
``(fig, axes)`` and never calls ``show()``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = [
    "minor_loop_bode_figure",
    "plant_bode_figure",
    "time_response_figure",
    "two_inertia_step_figure",
]


def _subplots(nrows: int, figsize: tuple[float, float]) -> tuple[Any, Any]:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, 1, figsize=figsize, sharex=True, constrained_layout=True)
    return fig, axes


def _bode_omega(omega: Any) -> Any:
    """Frequency grid of the Bode figures: 10..2e4 rad/s, 2000 points, by default."""
    if omega is None:
        return np.logspace(1, np.log10(2e4), 2000)
    return np.asarray(omega, dtype=float)


def _bode_lines(am: Any, ap: Any, w: Any, h: Any, *fmt: str, label: str) -> None:
    """Draw 20 log10 |h| and the phase of h in degrees against log omega."""
    am.semilogx(w, 20 * np.log10(np.abs(h)), *fmt, label=label)
    ap.semilogx(w, np.degrees(np.angle(h)), *fmt, label=label)


def _finish_bode(am: Any, ap: Any, mag_label: str, title: str, **legend: Any) -> None:
    """Axis labels, title, legend and log grids of a magnitude/phase pair."""
    am.set_ylabel(mag_label)
    ap.set_ylabel("phase (deg)")
    ap.set_xlabel("omega (rad/s)")
    am.set_title(title)
    am.legend(fontsize=8, **legend)
    am.grid(True, which="both", alpha=0.3)
    ap.grid(True, which="both", alpha=0.3)


def plant_bode_figure(plant: Any = None, omega: Any = None) -> tuple[Any, Any]:
    """Bode plot of the three-inertia plant with its two modes (Fig. 12).

    Parameters
    ----------
    plant : TorsionalPlant, optional
        Plant (default Table 1).
    omega : array_like, optional
        Frequencies in rad/s (default 10..2e4, 2000 points).

    Returns
    -------
    tuple
        (fig, (ax_mag, ax_phase)).

    References
    ----------
    The paper Fig. 12, eq. (30) corrected (docs/errata.md P-11).
    """
    from ..cases.torsional import torsional_three_inertia

    p = plant if plant is not None else torsional_three_inertia()
    w = _bode_omega(omega)
    fig, (am, ap) = _subplots(2, (7.0, 5.5))
    for label, g, style in (
        ("three-inertia, eq. (30)", p.linear_model(), "-"),
        ("three-inertia with mesh damping", p.linear_model(damping=True), "-."),
        ("two-inertia design model", p.two_inertia_model(), "--"),
    ):
        _bode_lines(am, ap, w, g.frequency_response(w), style, label=label)
    for wr in p.resonances():
        for ax in (am, ap):
            ax.axvline(wr, color="r", lw=0.7, alpha=0.6)
    for wa in p.antiresonances():
        for ax in (am, ap):
            ax.axvline(wa, color="g", lw=0.7, alpha=0.6, ls=":")
    _finish_bode(
        am, ap, "|G| (dB)", "Plant T_m -> omega_m (red: resonances, green: anti-resonances)"
    )
    return fig, (am, ap)


def minor_loop_bode_figure(
    orders: Sequence[float], plant: Any = None, omega: Any = None
) -> tuple[Any, Any]:
    """Bode plots of the minor loop (K_p + K_d s^k) G(s) for each k (Fig. 15).

    Parameters
    ----------
    orders : sequence of float
        D orders k in [0, 1].
    plant : TorsionalPlant, optional
        Plant (default Table 1).
    omega : array_like, optional
        Frequencies in rad/s (default 10..2e4).

    Returns
    -------
    tuple
        (fig, (ax_mag, ax_phase)).

    References
    ----------
    The paper Fig. 15.
    """
    from ..cases.paper_pidk import minor_loop

    w = _bode_omega(omega)
    fig, (am, ap) = _subplots(2, (7.0, 5.5))
    for k in orders:
        _bode_lines(am, ap, w, minor_loop(float(k), plant).frequency_response(w), label=f"k={k:g}")
    am.axhline(0.0, color="k", lw=0.6)
    for v in (-180.0, 180.0):
        ap.axhline(v, color="k", lw=0.6)
    _finish_bode(am, ap, "|(Kp + Kd s^k) G| (dB)", "Minor loop of P + D^k around the plant", ncol=3)
    return fig, (am, ap)


def time_response_figure(
    results: Sequence[Any], title: str = "", *, omega_ref: float | None = None
) -> tuple[Any, Any]:
    """Motor speed and torque of several experiment runs (Figs. 16-19).

    Parameters
    ----------
    results : sequence of ExperimentResult
        Runs of :func:`focontrol.cases.paper_pidk.run_experiment`.
    title : str, default ""
        Figure title.
    omega_ref : float, optional
        Reference drawn as a dashed line.

    Returns
    -------
    tuple
        (fig, (ax_speed, ax_torque)).

    References
    ----------
    The paper Figs. 16-19.
    """
    fig, (aw, au) = _subplots(2, (7.5, 5.5))
    for r in results:
        aw.plot(r.t, r.omega_m, lw=0.8, label=r.label)
        au.plot(r.t, r.torque, lw=0.6, label=r.label)
    if omega_ref is not None:
        aw.axhline(omega_ref, color="k", ls="--", lw=0.6)
    if results:
        lim = results[0].config.get("plant", {}).get("torque_limit")
        if lim is not None and np.isfinite(lim):
            for s in (-1, 1):
                au.axhline(s * lim, color="r", ls=":", lw=0.6)
        ref = results[0].config.get("omega_ref", 10.0)
        aw.set_ylim(-0.5 * abs(ref), 2.5 * abs(ref))
    aw.set_ylabel("omega_m (rad/s)")
    au.set_ylabel("T_m (N m)")
    au.set_xlabel("t (s)")
    aw.set_title(title)
    aw.legend(fontsize=7, ncol=2)
    aw.grid(True, alpha=0.3)
    au.grid(True, alpha=0.3)
    return fig, (aw, au)


def two_inertia_step_figure(plant: Any = None, omega_ref: float = 10.0) -> tuple[Any, Any]:
    """Integer PID on the two-inertia design model, continuous time (Fig. 14).

    Parameters
    ----------
    plant : TorsionalPlant, optional
        Plant whose two-inertia model is used (default Table 1).
    omega_ref : float, default 10.0
        Speed step in rad/s.

    Returns
    -------
    tuple
        (fig, ax).

    References
    ----------
    The paper Fig. 14, eq. (31); docs/errata.md P-9.
    """
    import control
    import matplotlib.pyplot as plt

    from ..cases.paper_pidk import PAPER_KI
    from ..cases.torsional import torsional_three_inertia

    p = plant if plant is not None else torsional_three_inertia()
    kp, ki_cdm, kd = p.cdm_pid_gains()
    g = p.two_inertia_model().to_control()
    s = control.tf("s")
    fig, ax = plt.subplots(figsize=(7.0, 3.5), constrained_layout=True)
    t = np.linspace(0.0, 0.3, 3001)
    for ki in (ki_cdm, PAPER_KI):
        cl = control.feedback(g, kp + kd * s) * ki / s
        cl = control.feedback(cl, 1)
        r = control.step_response(cl, t)
        ax.plot(r.time, omega_ref * np.squeeze(r.outputs), label=f"Ki={ki:.3f}")
    ax.axhline(omega_ref, color="k", ls="--", lw=0.6)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("omega_m (rad/s)")
    ax.set_title("Integer I-PD on the two-inertia model (no backlash, no saturation)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return fig, ax
