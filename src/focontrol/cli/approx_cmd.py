"""``focontrol approx`` and ``focontrol discretize``: integer-order models.

``approx`` calls :func:`focontrol.approximate` (one Oustaloup, refined
Oustaloup, Matsuda or CFE approximation per fractional power, Book §12.1)
and prints the continuous ``control.TransferFunction``; ``discretize`` calls
:func:`focontrol.discretize` (Book §12.2; the paper's sampling-time scaling
"sts", eqs. (24), (33)-(34)) and prints the ``DiscreteFilter``. The
discretization options are shared with ``codegen``.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ._args import add_command, positive_float, positive_int
from ._io import CLIError, emit, load_model, model_json
from ._progress import Progress

__all__ = ["add_discretize_options", "add_parser", "discretize_args", "filter_json"]

#: default method of ``discretize`` and ``codegen``
DEFAULT_DISCRETIZATION = "tustin-cfe"


def add_parser(subparsers: Any) -> None:
    """Register ``approx`` and ``discretize``."""
    p = add_command(
        subparsers,
        "approx",
        help="integer-order approximation of an FO model (Oustaloup, Matsuda, CFE)",
        description=(
            "Replace every fractional power s^f of MODEL by an integer-order filter on the "
            "band [WB, WH] rad/s and every delay by a Pade approximant; print the "
            "continuous transfer function."
        ),
        examples="""
            focontrol approx "1/(0.8s^2.2+0.5s^0.9+1)" --method oustaloup --band 1e-3 1e3 --order 5
            focontrol approx "(s+1)/(10s^3.2+185s^2.5+288s^0.7+1)" --method oustaloup-refined --json
        """,
    )
    p.add_argument("model", metavar="MODEL")
    p.add_argument(
        "--method",
        default="oustaloup",
        help="oustaloup, oustaloup-refined, matsuda or cfe (default oustaloup)",
    )
    p.add_argument(
        "--band",
        nargs=2,
        type=positive_float,
        default=(1e-3, 1e3),
        metavar=("WB", "WH"),
        help="approximation band in rad/s (default 1e-3 1e3)",
    )
    p.add_argument(
        "--order",
        type=positive_int,
        default=5,
        metavar="N",
        help="order of each fractional-power approximation (default 5)",
    )
    p.add_argument(
        "--pade-order", type=positive_int, default=5, metavar="N", help="Pade order of delays"
    )
    p.set_defaults(func=_run_approx)

    d = add_command(
        subparsers,
        "discretize",
        help="discrete filter of an FO model or operator (GL, STS, Tustin-CFE, ...)",
        description=(
            "Discretize MODEL with sampling period DT: every term s^beta with the chosen "
            "method, combined into one causal filter b(z)/a(z); a delay becomes z^-k. "
            "Prints the filter coefficients (highest power of z first, as scipy.signal)."
        ),
        examples="""
            focontrol discretize "s^0.5" --dt 0.001 --method sts --memory 0.1
            focontrol discretize "1/(0.8s^2.2+0.5s^0.9+1)" --dt 0.01 --method tustin-cfe --json
            focontrol discretize controller.json --dt 0.001 --method gl --n 500
        """,
    )
    d.add_argument("model", metavar="MODEL")
    add_discretize_options(d)
    d.set_defaults(func=_run_discretize)


def add_discretize_options(p: argparse.ArgumentParser) -> None:
    """``--dt``, ``--method`` and the method options of :func:`focontrol.discretize`."""
    p.add_argument(
        "--dt", type=positive_float, required=True, metavar="T", help="sampling period in s"
    )
    p.add_argument(
        "--method",
        default=DEFAULT_DISCRETIZATION,
        help="al-alaoui-cfe, gl, irid, lubich, oustaloup-matched, oustaloup-tustin, srid, "
        f"sts or tustin-cfe (default {DEFAULT_DISCRETIZATION})",
    )
    g = p.add_argument_group("method options (only those of the chosen method)")
    g.add_argument(
        "--memory", type=positive_float, metavar="L", help="FIR memory length in s (gl, sts)"
    )
    g.add_argument(
        "--n",
        type=positive_int,
        metavar="N",
        help="FIR: number of past samples; IIR: order of the fit / CFE / Oustaloup filter",
    )
    g.add_argument("--prewarp", type=positive_float, metavar="W", help="prewarp frequency, rad/s")
    g.add_argument("--lubich-order", type=positive_int, metavar="P", help="order 1..6 of 'lubich'")
    g.add_argument(
        "--band",
        nargs=2,
        type=positive_float,
        metavar=("WB", "WH"),
        help="Oustaloup band in rad/s (oustaloup-*)",
    )
    g.add_argument(
        "--fit-samples", type=positive_int, metavar="L", help="response samples fitted (irid, srid)"
    )


def discretize_args(model: Any, args: argparse.Namespace) -> Any:
    """``focontrol.discretize(model, args.dt, method=..., <options given>)``."""
    from ..approx import discretize
    from ..lti import FOSS, FOTF

    if isinstance(model, FOSS):
        if (model.ninputs, model.noutputs) != (1, 1):
            raise CLIError("MODEL must be SISO to be discretized")
        model = model.to_fotf()
    if not isinstance(model, FOTF):  # pragma: no cover - load_model gives FOTF or FOSS
        raise CLIError(f"MODEL must be a transfer function, got {type(model).__name__}")
    band = args.band or (None, None)
    return discretize(
        model,
        args.dt,
        method=args.method,
        memory=args.memory,
        N=args.n,
        prewarp=args.prewarp,
        order=args.lubich_order,
        wb=band[0],
        wh=band[1],
        L=args.fit_samples,
    )


def filter_json(filt: Any) -> dict[str, Any]:
    """The coefficients and properties of a ``DiscreteFilter``."""
    return {
        "dt": filt.dt,
        "method": filt.method,
        "fir": bool(filt.is_fir),
        "order": int(filt.order),
        "b": np.asarray(filt.b),
        "a": np.asarray(filt.a),
        "stable": bool(filt.is_stable()),
        "max_pole_modulus": _max_pole(filt),
        "accurate_band": _band(filt),
    }


def _band(filt: Any) -> list[float] | None:
    """[w_lo, w_hi] (rad/s) where the filter is within 10 % of its continuous target."""
    band = filt.accurate_band(0.1)
    return None if band is None else [float(band[0]), float(band[1])]


def _max_pole(filt: Any) -> float:
    p = np.asarray(filt.poles())
    return float(np.max(np.abs(p))) if p.size else 0.0


def _coefs(name: str, c: Any) -> str:
    return f"{name} = [" + ", ".join(f"{v:.17g}" for v in np.asarray(c).ravel()) + "]"


def _run_approx(args: argparse.Namespace) -> int:
    from ..approx import approximate

    model = load_model(args.model)
    wb, wh = args.band
    if not wb < wh:
        raise CLIError(f"--band must be WB < WH, got {wb:g} {wh:g}")
    with Progress(args, total=None, desc="approx", delay=0.5) as bar, bar.busy():
        tf = approximate(model, args.method, wb, wh, args.order, pade_order=args.pade_order)
    num, den = np.asarray(tf.num[0][0]), np.asarray(tf.den[0][0])
    if args.json:
        emit(
            {
                "command": "approx",
                "model": model_json(model),
                "method": args.method,
                "band": [wb, wh],
                "order": args.order,
                "num": num,
                "den": den,
            }
        )
    else:
        print(f"{args.method} approximation on [{wb:g}, {wh:g}] rad/s, N = {args.order}:")
        print(tf)
        print(_coefs("num", num))
        print(_coefs("den", den))
    return 0


def _run_discretize(args: argparse.Namespace) -> int:
    model = load_model(args.model)
    with Progress(args, total=None, desc="discretize", delay=0.5) as bar, bar.busy():
        filt = discretize_args(model, args)
    if args.json:
        emit({"command": "discretize", "model": model_json(model), **filter_json(filt)})
    else:
        print(repr(filt))
        print(_coefs("b", filt.b))
        print(_coefs("a", filt.a))
        print(f"stable: {filt.is_stable()} (largest pole modulus {_max_pole(filt):.10g})")
        band = _band(filt)
        if band is None:
            print("accurate band: none (the error exceeds 10 % at every frequency)")
        else:
            print(f"accurate to 10 % on [{band[0]:.4g}, {band[1]:.4g}] rad/s")
    return 0
