"""Re-measurement of a loop L = C G whose controller is a :class:`FactorTF`.

The lead-lag and auto-tuned controllers of Book Chapters 8-9 are real
powers of binomials, so the FOTF tools (which work on pseudo-polynomials)
do not apply to the loop. The same quantities as
:func:`focontrol.design._specs.measure_loop` are measured here on the exact
response: gain and phase crossovers by the irrational-loop search of
:func:`focontrol.stability_margins` (refined band grid, bracketed roots),
margins from them, the flatness d arg L / d ln omega from the exact
logarithmic derivative, Ms and Mt by the band-maximum search of ``_specs``,
and closed-loop stability by the Nyquist criterion (argument principle on
the imaginary axis, with the integrator indentation and the plant's
right-half-plane poles counted by :func:`focontrol.analysis.stability`).
"""

from __future__ import annotations

import math

import numpy as np

from .._errors import NumericalError
from .._typing import FloatArray
from ..lti.fotf import FOTF, _asymptote_at_zero
from ._specs import band_max_db, flatness, max_delay
from .factor_tf import FactorTF

__all__: list[str] = []


def loop_phase(L: FactorTF, w: FloatArray) -> FloatArray:
    """Continuous phase of L(j w) (rad), anchored at the w -> 0 asymptote."""
    from ..analysis.frequency import _exact_phase

    ph = np.asarray(L.factor_phase(w), dtype=float)
    if L.rest is not None:
        ph = ph + _exact_phase(L.rest, np.asarray(w, dtype=float))
    return ph


def low_frequency(L: FactorTF) -> tuple[float, float]:
    """(n, k0) with L(s) ~ k0 s^(-n) as s -> 0."""
    n, k0 = L.low_frequency()
    if L.rest is not None:
        cn, an = _asymptote_at_zero(L.rest.num)
        cd, ad = _asymptote_at_zero(L.rest.den)
        n += ad - an
        k0 *= cn / cd
    return n, k0


def _grid(L: FactorTF, wref: float, lo: float = 1e-6, hi: float = 1e6) -> FloatArray:
    w = wref * np.logspace(math.log10(lo), math.log10(hi), int(200 * math.log10(hi / lo)) + 1)
    tau = max_delay(L.rest) if L.rest is not None else 0.0
    if tau > 0:
        dw = math.pi / (8.0 * tau)
        n = min(int(100 * wref / dw), 20000)
        if n > 1:
            w = np.union1d(w, np.linspace(dw, n * dw, n))
    return np.asarray(w, dtype=float)


def crossovers(L: FactorTF, wref: float) -> tuple[FloatArray, FloatArray]:
    """(gain crossovers, phase crossovers) in rad/s, ascending.

    The crossings of :func:`focontrol.stability_margins` for irrational loops
    (refined band grid around the break frequencies, every crossing refined
    to ~1e-14); phase crossovers where |L| < 1e-4 and the one at omega = 0
    are left out (``wref`` is kept for the callers, the band comes from L).
    """
    from ..analysis._implicit_margins import implicit_crossings

    del wref
    w180, wc, _ = implicit_crossings(L, 0.0)
    w180 = w180[w180 > 0.0]
    if w180.size:
        w180 = w180[np.abs(np.asarray(L(1j * w180), dtype=complex)) >= 1e-4]
    return wc, w180


