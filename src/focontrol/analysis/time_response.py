"""Time responses of FO transfer functions and state space models.

Book §2.2.2 (GL solution of FODEs), §2.3.3.1 (transient response), §3.2
(state-equation solution with the Mittag-Leffler matrix function) and
§13.1.3-13.1.4, §13.2.4 (``fode_sol``, ``step``, ``lsim`` and the analytical
responses). The functions mirror python-control's ``step_response``,
``impulse_response``, ``forced_response`` and ``initial_response`` and
return ``control.TimeResponseData``.

Methods:

``"gl"``
    The whole equation den(D) y = num(D) u is Lubich's order-p convolution
    quadrature (p = 1: Grünwald–Letnikov), solved as one lower-triangular
    Toeplitz system by :func:`focontrol.fode.solve_linear_fode` (which adds
    the starting weights that keep order p for a step input and Caputo
    initial values). Parts of G that the integral form cannot carry at order
    p are split off first and handled exactly: the terms kappa s^{-e} of the
    expansion of G at s = infinity with e <= 0 (direct term, improper part;
    e <= 1 for the impulse response). Models with loop (term) delays:
    the delay-free part of the loop is solved as above and the loop-delay
    correction by the plain quadrature with shifted weights.
``"exact"``
    Mittag-Leffler partial fractions (:mod:`focontrol.analysis.exact_response`,
    Book §13.1.4), for commensurate models; the free response of a FOSS is
    C E_alpha(A t^alpha) x0 (:mod:`focontrol.analysis.ml_matrix`).
``"auto"`` (the default)
    The exact method where it is reliable and cheap, otherwise ``"gl"`` of
    order 3 on the requested grid refined by 2, 4, ... until the Richardson
    estimate of its error is below 2e-4 of the response's scale: default
    responses are accurate to about 1e-3 whatever the grid. Where the
    refinement cannot get there (a loop with poles next to the imaginary
    axis, seen over thousands of periods), the exact method is used if it
    is reliable at up to 2e6 evaluations (a few seconds), otherwise the
    A-stable order 2 when it does better, and an AccuracyWarning gives the
    estimate that remains.

Default grids (:mod:`focontrol.analysis._time_grid`) follow the model's
modes. gl grids are uniform, t_k = k h from 0 (the exact method takes any
increasing times); the first input sample counts (a step
is u_0 = 1, docs/conventions.md) -- FOMCON and FOTF drop it.
An input-output delay that is a multiple of h is an exact shift; otherwise
the shift interpolates linearly and warns (:class:`DelayInterpolationWarning`;
MATLAB's ``step``/``lsim`` shift is off by one sample, docs/errata.md
E13.25).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import control
import numpy as np
import scipy.special as sps

from .._errors import AccuracyWarning, FocontrolWarning, NumericalError
from .._typing import ArrayLike, FloatArray
from .._validation import as_float_array, check_int, check_option, check_real, check_uniform_grid
from ..calculus import fderiv
from ..fode import solve_linear_fode
from ..lti import FOSS, FOTF, FPoly
from ..lti._coerce import is_implicit_model
from ..special.convolution import causal_convolve, toeplitz_lower_solve
from ..special.weights import lubich_weights
from ._time_grid import DEFAULT_N, default_grid

__all__ = [
    "DelayInterpolationWarning",
    "forced_response",
    "impulse_response",
    "initial_response",
    "step_response",
]

_METHODS = ("auto", "exact", "gl")
_MAX_ORDER = 6
#: "auto" uses the exact method up to this lambda-degree of the denominator.
_AUTO_MAX_DEGREE = 24
#: ... and up to this many Mittag-Leffler evaluations (samples x partial fractions).
_AUTO_EXACT_BUDGET = 25_000
#: ... and, when the refined gl step cannot reach its target (a very lightly damped
#: loop over a long horizon), up to this many (about 3 us each, 6 s) before warning.
_AUTO_EXACT_FALLBACK = 2_000_000
_FALLBACK_MAX_DEGREE = 64
#: Default order of the Lubich formula of step and impulse responses: 3 for
#: "auto" (its refinement also steps out of the small instability sliver of
#: the third-order formula next to the imaginary axis), 2 (A-stable, no
#: spurious growth on any grid) for an explicit "gl".
_DEFAULT_ORDER = 3
_DEFAULT_GL_ORDER = 2
#: "auto" refines the gl step until the estimated error is below this fraction
#: of the response's scale (a 5x margin on the 1e-3 accuracy it promises).
_AUTO_RTOL = 2e-4
#: Largest number of samples of the refined gl grid.
_MAX_REFINED_N = 2**17
#: Largest lattice of exponents expanded when splitting off the head of G.
_MAX_LATTICE = 4000


class DelayInterpolationWarning(FocontrolWarning):
    """A delay that is not a multiple of the step was interpolated linearly."""


# ----------------------------------------------------------------- models
@dataclass(frozen=True)
class _Plant:
    """The model as transfer functions G[i][j] plus the FOSS it came from."""

    tfs: list[list[FOTF]]
    foss: FOSS | None
    name: str

    @property
    def noutputs(self) -> int:
        return len(self.tfs)

    @property
    def ninputs(self) -> int:
        return len(self.tfs[0])

    @property
    def issiso(self) -> bool:
        return self.noutputs == 1 and self.ninputs == 1


def _plant(sys: Any) -> _Plant:
    if isinstance(sys, str):
        from ..lti._coerce import as_model

        sys = as_model(sys, "sys")
    if isinstance(sys, FOTF):
        if not sys.is_causal():
            raise ValueError(f"sys must be causal (no exp(+T s) factor), got {sys!r}")
        return _Plant([[sys]], None, repr(sys))
    if isinstance(sys, FOSS):
        g = sys.to_fotf()
        tfs = [[g]] if isinstance(g, FOTF) else [list(r) for r in g]
        return _Plant(tfs, sys, "FOSS")
    from ..lti.fotf_matrix import FOTFMatrix

    if isinstance(sys, FOTFMatrix):
        for row in sys.tfs:
            for g in row:
                if not g.is_causal():
                    raise ValueError(f"sys must be causal (no exp(+T s) factor), got {g!r}")
        return _Plant(sys.tfs, None, sys.name)
    if isinstance(sys, (int, float)) and not isinstance(sys, bool):
        return _Plant([[FOTF(float(sys))]], None, repr(float(sys)))
    if isinstance(sys, (control.TransferFunction, control.StateSpace)):
        return _Plant([[FOTF.from_control(sys)]], None, str(getattr(sys, "name", "sys")))
    raise TypeError(
        "sys must be an FOTF, a FOSS, a SISO python-control LTI system or a number, "
        f"got {type(sys).__name__}"
    )


# ------------------------------------------------------------------- grid
def _grid(plant: _Plant, timepts: Any, stacklevel: int) -> tuple[FloatArray, float, bool]:
    """(t, h, uniform): the default grid, one from a final time, or the user's points.

    Uniform grids start at 0 (h is their step); other increasing points are
    returned with h = nan and ``uniform`` False (only the exact method takes
    them).
    """
    if timepts is None:
        t = default_grid(plant.tfs, None, stacklevel + 1)
        return t, float(t[1] - t[0]), True
    if np.ndim(timepts) == 0:
        tf = check_real("timepts", timepts, gt=0.0)
        t = default_grid(plant.tfs, tf, stacklevel + 1)
        return t, float(t[1] - t[0]), True
    try:
        t, h = check_uniform_grid("timepts", timepts)
        return t, h, True
    except ValueError as exc:
        t = as_float_array("timepts", timepts)
        if t.size < 1 or np.any(t < 0) or np.any(np.diff(t) <= 0):
            raise ValueError(
                "timepts must be increasing times >= 0 (uniform from 0 for method='gl'), "
                f"got {t.size} points from {float(t[0]) if t.size else math.nan:g}"
            ) from exc
        return t, math.nan, False


# ------------------------------------------------------- split off the head
def _head(num: FPoly, den: FPoly, ecut: float) -> tuple[list[tuple[float, float]], FPoly, FPoly]:
    """G = sum kappa s^-e (e <= ecut) + rnum/rden for delay-free num/den.

    Returns the pairs (kappa, e) and the remainder, whose relative order
    exceeds ecut, with non-negative orders.
    """
    a, b = den.coeffs, den.orders
    c, gg = num.coeffs, num.orders
    beta = float(b[0])
    rho = beta - gg
    emax = ecut - float(np.min(rho)) if rho.size else -1.0
    heads: list[tuple[float, float]] = []
    rnum = num
    if rho.size and emax >= -1e-12:
        al = a[1:] / a[0]
        dl = beta - b[1:]
        # lattice sum n_i delta_i <= emax, in ascending order
        pts = {0.0: 0.0}
        frontier = [0.0]
        while frontier and pts:
            e = frontier.pop()
            for d in dl:
                en = e + float(d)
                key = round(en, 9)
                if en <= emax + 1e-9 and key not in pts:
                    pts[key] = en
                    frontier.append(en)
            if len(pts) > _MAX_LATTICE:
                warnings.warn(
                    f"the expansion of G at infinity has more than {_MAX_LATTICE} terms (orders "
                    "too close together); its singular part is not split off and the response "
                    "near t = 0 is only first-order accurate",
                    AccuracyWarning,
                    stacklevel=5,
                )
                pts = {}
                break
        fv: dict[float, float] = {}
        for key in sorted(pts):
            if key == 0.0:
                fv[key] = 1.0
                continue
            acc = 0.0
            for ai, d in zip(al, dl, strict=True):
                acc -= ai * fv.get(round(pts[key] - float(d), 9), 0.0)
            fv[key] = acc
        kap: dict[float, list[float]] = {}
        for cj, rj in zip(c / a[0], rho, strict=True):
            for key, e in pts.items():
                big = float(rj) + e
                if big <= ecut + 1e-9:
                    k2 = round(big, 9)
                    kap.setdefault(k2, [big, 0.0])[1] += float(cj) * fv[key]
        scale = float(np.max(np.abs(c))) / abs(float(a[0]))
        for e, kv in sorted(kap.values()):
            if abs(kv) > 1e-14 * scale:
                heads.append((kv, e))
        if heads:
            kpoly = FPoly([h[0] for h in heads], [-h[1] for h in heads])
            rnum = num - den * kpoly
            keep = rnum.orders < beta - ecut - 1e-9
            rnum = FPoly(rnum.coeffs[keep], rnum.orders[keep])
    lo = min(float(np.min(rnum.orders, initial=math.inf)), float(np.min(den.orders)))
    if rnum.is_zero():
        return heads, rnum, den
    return heads, rnum.shift(order=-lo), den.shift(order=-lo)


def _head_values(
    heads: list[tuple[float, float]], tt: FloatArray, m: int
) -> tuple[FloatArray, bool]:
    """sum kappa (t)^(e+m-1)/Gamma(e+m) at shifted times tt (0 before 0)."""
    y = np.zeros(tt.shape)
    dropped = False
    pos = tt > 1e-14
    at0 = np.abs(tt) <= 1e-14
    sing = 0.0
    sing_e = math.inf
    for kv, e in heads:
        x = e + m - 1.0  # power of t
        if x + 1.0 <= 1e-9 and abs(x + 1.0 - round(x + 1.0)) <= 1e-9:
            dropped = True
            continue
        y[pos] += kv * np.exp(x * np.log(tt[pos])) * float(sps.rgamma(x + 1.0))
        if abs(x) <= 1e-12:
            y[at0] += kv
        elif x < 0:
            cc = kv * float(sps.rgamma(x + 1.0))
            if x < sing_e - 1e-12:
                sing_e, sing = x, cc
            elif abs(x - sing_e) <= 1e-12:
                sing += cc
    if sing != 0.0:
        y[at0] = math.copysign(math.inf, sing)
    return y, dropped


def _shift(x: FloatArray, tau: float, h: float, what: str) -> FloatArray:
    """x(t - tau) on the grid (zero before t = 0); linear between samples."""
    if tau <= 0.0:
        return x
    mf = tau / h
    mi = round(mf)
    n = x.shape[-1]
    out = np.zeros_like(x)
    if abs(mf - mi) <= 1e-9 * max(1.0, mf):
        if mi < n:
            out[..., mi:] = x[..., : n - mi]
        return out
    warnings.warn(
        f"the delay {tau:g} is not a multiple of the step {h:g}: {what} is shifted by linear "
        "interpolation (second-order accurate); choose h = delay / k for an exact shift",
        DelayInterpolationWarning,
        stacklevel=4,
    )
    k0 = math.floor(mf)
    th = mf - k0
    if k0 < n:
        out[..., k0:] += (1.0 - th) * x[..., : n - k0]
    if k0 + 1 < n:
        out[..., k0 + 1 :] += th * x[..., : n - k0 - 1]
    return out


def _shifted_weights(w: FloatArray, d: float, h: float, n: int) -> FloatArray:
    if d <= 0.0:
        return w
    return _shift(w, d, h, "a loop-delay term")


def _gl_loop_delay(g: FOTF, u: FloatArray, h: float, p: int) -> FloatArray:
    """Order-p quadrature of den(D) y = num(D) u with term delays (io delay excluded).

    den = P + sum Q_i exp(-tau_i s) with P the delay-free terms. When num has
    no term delays, y = y_P + w: y_P solves P(D) y_P = num(D) u with the
    starting weights of the delay-free path (order p), and the correction w,
    which vanishes before min tau_i and starts smoother, solves the full
    quadrature with the right-hand side -sum Q_i(D) y_P(t - tau_i) (plain
    quadrature with shifted weights; first order at fixed t). Otherwise the
    whole equation is the plain quadrature.
    """
    n = u.shape[0]
    den, num = g.den, g.num
    zd = den.delays <= 1e-12
    if not np.any(zd):  # pragma: no cover - den normalized to min delay 0
        raise ValueError("the denominator must have a term without delay")
    beta = float(np.max(den.orders[zd]))
    col = np.zeros(n)
    col_q = np.zeros(n)
    for ci, bi, di in den.terms():
        w = ci * h ** (beta - bi) * _shifted_weights(lubich_weights(bi - beta, n, p), di, h, n)
        col += w
        if di > 1e-12:
            col_q += w
    if col[0] == 0.0:
        raise ValueError(
            "the highest-order term of the denominator is cancelled at lag 0; "
            "this neutral/advanced delay model is not supported"
        )
    proper = float(np.max(num.orders)) < beta
    if proper and n > 1 and not np.any(num.delays > 1e-12):
        pden = FPoly(den.coeffs[zd], den.orders[zd])
        tt = np.asarray(np.arange(n) * h, dtype=np.float64)
        y_p = _gl_input(FOTF(num, None, pden), tt, h, u, p)
        out = y_p.copy()
        out[1:] += toeplitz_lower_solve(col[: n - 1], -causal_convolve(col_q, y_p, n)[1:])
        return out
    ker = np.zeros(n)
    for ci, gi, di in num.terms():
        ker += ci * h ** (beta - gi) * _shifted_weights(lubich_weights(gi - beta, n, p), di, h, n)
    rhs = causal_convolve(ker, u, n)
    if proper and n > 1:
        # y(0) = 0 exactly (Book eq. (2.35)); row 0 would give y_0 = O(h^beta)
        out = np.zeros(n)
        out[1:] = toeplitz_lower_solve(col[: n - 1], rhs[1:])
        return out
    full: FloatArray = toeplitz_lower_solve(col, rhs)
    return full


def _solve(rnum: FPoly, rden: FPoly, u: FloatArray, t: FloatArray, p: int) -> FloatArray:
    if rnum.is_zero():
        return np.zeros(t.shape)
    res = solve_linear_fode(
        rden.coeffs, rden.orders, u, t, num=rnum.coeffs, num_orders=rnum.orders, order=p
    )
    if not res.success:
        raise NumericalError(f"the GL solution failed: {res.message}")
    return np.asarray(res.y[0], dtype=float)


def _gl_input(g: FOTF, t: FloatArray, h: float, u: FloatArray, p: int) -> FloatArray:
    """Forced response of one FOTF to samples u (gl method).

    The delay-free part is solved from t = 0 and its response shifted by the
    input-output delay (the same for an LTI model, and y(delay) = 0 holds
    exactly for a proper model instead of an O(h^beta) first sample).
    """
    if g.has_loop_delay():
        return _shift(_gl_loop_delay(g, u, h, p), g.delay, h, "the response")
    heads, rn, rd = _head(g.num, g.den, 0.0)
    y = _solve(rn, rd, u, t, p)
    for kv, e in heads:
        if abs(e) <= 1e-12:
            y = y + kv * u
        else:
            y = y + kv * np.asarray(fderiv(u, h, -e, order=p), dtype=float)
    return _shift(y, g.delay, h, "the response")


def _gl_standard(g: FOTF, t: FloatArray, h: float, m: int, p: int) -> tuple[FloatArray, bool]:
    """Step (m = 1) or impulse (m = 0) response of one FOTF (gl method)."""
    n = t.shape[0]
    if g.has_loop_delay():
        if m == 1:
            return _gl_input(g, t, h, np.ones(n), p), False
        # impulse: difference of the step response (first order)
        ys = _gl_input(g, t, h, np.ones(n), p)
        return np.diff(ys, prepend=0.0) / h, False
    heads, rn, rd = _head(g.num, g.den, 1.0 - m)
    if m == 0 and not rn.is_zero():
        rn = rn.shift(order=1.0)  # impulse of rem = step response of s * rem
    y = _solve(rn, rd, np.ones(n), t, p)
    y = _shift(y, g.delay, h, "the response")
    yh, dropped = _head_values(heads, t - g.delay, m)
    return y + yh, dropped


# --------------------------------------------------------------- methods
def _exact_available() -> bool:
    try:
        from ..special import mittag_leffler as _ml  # noqa: F401
    except ImportError:  # pragma: no cover - depends on the special package state
        return False
    return True


def _exact_terms(g: FOTF, max_degree: int = _AUTO_MAX_DEGREE) -> int | None:
    """Number of partial fractions of g if the exact method is reliable for it, else None.

    Reliable: commensurate of lambda-degree <= max_degree without loop delays,
    with partial fractions that reproduce g to 1e-10.
    """
    if g.has_loop_delay():
        return None
    form = g.commensurate_order(max_degree=max_degree)
    if not form.success:
        return None
    from .exact_response import ml_partial_fractions

    try:
        pf = ml_partial_fractions(g)
    except (NumericalError, ValueError):
        return None
    return int(pf.residues.size) + 1 if pf.rel_error <= 1e-10 else None


def _choose(plant: _Plant, method: str, kind: str, n: int, uniform: bool) -> str:
    method = check_option("method", method, _METHODS)
    if method == "gl":
        if not uniform:
            raise ValueError(
                "timepts must be a uniform grid from 0 for method='gl' (use method='exact' "
                "for other times); use method='gl' on a uniform grid from 0"
            )
        return "gl"
    if method == "exact" or not uniform:
        for row in plant.tfs:
            for g in row:
                form = g.commensurate_order()
                if g.has_loop_delay() or not form.success:
                    why = "" if uniform else "timepts not on a uniform grid from 0: "
                    raise ValueError(
                        f"{why}method='exact' needs a commensurate model without loop delays "
                        f"({form.message}); use method='gl' on a uniform grid from 0"
                    )
        if not _exact_available():  # pragma: no cover
            raise ValueError("method='exact' needs focontrol.special.mittag_leffler")
        return "exact"
    if kind == "forced":
        return "gl"
    terms = [_exact_terms(g) for row in plant.tfs for g in row]
    if any(k is None for k in terms) or not _exact_available():
        return "gl"
    cost = n * sum(k for k in terms if k is not None)
    return "exact" if cost <= _AUTO_EXACT_BUDGET else "gl"


def _exact_standard(g: FOTF, t: FloatArray, m: int) -> FloatArray:
    from .exact_response import ml_partial_fractions, ml_response

    kind = "step" if m == 1 else "impulse"
    return ml_response(ml_partial_fractions(g), t, kind=kind)


def _effective_order(g: FOTF, h: float, m: int, p: int) -> int:
    """Order assumed for _gl_standard on g: p; at most 2 with loop or interpolated delays."""
    if g.has_loop_delay():
        return min(p, 2)
    mf = g.delay / h
    if g.delay > 0 and abs(mf - round(mf)) > 1e-9 * max(1.0, mf):
        return min(p, 2)
    return p


def _gl_refined(
    g: FOTF, t: FloatArray, h: float, m: int, p: int
) -> tuple[FloatArray, bool, float, bool]:
    """Step (m = 1) or impulse (m = 0) response on t, computed on t's grid refined by 2^j.

    The step is halved until the Richardson estimate |y_h - y_(h/2)| / (2^r - 1)
    of the finer solution is at most _AUTO_RTOL times the response's scale, or
    the refined grid would exceed _MAX_REFINED_N samples. r is the order the
    method has for g (:func:`_effective_order`), lowered to the order observed
    between successive differences when convergence is slower (more exponents
    near t = 0 than starting weights, for example). Returns (y on t, Dirac
    dropped, relative error estimate, converged).
    """
    n = t.shape[0]
    with warnings.catch_warnings():
        # the refinement controls the interpolation error of a delay shift
        warnings.simplefilter("ignore", DelayInterpolationWarning)
        prev, dropped = _gl_standard(g, t, h, m, p)
        k = 1
        est = math.inf
        last = math.nan
        while (n - 1) * 2 * k + 1 <= _MAX_REFINED_N:
            k *= 2
            hk = h / k
            tk = np.arange((n - 1) * k + 1) * hk
            yk, dropped = _gl_standard(g, tk, hk, m, p)
            cur = yk[::k]
            ok = np.isfinite(cur[1:]) & np.isfinite(prev[1:])
            if not np.any(ok):
                prev, last = cur, math.nan
                continue
            scale = float(np.max(np.abs(cur[1:][ok])))
            diff = float(np.max(np.abs(cur[1:][ok] - prev[1:][ok])))
            r = float(_effective_order(g, hk, m, p))
            if math.isfinite(last) and diff > 0.0:
                r = min(r, max(math.log2(last / diff), 0.25))
            est = diff / (2.0**r - 1.0) / max(scale, 1e-300)
            prev, last = cur, diff
            if est <= _AUTO_RTOL or scale == 0.0:
                return cur, dropped, est, True
    return prev, dropped, est, False


def _forced_exact_affordable(plant: _Plant, n: int) -> bool:
    """Whether "auto" solves a forced response exactly (FOH): every entry reliable and the
    step and ramp responses within _AUTO_EXACT_FALLBACK evaluations."""
    if not _exact_available() or plant.foss is not None:
        return False
    total = 0
    for row in plant.tfs:
        for g in row:
            k = _exact_terms(g, _FALLBACK_MAX_DEGREE)
            if k is None:
                return False
            total += 2 * k * n
    return total <= _AUTO_EXACT_FALLBACK


def _implicit_forced(
    sys: Any, timepts: Any, inputs: Any, initial_state: Any, method: str, order: int | None
) -> control.TimeResponseData:
    """Forced response of an implicit model by the convolution quadrature (refined)."""
    from ..ident._cq import cq_forced_response
    from .frequency import _model_name

    if method != "auto":
        raise ValueError(
            f"method must be 'auto' for an implicit model (convolution quadrature), got {method!r}"
        )
    if order is not None:
        raise ValueError(f"order must be None for an implicit model, got {order!r}")
    if initial_state is not None and np.any(np.asarray(initial_state, dtype=float) != 0):
        raise ValueError("initial_state must be 0 for an implicit model (it has no state)")
    t, _h = check_uniform_grid("timepts", timepts)
    u = as_float_array("inputs", inputs)
    if u.shape != t.shape:
        raise ValueError(f"inputs must have shape ({t.size},) for a SISO model, got {u.shape}")
    y, est = cq_forced_response(sys, t, u, rtol=1e-6, max_n=2**17 + 1)
    if not est <= _AUTO_RTOL:
        warnings.warn(
            f"the forced response of {_model_name(sys, sys)} reached {2**17 + 1} samples of the "
            f"convolution quadrature with an estimated error of {est:.2g} of its scale "
            f"(target {_AUTO_RTOL:g})",
            AccuracyWarning,
            stacklevel=3,
        )
    name = _model_name(sys, sys)
    plant = _Plant([[FOTF(1.0)]], None, name)
    resp = _response_data(
        t, y.reshape(1, -1), u.reshape(1, -1), plant, "forced", "cq", 2
    )
    resp.method = "cq"
    resp.order = None
    return resp


def _auto_fallback(
    g: FOTF, t: FloatArray, h: float, m: int, p: int, y: FloatArray, est: float
) -> tuple[FloatArray, float, str]:
    """Second try of "auto" where the refined gl step missed its target.

    The exact Mittag-Leffler solution when it is reliable and costs at most
    _AUTO_EXACT_FALLBACK evaluations (returned with error estimate 0);
    otherwise, after an order-3 failure, the A-stable order 2 (order 3 can
    grow spuriously for poles hugging the imaginary axis), whichever estimate
    is smaller. Returns (y, relative error estimate, route: "exact", "gl2" or "gl").
    """
    k = _exact_terms(g, _FALLBACK_MAX_DEGREE) if _exact_available() else None
    if k is not None and k * t.shape[0] <= _AUTO_EXACT_FALLBACK:
        return _exact_standard(g, t, m), 0.0, "exact"
    if p > _DEFAULT_GL_ORDER:
        y2, _d, est2, ok2 = _gl_refined(g, t, h, m, _DEFAULT_GL_ORDER)
        if ok2 or est2 < est:
            return y2, 0.0 if ok2 else est2, "gl2"
    return y, est, "gl"


def _exact_input(g: FOTF, t: FloatArray, h: float, u: FloatArray) -> FloatArray:
    """Exact response to the piecewise-linear interpolant of u (FOH)."""
    from .exact_response import ml_partial_fractions, ml_response

    pf = ml_partial_fractions(g)
    ystep = ml_response(pf, t, kind="step")
    yramp = ml_response(pf, t, kind="ramp")
    n = u.shape[0]
    sig = np.zeros(n)
    if n > 1:
        sig[0] = (u[1] - u[0]) / h
        sig[1:-1] = (u[2:] - 2.0 * u[1:-1] + u[:-2]) / h
    y = u[0] * ystep + causal_convolve(sig, yramp, n)
    return np.asarray(y, dtype=float)


def _labels(prefix: str, k: int) -> list[str]:
    return [f"{prefix}[{i}]" for i in range(k)]


def _response_data(
    t: FloatArray,
    y: FloatArray,
    u: FloatArray | None,
    plant: _Plant,
    kind: str,
    method: str,
    p: int,
    trace_types: list[str] | None = None,
) -> control.TimeResponseData:
    label = method if method in ("exact", "talbot", "cq") else f"gl, order={p}"
    titles = {
        "step": "Step response",
        "impulse": "Impulse response",
        "forced": "Forced response",
        "initial": "Initial response",
    }
    finite = bool(np.all(np.isfinite(y[..., 1:])))
    multi = kind in ("step", "impulse")
    inputs = _labels("u", plant.ninputs)
    resp = control.TimeResponseData(
        t,
        y,
        inputs=u,
        issiso=plant.issiso,
        output_labels=_labels("y", plant.noutputs),
        input_labels=inputs if u is not None else None,
        title=f"{titles[kind]} of {plant.name} (method={label})",
        sysname=plant.name,
        trace_labels=[f"From {name}" for name in inputs] if multi else None,
        trace_types=trace_types,
        plot_inputs=kind in ("forced",),
        success=finite,
        message="ok" if finite else "the response is not finite",
        multi_trace=multi,
    )
    resp.method = method
    resp.order = p if method == "gl" else None
    if kind == "step":  # the exact steady state, for step_info
        resp.dcgain = np.array([[g.dcgain() for g in row] for row in plant.tfs])
    return resp


def _implicit_times(timepts: Any) -> FloatArray:
    """Times of an implicit model's response: the given points, or 1001 up to a final time."""
    if timepts is None:
        raise ValueError(
            "timepts is required for an implicit model (ImplicitTF, FactorTF): its time "
            "scales are not known; pass a final time or increasing times >= 0"
        )
    if np.ndim(timepts) == 0:
        tf = check_real("timepts", timepts, gt=0.0)
        return np.linspace(0.0, tf, DEFAULT_N)
    t = as_float_array("timepts", timepts)
    if t.size < 1 or np.any(t < 0) or np.any(np.diff(t) <= 0):
        raise ValueError(f"timepts must be increasing times >= 0, got {t.size} points")
    return t


