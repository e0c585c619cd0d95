"""Optimal PID and PI^lambda D^mu design by simulation (Book §13.4).

:func:`tune_optimal` minimizes an integral error criterion (13.51) -- ISE,
IAE, ITSE, ITAE or finite-time ITAE -- of the closed-loop unit step
response (set point, or a load disturbance at the plant input) over the
controller parameters, with Nelder-Mead (the book's ``fminsearch``).

Without actuator limits the error e = S r (or -G S d) is computed by the
fast simulation :func:`focontrol.analysis.step_response` (Lubich/GL
convolution quadrature, one Toeplitz solve, O(N log N)) of the exact
closed-loop FOTF. With ``u_limits`` the loop is nonlinear and is stepped
sample by sample (inherently sequential): the plant is the exact
convolution of its step response (computed once, fast) with the
piecewise-constant, saturated control, the controller's fractional terms
are GL sums, and both history sums use the shared block-FFT memory of
:mod:`focontrol.fode` (O(N log^2 N) per simulation).
"""

from __future__ import annotations

import logging
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._errors import FocontrolWarning, NumericalError
from .._typing import FloatArray
from .._validation import as_float_array, check_int, check_option, check_real
from ..lti.fotf import FOTF
from ..special.weights import gl_weights
from ._specs import as_plant, closed_loops, measure_loop
from .controllers import fopid
from .result import TuningResult

__all__ = ["OptimizationProgress", "tune_optimal"]

_LOG = logging.getLogger(__name__)

_STRUCTURES: dict[str, tuple[str, ...]] = {
    "fopi": ("Kp", "Ki", "lam"),
    "fopid": ("Kp", "Ki", "Kd", "lam", "mu"),
    "pi": ("Kp", "Ki"),
    "pid": ("Kp", "Ki", "Kd"),
}
_CRITERIA = ("ft-itae", "iae", "ise", "itae", "itse")
_PENALTY = 1e12


@dataclass(frozen=True)
class OptimizationProgress:
    """Progress report passed to the ``callback`` of :func:`tune_optimal`.

    Attributes
    ----------
    nfev : int
        Number of cost evaluations (closed-loop simulations) so far.
    cost : float
        Cost of the latest evaluation.
    best_cost : float
        Best cost so far.
    best_params : dict of str to float
        Parameters of the best controller so far (``fopid`` argument names).
    """

    nfev: int
    cost: float
    best_cost: float
    best_params: dict[str, float]


class _Stop(Exception):
    pass


def _full_params(structure: str, x: FloatArray) -> dict[str, float]:
    names = _STRUCTURES[structure]
    d = dict(zip(names, (float(v) for v in x), strict=True))
    return {
        "Kp": d["Kp"],
        "Ki": d["Ki"],
        "Kd": d.get("Kd", 0.0),
        "lam": d.get("lam", 1.0),
        "mu": d.get("mu", 1.0),
    }


def _criterion(crit: str, t: FloatArray, e: FloatArray) -> float:
    if crit == "ise":
        f = e * e
    elif crit == "iae":
        f = np.abs(e)
    elif crit == "itse":
        f = t * e * e
    else:
        f = t * np.abs(e)
    return float(np.trapezoid(f, t))


