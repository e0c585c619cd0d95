"""Book Ch. 14: identification of FO models with confidence intervals
===================================================================

Three fits on simulated data with known true values:

1. Frequency domain, Book §14.3: the generalized Randles impedance
   (impedance convention of the element values, docs/errata.md E14.3).
   Sanathanan–Koerner in s^0.25 with n = m = 5 recovers its coefficients from
   noise-free data; with 1 % complex noise the fit with the known orders gives
   95 % intervals that cover the true coefficients, and the integer-order
   (q = 1) fit of the same data is shown for comparison.
2. Frequency domain, free orders: (0.5 s^0.7 + 2)/(0.8 s^2.2 + 0.5 s^0.9 + 1)
   with its three orders estimated by variable projection.
3. Time domain: an FO-FOPDT template K e^{-Ls}/(T s^alpha + 1) fitted to a noisy
   simulated step response, with the intervals of K, L, T, alpha, and BIC
   against the FO-IPDT template.

Run ``.venv/bin/python examples/ch14_identification.py`` (about 10 s); the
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

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))
R2 = np.sqrt(2.0)


def randles(w: np.ndarray) -> np.ndarray:
    s = 1j * w
    num = 100 * s**1.25 + R2 * s**0.75 + 10010 * s**0.5 + 100 * R2
    return num / (s**1.25 + R2 / 100 * s**0.75 + 0.1 * s**0.5)


def interval_panel(ax: plt.Axes, fit: foc.IdentResult, true: dict[str, float], title: str) -> None:
    names = list(true)
    for i, k in enumerate(names):
        lo, hi = fit.ci[k]
        rel = [(lo / true[k] - 1) * 100, (hi / true[k] - 1) * 100]
        ax.plot(rel, [i, i], "b-", lw=3)
        ax.plot((fit.params[k] / true[k] - 1) * 100, i, "bo")
    ax.axvline(0.0, color="k", lw=1)
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_yticks(range(len(names)), names)
    ax.set_xlabel("95 % interval, % of the true value")
    ax.set_title(title)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(14)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))

    # 1. Randles circuit: SK in s^0.25 recovers the exact coefficients from
    # noise-free data; with 1 % noise the known structure (orders 1.25, 0.75,
    # 0.5, 0) gives intervals that cover the true coefficients
    w = 2 * np.pi * np.logspace(-5, 5, 201)
    Z0 = randles(w)
    exact = foc.fit_fotf_frequency(w, Z0, q=0.25, n=5, m=5, weights=1 / np.abs(Z0) ** 2)
    print(f"Randles, noise-free, q=0.25 n=m=5: success={exact.success}, cond={exact.cond:.3g}")
    print("  " + ", ".join(f"{k}={v:.6g}" for k, v in exact.params.items()))
    Z = Z0 * (1 + 0.01 * (rng.standard_normal(w.size) + 1j * rng.standard_normal(w.size)))
    wz = 1 / np.abs(Z) ** 2
    fit = foc.fit_fotf_orders(w, Z, num_orders=[1.25, 0.75, 0.5, 0], den_orders=[1.25, 0.75, 0.5],
                              free=False, weights=wz)  # fmt: skip
    fit25 = foc.fit_fotf_frequency(w, Z, q=0.25, n=5, m=5, weights=wz)
    fit1 = foc.fit_fotf_frequency(w, Z, q=1.0, n=4, m=4, weights=wz)
    true = {"a0": 100.0, "a1": R2, "a2": 10010.0, "a3": 100 * R2, "b1": R2 / 100, "b2": 0.1}
    print("Randles, 1 % noise, known orders:")
    for k, v in true.items():
        lo, hi = fit.ci[k]
        print(f"  {k}: {fit.params[k]:.6g} in [{lo:.6g}, {hi:.6g}], true {v:.6g}")
    print(f"  cost: known orders {fit.cost:.3g}, q=0.25 n=m=5 {fit25.cost:.3g}, "
          f"q=1 n=m=4 {fit1.cost:.3g} (integer order; success={fit1.success})")  # fmt: skip
    interval_panel(axes[0, 0], fit, true, "Randles impedance, 1 % noise")
    ax = axes[0, 1]
    f = w / (2 * np.pi)
    ax.loglog(f, np.abs(Z), ".", ms=3, label="noisy data")
    ax.loglog(f, np.abs(fit25.model.frequency_response(w)), label="q = 0.25, n = m = 5")
    ax.loglog(f, np.abs(fit1.model.frequency_response(w)), "--", label="q = 1, n = m = 4")
    ax.set_xlabel("f (Hz)")
    ax.set_ylabel("|Z| (ohm)")
    ax.legend()
    ax.set_title("Randles impedance fits")

    # 2. free non-commensurate orders
    wf = np.logspace(-2, 3, 100)
    G = foc.fotf("(0.5s^0.7+2)/(0.8s^2.2+0.5s^0.9+1)")
    H = G.frequency_response(wf)
    Hn = H * (1 + 0.01 * (rng.standard_normal(wf.size) + 1j * rng.standard_normal(wf.size)))
    fo = foc.fit_fotf_orders(wf, Hn, num_orders=[0.6, 0], den_orders=[2.0, 1.0, 0],
                             weights=1 / np.abs(Hn) ** 2)  # fmt: skip
    print(f"free orders: {fo.model!r}")
    for k, v in {"beta0": 0.7, "gamma0": 2.2, "gamma1": 0.9}.items():
        lo, hi = fo.ci[k]
        print(f"  {k}: {fo.params[k]:.4f} in [{lo:.4f}, {hi:.4f}], true {v}")

    # 3. FO-FOPDT template on a noisy simulated step
    t = np.linspace(0.0, 20.0, 2001)
    plant = foc.fotf("2 exp(-0.7s)/(1.5s^0.8 + 1)")
    y = foc.step_response(plant, t).outputs + 0.02 * rng.standard_normal(t.size)
    u = np.ones_like(t)
    fits = {s: foc.fit_fotf_time(t, u, y, structure=s) for s in ("fofopdt", "foipdt")}
    sel = foc.select_model(fits, criterion="bic")
    ft = sel.result
    scores = {k: round(v, 1) for k, v in sel.scores.items()}
    print(f"time domain: BIC picks {sel.best} {scores}")
    truth = {"K": 2.0, "L": 0.7, "T": 1.5, "alpha": 0.8}
    for k, v in truth.items():
        lo, hi = ft.ci[k]
        print(f"  {k}: {ft.params[k]:.4f} in [{lo:.4f}, {hi:.4f}], true {v}")
    interval_panel(axes[1, 0], ft, truth, "FO-FOPDT from a noisy step (N = 2001)")
    ax = axes[1, 1]
    ax.plot(t, y, ".", ms=2, color="0.6", label="noisy step data")
    ax.plot(t, foc.step_response(ft.model, t).outputs, "b", label=f"fitted {sel.best}")
    ax.plot(t, foc.step_response(fits["foipdt"].model, t).outputs, "r--", label="fitted foipdt")
    ax.set_xlabel("t (s)")
    ax.legend()
    ax.set_title("template fit to a simulated step")
    fig.tight_layout()
    fig.savefig(OUT / "ch14_identification.png", dpi=100)
    print(f"figure: {OUT / 'ch14_identification.png'}")


if __name__ == "__main__":
    main()
