"""Book Chapter 9 and §17.3: relay auto-tuning of a PI^lambda D^mu
===============================================================

A relay with an artificial delay (Fig. 9.1) on 1/(s+1)^3 and on the
position-servo model (17.1): the oscillation, the describing-function
estimates of G(j omega_u) against the exact response, and the secant
iteration (9.6) to a target frequency. Then §17.3: the estimates from the
printed measurement, the controller they give (re-measured on the model,
errata E17.5 and E17.9), and the whole auto-tuning procedure run on the
model, with step responses across plant gains (iso-damping) using a
3rd-order integer fit of each controller part, as the book implements it.
Run ``.venv/bin/python examples/ch09_autotune.py``.
"""

from __future__ import annotations

import cmath
import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import focontrol as foc
from focontrol.cases import position_servo, servo_relay_autotuning

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))
OUT.mkdir(parents=True, exist_ok=True)


def relay_traces() -> None:
    G = foc.fotf("1/(s+1)^3")
    fig, ax = plt.subplots(figsize=(7, 3.5))
    print("relay test on 1/(s+1)^3 (d = 1): estimate vs exact G(j wu)")
    for th in (0.0, 0.5):
        r = foc.relay_test(G, delay=th)
        g = complex(G(1j * r.wu))
        print(
            f"  theta = {th:g}: wu = {r.wu:.4f}, |G| {r.gain:.4f} (exact {abs(g):.4f}), "
            f"arg {r.phase:.2f} deg (exact {math.degrees(cmath.phase(g)) % -360:.2f})"
        )
        ax.plot(r.t, r.y, label=f"y, theta = {th:g} s")
    ax.set(xlabel="t (s)", title="relay oscillation, 1/(s+1)^3", xlim=(0, 40))
    ax.legend()
    fig.savefig(OUT / "ch09_relay.png", dpi=120)


def iteration() -> None:
    r = foc.relay_test(position_servo(), d=6.0, delay=(0.1, 0.04), wc=2.3)
    print("\nsecant iteration (9.6) on the model (17.1), target 2.3 rad/s:")
    for th, w, g, ph in r.history:
        print(
            f"  theta = {th:.4f} s -> w = {w:.4f} rad/s, |G| = {20 * math.log10(g):.3f} dB, "
            f"arg = {ph:.2f} deg"
        )
    print(f"  {r.message}")


def fit(C: foc.FactorTF, order: int = 3) -> foc.FOTF:
    """Integer fit of each factor over 1e-2..1e2 rad/s, as Book §17.3 implements it."""
    w = np.logspace(-2, 2, 200)
    out = foc.fotf(f"{C.gain!r}")
    for f in C.factors:
        H = foc.FactorTF(1.0, (f,)).frequency_response(w)
        out = out * foc.FOTF.from_control(foc.fit_frequency(w, H, order, order, stable=True))
    return out


def section_17_3() -> None:
    case = servo_relay_autotuning()
    e = case.estimates
    print(
        "\nBook §17.3 from the printed measurement "
        "(d = 6, theta_a = 0.2326, a = 1.8701, Tu = 2.7571):"
    )
    print(
        f"  wu = {e['wu']:.4f} rad/s, |G| = {e['gain_db']:.4f} dB, arg G = {e['phase_deg']:.2f} deg"
    )
    print(f"  slope of the printed PI^lambda at wu: {case.pi_slope:.4f} s (printed 0.2568)")
    b = case.book_design
    print(
        f"  PD^mu from the printed data: lam2 = {b.params['lam2']:.4f}, x lam2 = "
        f"{b.params['x'] * b.params['lam2']:.4f} (printed 4.0350, 0.0039)"
    )
    print(
        f"  that controller on the model (17.1): pm = {b.achieved['pm']:.2f} deg at "
        f"{b.achieved['wcp']:.3f} rad/s (the experiment's plant differs: relay |G| error "
        f"{b.achieved['gain_error_db']:.2f} dB)"
    )
    s = case.simulated
    a = s.achieved
    print("  whole procedure simulated on (17.1):")
    print(
        f"    lam1 = {s.params['lam1']:.4f}, lam = {s.params['lam']:.4f}, "
        f"lam2 = {s.params['lam2']:.4f}, "
        f"x = {s.params['x']:.3g}, mu = {s.params['mu']:.4f}"
    )
    print(
        f"    relay estimate - exact at wu = {a['wu']:.4f}: {a['gain_error_db']:+.3f} dB, "
        f"{a['phase_error_deg']:+.2f} deg"
    )
    print(
        f"    exact loop: pm = {a['pm']:.2f} deg at {a['wcp']:.4f} rad/s, "
        f"Ms = {a['ms']:.3f} [{s.success}]"
    )
    std = foc.design.lead_lag_standard_form(**s.params)
    print(
        "    standard form (9.14), Kp = k' lam1^lam: "
        + ", ".join(f"{k} = {v:.4g}" for k, v in std.items())
    )
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    w = np.logspace(-2, 2, 400)
    G = position_servo()
    for name, res in (("printed design", b), ("simulated procedure", s)):
        L = res.controller * G
        axs[0].semilogx(w, 20 * np.log10(np.abs(L.frequency_response(w))), label=name)
        Cf = fit(res.controller)
        t = np.linspace(0, 8, 801)
        for k, ls in ((0.5, ":"), (1.0, "-"), (2.0, "--")):
            y = np.asarray(foc.step_response(foc.feedback(Cf * G * k), t).outputs).ravel()
            axs[1].plot(t, y, ls, label=f"{name}, gain x{k:g}")
            print(f"    {name}, gain x{k:g}: overshoot {100 * (y.max() - 1):.1f} %")
    axs[0].axhline(0, color="k", lw=0.5)
    axs[0].set(xlabel="omega (rad/s)", ylabel="|L| (dB)", title="open loops on (17.1)")
    axs[0].legend()
    axs[1].set(xlabel="t (s)", title="step responses (3rd-order fits)")
    axs[1].legend(fontsize=7)
    fig.savefig(OUT / "ch09_autotune.png", dpi=120)


if __name__ == "__main__":
    relay_traces()
    iteration()
    section_17_3()
    print(f"\nfigures in {OUT}/")
