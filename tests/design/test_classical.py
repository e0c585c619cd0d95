"""Ziegler-Nichols and AMIGO on FOPDT models (Book §5.4.2, Table 5.3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize as sopt

import focontrol as foc
from focontrol.design import amigo, tune_fmigo, ziegler_nichols

# Book Table 5.3 ZN rows on the Table 5.2 FOPDT models: (L, T, Kp, Ki, Ms, ISE)
ZN_ROWS = [
    pytest.param(1.0, 0.09, 0.41, 0.24, 1.7, 2.00, id="G1"),
    pytest.param(16.23, 1.76, 0.42, 0.014, 1.7, 32.3, id="G2"),
    pytest.param(1.42, 2.90, 1.55, 0.40, 2.0, 2.10, id="G3"),
    pytest.param(0.59, 0.745, 1.06, 0.70, 1.9, 0.89, id="G4"),
    pytest.param(0.1436, 2.65, 11.85, 26.3, 2.41, 0.31, id="G5"),
    pytest.param(0.105, 1.11, 6.90, 21.3, 2.32, 0.21, id="G6"),
]


@pytest.mark.parametrize(("L", "T", "kp", "ki", "ms", "ise"), ZN_ROWS)
def test_ziegler_nichols_reproduces_table_5_3(
    L: float, T: float, kp: float, ki: float, ms: float, ise: float
) -> None:
    r = ziegler_nichols(1.0, L, T)
    assert r.success
    assert r.params["Kp"] == pytest.approx(kp, abs=0.006, rel=5e-3)
    assert r.params["Ki"] == pytest.approx(ki, abs=0.006, rel=0.01)
    assert r.achieved["ms"] == pytest.approx(ms, abs=0.051)
    assert r.achieved["ise"] == pytest.approx(ise, abs=0.006, rel=0.01)


def test_ziegler_nichols_ultimate_point_closed_form() -> None:
    # phase crossover of e^{-Ls}/(Ts+1): w L + atan(w T) = pi, Ku = sqrt(1 + (wT)^2)
    L, T = 1.42, 2.90
    w = sopt.brentq(lambda x: x * L + math.atan(x * T) - math.pi, 1e-3, 10.0, xtol=1e-15)
    r = ziegler_nichols(2.0, L, T, structure="pid")
    assert r.achieved["Tu"] == pytest.approx(2 * math.pi / w, rel=1e-12)
    assert r.achieved["Ku"] == pytest.approx(math.hypot(1.0, w * T) / 2.0, rel=1e-12)
    ku, tu = r.achieved["Ku"], r.achieved["Tu"]
    assert r.params["Kp"] == pytest.approx(0.6 * ku, rel=1e-14)
    assert r.params["Ki"] == pytest.approx(0.6 * ku / (0.5 * tu), rel=1e-14)
    assert r.params["Kd"] == pytest.approx(0.6 * ku * 0.125 * tu, rel=1e-14)


def test_ziegler_nichols_step_method() -> None:
    r = ziegler_nichols(2.0, 0.5, 4.0, method="step")
    a = 2.0 * 0.5 / 4.0
    assert r.params["Kp"] == pytest.approx(0.9 / a, rel=1e-15)
    assert r.params["Ki"] == pytest.approx(0.9 / a / 1.5, rel=1e-15)
    r = ziegler_nichols(2.0, 0.5, 4.0, structure="pid", method="step")
    assert r.params["Kd"] == pytest.approx(1.2 / a * 0.25, rel=1e-15)


@pytest.mark.parametrize(("L", "T"), [(1.0, 1.0), (0.59, 0.745), (1.42, 2.90), (16.23, 1.76)])
def test_amigo_pi_approximates_migo(L: float, T: float) -> None:
    # AMIGO is a conservative fit of MIGO (Ms = 1.4): an independent reference
    # is the exact MIGO optimization on the same FOPDT model
    r = amigo(1.0, L, T)
    g = f"exp(-{L}s)/({T}s+1)"
    m = tune_fmigo(g, 1.4, 1.0)
    assert 1.15 <= r.achieved["ms"] <= 1.5
    assert 0.5 * m.params["Ki"] <= r.params["Ki"] <= 1.15 * m.params["Ki"]
    # closed form of the PI rule
    kp = 0.15 + (0.35 - L * T / (L + T) ** 2) * T / L
    ti = 0.35 * L + 13 * L * T**2 / (T**2 + 12 * L * T + 7 * L**2)
    assert r.params["Kp"] == pytest.approx(kp, rel=1e-15)
    assert r.params["Ki"] == pytest.approx(kp / ti, rel=1e-15)


def test_amigo_pid_formula() -> None:
    L, T = 1.0, 2.0
    r = amigo(1.5, L, T, structure="pid")
    kp = (0.2 + 0.45 * T / L) / 1.5
    ti = (0.4 * L + 0.8 * T) * L / (L + 0.1 * T)
    td = 0.5 * L * T / (0.3 * L + T)
    assert [r.params["Kp"], r.params["Ki"], r.params["Kd"]] == pytest.approx(
        [kp, kp / ti, kp * td], rel=1e-15
    )
    assert r.achieved["stable"]
    assert np.isfinite(r.achieved["ise"])


def test_ziegler_nichols_rejects_method() -> None:
    with pytest.raises(ValueError, match="method"):
        ziegler_nichols(1.0, 1.0, 1.0, method="relay")
    with pytest.raises(ValueError, match="T must be > 0"):
        ziegler_nichols(1.0, 1.0, 0.0, method="step")


def test_amigo_rejects_structure() -> None:
    with pytest.raises(ValueError, match="structure"):
        amigo(1.0, 1.0, 1.0, structure="pd")
    with pytest.raises(ValueError, match="K must be > 0"):
        amigo(-1.0, 1.0, 1.0)


FOPDT_FORMS = [
    ("exp(-1s)/(0.09s+1)", (1.0, 1.0, 0.09)),
    ("2exp(-0.5s)/(4s+1)", (2.0, 0.5, 4.0)),
    ("3exp(-0.7s)/(6s+1.5)", (2.0, 0.7, 4.0)),  # den normalized: K = 3/1.5, T = 6/1.5
]


@pytest.mark.parametrize(
    ("text", "klt", "kind"),
    [(*f, k) for f, k in zip(FOPDT_FORMS, ["string", "fotf", "control"], strict=True)],
)
def test_classical_rules_accept_a_fopdt_plant(text: str, klt: tuple[float, ...], kind: str) -> None:
    """Issue 10 item 12: (K, L, T) or the FOPDT plant itself, same result."""
    import control

    g = foc.fotf(text)
    plant: object = {"string": text, "fotf": g, "control": None}[kind]
    if kind == "control":
        plant = control.tf([float(g.num.coeffs[0])], list(g.den.coeffs))
        plant = foc.fotf(plant) * foc.fotf(f"exp(-{g.delay}s)")
    for rule, kw in ((ziegler_nichols, {}), (amigo, {}), (foc.fmigo_rule, {})):
        a = rule(*klt, **kw)
        b = rule(plant, **kw)
        assert a.params.keys() == b.params.keys()
        for key in a.params:
            assert b.params[key] == pytest.approx(a.params[key], rel=1e-14)
    r = ziegler_nichols(plant, structure="pid", method="step")
    assert r.params == pytest.approx(ziegler_nichols(*klt, structure="pid", method="step").params)


def test_classical_rules_reject_non_fopdt_plants() -> None:
    for text in ["exp(-1s)/(s+1)^2", "(s+1)exp(-1s)/(2s+1)", "exp(-1s)/(s^0.5+1)"]:
        with pytest.raises(ValueError, match="must be a FOPDT model"):
            amigo(text)
    with pytest.raises(TypeError, match="L and T are required"):
        ziegler_nichols(1.0)
    with pytest.raises(TypeError, match="L and T must be omitted"):
        foc.fmigo_rule("exp(-1s)/(s+1)", 1.0)
