"""Tests of focontrol.approx.DiscreteFilter (Book §12.2)."""

from __future__ import annotations

import control
import numpy as np
import pytest
import scipy.signal as ssig

import focontrol as foc
from focontrol.approx import DiscreteFilter, discretize

RNG = np.random.default_rng(12345)


def _filters() -> list:
    return [
        pytest.param(discretize(0.5, 0.01, method="sts", N=200), id="sts-fir200"),
        pytest.param(discretize(0.5, 0.01, method="gl", N=10), id="gl-fir10"),
        pytest.param(discretize(-0.5, 0.01, method="gl", N=300), id="gl-allpole"),
        pytest.param(discretize(0.5, 0.01, method="tustin-cfe", N=7), id="tustin-cfe"),
        pytest.param(discretize(-0.5, 0.1, method="irid", N=5), id="irid"),
        pytest.param(discretize(0.5, 0.01, method="oustaloup-matched"), id="oustaloup-matched"),
        pytest.param(DiscreteFilter([1.0, 0.5], [1.0, -0.9, 0.2], 0.5), id="user-iir"),
    ]


@pytest.mark.parametrize("f", _filters())
def test_stream_equals_lfilter(f: DiscreteFilter) -> None:
    x = RNG.standard_normal(700)
    st = f.stream()
    y = np.array([st.step(float(v)) for v in x])
    ref = f.lfilter(x)
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))
    st.reset()
    y2 = np.array([st.step(float(v)) for v in x[:50]])
    np.testing.assert_allclose(y2, ref[:50], rtol=0, atol=1e-12 * np.max(np.abs(ref)))


@pytest.mark.parametrize("f", _filters())
def test_sos_cascade_equals_lfilter(f: DiscreteFilter) -> None:
    if f.order > 24 and not f.has_zpk:
        with pytest.warns(foc.AccuracyWarning, match="roots are inaccurate"):
            f.sos()
        return
    x = RNG.standard_normal(500)
    ref = f.lfilter(x)
    y = ssig.sosfilt(f.sos(), x)
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-9 * np.max(np.abs(ref)))


def test_oustaloup_matched_polynomial_form_is_unusable_but_sos_is_exact() -> None:
    # the reason zpk filters run as SOS: expanded polynomials lose the DC gain
    f = discretize(0.5, 0.01, method="oustaloup-matched")
    zz, pp = f.zeros(), f.poles()
    dc_factored = float(np.real(f.gain() * np.prod(1 - zz) / np.prod(1 - pp)))
    assert f.dcgain() == pytest.approx(dc_factored, rel=1e-12)
    y = f.lfilter(np.ones(20000))
    assert y[-1] == pytest.approx(dc_factored, rel=1e-3)


@pytest.mark.parametrize("f", _filters())
def test_to_control_round_trip_and_frequency_response(f: DiscreteFilter) -> None:
    tf = f.to_control()
    assert tf.dt == f.dt
    back = DiscreteFilter.from_control(tf)
    assert back == f
    w = np.logspace(-1, np.log10(0.9 * np.pi / f.dt), 20)
    h_ctrl = np.asarray(tf(np.exp(1j * w * f.dt))).ravel()
    h = f.frequency_response(w)
    if f.has_zpk:
        # the polynomial form of pole-zero filters is ill-conditioned near z = 1
        w = w[w > 10]
        h_ctrl = np.asarray(tf(np.exp(1j * w * f.dt))).ravel()
        h = f.frequency_response(w)
    np.testing.assert_allclose(h, h_ctrl, rtol=1e-6)


def test_frequency_response_matches_scipy_freqz() -> None:
    f = discretize(-0.5, 0.1, method="srid", N=5)
    w = np.linspace(0.01, np.pi / 0.1, 50)
    _, h = ssig.freqz(f.b, f.a, worN=w * 0.1)
    np.testing.assert_allclose(f.frequency_response(w), h, rtol=1e-10)


def test_from_zpk_keeps_factored_form() -> None:
    z, p = [0.5, -0.2], [0.9, 0.3 + 0.4j, 0.3 - 0.4j]
    f = DiscreteFilter.from_zpk(z, p, 2.0, 0.1)
    assert f.has_zpk and f.order == 3
    np.testing.assert_allclose(np.sort_complex(f.poles()), np.sort_complex(np.array(p)))
    b, a = ssig.zpk2tf(z, p, 2.0)
    np.testing.assert_allclose(f.a, a)
    np.testing.assert_allclose(f.b, np.concatenate([[0.0], b]))
    assert f.is_stable()
    assert not DiscreteFilter.from_zpk([], [1.2], 1.0, 0.1).is_stable()


def test_fir_properties_and_poles() -> None:
    f = discretize(0.5, 0.001, method="sts", N=5)
    assert f.is_fir and f.length == 6 and f.order == 5
    np.testing.assert_array_equal(f.poles(), np.zeros(5))
    assert f.is_stable()
    assert "sts" in repr(f) and "FIR" in repr(f)