def _implicit_standard(
    sys: Any, timepts: Any, method: str, order: int | None, m: int
) -> control.TimeResponseData:
    """Step (m = 1) or impulse (m = 0) response of an implicit model by Talbot inversion."""
    from ..ident import ImplicitTF
    from .frequency import _model_name

    if method != "auto":
        raise ValueError(
            f"method must be 'auto' for an implicit model (Talbot inversion), got {method!r}"
        )
    if order is not None:
        raise ValueError(f"order must be None for an implicit model, got {order!r}")
    t = _implicit_times(timepts)
    name = _model_name(sys, sys)
    g = sys if isinstance(sys, ImplicitTF) else ImplicitTF(lambda s: sys(s), name)
    kind = "step" if m == 1 else "impulse"
    r = g.step_response(t) if m == 1 else g.impulse_response(t)
    y = np.asarray(r.outputs, dtype=float).reshape(1, 1, -1)
    u = np.full((1, 1, t.size), 1.0 if m == 1 else 0.0)
    plant = _Plant([[FOTF(1.0)]], None, name)
    resp = _response_data(t, y, u, plant, kind, "talbot", 0, [kind])
    resp.method = "talbot"
    resp.order = None
    if m == 1:
        with np.errstate(all="ignore"):
            dc = complex(sys(np.asarray(0j)))
        resp.dcgain = np.array([[dc.real if np.isfinite(dc) else math.inf]])
    return resp