def nyquist_unstable(L: FactorTF, wref: float) -> float:
    """Number of closed-loop poles of 1/(1 + L) in Re s > 0 (Nyquist).

    Z = P - Delta/(2 pi), Delta the change of arg(1 + L) along the
    clockwise D-contour: twice the change over j(0+, inf), minus n pi for
    the indentation around an s^-n integrator. P counts the plant's poles in
    Re s > 0 (the factors have none). NaN if the count is not an integer
    to 0.05 (a closed-loop pole on the axis).
    """
    from ..analysis import stability

    n, _k0 = low_frequency(L)
    P = 0.0
    if L.rest is not None:
        rep = stability(L.rest)
        P = float(rep.n_unstable)
        if not math.isfinite(P):
            return math.nan
    eps = wref * 1e-8
    if n > 0:
        for _ in range(40):
            if abs(complex(L(1j * eps))) > 1e6:
                break
            eps /= 10.0
    top = wref * 1e8
    w = np.geomspace(eps, top, int(200 * math.log10(top / eps)) + 1)
    w = np.union1d(w, _grid(L, wref))
    w = w[w >= eps]
    F = 1.0 + L(1j * w)
    for _ in range(12):
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.abs(np.angle(F[1:] / F[:-1]))
        bad = (d > math.pi / 8) & (w[1:] > w[:-1] * (1 + 1e-12))
        if not np.any(bad):
            break
        mid = np.sqrt(w[:-1][bad] * w[1:][bad])
        w = np.concatenate([w, mid])
        F = np.concatenate([F, 1.0 + L(1j * mid)])
        idx = np.argsort(w)
        w, F = w[idx], F[idx]
    if not np.all(np.isfinite(F)) or np.any(F == 0):
        return math.nan
    ph = np.unwrap(np.angle(F))
    delta = 2.0 * float(ph[-1] - ph[0]) - (n * math.pi if n > 0 else 0.0)
    z = P - delta / (2 * math.pi)
    if abs(z - round(z)) > 0.05:
        return math.nan
    return float(round(z))


def measure_factor_loop(L: FactorTF, wc: float | None = None) -> dict[str, float]:
    """stable, gm, pm, wcg, wcp, flatness, ms, mt of the loop L (see module docstring).

    Ms and Mt: the band maximum over [1e-4, 1e4] wc refined by a bounded
    search, and the limits at 1e14 wc (S) and 1e-14 wc (T). A phase
    crossover at omega = 0 (a loop whose phase starts at -180 deg) is not
    reported in ``gm``.
    """
    wref = wc if wc is not None else 1.0
    wg, wp = crossovers(L, wref)
    out: dict[str, float] = {}
    try:
        z = nyquist_unstable(L, wref)
    except NumericalError:
        z = math.nan
    out["stable"] = bool(z == 0.0)
    pm, wcp = math.inf, math.nan
    if wg.size:
        pms = (np.degrees(loop_phase(L, wg)) + 180.0 + 180.0) % 360.0 - 180.0
        j = int(np.argmin(np.abs(pms)))
        pm, wcp = float(pms[j]), float(wg[j])
    gm, wcg = math.inf, math.nan
    if wp.size:
        gms = 1.0 / np.abs(L(1j * wp))
        with np.errstate(divide="ignore"):
            i = int(np.argmin(np.abs(np.log(gms))))
        gm, wcg = float(gms[i]), float(wp[i])
    out["gm"] = gm
    out["pm"] = pm
    out["wcg"] = wcg
    out["wcp"] = wcp
    wf = wc if wc is not None else wcp
    if wf is not None and math.isfinite(wf):
        fl = L.log_derivative(1j * wf).imag
        if L.rest is not None:
            fl += flatness(L.rest, wf)
        out["flatness"] = float(fl)
    else:
        out["flatness"] = math.nan
    if out["stable"]:
        tau = max_delay(L.rest) if L.rest is not None else 0.0

        def S(w: FloatArray) -> FloatArray:
            return np.asarray(1.0 / (1.0 + L(1j * w)))

        def T(w: FloatArray) -> FloatArray:
            Lw = L(1j * w)
            return np.asarray(Lw / (1.0 + Lw))

        # the band maximum, and the far end (|S| -> 1 slowly for a loop ~ s^-0.5)
        far = np.array([wref * 1e14])
        out["ms"] = max(
            10 ** (band_max_db(S, wref * 1e-4, "above", 8.0, tau)[0] / 20.0),
            float(np.abs(S(far))[0]),
        )
        out["mt"] = max(
            10 ** (band_max_db(T, wref * 1e-4, "above", 8.0, tau)[0] / 20.0),
            float(np.abs(T(np.array([wref * 1e-14])))[0]),
        )
    else:
        out["ms"] = math.inf
        out["mt"] = math.inf
    return out


def plant_low_frequency(g: FOTF) -> tuple[float, float]:
    """(n, k) with G(s) ~ k s^(-n) as s -> 0 (n = type of the plant)."""
    return low_frequency(FactorTF(1.0, (), g))
