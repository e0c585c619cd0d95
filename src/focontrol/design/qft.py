"""QFT bounds on the Nichols chart for an uncertain plant (Book §10.2.1).

At a design frequency omega the plant template is {G_i(j omega)}, and a
nominal loop value L_0 = C G_0 gives L_i = L_0 G_i/G_0 for every plant. A
specification quantified over the template is therefore a condition on
the single point L_0(j omega) of the Nichols chart; the set of points that
violate it is the forbidden region, and its edge is the QFT bound
B_omega. :func:`qft_bounds` computes them on a (phase, gain) grid for
robust stability |T_i| <= M, sensitivity |S_i| <= W_s(omega), tracking
(spread max_i |T_i| - min_i |T_i| <= delta(omega)) and control effort
|C S_i| <= U(omega); :func:`qft_slack` evaluates the same conditions exactly
at the loop's own point (no grid), which is what the loop shaping of
:func:`focontrol.design.tune_qft` uses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_float_array, check_real
from .plant_set import as_plant_set

__all__ = ["QFTBounds", "QFTSpecs", "qft_bounds", "qft_slack"]

_KINDS = ("stability", "sensitivity", "tracking", "effort", "noise", "disturbance")


def _per_freq(name: str, v: Any, n: int) -> FloatArray | None:
    if v is None:
        return None
    arr = np.asarray(v, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,) or np.any(np.isnan(arr)):
        raise ValueError(f"{name} must be a number or one value (dB) per design frequency ({n})")
    return arr


def _pair(name: str, v: Any) -> tuple[float, float] | None:
    if v is None:
        return None
    try:
        w, a = (float(x) for x in v)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be (omega, dB), got {v!r}") from exc
    check_real(f"{name} omega", w, gt=0.0)
    check_real(f"{name} level", a)
    return w, a


@dataclass(frozen=True)
class QFTSpecs:
    """Robust specifications of a QFT design (Book §10.2.1-10.2.3).

    Parameters
    ----------
    omega : array_like
        Design frequencies (rad/s, > 0, increasing).
    stability : float, optional
        M in dB: |T_i(j omega)| <= M at every design frequency (robust
        stability, the UHFb region around (0 dB, -180 deg)).
    sensitivity : float or array_like, optional
        W_s(omega) in dB: |S_i| <= W_s (one value or one per frequency;
        ``inf`` skips a frequency).
    tracking : float or array_like, optional
        delta(omega) in dB: max_i |T_i| - min_i |T_i| <= delta (the prefilter
        then places the level).
    effort : float or array_like, optional
        U(omega) in dB: |C S_i| <= U (control effort per unit reference or
        output disturbance).
    wc : float, optional
        Nominal gain crossover (rad/s): |L_0(j wc)| = 1.
    pm : float, optional
        Worst-case phase margin in degrees over the set.
    noise : (float, float), optional
        (omega_t, A): |T_i| <= A dB for omega >= omega_t (Book §10.2.2).
    disturbance : (float, float), optional
        (omega_s, B): |S_i| <= B dB for omega <= omega_s.

    Attributes
    ----------
    omega, stability, sensitivity, tracking, effort, wc, pm, noise, disturbance
        As given (arrays per frequency).

    Returns
    -------
    QFTSpecs
        The immutable specification set.

    Raises
    ------
    ValueError
        If a value is out of range or has the wrong length.
    TypeError
        If a pair is not two numbers.

    Notes
    -----
    ``noise`` and ``disturbance`` become per-frequency bounds at the design
    frequencies in their band and are re-measured over the whole band on
    the exact response by :func:`focontrol.design.tune_qft`.

    References
    ----------
    Book §10.2.1; §10.2.2 (the specifications of the liquid-level case).
    """

    omega: Any
    stability: float | None = None
    sensitivity: Any = None
    tracking: Any = None
    effort: Any = None
    wc: float | None = None
    pm: float | None = None
    noise: tuple[float, float] | None = None
    disturbance: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        w = as_float_array("omega", self.omega, ndim=1)
        if w.size == 0 or np.any(w <= 0) or np.any(np.diff(w) <= 0):
            raise ValueError(f"omega must be positive and increasing, got {self.omega!r}")
        object.__setattr__(self, "omega", w)
        if self.stability is not None:
            object.__setattr__(self, "stability", check_real("stability", self.stability, gt=0.0))
        for nm in ("sensitivity", "tracking", "effort"):
            object.__setattr__(self, nm, _per_freq(nm, getattr(self, nm), w.size))
        if self.tracking is not None and np.any(self.tracking < 0):
            raise ValueError("tracking spreads must be >= 0 dB")
        if self.wc is not None:
            object.__setattr__(self, "wc", check_real("wc", self.wc, gt=0.0))
        if self.pm is not None:
            object.__setattr__(self, "pm", check_real("pm", self.pm, gt=0.0, lt=180.0))
        object.__setattr__(self, "noise", _pair("noise", self.noise))
        object.__setattr__(self, "disturbance", _pair("disturbance", self.disturbance))

    def levels(self) -> dict[str, FloatArray]:
        """Per-frequency dB levels of each Nichols-chart specification (inf = none)."""
        n = self.omega.size
        inf = np.full(n, np.inf)
        out: dict[str, FloatArray] = {}
        if self.stability is not None:
            out["stability"] = np.full(n, float(self.stability))
        for nm in ("sensitivity", "tracking", "effort"):
            v = getattr(self, nm)
            if v is not None:
                out[nm] = np.asarray(v, dtype=float)
        if self.noise is not None:
            out["noise"] = np.where(self.omega >= self.noise[0], self.noise[1], inf)
        if self.disturbance is not None:
            out["disturbance"] = np.where(
                self.omega <= self.disturbance[0], self.disturbance[1], inf
            )
        return out


def _db(x: Any) -> Any:
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(np.abs(x))


def _slacks(
    L0: ComplexArray, ratio: ComplexArray, G0: ComplexArray, lv: dict[str, float]
) -> dict[str, ComplexArray]:
    """Slack (dB, >= 0 met) of each spec; L0 any shape (..., 1), ratio (n_plants,)."""
    Li = L0 * ratio
    with np.errstate(divide="ignore", invalid="ignore"):
        S = 1.0 / (1.0 + Li)
        T = Li * S
    out: dict[str, Any] = {}
    tdb = _db(T)
    for nm in ("stability", "noise"):
        if nm in lv and math.isfinite(lv[nm]):
            out[nm] = lv[nm] - np.max(tdb, axis=-1)
    for nm in ("sensitivity", "disturbance"):
        if nm in lv and math.isfinite(lv[nm]):
            out[nm] = lv[nm] - np.max(_db(S), axis=-1)
    if "tracking" in lv and math.isfinite(lv["tracking"]):
        out["tracking"] = lv["tracking"] - (np.max(tdb, axis=-1) - np.min(tdb, axis=-1))
    if "effort" in lv and math.isfinite(lv["effort"]):
        out["effort"] = lv["effort"] - np.max(_db(S * L0 / G0), axis=-1)
    return out


def qft_slack(loop0: ArrayLike, plant_set: Any, specs: QFTSpecs) -> dict[str, FloatArray]:
    """Exact margin of the nominal loop to each QFT bound at the design frequencies.

    Parameters
    ----------
    loop0 : array_like of complex
        L_0(j omega) = C(j omega) G_0(j omega) at ``specs.omega``.
    plant_set : PlantSet or sequence of plants
        The uncertain plant (a sequence: first = nominal).
    specs : QFTSpecs
        The specifications.

    Returns
    -------
    dict of str to ndarray
        Per specification kind, the slack in dB at each design frequency
        (>= 0: met for every plant; inf where the spec does not apply).

    Raises
    ------
    ValueError
        If ``loop0`` does not have one value per design frequency.

    Notes
    -----
    L_0 outside the forbidden region of B_omega is equivalent to the
    slack being >= 0: both are the same condition on every template point
    L_0 G_i/G_0, evaluated here without the Nichols grid. O(plants) per
    frequency and spec.

    References
    ----------
    Book §10.2.1 (boundaries B_omega and loop shaping).
    """
    ps = as_plant_set(plant_set)
    if not isinstance(specs, QFTSpecs):
        raise TypeError(f"specs must be a QFTSpecs, got {type(specs).__name__}")
    L0 = np.asarray(loop0, dtype=complex).ravel()
    w = specs.omega
    if L0.size != w.size:
        raise ValueError(f"loop0 must have {w.size} values (one per design frequency)")
    tpl = ps.template(w)
    G0 = tpl[:, ps.nominal]
    lv = specs.levels()
    out = {k: np.full(w.size, np.inf) for k in lv}
    for k in range(w.size):
        s = _slacks(L0[k : k + 1], tpl[k] / G0[k], G0[k : k + 1], {n: v[k] for n, v in lv.items()})
        for n, v in s.items():
            out[n][k] = float(np.asarray(v).ravel()[0])
    return out


@dataclass(frozen=True, eq=False)
class QFTBounds:
    """QFT bounds on the Nichols chart (result of :func:`qft_bounds`).

    Attributes
    ----------
    omega : ndarray
        Design frequencies (rad/s).
    phase : ndarray
        Nominal-loop phase grid (deg), over [-360, 0].
    gain : ndarray
        Nominal-loop gain grid (dB).
    forbidden : dict of str to ndarray
        Per specification, a boolean array (omega, phase, gain): True where
        L_0 violates it for some plant.
    lower, upper : ndarray
        The bound curves (omega, phase), dB: the lowest and highest
        forbidden gain of each phase column of the union of the
        specifications (NaN where the column is free); a performance bound
        is the ``upper`` curve, a stability bound the closed curve
        ``lower``/``upper``.
    feasible : ndarray of bool
        Per design frequency, whether some grid point is allowed.
    template : ndarray
        The plant template G_i(j omega), shape (omega, plants).

    Returns
    -------
    QFTBounds
        Immutable container.

    Raises
    ------
    ValueError
        Never raised by the container itself.

    Notes
    -----
    ``forbidden[k].any(axis=...)`` style queries work on the arrays; the
    grid resolution limits the curves, not the exact checks of
    :func:`qft_slack`.

    References
    ----------
    Book §10.2.1.
    """

    omega: FloatArray
    phase: FloatArray
    gain: FloatArray
    forbidden: dict[str, Any]
    lower: FloatArray
    upper: FloatArray
    feasible: Any
    template: ComplexArray


def qft_bounds(
    plant_set: Any,
    specs: QFTSpecs,
    *,
    phase_step: float = 2.5,
    gain_limits: tuple[float, float] = (-60.0, 60.0),
    gain_step: float = 0.25,
) -> QFTBounds:
    """QFT bounds of the specifications at the design frequencies.

    Parameters
    ----------
    plant_set : PlantSet or sequence of plants
        The uncertain plant (a sequence: first = nominal).
    specs : QFTSpecs
        Stability, sensitivity, tracking, effort, noise and disturbance
        levels (``wc`` and ``pm`` are loop properties, not bounds).
    phase_step : float, default 2.5
        Phase grid step in degrees over [-360, 0], 0 < step <= 30.
    gain_limits : (float, float), default (-60, 60)
        Gain range of the grid, dB.
    gain_step : float, default 0.25
        Gain grid step, dB, 0 < step <= 5.

    Returns
    -------
    QFTBounds
        Forbidden regions per specification, the bound curves ``lower`` and
        ``upper`` (dB per phase), feasibility per frequency and the template.

    Raises
    ------
    ValueError
        If an argument is out of range or the grid exceeds 5e6 points per
        frequency and plant set.
    TypeError
        If ``specs`` is not a QFTSpecs.

    Notes
    -----
    Each grid point L_0 = g e^(j phi) is tested on every template point
    L_0 G_i/G_0 (exact plant responses): cost O(phases x gains x plants)
    per design frequency (~0.1 s for 145 x 481 x 30). A region that
    reaches the edge of the gain grid continues beyond it.

    References
    ----------
    Book §10.2.1 (boundaries B_omega, UHFb), Fig. 10.11.
    """
    ps = as_plant_set(plant_set)
    if not isinstance(specs, QFTSpecs):
        raise TypeError(f"specs must be a QFTSpecs, got {type(specs).__name__}")
    dp = check_real("phase_step", phase_step, gt=0.0, le=30.0)
    dg = check_real("gain_step", gain_step, gt=0.0, le=5.0)
    try:
        glo, ghi = (float(v) for v in gain_limits)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"gain_limits must be (lo, hi), got {gain_limits!r}") from exc
    if not (math.isfinite(glo) and math.isfinite(ghi) and glo < ghi):
        raise ValueError(f"gain_limits must be finite with lo < hi, got {gain_limits!r}")
    phase = np.arange(-360.0, 0.0 + 1e-9, dp)
    gain = np.arange(glo, ghi + 1e-9, dg)
    if phase.size * gain.size * len(ps) > 5e6:
        raise ValueError("the Nichols grid is too fine for this plant set; raise the steps")
    w = specs.omega
    tpl = ps.template(w)
    G0 = tpl[:, ps.nominal]
    lv = specs.levels()
    L0 = (10.0 ** (gain[None, :] / 20.0) * np.exp(1j * np.radians(phase)[:, None]))[..., None]
    forb = {k: np.zeros((w.size, phase.size, gain.size), dtype=bool) for k in lv}
    for k in range(w.size):
        s = _slacks(L0, tpl[k] / G0[k], np.array([G0[k]]), {n: v[k] for n, v in lv.items()})
        for n, v in s.items():
            forb[n][k] = np.asarray(v) < 0
    anyf = np.zeros((w.size, phase.size, gain.size), dtype=bool)
    for v in forb.values():
        anyf |= v
    lower = np.full((w.size, phase.size), np.nan)
    upper = np.full((w.size, phase.size), np.nan)
    has = anyf.any(axis=2)
    first = np.argmax(anyf, axis=2)
    last = gain.size - 1 - np.argmax(anyf[:, :, ::-1], axis=2)
    lower[has] = gain[first[has]]
    upper[has] = gain[last[has]]
    feasible = ~anyf.reshape(w.size, -1).all(axis=1)
    return QFTBounds(w, phase, gain, forb, lower, upper, feasible, tpl)