def _standard(
    sys: Any, timepts: Any, method: str, order: int | None, m: int
) -> control.TimeResponseData:
    from ..lti._coerce import is_implicit_model

    if is_implicit_model(sys):
        return _implicit_standard(sys, timepts, method, order, m)
    plant = _plant(sys)
    if order is None:
        p = _DEFAULT_GL_ORDER if method == "gl" else _DEFAULT_ORDER
    else:
        p = check_int("order", order, ge=1, le=_MAX_ORDER)
    t, h, uniform = _grid(plant, timepts, 4)
    kind = "step" if m == 1 else "impulse"
    meth = _choose(plant, method, kind, t.shape[0], uniform)
    n = t.shape[0]
    ny, nu = plant.noutputs, plant.ninputs
    y = np.zeros((ny, nu, n))
    dropped = False
    worst = 0.0
    routes: list[str] = []
    with warnings.catch_warnings():
        if timepts is None or np.ndim(timepts) == 0:
            # our own grid: only a delay shorter than h is off the grid, and its
            # interpolation error is below the grid's resolution
            warnings.simplefilter("ignore", DelayInterpolationWarning)
        for i in range(ny):
            for j in range(nu):
                g = plant.tfs[i][j]
                if meth == "exact":
                    y[i, j] = _exact_standard(g, t, m)  # warns itself about a delta
                elif method == "auto":
                    y[i, j], d, est, ok = _gl_refined(g, t, h, m, p)
                    dropped |= d
                    if not ok:
                        yk, est, how = _auto_fallback(g, t, h, m, p, y[i, j], est)
                        y[i, j] = yk
                        routes.append(how)
                        if est > 0.0:
                            worst = max(worst, est)
                    else:
                        routes.append("gl")
                else:
                    y[i, j], d = _gl_standard(g, t, h, m, p)
                    dropped |= d
    if worst > 0.0:
        warnings.warn(
            f"the {kind} response reached {_MAX_REFINED_N} samples with an estimated error of "
            f"{worst:.2g} of its scale (target {_AUTO_RTOL:g}); pass a shorter final time, "
            "or method='exact' for a commensurate model",
            AccuracyWarning,
            stacklevel=3,
        )
    if dropped:
        warnings.warn(
            f"the {kind} response contains a Dirac delta (direct feedthrough) or a derivative "
            "of one at t = delay, which does not appear in the sampled output "
            "(as in control.impulse_response)",
            FocontrolWarning,
            stacklevel=3,
        )
    if routes and all(r == "exact" for r in routes):
        meth = "exact"  # the fallback solved every entry exactly
    elif routes and all(r == "gl2" for r in routes):
        p = _DEFAULT_GL_ORDER
    u = np.zeros((nu, nu, n))
    for j in range(nu):
        u[j, j] = 1.0 if m == 1 else 0.0
    return _response_data(t, y, u, plant, kind, meth, p, [kind] * nu)


