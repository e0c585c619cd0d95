"""Book Ch. 15: FO position control of a single-link flexible arm
===============================================================

The lumped arm of Book §15.3 (Table 15.1) with the outer FO derivative loop
designed by Bode's ideal loop (§15.5):

1. alpha = 2 phi_m/pi = 0.85 and the corrected gain
   K_c = omega_cg^(2 - alpha)/omega_0^2 (docs/errata.md E14.13); the ideal
   closed loop overshoots 4.918 % for every payload (E14.14) and only its
   time scale changes.
2. With the real inner loop M(s) = 1/(1 + 0.022 s)^2 the outer plant is type
   1, and the final controller 0.25 + 0.02 s^0.85 gives 6.46 rad/s and
   77.6 deg (E14.20).
3. Lemma 15.1: the beam's poles and zeros interlace, and the six-mode loop
   is stable for an estimator stiffness c_hat >= c (unstable below).
4. s^0.85 = s s^-0.15 implemented digitally: the printed R_d(z) has a pole
   at 1.0204 (E14.19); the regenerated filter in second-order sections is
   stable.

Run ``.venv/bin/python examples/ch15_flexible_arm.py`` (about 10 s); the
figure goes to ``$FOCONTROL_OUT`` (default ``out/``).
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import focontrol as foc
from focontrol.cases import PRINTED_RD, beam_mode_frequencies, flexible_arm, flexible_arm_study

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))

# %%
# The numbers
r = flexible_arm_study()
print(f"omega_0 = {r.omega0:.3f} rad/s (book 17.7); alpha = {r.alpha}")
print(
    f"K_c corrected = {r.kc:.5f}; printed rule wcg/w0^2 = {r.kc_printed_rule:.4f} "
    f"(book 0.02, crossover then {r.wcg_book_kc:.3f} rad/s)"
)
print(
    f"ideal loop: PM = {r.pm_ideal:.2f} deg, overshoot {r.overshoot_ideal:.3f} % "
    f"at t_n = {r.tn_peak:.4f} (book: 0)"
)
print(
    "PD (15.28) on w0^2/s^2: wcg {:.2f}, PM {:.1f}; on P(s): wcg {:.2f}, PM {:.1f}".format(
        *r.pd_ideal, *r.pd_real
    )
)
for m, w, p in r.final_real:
    print(f"0.25 + 0.02 s^0.85 on P(s), m = {m} kg: wcg {w:.2f} rad/s, PM {p:.1f} deg")
print("interlacing:", r.interlacing, "; spillover (c_hat/c, stable):", r.spillover)
print(
    f"printed R_d(z): max |pole| {r.printed_rd_max_pole:.5f}, |R_d| at 1 rad/s "
    f"{r.printed_rd_gain_1:.0f}; regenerated (SOS): max |pole| {r.rd_max_pole:.6f}, "
    f"error {100 * r.rd_max_rel_error:.2f} % over 0.1-10 rad/s; rounded to 4 decimals: "
    f"max |pole| {r.rd_rounded_max_pole:.4f}"
)

# %%
# Figures: ideal steps for the payloads, final-controller steps on P(s),
# interlacing of the beam, the printed R_d against s^-0.15
fig, ax = plt.subplots(2, 2, figsize=(11, 7.5))
t = np.linspace(0.0, 1.5, 1501)
for m in r.masses:
    a = flexible_arm(m)
    k = 0.02 * a.omega0**2
    F = foc.FOTF(k, None, [1.0, k], [1.15, 0.0])
    ax[0, 0].plot(t, np.asarray(foc.step_response(F, t).outputs), label=f"m = {m} kg")
ax[0, 0].axhline(1.04918, ls=":", color="k")
ax[0, 0].set(xlabel="t (s)", ylabel="tip angle", title="Ideal loop: 4.92 % for every payload")
ax[0, 0].legend()
re = foc.FOTF([0.25, 0.02], [0.0, 0.85], 1.0)
for m in (0.6, 1.9, 3.2):
    P = flexible_arm(m).outer_plant
    y = foc.step_response(re * P / (1 + re * P), t)
    ax[0, 1].plot(t, np.asarray(y.outputs), label=f"m = {m} kg")
ax[0, 1].set(xlabel="t (s)", ylabel="tip angle", title="0.25 + 0.02 s^0.85 with the inner loop")
ax[0, 1].legend()
mns = np.logspace(-1, 2, 25)
for i in range(4):
    ax[1, 0].semilogx(mns, [np.sqrt(beam_mode_frequencies(float(v), 4)[0][i]) for v in mns], "b-")
    ax[1, 0].semilogx(mns, [np.sqrt(beam_mode_frequencies(float(v), 4)[1][i]) for v in mns], "r--")
ax[1, 0].set(xlabel="m_n", ylabel="sqrt(omega)", title="Poles (blue) and zeros (red) interlace")
b, a = (np.asarray(v) for v in PRINTED_RD)
w = np.logspace(-2, 3, 400)
zi = np.exp(-1j * w * 0.002)
h = np.polyval(b[::-1], zi) / np.polyval(a[::-1], zi)
ax[1, 1].loglog(w, np.abs(h), label="printed R_d(z)")
ax[1, 1].loglog(w, w**-0.15, "k--", label="s^-0.15")
ax[1, 1].set(xlabel="rad/s", ylabel="|R_d|", title="The printed filter (pole at z = 1.0204)")
ax[1, 1].legend()
fig.tight_layout()
OUT.mkdir(parents=True, exist_ok=True)
fig.savefig(OUT / "ch15_flexible_arm.png", dpi=110)
print("wrote", OUT / "ch15_flexible_arm.png")
