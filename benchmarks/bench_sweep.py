"""Throughput of focontrol.sweep: serial vs a Dask LocalCluster at 1 and 2 workers.

A 2,000-point sweep of the paper's PID^k experiment (the ready study's
point function, 0.2 s simulated per run: about 50 ms of work per point) over
k (10 values) x L/T (5) x mesh damping (4) x backlash (5) x computation delay
(2) is timed

* serially (``scheduler=None``, in this process),
* on a ``distributed.LocalCluster`` with 1 and with 2 single-threaded worker
  processes (cluster start-up timed separately, not in the rate),

and reported as points per second, speed-up against serial and parallel
efficiency. The scheduling overhead per point is measured three ways: with a
no-op point function on 2 workers (wall time and CPU time per point: the
whole cost of a Dask round trip), on the paper sweep as the worker idle
time per point ((workers x wall - summed in-worker time) / points), and as
the CPU per point spent outside the point function (client + scheduler +
workers, minus the thread CPU time of the function calls themselves), split
into the idle cluster's background CPU (measured over 3 s before the run,
times the run's wall time) and the rest, the scheduling cost proper. On a
shared, oversubscribed machine the wall-clock figures measure the machine's
load as much as the sweep; the CPU figures do not.
Every run is checked to give the same table as the serial one (wall times
aside). Imports and first-call set-up
are done before each clock starts (one warm-up point in this process and in
every worker).

Run: ``.venv/bin/python benchmarks/bench_sweep.py [--points N]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import time
from typing import Any

import focontrol as foc
import focontrol.sweep._run as sweep_run
from focontrol.sweep._paper import paper_pidk_point

GRID: dict[str, list[Any]] = {
    "k": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0],
    "memory": [5, 20, 50, 100, 200],
    "damping": [0.25, 0.5, 1.0, 2.0],
    "backlash": [0.0, 0.25, 0.5, 1.0, 2.0],
    "delay": [0, 1],
    "encoder": [8000],
}


def cpu_point(**params: Any) -> dict[str, Any]:
    """The paper point plus the CPU time of its own thread (``cpu``, s)."""
    t0 = time.thread_time()
    out: dict[str, Any] = paper_pidk_point(**params, duration=0.2, load_time=0.1)
    out["cpu"] = time.thread_time() - t0
    return out


def noop(i: int) -> dict[str, int]:
    """A point with no work: what is left is the sweep's own cost."""
    return {"y": i}


def warm_up() -> None:
    """Import the experiment in a worker before the clock starts (as the serial run did)."""
    paper_pidk_point(0.5, 5, 0.5, 0.5, 0, 8000, duration=0.05, load_time=0.025)


def points(n: int) -> list[dict[str, Any]]:
    from focontrol.sweep._grid import expand

    return list(expand(GRID)[1])[:n]


def timed(fn: Any) -> tuple[float, Any]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def worker_cpu() -> float:
    """CPU seconds (user + system) of the calling worker process so far."""
    import psutil

    t = psutil.Process().cpu_times()
    return float(t.user + t.system)


def cluster_cpu(c: Any) -> float:
    """CPU seconds of this process (client and scheduler) plus every worker."""
    return time.process_time() + sum(c.run(worker_cpu).values())


