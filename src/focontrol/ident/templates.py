"""Model templates of the time-domain identification (process models).

Each template maps named parameters to an FO model

    y = d u + [num(s) / den(s)] e^{-L s} u,

the direct term d split off so that the simulated part is strictly proper
(the Lubich quadrature then keeps its order for a step input).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .._typing import FloatArray

__all__ = ["TEMPLATES", "Parts", "Template"]


@dataclass(frozen=True)
class Parts:
    """d, num (coeffs, orders), den (coeffs, orders) and the delay L."""

    direct: float
    num: tuple[FloatArray, FloatArray]
    den: tuple[FloatArray, FloatArray]
    delay: float


@dataclass(frozen=True)
class Template:
    """Parameter names, bounds, the model map and a default start."""

    name: str
    formula: str
    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    parts: Callable[[FloatArray], Parts]
    start: Callable[[FloatArray, FloatArray, FloatArray], FloatArray]


def _arr(*x: float) -> FloatArray:
    return np.array(x, dtype=float)


def _step_features(t: FloatArray, u: FloatArray, y: FloatArray) -> tuple[float, float, float]:
    """Static gain, apparent dead time and 63 % time of step-like data."""
    du = float(u[-1] - u[0]) if abs(u[-1] - u[0]) > 0 else float(u[-1])
    du = du if du != 0 else 1.0
    tail = max(1, y.size // 20)
    dy = float(np.mean(y[-tail:]) - y[0])
    k = dy / du if dy != 0 else 1.0
    span = float(t[-1] - t[0]) or 1.0
    rel = (y - y[0]) / dy if dy != 0 else np.zeros_like(y)
    i2 = int(np.argmax(rel > 0.02)) if np.any(rel > 0.02) else 0
    i63 = int(np.argmax(rel > 0.632)) if np.any(rel > 0.632) else y.size - 1
    lag = float(t[i2] - t[0])
    tau = max(float(t[i63] - t[0]) - lag, span / 100)
    return k, lag, tau


def _fofopdt(p: FloatArray) -> Parts:
    k, lag, tc, al = p
    return Parts(0.0, (_arr(k), _arr(0.0)), (_arr(tc, 1.0), _arr(al, 0.0)), lag)


def _fofopdt_start(t: FloatArray, u: FloatArray, y: FloatArray) -> FloatArray:
    k, lag, tau = _step_features(t, u, y)
    return _arr(k, 0.8 * lag, tau, 0.9)


def _foipdt(p: FloatArray) -> Parts:
    k, lag, al = p
    return Parts(0.0, (_arr(k), _arr(0.0)), (_arr(1.0), _arr(al)), lag)


def _foipdt_start(t: FloatArray, u: FloatArray, y: FloatArray) -> FloatArray:
    span = float(t[-1] - t[0]) or 1.0
    du = float(np.mean(u)) or 1.0
    dy = float(y[-1] - y[0])
    _, lag, _ = _step_features(t, u, y)
    return _arr(dy / du / span if dy != 0 else 1.0, 0.8 * lag, 1.0)


def _fotwopole(p: FloatArray) -> Parts:
    k, t1, al, t2, be, lag = p
    return Parts(0.0, (_arr(k), _arr(0.0)), (_arr(t2, t1, 1.0), _arr(be, al, 0.0)), lag)


def _fotwopole_start(t: FloatArray, u: FloatArray, y: FloatArray) -> FloatArray:
    k, lag, tau = _step_features(t, u, y)
    return _arr(k, tau, 0.8, 0.1 * tau**1.6, 1.6, 0.8 * lag)


def _randles(p: FloatArray) -> Parts:
    rs, qc, al, rct, sg, nu = p
    # Z = Rs + (Rct s^nu + sigma) / (Q Rct s^(al+nu) + s^nu + Q sigma s^al)
    num = (_arr(rct, sg), _arr(nu, 0.0))
    den = (_arr(qc * rct, 1.0, qc * sg), _arr(al + nu, nu, al))
    return Parts(rs, num, den, 0.0)


def _randles_start(t: FloatArray, u: FloatArray, y: FloatArray) -> FloatArray:
    du = float(np.max(np.abs(u))) or 1.0
    y1 = float(y[1]) if y.size > 1 else float(y[0])
    rs = abs(y1) / du or 1.0
    span = float(t[-1]) or 1.0
    return _arr(rs, span / (10.0 * rs), 0.8, 10.0 * rs, rs * math.sqrt(span), 0.5)


_INF = math.inf
TEMPLATES: dict[str, Template] = {
    "fofopdt": Template(
        "fofopdt",
        "K e^{-L s} / (T s^alpha + 1)",
        ("K", "L", "T", "alpha"),
        (-_INF, 0.0, 1e-12, 0.01),
        (_INF, _INF, _INF, 2.0),
        _fofopdt,
        _fofopdt_start,
    ),
    "foipdt": Template(
        "foipdt",
        "K e^{-L s} / s^alpha",
        ("K", "L", "alpha"),
        (-_INF, 0.0, 0.01),
        (_INF, _INF, 2.0),
        _foipdt,
        _foipdt_start,
    ),
    "fotwopole": Template(
        "fotwopole",
        "K e^{-L s} / (T2 s^beta + T1 s^alpha + 1)",
        ("K", "T1", "alpha", "T2", "beta", "L"),
        (-_INF, 0.0, 0.01, 1e-12, 0.01, 0.0),
        (_INF, _INF, 2.0, _INF, 3.0, _INF),
        _fotwopole,
        _fotwopole_start,
    ),
    "randles": Template(
        "randles",
        "Rs + 1/(Q s^alpha + 1/(Rct + sigma s^-nu))",
        ("Rs", "Q", "alpha", "Rct", "sigma", "nu"),
        (0.0, 1e-300, 0.01, 0.0, 0.0, 0.01),
        (_INF, _INF, 1.0, _INF, _INF, 1.0),
        _randles,
        _randles_start,
    ),
}
