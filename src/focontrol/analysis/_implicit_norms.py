"""H-infinity and H2 norms of the irrational models (FactorTF, ImplicitTF closed loops).

The norms are defined for stable systems, so the verdict of
:func:`focontrol.stability` comes first (Nyquist for a closed loop built by
``feedback``, the FOTF part and the branch points for a FactorTF); a model
whose stability is not decided is refused rather than given a number.
|G(j w)| is then sampled on the band of :mod:`._implicit_margins` (100
points per decade, refined where the phase turns fast), every local maximum
refined by a bracketed solve of d|G|^2/dw = 0 (exact derivative for a
FactorTF, a central difference otherwise), and compared with the limits at
w = 0 and at the top of the band (Book §13.2.5.1, eqs. (13.48)-(13.49)).
The H2 integral runs over the band by adaptive Gauss-Kronrod in ln w, with
the tails of the power laws |G| ~ c w^-r measured at the band's ends: inf
when r <= 1/2 (|G|^2 not integrable).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._typing import FloatArray
from ._implicit_margins import _band, _eval, _extrema, _grid, dc_value

__all__: list[str] = []


def _checked_stable(sys: Any, what: str) -> bool:
    """True if stable, False if not (the norm is inf); ValueError if not decided."""
    from .stability import stability

    rep = stability(sys)
    if rep.method == "not-decided":
        raise ValueError(f"the {what} norm is defined for stable systems; {rep.message}")
    return bool(rep.stable)


def _power_at_top(sys: Any, hi: float) -> tuple[float, float]:
    """(r, |G(j hi)|) with |G(j w)| ~ |G(j hi)| (w/hi)^-r measured over a decade past hi."""
    a, b = (abs(complex(v)) for v in _eval(sys, np.array([hi, 10.0 * hi])))
    if a == 0.0 or b == 0.0 or not (math.isfinite(a) and math.isfinite(b)):
        return math.inf, 0.0
    return -math.log10(b / a), a


def implicit_hinfnorm(sys: Any) -> tuple[float, float]:
    """(sup |G(j w)|, frequency of the sup) of an irrational model (see the module docstring)."""
    if not _checked_stable(sys, "H-infinity"):
        return math.inf, math.nan
    lo, hi, _tau = _band(sys)
    w, H = _grid(sys, lo, hi, 0.0)
    wp = np.concatenate([_extrema(sys, w, H, 0.0, True), w[[0, -1]]])
    vp = np.abs(_eval(sys, wp))
    g0 = abs(dc_value(sys))
    r, top = _power_at_top(sys, hi)
    if r < -0.05:  # growing at high frequency: improper
        return math.inf, math.inf
    if r < 0.05:  # biproper: the limit at infinity, read far above the band
        top = abs(complex(_eval(sys, np.array([hi * 1e6]))[0]))
    extra_w = ([0.0] if math.isfinite(g0) else []) + ([math.inf] if r < 0.05 else [])
    extra_v = ([g0] if math.isfinite(g0) else []) + ([top] if r < 0.05 else [])
    cand_w = np.concatenate([wp, extra_w])
    cand_v = np.concatenate([vp, extra_v])
    ok = np.isfinite(cand_v)
    i = int(np.argmax(np.where(ok, cand_v, -1.0)))
    return float(cand_v[i]), float(cand_w[i])


def implicit_h2norm(sys: Any, rtol: float) -> float:
    """||G||_2 of an irrational model (see the module docstring)."""
    from .norms import _gk_integrate

    if not _checked_stable(sys, "H2"):
        return math.inf
    lo, hi, _tau = _band(sys)
    r, top = _power_at_top(sys, hi)
    if not r > 0.5:
        return math.inf
    g0 = abs(complex(_eval(sys, np.array([lo]))[0]))

    def f_mid(x: FloatArray) -> FloatArray:
        e = np.exp(x)
        return np.asarray(np.abs(_eval(sys, e)) ** 2 * e, dtype=float)

    xl, xh = math.log(lo), math.log(hi)
    edges = np.linspace(xl, xh, max(int((xh - xl) / math.log(10) * 4) + 2, 3))
    mid = _gk_integrate(f_mid, edges, rtol)
    # below lo: |G| ~ its value at lo (flat or decreasing towards 0 for a stable model
    # with a finite DC gain); above hi: the power law c w^-r
    low = g0 * g0 * lo
    tail = top * top * hi / (2.0 * r - 1.0)
    return math.sqrt((mid + low + tail) / math.pi)
