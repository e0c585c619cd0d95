"""fit_fotf_time and select_model: templates, initial values, intervals, ill-posed fits."""

from __future__ import annotations

import numpy as np
import pytest

import focontrol as foc
from focontrol.ident import fit_fotf_time, select_model
from focontrol.ident.templates import TEMPLATES
from focontrol.ident.time_domain import simulate_parts

T_END, N = 10.0, 1001
TRUE = {"K": 2.0, "L": 0.7, "T": 1.5, "alpha": 0.8}


def _data(p: dict[str, float], name: str = "fofopdt", n: int = N) -> tuple[np.ndarray, ...]:
    t = np.linspace(0.0, T_END, n)
    u = np.ones_like(t)
    tpl = TEMPLATES[name]
    y = simulate_parts(tpl.parts(np.array([p[k] for k in tpl.names])), t, u, t[1], 2)
    return t, u, y


def test_fofopdt_recovered_from_own_simulation() -> None:
    t, u, y = _data(TRUE)
    r = fit_fotf_time(t, u, y, structure="fofopdt")
    assert r.success, r.message
    for k, v in TRUE.items():  # measured: 5e-14
        assert r.params[k] == pytest.approx(v, rel=1e-10), k
    assert r.cost < 1e-20
    assert set(r.ci) == set(TRUE) and r.level == 0.95


def test_fofopdt_against_exact_mittag_leffler_response() -> None:
    """Independent reference: the exact step response, shifted by L on a multiple of h."""
    t = np.linspace(0.0, 10.0, 2001)
    G = foc.fotf("2/(1.5s^0.8+1)")
    y = foc.step_response(G, t, method="exact").outputs
    y = np.r_[np.zeros(140), y[:-140]]  # L = 0.7 = 140 h
    r = fit_fotf_time(t, np.ones_like(t), y, structure="fofopdt")
    assert r.success, r.message
    # the O(h^2) simulation error (h = 5e-3) biases the estimates by about
    # the same order: measured 2e-6
    for k, v in TRUE.items():
        assert r.params[k] == pytest.approx(v, rel=1e-5), k


def test_model_and_params_agree() -> None:
    t, u, y = _data(TRUE)
    r = fit_fotf_time(t, u, y, structure="fofopdt")
    assert r.model.delay == pytest.approx(r.params["L"])
    assert r.model.dcgain() == pytest.approx(r.params["K"])


def test_caputo_initial_value_and_offset() -> None:
    t, u, y = _data(TRUE)
    G = foc.fotf("1/(1.5s^0.8+1)")
    free = 1.0 - foc.step_response(G, t, method="exact").outputs  # y0 = 1, u = 0
    r = fit_fotf_time(t, u, y + 0.3 * free, structure="fofopdt", initial="caputo")
    assert r.success, r.message
    assert r.params["y0"] == pytest.approx(0.3, abs=1e-5)
    assert r.params["alpha"] == pytest.approx(0.8, rel=1e-4)
    r = fit_fotf_time(t, u, y - 0.5, structure="fofopdt", initial="offset")
    assert r.params["y0"] == pytest.approx(-0.5, abs=1e-7)


def test_other_templates_recover_their_parameters() -> None:
    cases = {
        "foipdt": {"K": 0.8, "L": 0.5, "alpha": 1.3},
        "fotwopole": {"K": 1.0, "T1": 1.2, "alpha": 0.7, "T2": 0.5, "beta": 1.6, "L": 0.3},
        "randles": {"Rs": 1.0, "Q": 0.5, "alpha": 0.8, "Rct": 2.0, "sigma": 0.7, "nu": 0.5},
    }
    for name, p in cases.items():
        t, u, y = _data(p, name)
        p0 = {k: v * 1.15 for k, v in p.items()}
        r = fit_fotf_time(t, u, y, structure=name, p0=p0)
        assert r.success, (name, r.message)
        for k, v in p.items():
            assert r.params[k] == pytest.approx(v, rel=1e-5), (name, k)


def test_callable_structure_with_free_order() -> None:
    t, u, y = _data(TRUE)

    def model(p: dict[str, float]) -> foc.FOTF:
        return foc.FOTF([p["K"]], [0], [p["T"], 1.0], [p["a"], 0], delay=0.7)

    r = fit_fotf_time(t, u, y, structure=model, p0={"K": 1.0, "T": 1.0, "a": 1.0})
    assert r.success, r.message
    assert r.params["a"] == pytest.approx(0.8, rel=1e-6)


