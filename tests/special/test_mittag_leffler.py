"""Tests of focontrol.special.mittag_leffler (Book §13.1.1, eqs. (13.1)-(13.10)).

Accuracy target (issue 2): |error| <= 1e-13 |E| + 1e-15 against mpmath at 40
digits (``tests/special/test_ml_reference.py``: series at raised precision or
Hankel-keyhole quadrature, cross-checked there), for alpha in [0.1, 2.5], beta
in {alpha, 0.5, 1, 2}, gamma in {0.5, 1, 2, 3}, real z in [-60, 10], complex
|z| <= 50 on all rays. The default run uses a representative grid; the dense
sweep is marked slow.
"""

from __future__ import annotations

import cmath
import math
import warnings

import mpmath as mp
import numpy as np
import pytest
from scipy import special as sc

import focontrol
from focontrol import AccuracyWarning, NumericalError
from focontrol.special import mittag_leffler, mittag_leffler_deriv
from focontrol.special import mittag_leffler as ml_mod_fn

from .test_ml_reference import DPS, affordable, ml_ref, ref_series

RTOL = 1e-13
ATOL = 1e-15


def _check(z: complex, got: complex, ref: complex, label: str) -> None:
    if math.isinf(abs(ref)):
        assert math.isinf(abs(got)), f"{label}: expected overflow, got {got}"
        return
    err = abs(got - ref)
    assert err <= RTOL * abs(ref) + ATOL, f"{label} z={z}: got {got!r} ref {ref!r} err {err:.2e}"


def _grid_real(alpha: float) -> list[float]:
    return [-60.0, -23.7, -7.3, -2.2, -0.6, 0.45, 1.9, 5.5, 10.0]


def _grid_complex(radii: list[float], nray: int) -> list[complex]:
    return [
        r * complex(math.cos(t), math.sin(t))
        for r in radii
        for t in (2 * math.pi * k / nray + 0.1 for k in range(nray))
    ]


def _cases_default() -> list[tuple[complex, float, float, float, bool]]:
    out: list[tuple[complex, float, float, float, bool]] = []
    # real axis, two-parameter
    for alpha in (0.1, 0.45, 0.8, 1.0, 1.5, 2.5):
        for beta in sorted({alpha, 0.5, 1.0, 2.0}):
            for z in _grid_real(alpha):
                if affordable(z, alpha, beta) and abs(z) ** (1 / alpha) < 200:
                    out.append((z, alpha, beta, 1.0, True))
    # three-parameter on the real axis
    for alpha in (0.3, 0.9, 1.6, 2.5):
        for gamma in (0.5, 2.0, 3.0):
            for beta in (alpha, 1.0):
                for z in (-60.0, -11.0, -1.5, 2.5, 10.0):
                    if affordable(z, alpha, beta, gamma) and abs(z) ** (1 / alpha) < 200:
                        out.append((z, alpha, beta, gamma, True))
    # complex plane, all rays
    for alpha, radii in ((0.5, [2.0, 8.0]), (0.9, [3.0, 20.0]), (1.7, [5.0, 50.0]), (2.5, [50.0])):
        for gamma in (1.0, 0.5, 2.0):
            beta = {1.0: 1.0, 0.5: 2.0, 2.0: alpha}[gamma]
            for z in _grid_complex(radii, 8):
                if affordable(z, alpha, beta, gamma):
                    out.append((z, alpha, beta, gamma, False))
    return out


_DEFAULT = _cases_default()


@pytest.mark.parametrize("alpha", sorted({c[1] for c in _DEFAULT}))
def test_mittag_leffler_matches_mpmath(alpha: float) -> None:
    cases = [c for c in _DEFAULT if c[1] == alpha]
    for z, a, b, g, real in cases:
        ref = ml_ref(z, a, b, g)
        got = mittag_leffler(z.real if real else z, a, b, g)
        _check(z, complex(got), ref, f"E^{g}_{a},{b}")


@pytest.mark.parametrize(
    ("z", "alpha", "beta"),
    [
        pytest.param(-60.0, 0.6, 1.0, id="bench-axis-alpha0.6"),
        pytest.param(-45.0, 0.3, 2.0, id="small-alpha-far"),
        pytest.param(-60.0, 0.1, 0.1, id="alpha0.1-far"),
        pytest.param(-30.0 + 10.0j, 0.7, 0.5, id="complex-no-poles"),
    ],
)
def test_mittag_leffler_far_field_quadrature_reference(
    z: complex, alpha: float, beta: float
) -> None:
    """Points where only the keyhole quadrature reference is affordable."""
    ref = ml_ref(z, alpha, beta)
    got = mittag_leffler(z, alpha, beta)
    _check(z, complex(got), ref, "far field")


