"""A short tour of focontrol
=========================

Run with ``.venv/bin/python examples/tour.py`` (``make demo`` runs the main job,
the paper's PID^k backlash experiment, instead).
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
    OUT.mkdir(exist_ok=True)

    # Mittag-Leffler functions, accurate on the whole negative axis (Book §13.1.1)
    z = -np.linspace(0.0, 60.0, 601)
    fig, ax = plt.subplots()
    for a in (0.3, 0.5, 0.8, 1.0):
        ax.semilogy(-z, foc.mittag_leffler(z, a), label=f"E_{a}(z)")
    ax.set_xlabel("-z")
    ax.legend()
    fig.savefig(OUT / "tour_mittag_leffler.png", dpi=100)

    # Fractional derivative of sampled data, Lubich order 3 (Book §2.2.2)
    t = np.linspace(0.0, 2.0, 2001)
    d = foc.fderiv(t**2, t[1], 0.5, order=3)
    exact = 2.0 / 1.329340388179137 * t**1.5  # Gamma(3)/Gamma(2.5) t^1.5
    print(f"D^0.5 t^2 at t=2: {d[-1]:.12f} (exact {exact[-1]:.12f})")

    # An FO transfer function, its stability, margins and step response (Book §2.3, §13.2)
    G = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    print("G =", G)
    print("stable:", foc.is_stable(G))
    gm, pm, wcg, wcp = foc.margin(G)
    print(f"margins: gm={gm:.4g}, pm={pm:.4g} deg, wcg={wcg:.4g}, wcp={wcp:.4g} rad/s")
    resp = foc.step_response(G, np.linspace(0.0, 30.0, 3001))
    fig, ax = plt.subplots()
    ax.plot(resp.time, resp.outputs)
    ax.set_xlabel("t (s)")
    ax.set_title("step response of 1/(0.8s^2.2+0.5s^0.9+1)")
    fig.savefig(OUT / "tour_step.png", dpi=100)

    # An integer-order approximation of s^0.5 (Book §12.1.2)
    H = foc.oustaloup(0.5, 1e-2, 1e2, N=4)
    w = np.logspace(-2, 2, 5)
    print("|Oustaloup(jw)| / w^0.5:", np.round(np.abs(H(1j * w)) / w**0.5, 4))
    print(f"figures written to {OUT}")


if __name__ == "__main__":
    main()