class _Objective:
    """Closed-loop cost of a parameter vector (shared by the tuner and tests)."""

    def __init__(
        self,
        g: FOTF,
        structure: str,
        criterion: str,
        t: FloatArray,
        disturbance: bool,
        u_limits: tuple[float, float] | None,
    ) -> None:
        self.g, self.structure, self.criterion = g, structure, criterion
        self.t, self.h = t, float(t[1] - t[0])
        self.disturbance, self.u_limits = disturbance, u_limits
        self.step_g: FloatArray | None = None
        if u_limits is not None:
            from ..analysis import step_response

            order = 1 if g.has_loop_delay() else 3
            resp = step_response(g, t, method="gl", order=order)
            self.step_g = np.asarray(resp.outputs, dtype=float)

    def error(self, p: dict[str, float]) -> FloatArray:
        if self.u_limits is None:
            return self._linear(p)
        return self._saturated(p)

    def _linear(self, p: dict[str, float]) -> FloatArray:
        from ..analysis import step_response

        C = fopid(p["Kp"], p["Ki"], p["Kd"], p["lam"], p["mu"])
        S, _T = closed_loops(C * self.g)
        sysm = S * self.g if self.disturbance else S
        order = 1 if sysm.has_loop_delay() else 3
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FocontrolWarning)
            resp = step_response(sysm, self.t, method="gl", order=order)
        y = np.asarray(resp.outputs, dtype=float)
        return np.asarray(-y if self.disturbance else y, dtype=float)

    def _saturated(self, p: dict[str, float]) -> FloatArray:
        from ..fode._history import _Memory

        assert self.step_g is not None and self.u_limits is not None
        t, h = self.t, self.h
        n = t.size - 1
        lo, hi = self.u_limits
        sg = self.step_g
        ds = np.diff(sg, prepend=0.0)  # ds[m] = s_m - s_{m-1}; ds[0] = s_0
        s0 = float(sg[0])
        wi = p["Ki"] * h ** p["lam"] * gl_weights(-p["lam"], n + 1)
        wd = p["Kd"] * h ** -p["mu"] * gl_weights(p["mu"], n + 1)
        a0 = p["Kp"] + float(wi[0]) + float(wd[0])
        kc = np.vstack([wi, wd])
        mem_e = _Memory([(np.array([0]), kc)], 1, n)
        mem_u = _Memory([(np.array([0]), ds[None, :])], 1, n)
        e = np.zeros(n + 1)
        r = 0.0 if self.disturbance else 1.0
        dist = 1.0 if self.disturbance else 0.0
        den = 1.0 + a0 * s0
        for k in range(n + 1):
            hy = float(mem_u.sums(k)[0, 0])  # plant response to u + d up to k-1
            hc = mem_e.sums(k)
            hcs = float(hc[0, 0] + hc[1, 0])
            # y_k = hy + s0 (u_k + d); v_k = a0 (r - y_k) + hcs; u_k = clip(v_k)
            ustar = (a0 * (r - hy - s0 * dist) + hcs) / den
            uk = min(max(ustar, lo), hi)
            yk = hy + s0 * (uk + dist)
            e[k] = r - yk
            mem_e.push(k, e[k])
            mem_u.push(k, uk + dist)
        return e

    def cost(self, x: FloatArray) -> float:
        p = _full_params(self.structure, x)
        try:
            e = self.error(p)
        except (NumericalError, ValueError, ZeroDivisionError, FloatingPointError):
            return _PENALTY
        if not np.all(np.isfinite(e)) or abs(float(e[-1])) > 1e3:
            return _PENALTY
        return _criterion(self.criterion, self.t, e)


def _grid(g: FOTF, tfinal: float, dt: float | None) -> FloatArray:
    h = tfinal / 1000.0 if dt is None else dt
    tau = g.delay
    if g.num.nterms:
        tau = max(tau, float(np.max(g.num.delays)) + g.delay)
    if tau > 0:
        h = tau / math.ceil(tau / h - 1e-9)
    n = math.ceil(tfinal / h - 1e-9)
    return np.arange(n + 1, dtype=float) * h


def _initial(g: FOTF, structure: str) -> FloatArray:
    """Ziegler-Nichols-like start from the ultimate gain of the exact response."""
    from ..analysis import margin

    gm, _pm, wpc, _wcp = margin(g)
    if math.isfinite(gm) and math.isfinite(wpc) and wpc > 0:
        ku, tu = gm, 2 * math.pi / wpc
        kp, ki, kd = 0.6 * ku, 0.6 * ku / (0.5 * tu), 0.6 * ku * 0.125 * tu
    else:
        k0 = abs(g.dcgain())
        kp = 1.0 / k0 if math.isfinite(k0) and k0 > 0 else 1.0
        ki, kd = kp, 0.1 * kp
    full = {"Kp": kp, "Ki": ki, "Kd": kd, "lam": 1.0, "mu": 1.0}
    return np.array([full[nm] for nm in _STRUCTURES[structure]])


