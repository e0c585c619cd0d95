"""Tests of focontrol.approximate, and the contract suite of every s**alpha method.

The contract (STYLE §5, after sklearn's ``check_estimator``): every continuous
approximation is a continuous ``control.TransferFunction`` that is stable,
minimum phase where it should be, and meets its documented band error
against the exact (j omega)**alpha.
"""

from __future__ import annotations

from collections.abc import Callable

import control
import numpy as np
import pytest

import focontrol as foc
from focontrol.approx.approximate import _METHODS
from tests.approx._helpers import ratio_errors


def _err(H: object, G: Callable, w: np.ndarray) -> tuple[float, float]:
    return ratio_errors(H(1j * w) / G(1j * w))  # type: ignore[operator]


# -- contract suite over all s**alpha methods ------------------------------------
# (name, builder(alpha), band where the documented bound holds, dB, deg,
#  zero at the origin allowed)
_CONTRACT = [
    ("oustaloup", lambda a: foc.oustaloup(a, 1e-3, 1e3, 6), (1e-2, 1e2), 0.25, 6.0, False),
    ("oustaloup-defaults", lambda a: foc.oustaloup(a), (1e-2, 1e2), 0.5, 5.8, False),
    ("oustaloup_refined", lambda a: foc.oustaloup_refined(a), (1e-3, 1e3), 1.22, 6.45, True),
    ("cfe-center", lambda a: foc.cfe(a, 2.0, 4), (0.154, 25.8), 0.5, 5.0, False),
    ("cfe-high", lambda a: foc.cfe(a, 2.0, 8, kind="high"), (22.6, 95), 0.5, 5.0, False),
    ("cfe-low", lambda a: foc.cfe(a, 2.0, 8, kind="low"), (0.044, 0.178), 0.5, 5.0, False),
    ("matsuda", lambda a: foc.matsuda(a, 0.1, 10, 4), (0.1, 10), 0.2, 1.0, False),
    ("matsuda-2/decade", lambda a: foc.matsuda(a, 1e-3, 1e3, 12), (1e-2, 1e2), 0.014, 0.08, False),
    ("charef-as-s^a", None, (10.0, 1e3), 0.95, 5.2, False),
]


def _charef_as_power(a: float) -> control.TransferFunction:
    # s**a = p**a (1 + s/p)**a (1 - p/s ...) ~ p**a (1 + s/p)**a for omega >> p
    p = 0.01
    return p**a * foc.charef(a, p, 1e3, max_error_db=1.0)


@pytest.mark.parametrize(
    ("name", "build", "band", "mag_db", "phase_deg", "zero_at_origin"),
    _CONTRACT,
    ids=[c[0] for c in _CONTRACT],
)
@pytest.mark.parametrize("alpha", [-0.9, -0.5, -0.2, 0.1, 0.3, 0.5, 0.7, 0.95])
def test_approximation_contract(
    name: str,
    build: Callable | None,
    band: tuple[float, float],
    mag_db: float,
    phase_deg: float,
    zero_at_origin: bool,
    alpha: float,
) -> None:
    if name == "oustaloup_refined" and alpha <= 0:
        pytest.skip("the refined filter needs 0 < alpha < 1")
    builder = _charef_as_power if build is None else build
    G = builder(alpha)
    assert isinstance(G, control.TransferFunction)
    assert G.dt == 0 and G.ninputs == 1 and G.noutputs == 1
    poles = G.poles()
    assert np.all(poles.real < 0), "unstable approximation"
    zeros = G.zeros()
    if zero_at_origin:
        zeros = zeros[np.abs(zeros) > 1e-9]
    assert np.all(zeros.real < 0), "non-minimum-phase approximation"
    w = np.logspace(np.log10(band[0]), np.log10(band[1]), 400)
    mag, ph = _err(G, lambda s: s**alpha, w)
    if name == "charef-as-s^a":
        # corner p = 0.01 costs |a| atan(p/omega) of phase at the lower edge
        ph -= abs(alpha) * np.degrees(np.arctan(0.01 / band[0]))
    assert mag <= mag_db, f"{name}: magnitude error {mag:.3f} dB > {mag_db}"
    assert ph <= phase_deg, f"{name}: phase error {ph:.2f} deg > {phase_deg}"


