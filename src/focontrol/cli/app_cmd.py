"""``focontrol app``: start the browser FOPID designer (extra ``[app]``).

The designer lives in :mod:`focontrol.app`; this command only parses the
options and calls ``focontrol.app.serve(port=..., address=..., show=...)``,
which serves the page on localhost and returns when the server stops
(returning an exit status or None). Until that package exists the command
says so and exits with status 2; a missing Panel/Bokeh install is reported
the same way, naming the extra.
"""

from __future__ import annotations

import argparse
import importlib
from typing import Any

from ._args import add_command, positive_int
from ._io import CLIError

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``app``."""
    p = add_command(
        subparsers,
        "app",
        help="start the interactive FOPID designer in the browser",
        description=(
            "Serve the FOPID designer on localhost (needs the [app] extra: "
            "pip install 'focontrol[app]') and open it in the browser."
        ),
        examples="""
            focontrol app
            focontrol app --port 5007 --no-browser
        """,
    )
    p.add_argument("--port", type=positive_int, default=5006, help="port (default 5006)")
    p.add_argument("--address", default="localhost", help="address (default localhost)")
    p.add_argument("--no-browser", action="store_true", help="do not open a browser window")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Start the designer; return its exit status."""
    try:
        app = importlib.import_module("focontrol.app")
    except ModuleNotFoundError as exc:
        if exc.name == "focontrol.app":
            raise CLIError(
                "the browser designer is not available in this version of focontrol"
            ) from exc
        raise ImportError(
            f"focontrol app needs the [app] extra (pip install 'focontrol[app]'): {exc}"
        ) from exc
    serve = getattr(app, "serve", None)
    if serve is None:
        raise CLIError("the browser designer is not available in this version of focontrol")
    status = serve(port=args.port, address=args.address, show=not args.no_browser)
    return int(status or 0)
