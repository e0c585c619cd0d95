"""Model-reference adaptive control with fractional MIT rules (Book §11.2).

* :func:`mrac_first_order` -- the first-order MRAC of (11.24)-(11.31) with
  the integer (alpha = 1) or fractional adjustment rule, the order of
  operations of (11.30)-(11.31) as corrected in docs/errata.md, E11.4:
  theta_1 = -(gamma/s^alpha)[e * (1/(s + a_m)) u_c] (Fig. 11.8).
* :func:`mit_feedforward` -- the feed-forward gain adaptation of Fig. 11.9,
  (11.32)-(11.35) and (11.38) (Figs. 11.10-11.11).
* :func:`mit_threshold`, :func:`mit_frozen_stability` -- the
  frozen-coefficient stability analysis (11.36)-(11.37) and its fractional
  version, with the thresholds of docs/errata.md, E11.5 and E11.6.
* :func:`mit_fractional_model` -- the fractional reference model (11.40)
  of §11.2.3.3 (Fig. 11.12, docs/errata.md, E11.7).

The adaptive loops are nonlinear Caputo systems (every state of order 1
except the adapted gains of order alpha, and the fractional reference model
of order 0.25) solved by :func:`focontrol.solve_fode` (product trapezoidal
rule, order 2 for smooth references). A run whose state grows beyond
``divergence_limit`` stops with ``success=False``; one whose error envelope
grows over the second half of the run is flagged ``diverged=True``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._typing import FloatArray
from .._validation import check_real

__all__ = [
    "FrozenStability",
    "MRACResult",
    "mit_feedforward",
    "mit_fractional_model",
    "mit_frozen_stability",
    "mit_threshold",
    "mrac_first_order",
]


@dataclass(frozen=True)
class MRACResult:
    """Simulated adaptive loop.

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Time grid (up to the divergence when ``success`` is False).
    y, ym, e : numpy.ndarray, shape (n,)
        Plant output, reference-model output and error e = y - y_m.
    theta : numpy.ndarray, shape (k, n)
        Adapted parameters (theta_1, theta_2 for :func:`mrac_first_order`,
        the feed-forward gain theta otherwise).
    uc : numpy.ndarray, shape (n,)
        Reference input.
    success : bool
        False if the state left ``divergence_limit`` or the solver failed.
    diverged : bool
        True if the run stopped on divergence or max|e| over the last
        quarter of the run exceeds that over the third quarter by 5 %.
    message : str
        What happened.
    """

    t: FloatArray = field(repr=False)
    y: FloatArray = field(repr=False)
    ym: FloatArray = field(repr=False)
    e: FloatArray = field(repr=False)
    theta: FloatArray = field(repr=False)
    uc: FloatArray = field(repr=False)
    success: bool
    diverged: bool
    message: str


@dataclass(frozen=True)
class FrozenStability:
    """Frozen-coefficient stability of the MIT feed-forward loop.

    Attributes
    ----------
    loop_gain : float
        K = gamma u_c0 y_m0 with y_m0 = theta_0 u_c0 / a_2.
    loop_gain_max : float
        Threshold K*: stable iff K < K* (a_1 a_2 for alpha = 1).
    uc_max : float
        Largest stable reference amplitude sqrt(K* a_2 / (gamma theta_0)).
    omega_pc : float
        Phase-crossover frequency of 1/(s^alpha (s^2 + a_1 s + a_2)).
    stable : bool
        K < K*.
    """

    loop_gain: float
    loop_gain_max: float
    uc_max: float
    omega_pc: float
    stable: bool


def _alpha(alpha: Any, hi: float = 2.0) -> float:
    return check_real("alpha", alpha, gt=0.0, le=hi)


def mit_threshold(a1: float, a2: float, alpha: float = 1.0) -> tuple[float, float]:
    """Largest stable loop gain of the frozen MIT loop, Book (11.36)-(11.37).

    Parameters
    ----------
    a1, a2 : float
        Plant (11.32) G = 1/(s^2 + a1 s + a2), a1 > 0, a2 > 0.
    alpha : float, default 1.0
        Order of the adjustment rule (11.38), 0 < alpha <= 1.

    Returns
    -------
    K_max : float
        The loop gain gamma u_c0 y_m0 at which s^alpha (s^2 + a1 s + a2) + K
        has roots on the imaginary axis: a1 a2 for alpha = 1 (Routh,
        (11.37)); omega_pc^alpha |a2 - omega_pc^2 + j a1 omega_pc| otherwise.
    omega_pc : float
        The phase crossover, alpha pi/2 + arg(a2 - w^2 + j a1 w) = pi.

    Raises
    ------
    ValueError
        If a1 <= 0, a2 <= 0 or alpha is outside (0, 1].

    Notes
    -----
    The phase of s^alpha P(jw) increases monotonically from 0 to
    pi (1 + alpha/2), so the crossover is unique; it is found by brentq to
    1e-14. For a1 = a2 = 1: K* = 1, 1.177, 1.551, 2.911, 9.358 at
    alpha = 1, 0.9, 0.75, 0.5, 0.25.

    References
    ----------
    Book §11.2.3.2, eqs. (11.36)-(11.38), with docs/errata.md, E11.5 and
    E11.6.
    """
    from scipy.optimize import brentq

    p1 = check_real("a1", a1, gt=0.0)
    p2 = check_real("a2", a2, gt=0.0)
    a = _alpha(alpha, 1.0)

    def phase(w: float) -> float:
        return a * math.pi / 2 + math.atan2(p1 * w, p2 - w * w) - math.pi

    hi = math.sqrt(p2)
    while phase(hi) < 0.0:
        hi *= 2.0
    w = float(brentq(phase, 0.0, hi, xtol=1e-14 * hi))
    return w**a * abs(complex(p2 - w * w, p1 * w)), w


def mit_frozen_stability(
    a1: float, a2: float, theta0: float, gamma: float, uc0: float, alpha: float = 1.0
) -> FrozenStability:
    """Frozen-coefficient stability of the MIT feed-forward loop at u_c0.

    Parameters
    ----------
    a1, a2 : float
        Plant (11.32), a1 > 0, a2 > 0.
    theta0 : float
        True feed-forward gain, > 0.
    gamma : float
        Adaptation gain, > 0.
    uc0 : float
        Constant reference amplitude.
    alpha : float, default 1.0
        Order of the adjustment rule, 0 < alpha <= 1.

    Returns
    -------
    FrozenStability
        For a1 = a2 = theta0 = 1, gamma = 0.1: uc_max = 3.162 at alpha = 1
        (docs/errata.md, E11.5) and 3.938 at alpha = 0.75, so u_c0 = 5 is
        unstable for both (E11.6).

    Raises
    ------
    ValueError
        If a parameter is outside its range.

    References
    ----------
    Book §11.2.3.2, eqs. (11.35)-(11.38), with docs/errata.md, E11.5 and
    E11.6.
    """
    th = check_real("theta0", theta0, gt=0.0)
    g = check_real("gamma", gamma, gt=0.0)
    u = check_real("uc0", uc0)
    kmax, w = mit_threshold(a1, a2, alpha)
    p2 = float(a2)
    k = g * u * (th * u / p2)
    return FrozenStability(
        loop_gain=k,
        loop_gain_max=kmax,
        uc_max=math.sqrt(kmax * p2 / (g * th)),
        omega_pc=w,
        stable=k < kmax,
    )


# -------------------------------------------------------------- simulations


def _reference(uc: Any, period: Any) -> tuple[float, Callable[[float], float], float | None]:
    amp = check_real("uc", uc)
    if period is None:
        return amp, lambda t: amp, None
    per = check_real("period", period, gt=0.0)

    def square(t: float) -> float:
        return amp if (t % per) < 0.5 * per else -amp

    return amp, square, per


def _run(
    rhs: Callable[[float, FloatArray], FloatArray],
    y0: FloatArray,
    alpha: FloatArray,
    t_final: Any,
    h: Any,
    limit: Any,
    ref: Callable[[float], float],
    split: Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]],
) -> MRACResult:
    from ..fode import solve_fode

    tf = check_real("t_final", t_final, gt=0.0)
    step = check_real("h", h, gt=0.0, le=tf)
    lim = check_real("divergence_limit", limit, gt=0.0)
    blown: list[float] = []

    def fun(t: float, x: FloatArray) -> FloatArray:
        if blown or not float(np.max(np.abs(x))) <= lim:
            if not blown:
                blown.append(t)
            return np.full(x.shape, np.nan)
        return rhs(t, x)

    res = solve_fode(fun, (0.0, tf), y0, alpha, h=step)
    ok = np.all(np.isfinite(res.y), axis=0) & (np.max(np.abs(res.y), axis=0) <= lim)
    n = int(np.argmin(ok)) if not ok.all() else ok.size
    n = max(n, 1)
    t = res.t[:n]
    x = res.y[:, :n]
    y, ym, theta = split(x)
    e = y - ym
    uc = np.array([ref(float(s)) for s in t])
    if blown or not res.success:
        when = blown[0] if blown else float(t[-1])
        return MRACResult(
            t, y, ym, e, theta, uc, False, True,
            f"diverged: the state exceeded {lim:g} at t = {when:.4g} s (run stopped)"
            if blown else f"solver failed: {res.message}",
        )  # fmt: skip
    q = max(n // 4, 1)
    late = float(np.max(np.abs(e[-q:])))
    before = float(np.max(np.abs(e[-2 * q : -q]))) if n >= 2 * q + 1 else late
    growing = late > 1.05 * before and late > 1e-9 * (1.0 + float(np.max(np.abs(ym))))
    msg = (
        f"diverging: max|e| grew from {before:.3g} to {late:.3g} over the last half of the run"
        if growing
        else f"bounded: max|e| over the last quarter {late:.3g}"
    )
    return MRACResult(t, y, ym, e, theta, uc, True, growing, msg)


def mrac_first_order(
    a: float = 1.0,
    b: float = 0.5,
    am: float = 2.0,
    bm: float = 2.0,
    gamma: float = 3.0,
    alpha: float = 1.0,
    *,
    uc: float = 1.0,
    period: float | None = 20.0,
    t_final: float = 100.0,
    h: float = 0.01,
    divergence_limit: float = 1e6,
) -> MRACResult:
    """First-order MRAC with integer or fractional MIT rule, Book (11.24)-(11.31).

    Parameters
    ----------
    a, b : float, default 1.0, 0.5
        Plant (11.24) dy/dt + a y = b u (unknown to the controller), b > 0.
    am, bm : float, default 2.0, 2.0
        Reference model (11.25), am > 0.
    gamma : float, default 3.0
        Adaptation gain (b absorbed), > 0.
    alpha : float, default 1.0
        Order of the adjustment rules (11.28)-(11.29), 0 < alpha <= 2
        (1: conventional MRAC; the book compares 1 and 1.25, Fig. 11.8).
    uc : float, default 1.0
        Reference amplitude.
    period : float or None, default 20.0
        Period of a square-wave reference (None: constant u_c).
    t_final : float, default 100.0
        Simulated time in seconds.
    h : float, default 0.01
        Step of the Caputo solver.
    divergence_limit : float, default 1e6
        A state beyond this magnitude stops the run (``success=False``).

    Returns
    -------
    MRACResult
        ``theta`` rows theta_1, theta_2; ideal values (11.27)
        b_m/b = 4 and (a_m - a)/b = 2 for the book's numbers.

    Raises
    ------
    ValueError
        If a parameter is outside its range.

    Notes
    -----
    States y, y_m, the filtered signals v_1 = u_c/(p + a_m),
    v_2 = y/(p + a_m) (order 1) and theta_1, theta_2 (order alpha, Caputo,
    zero initial values and derivatives): D^alpha theta_1 = -gamma v_1 e,
    D^alpha theta_2 = gamma v_2 e, u = theta_1 u_c - theta_2 y, the filter
    acting before the product with e (docs/errata.md, E11.4). The square
    wave makes the solution non-smooth at its switches, so the solver's
    order drops to 1 there. Cost O(N log^2 N) for N = t_final/h steps.

    References
    ----------
    Book §11.2.3.1, eqs. (11.24)-(11.31), Figs. 11.7-11.8, with
    docs/errata.md, E11.4; K. J. Astrom, B. Wittenmark, Adaptive Control
    (1995), §4.2.
    """
    pa = check_real("a", a)
    pb = check_real("b", b, gt=0.0)
    pam = check_real("am", am, gt=0.0)
    pbm = check_real("bm", bm)
    g = check_real("gamma", gamma, gt=0.0)
    al = _alpha(alpha)
    _, ref, _ = _reference(uc, period)

    def rhs(t: float, x: FloatArray) -> FloatArray:
        y, ym, v1, v2, th1, th2 = x
        r = ref(t)
        e = y - ym
        u = th1 * r - th2 * y
        return np.array(
            [-pa * y + pb * u, -pam * ym + pbm * r, -pam * v1 + r, -pam * v2 + y,
             -g * v1 * e, g * v2 * e]
        )  # fmt: skip

    orders = np.array([1.0, 1.0, 1.0, 1.0, al, al])
    return _run(
        rhs, np.zeros(6), orders, t_final, h, divergence_limit, ref,
        lambda x: (x[0], x[1], x[4:6]),
    )  # fmt: skip


def mit_feedforward(
    uc: float,
    alpha: float = 1.0,
    *,
    a1: float = 1.0,
    a2: float = 1.0,
    theta0: float = 1.0,
    gamma: float = 0.1,
    period: float | None = None,
    t_final: float = 100.0,
    h: float = 0.02,
    divergence_limit: float = 1e6,
) -> MRACResult:
    """MIT-rule feed-forward gain adaptation, Book Fig. 11.9, (11.33)-(11.38).

    Parameters
    ----------
    uc : float
        Reference amplitude u_c0 (the book: 0.1, 1, 3.5 at alpha = 1 and
        0.1, 1, 5 at alpha = 0.75).
    alpha : float, default 1.0
        Order of the rule D^alpha theta = -gamma e y_m, 0 < alpha <= 1.
    a1, a2 : float, default 1.0, 1.0
        Plant (11.32) G = 1/(s^2 + a1 s + a2).
    theta0 : float, default 1.0
        True gain; the model is y_m = theta0 G u_c.
    gamma : float, default 0.1
        Adaptation gain, > 0.
    period : float or None, default None
        Period of a square-wave reference (None: a step of amplitude uc).
    t_final : float, default 100.0
        Simulated time in seconds.
    h : float, default 0.02
        Step of the Caputo solver.
    divergence_limit : float, default 1e6
        A state beyond this magnitude stops the run (``success=False``).

    Returns
    -------
    MRACResult
        ``theta`` has one row. ``diverged`` agrees with
        :func:`mit_frozen_stability` for a step reference: u_c0 = 3.5 at
        alpha = 1 and u_c0 = 5 at alpha = 0.75 diverge (docs/errata.md,
        E11.5, E11.6).

    Raises
    ------
    ValueError
        If a parameter is outside its range.

    Notes
    -----
    States y, dy/dt, y_m, dy_m/dt (order 1) and theta (order alpha, starting
    at 0). Product-trapezoidal Caputo solver, order 2 for a step reference.

    References
    ----------
    Book §11.2.3.2, eqs. (11.32)-(11.38), Figs. 11.9-11.11, with
    docs/errata.md, E11.5 and E11.6; K. J. Astrom, B. Wittenmark, Adaptive
    Control (1995), Example 4.4.
    """
    p1 = check_real("a1", a1, gt=0.0)
    p2 = check_real("a2", a2, gt=0.0)
    th0 = check_real("theta0", theta0)
    g = check_real("gamma", gamma, gt=0.0)
    al = _alpha(alpha, 1.0)
    _, ref, _ = _reference(uc, period)

    def rhs(t: float, x: FloatArray) -> FloatArray:
        y, yd, ym, ymd, th = x
        r = ref(t)
        return np.array(
            [yd, -p1 * yd - p2 * y + th * r, ymd, -p1 * ymd - p2 * ym + th0 * r,
             -g * (y - ym) * ym]
        )  # fmt: skip

    orders = np.array([1.0, 1.0, 1.0, 1.0, al])
    return _run(
        rhs, np.zeros(5), orders, t_final, h, divergence_limit, ref,
        lambda x: (x[0], x[2], x[4:5]),
    )  # fmt: skip


def mit_fractional_model(
    gamma: float,
    alpha: float,
    *,
    model_order: float = 0.25,
    uc: float = 1.0,
    period: float | None = None,
    t_final: float = 100.0,
    h: float = 0.01,
    divergence_limit: float = 1e6,
) -> MRACResult:
    """Feed-forward adaptation to a fractional reference model, Book §11.2.3.3.

    Parameters
    ----------
    gamma : float
        Adaptation gain, > 0 (the book: 0.2 with alpha = 1, 15 with
        alpha = 0.25).
    alpha : float
        Order of the rule D^alpha theta = -gamma e y_m, 0 < alpha <= 1.
    model_order : float, default 0.25
        Order q of the reference model (11.40) y_m = u_c/(s^q + 1), 0 < q <= 1.
    uc : float, default 1.0
        Reference amplitude.
    period : float or None, default None
        Period of a square-wave reference (None: a step).
    t_final : float, default 100.0
        Simulated time in seconds.
    h : float, default 0.01
        Step of the Caputo solver.
    divergence_limit : float, default 1e6
        A state beyond this magnitude stops the run (``success=False``).

    Returns
    -------
    MRACResult
        Plant (11.39) G = 1/(s + 1), u = theta u_c; ``theta`` one row.

    Raises
    ------
    ValueError
        If a parameter is outside its range.

    Notes
    -----
    The reference model is fractional in both of the book's cases; what
    differs is the order of the adjustment rule (docs/errata.md, E11.7).
    States y (order 1), y_m (order q), theta (order alpha). With a step
    reference over 100 s the RMS error is 0.138 for (gamma, alpha) =
    (0.2, 1) and 0.028 for (15, 0.25), as Fig. 11.12 shows; (15, 1) gives
    0.034, so the large gain matters more than the order here.

    References
    ----------
    Book §11.2.3.3, eqs. (11.38)-(11.40), Fig. 11.12, with docs/errata.md,
    E11.7.
    """
    g = check_real("gamma", gamma, gt=0.0)
    al = _alpha(alpha, 1.0)
    q = check_real("model_order", model_order, gt=0.0, le=1.0)
    _, ref, _ = _reference(uc, period)

    def rhs(t: float, x: FloatArray) -> FloatArray:
        y, ym, th = x
        r = ref(t)
        return np.array([-y + th * r, -ym + r, -g * (y - ym) * ym])

    return _run(
        rhs, np.zeros(3), np.array([1.0, q, al]), t_final, h, divergence_limit, ref,
        lambda x: (x[0], x[1], x[2:3]),
    )  # fmt: skip
