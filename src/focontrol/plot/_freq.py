"""Bode, Nyquist and Nichols plots of FO systems (Book §13.2.5).

Each function evaluates the exact response with
:func:`focontrol.analysis.frequency_response` (an FRD) and hands it to
python-control's plot of the same name (Book §13.2.5: ``bode``,
``nyquist`` and ``nichols`` overloads plot the ``frd`` object). Two things
are focontrol's own: the phase curves (Bode, Nichols) are the exact
principal-branch phase anchored at the low-frequency asymptote, and the
Nyquist encirclement count comes from the argument principle instead of
the sampled curve. Legends show the FRD ``sysname`` (the model string).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._typing import ArrayLike

__all__ = ["bode_plot", "nichols_plot", "nyquist_plot"]


def _frd(sysdata: Any, omega: ArrayLike | None, omega_limits: Any, omega_num: int) -> Any:
    from ..analysis.frequency import frequency_response

    return frequency_response(sysdata, omega, omega_limits=omega_limits, omega_num=omega_num)


def _models(sysdata: Any) -> list[Any]:
    from ..lti._coerce import as_model, is_implicit_model

    items = list(sysdata) if isinstance(sysdata, (list, tuple)) else [sysdata]
    return [x if is_implicit_model(x) else as_model(x, "sysdata") for x in items]


def _channel(model: Any, i: int, j: int) -> Any:
    """The FOTF from input j to output i of an FOTF or FOSS (an implicit model as is)."""
    from ..lti._coerce import is_implicit_model
    from ..lti.fotf import FOTF

    if isinstance(model, FOTF) or is_implicit_model(model):
        return model
    g = model.to_fotf()
    return g if isinstance(g, FOTF) else g[i][j]


def _deg(kw: dict[str, Any]) -> bool:
    import control

    return bool(kw.get("deg", control.config.defaults["freqplot.deg"]))


def _set_exact_phase(cp: Any, models: list[Any], kw: dict[str, Any]) -> None:
    """Replace python-control's unwrapped phase curves by the exact phase."""
    import control

    from ..analysis.frequency import _model_phase

    if not kw.get("plot_phase", True):
        return
    mag = kw.get("plot_magnitude", True)
    hz = bool(kw.get("Hz", control.config.defaults["freqplot.Hz"]))
    scale = 180.0 / math.pi if _deg(kw) else 1.0
    nrows = cp.lines.shape[0] // (2 if mag else 1)
    for i in range(nrows):
        for j in range(cp.lines.shape[1]):
            row = 2 * i + 1 if mag else i
            for k, line in enumerate(cp.lines[row, j]):
                if line is None or k >= len(models):
                    continue
                x = np.asarray(line.get_xdata(), dtype=float)
                w = 2 * math.pi * x if hz else x
                line.set_ydata(scale * _model_phase(_channel(models[k], i, j), w))
            ax = cp.axes[row, j]
            ax.relim()
            ax.autoscale_view()


def _encirclements(g: Any) -> int | None:
    """Clockwise encirclements of -1 by L(j omega): Z - P (argument principle).

    Z and P are the right-half-plane zeros of the closed-loop and open-loop
    denominators, from :func:`focontrol.stability`; None when either is not
    decided (or infinite). An implicit model gives its own
    ``_encirclements()`` (FactorTF does), else None.
    """
    from .._errors import NumericalError
    from ..analysis.stability import stability
    from ..lti._coerce import is_implicit_model
    from ..lti.interconnect import feedback

    if is_implicit_model(g):
        own = getattr(g, "_encirclements", None)
        return own() if callable(own) else None
    try:
        p = stability(g).n_unstable
        z = stability(feedback(g)).n_unstable
    except (NumericalError, ValueError):
        return None
    if not (math.isfinite(p) and math.isfinite(z)):
        return None
    return int(z) - int(p)


def _nyquist_responses(
    sysdata: Any, omega: ArrayLike | None, omega_limits: Any, omega_num: int
) -> Any:
    """python-control Nyquist data with focontrol's exact response and count."""
    import control

    frd = _frd(sysdata, omega, omega_limits, omega_num)
    frds = list(frd) if isinstance(frd, list) else [frd]
    out = []
    for model, r in zip(_models(sysdata), frds, strict=True):
        if r.ninputs != 1 or r.noutputs != 1:
            raise ValueError("nyquist_plot needs SISO systems, got a MIMO FOSS")
        w = np.asarray(r.omega, dtype=float)
        resp = np.asarray(r.frdata[0, 0, :], dtype=complex)
        count = _encirclements(_channel(model, 0, 0))
        out.append(control.NyquistResponseData(count, 1j * w, resp, 0, sysname=r.sysname))
    return control.NyquistResponseList(out)


