"""Speed and accuracy of focontrol's time responses (focontrol.analysis).

1. ``step_response(G, t, method="gl", order=p)`` of G = 1/(0.8 s^2.2 + 0.5 s^0.9
   + 1), h = 1e-3, N = 1e4 .. 1e6 samples, against the plain O(N^2)
   Grünwald–Letnikov loop of FOMCON/FOTF's ``fode_sol`` (Book eq. (13.20):
   weight matrix, one reversed dot product per term and step, u_0 left out as
   those toolboxes do). The loop is timed while it takes at most a few seconds
   (N <= 2e4) and extrapolated as N^2 beyond (marked ~).
2. Accuracy at N = 1e4 (t up to 10): max error of the gl responses and of the
   loop against ``method="exact"`` (Mittag-Leffler partial fractions, lambda =
   s^0.1, degree 22), on 200 sub-sampled points, and the max difference
   loop vs gl order 1.
3. ``forced_response`` with a non-constant input (the general FFT path of the
   right-hand side; a step is a cumulative sum), N = 1e4, 2e4, against the same loop.
4. ``DiscreteFOSS.simulate`` (Schur basis + Toeplitz solves) against the book's
   recursion (3.109) written as a loop, scalar a = -1, alpha = 0.5.
5. Default calls (no method, no order): sample count, time and error against
   ``method="exact"`` on about 300 points, for the FOPID loops of issue 10
   (near-marginal, poles -0.006 +- 1.46j, and unstable) and two delayed
   models whose default grid used to ignore its cap.

Run: ``.venv/bin/python benchmarks/bench_time_domain.py``.
"""

from __future__ import annotations

import os
import warnings

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from _baselines import best_of, fode_sol_loop

import focontrol as foc
from focontrol.analysis import DiscreteFOSS
from focontrol.special import gl_weights

A = [0.8, 0.5, 1.0]
NA = [2.2, 0.9, 0.0]
H = 1e-3
LOOP_MAX_N = 20_000


def discrete_loop(a: float, alpha: float, T: float, n: int, x0: float) -> np.ndarray:
    c = gl_weights(alpha, n + 1)
    x = np.zeros(n)
    x[0] = x0
    g = a * T**alpha + alpha
    for k in range(n - 1):
        x[k + 1] = g * x[k] - float(np.dot(c[2 : k + 2], x[k - 1 :: -1][: k])) if k else g * x[0]
    return x


