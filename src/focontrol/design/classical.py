"""Classical integer PI/PID rules on FOPDT models (Book §5.4.2 comparisons).

The rules Chapter 5 compares F-MIGO against, for K e^{-Ls}/(Ts + 1):
Ziegler-Nichols in the form tabulated by Åström and Hägglund (frequency
response: PI K_p = 0.4 K_u, T_i = 0.8 T_u, which is what Table 5.3's ZN rows
are (recomputed from Table 5.2); PID 0.6 K_u, 0.5 T_u, 0.125 T_u; step
response: PI 0.9/a, 3L; PID 1.2/a, 2L, L/2 with a = K L/T), and AMIGO
(Åström and Hägglund 2004/2006). The ultimate gain and period are measured
on the exact FOPDT response with :func:`focontrol.analysis.margin`. MIGO
itself (the optimization AMIGO approximates) is ``tune_fmigo(G, lam=1)``.
"""

from __future__ import annotations

import math
from typing import Any

from .._validation import check_option, check_real
from ..lti.fotf import FOTF
from ._specs import fopdt_params, measure_loop
from .controllers import fopi, fopid
from .result import TuningResult

__all__ = ["amigo", "ziegler_nichols"]


def _fopdt(K: Any, L: Any, T: Any) -> tuple[float, float, float, FOTF]:
    K, L, T = fopdt_params(K, L, T)
    k = check_real("K", K, gt=0.0)
    dead = check_real("L", L, gt=0.0)
    tc = check_real("T", T, ge=0.0)
    g = FOTF([k], None, [tc, 1.0] if tc > 0 else [1.0], None, delay=dead)
    return k, dead, tc, g


def _result(
    g: FOTF, kp: float, ti: float, td: float | None, msg: str, extra: dict[str, float]
) -> TuningResult:
    ki = kp / ti
    if td is None:
        C = fopi(kp, ki, 1.0)
        params: dict[str, float] = {"Kp": kp, "Ki": ki, "lam": 1.0}
    else:
        C = fopid(kp, ki, kp * td, 1.0, 1.0)
        params = {"Kp": kp, "Ki": ki, "Kd": kp * td, "lam": 1.0, "mu": 1.0}
    ach = measure_loop(C * g, ise=True)
    ach.update(extra)
    ok = bool(ach["stable"])
    text = f"{msg}: T_i = {ti:.6g}" + ("" if td is None else f", T_d = {td:.6g}")
    if not ok:
        text += "; the closed loop with the FOPDT model is not stable"
    return TuningResult(C, params, ach, ok, text)


def ziegler_nichols(
    K: Any,
    L: float | None = None,
    T: float | None = None,
    *,
    structure: str = "pi",
    method: str = "frequency",
) -> TuningResult:
    """Ziegler-Nichols PI/PID for the FOPDT model K e^(-Ls)/(Ts+1).

    Parameters
    ----------
    K : float or FOPDT plant
        Static gain, K > 0; or the plant K exp(-L s)/(T s + 1) itself (an
        FOTF, a model string such as ``"2exp(-0.5s)/(4s+1)"`` or a
        python-control system with an input delay), with L and T omitted.
    L : float, optional
        Dead time, L > 0 (required with a numeric K).
    T : float, optional
        Time constant, T >= 0 (required with a numeric K).
    structure : {"pi", "pid"}, default "pi"
        Controller type.
    method : {"frequency", "step"}, default "frequency"
        "frequency": from the ultimate gain K_u and period T_u of the model
        (PI 0.4 K_u, T_i = 0.8 T_u; PID 0.6 K_u, 0.5 T_u, T_d = 0.125 T_u);
        "step": from a = K L/T (PI 0.9/a, 3 L; PID 1.2/a, 2 L, L/2).

    Returns
    -------
    TuningResult
        PI: ``fopi(Kp, Ki, 1)`` with keys ``Kp``, ``Ki``, ``lam``; PID:
        ``fopid(Kp, Ki, Kd, 1, 1)``; K_i = K_p/T_i, K_d = K_p T_d.
        ``achieved`` on the FOPDT loop: ``stable``, ``gm``, ``pm``, ``wcg``,
        ``wcp``, ``flatness``, ``ms``, ``mt``, ``ise`` (unit set point), and
        ``Ku``, ``Tu`` for the frequency method.

    Raises
    ------
    ValueError
        If an argument is out of range (``method="step"`` needs T > 0), or
        a plant is not FOPDT (constant numerator, denominator a1 s + a0).
    TypeError
        If an argument is not a real number or a model, or L/T are missing
        with a numeric K or given with a plant.

    Notes
    -----
    The frequency-method constants are Åström and Hägglund's (PID
    Controllers, 1995, Table 4.2), which reproduce the ZN rows of Book
    Table 5.3 with K_u, T_u computed on the FOPDT models of Table 5.2
    (recomputed here); Ziegler and Nichols' original PI uses
    0.45 K_u and T_u/1.2. K_u and T_u come from the exact phase crossover.
    Closed form plus the re-measurement.

    References
    ----------
    Book §5.4.2, Tables 5.2-5.3 (ref. [105]);
    Ziegler and Nichols (1942); Åström and Hägglund (1995).

    Examples
    --------
    >>> r = ziegler_nichols(1.0, 1.0, 0.09)
    >>> round(r.params["Kp"], 2), round(r.params["Ki"], 2)
    (0.41, 0.24)
    """
    k, dead, tc, g = _fopdt(K, L, T)
    st = check_option("structure", structure, ("pi", "pid"))
    meth = check_option("method", method, ("frequency", "step"))
    if meth == "step":
        if tc <= 0:
            raise ValueError(f"T must be > 0 for method='step', got {tc:g}")
        a = k * dead / tc
        if st == "pi":
            return _result(g, 0.9 / a, 3.0 * dead, None, "Ziegler-Nichols step PI", {})
        return _result(g, 1.2 / a, 2.0 * dead, 0.5 * dead, "Ziegler-Nichols step PID", {})
    from ..analysis import margin

    ku, _pm, w180, _wcp = margin(g)
    tu = 2.0 * math.pi / w180
    extra = {"Ku": float(ku), "Tu": tu}
    if st == "pi":
        return _result(g, 0.4 * ku, 0.8 * tu, None, "Ziegler-Nichols frequency PI", extra)
    return _result(g, 0.6 * ku, 0.5 * tu, 0.125 * tu, "Ziegler-Nichols frequency PID", extra)


