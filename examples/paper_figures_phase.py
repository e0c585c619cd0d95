"""Gain-invariant phase margin of A / s^alpha (paper Fig. 7)
=========================================================

For the loop 1 + A G(s) = 0 with G(s) = 1/s^alpha (paper eqs. (28)-(29)) the
critical point -1/A moves along the negative real axis as the gain A
changes, while the Nyquist curve of G is the straight ray of constant phase
-alpha 90 deg. Every gain therefore gives the same phase margin

    PM = 180 deg - 90 deg alpha,

only the gain-crossover frequency moves (omega_c = A^(1/alpha)). This is
the iso-damping property behind Bode's ideal loop (Book §4.2, Ch. 18). The
figure draws the Nyquist rays for three orders with the unit circle, and the
phase margin that :func:`focontrol.margin` measures on the exact response for
gains over four decades.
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


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    gains = np.logspace(-2, 2, 9)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.0, 4.4), constrained_layout=True)
    th = np.linspace(0, 2 * np.pi, 400)
    a1.plot(np.cos(th), np.sin(th), "k:", lw=0.8, label="|L| = 1")
    w = np.logspace(-3, 3, 400)
    for alpha in (0.5, 1.0, 1.5):
        G = foc.fotf(f"1/s^{alpha}")
        h = G.frequency_response(w)
        a1.plot(h.real, h.imag, label=f"1/s^{alpha}")
        pms = []
        for A in gains:
            _, pm, _, wcp = foc.margin(A * G)
            assert abs(pm - (180.0 - 90.0 * alpha)) < 1e-9
            assert abs(wcp - A ** (1.0 / alpha)) < 1e-9 * A ** (1.0 / alpha)
            pms.append(pm)
        print(f"alpha = {alpha}: PM = {pms[0]:.9f} deg for every A in [1e-2, 1e2]")
        a2.semilogx(gains, pms, "o-", label=f"alpha = {alpha}: 180 - 90 alpha")
    a1.plot(-1.0, 0.0, "r+", ms=12, mew=2)
    a1.set_xlim(-2, 2)
    a1.set_ylim(-2, 2)
    a1.set_aspect("equal")
    a1.set_xlabel("Re")
    a1.set_ylabel("Im")
    a1.set_title("Nyquist rays of 1/s^alpha")
    a1.legend(fontsize=8, loc="upper left")
    a2.set_xlabel("gain A")
    a2.set_ylabel("phase margin (deg)")
    a2.set_ylim(0, 180)
    a2.set_title("Fig. 7: phase margin of A/s^alpha")
    a2.legend(fontsize=8)
    fig.savefig(OUT / "paper_fig7_phase_margin.png", dpi=100)
    print(f"figure written to {OUT / 'paper_fig7_phase_margin.png'}")


if __name__ == "__main__":
    main()