# ---------------------------------------------------------------------------
# closed forms (dense, no mpmath)
# ---------------------------------------------------------------------------


def test_mittag_leffler_alpha1_is_exp() -> None:
    z = np.concatenate([np.linspace(-60, 10, 701), [0.0]])
    np.testing.assert_allclose(mittag_leffler(z, 1.0), np.exp(z), rtol=1e-15, atol=0)
    zc = 30 * np.exp(1j * np.linspace(0, 2 * np.pi, 97))
    np.testing.assert_allclose(mittag_leffler(zc, 1.0), np.exp(zc), rtol=1e-15)


def test_mittag_leffler_alpha2_is_cos() -> None:
    """E_2(-z^2) = cos z (Book §2.2.1: alpha = 2 is undamped oscillation)."""
    x = np.linspace(0.0, math.sqrt(60.0), 801)
    got = mittag_leffler(-(x**2), 2.0)
    err = np.abs(got - np.cos(x))
    assert np.all(err <= RTOL * np.abs(np.cos(x)) + ATOL), err.max()
    zc = np.sqrt(20.0) * np.exp(1j * np.linspace(0.05, 2 * np.pi, 61))
    got_c = mittag_leffler(-(zc**2), 2.0)
    ref_c = np.cos(zc)
    assert np.all(np.abs(got_c - ref_c) <= RTOL * np.abs(ref_c) + 1e-14)


def test_mittag_leffler_half_is_erfcx() -> None:
    """E_{1/2}(-x) = erfcx(x) (Book eq. (3.71), spec ch01-03 §1.27)."""
    x = np.linspace(0.0, 60.0, 3001)
    got = mittag_leffler(-x, 0.5)
    ref = sc.erfcx(x)
    err = np.abs(got - ref)
    assert np.all(err <= RTOL * np.abs(ref) + ATOL), (err / ref).max()


def test_mittag_leffler_1_2_is_expm1_over_z() -> None:
    """E_{1,2}(z) = (e^z - 1)/z."""
    z = np.linspace(-60, 10, 1401)
    z = z[z != 0]
    ref = np.expm1(z) / z
    got = mittag_leffler(z, 1.0, 2.0)
    assert np.all(np.abs(got - ref) <= RTOL * np.abs(ref) + ATOL)


@pytest.mark.parametrize(
    ("z", "alpha", "beta"),
    [
        (cmath.exp(1j * math.pi / 4), 0.25, -1.0),
        (0.9, 0.5, -2.0),
        (-0.8 + 0.3j, 0.25, -1.0),
        (2.5, 1.5, -4.5),
        (-2.0, 1.5, -4.5),
    ],
)
def test_mittag_leffler_series_does_not_stop_at_a_zero_of_rgamma(
    z: complex, alpha: float, beta: float
) -> None:
    """1/Gamma(alpha k + beta) = 0 for some k > 2 once ended the small-|z| series there
    (E_{0.25,-1}(e^{i pi/4}) was 0.8 off)."""
    ref = ml_ref(z, alpha, beta)
    got = mittag_leffler(z if isinstance(z, complex) else float(z), alpha, beta)
    _check(z, complex(got), ref, f"E_{alpha},{beta}")


@pytest.mark.parametrize(
    ("z", "alpha", "beta", "gamma"),
    [
        pytest.param(cmath.exp(1j * math.pi / 4), 0.25, 1.0, 3.0, id="issue-0.25-on-ray"),
        pytest.param(-3.0, 1.0, 1.0, 3.0, id="issue-alpha1-axis"),
        pytest.param(1j, 0.5, 1.0, 3.0, id="issue-0.5-on-ray"),
        pytest.param(-3.2, 1.0, 1.0, 3.0, id="sweep-alpha1-axis"),
        pytest.param(-6.6, 1.0, 0.5, 2.0, id="alpha1-axis-gamma2"),
        pytest.param(4.0 * cmath.exp(0.9j * math.pi), 0.9, 1.0, 3.0, id="0.9-on-ray"),
        pytest.param(1.5 * cmath.exp(-0.45j * math.pi), 0.45, 0.45, 2.0, id="0.45-lower-ray"),
    ],
)
def test_mittag_leffler_gamma_above_one_on_the_cut_rays(
    z: complex, alpha: float, beta: float, gamma: float
) -> None:
    """Issue 10 item 7: a pole of order gamma > 1 on the branch cut (arg z = +-alpha pi)
    gave 4e-13 relative (E^3_{0.25,1}(e^{i pi/4}), E^3_{1,1}(-3), E^3_{0.5,1}(i))."""
    ref = ml_ref(z, alpha, beta, gamma)
    got = mittag_leffler(z if isinstance(z, complex) else float(z), alpha, beta, gamma)
    _check(z, complex(got), ref, f"E^{gamma}_{alpha},{beta}")


