"""The paper's sampling-time-scaling view of I^alpha and D^alpha (paper Figs. 1-5)
================================================================================

The paper reads the Riemann-Liouville integral of order alpha in (0, 1) as an
ordinary Stieltjes integral against a warped clock (paper eqs. (9)-(10)),

    I^alpha f(t) = int_0^t f(tau) dg_t(tau),
    g_t(tau) = (t^alpha - (t - tau)^alpha) / Gamma(1 + alpha).

Sampled at t = n t_s, step k of the warped clock lasts (paper eqs. (12)-(13))

    T_n(k) = ((n - k + 1)^alpha - (n - k)^alpha) t_s^alpha / Gamma(1 + alpha),

so the newest sample gets the longest "scaled sampling time" and old samples
are gradually forgotten; at alpha = 1 every step lasts t_s again. The
trapezoidal rule on the warped clock (paper eq. (14)) is the discrete
integrator, and the derivative D^alpha is the rate of change of the scaled
integral area of order 1 - alpha (paper eqs. (16)-(20)).

Two corrections to the paper's text are applied here:

* the "forgetting factor" form of the controller, paper eq. (25), lacks the
  trapezoidal factor 1/2; with lambda_n(k) = 1/T_n(k) it reads
  u(n) = sum_k T_n(k)/2 (e(k) + e(k-1)), which is what is plotted and
  checked below against :func:`focontrol.discretize` (method ``"sts"``);
* in eq. (16) the clock of the derivative is g'_t of eq. (17), not g_t.

The figures: the warped clock against the ordinary one (Fig. 1), the scaled
integral area whose rate of change is D^alpha (Fig. 2), the controller as a
sampling-time scaler feeding an integer-order integrator (Fig. 4), and the
scaled sampling times of the discrete I^0.5 (Fig. 5).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import focontrol as foc

OUT = Path(os.environ.get("FOCONTROL_OUT", "out"))


def scaled_sampling_times(alpha: float, n: int, ts: float) -> np.ndarray:
    """T_n(k) for k = 1..n (paper eq. (12)); ``T[k - 1]`` is step k."""
    k = np.arange(1, n + 1)
    return ((n - k + 1) ** alpha - (n - k) ** alpha) * ts**alpha / math.gamma(1 + alpha)


def warped_clock(alpha: float, t: float, tau: np.ndarray) -> np.ndarray:
    """g_t(tau) of paper eq. (10)."""
    return (t**alpha - (t - tau) ** alpha) / math.gamma(1 + alpha)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    ts, n = 0.1, 20
    t = n * ts

    # %%
    # Fig. 1 - the warped clock of I^alpha. Each sample interval of length
    # t_s is mapped to a scaled interval T_n(k); the sum of all of them is
    # t^alpha / Gamma(1 + alpha) (the integral of a unit step).
    fig, ax = plt.subplots(figsize=(6.4, 4.0), constrained_layout=True)
    tau = np.linspace(0.0, t, 401)
    for alpha in (0.25, 0.5, 0.75, 1.0):
        ax.plot(tau, warped_clock(alpha, t, tau), label=f"alpha = {alpha}")
        steps = scaled_sampling_times(alpha, n, ts)
        assert math.isclose(steps.sum(), t**alpha / math.gamma(1 + alpha), rel_tol=1e-12)
    ax.set_xlabel("real time tau (s)")
    ax.set_ylabel("scaled time g_t(tau)")
    ax.set_title("Fig. 1: sampling-time scaling of I^alpha (t = 2 s)")
    ax.legend()
    fig.savefig(OUT / "paper_fig1_warped_clock.png", dpi=100)

    # %%
    # Fig. 2 - D^alpha is the rate of change of the scaled integral area of
    # order 1 - alpha. For f(t) = t the area J(t) = t^(2-alpha)/Gamma(3-alpha)
    # and its backward difference quotient tends to D^alpha t.
    alpha = 0.5
    f = np.sin
    grid = np.linspace(0.0, 2.0, 201)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 5.0), sharex=True, constrained_layout=True)
    for tn, shade in ((2.0, 0.3), (1.5, 0.5), (1.0, 0.7)):
        clock = warped_clock(1.0 - alpha, tn, grid[grid <= tn])
        a1.fill_between(clock, f(grid[grid <= tn]), alpha=shade, label=f"t = {tn} s")
    a1.set_ylabel("f(tau) = sin(tau)")
    a1.set_title("Fig. 2: scaled integral area of order 1 - alpha (alpha = 0.5)")
    a1.legend(loc="lower right")
    d = foc.discretize(alpha, grid[1], method="sts", N=len(grid)).lfilter(f(grid))
    exact = [float(np.real(foc.mittag_leffler(-(x**2), 2.0, 2.0 - alpha))) * x ** (1 - alpha)
             for x in grid]
    a2.plot(grid, d, label="STS D^0.5 sin (eq. (24))")
    a2.plot(grid, exact, "--", label="exact t^0.5 E_{2,1.5}(-t^2)")
    a2.set_xlabel("t (s)")
    a2.legend()
    a1.set_xlabel("scaled time")
    fig.savefig(OUT / "paper_fig2_scaled_area.png", dpi=100)

    # %%
    # Fig. 4 - the controller as a sampling-time scaler in front of an
    # integer-order (trapezoidal) integrator: the same error samples, fed
    # with scaled steps T_n(k)/2 (eq. (25) with the factor 1/2 restored),
    # give exactly the output of the discretized I^alpha.
    alpha, ts, n = 0.5, 0.05, 60
    tk = ts * np.arange(n + 1)
    e = np.cos(2.0 * tk)
    e[0] = 0.0  # v(0) = 0 as in paper eq. (21)
    steps = scaled_sampling_times(alpha, n, ts)
    u_scaled = float(np.sum(steps / 2.0 * (e[1:] + e[:-1])))
    u_filter = foc.discretize(-alpha, ts, method="sts", N=n + 1).lfilter(e)[-1]
    assert math.isclose(u_scaled, u_filter, rel_tol=1e-12, abs_tol=1e-14)
    fig, ax = plt.subplots(figsize=(6.4, 3.6), constrained_layout=True)
    ax.step(tk[1:], np.cumsum(np.full(n, ts)), where="post", label="integer-order clock (k t_s)")
    ax.step(tk[1:], np.cumsum(steps), where="post", label="scaled clock g_t(k t_s), t = n t_s")
    ax.set_xlabel("sample time k t_s (s)")
    ax.set_ylabel("accumulated time")
    ax.set_title(f"Fig. 4: sampling-time scaler (eq. (25)): u(n) = {u_scaled:.6f}")
    ax.legend()
    fig.savefig(OUT / "paper_fig4_time_scaler.png", dpi=100)

    # %%
    # Fig. 5 - scaled sampling times of the discrete I^0.5 (t_s = 1): the
    # newest sample weighs 1.128 s, the ones before it 0.467, 0.359, ...
    alpha, ts, n = 0.5, 1.0, 30
    steps = scaled_sampling_times(alpha, n, ts)
    print("T_n(n - m), m = 0..4:", np.round(steps[::-1][:5], 7))
    fig, ax = plt.subplots(figsize=(6.4, 3.6), constrained_layout=True)
    ax.bar(np.arange(1, n + 1), steps, color="tab:blue", label="I^0.5: T_n(k)")
    ax.axhline(ts, color="tab:orange", label="integer order: t_s")
    ax.set_xlabel("sample k (n = 30 is the newest)")
    ax.set_ylabel("scaled sampling time (s)")
    ax.set_title("Fig. 5: discrete I^0.5 scaled sampling times (eq. (13))")
    ax.legend()
    fig.savefig(OUT / "paper_fig5_scaled_times.png", dpi=100)
    print(f"figures written to {OUT}")


if __name__ == "__main__":
    main()
