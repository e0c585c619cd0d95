"""``focontrol identify DATA.csv``: FO model identification from measured data (Book Ch. 14).

Calls :func:`focontrol.ident.fit_fotf_time` (columns ``t,u,y``: output-error
fit of a template such as FO-FOPDT) or :func:`focontrol.ident.fit_fotf_frequency`
(columns ``w`` or ``omega`` and ``re,im``, ``mag_db,phase_deg`` or
``mag,phase_deg``, optionally ``weight``: commensurate model in s^q) and
prints the ``IdentResult``: the model, the parameters with standard errors
and confidence intervals, the cost, the condition number, success and
message. Every option maps onto a keyword argument of the function; one not
given keeps the library's default. In a version of focontrol without these
functions the command says so and exits with status 2.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path
from typing import Any

import numpy as np

from ._args import add_command, integer, number, positive_int
from ._io import CLIError, emit, jsonable, model_json
from ._progress import Progress

__all__ = ["add_parser", "read_columns", "run"]

_FUNCTIONS = {"time": "fit_fotf_time", "frequency": "fit_fotf_frequency"}
_RESULT_FIELDS = ("params", "stderr", "ci", "level", "cost", "cond", "nobs", "method")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``identify``."""
    p = add_command(
        subparsers,
        "identify",
        help="fit an FO model to time or frequency data (CSV)",
        description=(
            "Fit a fractional-order model to the columns of DATA.csv (a header row, then "
            "numbers): t,u,y in the time domain (output error on the exact/Lubich "
            "simulation), or w,re,im / w,mag_db,phase_deg [,weight] in the frequency domain "
            "(commensurate model in s^q)."
        ),
        examples="""
            focontrol identify step.csv --structure fofopdt --json
            focontrol identify step.csv --structure foipdt --p0 K=1 L=0.2 alpha=0.9 --initial offset
            focontrol identify bode.csv --q 0.5 --n 0 --m 3 --method sk
            focontrol identify bode.csv --n 1 --m 2 --q-bounds 0.1 1.5    # q estimated
        """,
    )
    p.add_argument("data", metavar="DATA.csv")
    p.add_argument(
        "--domain",
        choices=("auto", "time", "frequency"),
        default="auto",
        help="kind of data (default: from the column names)",
    )
    p.add_argument("--level", type=number, help="confidence level of the intervals (0.95)")
    g = p.add_argument_group("time domain (focontrol.ident.fit_fotf_time)")
    g.add_argument("--structure", help="fofopdt (default), foipdt, fotwopole or randles")
    g.add_argument("--p0", nargs="+", metavar="NAME=VALUE", help="starting values")
    g.add_argument("--bounds", nargs="+", metavar="NAME=LO:HI", help="parameter bounds")
    g.add_argument("--initial", help="zero (default), caputo or offset")
    g.add_argument("--order", type=positive_int, help="order 1..6 of the Lubich simulation (2)")
    g.add_argument("--max-nfev", type=positive_int, help="largest number of simulations (2000)")
    g = p.add_argument_group("frequency domain (focontrol.ident.fit_fotf_frequency)")
    g.add_argument("--q", type=number, help="base order 0 < q <= 2 (default: estimated)")
    g.add_argument("--n", type=integer, help="numerator degree in s^q (required)")
    g.add_argument("--m", type=integer, help="denominator degree in s^q (default n)")
    g.add_argument("--method", help="sk (default), levy or vinagre")
    g.add_argument("--iterations", type=integer, help="largest number of SK iterations (30)")
    g.add_argument(
        "--q-bounds", nargs=2, type=number, metavar=("LO", "HI"), help="search interval of q"
    )
    p.add_argument("--save", metavar="FILE", help="write the fitted model as JSON (to_dict)")
    p.set_defaults(func=run)
    return p


def read_columns(path: str) -> dict[str, Any]:
    """Columns of a CSV file with a header row, as float arrays keyed by lower-case name."""
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(fh) if r]
    except OSError as exc:
        raise CLIError(f"cannot read {path!r}: {exc.strerror or exc}") from exc
    if len(rows) < 2:
        raise CLIError(f"{path!r} needs a header row and at least one data row")
    names = [h.strip().lower() for h in rows[0]]
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float)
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