@pytest.mark.parametrize(
    ("radius", "offset", "ray", "alpha", "beta", "gamma"),
    [
        # z = radius exp(i ray (alpha pi + offset)); ids: error before the fix / target
        pytest.param(15.0, -0.02, 1, 0.75, 0.5, 3.0, id="252x"),
        pytest.param(15.0, -0.05, -1, 0.75, 0.75, 3.0, id="44x-lower-ray"),
        pytest.param(15.0, -0.02, -1, 0.75, 0.5, 2.5, id="53x-gamma-2.5"),
        pytest.param(4.0, -1e-6, 1, 0.45, 2.0, 1.5, id="2.2x-gamma-1.5"),
        pytest.param(15.0, 0.01, 1, 1.0, 0.5, 3.0, id="6.3x-alpha1-below-axis"),
        pytest.param(4.0, 1e-6, 1, 0.75, 0.5, 2.5, id="3.9x-beyond-ray"),
        pytest.param(1.0, 0.01, 1, 0.25, 1.0, 3.0, id="2.4x-beyond-ray"),
        # small alpha: (1 - z s^-alpha)^-gamma stays large far along the contour
        pytest.param(1.9, 0.058, -1, 0.15, -0.5, 3.5, id="3.9x-small-alpha-tail"),
    ],
)
def test_mittag_leffler_gamma_above_one_next_to_the_cut_rays(
    radius: float, offset: float, ray: int, alpha: float, beta: float, gamma: float
) -> None:
    """Issue 10 item 7: just off the rays (a root with small phi on either side of
    the cut) the contour's bounds admitted no contour to the right of the pole /
    branch point of order gamma and the one to its left failed its target."""
    z = radius * cmath.exp(1j * ray * (alpha * math.pi + offset))
    ref = ml_ref(z, alpha, beta, gamma)
    _check(z, complex(mittag_leffler(z, alpha, beta, gamma)), ref, f"E^{gamma}_{alpha},{beta}")


def test_mittag_leffler_next_to_the_cut_vectorised() -> None:
    """One array across both rays arg z = +-0.75 pi at |z| = 15 (values ~1e-4)."""
    offsets = (-0.1, -0.05, -0.02, -0.01, -1e-3, 0.0, 1e-3, 0.01, 0.05)
    z = np.array([15.0 * cmath.exp(1j * (0.75 * math.pi + d)) for d in offsets])
    z = np.concatenate([z, z.conj()])
    got = mittag_leffler(z, 0.75, 0.5, 3.0)
    for zi, gi in zip(z, got, strict=True):
        _check(zi, complex(gi), ml_ref(complex(zi), 0.75, 0.5, 3.0), "E^3_0.75,0.5")


def test_mittag_leffler_branch_arc_far_right_is_finite() -> None:
    """Non-integer gamma, Re s_j ~ 480: the moved-cut integral overflowed next to the
    branch point and the result was a silent NaN (the value is ~5e218)."""
    z, alpha, beta, gamma = 12.0 - 1.0j, 0.4, 1.0, 2.5
    ref = complex(ref_series(z, alpha, beta, gamma))
    got = complex(mittag_leffler(z, alpha, beta, gamma))
    cond = abs(z) ** (1.0 / alpha) * 2.3e-16  # phase of e^(s_j)
    assert abs(got - ref) <= (RTOL + 4 * cond) * abs(ref), (got, ref)


def test_mittag_leffler_recurrence_in_beta() -> None:
    """E_{a,b}(z) = 1/Gamma(b) + z E_{a,a+b}(z) (series identity), dense in z."""
    z = np.linspace(-40, 8, 241)
    for a, b in ((0.35, 0.7), (1.3, 1.0), (2.2, -0.4)):
        lhs = mittag_leffler(z, a, b)
        rhs = sc.rgamma(b) + z * mittag_leffler(z, a, a + b)
        scale = np.abs(lhs) + np.abs(z * mittag_leffler(z, a, a + b))
        assert np.all(np.abs(lhs - rhs) <= 3e-14 * scale + 1e-15)


