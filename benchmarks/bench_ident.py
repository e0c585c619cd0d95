"""Time-domain identification of an FO-FOPDT from 1e4 samples (focontrol.ident).

``fit_fotf_time(t, u, y, structure="fofopdt")`` -- trust-region least squares
with forward-difference Jacobians, each residual one simulation -- against the
same optimizer (``simulator=``) whose simulation is the plain O(N^2)
Grünwald–Letnikov loop of FOMCON/FOTF's ``fode_sol`` (Book eq. (13.20),
``_baselines.fode_sol_loop``), the dead time shifted the same way. Both use
first-order GL (focontrol's Toeplitz solve with ``order=1`` is the same
scheme), so they converge to the same estimate; focontrol's default
``order=2`` is timed too.

Data: step response of 2 e^{-0.7 s}/(1.5 s^0.8 + 1) on [0, 20] with N = 1e4
samples (exact Mittag-Leffler response) plus Gaussian noise of standard
deviation 0.01, seed 0.

Run: ``.venv/bin/python benchmarks/bench_ident.py``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import time

import numpy as np
from _baselines import fode_sol_loop

import focontrol as foc
from focontrol.ident.templates import Parts

TRUE = {"K": 2.0, "L": 0.7, "T": 1.5, "alpha": 0.8}


def loop_simulator(parts: Parts, t: np.ndarray, u: np.ndarray, h: float, order: int) -> np.ndarray:
    """The O(N^2) GL recursion of fode_sol for den(D) y = num_0 u, then the delay shift."""
    dc, do = parts.den
    nc, no = parts.num
    assert no.size == 1 and no[0] == 0.0, "the loop handles a constant numerator only"
    # fode_sol leaves u_0 out (y_0 = 0); keep u_0 like focontrol by feeding u as is
    y = nc[0] * fode_sol_loop(list(dc), list(do), u, h)
    if parts.delay > 0:
        y = np.interp(t - parts.delay, t, y, left=0.0)
    return np.asarray(y + parts.direct * u)


def main() -> None:
    n = 10_000
    t = np.linspace(0.0, 20.0, n)
    g = foc.fotf("2/(1.5s^0.8+1)")
    y0 = foc.step_response(g, t, method="exact").outputs
    y0 = np.interp(t - 0.7, t, y0, left=0.0)
    y = y0 + 0.01 * np.random.default_rng(0).standard_normal(n)
    u = np.ones(n)

    rows = []
    for label, kw in (
        ("focontrol, Toeplitz order=1", {"order": 1}),
        ("focontrol, Toeplitz order=2 (default)", {"order": 2}),
        ("same optimizer, O(N^2) GL loop", {"order": 1, "simulator": loop_simulator}),
    ):
        t0 = time.perf_counter()
        r = foc.fit_fotf_time(t, u, y, structure="fofopdt", **kw)  # type: ignore[arg-type]
        dt = time.perf_counter() - t0
        rows.append((label, dt, r))

    base = rows[2][1]
    print(f"FO-FOPDT identification, N = {n} samples, noise 0.01")
    print(
        f"{'simulation':40s} {'time':>8s} {'ratio':>7s}  estimates (true K=2, L=0.7, T=1.5, a=0.8)"
    )
    for label, dt, r in rows:
        est = ", ".join(f"{k}={v:.4f}±{r.stderr[k]:.1e}" for k, v in r.params.items())
        print(f"{label:40s} {dt:7.2f}s {base / dt:7.1f}  {est}  success={r.success}")
    p1, pl = rows[0][2].params, rows[2][2].params
    diff = max(abs(p1[k] - pl[k]) for k in p1)
    print(f"max |estimate difference| Toeplitz order=1 vs loop: {diff:.2e}")
    for label, _, r in rows:
        cover = all(lo <= TRUE[k] <= hi for k, (lo, hi) in r.ci.items())
        print(f"{label:40s} 95 % intervals cover the true values: {cover}")


if __name__ == "__main__":
    main()
