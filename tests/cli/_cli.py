"""Run the installed ``focontrol`` entry point in subprocesses, many at once.

Each process pays the interpreter and import start-up (~1-2 s), so the
command tests declare all their command lines up front and
:func:`run_batch` runs them concurrently; a job may run on a pseudo-terminal
(stderr is a TTY) to test the progress bar.
"""

from __future__ import annotations

import fcntl
import os
import pty
import struct
import subprocess
import sys
import termios
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path


def entry() -> list[str]:
    """The venv's ``focontrol`` script, or ``python -m focontrol.cli.main``."""
    script = Path(sys.executable).parent / "focontrol"
    if script.is_file():
        return [str(script)]
    return [sys.executable, "-m", "focontrol.cli.main"]  # pragma: no cover


@dataclass(frozen=True)
class Job:
    args: tuple[str, ...]
    tty: bool = False
    stdin: str | None = None


@dataclass(frozen=True)
class Done:
    returncode: int
    stdout: str
    stderr: str


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    env.pop("COLUMNS", None)
    return env


def _run_pipe(job: Job, cwd: Path) -> Done:
    p = subprocess.run(
        [*entry(), *job.args],
        input=job.stdin,
        capture_output=True,
        text=True,
        cwd=cwd,
        env=_env(),
        timeout=300,
    )
    return Done(p.returncode, p.stdout, p.stderr)


def _run_tty(job: Job, cwd: Path) -> Done:
    """stdout to a pipe, stderr to a pseudo-terminal (read until the child closes it)."""
    master, slave = pty.openpty()
    # a terminal of 100 x 24 characters (a fresh pty reports 0 x 0)
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    chunks: list[bytes] = []

    def read() -> None:
        while True:
            try:
                data = os.read(master, 4096)
            except OSError:  # EIO once the child side is closed
                return
            if not data:
                return
            chunks.append(data)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    with subprocess.Popen(
        [*entry(), *job.args],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=slave,
        cwd=cwd,
        env=_env(),
    ) as p:
        os.close(slave)
        out, _ = p.communicate(timeout=300)
    reader.join(timeout=10)
    os.close(master)
    return Done(p.returncode, out.decode(), b"".join(chunks).decode(errors="replace"))


def run_batch(jobs: dict[str, Job], cwd: Path, workers: int = 4) -> dict[str, Done]:
    """Run every job (concurrently) in ``cwd``; results keyed like ``jobs``."""

    def one(job: Job) -> Done:
        return _run_tty(job, cwd) if job.tty else _run_pipe(job, cwd)

    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {k: pool.submit(one, j) for k, j in jobs.items()}
        return {k: f.result() for k, f in futures.items()}