def _kwargs(plot_kwargs: dict[str, Any] | None) -> dict[str, Any]:
    if plot_kwargs is None:
        return {}
    if not isinstance(plot_kwargs, dict):
        raise TypeError(f"plot_kwargs must be a dict or None, got {type(plot_kwargs).__name__}")
    return dict(plot_kwargs)


def bode_plot(
    sysdata: Any,
    omega: ArrayLike | None = None,
    *,
    omega_limits: tuple[float, float] | None = None,
    omega_num: int = 1000,
    display_margins: bool = False,
    plot_kwargs: dict[str, Any] | None = None,
) -> Any:
    """Bode plot of the exact response of FO systems.

    Parameters
    ----------
    sysdata : FOTF, FOSS, control LTI system, ImplicitTF, FactorTF or list of them
        System(s) to plot (an implicit model is evaluated by its own
        ``frequency_response``).
    omega : array_like of float, optional
        Frequencies in rad/s (> 0); default as
        :func:`focontrol.frequency_response`.
    omega_limits : tuple of 2 floats, optional
        Limits of the default grid.
    omega_num : int, default 1000
        Points of the default grid.
    display_margins : bool, default False
        Mark the exact gain and phase margins of :func:`focontrol.margin`
        (SISO only): vertical lines at the crossovers and a title.
    plot_kwargs : dict, optional
        Passed to ``control.bode_plot`` (e.g. ``{"dB": True}``).

    Returns
    -------
    control.ControlPlot
        python-control's plot object (``.figure``, ``.axes``, ``.lines``).

    Raises
    ------
    TypeError
        If a system has an unsupported type or ``plot_kwargs`` is not a dict.
    ValueError
        If ``omega`` is invalid.

    Notes
    -----
    The response is exact (no approximation); drawing is python-control's.
    The phase curve is the exact principal-branch phase, continuous in
    omega and anchored at its low-frequency asymptote: for
    G ~ b0 s^p/(a0 s^q) as omega -> 0 it starts at (p - q) 90 deg
    + arg(b0/a0) (0 or 180 deg) and the delay adds -omega tau, so s^0.5 is
    at +45 deg (python-control's own unwrapping would start in [-360, 0]
    deg and show -315 deg). Pass ``wrap_phase`` or ``initial_phase`` in
    ``plot_kwargs`` to get python-control's convention instead. Legends
    show the model strings (or python-control names). Cost O(n_terms N).

    References
    ----------
    Book §13.2.5 (``bode`` overload), Book §2.3.3.2, Fig. 2.11.
    """
    import control

    frd = _frd(sysdata, omega, omega_limits, omega_num)
    kw = _kwargs(plot_kwargs)
    exact = "wrap_phase" not in kw and "initial_phase" not in kw
    models = _models(sysdata)
    if exact and len(models) == 1:
        # python-control unwraps from its own start in [-360, 0] deg: anchor it
        from ..analysis.frequency import _model_phase

        ph0 = float(_model_phase(_channel(models[0], 0, 0), frd.omega[:1])[0])
        kw["initial_phase"] = math.degrees(ph0) if _deg(kw) else ph0
    cp = control.bode_plot(frd, **kw)
    if exact:
        _set_exact_phase(cp, models, kw)
    if display_margins:
        from ..analysis.margins import margin

        if isinstance(sysdata, (list, tuple)):
            raise ValueError("display_margins needs a single SISO system, got a list")
        gm, pm, wcg, wcp = margin(sysdata)
        axes = cp.axes.ravel()
        for ax in axes:
            for w in (wcg, wcp):
                if math.isfinite(w):
                    ax.axvline(w, color="k", linestyle=":", linewidth=0.8)
        gm_db = 20 * math.log10(gm) if math.isfinite(gm) and gm > 0 else math.inf
        cp.figure.suptitle(
            f"Gm = {gm_db:.4g} dB (at {wcg:.4g} rad/s), Pm = {pm:.4g} deg (at {wcp:.4g} rad/s)"
        )
    return cp


