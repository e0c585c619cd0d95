"""Sliding surfaces for the buck converter (Book §18.4, Table 18.1).

Four surfaces on the output-voltage error e = v_r - v_c:

* PID (18.31): S = K_p e + K_i int e + K_d de/dt;
* PI (18.36): S = i_r - i_L, i_r = K_p e + K_i int e;
* PI^lambda D^mu (18.40): S = K_p e + K_i D^-lambda e + K_d D^mu e;
* PI^lambda (18.49): S = K_p e + K_i D^-lambda e - i_L.

For each: the ideal sliding dynamics (S = 0, v_r a constant reference
applied as a step, whose derivatives are dropped as in (18.32)) as an
FOTF from v_r to v_c, and the existence/reachability bounds
(18.35), (18.38), (18.45)-(18.46), (18.51)-(18.52) at a stated reference
voltage (the book never gives v_r; default 10 V, docs/errata.md E18.12).
The fractional bounds contain fractional derivatives of the constant v_r:
under the Riemann-Liouville reading D^beta v_r = v_r t^-beta/Gamma(1 -
beta) is time-varying, under the Caputo reading it is 0 and the bound is
void (docs/errata.md E18.11); both are reported. A negative beta is a
fractional integral, the same under both readings.

The bounds are the book's, derived with R_L = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._typing import FloatArray
from .._validation import as_float_array, check_option, check_real
from ..lti import FOTF
from ..lti.fpoly import FPoly
from .buck import BuckConverter, buck_converter

__all__ = [
    "TABLE_18_1",
    "ExistenceBound",
    "SlidingSurface",
    "existence_region",
    "sliding_dynamics",
]


@dataclass(frozen=True)
class SlidingSurface:
    """Gains of one sliding surface (Book Table 18.1).

    Attributes
    ----------
    name : str
        "PID", "PI", "PIlDm" (PI^lambda D^mu) or "PIl" (PI^lambda).
    K_p, K_i, K_d : float
        Gains (K_d = 0 for the current-based surfaces PI and PI^lambda).
    lam, mu : float
        Orders of the integral and the derivative (1 for the integer
        surfaces; mu unused by PI and PI^lambda).
    """

    name: str
    K_p: float
    K_i: float
    K_d: float
    lam: float
    mu: float

    @property
    def current_based(self) -> bool:
        """True for S = i_r - i_L (PI, PI^lambda)."""
        return self.name in ("PI", "PIl")


#: Table 18.1 of the book, exactly.
TABLE_18_1: dict[str, SlidingSurface] = {
    "PID": SlidingSurface("PID", 1.0, 20.0, 0.25e-3, 1.0, 1.0),
    "PI": SlidingSurface("PI", 0.2, 15.0, 0.0, 1.0, 1.0),
    "PIlDm": SlidingSurface("PIlDm", 100.0, 20.0, 0.125e-4, 1.06, 0.90),
    "PIl": SlidingSurface("PIl", 0.2, 25.0, 0.0, 1.06, 1.0),
}


@dataclass(frozen=True)
class ExistenceBound:
    """One existence/reachability inequality 0 < value < bound.

    Attributes
    ----------
    name : str
        The inequality, e.g. "K_p/K_d (18.35)".
    value : float
        Its left-hand side with the surface's gains.
    bound : numpy.ndarray
        Right-hand side at the times ``t`` (constant for the integer
        surfaces; inf where the Caputo reading voids it).
    holds : bool
        0 < value < bound at every t.
    """

    name: str
    value: float
    bound: FloatArray
    holds: bool


def _surface(surface: SlidingSurface | str) -> SlidingSurface:
    if isinstance(surface, SlidingSurface):
        return surface
    key = check_option("surface", surface, TABLE_18_1)
    return TABLE_18_1[key]


def sliding_dynamics(surface: SlidingSurface | str, model: BuckConverter | None = None) -> FOTF:
    """Ideal sliding dynamics V_c(s)/V_r(s) on S = 0 (Book (18.32) corrected).

    Parameters
    ----------
    surface : SlidingSurface or str
        The surface or a Table 18.1 key ("PID", "PI", "PIlDm", "PIl").
    model : BuckConverter, optional
        Converter (default :func:`buck_converter`); C and R enter the
        current-based surfaces.

    Returns
    -------
    FOTF
        PID and PI^lambda D^mu: K_i/(K_d s^(lam+mu) + K_p s^lam + K_i);
        PI and PI^lambda: K_i/(C s^(1+lam) + (K_p + 1/R) s^lam + K_i).
        Table 18.1: PID poles -20.10, -3979.9 (s^2 + 4000 s + 80000); PI
        poles -73.16, -4271.6; both fractional ones are stable
        (:func:`focontrol.stability`).

    Raises
    ------
    ValueError
        If ``surface`` is an unknown key or its gains give a degenerate
        denominator.

    Notes
    -----
    Exact; O(1). Derived from S = 0 with i_L = C dv_c/dt + v_c/R (18.34);
    the right-hand side of (18.32) is (K_i/K_d) v_r (docs/errata.md E18.7)
    and the PI dynamics are second order (E18.9).

    References
    ----------
    Book §18.4.2, eqs. (18.31)-(18.32), (18.36), (18.40), (18.49).
    """
    s = _surface(surface)
    m = buck_converter() if model is None else model
    if s.current_based:
        c = [m.params.C, s.K_p + 1.0 / m.params.R, s.K_i]
        orders = [1.0 + s.lam, s.lam, 0.0]
    else:
        c = [s.K_d, s.K_p, s.K_i]
        orders = [s.lam + s.mu, s.lam, 0.0]
    if c[0] <= 0.0 or s.K_i <= 0.0:
        raise ValueError(f"surface {s.name!r} needs K_d > 0 (or C > 0) and K_i > 0, got {s!r}")
    return FOTF(FPoly([s.K_i], [0.0]), None, FPoly(c, orders))


def existence_region(
    surface: SlidingSurface | str,
    *,
    v_r: float = 10.0,
    reading: str = "caputo",
    t: FloatArray | list[float] | None = None,
    model: BuckConverter | None = None,
) -> list[ExistenceBound]:
    """Existence/reachability bounds of a sliding surface (Book §18.4).

    Parameters
    ----------
    surface : SlidingSurface or str
        The surface or a Table 18.1 key.
    v_r : float, default 10
        Reference voltage in V, 0 < v_r < V_g (the book never states it;
        docs/errata.md E18.12).
    reading : {"caputo", "rl"}, default "caputo"
        How the fractional derivatives of the constant v_r in (18.45),
        (18.46), (18.52) are read (docs/errata.md E18.11).
    t : array_like, optional
        Times (s, > 0) at which the Riemann-Liouville bounds are
        evaluated (default [1e-3, 1e-2, 0.1, 1]).
    model : BuckConverter, optional
        Converter (default :func:`buck_converter`).

    Returns
    -------
    list of ExistenceBound
        Two inequalities: (18.35) for PID, (18.38) for PI, (18.45)-(18.46)
        for PI^lambda D^mu, (18.51)-(18.52) for PI^lambda (with v_c = v_r
        and V_e read as V_g). At v_r = 10 V every Table 18.1 surface meets
        its bounds except PI^lambda D^mu under the RL reading, where K_p/K_d
        = 8e6 exceeds (18.45) (1.9e4-3.9e4 for t in [1 ms, 1 s]).

    Raises
    ------
    ValueError
        If an argument is out of range (the message names it).

    Notes
    -----
    Closed forms; O(len(t)). The K_i/K_d bound of (18.35) comes from the
    start-up point (v_c = 0, i_L = 0), the K_p/K_d bound from (v_c = v_r,
    i_L = 0) (docs/errata.md E18.8).

    References
    ----------
    Book §18.4.2, eqs. (18.35), (18.38), (18.45)-(18.46), (18.51)-(18.52).
    """
    s = _surface(surface)
    m = buck_converter() if model is None else model
    p = m.params
    vr = check_real("v_r", v_r, gt=0.0, lt=p.V_g)
    rd = check_option("reading", reading, ("caputo", "rl"))
    tt = as_float_array("t", [1e-3, 1e-2, 0.1, 1.0] if t is None else t)
    if np.any(tt <= 0.0):
        raise ValueError(f"t must be > 0, got {tt!r}")

    def dconst(beta: float) -> FloatArray:
        """D^beta applied to v_r (beta > 0: derivative; < 0: integral)."""
        if beta == 0.0:
            return np.full(tt.shape, vr)
        if beta > 0.0 and rd == "caputo":
            return np.zeros(tt.shape)
        return np.asarray(vr * tt ** (-beta) / math.gamma(1.0 - beta))

    def bound(name: str, value: float, rhs: FloatArray) -> ExistenceBound:
        with np.errstate(divide="ignore"):
            b = np.asarray(np.broadcast_to(rhs, tt.shape), dtype=float)
        return ExistenceBound(name, value, b, bool(np.all((value > 0.0) & (value < b))))

    L, C, R, Vg = p.L, p.C, p.R, p.V_g
    if s.name == "PI":
        return [
            bound("K_i (18.38)", s.K_i, np.asarray(Vg / (L * vr))),
            bound("K_p (18.38)", s.K_p, np.asarray((Vg - vr) / vr * R * C / L)),
        ]
    if s.name == "PIl":
        d = dconst(1.0 - s.lam)
        with np.errstate(divide="ignore"):
            ki = Vg / (L * d)
        return [
            bound("K_p (18.51)", s.K_p, np.asarray(R * C / L * (Vg - vr) / vr)),
            bound("K_i (18.52)", s.K_i, np.where(d == 0.0, np.inf, ki)),
        ]
    if s.K_d <= 0.0:
        raise ValueError(f"surface {s.name!r} needs K_d > 0, got {s.K_d!r}")
    num_p = R * Vg / L - R * vr / L + vr / (R * C)
    if s.name == "PID":
        return [
            bound("K_i/K_d (18.35)", s.K_i / s.K_d, np.asarray(Vg / (L * C * vr))),
            bound(
                "K_p/K_d (18.35)",
                s.K_p / s.K_d,
                np.asarray(1.0 / (R * C) + R / L * (Vg / vr - 1.0)),
            ),
        ]
    d1 = dconst(1.0 - s.mu)
    d2 = dconst(2.0 - s.mu - s.lam)
    with np.errstate(divide="ignore"):
        bp = np.where(d1 == 0.0, np.inf, num_p / np.where(d1 == 0.0, 1.0, d1))
        bi = np.where(d2 == 0.0, np.inf, Vg / (L * C * np.where(d2 == 0.0, 1.0, d2)))
    return [
        bound("K_p/K_d (18.45)", s.K_p / s.K_d, bp),
        bound("K_i/K_d (18.46)", s.K_i / s.K_d, bi),
    ]