# ---------------------------------------------------------------------------
# derivatives
# ---------------------------------------------------------------------------


def _deriv_series(z: complex, alpha: float, beta: float, k: int) -> complex:
    """Book eq. (13.10) at high precision (precision raised for cancellation)."""
    extra = int(abs(z) ** (1.0 / alpha) / 2.3) + 30
    with mp.workdps(DPS + extra):
        zz, a, b = mp.mpmathify(z), mp.mpf(alpha), mp.mpf(beta)
        total = mp.mpf(0)
        j = 0
        while True:
            term = mp.factorial(j + k) / mp.factorial(j) * mp.rgamma(a * (j + k) + b)
            term *= zz**j
            total += term
            if j > 20 + 3 * abs(z) ** (1.0 / alpha) / alpha and abs(term) < mp.mpf(10) ** (
                -DPS - 5
            ) * abs(total):
                break
            j += 1
        return complex(total)


@pytest.mark.parametrize(
    ("alpha", "beta", "k"),
    [(0.5, 1.0, 1), (0.8, 0.8, 2), (1.4, 2.0, 1), (2.3, 1.0, 3), (0.3, 0.5, 1), (1.0, 1.0, 2)],
)
def test_mittag_leffler_deriv_matches_series_13_10(alpha: float, beta: float, k: int) -> None:
    for z in (-3.5, -1.2, 0.0, 0.7, 2.1, 1.5 - 2j):
        ref = _deriv_series(z, alpha, beta, k)
        got = complex(mittag_leffler_deriv(z, alpha, beta, k))
        _check(z, got, ref, f"d^{k} E_{alpha},{beta}")


@pytest.mark.parametrize(("alpha", "beta"), [(0.6, 1.0), (1.5, 0.5), (2.5, 2.0)])
def test_mittag_leffler_deriv_matches_mpmath_finite_difference(alpha: float, beta: float) -> None:
    """First derivative against mpmath's finite differences of the series reference."""
    for z in (-25.0, -6.0, 3.0):
        with mp.workdps(DPS):
            ref = mp.diff(lambda x: ref_series(x, alpha, beta).real, mp.mpf(z))
        got = mittag_leffler_deriv(z, alpha, beta, 1)
        assert abs(got - float(ref)) <= RTOL * abs(float(ref)) + ATOL, (z, got, ref)


def test_mittag_leffler_deriv_k0_and_exp() -> None:
    z = np.linspace(-20, 5, 51)
    np.testing.assert_allclose(mittag_leffler_deriv(z, 0.7, 1.2, 0), mittag_leffler(z, 0.7, 1.2))
    # alpha = 1, z < 0 puts a pole of order k + 1 on the branch cut (arg z = alpha pi);
    # E^{k+1}_{1,k+1}(z) = exp(z) / k! in closed form keeps relative accuracy at the tiny
    # values (was 1.4e-10 relative at z = -20 for k = 1, 1e-11 for k = 4)
    for k, rtol in ((1, 4e-15), (2, 4e-15), (4, 4e-15)):
        got = mittag_leffler_deriv(z, 1.0, 1.0, k)
        np.testing.assert_allclose(got, np.exp(z), rtol=rtol, atol=0.0)


def test_mittag_leffler_deriv_large_axis() -> None:
    """d/dz E_a(z) = E_{a,a}(z)/a on the negative axis (alpha*d/dz E_a = E_{a,a})."""
    z = -np.linspace(0.5, 60, 300)
    for a in (0.4, 0.9, 1.8):
        lhs = a * mittag_leffler_deriv(z, a, 1.0, 1)
        rhs = mittag_leffler(z, a, a)
        assert np.all(np.abs(lhs - rhs) <= 1e-13 * np.abs(rhs) + 2e-15)


# ---------------------------------------------------------------------------
# behaviour
# ---------------------------------------------------------------------------


def test_mittag_leffler_types_and_shapes() -> None:
    assert isinstance(mittag_leffler(-1.0, 0.5), float)
    assert isinstance(mittag_leffler(-1.0 + 0j, 0.5), complex)
    assert isinstance(mittag_leffler(2, 0.5), float)
    z = np.linspace(-5, 5, 12).reshape(3, 4)
    out = mittag_leffler(z, 0.7)
    assert out.shape == (3, 4) and out.dtype == np.float64
    outc = mittag_leffler(z + 1j, 0.7)
    assert outc.dtype == np.complex128
    assert mittag_leffler(np.array([]), 0.7).shape == (0,)
    assert mittag_leffler_deriv(np.zeros((0, 2)), 0.7).shape == (0, 2)
    assert focontrol.mittag_leffler is ml_mod_fn