# -- approximate() ----------------------------------------------------------------

_EX3 = "(s+1)/(10s^3.2+185s^2.5+288s^0.7+1)"
_EX8 = "(5s^0.6+2)/(s^3.3+3.1s^2.6+2.89s^1.9+2.5s^1.4+1.2)"
_EX9 = "1/(s^2.3+3.2s^1.4+2.4s^0.9+1)"


def test_approximate_book_example_3() -> None:
    # Book Example 3, N = 4, [1e-3, 1e3]: Oustaloup shifts the DC gain to
    # 0.304 (Book §12.1.2); the modified filter keeps it (§12.1.3) and
    # fits much better over the band
    G = foc.fotf(_EX3)
    H1 = foc.approximate(G, "oustaloup", 1e-3, 1e3, 4)
    H2 = foc.approximate(G, "oustaloup-refined", 1e-3, 1e3, 4)
    assert H1.dcgain() == pytest.approx(0.304167, rel=1e-5)
    assert H2.dcgain() == pytest.approx(1.0, rel=1e-12)
    assert G.dcgain() == pytest.approx(1.0)
    band = np.logspace(-3, 3, 600)
    m1, p1 = _err(H1, G, band)
    m2, p2 = _err(H2, G, band)
    assert (m1, p1) == pytest.approx((1.854, 23.99), abs=0.01)
    assert (m2, p2) == pytest.approx((1.435, 6.70), abs=0.01)
    for H in (H1, H2):
        assert np.all(H.poles().real < 0)


def test_approximate_book_example_8_model() -> None:
    # Book Example 8: N = 5 on [1e-3, 1e3] gives the 20/23 model (after the
    # exact cancellation of the shared s**0.6 factor, like the book's minreal)
    G = foc.fotf(_EX8)
    H = foc.approximate(G, "oustaloup", 1e-3, 1e3, 5)
    num = np.asarray(H.num[0][0])
    den = np.asarray(H.den[0][0])
    assert num.size - 1 == 20 and den.size - 1 == 23
    # leading coefficients as printed (the book's low-order ones are
    # numerically degraded, Book §12.4 Example 8)
    np.testing.assert_allclose(num[:4], [39.97, 7.68e4, 5.16e7, 1.53e10], rtol=3e-3)
    np.testing.assert_allclose(den[:4], [1, 2211, 1.782e6, 6.524e8], rtol=1e-3)
    assert H.dcgain() == pytest.approx(1.7327, abs=5e-5)  # vs exact 2/1.2
    assert G.dcgain() == pytest.approx(2 / 1.2)
    assert np.all(H.poles().real < 0)
    mag, ph = _err(H, G, np.logspace(-2, 2, 400))
    assert mag <= 0.75 and ph <= 6.0


def test_approximate_book_example_9_dc_gain() -> None:
    H = foc.approximate(foc.fotf(_EX9), "oustaloup", 1e-3, 1e3, 5)
    assert H.dcgain() == pytest.approx(0.99523, abs=1e-5)  # Book §12.1.2


@pytest.mark.parametrize(
    ("method", "N", "band", "mag_db", "phase_deg"),
    [
        ("oustaloup", 6, (1e-2, 1e2), 0.1, 1.7),
        ("oustaloup-refined", 6, (1e-2, 1e2), 0.32, 1.0),
        ("matsuda", 6, (1e-2, 1e2), 0.12, 0.75),
        ("cfe", 6, (1e-1, 1e1), 0.03, 0.1),
        ("cfe", 10, (1e-2, 1e2), 0.3, 0.55),
    ],
)
def test_approximate_every_method_against_exact(
    method: str, N: int, band: tuple, mag_db: float, phase_deg: float
) -> None:
    G = foc.fotf("(2s^0.3+1)/(s^1.5+3s^0.5+1)")
    H = foc.approximate(G, method, 1e-3, 1e3, N)
    assert np.all(H.poles().real < 0)
    mag, ph = _err(H, G, np.logspace(np.log10(band[0]), np.log10(band[1]), 400))
    assert mag <= mag_db and ph <= phase_deg