# ----------------------------------------------------------------- public
def step_response(
    sys: Any,
    timepts: ArrayLike | float | None = None,
    *,
    method: str = "auto",
    order: int | None = None,
) -> control.TimeResponseData:
    """Step response of an FO transfer function or state space.

    Parameters
    ----------
    sys : FOTF, FOSS, control.TransferFunction, float, ImplicitTF or FactorTF
        Causal model; a FOSS may be MIMO (one trace per input). A FOSS's own
        ``x0`` is not used (zero initial state, as python-control's default).
        An implicit model (:class:`focontrol.ident.ImplicitTF`,
        :class:`focontrol.design.FactorTF`) is inverted numerically: see
        Notes.
    timepts : array_like or float, optional
        Uniform grid t_k = k h from 0; any increasing times >= 0 (the exact
        method only); the final time (then the step is chosen); or None:
        the final time from the slowest mode (7/|Re s| for a principal-sheet
        pole, 10/|lambda|^(1/q) for a lambda-root without one, plus the
        delay), h from the fastest time scale and 25 samples per period of
        a lightly damped mode, at most 20001 samples. Poles come from the
        lambda-polynomial up to degree 200, otherwise (loop delays,
        non-commensurate orders) the scales are read off |G(j w)|.
    method : {"auto", "gl", "exact"}, default "auto"
        ``"gl"``: Lubich/GL quadrature of order ``order`` on the grid.
        ``"exact"``: Mittag-Leffler partial fractions (commensurate models
        without loop delays). ``"auto"``: exact for commensurate models of
        lambda-degree <= 24 without loop delays when that costs at most
        25,000 Mittag-Leffler evaluations; otherwise gl on the grid refined
        by 2, 4, ... until the Richardson estimate of the error is below
        2e-4 of the response's scale (values reported on the given grid).
        The choice is in the response's ``method`` attribute and its title.
    order : int, optional
        Order p of the Lubich formula, 1 <= p <= 6 (gl only); default 3
        with "auto" (refined), 2 with an explicit "gl" (A-stable: orders
        >= 3 can grow spuriously on a grid too coarse for a mode with
        damping ratio below about 0.07).

    Returns
    -------
    control.TimeResponseData
        ``t, y = step_response(G)`` unpacks as in python-control; outputs
        of shape (N,) for SISO, (p, m, N) for MIMO; labels ``u[j]``,
        ``y[i]``, system name the model string, so ``r.plot()`` works.
        Extra attributes ``method`` ("gl" or "exact"), ``order`` and
        ``dcgain`` (the exact steady state, for :func:`step_info`).

    Raises
    ------
    TypeError
        If ``sys`` has the wrong type or ``order`` is not an integer.
    ValueError
        If ``timepts`` is not increasing and >= 0, or not a uniform grid
        from 0 for the gl method, ``order`` is outside 1..6, ``method`` is
        unknown, or ``method="exact"`` is asked for a non-commensurate model;
        for an implicit model, if ``timepts`` is None, ``method`` is not
        "auto" or ``order`` is given.
    NumericalError
        If the Toeplitz solve or the partial fractions fail.

    Warns
    -----
    DelayInterpolationWarning
        If the delay is not a multiple of h on a grid you gave (gl).
    AccuracyWarning
        If the Talbot inversion of an implicit model with 20 and 26 nodes
        differs by more than 1e-6 of the response's scale, or "auto"
        reached 131,072 internal samples before its error target, or the
        default grid (at its cap) has fewer than 25 samples per period of
        a lightly damped mode.

    Notes
    -----
    Default accuracy: within 1e-3 of the response's scale of the exact
    solution on the book's and the tests' models (stable, near-marginal,
    unstable, delayed), tested; typically 0.01-0.3 s. gl: error O(h^p) at
    fixed t > 0 for delay-free models (starting weights of
    :func:`focontrol.fode.solve_linear_fode`; observed orders 1, 2, 3 in the
    tests against the Mittag-Leffler solution and, for integer orders,
    python-control). Order 1 damps lightly damped modes (0.17 error on a
    loop with poles -0.006 +- 1.46j over 30 s at 1001 samples; order 3:
    2e-4). The direct term and the improper part of G (exponents e <= 0 of
    its expansion at infinity) are exact. A delay that is not a multiple of
    h limits the order to 2. Loop delays: the delay-free part keeps order p
    and the loop correction is first order or better. O(N log N) time
    (N = 10^6 samples in about 2-3 s). exact: accuracy of the
    Mittag-Leffler function times the cancellation of the partial
    fractions; O(N n).

    Implicit models (ImplicitTF, FactorTF, which is wrapped as the
    ImplicitTF of its exact evaluation): numerical Laplace inversion of
    G(s)/s on the fixed Talbot contour with 20 nodes
    (:meth:`focontrol.ident.ImplicitTF.step_response`), ``method`` must be
    "auto" (reported as "talbot") and ``order`` None; ``timepts`` is
    required (a final time gives 1001 uniform samples; any increasing
    times >= 0 are accepted). Accuracy about 1e-12 relative when the
    singularities of G lie on or near the negative real axis (1.2e-13
    absolute for (1 + s)^-0.5 against erf(sqrt(t)), tested); lightly
    damped poles outside the contour give wrong values, which the check
    with 26 nodes reports by an AccuracyWarning. O(20 N) evaluations of G.

    References
    ----------
    Book §2.2.2, eqs. (2.33)-(2.38); §2.3.3.1, eqs. (2.70)-(2.73);
    §13.1.3, eq. (13.20) (``fode_sol``) and §13.2.4 (``step``); errata
    docs/errata.md E13.7, E13.25 and docs/errata.md E1.20.

    Examples
    --------
    >>> import focontrol as foc
    >>> t, y = foc.step_response(foc.fotf("1/(s^0.5 + 1)"), [0.0, 0.5, 1.0])
    >>> round(float(y[-1]), 6)  # 1 - E_0.5(-1)
    0.572416
    """
    return _standard(sys, timepts, method, order, 1)


