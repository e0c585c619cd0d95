"""Time of ``import focontrol`` (and of ``focontrol --version``) in fresh processes.

Each figure is the best of ``--repeat`` fresh interpreters (the first import
of a process is what a user and the command line pay). With ``--old SRC`` the
same is timed for another checkout's ``src`` (e.g. ``git worktree add
/tmp/focontrol_old <commit>`` and ``--old /tmp/focontrol_old/src``),
alternating with the current code so both see the same load, and the ratio
is printed. The modules a light import must not load are listed too.

Run: ``.venv/bin/python benchmarks/bench_import.py [--old SRC] [--repeat N]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HEAVY = ("control", "matplotlib", "scipy.signal", "scipy.stats")
PROBE = (
    "import time, sys; t = time.perf_counter(); import focontrol; "
    "dt = time.perf_counter() - t; "
    f"print(__import__('json').dumps([dt, [m for m in {HEAVY!r} if m in sys.modules]]))"
)


def _once(src: str | None) -> tuple[float, list[str]]:
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = src
    out = subprocess.run(
        [sys.executable, "-c", PROBE], capture_output=True, text=True, check=True, env=env
    )
    dt, loaded = json.loads(out.stdout)
    return float(dt), list(loaded)


def _cli_version(repeat: int) -> float:
    exe = Path(sys.executable).with_name("focontrol")
    best = float("inf")
    for _ in range(repeat):
        import time

        t = time.perf_counter()
        subprocess.run([str(exe), "--version"], capture_output=True, check=True)
        best = min(best, time.perf_counter() - t)
    return best


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--old", default=None, help="src folder of the code to compare with")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    new, old = float("inf"), float("inf")
    loaded_new: list[str] = []
    loaded_old: list[str] = []
    for _ in range(args.repeat):
        dt, loaded_new = _once(None)
        new = min(new, dt)
        if args.old:
            dt, loaded_old = _once(args.old)
            old = min(old, dt)
    print(f"import focontrol: {new:.3f} s (best of {args.repeat}); loads {loaded_new or 'none'}")
    if args.old:
        print(f"old code:         {old:.3f} s; loads {loaded_old or 'none'}")
        print(f"ratio old/new:    {old / new:.2f}")
    print(f"focontrol --version: {_cli_version(args.repeat):.3f} s (best of {args.repeat})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
