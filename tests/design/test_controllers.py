"""Controllers as FOTFs and the standard forms of Book §4.3."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.design import (
    fopd,
    fopi,
    fopid,
    fpi,
    from_standard_form,
    ideal_loop,
    standard_form,
    tid,
)

S_PTS = np.array([0.3j, 1.7j, 25j, 0.4 + 2j, 3.0 - 1j])


def _pw(s: complex, a: float) -> complex:
    return cmath.exp(a * cmath.log(s))


@pytest.mark.parametrize("s", S_PTS.tolist())
def test_fopid_matches_closed_form(s: complex) -> None:
    kp, ki, kd, lam, mu = 0.6152, 0.01, 4.3867, 0.8968, 0.4773
    ref = kp + ki * _pw(s, -lam) + kd * _pw(s, mu)
    assert complex(fopid(kp, ki, kd, lam, mu)(s)) == pytest.approx(ref, rel=1e-13)


@pytest.mark.parametrize("s", S_PTS.tolist())
def test_other_controllers_match_closed_forms(s: complex) -> None:
    assert complex(fopi(2.0, 3.0, 0.7)(s)) == pytest.approx(2 + 3 * _pw(s, -0.7), rel=1e-13)
    ref = (2 + 3 * _pw(s, -0.45)) * (s + 0.02) / s
    assert complex(fopi(2.0, 3.0, 0.45, eta=0.02)(s)) == pytest.approx(ref, rel=1e-13)
    ref = (3.2 * s + 2.0) / _pw(s, 0.37) * (s + 0.02) / s
    assert complex(fpi(3.2, 2.0, 0.37, eta=0.02)(s)) == pytest.approx(ref, rel=1e-13)
    assert complex(fopd(84.56, 0.0534, 0.8593, form="series")(s)) == pytest.approx(
        84.56 * (1 + 0.0534 * _pw(s, 0.8593)), rel=1e-13
    )
    assert complex(fopd(2.0, 0.5, 0.5)(s)) == pytest.approx(2 + 0.5 * _pw(s, 0.5), rel=1e-13)
    ref = 1.5 * _pw(s, -1 / 3) + 0.7 / s + 0.2 * s
    assert complex(tid(1.5, 3.0, 0.7, 0.2)(s)) == pytest.approx(ref, rel=1e-13)
    assert complex(ideal_loop(6.0, 1.15)(s)) == pytest.approx(_pw(6.0 / s, 1.15), rel=1e-13)


def test_fopid_integer_is_pid_and_zero_is_zero() -> None:
    assert fopid(1.0, 2.0, 3.0).isclose(foc.fotf("(3s^2 + s + 2)/s"))
    assert fopid(0.0, 0.0, 0.0).is_zero()
    assert fpi(3.66304, 0.202638, 1.0).isclose(foc.fotf("(3.66304s + 0.202638)/s"))


@pytest.mark.parametrize("alpha", [0.3, 0.85, 1.15, 1.7])
def test_ideal_loop_has_constant_phase_margin(alpha: float) -> None:
    # Book §4.1: phi_m = pi - alpha pi/2 at every gain
    for k in (0.3, 1.0, 5.0):
        _gm, pm, _wcg, wcp = foc.margin(k * ideal_loop(2.0, alpha))
        assert pm == pytest.approx(180.0 - 90.0 * alpha, abs=1e-9)
        assert wcp == pytest.approx(2.0 * k ** (1 / alpha), rel=1e-10)


def test_flexible_arm_gain_rule_corrected() -> None:
    # docs/errata.md E14.13: K_c = wc^(2-alpha)/omega_0^2 gives the 6 rad/s crossover
    w0 = math.sqrt(443.597 / (1.9 * 0.866**2))
    alpha = 2 * 76.5 / 180  # 0.85
    kc = 6.0 ** (2 - alpha) / w0**2
    assert kc == pytest.approx(0.02522, abs=5e-5)
    loop = kc * w0**2 * foc.fotf("s^0.85") / foc.fotf("s^2")
    _gm, pm, _wcg, wcp = foc.margin(loop)
    assert pm == pytest.approx(76.5, abs=1e-9)
    assert wcp == pytest.approx(6.0, rel=1e-10)
    assert loop.isclose(ideal_loop(6.0, 2 - alpha), rtol=1e-12)


def test_standard_form_pid_round_trip() -> None:
    f = standard_form(2.0, 0.5, 3.0)
    # (4.15) as corrected: k = Ki, wc = sqrt(Ki/Kd), delta = Kp/(2 sqrt(Ki Kd))
    assert f.k == 0.5
    assert f.wf == pytest.approx(math.sqrt(0.5 / 3.0), rel=1e-15)
    assert f.delta == pytest.approx(2.0 / (2 * math.sqrt(1.5)), rel=1e-15)
    assert from_standard_form(f.k, f.wf, f.delta) == pytest.approx((2.0, 0.5, 3.0), rel=1e-14)
    # (4.16): Kd (s + a)(s + b)/s
    assert f.zeros is not None
    a, b = (-z for z in f.zeros)
    assert 3.0 * (a + b) == pytest.approx(2.0, rel=1e-12)
    assert 3.0 * a * b == pytest.approx(0.5, rel=1e-12)


@pytest.mark.parametrize("s", S_PTS.tolist())
def test_standard_form_fractional_equals_parallel(s: complex) -> None:
    kp, ki, kd, lam, mu = 0.6, 0.02, 4.4, 0.9, 0.48
    f = standard_form(kp, ki, kd, lam, mu)
    x = s / f.wf
    std = f.k * (_pw(x, lam + mu) + 2 * f.delta * _pw(x, lam) + 1) / _pw(s, lam)
    assert complex(fopid(kp, ki, kd, lam, mu)(s)) == pytest.approx(std, rel=1e-12)
    assert f.zeros is None
    assert from_standard_form(f.k, f.wf, f.delta, lam, mu) == pytest.approx((kp, ki, kd), rel=1e-13)


def test_fopid_rejects_lam() -> None:
    with pytest.raises(ValueError, match="lam"):
        fopid(1, 1, 1, -0.1, 1)
    with pytest.raises(ValueError, match="lam"):
        fopid(1, 1, 1, 2.5, 1)


def test_fopid_rejects_kp() -> None:
    with pytest.raises(TypeError, match="Kp"):
        fopid("1", 1, 1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="Kp"):
        fopid(math.nan, 1, 1)


def test_fopd_rejects_form() -> None:
    with pytest.raises(ValueError, match="form"):
        fopd(1, 1, 0.5, form="ideal")


def test_fopi_rejects_eta() -> None:
    with pytest.raises(ValueError, match="eta"):
        fopi(1, 1, 0.5, eta=-1e-3)


def test_tid_rejects_n() -> None:
    with pytest.raises(ValueError, match="n must be > 1"):
        tid(1, 0.5, 1, 1)


def test_ideal_loop_rejects_alpha() -> None:
    with pytest.raises(ValueError, match="alpha"):
        ideal_loop(1.0, 2.0)
    with pytest.raises(ValueError, match="wc"):
        ideal_loop(0.0, 1.0)


def test_standard_form_rejects_ki() -> None:
    with pytest.raises(ValueError, match="Ki"):
        standard_form(1.0, 0.0, 1.0)
