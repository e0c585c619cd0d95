"""BIBO stability of FO systems (Book §2.3.2, §3.1.1, §13.2.3).

Two tests, which agree wherever both apply:

* **Matignon** (Book eq. (2.62), (3.10)): for a commensurate denominator
  a(s) = P(lambda), lambda = s**q, without loop delays, the system is
  stable iff every root lambda_i of P satisfies |arg lambda_i| > q pi/2. The
  roots are mapped to s on the principal sheet branch by branch, so the
  count of right-half-plane poles is exact for every q (q >= 2 included).
  For a FOSS the lambda-roots are the eigenvalues of A.
* **Argument principle** on the exact characteristic function, for
  non-commensurate orders (lambda-degree above ``MAX_LAMBDA_DEGREE``) or
  loop delays (a quasi-polynomial a(s) = sum c_i s**a_i exp(-tau_i s)).
  The zeros in Re s > 0 are counted from the winding of a(j omega) along
  the imaginary axis, closed by a small arc around s = 0 and a large arc in
  the right half-plane whose contributions are computed analytically: near
  0, a(s) ~ c0 s**m (delays expanded), giving -m pi; on the arc |s| = R the
  highest-order delay-free term c s**A dominates the rest by a proven bound
  (|exp(-tau s)| <= 1 for Re s >= 0), giving A pi plus a correction in
  (-pi/2, pi/2). Retarded quasi-polynomials are decided exactly; neutral
  ones whose difference operator is strongly stable (sum of the delayed
  leading coefficients < the delay-free one) too; advanced ones and
  neutral ones with a dominant delayed leading term have infinitely many
  right-half-plane zeros.

Poles on the boundary (an integrator or a pure s**q factor, or a pair on
the imaginary axis) are reported as *marginal*, with an explanation:
FOMCON calls a loop with a PI^lambda controller "always unstable" because
it sees the controller's s**lambda factor; here the open loop is reported
marginal and the closed loop is tested on its own denominator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._errors import NumericalError
from .._typing import ComplexArray, FloatArray
from .._validation import check_int, check_option, check_real
from ..lti._coerce import is_implicit_model
from ..lti.commensurate import MAX_LAMBDA_DEGREE, commensurate_base, principal_sheet_roots
from ..lti.foss import FOSS
from ..lti.fotf import FOTF
from ..lti.fpoly import ORDER_TOL, FPoly
from ..lti.sheet_roots import COMPANION_DEGREE, MAX_SHEET_ROOTS
from .frequency import _coerce_model, _solve_monotone

__all__ = ["StabilityReport", "is_stable", "stability"]

_EPS = float(np.finfo(float).eps)
_METHODS = ("argument-principle", "auto", "matignon", "principal-sheet")
_AP_SPAN = 1000.0  # delay-free order spans above this are counted in ln s


@dataclass(frozen=True)
class StabilityReport:
    """Verdict of :func:`stability`.

    Attributes
    ----------
    stable : bool
        True if BIBO (asymptotically) stable: no pole in Re s >= 0.
    marginal : bool
        True if no pole lies in Re s > 0 but some lie on the boundary
        (s = 0 from a factor s**a, or a pair on the imaginary axis); then
        ``stable`` is False.
    method : str
        ``"matignon"``, ``"principal-sheet"`` or ``"argument-principle"``;
        ``"factor-poles"`` (a FactorTF) or ``"nyquist"`` (an implicit closed
        loop); ``"not-defined"`` for a non-causal model (a net factor
        exp(+T s)), whose stability is not defined, and ``"not-decided"``
        for an implicit model whose poles are unknown: then ``stable`` and
        ``marginal`` are False, ``n_unstable`` is NaN and ``message`` gives
        the reason.
    q : float or None
        Base order of lambda = s**q (Matignon), None otherwise.
    roots : numpy.ndarray of complex
        Roots lambda_i of the lambda-polynomial (eigenvalues of A for a
        FOSS); empty for the argument principle.
    poles : numpy.ndarray of complex
        Poles on the principal Riemann sheet (Matignon); for the argument
        principle only the boundary poles found (s = 0, +-j omega_0).
    n_unstable : int or float
        Number of poles in Re s > 0 with multiplicity (``math.inf`` for
        advanced/neutral quasi-polynomials with infinitely many).
    min_angle_margin : float or None
        min_i |arg lambda_i| - q pi/2 in radians (> 0 iff stable by
        Matignon; MATLAB's ``apol - alpha pi/2``), None for the argument
        principle.
    message : str
        Plain-language explanation of the verdict.
    """

    stable: bool
    marginal: bool
    method: str
    q: float | None
    roots: ComplexArray = field(repr=False)
    poles: ComplexArray = field(repr=False)
    n_unstable: int | float
    min_angle_margin: float | None
    message: str

    def __repr__(self) -> str:
        mam = None if self.min_angle_margin is None else float(f"{self.min_angle_margin:.6g}")
        return (
            f"StabilityReport(stable={self.stable}, marginal={self.marginal}, "
            f"method={self.method!r}, q={self.q!r}, n_roots={self.roots.size}, "
            f"n_poles={self.poles.size}, n_unstable={self.n_unstable}, "
            f"min_angle_margin={mam}, message={self.message!r})"
        )


def _fmt_c(z: complex) -> str:
    if abs(z.imag) <= 1e-12 * max(1.0, abs(z)):
        return f"{z.real:.6g}"
    sign = "+" if z.imag >= 0 else "-"
    return f"{z.real:.6g}{sign}{abs(z.imag):.6g}j"


def _fmt_order(a: float) -> str:
    return f"{a:.10g}"


#: Why a pole at s = 0 makes a system only marginally stable.
_INTEGRATOR_NOTE = (
    "a pole at s = 0 (the denominator has a factor s^a: an integrator of "
    "integer or fractional order), whose step response grows without bound"
)


def _axis_note(omegas: Any, detail: str = "") -> str:
    """Note on the imaginary-axis poles +-j omega (``detail`` after the list)."""
    return (
        "poles on the imaginary axis at s = "
        + ", ".join(f"+-{w:.6g}j" for w in omegas)
        + f"{detail}, a sustained oscillation"
    )


def _marginal_message(notes: list[str], tail: str) -> str:
    """The marginal-stability verdict: the notes joined, then ``tail``."""
    return (
        "marginally stable (not BIBO stable, but no pole in Re s > 0): " + "; ".join(notes) + tail
    )


def _closed_loop_advice(example: str = "") -> str:
    """The closing advice of a marginal verdict (``example``: after "system")."""
    return f"A loop closed around such a system{example} can be stable: test the closed loop itself"


# ------------------------------------------------------------------ Matignon
def _matignon(
    lam: ComplexArray, q: float, n_zero: int, tol: float, what: str, integer: bool
) -> StabilityReport:
    """Verdict from lambda-roots (``n_zero`` extra roots at lambda = 0)."""
    lam = np.asarray(lam, dtype=complex)
    scale = max(1.0, float(np.max(np.abs(lam)))) if lam.size else 1.0
    tiny = np.abs(lam) <= 1e3 * _EPS * scale
    n_zero += int(np.count_nonzero(tiny))
    nz = lam[~tiny]
    roots = np.concatenate([nz, np.zeros(n_zero, dtype=complex)])
    margins = np.abs(np.angle(nz)) - q * math.pi / 2 if nz.size else np.zeros(0)
    poles = principal_sheet_roots(nz, q, integer=integer) if nz.size else np.zeros(0, complex)
    # classify the s-roots by arg s (|arg s| < pi/2: right half-plane)
    phi = np.angle(poles)
    dev = np.abs(phi) - math.pi / 2
    unst = dev < -tol / q
    n_unst = int(np.count_nonzero(unst))
    unstable_s = [complex(z) for z in poles[unst]]
    axis = ~unst & (dev <= tol / q)
    boundary = [
        complex(0.0, math.copysign(abs(z), ph))
        for z, ph in zip(poles[axis], phi[axis], strict=True)
    ]
    if n_zero:
        poles = np.concatenate([poles, np.zeros(1 if not integer else n_zero, dtype=complex)])
    poles = poles[np.lexsort((poles.imag, poles.real))] if poles.size else poles
    all_m = np.concatenate([margins, np.zeros(1)]) if n_zero else margins
    mam = float(np.min(all_m)) if all_m.size else math.inf
    marginal = n_unst == 0 and (n_zero > 0 or bool(boundary))
    stable = n_unst == 0 and not marginal
    basis = (
        f"Matignon's test on {what}: {roots.size} lambda-root(s) of the polynomial in "
        f"lambda = s^{_fmt_order(q)}"
    )
    if stable:
        msg = (
            f"stable: {basis}, all with |arg lambda| > q pi/2 = {q * math.pi / 2:.6g} rad "
            f"(smallest margin {mam:.4g} rad); no pole in Re s >= 0"
        )
        if not lam.size:
            msg = "stable: the denominator has no roots (no poles)"
    elif n_unst:
        ex = ", ".join(_fmt_c(s) for s in sorted(unstable_s, key=lambda z: -z.real)[:4])
        msg = (
            f"unstable: {n_unst} pole(s) in the right half-plane Re s > 0 (s = {ex}); "
            f"{basis}, smallest margin |arg lambda| - q pi/2 = {mam:.4g} rad"
        )
    else:
        parts = [_INTEGRATOR_NOTE] if n_zero else []
        if boundary:
            ws = sorted({round(abs(b.imag), 12) for b in boundary})
            parts.append(_axis_note(ws, " (|arg lambda| = q pi/2)"))
        advice = _closed_loop_advice(" (e.g. with a PI^lambda controller)")
        msg = _marginal_message(parts, f". {basis}. {advice}")
    return StabilityReport(stable, marginal, "matignon", q, roots, poles, n_unst, mam, msg)


# -------------------------------------------------------- argument principle
def _expand_at_zero(p: FPoly, nexp: int = 30) -> tuple[FloatArray, FloatArray]:
    """Exponents (ascending) and coefficients of p(s) as s -> 0, delays expanded."""
    cs: list[FloatArray] = []
    es: list[FloatArray] = []
    for c, a, d in p.terms():
        if d == 0.0:
            cs.append(np.array([c]))
            es.append(np.array([a]))
        else:
            k = np.arange(nexp)
            coef = c * np.cumprod(np.r_[1.0, -d / k[1:]])
            cs.append(np.asarray(coef, dtype=float))
            es.append(a + k.astype(float))
    cc = np.concatenate(cs)
    e = np.concatenate(es)
    order = np.argsort(e, kind="stable")
    cc, e = cc[order], e[order]
    new = np.r_[True, np.diff(e) > ORDER_TOL]
    starts = np.flatnonzero(new)
    csum = np.add.reduceat(cc, starts)
    cabs = np.add.reduceat(np.abs(cc), starts)
    csum = np.where(np.abs(csum) <= 64 * _EPS * cabs, 0.0, csum)
    e = e[starts]
    keep = csum != 0
    return e[keep], csum[keep]


def _principal(z: complex) -> float:
    return float(np.angle(z))


def _axis_phase(D: FPoly, w: FloatArray, levels: int = 40) -> tuple[FloatArray, ComplexArray]:
    """Sample D(j w), inserting points until phase steps are < pi/4."""
    H = np.asarray(D(1j * w), dtype=complex)
    for _ in range(levels):
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.angle(H[1:] / H[:-1])
            dm = np.abs(np.log(np.abs(H[1:]) / np.abs(H[:-1])))
        bad = ((np.abs(d) > math.pi / 4) | (dm > 0.5)) & (w[1:] - w[:-1] > 1e-13 * w[1:])
        if not np.any(bad):
            break
        mid = 0.5 * (w[:-1][bad] + w[1:][bad])
        w = np.concatenate([w, mid])
        H = np.concatenate([H, np.asarray(D(1j * mid), dtype=complex)])
        idx = np.argsort(w)
        w, H = w[idx], H[idx]
    return w, H


def _argument_principle(D: FPoly, what: str) -> StabilityReport:
    """Count the zeros of the quasi-polynomial D in Re s > 0."""
    empty = np.zeros(0, dtype=complex)
    if D.has_delays():
        D = D.shift(delay=-D.min_delay)
    c, a, d = D.coeffs, D.orders, D.delays
    und = d == 0.0
    A = float(np.max(a[und]))
    i_lead = int(np.flatnonzero(und & (np.abs(a - A) <= ORDER_TOL))[0])
    c_lead = float(c[i_lead])
    delayed = ~und
    a_d = float(np.max(a[delayed])) if np.any(delayed) else -math.inf
    kind = "retarded"
    if a_d > A + ORDER_TOL:
        msg = (
            f"unstable: {what} is a quasi-polynomial of advanced type (a delayed term of "
            f"order {_fmt_order(a_d)} exceeds the highest delay-free order {_fmt_order(A)}), "
            "which has infinitely many zeros in Re s > 0"
        )
        return StabilityReport(
            False, False, "argument-principle", None, empty, empty, math.inf, None, msg
        )
    neutral = delayed & (np.abs(a - A) <= ORDER_TOL)
    r_inf = 0.0
    if np.any(neutral):
        kind = "neutral"
        r_inf = float(np.sum(np.abs(c[neutral]))) / abs(c_lead)
        if r_inf >= 1.0:
            if np.count_nonzero(neutral) == 1 and r_inf > 1.0:
                tau = float(d[neutral][0])
                msg = (
                    f"unstable: {what} is a neutral quasi-polynomial whose delayed leading "
                    f"coefficient dominates ({r_inf:.6g} > 1), so it has a chain of "
                    f"infinitely many zeros with Re s -> ln({r_inf:.6g})/{tau:.6g} > 0"
                )
                return StabilityReport(
                    False, False, "argument-principle", None, empty, empty, math.inf, None, msg
                )
            raise NumericalError(
                f"stability: {what} is a neutral quasi-polynomial whose difference operator "
                f"is not strongly stable (sum |delayed leading coefficients| / |delay-free "
                f"leading coefficient| = {r_inf:.6g} >= 1); its zeros approach the imaginary "
                "axis and the argument-principle test cannot decide"
            )

    # ---- large arc: |D - c s^A| <= R(|s|) |c s^A| on Re s >= 0
    other = np.ones(c.size, dtype=bool)
    other[i_lead] = False
    oc = np.abs(c[other]) / abs(c_lead)
    oa = a[other] - A

    def ratio_hi(x: float) -> float:
        with np.errstate(over="ignore"):
            return float(np.sum(oc * np.exp(oa * x)))  # non-increasing in x

    rho = 0.5 * (1.0 + max(r_inf, 0.8))
    if oc.size:
        x_hi = _solve_monotone(ratio_hi, rho, increasing=False)
        W = math.exp(x_hi)
    else:
        W = 1.0

    # ---- small arc: D ~ c0 s^m near 0
    e, ce = _expand_at_zero(D)
    if e.size == 0:  # pragma: no cover - a non-zero FPoly cannot vanish
        raise NumericalError(f"stability: {what} vanishes identically near s = 0")
    m, c0 = float(e[0]), float(ce[0])
    rc, re_ = np.abs(ce[1:]) / abs(c0), e[1:] - m

    def ratio_lo(x: float) -> float:
        with np.errstate(over="ignore"):
            return float(np.sum(rc * np.exp(re_ * x)))  # non-decreasing in x

    eps_ = math.exp(_solve_monotone(ratio_lo, 0.5, increasing=True)) if rc.size else W
    dmax = float(np.max(d)) if d.size else 0.0
    if dmax > 0:
        eps_ = min(eps_, 0.05 / dmax)
    eps_ = min(eps_, W * 1e-3)
    W = max(W, eps_ * 1e3)

    # ---- winding along j[eps, W]
    ndec = math.log10(W / eps_)
    parts = [np.geomspace(eps_, W, int(60 * ndec) + 2)]
    if dmax > 0:
        step = math.pi / (4 * dmax)
        n_lin = int((W - eps_) / step)
        if n_lin > 2_000_000:
            raise NumericalError(
                f"stability: the argument-principle test of {what} would need {n_lin} "
                f"frequency points (delay {dmax:g} up to omega = {W:.3g}); not attempted"
            )
        parts.append(np.linspace(eps_, W, max(n_lin, 2)))
    w = np.unique(np.concatenate(parts))
    w, H = _axis_phase(D, w)

    # zeros on the imaginary axis: tiny |D| relative to the term magnitudes
    mag_terms = np.abs(c)[None, :] * w[:, None] ** a[None, :]
    rel = np.abs(H) / np.sum(mag_terms, axis=1)
    cand = np.flatnonzero((rel[1:-1] <= rel[:-2]) & (rel[1:-1] <= rel[2:]) & (rel[1:-1] < 1e-6)) + 1
    axis_w: list[float] = []
    if cand.size:
        from scipy.optimize import minimize_scalar

        def relabs(x: float) -> float:
            v = complex(D(1j * x))
            return abs(v) / float(np.sum(np.abs(c) * x**a))

        for i in cand:
            res = minimize_scalar(
                relabs,
                bounds=(w[i - 1], w[i + 1]),
                method="bounded",
                options={"xatol": 1e-14 * w[i]},
            )
            if res.fun < 1e-7:
                axis_w.append(float(res.x))
    axis_u = sorted({round(x, 12) for x in axis_w})
    path = 1j * w
    for w0 in axis_u:
        rad = 1e-5 * w0
        keep = np.abs(w - w0) > rad
        th = np.linspace(-math.pi / 2, math.pi / 2, 257)
        arc = 1j * w0 + rad * np.exp(1j * th)
        path = np.concatenate([path[keep & (w < w0)], arc, path[keep & (w > w0)]])
        w = np.concatenate([w[keep & (w < w0)], np.full(arc.size, w0), w[keep & (w > w0)]])
    Hp = np.asarray(D(path), dtype=complex)
    phi = np.unwrap(np.angle(Hp))
    dphi = float(phi[-1] - phi[0])
    chi = _principal(complex(Hp[0]) / (c0 * (path[0]) ** m))
    psi = _principal(complex(Hp[-1]) / (c_lead * (path[-1]) ** A))
    total = A * math.pi + 2 * psi - 2 * dphi - m * math.pi - 2 * chi
    N = total / (2 * math.pi)
    n = round(N)
    if abs(N - n) > 0.05 or n < 0:
        raise NumericalError(
            f"stability: the winding number of {what} is not an integer ({N:.4g}); "
            "the argument-principle test failed"
        )
    n_axis = 2 * len(axis_u)
    has_zero = m > ORDER_TOL
    poles_b = [complex(0.0, x) for x in axis_u] + [complex(0.0, -x) for x in axis_u]
    if has_zero:
        poles_b.append(0j)
    poles = np.asarray(poles_b, dtype=complex)
    marginal = n == 0 and (has_zero or n_axis > 0)
    stable = n == 0 and not marginal
    basis = (
        f"argument principle on {what} ({kind} quasi-polynomial"
        if D.has_delays()
        else f"argument principle on {what} (pseudo-polynomial"
    ) + f", winding of D(j omega) on [{eps_:.3g}, {W:.3g}] rad/s with exact end arcs)"
    if stable:
        msg = f"stable: no zero of the characteristic function in Re s >= 0; {basis}"
    elif n:
        msg = f"unstable: {n} pole(s) in the right half-plane Re s > 0; {basis}"
    else:
        notes: list[str] = []
        if has_zero:
            notes.append(
                f"a pole at s = 0 (D(s) ~ {c0:.6g} s^{_fmt_order(m)} near 0: an integrator), "
                "whose step response grows without bound"
            )
        if n_axis:
            notes.append(_axis_note(axis_u))
        msg = _marginal_message(notes, f"; {basis}. {_closed_loop_advice()}")
    return StabilityReport(stable, marginal, "argument-principle", None, empty, poles, n, None, msg)


# --------------------------------------------------------------- public API
def _fotf_report(
    g: FOTF, method: str, tol: float, max_roots: int = MAX_SHEET_ROOTS
) -> StabilityReport:
    g = g.simplify()
    D = g.den
    what = "the denominator"
    q = None
    deg = 0
    if not D.has_delays():
        q, _ = commensurate_base(D.orders)
        if q is not None:
            deg = round((D.degree - D.min_order) / q)
    # s-roots the lambda-roots map to (q > 1 gives up to ceil(q) per lambda-root)
    n_mapped = deg * max(q, 1.0) if q is not None else math.inf
    can_matignon = (
        q is not None and deg <= MAX_LAMBDA_DEGREE and n_mapped <= max_roots and not D.has_delays()
    )
    if method == "principal-sheet" and D.has_delays():
        raise ValueError(
            "method='principal-sheet' is not applicable: the denominator has loop delays "
            "(a quasi-polynomial); use method='auto'"
        )
    if not D.has_delays() and method in ("auto", "principal-sheet"):
        small = can_matignon and (D.is_integer_order() or deg <= COMPANION_DEGREE)
        if method == "principal-sheet" or not small:
            from ._sheet_stability import sheet_report  # lazy: it imports this module

            fast = sheet_report(D, q, tol, what, max_roots)
            if fast is not None:
                return _improper_note(g, fast)
            if method == "principal-sheet":
                raise NumericalError(
                    "stability: the principal-sheet root finder could not certify the "
                    "poles of the denominator; use method='auto'"
                )
    if method == "matignon" and not can_matignon:
        reason = (
            "the denominator has loop delays (a quasi-polynomial)"
            if D.has_delays()
            else "the orders are not commensurate"
            if q is None
            else f"the lambda-degree {deg} exceeds {MAX_LAMBDA_DEGREE}"
            if deg > MAX_LAMBDA_DEGREE
            else f"its {deg} lambda-root(s) map to about {n_mapped:.6g} s-roots (q = "
            f"{q:.6g}), more than max_roots={max_roots} (pass a larger max_roots)"
        )
        raise ValueError(f"method='matignon' is not applicable: {reason}; use method='auto'")
    if not D.has_delays() and D.degree - D.min_order > _AP_SPAN:
        # j omega sampling of s^A overflows and needs ~A points: count in ln s instead
        from ._sheet_stability import _count_report

        return _improper_note(g, _count_report(D, q, D.min_order > 0, what, max_roots))
    if method == "argument-principle" or not can_matignon:
        rep = _argument_principle(D, what)
    else:
        from ..lti.commensurate import lambda_polynomial

        assert q is not None
        shift = D.min_order
        P = lambda_polynomial(D, q, shift)
        lam = np.asarray(np.roots(P) if P.size > 1 else np.zeros(0), dtype=complex)
        n_zero = round(shift / q) if shift > ORDER_TOL else 0
        rep = _matignon(lam, q, n_zero, tol, what, g.den.is_integer_order())
    return _improper_note(g, rep)


def _improper_note(g: FOTF, rep: StabilityReport) -> StabilityReport:
    """Append the improperness note to a verdict on g."""
    if g.relative_order() < -ORDER_TOL:
        rep = StabilityReport(
            rep.stable,
            rep.marginal,
            rep.method,
            rep.q,
            rep.roots,
            rep.poles,
            rep.n_unstable,
            rep.min_angle_margin,
            rep.message + f" (note: the model is improper, relative order "
            f"{g.relative_order():.6g}, so |G(s)| is unbounded as |s| -> inf)",
        )
    return rep


def _foss_report(m: FOSS, method: str, tol: float) -> StabilityReport:
    lam = np.linalg.eigvals(m.A) if m.nstates else np.zeros(0, dtype=complex)
    what = "the eigenvalues of A"
    if method == "argument-principle":
        P = np.real_if_close(np.poly(m.A)) if m.nstates else np.ones(1)
        if np.iscomplexobj(P):
            raise ValueError("method='argument-principle' needs a real matrix A")
        k = np.arange(P.size - 1, -1, -1, dtype=float)
        D = FPoly(np.asarray(P, dtype=float), m.alpha * k)
        return _argument_principle(D, "det(s^alpha I - A)")
    integer = abs(m.alpha - round(m.alpha)) <= ORDER_TOL
    return _matignon(lam, m.alpha, 0, tol, what, integer)


def _not_defined(g: FOTF) -> StabilityReport:
    """Report for a non-causal model: stability is not defined (never "stable")."""
    from ..lti._causality import noncausal_reason

    empty = np.zeros(0, dtype=complex)
    msg = (
        f"not defined: {noncausal_reason(g)}; BIBO stability is a property of causal "
        "systems. Remove the exp(+T s) factor (e.g. analyse G exp(-T s) instead)"
    )
    return StabilityReport(False, False, "not-defined", None, empty, empty, math.nan, None, msg)


def stability(
    sys: Any, *, method: str = "auto", tol: float = 1e-8, max_roots: int = MAX_SHEET_ROOTS
) -> StabilityReport:
    """BIBO stability of an FO system, with an explanation.

    Parameters
    ----------
    sys : FOTF, FOSS, FOTFMatrix, control.TransferFunction/StateSpace, FactorTF or ImplicitTF
        System whose poles (roots of the denominator, eigenvalues of A) are
        tested; for a closed loop pass the closed-loop model (e.g.
        ``foc.feedback(K * G)``). A transfer matrix is stable iff every
        entry is (:meth:`FOTFMatrix.stability`). A
        :class:`focontrol.design.FactorTF` (the FO lead-lag and auto-tuned
        controllers of Book §8.1, §9.1) is judged by its FOTF part and its
        factors' branch points (method ``"factor-poles"``); a closed loop
        built by :func:`focontrol.feedback` with such a path by the Nyquist
        criterion on its loop (method ``"nyquist"``); any other
        :class:`focontrol.ident.ImplicitTF` is reported ``"not-decided"``
        (its poles are unknown; ``stable`` False, ``n_unstable`` NaN).
    method : {"auto", "matignon", "principal-sheet", "argument-principle"}, default "auto"
        "auto" uses Matignon's test on the companion matrix when the
        denominator is delay-free, commensurate and of integer orders or
        lambda-degree <= 64; the principal-sheet poles for any other
        delay-free denominator (any real orders; Matignon's test or the
        argument principle as fallback); the argument principle with loop
        delays. The route taken is ``StabilityReport.method``.
    tol : float, default 1e-8
        Angle tolerance (rad, in the lambda-plane; in the s-plane for
        non-commensurate orders) within which a root counts as on the
        boundary |arg lambda| = q pi/2.
    max_roots : int, default 5000
        Largest number of principal-sheet poles located; above it (e.g.
        s**1e5 + 1) the right-half-plane poles are only counted (method
        "argument-principle", no ``poles``).

    Returns
    -------
    StabilityReport
        ``stable``, ``marginal``, ``method``, ``q``, ``roots``, ``poles``,
        ``n_unstable``, ``min_angle_margin`` and a plain-language
        ``message``.

    Raises
    ------
    TypeError
        If ``sys`` is not a supported type.
    ValueError
        If ``method`` is unknown or "matignon" is not applicable, or
        ``tol`` < 0.
    focontrol.NumericalError
        If the argument-principle test cannot decide (a neutral
        quasi-polynomial with a non-strongly-stable difference operator,
        or a frequency range too wide to sample).

    Notes
    -----
    Matignon: O(d^3) for the lambda-degree d (``numpy.roots``).
    Principal-sheet: Newton in ln s from the Newton-polygon asymptotics,
    certified by an argument-principle count
    (:func:`focontrol.lti.sheet_roots.sheet_roots`), O(n_terms x n_poles),
    independent of the lambda-degree (milliseconds for the paper's
    PID^0.99 loop, lambda-degree 600); it sees only the principal-sheet
    lambda-roots, so ``roots`` holds those and ``min_angle_margin`` is
    their smallest margin, or the lower bound q pi/2 when there are none
    (every other lambda-root has |arg lambda| >= q pi). Argument
    principle: O(n_terms N) with N ~ 60 points per decade plus
    pi/(4 tau_max)-spaced points for delays, refined where the phase
    moves fast; the winding is exact up to floating point (integer
    check), the end contributions are analytic. Poles exactly on the
    imaginary axis are located by minimizing |D(j omega)| and indented.
    Only the denominator is used (no pole-zero cancellation, as
    ``control.poles``); the overall delay exp(-tau s) does not affect
    stability and is allowed with Matignon's test.

    References
    ----------
    Book §2.3.2.2, eqs. (2.61)-(2.63) (Matignon); Book §2.3.2.3, eqs.
    (2.64)-(2.69) (argument principle on the principal sheet); Book §3.1.1,
    eq. (3.10); Book §13.2.3 (``isstable``) with docs/errata.md
    E13.21-22 and docs/errata.md E1.1, E1.24; Delves and Lyness,
    Math. Comp. 21 (1967) 543-560.

    Examples
    --------
    >>> import focontrol as foc
    >>> foc.stability(foc.fotf("1/(s^0.5+1)")).stable
    True
    >>> foc.stability(foc.fotf("1/s^0.5")).marginal
    True
    """
    method = check_option("method", method, _METHODS)
    tol = check_real("tol", tol, ge=0.0)
    max_roots = check_int("max_roots", max_roots, ge=1)
    from ..lti.fotf_matrix import FOTFMatrix

    if isinstance(sys, FOTFMatrix):
        return sys.stability()  # BIBO iff every entry is
    if is_implicit_model(sys):
        from ._implicit_stability import implicit_stability

        return implicit_stability(sys)
    model = _coerce_model(sys)
    if isinstance(model, FOTF) and not model.is_causal():
        return _not_defined(model)
    if isinstance(model, FOSS):
        return _foss_report(model, method, tol)
    return _fotf_report(model, method, tol, max_roots)


def is_stable(sys: Any) -> bool:
    """Return True if the FO system is BIBO stable.

    Parameters
    ----------
    sys : FOTF, FOSS, control.TransferFunction or control.StateSpace
        System to test.

    Returns
    -------
    bool
        ``stability(sys).stable`` (False for marginal systems).

    Raises
    ------
    TypeError
        If ``sys`` is not a supported type.
    focontrol.NumericalError
        If the test cannot decide (see :func:`stability`).

    Notes
    -----
    Cost as :func:`stability`.

    References
    ----------
    Book §2.3.2.2, eq. (2.62); Book §13.2.3.

    Examples
    --------
    >>> import focontrol as foc
    >>> foc.is_stable(foc.fotf("1/(s^2.3+1)"))
    False
    """
    return stability(sys).stable