def test_filter_is_immutable() -> None:
    f = DiscreteFilter([1.0, 2.0], [1.0], 0.1)
    with pytest.raises(AttributeError):
        f.dt = 0.2  # type: ignore[misc]
    with pytest.raises(ValueError):
        f.b[0] = 3.0


def test_stream_reset_to_steady_state() -> None:
    f = discretize(0.5, 0.01, method="tustin-cfe", N=5)
    st = f.stream()
    st.reset(2.0)
    assert st.step(2.0) == pytest.approx(2.0 * f.dcgain(), rel=1e-10)
    g = discretize(0.5, 0.01, method="gl", N=100)
    sg = g.stream()
    sg.reset(1.5)
    assert sg.step(1.5) == pytest.approx(1.5 * float(np.sum(g.b)), rel=1e-12)
    h = discretize(0.5, 0.01, method="oustaloup-matched", N=6)
    sh = h.stream()
    sh.reset(1.0)
    assert sh.step(1.0) == pytest.approx(h.dcgain(), rel=1e-8)


def test_lfilter_batch_along_last_axis() -> None:
    f = discretize(0.5, 0.01, method="gl", N=100)
    x = RNG.standard_normal((3, 400))
    y = f.lfilter(x)
    np.testing.assert_allclose(y[1], f.lfilter(x[1]), rtol=1e-12, atol=1e-12)


def test_discrete_filter_rejects_dt() -> None:
    with pytest.raises(ValueError, match="dt must be > 0"):
        DiscreteFilter([1.0], [1.0], 0.0)


def test_discrete_filter_rejects_a() -> None:
    with pytest.raises(ValueError, match=r"a\[0\] must be non-zero"):
        DiscreteFilter([1.0], [0.0, 1.0], 0.1)
    with pytest.raises(ValueError, match="a must contain only finite"):
        DiscreteFilter([1.0], [1.0, np.nan], 0.1)


def test_discrete_filter_rejects_b() -> None:
    with pytest.raises(ValueError, match="b must have at least one"):
        DiscreteFilter([], [1.0], 0.1)


def test_from_zpk_rejects_noncausal() -> None:
    with pytest.raises(ValueError, match="z must not have more entries than p"):
        DiscreteFilter.from_zpk([0.1, 0.2], [0.5], 1.0, 0.1)
    with pytest.raises(ValueError, match="conjugation"):
        DiscreteFilter.from_zpk([], [0.5j], 1.0, 0.1)


def test_from_control_rejects_sys() -> None:
    with pytest.raises(ValueError, match="sys must be discrete-time"):
        DiscreteFilter.from_control(control.tf([1], [1, 1]))
    with pytest.raises(TypeError, match="sys must be a SISO"):
        DiscreteFilter.from_control("tf")


def test_frequency_response_rejects_omega() -> None:
    f = DiscreteFilter([1.0], [1.0], 0.1)
    with pytest.raises(ValueError, match="omega must be >= 0"):
        f.frequency_response([-1.0])


def test_sos_of_filters_with_poles_at_z_plus_minus_one() -> None:
    # a Tustin PID has its integrator pole at z = 1 and the Tustin derivative's
    # pole at z = -1; the sos() check used to evaluate exactly there (inf/inf)
    import scipy.signal as ssig

    import focontrol as foc

    x = np.random.default_rng(3).standard_normal(300)
    pid = foc.amigo(1.0, 1.0, 5.0, structure="pid").controller
    fmigo = foc.fotf("(0.4765s^1.2 + 0.1513)/s^1.2")
    for model, method in ((pid, "tustin-cfe"), (fmigo, "al-alaoui-cfe"), (fmigo, "tustin-cfe")):
        F = foc.discretize(model, 0.01, method=method)
        y_ref = F.lfilter(x)
        scale = float(np.max(np.abs(y_ref)))
        np.testing.assert_allclose(ssig.sosfilt(F.sos(), x), y_ref, atol=1e-6 * scale)


def test_schur_cohn_certifies_stability_like_the_roots() -> None:
    from focontrol.approx._filter_checks import schur_cohn_stable

    rng = np.random.default_rng(11)
    for trial in range(300):
        n = int(rng.integers(1, 25))
        if trial % 2:
            r = rng.uniform(0.2, 1.3, n) * np.exp(1j * rng.uniform(0.0, np.pi, n))
            roots = np.concatenate([r, r.conj()])
        else:
            roots = rng.uniform(-1.3, 1.3, n)
        if np.min(np.abs(np.abs(roots) - 1.0)) < 1e-3:
            continue  # too close to the circle to compare verdicts
        a = np.real(np.poly(roots))
        assert schur_cohn_stable(a, ()) == bool(np.all(np.abs(roots) < 1.0))
    # integrator poles at z = 1 and the Tustin pole at z = -1 are divided out
    a = np.real(np.poly([1.0, 1.0, -1.0, 0.5, -0.3 + 0.2j, -0.3 - 0.2j]))
    assert schur_cohn_stable(a, (1.0, -1.0))
    assert not schur_cohn_stable(a, ())
    assert not schur_cohn_stable(np.real(np.poly([1.0, 1.01])), (1.0,))
