"""Tests of focontrol.realtime.FOPIDController (Book §12.2; the paper §5.3-§5.4)."""

from __future__ import annotations

import numpy as np
import pytest

from focontrol.approx import discretize
from focontrol.realtime import FOPIDController

RNG = np.random.default_rng(7)


def _offline(ctl: FOPIDController, r: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The same control law, vectorized, built independently from discretize()."""
    dt = ctl.dt
    e = r - y
    u = ctl.Kp * (ctl.b * r - y)
    if ctl.Kd != 0:
        d_in = -y if ctl.derivative_on == "measurement" else ctl.c * r - y
        u = u + ctl.Kd * discretize(
            ctl.mu, dt, method=ctl.method, N=ctl.memory_samples - 1
        ).lfilter(d_in)
    if ctl.Ki != 0:
        v = discretize(1 - ctl.lam, dt, method=ctl.method, N=ctl.memory_samples - 1).lfilter(e)
        if ctl.integrator == "trapezoidal":
            acc = np.cumsum(0.5 * dt * (v + np.concatenate([[0.0], v[:-1]])))
        else:
            acc = np.cumsum(dt * v)
        u = u + ctl.Ki * acc
    return u


@pytest.mark.parametrize(
    ("method", "kw"),
    [
        ("sts", {"b": 1.0, "c": 1.0}),
        ("sts", {"b": 0.0, "derivative_on": "measurement"}),
        ("gl", {"b": 0.5, "c": 0.2}),
        ("lubich", {}),
    ],
)
def test_update_equals_vectorized_law(method: str, kw: dict) -> None:
    dt, n = 1e-3, 1500
    ctl = FOPIDController(0.98, 18.0, -0.003, 0.7, 0.6, dt, method=method, N=100, **kw)
    r = np.where(np.arange(n) > 10, 1.0, 0.0)
    y = np.cumsum(RNG.standard_normal(n)) * 1e-2
    u = np.array([ctl.update(float(a), float(b)) for a, b in zip(r, y, strict=True)])
    ref = _offline(ctl, r, y)
    np.testing.assert_allclose(u, ref, rtol=0, atol=1e-11 * np.max(np.abs(ref)))


def test_paper_set_point_i_structure() -> None:
    # paper §5.3: u = Ki/s (r - y) - Kp y - Kd D^k y  (I-PD), STS with L/T = 100
    dt = 1e-3
    ctl = FOPIDController(
        0.979,
        18.032,
        -0.003,
        1.0,
        0.6,
        dt,
        method="sts",
        memory=0.1,
        b=0.0,
        derivative_on="measurement",
    )
    assert ctl.i_filter is None and ctl.integrator == "trapezoidal"
    assert ctl.d_filter is not None and ctl.d_filter.length == 101
    n = 400
    r = np.ones(n)
    y = np.linspace(0.0, 0.5, n)
    u = np.array([ctl.update(1.0, float(v)) for v in y])
    e = r - y
    i_term = 18.032 * np.cumsum(0.5 * dt * (e + np.concatenate([[0.0], e[:-1]])))
    d_term = -0.003 * ctl.d_filter.lfilter(-y)
    np.testing.assert_allclose(u, -0.979 * y + i_term + d_term, rtol=1e-12, atol=1e-12)


def _naive_saturated(ctl: FOPIDController, r: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Per-sample reference with full-history dot products (no ring buffers)."""
    dt = ctl.dt
    bd = ctl.d_filter.b if ctl.d_filter is not None else np.zeros(1)
    bi = ctl.i_filter.b if ctl.i_filter is not None else np.ones(1)
    dh, eh = [], []
    acc = q_prev = aw = 0.0
    sat = 0
    out = []
    for rk, yk in zip(r, y, strict=True):
        e = rk - yk
        dh.insert(0, ctl.c * rk - yk)
        eh.insert(0, e)
        u = ctl.Kp * (ctl.b * rk - yk) + ctl.Kd * float(np.dot(bd[: len(dh)], dh[: bd.size]))
        q = float(np.dot(bi[: len(eh)], eh[: bi.size]))
        if ctl.anti_windup == "back-calculation":
            q += ctl.tracking_gain * aw
        if ctl.anti_windup == "conditional" and sat != 0 and q * sat > 0:
            q = 0.0
        acc += 0.5 * dt * (q + q_prev)
        q_prev = q
        u += ctl.Ki * acc
        us = min(max(u, ctl.u_min), ctl.u_max)
        sat = 1 if u > ctl.u_max else (-1 if u < ctl.u_min else 0)
        aw = us - u
        out.append(us)
    return np.array(out)


@pytest.mark.parametrize("aw", ["conditional", "back-calculation", "none"])
def test_saturated_update_matches_naive_reference(aw: str) -> None:
    dt, n = 1e-2, 600
    ctl = FOPIDController(
        2.0, 5.0, 0.1, 0.8, 0.5, dt, method="sts", N=50, u_min=-1.0, u_max=1.0, anti_windup=aw
    )
    r = np.where(np.arange(n) < 300, 1.0, -0.5)
    y = 0.2 * np.sin(np.arange(n) * dt)
    u = np.array([ctl.update(float(a), float(b)) for a, b in zip(r, y, strict=True)])
    ref = _naive_saturated(ctl, r, y)
    np.testing.assert_allclose(u, ref, rtol=0, atol=1e-10)
    assert np.all(u <= 1.0) and np.all(u >= -1.0)


def test_anti_windup_shortens_recovery() -> None:
    dt, n = 1e-2, 800

    def run(aw: str) -> np.ndarray:
        ctl = FOPIDController(1.0, 4.0, 0.0, 1.0, 0.5, dt, u_min=-1.0, u_max=1.0, anti_windup=aw)
        r = np.where(np.arange(n) < 400, 5.0, -2.0)  # long saturation, then reversal
        return np.array([ctl.update(float(v), 0.0) for v in r])

    none, cond, back = run("none"), run("conditional"), run("back-calculation")
    # after the setpoint drops, the wound-up integrator keeps u at the upper limit longest
    assert np.all(none[400:500] == 1.0)  # wound-up integrator holds the limit
    assert np.all(cond[402:] < 1.0) and np.all(back[402:] < 1.0)


def test_bumpless_reset() -> None:
    ctl = FOPIDController(1.2, 3.0, 0.05, 0.6, 0.4, 1e-3, method="sts", N=200)
    for _ in range(50):
        ctl.update(1.0, 0.3)
    ctl.reset(u0=0.42, setpoint=1.0, measurement=0.9)
    assert ctl.update(1.0, 0.9) == pytest.approx(0.42, abs=1e-12)
    ctl.reset()
    fresh = FOPIDController(1.2, 3.0, 0.05, 0.6, 0.4, 1e-3, method="sts", N=200)
    assert ctl.update(1.0, 0.0) == fresh.update(1.0, 0.0)
    direct = FOPIDController(1.2, 3.0, 0.05, 0.6, 0.4, 1e-3, N=50, integral="direct")
    direct.reset(u0=-0.3, setpoint=0.5, measurement=0.5)
    assert direct.update(0.5, 0.5) == pytest.approx(-0.3, abs=1e-12)


def test_split_integral_keeps_integral_action_direct_does_not() -> None:
    dt = 1e-2
    split = FOPIDController(0.0, 1.0, 0.0, 0.5, 0.5, dt, N=100)
    direct = FOPIDController(0.0, 1.0, 0.0, 0.5, 0.5, dt, N=100, integral="direct")
    us = [split.update(1.0, 0.0) for _ in range(3000)]
    ud = [direct.update(1.0, 0.0) for _ in range(3000)]
    assert us[-1] > us[1500] * 1.2  # keeps growing (integrator)
    assert ud[-1] == pytest.approx(ud[1500], rel=1e-12)  # short-memory plateau


def test_iir_method_controller() -> None:
    ctl = FOPIDController(1.0, 1.0, 0.2, 0.5, 0.5, 0.01, method="tustin-cfe", N=5)
    assert ctl.memory_samples == 0
    assert np.isfinite(ctl.update(1.0, 0.0))


def test_fopid_rejects_dt() -> None:
    with pytest.raises(ValueError, match="dt must be > 0"):
        FOPIDController(1, 1, 1, 0.5, 0.5, 0.0)


def test_fopid_rejects_lam() -> None:
    with pytest.raises(ValueError, match="lam must be > 0"):
        FOPIDController(1, 1, 1, 0.0, 0.5, 0.01)
    with pytest.raises(ValueError, match="lam must be < 2"):
        FOPIDController(1, 1, 1, 2.5, 0.5, 0.01)


def test_fopid_rejects_mu() -> None:
    with pytest.raises(ValueError, match="alpha must be in"):
        FOPIDController(1, 1, 1, 0.5, 1.5, 0.01, method="sts")
    with pytest.raises(ValueError, match="mu must be > 0"):
        FOPIDController(1, 1, 1, 0.5, -0.5, 0.01)


def test_fopid_rejects_limits() -> None:
    with pytest.raises(ValueError, match="u_min must be < u_max"):
        FOPIDController(1, 1, 1, 0.5, 0.5, 0.01, u_min=1.0, u_max=0.0)


def test_fopid_rejects_memory() -> None:
    with pytest.raises(ValueError, match="memory must be >= dt"):
        FOPIDController(1, 1, 1, 0.5, 0.5, 0.01, memory=0.001)


def test_fopid_rejects_options() -> None:
    with pytest.raises(ValueError, match="derivative_on must be one of"):
        FOPIDController(1, 1, 1, 0.5, 0.5, 0.01, derivative_on="output")
    with pytest.raises(ValueError, match="anti_windup must be one of"):
        FOPIDController(1, 1, 1, 0.5, 0.5, 0.01, anti_windup="clamp")
    with pytest.raises(ValueError, match="method must be one of"):
        FOPIDController(1, 1, 1, 0.5, 0.5, 0.01, method="euler")


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("method", ["sts", "tustin-cfe"])
def test_non_finite_sample_is_rejected_not_poisoning(bad: float, method: str) -> None:
    # issue 10 item 15: one NaN measurement used to turn every later output into NaN
    dt, n = 1e-3, 400
    kw = {"N": 50} if method == "sts" else {}
    r = np.where(np.arange(n) > 5, 1.0, 0.0)
    y = np.cumsum(RNG.standard_normal(n)) * 1e-2
    bad_at = (120, 121, 300)
    clean = FOPIDController(0.98, 18.0, -0.003, 0.7, 0.6, dt, method=method, u_max=5.0, **kw)
    hit = FOPIDController(0.98, 18.0, -0.003, 0.7, 0.6, dt, method=method, u_max=5.0, **kw)
    ref = [clean.update(float(a), float(b)) for k, (a, b) in enumerate(zip(r, y, strict=True))
           if k not in bad_at]  # fmt: skip
    got = []
    for k in range(n):
        meas = bad if k in bad_at else float(y[k])
        got.append(hit.update(float(r[k]), meas))
        assert hit.last_sample_rejected is (k in bad_at)
        if k == 120:
            assert hit.status.startswith("rejected: measurement = ")
            assert hit.status.endswith(f"output held at {got[119]!r}")
    out = np.array(got)
    assert np.all(np.isfinite(out))
    assert out[120] == out[121] == out[119] and out[300] == out[299]
    # the bad samples never arrived: the rest equals the clean run bit for bit
    np.testing.assert_array_equal(np.delete(out, bad_at), ref)
    assert hit.rejected_samples == 3
    assert hit.status == "ok"


def test_non_finite_setpoint_rejected_and_reset_clears_flags() -> None:
    ctl = FOPIDController(1.0, 0.5, 0.1, 0.8, 0.6, 0.01, N=20)
    u0 = ctl.update(1.0, 0.2)
    assert ctl.update(np.nan, 0.2) == u0
    assert ctl.status == f"rejected: setpoint = nan; output held at {u0!r}"
    assert ctl.update(1.0, np.inf) == u0
    assert ctl.rejected_samples == 2 and ctl.last_sample_rejected
    ctl.reset(u0=0.7, setpoint=1.0, measurement=0.2)
    assert ctl.rejected_samples == 0 and not ctl.last_sample_rejected and ctl.status == "ok"
    assert ctl.update(float("nan"), 0.0) == 0.7  # held output after a bumpless reset is u0
    ctl.reset()
    assert ctl.update(1.0, np.nan) == 0.0
    with pytest.raises(ValueError, match="measurement"):
        ctl.reset(u0=0.0, measurement=np.nan)
    with pytest.raises(ValueError, match="u0"):
        ctl.reset(u0=np.inf)
