"""Stable regions in the sigma = s^alpha plane (paper Fig. 6, corrected)
=====================================================================

A commensurate characteristic equation (paper eq. (26))

    (s^alpha)^n + a_{n-1} (s^alpha)^{n-1} + ... + a_1 s^alpha + a_0 = 0

becomes the ordinary polynomial (27) in sigma = s^alpha. The paper states the
stability condition with both inequalities reversed; the correct criterion
(Matignon, Book §2.3.2) is

    stable  <=>  every root sigma_i satisfies |arg sigma_i| > alpha pi / 2.

Roots with |arg sigma_i| > alpha pi have no image on the principal Riemann
sheet (-pi < arg s < pi): they are not poles of the system at all. The
figure shades, for alpha = 0.5, the unstable sector, the stable sector that
maps to the left half s-plane, and the sector without a principal-sheet
image; the stable region is larger than the integer-order left half plane,
which is the paper's qualitative (and correct) conclusion.

The roots of three example polynomials are drawn and the verdict of
:func:`focontrol.stability` is printed next to the sector test.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import focontrol as foc

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))


def sector(ax: object, a0: float, a1: float, radius: float, **style: object) -> None:
    """Shade the sector a0 <= arg sigma <= a1 up to ``radius``."""
    th = np.linspace(a0, a1, 100)
    xs = np.concatenate([[0.0], radius * np.cos(th), [0.0]])
    ys = np.concatenate([[0.0], radius * np.sin(th), [0.0]])
    ax.fill(xs, ys, **style)  # type: ignore[attr-defined]


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    alpha = 0.5
    models = {
        "stable: s - 0.6 s^0.5 + 1.09": "1/(s - 0.6s^0.5 + 1.09)",
        "unstable: s - 1.6 s^0.5 + 1": "1/(s - 1.6s^0.5 + 1)",
        "no pole at all: s^0.5 + 1": "1/(s^0.5 + 1)",
    }
    fig, ax = plt.subplots(figsize=(6.0, 6.0), constrained_layout=True)
    R = 2.0
    half = alpha * math.pi / 2
    sector(ax, -half, half, R, color="tab:red", alpha=0.25, label="unstable: |arg| < alpha pi/2")
    sector(ax, half, alpha * math.pi, R, color="tab:green", alpha=0.25,
           label="stable: alpha pi/2 < |arg| < alpha pi")
    sector(ax, -alpha * math.pi, -half, R, color="tab:green", alpha=0.25)
    sector(ax, alpha * math.pi, 2 * math.pi - alpha * math.pi, R, color="0.8", alpha=0.5,
           label="no principal-sheet image: |arg| > alpha pi")
    for (label, text), marker in zip(models.items(), ("o", "x", "s"), strict=True):
        G = foc.fotf(text)
        report = foc.stability(G)
        sigma = report.roots
        by_sector = bool(np.all(np.abs(np.angle(sigma)) > half))
        assert by_sector == report.stable
        print(f"{label}: sector test {'stable' if by_sector else 'unstable'}; "
              f"foc.stability: {report.message}")
        ax.plot(sigma.real, sigma.imag, marker, ms=9, mew=2, label=label)
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlim(-R, R)
    ax.set_ylim(-R, R)
    ax.set_aspect("equal")
    ax.set_xlabel("Re sigma")
    ax.set_ylabel("Im sigma")
    ax.set_title("Fig. 6 (corrected): stable region in the sigma = s^0.5 plane")
    ax.legend(loc="lower left", fontsize=8)
    fig.savefig(OUT / "paper_fig6_sigma_plane.png", dpi=100)
    print(f"figure written to {OUT / 'paper_fig6_sigma_plane.png'}")


if __name__ == "__main__":
    main()
