"""Tests of focontrol.approx.discretize (Book §12.2; the paper eqs. (23)-(24), (33)-(34))."""

from __future__ import annotations

import math
import warnings

import mpmath as mp
import numpy as np
import pytest

import focontrol as foc
from focontrol.approx import STS, DiscreteFilter, TustinCFE, discretize, irid_folpf
from focontrol.approx import discretize as discretize_module_entry
from focontrol.approx.discretize import _METHODS, discretize_methods
from tests._eoc import observed_order
from tests.approx._helpers import ratio_errors

# --------------------------------------------------------------------------- helpers


def _quiet_discretize(
    alpha: float, dt: float, method: str, **kw: object
) -> tuple[DiscreteFilter, list]:
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        f = discretize(alpha, dt, method=method, **kw)  # type: ignore[arg-type]
    return f, [r for r in rec if issubclass(r.category, foc.FocontrolWarning)]


def _errors(f: DiscreteFilter, alpha: float, w: np.ndarray) -> tuple[float, float]:
    return ratio_errors(f.frequency_response(w) / (1j * w) ** alpha)


# --------------------------------------------------------------------------- registry contract

_ALPHAS = [0.3, 0.5, 0.8, 1.0, -0.3, -0.5, -0.8]
_CASES = [
    pytest.param(name, a, id=f"{name}-{a}")
    for name in sorted(_METHODS)
    for a in _ALPHAS
    if _METHODS[name]().alpha_ok(a)
]


@pytest.mark.parametrize(("name", "alpha"), _CASES)
def test_every_method_follows_jw_alpha_in_its_band(name: str, alpha: float) -> None:
    dt = 0.01
    meth = _METHODS[name]()
    f, warned = _quiet_discretize(alpha, dt, name)
    # stability: stable, a pole on the unit circle of an exact integer operator, or reported
    stable = f.is_stable()
    rho = 0.0 if stable else float(np.max(np.abs(f.poles())))
    assert stable or rho <= 1 + 1e-9 or warned
    band = meth.band(alpha, dt)
    if band is None:
        pytest.skip(f"{name} promises no band for alpha={alpha}")
    lo, hi = band
    assert 0 < lo < hi <= math.pi / dt
    tol_db, tol_deg = meth.tolerance(alpha)
    w = np.logspace(math.log10(lo), math.log10(hi), 60)
    mag, ph = _errors(f, alpha, w)
    assert mag <= tol_db, (name, alpha, mag)
    assert ph <= tol_deg, (name, alpha, ph)


@pytest.mark.parametrize("name", sorted(_METHODS))
def test_method_classes_have_name_order_and_are_frozen(name: str) -> None:
    meth = _METHODS[name]()
    assert meth.name == name
    assert meth.order is None or meth.order >= 1
    with pytest.raises(AttributeError):
        meth.N = 3  # type: ignore[misc]


def test_docstring_lists_every_method() -> None:
    doc = discretize.__doc__ or ""
    for name in discretize_methods():
        assert f'"{name}"' in doc, name


def test_discretize_accepts_method_instance() -> None:
    a = discretize(0.5, 0.001, method=STS(memory=0.1))
    b = discretize(0.5, 0.001, method="sts", memory=0.1)
    assert a == b
    assert discretize_module_entry is discretize


# --------------------------------------------------------------------------- the paper's STS


