"""Sliding-mode control of the double integrator (Book §11.1): closed forms, convergence in h."""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc
from focontrol.nonlinear import (
    fractional_reaching_time,
    fractional_surface_margins,
    integer_reaching_time,
    simulate_smc,
    sliding_dynamics,
)
from tests._eoc import observed_order


def test_reaching_time_closed_forms() -> None:
    assert integer_reaching_time(3.0, 1.0, 0.3) == pytest.approx(math.log(11.0), rel=1e-14)
    # (11.17) before the first switch: S = 3 - 1.8 t^1.2 / Gamma(2.2)
    tr = fractional_reaching_time(3.0, 1.8, 0.2, 0.4)
    assert 3.0 - 1.8 * tr**1.2 / math.gamma(2.2) == pytest.approx(0.0, abs=1e-13)
    assert tr == pytest.approx(1.6594, abs=1e-4)


def test_integer_reaching_time_converges_first_order() -> None:
    hs = [0.02, 0.01, 0.005]
    ref = integer_reaching_time(3.0, 1.0, 0.3)
    errs = [abs(simulate_smc("integer", h=h, t_final=4.0).reaching_time - ref) for h in hs]  # type: ignore[operator]
    assert observed_order(hs, errs) == pytest.approx(1.0, abs=0.25)


def test_relay_first_reach_closed_form() -> None:
    # u = -1 while S > 0: y = 3 - t^2/2, S = m y - t = 0
    for m in (0.5, 1.0, 2.0):
        exact = (-1.0 + math.sqrt(1.0 + 6.0 * m * m)) / m
        r = simulate_smc("relay", m=m, h=1e-3, t_final=4.0)
        assert r.reaching_time == pytest.approx(exact, abs=2e-3)


def test_fractional_reaching_time_exact_operators_converges() -> None:
    ref = fractional_reaching_time(3.0, 1.8, 0.2, 0.4)
    hs = [0.02, 0.01, 0.005]
    errs = [
        abs(simulate_smc(operator="exact", h=h, t_final=2.0).reaching_time - ref)  # type: ignore[operator]
        for h in hs
    ]
    assert observed_order(hs, errs) == pytest.approx(1.0, abs=0.3)
    assert errs[-1] < 5e-3


def test_fractional_oustaloup_matches_exact() -> None:
    # the book's realization (5th-order Oustaloup on [1e-2, 1e2]) against the exact memory
    a = simulate_smc(operator="oustaloup", h=2e-3, t_final=4.0)
    b = simulate_smc(operator="exact", h=2e-3, t_final=4.0)
    assert a.reaching_time == pytest.approx(b.reaching_time, rel=5e-3)
    assert np.max(np.abs(a.y - b.y)) < 0.05


def test_integer_sliding_dynamics() -> None:
    # (11.9): after reaching, y' = -m y
    r = simulate_smc("integer", h=1e-3, t_final=8.0)
    tr = r.reaching_time
    assert tr is not None
    i = int(np.searchsorted(r.t, tr + 0.2))
    sel = r.t > r.t[i]
    pred = sliding_dynamics(r.t[sel] - r.t[i], r.y[i], 1.0)
    assert r.y[sel] == pytest.approx(pred, abs=2e-3 * abs(r.y[i]))


def test_fractional_sliding_dynamics_against_solver() -> None:
    # (11.13): D^{1+alpha} y = -m y, y(0) = 1, y'(0) = 0
    t = np.linspace(0.0, 5.0, 11)
    res = foc.solve_fode(lambda s, y: -2.0 * y, (0.0, 5.0), [1.0], 1.3, h=1e-3)
    ref = np.interp(t, res.t, res.y[0])
    assert sliding_dynamics(t, 1.0, 2.0, 0.3) == pytest.approx(ref, abs=1e-5)
    wc, pm = fractional_surface_margins(2.0, 0.3)
    loop = 2.0 / (1j * wc) ** 1.3
    assert abs(loop) == pytest.approx(1.0, rel=1e-14)
    assert 180.0 + np.degrees(np.angle(loop)) == pytest.approx(pm, abs=1e-10)


@pytest.mark.parametrize("law", ["integer", "fractional"])
def test_boundary_layer_converges_first_order(law: str) -> None:
    kw = {"law": law, "switching": "sat", "boundary": 0.1, "t_final": 3.0, "operator": "exact"}
    ref = simulate_smc(h=1.25e-3, **kw)  # type: ignore[arg-type]
    hs = [0.02, 0.01, 0.005]
    errs = []
    for h in hs:
        r = simulate_smc(h=h, **kw)  # type: ignore[arg-type]
        errs.append(abs(r.y[-1] - ref.y[-1]))
    assert observed_order(hs, errs) == pytest.approx(1.0, abs=0.3)


def test_chattering_reduction() -> None:
    # (11.11) reduces the switching amplitude of the relay (Figs. 11.3-11.4); I^beta and the
    # boundary layers reduce it further (Fig. 11.5)
    relay = simulate_smc("relay")
    integ = simulate_smc("integer")
    frac = simulate_smc("fractional")
    sat = simulate_smc("fractional", switching="sat")
    smooth = simulate_smc("fractional", switching="smooth")
    assert relay.chattering == pytest.approx(1.0, rel=0.05)
    assert integ.chattering == pytest.approx(0.3, rel=0.05)
    assert frac.chattering < 0.6 * 1.8
    assert sat.chattering < 1e-3 and smooth.chattering < 1e-3
    assert frac.reaching_time < integ.reaching_time  # type: ignore[operator]


def test_vsc_extrema_shrink() -> None:
    # (11.4): successive extrema of y shrink by sqrt(k1/k2)
    r = simulate_smc("vsc", h=1e-3, t_final=20.0)
    assert r.reaching_time is None
    ext = [
        r.y[i]
        for i in range(1, r.y.size - 1)
        if abs(r.y[i]) >= abs(r.y[i - 1]) and abs(r.y[i]) > abs(r.y[i + 1])
    ]
    assert ext[1] / ext[0] == pytest.approx(-math.sqrt(0.5 / 1.5), rel=1e-2)


def test_bad_input() -> None:
    with pytest.raises(ValueError, match="alpha"):
        simulate_smc(alpha=1.0)
    with pytest.raises(ValueError, match="beta"):
        fractional_reaching_time(1.0, 1.0, 0.5, 0.0)
    with pytest.raises(ValueError, match="k1"):
        simulate_smc("vsc", k1=1.2)
    with pytest.raises(ValueError, match="wh"):
        simulate_smc(h=0.05)
    with pytest.raises(ValueError, match="law"):
        simulate_smc("bogus")
    with pytest.raises(ValueError, match="switching"):
        simulate_smc(switching="tanh")
    with pytest.raises(ValueError, match="s0"):
        fractional_reaching_time(0.0, 1.0, 0.2, 0.4)
    with pytest.raises(ValueError, match="m"):
        sliding_dynamics([0.0, 1.0], 1.0, -1.0)
