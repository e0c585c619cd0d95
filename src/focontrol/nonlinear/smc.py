"""Sliding-mode control of the double integrator, integer and fractional (Book §11.1).

Plant (11.1) y'' = u, with four laws:

* ``"vsc"`` -- switched gain (11.4), u = -k1 y if y y' < 0 else -k2 y;
* ``"relay"`` -- u = -rho sw(S), S = m y + y' (11.5)-(11.7);
* ``"integer"`` -- (11.11), u = -(m + Phi) y' - Phi m y - rho sw(S);
* ``"fractional"`` -- the fractional switching function (11.12)
  S = m y + y^(1+alpha) with the control (11.16)
  u = -m y^(1-alpha) - rho I^beta sw(S) (docs/errata.md, E11.1-E11.3).

``sw`` is the switching function: ``"sign"``, ``"sat"`` (a boundary layer
of half-width ``boundary``, sat(S/boundary)) or ``"smooth"``
(S/(|S| + boundary)). The controller runs at the sampling period h with a
zero-order hold (the plant is advanced exactly over each period), as the
book's fixed-step Simulink runs. The fractional operators act on y' (which
starts at 0), so the Caputo and Riemann-Liouville readings agree:
y^(1+alpha) = D^alpha y' and y^(1-alpha) = I^alpha y'. Each is realized by
``operator="oustaloup"`` (5th-order Oustaloup filter on [1e-2, 1e2] rad/s,
Tustin-discretized, as the book) or ``operator="exact"`` (full-memory
Grunwald-Letnikov sums, O(k) per step).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._typing import FloatArray
from .._validation import check_int, check_option, check_real

__all__ = [
    "SMCResult",
    "fractional_reaching_time",
    "fractional_surface_margins",
    "integer_reaching_time",
    "simulate_smc",
    "sliding_dynamics",
]

_LAWS = ("vsc", "relay", "integer", "fractional")
_SWITCH = ("sign", "sat", "smooth")
_OPS = ("oustaloup", "exact")
_RHO = {"relay": 1.0, "integer": 0.3, "fractional": 1.8}


@dataclass(frozen=True)
class SMCResult:
    """Simulated sliding-mode loop and its figures of merit.

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Sample instants.
    y, yd, u, s : numpy.ndarray, shape (n,)
        Output, velocity, control and switching function (S = y y' for
        ``"vsc"``, which has no surface).
    law, switching, operator : str
        The configuration.
    reaching_time : float or None
        First zero crossing of S, or with "sat"/"smooth" first entry into
        the boundary layer |S| <= boundary (linear interpolation between
        samples); None for ``"vsc"`` or if the surface is never reached.
    chattering : float
        Half the peak-to-peak of u minus its 0.1 s moving average over the
        last quarter of the run (the high-frequency switching amplitude).
    s_band : float
        max |S| over the last quarter of the run.
    tracking_error : float
        max |y| over the last quarter of the run (the reference is 0).
    ise : float
        Integral of y^2 over the run (rectangle rule).
    """

    t: FloatArray = field(repr=False)
    y: FloatArray = field(repr=False)
    yd: FloatArray = field(repr=False)
    u: FloatArray = field(repr=False)
    s: FloatArray = field(repr=False)
    law: str
    switching: str
    operator: str
    reaching_time: float | None
    chattering: float
    s_band: float
    tracking_error: float
    ise: float


def _unit(name: str, x: Any) -> float:
    return check_real(name, x, gt=0.0, lt=1.0)


def sliding_dynamics(t: Any, y0: float, m: float, alpha: float = 0.0) -> FloatArray:
    """Output on the sliding surface, Book (11.9) and (11.13).

    Parameters
    ----------
    t : array_like
        Times since the surface was reached, >= 0.
    y0 : float
        Output when the surface is reached (zero velocity for alpha > 0).
    m : float
        Surface slope, > 0.
    alpha : float, default 0.0
        0 for the integer surface (11.5); 0 < alpha < 1 for (11.12).

    Returns
    -------
    numpy.ndarray
        y0 exp(-m t) for alpha = 0 (11.9); y0 E_{1+alpha}(-m t^{1+alpha})
        for the fractional surface, the solution of (11.13)
        D^{1+alpha} y = -m y (Caputo, y'(0) = 0).

    Raises
    ------
    ValueError
        If m <= 0, alpha is outside [0, 1) or t < 0.

    References
    ----------
    Book §11.1.2, eq. (11.9); §11.1.3.1, eqs. (11.12)-(11.14), with
    docs/errata.md, E11.2.
    """
    from ..special import mittag_leffler

    tt = np.asarray(t, dtype=float)
    if np.any(tt < 0) or not np.all(np.isfinite(tt)):
        raise ValueError("t must be finite and >= 0")
    a = check_real("alpha", alpha, ge=0.0, lt=1.0)
    mm = check_real("m", m, gt=0.0)
    y = check_real("y0", y0)
    if a == 0.0:
        return np.asarray(y * np.exp(-mm * tt), dtype=np.float64)
    ml = np.real(np.asarray(mittag_leffler(-mm * tt ** (1 + a), 1 + a), dtype=complex))
    return np.asarray(y * ml, dtype=np.float64)


def fractional_surface_margins(m: float, alpha: float) -> tuple[float, float]:
    """Crossover and phase margin of the sliding dynamics s^{1+alpha} + m, (11.14).

    Parameters
    ----------
    m : float
        Surface slope, > 0.
    alpha : float
        Order of (11.12), 0 < alpha < 1.

    Returns
    -------
    omega_c : float
        Gain crossover m^{1/(1+alpha)} of the loop m/s^{1+alpha}.
    phase_margin_deg : float
        (1 - alpha) 90 deg: the overshoot grows with alpha.

    Raises
    ------
    ValueError
        If m <= 0 or alpha is outside (0, 1).

    References
    ----------
    Book §11.1.3.1, eq. (11.14).
    """
    mm = check_real("m", m, gt=0.0)
    a = _unit("alpha", alpha)
    return mm ** (1.0 / (1.0 + a)), (1.0 - a) * 90.0


def integer_reaching_time(s0: float, phi: float, rho: float) -> float:
    """Reaching time of law (11.11): S' = -Phi S - rho sgn S from S(0) = s0.

    Parameters
    ----------
    s0 : float
        Initial switching function m y(0) + y'(0).
    phi, rho : float
        Gains of (11.11), > 0.

    Returns
    -------
    float
        ln(1 + Phi |s0| / rho) / Phi (ln 11 = 2.398 s for the book's
        m = Phi = 1, rho = 0.3, y(0) = 3).

    Raises
    ------
    ValueError
        If phi <= 0 or rho <= 0.

    References
    ----------
    Book §11.1.2, eq. (11.11), Fig. 11.4.
    """
    s = abs(check_real("s0", s0))
    f = check_real("phi", phi, gt=0.0)
    r = check_real("rho", rho, gt=0.0)
    return math.log1p(f * s / r) / f


def fractional_reaching_time(s0: float, rho: float, alpha: float, beta: float) -> float:
    """First reaching time of law (11.16) on surface (11.12).

    Parameters
    ----------
    s0 : float
        Initial switching function S(0) != 0.
    rho : float
        Switching gain, > 0.
    alpha, beta : float
        Orders of (11.12) and (11.16), 0 < alpha, beta < 1.

    Returns
    -------
    float
        (|s0| Gamma(2 + beta - alpha) / rho)^{1/(1 + beta - alpha)}: while
        sgn S has kept its initial sign, (11.17) gives
        S(t) = s0 - sgn(s0) rho t^{1+beta-alpha}/Gamma(2 + beta - alpha).
        1.659 s for the book's alpha = 0.2, beta = 0.4, rho = 1.8, S(0) = 3.

    Raises
    ------
    ValueError
        If s0 = 0, rho <= 0 or an order is outside (0, 1).

    Notes
    -----
    This is exact up to the first crossing only. After S has switched, the
    memory of I^{beta-alpha} sgn S keeps the past sign, and S S' < 0 is not
    guaranteed: the reachability argument of (11.17)-(11.19) is a heuristic
    (docs/errata.md, E11.3).

    References
    ----------
    Book §11.1.3.3, eqs. (11.17)-(11.19), with docs/errata.md, E11.3.
    """
    s = check_real("s0", s0)
    if s == 0.0:
        raise ValueError("s0 must be nonzero (the surface is already reached)")
    r = check_real("rho", rho, gt=0.0)
    g = _unit("beta", beta) - _unit("alpha", alpha)
    return float((abs(s) * math.gamma(2.0 + g) / r) ** (1.0 / (1.0 + g)))


# ------------------------------------------------------------------ operators


class _GL:
    """Full-memory Grunwald-Letnikov D^order (order < 0: integral), O(k) per step."""

    def __init__(self, order: float, h: float, n: int) -> None:
        from ..special import gl_weights

        self.w = gl_weights(order, n) * h**-order
        self.hist = np.zeros(n)
        self.k = 0

    def __call__(self, x: float) -> float:
        k = self.k
        self.hist[k] = x
        self.k += 1
        return float(self.w[: k + 1] @ self.hist[k::-1])


class _Oustaloup:
    """Tustin-discretized Oustaloup filter of s^order."""

    def __init__(self, order: float, h: float, wb: float, wh: float, n: int) -> None:
        from ._ops import oustaloup_tustin_ss

        self.A, self.B, self.C, self.D = oustaloup_tustin_ss(order, h, wb, wh, n)
        self.x = np.zeros(self.A.shape[0])

    def __call__(self, u: float) -> float:
        y = float(self.C @ self.x) + self.D * u
        self.x = self.A @ self.x + self.B * u
        return y


def _switch(kind: str, s: float, width: float) -> float:
    if kind == "sign":
        return float(np.sign(s))
    if kind == "sat":
        return max(-1.0, min(1.0, s / width))
    return s / (abs(s) + width)


def _moving_average(x: FloatArray, w: int) -> FloatArray:
    if w <= 1 or x.size < w:
        return x.copy()
    c = np.cumsum(np.concatenate([[0.0], x]))
    core = (c[w:] - c[:-w]) / w
    pad_l = (x.size - core.size) // 2
    return np.concatenate(
        [np.full(pad_l, core[0]), core, np.full(x.size - core.size - pad_l, core[-1])]
    )


def simulate_smc(
    law: str = "fractional",
    *,
    m: float = 1.0,
    phi: float = 1.0,
    rho: float | None = None,
    alpha: float = 0.2,
    beta: float = 0.4,
    k1: float = 0.5,
    k2: float = 1.5,
    switching: str = "sign",
    boundary: float = 0.05,
    operator: str = "oustaloup",
    wb: float = 1e-2,
    wh: float = 1e2,
    N: int = 5,
    y0: float = 3.0,
    yd0: float = 0.0,
    t_final: float = 10.0,
    h: float = 1e-3,
) -> SMCResult:
    """Simulate the double integrator under a sliding-mode law, Book §11.1.

    Parameters
    ----------
    law : {"vsc", "relay", "integer", "fractional"}, default "fractional"
        (11.4), (11.7), (11.11) or (11.16) with (11.12).
    m : float, default 1.0
        Surface slope, > 0.
    phi : float, default 1.0
        Reaching rate Phi of (11.11), > 0.
    rho : float, optional
        Switching gain, > 0; default the book's 1 (relay), 0.3 (integer,
        Fig. 11.4), 1.8 (fractional, Fig. 11.5).
    alpha, beta : float, default 0.2, 0.4
        Orders of (11.12) and (11.16), 0 < alpha, beta < 1.
    k1, k2 : float, default 0.5, 1.5
        Gains of (11.4), 0 < k1 < 1 < k2 (Figs. 11.1-11.2).
    switching : {"sign", "sat", "smooth"}, default "sign"
        Switching function; "sat" and "smooth" use ``boundary``.
    boundary : float, default 0.05
        Boundary-layer half-width, > 0.
    operator : {"oustaloup", "exact"}, default "oustaloup"
        Realization of the fractional operators (see the module notes).
    wb, wh : float, default 1e-2, 1e2
        Oustaloup band, 0 < wb < wh < pi/h.
    N : int, default 5
        Oustaloup order.
    y0, yd0 : float, default 3.0, 0.0
        Initial output and velocity.
    t_final : float, default 10.0
        Simulated time in seconds.
    h : float, default 1e-3
        Sampling period of the controller (ZOH), 0 < h <= t_final / 10.

    Returns
    -------
    SMCResult
        Time series and reaching time, chattering amplitude, tracking error
        and ISE side by side.

    Raises
    ------
    ValueError
        If an argument is outside its range (e.g. k1 >= 1, alpha >= 1, a
        band above the Nyquist frequency).

    Notes
    -----
    The sampled loop converges to the continuous one at order 1 in h (ZOH;
    the Grunwald-Letnikov sums are order 1 too); with ``"sign"`` the
    chattering itself is O(h). Cost O(n) per step with "oustaloup", O(k)
    at step k with "exact" (O(n^2) in all: 10^4 steps take about a second).

    References
    ----------
    Book §11.1.2-11.1.3, eqs. (11.1)-(11.19), Figs. 11.1-11.5, with
    docs/errata.md, E11.1-E11.3.
    """
    lw = check_option("law", law, _LAWS)
    sw = check_option("switching", switching, _SWITCH)
    op = check_option("operator", operator, _OPS)
    mm = check_real("m", m, gt=0.0)
    f = check_real("phi", phi, gt=0.0)
    r = _RHO.get(lw, 0.0) if rho is None else check_real("rho", rho, gt=0.0)
    a = _unit("alpha", alpha)
    b = _unit("beta", beta)
    g1 = check_real("k1", k1, gt=0.0, lt=1.0)
    g2 = check_real("k2", k2, gt=1.0)
    width = check_real("boundary", boundary, gt=0.0)
    tf = check_real("t_final", t_final, gt=0.0)
    step = check_real("h", h, gt=0.0, le=tf / 10.0)
    n = math.floor(tf / step + 1e-9) + 1
    if lw == "fractional":
        if op == "exact":
            d_a: Any = _GL(a, step, n)
            i_a: Any = _GL(-a, step, n)
            i_b: Any = _GL(-b, step, n)
        else:
            lo = check_real("wb", wb, gt=0.0)
            hi = check_real("wh", wh, gt=lo)
            if not hi < math.pi / step:
                raise ValueError(f"wh must be below pi/h = {math.pi / step:g}, got {hi:g}")
            order = check_int("N", N, ge=1)
            d_a, i_a, i_b = (_Oustaloup(q, step, lo, hi, order) for q in (a, -a, -b))
    t: FloatArray = np.arange(n, dtype=np.float64) * step
    y = np.empty(n)
    yd = np.empty(n)
    u = np.empty(n)
    s = np.empty(n)
    x1, x2 = check_real("y0", y0), check_real("yd0", yd0)
    for k in range(n):
        y[k], yd[k] = x1, x2
        if lw == "vsc":
            sk = x1 * x2
            uk = -(g1 if sk < 0.0 else g2) * x1
        elif lw == "relay":
            sk = mm * x1 + x2
            uk = -r * _switch(sw, sk, width)
        elif lw == "integer":
            sk = mm * x1 + x2
            uk = -(mm + f) * x2 - f * mm * x1 - r * _switch(sw, sk, width)
        else:
            sk = mm * x1 + d_a(x2)
            uk = -mm * i_a(x2) - r * i_b(_switch(sw, sk, width))
        s[k], u[k] = sk, uk
        x1, x2 = x1 + step * x2 + 0.5 * step * step * uk, x2 + step * uk
        if not (math.isfinite(x1) and math.isfinite(x2)):
            raise ValueError("the simulation produced a non-finite state; reduce h")
    reach: float | None = None
    if lw != "vsc":
        band = 0.0 if sw == "sign" else width
        idx = np.nonzero((np.sign(s[1:]) != np.sign(s[:-1])) | (np.abs(s[1:]) <= band))[0]
        if idx.size:
            i = int(idx[0])
            lev = math.copysign(band, s[i])
            den = s[i] - s[i + 1]
            reach = float(t[i] + step * (s[i] - lev) / den) if den != 0.0 else float(t[i])
    q = slice(n - max(n // 4, 2), n)
    wlen = max(round(0.1 / step), 1)
    hf = u[q] - _moving_average(u, wlen)[q]
    return SMCResult(
        t=t, y=y, yd=yd, u=u, s=s, law=lw, switching=sw, operator=op,
        reaching_time=reach,
        chattering=0.5 * float(np.ptp(hf)),
        s_band=float(np.max(np.abs(s[q]))),
        tracking_error=float(np.max(np.abs(y[q]))),
        ise=float(step * np.sum(y * y)),
    )  # fmt: skip