def _sts_by_quadrature(alpha: float, T: float, M: int) -> np.ndarray:
    """Impulse response of the paper's STS scheme computed from its definition.

    D^alpha f(nT) = [J(n) - J(n-1)]/T with J(n) = sum_k (f_k + f_{k-1})/2 T'_n(k)
    (paper eqs. (16)-(20)); T'_n(k) is the integral of the RL kernel of order
    1 - alpha over the k-th step (scaled sampling time), evaluated here by mpmath
    quadrature. The impulse sits at sample 1 (the paper's v(0) = 0).
    """
    mp.mp.dps = 30
    a = mp.mpf(alpha)

    def tscaled(n: int, k: int) -> mp.mpf:
        t = n * mp.mpf(T)
        # s = t - tau = u^10 removes the kernel's endpoint singularity (s^-a ds)
        lo, hi = t - k * mp.mpf(T), t - (k - 1) * mp.mpf(T)
        f = lambda u: 10 * u**9 * (u**10) ** (-a) / mp.gamma(1 - a)  # noqa: E731
        return mp.quad(f, [lo ** mp.mpf(0.1), hi ** mp.mpf(0.1)])

    def J(n: int) -> mp.mpf:
        if n < 1:
            return mp.mpf(0)
        # f_1 = 1, all other samples 0: k = 1 and k = 2 pick it up with weight 1/2
        s = tscaled(n, 1) / 2
        if n >= 2:
            s += tscaled(n, 2) / 2
        return s

    return np.array([float((J(n) - J(n - 1)) / T) for n in range(1, M + 2)])


def _sts_integral_by_quadrature(a: float, T: float, M: int) -> np.ndarray:
    """Impulse response of the paper's trapezoidal I^a with scaled sampling times (eq. (14))."""
    mp.mp.dps = 30
    aa = mp.mpf(a)

    def tn(n: int, k: int) -> mp.mpf:
        t = n * mp.mpf(T)
        lo, hi = t - k * mp.mpf(T), t - (k - 1) * mp.mpf(T)
        f = lambda u: 10 * u**9 * (u**10) ** (aa - 1) / mp.gamma(aa)  # noqa: E731
        return mp.quad(f, [lo ** mp.mpf(0.1), hi ** mp.mpf(0.1)])

    out = []
    for n in range(1, M + 2):
        s = tn(n, 1) / 2 + (tn(n, 2) / 2 if n >= 2 else 0)
        out.append(float(s))
    return np.array(out)


@pytest.mark.parametrize("alpha", [0.2, 0.5, 0.8])
def test_sts_derivative_matches_eq24_by_quadrature(alpha: float) -> None:
    T, M = 1e-3, 12
    ref = _sts_by_quadrature(alpha, T, M)
    got = discretize(alpha, T, method="sts", N=M).b
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.max(np.abs(ref)))


@pytest.mark.parametrize("a", [0.3, 0.5, 0.9])
def test_sts_integral_matches_eq23_by_quadrature(a: float) -> None:
    T, M = 1e-2, 10
    ref = _sts_integral_by_quadrature(a, T, M)
    got = discretize(-a, T, method="sts", N=M).b
    np.testing.assert_allclose(got, ref, rtol=1e-12)


@pytest.mark.parametrize(
    ("alpha", "c", "pref"),
    [
        pytest.param(
            0.2,
            [1, 0.74110113, -0.33287644, -0.11789268, -0.07465837, -0.05414405],
            2.1371812,
            id="alpha0.2",
        ),
        pytest.param(
            0.5,
            [1, 0.41421356, -0.68216275, -0.14626437, -0.08176927, -0.05452743],
            17.841241,
            id="alpha0.5",
        ),
        pytest.param(
            0.8,
            [1, 0.14869835, -0.90296742, -0.07492138, -0.03681083, -0.02253755],
            136.78784,
            id="alpha0.8",
        ),
    ],
)
def test_sts_coefficients_match_spec_vectors(alpha: float, c: list[float], pref: float) -> None:
    # paper eq. (34) with index j (docs/errata.md P-15), vectors computed by hand
    f = discretize(alpha, 1e-3, method="sts", N=5)
    np.testing.assert_allclose(f.b / f.b[0], c, atol=5e-9)
    assert f.b[0] == pytest.approx(pref, rel=1e-7)


