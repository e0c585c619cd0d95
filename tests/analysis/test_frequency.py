"""Tests of focontrol.analysis.frequency (Book §2.3.3.2, §2.3.4, §13.2.5)."""

from __future__ import annotations

import ast
import cmath
import math
from pathlib import Path

import control as ct
import mpmath
import numpy as np
import pytest

import focontrol as foc
from focontrol.analysis.frequency import _bracket_solve

W = np.logspace(-3, 3, 301)


def test_frequency_response_unpacks_like_python_control() -> None:
    G = foc.fotf("1/(s^1.5+1)")
    resp = foc.frequency_response(G, W)
    assert isinstance(resp, ct.FrequencyResponseData)
    mag, phase, omega = resp
    ref = 1.0 / (1.0 + W**1.5 * np.exp(1j * 0.75 * math.pi))  # closed form (2.74)
    np.testing.assert_allclose(omega, W)
    np.testing.assert_allclose(mag, np.abs(ref), rtol=1e-14)
    np.testing.assert_allclose(phase, np.angle(ref), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(resp.complex, ref, rtol=1e-14)


def test_frequency_response_1_over_s15_plus_1_figure_2_11() -> None:
    """Book Fig. 2.11: slope 0 -> -30 dB/dec, phase 0 -> -3pi/4, resonance 0.7937."""
    G = foc.fotf("1/(s^1.5+1)")
    mag, phase, _ = foc.frequency_response(G, np.array([1e-6, 1e4, 1e5]))
    assert 20 * math.log10(mag[0]) == pytest.approx(0.0, abs=1e-7)
    assert 20 * math.log10(mag[2] / mag[1]) == pytest.approx(-30.0, abs=1e-4)
    assert phase[0] == pytest.approx(0.0, abs=1e-8)
    assert phase[2] == pytest.approx(-0.75 * math.pi, abs=1e-6)
    # resonance: |G|^2 = 1/(x^2 + 2 cos(3pi/4) x + 1), x = w^1.5 -> x_r = -cos(3pi/4)
    wr = (-math.cos(0.75 * math.pi)) ** (2.0 / 3.0)
    assert wr == pytest.approx(0.7937005259840998, rel=1e-15)
    m, _, _ = foc.frequency_response(G, wr * np.array([1 - 1e-4, 1.0, 1 + 1e-4]))
    assert m[1] > m[0] and m[1] > m[2]
    assert m[1] == pytest.approx(1.0 / math.sin(0.75 * math.pi), rel=1e-14)  # (2.93)


@pytest.mark.parametrize("alpha", [0.3, 0.5, 1.0, 1.4, 1.8])
@pytest.mark.parametrize("A", [0.5, 3.0])
def test_frequency_response_bode_ideal_loop(alpha: float, A: float) -> None:
    """Bode's ideal loop A/s^alpha: constant phase -alpha pi/2, slope -20 alpha (§2.3.4)."""
    L = A * foc.fotf("s") ** (-alpha)
    mag, phase, _ = foc.frequency_response(L, W)
    np.testing.assert_allclose(phase, -alpha * math.pi / 2, rtol=1e-13)
    np.testing.assert_allclose(mag, A * W**-alpha, rtol=1e-13)
    # closed loop (2.84), magnitude (2.91)
    T = foc.feedback(L)
    m2, _, _ = foc.frequency_response(T, W)
    c = math.cos(alpha * math.pi / 2)
    ref = A / np.sqrt(W ** (2 * alpha) + 2 * A * W**alpha * c + A * A)
    np.testing.assert_allclose(m2, ref, rtol=1e-12)


def test_frequency_response_example_16_against_mpmath() -> None:
    """Book Example 16 (Fig. 13.13): the model of Example 14 on logspace(-2, 2)."""
    G = foc.FOTF([-2, -4], [0.63, 0], [2, 3.8, 2.6, 2.5, 1.5], [3.501, 2.42, 1.798, 1.31, 0])
    w = np.logspace(-2, 2, 50)
    H = foc.frequency_response(G, w).complex

    def ref_value(x: float) -> complex:
        with mpmath.workdps(30):
            s = mpmath.mpc(0, x)
            num = -2 * s ** mpmath.mpf("0.63") - 4
            den = (
                2 * s ** mpmath.mpf("3.501")
                + mpmath.mpf("3.8") * s ** mpmath.mpf("2.42")
                + mpmath.mpf("2.6") * s ** mpmath.mpf("1.798")
                + mpmath.mpf("2.5") * s ** mpmath.mpf("1.31")
                + mpmath.mpf("1.5")
            )
            return complex(num / den)

    for k in range(0, 50, 7):
        ref = ref_value(float(w[k]))
        assert abs(H[k] - ref) <= 1e-13 * abs(ref)


def test_frequency_response_delay_phase() -> None:
    G = foc.fotf("exp(-0.5s)/(s^0.5+1)")
    H = foc.frequency_response(G, W).complex
    ref = np.exp(-0.5j * W) / (1 + np.sqrt(W) * cmath.exp(0.25j * math.pi))
    np.testing.assert_allclose(H, ref, rtol=1e-13)


@pytest.mark.parametrize(
    "sys",
    [
        ct.tf([1, 2], [1, 3, 5, 1]),
        ct.tf([3], [1, 0.2, 4, 0]),
        ct.ss([[-1, 2], [-3, -4]], [[1], [0]], [[1, 1]], [[0.5]]),
    ],
    ids=["tf", "tf-integrator", "ss"],
)
def test_frequency_response_matches_python_control(sys: object) -> None:
    ours = foc.frequency_response(sys, W).complex
    ref = ct.frequency_response(sys, W).complex
    np.testing.assert_allclose(ours, ref, rtol=1e-11)


def test_frequency_response_foss_siso_and_mimo() -> None:
    A = [[-1.0, 0.5], [0.0, -2.0]]
    sys = foc.FOSS(A, [[1.0], [1.0]], [[1.0, 0.0]], [[0.0]], 0.7)
    H = foc.frequency_response(sys, W).complex
    np.testing.assert_allclose(H, sys.to_fotf()(1j * W), rtol=1e-11)
    mimo = foc.FOSS(A, np.eye(2), [[1.0, 2.0], [0.0, 1.0], [1.0, 1.0]], np.zeros((3, 2)), 0.7)
    resp = foc.frequency_response(mimo, W)
    assert resp.complex.shape == (3, 2, W.size)
    g = mimo.to_fotf()
    np.testing.assert_allclose(resp.complex[2, 1], g[2][1](1j * W), rtol=1e-10, atol=1e-14)


def test_frequency_response_list_and_default_grid() -> None:
    lst = foc.frequency_response([foc.fotf("1/(s^0.5+1)"), ct.tf(1, [1, 1])], W)
    assert len(lst) == 2
    assert isinstance(lst[0], ct.FrequencyResponseData)
    resp = foc.frequency_response(foc.fotf("1/(s^1.5+100)"), name="plant")
    w = resp.omega
    assert w.size == 1000 and w[0] <= 100 ** (1 / 1.5) / 10 and w[-1] >= 100 ** (1 / 1.5) * 10
    assert resp.sysname == "plant"
    r2 = foc.frequency_response(foc.fotf("1/(s+1)"), omega_limits=(0.1, 10.0), omega_num=11)
    np.testing.assert_allclose(r2.omega, np.logspace(-1, 1, 11))


@pytest.mark.parametrize("omega", [[-1.0, 1.0], [0.0, 1.0], [1.0, np.nan], [[1.0, 2.0]], []])
def test_frequency_response_rejects_omega(omega: object) -> None:
    with pytest.raises(ValueError, match="omega"):
        foc.frequency_response(foc.fotf("1/(s+1)"), omega)


def test_frequency_response_rejects_omega_limits() -> None:
    with pytest.raises(ValueError, match="omega_limits"):
        foc.frequency_response(foc.fotf("1/(s+1)"), omega_limits=(10.0, 1.0))


@pytest.mark.parametrize("bad", [3j, np.eye(2), None])
def test_frequency_response_rejects_sysdata(bad: object) -> None:
    with pytest.raises(TypeError, match=r"sysdata must be an FOTF, a FOSS, a model string"):
        foc.frequency_response(bad, W)


def test_frequency_response_rejects_discrete_time() -> None:
    with pytest.raises(ValueError, match="continuous-time"):
        foc.frequency_response(ct.tf([1], [1, -0.5], 0.1), W)


def test_bracket_solve_vectorized_machine_precision() -> None:
    c = np.array([0.3, 2.0, 7.5])
    x = _bracket_solve(lambda x: x**3 - c, np.zeros(3), np.full(3, 3.0))
    np.testing.assert_allclose(x, np.cbrt(c), rtol=4e-16)


def test_my_modules_do_not_import_matplotlib_at_module_level() -> None:
    """matplotlib (and control) only inside functions (STYLE §5, lazy plotting)."""
    root = Path(foc.__file__).parent
    files = [
        root / "analysis" / f
        for f in ("frequency.py", "margins.py", "stability.py", "norms.py", "root_locus.py")
    ]
    files += list((root / "plot").glob("*.py"))
    for f in files:
        tree = ast.parse(f.read_text())
        for node in tree.body:
            if isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                mods = [node.module or ""]
            else:
                continue
            for m in mods:
                assert not m.startswith(("matplotlib", "control")), f"{f.name} imports {m}"