def test_mittag_leffler_nan_only_at_its_position() -> None:
    z = np.array([-3.0, np.nan, 2.0])
    out = mittag_leffler(z, 0.8, 1.0)
    assert np.isnan(out[1]) and np.isfinite(out[[0, 2]]).all()
    outc = mittag_leffler(np.array([1j, complex(np.nan, 0.0)]), 1.3, 1.0, 0.5)
    assert np.isnan(outc[1]) and np.isfinite(outc[0])


def test_mittag_leffler_at_zero_and_gamma_poles() -> None:
    for beta in (1.0, 2.5, 0.0, -1.0, -2.0, -0.5):
        assert mittag_leffler(0.0, 0.7, beta) == pytest.approx(sc.rgamma(beta), abs=1e-300)
    # beta = 0: E_{a,0}(z) = z E_{a,a}(z) exactly, no division by Gamma(0)
    z = np.linspace(-30, 5, 36)
    np.testing.assert_allclose(
        mittag_leffler(z, 0.6, 0.0), z * mittag_leffler(z, 0.6, 0.6), rtol=1e-13, atol=1e-15
    )


def test_mittag_leffler_conjugate_symmetry() -> None:
    z = 7.0 * np.exp(1j * np.linspace(0.1, 3.0, 9))
    for a, b, g in ((0.6, 1.0, 1.0), (1.7, 0.5, 0.5), (2.4, 2.0, 3.0)):
        np.testing.assert_allclose(
            mittag_leffler(np.conj(z), a, b, g), np.conj(mittag_leffler(z, a, b, g)), rtol=1e-13
        )


def test_mittag_leffler_overflow_gives_inf() -> None:
    assert mittag_leffler(10.0, 0.1) == math.inf
    assert mittag_leffler(np.inf, 0.5) == math.inf
    assert mittag_leffler(-np.inf, 0.5) == 0.0


def test_mittag_leffler_infinite_without_limit_raises() -> None:
    with pytest.raises(NumericalError, match="no limit"):
        mittag_leffler(-np.inf, 2.5)


def test_mittag_leffler_node_budget_warns(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from focontrol.special._ml_opc import OpcSettings

    mod = sys.modules["focontrol.special.mittag_leffler"]

    monkeypatch.setattr(mod, "_OPC", OpcSettings(max_nodes=12))
    with pytest.warns(AccuracyWarning, match="tolerance"):
        mod.mittag_leffler(np.array([-20.0, -30.0]), 0.6)


# ---------------------------------------------------------------------------
# bad input
# ---------------------------------------------------------------------------


def test_mittag_leffler_rejects_alpha() -> None:
    with pytest.raises(ValueError, match="alpha must be > 0"):
        mittag_leffler(1.0, 0.0)
    with pytest.raises(ValueError, match="alpha must be finite"):
        mittag_leffler(1.0, math.nan)
    with pytest.raises(TypeError, match="alpha must be a real number"):
        mittag_leffler(1.0, 1j)  # type: ignore[arg-type]


def test_mittag_leffler_rejects_beta() -> None:
    with pytest.raises(ValueError, match="beta must be finite"):
        mittag_leffler(1.0, 0.5, math.inf)
    with pytest.raises(TypeError, match="beta must be a real number"):
        mittag_leffler(1.0, 0.5, "1")  # type: ignore[arg-type]


def test_mittag_leffler_rejects_gamma() -> None:
    with pytest.raises(ValueError, match="gamma must be > 0"):
        mittag_leffler(1.0, 0.5, 1.0, -1.0)


def test_mittag_leffler_rejects_z() -> None:
    with pytest.raises(TypeError, match="z must be"):
        mittag_leffler("abc", 0.5)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="z must be"):
        mittag_leffler(True, 0.5)  # type: ignore[arg-type]


def test_mittag_leffler_deriv_rejects_k() -> None:
    with pytest.raises(ValueError, match="k must be >= 0"):
        mittag_leffler_deriv(1.0, 0.5, 1.0, -1)
    with pytest.raises(TypeError, match="k must be an integer"):
        mittag_leffler_deriv(1.0, 0.5, 1.0, 1.0)  # type: ignore[arg-type]


def test_mittag_leffler_deriv_rejects_alpha() -> None:
    with pytest.raises(ValueError, match="alpha must be > 0"):
        mittag_leffler_deriv(1.0, -0.5)