@pytest.mark.parametrize(
    ("alpha", "M", "dc"),
    [
        (0.2, 5, 2.4824),
        (0.2, 100, 1.3613),
        (0.5, 5, 8.0195),
        (0.5, 100, 1.7841),
        (0.8, 5, 15.2465),
        (0.8, 100, 1.3744),
    ],
)
def test_sts_truncated_dc_gain(alpha: float, M: int, dc: float) -> None:
    f = discretize(alpha, 1e-3, method="sts", N=M)
    assert f.dcgain() == pytest.approx(dc, abs=1e-4)
    # closed form T^-a [(M+1)^(1-a) - (M-1)^(1-a)] / (2 Gamma(2-a))
    T = 1e-3
    closed = (
        T**-alpha * ((M + 1) ** (1 - alpha) - (M - 1) ** (1 - alpha)) / (2 * math.gamma(2 - alpha))
    )
    assert f.dcgain() == pytest.approx(closed, rel=1e-12)


def test_sts_alpha_one_is_central_difference_with_zero_power_zero() -> None:
    # 0^0 := 0 (spec P-16): c = [1, 0, -1], H = (1 - z^-2)/(2T), not 1/(2T)
    T = 0.01
    f = discretize(1.0, T, method="sts", N=50)
    np.testing.assert_allclose(f.b, [1 / (2 * T), 0.0, -1 / (2 * T)], atol=1e-12)
    near = discretize(0.999999, T, method="sts", N=50)
    np.testing.assert_allclose(near.b[:3], f.b, rtol=1e-4, atol=1e-3)


def test_sts_memory_length_gives_floor_L_over_T_plus_one_taps() -> None:
    f = discretize(0.5, 1e-3, method="sts", memory=0.1)
    assert f.length == 101
    assert discretize(0.5, 1e-3, method="sts", memory=0.005).length == 6


# --------------------------------------------------------------------------- convergence orders


@pytest.mark.parametrize(
    ("method", "kw", "m", "expected"),
    [
        pytest.param("gl", {}, 3, 1, id="gl"),
        pytest.param("sts", {}, 2, 1, id="sts"),
        pytest.param("lubich", {"order": 2}, 3, 2, id="lubich2"),
        pytest.param("lubich", {"order": 3}, 4, 3, id="lubich3"),
    ],
)
def test_fir_methods_observed_order(method: str, kw: dict, m: int, expected: int) -> None:
    alpha = 0.5
    exact = math.gamma(m + 1) / math.gamma(m + 1 - alpha)  # D^alpha t^m at t = 1
    hs, errs = [], []
    for n in (50, 100, 200, 400):
        h = 1.0 / n
        t = np.arange(n + 1) * h
        f = discretize(alpha, h, method=method, N=n, **kw)
        errs.append(abs(f.lfilter(t**m)[-1] - exact))
        hs.append(h)
    assert observed_order(hs, errs) >= expected - 0.25


def test_sts_step_response_time_domain_error() -> None:
    # the paper eq. (24): D^0.5(ramp) at t = 1, T = 1e-3 is 1.128097 vs 1/Gamma(1.5) = 1.128379
    T = 1e-3
    t = np.arange(1001) * T
    y = discretize(0.5, T, method="sts", N=1000).lfilter(t)[-1]
    assert y == pytest.approx(1.128097, abs=2e-6)


# --------------------------------------------------------------------------- CFE


def _pade_mp(alpha: float, a: float, N: int) -> tuple[np.ndarray, np.ndarray]:
    mp.mp.dps = 50
    c = mp.taylor(lambda x: ((1 - x) / (1 + a * x)) ** alpha, 0, 2 * N)
    p, q = mp.pade(c, N, N)
    return np.array([float(v) for v in p]), np.array([float(v) for v in q])