def impulse_response(
    sys: Any,
    timepts: ArrayLike | float | None = None,
    *,
    method: str = "auto",
    order: int | None = None,
) -> control.TimeResponseData:
    """Impulse response of an FO transfer function or state space.

    Parameters
    ----------
    sys : FOTF, FOSS, control.TransferFunction, float, ImplicitTF or FactorTF
        Causal model (MIMO FOSS: one trace per input); implicit models as
        for :func:`step_response`.
    timepts : array_like or float, optional
        As for :func:`step_response`.
    method : {"auto", "gl", "exact"}, default "auto"
        As for :func:`step_response` (same accuracy target for "auto").
    order : int, optional
        As for :func:`step_response`.

    Returns
    -------
    control.TimeResponseData
        The response g(t) = L^{-1}[G](t). At t = delay the limit from the
        right: 0 for relative order rho > 1, the leading coefficient for
        rho = 1, +-inf for rho < 1 (e.g. t^(alpha-1) E_{alpha,alpha}(-t^alpha)
        for 1/(s^alpha + 1)).

    Raises
    ------
    TypeError
        If ``sys`` has the wrong type or ``order`` is not an integer.
    ValueError
        As for :func:`step_response`.
    NumericalError
        If the Toeplitz solve or the partial fractions fail.

    Warns
    -----
    FocontrolWarning
        If the response has a Dirac delta (direct term) at t = delay; it is
        left out of the samples, as ``control.impulse_response`` does.
    DelayInterpolationWarning
        If the delay is not a multiple of h on a grid you gave (gl).
    AccuracyWarning
        As for :func:`step_response`.

    Notes
    -----
    gl treats the delta exactly instead of sampling it as u_0 = 1/h: the
    terms kappa s^-e of G with e <= 1 (the singular or jumping part of g near
    0) are inverted in closed form, kappa t^(e-1)/Gamma(e), and the
    remainder R (relative order > 1) is the step response of s R, which
    :func:`focontrol.fode.solve_linear_fode` computes at order p. So the
    error is O(h^p) at fixed t > 0, integer-order models included (checked
    against ``control.impulse_response``). Loop-delay models use the
    difference quotient of the step response (first order). Cost as
    :func:`step_response`. Implicit models: Talbot inversion of G(s) with
    the accuracy stated in :func:`step_response`; the sample at t = 0 is
    the initial-value limit lim s G(s): 0 for relative order > 1, finite
    for relative order 1 and +-inf below (singular there).

    References
    ----------
    Book §2.2.1, eq. (2.27) with docs/errata.md E1.21 (the impulse
    response is t^(alpha-1) E_{alpha,alpha}(-t^alpha)); Book §13.1.4, eqs.
    (13.22), (13.25), (13.31), (13.35); docs/errata.md E13.9.

    Examples
    --------
    >>> import focontrol as foc
    >>> t, y = foc.impulse_response(foc.fotf("1/(s + 1)"), [0.0, 1.0], method="exact")
    >>> round(float(y[1]), 6)  # exp(-1)
    0.367879
    """
    return _standard(sys, timepts, method, order, 0)