def test_approximate_methods_registry_documented() -> None:
    doc = foc.approximate.__doc__ or ""
    for name in _METHODS:
        assert f'"{name}"' in doc


def test_approximate_integer_order_is_exact() -> None:
    G = foc.fotf("(s+2)/(s^3+2s^2+3s+1)")
    H = foc.approximate(G)
    ref = control.tf([1, 2], [1, 2, 3, 1])
    w = np.logspace(-3, 3, 50)
    np.testing.assert_allclose(H(1j * w), ref(1j * w), rtol=1e-12)


def test_approximate_shares_fractional_factors() -> None:
    # 1.9 - 1 and 0.9 share one s**0.9 filter: degree 2 + N, not 2 + 2N
    G = foc.fotf("1/(s^1.9+s^0.9+1)")
    H = foc.approximate(G, N=5)
    assert len(H.poles()) == 1 + 5


@pytest.mark.parametrize("pade_order", [3, 5, 8])
def test_approximate_delay_as_pade(pade_order: int) -> None:
    G = foc.fotf("exp(-0.5s)/(s^0.5+1)")
    H = foc.approximate(G, pade_order=pade_order)
    assert len(H.poles()) == 5 + pade_order
    # exact phase of the delay up to about omega T = 0.6 n
    w = np.logspace(-1, np.log10(1.2 * pade_order), 200)
    mag, ph = _err(H, G, w)
    assert mag <= 0.4 and ph <= 5.5


def test_approximate_accepts_string() -> None:
    H1 = foc.approximate(_EX9)
    H2 = foc.approximate(foc.fotf(_EX9))
    w = np.logspace(-2, 2, 20)
    np.testing.assert_allclose(H1(1j * w), H2(1j * w), rtol=1e-14)


def test_approximate_rejects_sys() -> None:
    with pytest.raises(TypeError, match="sys must be an FOTF"):
        foc.approximate([1.0, 1.0])


def test_approximate_rejects_method() -> None:
    with pytest.raises(ValueError, match="method must be one of 'cfe', 'matsuda', 'oustaloup'"):
        foc.approximate(_EX9, method="carlson")


def test_approximate_rejects_band() -> None:
    with pytest.raises(ValueError, match="wh must be > wb"):
        foc.approximate(_EX9, wb=10.0, wh=1.0)
    with pytest.raises(ValueError, match="wb must be > 0"):
        foc.approximate(_EX9, wb=0.0)


def test_approximate_rejects_N() -> None:
    with pytest.raises(ValueError, match="N must be >= 1"):
        foc.approximate(_EX9, N=0)


def test_approximate_rejects_pade_order() -> None:
    with pytest.raises(ValueError, match="pade_order must be >= 1"):
        foc.approximate(_EX9, pade_order=0)


def test_approximate_quasi_polynomial_loop() -> None:
    # closed loop of a delayed FO plant: den = s^0.5 + 1 + exp(-s) carries a
    # term delay; it shares one Padé factor with the overall delay
    T = foc.feedback(foc.fotf("exp(-1s)/(s^0.5+1)"))
    H = foc.approximate(T, N=6, pade_order=6)
    assert len(H.poles()) == 6 + 6 + 6
    assert np.all(H.poles().real < 0)
    mag, ph = _err(H, T, np.logspace(-2, np.log10(4.0), 300))
    assert mag <= 0.25 and ph <= 1.6


def test_approximate_improper_power() -> None:
    # s^1.5 = s * s^0.5: improper by one, exact integer factor
    H = foc.approximate("s^1.5", N=3)
    num, den = np.asarray(H.num[0][0]), np.asarray(H.den[0][0])
    assert num.size - 1 == 4 and den.size - 1 == 3 and num[-1] == 0.0
    w = np.logspace(-1, 1, 50)
    G = foc.oustaloup(0.5, 1e-3, 1e3, 3)
    np.testing.assert_allclose(H(1j * w), 1j * w * G(1j * w), rtol=1e-10)