def _pairs(words: list[str] | None, flag: str, ranged: bool) -> dict[str, Any] | None:
    """``NAME=VALUE`` (or ``NAME=LO:HI``) words as a dict."""
    if words is None:
        return None
    out: dict[str, Any] = {}
    for w in words:
        name, sep, value = w.partition("=")
        try:
            if not sep or not name:
                raise ValueError
            if ranged:
                lo, hi = value.split(":")
                out[name] = (float(lo), float(hi))
            else:
                out[name] = float(value)
        except ValueError:
            form = "NAME=LO:HI" if ranged else "NAME=VALUE"
            raise CLIError(f"{flag}: expected {form}, got {w!r}") from None
    return out


def _given(**kw: Any) -> dict[str, Any]:
    return {k: v for k, v in kw.items() if v is not None}


_OPTIONS = {
    "time": ("structure", "p0", "bounds", "initial", "order", "max_nfev"),
    "frequency": ("q", "n", "m", "method", "iterations", "q_bounds"),
}


def _check_options(domain: str, args: argparse.Namespace) -> None:
    other = "frequency" if domain == "time" else "time"
    for name in _OPTIONS[other]:
        if getattr(args, name) is not None:
            flag = "--" + name.replace("_", "-")
            raise CLIError(f"{flag} is an option of {other}-domain fits; the data are {domain}")


def _fit(fn: Any, domain: str, cols: dict[str, Any], args: argparse.Namespace) -> Any:
    _check_options(domain, args)
    if domain == "time":
        missing = {"t", "u", "y"} - set(cols)
        if missing:
            raise CLIError(f"time data need the columns t,u,y; missing {sorted(missing)}")
        kw = _given(
            structure=args.structure,
            p0=_pairs(args.p0, "--p0", ranged=False),
            bounds=_pairs(args.bounds, "--bounds", ranged=True),
            initial=args.initial,
            order=args.order,
            level=args.level,
            max_nfev=args.max_nfev,
        )
        return fn(cols["t"], cols["u"], cols["y"], **kw)
    if args.n is None:
        raise CLIError("frequency data need --n (numerator degree in s^q)")
    w, H = _frequency_data(cols)
    kw = _given(
        m=args.m,
        method=args.method,
        weights=cols.get("weight"),
        iterations=args.iterations,
        level=args.level,
        q_bounds=tuple(args.q_bounds) if args.q_bounds else None,
    )
    return fn(w, H, q=args.q, n=args.n, **kw)


def _text(res: Any) -> str:
    lines = [f"model     {res.model!r}"]
    stderr, ci = getattr(res, "stderr", {}) or {}, getattr(res, "ci", {}) or {}
    level = getattr(res, "level", None)
    for name, v in (getattr(res, "params", {}) or {}).items():
        line = f"          {name} = {v:.6g}"
        if name in stderr:
            line += f" +- {stderr[name]:.3g}"
        if name in ci and level is not None:
            lo, hi = ci[name]
            line += f"  ({100 * level:g} % interval {lo:.6g} .. {hi:.6g})"
        lines.append(line)
    if len(lines) > 1:
        lines[1] = "params" + lines[1][6:]
    for f in ("cost", "cond", "method", "success", "message"):
        if hasattr(res, f):
            v = getattr(res, f)
            lines.append(f"{f:<9} {v:.6g}" if isinstance(v, float) else f"{f:<9} {v}")
    return "\n".join(lines)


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
            f"{domain}-domain identification is not available in this version of focontrol "
            f"(focontrol.ident.{_FUNCTIONS[domain]} does not exist)"
        )
    with Progress(args, total=None, desc="identify", delay=0.5) as bar, bar.busy():
        res = _fit(fn, domain, cols, args)
    if args.save:
        if not hasattr(res.model, "to_dict"):
            raise CLIError(f"--save: a {type(res.model).__name__} model cannot be stored")
        try:
            Path(args.save).write_text(json.dumps(jsonable(res.model.to_dict()), indent=1))
        except OSError as exc:
            raise CLIError(f"--save: cannot write {args.save!r}: {exc.strerror or exc}") from exc
    if args.json:
        data = {"command": "identify", "domain": domain, "model": model_json(res.model)}
        data.update({f: getattr(res, f) for f in _RESULT_FIELDS if hasattr(res, f)})
        data.update(success=res.success, message=res.message)
        if hasattr(res, "residuals"):
            data["residuals"] = res.residuals
        emit(data)
    else:
        print(_text(res))
    return 0
