"""Tests of focontrol.analysis.root_locus (Book §2.3.2.3)."""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest

import focontrol as foc
from focontrol import NumericalError


def test_root_locus_chapter2_example2_crosses_at_075() -> None:
    """Q = l^2 - 2l + 1.25 + K: lambda = 1 +- j sqrt(0.25 + K), boundary arg = pi/4 at 0.75."""
    G = foc.fotf("1/(s-2s^0.5+1.25)")
    K = np.array([0.0, 0.5, 0.75, 1.0, 3.0])
    rl = foc.root_locus(G, K)
    ref = 1 + 1j * np.sqrt(0.25 + K)
    np.testing.assert_allclose(np.sort(rl.lambda_roots.imag, axis=1)[:, 1], ref.imag, rtol=1e-12)
    np.testing.assert_allclose(rl.lambda_roots.real, 1.0, rtol=1e-12)
    np.testing.assert_allclose(np.abs(rl.poles[2]), 2.0, rtol=1e-12)  # s = +-2j at K = 0.75
    np.testing.assert_allclose(rl.poles[2].real, 0.0, atol=1e-12)
    np.testing.assert_allclose(
        np.sort_complex(rl.poles[3]), [-0.25 - 2.2360680j, -0.25 + 2.2360680j], atol=1e-7
    )
    assert rl.stable.tolist() == [False, False, False, True, True]
    assert rl.q == 0.5 and rl.on_sheet.all()


def test_root_locus_chapter2_example1_no_structural_roots() -> None:
    """Ex. 1 at K = 1: the lambda-roots have |arg| > q pi = pi/6, so no principal-sheet pole."""
    rl = foc.root_locus(foc.fotf("1/(s^(2/3)-s^(1/2)+1/2)"), [1.0])
    assert not rl.on_sheet.any() and np.all(np.isnan(rl.poles))
    assert rl.stable[0]
    np.testing.assert_allclose(
        np.sort(np.abs(rl.lambda_roots[0])), [0.9491, 0.9491, 1.2905, 1.2905], atol=1e-4
    )


@pytest.mark.parametrize(
    "sys",
    [ct.tf([1, 3], [1, 6, 11, 6, 0]), ct.tf([1, 1], [1, 0.4, 4]), ct.tf(1, [1, 2, 2, 0])],
)
def test_root_locus_matches_python_control(sys: object) -> None:
    k = np.linspace(0.0, 40.0, 81)
    rl = foc.root_locus(sys, k)
    ref = ct.root_locus_map(sys, k).loci
    assert rl.poles.shape == ref.shape
    for i in range(k.size):
        d = np.min(np.abs(rl.poles[i][:, None] - ref[i][None, :]), axis=1)
        assert d.max() <= 1e-8 * max(1.0, np.abs(ref[i]).max())


def test_root_locus_branches_are_continuous() -> None:
    rl = foc.root_locus(foc.fotf("(s^0.5+2)/(s^1.5+s+0.5s^0.5+1)"))
    assert rl.gains[0] == 0.0 and rl.gains.size == 301
    steps = np.abs(np.diff(rl.lambda_roots, axis=0))
    scale = np.abs(rl.lambda_roots[1:]) + np.abs(rl.lambda_roots[:-1])
    assert np.max(steps / scale) < 0.1
    # start points are the open-loop poles
    np.testing.assert_allclose(
        np.sort_complex(rl.poles[0][rl.on_sheet[0]]), np.sort_complex(rl.open_loop_poles)
    )
    assert "RootLocusData(q=0.5" in repr(rl)


def test_root_locus_integer_model_in_s_squared() -> None:
    """q = 2 (only even powers) is refined to q = 1 so each lambda is one pole."""
    rl = foc.root_locus(foc.fotf("1/(s^2+1)"), [0.0, 3.0])
    assert rl.q == 1.0
    np.testing.assert_allclose(np.sort(rl.poles[1].imag), [-2.0, 2.0], rtol=1e-12)


def test_root_locus_rejects_sys() -> None:
    with pytest.raises(ValueError, match="delay-free"):
        foc.root_locus(foc.fotf("exp(-1s)/(s+1)"))
    with pytest.raises(ValueError, match="proper"):
        foc.root_locus(foc.fotf("s^1.5/(s^0.5+1)"))
    with pytest.raises(NumericalError, match="commensurate"):
        foc.root_locus(foc.FOTF([1.0], [0.0], [1.0, 1.0, 1.0], [math.sqrt(2), 1.0, 0.0]))
    with pytest.raises(TypeError, match="sys must be an FOTF"):
        foc.root_locus([1.0, 1.0])


def test_root_locus_rejects_gains() -> None:
    with pytest.raises(ValueError, match="gains"):
        foc.root_locus(foc.fotf("1/(s+1)"), [1.0, np.inf])
    with pytest.raises(ValueError, match="gains"):
        foc.root_locus(foc.fotf("1/(s+1)"), [])
