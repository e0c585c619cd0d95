"""``focontrol identify DATA.csv``: FO model identification from measured data.

Calls :func:`focontrol.ident.fit_fotf_time` (columns ``t,u,y``) or
:func:`focontrol.ident.fit_fotf_frequency` (columns ``w`` or ``omega`` and
``re,im``, ``mag_db,phase_deg`` or ``mag,phase_deg``) and prints the
``IdentResult``. While a version of focontrol has no such function the
command says so and exits with status 2.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path
from typing import Any

import numpy as np

from ._args import add_command, number, positive_int
from ._io import CLIError, emit, format_mapping, jsonable, model_json
from ._progress import Progress

__all__ = ["add_parser", "read_columns", "run"]

_FUNCTIONS = {"time": "fit_fotf_time", "frequency": "fit_fotf_frequency"}
_RESULT_FIELDS = (
    "params",
    "ci",
    "level",
    "stderr",
    "cost",
    "cond",
    "success",
    "message",
    "residuals",
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``identify``."""
    p = add_command(
        subparsers,
        "identify",
        help="fit an FO model to time or frequency data (CSV)",
        description=(
            "Fit a fractional-order transfer function to the columns of DATA.csv: "
            "t,u,y (time domain) or w,re,im / w,mag_db,phase_deg (frequency domain)."
        ),
        examples="""
            focontrol identify step.csv --domain time --structure "K/(T s^a + 1)"
            focontrol identify bode.csv --domain frequency --q 0.5 --n 4 --m 1 --json
        """,
    )
    p.add_argument("data", metavar="DATA.csv")
    p.add_argument(
        "--domain",
        choices=("auto", "time", "frequency"),
        default="auto",
        help="kind of data (default: from the column names)",
    )
    g = p.add_argument_group("time domain (fit_fotf_time)")
    g.add_argument("--structure", help="model structure to fit")
    g = p.add_argument_group("frequency domain (fit_fotf_frequency)")
    g.add_argument("--q", type=number, help="base order (commensurate)")
    g.add_argument("--n", type=positive_int, help="denominator degree in s^q")
    g.add_argument("--m", type=positive_int, help="numerator degree in s^q")
    g.add_argument("--method", help="fitting method")
    p.add_argument("--save", metavar="FILE", help="write the fitted model as JSON (to_dict)")
    p.set_defaults(func=run)
    return p


def read_columns(path: str) -> dict[str, Any]:
    """Columns of a CSV file with a header row, as float arrays keyed by lower-case name."""
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise CLIError(f"cannot read {path!r}: {exc.strerror or exc}") from exc
    if len(rows) < 2:
        raise CLIError(f"{path!r} needs a header row and at least one data row")
    names = [h.strip().lower() for h in rows[0]]
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=float)
    except ValueError as exc:
        raise CLIError(f"{path!r}: {exc}") from exc
    if data.ndim != 2 or data.shape[1] != len(names):
        raise CLIError(f"{path!r}: every row must have {len(names)} values (the header's)")
    return {n: data[:, i] for i, n in enumerate(names)}


def _domain(cols: dict[str, Any], asked: str) -> str:
    if asked != "auto":
        return asked
    if {"t", "u", "y"} <= set(cols):
        return "time"
    if "w" in cols or "omega" in cols:
        return "frequency"
    raise CLIError(
        f"cannot tell the kind of data from the columns {sorted(cols)}: give t,u,y or "
        "w,re,im (or --domain)"
    )


def _frequency_data(cols: dict[str, Any]) -> tuple[Any, Any]:
    w = cols.get("w", cols.get("omega"))
    if w is None:
        raise CLIError("frequency data need a column w (or omega) in rad/s")
    if {"re", "im"} <= set(cols):
        return w, cols["re"] + 1j * cols["im"]
    if "phase_deg" in cols and ("mag_db" in cols or "mag" in cols):
        mag = cols["mag"] if "mag" in cols else 10.0 ** (cols["mag_db"] / 20.0)
        return w, mag * np.exp(1j * np.radians(cols["phase_deg"]))
    raise CLIError("frequency data need columns re,im or mag_db,phase_deg (or mag,phase_deg)")


def run(args: argparse.Namespace) -> int:
    """Fit the model and print the IdentResult."""
    from .. import ident

    if not any(hasattr(ident, f) for f in _FUNCTIONS.values()):
        raise CLIError(
            "identification is not available in this version of focontrol "
            "(focontrol.ident has no fit_fotf_time or fit_fotf_frequency yet)"
        )
    if not Path(args.data).is_file():
        raise CLIError(f"DATA.csv: no such file {args.data!r}")
    cols = read_columns(args.data)
    domain = _domain(cols, args.domain)
    fn = getattr(ident, _FUNCTIONS[domain], None)
    if fn is None:
        raise CLIError(
            "identification is not available in this version of focontrol "
            f"(focontrol.ident.{_FUNCTIONS[domain]} does not exist yet)"
        )
    if domain == "time":
        missing = {"t", "u", "y"} - set(cols)
        if missing:
            raise CLIError(f"time data need the columns t,u,y; missing {sorted(missing)}")
        kw = {} if args.structure is None else {"structure": args.structure}
        with Progress(args, total=None, desc="identify", delay=0.5) as bar, bar.busy():
            res = fn(cols["t"], cols["u"], cols["y"], **kw)
    else:
        w, H = _frequency_data(cols)
        opts = {"q": args.q, "n": args.n, "m": args.m, "method": args.method}
        kw = {k: v for k, v in opts.items() if v is not None}
        with Progress(args, total=None, desc="identify", delay=0.5) as bar, bar.busy():
            res = fn(w, H, **kw)
    if args.save:
        try:
            Path(args.save).write_text(json.dumps(jsonable(res.model.to_dict()), indent=1))
        except OSError as exc:
            raise CLIError(f"--save: cannot write {args.save!r}: {exc.strerror or exc}") from exc
    if args.json:
        data = {"command": "identify", "domain": domain, "model": model_json(res.model)}
        data.update({f: getattr(res, f) for f in _RESULT_FIELDS if hasattr(res, f)})
        emit(data)
    else:
        print(f"model     {res.model!r}")
        for f in ("params", "stderr"):
            v = getattr(res, f, None)
            if isinstance(v, dict):
                print(f"{f:<9} {format_mapping(v)}")
        for f in ("cost", "success", "message"):
            if hasattr(res, f):
                print(f"{f:<9} {getattr(res, f)}")
    return 0
