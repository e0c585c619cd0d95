"""Book §11.3: Clegg, generalized and fractional reset integrators
===============================================================

The three reset integrators of Book §11.3 as simulation blocks: the output
waveforms for a sinusoidal input (Figs. 11.14, 11.15, 11.18), the phase of
the describing function against theta (Fig. 11.16, lag 0 to 51.76 deg) and
against alpha (Fig. 11.20, 0 to 74.7 deg), each measured on the simulated
periodic response and compared with the closed forms (11.42), (11.45) and
(11.49). Run ``.venv/bin/python examples/ch11_reset.py``.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import control
import matplotlib.pyplot as plt
import numpy as np

from focontrol.nonlinear import (
    GRI_MAX_LAG_DEG,
    GRI_MAX_LAG_THETA,
    clegg_df,
    clegg_integrator,
    describing_function,
    fractional_reset_df,
    generalized_reset_df,
    reset_response,
)

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))
OUT.mkdir(parents=True, exist_ok=True)

# %%
# Clegg integrator: the block in a python-control simulation (Fig. 11.14)
dt = 0.01
t = np.arange(0.0, 4 * np.pi, dt)
x = np.sin(t)
y = np.asarray(control.input_output_response(clegg_integrator(dt), t, x).outputs)
n_meas = describing_function("clegg", 1.0)
for label, n in (("closed form", clegg_df(1.0)), ("measured", n_meas)):
    print(f"Clegg DF, {label:11}: |N| = {abs(n):.5f}/w, arg N = {np.degrees(np.angle(n)):.3f} deg")

fig, ax = plt.subplots(1, 3, figsize=(13, 3.6))
ax[0].plot(t, x, label="x = sin t")
ax[0].plot(t, y, label="Clegg output")
for th in (np.pi / 16, np.pi / 8, np.pi / 4):
    ax[0].plot(
        t, reset_response(t, x, "generalized", theta=th).y, lw=0.8, label=f"GRI theta={th:.2f}"
    )
ax[0].set(xlabel="t [s]", title="Figs. 11.14-11.15")
ax[0].legend(fontsize=7)

# %%
# Generalized reset integrator: lag against theta (Fig. 11.16)
th = np.linspace(-np.pi / 2 + 1e-3, np.pi / 2 - 1e-3, 181)
lag = [-np.degrees(np.angle(generalized_reset_df(1.0, v))) for v in th]
th_s = np.linspace(-1.5, 1.5, 9)
lag_s = [
    -np.degrees(np.angle(describing_function("generalized", 1.0, theta=v, samples_per_period=200)))
    for v in th_s
]
ax[1].plot(th, lag, label="(11.45)")
ax[1].plot(th_s, lag_s, "o", label="simulated")
ax[1].axhline(GRI_MAX_LAG_DEG, ls=":", c="k")
ax[1].set(xlabel="theta [rad]", ylabel="phase lag [deg]", title="Fig. 11.16")
ax[1].legend(fontsize=7)
print(f"GRI: maximum lag {GRI_MAX_LAG_DEG:.2f} deg at theta = {GRI_MAX_LAG_THETA:.4f} rad")

# %%
# Fractional reset integrator: lag against alpha (Fig. 11.20), Oustaloup N = 5 on [1e-2, 1e2]
al = np.linspace(0.02, 1.5, 75)
ax[2].plot(
    al, [-np.degrees(np.angle(fractional_reset_df(1.0, a))) for a in al], label="(11.49)-(11.50)"
)
al_s = [0.25, 0.5, 0.75, 1.0, 1.25, 1.5]
lag_f = [-np.degrees(np.angle(describing_function("fractional", 1.0, alpha=a))) for a in al_s]
ax[2].plot(al_s, lag_f, "o", label="simulated (Oustaloup)")
ax[2].set(xlabel="alpha", ylabel="phase lag [deg]", title="Fig. 11.20")
ax[2].legend(fontsize=7)
for a, v in zip(al_s, lag_f, strict=True):
    ref = -np.degrees(np.angle(fractional_reset_df(1.0, a)))
    print(f"FRI alpha={a:.2f}: lag (11.50) {ref:6.2f} deg, simulated {v:6.2f} deg")
fig.tight_layout()
fig.savefig(OUT / "ch11_reset.png", dpi=100)
