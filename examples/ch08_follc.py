"""Book Chapter 8 and §17.2: the fractional-order lead-lag compensator
===================================================================

The FOLLC k'((lambda s + 1)/(x lambda s + 1))^alpha of (8.1), its lead
regions (Fig. 8.3), the analytic design of §8.2 on the example of §8.3 (with
the printed and the true plant data, errata E8.4), a lag by the inverse
target (E8.5), and the position and velocity servos of §17.2 with the
printed controllers re-measured (E17.2-E17.4). Step responses use a
5th-order integer fit of the compensator over 1e-2..1e2 rad/s, the book's
own realization route. Run ``.venv/bin/python examples/ch08_follc.py``.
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
from focontrol.cases import position_servo_design, velocity_servo_design
from focontrol.design import follc_characteristics, follc_from_point

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))
OUT.mkdir(parents=True, exist_ok=True)


def regions() -> None:
    """Fig. 8.3: the border rho cos^alpha(delta/alpha) = 1 of each lead region."""
    fig, ax = plt.subplots(figsize=(5, 4))
    for a in (0.25, 0.5, 1.0, 1.5, 2.0):
        d = np.linspace(0, a * math.pi / 2 * 0.97, 300)
        rho = np.cos(d / a) ** -a
        ax.plot(rho * np.cos(d), rho * np.sin(d), label=f"alpha = {a:g}")
    ax.set(
        xlim=(-3, 6),
        ylim=(0, 6),
        xlabel="a1",
        ylabel="b1",
        title="lead regions (right of each curve)",
    )
    ax.legend()
    fig.savefig(OUT / "ch08_regions.png", dpi=120)


def example_8_3() -> list[tuple[str, foc.FactorTF]]:
    G = foc.fotf("2/(s*(0.5s+1))")
    print("Book §8.3: G = 2/(s(0.5s+1)), wc = 10 rad/s, Kv = 20, pm = 50 deg")
    Gb = 10 ** (-28.1188 / 20) * cmath.exp(1j * math.radians(-169.65))
    z = cmath.exp(1j * math.radians(230.0)) / (10.0 * Gb)
    x, lam = follc_from_point(z, 10.0, 0.5)
    print(
        f"  printed plant data (-28.1188 dB, -169.65 deg): x = {x:.5f}, lam = {lam:.4f}"
        "  (book: 0.0050, 0.6404)"
    )
    out = []
    for alpha in (0.5, "flat", None):
        r = foc.tune_follc(G, 20.0, 10.0, 50.0, alpha=alpha)
        p, a = r.params, r.achieved
        print(
            f"  alpha={alpha!s:>5}: x = {p['x']:.5g}, lam = {p['lam']:.5g}, "
            f"alpha = {p['alpha']:.4g}, "
            f"re-measured pm = {a['pm']:.6f} deg at {a['wcp']:.6f} rad/s, Ms = {a['ms']:.3f}, "
            f"|C(j inf)| = {a['hf_gain']:.4g}  [{r.success}]"
        )
        out.append((f"alpha = {alpha}", r.controller))
    lam, xl = out[0][1].factors[0][0], out[0][1].factors[0][2]
    ch = follc_characteristics(lam, xl / lam, 0.5)
    print(
        f"  alpha = 0.5: w_m = 1/(lam sqrt x) = {ch['w_m']:.4g} rad/s, "
        f"max phase {ch['phi_m']:.3f} deg"
    )
    r = foc.tune_follc(G, 20.0, 10.0, 50.0, alpha=0.3)
    print(f"  alpha = 0.3: success={r.success}: {r.message}")
    r = foc.tune_follc(G, 20.0, 1.0, 50.0, alpha=1.0)
    print(
        f"  lag at wc = 1 (inverse target): lam = {r.params['lam']:.4g}, x = {r.params['x']:.4g}, "
        f"pm = {r.achieved['pm']:.6f}, Kss = {r.achieved['Kss']:g}"
    )
    r = foc.tune_follc(G, 20.0, 1.0, 50.0, lag="literal")
    print(f"  literal K_lag variant: {r.message}")
    return out


def bode(designs: list[tuple[str, foc.FactorTF]]) -> None:
    w = np.logspace(-1, 4, 400)
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
    for name, C in designs:
        H = C.frequency_response(w)
        a1.semilogx(w, 20 * np.log10(np.abs(H)), label=name)
        a2.semilogx(w, np.degrees(C.factor_phase(w)))
    a1.set(ylabel="|C| (dB)", title="FOLLC designs of Book §8.3")
    a2.set(ylabel="arg C (deg)", xlabel="omega (rad/s)")
    a1.legend()
    fig.savefig(OUT / "ch08_bode.png", dpi=120)


def fit(C: foc.FactorTF, order: int = 5) -> foc.FOTF:
    w = np.logspace(-2, 2, 200)
    return foc.FOTF.from_control(
        foc.fit_frequency(w, C.frequency_response(w), order, order, stable=True)
    )


def servos() -> None:
    print("\nBook §17.2: servo FOLLC designs (design from (8.7) / printed controller re-measured)")
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for ax, (name, case) in zip(
        axs,
        (("position", position_servo_design()), ("velocity", velocity_servo_design())),
        strict=True,
    ):
        r, b = case.design, case.book
        print(
            f"  {name}: x = {r.params['x']:.4g}, lam = {r.params['lam']:.5g}, "
            f"alpha = {r.params['alpha']:g}, "
            f"pm = {r.achieved['pm']:.4f} deg at {r.achieved['wcp']:.4f} rad/s [{r.success}]"
        )
        print(
            f"    printed C at {b['w_eval']:g} rad/s: {b['c_db']:.4f} dB, {b['c_deg']:.4f} deg; "
            f"loop {b['l_db']:+.3f} dB, {b['l_deg']:.2f} deg; "
            f"crossover {b['wcp']:.4f}, pm {b['pm']:.2f}"
        )
        C = r.controller
        Cfit = fit(foc.FactorTF(C.gain, C.factors))  # the FO factors; C_2's 1/s kept exact
        if C.rest is not None:
            Cfit = Cfit * C.rest
        t = np.linspace(0, 6, 601)
        for k in (0.5, 1.0, 2.0):
            T = foc.feedback(Cfit * case.plant * k)
            y = np.asarray(foc.step_response(T, t).outputs).ravel()
            ax.plot(t, y, label=f"gain x{k:g}")
        ax.set(title=f"{name} servo, FOLLC (integer fit)", xlabel="t (s)")
        ax.legend()
    fig.savefig(OUT / "ch08_servo_steps.png", dpi=120)


if __name__ == "__main__":
    regions()
    bode(example_8_3())
    servos()
    print(f"\nfigures in {OUT}/")
