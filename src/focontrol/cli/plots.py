"""``focontrol bode|nyquist|nichols|step|impulse``: responses and their figures.

The frequency commands evaluate the exact response with
:func:`focontrol.frequency_response` and draw with :mod:`focontrol.plot`
(python-control's plots); the time commands call
:func:`focontrol.step_response` / :func:`focontrol.impulse_response` and
draw with python-control's ``TimeResponseData.plot``. Output: a figure
(``--out fig.png``; any format matplotlib writes), CSV (``--csv FILE``, or
``--csv`` alone for stdout), JSON (``--json``); with none of them the CSV
goes to stdout.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from ._args import add_command, positive_float, positive_int
from ._io import CLIError, emit, load_model, model_json, write_csv
from ._progress import Progress

__all__ = ["add_parser", "frequency_data", "save_figure", "time_data", "time_plot"]

_FREQ_HELP = {
    "bode": ("Bode plot (magnitude and phase) of the exact frequency response", "Bode plot"),
    "nyquist": ("Nyquist plot of the exact frequency response", "Nyquist plot"),
    "nichols": ("Nichols chart (with M/N grid) of the exact frequency response", "Nichols chart"),
}
_TIME_HELP = {
    "step": "unit-step response (Mittag-Leffler exact or Lubich/GL quadrature)",
    "impulse": "impulse response (Mittag-Leffler exact or Lubich/GL quadrature)",
}


def _outputs(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("output (default: CSV on stdout)")
    g.add_argument("--out", metavar="FIG", help="write the figure (png, pdf, svg, ...)")
    g.add_argument(
        "--csv",
        nargs="?",
        const="-",
        metavar="FILE",
        help="write the data as CSV to FILE (no FILE: stdout)",
    )


def add_parser(subparsers: Any) -> None:
    """Register ``bode``, ``nyquist``, ``nichols``, ``step`` and ``impulse``."""
    for name, (help_, title) in _FREQ_HELP.items():
        p = add_command(
            subparsers,
            name,
            help=help_,
            description=f"{title} of MODEL, evaluated exactly at s = j omega "
            "(no approximation); phase in degrees, continuous and anchored at its "
            "low-frequency asymptote (1/s^2.5 starts at -225 deg).",
            examples=f"""
                focontrol {name} "1/(0.8s^2.2+0.5s^0.9+1)" --out {name}.png
                focontrol {name} "exp(-0.5s)/(s^0.5+1)" --omega-limits 1e-2 1e2 --csv {name}.csv
                focontrol {name} model.json --omega-num 200 --json
            """,
        )
        p.add_argument("model", metavar="MODEL")
        p.add_argument(
            "--omega-limits",
            nargs=2,
            type=positive_float,
            metavar=("WMIN", "WMAX"),
            help="frequency band in rad/s (default: one decade beyond the breaks)",
        )
        p.add_argument(
            "--omega-num", type=positive_int, default=1000, metavar="N", help="points (1000)"
        )
        if name == "bode":
            p.add_argument(
                "--margins", action="store_true", help="mark the exact gain and phase margins"
            )
        _outputs(p)
        p.set_defaults(func=_run_frequency, kind=name)
    for name, help_ in _TIME_HELP.items():
        p = add_command(
            subparsers,
            name,
            help=help_,
            description=f"The {help_} of MODEL on the uniform grid t_k = k dt from 0.",
            examples=f"""
                focontrol {name} "1/(0.8s^2.2+0.5s^0.9+1)" --out {name}.png
                focontrol {name} "1/(s^0.5+1)" --tfinal 10 --dt 0.01 --method gl --order 2 --csv
                focontrol {name} "exp(-s)/(s^1.5+1)" --tfinal 30 --json
            """,
        )
        p.add_argument("model", metavar="MODEL")
        p.add_argument(
            "--tfinal",
            type=positive_float,
            metavar="T",
            help="final time in s (default: from the slowest pole)",
        )
        p.add_argument(
            "--dt", type=positive_float, metavar="H", help="time step in s (needs --tfinal)"
        )
        p.add_argument("--method", default="auto", help="auto, gl or exact (default auto)")
        p.add_argument(
            "--order",
            type=positive_int,
            default=1,
            metavar="P",
            help="order of the Lubich formula, 1..6 (gl; default 1)",
        )
        _outputs(p)
        p.set_defaults(func=_run_time, kind=name)


def save_figure(plot: Any, path: str) -> None:
    """Save a ``ControlPlot`` (or figure) to ``path`` with the Agg backend and close it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = getattr(plot, "figure", plot)
    try:
        fig.savefig(path, dpi=110)
    except OSError as exc:
        raise CLIError(f"cannot write {path!r}: {exc.strerror or exc}") from exc
    finally:
        plt.close(fig)


