"""Progress bars of the ``focontrol`` command (tqdm, the ``[progress]`` extra).

A bar is drawn on stderr only when ``--progress`` is given or, by default,
when stderr is a terminal; ``--no-progress`` turns it off. tqdm is imported
only when a bar is wanted; without it there is no bar (and a one-line note
when the bar was asked for explicitly). Sub-commands written elsewhere
(``sweep``) call :func:`progress_enabled` to honour the same options.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import threading
from collections.abc import Iterator
from types import TracebackType
from typing import Any

__all__ = ["Progress", "progress_enabled"]


def progress_enabled(args: argparse.Namespace) -> bool:
    """True if a bar is wanted: ``--progress``, or a terminal on stderr by default."""
    flag = getattr(args, "progress", None)
    if flag is None:
        return sys.stderr.isatty()
    return bool(flag)


class Progress:
    """A tqdm bar on stderr, or nothing, used as a context manager.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed command line (its ``progress`` option decides).
    total : int or None
        Number of steps (None: a counter without a bar).
    desc : str
        Label in front of the bar.
    unit : str
        Name of one step.
    delay : float
        Seconds before the bar appears (short work then shows nothing);
        0 when ``--progress`` is given explicitly.
    counter : bool
        With ``total=None``: count the steps (``update``) instead of showing
        the elapsed time only.
    """

    def __init__(
        self,
        args: argparse.Namespace,
        *,
        total: int | None,
        desc: str,
        unit: str = "it",
        delay: float = 0.0,
        counter: bool = False,
    ) -> None:
        self._bar: Any = None
        if not progress_enabled(args):
            return
        try:
            from tqdm import tqdm
        except ImportError:
            if getattr(args, "progress", None):
                print(
                    "focontrol: note: no progress bar: tqdm is not installed "
                    "(pip install 'focontrol[progress]')",
                    file=sys.stderr,
                )
            return
        explicit = bool(getattr(args, "progress", None))
        self._delay = 0.0 if explicit else delay
        fmt = "{desc}: {elapsed} elapsed{postfix}" if total is None and not counter else None
        self._bar = tqdm(
            total=total,
            desc=desc,
            unit=unit,
            file=sys.stderr,
            delay=self._delay,
            leave=False,
            dynamic_ncols=True,
            bar_format=fmt,
        )

    @contextlib.contextmanager
    def busy(self, interval: float = 0.25) -> Iterator[None]:
        """Redraw the bar (elapsed time) from a thread while one long call runs."""
        if self._bar is None:
            yield
            return
        stop = threading.Event()
        bar = self._bar

        def tick() -> None:
            if stop.wait(self._delay):
                return
            while True:
                bar.refresh()
                if stop.wait(interval):
                    return

        thread = threading.Thread(target=tick, daemon=True)
        thread.start()
        try:
            yield
        finally:
            stop.set()
            thread.join()

    def update(self, n: int = 1) -> None:
        """Advance the bar by ``n`` steps."""
        if self._bar is not None:
            self._bar.update(n)

    def stage(self, label: str) -> None:
        """Show ``label`` as the current piece of work (after the bar)."""
        if self._bar is not None:
            self._bar.set_postfix_str(label, refresh=False)

    def close(self) -> None:
        """Remove the bar."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
