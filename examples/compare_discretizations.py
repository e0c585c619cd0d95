"""Compare every discretization of s^0.5 at T = 0.01 s (Book §12.2; the paper §5.4)
================================================================================

For each method registered in ``focontrol.discretize`` this prints the filter
kind and order, its stability, the worst magnitude/phase error against
(j w)^0.5 on three frequency bands up to Nyquist, and the step-response error
against the closed form D^0.5 1(t) = t^-0.5 / Gamma(0.5) on t in [0.2, 2] s;
it writes ``out/compare_discretizations.png`` (error vs frequency, step
responses). Run: ``.venv/bin/python examples/compare_discretizations.py``.
"""

from __future__ import annotations

import math
import os
import warnings
from pathlib import Path

import numpy as np

import focontrol as foc
from focontrol.approx import discretize_methods

ALPHA = 0.5
DT = 0.01
WN = math.pi / DT
OPTIONS: dict[str, dict[str, object]] = {
    "gl": {"N": 1000},
    "lubich": {"N": 1000, "order": 2},
    "sts": {"N": 1000},
    "tustin-cfe": {"N": 7},
    "al-alaoui-cfe": {"N": 7},
    "irid": {"N": 5},
    "oustaloup-matched": {"N": 8},
    "oustaloup-tustin": {"N": 8},
}


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w = np.logspace(-3, 0, 400) * WN
    exact = (1j * w) ** ALPHA
    t = np.arange(201) * DT
    step_exact = np.full(t.size, np.nan)
    step_exact[1:] = t[1:] ** (-ALPHA) / math.gamma(1 - ALPHA)
    mask = (t >= 0.2) & (t <= 2.0)
    bands = [(1e-3, 1e-2), (1e-2, 1e-1), (1e-1, 0.9)]

    fig, axes = plt.subplots(3, 1, figsize=(8, 10))
    header = (
        f"{'method':18s} {'kind':4s} {'order':>5s} {'stable':>6s} "
        + " ".join(f"{f'dB/deg @ w/wN in [{lo:g},{hi:g}]':>28s}" for lo, hi in bands)
        + f" {'step err':>9s}"
    )
    print(f"s^{ALPHA} at T = {DT} s (Nyquist {WN:.1f} rad/s)")
    print(header)
    for name in discretize_methods():
        if name == "srid":  # integrators only (alpha in (-1, 0))
            continue
        with warnings.catch_warnings(record=True) as rec:
            warnings.simplefilter("always")
            f = foc.discretize(ALPHA, DT, method=name, **OPTIONS.get(name, {}))  # type: ignore[arg-type]
        ratio = f.frequency_response(w) / exact
        mag = 20 * np.log10(np.abs(ratio))
        ph = np.degrees(np.angle(ratio))
        cells = []
        for lo, hi in bands:
            sel = (w >= lo * WN) & (w <= hi * WN)
            cells.append(f"{np.max(np.abs(mag[sel])):12.2f} / {np.max(np.abs(ph[sel])):6.1f}")
        y = f.lfilter(np.ones(t.size))
        err = float(np.max(np.abs(y[mask] - step_exact[mask]) / step_exact[mask]))
        stable = "yes" if f.is_stable() else "NO"
        if rec:
            stable += "*"
        kind = "FIR" if f.is_fir else "IIR"
        print(
            f"{name:18s} {kind:4s} {f.order:5d} {stable:>6s} "
            + " ".join(f"{c:>28s}" for c in cells)
            + f" {err:9.2e}"
        )
        axes[0].semilogx(w / WN, mag, label=name)
        axes[1].semilogx(w / WN, ph, label=name)
        axes[2].plot(t, y, label=name)
    axes[2].plot(t, step_exact, "k--", lw=2, label="t^-0.5/Gamma(0.5)")
    axes[0].set_ylabel("magnitude error (dB)")
    axes[1].set_ylabel("phase error (deg)")
    axes[1].set_xlabel("omega / omega_Nyquist")
    for ax in axes[:2]:
        ax.set_ylim(-20, 20)
        ax.grid(True, which="both", alpha=0.3)
    axes[2].set_ylim(0, 4)
    axes[2].set_xlabel("t (s)")
    axes[2].set_ylabel("step response")
    axes[0].legend(fontsize=7, ncol=2)
    axes[0].set_title(f"Discretizations of s^{ALPHA}, T = {DT} s")
    fig.tight_layout()
    out = Path(os.environ.get("FOCONTROL_OUT", "out"))
    out.mkdir(exist_ok=True)
    fig.savefig(out / "compare_discretizations.png", dpi=120)
    print(f"wrote {out / 'compare_discretizations.png'}")


if __name__ == "__main__":
    main()
