"""Third-generation CRONE: the generalized (complex-order) template (Book §10.1.3).

Around the crossover the open loop follows the real part (with respect to
the imaginary unit i of the order) of a complex-order integrator,

    beta(s) = K (1 + omega_l/s)^n_l y(s)^a [cos(b ln y(s))]^(-sign b)
              / (1 + s/omega_h)^n_h,   y(s) = (omega_cg/omega_l)(1 + s/omega_h)/(1 + s/omega_l),

so that y ~ omega_cg/s in (omega_l, omega_h) and, there,
arg beta(j omega) = -a pi/2 + sign(b) arctan(tanh(b pi/2) tan(b ln(omega/omega_cg))):
a straight segment of any direction on the Nichols chart through
(0 dB, -a 90 deg) (the real order a sets the position, b the tilt). The
controller is C = beta/G_0 (10.3) for the nominal plant G_0 (its delay
left in the loop); every plant G_i of the set sees L_i = beta G_i/G_0.
:func:`crone3` makes the nominal loop tangent to a chosen contour of
constant closed-loop gain (10.9) and chooses the tilt b that minimizes the
largest resonance over the plant set; the damping of (10.10) is reported
on its domain (:func:`focontrol.design.nichols_damping`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_float_array, check_int, check_real
from ..lti.fotf import FOTF
from ._specs import band_max_db, max_delay, require_stable
from .crone import _band, _require_min_phase, nichols_damping
from .plant_set import PlantSet, as_plant_set
from .result import TuningResult

__all__ = ["CroneController", "GeneralizedTemplate", "crone3"]


@dataclass(frozen=True)
class GeneralizedTemplate:
    """Band-limited complex-order open loop beta(s) of CRONE 3 (module docstring).

    Parameters
    ----------
    a : float
        Real part of the order, 0 < a < 2.
    b : float
        Imaginary part of the order (the tilt); |b| ln(max(omega_cg/omega_l,
        omega_h/omega_cg)) < pi/2 keeps cos(b ln y) away from zero.
    wc : float
        omega_cg, where |beta| = 1 and arg beta = -a pi/2 (rad/s).
    wl, wh : float
        The template band, wl < wc < wh.
    nl : int
        Integer order of the integral effect below wl.
    nh : int
        Integer roll-off order above wh.

    Attributes
    ----------
    a, b, wc, wl, wh, nl, nh
        As given.

    Returns
    -------
    GeneralizedTemplate
        ``beta(s)`` evaluates the template (exact, principal branches).

    Raises
    ------
    ValueError
        If a parameter is out of range.

    Notes
    -----
    beta is analytic in Re s >= 0 except for the pole of order nl at 0.
    O(1) per point.

    References
    ----------
    Book §10.1.3, Figs. 10.4-10.7; Oustaloup's generalized template
    (ref. [51] of the book).
    """

    a: float
    b: float
    wc: float
    wl: float
    wh: float
    nl: int = 1
    nh: int = 2

    def __post_init__(self) -> None:
        check_real("a", self.a, gt=0.0, lt=2.0)
        check_real("b", self.b)
        check_real("wc", self.wc, gt=0.0)
        _band((self.wl, self.wh), self.wc)
        check_int("nl", self.nl, ge=0, le=3)
        check_int("nh", self.nh, ge=0, le=6)
        if abs(self.b) >= b_limit(self.wc, self.wl, self.wh):
            raise ValueError(
                f"|b| = {abs(self.b):g} must be < {b_limit(self.wc, self.wl, self.wh):.6g} for "
                "this band (cos(b ln y) would vanish)"
            )

    def _shape(self, s: ComplexArray) -> ComplexArray:
        y = (self.wc / self.wl) * (1.0 + s / self.wh) / (1.0 + s / self.wl)
        v = np.exp(self.a * np.log(y))
        if self.b != 0.0:
            v = v * np.cos(self.b * np.log(y)) ** (-math.copysign(1.0, self.b))
        if self.nl:
            v = v * (1.0 + self.wl / s) ** self.nl
        if self.nh:
            v = v / (1.0 + s / self.wh) ** self.nh
        return np.asarray(v, dtype=complex)

    def __call__(self, s: ArrayLike | complex) -> Any:
        arr = np.asarray(s, dtype=complex)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            k = 1.0 / abs(complex(self._shape(np.array([1j * self.wc]))[0]))
            v = k * self._shape(arr)
        return complex(v) if arr.ndim == 0 else v


def b_limit(wc: float, wl: float, wh: float) -> float:
    """The bound on |b| of a GeneralizedTemplate on (wl, wh)."""
    return 0.5 * math.pi / math.log(max(wc / wl, wh / wc))


@dataclass(frozen=True, eq=False)
class CroneController:
    """CRONE 3 controller C = beta/G_0 (Book (10.3)), exact.

    Parameters
    ----------
    template : GeneralizedTemplate
        The open loop beta.
    plant : FOTF
        The nominal plant G_0 (its input delay is not inverted).

    Attributes
    ----------
    template, plant
        As given.

    Returns
    -------
    CroneController
        ``C(s)`` evaluates beta(s)/G_0(s) (G_0 without its delay).

    Raises
    ------
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    A realization is a rational fit of ``frequency_response`` over the
    band (Book §12.3, :func:`focontrol.approx.fit_frequency`). O(1) per point.

    References
    ----------
    Book §10.1.2, eq. (10.3); §10.1.3.
    """

    template: GeneralizedTemplate
    plant: FOTF

    def __post_init__(self) -> None:
        if not isinstance(self.template, GeneralizedTemplate):
            raise TypeError("template must be a GeneralizedTemplate")
        if not isinstance(self.plant, FOTF):
            raise TypeError("plant must be an FOTF")

    def __call__(self, s: ArrayLike | complex) -> Any:
        arr = np.asarray(s, dtype=complex)
        g0 = FOTF(self.plant.num, None, self.plant.den)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            v = np.asarray(self.template(arr)) / np.asarray(g0(arr))
        return complex(v) if arr.ndim == 0 else v

    def frequency_response(self, omega: ArrayLike) -> ComplexArray:
        """C(j omega) at the frequencies omega (rad/s)."""
        w = as_float_array("omega", omega, ndim=None)
        return np.asarray(self(1j * w), dtype=complex)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        t = self.template
        return {
            "type": "CroneController",
            "template": {k: getattr(t, k) for k in ("a", "b", "wc", "wl", "wh", "nl", "nh")},
            "plant": self.plant.to_dict(),
        }

    def __repr__(self) -> str:
        t = self.template
        return (
            f"CroneController(a={t.a:.6g}, b={t.b:.6g}, wc={t.wc:.6g}, band=({t.wl:.6g}, "
            f"{t.wh:.6g}), nl={t.nl}, nh={t.nh}, plant={self.plant!r})"
        )


# ------------------------------------------------------------------ measurement
def _grid(wc: float, taus: float, n: int = 600) -> FloatArray:
    w = wc * np.logspace(-4, 4, n)
    if taus > 0:
        dw = math.pi / (8.0 * taus)
        m = min(int(100 * wc / dw), 5000)
        if m > 1:
            w = np.union1d(w, np.linspace(dw, m * dw, m))
    return np.asarray(w, dtype=float)


def _unstable(H: ComplexArray, w: FloatArray, L: Any, n_low: int) -> float:
    """Closed-loop RHP poles of 1/(1 + L) by the Nyquist criterion (open loop stable).

    Twice the change of arg(1 + L) along j(0+, inf), minus n_low pi for the
    integrator indentation; NaN when not an integer to 0.05.
    """
    F = 1.0 + H
    for _ in range(10):
        d = np.abs(np.angle(F[1:] / F[:-1]))
        bad = d > math.pi / 8
        if not np.any(bad):
            break
        mid = np.sqrt(w[:-1][bad] * w[1:][bad])
        w = np.concatenate([w, mid])
        F = np.concatenate([F, 1.0 + np.asarray(L(1j * mid))])
        idx = np.argsort(w)
        w, F = w[idx], F[idx]
    if not np.all(np.isfinite(F)) or np.any(F == 0):
        return math.nan
    ph = np.unwrap(np.angle(F))
    z = -(2.0 * float(ph[-1] - ph[0]) - n_low * math.pi) / (2.0 * math.pi)
    return float(round(z)) if abs(z - round(z)) <= 0.05 else math.nan


def _loops(T: GeneralizedTemplate, ps: PlantSet) -> list[Any]:
    g0 = ps.nominal_plant
    g0n = FOTF(g0.num, None, g0.den)

    def make(g: FOTF) -> Any:
        def L(s: Any) -> Any:
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                return np.asarray(T(s)) * np.asarray(g(s)) / np.asarray(g0n(s))

        return L

    return [make(g) for g in ps.plants]


def _measure_one(L: Any, wc: float, tau: float, n_low: int, fine: bool) -> dict[str, float]:
    w = _grid(wc, tau, 2000 if fine else 500)
    H = np.asarray(L(1j * w), dtype=complex)
    Tm = np.abs(H / (1.0 + H))
    if fine:
        peak = band_max_db(lambda x: np.asarray(L(1j * x)) / (1.0 + np.asarray(L(1j * x))),
                           wc * 1e-4, "above", 8.0, tau)[0]  # fmt: skip
    else:
        peak = float(20.0 * np.log10(np.max(Tm)))
    out = {"mr_db": peak}
    if fine:
        z = _unstable(H, w, L, n_low)
        out["stable"] = bool(z == 0.0)
        mag = np.abs(H)
        ph = np.unwrap(np.angle(H))
        ph = ph - 2 * math.pi * round(float(ph[0] + n_low * math.pi / 2) / (2 * math.pi))
        idx = np.flatnonzero((mag[:-1] - 1.0) * (mag[1:] - 1.0) <= 0)
        pms = []
        for i in idx:
            t = (1.0 - mag[i]) / (mag[i + 1] - mag[i]) if mag[i + 1] != mag[i] else 0.0
            p = ph[i] + t * (ph[i + 1] - ph[i])
            pms.append(((math.degrees(p) + 180.0) + 180.0) % 360.0 - 180.0)
        out["pm"] = min(pms) if pms else math.inf
        zeta = nichols_damping(np.maximum(mag, 1e-300), np.angle(H))
        zz = zeta[np.isfinite(zeta)]
        out["zeta"] = float(np.min(zz)) if zz.size else 1.0
    return out


def _peak_nominal(T: GeneralizedTemplate, ps: PlantSet, tau: float) -> float:
    L = _loops(T, ps)[ps.nominal]
    return _measure_one(L, T.wc, tau, T.nl, False)["mr_db"]


def crone3(
    plant_set: Any,
    wc: float,
    mr_db: float,
    *,
    band: tuple[float, float] | None = None,
    nl: int = 1,
    nh: int | None = None,
    b: float | None = None,
) -> TuningResult:
    """Third-generation CRONE design against a set of plants.

    Parameters
    ----------
    plant_set : PlantSet or sequence of plants
        The uncertain plant (a sequence: the first is nominal). Every plant
        is stable (integrators allowed) with the nominal's type; the nominal
        is minimum phase.
    wc : float
        Nominal gain-crossover frequency omega_cg, rad/s, > 0.
    mr_db : float
        The Nichols contour |T| = mr_db (dB, > 0) the nominal loop is made
        tangent to (its resonant peak).
    band : (float, float), optional
        The template band (omega_l, omega_h), omega_l < wc < omega_h;
        default (wc/10, 10 wc).
    nl : int, default 1
        Integral order below omega_l, 0..3.
    nh : int, optional
        Roll-off order above omega_h, 0..6; default the nominal plant's
        relative order rounded up.
    b : float, optional
        Fix the imaginary order (b = 0: a real-order, CRONE 2-like
        template); default: optimized.

    Returns
    -------
    TuningResult
        ``controller`` the exact :class:`CroneController`; ``params``
        ``a``, ``b``, ``wc``, ``wl``, ``wh``, ``nl``, ``nh``; ``achieved``
        re-measured on the exact loop of every plant i (0 = nominal):
        ``mr_db_i`` (closed-loop resonance max |T_i|, dB), ``pm_i`` (deg),
        ``zeta_i`` (least damping (10.10) along the locus, where defined;
        1 if the locus never enters the domain), ``stable_i`` (Nyquist),
        and ``mr_db_max``, ``pm_min``, ``zeta_min``, ``stable``.
        ``success`` when every loop is stable and the nominal resonance is
        mr_db within 0.05 dB.

    Raises
    ------
    ValueError
        If an argument is out of range, a plant is unstable or the nominal
        has right-half-plane zeros.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    For each tilt b the real order a in (0.2, 1.98) is solved (Brent) so
    that the nominal peak is mr_db (the tangency); b in
    (-b_max, b_max), b_max = pi/(2 ln max(wc/omega_l, omega_h/wc)), is
    chosen to minimize the largest peak over the set (a 17-point scan
    refined by a bounded scalar search), so the result is a local optimum
    of the scan's best cell. The damping locus (10.10) is used only on
    -1 <= X <= 0 (docs/errata.md E10.13). Cost: ~ (17 + 30) x 30 nominal
    evaluations on 500 frequencies, then the fine re-measurement of each
    plant (~0.05 s per plant).

    References
    ----------
    Book §10.1.3, eqs. (10.6)-(10.10), Figs. 10.4-10.8; docs/errata.md
    E10.13, E10.14.
    """
    ps = as_plant_set(plant_set)
    w = check_real("wc", wc, gt=0.0)
    mr = check_real("mr_db", mr_db, gt=0.0, le=20.0)
    wl, wh = _band((w / 10.0, w * 10.0) if band is None else band, w)
    n_l = check_int("nl", nl, ge=0, le=3)
    g0 = ps.nominal_plant
    rel = g0.relative_order()
    n_h = max(0, math.ceil(rel - 1e-9)) if nh is None else check_int("nh", nh, ge=0, le=6)
    bmax = 0.98 * b_limit(w, wl, wh)
    if b is not None:
        check_real("b", b, gt=-bmax, lt=bmax)
    _require_min_phase(g0, "crone3")
    for i, g in enumerate(ps.plants):
        require_stable(g, f"crone3 (plant {i})", allow_integrator=True)
    tau = max(max_delay(g) for g in ps.plants)

    def solve_a(bb: float) -> float:
        def f(a: float) -> float:
            return _peak_nominal(GeneralizedTemplate(a, bb, w, wl, wh, n_l, n_h), ps, tau) - mr

        lo, hi = 0.2, 1.98
        flo, fhi = f(lo), f(hi)
        if flo > 0 or fhi < 0:
            return math.nan
        return float(sopt.brentq(f, lo, hi, xtol=1e-6))

    def cost(bb: float) -> float:
        a = solve_a(bb)
        if not math.isfinite(a):
            return math.inf
        T = GeneralizedTemplate(a, bb, w, wl, wh, n_l, n_h)
        return max(_measure_one(L, w, tau, n_l, False)["mr_db"] for L in _loops(T, ps))

    if b is not None:
        bb = float(b)
    else:
        scan = np.linspace(-bmax, bmax, 17)
        vals = np.array([cost(float(x)) for x in scan])
        if not np.any(np.isfinite(vals)):
            bb = 0.0
        else:
            i = int(np.argmin(vals))
            lo, hi = scan[max(i - 1, 0)], scan[min(i + 1, scan.size - 1)]
            r = sopt.minimize_scalar(cost, bounds=(lo, hi), method="bounded",
                                     options={"xatol": 1e-4})  # fmt: skip
            bb = float(r.x) if float(r.fun) <= vals[i] else float(scan[i])
    a = solve_a(bb)
    params: dict[str, Any] = {"a": a, "b": bb, "wc": w, "wl": wl, "wh": wh, "nl": n_l, "nh": n_h}
    if not math.isfinite(a):
        return TuningResult(
            FOTF([1.0]), params, {}, False,
            f"no real order a in (0.2, 1.98) makes the nominal loop tangent to the "
            f"{mr:g} dB contour (tilt b = {bb:.4g})",
        )  # fmt: skip
    T = GeneralizedTemplate(a, bb, w, wl, wh, n_l, n_h)
    C = CroneController(T, g0)
    ach: dict[str, float] = {}
    for i, L in enumerate(_loops(T, ps)):
        m = _measure_one(L, w, tau, n_l, True)
        for k, v in m.items():
            ach[f"{k}_{i}"] = v
    n = len(ps)
    ach["mr_db_max"] = max(ach[f"mr_db_{i}"] for i in range(n))
    ach["pm_min"] = min(ach[f"pm_{i}"] for i in range(n))
    ach["zeta_min"] = min(ach[f"zeta_{i}"] for i in range(n))
    ach["stable"] = all(bool(ach[f"stable_{i}"]) for i in range(n))
    why = []
    if not ach["stable"]:
        bad = [i for i in range(n) if not ach[f"stable_{i}"]]
        why.append(f"the closed loop is not stable for plants {bad}")
    if abs(ach[f"mr_db_{ps.nominal}"] - mr) > 0.05:
        why.append(f"the nominal resonance is {ach[f'mr_db_{ps.nominal}']:.4g} dB, not {mr:g}")
    msg = (f"template a = {a:.5g}, b = {bb:.5g}: resonance {ach['mr_db_max']:.4g} dB at worst "
           f"over {n} plants")  # fmt: skip
    return TuningResult(C, params, ach, not why, msg if not why else msg + ": " + "; ".join(why))