def main() -> None:
    import distributed
    import pandas as pd

    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=2000)
    n = ap.parse_args().points
    func = cpu_point
    grid = points(n)
    print(f"{len(grid)} points of the paper sweep (0.2 s simulated per point)", flush=True)
    func(**grid[0])  # imports and first-call set-up outside the timings
    cpu0 = time.process_time()
    t_ser, ref = timed(lambda: foc.sweep(func, grid, progress=False))
    cpu_ser = time.process_time() - cpu0
    work = float(ref["wall_time"].sum())
    own = float(ref["cpu"].sum())
    print(f"serial      : {t_ser:8.1f} s  {n / t_ser:7.2f} pt/s  (mean point {1e3 * work / n:.1f} "
          f"ms wall, {1e3 * own / n:.1f} ms CPU; driver {1e3 * (cpu_ser - own) / n:.2f} ms "
          "CPU/pt)", flush=True)  # fmt: skip
    for workers in (1, 2):
        t0 = time.perf_counter()
        with (
            distributed.LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
            ) as cl,
            distributed.Client(cl) as c,
        ):
            start = time.perf_counter() - t0
            c.run(warm_up)
            b0 = cluster_cpu(c)
            time.sleep(3.0)
            idle_rate = (cluster_cpu(c) - b0) / 3.0  # CPU s/s of the idle cluster
            c0 = cluster_cpu(c)
            t, df = timed(lambda c=c: foc.sweep(func, grid, scheduler=c, progress=False))
            total = cluster_cpu(c) - c0
            extra = (total - float(df["cpu"].sum())) / n
            per_point = extra - idle_rate * t / n
            pd.testing.assert_frame_equal(df.drop(columns=["wall_time", "cpu"]),
                                          ref.drop(columns=["wall_time", "cpu"]))  # fmt: skip
            busy = float(df["wall_time"].sum())
            idle = (workers * t - busy) / n
            print(f"{workers} worker(s) : {t:8.1f} s  {n / t:7.2f} pt/s  speed-up "
                  f"{t_ser / t:4.2f}  efficiency {t_ser / t / workers:5.1%}  "
                  f"worker idle/pt {1e3 * idle:5.2f} ms  "
                  f"CPU/pt outside func {1e3 * extra:5.2f} ms = idle cluster "
                  f"{1e3 * idle_rate * t / n:5.2f} ({100 * idle_rate:.0f} % of a core) + "
                  f"scheduling {1e3 * per_point:5.2f} ms  "
                  f"(cluster start {start:.1f} s, mean point {1e3 * busy / n:.1f} ms wall, "
                  f"{1e3 * float(df['cpu'].sum()) / n:.1f} ms CPU)",
                  flush=True)  # fmt: skip
            if workers == 2:
                nn = max(n, 2000)
                c0 = cluster_cpu(c)
                noop_grid = {"i": list(range(nn))}
                t_noop, _ = timed(
                    lambda c=c, g=noop_grid: foc.sweep(noop, g, scheduler=c, progress=False)
                )
                cpu_noop = cluster_cpu(c) - c0
                print(f"no-op points on 2 workers: {nn} in {t_noop:.2f} s = "
                      f"{1e3 * t_noop / nn:.2f} ms/pt wall, {1e3 * cpu_noop / nn:.2f} ms/pt CPU",
                      flush=True)  # fmt: skip
                chunking = sweep_run._MAX_CHUNK
                sweep_run._MAX_CHUNK = 1  # one Dask task per point: the per-task cost
                try:
                    c0 = cluster_cpu(c)
                    t_task, _ = timed(
                        lambda c=c, g=noop_grid: foc.sweep(noop, g, scheduler=c, progress=False)
                    )
                    cpu_task = cluster_cpu(c) - c0
                finally:
                    sweep_run._MAX_CHUNK = chunking
                print(f"  one task per no-op point: {1e3 * t_task / nn:.2f} ms/pt wall, "
                      f"{1e3 * cpu_task / nn:.2f} ms/pt CPU", flush=True)  # fmt: skip
    cpu0 = time.process_time()
    t_noop_s, _ = timed(lambda: foc.sweep(noop, {"i": list(range(20000))}, progress=False))
    cpu_noop_s = time.process_time() - cpu0
    print(f"no-op points serial: 20000 in {t_noop_s:.2f} s = {1e6 * t_noop_s / 20000:.0f} us/pt "
          f"wall, {1e6 * cpu_noop_s / 20000:.0f} us/pt CPU", flush=True)  # fmt: skip
    with open("/proc/loadavg") as fh:
        print(f"load average at the end: {fh.read().split()[:3]}", flush=True)


if __name__ == "__main__":
    main()
