"""Book §11.1: integer and fractional sliding-mode control of the double integrator
================================================================================

The double integrator y'' = u, y(0) = 3, y'(0) = 0, under the switched-gain
law (11.4) (Fig. 11.2), the relay on S = m y + y' (Fig. 11.3), the law
(11.11) (Fig. 11.4) and the fractional law (11.16) on the fractional
switching function (11.12) (Fig. 11.5, alpha = 0.2, beta = 0.4, rho = 1.8),
with the fractional operators realized by the book's 5th-order Oustaloup
filter on [1e-2, 1e2] rad/s and by the exact memory; then sign, saturation
and smooth switching. Reaching time, chattering amplitude and tracking error
are printed side by side. Run ``.venv/bin/python examples/ch11_smc.py``.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from focontrol.nonlinear import (
    fractional_reaching_time,
    integer_reaching_time,
    simulate_smc,
)

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))
OUT.mkdir(parents=True, exist_ok=True)

# %%
# The runs (h = 1 ms, 10 s)
runs = {
    "(11.4) vsc, Fig. 11.2": simulate_smc("vsc"),
    "relay m=0.5, Fig. 11.3": simulate_smc("relay", m=0.5),
    "relay m=1": simulate_smc("relay", m=1.0),
    "relay m=2": simulate_smc("relay", m=2.0),
    "(11.11), Fig. 11.4": simulate_smc("integer"),
    "(11.16) Oustaloup, Fig. 11.5": simulate_smc("fractional"),
    "(11.16) exact memory": simulate_smc("fractional", operator="exact"),
    "(11.16) sat, layer 0.05": simulate_smc("fractional", switching="sat"),
    "(11.16) smooth, 0.05": simulate_smc("fractional", switching="smooth"),
    "(11.11) sat, layer 0.05": simulate_smc("integer", switching="sat"),
}
print(f"{'run':32} {'t_reach':>8} {'chatter':>9} {'max|S|':>9} {'max|y|':>9} {'ISE':>7}")
for name, r in runs.items():
    tr = "-" if r.reaching_time is None else f"{r.reaching_time:.4f}"
    err = r.tracking_error
    print(f"{name:32} {tr:>8} {r.chattering:9.3g} {r.s_band:9.3g} {err:9.3g} {r.ise:7.3f}")
print(f"closed forms: (11.11) t_reach = ln 11 = {integer_reaching_time(3.0, 1.0, 0.3):.4f} s,")
print(f"              (11.16) first reach = {fractional_reaching_time(3.0, 1.8, 0.2, 0.4):.4f} s")

# %%
# Figures 11.2-11.5: phase portraits, outputs and control signals
fig, ax = plt.subplots(3, 4, figsize=(16, 10))
groups = [
    ("Fig. 11.2 (11.4)", ["(11.4) vsc, Fig. 11.2"]),
    ("Fig. 11.3 relay", ["relay m=0.5, Fig. 11.3", "relay m=1", "relay m=2"]),
    ("Fig. 11.4 (11.11)", ["(11.11), Fig. 11.4", "(11.11) sat, layer 0.05"]),
    ("Fig. 11.5 (11.16)", ["(11.16) Oustaloup, Fig. 11.5", "(11.16) exact memory",
                           "(11.16) sat, layer 0.05"]),
]  # fmt: skip
for j, (title, names) in enumerate(groups):
    for name in names:
        r = runs[name]
        ax[0, j].plot(r.y, r.yd, lw=0.8, label=name)
        ax[1, j].plot(r.t, r.y, lw=0.8)
        ax[2, j].plot(r.t, r.u, lw=0.5)
    ax[0, j].set(title=title, xlabel="y", ylabel="dy/dt")
    ax[0, j].legend(fontsize=6)
    ax[1, j].set(xlabel="t [s]", ylabel="y")
    ax[2, j].set(xlabel="t [s]", ylabel="u")
fig.tight_layout()
fig.savefig(OUT / "ch11_smc.png", dpi=100)
