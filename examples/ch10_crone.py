"""
CRONE controllers of the three generations (Book §10.1)
=======================================================

First generation: C_0 s^alpha from a crossover and a phase margin.
Second generation: a constant-phase open loop over a band, compared with
Bode's ideal loop; its modulus margin is sin(alpha pi/2) (the book calls it
a gain margin, docs/errata.md E10.11). Third generation: a complex-order
template tangent to the 1 dB contour of the Nichols chart, tilted to
minimize the worst resonance over a set of plants with gain and pole
uncertainty. Finally the book's discrete benchmark (10.11)-(10.14): its
printed controller gives 1.57 dB on F_1, not <= 1 dB (docs/errata.md E10.14).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import control as ct
import matplotlib.pyplot as plt
import numpy as np
from scipy.special import sici

import focontrol as foc
from focontrol.design import crone1, crone2, crone3, ideal_loop

out = Path(os.environ.get("FOCONTROL_OUT", "out"))
out.mkdir(parents=True, exist_ok=True)


def step_from_frequency(T, t, wmax, n=8000):
    """Step response of a stable closed loop from its exact frequency response.

    y(t) = (2/pi) int_0^inf Re T(j w) sin(w t)/w dw: trapezoid on (w0, wmax) plus
    Re T(j w0) Si(w0 t) for (0, w0) (plotting accuracy).
    """
    w = np.linspace(wmax / n, wmax, n)
    re = np.real(T(w)) / w
    body = np.trapezoid(re[None, :] * np.sin(np.outer(t, w)), w, axis=1)
    return (2 / np.pi) * (body + np.real(T(w[:1]))[0] * sici(w[0] * t)[0])


# %%
# First generation on an integrator-lag plant: the margin holds at wc but
# moves with the gain, since the plant phase is not flat.
r1 = crone1("1/(s*(s+1))", 1.0, 60.0, gain_range=(0.5, 2.0))
print("CRONE 1:", r1.params, {k: round(v, 3) for k, v in r1.achieved.items()})

# %%
# Second generation: constant phase over (0.01, 100) rad/s.
G = foc.fotf("1/((s+1)*(0.1s+1))")
r2 = crone2(G, 1.0, 1.5, gain_range=(0.3, 3.0))
print("CRONE 2:", r2.message)
print({k: round(v, 4) for k, v in r2.achieved.items()})
w = np.logspace(-4, 4, 600)
L = r2.controller(1j * w) * G(1j * w)
F = ideal_loop(1.0, 1.5)(1j * w)
fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
a1.semilogx(w, 20 * np.log10(np.abs(L)), label="band-limited loop (10.4)")
a1.semilogx(w, 20 * np.log10(np.abs(F)), "--", label="ideal loop (10.2)")
a2.semilogx(w, np.degrees(np.unwrap(np.angle(L))))
a2.semilogx(w, np.degrees(np.angle(F)), "--")
a1.set_ylabel("gain (dB)")
a2.set_ylabel("phase (deg)")
a2.set_xlabel("omega (rad/s)")
a1.legend()
a1.set_title("CRONE 2: constant phase over the band")
fig.savefig(out / "ch10_crone2_bode.png", dpi=120)

# %%
# Third generation on a plant set with gain and pole uncertainty.
ps = foc.uncertain_plant(
    lambda k, p: foc.fotf(f"{k}/((s+1)*(s/{p}+1))"),
    {"k": (0.5, 2.0), "p": (3.0, 20.0)},
    nominal={"k": 1.0, "p": 8.0},
    n_grid=3,
)
r3 = crone3(ps, 2.0, 1.0)
r0 = crone3(ps, 2.0, 1.0, b=0.0)
print("CRONE 3:", r3.message)
print("real-order template:", r0.message)
for i, p in enumerate(ps.params):
    print(
        f"  plant {i} {p}: resonance {r3.achieved[f'mr_db_{i}']:.3f} dB, "
        f"PM {r3.achieved[f'pm_{i}']:.2f} deg, zeta {r3.achieved[f'zeta_{i}']:.3f}"
    )

w = np.logspace(-2, 3, 800)
fig, ax = plt.subplots(figsize=(7, 5))
th = np.radians(np.linspace(-270, -90, 400))
for m_db in (1.0, 3.0, 6.0):
    m = 10 ** (m_db / 20)
    # |L|/|1+L| = m  <=>  |L|^2 (1 - m^2) - 2 m^2 |L| cos th - m^2 = 0
    a, b, c = 1 - m**2, -2 * m**2 * np.cos(th), -(m**2)
    disc = b**2 - 4 * a * c
    ok = disc >= 0
    for sgn in (1, -1):
        g = (-b[ok] + sgn * np.sqrt(disc[ok])) / (2 * a)
        good = g > 0
        ax.plot(np.degrees(th[ok][good]), 20 * np.log10(g[good]), color="0.7", lw=0.8)
for g in ps.plants:
    H = r3.controller(1j * w) * g(1j * w)
    ax.plot(np.degrees(np.unwrap(np.angle(H))), 20 * np.log10(np.abs(H)), lw=0.9)
ax.set_xlim(-270, -90)
ax.set_ylim(-20, 20)
ax.set_xlabel("open-loop phase (deg)")
ax.set_ylabel("open-loop gain (dB)")
ax.set_title("CRONE 3 loops of the plant set, |T| = 1, 3, 6 dB contours")
fig.savefig(out / "ch10_crone3_nichols.png", dpi=120)

t = np.linspace(0, 8, 300)
fig, ax = plt.subplots(figsize=(7, 4))
for g in ps.plants:

    def T(x, g=g):
        h = r3.controller(1j * x) * g(1j * x)
        return h / (1 + h)

    ax.plot(t, step_from_frequency(T, t, 400.0), lw=0.9)
ax.set_xlabel("t (s)")
ax.set_ylabel("y")
ax.set_title("CRONE 3: step responses across the plant set")
fig.savefig(out / "ch10_crone3_steps.png", dpi=120)

# %%
# The book's discrete benchmark (10.11)-(10.14) with the printed controller.
Ts = 0.05


def plant(n4, n3, a4, a3, a2, a1):
    return ct.tf([n3, n4], [1, a1, a2, a3, a4], Ts)


Fs = [
    plant(0.50666, 0.28261, 0.88642, -1.31608, 1.58939, -1.41833),
    plant(0.18123, 0.10276, 0.89413, -1.84083, 2.20265, -1.99185),
    plant(0.10407, 0.06408, 0.87129, -1.93353, 2.31962, -2.09679),
]
C = ct.tf(
    [0.41053, -0.87043, -0.2082, 1.60318, -0.80347, -0.580113, 0.607639, -0.14614],
    [1, -0.73491, -1.68605, 1.32411, 0.58878, -0.54187, 0.10323, -0.05328],
    Ts,
)
wd = np.linspace(1e-3, math.pi / Ts, 20001)
zz = np.exp(1j * wd * Ts)
for i, Fi in enumerate(Fs, 1):
    Lz = C(zz) * Fi(zz)
    print(f"benchmark F_{i}: max |T| = {20 * np.log10(np.max(np.abs(Lz / (1 + Lz)))):.3f} dB")
