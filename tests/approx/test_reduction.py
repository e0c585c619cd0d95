"""Tests of focontrol.approx.reduction.reduce_h2 (Book §12.4)."""

from __future__ import annotations

import dataclasses

import control
import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

import focontrol as foc
from focontrol.approx.reduction import _criterion, _quadrature

_EX8 = "(5s^0.6+2)/(s^3.3+3.1s^2.6+2.89s^1.9+2.5s^1.4+1.2)"
_EX9 = "1/(s^2.3+3.2s^1.4+2.4s^0.9+1)"

# Book Example 8 reduced models (printed); beta_{r+1} is alpha_m G(0) in opt_app
_BOOK8 = {
    (2, 3): ([0.41056, 0.75579, 0.037971], [1, 0.24604, 0.22176, 0.021915]),
    (3, 4): ([-4.4627, 5.6139, 4.3354, 0.15330], [1, 7.4462, 1.7171, 1.5083, 0.088476]),
    (4, 5): (
        [1.7768, 2.2291, 10.911, 1.2169, 0.010249],
        [1, 11.347, 4.8219, 2.8448, 0.59199, 0.0059152],
    ),
}


def _lyap_h2(G: control.TransferFunction) -> float:
    """H2 norm of a strictly proper stable rational G by a Lyapunov solve."""
    ss = control.ss(G)
    X = solve_continuous_lyapunov(ss.A, -ss.B @ ss.B.T)
    return float(np.sqrt(np.trace(ss.C @ X @ ss.C.T)))


def _astrom_h2(num: np.ndarray, den: np.ndarray) -> float:
    """Åström's recursion, corrected (docs/errata.md E12.2-3)."""
    a = np.asarray(den, dtype=float).copy()
    n = a.size - 1
    b = np.r_[np.zeros(n - np.asarray(num).size), np.asarray(num, dtype=float)]
    v = 0.0
    for k in range(n):
        alpha = a[k] / a[k + 1]
        beta = b[k] / a[k + 1]
        v += beta * beta / alpha
        for i in range(k + 2, n, 2):
            a[i] -= alpha * a[i + 1]
            b[i] -= beta * a[i + 1]
    return float(np.sqrt(0.5 * v))


def _mp_step_criterion(G: control.TransferFunction, R: control.TransferFunction) -> float:
    """||(G - R)/s||_2 of rational G, R with G(0) = R(0): exact polynomial
    arithmetic and the corrected Åström recursion in 60-digit mpmath."""
    mp = pytest.importorskip("mpmath")
    ctx = mp.mp.clone() if hasattr(mp.mp, "clone") else mp.mp
    ctx.dps = 60

    def conv(a: list, b: list) -> list:
        out = [ctx.mpf(0)] * (len(a) + len(b) - 1)
        for i, x in enumerate(a):
            for j, y in enumerate(b):
                out[i + j] += x * y
        return out

    def coeffs(p: np.ndarray) -> list:
        return [ctx.mpf(float(c)) for c in p]

    gn, gd = coeffs(G.num[0][0]), coeffs(G.den[0][0])
    rn, rd = coeffs(R.num[0][0]), coeffs(R.den[0][0])
    a1, a2 = conv(gn, rd), conv(rn, gd)
    m = max(len(a1), len(a2))
    a1 = [ctx.mpf(0)] * (m - len(a1)) + a1
    a2 = [ctx.mpf(0)] * (m - len(a2)) + a2
    en = [x - y for x, y in zip(a1, a2, strict=True)]
    ed = conv(gd, rd)
    assert abs(en[-1] / ed[-1]) < 1e-14  # E(0) = 0: divide by s
    num, den = en[:-1], list(ed)
    n = len(den) - 1
    b = [ctx.mpf(0)] * (n - len(num)) + num
    v = ctx.mpf(0)
    for k in range(n):
        assert den[k + 1] > 0  # stable
        alpha = den[k] / den[k + 1]
        beta = b[k] / den[k + 1]
        v += beta * beta / alpha
        for i in range(k + 2, n, 2):
            den[i] -= alpha * den[i + 1]
            b[i] -= beta * den[i + 1]
    return float(ctx.sqrt(v / 2))


