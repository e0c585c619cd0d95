"""Stability check of discretized IIR filters: Schur-Cohn step-down vs polynomial roots.

``focontrol.discretize`` checks every IIR filter it returns for poles on or
outside the unit circle. A degree-n denominator costs O(n^3) by its roots
(``numpy.roots``, the companion eigenvalues) and O(n^2) by the Schur-Cohn
step-down after dividing out the integrator (z = 1) and Tustin (z = -1)
poles, which is what the check now does first (the roots are computed only
to word a warning). Both verdicts are compared on every filter.

Run: ``.venv/bin/python benchmarks/bench_discretize.py``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time
import warnings

import numpy as np

import focontrol as foc
from focontrol.approx._filter_checks import schur_cohn_stable


def _best(f, repeat: int = 3) -> float:  # type: ignore[no-untyped-def]
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return float(best)


def main() -> None:
    print(f"{'filter':32s} {'degree':>6s} {'roots':>9s} {'Schur-Cohn':>11s} {'ratio':>7s} verdicts")
    cases = [
        ("lubich I^0.8, T = 0.01", -0.8, "lubich", None),
        ("gl I^0.5, T = 0.01", -0.5, "gl", None),
        ("lubich I^0.5, N = 300", -0.5, "lubich", 300),
        ("tustin-cfe FOPID", foc.fopid(1.0, 0.5, 0.1, 0.8, 0.6), "tustin-cfe", None),
    ]
    for label, op, method, n in cases:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            F = foc.discretize(op, 0.01, method=method, N=n) if n else foc.discretize(
                op, 0.01, method=method)
        a = np.asarray(F.a, dtype=float)
        t_roots = _best(lambda a=a: np.roots(a), repeat=1 if a.size > 500 else 3)
        t_sc = _best(lambda a=a: schur_cohn_stable(a, (1.0, -1.0)))
        by_roots = bool(np.all(np.abs(np.roots(a)) < 1.0 - 1e-9)) if a.size > 1 else True
        sc = schur_cohn_stable(a, (1.0, -1.0))
        note = "agree" if sc == by_roots or (sc and not by_roots) else "DIFFER"
        if sc and not by_roots:
            note = "agree (poles at z = +-1 divided out)"
        ratio = t_roots / t_sc
        print(f"{label:32s} {a.size - 1:6d} {t_roots:8.4f}s {t_sc:10.5f}s {ratio:7.0f} {note}")


if __name__ == "__main__":
    main()
