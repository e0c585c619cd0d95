"""Exact responses of commensurate FO systems by Mittag-Leffler partial fractions.

Book §13.1.4 (eqs. (13.21)-(13.36)) and §2.3.3.1 (eqs. (2.70)-(2.73)): with
lambda = s**q a commensurate model is a rational function G(lambda); its
partial fractions r / (lambda - p)**k invert term by term through the
Prabhakar pair (13.21),

    L^{-1}[ s^{-m} / (s^q - p)^k ] = t^{q k + m - 1} E^k_{q, q k + m}(p t^q),

with m = 0 for the impulse, 1 for the step and 2 for the ramp response.
Repeated lambda-roots use the three-parameter function E^k (eqs. (13.25),
(13.26), (13.35), (13.36)), so no derivative formula is needed; the
polynomial part of an improper G(lambda) gives s^{j q - m}, i.e.
t^{m - j q - 1} / Gamma(m - j q).

Errata applied (docs/errata.md): E13.33 -- the book's p_i in (13.30) are
negated roots; here ``poles`` are the lambda-roots themselves (MATLAB
``residue`` convention), so terms read r / (lambda - p)^k and the argument of
E is +p t^q; item 9 -- Example 8's expansion is
G = -1/(lambda + 2) + 1/(lambda + 1) - 1/(lambda + 1)^2 + 1/(lambda + 1)^3
(the book prints +1/(lambda + 2)), and its impulse-response powers are
t^{-0.4} and t^{-0.1}; items 10-11 -- the series (13.38) and (13.41) are not
used (the partial-fraction route needs no multinomial series); the direct
term of a biproper model (Book §2.3.3.1) and the polynomial
part of an improper one are kept.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.special as sps

from .._errors import FocontrolWarning, NumericalError
from .._typing import ArrayLike, ComplexArray, FloatArray, IntArray
from .._validation import as_float_array, check_option
from ..lti import FOTF
from .ml_matrix import _single_linkage

__all__ = ["MLPartialFractions", "ml_partial_fractions", "ml_response"]

_KINDS = {"impulse": 0, "step": 1, "ramp": 2}
#: Relative cluster radii tried when grouping numerically repeated roots.
_CLUSTER_TOLS = (1e-4, 1e-6, 1e-2, 0.0)
#: Largest accepted relative reconstruction error of the expansion.
_RECON_TOL = 1e-9


@dataclass(frozen=True)
class MLPartialFractions:
    """Partial fractions of a commensurate model in lambda = s**q.

    G(s) = [sum_j direct[j] lambda^j + sum_i residues[i] / (lambda -
    poles[i])^powers[i]] exp(-delay s).

    Attributes
    ----------
    q : float
        Commensurate base order.
    residues : numpy.ndarray of complex
        Coefficients r_i.
    poles : numpy.ndarray of complex
        Lambda-roots p_i of the denominator (not negated, docs/errata.md
        E13.33); a root of multiplicity m appears m times with powers 1..m.
    powers : numpy.ndarray of int
        Exponents k_i >= 1.
    direct : numpy.ndarray of float
        Polynomial part, ascending powers of lambda (empty if strictly
        proper; ``direct[0]`` is the direct term D).
    delay : float
        Input-output delay.
    rel_error : float
        Relative error of the expansion at test points on a circle that
        encloses the roots (the check that accepted it).
    """

    q: float
    residues: ComplexArray = field(repr=False)
    poles: ComplexArray = field(repr=False)
    powers: IntArray = field(repr=False)
    direct: FloatArray = field(repr=False)
    delay: float
    rel_error: float

    def __repr__(self) -> str:
        return (
            f"MLPartialFractions(q={self.q!r}, nterms={self.residues.size}, "
            f"max_power={int(self.powers.max()) if self.powers.size else 0}, "
            f"direct_degree={self.direct.size - 1}, delay={self.delay!r}, "
            f"rel_error={self.rel_error:.2e})"
        )


def _taylor(poly: FloatArray, p: complex, n: int) -> ComplexArray:
    """First n Taylor coefficients at p of a polynomial (highest power first)."""
    out = np.zeros(n, dtype=complex)
    d = np.asarray(poly, dtype=complex)
    for ell in range(n):
        if d.size == 0:
            break
        out[ell] = np.polyval(d, p) / math.factorial(ell)
        d = np.polyder(d) if d.size > 1 else np.zeros(0, dtype=complex)
    return out


def _clusters(roots: ComplexArray, tol: float) -> list[list[int]]:
    """Group indices of roots closer than tol * max(1, |r|) (single linkage)."""
    if not tol > 0:
        return [[i] for i in range(roots.size)]
    return _single_linkage(roots, tol * np.maximum(1.0, np.abs(roots)))


def _expand(
    rnum: FloatArray, den: FloatArray, roots: ComplexArray, tol: float
) -> tuple[ComplexArray, ComplexArray, IntArray]:
    res: list[complex] = []
    pol: list[complex] = []
    pw: list[int] = []
    for grp in _clusters(roots, tol):
        m = len(grp)
        p = complex(np.mean(roots[grp]))
        # refine: a root of multiplicity m is a simple root of D^(m-1)
        dd = np.asarray(den, dtype=complex)
        for _ in range(m - 1):
            dd = np.polyder(dd)
        d1 = np.polyder(dd)
        for _ in range(3):
            f1 = complex(np.polyval(d1, p))
            if f1 == 0:
                break
            step = complex(np.polyval(dd, p)) / f1
            if not math.isfinite(abs(step)) or abs(step) > 1e-3 * max(1.0, abs(p)):
                break
            p -= step
        if abs(p.imag) <= 1e-14 * max(1.0, abs(p)):
            p = complex(p.real, 0.0)
        # phi(x) = R(p + x) / Dtilde(p + x), Dtilde's Taylor coefficients are
        # those of D shifted by m (D = (lambda - p)^m Dtilde)
        rt = _taylor(rnum, p, m)
        dt = _taylor(den, p, 2 * m)[m:]
        phi = np.zeros(m, dtype=complex)
        for ell in range(m):
            acc = rt[ell] - np.dot(phi[:ell], dt[ell:0:-1]) if ell else rt[0]
            phi[ell] = acc / dt[0]
        for ell in range(m):
            res.append(complex(phi[ell]))
            pol.append(p)
            pw.append(m - ell)
    return np.asarray(res, complex), np.asarray(pol, complex), np.asarray(pw, np.int64)


def _recon_error(
    rnum: FloatArray, den: FloatArray, res: ComplexArray, pol: ComplexArray, pw: IntArray
) -> float:
    rad = 1.5 * (float(np.max(np.abs(pol))) if pol.size else 0.0) + 1.0
    ang = np.exp(1j * (np.linspace(0.0, 2 * np.pi, 13)[:-1] + 0.1))
    lam = np.concatenate([rad * ang, 0.35 * rad * ang + 0.05j])
    exact = np.polyval(rnum, lam) / np.polyval(den, lam)
    approx = np.zeros_like(lam)
    for r, p, k in zip(res, pol, pw, strict=True):
        approx += r / (lam - p) ** int(k)
    scale = max(float(np.max(np.abs(exact))), 1e-300)
    err = float(np.max(np.abs(approx - exact))) / scale
    return err if math.isfinite(err) else math.inf


def ml_partial_fractions(sys: FOTF) -> MLPartialFractions:
    """Partial fractions of a commensurate FOTF in lambda = s**q.

    Parameters
    ----------
    sys : FOTF
        Commensurate model without loop (term) delays; an input-output
        delay is kept in ``delay``.

    Returns
    -------
    MLPartialFractions
        Base order, residues, lambda-poles with their powers, polynomial
        part and delay.

    Raises
    ------
    TypeError
        If ``sys`` is not an FOTF.
    ValueError
        If ``sys`` is not commensurate, has loop delays or is non-causal.
    NumericalError
        If no grouping of the computed roots reproduces G(lambda) to
        1e-9 relative (roots too ill-conditioned).

    Notes
    -----
    Roots by ``numpy.roots`` (O(n^3)); numerically repeated roots are
    grouped (relative radius 1e-4, then 1e-6, 1e-2, none) and each group's
    root refined as a simple root of D^(m-1); the residues of a group of
    multiplicity m are the Taylor coefficients of (lambda - p)^m R/D at p
    (no deflation). The grouping whose expansion matches R/D at 24 test
    points best is kept.

    References
    ----------
    Book §13.1.4, eqs. (13.28)-(13.30), (13.34); docs/errata.md
    E13.9, E13.32, E13.33.

    Examples
    --------
    >>> from focontrol import fotf
    >>> pf = ml_partial_fractions(fotf("1/(s^0.5 + 1)"))
    >>> pf.q, complex(pf.poles[0]), complex(pf.residues[0])
    (0.5, (-1+0j), (1+0j))
    """
    if not isinstance(sys, FOTF):
        raise TypeError(f"sys must be an FOTF, got {type(sys).__name__}")
    if not sys.is_causal():
        raise ValueError("sys must be causal (no exp(+T s) factor)")
    form = sys.commensurate_order()
    if not form.success or form.num is None or form.den is None or form.q is None:
        raise ValueError(f"sys must be commensurate without loop delays: {form.message}")
    num = np.asarray(form.num, dtype=float)
    den = np.asarray(form.den, dtype=float)
    # drop leading zeros (exact), normalize to a monic denominator
    den = np.trim_zeros(den, "f")
    num = np.trim_zeros(num, "f")
    if num.size == 0:
        num = np.zeros(1)
    lead = den[0]
    num = num / lead
    den = den / lead
    if num.size >= den.size:
        quo, rnum = np.polydiv(num, den)
    else:
        quo, rnum = np.zeros(1), num
    rnum = np.atleast_1d(rnum)
    direct = np.asarray(quo[::-1], dtype=float)
    if direct.size == 1 and direct[0] == 0.0:
        direct = np.zeros(0)
    if den.size == 1 or not np.any(rnum):
        e = np.zeros(0)
        return MLPartialFractions(
            float(form.q), e.astype(complex), e.astype(complex), e.astype(np.int64),
            direct, float(form.delay), 0.0,
        )
    roots = np.roots(den).astype(complex)
    best: tuple[float, ComplexArray, ComplexArray, IntArray] | None = None
    for tol in _CLUSTER_TOLS:
        res, pol, pw = _expand(rnum, den, roots, tol)
        err = _recon_error(rnum, den, res, pol, pw)
        if best is None or err < best[0]:
            best = (err, res, pol, pw)
        if err <= _RECON_TOL * 1e-3:
            break
    assert best is not None
    err, res, pol, pw = best
    if not err <= _RECON_TOL:
        raise NumericalError(
            f"partial fractions of G(lambda) are inaccurate (relative error {err:.2e}); "
            "the lambda-roots are too ill-conditioned, use method='gl'"
        )
    return MLPartialFractions(float(form.q), res, pol, pw, direct, float(form.delay), err)


def _power_term(t: FloatArray, expo: float, coef: complex) -> ComplexArray:
    """coef * t**expo / Gamma(expo + 1) for t > 0 (t = 0 handled by caller)."""
    out = np.zeros(t.shape, dtype=complex)
    pos = t > 0
    out[pos] = coef * np.exp(expo * np.log(t[pos])) * float(sps.rgamma(expo + 1.0))
    return out


def ml_response(
    sys: FOTF | MLPartialFractions, timepts: ArrayLike, *, kind: str = "step"
) -> FloatArray:
    """Exact impulse, step or ramp response by Mittag-Leffler pairs.

    Parameters
    ----------
    sys : FOTF or MLPartialFractions
        Commensurate model (or its expansion from
        :func:`ml_partial_fractions`).
    timepts : array_like of float
        Times >= 0, any order and spacing.
    kind : {"step", "impulse", "ramp"}, default "step"
        Input u = 1 (t >= 0), delta(t) or t.

    Returns
    -------
    y : numpy.ndarray of float
        y(t) at ``timepts``. At t = delay the limit from the right: 0, a
        finite value, or +-inf where the response is singular (impulse of a
        model of relative order < 1, step of an improper one).

    Raises
    ------
    TypeError
        If ``sys`` has the wrong type.
    ValueError
        If ``timepts`` is negative or not finite, ``kind`` is unknown, or
        the model is not commensurate.
    NumericalError
        If the partial fractions fail, or the Mittag-Leffler evaluation is
        not finite.

    Warns
    -----
    FocontrolWarning
        If the polynomial part gives a Dirac delta or its derivative at
        t = delay (impulse response of a biproper model, step of an
        improper one), which cannot be sampled and is left out (as
        ``control.impulse_response`` does for D != 0).

    Notes
    -----
    y = sum_i Re r_i t^{q k_i + m - 1} E^{k_i}_{q, q k_i + m}(p_i t^q) + sum_j
    direct_j t^{m - j q - 1} / Gamma(m - j q), evaluated at t - delay (zero
    before the delay). Accuracy: that of
    :func:`focontrol.special.mittag_leffler` (about 1e-13 relative) times the
    cancellation factor sum |r_i| / |y| of the expansion. Cost: one
    Mittag-Leffler evaluation per term and point, O(N n).

    References
    ----------
    Book §13.1.4, eqs. (13.21)-(13.26), (13.31)-(13.36); Book §2.3.3.1, eqs.
    (2.70)-(2.73); docs/errata.md E13.9, E13.32, E13.33 and
    docs/errata.md E1.10.

    Examples
    --------
    >>> from focontrol import fotf
    >>> y = ml_response(fotf("1/(s^0.5 + 1)"), [0.0, 1.0])
    >>> round(float(y[1]), 6)  # 1 - E_0.5(-1)
    0.572416
    """
    from ..special.mittag_leffler import mittag_leffler

    m = _KINDS[check_option("kind", kind, _KINDS)]
    pf = sys if isinstance(sys, MLPartialFractions) else ml_partial_fractions(sys)
    t = as_float_array("timepts", timepts, ndim=None)
    if np.any(t < 0):
        raise ValueError(f"timepts must be >= 0, got {float(np.min(t)):g}")
    tt = t.reshape(-1) - pf.delay
    q = pf.q
    y = np.zeros(tt.shape, dtype=complex)
    pos = tt > 0
    at0 = np.abs(tt) <= 1e-12 * max(1.0, pf.delay)
    pos &= ~at0
    # limit at t = delay+: collect finite values and the most singular power
    lim_finite = 0j
    sing: dict[float, complex] = {}
    tp = tt[pos]
    lt = np.log(tp) if tp.size else tp
    weight = _conjugate_weights(pf)
    for r, p, k, wgt in zip(pf.residues, pf.poles, pf.powers, weight, strict=True):
        b = q * int(k) + m
        if tp.size and wgt > 0:
            z = p * np.exp(q * lt)
            if p.imag == 0.0:
                ev = np.asarray(mittag_leffler(z.real, q, b, float(k)), dtype=complex)
            else:
                ev = np.asarray(mittag_leffler(z, q, b, float(k)), dtype=complex)
            y[pos] += wgt * r * np.exp((b - 1.0) * lt) * ev
    for n, cn in _laurent_head(pf, (1.0 - m) / q):
        e = q * n + m - 1.0  # the strictly proper part is sum c_n t^e / Gamma(e + 1)
        if abs(e) <= 1e-12:
            lim_finite += cn
        else:
            _limit(e, cn * float(sps.rgamma(e + 1.0)), sing)
    dropped = False
    for j, dj in enumerate(pf.direct):
        if dj == 0.0:
            continue
        e = m - j * q - 1.0  # exponent of t
        if e + 1.0 <= 1e-12 and abs(e + 1.0 - round(e + 1.0)) <= 1e-12:
            dropped = True  # delta or a derivative of delta
            continue
        if tp.size:
            y[pos] += _power_term(tp, e, complex(dj))
        if abs(e) <= 1e-12:
            lim_finite += dj
        else:
            _limit(e, complex(dj) * float(sps.rgamma(e + 1.0)), sing)
    if dropped:
        warnings.warn(
            "the response contains a Dirac delta (or a derivative of one) at t = "
            f"{pf.delay:g}, which is not part of the sampled output",
            FocontrolWarning,
            stacklevel=2,
        )
    neg = {e: c for e, c in sing.items() if e < 0 and abs(c) > 0}
    if neg:
        e_min = min(neg)
        v0 = math.copysign(math.inf, neg[e_min].real) if neg[e_min].real != 0 else math.inf
    else:
        v0 = lim_finite.real
    y[at0] = v0
    out = np.asarray(y.real, dtype=float)
    if not np.all(np.isfinite(out[~at0])):
        raise NumericalError("the Mittag-Leffler evaluation of the response is not finite")
    return out.reshape(t.shape)


def _conjugate_weights(pf: MLPartialFractions) -> list[float]:
    """2 for a term whose conjugate term is present (that one gets 0), else 1.

    Only the real part of the sum is kept, and r f + conj(r f) = 2 Re(r f):
    each conjugate pair costs one Mittag-Leffler evaluation instead of two.
    """
    w = [1.0] * pf.residues.size
    for i, (r, p, k) in enumerate(zip(pf.residues, pf.poles, pf.powers, strict=True)):
        if p.imag <= 0.0 or w[i] != 1.0:
            continue
        for j, (r2, p2, k2) in enumerate(zip(pf.residues, pf.poles, pf.powers, strict=True)):
            if (
                w[j] == 1.0
                and p2.imag < 0.0
                and k2 == k
                and abs(p2 - p.conjugate()) <= 1e-12 * abs(p)
                and abs(r2 - r.conjugate()) <= 1e-12 * max(abs(r), 1e-300)
            ):
                w[i], w[j] = 2.0, 0.0
                break
    return w


def _laurent_head(pf: MLPartialFractions, nmax: float) -> list[tuple[int, complex]]:
    """Non-zero coefficients c_n, 1 <= n <= nmax, of sum r_i/(lambda - p_i)^k_i at infinity.

    r/(lambda - p)^k = sum_{n >= k} binom(n - 1, k - 1) p^(n - k) r lambda^-n. The
    true c_n vanish below the relative lambda-degree; a computed c_n is taken as
    zero when it is below the rounding and expansion error of its own sum.
    """
    out: list[tuple[int, complex]] = []
    tol = max(64.0 * np.finfo(float).eps, 10.0 * pf.rel_error)
    for n in range(1, math.floor(nmax + 1e-9) + 1):
        acc = 0j
        mag = 0.0
        for r, p, k in zip(pf.residues, pf.poles, pf.powers, strict=True):
            if int(k) <= n:
                term = complex(r) * math.comb(n - 1, int(k) - 1) * complex(p) ** (n - int(k))
                acc += term
                mag += abs(term)
        if abs(acc) > tol * mag:
            out.append((n, acc))
    return out


def _limit(expo: float, coef: complex, acc: dict[float, complex]) -> None:
    key = round(expo, 9)
    acc[key] = acc.get(key, 0j) + coef