def test_unidentifiable_parameters_are_flagged() -> None:
    t, u, y = _data(TRUE)

    def model(p: dict[str, float]) -> foc.FOTF:  # only K1 * K2 is determined
        return foc.FOTF([p["K1"] * p["K2"]], [0], [1.5, 1.0], [0.8, 0], delay=0.7)

    r = fit_fotf_time(t, u, y, structure=model, p0={"K1": 1.0, "K2": 1.5})
    assert not r.success
    assert "not identifiable" in r.message
    assert not np.isfinite(r.stderr["K1"])


def test_fixed_parameter_by_equal_bounds() -> None:
    t, u, y = _data(TRUE)
    r = fit_fotf_time(t, u, y, structure="fofopdt", bounds={"L": (0.7, 0.7)})
    assert r.params["L"] == 0.7 and r.stderr["L"] == 0.0 and r.success
    assert r.params["alpha"] == pytest.approx(0.8, rel=1e-7)


def _coverage(trials: int, seed: int, n: int = 501) -> float:
    rng = np.random.default_rng(seed)
    t, u, y = _data(TRUE, n=n)
    hits = total = 0
    for _ in range(trials):
        r = fit_fotf_time(t, u, y + 0.02 * rng.standard_normal(t.size), structure="fofopdt")
        for k, v in TRUE.items():
            lo, hi = r.ci[k]
            hits += lo <= v <= hi
            total += 1
    return hits / total


def test_interval_coverage_fofopdt() -> None:
    assert abs(_coverage(12, 5) - 0.95) < 0.08


@pytest.mark.slow
def test_interval_coverage_fofopdt_large() -> None:
    assert abs(_coverage(250, 6) - 0.95) < 0.02


def test_select_model_by_aic_bic() -> None:
    rng = np.random.default_rng(0)
    t, u, y = _data(TRUE)
    yn = y + 0.01 * rng.standard_normal(t.size)
    fits = {
        "fofopdt": fit_fotf_time(t, u, yn, structure="fofopdt"),
        "foipdt": fit_fotf_time(t, u, yn, structure="foipdt"),
    }
    for crit in ("aic", "bic"):
        sel = select_model(fits, criterion=crit)
        assert sel.best == "fofopdt" and sel.result is fits["fofopdt"]
        assert sel.scores["fofopdt"] < sel.scores["foipdt"]
    with pytest.raises(ValueError, match="criterion"):
        select_model(fits, criterion="hqc")
    with pytest.raises(ValueError, match="at least one"):
        select_model({})
    # a list is named by position (it raised AttributeError: no attribute 'items')
    sel = select_model([fits["foipdt"], fits["fofopdt"]])
    assert sel.best == "1" and sel.result is fits["fofopdt"]
    with pytest.raises(TypeError, match="results must be a mapping"):
        select_model(fits["fofopdt"])


def test_bad_input() -> None:
    t, u, y = _data(TRUE, n=101)
    with pytest.raises(ValueError, match="structure must be one of"):
        fit_fotf_time(t, u, y, structure="K/(T s^a + 1)")
    with pytest.raises(ValueError, match="same length"):
        fit_fotf_time(t, u[:-1], y)
    # u and y swapped (MATLAB's iddata order is y, u): a step 'output' is constant
    with pytest.raises(ValueError, match=r"y \(the output\) is constant .* \(t, u, y\)"):
        fit_fotf_time(t, y, u)
    with pytest.raises(ValueError, match=r"u \(the input\) is constant"):
        fit_fotf_time(t, 0 * u, y)
    with pytest.raises(ValueError, match="unknown parameter 'Z'"):
        fit_fotf_time(t, u, y, p0={"Z": 1.0})
    with pytest.raises(ValueError, match="initial"):
        fit_fotf_time(t, u, y, initial="steady")
    with pytest.raises(ValueError, match="p0"):
        fit_fotf_time(t, u, y, structure=lambda p: foc.fotf("1/(s+1)"))
    with pytest.raises(ValueError, match="too few samples"):
        fit_fotf_time(t[:3], u[:3], y[:3])
    with pytest.raises(TypeError, match="structure must be"):
        fit_fotf_time(t, u, y, structure=3)
    with pytest.raises(ValueError, match="low <= high"):
        fit_fotf_time(t, u, y, bounds={"K": (2.0, 1.0)})


def test_general_input_without_start_values() -> None:
    """A random binary input: the default start comes from the grid search."""
    t = np.linspace(0.0, 30.0, 1501)
    rng = np.random.default_rng(3)
    u = np.r_[np.repeat(np.sign(rng.standard_normal(30)), 50), 1.0]
    tpl = TEMPLATES["fofopdt"]
    y = simulate_parts(tpl.parts(np.array([2.0, 0.7, 1.5, 0.8])), t, u, t[1], 1)
    r = fit_fotf_time(t, u, y, structure="fofopdt", order=1)
    assert r.success, r.message
    for k, v in TRUE.items():
        assert r.params[k] == pytest.approx(v, rel=1e-6), k
