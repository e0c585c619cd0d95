"""PD^mu tuning for motion systems K/(s(tau s + 1)) (Book Chapter 6).

Three specifications fix the three parameters of C(s) = K_p (1 + K_d s^mu)
(6.1): the gain crossover omega_c, the phase margin phi_m, and a flat phase
d arg L / d omega = 0 at omega_c (iso-damping, robustness to gain changes).
The book intersects the curves (6.11) and (6.14) graphically; here the two
phase conditions are reduced to one scalar equation in mu and solved by a
bracketed root finder:

with x = K_d omega_c^mu and a = mu pi/2, the controller phase at omega_c is
arg(1 + x e^{ja}) = theta := -pi + phi_m - arg G(j omega_c), so
x = sin(theta)/sin(a - theta) (6.11); its slope in ln omega is
mu x sin(a)/(1 + 2 x cos(a) + x^2), which must cancel the plant's
sigma := -d arg G / d ln omega (6.12)-(6.14). K_p then follows from the
magnitude condition (6.15). The plant quantities come from the exact
response (``FOTF.__call__`` and the exact derivative).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize as sopt

from .._validation import check_real
from ..lti.fotf import FOTF
from ._specs import flatness, measure_loop
from .controllers import fopd
from .result import TuningResult

__all__ = ["tune_fopd_motion"]


def _flat_pdmu(
    g: FOTF, wc: float, pm_deg: float, mu_max: float = 1.0
) -> tuple[float, float, float, str]:
    """(Kp, Kd, mu, message) of the series PD^mu; nan gains when infeasible."""
    G = complex(g(1j * wc))
    theta = -math.pi + math.radians(pm_deg) - math.atan2(G.imag, G.real)
    theta = math.remainder(theta, 2 * math.pi)  # (-pi, pi]
    sigma = -flatness(g, wc)
    nan = math.nan
    if theta <= 0.0:
        msg = (
            f"the plant already has {math.degrees(-theta):.4g} deg more phase than a "
            f"{pm_deg:g} deg margin needs at omega_c = {wc:g}; a PD^mu only adds lead"
        )
        return nan, nan, nan, msg
    if theta >= mu_max * math.pi / 2:
        msg = (
            f"a {pm_deg:g} deg margin at omega_c = {wc:g} needs {math.degrees(theta):.4g} deg "
            f"of lead; a PD^mu with mu <= {mu_max:g} gives less than {90 * mu_max:g} deg"
        )
        return nan, nan, nan, msg
    mu_lo = 2.0 * theta / math.pi

    def F(mu: float) -> float:
        a = mu * math.pi / 2
        x = math.sin(theta) / math.sin(a - theta)
        return mu * x * math.sin(a) / (1.0 + 2.0 * x * math.cos(a) + x * x) - sigma

    mus = np.linspace(mu_lo, mu_max, 2001)[1:]
    vals = np.array([F(m) for m in mus])
    idx = np.flatnonzero(np.sign(vals[1:]) != np.sign(vals[:-1]))
    roots = [float(sopt.brentq(F, mus[i], mus[i + 1], xtol=1e-15, rtol=1e-15)) for i in idx]
    if vals[-1] == 0.0:
        roots.append(float(mus[-1]))
    if not roots:
        best = float(np.max(vals)) + sigma
        msg = (
            f"no mu in ({mu_lo:.4g}, {mu_max:g}] makes the phase flat at omega_c = {wc:g} "
            f"with a {pm_deg:g} deg margin: the plant's phase slope {-sigma:.4g} rad per "
            f"unit ln(omega) needs a controller slope the PD^mu cannot reach (at most "
            f"{best:.4g}); lower the phase margin or the crossover"
        )
        return nan, nan, nan, msg
    mu = roots[0]
    a = mu * math.pi / 2
    x = math.sin(theta) / math.sin(a - theta)
    kd = x / wc**mu
    kp = 1.0 / (abs(G) * abs(1.0 + x * complex(math.cos(a), math.sin(a))))
    msg = f"mu = {mu:.10g} from the flat-phase equation (bracketed root)"
    if len(roots) > 1:
        msg += f"; {len(roots)} roots, the smallest mu kept ({[round(r, 6) for r in roots]})"
    return kp, kd, mu, msg


def tune_fopd_motion(K: float, tau: float, wc: float, pm: float) -> TuningResult:
    """PD^mu for K/(s(tau s+1)): crossover, phase margin, flat phase.

    Parameters
    ----------
    K : float
        Plant gain, K > 0 (the book normalizes K = 1).
    tau : float
        Plant time constant in seconds, tau > 0.
    wc : float
        Gain-crossover frequency in rad/s, wc > 0.
    pm : float
        Phase margin in degrees, 0 < pm < 180.

    Returns
    -------
    TuningResult
        ``controller = fopd(Kp, Kd, mu, form="series")``, i.e.
        Kp (1 + Kd s^mu) (6.1); ``params`` keys ``Kp``, ``Kd``, ``mu``,
        ``form``; ``achieved`` re-measured on L = C G: ``stable``, ``gm``,
        ``pm``, ``wcg``, ``wcp``, ``flatness`` (d arg L / d ln omega at
        ``wc``, rad), ``ms``, ``mt``. ``success`` when the three
        specifications hold to 1e-7 and the loop is stable; otherwise the
        message says which specification cannot be met (no PD^mu with
        0 < mu <= 1 satisfies the flat-phase condition, or the phase margin
        needs lag or more than 90 mu degrees of lead).

    Raises
    ------
    ValueError
        If an argument is out of range.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    The book's graphical intersection of (6.11) and (6.14) is replaced by a
    2000-point scan of the flat-phase residual in mu over
    (2 theta/pi, 1] and Brent's method (to 1e-15); the "+" root of (6.14) is
    the one found in both book cases (§6.3-§6.4). The integer PD
    (mu = 1) cannot meet both phase conditions in general (§6.2.1). Cost
    O(2000) scalar evaluations plus the re-measurement.
    For tau = 0.05, wc = 60, pm = 70: mu = 0.8593, Kd = 0.05340, Kp = 84.56
    (book: 0.86, 0.053, 84.89 from rounded values).

    References
    ----------
    Book §6.2-6.4, eqs. (6.1)-(6.15), Fig. 6.1; docs/errata.md E4.25,
    E4.26.

    Examples
    --------
    >>> r = tune_fopd_motion(1.0, 0.05, 60.0, 70.0)
    >>> round(r.params["mu"], 4), round(r.params["Kd"], 5), round(r.params["Kp"], 2)
    (0.8593, 0.0534, 84.56)
    """
    k = check_real("K", K, gt=0.0)
    t = check_real("tau", tau, gt=0.0)
    w = check_real("wc", wc, gt=0.0)
    p = check_real("pm", pm, gt=0.0, lt=180.0)
    g = FOTF([k], None, [t, 1.0, 0.0], None)
    kp, kd, mu, msg = _flat_pdmu(g, w, p)
    if not math.isfinite(mu):
        return TuningResult(
            fopd(0.0, 0.0, 1.0, form="series"),
            {"Kp": math.nan, "Kd": math.nan, "mu": math.nan, "form": "series"},
            {},
            False,
            msg,
        )
    C = fopd(kp, kd, mu, form="series")
    ach = measure_loop(C * g, wc=w)
    ok = (
        bool(ach["stable"])
        and abs(ach["wcp"] - w) <= 1e-7 * w
        and abs(ach["pm"] - p) <= 1e-7 * max(1.0, p)
        and abs(ach["flatness"]) <= 1e-7
    )
    if not ok:
        msg += "; but the re-measured specifications do not hold (see achieved)"
    return TuningResult(C, {"Kp": kp, "Kd": kd, "mu": mu, "form": "series"}, ach, ok, msg)
