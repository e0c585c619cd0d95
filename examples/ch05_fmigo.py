"""Book Chapter 5: F-MIGO PI^lambda tuning vs ZN, AMIGO and MIGO
=============================================================

Reproduces the comparison of Tables 5.1-5.3 on the exact frequency response:
the MIGO validation (alpha = 1, Table 5.1), the FOPDT rule (5.27) against the
classical rules (Table 5.3: gains, Ms, ISE, all re-measured), the exact
F-MIGO optimization on the original plants, and the set-point / load step
responses of Fig. 5.4. Run ``.venv/bin/python examples/ch05_fmigo.py``.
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

# Book §5.4.2: processes and their FOPDT models (Table 5.2)
PLANTS = [
    ("G1", "exp(-1s)/(0.05s+1)", 1.0, 1.0, 0.09),
    ("G2", "exp(-15s)/(s+1)^3", 1.0, 16.23, 1.76),
    ("G3", "1/(s+1)^4", 1.0, 1.42, 2.90),
    ("G4", "9/((s+1)*(s^2+2s+9))", 1.0, 0.59, 0.745),
    ("G5", "1/((1+s)*(1+0.2s)*(1+0.04s)*(1+0.008s))", 1.0, 0.1436, 2.65),
    ("G6", "1/((s+1)*(0.2s+1))", 1.0, 0.105, 1.11),
]


def table_5_1() -> None:
    print("Table 5.1 (alpha = 1 is MIGO; the book's 'K_i' column is T_i = Kp/Ki)")
    print(f"{'process':>28} {'Ms':>4} {'Kp':>7} {'Ti':>7} {'omega_o':>8} {'Ms meas':>8}")
    for g in ("1/(s+1)^3", "exp(-15s)/(s+1)^3", "1/(s*(s+1)^2)", "(1-2s)/(s+1)^3"):
        for ms in (1.4, 2.0):
            r = foc.tune_fmigo(g, ms, 1.0)
            p = r.params
            print(
                f"{g:>28} {ms:4.1f} {p['Kp']:7.4f} {p['Kp'] / p['Ki']:7.4f} "
                f"{r.achieved['omega_o']:8.4f} {r.achieved['ms']:8.5f}"
            )


def table_5_3() -> list[tuple[str, str, foc.FOTF, foc.FOTF, foc.FOTF]]:
    print("\nTable 5.3 on the FOPDT models (gains, Ms and ISE re-measured exactly)")
    print(f"{'':4} {'method':>16} {'lam':>4} {'Kp':>8} {'Ki':>8} {'Ms':>6} {'ISE':>7}")
    designs = []
    for name, plant, K, L, T in PLANTS:
        rows = [
            ("F-MIGO rule", foc.fmigo_rule(K, L, T)),
            ("ZN", foc.ziegler_nichols(K, L, T)),
            ("AMIGO", foc.amigo(K, L, T)),
            ("MIGO (exact)", foc.tune_fmigo(f"{K}*exp(-{L}s)/({T}s+1)", 1.4, 1.0)),
        ]
        for label, r in rows:
            p = r.params
            print(
                f"{name:4} {label:>16} {p['lam']:4.1f} {p['Kp']:8.4f} {p['Ki']:8.4f} "
                f"{r.achieved['ms']:6.3f} {r.achieved['ise']:7.3f}"
            )
        # F-MIGO optimization on the original plant (any FOTF, not only FOPDT)
        f = foc.tune_fmigo(plant, 1.4)
        p = f.params
        print(
            f"{name:4} {'F-MIGO on G(s)':>16} {p['lam']:4.1f} {p['Kp']:8.4f} {p['Ki']:8.4f} "
            f"{f.achieved['ms']:6.3f} {f.achieved['ise']:7.3f}"
        )
        designs.append((name, plant, f.controller, rows[0][1].controller, rows[1][1].controller))
    return designs


def figure_5_4(designs: list[tuple[str, str, foc.FOTF, foc.FOTF, foc.FOTF]]) -> None:
    fig, axes = plt.subplots(2, 3, figsize=(12, 6))
    horizon = {"G1": 20.0, "G2": 150.0, "G3": 30.0, "G4": 15.0, "G5": 5.0, "G6": 5.0}
    for ax, (name, plant, c_fo, c_rule, c_zn) in zip(axes.ravel(), designs, strict=True):
        g = foc.fotf(plant)
        tf = horizon[name]
        delay = g.delay
        n = 3000
        h = tf / n if delay == 0 else delay / np.ceil(delay / (tf / n))
        t = np.arange(0.0, tf + 1e-12, h)
        curves = ((c_fo, "-", "F-MIGO on G"), (c_rule, ":", "F-MIGO rule"), (c_zn, "--", "ZN"))
        for c, style, label in curves:
            y = foc.step_response(foc.feedback(c * g), t, method="gl").outputs
            ax.plot(t, y, style, label=label)
        ax.set_title(name)
        ax.set_xlabel("t (s)")
    axes[0, 0].legend()
    fig.tight_layout()
    fig.savefig(OUT / "ch05_step_responses.png", dpi=100)


def main() -> None:
    OUT.mkdir(exist_ok=True)
    table_5_1()
    figure_5_4(table_5_3())
    print(f"\nfigures written to {OUT}")


if __name__ == "__main__":
    main()