def forced_response(
    sys: Any,
    timepts: ArrayLike,
    inputs: ArrayLike,
    initial_state: ArrayLike | float | None = 0,
    *,
    method: str = "auto",
    order: int | None = None,
) -> control.TimeResponseData:
    """Response of an FO model to sampled inputs.

    Parameters
    ----------
    sys : FOTF, FOSS, control.TransferFunction or float
        Causal model; a FOSS may be MIMO.
    timepts : array_like, shape (N,)
        Uniform grid t_k = k h from 0.
    inputs : array_like, shape (N,) or (m, N)
        Input samples u(t_k); u_0 counts (docs/conventions.md).
    initial_state : array_like or float or None, default 0
        Caputo initial state of a FOSS, shape (n,); 0 means zero; None
        means the FOSS's own ``x0``. For an FOTF only 0/None is allowed.
    method : {"auto", "gl", "exact"}, default "auto"
        ``"gl"``: Lubich quadrature of the equation with the samples as a
        smooth input. ``"exact"``: the exact response to the
        piecewise-linear interpolant of the samples (what python-control's
        ``forced_response`` computes for integer orders), via step and ramp
        Mittag-Leffler responses; free response by the matrix
        Mittag-Leffler function. ``"auto"``: "exact" where it is reliable
        (a commensurate model without loop delays, lambda-degree <= 64) at
        up to 2e6 Mittag-Leffler evaluations, else "gl".
    order : int, optional
        Order p of the Lubich formula, 1 <= p <= 6 (gl only); default 2
        (A-stable: no spurious growth for poles next to the imaginary
        axis). The default was 1, whose O(h) error was 0.17 on the book's
        lightly damped 1/(0.8s^2.2 + 0.5s^0.9 + 1) driven by sin t at
        h = 0.02 (order 2: 2.6e-3, exact: 1e-4).

    Returns
    -------
    control.TimeResponseData
        Outputs (N,) for SISO, (p, N) otherwise; ``inputs`` as given.

    Raises
    ------
    TypeError
        If an argument has the wrong type.
    ValueError
        If ``timepts`` is not a uniform increasing grid from 0, ``inputs``
        has the wrong shape or length, ``initial_state`` the wrong shape
        (or is non-zero for an FOTF), ``order`` is outside 1..6 or
        ``method`` is unknown.
    NumericalError
        If the Toeplitz solve or the partial fractions fail.

    Warns
    -----
    DelayInterpolationWarning
        If a delay is not a multiple of h: the input is interpolated.

    Notes
    -----
    gl: O(h^p) for inputs in C^p[0, T] (jumps at t = 0 allowed); an input
    with a kink or jump inside (0, T) limits the order to 1-2, as for any
    method. Improper and biproper parts of G act on the input through
    :func:`focontrol.calculus.fderiv` (same order). exact: O(h^2) against
    the true input for smooth inputs (interpolation error), exact for the
    piecewise-linear one. O(N log N) either way (one FFT convolution).

    References
    ----------
    Book §13.1.3, eqs. (13.15)-(13.20) (``fode_sol``, with the first input
    sample kept) and §13.2.4 (``lsim``); Book §3.2, eq. (3.39);
    docs/errata.md E13.7, E13.25.

    Examples
    --------
    >>> import numpy as np, focontrol as foc
    >>> t = np.linspace(0.0, 1.0, 101)
    >>> r = foc.forced_response(foc.fotf("1/(s + 1)"), t, np.ones_like(t), order=2)
    >>> round(float(r.outputs[-1]), 4)  # 1 - exp(-1)
    0.6321
    """
    if is_implicit_model(sys):
        return _implicit_forced(sys, timepts, inputs, initial_state, method, order)
    plant = _plant(sys)
    p = (
        _DEFAULT_GL_ORDER
        if order is None
        else check_int("order", order, ge=1, le=_MAX_ORDER)
    )
    t, h = check_uniform_grid("timepts", timepts)
    n = t.shape[0]
    uu = as_float_array("inputs", inputs, ndim=None)
    nu = plant.ninputs
    if uu.ndim == 1 and nu == 1:
        uu = uu.reshape(1, -1)
    if uu.ndim != 2 or uu.shape[0] != nu:
        raise ValueError(
            f"inputs must have shape ({n},) or ({nu}, {n}) for a model with {nu} input(s), "
            f"got {uu.shape}"
        )
    if uu.shape[1] != n:
        raise ValueError(
            f"inputs must have the same length as timepts ({n}), got {uu.shape[1]}"
        )
    x0 = _initial_state(plant, initial_state)
    meth = _choose(plant, method, "forced", n, True)
    if method == "auto" and order is None and _forced_exact_affordable(plant, n):
        meth = "exact"
    y = np.zeros((plant.noutputs, n))
    for i in range(plant.noutputs):
        for j in range(nu):
            g = plant.tfs[i][j]
            if meth == "exact":
                y[i] += _exact_input(g, t, h, uu[j])
            else:
                y[i] += _gl_input(g, t, h, uu[j], p)
    if x0 is not None:
        assert plant.foss is not None
        y += _free(plant.foss, x0, t, h, meth, p)
    return _response_data(t, y, uu, plant, "forced", meth, p)