def _quad_h2(G: object, R: control.TransferFunction, tau: float = 0.0) -> float:
    """||G - R e^{-tau s}||_2 by scipy's adaptive quad in log frequency."""
    from scipy.integrate import quad

    def f(u: float) -> float:
        w = np.exp(u)
        e = G(1j * w) - R(1j * w) * np.exp(-1j * w * tau)  # type: ignore[operator]
        return float(abs(e) ** 2 * w)

    total = sum(
        quad(f, a, b, limit=400, epsabs=0, epsrel=1e-12)[0]
        for a, b in zip(np.linspace(-25, 25, 51)[:-1], np.linspace(-25, 25, 51)[1:], strict=True)
    )
    return float(np.sqrt(total / np.pi))


@pytest.fixture(scope="module")
def ghat8() -> control.TransferFunction:
    # the book's Oustaloup model of Example 8 (N = 5 on [1e-3, 1e3])
    return foc.approximate(foc.fotf(_EX8), "oustaloup", 1e-3, 1e3, 5)


def _book_model(key: tuple[int, int], dc: float) -> control.TransferFunction:
    num, den = _BOOK8[key]
    num = list(num)
    num[-1] = den[-1] * dc  # opt_app's DC constraint, exact
    return control.tf(num, den)


# -- the quadrature against independent references -------------------------------


@pytest.mark.parametrize(
    ("num", "den"),
    [([1.0], [1.0, 1.0]), ([1.0, 3.0], [1.0, 2.0, 5.0, 3.0]), ([0.2, -1, 4], [1, 0.3, 4, 1])],
)
def test_quadrature_matches_lyapunov(num: list, den: list) -> None:
    G = control.tf(num, den)
    q = _quadrature(1e-8, 1e8, "h2", lambda w: G(1j * w))
    value, finite = _criterion(q, G(1j * q.w))
    assert finite
    assert value == pytest.approx(_lyap_h2(G), rel=1e-8)
    assert value == pytest.approx(_astrom_h2(np.array(num), np.array(den)), rel=1e-8)


def test_quadrature_step_criterion_matches_lyapunov() -> None:
    # E(s) = s (s + 2)/(s^3 + 2 s^2 + 3 s + 1): ||E/s||_2 by Lyapunov
    E = control.tf([1.0, 2.0, 0.0], [1.0, 2.0, 3.0, 1.0])
    q = _quadrature(1e-8, 1e8, "step", lambda w: E(1j * w))
    value, finite = _criterion(q, E(1j * q.w))
    assert finite
    assert value == pytest.approx(_lyap_h2(control.tf([1.0, 2.0], [1.0, 2.0, 3.0, 1.0])), rel=1e-8)


def test_quadrature_power_law_tail() -> None:
    # |E|^2 = w^1.2 / (1 + w^2)^2 near 0 gives the slow w^-0.8 step integrand
    # of an exact FO model; the tail extrapolation recovers the exact integral
    from scipy.integrate import quad

    def e2(w: float) -> float:
        return w**1.2 / (1 + w**2) ** 2

    ref = np.sqrt(quad(lambda w: e2(w) / w**2, 0, np.inf, limit=400)[0] / np.pi)
    q = _quadrature(1e-6, 1e6, "step", lambda w: np.sqrt(e2(w)))
    value, finite = _criterion(q, np.sqrt(e2(q.w)).astype(complex))
    assert finite
    assert value == pytest.approx(ref, rel=1e-6)


# -- Book Example 8 --------------------------------------------------------------


