"""QFT (Book §10.2): templates, bounds, exact slack, the book's (10.20) (erratum 17), tune_qft."""

from __future__ import annotations

import numpy as np
import pytest

from focontrol import fotf
from focontrol.design import (
    FactorTF,
    QFTSpecs,
    measure_qft,
    qft_bounds,
    qft_slack,
    tune_qft,
    uncertain_plant,
)


@pytest.fixture(scope="module")
def ps():
    return uncertain_plant(
        lambda k, tau: fotf(f"{k}*exp(-5s)/({tau}s+1)"),
        {"k": (2.0, 9.8), "tau": (380.0, 1200.0)},
        nominal={"k": 3.13, "tau": 433.33},
        n_grid=3,
    )


SPECS = QFTSpecs(
    omega=[0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 1.0, 10.0],
    wc=0.01, pm=50.0, noise=(10.0, -20.0), disturbance=(0.002, -20.0),
)  # fmt: skip

# Book (10.20); 1.8393 taken as the whole leading constant k_c x^mu
BOOK = FactorTF(1.8393, ((1, 0.011, 1, 0, 0.96), (8.8e-5, 1, 8.096e-5, 1, 1.76),
                         (0, 1, 1 / 0.29, 1, 2)))  # fmt: skip


def test_plant_set_has_vertices_and_nominal(ps) -> None:
    assert len(ps) == 10 and ps.params[0] == {"k": 3.13, "tau": 433.33}
    corners = {(p["k"], p["tau"]) for p in ps.params[1:]}
    assert {(2.0, 380.0), (2.0, 1200.0), (9.8, 380.0), (9.8, 1200.0)} <= corners
    t = ps.template([0.01])
    assert t[0, 0] == pytest.approx(3.13 * np.exp(-0.05j) / (4.3333j + 1))


def test_book_controller_erratum17(ps) -> None:
    a = measure_qft(BOOK, ps, SPECS)
    assert a["wcp"] == pytest.approx(0.0158, abs=1e-4)
    assert a["pm_min"] == pytest.approx(35.0, abs=0.2)
    assert a["s_db_max"] == pytest.approx(-16.4, abs=0.05)
    assert a["khf_db"] == pytest.approx(-57.8, abs=0.05)
    assert a["t_db_max"] < -20.0 and a["stable"]


def test_bounds_agree_with_exact_slack(ps) -> None:
    spec = QFTSpecs(omega=[0.002, 0.01], stability=3.0, sensitivity=[-20.0, 6.0])
    b = qft_bounds(ps, spec, phase_step=5.0, gain_step=0.5)
    assert b.feasible.all()
    rng = np.random.default_rng(1)
    for _ in range(30):
        k = int(rng.integers(2))
        i, j = int(rng.integers(b.phase.size)), int(rng.integers(b.gain.size))
        L0 = 10 ** (b.gain[j] / 20) * np.exp(1j * np.radians(b.phase[i]))
        loops = np.full(2, L0)
        sl = qft_slack(loops, ps, spec)
        bad = any(v[k] < 0 for v in sl.values())
        assert bad == any(f[k, i, j] for f in b.forbidden.values())
    # the sensitivity bound at 0.002 is a performance bound: forbidden below its curve
    assert np.nanmax(b.upper[0]) > 20.0


def test_infeasible_bounds_reported(ps) -> None:
    spec = QFTSpecs(omega=[0.01], sensitivity=-40.0, effort=-40.0)
    r = tune_qft(ps, spec, maxiter=2)
    assert not r.success and "allowed region" in r.message


@pytest.mark.parametrize("structure", ["follc", "fopid"])
def test_small_search_is_judged_on_the_remeasurement(structure) -> None:
    # a seeded, tiny search: whatever it finds is re-measured and judged honestly
    ps = uncertain_plant(
        lambda k, tau: fotf(f"{k}*exp(-5s)/({tau}s+1)"),
        {"k": (2.0, 9.8), "tau": (380.0, 1200.0)},
        nominal={"k": 3.13, "tau": 433.33},
        n_grid=2,
    )
    specs = QFTSpecs(omega=[0.002, 0.01, 0.1], wc=0.01, pm=50.0, noise=(10.0, -20.0),
                     disturbance=(0.002, -20.0))  # fmt: skip
    r = tune_qft(ps, specs, structure=structure, maxiter=1, seed=1)
    a = r.achieved
    again = measure_qft(r.controller, ps, specs)
    for k in ("pm_min", "s_db_max", "t_db_max", "khf_db", "wcp"):
        assert a[k] == pytest.approx(again[k])
    assert a["wcp"] == pytest.approx(0.01, rel=1e-6)  # the gain is fixed by the crossover
    ok = (a["stable"] and a["pm_min"] >= 49.9 and a["s_db_max"] <= -19.9
          and a["t_db_max"] <= -19.9 and a["slack_min_db"] >= -0.1)  # fmt: skip
    assert r.success == ok
    assert set(r.params) >= ({"k", "lam1", "mu"} if structure == "follc" else {"Kp", "Ki", "Kd"})


def test_bad_input(ps) -> None:
    with pytest.raises(ValueError, match="omega must be positive"):
        QFTSpecs(omega=[0.1, 0.01])
    with pytest.raises(ValueError, match="structure"):
        tune_qft(ps, SPECS, structure="pid")
    with pytest.raises(TypeError, match="specs must be a QFTSpecs"):
        tune_qft(ps, {"wc": 1.0})
    with pytest.raises(ValueError, match="outside"):
        uncertain_plant(lambda k: fotf(f"{k}/(s+1)"), {"k": (1, 2)}, nominal={"k": 3})


RELAXED = QFTSpecs(
    omega=[0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 1.0, 10.0],
    wc=0.01, pm=30.0, noise=(10.0, -20.0), disturbance=(0.001, -10.0),
)  # fmt: skip
X0 = [1.8393, 1 / 0.011, 0.96, 8.8e-5, 0.92, 1.76, 0.29]


@pytest.mark.slow
def test_seeded_design_meets_relaxed_specs_on_every_plant(ps) -> None:
    r = tune_qft(ps, RELAXED, maxiter=15, seed=0, x0=X0)
    assert r.success, r.message
    # independent check of every plant on a dense grid of the exact response
    w = np.logspace(-6, 2, 20000)
    for g in ps.plants:
        L = r.controller(1j * w) * g(1j * w)
        S = 1 / (1 + L)
        assert 20 * np.log10(np.max(np.abs(S[w <= 0.001]))) <= -10 + 0.1
        assert 20 * np.log10(np.max(np.abs((L * S)[w >= 10]))) <= -20
        i = np.flatnonzero(np.diff(np.sign(np.abs(L) - 1)))
        pm = (np.degrees(np.angle(L[i])) + 360) % 360 - 180
        assert np.min(pm) >= 30 - 0.2
    assert r.achieved["wcp"] == pytest.approx(0.01, rel=1e-3)


def test_x0_checked(ps) -> None:
    with pytest.raises(ValueError, match="x0 must give 7"):
        tune_qft(ps, RELAXED, maxiter=1, x0=[1.0, 2.0])
    with pytest.raises(ValueError, match="must be > 0"):
        tune_qft(ps, RELAXED, maxiter=1, x0=[-1.0, 1, 1, 1, 0.5, 1, 1])