def initial_response(
    foss: FOSS,
    timepts: ArrayLike | float | None = None,
    initial_state: ArrayLike | None = None,
    *,
    method: str = "auto",
    order: int = 1,
) -> control.TimeResponseData:
    """Free response C E_alpha(A t^alpha) x0 of a FOSS (Caputo x0).

    Parameters
    ----------
    foss : FOSS
        Commensurate state space D^alpha x = A x + B u, y = C x + D u.
    timepts : array_like or float, optional
        As for :func:`step_response`.
    initial_state : array_like, shape (n,), optional
        Caputo initial state x(0); default the model's ``x0``.
    method : {"auto", "gl", "exact"}, default "auto"
        ``"exact"``: the matrix Mittag-Leffler function
        (:func:`focontrol.analysis.mittag_leffler_matrix`; eigendecomposition,
        or blocked Schur-Parlett for defective A). ``"gl"``: Lubich
        quadrature of the Caputo problem (works on x - x0, Book eq. (2.13)).
        ``"auto"``: exact.
    order : int, default 1
        Order p of the Lubich formula (gl only).

    Returns
    -------
    control.TimeResponseData
        Outputs y(t) = C x(t), shape (N,) for one output, (p, N) otherwise.

    Raises
    ------
    TypeError
        If ``foss`` is not a FOSS or ``order`` not an integer.
    ValueError
        If ``initial_state`` has the wrong shape, ``timepts`` is not a
        uniform grid from 0, ``order`` is outside 1..6 or ``method`` unknown.
    NumericalError
        If the matrix function or the Toeplitz solve fails.

    Notes
    -----
    Laplace: X = (s^alpha I - A)^{-1} s^(alpha-1) x0 (Book eq. (3.4)); the gl
    method computes C X as the step response of the FOTF s^alpha C
    (s^alpha I - A)^{-1} x0, i.e. the GL/Lubich solution of the Caputo
    problem, O(h^p), O(N log N). The two methods agree to 2e-4 at t = 10 for
    Book Ch. 3 Example 2 with h = 5e-4, p = 1 (recomputed), and to
    O(h^p) in general (tested).

    References
    ----------
    Book §3.2, eqs. (3.39)-(3.47), (3.51)-(3.52); Book Ch. 3 Example 2;
    docs/errata.md E1.28.

    Examples
    --------
    >>> import focontrol as foc
    >>> sys = foc.FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5)
    >>> t, y = foc.initial_response(sys, [0.0, 1.0], [1.0])
    >>> round(float(y[1]), 5)  # E_0.5(-1)
    0.42758
    """
    if not isinstance(foss, FOSS):
        raise TypeError(f"foss must be a FOSS, got {type(foss).__name__}")
    plant = _Plant([[FOTF(0.0)] for _ in range(foss.noutputs)], foss, "FOSS")
    p = check_int("order", order, ge=1, le=_MAX_ORDER)
    method = check_option("method", method, _METHODS)
    t, h, uniform = _grid(_plant(foss), timepts, 3)
    if method == "gl" and not uniform:
        raise ValueError("method='gl' needs timepts on a uniform grid from 0; use method='exact'")
    x0 = _initial_state(plant, foss.x0 if initial_state is None else initial_state)
    if x0 is None:
        x0 = np.zeros(foss.nstates)
    if method == "exact" and not _exact_available():  # pragma: no cover
        raise ValueError("method='exact' needs focontrol.special.mittag_leffler")
    meth = "exact" if method == "exact" or (method == "auto" and _exact_available()) else "gl"
    y = _free(foss, x0, t, h, meth, p)
    return _response_data(t, y, None, plant, "initial", meth, p)


