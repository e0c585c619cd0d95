"""PWM-level simulation of the buck converter loops (Book §18.5).

The converter is simulated as the switched circuit: every 0.5 ms period
the controller samples (i_L, v_c), computes a duty ratio d(k) in [0, 1],
and the symmetric PWM (18.6) applies V_g on [kT + T(1 - d)/2, kT +
T(1 + d)/2). By default each period is integrated exactly
(:meth:`BuckConverter.sampled_step`, eq. (18.8)), so the sampled states
carry no discretization error; with ``substeps = M`` the period is also
integrated on an M-point grid, exactly as well (or, with
``edge_rounding``, with the switching instants rounded to that grid: a
fixed-step switched simulation, first order in 1/M), which gives the
ripple waveform and the convergence check.

The direct sampled recursion is used instead of python-control's
``input_output_response`` because the plant is exact per period and the
controllers are discrete: one 2 x 2 update and a few filter steps per
sample, with no event detection needed.

Controllers:

* a :class:`~focontrol.cases.buck_designs.BuckLinearDesign` -- its digital
  controller maps e(k) = v_r - v_c(k) to the v-bar of (18.16); the duty is
  d = v-bar G(1)/(V_g R/(R + R_L)), the ratio of the DC gains of (18.16)
  and of the switched circuit (docs/errata.md E18.3);
* a :class:`~focontrol.cases.buck_sliding.SlidingSurface` -- sampled
  equivalent control (18.33), (18.37), (18.44), (18.50) plus the reaching
  term that makes dS/dt = -S/tau_r, with every fractional operator
  realized by CFE + Tustin of order 5 (Book §18.5.1) and the integer
  integrals by Tustin.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from .._typing import FloatArray
from .._validation import check_int, check_option, check_real
from ..approx import DiscreteFilter, discretize
from .buck import BuckConverter, buck_converter
from .buck_designs import BuckLinearDesign
from .buck_sliding import SlidingSurface

__all__ = ["BuckSimulation", "simulate_buck"]

#: States beyond this (A or V) are reported as divergence.
_BLOWUP = 1e6


@dataclass(frozen=True)
class BuckSimulation:
    """Result of :func:`simulate_buck`.

    Attributes
    ----------
    t : numpy.ndarray
        Sample instants kT (s).
    i_L, v_c : numpy.ndarray
        Inductor current (A) and output voltage (V) at the samples.
    duty : numpy.ndarray
        Duty ratio applied in each period (one fewer than the samples).
    t_fine, i_L_fine, v_c_fine : numpy.ndarray
        Intra-period waveform on the substep grid (empty without
        ``substeps``).
    S : numpy.ndarray
        Sliding-surface value at each control instant (empty for the
        linear designs).
    success : bool
        False if the loop diverged; the arrays then stop at the last
        finite sample (no NaN).
    message : str
        What happened.
    """

    t: FloatArray
    i_L: FloatArray
    v_c: FloatArray
    duty: FloatArray
    t_fine: FloatArray
    i_L_fine: FloatArray
    v_c_fine: FloatArray
    S: FloatArray
    success: bool
    message: str


def _cfe(alpha: float, T: float, n: int) -> DiscreteFilter:
    """s^alpha, |alpha| <= 2: Tustin for the integer part, CFE + Tustin order n."""
    if alpha == 0.0:
        return DiscreteFilter([1.0], [1.0], dt=T)
    k = 1 if alpha < -1.0 else (-1 if alpha > 1.0 else 0)
    frac = alpha + k
    f = (
        DiscreteFilter([1.0], [1.0], dt=T)
        if abs(frac) < 1e-12
        else discretize(frac, T, method="tustin-cfe", N=n)
    )
    if k == 0:
        return f
    tb, ta = T / 2.0 * np.array([1.0, 1.0]), np.array([1.0, -1.0])
    if k == -1:  # derivative: (2/T)(1 - q)/(1 + q)
        tb, ta = 2.0 / T * np.array([1.0, -1.0]), np.array([1.0, 1.0])
    return DiscreteFilter(np.convolve(f.b, tb), np.convolve(f.a, ta), dt=T, method="tustin-cfe")


class _Peek:
    """Transposed direct form II filter whose next output can be evaluated without committing."""

    def __init__(self, f: DiscreteFilter) -> None:
        n = max(f.b.size, f.a.size)
        self.b = np.pad(f.b, (0, n - f.b.size))
        self.a = np.pad(f.a, (0, n - f.a.size))
        self.z = np.zeros(n - 1)

    def out(self, x: float) -> float:
        return float(self.b[0] * x + (self.z[0] if self.z.size else 0.0))

    def push(self, x: float) -> float:
        y = self.out(x)
        if self.z.size:
            zn = self.b[1:] * x - self.a[1:] * y
            zn[:-1] += self.z[1:]
            self.z = zn
        return y


class _SlidingLaw:
    """Sampled sliding-mode law of one surface (Book §18.4).

    ``law = "discrete"``: the duty is chosen so that the surface value at
    the next sample, predicted with the exact sampled model (18.8), is
    exp(-T/tau_r) S(k) (a discrete reaching law; saturated to [0, 1]).
    ``law = "equivalent"``: the book's continuous equivalent control
    (18.33), (18.37), (18.44), (18.50) plus the reaching term
    dS/dt = -S/tau_r, evaluated once per period.
    """

    def __init__(
        self,
        s: SlidingSurface,
        m: BuckConverter,
        v_r: float,
        tau: float,
        n: int,
        law: str,
        saturate: bool,
    ) -> None:
        p = m.params
        self.s, self.m, self.p, self.v_r, self.tau, self.law, self.sat = (
            s,
            m,
            p,
            v_r,
            tau,
            law,
            saturate,
        )
        T = p.T
        self.int_e = _Peek(_cfe(-s.lam, T, n))  # D^-lam e (lam = 1: Tustin)
        self.dm1_edot = _Peek(_cfe(s.mu - 1.0, T, n))  # D^(mu-1) de/dt = D^mu e
        self.d1l_e = _Peek(_cfe(1.0 - s.lam, T, n))  # D^(1-lam) e
        self.d2_e = _Peek(_cfe(2.0 - s.mu - s.lam, T, n))  # D^(2-mu-lam) e
        self.d1m_q = _Peek(_cfe(1.0 - s.mu, T, n))  # D^(1-mu)(i_L - v_c/R)
        self.d1m_s = _Peek(_cfe(1.0 - s.mu, T, n))  # D^(1-mu) S
        self.rho = math.exp(-T / tau)
        self.last_S = 0.0

    def _surface(self, i_l: float, v_c: float, commit: bool) -> float:
        s, C, R = self.s, self.p.C, self.p.R
        e = self.v_r - v_c
        edot = -(i_l - v_c / R) / C
        ie = self.int_e.push(e) if commit else self.int_e.out(e)
        if s.current_based:
            return s.K_p * e + s.K_i * ie - i_l
        de = self.dm1_edot.push(edot) if commit else self.dm1_edot.out(edot)
        return s.K_p * e + s.K_i * ie + s.K_d * de

    def __call__(self, i_l: float, v_c: float) -> float:
        S = self._surface(i_l, v_c, commit=True)
        self.last_S = S
        if self.law == "discrete":
            x = np.array([i_l, v_c])
            target = self.rho * S

            def f(d: float) -> float:
                xn = _step_any(self.m, x, d)
                return self._surface(float(xn[0]), float(xn[1]), commit=False) - target

            lo, hi = (0.0, 1.0) if self.sat else (-1e3, 1e3)
            flo, fhi = f(lo), f(hi)
            if flo * fhi > 0.0:
                return lo if abs(flo) < abs(fhi) else hi
            return float(scipy.optimize.brentq(f, lo, hi, xtol=1e-12))
        s, p = self.s, self.p
        L, C, R, Vg = p.L, p.C, p.R, p.V_g
        e = self.v_r - v_c
        q = i_l - v_c / R  # = C dv_c/dt
        if s.current_based:  # (18.37)/(18.50)
            u_eq = (
                L
                / Vg
                * (s.K_i * self.d1l_e.push(e) - s.K_p / C * i_l + (s.K_p / (R * C) + 1.0 / L) * v_c)
            )
            return u_eq + S * L / (Vg * self.tau)
        # (18.33)/(18.44)
        u_eq = (
            v_c / Vg
            + s.K_i * L * C / (s.K_d * Vg) * self.d2_e.push(e)
            + L / (R * C * Vg) * q
            - s.K_p * L / (s.K_d * Vg) * self.d1m_q.push(q)
        )
        return u_eq + L * C / (s.K_d * Vg * self.tau) * self.d1m_s.push(S)


def simulate_buck(
    controller: BuckLinearDesign | SlidingSurface,
    *,
    model: BuckConverter | None = None,
    v_r: float = 10.0,
    t_end: float = 0.05,
    x0: tuple[float, float] = (0.0, 0.0),
    substeps: int | None = None,
    tau_r: float = 1e-3,
    saturate: bool = True,
    N: int = 5,
    law: str = "discrete",
    edge_rounding: bool = False,
) -> BuckSimulation:
    """Simulate a buck-converter loop at the PWM level (Book §18.5).

    Parameters
    ----------
    controller : BuckLinearDesign or SlidingSurface
        A linear design of :func:`~focontrol.cases.buck_linear_designs` or
        a sliding surface (e.g. ``TABLE_18_1["PI"]``).
    model : BuckConverter, optional
        Converter (default :func:`~focontrol.cases.buck_converter`).
    v_r : float, default 10
        Reference voltage (V), 0 < v_r < V_g, applied as a step at t = 0
        (the book does not state it; docs/errata.md E18.12).
    t_end : float, default 0.05
        Final time (s), at least one period and at most 1e5 periods.
    x0 : tuple of float, default (0, 0)
        Initial (i_L, v_c).
    substeps : int, optional
        If given (>= 1), also return the waveform on ``substeps`` equal
        steps per period (exact: substeps holding a switching instant are
        split there, so the samples equal the exact update to ~1e-13).
    tau_r : float, default 1e-3
        Reaching time constant (s) of the sliding-mode law, > 0.
    saturate : bool, default True
        Clip the duty ratio to [0, 1] (the physical switch); False lets
        the linear loop run unconstrained (the PWM formula extended
        outside [0, 1]), to study stability.
    N : int, default 5
        Order of the CFE + Tustin approximations (sliding surfaces), >= 1.
    edge_rounding : bool, default False
        With ``substeps``: switch at the substep midpoints instead, the
        naive fixed-step switched simulation, first order in 1/substeps
        (used to show convergence); the loop then runs on those states.
    law : {"discrete", "equivalent"}, default "discrete"
        Sliding-mode law: "discrete" picks d(k) so that the surface value
        predicted by the exact sampled model is exp(-T/tau_r) S(k);
        "equivalent" samples the book's continuous equivalent control
        (18.33)/(18.37)/(18.44)/(18.50) plus a reaching term, which at
        2 kHz (omega_n T = 1.27) ends in a period-2T 0/1 duty limit cycle.

    Returns
    -------
    BuckSimulation
        Sampled states and duties; ``success`` is False (with the time in
        ``message``) if a state exceeds 1e6 or is not finite.

    Raises
    ------
    TypeError
        If ``controller`` or ``model`` has the wrong type.
    ValueError
        If an argument is out of range (the message names it).

    Notes
    -----
    O(n) in the number of periods n = t_end/T (times ``substeps``); the
    default runs take a few milliseconds. The exact per-period update
    is accurate to ~1e-15 relative; the substep grid converges to it at
    first order in 1/substeps.

    References
    ----------
    Book §18.2.1, eqs. (18.6)-(18.8); §18.4, eqs. (18.33), (18.37),
    (18.44), (18.50); §18.5.1 (CFE + Tustin, order 5).
    """
    m = buck_converter() if model is None else model
    if not isinstance(m, BuckConverter):
        raise TypeError(f"model must be a BuckConverter, got {type(model).__name__}")
    if not isinstance(controller, (BuckLinearDesign, SlidingSurface)):
        raise TypeError(
            "controller must be a BuckLinearDesign or a SlidingSurface, got "
            f"{type(controller).__name__}"
        )
    p = m.params
    vr = check_real("v_r", v_r, gt=0.0, lt=p.V_g)
    te = check_real("t_end", t_end, ge=p.T, le=1e5 * p.T)
    tau = check_real("tau_r", tau_r, gt=0.0)
    order = check_int("N", N, ge=1)
    mode = check_option("law", law, ("discrete", "equivalent"))
    msub = None if substeps is None else check_int("substeps", substeps, ge=1, le=10000)
    x = np.array([check_real("x0[0]", x0[0]), check_real("x0[1]", x0[1])], dtype=float)
    n = math.floor(te / p.T + 1e-9)
    sliding: _SlidingLaw | None = None
    if isinstance(controller, BuckLinearDesign):
        if not math.isclose(controller.controller.dt, p.T, rel_tol=1e-12):
            raise ValueError(
                f"controller sampling period {controller.controller.dt!r} differs from T = {p.T!r}"
            )
        scale = m.k * sum(m.c) / sum(m.d) / (p.V_g * p.R / (p.R + p.R_L))
        stream = controller.controller.stream()

        def linear_law(i_l: float, v_c: float) -> float:
            return float(stream.step(vr - v_c)) * scale

        ctrl_law: Callable[[float, float], float] = linear_law
    else:
        sliding = _SlidingLaw(controller, m, vr, tau, order, mode, saturate)
        ctrl_law = sliding
    fine_step = _fine_stepper(m, msub, edge_rounding) if msub is not None else None
    xs = np.empty((2, n + 1))
    xs[:, 0] = x
    duty = np.empty(n)
    surf = np.empty(n)
    fine: list[FloatArray] = [x[:, None]]
    ok, msg, last = True, f"completed {n} periods", n
    for k in range(n):
        u = ctrl_law(float(x[0]), float(x[1]))
        d = min(max(u, 0.0), 1.0) if saturate else u
        if not math.isfinite(d) or abs(d) > _BLOWUP:
            ok, msg, last = False, f"diverged: duty {d!r} at t = {k * p.T:.6g} s", k
            break
        duty[k] = d
        if sliding is not None:
            surf[k] = sliding.last_S
        if fine_step is None:
            x = _step_any(m, x, d)
        else:
            seg = fine_step(x, d)
            fine.append(seg[:, 1:])
            x = seg[:, -1]
        if not np.all(np.isfinite(x)) or np.max(np.abs(x)) > _BLOWUP:
            ok, msg, last = False, f"diverged: |x| > {_BLOWUP:g} at t = {(k + 1) * p.T:.6g} s", k
            break
        xs[:, k + 1] = x
    t = np.asarray(np.arange(last + 1) * p.T, dtype=float)
    xs = xs[:, : last + 1]
    if fine_step is not None and msub is not None:
        wf = np.concatenate(fine, axis=1)[:, : last * msub + 1]
        tf = np.asarray(np.arange(wf.shape[1]) * (p.T / msub), dtype=float)
    else:
        wf, tf = np.empty((2, 0)), np.empty(0)
    sv = surf[:last] if sliding is not None else np.empty(0)
    return BuckSimulation(t, xs[0], xs[1], duty[:last], tf, wf[0], wf[1], sv, ok, msg)


def _step_any(m: BuckConverter, x: FloatArray, d: float) -> FloatArray:
    """(18.8) for any real d (the unconstrained linear extension outside [0, 1])."""
    if 0.0 <= d <= 1.0:
        return m.sampled_step(x, np.asarray(d))
    g = m.params.V_g * (
        m._phi_int(np.asarray((1.0 + d) / 2.0)) - m._phi_int(np.asarray((1.0 - d) / 2.0))
    )
    return np.asarray(m.Phi @ x + g)


def _fine_stepper(
    m: BuckConverter, msub: int, rounding: bool
) -> Callable[[FloatArray, float], FloatArray]:
    """Integrate one period on ``msub`` equal substeps.

    Exact (a substep holding a switching instant is split there) unless
    ``rounding``, which switches at the substep midpoints (first order).
    """
    p = m.params
    h = p.T / msub
    phi_h = scipy.linalg.expm(m.A * h)
    gam_h = np.linalg.solve(m.A, (phi_h - np.eye(2)) @ m.B[:, 0]) * p.V_g
    edges = np.arange(msub + 1) * h

    def part(x: FloatArray, a: float, b: float, on: bool) -> FloatArray:
        """Exact flow over [a, b] with the switch on or off."""
        if b <= a:
            return x
        ph = scipy.linalg.expm(m.A * (b - a))
        g = np.linalg.solve(m.A, (ph - np.eye(2)) @ m.B[:, 0]) * p.V_g if on else 0.0
        return np.asarray(ph @ x + g)

    def run(x: FloatArray, d: float) -> FloatArray:
        t1, t2 = p.T * (1.0 - d) / 2.0, p.T * (1.0 + d) / 2.0
        out = np.empty((2, msub + 1))
        out[:, 0] = x
        for j in range(msub):
            a, b = edges[j], edges[j + 1]
            xj = out[:, j]
            if rounding:
                mid = 0.5 * (a + b)
                out[:, j + 1] = phi_h @ xj + (gam_h if t1 <= mid < t2 else 0.0)
            elif t1 <= a and b <= t2:
                out[:, j + 1] = phi_h @ xj + gam_h
            elif b <= t1 or a >= t2:
                out[:, j + 1] = phi_h @ xj
            else:  # split at the switching instants inside [a, b]
                c1, c2 = min(max(t1, a), b), min(max(t2, a), b)
                y = part(xj, a, c1, False)
                y = part(y, c1, c2, True)
                out[:, j + 1] = part(y, c2, b, False)
        return out

    return run