def frequency_data(model: Any, args: argparse.Namespace) -> tuple[Any, dict[str, Any]]:
    """The FRD of MODEL on the requested grid and its columns (for CSV/JSON)."""
    from ..analysis import frequency_response

    lim = tuple(args.omega_limits) if args.omega_limits else None
    if lim is not None and not lim[0] < lim[1]:
        raise CLIError(f"--omega-limits must be WMIN < WMAX, got {lim[0]:g} {lim[1]:g}")
    frd = frequency_response(model, omega_limits=lim, omega_num=args.omega_num)
    H = np.asarray(frd.complex).reshape(-1)
    if H.size != frd.omega.size:
        raise CLIError("MODEL must be SISO for a frequency plot")
    mag = np.abs(H)
    with np.errstate(divide="ignore"):
        cols = {
            "omega": frd.omega,
            "re": H.real,
            "im": H.imag,
            "mag": mag,
            "mag_db": 20 * np.log10(mag),
            "phase_deg": np.degrees(_phase(model, frd.omega, H)),
        }
    return frd, cols


def _phase(model: Any, omega: Any, H: Any) -> Any:
    """The phase the plots draw: continuous, anchored at its w -> 0 asymptote."""
    from ..analysis.frequency import _exact_phase
    from ..lti import FOTF

    if isinstance(model, FOTF):
        return _exact_phase(model, np.asarray(omega, dtype=float))
    return np.unwrap(np.angle(H))  # FOSS: unwrapped from the first frequency


def _plot_frequency(kind: str, model: Any, args: argparse.Namespace) -> Any:
    from .. import plot

    lim = tuple(args.omega_limits) if args.omega_limits else None
    common: dict[str, Any] = {"omega_limits": lim, "omega_num": args.omega_num}
    if kind == "bode":
        return plot.bode_plot(model, display_margins=getattr(args, "margins", False), **common)
    if kind == "nyquist":
        return plot.nyquist_plot(model, **common)
    return plot.nichols_plot(model, **common)


def _run_frequency(args: argparse.Namespace) -> int:
    model = load_model(args.model)
    with Progress(args, total=None, desc=args.kind, delay=0.5) as bar, bar.busy():
        _, cols = frequency_data(model, args)
        if args.out:
            save_figure(_plot_frequency(args.kind, model, args), args.out)
    _finish(args, model, cols, ["omega", "re", "im", "mag_db", "phase_deg"])
    return 0


def _grid(args: argparse.Namespace) -> Any:
    if args.dt is None:
        return args.tfinal
    if args.tfinal is None:
        raise CLIError("--dt needs --tfinal")
    n = round(args.tfinal / args.dt)
    if n < 1 or not math.isclose(n * args.dt, args.tfinal, rel_tol=1e-9):
        raise CLIError(
            f"--tfinal must be a whole number of --dt steps, got {args.tfinal:g} and {args.dt:g}"
        )
    return args.dt * np.arange(n + 1)


def time_data(model: Any, args: argparse.Namespace, kind: str) -> tuple[Any, dict[str, Any]]:
    """The response ``kind`` ("step" or "impulse") of MODEL and its columns."""
    from ..analysis import impulse_response, step_response

    fn = step_response if kind == "step" else impulse_response
    resp = fn(model, _grid(args), method=args.method, order=args.order)
    y = np.asarray(resp.outputs)
    if y.ndim != 1:
        raise CLIError(f"MODEL must be SISO for {kind}, got outputs of shape {y.shape}")
    return resp, {"t": resp.time, "y": y}


def _run_time(args: argparse.Namespace) -> int:
    model = load_model(args.model)
    with Progress(args, total=None, desc=args.kind, delay=0.5) as bar, bar.busy():
        resp, cols = time_data(model, args, args.kind)
        if args.out:
            save_figure(time_plot(resp), args.out)
    _finish(args, model, cols, ["t", "y"], method=getattr(resp, "method", args.method))
    return 0


def time_plot(resp: Any) -> Any:
    """python-control's plot of a SISO time response (labels added)."""
    if resp.output_labels is None:
        resp.output_labels = ["y"]
    if resp.input_labels is None:
        resp.input_labels = ["u"]
    return resp.plot()


def _finish(
    args: argparse.Namespace,
    model: Any,
    cols: dict[str, Any],
    header: list[str],
    method: str | None = None,
) -> None:
    if args.csv == "-" and args.json:
        raise CLIError("--csv to stdout and --json cannot be combined; give --csv FILE")
    if args.csv:
        write_csv(args.csv, header, [cols[h] for h in header])
    if args.json:
        data: dict[str, Any] = {"command": args.kind, "model": model_json(model)}
        if method is not None:
            data["method"] = method
        data.update(cols)
        if args.out:
            data["figure"] = args.out
        emit(data)
    elif not args.csv and not args.out:
        write_csv("-", header, [cols[h] for h in header])
    elif args.csv != "-":
        print("wrote " + " and ".join(f for f in (args.out, args.csv) if f))
