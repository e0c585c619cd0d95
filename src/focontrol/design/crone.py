"""CRONE controllers of the first and second generation (Book §10.1.1-10.1.2).

First generation (10.1): C(s) = C_0 s^alpha, with alpha and C_0 fixed by
the crossover omega_cg and the phase margin; robust to plant gain changes
only where the plant phase is constant around omega_cg.

Second generation (10.2)-(10.5): the open loop over (omega_b, omega_h) is
Bode's ideal loop F(s) = (omega_cg/s)^alpha, a vertical "template" on the
Nichols chart, whose phase margin (2 - alpha) 90 deg, modulus margin
sin(alpha pi/2) and resonant peak 1/sin(alpha pi/2) do not change when the
plant gain does. The book calls sin(alpha pi/2) a gain margin; it is the
modulus margin min |1 + F| (the ideal loop has an infinite gain margin,
docs/errata.md E10.11). The band-limited loop (10.4) is kept exact as a
:class:`~focontrol.design.FactorTF` and C = F_R/G (10.5).

:func:`nichols_damping` is Oustaloup's damping locus (10.10) on the domain
where it is defined (docs/errata.md E10.13).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._errors import NumericalError
from .._typing import ArrayLike, FloatArray
from .._validation import check_int, check_real
from ..lti.fotf import FOTF
from ._factor_loop import loop_phase, measure_factor_loop
from ._specs import as_plant, measure_loop
from .factor_tf import FactorTF
from .result import TuningResult

__all__ = ["crone1", "crone2", "nichols_damping"]


def nichols_damping(gain: ArrayLike, phase: ArrayLike) -> Any:
    """Oustaloup's approximate closed-loop damping at a Nichols-chart point.

    Parameters
    ----------
    gain : array_like
        Open-loop gain Theta = |F(j omega)| (ratio, > 0).
    phase : array_like
        Open-loop phase theta = arg F(j omega), radians.

    Returns
    -------
    float or ndarray
        zeta = -cos(pi^2 / (2 arccos X)), X = (1 + Theta^2 + 2 Theta
        cos theta)/(2 Theta) - 1 (10.10), where -1 <= X <= 0; NaN elsewhere
        (far from the critical point, where the locus is not defined).

    Raises
    ------
    ValueError
        If a gain is not positive or a value is not finite.

    Notes
    -----
    X >= -1 always (X + 1 = |1 + F|^2/(2 Theta)); on -1 <= X <= 0 the
    formula decreases from zeta = 1 (X = 0) to zeta = 0 (X = -1, the
    critical point). The printed formula also returns numbers for
    0 < X <= 1, but there pi^2/(2 arccos X) exceeds pi and the cosine
    oscillates, so they are not damping ratios; the book's own caveat is
    that the relation is approximate (docs/errata.md E10.13). At
    Theta = 1, theta = -alpha pi/2 it is exactly -cos(pi/alpha), the
    damping of the ideal loop's closed-loop poles (§10.1.2). O(1) per point.

    References
    ----------
    Book §10.1.3, eqs. (10.6)-(10.10), Fig. 10.5.
    """
    th = np.asarray(gain, dtype=float)
    ph = np.asarray(phase, dtype=float)
    if not (np.all(np.isfinite(th)) and np.all(np.isfinite(ph))):
        raise ValueError("gain and phase must be finite")
    if np.any(th <= 0):
        raise ValueError(f"gain must be > 0, got min {float(np.min(th))!r}")
    X = (1.0 + th**2 + 2.0 * th * np.cos(ph)) / (2.0 * th) - 1.0
    ok = (X >= -1.0 - 1e-15) & (X <= 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = -np.cos(math.pi**2 / (2.0 * np.arccos(np.clip(X, -1.0, 1.0))))
    out = np.where(ok, z, np.nan)
    return float(out) if out.ndim == 0 else out


def _band(band: Any, wc: float) -> tuple[float, float]:
    if band is None:
        return wc / 100.0, wc * 100.0
    try:
        wb, wh = (float(v) for v in band)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"band must be (wb, wh), got {band!r}") from exc
    if not (0.0 < wb < wc < wh and math.isfinite(wh)):
        raise ValueError(f"band must satisfy 0 < wb < wc < wh, got band={band!r}, wc={wc:g}")
    return wb, wh


def _gains(gain_range: Any) -> FloatArray | None:
    if gain_range is None:
        return None
    try:
        lo, hi = (float(v) for v in gain_range)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"gain_range must be (lo, hi), got {gain_range!r}") from exc
    if not (0.0 < lo <= hi and math.isfinite(hi)):
        raise ValueError(f"gain_range must satisfy 0 < lo <= hi, got {gain_range!r}")
    return np.geomspace(lo, hi, 9) if hi > lo else np.array([lo])


def _plant_phase(g: FOTF, w: float) -> float:
    return float(loop_phase(FactorTF(1.0, (), g), np.array([w]))[0])


def _spread(ach: dict[str, float], loops: list[dict[str, float]]) -> None:
    """pm_min/pm_max/mm_min/mt_max over the gain-scaled loops."""
    ach["pm_min"] = min(m["pm"] for m in loops)
    ach["pm_max"] = max(m["pm"] for m in loops)
    ach["modulus_margin_min"] = min(1.0 / m["ms"] for m in loops)
    ach["mt_max"] = max(m["mt"] for m in loops)
    ach["stable_all"] = all(bool(m["stable"]) for m in loops)


def crone1(
    plant: Any,
    wc: float,
    pm: float,
    *,
    band: tuple[float, float] | None = None,
    gain_range: tuple[float, float] | None = None,
) -> TuningResult:
    """First-generation CRONE controller C_0 s^alpha from crossover and margin.

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction
        Plant G(s).
    wc : float
        Gain-crossover frequency omega_cg, rad/s, > 0.
    pm : float
        Phase margin in degrees, 0 < pm < 180.
    band : (float, float), optional
        Band (omega_b, omega_h) around wc where the controller is to be
        realized (Oustaloup, :func:`focontrol.approx.oustaloup`); default
        (wc/100, 100 wc). Stored in ``params``; the controller itself is exact.
    gain_range : (float, float), optional
        Plant gain factors (lo, hi) for the robustness report (9 values,
        geometric).

    Returns
    -------
    TuningResult
        ``controller`` the FOTF C_0 s^alpha; ``params`` ``C0``, ``alpha``,
        ``wb``, ``wh``; ``achieved`` re-measured on the exact C G:
        ``stable``, ``gm``, ``pm``, ``wcg``, ``wcp``, ``flatness``
        (d arg L/d ln omega at wc, rad: zero means the margin does not move
        with the gain), ``ms``, ``mt``, and with ``gain_range``
        ``pm_min``, ``pm_max``, ``modulus_margin_min``, ``mt_max``,
        ``stable_all``. ``success`` when the loop is stable with crossover
        wc (1e-6 relative) and margin pm (1e-6 deg).

    Raises
    ------
    ValueError
        If an argument is out of range or G(j wc) is not finite and non-zero.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    alpha = (pm - 180 deg - arg G(j wc))/90 deg and
    C_0 = 1/(|G(j wc)| wc^alpha), in closed form; |alpha| > 2 is reported
    as a failure. The design keeps its margin under gain changes only
    where the plant phase is flat around wc (Book §10.1.1), which the
    ``flatness`` and ``pm_min``/``pm_max`` values show. Cost: the
    re-measurement (~0.1 s per loop).

    References
    ----------
    Book §10.1.1, eq. (10.1), Fig. 10.2.
    """
    g = as_plant(plant)
    w = check_real("wc", wc, gt=0.0)
    p = check_real("pm", pm, gt=0.0, lt=180.0)
    wb, wh = _band(band, w)
    gains = _gains(gain_range)
    Gw = complex(g(1j * w))
    if not (math.isfinite(abs(Gw)) and Gw != 0):
        raise ValueError(f"the plant has no finite, non-zero response at wc = {w:g}")
    alpha = (math.radians(p) - math.pi - _plant_phase(g, w)) / (math.pi / 2.0)
    params: dict[str, Any] = {"C0": math.nan, "alpha": alpha, "wb": wb, "wh": wh}
    if abs(alpha) > 2.0:
        return TuningResult(
            FOTF([1.0]), params, {}, False,
            f"the margin needs a controller order alpha = {alpha:.6g}, outside [-2, 2]",
        )  # fmt: skip
    c0 = 1.0 / (abs(Gw) * w**alpha)
    params["C0"] = c0
    C = FOTF([c0], [alpha]) if alpha >= 0 else FOTF([c0], [0.0], [1.0], [-alpha])
    L = C * g
    ach = measure_loop(L, wc=w)
    if gains is not None:
        _spread(ach, [measure_loop(L * float(k), wc=w) for k in gains])
    why = _check_crossing(ach, w, p)
    msg = f"C0 s^alpha with alpha = {alpha:.6g}"
    return TuningResult(C, params, ach, not why, msg if not why else msg + ": " + "; ".join(why))


def _check_crossing(ach: dict[str, float], wc: float, pm: float) -> list[str]:
    out = []
    if not ach["stable"]:
        out.append("the closed loop is not stable")
    if not abs(ach["wcp"] - wc) <= 1e-6 * wc:
        out.append(f"the gain crossover that sets the margin is {ach['wcp']:.6g} rad/s")
    elif abs(ach["pm"] - pm) > 1e-6:
        out.append(f"the phase margin is {ach['pm']:.6g} deg, not {pm:g}")
    return out


def _require_min_phase(g: FOTF, method: str) -> None:
    """ValueError unless G is stable (integrators allowed) with no RHP zeros."""
    from ..analysis import stability
    from ._specs import require_stable

    require_stable(g, method, allow_integrator=True)
    try:
        rep = stability(FOTF([1.0], None, g.num))
    except NumericalError as exc:  # pragma: no cover - depends on the plant
        raise ValueError(f"{method}: the plant's zeros could not be located: {exc}") from exc
    if rep.n_unstable:
        raise ValueError(
            f"{method} needs a minimum-phase plant (C = F/G cancels G): the plant has "
            f"{rep.n_unstable} zero(s) in Re s > 0"
        )


def crone2(
    plant: Any,
    wc: float,
    alpha: float,
    *,
    band: tuple[float, float] | None = None,
    nb: int = 1,
    nf: int | None = None,
    gain_range: tuple[float, float] | None = None,
) -> TuningResult:
    """Second-generation CRONE controller: constant open-loop phase over a band.

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction
        Plant G(s): stable (integrators allowed) and minimum phase; an input
        delay stays in the loop.
    wc : float
        Gain-crossover frequency omega_cg, rad/s, > 0.
    alpha : float
        Order of the template, 0 < alpha < 2 (the book uses [1, 2]); phase
        margin (2 - alpha) 90 deg.
    band : (float, float), optional
        (omega_b, omega_h) with omega_b < wc < omega_h, the band of the
        constant phase; default (wc/100, 100 wc).
    nb : int, default 1
        Integer order of the integral effect below omega_b (10.4), 0..3.
    nf : int, optional
        Integer roll-off order above omega_h (10.4), 0..6; default the
        plant's relative order rounded up (the least that keeps C proper).
    gain_range : (float, float), optional
        Plant gain factors (lo, hi) for the robustness report.

    Returns
    -------
    TuningResult
        ``controller`` the exact FactorTF C = F_R/G (G without its delay);
        ``params`` ``k``, ``alpha``, ``wb``, ``wh``, ``nb``, ``nf``;
        ``achieved`` re-measured on the exact loop F_R(s) e^(-L s):
        ``stable``, ``gm``, ``pm``, ``wcg``, ``wcp``, ``flatness``, ``ms``,
        ``mt``, ``modulus_margin`` (1/Ms = min |1 + L|), and the ideal
        loop's reference values ``pm_ideal`` = (2 - alpha) 90,
        ``modulus_margin_ideal`` = sin(alpha pi/2) (1 for alpha <= 1),
        ``mr_ideal`` = its inverse, ``zeta_ideal`` = -cos(pi/alpha)
        (alpha > 1); with ``gain_range`` also ``pm_min``, ``pm_max``,
        ``modulus_margin_min``, ``mt_max``, ``stable_all``. ``success``
        when the loop is stable, crosses at wc (1e-6 relative) and its
        margin is within 2 deg of the ideal one (the band edges and a
        delay bend the phase; the message gives the deviation).

    Raises
    ------
    ValueError
        If an argument is out of range, the plant is unstable or has
        right-half-plane zeros, or nf is below the plant's relative order.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    F_R(s) = k (omega_b/s + 1)^nb ((omega_h + s)/(omega_b + s))^alpha
    / (s + omega_h)^nf (10.4), with the order n of (10.4) read as alpha
    (docs/errata.md E10.12) and k fixed so that |F_R(j wc)| = 1. In the band
    F_R ~ (omega_cg/s)^alpha, Bode's ideal loop (10.2). The book's "gain
    margin M_g = sin(alpha pi/2)" is the modulus margin; the ideal loop's
    gain margin is infinite for alpha < 2 (docs/errata.md E10.11). Cost:
    one re-measurement (~0.1 s) per loop.

    References
    ----------
    Book §10.1.2, eqs. (10.2)-(10.5), Fig. 10.3; §2.3.4 (Bode's ideal loop).
    """
    g = as_plant(plant)
    w = check_real("wc", wc, gt=0.0)
    a = check_real("alpha", alpha, gt=0.0, lt=2.0)
    wb, wh = _band(band, w)
    n_b = check_int("nb", nb, ge=0, le=3)
    rel = g.relative_order()
    need = max(0, math.ceil(rel - 1e-9))
    n_f = need if nf is None else check_int("nf", nf, ge=0, le=6)
    if n_f < rel - 1e-9:
        raise ValueError(f"nf = {n_f} is below the plant's relative order {rel:g}: C = F_R/G "
                         "would be improper")  # fmt: skip
    gains = _gains(gain_range)
    _require_min_phase(g, "crone2")
    factors: list[tuple[float, float, float, float, float]] = [(1.0, wh, 1.0, wb, a)]
    if n_b:
        factors.append((1.0, wb, 1.0, 0.0, float(n_b)))
    if n_f:
        factors.append((0.0, 1.0, 1.0, wh, float(n_f)))
    unit = FactorTF(1.0, tuple(factors))
    k = 1.0 / abs(complex(unit(1j * w)))
    FR = FactorTF(k, tuple(factors))
    g0 = FOTF(g.den, None, g.num)
    C = FactorTF(k, tuple(factors), g0)
    L = FR if g.delay == 0 else FR * FOTF([1.0], delay=g.delay)
    ach = measure_factor_loop(L, w)
    ach["modulus_margin"] = 1.0 / ach["ms"]
    ach["pm_ideal"] = (2.0 - a) * 90.0
    mm = math.sin(a * math.pi / 2.0) if a >= 1.0 else 1.0
    ach["modulus_margin_ideal"] = mm
    ach["mr_ideal"] = 1.0 / mm
    if a > 1.0:
        ach["zeta_ideal"] = -math.cos(math.pi / a)
    if gains is not None:
        _spread(ach, [measure_factor_loop(L * float(kk), w) for kk in gains])
    params = {"k": k, "alpha": a, "wb": wb, "wh": wh, "nb": n_b, "nf": n_f}
    why = []
    if not ach["stable"]:
        why.append("the closed loop is not stable")
    if not abs(ach["wcp"] - w) <= 1e-6 * w:
        why.append(f"the gain crossover that sets the margin is {ach['wcp']:.6g} rad/s")
    dev = ach["pm"] - ach["pm_ideal"]
    if abs(dev) > 2.0:
        why.append(f"the phase margin {ach['pm']:.4g} deg is {dev:+.3g} deg from the ideal loop's")
    msg = (f"constant-phase loop of order {a:.6g} on [{wb:.4g}, {wh:.4g}] rad/s "
           f"(margin {dev:+.3g} deg from the ideal loop)")  # fmt: skip
    return TuningResult(C, params, ach, not why, msg if not why else msg + ": " + "; ".join(why))
