"""Speed and accuracy of focontrol.mittag_leffler against pymittagleffler.

Times both on 10^5 points of the negative real axis, z = -linspace(0, 60, 10^5),
for a few (alpha, beta) pairs (best of several repeats), and measures both
maximum errors against mpmath (40 digits, series with raised precision or a
Hankel-contour quadrature) on a subsample of the points.

Part 2 (``--near-cut``): time per scalar call of the three-parameter function
with gamma > 1 on and next to the cut rays arg z = +-alpha pi (issue 10 item 7),
best of 3, and with ``--old SRC`` (a checkout's ``src``, e.g. from ``git worktree
add``) the same calls of that code in a subprocess, alternating.

Run: ``python benchmarks/bench_mittag_leffler.py [--quick] [--near-cut [--old SRC]]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from collections.abc import Callable

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from focontrol import mittag_leffler


def _best_time(fun: Callable[[], object], repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fun()
        best = min(best, time.perf_counter() - t0)
    return float(best)


def _reference(zs: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    from tests.special.test_ml_reference import ml_ref

    return np.array([ml_ref(float(z), alpha, beta).real for z in zs])


def _error(v: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """Max relative error where |E| >= 1e-2 and max absolute error where |E| < 1e-2."""
    err = np.abs(v - ref)
    big = np.abs(ref) >= 1e-2
    rel = float(np.max(err[big] / np.abs(ref[big]))) if big.any() else 0.0
    ab = float(np.max(err[~big])) if (~big).any() else 0.0
    return rel, ab


_NEAR_CUT = (
    "E^3_{0.75,0.5}(15 e^{i(0.75 pi - 0.02)})", "15*cmath.exp(1j*(0.75*math.pi-0.02))",
    0.75, 0.5, 3.0,
), (
    "E^3_{0.75,0.5}(15 e^{i 0.75 pi}) (on the ray)", "15*cmath.exp(1j*0.75*math.pi)",
    0.75, 0.5, 3.0,
), (
    "E^3_{1,0.5}(15 e^{i(pi + 0.01)})", "15*cmath.exp(1j*(math.pi+0.01))", 1.0, 0.5, 3.0,
), (
    "E^3_{0.75,0.5}(3 + 4i) (generic)", "3+4j", 0.75, 0.5, 3.0,
)

_PROBE = """
import cmath, math, time, json, sys
from focontrol import mittag_leffler
out = []
for z, a, b, g in json.loads(sys.argv[1]):
    z = eval(z)
    mittag_leffler(z, a, b, g)
    best = 1e9
    for _ in range(3):
        t = time.perf_counter()
        mittag_leffler(z, a, b, g)
        best = min(best, time.perf_counter() - t)
    out.append(best)
print(json.dumps(out))
"""


def near_cut(old: str | None) -> None:
    """Per-call time of E^gamma_{alpha,beta} next to the cut rays (part 2)."""
    import json
    import subprocess

    pts = json.dumps([[z, a, b, g] for _, z, a, b, g in _NEAR_CUT])

    def run(src: str | None) -> list[float]:
        env = dict(os.environ)
        env["PYTHONPATH"] = src or os.path.join(os.path.dirname(__file__), "..", "src")
        res = subprocess.run(
            [sys.executable, "-c", _PROBE, pts], capture_output=True, text=True, check=True, env=env
        )
        return [float(x) for x in json.loads(res.stdout)]

    new = run(None)
    prev = run(old) if old else None
    print("\nscalar calls next to the cut rays (best of 3)")
    for i, (name, *_rest) in enumerate(_NEAR_CUT):
        line = f"{name:48s} {1e3 * new[i]:7.2f} ms"
        if prev is not None:
            line += f"   old {1e3 * prev[i]:7.2f} ms   ratio {prev[i] / new[i]:5.2f}"
        print(line)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repeats and mpmath points")
    parser.add_argument("--n", type=int, default=100_000, help="number of points")
    parser.add_argument("--near-cut", action="store_true", help="only part 2 (cut rays)")
    parser.add_argument("--old", default=None, help="src of older code for part 2")
    args = parser.parse_args()
    if args.near_cut:
        near_cut(args.old)
        return
    repeat = 3 if args.quick else 7
    nsub = 60 if args.quick else 300

    import pymittagleffler

    z = -np.linspace(0.0, 60.0, args.n)
    pairs = [(0.6, 1.0), (0.9, 0.9), (1.5, 1.0), (0.3, 2.0)]
    rng = np.random.default_rng(0)
    sub = np.sort(rng.choice(args.n, size=nsub, replace=False))
    print(f"python {platform.python_version()}, numpy {np.__version__}, {os.cpu_count()} cores")
    print(f"N = {args.n} points, z = -linspace(0, 60, N); errors on {nsub} random points")
    head = (
        f"{'alpha':>5} {'beta':>5} | {'focontrol s':>11} {'pyml s':>8} {'ratio':>6} | "
        f"{'foc rel':>8} {'foc abs':>8} | {'pyml rel':>8} {'pyml abs':>8}"
    )
    print(head)
    print("-" * len(head))
    for alpha, beta in pairs:
        t_foc = _best_time(lambda a=alpha, b=beta: mittag_leffler(z, a, b), repeat)
        t_pml = _best_time(lambda a=alpha, b=beta: pymittagleffler.mittag_leffler(z, a, b), repeat)
        ref = _reference(z[sub], alpha, beta)
        v_foc = np.asarray(mittag_leffler(z[sub], alpha, beta))
        v_pml = np.asarray(pymittagleffler.mittag_leffler(z[sub], alpha, beta)).real
        fr, fa = _error(v_foc, ref)
        pr, pa = _error(v_pml, ref)
        print(
            f"{alpha:5.2f} {beta:5.2f} | {t_foc:11.4f} {t_pml:8.4f} {t_pml / t_foc:6.1f} | "
            f"{fr:8.1e} {fa:8.1e} | {pr:8.1e} {pa:8.1e}"
        )
    print("ratio = time(pymittagleffler) / time(focontrol); rel: |E| >= 1e-2, abs: |E| < 1e-2")


if __name__ == "__main__":
    main()
