"""Poles, stability and margins: the principal-sheet route against the companion route.

Cases (each timed in this process and, for the code before the principal-sheet
route, in a subprocess on ``git archive OLD_REV src``):

* the paper's PID^k loop with k = 0.99 on the torsional plant
  (``closed_loop_model(0.99)``, lambda = s^0.01, lambda-degree 600):
  ``poles()`` and ``stability()``;
* 1/(s^2 + 1.2 s^0.999 + 1): lambda = s^0.001, lambda-degree 2000, ``poles()``;
* the canal FPI loop of Book §16.3 with lambda = 0.05 (``tune_fopi_margins``):
  ``stability_margins``;
* 1/(s^1e5 + 1): ``stability()`` (the old code ran for minutes; it is stopped
  after ``--timeout`` seconds).

The new poles are compared with the old companion poles (largest relative
distance to the nearest one) wherever both finish. Best of ``--repeat`` runs;
one BLAS thread.

Run: ``.venv/bin/python benchmarks/bench_poles.py [--old-rev c7fde77]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from _baselines import best_of

import focontrol as foc
from focontrol.cases.paper_pidk import closed_loop_model
from focontrol.design import tune_fopi_margins

ROOT = Path(__file__).resolve().parents[1]
CANAL = "0.6*exp(-2.6s)/((1+10s)*(1+s))"

# the same code runs here and in the old tree (it only uses the public API)
SNIPPET = r"""
import json, os, sys, time
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np
import focontrol as foc
from focontrol.cases.paper_pidk import closed_loop_model
case, canal, repeat = sys.argv[1], json.loads(sys.argv[2]), int(sys.argv[3])
def run():
    if case == "k099_poles":
        return closed_loop_model(0.99).poles()
    if case == "k099_stability":
        return foc.stability(closed_loop_model(0.99))
    if case == "deg2000_poles":
        return foc.fotf("1/(s^2+1.2s^0.999+1)").poles()
    if case == "canal_margins":
        return foc.stability_margins(foc.FOTF.from_dict(canal))
    if case == "s1e5_stability":
        return foc.stability(foc.fotf("1/(s^100000+1)"))
    raise SystemExit(case)
best = float("inf")
for _ in range(repeat):
    t0 = time.perf_counter(); out = run(); best = min(best, time.perf_counter() - t0)
poles = out if isinstance(out, np.ndarray) else np.zeros(0)
print(json.dumps({"t": best, "re": poles.real.tolist(), "im": poles.imag.tolist()}))
"""

CASES = ["k099_poles", "k099_stability", "deg2000_poles", "canal_margins", "s1e5_stability"]


def old_tree(rev: str, where: Path) -> Path:
    """Extract src/ of ``rev`` into ``where`` (git archive, no worktree)."""
    arch = subprocess.run(
        ["git", "-C", str(ROOT), "archive", rev, "src"], check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(where)], input=arch, check=True)
    return where / "src"


def run_old(src: Path, case: str, canal: dict[str, Any], repeat: int, timeout: float) -> Any:
    env = dict(os.environ, PYTHONPATH=str(src))
    try:
        res = subprocess.run(
            [sys.executable, "-c", SNIPPET, case, json.dumps(canal), str(repeat)],
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
            check=True,
        )
    except subprocess.TimeoutExpired:
        return None
    return json.loads(res.stdout.strip().splitlines()[-1])


def run_new(case: str, canal: dict[str, Any], repeat: int) -> tuple[float, Any]:
    fns = {
        "k099_poles": lambda: closed_loop_model(0.99).poles(),
        "k099_stability": lambda: foc.stability(closed_loop_model(0.99)),
        "deg2000_poles": lambda: foc.fotf("1/(s^2+1.2s^0.999+1)").poles(),
        "canal_margins": lambda: foc.stability_margins(foc.FOTF.from_dict(canal)),
        "s1e5_stability": lambda: foc.stability(foc.fotf("1/(s^100000+1)")),
    }
    return best_of(fns[case], repeat)


def rel_match(a: np.ndarray, b: np.ndarray) -> float:
    if a.size != b.size:
        return float("nan")
    return max((float(np.min(np.abs(b - x)) / abs(x)) for x in a if x != 0), default=0.0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old-rev", default="c7fde77", help="commit before the principal-sheet route")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--timeout", type=float, default=400.0, help="seconds per old case")
    args = ap.parse_args()
    canal = tune_fopi_margins(CANAL, 0.2, 60.0, lam=0.05).controller * foc.fotf(CANAL)
    cd = canal.to_dict()
    print(f"{'case':<16} {'old [s]':>10} {'new [s]':>10} {'ratio':>8}  poles vs old")
    with tempfile.TemporaryDirectory() as tmp:
        src = old_tree(args.old_rev, Path(tmp))
        for case in CASES:
            t_new, out = run_new(case, cd, args.repeat)
            rep = 1 if case in ("deg2000_poles", "s1e5_stability") else args.repeat
            old = run_old(src, case, cd, rep, args.timeout)
            extra = ""
            if isinstance(out, foc.StabilityReport):
                extra = f"method={out.method}, n_unstable={out.n_unstable}"
            if old is None:
                print(
                    f"{case:<16} {'>' + format(args.timeout, '.0f'):>10} {t_new:10.4f} "
                    f"{'>' + format(args.timeout / t_new, '.0f'):>8}  {extra}"
                )
                continue
            if isinstance(out, np.ndarray) and old["re"]:
                ref = np.asarray(old["re"]) + 1j * np.asarray(old["im"])
                extra = f"max rel. diff {rel_match(out, ref):.2e} ({out.size} poles)"
            print(f"{case:<16} {old['t']:10.4f} {t_new:10.4f} {old['t'] / t_new:8.1f}  {extra}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