def main() -> None:
    G = foc.FOTF([1.0], [0.0], A, NA)
    print("== step_response of 1/(0.8s^2.2 + 0.5s^0.9 + 1), h = 1e-3 ==")
    cols = ("gl p=1", "gl p=2", "gl p=3")
    print(f"{'N':>8} " + " ".join(f"{c:>9}" for c in cols) + f" {'O(N^2) loop':>12} {'ratio':>10}")
    loop_t: dict[int, float] = {}
    for n in (10_000, 20_000, 100_000, 1_000_000):
        t = np.arange(n) * H
        rep = 3 if n <= 100_000 else 1
        times = []
        for p in (1, 2, 3):
            tp, _ = best_of(lambda p=p, t=t: foc.step_response(G, t, method="gl", order=p), rep)
            times.append(tp)
        if n <= LOOP_MAX_N:
            tl, _ = best_of(lambda n=n: fode_sol_loop(A, NA, np.ones(n), H), 1)
            loop_t[n] = tl
            lt = f"{tl:10.2f} s"
        else:
            n0 = max(loop_t)
            tl = loop_t[n0] * (n / n0) ** 2
            lt = f"~{tl:9.0f} s"
        ratio = tl / times[0]
        mark = "" if n <= LOOP_MAX_N else "~"
        print(
            f"{n:8d} {times[0]:8.3f}s {times[1]:8.3f}s {times[2]:8.3f}s {lt:>12} "
            f"{mark}{ratio:9.0f}"
        )

    print("\n== forced_response, non-constant input u = 1 + 0.5 sin t (general FFT path) ==")
    for n in (10_000, 20_000):
        t = np.arange(n) * H
        u = 1.0 + 0.5 * np.sin(t)
        tf, _ = best_of(lambda t=t, u=u: foc.forced_response(G, t, u), 3)
        tl, _ = best_of(lambda u=u: fode_sol_loop(A, NA, u, H), 1)
        print(f"N={n:6d}: forced_response {tf:.4f} s, loop {tl:.2f} s, ratio {tl / tf:.0f}")

    print("\n== accuracy at N = 1e4 (t in [0, 10)), against method='exact' on 200 points ==")
    n = 10_000
    t = np.arange(n) * H
    idx = np.linspace(1, n - 1, 200).astype(int)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", foc.AccuracyWarning)
        te, ye = best_of(lambda: foc.step_response(G, t[: idx[-1] + 1], method="exact"), 1)
    ye = ye.outputs[idx]
    print(f"exact method on {idx[-1] + 1} points: {te:.2f} s")
    loop = fode_sol_loop(A, NA, np.ones(n), H)
    for p in (1, 2, 3):
        y = foc.step_response(G, t, method="gl", order=p).outputs
        print(f"gl order {p}: max error {np.max(np.abs(y[idx] - ye)):.2e}")
        if p == 1:
            y1 = y
    print(f"fode_sol loop (u_0 unused): max error {np.max(np.abs(loop[idx] - ye)):.2e}")
    print(f"max |loop - gl order 1| over all samples: {np.max(np.abs(loop - y1)):.2e}")

    print("\n== DiscreteFOSS.simulate vs the book recursion (3.109), a=-1, alpha=0.5, T=1e-3 ==")
    for n in (10_000, 100_000, 1_000_000):
        sys = DiscreteFOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5, 1e-3)
        ts, _ = best_of(lambda n=n, sys=sys: sys.simulate(np.zeros(n), x0=[1.0], semantics="rl"), 1)
        if n <= 10_000:
            tl, xl = best_of(lambda n=n: discrete_loop(-1.0, 0.5, 1e-3, n, 1.0), 1)
            xs = sys.simulate(np.zeros(n), x0=[1.0], semantics="rl").states[0]
            diff = np.max(np.abs(xs - xl))
            loop_d = tl
            print(f"N={n:8d}: simulate {ts:.3f} s, loop {tl:.2f} s, ratio {tl / ts:.0f}, "
                  f"max diff {diff:.1e}")
        else:
            tl = loop_d * (n / 10_000) ** 2
            print(f"N={n:8d}: simulate {ts:.3f} s, loop ~{tl:.0f} s (extrapolated), "
                  f"ratio ~{tl / ts:.0f}")

    defaults()


def defaults() -> None:
    """Default step/impulse responses: grid size, time and accuracy (item 5)."""
    print("\n== default calls: N, time (best of 3), max error / max |exact| on ~300 points ==")
    g3 = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    marginal = foc.feedback(foc.fopid(0.5, 0.3, 0.1, 0.8, 0.6) * g3)
    cases = [
        ("near-marginal loop, tfinal 30", marginal, 30.0),
        ("unstable loop, tfinal 30", foc.feedback(foc.fopid(2.5, 0.3, 0.1, 0.8, 0.6) * g3), 30.0),
        ("near-marginal loop, default grid", marginal, None),
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, g, tf in cases:
            for fn in (foc.step_response, foc.impulse_response):
                t, r = best_of(lambda fn=fn, g=g, tf=tf: fn(g, tf), 3)
                idx = np.arange(1, r.time.size, max(1, r.time.size // 300))
                ref = fn(g, r.time[idx], method="exact").outputs
                err = np.max(np.abs(np.asarray(r.outputs)[idx] - ref)) / np.max(np.abs(ref))
                print(f"{name:34s} {fn.__name__:17s} N={r.time.size:6d} {r.method} "
                      f"p={r.order} {t:.3f} s, error {err:.1e}")
        rnd = "(0.5346s^0.7+0.0644s^0.6)/(0.31s^2+0.1244s^0.4+0.0024s^0.3)*exp(-1.08s)"
        for model, meth in (("exp(-0.01s)/(s^0.5+0.001)", "gl"), (rnd, "gl"), (rnd, "exact")):
            t, r = best_of(lambda model=model, meth=meth: foc.step_response(foc.fotf(model),
                                                                            method=meth), 1)
            print(f"step_response({model[:24]}..., method={meth!r}): N={r.time.size}, {t:.2f} s")


if __name__ == "__main__":
    main()
