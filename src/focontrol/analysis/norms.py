"""H2 and H-infinity norms of FO systems (Book §13.2.5.1, eqs. (13.48)-(13.49)).

``h2norm`` returns the norm ||G||_2 = sqrt((1/pi) int_0^inf |G(j w)|^2 dw)
(the book's eq. (13.48) and its example value 7.3808 are the *square* of
the norm, docs/errata.md E13.24). The integral is split at the resonance
peaks and mapped to finite intervals with variable changes that make both
ends regular: w = w_lo u^2 near 0, w = e^x in the middle, and
w = w_hi t^(-1/(2r-1)) for the tail |G|^2 ~ C w^(-2r), whose integrand then
tends to a constant at t = 0. Each piece is integrated with a vectorized
adaptive Gauss-Kronrod (7/15) rule.

``hinfnorm`` is a global search (MATLAB's ``norm(G, inf)`` runs
``fminsearch`` from omega = 0 and can stop at a local maximum): a dense
log grid, clustered at the frequencies of lightly damped poles, then every
local maximum is refined by bracketing the zero of d|G|^2/d omega.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._errors import NumericalError
from .._typing import FloatArray
from .._validation import check_real
from ..lti._causality import noncausal_reason
from ..lti._coerce import is_implicit_model
from ..lti.fotf import FOTF
from ..lti.fpoly import ORDER_TOL
from .frequency import _analysis_grid, _analysis_range, _bracket_solve, _siso_fotf
from .margins import _derivative_fn
from .stability import StabilityReport, _fotf_report

__all__ = ["h2norm", "hinfnorm"]

# Gauss-Kronrod 7/15 nodes and weights on [-1, 1]
_XK = np.array(
    [
        -0.991455371120812639206854697526329,
        -0.949107912342758524526189684047851,
        -0.864864423359769072789712788640926,
        -0.741531185599394439863864773280788,
        -0.586087235467691130294144845693013,
        -0.405845151377397166906606412076961,
        -0.207784955007898467600689403773245,
        0.0,
        0.207784955007898467600689403773245,
        0.405845151377397166906606412076961,
        0.586087235467691130294144845693013,
        0.741531185599394439863864773280788,
        0.864864423359769072789712788640926,
        0.949107912342758524526189684047851,
        0.991455371120812639206854697526329,
    ]
)
_WK = np.array(
    [
        0.022935322010529224963732008058970,
        0.063092092629978553290700663189204,
        0.104790010322250183839876322541518,
        0.140653259715525918745189590510238,
        0.169004726639267902826583426598550,
        0.190350578064785409913256402421014,
        0.204432940075298892414161999234649,
        0.209482141084727828012999174891714,
        0.204432940075298892414161999234649,
        0.190350578064785409913256402421014,
        0.169004726639267902826583426598550,
        0.140653259715525918745189590510238,
        0.104790010322250183839876322541518,
        0.063092092629978553290700663189204,
        0.022935322010529224963732008058970,
    ]
)
_WG = np.zeros(15)
_WG[1::2] = [
    0.129484966168869693270611432679082,
    0.279705391489276667901467771423780,
    0.381830050505118944950369775488975,
    0.417959183673469387755102040816327,
    0.381830050505118944950369775488975,
    0.279705391489276667901467771423780,
    0.129484966168869693270611432679082,
]


def _gk_integrate(f: Any, edges: FloatArray, rtol: float, max_iter: int = 80) -> float:
    """Adaptive Gauss-Kronrod 7/15 of a vectorized f over panels ``edges``."""
    a, b = edges[:-1].astype(float), edges[1:].astype(float)
    done_val = 0.0
    done_err = 0.0
    for _ in range(max_iter):
        c, h = 0.5 * (a + b), 0.5 * (b - a)
        x = c[:, None] + h[:, None] * _XK[None, :]
        y = f(x.ravel()).reshape(x.shape)
        if not np.all(np.isfinite(y)):
            raise NumericalError("h2norm: the integrand is not finite on the frequency axis")
        k = h * (y @ _WK)
        g = h * (y @ _WG)
        err = np.abs(k - g)
        total = done_val + float(np.sum(k))
        target = rtol * abs(total)
        if done_err + float(np.sum(err)) <= target:
            return total
        # accept panels whose share of the error budget is met; split the rest
        ok = err <= target / max(4 * a.size, 1)
        done_val += float(np.sum(k[ok]))
        done_err += float(np.sum(err[ok]))
        a, b = a[~ok], b[~ok]
        if a.size == 0:
            return done_val
        m = 0.5 * (a + b)
        a, b = np.concatenate([a, m]), np.concatenate([m, b])
        if a.size > 200_000:
            break
    raise NumericalError("h2norm: the adaptive quadrature did not converge")


def _peaks(g: FOTF, lo: float, hi: float, hints: list[float]) -> tuple[FloatArray, FloatArray]:
    """Refined local maxima (omega, |G|) of |G(j omega)| on [lo, hi]."""
    if g.delay > 0 and not g.has_loop_delay():
        # |G| does not depend on an input-output delay: no delay-resolving grid
        g = FOTF._make(g.num, g.den, 0.0, simplify=False)
    w = _analysis_grid(g, lo, hi, ppd=200, extra=hints)
    H = np.asarray(g(1j * w), dtype=complex)
    m = np.abs(H)
    ok = np.isfinite(m)
    w, H, m = w[ok], H[ok], m[ok]
    dG = _derivative_fn(g)

    def slope(x: FloatArray) -> FloatArray:
        h = np.asarray(g(1j * x), dtype=complex)
        return np.asarray(np.real(np.conj(h) * 1j * dG(1j * x)), dtype=float)

    sl = slope(w)
    idx = np.flatnonzero((sl[:-1] > 0) & (sl[1:] < 0))
    peaks = _bracket_solve(slope, w[idx], w[idx + 1]) if idx.size else np.zeros(0)
    # grid maxima not bracketed by a slope sign change (flat tops) are kept too
    im = np.flatnonzero((m[1:-1] >= m[:-2]) & (m[1:-1] >= m[2:])) + 1
    wp = np.concatenate([peaks, w[im]])
    vp = np.abs(np.asarray(g(1j * wp), dtype=complex)) if wp.size else np.zeros(0)
    return wp, vp


def _causal_siso(sys: Any) -> FOTF:
    """SISO FOTF of ``sys``; ValueError for a non-causal model (norm not defined)."""
    g = _siso_fotf(sys)
    reason = noncausal_reason(g)
    if reason is not None:
        raise ValueError(f"system norms are not defined: {reason}")
    return g


def _lead_coeff(p: Any) -> float:
    """Coefficient of the highest-order delay-free term of an FPoly."""
    sel = (np.abs(p.orders - p.degree) <= ORDER_TOL) & (p.delays == 0.0)
    return float(np.sum(p.coeffs[sel])) if np.any(sel) else float(p.coeffs[0])


def _pole_hints(rep: StabilityReport) -> list[float]:
    p = rep.poles
    if p.size == 0:
        return []
    out = np.concatenate([np.abs(p.imag), np.abs(p)])
    return [float(x) for x in out if x > 0 and math.isfinite(x)]


def hinfnorm(sys: Any) -> tuple[float, float]:
    """H-infinity norm sup |G(j omega)| by a global search.

    Parameters
    ----------
    sys : FOTF, SISO FOSS, SISO control LTI, FOTFMatrix, FactorTF or ImplicitTF
        System (delays allowed); a transfer matrix gives
        sup_omega sigma_max (:meth:`FOTFMatrix.hinfnorm`). An irrational
        model (a FactorTF, or a closed loop built by ``feedback`` with one)
        is searched on a refined grid over the band of its break
        frequencies once :func:`focontrol.stability` has decided it (a
        model whose stability is not decided raises ValueError).

    Returns
    -------
    value : float
        ||G||_inf = sup_{omega >= 0} |G(j omega)|; ``inf`` if G is not
        stable (a pole in Re s >= 0) or improper.
    omega_peak : float
        Frequency of the supremum (rad/s): 0.0 when it is the DC gain,
        ``inf`` when it is the high-frequency limit of a biproper G (or G is
        improper); for a marginal system the frequency of the boundary pole
        (0.0 for an integrator); ``nan`` for a pole in Re s > 0.

    Raises
    ------
    TypeError
        If ``sys`` is not a supported type.
    ValueError
        If ``sys`` is MIMO, discrete-time or non-causal (a net factor
        exp(+T s): the norm, a sup over Re s > 0, is not defined).
    focontrol.NumericalError
        If stability cannot be decided (see :func:`focontrol.stability`).

    Notes
    -----
    Global: |G| is sampled on a dense log grid (200 points per decade over
    the range where G departs from its asymptotes, plus clusters at the
    frequencies of the poles when they are known), and every local maximum
    is refined by a bracketed solve of d|G|^2/d omega = 0 to ~1e-15; the
    limits omega -> 0 and omega -> inf are compared analytically. A peak
    narrower than the grid spacing can only be missed if its pole is not
    known (non-commensurate or delayed denominator). Cost O(n_terms N).

    References
    ----------
    Book §13.2.5.1, eq. (13.49); docs/errata.md E13.24
    (the book's search is local, from omega = 0).

    Examples
    --------
    >>> import focontrol as foc
    >>> val, w = foc.hinfnorm(foc.fotf("1/(s^1.5+1)"))
    >>> round(val, 10), round(w, 4)
    (1.4142135624, 0.7937)
    """
    from ..lti.fotf_matrix import FOTFMatrix

    if isinstance(sys, FOTFMatrix):
        return sys.hinfnorm()
    if is_implicit_model(sys):
        from ._implicit_norms import implicit_hinfnorm

        return implicit_hinfnorm(sys)
    g = _causal_siso(sys)
    if g.is_zero():
        return 0.0, 0.0
    r = g.relative_order()
    if r < -ORDER_TOL:
        return math.inf, math.inf
    rep = _fotf_report(g, "auto", 1e-8)
    if not rep.stable:
        if rep.marginal:
            b = rep.poles[np.abs(rep.poles.real) <= 1e-8 * np.maximum(1.0, np.abs(rep.poles))]
            w0 = float(np.min(np.abs(b.imag))) if b.size else 0.0
            return math.inf, w0
        return math.inf, math.nan
    lo, hi = _analysis_range(g)
    wp, vp = _peaks(g, lo, hi, _pole_hints(rep))
    cands_v = [abs(g.dcgain())]
    cands_w = [0.0]
    if abs(r) <= ORDER_TOL:  # biproper: the limit at infinity
        cands_v.append(abs(_lead_coeff(g.num) / _lead_coeff(g.den)))
        cands_w.append(math.inf)
    v = np.concatenate([vp, cands_v])
    w = np.concatenate([wp, cands_w])
    i = int(np.argmax(v))
    return float(v[i]), float(w[i])


def h2norm(sys: Any, *, rtol: float = 1e-10) -> float:
    """H2 norm sqrt((1/pi) int_0^inf |G(j omega)|^2 d omega).

    Parameters
    ----------
    sys : FOTF, SISO FOSS, SISO control LTI, FOTFMatrix, FactorTF or ImplicitTF
        System (an input-output delay does not change the norm); a transfer
        matrix gives sqrt(sum_ij ||G_ij||_2^2) (:meth:`FOTFMatrix.h2norm`).
        An irrational model is integrated over the band of its break
        frequencies with power-law tails measured at its ends, once its
        stability is decided (as :func:`hinfnorm`).
    rtol : float, default 1e-10
        Relative tolerance of the quadrature (of the squared norm).

    Returns
    -------
    float
        ||G||_2 (the norm itself, not its square); ``inf`` if G is not
        stable (marginal included) or not strictly proper enough
        (relative order <= 1/2, where |G|^2 is not integrable).

    Raises
    ------
    TypeError
        If ``sys`` is not a supported type.
    ValueError
        If ``sys`` is MIMO, discrete-time or non-causal (a net factor
        exp(+T s)), or ``rtol`` is not in (0, 1e-3].
    focontrol.NumericalError
        If the quadrature fails or stability cannot be decided.

    Notes
    -----
    The integral is split at w_lo, w_hi (outside which |G| follows its
    asymptotes) and at every resonance peak; the tail uses the change of
    variable w = w_hi t**(-1/(2r-1)) (r the relative order), which makes
    the integrand of the tail bounded at t = 0, and the segment [0, w_lo]
    uses w = w_lo u**2. Vectorized adaptive Gauss-Kronrod; typically
    1e-12 relative accuracy in a few thousand evaluations of G.

    References
    ----------
    Book §13.2.5.1, eq. (13.48) and Example 17; docs/errata.md
    E13.24 (7.3808 is ||G||_2**2; ||G||_2 = 2.71676).

    Examples
    --------
    >>> import focontrol as foc
    >>> round(foc.h2norm(foc.fotf("1/(s+1)")), 12)
    0.707106781187
    """
    rtol = check_real("rtol", rtol, gt=0.0, le=1e-3)
    from ..lti.fotf_matrix import FOTFMatrix

    if isinstance(sys, FOTFMatrix):
        return sys.h2norm()
    if is_implicit_model(sys):
        from ._implicit_norms import implicit_h2norm

        return implicit_h2norm(sys, rtol)
    g = _causal_siso(sys)
    if g.is_zero():
        return 0.0
    r = g.relative_order()
    if r <= 0.5 + ORDER_TOL:
        return math.inf
    rep = _fotf_report(g, "auto", 1e-8)
    if not rep.stable:
        return math.inf
    lo, hi = _analysis_range(g, tol=1e-3, span=1e4)
    wp, _ = _peaks(g, lo, hi, _pole_hints(rep))
    # |G|^2 ~ C w^(-2r) at high frequency (delay-free leading terms)
    C = (_lead_coeff(g.num) / _lead_coeff(g.den)) ** 2

    def f(w: FloatArray) -> FloatArray:
        return np.asarray(np.abs(np.asarray(g(1j * w), dtype=complex)) ** 2, dtype=float)

    # [0, lo]: w = lo u^2
    def f_low(u: FloatArray) -> FloatArray:
        return f(lo * u * u) * 2.0 * lo * u

    # [lo, hi]: w = e^x, split at the peaks
    def f_mid(x: FloatArray) -> FloatArray:
        e = np.exp(x)
        return f(e) * e

    p = 1.0 / (2.0 * r - 1.0)

    # [hi, inf): w = hi t^-p ; integrand -> C hi^(1-2r) p as t -> 0
    def f_tail(t: FloatArray) -> FloatArray:
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            w = hi * t ** (-p)
            val = f(w) * p * hi * t ** (-p - 1.0)
        lim = C * hi ** (1.0 - 2.0 * r) * p
        return np.where(np.isfinite(val) & (w < 1e250), val, lim)

    xl, xh = math.log(lo), math.log(hi)
    xe = np.linspace(xl, xh, max(int((xh - xl) / math.log(10) * 4) + 2, 3))
    xp = np.log(wp[(wp > lo) & (wp < hi)]) if wp.size else np.zeros(0)
    edges = np.unique(np.concatenate([xe, xp]))
    parts = [
        _gk_integrate(f_low, np.linspace(0.0, 1.0, 5), rtol),
        _gk_integrate(f_mid, edges, rtol),
        _gk_integrate(f_tail, np.linspace(0.0, 1.0, 5), rtol),
    ]
    return math.sqrt(sum(parts) / math.pi)