def test_reduce_h2_book_example_8_criteria_reproduced(ghat8: control.TransferFunction) -> None:
    # the book's own criterion (||(Ghat - G_k)/s||_2, DC matched) of its models,
    # by our quadrature and by an independent 60-digit Åström recursion:
    # 1.0417 (G3) and 0.3231 (G4)
    dc = float(ghat8.dcgain())
    expected = {(2, 3): 1.19781, (3, 4): 1.0417, (4, 5): 0.3231}
    for key, value in expected.items():
        book = _book_model(key, dc)
        ref = _mp_step_criterion(ghat8, book)
        q = _quadrature(1e-8, 1e8, "step", lambda w, b=book: ghat8(1j * w) - b(1j * w))
        ours, finite = _criterion(q, ghat8(1j * q.w) - book(1j * q.w))
        assert finite
        assert ours == pytest.approx(ref, rel=1e-9)
        assert ref == pytest.approx(value, abs=1e-4)


@pytest.mark.parametrize(
    ("key", "ours"),
    [((2, 3), 1.197729), ((3, 4), 0.227585), ((4, 5), 0.0160817)],
    ids=["G2", "G3", "G4"],
)
def test_reduce_h2_book_example_8_converged(
    ghat8: control.TransferFunction, key: tuple[int, int], ours: float
) -> None:
    # converged optimum of the book's criterion on the book's model: at most
    # the book's value (its G3, G4 are early Nelder-Mead stops, docs/errata.md
    # E12.5; converged: 0.2276 and 0.01608)
    dc = float(ghat8.dcgain())
    book = _mp_step_criterion(ghat8, _book_model(key, dc))
    r = foc.reduce_h2(ghat8, *key, criterion="step")
    assert r.success, r.message
    assert r.criterion == "step" and r.delay == 0.0
    assert r.h2_error <= book
    assert r.h2_error == pytest.approx(ours, abs=2e-6)
    np.testing.assert_allclose(r.model.dcgain(), dc, rtol=1e-10)  # DC matched
    assert np.all(r.model.poles().real < 0)
    # the reported value is the criterion of the returned model
    assert r.h2_error == pytest.approx(_mp_step_criterion(ghat8, r.model), rel=1e-9)


@pytest.mark.parametrize("key", list(_BOOK8), ids=["G2", "G3", "G4"])
def test_reduce_h2_exact_fotf_beats_book(key: tuple[int, int]) -> None:
    # on the exact FOTF response (FOTF.__call__), plain H2 criterion
    G = foc.fotf(_EX8)
    book = _quad_h2(G, _book_model(key, float(G.dcgain())))
    r = foc.reduce_h2(G, *key)
    assert r.success, r.message
    assert r.h2_error <= 0.2 * book
    assert r.h2_error == pytest.approx(_quad_h2(G, r.model), rel=1e-7)
    assert np.all(r.model.poles().real < 0)


# -- Book Example 9: FOLPD with delay ------------------------------------------------


def test_reduce_h2_book_example_9_folpd() -> None:
    # opt_app(G, 0, 1, 1) on the Oustaloup model: K = 0.99523 (DC matched),
    # T = 3.5014, L = 0.634 (the book prints 1.634: docs/errata.md E12.9)
    Gh = foc.approximate(foc.fotf(_EX9), "oustaloup", 1e-3, 1e3, 5)
    r = foc.reduce_h2(Gh, 0, 1, delay=True, criterion="step")
    assert r.success, r.message
    den = r.model.den[0][0]
    K = r.model.num[0][0][-1] / den[-1]
    T = 1.0 / den[-1]
    assert pytest.approx(0.99523, abs=1e-5) == K
    assert pytest.approx(3.5014, abs=2e-3) == T
    assert r.delay == pytest.approx(0.634, abs=1e-3)
    # at most the criterion of the book's (corrected) FOLPD
    book = control.tf([float(Gh.dcgain())], [3.5014, 1.0])

    def e_book(w: np.ndarray) -> np.ndarray:
        return Gh(1j * w) - book(1j * w) * np.exp(-0.634j * w)

    q = _quadrature(1e-8, 1e8, "step", e_book)
    assert r.h2_error <= _criterion(q, e_book(q.w))[0]


