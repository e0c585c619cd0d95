"""``focontrol sweep STUDY``: the ready parameter studies of :mod:`focontrol.sweep`.

``paper`` (the paper's PID^k experiment over k, L/T and the plant's
non-idealities, with the residual-RMS heat map against k = 1), ``fmigo``
(F-MIGO over the Chapter 5 FOPDT batch and the refit of rule (5.27)) and
``robustness`` (Monte-Carlo robustness of a FOPID design). Each runs
serially, on a local Dask cluster (``--scheduler local``) or on a cluster
address, optionally into a resumable Parquet store (``--store``). The
command parses, calls the study and formats; the numbers come from the
library.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from ._args import add_command, add_common_options, nonneg_float, positive_float, positive_int
from ._io import CLIError, emit

__all__ = ["add_parser", "run"]

_EXAMPLES = """
    focontrol sweep paper --orders 0.2 0.6 --memory 5 100 --damping 0.25 0.5 --figure heat.png
    focontrol sweep paper --scheduler local --store paper.parquet --csv paper.csv
    focontrol sweep fmigo --lam 1.0 --tau 0.1 0.3 0.5 0.7 0.9
    focontrol sweep robustness --n 200 --scheduler local --figure robust.png
"""


def _range(text: str) -> tuple[float, float]:
    parts = text.split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected LOW:HIGH, got {text!r}") from exc
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise argparse.ArgumentTypeError(f"expected finite LOW < HIGH, got {text!r}")
    return lo, hi


def _sweep_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("sweep options")
    g.add_argument(
        "--scheduler", default=None, metavar="WHERE",
        help="'local' (a Dask LocalCluster, one worker per CPU) or a cluster address "
        "tcp://host:8786 (default: in this process)",
    )  # fmt: skip
    g.add_argument("--store", default=None, metavar="DIR",
                   help="Parquet dataset receiving finished rows (resumable)")  # fmt: skip
    g.add_argument("--no-resume", dest="resume", action="store_false",
                   help="recompute every point (empties --store first)")  # fmt: skip
    g.add_argument("--seed", type=int, default=0, help="sweep seed (default 0)")
    g.add_argument("--csv", default=None, metavar="FILE", help="write the full table as CSV")
    g.add_argument("--figure", default=None, metavar="PNG", help="write the study's figure")
    add_common_options(p)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``sweep`` with the sub-commands ``paper``, ``fmigo``, ``robustness``."""
    p = add_command(
        subparsers,
        "sweep",
        help="parameter sweeps and Monte-Carlo studies (serial or on Dask)",
        description=(
            "Run a ready study over a grid of parameters, serially, on a local Dask "
            "cluster or on a Dask cluster, optionally into a resumable Parquet store. "
            "Needs the [dist] extra (dask[distributed], pandas, pyarrow)."
        ),
        examples=_EXAMPLES,
    )
    studies = p.add_subparsers(dest="study", required=True, metavar="STUDY")

    paper = studies.add_parser(
        "paper", help="the paper's PID^k experiment: residual vibration vs PID (k = 1)",
        description="The paper's PID^k backlash experiment over k x L/T x mesh damping x "
        "backlash x computation delay x encoder; prints the median residual-RMS ratio to the "
        "integer PID (k = 1) and draws it as a heat map with --figure.",
    )  # fmt: skip
    paper.add_argument("--orders", type=float, nargs="+", default=None, metavar="K",
                       help="orders k in [0, 1] (default 0.2 0.4 0.6 0.8)")  # fmt: skip
    paper.add_argument("--memory", type=int, nargs="+", default=None, metavar="L/T",
                       help="STS memory in samples (default 5 100)")  # fmt: skip
    paper.add_argument("--damping", type=float, nargs="+", default=None, metavar="C_G",
                       help="gear-mesh damping in N m s/rad (default 0.5)")  # fmt: skip
    paper.add_argument("--backlash", type=float, nargs="+", default=None, metavar="DEG",
                       help="backlash half-width in degrees (default 0.5)")  # fmt: skip
    paper.add_argument("--delay", type=int, nargs="+", default=None, metavar="N",
                       help="computation delay in samples (default 0)")  # fmt: skip
    paper.add_argument("--encoder", type=int, nargs="+", default=None, metavar="PPR",
                       help="encoder pulses/rev, 0 = ideal sensor (default 8000)")  # fmt: skip
    paper.add_argument("--duration", type=positive_float, default=1.0,
                       help="simulated time per run in s (default 1)")  # fmt: skip
    paper.add_argument("--dt", type=positive_float, default=1e-3,
                       help="sampling time in s (default 0.001)")  # fmt: skip
    paper.add_argument("--load-torque", type=float, default=0.0,
                       help="load torque step at duration/2 in N m (default 0)")  # fmt: skip
    paper.add_argument("--rows", default="k", help="heat-map rows (default k)")
    paper.add_argument("--columns", default="memory", help="heat-map columns (default memory)")
    _sweep_options(paper)

    fmigo = studies.add_parser(
        "fmigo", help="F-MIGO over a FOPDT batch and the refit of rule (5.27)",
        description="Tune every FOPDT plant e^(-Ls)/(Ts+1) of the batch (Book §5.3.2) with "
        "F-MIGO and refit the constants of the rule (5.27); prints them next to the book's.",
    )  # fmt: skip
    fmigo.add_argument("--tau", type=float, nargs="+", default=None, metavar="TAU",
                       help="relative dead times L/(L+T) (default the book's 13)")  # fmt: skip
    fmigo.add_argument("--L", dest="dead", type=float, nargs="+", default=None, metavar="L",
                       help="dead times in s (default 20 10 1)")  # fmt: skip
    fmigo.add_argument("--ms", type=positive_float, default=1.4, help="Ms bound (default 1.4)")
    fmigo.add_argument("--lam", type=positive_float, default=None,
                       help="fixed order (default: scan 0.1..1.9, best ISE)")  # fmt: skip
    fmigo.add_argument("--normalize", choices=("T", "T^lam"), default="T",
                       help="fit Ti/T as printed (default) or the scale-free Ti/T^lam")  # fmt: skip
    _sweep_options(fmigo)

    rob = studies.add_parser(
        "robustness", help="Monte-Carlo robustness of a FOPID over an uncertain FOPDT plant",
        description="Random plants K e^(-Ls)/(Ts+1) under a fixed FOPID (default the book's "
        "(7.7)); prints the distribution of overshoot, settling time, phase and gain margin.",
    )  # fmt: skip
    rob.add_argument("--n", type=positive_int, default=200, help="number of plants (default 200)")
    rob.add_argument("--design", choices=("monte-carlo", "lhs"), default="monte-carlo",
                     help="random design (default monte-carlo)")  # fmt: skip
    rob.add_argument("--K", dest="K", type=_range, default=(2.75, 3.75), metavar="LO:HI",
                     help="plant gain range (default 2.75:3.75)")  # fmt: skip
    rob.add_argument("--T", dest="T", type=_range, default=(346.664, 519.996), metavar="LO:HI",
                     help="time constant range in s (default 433.33 +-20 %%)")  # fmt: skip
    rob.add_argument("--L", dest="L", type=_range, default=(45.0, 55.0), metavar="LO:HI",
                     help="dead time range in s (default 45:55)")  # fmt: skip
    rob.add_argument("--controller", type=nonneg_float, nargs=5, default=None,
                     metavar=("KP", "KI", "KD", "LAM", "MU"),
                     help="FOPID Kp Ki Kd lam mu (default the book's (7.7))")  # fmt: skip
    _sweep_options(rob)
    p.set_defaults(func=run)
    return p