def nyquist_plot(
    sysdata: Any,
    omega: ArrayLike | None = None,
    *,
    omega_limits: tuple[float, float] | None = None,
    omega_num: int = 1000,
    plot_kwargs: dict[str, Any] | None = None,
) -> Any:
    """Nyquist plot of the exact response of FO systems.

    Parameters
    ----------
    sysdata : FOTF, FOSS, control LTI system, ImplicitTF, FactorTF or list of them
        System(s) to plot (an implicit model is evaluated by its own
        ``frequency_response``).
    omega : array_like of float, optional
        Frequencies in rad/s (> 0).
    omega_limits : tuple of 2 floats, optional
        Limits of the default grid.
    omega_num : int, default 1000
        Points of the default grid.
    plot_kwargs : dict, optional
        Passed to ``control.nyquist_plot``.

    Returns
    -------
    control.ControlPlot
        python-control's plot object.

    Raises
    ------
    TypeError
        If a system has an unsupported type or ``plot_kwargs`` is not a dict.
    ValueError
        If ``omega`` is invalid.

    Notes
    -----
    The curve is G(j omega) and its mirror image for omega < 0. The
    encirclement count (clockwise, of -1) is not read off the sampled curve,
    which misses the arcs at 0 and infinity of FO systems (python-control's
    count warns "non-integer encirclements" for every such system): it is
    Z - P from focontrol's argument principle (:func:`focontrol.stability`
    of the closed loop and of L, Book §2.3.2.3), so no spurious warning is
    issued. Legends show the model strings. Cost O(n_terms N) plus two
    stability tests. A FactorTF counts by its own argument principle (the
    Nyquist test of 1 + L along j omega); for an ImplicitTF only the curve
    is drawn (count None).

    References
    ----------
    Book §13.2.5 (``nyquist`` overload); Book §2.3.2.3 (Nyquist/argument
    principle in the principal sheet).
    """
    import control

    kw = _kwargs(plot_kwargs)
    return control.nyquist_plot(_nyquist_responses(sysdata, omega, omega_limits, omega_num), **kw)


def nichols_plot(
    sysdata: Any,
    omega: ArrayLike | None = None,
    *,
    omega_limits: tuple[float, float] | None = None,
    omega_num: int = 1000,
    plot_kwargs: dict[str, Any] | None = None,
) -> Any:
    """Nichols chart of the exact response of FO systems.

    Parameters
    ----------
    sysdata : FOTF, FOSS, control LTI system, ImplicitTF, FactorTF or list of them
        System(s) to plot (an implicit model is evaluated by its own
        ``frequency_response``).
    omega : array_like of float, optional
        Frequencies in rad/s (> 0).
    omega_limits : tuple of 2 floats, optional
        Limits of the default grid.
    omega_num : int, default 1000
        Points of the default grid.
    plot_kwargs : dict, optional
        Passed to ``control.nichols_plot`` (e.g. ``{"grid": False}``).

    Returns
    -------
    control.ControlPlot
        python-control's plot object.

    Raises
    ------
    TypeError
        If a system has an unsupported type or ``plot_kwargs`` is not a dict.
    ValueError
        If ``omega`` is invalid.

    Notes
    -----
    The phase axis is the exact principal-branch phase, continuous in omega
    and anchored at its low-frequency asymptote (see :func:`bode_plot`);
    the M/N grid (``plot_kwargs={"grid": False}`` to omit it) is drawn
    around it (for an implicit model: its ``_exact_phase`` when it has one,
    as FactorTF, else the phase unwrapped on a grid of at least 50 points
    per decade refined to steps < 45 deg). Cost O(n_terms N).

    References
    ----------
    Book §13.2.5 (``nichols`` overload, M/N circles via ``grid``).
    """
    import control

    from ..analysis.frequency import _model_phase

    frd = _frd(sysdata, omega, omega_limits, omega_num)
    kw = _kwargs(plot_kwargs)
    grid = bool(kw.pop("grid", control.config.defaults.get("nichols.grid", True)))
    models = _models(sysdata)
    cp = control.nichols_plot(frd, grid=False, **kw)
    frds = frd if isinstance(frd, list) else [frd]
    for k, lines in enumerate(np.atleast_1d(cp.lines)):
        g = _channel(models[k], 0, 0)
        lines[0].set_xdata(np.degrees(_model_phase(g, np.asarray(frds[k].omega, dtype=float))))
    ax = cp.axes.ravel()[0]
    ax.relim()
    ax.autoscale_view()
    if grid:
        control.nichols_grid(ax=ax)
    return cp
