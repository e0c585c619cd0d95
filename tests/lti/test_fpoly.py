"""Tests of focontrol.lti.fpoly: canonical form, evaluation, algebra (Book §2.3.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings

from focontrol.lti import FPoly

from .strategies import S_POINTS, fpolys


def _ref(p: list[tuple[float, float, float]], s: np.ndarray) -> np.ndarray:
    """Closed-form evaluation sum c exp(a Log s) exp(-d s) (principal branch)."""
    s = np.asarray(s, dtype=complex)
    return sum(c * np.exp(a * np.log(s)) * np.exp(-d * s) for c, a, d in p)


def test_fpoly_canonical_sort_merge_drop() -> None:
    p = FPoly([0.5, 1.0, 0.8, 0.0, 2.0], [0.9, 0.0, 2.2, 5.0, 0.0])
    assert p.orders.tolist() == [2.2, 0.9, 0.0]
    assert p.coeffs.tolist() == [0.8, 0.5, 3.0]
    assert repr(p) == "0.8s^2.2 + 0.5s^0.9 + 3"


def test_fpoly_merges_float_orders_with_tolerance() -> None:
    # MATLAB polyuniq compares with ==, so 0.1+0.2 and 0.3 stay apart (docs/errata.md E13.18)
    p = FPoly([1.0, 2.0], [0.1 + 0.2, 0.3])
    assert p.nterms == 1
    assert p.coeffs[0] == 3.0


def test_fpoly_snaps_near_integer_orders() -> None:
    p = FPoly([1.0], [0.1 * 3 * 10 / 3])  # 1.0000000000000002
    assert p.orders[0] == 1.0
    assert p.is_integer_order()


def test_fpoly_drops_cancellation_residue() -> None:
    p = FPoly([0.1 + 0.2, -0.3], [1.0, 1.0])  # residue 5.6e-17
    assert p.is_zero()
    assert repr(p) == "0"


def test_fpoly_sorts_delay_groups() -> None:
    p = FPoly([1.0, 2.0, 3.0, 4.0], [1.0, 0.0, 1.0, 2.0], [0.5, 0.0, 0.0, 0.5])
    assert p.delays.tolist() == [0.0, 0.0, 0.5, 0.5]
    assert p.orders.tolist() == [1.0, 0.0, 2.0, 1.0]
    assert repr(p) == "3s + 2 + (4s^2 + s)*exp(-0.5s)"
    assert p.has_delays() and p.min_delay == 0.0


def test_fpoly_call_matches_closed_form() -> None:
    terms = [(0.8, 2.2, 0.0), (0.5, 0.9, 0.0), (1.0, 0.0, 0.0), (-0.3, 1.5, 0.7)]
    p = FPoly(*zip(*terms, strict=True))
    np.testing.assert_allclose(p(S_POINTS), _ref(terms, S_POINTS), rtol=1e-14)


def test_fpoly_call_principal_branch_on_negative_axis() -> None:
    p = FPoly([1.0], [0.5])
    # arg s = pi for s = -1 whatever the sign of the zero imaginary part (docs/conventions.md)
    assert p(complex(-1.0, -0.0)) == pytest.approx(1j, abs=1e-15)
    assert p(-4.0) == pytest.approx(2j, abs=1e-15)


def test_fpoly_call_at_zero() -> None:
    assert FPoly([2.0, 3.0], [0.5, 0.0])(0.0) == 3.0
    assert FPoly([1.0], [-0.5])(0.0) == complex(math.inf, 0.0)


def test_fpoly_call_integer_orders_exact() -> None:
    p = FPoly([1.0, -3.0, 2.0], [2.0, 1.0, 0.0])
    s = np.array([1.0, 2.0, -1.0, 1j])
    np.testing.assert_array_equal(p(s), s**2 - 3 * s + 2)


def test_fpoly_call_shapes() -> None:
    p = FPoly([1.0], [0.5])
    assert isinstance(p(2.0), complex)
    assert p(np.ones((2, 3))).shape == (2, 3)


@settings(max_examples=60, deadline=None)
@given(fpolys(delays=True), fpolys(delays=True))
def test_fpoly_mul_add_pointwise(p: FPoly, q: FPoly) -> None:
    ps, qs = p(S_POINTS), q(S_POINTS)
    scale = (np.abs(ps) + 1) * (np.abs(qs) + 1)
    assert np.all(np.abs((p * q)(S_POINTS) - ps * qs) <= 1e-12 * scale * 100)
    assert np.all(np.abs((p + q)(S_POINTS) - (ps + qs)) <= 1e-12 * scale * 100)
    assert np.all(np.abs((p - q)(S_POINTS) - (ps - qs)) <= 1e-12 * scale * 100)


@settings(max_examples=40, deadline=None)
@given(fpolys(delays=True))
def test_fpoly_to_dict_roundtrip(p: FPoly) -> None:
    assert FPoly.from_dict(p.to_dict()) == p


def test_fpoly_pow_binomial() -> None:
    p = FPoly([1.0, 1.0], [0.5, 0.0]) ** 3
    assert p == FPoly([1.0, 3.0, 3.0, 1.0], [1.5, 1.0, 0.5, 0.0])


def test_fpoly_derivative_matches_finite_difference() -> None:
    p = FPoly([0.8, 0.5, 1.0, -0.3], [2.2, 0.9, 0.0, 1.5], [0.0, 0.0, 0.0, 0.7])
    s = np.array([0.7 + 0.4j, 2.0 + 1.0j])
    h = 1e-6
    fd = (p(s + h) - p(s - h)) / (2 * h)
    np.testing.assert_allclose(p.derivative()(s), fd, rtol=1e-8)


def test_fpoly_shift_and_scale() -> None:
    p = FPoly([1.0, 2.0], [1.0, 0.0])
    assert p.shift(0.5, 0.2) == FPoly([1.0, 2.0], [1.5, 0.5], [0.2, 0.2])
    assert p.scale(2.0) == FPoly([2.0, 4.0], [1.0, 0.0])


def test_fpoly_isclose() -> None:
    p = FPoly([1.0, 2.0], [1.0, 0.0])
    assert p.isclose(FPoly([1.0 + 1e-13, 2.0], [1.0, 0.0]))
    assert not p.isclose(FPoly([1.1, 2.0], [1.0, 0.0]))


def test_fpoly_is_immutable() -> None:
    p = FPoly([1.0], [1.0])
    with pytest.raises(AttributeError):
        p.x = 1  # type: ignore[attr-defined]
    with pytest.raises(ValueError):
        p.coeffs[0] = 2.0


def test_fpoly_operators_return_notimplemented_for_unknown_types() -> None:
    p = FPoly([1.0], [1.0])
    with pytest.raises(TypeError):
        p + "a"  # type: ignore[operator]
    with pytest.raises(TypeError):
        p * [1, 2]  # type: ignore[operator]


def test_fpoly_latex() -> None:
    assert FPoly([0.8, 1.0], [2.2, 0.0])._repr_latex_() == "$0.8 s^{2.2} + 1$"


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"coeffs": [1.0, math.nan], "orders": [1.0, 0.0]}, "coeffs"),
        ({"coeffs": [math.inf], "orders": [1.0]}, "coeffs"),
        ({"coeffs": ["a"], "orders": [1.0]}, "coeffs"),
        ({"coeffs": [[1.0, 2.0]], "orders": [[1.0, 0.0]]}, "coeffs"),
    ],
)
def test_fpoly_rejects_coeffs(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises((ValueError, TypeError), match=match):
        FPoly(**kwargs)  # type: ignore[arg-type]


def test_fpoly_rejects_orders() -> None:
    with pytest.raises(ValueError, match="orders"):
        FPoly([1.0], [math.nan])
    with pytest.raises(ValueError, match="coeffs and orders must have the same length"):
        FPoly([1.0, 2.0], [1.0])


def test_fpoly_rejects_delays() -> None:
    with pytest.raises(ValueError, match="delays must be >= 0"):
        FPoly([1.0], [1.0], [-0.5])
    with pytest.raises(ValueError, match="delays"):
        FPoly([1.0], [1.0], [math.nan])
    with pytest.raises(ValueError, match="delays must have the same length"):
        FPoly([1.0], [1.0], [0.1, 0.2])


def test_fpoly_call_rejects_s() -> None:
    with pytest.raises(ValueError, match="s must contain only finite values"):
        FPoly([1.0], [1.0])(math.nan)
    with pytest.raises(TypeError, match="s must be numeric"):
        FPoly([1.0], [1.0])("x")  # type: ignore[call-overload]


def test_fpoly_pow_rejects_n() -> None:
    with pytest.raises(ValueError, match="non-negative integer"):
        FPoly([1.0], [1.0]) ** -1
    with pytest.raises(TypeError):
        FPoly([1.0], [1.0]) ** 0.5  # type: ignore[operator]


def test_fpoly_from_dict_rejects_data() -> None:
    with pytest.raises(TypeError, match="data must be a dict"):
        FPoly.from_dict([1, 2])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="orders"):
        FPoly.from_dict({"coeffs": [1.0]})