def tune_optimal(
    plant: Any,
    structure: str = "fopid",
    criterion: str = "itae",
    *,
    tfinal: float | None = None,
    dt: float | None = None,
    input: str = "setpoint",
    x0: Any = None,
    u_limits: tuple[float, float] | None = None,
    maxfev: int | None = None,
    callback: Callable[[OptimizationProgress], bool | None] | None = None,
) -> TuningResult:
    """Minimize an integral error criterion of the closed-loop step.

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction
        Plant G(s) (delays allowed), e.g. ``"1/(s+1)^5"``.
    structure : {"fopid", "pid", "fopi", "pi"}, default "fopid"
        Controller searched: Kp + Ki s^-lam + Kd s^mu with the free
        parameters (Kp, Ki, Kd, lam, mu), (Kp, Ki, Kd), (Kp, Ki, lam) or
        (Kp, Ki); gains >= 0, orders in [0.01, 1.99].
    criterion : {"itae", "ise", "iae", "itse", "ft-itae"}, default "itae"
        J = int_0^tfinal of t|e|, e^2, |e|, t e^2 or (finite-time) t|e|
        (13.51); "ft-itae" requires ``tfinal`` (the book's t_f).
    tfinal : float, optional
        Horizon in seconds. Default: 40/wcp of the loop with the initial
        controller (long enough for "ise"/"itae" to have converged for a
        well-damped loop); required for "ft-itae".
    dt : float, optional
        Simulation step; default tfinal/1000 (rounded so a delay is a whole
        number of steps).
    input : {"setpoint", "disturbance"}, default "setpoint"
        Unit step at the reference (e = r - y) or a unit load disturbance
        at the plant input (e = -y).
    x0 : array_like, optional
        Initial parameters in the order of ``structure``; default from the
        ultimate gain Ku and period Tu of the exact response (ZN PID: 0.6 Ku,
        0.6 Ku/(0.5 Tu), 0.6 Ku Tu/8, orders 1).
    u_limits : (float, float), optional
        Actuator saturation (u_min, u_max) applied to the controller output
        (nonlinear, step-by-step simulation).
    maxfev : int, optional
        Budget of cost evaluations; default 200 times the number of
        parameters (as ``fminsearch``).
    callback : callable, optional
        Called after every evaluation with an :class:`OptimizationProgress`;
        returning True stops the search (the best point so far is returned).

    Returns
    -------
    TuningResult
        ``controller = fopid(Kp, Ki, Kd, lam, mu)``; ``params`` has all five
        keys (fixed ones at 0 or 1); ``achieved``: the criterion value under
        its name (``"itae"``, ...), ``nfev``, ``tfinal``, and the loop
        re-measured on the exact response (``stable``, ``gm``, ``pm``,
        ``wcg``, ``wcp``, ``flatness``, ``ms``, ``mt``; for the linear loop
        also when ``u_limits`` is set). ``success`` when the optimizer
        converged (or was stopped by the callback) to a stable loop.

    Raises
    ------
    ValueError
        If an argument is out of range, "ft-itae" has no ``tfinal``, or
        ``u_limits`` is not (low, high) with low < high.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    Each evaluation is one simulation: O(N log N) for the linear loop (N ~
    1000 steps: ~10-50 ms), O(N log^2 N) plus a Python step loop with
    ``u_limits`` (~50-100 ms). Nelder-Mead needs O(100) evaluations per
    parameter, so a FOPID search takes seconds to minutes; pass ``maxfev``
    and a ``callback`` for progress. The simulation is first-order accurate
    in the step for fractional loops (GL), so costs carry an O(dt) bias that
    is the same for every candidate. Unstable or diverging candidates get a
    large penalty. The book's results (Example 21, Table 13.1) are not all
    mutually consistent (docs/errata.md E13.28).

    References
    ----------
    Book §13.4.1, eq. (13.51); §13.4.2, eq. (13.52) and Examples 21, 23;
    §13.4.3, eq. (13.53) and Example 24; docs/errata.md E13.28-31.
    """
    g = as_plant(plant)
    st = check_option("structure", structure, tuple(sorted(_STRUCTURES)))
    crit = check_option("criterion", criterion, _CRITERIA)
    inp = check_option("input", input, ("disturbance", "setpoint"))
    if crit == "ft-itae" and tfinal is None:
        raise ValueError("criterion 'ft-itae' needs tfinal (the finite horizon t_f)")
    lims = None
    if u_limits is not None:
        try:
            ulo, uhi = u_limits
        except (TypeError, ValueError) as exc:
            raise TypeError(f"u_limits must be a pair (u_min, u_max), got {u_limits!r}") from exc
        ulo = check_real("u_limits[0]", ulo)
        uhi = check_real("u_limits[1]", uhi)
        if not ulo < uhi:
            raise ValueError(f"u_limits must have u_min < u_max, got {u_limits!r}")
        lims = (ulo, uhi)
    names = _STRUCTURES[st]
    if x0 is None:
        x = _initial(g, st)
    else:
        x = as_float_array("x0", x0)
        if x.shape != (len(names),):
            raise ValueError(f"x0 must have shape ({len(names)},) for {st!r}, got {x.shape}")
    nmax = 200 * len(names) if maxfev is None else check_int("maxfev", maxfev, ge=1)
    bnds: list[tuple[float, float | None]] = [
        (0.01, 1.99) if nm in ("lam", "mu") else (0.0, None) for nm in names
    ]
    x = np.array(
        [
            max(v, b[0]) if b[1] is None else min(max(v, b[0]), b[1])
            for v, b in zip(x, bnds, strict=True)
        ]
    )
    if tfinal is None:
        m0 = measure_loop(fopid(**_full_params(st, x)) * g)
        wcp = m0["wcp"] if math.isfinite(m0["wcp"]) and m0["wcp"] > 0 else 1.0
        tf = 40.0 / wcp
    else:
        tf = check_real("tfinal", tfinal, gt=0.0)
    h = None if dt is None else check_real("dt", dt, gt=0.0, lt=tf)
    t = _grid(g, tf, h)
    obj = _Objective(g, st, crit, t, inp == "disturbance", lims)

    state: dict[str, Any] = {"nfev": 0, "best": math.inf, "x": x.copy(), "why": ""}

    def fun(z: FloatArray) -> float:
        j = obj.cost(np.asarray(z, dtype=float))
        state["nfev"] += 1
        if j < state["best"]:
            state["best"], state["x"] = j, np.array(z, dtype=float)
        if callback is not None:
            prog = OptimizationProgress(
                state["nfev"], j, state["best"], _full_params(st, state["x"])
            )
            if callback(prog):
                state["why"] = "stopped by the callback"
                raise _Stop
        if state["nfev"] >= nmax:
            state["why"] = "stopped at the evaluation budget"
            raise _Stop
        return j

    stopped = False
    converged = False
    try:
        res = sopt.minimize(
            fun,
            x,
            method="Nelder-Mead",
            bounds=bnds,
            options={"maxfev": nmax, "xatol": 1e-6, "fatol": 1e-9, "adaptive": len(names) > 3},
        )
        converged = bool(res.success)
    except _Stop:
        stopped = True
    xb = state["x"]
    params = _full_params(st, xb)
    C = fopid(**params)
    ach = measure_loop(C * g)
    jbest = float(state["best"])
    ach[crit] = jbest
    ach["nfev"] = float(state["nfev"])
    ach["tfinal"] = tf
    by_user = state["why"] == "stopped by the callback"
    ok = bool(ach["stable"]) and jbest < _PENALTY and (converged or by_user)
    how = "converged" if converged else (state["why"] if stopped else "did not converge")
    msg = f"Nelder-Mead {how} after {state['nfev']} simulations; {crit} = {jbest:.6g}"
    if not ach["stable"]:
        msg += "; the closed loop is not stable"
    _LOG.debug(msg)
    return TuningResult(C, params, ach, ok, msg)