@pytest.mark.parametrize(
    ("method", "a", "K"), [("tustin-cfe", 1.0, 2.0), ("al-alaoui-cfe", 1 / 7, 8 / 7)]
)
@pytest.mark.parametrize("alpha", [0.5, -0.3, 0.9])
@pytest.mark.parametrize("N", [3, 7, 12])
def test_cfe_equals_high_precision_pade(
    method: str, a: float, K: float, alpha: float, N: int
) -> None:
    dt = 0.1
    f = discretize(alpha, dt, method=method, N=N)
    p, q = _pade_mp(alpha, a, N)
    scale = (K / dt) ** alpha
    np.testing.assert_allclose(f.b, scale * p / q[0], rtol=1e-11, atol=1e-13 * scale)
    np.testing.assert_allclose(f.a, q / q[0], rtol=1e-11, atol=1e-13)


def test_tustin_cfe_prewarp_improves_match_at_prewarp_frequency() -> None:
    dt, wc, alpha = 0.01, 250.0, 0.5
    plain = discretize(alpha, dt, method="tustin-cfe", N=12)
    warped = discretize(alpha, dt, method="tustin-cfe", N=12, prewarp=wc)
    exact = (1j * wc) ** alpha
    e_plain = abs(plain.frequency_response(np.array([wc]))[0] / exact - 1)
    e_warp = abs(warped.frequency_response(np.array([wc]))[0] / exact - 1)
    assert e_warp < 1e-3 < e_plain


def test_tustin_cfe_poles_and_zeros_real_inside_unit_circle() -> None:
    f = discretize(0.5, 0.01, method="tustin-cfe", N=9)
    assert np.all(np.abs(f.poles()) < 1) and np.all(np.abs(f.zeros()) < 1)
    assert np.allclose(f.poles().imag, 0) and np.allclose(f.zeros().imag, 0)


# --------------------------------------------------------------------------- Book examples


def test_book_example4_oustaloup_prewarped_tustin() -> None:
    # Book Example 4 with T = 0.1 s (docs/errata.md E12.7); wh = 100 > Nyquist 31.4 warns
    with pytest.warns(foc.AccuracyWarning, match="Nyquist"):
        f = discretize(-0.5, 0.1, method="oustaloup-tustin", N=4, wb=1e-2, wh=1e2, prewarp=1.0)
    np.testing.assert_allclose(f.b, [0.2425, -0.491, 0.2033, 0.106, -0.06079], rtol=2e-3)
    np.testing.assert_allclose(f.a, [1, -2.875, 2.802, -0.974, 0.0478], rtol=2e-3)


def test_book_example5_irid_and_srid_with_sqrt_t_correction() -> None:
    # Book Example 5; printed numerators are the correct ones times sqrt(T) (docs/errata.md E12.8)
    T = 0.1
    g1 = discretize(-0.5, T, method="irid", N=5)
    np.testing.assert_allclose(
        g1.b * math.sqrt(T), [0.09354, -0.2395, 0.2094, -0.06764, 0.003523, 0.0008224], rtol=2e-3
    )
    np.testing.assert_allclose(g1.a, [1, -3.163, 3.72, -1.966, 0.4369, -0.02738], rtol=2e-3)
    g2 = discretize(-0.5, T, method="srid", N=5)
    np.testing.assert_allclose(
        g2.b * math.sqrt(T), [2.377e-6, 0.1128, -0.367, 0.4387, -0.2269, 0.04241], rtol=2e-3
    )
    np.testing.assert_allclose(g2.a, [1, -3.671, 5.107, -3.259, 0.882, -0.05885], rtol=2e-3)
    # the full-precision fit is stable with real poles; the book's rounded G2 is not
    np.testing.assert_allclose(
        np.sort(g2.poles().real), [0.096, 0.6927, 0.90891, 0.97597, 0.99764], atol=5e-4
    )
    assert np.max(np.abs(np.roots([1, -3.671, 5.107, -3.259, 0.882, -0.05885]))) > 1.01
    # corrected gain: |G(j w)| ~ w^-0.5 in band (printed numerators would be 10 dB low)
    w = np.array([0.3, 1.0, 3.0])
    for g in (g1, g2):
        assert np.all(np.abs(20 * np.log10(np.abs(g.frequency_response(w)) * np.sqrt(w))) < 1.0)


