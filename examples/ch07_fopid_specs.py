"""Book Chapter 7: PI^lambda D^mu from five specifications
=======================================================

Checks that the book's controller (7.7) meets the liquid-level specifications
(7.6) on the exact response, designs one from a cold start with
:func:`focontrol.tune_fopid_specs`, and reproduces Figs. 7.2-7.5 (Bode of
F = C G, steps of 0.47 for plant gains 2.75 / 3.13 / 3.75, |S| and |T|).
Run ``.venv/bin/python examples/ch07_fopid_specs.py``.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import focontrol as foc

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))
SPECS = {"wc": 0.008, "pm": 60.0, "noise": (10.0, -20.0), "disturbance": (0.001, -20.0)}


def plant(k: float = 3.13) -> foc.FOTF:
    return foc.fotf(f"{k}*exp(-50s)/(433.33s+1)")


def report(label: str, c: foc.FOTF) -> None:
    """Specs with the public API: margins, a finite-difference phase slope, dense bands."""
    L = c * plant()
    _gm, pm, _wcg, wcp = foc.margin(L)
    wc = SPECS["wc"]
    mag = 20 * np.log10(abs(complex(L(1j * wc))))
    ph = np.unwrap(np.angle(L(1j * wc * np.exp([-1e-5, 0.0, 1e-5]))))
    flat = (ph[2] - ph[0]) / 2e-5
    wt = 10.0 * np.logspace(0, 4, 200001)
    ws = 0.001 * np.logspace(-4, 0, 20001)
    lt, ls = L(1j * wt), L(1j * ws)
    t_db = np.max(20 * np.log10(np.abs(lt / (1 + lt))))
    s_db = np.max(20 * np.log10(np.abs(1 / (1 + ls))))
    ms = foc.hinfnorm(foc.feedback(1.0, L))[0]
    print(
        f"{label:>10}: |F(j0.008)| = {mag:+.4f} dB, PM = {pm:.3f} deg at {wcp:.5f} rad/s, "
        f"flatness = {flat:+.5f} rad, max|T|(w>=10) = {t_db:.2f} dB, "
        f"max|S|(w<=0.001) = {s_db:.2f} dB, Ms = {ms:.3f}"
    )


def main() -> None:
    OUT.mkdir(exist_ok=True)
    book = foc.fopid(0.6152, 0.0100, 4.3867, 0.8968, 0.4773)
    r = foc.tune_fopid_specs(
        plant(), SPECS["wc"], SPECS["pm"], noise=SPECS["noise"], disturbance=SPECS["disturbance"]
    )
    print(r)
    report("book (7.7)", book)
    report("ours", r.controller)

    w = np.logspace(-4, 2, 3000)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    for label, c in (("book (7.7)", book), ("tune_fopid_specs", r.controller)):
        L = (c * plant())(1j * w)
        axes[0, 0].semilogx(w, 20 * np.log10(np.abs(L)), label=label)
        near = w <= 0.1  # the delay turns the phase beyond
        axes[0, 1].semilogx(w[near], np.degrees(np.unwrap(np.angle(L[near]))), label=label)
        axes[1, 0].semilogx(w, 20 * np.log10(np.abs(1 / (1 + L))), label=f"|S| {label}")
        axes[1, 0].semilogx(w, 20 * np.log10(np.abs(L / (1 + L))), "--", label=f"|T| {label}")
    axes[0, 0].set_title("|F(jw)| (dB)")
    axes[0, 1].set_title("arg F(jw) (deg): flat at 0.008 rad/s")
    axes[1, 0].set_title("|S|, |T| (dB)")
    axes[1, 0].set_ylim(-80, 10)
    for ax in axes[0]:
        ax.axvline(SPECS["wc"], color="gray", lw=0.5)
        ax.legend()
    axes[1, 0].legend(fontsize=7)
    t = np.linspace(0.0, 2000.0, 4001)  # h = 0.5 s, the delay is 100 steps
    for k, style in ((2.75, "--"), (3.13, "-"), (3.75, ":")):
        y = foc.step_response(foc.feedback(book * plant(k)), t, method="gl").outputs
        axes[1, 1].plot(t, 0.47 * y, style, label=f"K = {k}")
    axes[1, 1].set_title("book (7.7): step of 0.47 (iso-damping)")
    axes[1, 1].set_xlabel("t (s)")
    axes[1, 1].legend()
    fig.tight_layout()
    fig.savefig(OUT / "ch07_fopid_specs.png", dpi=100)
    print(f"figure written to {OUT / 'ch07_fopid_specs.png'}")


if __name__ == "__main__":
    main()