def test_reduce_h2_recovers_rational_with_delay() -> None:
    G = foc.FOTF([2.0], None, [1.0, 3.0, 2.0], None, delay=0.7)
    r = foc.reduce_h2(G, 0, 2, delay=True)
    assert r.success, r.message
    assert r.delay == pytest.approx(0.7, abs=1e-6)
    assert r.h2_error < 1e-6
    np.testing.assert_allclose(r.model.den[0][0], [1.0, 3.0, 2.0], rtol=1e-6)


def test_reduce_h2_recovers_rational() -> None:
    G = control.tf([1.0, 4.0], [1.0, 2.0, 5.0])
    r = foc.reduce_h2(G, 1, 2)
    assert r.success
    assert r.h2_error < 1e-8
    np.testing.assert_allclose(r.model.num[0][0], [1.0, 4.0], rtol=1e-7)
    np.testing.assert_allclose(r.model.den[0][0], [1.0, 2.0, 5.0], rtol=1e-7)


def test_reduce_h2_more_freedom_lowers_the_criterion() -> None:
    G = foc.fotf(_EX9)
    vals = [foc.reduce_h2(G, na - 1, na).h2_error for na in (1, 2, 3)]
    assert vals[0] > vals[1] > vals[2]


def test_reduction_result_is_frozen_and_readable() -> None:
    r = foc.reduce_h2(foc.fotf(_EX9), 0, 1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.delay = 1.0  # type: ignore[misc]
    text = repr(r)
    assert text.startswith("ReductionResult(model=tf(")
    assert "h2_error=" in text and "success=True" in text
    assert isinstance(r, foc.ReductionResult)


# -- bad input --------------------------------------------------------------------


def test_reduce_h2_rejects_nb() -> None:
    with pytest.raises(ValueError, match="nb must be >= 0"):
        foc.reduce_h2(_EX9, -1, 2)
    with pytest.raises(ValueError, match="nb must be < na"):
        foc.reduce_h2(_EX9, 2, 2)


def test_reduce_h2_rejects_na() -> None:
    with pytest.raises(ValueError, match="na must be >= 1"):
        foc.reduce_h2(_EX9, 0, 0)


def test_reduce_h2_rejects_criterion() -> None:
    with pytest.raises(ValueError, match="criterion must be one of 'h2', 'step'"):
        foc.reduce_h2(_EX9, 0, 1, criterion="ise")


def test_reduce_h2_rejects_sys() -> None:
    with pytest.raises(TypeError, match="sys must be an FOTF"):
        foc.reduce_h2(None, 0, 1)
    with pytest.raises(ValueError, match="continuous"):
        foc.reduce_h2(control.tf([1], [1, 0.5], 0.1), 0, 1)


def test_reduce_h2_rejects_infinite_criterion() -> None:
    with pytest.raises(ValueError, match="finite DC gain"):
        foc.reduce_h2("1/(s^1.5+s)", 0, 1)
    with pytest.raises(ValueError, match=r"relative order > 0\.5"):
        foc.reduce_h2("1/(s^0.4+1)", 0, 1)


def test_reduce_h2_rejects_omega_range() -> None:
    with pytest.raises(ValueError, match="omega_range must span"):
        foc.reduce_h2(_EX9, 0, 1, omega_range=(1.0, 2.0))
    with pytest.raises(ValueError, match=r"omega_range\[0\] must be > 0"):
        foc.reduce_h2(_EX9, 0, 1, omega_range=(0.0, 2.0))


def test_reduce_h2_rejects_delay_flag() -> None:
    with pytest.raises(TypeError, match="delay must be a bool"):
        foc.reduce_h2(_EX9, 0, 1, delay=1.5)  # type: ignore[arg-type]
