"""Book §11.2: model-reference adaptive control with fractional MIT rules
======================================================================

The first-order MRAC of Fig. 11.8 with the integer and the alpha = 1.25
adjustment rule; the feed-forward gain adaptation of Figs. 11.10-11.11
against the frozen-coefficient analysis (instability above u_c0 = 3.162 at
alpha = 1 and above 3.94 at alpha = 0.75, so the book's u_c = 5 case
diverges); and the fractional reference model of Fig. 11.12. Run
``.venv/bin/python examples/ch11_mrac.py``.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from focontrol.nonlinear import (
    mit_feedforward,
    mit_fractional_model,
    mit_frozen_stability,
    mit_threshold,
    mrac_first_order,
)

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))
OUT.mkdir(parents=True, exist_ok=True)
fig, ax = plt.subplots(2, 3, figsize=(14, 7))

# %%
# Fig. 11.8: a = 1, b = 0.5, a_m = b_m = 2, gamma = 3, square-wave u_c
for k, alpha in enumerate((1.0, 1.25)):
    r = mrac_first_order(alpha=alpha, t_final=100.0, h=0.02)
    ax[0, 0].plot(r.t, r.theta[0], f"C{k}", label=f"theta_1, alpha={alpha}")
    ax[0, 0].plot(r.t, r.theta[1], f"C{k}--", label=f"theta_2, alpha={alpha}")
    print(f"Fig. 11.8 alpha={alpha}: theta(100) = {r.theta[:, -1].round(3)} (ideal 4, 2)")
ax[0, 0].set(xlabel="t [s]", title="Fig. 11.8: first-order MRAC")
ax[0, 0].legend(fontsize=7)

# %%
# Frozen-coefficient thresholds (11.37) and the fractional rule (11.38)
for alpha in (1.0, 0.75):
    s = mit_frozen_stability(1.0, 1.0, 1.0, 0.1, 5.0, alpha)
    print(f"alpha={alpha}: K* = {s.loop_gain_max:.4f}, u_c0 max = {s.uc_max:.4f}", end=", ")
    print(f"u_c0 = 5 stable: {s.stable}")
al = np.linspace(0.1, 1.0, 46)
ax[1, 0].semilogy(al, [np.sqrt(mit_threshold(1.0, 1.0, a)[0] / 0.1) for a in al])
ax[1, 0].axhline(5.0, ls=":", c="k")
ax[1, 0].set(xlabel="alpha", ylabel="largest stable u_c0", title="gamma = 0.1, a1 = a2 = 1")

# %%
# Figs. 11.10-11.11: the MIT rule at alpha = 1 and 0.75 (step references)
for j, (alpha, ucs) in enumerate(((1.0, (0.1, 1.0, 3.5)), (0.75, (0.1, 1.0, 3.5, 5.0)))):
    for uc in ucs:
        r = mit_feedforward(uc, alpha, t_final=120.0, h=0.05)
        ok = "diverges" if r.diverged else "bounded"
        ax[0, 1 + j].plot(r.t, r.y / uc, label=f"u_c={uc} ({ok})")
        print(f"alpha={alpha} u_c={uc}: success={r.success} diverged={r.diverged}: {r.message}")
    ax[0, 1 + j].set(
        ylim=(-1, 3), xlabel="t [s]", ylabel="y / u_c", title=f"MIT rule, alpha={alpha}"
    )
    ax[0, 1 + j].legend(fontsize=7)

# %%
# Fig. 11.12: fractional reference model 1/(s^0.25 + 1), plant 1/(s + 1)
for gamma, alpha in ((0.2, 1.0), (15.0, 0.25)):
    r = mit_fractional_model(gamma, alpha, h=0.02)
    rms = float(np.sqrt(np.mean(r.e**2)))
    ax[1, 1].plot(r.t, r.y, label=f"y, (gamma, alpha)=({gamma}, {alpha}), rms e={rms:.3f}")
    print(f"Fig. 11.12 (gamma, alpha)=({gamma}, {alpha}): rms error {rms:.4f}", end=", ")
    print(f"max {np.abs(r.e).max():.3f}")
ax[1, 1].plot(r.t, r.ym, "k:", label="y_m")
ax[1, 1].set(xlabel="t [s]", title="Fig. 11.12: fractional reference model")
ax[1, 1].legend(fontsize=7)
ax[1, 2].axis("off")
fig.tight_layout()
fig.savefig(OUT / "ch11_mrac.png", dpi=100)