def test_book_example6_irid_folpf() -> None:
    G1 = irid_folpf(1.5, 0.4, 0.1, 4)
    b = 2**-0.4 * G1.b
    np.testing.assert_allclose(b, [0.2377, -0.4202, 0.2216, -0.02977, -0.00138], rtol=2e-3)
    np.testing.assert_allclose(G1.a, [1, -2.222, 1.663, -0.4636, 0.03388], rtol=2e-3)
    # DC gain of the full-precision fit 0.769 (Book Example 5, recomputed), exact 2^-0.4 = 0.758
    assert 2**-0.4 * G1.dcgain() == pytest.approx(0.7694, abs=1e-3)


def test_book_dfod2_gl_filter_weights() -> None:
    # Book §12.2.1: w = 1, -0.5, -0.125, -0.0625, ... for r = 0.5, times T^-r
    f = discretize(0.5, 0.1, method="gl", N=5)
    np.testing.assert_allclose(f.b * 0.1**0.5, [1, -0.5, -0.125, -0.0625, -0.0390625, -0.02734375])
    g = discretize(-0.5, 0.1, method="gl", N=5)  # all-pole reciprocal (dfod2, r < 0)
    np.testing.assert_allclose(g.b, [0.1**0.5])
    np.testing.assert_allclose(g.a, [1, -0.5, -0.125, -0.0625, -0.0390625, -0.02734375])


def test_oustaloup_matched_maps_poles_and_matches_gain_at_centre() -> None:
    dt, wb, wh, N = 0.001, 1.0, 1000.0, 6
    f = discretize(0.5, dt, method="oustaloup-matched", N=N, wb=wb, wh=wh)
    wu = math.sqrt(wh / wb)
    k = np.arange(1, N + 1)
    poles = np.exp(-wb * wu ** ((2 * k - 1 + 0.5) / N) * dt)
    np.testing.assert_allclose(np.sort(f.poles().real), np.sort(poles), rtol=1e-14)
    w0 = math.sqrt(wb * wh)
    assert abs(f.frequency_response(np.array([w0]))[0]) == pytest.approx(w0**0.5, rel=1e-12)


# --------------------------------------------------------------------------- FOTF branch


def test_discretize_fotf_termwise_matches_exact_response() -> None:
    G = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    dt = 0.01
    w = np.logspace(-0.5, 0.3, 9)
    for method in ("gl", "lubich"):
        f = discretize(G, dt, method=method, N=2000)
        ratio = f.frequency_response(w) / G.frequency_response(w)
        # below the resonance within 0.2 %; near it (|G| peaks) within 10 %
        assert np.max(np.abs(ratio[:3] - 1)) < 2e-3, method
        assert np.max(np.abs(ratio - 1)) < 0.1, method


def test_discretize_fotf_delay_and_integer_orders() -> None:
    G = foc.FOTF([1.0], [0.0], [1.0, 1.0], [1.0, 0.0], delay=0.05)  # e^-0.05s/(s+1)
    f = discretize(G, 0.01, method="tustin-cfe", N=3)
    # integer order 1 by the Tustin operator: exactly c2d(tustin) with 5 samples delay
    w = np.array([0.1, 1.0, 10.0])
    z = np.exp(1j * w * 0.01)
    s = 200.0 * (z - 1) / (z + 1)
    np.testing.assert_allclose(f.frequency_response(w), z**-5 / (s + 1), rtol=1e-12)


def test_discretize_fotf_reports_ill_conditioned_combination() -> None:
    G = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    with pytest.raises(foc.NumericalError, match="ill-conditioned"):
        discretize(G, 0.01, method="oustaloup-matched")


def test_discretize_fotf_sts_reports_nyquist_instability() -> None:
    # the STS zero at z = -1 lets the combined denominator get a root just outside
    G = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    with pytest.warns(foc.AccuracyWarning, match="unstable"):
        discretize(G, 0.01, method="sts", N=300)


