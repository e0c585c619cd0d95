"""stability_margins on delayed FO loops (issue 10 item 21).

Times focontrol.stability_margins (selected margins and ``returnall=True``)
on a battery of loops: the issue's small delayed models, whose break
frequency sits decades above the crossovers, and the delayed loops of the
test suite. With ``FOCONTROL_OLD_SRC=/path/to/old/src`` the same battery
runs on that source tree too (for example ``git archive <commit> src``
unpacked), and the script checks that the selected margins agree to 1e-12
and prints the speed-up. There is no peer: python-control's margins need a
rational loop (Padé), which changes the phase crossovers.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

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
]

_CHILD = """
import json, sys, time
import focontrol as foc

def best(fn):
    t0 = time.perf_counter(); out = fn(); t = time.perf_counter() - t0
    for _ in range(2 if t < 5 else 0):  # best of 3 unless a run takes > 5 s
        t0 = time.perf_counter(); out = fn(); t = min(t, time.perf_counter() - t0)
    return t, out

foc.stability_margins(foc.fotf("exp(-1s)/(s+1)"))  # imports and first-call set-up
out = []
for m in json.loads(sys.argv[1]):
    g = foc.fotf(m)
    t, r = best(lambda: foc.stability_margins(g))
    ta, ra = best(lambda: foc.stability_margins(g, returnall=True))
    out.append([m, [float(x) for x in r], t, ta, int(ra[3].size)])
print(json.dumps(out))
"""


def run(src: str | None) -> list[list[object]]:
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    if src:
        env["PYTHONPATH"] = src
    res = subprocess.run(
        [sys.executable, "-c", _CHILD, json.dumps(MODELS)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return list(json.loads(res.stdout.strip().splitlines()[-1]))


def main() -> int:
    new = run(None)
    old_src = os.environ.get("FOCONTROL_OLD_SRC")
    old = run(old_src) if old_src else None
    print(f"{'model':72s} {'new [s]':>8s} {'all [s]':>8s} {'n_wpc':>6s}", end="")
    print(f" {'old [s]':>8s} {'all [s]':>8s} {'n_wpc':>7s} {'speed-up':>8s}" if old else "")
    bad = 0
    for i, (m, r, t, ta, n) in enumerate(new):
        line = f"{m:72s} {t:8.3f} {ta:8.3f} {n:6d}"
        if old:
            _, ro, to, tao, no = old[i]
            same = all(
                (a == b) or (a != a and b != b) or abs(a - b) <= 1e-12 * abs(b)
                for a, b in zip(r, ro, strict=True)
            )
            bad += not same
            line += f" {to:8.3f} {tao:8.3f} {no:7d} {to / t:8.1f}" + ("" if same else "  DIFFERS")
        print(line, flush=True)
    return 1 if bad else 0


if __name__ == "__main__":
    t0 = time.perf_counter()
    rc = main()
    print(f"total {time.perf_counter() - t0:.1f} s")
    raise SystemExit(rc)