def _grid(pairs: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in pairs.items() if v is not None}


def _common(args: argparse.Namespace) -> dict[str, Any]:
    from ._progress import progress_enabled

    return {
        "scheduler": args.scheduler,
        "store": args.store,
        "resume": args.resume,
        "seed": args.seed,
        "progress": progress_enabled(args),
    }


def _figure(path: str | None, draw: Any) -> None:
    if path is None:
        return
    import matplotlib

    matplotlib.use("Agg")
    fig, _ = draw()
    try:
        fig.savefig(path, dpi=120, bbox_inches="tight")
    except OSError as exc:
        raise CLIError(f"cannot write {path!r}: {exc.strerror or exc}") from exc


def _table_out(df: Any, path: str | None) -> None:
    if path is None:
        return
    try:
        df.to_csv(path, index=False)
    except OSError as exc:
        raise CLIError(f"cannot write {path!r}: {exc.strerror or exc}") from exc


def _counts(df: Any) -> dict[str, int]:
    return {"points": len(df), "errors": int(df["error"].notna().sum())}


def run(args: argparse.Namespace) -> int:
    """Run the chosen study and print its summary; 0 on success."""
    try:
        import focontrol.sweep as fs
    except ImportError as exc:  # pragma: no cover - the [dist] extra
        raise CLIError(f"focontrol sweep needs the [dist] extra: {exc}") from exc
    if args.study == "paper":
        return _paper(fs, args)
    if args.study == "fmigo":
        return _fmigo(fs, args)
    return _robustness(fs, args)