# --------------------------------------------------------------------------- bad input


def test_discretize_rejects_dt() -> None:
    with pytest.raises(ValueError, match="dt must be > 0"):
        discretize(0.5, 0.0, method="gl")
    with pytest.raises(ValueError, match="dt must be > 0"):
        discretize(0.5, -1e-3, method="sts")


def test_discretize_rejects_method() -> None:
    with pytest.raises(ValueError, match="'al-alaoui-cfe', 'gl', 'irid', 'lubich'"):
        discretize(0.5, 0.01, method="euler")
    with pytest.raises(TypeError, match="method must be one of"):
        discretize(0.5, 0.01, method=3)  # type: ignore[arg-type]


def test_discretize_rejects_prewarp() -> None:
    with pytest.raises(ValueError, match="prewarp must be < the Nyquist"):
        discretize(0.5, 0.01, method="tustin-cfe", prewarp=400.0)
    with pytest.raises(ValueError, match="prewarp must be > 0"):
        discretize(0.5, 0.01, method="al-alaoui-cfe", prewarp=-1.0)
    with pytest.raises(ValueError, match="prewarp is not an option of method 'gl'"):
        discretize(0.5, 0.01, method="gl", prewarp=1.0)


@pytest.mark.parametrize(
    ("method", "alpha"),
    [("sts", 1.5), ("sts", -1.0), ("srid", 0.5), ("irid", 1.0), ("tustin-cfe", 1.5), ("gl", 0.0)],
)
def test_discretize_rejects_alpha(method: str, alpha: float) -> None:
    with pytest.raises(ValueError, match=f"alpha must be in .* for method '{method}'"):
        discretize(alpha, 0.01, method=method)


def test_discretize_rejects_op_type() -> None:
    with pytest.raises(TypeError, match="op must be a real order alpha or an FOTF"):
        discretize([0.5], 0.01, method="gl")


def test_discretize_rejects_memory() -> None:
    with pytest.raises(ValueError, match="memory must be >= dt"):
        discretize(0.5, 0.01, method="sts", memory=0.005)
    with pytest.raises(ValueError, match="memory must be > 0"):
        discretize(0.5, 0.01, method="gl", memory=-1.0)
    with pytest.raises(ValueError, match="give memory or N, not both"):
        discretize(0.5, 0.01, method="gl", memory=1.0, N=10)


def test_discretize_rejects_N() -> None:
    for method in ("gl", "tustin-cfe", "irid", "oustaloup-matched"):
        with pytest.raises(ValueError, match="N must be >= 1"):
            discretize(0.5, 0.01, method=method, N=0)
    with pytest.raises(TypeError, match="N must be an integer"):
        discretize(0.5, 0.01, method="gl", N=2.5)  # type: ignore[arg-type]


def test_discretize_rejects_band() -> None:
    with pytest.raises(ValueError, match="wb must be < wh"):
        discretize(0.5, 0.01, method="oustaloup-matched", wb=10.0, wh=1.0)
    with pytest.raises(ValueError, match="wh must be <= the Nyquist"):
        discretize(0.5, 0.01, method="oustaloup-matched", wh=1000.0)


def test_discretize_rejects_order() -> None:
    with pytest.raises(ValueError, match="order must be <= 6"):
        discretize(0.5, 0.01, method="lubich", order=7)


def test_irid_folpf_rejects_args() -> None:
    with pytest.raises(ValueError, match="alpha must be < 1"):
        irid_folpf(1.0, 1.2, 0.1)
    with pytest.raises(ValueError, match="tau must be >="):
        irid_folpf(0.1, 0.5, 0.1, 4)
    with pytest.raises(ValueError, match="dt must be > 0"):
        irid_folpf(1.0, 0.5, 0.0)


def test_method_instance_plus_options_rejected() -> None:
    with pytest.raises(ValueError, match="must be set on the method instance"):
        discretize(0.5, 0.01, method=TustinCFE(N=3), N=4)
