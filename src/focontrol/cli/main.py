"""The ``focontrol`` command.

One sub-command per job over the public API: ``analyze``, ``bode``,
``nyquist``, ``nichols``, ``step``, ``impulse``, ``approx``, ``discretize``,
``codegen``, ``tune``, ``identify``, ``sweep``, ``app`` and ``demo`` (the
paper's PID^k backlash experiment, §5.5). The CLI parses, calls the library
and formats; it holds no numerics, and it may print (library code never
does).

Adding a sub-command: write ``focontrol/cli/<module>.py`` with
``add_parser(subparsers)``, which adds one (or more) parsers with
``subparsers.add_parser`` (or :func:`focontrol.cli._args.add_command`) and
sets ``func`` with ``parser.set_defaults(func=run)``, ``run(args) -> int``
returning the exit status; then list the module in :data:`COMMAND_MODULES`.
A module that does not exist yet is skipped; one that fails to import
(a missing extra) leaves a command that says why. Errors: raise
:class:`focontrol.cli._io.CLIError`, ``ValueError`` or ``TypeError`` for bad
input (one line on stderr, exit status 2; ``--debug`` shows the traceback).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from collections.abc import Sequence
from typing import Any

from ._args import add_common_options
from ._io import CLIError

__all__ = ["COMMAND_MODULES", "build_parser", "main"]

_EPILOG = """\
MODEL is a model string such as "1/(0.8s^2.2+0.5s^0.9+1)" or "exp(-0.5s)/(s^0.5+1)",
the path of a JSON file from FOTF.to_dict() / FOSS.to_dict(), or - for that JSON on stdin.

examples:
  focontrol analyze "1/(0.8s^2.2+0.5s^0.9+1)"
  focontrol bode "1/(s^0.5+1)" --out bode.png
  focontrol tune fmigo "exp(-s)/(s+1)^3" --ms 1.4 --json
  focontrol COMMAND --help      # options and an example for each command
"""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``focontrol`` command.

    Returns
    -------
    argparse.ArgumentParser
        Parser with one sub-command per module of :data:`COMMAND_MODULES`.

    References
    ----------
    The paper §5.5 (``demo``); Book Chapters 2, 12-13 (the other commands).
    """
    parser = argparse.ArgumentParser(
        prog="focontrol",
        description="focontrol: fractional-order systems and control.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_common_options(parser, top=True)
    parser.add_argument(
        "--version", action="version", version=f"focontrol {_version()}",
        help="show the installed focontrol version and exit",
    )  # fmt: skip
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_MODULES:
        _register(sub, name)
    return parser


def _version() -> str:
    """Installed distribution version (the package's ``__version__`` when not installed)."""
    from importlib import metadata

    try:
        return metadata.version("focontrol")
    except metadata.PackageNotFoundError:
        from .. import __version__

        return __version__


#: modules of focontrol.cli whose ``add_parser(subparsers)`` adds the commands
COMMAND_MODULES: tuple[str, ...] = (
    "analyze",
    "plots",
    "approx_cmd",
    "codegen_cmd",
    "tune_cmd",
    "identify_cmd",
    "sweep_cmd",
    "app_cmd",
    "demo_cmd",
)

#: command name of each module whose import can fail on a missing extra
_OPTIONAL_COMMANDS = {"sweep_cmd": "sweep", "app_cmd": "app"}


def _register(sub: Any, module: str) -> None:
    qualified = f"{__package__}.{module}"
    before = set(sub.choices)
    try:
        mod = importlib.import_module(qualified)
    except ImportError as exc:
        if isinstance(exc, ModuleNotFoundError) and exc.name == qualified:
            return  # not written yet
        if module not in _OPTIONAL_COMMANDS:
            raise
        _unavailable(sub, _OPTIONAL_COMMANDS[module], exc)
        return
    mod.add_parser(sub)
    for name in set(sub.choices) - before:
        add_common_options(sub.choices[name])


def _unavailable(sub: Any, name: str, exc: ImportError) -> None:
    why = f"{name} is not available: {exc}"

    def run(args: argparse.Namespace) -> int:
        raise CLIError(why)

    p = sub.add_parser(name, help=f"(unavailable: {exc})", add_help=False)
    p.add_argument("rest", nargs=argparse.REMAINDER)
    add_common_options(p)
    p.set_defaults(func=run)


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip() or type(exc).__name__
    return text.splitlines()[0]


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    print(f"focontrol: warning: {_first_line(Warning(str(message)))}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``focontrol`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 2 on bad input (one line on stderr;
        argparse usage errors exit with 2 as well), 1 on a numerical or
        unexpected failure; 130 when interrupted.

    References
    ----------
    python-control 0.10 conventions for the results printed.
    """
    parser = build_parser()
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    prog = f"focontrol {args.command}"
    func = getattr(args, "func", None)
    if func is None:  # pragma: no cover - every registered parser sets func
        parser.error(f"command {args.command!r} has no handler")
    with warnings.catch_warnings():
        if not args.debug:
            warnings.simplefilter("default")
            warnings.showwarning = _show_warning
        try:
            return int(func(args) or 0)
        except KeyboardInterrupt:
            print(f"{prog}: interrupted", file=sys.stderr)
            return 130
        except BrokenPipeError:  # the reader went away (`focontrol ... | head`): stop quietly
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            return 1
        except Exception as exc:
            if args.debug:
                raise
            return _report(prog, exc)


def _report(prog: str, exc: Exception) -> int:
    from .._errors import NumericalError

    if isinstance(exc, (CLIError, ValueError, TypeError, ImportError, OSError)):
        status, kind = 2, "error"
    elif isinstance(exc, NumericalError):
        status, kind = 1, "numerical failure"
    else:
        status, kind = 1, f"internal error ({type(exc).__name__}; --debug shows the traceback)"
    print(f"{prog}: {kind}: {_first_line(exc)}", file=sys.stderr)
    return status


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
