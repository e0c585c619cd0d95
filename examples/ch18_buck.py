"""
FO control of a DC/DC buck converter (Book Ch. 18)
==================================================

The converter of Book §18.2 (L = 3.24 mH, C = 48 uF, R = 117 ohm,
V_g = 20 V, symmetric PWM at 2 kHz). Its printed sampled model (18.15) is
e^(AT) only with an inductor resistance of 0.136 ohm (docs/errata.md
E18.2). On the printed G(z) and its w-plane factorization G = A G_mp, four
Bode-ideal-loop compensators (D_o, the Smith predictor D_1, the phase-lag
D_2 and the discrete D(z), Book §18.3) are designed and implemented with
CFE + Tustin of order 5; the four sliding surfaces of Table 18.1 follow,
with their existence bounds under both readings of the fractional
derivative of v_r. All eight loops are simulated at the switch level with
the reference v_r = 10 V (the book does not state it, E18.12).
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from focontrol.cases import (
    TABLE_18_1,
    buck_converter,
    buck_linear_designs,
    existence_region,
    fit_inductor_resistance,
    printed_state_matrix,
    simulate_buck,
    sliding_dynamics,
)

out = Path(os.environ.get("FOCONTROL_OUT", "out"))
out.mkdir(parents=True, exist_ok=True)

# %%
# Models: e^(AT) with R_L = 0 against the printed (18.15)
# --------------------------------------------------------
model = buck_converter()
print("fitted R_L =", round(fit_inductor_resistance(), 5), "ohm")
print("e^(AT), R_L = 0   :", buck_converter(R_L=0.0).Phi.round(4).tolist())
print("e^(AT), fitted R_L:", model.Phi.round(4).tolist())
print("printed (18.15)   :", printed_state_matrix().tolist())
print("w-plane b =", model.b_w, " a =", model.a_w)

# %%
# The four linear designs: design loops and digital loops
# -------------------------------------------------------
r = buck_linear_designs(model)
print(f"all-pass phase at 1360 rad/s: {r.allpass_phase:.3f} deg; phi'_m = {r.phi_m_lag:.2f} deg")
designs = (r.D_o, r.D_1, r.D_2, r.D_z)
for d in designs:
    print(
        f"{d.name}: K_c = {d.K_c:g}, lambda = {d.lam:g}; design PM {d.pm_w:.2f} deg at "
        f"{d.wc_w:.1f} rad/s; digital (CFE+Tustin 5) PM {d.pm_z:.2f} deg at {d.wc_z:.1f} rad/s"
    )

w = np.geomspace(10.0, 0.999 * np.pi / model.params.T, 600)
fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
for d in designs:
    h = d.loop.frequency_response(w)
    ax1.semilogx(w, 20 * np.log10(np.abs(h)), label=d.name)
    ax2.semilogx(w, np.degrees(np.unwrap(np.angle(h))))
ax1.axhline(0.0, color="k", lw=0.5)
ax2.axhline(-180.0, color="k", lw=0.5)
ax1.set_ylabel("|D G| (dB)")
ax2.set_ylabel("phase (deg)")
ax2.set_xlabel("omega (rad/s)")
ax1.legend()
ax1.set_title("Digital loops D(z) G(z) (cf. Book Fig. 18.8)")
fig.tight_layout()
fig.savefig(out / "ch18_buck_bode.png", dpi=100)

# %%
# Linear loops at the PWM level
# -----------------------------
fig, ax = plt.subplots(figsize=(7, 4))
for d in designs:
    s = simulate_buck(d, model=model, t_end=0.03, substeps=20)
    ax.plot(1e3 * s.t_fine, s.v_c_fine, label=f"{d.name} ({s.message})")
ax.set_xlabel("t (ms)")
ax.set_ylabel("v_c (V)")
ax.set_title("Start-up to v_r = 10 V, linear designs (cf. Book Fig. 18.9)")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "ch18_buck_linear_steps.png", dpi=100)

# %%
# Sliding surfaces: dynamics, existence bounds, simulation
# --------------------------------------------------------
for key, surf in TABLE_18_1.items():
    print(key, "sliding dynamics:", sliding_dynamics(surf, model))
    for reading in ("caputo", "rl"):
        for b in existence_region(surf, v_r=10.0, reading=reading, model=model):
            print(
                f"   {reading:6s} {b.name:17s} value {b.value:.4g} < bound "
                f"[{b.bound.min():.4g}, {b.bound.max():.4g}]: {b.holds}"
            )

fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
for key, surf in TABLE_18_1.items():
    s = simulate_buck(surf, model=model, t_end=0.1)
    ax1.plot(1e3 * s.t, s.v_c, label=key)
    ax2.plot(1e3 * s.t, s.i_L)
eq = simulate_buck(TABLE_18_1["PI"], model=model, t_end=0.1, law="equivalent")
ax1.plot(1e3 * eq.t, eq.v_c, "k:", lw=0.8, label="PI, sampled (18.37)")
ax1.set_ylabel("v_c (V)")
ax2.set_ylabel("i_L (A)")
ax2.set_xlabel("t (ms)")
ax1.legend(fontsize=8)
ax1.set_title("Sliding surfaces of Table 18.1 at 2 kHz (cf. Book Fig. 18.10)")
fig.tight_layout()
fig.savefig(out / "ch18_buck_sliding.png", dpi=100)
