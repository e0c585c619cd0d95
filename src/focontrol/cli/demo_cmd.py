"""``focontrol demo``: the paper's PID^k backlash experiment (the paper §5.5).

The options and their checks; the experiment and its report are in
:mod:`focontrol.cli.demo`.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from pathlib import Path
from typing import Any

from ._args import add_command, integer, nonneg_float, number, positive_float
from ._io import CLIError, emit

__all__ = ["add_parser", "run"]


def _order(text: str) -> float:
    v = number(text)
    if not 0.0 < v <= 1.0:
        raise argparse.ArgumentTypeError(f"orders must be in (0, 1], got {text}")
    return v


def _memory(text: str) -> int:
    try:
        v = int(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected an integer L/T, got {text!r}") from exc
    if v < 1:
        raise argparse.ArgumentTypeError(f"memory L/T must be >= 1 sample, got {text}")
    return v


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``demo``."""
    demo = add_command(
        subparsers,
        "demo",
        help="run the paper's PID^k backlash experiment and write a report",
        description=(
            "Simulate the set-point-I PID^k speed control of the paper's three-inertia "
            "torsional plant with gear backlash (T = 1 ms, STS realization of D^k with "
            "memory L/T), print the metrics table and write figures and "
            "paper_pidk_backlash.md to the output folder."
        ),
        examples="""
            focontrol demo --out out
            focontrol demo --orders 0.6 --memory 5 --no-sensitivity --no-figures --out /tmp/d
        """,
    )
    demo.add_argument(
        "--orders",
        type=_order,
        nargs="+",
        default=[0.2, 0.4, 0.6, 0.8],
        metavar="K",
        help="fractional D orders k in (0, 1] (default: 0.2 0.4 0.6 0.8)",
    )
    demo.add_argument(
        "--memory",
        type=_memory,
        nargs="+",
        default=[5, 100],
        metavar="L/T",
        help="STS memory lengths in samples (default: 5 100)",
    )
    demo.add_argument(
        "--dt", type=positive_float, default=1e-3, help="sampling time T in s (default 0.001)"
    )
    demo.add_argument(
        "--damping",
        type=nonneg_float,
        default=None,
        help="gear-mesh damping c_g in N m s/rad (default 0.5; 0 = the paper's undamped mesh)",
    )
    demo.add_argument(
        "--load-torque", type=number, default=0.0, help="load torque step in N m (default 0)"
    )
    demo.add_argument(
        "--load-time", type=nonneg_float, default=0.5, help="time of the load step in s"
    )
    demo.add_argument(
        "--duration", type=positive_float, default=1.0, help="simulated time per run in s"
    )
    demo.add_argument(
        "--omega-ref", type=number, default=10.0, help="speed step in rad/s (default 10)"
    )
    demo.add_argument(
        "--encoder-ppr",
        type=integer,
        default=8000,
        help="encoder pulses/rev of the speed sensor; 0 = ideal sensor (default 8000)",
    )
    demo.add_argument(
        "--delay", type=integer, default=0, help="computation delay in samples (default 0)"
    )
    demo.add_argument(
        "--no-sensitivity",
        action="store_true",
        help="skip the sensitivity scenarios (paper model, load, delay, ideal sensor)",
    )
    demo.add_argument("--no-figures", action="store_true", help="do not draw figures (report only)")
    demo.add_argument("--out", default="out", help="output folder (default: out)", metavar="DIR")
    demo.set_defaults(func=run)
    return demo


def run(args: argparse.Namespace) -> int:
    """Check the option combinations and run the demo."""
    from .demo import run_demo

    if args.delay < 0:
        raise CLIError(f"--delay must be >= 0 samples, got {args.delay}")
    if args.encoder_ppr < 0:
        raise CLIError(f"--encoder-ppr must be >= 0, got {args.encoder_ppr}")
    if args.duration < 20 * args.dt:
        raise CLIError(f"--duration must be >= 20 dt, got {args.duration}")
    if not args.json:
        return run_demo(args)
    with contextlib.redirect_stdout(sys.stderr):  # the report text; JSON alone on stdout
        status = run_demo(args)
    metrics = json.loads((Path(args.out) / "paper_pidk_metrics.json").read_text("utf-8"))
    emit({"command": "demo", "out": str(args.out), "metrics": metrics})
    return status
