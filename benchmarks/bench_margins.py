"""stability_margins on delayed FO loops (issue 10 item 21).

Times focontrol.stability_margins (selected margins and ``returnall=True``)
on a battery of loops: the issue's small delayed models, whose break
frequency sits decades above the crossovers, the delayed loops of the test
suite, a loop whose |L| peaks 6e6 delay periods out, and 25 random delayed
loops of the issue's shape (``random_loops``: 1-2 numerator and 2-3
denominator terms, orders in [0, 1] and [0, 2.2], coefficients 1e-2..1e2,
delays 10^U(-2, 0.5) s, ``numpy.random.default_rng(7)``; one of them is
improper, and margins raise for it). Wall time (best of 3 unless a run
takes > 5 s) and the process CPU time of that run. With
``FOCONTROL_OLD_SRC=/path/to/old/src`` the same battery runs on that source
tree too (for example ``git archive <commit> src`` unpacked), and the script
checks that the selected margins agree to 1e-10 (``DIFFERS`` marks those
that do not) and prints the speed-up. There is no peer: python-control's
margins need a rational loop (Padé), which changes the phase crossovers.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from typing import Any

MODELS = [
    "(0.1327s^0.58 + 51.7897s^0.01)/(39.8988s^0.65 + 316.9782)*exp(-1.08s)",
    "(0.5346s^0.7+0.0644s^0.6)/(0.31s^2+0.1244s^0.4+0.0024s^0.3)*exp(-1.08s)",
    "(s^0.3+5)exp(-3s)/(4s^1.2+2s^0.5+1)",
    "10exp(-2s)/(s^0.9*(s+1))",
    "exp(-1s)/(s^0.5+1)",
    "2exp(-1s)/(s+1)",
    "3exp(-0.2s)/(s^1.3+0.5s^0.4+1)",
    "0.8exp(-0.05s)/(0.01s^1.6+s^0.6+0.2)",
    "1.5exp(-0.3s)/(s^2+0.05s+1)",
    "1/(s^1.5+1)",
    "0.0805s^0.73/(0.2422s^0.8 + 62.01s^0.44 + 1.965s^0.39)*exp(-0.192s)",
]


def random_loops(n: int = 25, seed: int = 7) -> list[str]:
    """The random delayed loops of the issue's shape (model strings)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        nn, nd = int(rng.integers(1, 3)), int(rng.integers(2, 4))
        T = 10 ** rng.uniform(-2, 0.5)
        bn, cn = rng.uniform(0, 1, nn), 10 ** rng.uniform(-2, 2, nn)
        ad, cd = rng.uniform(0, 2.2, nd), 10 ** rng.uniform(-2, 2, nd)
        num = " + ".join(f"{c:.4g}s^{a:.2f}" for c, a in zip(cn, np.sort(bn)[::-1], strict=True))
        den = " + ".join(f"{c:.4g}s^{a:.2f}" for c, a in zip(cd, np.sort(ad)[::-1], strict=True))
        out.append(f"({num})/({den})*exp(-{T:.3g}s)")
    return out


_CHILD = """
import json, sys, time
import focontrol as foc

def once(fn):
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        out = fn()
    except ValueError:
        out = None
    return time.perf_counter() - t0, time.process_time() - c0, out

def best(fn):
    t, c, out = once(fn)
    for _ in range(2 if t < 5 else 0):  # best of 3 unless a run takes > 5 s
        t1, c1, out = once(fn)
        t, c = (t1, c1) if t1 < t else (t, c)
    return t, c, out

foc.stability_margins(foc.fotf("exp(-1s)/(s+1)"))  # imports and first-call set-up
out = []
for m in json.loads(sys.argv[1]):
    g = foc.fotf(m)
    t, c, r = best(lambda: foc.stability_margins(g))
    ta, _, ra = best(lambda: foc.stability_margins(g, returnall=True))
    res = None if r is None else [float(x) for x in r]
    out.append([m, res, t, c, ta, -1 if ra is None else int(ra[3].size)])
print(json.dumps(out))
"""


def run(src: str | None, models: list[str]) -> list[list[Any]]:
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    if src:
        env["PYTHONPATH"] = src
    res = subprocess.run(
        [sys.executable, "-c", _CHILD, json.dumps(models)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return list(json.loads(res.stdout.strip().splitlines()[-1]))


def _same(r: list[float] | None, ro: list[float] | None) -> bool:
    if r is None or ro is None:
        return r is ro
    return all(
        (a == b) or (a != a and b != b) or abs(a - b) <= 1e-10 * abs(b)
        for a, b in zip(r, ro, strict=True)
    )


def table(title: str, models: list[str], old_src: str | None) -> tuple[list[float], int]:
    """Print one table; return the wall times of the new code and the count of differences."""
    new = run(None, models)
    old = run(old_src, models) if old_src else None
    print(f"\n{title}")
    head = f"{'model':72s} {'new [s]':>8s} {'cpu [s]':>8s} {'all [s]':>8s} {'n_wpc':>6s}"
    if old:
        head += f" {'old [s]':>8s} {'cpu [s]':>8s} {'n_wpc':>7s} {'speed-up':>8s}"
    print(head)
    bad, times = 0, []
    for i, (m, r, t, c, ta, n) in enumerate(new):
        times.append(t)
        line = f"{m:72s} {t:8.3f} {c:8.3f} {ta:8.3f} {n:6d}"
        if old:
            _, ro, to, co, _, no = old[i]
            same = _same(r, ro)
            bad += not same
            line += f" {to:8.3f} {co:8.3f} {no:7d} {to / t:8.1f}" + ("" if same else "  DIFFERS")
        print(line, flush=True)
    return times, bad


def main() -> int:
    old_src = os.environ.get("FOCONTROL_OLD_SRC")
    _, bad = table("loops of the issue and the test suite", MODELS, old_src)
    times, bad2 = table("25 random delayed loops (default_rng(7))", random_loops(), old_src)
    times.sort()
    print(
        f"random loops, new: median {times[len(times) // 2]:.3f} s, max {times[-1]:.3f} s, "
        f"{sum(t < 0.5 for t in times)} of {len(times)} under 0.5 s"
    )
    return 1 if bad + bad2 else 0


if __name__ == "__main__":
    t0 = time.perf_counter()
    rc = main()
    print(f"total {time.perf_counter() - t0:.1f} s")
    raise SystemExit(rc)
