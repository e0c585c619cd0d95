"""CRONE 1, 2 and 3 (Book §10.1): re-measured loops, ideal-loop closed forms, erratum 14."""

from __future__ import annotations

import math

import numpy as np
import pytest

from focontrol import fotf
from focontrol.analysis import hinfnorm
from focontrol.design import (
    crone1,
    crone2,
    crone3,
    ideal_loop,
    nichols_damping,
    uncertain_plant,
)


@pytest.mark.parametrize("alpha", [1.2, 1.5, 1.8])
def test_damping_locus_at_unit_gain_is_ideal_loop_damping(alpha: float) -> None:
    z = nichols_damping(1.0, -alpha * math.pi / 2)
    assert z == pytest.approx(-math.cos(math.pi / alpha), abs=1e-12)


def test_damping_locus_domain() -> None:
    # far from the critical point (X > 0) the locus is not defined
    assert math.isnan(nichols_damping(10.0, -math.pi / 2))
    assert nichols_damping(1.0, -math.pi) == pytest.approx(0.0, abs=1e-7)
    with pytest.raises(ValueError, match="gain must be > 0"):
        nichols_damping(0.0, 1.0)


@pytest.mark.parametrize("alpha", [1.3, 1.6])
def test_ideal_loop_modulus_margin_is_sin(alpha: float) -> None:
    # erratum 11: sin(alpha pi/2) is min |1 + F| (the modulus margin)
    from focontrol.design._specs import closed_loops

    s, t = closed_loops(ideal_loop(1.0, alpha))
    assert 1.0 / hinfnorm(s)[0] == pytest.approx(math.sin(alpha * math.pi / 2), rel=1e-6)
    assert hinfnorm(t)[0] == pytest.approx(1.0 / math.sin(alpha * math.pi / 2), rel=1e-6)


def test_crone1_remeasured() -> None:
    r = crone1("1/(s*(s+1))", 1.0, 60.0, gain_range=(0.5, 2.0))
    assert r.success, r.message
    assert r.achieved["wcp"] == pytest.approx(1.0, rel=1e-8)
    assert r.achieved["pm"] == pytest.approx(60.0, abs=1e-6)
    assert r.params["alpha"] == pytest.approx((60 - 180 + 135) / 90)
    # the plant phase is not flat: the margin moves with the gain
    assert r.achieved["pm_min"] < 55 < 65 < r.achieved["pm_max"]


def test_crone1_needs_order_in_range() -> None:
    r = crone1("1/(s+1)^6", 10.0, 60.0)
    assert not r.success and "outside [-2, 2]" in r.message


def test_crone2_constant_phase_band_and_modulus_margin() -> None:
    r = crone2("1/((s+1)*(0.1s+1))", 1.0, 1.5, gain_range=(0.3, 3.0))
    assert r.success, r.message
    a = r.achieved
    assert a["pm"] == pytest.approx(45.0, abs=0.05)
    assert a["modulus_margin"] == pytest.approx(math.sin(0.75 * math.pi), abs=5e-3)
    assert a["modulus_margin_ideal"] == pytest.approx(math.sin(0.75 * math.pi))
    assert a["zeta_ideal"] == pytest.approx(0.5)
    # gain-like uncertainty inside the band leaves the margins in place
    assert a["pm_max"] - a["pm_min"] < 1.5
    assert a["stable_all"]
    # the controller times the plant is the loop
    w = np.array([0.3, 1.0, 3.0])
    L = r.controller(1j * w) * fotf("1/((s+1)*(0.1s+1))")(1j * w)
    assert np.allclose(np.abs(L[1]), 1.0, rtol=1e-9)


def test_crone2_bad_input() -> None:
    with pytest.raises(ValueError, match="minimum-phase"):
        crone2("(1-s)/((s+1)*(0.1s+1))", 1.0, 1.5)
    with pytest.raises(ValueError, match="alpha"):
        crone2("1/(s+1)", 1.0, 2.5)
    with pytest.raises(ValueError, match="band"):
        crone2("1/(s+1)", 1.0, 1.5, band=(2.0, 10.0))
    with pytest.raises(ValueError, match="improper"):
        crone2("1/(s+1)^3", 1.0, 1.5, nf=1)


@pytest.fixture(scope="module")
def plant_set():
    return uncertain_plant(
        lambda k, p: fotf(f"{k}/((s+1)*(s/{p}+1))"),
        {"k": (0.5, 2.0), "p": (3.0, 20.0)},
        nominal={"k": 1.0, "p": 8.0},
        n_grid=2,
    )


def test_crone3_every_plant_remeasured(plant_set) -> None:
    r = crone3(plant_set, 2.0, 1.0)
    assert r.success, r.message
    n = len(plant_set)
    a = r.achieved
    assert a["mr_db_0"] == pytest.approx(1.0, abs=0.05)
    # every plant re-measured independently, on the exact loop
    for i, g in enumerate(plant_set.plants):
        w = np.logspace(-2, 3, 4000)
        L = r.controller(1j * w) * g(1j * w)
        peak = 20 * np.log10(np.max(np.abs(L / (1 + L))))
        assert a[f"mr_db_{i}"] == pytest.approx(peak, abs=0.05)
        assert a[f"stable_{i}"]
    assert a["mr_db_max"] == max(a[f"mr_db_{i}"] for i in range(n))
    # the tilt beats the real-order template (b = 0) on the worst resonance
    r0 = crone3(plant_set, 2.0, 1.0, b=0.0)
    assert r.achieved["mr_db_max"] < r0.achieved["mr_db_max"] - 0.5


def test_crone3_bad_input(plant_set) -> None:
    with pytest.raises(ValueError, match="b must be"):
        crone3(plant_set, 2.0, 1.0, b=5.0)
    with pytest.raises(ValueError, match="stable"):
        crone3([fotf("1/(s-1)")], 1.0, 1.0)


def test_book_benchmark_peak_erratum14() -> None:
    # Book (10.11)-(10.14): the printed controller gives 1.57 dB on F_1, not <= 1 dB
    import control as ct

    T = 0.05

    def plant(n4, n3, a4, a3, a2, a1):
        return ct.tf([n3, n4], [1, a1, a2, a3, a4], T)

    F = [
        plant(0.50666, 0.28261, 0.88642, -1.31608, 1.58939, -1.41833),
        plant(0.18123, 0.10276, 0.89413, -1.84083, 2.20265, -1.99185),
        plant(0.10407, 0.06408, 0.87129, -1.93353, 2.31962, -2.09679),
    ]
    C = ct.tf(
        [0.41053, -0.87043, -0.2082, 1.60318, -0.80347, -0.580113, 0.607639, -0.14614],
        [1, -0.73491, -1.68605, 1.32411, 0.58878, -0.54187, 0.10323, -0.05328],
        T,
    )
    w = np.linspace(1e-3, math.pi / T, 100001)
    z = np.exp(1j * w * T)
    peaks = []
    for Fi in F:
        L = C(z) * Fi(z)
        peaks.append(20 * np.log10(np.max(np.abs(L / (1 + L)))))
        assert np.max(np.abs(ct.feedback(C * Fi).poles())) < 1
    assert peaks[0] == pytest.approx(1.57, abs=0.01)
    assert max(peaks[1:]) < 0.01
