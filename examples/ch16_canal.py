"""Book Ch. 16: FO control of hydraulic canals
=============================================

The laboratory canal (Book §16.2-§16.5) and the pool PK8 of the Aragon
Imperial Main Canal (Book §16.8-§16.9):

1. FPI, PI and PID designs from w_cg = 0.2 rad/s and phi_m = 60 deg with the
   largest gain margin (Fig. 16.9 recomputed), and Table 16.1 reproduced:
   the printed controllers sampled at T = 0.1 s with a ZOH and
   full-memory Grünwald-Letnikov operators (docs/errata.md E14.26).
2. The experimental GL memory N = 500 removes the FPI's integral action:
   the step stalls at 0.853.
3. The Smith-predictor family of PK8 with its delay limits tau_hat, and the
   printed SP-PID, whose tau_hat is 699.5 s and not 1410 s
   (docs/errata.md E14.28).

Run ``.venv/bin/python examples/ch16_canal.py`` (about 25 s); the figure
goes to ``$FOCONTROL_OUT`` (default ``out/``).
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import focontrol as foc
from focontrol.cases import lab_canal, lab_canal_study, pk8_canal_study, simulate_canal_loop
from focontrol.design import tune_fopi_margins

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))
PI = ((3.62, 0.0), (0.2, -1.0))  # 0.2 (1 + 18.1 s)/s
FPI = ((2.0, -0.37), (3.2, 0.63))  # 2 (1 + 1.6 s)/s^0.37, (16.16)

# %%
# Laboratory canal: designs and Table 16.1
lab = lab_canal_study()
print(
    f"FPI: lam* = {lab.lam:.3f}, Kp = {lab.fpi_kp:.4f}, Ki = {lab.fpi_ki:.4f}, "
    f"GM = {lab.fpi_gm:.3f} at {lab.fpi_wcg:.3f} rad/s   (book 0.37, 3.2, 2, 3.1, 0.54)"
)
print(
    f"PI : Kp = {lab.pi_kp:.4f}, Ki = {lab.pi_ki:.4f}, GM = {lab.pi_gm:.3f} "
    f"at {lab.pi_wcg:.4f} rad/s   (book 3.62, 0.2, 2.4, 0.47)"
)
print(
    f"PID: Kp = {lab.pid_kp:.3f}, Ki = {lab.pid_ki:.3f}, Kd = {lab.pid_kd:.3f}, "
    f"GM = {lab.pid_gm:.3f} at {lab.pid_wcg:.3f}   (book 3.67, 0.37, 4.18, 3.1, 0.645)"
)
print(f"noise at pi/T: FPI {lab.noise_db_fpi:.2f} dB, PID {lab.noise_db_pid:.2f} dB")
print("Table 16.1 (min gain / nominal / max gain), s:")
print("  PI     ", " / ".join(f"{v:.2f}" for v in lab.settling_pi), "  (book 79.4 / 28.4 / 71.6)")
print(
    "  FPI-PI ", " / ".join(f"{v:.2f}" for v in lab.settling_fpi_pi), "  (book 56.1 / 28.4 / 25.1)"
)
print("  FPI-PI, N = 500", " / ".join(f"{v:.1f}" for v in lab.settling_fpi_pi_n500))
print(
    "  FPI alone at 500 s, N = 500:",
    " / ".join(f"{v:.3f}" for v in lab.final_fpi_n500),
    "; full memory:",
    " / ".join(f"{v:.3f}" for v in lab.final_fpi_full),
)

# %%
# Smith predictors on PK8
pk = pk8_canal_study()
print(
    f"SP-PI  {pk.sp_pi_kp:.4f} + {pk.sp_pi_ki:.6f}/s: tau_hat {pk.sp_pi_tau_hat:.1f} s, "
    f"overshoot {pk.sp_pi_overshoot:.2f} %, settling {pk.sp_pi_settling:.0f} s, "
    f"u_max {pk.sp_pi_u_max:.3f}   (book 1230, 15.2, 2615, 2.46)"
)
print(
    f"SP-FI  lam {pk.sp_fi_lam:.4f}, Ki {pk.sp_fi_ki:.4f}; printed SP-FI-M: tau_hat "
    f"{pk.sp_fi_m_tau_hat:.1f} s, overshoot {pk.sp_fi_m_overshoot:.2f} %, settling "
    f"{pk.sp_fi_m_settling:.0f} s, u_max {pk.sp_fi_m_u_max:.3f}   (book 1408, 8.3, 1980, 2.36)"
)
print(
    f"SP-FPI-M printed: tau_hat {pk.sp_fpi_m_tau_hat:.1f} s, overshoot "
    f"{pk.sp_fpi_m_overshoot:.2f} %, settling {pk.sp_fpi_m_settling:.0f} s (book 1450, 8.3, "
    "1871: not reproduced)"
)
print(
    "SP-PID printed: imaginary-axis crossings at tau =",
    ", ".join(f"{c:.1f}" for c in pk.sp_pid_crossings if c < 800),
    "s ...; RHP roots",
    dict(pk.sp_pid_rhp_roots),
    f"; tau_hat = {pk.sp_pid_tau_hat:.1f} s (book 1410)",
)

# %%
# Figures: GM(lam) (Fig. 16.9), Table 16.1 responses, N = 500 stall, tau_hat(lam)
lams = np.linspace(0.05, 1.0, 20)
g = lab_canal().nominal
gms = [tune_fopi_margins(g, 0.2, 60.0, lam=float(v)).achieved["gm"] for v in lams]
fig, ax = plt.subplots(2, 2, figsize=(11, 7.5))
ax[0, 0].plot(lams, gms, "o-")
ax[0, 0].set(xlabel="lambda", ylabel="gain margin", title="FPI gain margin (Fig. 16.9)")
lc = lab_canal()
for name, q in (("min gain", lc.extremes[0][1]), ("nominal", g), ("max gain", lc.extremes[1][1])):
    r1 = simulate_canal_loop(q, FPI, eta=0.02, horizon=150.0)
    ax[0, 1].plot(r1.time, r1.outputs[0], label=f"FPI-PI, {name}")
    r2 = simulate_canal_loop(q, PI, horizon=150.0)
    ax[0, 1].plot(r2.time, r2.outputs[0], "--", label=f"PI, {name}")
ax[0, 1].set(xlabel="t (s)", ylabel="level", title="Table 16.1 loops (T = 0.1 s, ZOH)")
ax[0, 1].legend(fontsize=7)
full = simulate_canal_loop(g, FPI, horizon=500.0)
short = simulate_canal_loop(g, FPI, memory=500, horizon=500.0)
ax[1, 0].plot(full.time, full.outputs[0], label="full memory")
ax[1, 0].plot(short.time, short.outputs[0], label="N = 500 (stalls at 0.853)")
ax[1, 0].axhline(1.0, color="k", lw=0.5)
ax[1, 0].set(xlabel="t (s)", ylabel="level", title="FPI without PI factor, nominal plant")
ax[1, 0].legend()
lc_, tc_ = zip(*pk.tau_hat_curve, strict=True)
ax[1, 1].plot(lc_, tc_, "o-")
ax[1, 1].set(xlabel="lambda", ylabel="tau_hat (s)", title="SP-FPI delay limit (Fig. 16.34)")
fig.tight_layout()
OUT.mkdir(parents=True, exist_ok=True)
fig.savefig(OUT / "ch16_canal.png", dpi=110)
print("wrote", OUT / "ch16_canal.png", "; focontrol", foc.__version__)