def _initial_state(plant: _Plant, x0: Any) -> FloatArray | None:
    if plant.foss is None:
        if x0 is None or (np.ndim(x0) == 0 and np.asarray(x0) == 0):
            return None
        raise ValueError(
            "initial_state must be 0 for a transfer function (it has no state); "
            f"got {x0!r}; use a FOSS for Caputo initial states"
        )
    n = plant.foss.nstates
    if x0 is None:
        x0 = plant.foss.x0
    if np.ndim(x0) == 0:
        v = float(check_real("initial_state", x0))
        if v != 0.0:
            raise ValueError(f"initial_state must be 0 or have shape ({n},), got {x0!r}")
        return None
    arr = as_float_array("initial_state", np.asarray(x0, dtype=float).reshape(-1))
    if np.shape(x0) not in ((n,), (n, 1)):
        raise ValueError(f"initial_state must have shape ({n},), got {np.shape(x0)}")
    return arr if np.any(arr) else None


def _free(foss: FOSS, x0: FloatArray, t: FloatArray, h: float, meth: str, p: int) -> FloatArray:
    """C x_free(t) for Caputo x0, shape (p, N)."""
    ny = foss.noutputs
    n = t.shape[0]
    if meth == "exact":
        from .ml_matrix import mittag_leffler_matrix

        x = mittag_leffler_matrix(foss.A, foss.alpha, t=t, vector=x0)  # (N, n)
        y = np.real(np.asarray(foss.C) @ x.T)
        return np.asarray(y, dtype=float)
    h0 = FOSS(foss.A, x0.reshape(-1, 1), foss.C, np.zeros((ny, 1)), foss.alpha).to_fotf()
    rows = [h0] if isinstance(h0, FOTF) else [r[0] for r in h0]
    s_alpha = FOTF([1.0], [foss.alpha], [1.0], [0.0])
    y = np.zeros((ny, n))
    for i, gi in enumerate(rows):
        if gi.num.is_zero():
            continue
        y[i], _ = _gl_standard(gi * s_alpha, t, h, 1, p)
    return y
