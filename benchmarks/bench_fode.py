"""Speed of focontrol.fode against pycaputo and a plain O(N^2) GL loop.

1. The nonlinear benchmark of Diethelm, Ford and Freed (alpha = 0.5, t in
   [0, 1], y = t^8 - 3 t^(4 + a/2) + 9/4 t^a): pycaputo 0.10's PECE against
   focontrol's "pece" (the same scheme, same grid) and "pi-trapz" (the
   coarsest grid of a doubling ladder whose error is no larger), at equal
   error. Errors are max-norm over the grid.
2. solve_linear_fode on the step response of 1/(0.8 s^2.2 + 0.5 s^0.9 + 1)
   (h = 1e-3) for N = 1e4 .. 1e6 against the O(N^2) recursion of the book's
   ``fode_sol`` (Book eq. (13.20)), once written as FOMCON/FOTF run it (weight
   matrix, reversed past) and once tuned (one summed kernel, contiguous BLAS
   dot); the loops are timed up to N = 4e4 and extrapolated as N^2 beyond.

3. Per-step cost of the nonlinear steppers at N = 1e6 (issue 10 item 4): a
   scalar problem D^0.6 y = cos t - y^3 and a 2-component one (a fractional
   Van der Pol oscillator, alpha = 0.8), "pece" and "pi-trapz" with and
   without ``jac``. CPU time of the process (the machine is shared: wall time
   is several times larger and varies); the cost of the user's f alone (the
   same number of calls, each on a fresh array) is timed separately, the rest
   is the solver's overhead. The code before this change is timed in a
   subprocess from a checkout given by ``--old SRC`` (e.g. ``git worktree add
   /tmp/fode_old <commit>`` and ``--old /tmp/fode_old/src``) at ``--old-steps``
   steps (its cost per step does not depend on N). Then ensembles
   (``vectorized=True``) against separate solves, and pycaputo's PECE on the
   scalar problem at equal N.

Run: ``.venv/bin/python benchmarks/bench_fode.py [--old SRC] [--old-steps N] [--part 3]``
(``--steps`` sets part 3's N, default 1e6).
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable
from functools import partial
from typing import Any

# one BLAS thread: the O(N^2) loop's dot products otherwise thrash on 2 shared cores
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from _baselines import best_of, fode_sol_loop
from scipy.special import gamma

import focontrol as foc
from focontrol.special import gl_weights

ALPHA = 0.5


def diethelm(alpha: float) -> tuple[Callable[[float, Any], Any], Callable[[Any], Any]]:
    c1 = 40320.0 / gamma(9.0 - alpha)
    c2 = 3.0 * gamma(5.0 + alpha / 2.0) / gamma(5.0 - alpha / 2.0)
    c3 = 9.0 / 4.0 * gamma(alpha + 1.0)

    def fun(t: float, y: Any) -> Any:
        return (
            c1 * t ** (8.0 - alpha)
            - c2 * t ** (4.0 - alpha / 2.0)
            + c3
            + (1.5 * t ** (alpha / 2.0) - t**4) ** 3
            - np.abs(y) ** 1.5
        )

    def exact(t: Any) -> Any:
        return t**8 - 3.0 * t ** (4.0 + alpha / 2.0) + 2.25 * t**alpha

    return fun, exact


def run_pycaputo(n: int) -> tuple[float, float]:
    import pycaputo
    from pycaputo.controller import make_fixed_controller
    from pycaputo.derivatives import CaputoDerivative
    from pycaputo.fode import caputo

    logging.getLogger("pycaputo").setLevel(logging.WARNING)
    fun, exact = diethelm(ALPHA)
    h = 1.0 / n

    def solve() -> Any:
        m = caputo.PECE(
            ds=(CaputoDerivative(ALPHA),),
            control=make_fixed_controller(h, tstart=0.0, tfinal=1.0),
            source=fun,
            y0=(np.array([0.0]),),
            corrector_iterations=1,
        )
        return pycaputo.fracevolve(m, dtinit=h, quiet=True)

    sec, sol = best_of(solve, 2 if n <= 4000 else 1)
    err = float(np.max(np.abs(np.ravel(sol.y) - exact(sol.t))))
    return sec, err


def run_focontrol(n: int, method: str) -> tuple[float, float]:
    fun, exact = diethelm(ALPHA)
    sec, res = best_of(
        lambda: foc.solve_fode(fun, (0.0, 1.0), [0.0], ALPHA, h=1.0 / n, method=method), 3
    )
    assert res.success, res.message
    return sec, float(np.max(np.abs(res.y[0] - exact(res.t))))


def part1() -> None:
    print(f"Diethelm benchmark, alpha = {ALPHA}, max-norm error over [0, 1]")
    print(f"{'N':>7} {'pycaputo PECE':>22} {'focontrol pece':>22} {'ratio':>6}"
          f" | {'pi-trapz N':>10} {'time':>8} {'error':>9} {'ratio':>6}")
    for n in [500, 1000, 2000, 4000, 8000, 16000]:
        tp, ep = run_pycaputo(n)
        tf, ef = run_focontrol(n, "pece")
        # pi-trapz: coarsest grid on a doubling ladder with error <= pycaputo's
        m = 16
        while True:
            tt, et = run_focontrol(m, "pi-trapz")
            if et <= ep or m >= n:
                break
            m *= 2
        print(f"{n:7d} {tp:9.3f} s {ep:9.2e}  {tf:9.3f} s {ef:9.2e}  {tp / tf:6.1f}"
              f" | {m:10d} {tt:7.3f}s {et:9.2e} {tp / tt:6.1f}")


def gl_loop_tuned(den: list[float], den_orders: list[float], u: Any, h: float) -> Any:
    """The same recursion with one summed kernel and a contiguous BLAS dot."""
    n = u.shape[0]
    w = sum(a * h ** (-b) * gl_weights(b, n) for a, b in zip(den, den_orders, strict=True))
    wr = np.ascontiguousarray(w[:0:-1])  # wr[n-1-j] = w_j
    y = np.zeros(n)
    for k in range(1, n):
        # sum_{j=1}^{k} w_j y_{k-j} = sum_{i<k} w_{k-i} y_i
        y[k] = (u[k] - np.dot(wr[n - 1 - k : n - 1], y[:k])) / w[0]
    return y


def part2() -> None:
    den, orders = [0.8, 0.5, 1.0], [2.2, 0.9, 0.0]
    h = 1e-3
    print("\nsolve_linear_fode, step response of 1/(0.8 s^2.2 + 0.5 s^0.9 + 1), h = 1e-3")
    print(f"{'N':>8} {'order=1':>9} {'order=2':>9} {'fode_sol loop':>14} {'ratio':>7}"
          f" {'tuned loop':>12} {'ratio':>7} {'max|diff|':>10}")
    ref: dict[str, tuple[int, float]] = {}
    for n in [10_000, 20_000, 40_000, 100_000, 1_000_000]:
        t = np.arange(n) * h
        u = np.ones(n)
        t1, r1 = best_of(partial(foc.solve_linear_fode, den, orders, u, t, order=1), 3)
        t2, _ = best_of(partial(foc.solve_linear_fode, den, orders, u, t, order=2), 3)
        cells = []
        diff = f"{'-':>10}"
        for name, loop in [("fomcon", fode_sol_loop), ("tuned", gl_loop_tuned)]:
            if n <= 40_000:
                tl, yl = best_of(partial(loop, den, orders, u, h), 2 if n <= 20_000 else 1)
                ref[name] = (n, tl)
                diff = f"{np.max(np.abs(yl - r1.y[0])):10.2e}"
                cells.append(f"{tl:11.2f} s {tl / t1:7.0f}")
            else:
                n0, t0 = ref[name]
                tl = t0 * (n / n0) ** 2
                cells.append(f"~{tl:10.0f} s {tl / t1:7.0f}")
        print(f"{n:8d} {t1:7.3f} s {t2:7.3f} s {cells[0]:>22} {cells[1]:>20} {diff}")
    n = 10_000
    t = np.arange(n) * h
    u0 = np.ones(n)
    u0[0] = 0.0  # the loop never reads u_0; without it both solve the same system
    same = np.max(np.abs(fode_sol_loop(den, orders, u0, h)
                         - foc.solve_linear_fode(den, orders, u0, t).y[0]))
    print("(loops beyond N = 4e4 extrapolated as N^2; max|diff| is the O(h) effect of"
          " u_0, which the loops ignore;")
    print(f" with u_0 = 0 the loop and solve_linear_fode agree to {same:.1e} at N = {n})")


def step_problems() -> dict[str, tuple[Callable[..., Any], Callable[..., Any], list[float], float]]:
    """The two problems of part 3: (fun, jac, y0, alpha)."""

    def scalar(t: float, y: Any) -> Any:
        return math.cos(t) - y**3

    def scalar_jac(t: float, y: Any) -> Any:
        return [[-3.0 * y[0] ** 2]]

    def vdp(t: float, y: Any) -> Any:
        return np.array([y[1], -y[0] + (1.0 - y[0] ** 2) * y[1]])

    def vdp_jac(t: float, y: Any) -> Any:
        return np.array([[0.0, 1.0], [-1.0 - 2.0 * y[0] * y[1], 1.0 - y[0] ** 2]])

    return {"scalar": (scalar, scalar_jac, [0.5], 0.6), "system": (vdp, vdp_jac, [2.0, 0.0], 0.8)}


CONFIGS = [f"{p}:{m}:{j}" for p in ("scalar", "system")
           for m, j in (("pece", "-"), ("pi-trapz", "-"), ("pi-trapz", "jac"))]


def step_worker(n: int, configs: list[str]) -> None:
    """Time every config at n steps on [0, 10]; one JSON line each (also run on old code)."""
    problems = step_problems()
    for cfg in configs:
        name, method, use_jac = cfg.split(":")
        fun, jac, y0, alpha = problems[name]
        c0, w0 = time.process_time(), time.perf_counter()
        res = foc.solve_fode(fun, (0.0, 10.0), y0, alpha, h=10.0 / n, method=method,
                             jac=jac if use_jac == "jac" else None)
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        state = np.array(y0)
        c0 = time.process_time()
        for _ in range(res.nfev):
            fun(0.1, np.array(state))
        f_cpu = time.process_time() - c0
        print(json.dumps({"cfg": cfg, "n": n, "cpu": cpu, "wall": wall, "f_cpu": f_cpu,
                          "success": bool(res.success), "nfev": res.nfev,
                          "y_end": res.y[:, -1].tolist()}), flush=True)


def run_worker(src: str | None, n: int, configs: list[str]) -> dict[str, dict[str, Any]]:
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = src
    out = subprocess.run([sys.executable, __file__, "--worker", str(n), *configs], env=env,
                         capture_output=True, text=True, check=True).stdout
    rows = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    return {r["cfg"]: r for r in rows}


def part3(old: str | None, old_steps: int, n: int = 1_000_000) -> None:
    print(f"\nPer-step cost, N = {n} steps on [0, 10] (CPU time; overhead = total - user f)")
    new = run_worker(None, n, CONFIGS)
    prev = run_worker(old, old_steps, CONFIGS) if old else {}
    print(f"{'problem':>8} {'method':>14} | {'new total':>10} {'f':>6} {'overhead':>9} {'wall':>7}"
          f" | {'old total':>10} {'overhead':>9} | {'ratio total':>11} {'ratio overhead':>14}")
    for cfg in CONFIGS:
        name, method, use_jac = cfg.split(":")
        r = new[cfg]
        tot, fc = r["cpu"], r["f_cpu"]
        over = tot - fc
        label = method + (" + jac" if use_jac == "jac" else "")
        line = (f"{name:>8} {label:>14} | {tot:8.2f} s {fc:5.2f}s {over:7.2f} s {r['wall']:6.1f}s")
        if cfg in prev:
            o = prev[cfg]
            scale = n / o["n"]
            otot, oover = o["cpu"] * scale, (o["cpu"] - o["f_cpu"]) * scale
            line += (f" | {otot:8.1f} s {oover:7.1f} s | {otot / tot:11.1f} {oover / over:14.1f}")
        print(line)
    if prev:
        print(f"(old code timed at N = {old_steps} and scaled to N = {n}; same problem, same"
              " grid, per-step cost independent of N)")

    # ensembles: vectorized=True against k separate solves
    k, m = 1000, 10_000
    lam = np.linspace(0.5, 3.0, k)
    y0 = np.full((1, k), 0.5)
    print(f"\nEnsemble of k = {k} scalar problems D^0.6 y = cos t - lam_j y^3, N = {m}")
    print(f"{'method':>9} {'vectorized':>11} {'k separate':>11} {'ratio':>6} {'max|diff|':>10}")
    for method in ("pece", "pi-trapz"):
        c0 = time.process_time()
        rv = foc.solve_fode(lambda t, y: np.cos(t) - lam * y**3, (0.0, 10.0), y0, 0.6,
                            h=10.0 / m, method=method, vectorized=True)
        tv = time.process_time() - c0
        sub = 20  # separate solves timed for 20 members, scaled to k
        c0 = time.process_time()
        diff = 0.0
        for j in range(sub):
            r1 = foc.solve_fode(lambda t, y, lj=lam[j]: math.cos(t) - lj * y**3, (0.0, 10.0),
                                [0.5], 0.6, h=10.0 / m, method=method)
            diff = max(diff, float(np.max(np.abs(r1.y[0] - rv.y[0, j]))))
        ts = (time.process_time() - c0) * k / sub
        print(f"{method:>9} {tv:9.2f} s {ts:9.1f} s {ts / tv:6.0f} {diff:10.1e}")

    # pycaputo's PECE on the scalar problem, equal N
    import pycaputo
    from pycaputo.controller import make_fixed_controller
    from pycaputo.derivatives import CaputoDerivative
    from pycaputo.fode import caputo

    logging.getLogger("pycaputo").setLevel(logging.WARNING)
    fun = step_problems()["scalar"][0]
    print("\npycaputo PECE against focontrol pece, scalar problem on [0, 10], equal N (CPU time)")
    print(f"{'N':>7} {'pycaputo':>10} {'focontrol':>10} {'ratio':>7} {'max|diff|':>10}")
    for nn in (5_000, 20_000):
        h = 10.0 / nn
        solver = caputo.PECE(ds=(CaputoDerivative(0.6),),
                             control=make_fixed_controller(h, tstart=0.0, tfinal=10.0),
                             source=lambda t, y: np.cos(t) - y**3, y0=(np.array([0.5]),),
                             corrector_iterations=1)
        c0 = time.process_time()
        sol = pycaputo.fracevolve(solver, dtinit=h, quiet=True)
        tp = time.process_time() - c0
        c0 = time.process_time()
        res = foc.solve_fode(fun, (0.0, 10.0), [0.5], 0.6, h=h, method="pece")
        tf = time.process_time() - c0
        diff = float(np.max(np.abs(np.ravel(sol.y) - np.interp(sol.t, res.t, res.y[0]))))
        print(f"{nn:7d} {tp:8.2f} s {tf:8.3f} s {tp / tf:7.1f} {diff:10.1e}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--worker", nargs="+")
    parser.add_argument("--old", default=None)
    parser.add_argument("--old-steps", type=int, default=100_000)
    parser.add_argument("--part", type=int, default=0)
    parser.add_argument("--steps", type=int, default=1_000_000)
    args = parser.parse_args()
    if args.worker:
        step_worker(int(args.worker[0]), args.worker[1:])
        return
    if args.part in (0, 1):
        part1()
    if args.part in (0, 2):
        part2()
    if args.part in (0, 3):
        part3(args.old, args.old_steps, args.steps)


if __name__ == "__main__":
    main()