def _paper(fs: Any, args: argparse.Namespace) -> int:
    grid = _grid({"k": args.orders, "memory": args.memory, "damping": args.damping,
                  "backlash": args.backlash, "delay": args.delay,
                  "encoder": args.encoder})  # fmt: skip
    df = fs.paper_pidk_study(grid, duration=args.duration, dt=args.dt,
                             load_torque=args.load_torque, **_common(args))  # fmt: skip
    tab = fs.pidk_ratio_table(df, index=args.rows, columns=args.columns)
    _table_out(df, args.csv)
    from ..plot.sweep_figures import pidk_heatmap

    _figure(args.figure, lambda: pidk_heatmap(df, index=args.rows, columns=args.columns))
    if args.json:
        emit({**_counts(df), "rows": args.rows, "columns": args.columns,
              "index": [float(v) for v in tab.index],
              "column_values": [float(v) for v in tab.columns],
              "median_rms_ratio": [[None if v != v else float(v) for v in r]
                                   for r in tab.to_numpy()]})  # fmt: skip
        return 0
    print(f"residual RMS of PID^k / PID (k = 1), median over the other axes "
          f"({len(df)} runs, {_counts(df)['errors']} diverged or failed):")  # fmt: skip
    print(tab.to_string(float_format=lambda v: f"{v:.4g}"))
    return 0


def _fmigo(fs: Any, args: argparse.Namespace) -> int:
    grid = _grid({"tau": args.tau, "L": args.dead})
    df = fs.fmigo_rule_study(grid, ms=args.ms, lam=args.lam, **_common(args))
    _table_out(df, args.csv)
    fit = fs.fit_fmigo_rule(df, normalize=args.normalize)
    if args.json:
        emit({**_counts(df), "constants": fit.constants, "printed": fit.printed,
              "relative_change": fit.relative_change, "kp_rms": fit.kp_rms,
              "ti_rms": fit.ti_rms, "printed_kp_rms": fit.printed_kp_rms,
              "printed_ti_rms": fit.printed_ti_rms, "n": fit.n,
              "normalize": fit.normalize})  # fmt: skip
        return 0
    print(f"rule (5.27) refitted to {fit.n} F-MIGO designs (Ms = {args.ms:g}):")
    print(f"  K Kp = a/(tau + b),  Ti/{args.normalize} = c/(tau^2 + d tau + e)")
    print(f"  {'':>3} {'printed':>12} {'refit':>12} {'change':>9}")
    for k, v in fit.printed.items():
        print(f"  {k:>3} {v:12.6g} {fit.constants[k]:12.6g} {fit.relative_change[k]:+9.1%}")
    print(f"  relative RMS misfit: Kp {fit.kp_rms:.3g} (printed {fit.printed_kp_rms:.3g}), "
          f"Ti {fit.ti_rms:.3g} (printed {fit.printed_ti_rms:.3g})")  # fmt: skip
    return 0


def _robustness(fs: Any, args: argparse.Namespace) -> int:
    make = fs.monte_carlo if args.design == "monte-carlo" else fs.latin_hypercube
    design = make({"K": args.K, "T": args.T, "L": args.L}, args.n, seed=args.seed)
    controller = None
    if args.controller is not None:
        controller = dict(zip(("Kp", "Ki", "Kd", "lam", "mu"), args.controller, strict=True))
    df = fs.fopid_robustness_study(design, controller=controller, **_common(args))
    _table_out(df, args.csv)
    summary = fs.robustness_summary(df)
    from ..plot.sweep_figures import robustness_histograms

    _figure(args.figure, lambda: robustness_histograms(df))
    share = summary.attrs["stable_fraction"]
    if args.json:
        emit({**_counts(df), "stable_fraction": share,
              "summary": {r: {c: float(summary.loc[r, c]) for c in summary.columns}
                          for r in summary.index}})  # fmt: skip
        return 0
    print(f"{len(df)} plants, {share:.1%} stable closed loops:")
    print(summary.to_string(float_format=lambda v: f"{v:.4g}"))
    return 0