def amigo(
    K: Any, L: float | None = None, T: float | None = None, *, structure: str = "pi"
) -> TuningResult:
    """AMIGO PI/PID rules for the FOPDT model K e^(-Ls)/(Ts+1).

    Parameters
    ----------
    K : float or FOPDT plant
        Static gain, K > 0; or the plant K exp(-L s)/(T s + 1) itself (an
        FOTF, a model string such as ``"2exp(-0.5s)/(4s+1)"`` or a
        python-control system with an input delay), with L and T omitted.
    L : float, optional
        Dead time, L > 0 (required with a numeric K).
    T : float, optional
        Time constant, T >= 0 (required with a numeric K).
    structure : {"pi", "pid"}, default "pi"
        Controller type.

    Returns
    -------
    TuningResult
        PI: ``fopi(Kp, Ki, 1)`` (keys ``Kp``, ``Ki``, ``lam``) with
        K_p = 0.15/K + (0.35 - L T/(L + T)^2) T/(K L),
        T_i = 0.35 L + 13 L T^2/(T^2 + 12 L T + 7 L^2); PID:
        ``fopid(Kp, Ki, Kd, 1, 1)`` with K_p = (0.2 + 0.45 T/L)/K,
        T_i = (0.4 L + 0.8 T) L/(L + 0.1 T), T_d = 0.5 L T/(0.3 L + T).
        ``achieved`` as for :func:`ziegler_nichols` (without Ku, Tu).

    Raises
    ------
    ValueError
        If an argument is out of range, or a plant is not FOPDT.
    TypeError
        If an argument is not a real number or a model, or L/T are missing
        with a numeric K or given with a plant.

    Notes
    -----
    AMIGO approximates MIGO (Ms = 1.4) by formulas fitted on a test batch;
    on an FOPDT model the re-measured Ms is typically 1.3-1.5. The AMIGO
    rows of Book Table 5.3 match neither these formulas nor exact MIGO
    (recomputed here), so the book's numbers are not reproduced. The
    PID rule is meant for tau = L/(L + T) > 0.3 or so. Closed form.

    References
    ----------
    Book §5.4.2, Table 5.3 (ref. [105]); Åström and Hägglund, Advanced PID
    Control (2006), §7.6, eqs. (7.5) and (7.6).

    Examples
    --------
    >>> r = amigo(1.0, 1.0, 1.0)
    >>> round(r.params["Kp"], 4)
    0.25
    """
    k, dead, tc, g = _fopdt(K, L, T)
    st = check_option("structure", structure, ("pi", "pid"))
    if st == "pi":
        kp = 0.15 / k + (0.35 - dead * tc / (dead + tc) ** 2) * tc / (k * dead)
        ti = 0.35 * dead + 13.0 * dead * tc * tc / (tc * tc + 12.0 * dead * tc + 7.0 * dead**2)
        return _result(g, kp, ti, None, "AMIGO PI", {})
    kp = (0.2 + 0.45 * tc / dead) / k
    ti = (0.4 * dead + 0.8 * tc) * dead / (dead + 0.1 * tc)
    td = 0.5 * dead * tc / (0.3 * dead + tc)
    return _result(g, kp, ti, td, "AMIGO PID", {})