# ---------------------------------------------------------------------------
# dense sweep (slow)
# ---------------------------------------------------------------------------


def _cases_dense() -> list[tuple[complex, float, float, float, bool]]:
    out: list[tuple[complex, float, float, float, bool]] = []
    zs_real = [-60, -44.1, -31.3, -20, -12.5, -6.6, -3.2, -1.1, -0.3, 0.3, 0.9, 1.7, 4.2, 7.0, 10]
    for alpha in (0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9, 1.0, 1.15, 1.3, 1.5, 1.7, 2.0, 2.25, 2.5):
        for beta in sorted({alpha, 0.5, 1.0, 2.0}):
            for gamma in (1.0, 0.5, 2.0, 3.0):
                for z in zs_real:
                    if affordable(z, alpha, beta, gamma) and abs(z) ** (1 / alpha) < 400:
                        out.append((float(z), alpha, beta, gamma, True))
                for z in _grid_complex([0.7, 4.0, 15.0, 50.0], 12):
                    if affordable(z, alpha, beta, gamma) and abs(z) ** (1 / alpha) < 400:
                        out.append((z, alpha, beta, gamma, False))
    return out


@pytest.mark.slow
def test_mittag_leffler_dense_sweep() -> None:
    failures = []
    unreferenced = []
    cases = _cases_dense()
    for z, a, b, g, real in cases:
        try:
            ref = ml_ref(z, a, b, g)
        except RuntimeError:  # the mpmath reference quadrature itself did not converge
            unreferenced.append((z, a, b, g))
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            got = complex(mittag_leffler(z.real if real else z, a, b, g))
        if math.isinf(abs(ref)):
            if not math.isinf(abs(got)):
                failures.append((z, a, b, g, got, ref))
            continue
        tol = RTOL * abs(ref) + ATOL
        if abs(got - ref) > tol:
            failures.append((z, a, b, g, got, ref))
    assert not failures, failures[:10]
    assert len(unreferenced) <= 0.02 * len(cases), unreferenced[:10]


def _cases_near_cut() -> list[tuple[complex, float, float, float]]:
    """gamma > 1 on and next to the ray arg z = alpha pi (the lower ray by conjugation)."""
    out: list[tuple[complex, float, float, float]] = []
    offsets = (0.0, 1e-6, -1e-6, 1e-3, -1e-3, 0.01, -0.01, 0.02, -0.02, 0.05, -0.05, 0.1, -0.1)
    offsets += (0.2, -0.2)
    for alpha in (0.2, 0.25, 0.45, 0.5, 0.75, 0.9, 1.0, 1.3, 1.5):
        for beta in sorted({alpha, 0.5, 1.0, 2.0}):
            for gamma in (1.5, 2.0, 2.5, 3.0):
                for radius in (1.0, 4.0, 15.0):
                    if radius ** (1 / alpha) >= 150:
                        continue
                    for d in offsets:
                        z = radius * cmath.exp(1j * (alpha * math.pi + d))
                        if alpha == 1.0 and d == 0.0:
                            z = complex(-radius, 0.0)
                        out.append((z, alpha, beta, gamma))
    return out


@pytest.mark.slow
def test_mittag_leffler_gamma_above_one_near_cut_sweep() -> None:
    """Issue 10 item 7: both rays, 9444 points (was 336 above the target, up to 252x)."""
    failures = []
    for z, a, b, g in _cases_near_cut():
        ref = ml_ref(z, a, b, g)
        pairs = [(z, ref)] if z.imag == 0 else [(z, ref), (z.conjugate(), ref.conjugate())]
        for zz, rr in pairs:
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                got = complex(mittag_leffler(zz.real if zz.imag == 0 else zz, a, b, g))
            if not abs(got - rr) <= RTOL * abs(rr) + ATOL:
                failures.append((zz, a, b, g, got, rr))
    assert not failures, failures[:10]


def test_series_of_huge_alpha_stops_at_the_underflow() -> None:
    # every 1/Gamma(alpha k + beta), k >= 1, underflows: the series is 1/Gamma(beta)
    # (once the coefficient loop ran until radius**k raised OverflowError)
    z = np.array([-0.5, 0.3, 0.9j])
    np.testing.assert_allclose(mittag_leffler(z, 1e5), 1.0, rtol=1e-15)
    np.testing.assert_allclose(mittag_leffler(z, 1e5, 2.0), 1.0, rtol=1e-15)
