"""``focontrol codegen MODEL --dt T --name NAME --out DIR``: C99 code of a filter.

Discretizes MODEL as ``focontrol discretize`` does (same options) and writes
``NAME.h`` and ``NAME.c`` from :func:`focontrol.codegen.to_c` into DIR
(created if needed).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ._args import add_command
from ._io import CLIError, emit, load_model, model_json
from ._progress import Progress
from .approx_cmd import add_discretize_options, discretize_args, filter_json

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``codegen``."""
    p = add_command(
        subparsers,
        "codegen",
        help="C99 header and source of the discretized model",
        description=(
            "Discretize MODEL (options as for 'focontrol discretize') and write a "
            "self-contained C99 implementation NAME.h / NAME.c: NAME_t, NAME_init and "
            "NAME_step, no dynamic allocation."
        ),
        examples="""
            focontrol codegen "s^0.5" --dt 0.001 --method sts --memory 0.05 --name halfdiff --out c/
            focontrol codegen controller.json --dt 0.01 --name fopid --out build --dtype float
        """,
    )
    p.add_argument("model", metavar="MODEL")
    p.add_argument("--name", required=True, help="C identifier used as prefix")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--dtype", default="double", help="double or float (default double)")
    add_discretize_options(p)
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Discretize MODEL and write the C files."""
    from ..codegen import to_c

    model = load_model(args.model)
    with Progress(args, total=None, desc="codegen", delay=0.5) as bar, bar.busy():
        filt = discretize_args(model, args)
        code = to_c(filt, args.name, dtype=args.dtype)
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        header, source = code.write(out)
    except OSError as exc:
        raise CLIError(f"--out: cannot write into {args.out!r}: {exc.strerror or exc}") from exc
    if args.json:
        emit(
            {
                "command": "codegen",
                "model": model_json(model),
                "name": code.name,
                "dtype": code.dtype,
                "header": str(header),
                "source": str(source),
                "filter": filter_json(filt),
            }
        )
    else:
        print(f"wrote {header} and {source} ({filt!r})")
    return 0
