"""Argument types and the options every ``focontrol`` sub-command shares.

The type functions turn one command-line word into a checked value or raise
``argparse.ArgumentTypeError`` (argparse then prints one usage line and
exits with status 2). :func:`add_command` creates a sub-command parser with
the shared options (``--json``, ``--debug``, ``--progress``) and an example
epilog, so every command looks and behaves the same.
"""

from __future__ import annotations

import argparse
import textwrap
from typing import Any

__all__ = [
    "COMMON_DEFAULTS",
    "add_command",
    "add_common_options",
    "integer",
    "nonneg_float",
    "number",
    "positive_float",
    "positive_int",
]

#: values of the shared options when a command line does not give them
COMMON_DEFAULTS: dict[str, Any] = {"json": False, "debug": False, "progress": None}


def number(text: str) -> float:
    """A real number (``inf`` allowed, ``nan`` not)."""
    try:
        v = float(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from exc
    if v != v:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}")
    return v


def positive_float(text: str) -> float:
    """A number > 0."""
    v = number(text)
    if not v > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return v


def nonneg_float(text: str) -> float:
    """A number >= 0."""
    v = number(text)
    if not v >= 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return v


def integer(text: str) -> int:
    """An integer."""
    try:
        return int(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from exc


def positive_int(text: str) -> int:
    """An integer >= 1."""
    v = integer(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text}")
    return v


def add_common_options(parser: argparse.ArgumentParser, *, top: bool = False) -> None:
    """Add ``--json``, ``--debug`` and ``--progress/--no-progress``.

    On the top-level parser (``top=True``) they carry the defaults of
    :data:`COMMON_DEFAULTS`; on a sub-command they default to
    ``argparse.SUPPRESS`` so that ``focontrol --json analyze G`` and
    ``focontrol analyze G --json`` both work and neither resets the other.
    """
    if "--json" in parser._option_string_actions:
        return
    kw: dict[str, Any] = {} if top else {"default": argparse.SUPPRESS}
    g = parser.add_argument_group("common options")
    g.add_argument("--json", action="store_true", help="print the result as JSON on stdout", **kw)
    g.add_argument("--debug", action="store_true", help="show the full traceback of an error", **kw)
    g.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        help="progress bar on long work (default: only when stderr is a terminal; "
        "needs tqdm, the [progress] extra)",
        **kw,
    )
    if top:
        parser.set_defaults(**COMMON_DEFAULTS)


def add_command(
    subparsers: Any, name: str, *, help: str, description: str, examples: str
) -> argparse.ArgumentParser:
    """Create sub-command ``name`` with the shared options and an example epilog.

    ``description`` is wrapped to 79 columns (paragraphs separated by a
    blank line); ``examples`` is shown verbatim after the option list (one
    command per line, optionally with ``# comments``).
    """
    paragraphs = (textwrap.fill(" ".join(par.split()), 79) for par in description.split("\n\n"))
    p: argparse.ArgumentParser = subparsers.add_parser(
        name,
        help=help,
        description="\n\n".join(paragraphs),
        epilog="examples:\n" + textwrap.indent(textwrap.dedent(examples).strip("\n"), "  "),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_common_options(p)
    return p
