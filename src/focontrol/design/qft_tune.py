"""QFT loop shaping of a fractional controller by global optimization (Book §10.2.2-10.2.3).

The controller is the book's (10.19),
C(s) = k ((s + 1/lambda_1)/s)^lam ((lambda_2 s + 1)/(x lambda_2 s + 1))^mu / (1 + s/omega_h)^n_h
(``structure="follc"``; k is the printed constant k_c x^mu, the lead-lag
part is :func:`focontrol.design.follc`), or a parallel PI^lambda D^mu with
the same roll-off (``structure="fopid"``). The nominal high-frequency gain
K_hf (10.15) is minimized subject to the QFT bounds at the design
frequencies (evaluated exactly by :func:`focontrol.design.qft_slack`), the
worst-case phase margin and the noise and disturbance bands over the
plant set, with scipy's global optimizers. The gain is fixed by the
nominal crossover |L_0(j omega_cg)| = 1 when it is specified.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.optimize as sopt

from .._typing import ComplexArray, FloatArray
from .._validation import check_int, check_option
from ..analysis.frequency import _lead
from ._factor_loop import measure_factor_loop
from ._specs import band_max_db, max_delay
from .controllers import fopid
from .factor_tf import FactorTF
from .follc import follc
from .plant_set import PlantSet, as_plant_set
from .qft import QFTSpecs, _slacks, qft_bounds, qft_slack
from .result import TuningResult

__all__ = ["measure_qft", "tune_qft"]

_STRUCT: dict[str, tuple[tuple[str, float, float, bool], ...]] = {
    # name, lo, hi, log10-scaled
    "follc": (
        ("k", -4.0, 4.0, True),
        ("lam1", -1.0, 4.0, True),
        ("lam", 0.05, 1.5, False),
        ("lam2", -5.0, 3.0, True),
        ("x", 0.02, 0.98, False),
        ("mu", 0.05, 2.0, False),
        ("wh", -3.0, 3.0, True),
    ),
    "fopid": (
        ("Kp", -4.0, 4.0, True),
        ("Ki", -6.0, 3.0, True),
        ("Kd", -4.0, 4.0, True),
        ("lam", 0.05, 1.95, False),
        ("mu", 0.05, 1.5, False),
        ("wh", -3.0, 3.0, True),
    ),
}


def _controller(structure: str, p: dict[str, float], nh: int) -> FactorTF:
    roll = ((0.0, 1.0, 1.0 / p["wh"], 1.0, float(nh)),) if nh else ()
    if structure == "follc":
        pi = ((1.0, 1.0 / p["lam1"], 1.0, 0.0, p["lam"]),)
        return follc(p["k"], p["lam2"], p["x"], p["mu"]) * FactorTF(1.0, pi + roll)
    return FactorTF(1.0, roll, fopid(p["Kp"], p["Ki"], p["Kd"], p["lam"], p["mu"]))


def _hf(C: FactorTF, g: Any) -> tuple[float, float]:
    """(n_pe, K_hf) of C G: |C G(j w)| ~ K_hf w^(-n_pe) as w -> inf (10.15)."""
    n, k = 0.0, abs(C.gain)
    for a, b, c, d, e in C.factors:
        na, ka = (1.0, a) if a > 0 else (0.0, b)
        nd, kd = (1.0, c) if c > 0 else (0.0, d)
        n += e * (nd - na)
        k *= (ka / kd) ** e
    for part in [C.rest, g] if C.rest is not None else [g]:
        cn, on = _lead(part.num, True)
        cd, od = _lead(part.den, True)
        n += od - on
        k *= cn / cd
    return n, k


def _low_order(C: FactorTF) -> float:
    """n with C ~ k s^-n as s -> 0 (the integrator order of the loop, plants type 0)."""
    n, _k = C.low_frequency()
    if C.rest is not None:
        from ._factor_loop import low_frequency

        n, _k = low_frequency(C)
    return n


def _unpack(structure: str, z: FloatArray) -> dict[str, float]:
    out = {}
    for (nm, _lo, _hi, lg), v in zip(_STRUCT[structure], z, strict=True):
        out[nm] = 10.0 ** float(v) if lg else float(v)
    return out


def _gain_key(structure: str) -> str:
    return "k" if structure == "follc" else "Kp"


def _scale(structure: str, p: dict[str, float], factor: float) -> dict[str, float]:
    q = dict(p)
    if structure == "follc":
        q["k"] *= factor
    else:
        for nm in ("Kp", "Ki", "Kd"):
            q[nm] *= factor
    return q


class _Problem:
    """Cost and constraint evaluation of one tune_qft run (vectorized over plants)."""

    def __init__(self, ps: PlantSet, specs: QFTSpecs, structure: str, nh: int) -> None:
        self.ps, self.specs, self.structure, self.nh = ps, specs, structure, nh
        wc = specs.wc if specs.wc is not None else float(np.sqrt(specs.omega[0] * specs.omega[-1]))
        self.wref = wc
        wpm = wc * np.logspace(-4, 4, 720)
        self.wpm = wpm
        self.tpl_pm = ps.template(wpm)
        self.wn = (specs.noise[0] * np.logspace(0, 3, 40)) if specs.noise else None
        self.wd = (specs.disturbance[0] * np.logspace(-3, 0, 40)) if specs.disturbance else None
        self.tpl_n = ps.template(self.wn) if self.wn is not None else None
        self.tpl_d = ps.template(self.wd) if self.wd is not None else None
        tpl = ps.template(specs.omega)
        self.g0 = tpl[:, ps.nominal]
        self.ratio = tpl / self.g0[:, None]
        self.levels = specs.levels()
        self._cache: dict[tuple[float, ...], tuple[float, float]] = {}
        self.nfev = 0

    def params(self, z: FloatArray) -> dict[str, float] | None:
        p = _unpack(self.structure, z)
        if self.specs.wc is not None:
            C = _controller(self.structure, p, self.nh)
            g0 = complex(self.ps.nominal_plant(1j * self.specs.wc))
            m = abs(complex(C(1j * self.specs.wc)) * g0)
            if not (math.isfinite(m) and m > 0):
                return None
            p = _scale(self.structure, p, 1.0 / m)
        return p

    def violation(self, C: FactorTF) -> float:
        sp = self.specs
        v = 0.0
        L0 = np.asarray(C(1j * sp.omega)) * self.g0
        for k in range(sp.omega.size):
            lv = {n: float(x[k]) for n, x in self.levels.items()}
            for s in _slacks(L0[k : k + 1], self.ratio[k], self.g0[k : k + 1], lv).values():
                v += max(0.0, -float(np.asarray(s).ravel()[0]))
        Cw = np.asarray(C(1j * self.wpm))[:, None]
        L = Cw * self.tpl_pm
        # Nyquist on the grid (open loops stable): unstable closed loops count fully
        n_low = _low_order(C)
        ph = np.unwrap(np.angle(1.0 + L), axis=0)
        z = -(2.0 * (ph[-1] - ph[0]) - n_low * np.pi) / (2.0 * np.pi)
        v += 10.0 * float(np.sum(np.abs(np.round(z)) > 0))
        if sp.pm is not None:
            mag = np.abs(L)
            cross = (mag[:-1] - 1.0) * (mag[1:] - 1.0) <= 0
            worst = math.inf
            lw = np.log(self.wpm)
            for i, j in zip(*np.nonzero(cross), strict=True):
                m0, m1 = math.log(mag[i, j] + 1e-300), math.log(mag[i + 1, j] + 1e-300)
                t = -m0 / (m1 - m0) if m1 != m0 else 0.0
                wx = math.exp(lw[i] + t * (lw[i + 1] - lw[i]))
                lx = complex(C(1j * wx)) * complex(self.ps.plants[j](1j * wx))
                pmv = (math.degrees(cmath.phase(lx)) + 360.0) % 360.0 - 180.0
                worst = min(worst, pmv)
            if not math.isfinite(worst):
                worst = -180.0
            v += max(0.0, sp.pm - worst) / 5.0
        if self.wn is not None and self.tpl_n is not None and sp.noise is not None:
            Ln = np.asarray(C(1j * self.wn))[:, None] * self.tpl_n
            t = 20 * np.log10(np.max(np.abs(Ln / (1 + Ln))))
            v += max(0.0, t - sp.noise[1])
        if self.wd is not None and self.tpl_d is not None and sp.disturbance is not None:
            Ld = np.asarray(C(1j * self.wd))[:, None] * self.tpl_d
            t = 20 * np.log10(np.max(np.abs(1 / (1 + Ld))))
            v += max(0.0, t - sp.disturbance[1])
        return v if math.isfinite(v) else 1e6

    def _eval(self, z: FloatArray) -> tuple[float, float]:
        key = tuple(float(v) for v in z)
        if key in self._cache:
            return self._cache[key]
        self.nfev += 1
        p = self.params(z)
        out = (400.0, 1e6)
        if p is not None:
            try:
                C = _controller(self.structure, p, self.nh)
            except ValueError:
                C = None
            if C is not None:
                _n, k = _hf(C, self.ps.nominal_plant)
                khf = 20 * math.log10(k) if k > 0 and math.isfinite(k) else 400.0
                out = (khf, self.violation(C))
        self._cache = {key: out}
        return out

    def cost(self, z: FloatArray) -> float:
        """K_hf in dB (the objective)."""
        return self._eval(z)[0]

    def constraint(self, z: FloatArray) -> float:
        """Total violation (<= 0 feasible)."""
        return self._eval(z)[1]

    def penalized(self, z: FloatArray) -> float:
        """Feasibility first: K_hf when feasible, 1000 + 100 violation otherwise."""
        khf, v = self._eval(z)
        return khf if v <= 0 else 1e3 + 100.0 * v


def measure_qft(controller: FactorTF, plant_set: Any, specs: QFTSpecs) -> dict[str, float]:
    """Specifications of a QFT design re-measured on every plant's exact loop.

    Parameters
    ----------
    controller : FactorTF
        The controller C(s) (for example the book's (10.20) built with
        :class:`focontrol.design.FactorTF`).
    plant_set : PlantSet or sequence of plants
        The uncertain plant (a sequence: first = nominal).
    specs : QFTSpecs
        The specifications.

    Returns
    -------
    dict of str to float
        ``wcp`` (nominal gain crossover, rad/s), ``khf_db`` and ``n_pe``
        (10.15) of the nominal loop, ``stable`` (every plant, Nyquist),
        ``pm_min`` (deg) with ``pm_min_plant`` (its index), ``ms_max``,
        ``mt_max``; with ``noise`` ``t_db_max``, with ``disturbance``
        ``s_db_max`` (band maxima over all plants), and ``slack_min_db``,
        the least exact slack to the QFT bounds at the design frequencies.

    Raises
    ------
    TypeError
        If ``controller`` is not a FactorTF or ``specs`` not a QFTSpecs.

    Notes
    -----
    Each loop C G_i is measured with the crossover root finding, Nyquist
    test and band-maximum search of the FO lead-lag re-measurement (exact
    response, ~0.1-0.3 s per plant).

    References
    ----------
    Book §10.2.1-10.2.3, eq. (10.15); docs/errata.md E10.17.
    """
    if not isinstance(controller, FactorTF):
        raise TypeError(f"controller must be a FactorTF, got {type(controller).__name__}")
    if not isinstance(specs, QFTSpecs):
        raise TypeError(f"specs must be a QFTSpecs, got {type(specs).__name__}")
    ps = as_plant_set(plant_set)
    wref = specs.wc if specs.wc is not None else float(np.sqrt(specs.omega[0] * specs.omega[-1]))
    out: dict[str, float] = {}
    stable, pms, ms, mt, tdb, sdb = True, [], [], [], [], []
    for i, g in enumerate(ps.plants):
        L = controller * g
        m = measure_factor_loop(L, wref)
        if i == ps.nominal:
            out["wcp"] = m["wcp"]
        stable = stable and bool(m["stable"])
        pms.append(m["pm"])
        ms.append(m["ms"])
        mt.append(m["mt"])
        tau = max_delay(g)

        def Tf(w: FloatArray, L: FactorTF = L) -> ComplexArray:
            h = np.asarray(L(1j * w))
            return np.asarray(h / (1 + h))

        def Sf(w: FloatArray, L: FactorTF = L) -> ComplexArray:
            return np.asarray(1 / (1 + np.asarray(L(1j * w))))

        if specs.noise is not None:
            tdb.append(band_max_db(Tf, specs.noise[0], "above", 6.0, tau)[0])
        if specs.disturbance is not None:
            sdb.append(band_max_db(Sf, specs.disturbance[0], "below", 6.0, tau)[0])
    n, k = _hf(controller, ps.nominal_plant)
    out["khf_db"] = 20 * math.log10(k) if k > 0 else -math.inf
    out["n_pe"] = n
    out["stable"] = stable
    j = int(np.argmin(pms))
    out["pm_min"] = float(pms[j])
    out["pm_min_plant"] = float(j)
    out["ms_max"] = float(max(ms))
    out["mt_max"] = float(max(mt))
    if tdb:
        out["t_db_max"] = float(max(tdb))
    if sdb:
        out["s_db_max"] = float(max(sdb))
    L0 = np.asarray(controller(1j * specs.omega)) * ps.template(specs.omega)[:, ps.nominal]
    sl = [float(np.min(s)) for s in qft_slack(L0, ps, specs).values() if np.any(np.isfinite(s))]
    out["slack_min_db"] = min(sl) if sl else math.inf
    return out


def _reasons(ach: dict[str, float], specs: QFTSpecs) -> list[str]:
    why = []
    if not ach["stable"]:
        why.append("a closed loop of the set is not stable")
    if specs.wc is not None and not abs(ach["wcp"] - specs.wc) <= 1e-3 * specs.wc:
        why.append(f"the nominal crossover is {ach['wcp']:.6g} rad/s, not {specs.wc:g}")
    if specs.pm is not None and ach["pm_min"] < specs.pm - 0.1:
        why.append(f"the worst phase margin is {ach['pm_min']:.4g} deg < {specs.pm:g}")
    if specs.noise is not None and ach["t_db_max"] > specs.noise[1] + 0.1:
        why.append(f"max |T| over omega >= {specs.noise[0]:g} is {ach['t_db_max']:.4g} dB "
                   f"> {specs.noise[1]:g}")  # fmt: skip
    if specs.disturbance is not None and ach["s_db_max"] > specs.disturbance[1] + 0.1:
        why.append(f"max |S| over omega <= {specs.disturbance[0]:g} is {ach['s_db_max']:.4g} dB "
                   f"> {specs.disturbance[1]:g}")  # fmt: skip
    if ach["slack_min_db"] < -0.1:
        why.append(f"a QFT bound is violated by {-ach['slack_min_db']:.3g} dB")
    return why


def tune_qft(
    plant_set: Any,
    specs: QFTSpecs,
    *,
    structure: str = "follc",
    nh: int = 2,
    method: str = "differential_evolution",
    maxiter: int = 200,
    seed: int = 0,
    x0: Sequence[float] | None = None,
) -> TuningResult:
    """QFT design: least high-frequency gain subject to the bounds.

    Parameters
    ----------
    plant_set : PlantSet or sequence of plants
        The uncertain plant (:func:`focontrol.design.uncertain_plant`; a
        sequence: first = nominal).
    specs : QFTSpecs
        Bounds at the design frequencies, nominal crossover, worst-case
        phase margin, noise and disturbance bands.
    structure : {"follc", "fopid"}, default "follc"
        The book's (10.19) or a PI^lambda D^mu with the same roll-off.
    nh : int, default 2
        Roll-off order n_h of (10.18), 0..4.
    method : {"differential_evolution", "dual_annealing", "shgo"}
        The scipy global optimizer.
    maxiter : int, default 200
        Iterations of the optimizer (generations for differential
        evolution), 1..10000.
    seed : int, default 0
        Random seed (reproducible runs).
    x0 : sequence of float, optional
        A starting point: the parameters in the order of ``params`` (without
        ``nh``), in natural units, e.g. a published design to refine; clipped
        into the search box. Differential evolution and dual annealing only.

    Returns
    -------
    TuningResult
        ``controller`` a FactorTF; ``params`` its parameters (``k``,
        ``lam1``, ``lam``, ``lam2``, ``x``, ``mu``, ``wh``, ``nh`` for
        "follc"; ``Kp``, ``Ki``, ``Kd``, ``lam``, ``mu``, ``wh``, ``nh``
        for "fopid"); ``achieved`` from :func:`measure_qft` (every plant,
        exact response) plus ``feasible_bounds`` (the Nichols-grid bounds
        leave room at every design frequency). ``success`` when every
        specification holds on the re-measurement (crossover 1e-3
        relative, 0.1 deg / 0.1 dB tolerances); otherwise the message
        lists what fails, e.g. bounds no controller of the structure meets.

    Raises
    ------
    ValueError
        If an option is out of range.
    TypeError
        If ``specs`` is not a QFTSpecs.

    Notes
    -----
    Search space: log10 of the gains and time constants and the orders in
    boxes (see ``_STRUCT``); with ``specs.wc`` the gain is not searched but
    fixed by the crossover. The cost is K_hf in dB when every constraint
    holds and 1000 + 100 x (total violation) otherwise (feasibility first).
    A design frequency whose Nichols-grid bound leaves no allowed point is
    reported at once (no optimization). Cost per evaluation ~1 ms for 26
    plants; ``maxiter`` = 200 differential-evolution generations are
    ~10^4 evaluations. The result is the optimizer's best point: a global
    optimum is not guaranteed (Book §10.2).

    References
    ----------
    Book §10.2.1-10.2.3, eqs. (10.15)-(10.20); docs/errata.md E10.15,
    E10.17.
    """
    ps = as_plant_set(plant_set)
    if not isinstance(specs, QFTSpecs):
        raise TypeError(f"specs must be a QFTSpecs, got {type(specs).__name__}")
    st = check_option("structure", structure, tuple(_STRUCT))
    n_h = check_int("nh", nh, ge=0, le=4)
    meth = check_option("method", method, ("differential_evolution", "dual_annealing", "shgo"))
    it = check_int("maxiter", maxiter, ge=1, le=10000)
    sd = check_int("seed", seed, ge=0)
    names = [nm for nm, *_ in _STRUCT[st]]
    bq = qft_bounds(ps, specs, phase_step=5.0, gain_step=0.5, gain_limits=(-100.0, 100.0))
    if not np.all(bq.feasible):
        bad = specs.omega[~bq.feasible]
        nanp: dict[str, Any] = dict.fromkeys(names, math.nan) | {"nh": n_h}
        return TuningResult(
            FactorTF(1.0), nanp, {"feasible_bounds": False}, False,
            f"no controller meets the bounds at omega = {bad.tolist()} rad/s: the allowed "
            "region of the Nichols chart is empty there",
        )  # fmt: skip
    prob = _Problem(ps, specs, st, n_h)
    bounds = [(lo, hi) for _nm, lo, hi, _lg in _STRUCT[st]]
    start = None
    if x0 is not None:
        v = np.asarray(x0, dtype=float).ravel()
        if v.size != len(names) or not np.all(np.isfinite(v)):
            raise ValueError(f"x0 must give {len(names)} finite values {names}, got {x0!r}")
        lg = np.array([s[3] for s in _STRUCT[st]])
        if np.any(v[lg] <= 0):
            raise ValueError(f"x0: the gains and time constants must be > 0, got {x0!r}")
        z = np.where(lg, np.log10(np.where(lg, v, 1.0)), v)
        start = np.clip(z, [b[0] for b in bounds], [b[1] for b in bounds])
    if meth == "differential_evolution":
        con = sopt.NonlinearConstraint(prob.constraint, -np.inf, 0.0)
        r = sopt.differential_evolution(prob.cost, bounds, maxiter=it, seed=sd, popsize=12,
                                        tol=1e-8, polish=False, constraints=con,
                                        x0=start)  # fmt: skip
    elif meth == "dual_annealing":
        r = sopt.dual_annealing(prob.penalized, bounds, maxiter=it, seed=sd, x0=start)
    else:
        r = sopt.shgo(prob.penalized, bounds, iters=max(1, min(it, 5)))
    p = prob.params(np.asarray(r.x, dtype=float))
    if p is None:  # pragma: no cover - the optimizer's best point has a finite gain
        p = _unpack(st, np.asarray(r.x, dtype=float))
    C = _controller(st, p, n_h)
    ach = measure_qft(C, ps, specs)
    ach["feasible_bounds"] = True
    params: dict[str, Any] = dict(p) | {"nh": n_h}
    why = _reasons(ach, specs)
    msg = (f"{st} structure, K_hf = {ach['khf_db']:.4g} dB (n_pe = {ach['n_pe']:.4g}) over "
           f"{len(ps)} plants ({meth}, {prob.nfev} evaluations)")  # fmt: skip
    return TuningResult(C, params, ach, not why, msg if not why else msg + ": " + "; ".join(why))
