"""Book Chapter 6: PD^mu for motion systems, iso-damping
=====================================================

Solves the book's two designs exactly (Sections 6.4 and 6.5), prints the
re-measured specifications, and reproduces Figs. 6.3-6.6: unit steps and
ramps under +-20 % gain changes with the PD^mu controller, the ITAE-optimal P
controller K = 1/(2 tau) and the ITAE PI (for the form Kp + Ki/s; see
docs/errata.md, Chapter 6). Run ``.venv/bin/python examples/ch06_fopd_motion.py``.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import focontrol as foc

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))


def itae_pi(tau: float) -> foc.FOTF:
    """ITAE ramp-optimal PI Kp + Ki/s for 1/(s(tau s + 1)) (Dorf & Bishop)."""
    wn = 1.0 / (1.75 * tau)
    return foc.fopi(3.25 * tau * wn**2, tau * wn**3)


def main() -> None:
    OUT.mkdir(exist_ok=True)
    print(f"{'case':>12} {'mu':>8} {'Kd':>8} {'Kp':>8} {'PM':>8} {'wc':>8} {'flat':>10}")
    for name, tau, wc, book in (
        ("sim. 6.4", 0.05, 60.0, "0.86 / 0.053 / 84.89"),
        ("exp. 6.5", 0.4, 10.0, "0.844 / 0.368 / 13.86"),
    ):
        r = foc.tune_fopd_motion(1.0, tau, wc, 70.0)
        p, a = r.params, r.achieved
        print(
            f"{name:>12} {p['mu']:8.4f} {p['Kd']:8.5f} {p['Kp']:8.3f} {a['pm']:8.3f} "
            f"{a['wcp']:8.3f} {a['flatness']:10.2e}   (book {book})"
        )

    tau = 0.05
    g = foc.fotf(f"1/(s*({tau}s+1))")
    c_pd = foc.tune_fopd_motion(1.0, tau, 60.0, 70.0).controller
    c_p = foc.fotf(str(1 / (2 * tau)))
    c_pi = itae_pi(tau)
    print(f"\nITAE PI for tau = {tau}: {c_pi}")
    t = np.linspace(0.0, 0.6, 3001)
    ramp = t.copy()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    print(f"\n{'controller':>10} {'gain':>5} {'overshoot %':>12}")
    for col, (label, c) in enumerate((("P (ITAE)", c_p), ("PD^mu", c_pd))):
        for k in (0.8, 1.0, 1.2):
            T = foc.feedback(k * c * g)
            y = foc.step_response(T, t, method="gl", order=2).outputs
            axes[0, col].plot(t, y, label=f"{k:.1f} K")
            print(f"{label:>10} {k:5.1f} {100 * (np.max(y) - 1):12.2f}")
        axes[0, col].set_title(f"step, {label}, gain x0.8/1/1.2")
        axes[0, col].legend()
    for col, (label, c) in enumerate((("PI (ITAE)", c_pi), ("PD^mu", c_pd))):
        for k in (0.8, 1.0, 1.2):
            T = foc.feedback(k * c * g)
            y = foc.forced_response(T, t, ramp).outputs
            axes[1, col].plot(t, y - ramp, label=f"{k:.1f} K")
        axes[1, col].set_title(f"ramp tracking error, {label}")
        axes[1, col].legend()
    for ax in axes.ravel():
        ax.set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(OUT / "ch06_iso_damping.png", dpi=100)
    print(f"\nfigure written to {OUT / 'ch06_iso_damping.png'}")


if __name__ == "__main__":
    main()
