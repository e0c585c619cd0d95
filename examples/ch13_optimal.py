"""Book §13.4: optimal PID and PI^lambda D^mu by simulation
========================================================

Example 21 (G = 1/(s+1)^5): the ISE-optimal PID (checked against the exact
ISE by Parseval), the finite-time ITAE PID with and without |u| <= 3 for a
few horizons t_f (Table 13.1), and Example 24's FOPID under |u| <= 2, with a
progress callback. Run ``.venv/bin/python examples/ch13_optimal.py`` (about
a minute).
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
G = foc.fotf("1/(s+1)^5")


def gains(r: foc.TuningResult) -> str:
    p = r.params
    s = f"Kp={p['Kp']:.4f} Ki={p['Ki']:.4f} Kd={p['Kd']:.4f}"
    if p["lam"] != 1.0 or p["mu"] != 1.0:
        s += f" lam={p['lam']:.4f} mu={p['mu']:.4f}"
    return s


def main() -> None:
    OUT.mkdir(exist_ok=True)

    def progress(p: foc.OptimizationProgress) -> None:
        if p.nfev % 100 == 0:
            print(f"    ... {p.nfev} simulations, best {p.best_cost:.5g}")

    r_ise = foc.tune_optimal(G, "pid", "ise", tfinal=40.0, dt=0.04)
    print(
        f"ISE-optimal PID: {gains(r_ise)}, ISE = {r_ise.achieved['ise']:.5f} "
        "(book 1.5644 + 0.6751/s + 4.6666 s)"
    )

    print("\nFT-ITAE PID, |u| <= 3 (Table 13.1) and unconstrained")
    print(f"{'t_f':>4} {'limits':>8} {'Kp':>8} {'Ki':>8} {'Kd':>8} {'FT-ITAE':>9}")
    designs = {}
    for tf in (15.0, 30.0, 45.0):
        for lims in ((-3.0, 3.0), None):
            r = foc.tune_optimal(G, "pid", "ft-itae", tfinal=tf, dt=0.02, u_limits=lims)
            p = r.params
            print(
                f"{tf:4.0f} {'|u|<=3' if lims else 'none':>8} {p['Kp']:8.4f} {p['Ki']:8.4f} "
                f"{p['Kd']:8.4f} {r.achieved['ft-itae']:9.4f}"
            )
            designs[(tf, lims is not None)] = r

    print("\nExample 24: FOPID, ITAE over [0, 15], |u| <= 2")
    book = [0.1138, 0.5557, 2.1543, 0.7807, 0.6057]
    r_fo = foc.tune_optimal(
        G, "fopid", "itae", tfinal=15.0, dt=0.03, u_limits=(-2.0, 2.0), x0=book, callback=progress
    )
    print(f"  {gains(r_fo)}, ITAE = {r_fo.achieved['itae']:.5f}; {r_fo.message}")
    r_pid = foc.tune_optimal(G, "pid", "itae", tfinal=15.0, dt=0.03, u_limits=(-2.0, 2.0))
    print(f"  PID for comparison: {gains(r_pid)}, ITAE = {r_pid.achieved['itae']:.5f}")

    t = np.linspace(0.0, 30.0, 3001)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, r in (
        ("ISE PID", r_ise),
        ("FT-ITAE PID (t_f=30)", designs[(30.0, False)]),
        ("FT-ITAE PID |u|<=3 (linear sim.)", designs[(30.0, True)]),
        ("FOPID (Ex. 24, linear sim.)", r_fo),
    ):
        y = foc.step_response(foc.feedback(r.controller * G), t, method="gl", order=2).outputs
        ax.plot(t, y, label=label)
    ax.set_xlabel("t (s)")
    ax.set_title("Book Fig. 13.18 / 13.23: closed-loop steps, G = 1/(s+1)^5")
    ax.legend()
    fig.tight_layout()
    fig.savefig(OUT / "ch13_optimal.png", dpi=100)
    print(f"\nfigure written to {OUT / 'ch13_optimal.png'}")


if __name__ == "__main__":
    main()
