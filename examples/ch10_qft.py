"""
QFT design of a fractional controller for an uncertain plant (Book §10.2)
=========================================================================

The liquid-level plant of Book (10.16), k e^(-5s)/(tau s + 1) with
k in [2, 9.8] and tau in [380, 1200] s (the delay L = 5 s of the figure
captions, docs/errata.md E10.15), sampled on a grid that contains the
vertices of the box. The QFT bounds of the specifications are computed on
the Nichols chart at the design frequencies; the book's controller (10.20)
is re-measured on every plant (it does not meet the printed specifications,
docs/errata.md E10.17), and :func:`focontrol.design.tune_qft` searches the
same structure (10.19) with scipy's differential evolution.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from scipy.special import sici

import focontrol as foc
from focontrol.design import FactorTF, QFTSpecs, measure_qft, qft_bounds, tune_qft
from focontrol.plot import nichols_bounds_plot

out = Path(os.environ.get("FOCONTROL_OUT", "out"))
out.mkdir(parents=True, exist_ok=True)

ps = foc.uncertain_plant(
    lambda k, tau: foc.fotf(f"{k}*exp(-5s)/({tau}s+1)"),
    {"k": (2.0, 9.8), "tau": (380.0, 1200.0)},
    nominal={"k": 3.13, "tau": 433.33},
    n_grid=3,
)
omega = [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 1.0, 10.0]
book_specs = QFTSpecs(omega=omega, wc=0.01, pm=50.0, noise=(10.0, -20.0),
                      disturbance=(0.002, -20.0))  # fmt: skip

# %%
# The book's controller (10.20), 1.8393 being the whole leading constant.
book = FactorTF(1.8393, ((1, 0.011, 1, 0, 0.96), (8.8e-5, 1, 8.096e-5, 1, 1.76),
                         (0, 1, 1 / 0.29, 1, 2)))  # fmt: skip
a = measure_qft(book, ps, book_specs)
print("(10.20):", {k: round(v, 4) for k, v in a.items()})

# %%
# With omega_cg fixed at 0.01 rad/s, the printed specifications (worst PM
# 50 deg and |S| <= -20 dB below 0.002 rad/s over the whole box) ask for a
# loop slope steeper than that phase margin allows; a 100-generation
# differential evolution finds no controller of this structure meeting
# them (best: worst PM 0.1 deg at |S| = -18.7 dB). We relax them to a worst
# PM of 30 deg and |S| <= -10 dB below 0.001 rad/s (plus |T| <= 6 dB at the
# design frequencies) and start the search from the book's parameters.
specs = QFTSpecs(omega=omega, wc=0.01, pm=30.0, noise=(10.0, -20.0),
                 disturbance=(0.001, -10.0), stability=6.0)  # fmt: skip
x0 = [1.8393, 1 / 0.011, 0.96, 8.8e-5, 0.92, 1.76, 0.29]  # (10.20) as a start
res = tune_qft(ps, specs, structure="follc", maxiter=15, seed=0, x0=x0)
print(res.message)
print({k: round(v, 4) for k, v in res.params.items()})
print({k: round(v, 4) for k, v in res.achieved.items()})

# %%
# Nichols chart: bounds at the design frequencies, templates, nominal loop.
b = qft_bounds(ps, specs)
g0 = ps.nominal_plant
fig, ax = nichols_bounds_plot(b, res.controller * g0)
ax.set_ylim(-60, 60)
ax.set_title("QFT bounds and nominal loop (L = 5 s)")
fig.savefig(out / "ch10_qft_nichols.png", dpi=120)

# %%
# Bode plot of the nominal loops, and step responses across the plant set
# computed from the exact closed-loop frequency responses.
w = np.logspace(-5, 1, 800)
fig2, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
for C, name in ((book, "(10.20)"), (res.controller, "tune_qft")):
    H = C(1j * w) * g0(1j * w)
    ax1.semilogx(w, 20 * np.log10(np.abs(H)), label=name)
    ax2.semilogx(w, np.degrees(np.unwrap(np.angle(H))), label=name)
ax1.set_ylabel("|L0| (dB)")
ax2.set_ylabel("arg L0 (deg)")
ax2.set_xlabel("omega (rad/s)")
ax1.legend()
fig2.savefig(out / "ch10_qft_bode.png", dpi=120)


def step_from_frequency(T, t, wmax, n=6000):
    """Step response of a stable closed loop from its exact frequency response.

    y(t) = (2/pi) int_0^inf Re T(j w) sin(w t)/w dw: trapezoid on (w0, wmax) plus
    Re T(j w0) Si(w0 t) for (0, w0) (plotting accuracy).
    """
    x = np.linspace(wmax / n, wmax, n)
    re = np.real(T(x)) / x
    body = np.trapezoid(re[None, :] * np.sin(np.outer(t, x)), x, axis=1)
    return (2 / np.pi) * (body + np.real(T(x[:1]))[0] * sici(x[0] * t)[0])


t = np.linspace(0, 1500, 300)
fig3, axs = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
for ax3, (C, name) in zip(axs, ((book, "(10.20)"), (res.controller, "tune_qft")), strict=True):
    for g in ps.plants:

        def T(x, g=g, C=C):
            h = C(1j * x) * g(1j * x)
            return h / (1 + h)

        ax3.plot(t, step_from_frequency(T, t, 2.0), lw=0.8)
    ax3.set_title(f"{name}: steps over the plant set")
    ax3.set_xlabel("t (s)")
axs[0].set_ylabel("y")
fig3.savefig(out / "ch10_qft_steps.png", dpi=120)
