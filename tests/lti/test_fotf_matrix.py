"""FOTFMatrix: construction, names, algebra vs element-wise SISO and python-control, analysis."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import scipy.linalg as sla

import focontrol as foc
from focontrol.lti import (
    FOSS,
    FOTF,
    FOTFMatrix,
    append,
    mimo_interconnect,
    mimo_parallel,
    mimo_series,
)

S = np.array([0.3j, 1.0 + 2.0j, 5j, 0.7 - 0.2j, 20.0 + 1j])

G = FOTFMatrix(
    [["1/(s^0.5+1)", "0.5/(s^1.2+2)"], [1, "2/(s^1.5+s^0.5+1)"]],
    inputs=["u1", "u2"],
    outputs=["y1", "y2"],
)
H = FOTFMatrix([["s^0.3/(s+1)", 2], ["1/(s^0.8+3)", "1/(s+4)"]])

# an integer-order stable MIMO state space (references: python-control, Lyapunov, Hamiltonian)
A_INT = np.array([[-1.0, 2.0, 0.0], [-2.0, -1.0, 0.5], [0.0, 0.3, -3.0]])
B_INT = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, -1.0]])
C_INT = np.array([[1.0, 0.0, 1.0], [0.0, 2.0, -1.0]])
D_INT = np.zeros((2, 2))


def _int_matrix() -> FOTFMatrix:
    return FOTFMatrix(FOSS(A_INT, B_INT, C_INT, D_INT, 1.0))


def test_construction_names_and_indexing() -> None:
    assert G.shape == (2, 2) and G.input_labels == ["u1", "u2"]
    d = FOTFMatrix([[1, 2, 3]])
    assert d.input_labels == ["u[0]", "u[1]", "u[2]"] and d.output_labels == ["y[0]"]
    assert FOTFMatrix([[1], [2]], inputs="r").input_labels == ["r"]
    assert FOTFMatrix([[1, 2]], inputs="r").input_labels == ["r[0]", "r[1]"]
    assert G["y2", "u2"] == foc.fotf("2/(s^1.5+s^0.5+1)")
    assert G[1, 0] == FOTF(1.0) and G[-1, "u1"] == FOTF(1.0)
    sub = G[:, "u2"]
    assert sub.shape == (2, 1) and sub.input_labels == ["u2"] and sub.output_labels == ["y1", "y2"]
    assert G[["y2"], :].output_labels == ["y2"]
    np.testing.assert_allclose(G(S)[:, 0, 1], G[0, 1](S), rtol=1e-15)
    assert FOTFMatrix("1/(s^0.5+1)").issiso()


def test_bad_input() -> None:
    with pytest.raises(ValueError, match="equal length"):
        FOTFMatrix([[1, 2], [3]])
    with pytest.raises(ValueError, match="inputs"):
        FOTFMatrix([[1, 2]], inputs=["a"])
    with pytest.raises(ValueError, match="distinct"):
        FOTFMatrix([[1, 2]], inputs=["a", "a"])
    with pytest.raises(KeyError, match="no input named"):
        G["y1", "v"]
    with pytest.raises(IndexError):
        G[2, 0]
    with pytest.raises(TypeError, match="G\\[output, input\\]"):
        G[0]
    with pytest.raises(ValueError, match="multiply"):
        G * FOTFMatrix([[1, 2, 3]])
    with pytest.raises(ValueError, match="shapes"):
        G + FOTFMatrix([[1, 2]])
    with pytest.raises(TypeError):
        FOTFMatrix([[object()]])
    with pytest.raises(ValueError, match="sign"):
        G.feedback(sign=0)


def test_algebra_matches_elementwise_siso() -> None:
    Gs, Hs = G(S), H(S)
    np.testing.assert_allclose((G + H)(S), Gs + Hs, rtol=1e-12)
    np.testing.assert_allclose((G - H)(S), Gs - Hs, rtol=1e-12)
    np.testing.assert_allclose((G * H)(S), Gs @ Hs, rtol=1e-12)
    np.testing.assert_allclose((2 * G)(S), 2 * Gs, rtol=1e-14)
    k = foc.fotf("1/(s^0.5+2)")
    np.testing.assert_allclose((G * k)(S), Gs * k(S)[:, None, None], rtol=1e-12)
    np.testing.assert_allclose(mimo_series(G, H)(S), Hs @ Gs, rtol=1e-12)
    # a SISO stage acts on every channel; two MIMO stages must chain
    np.testing.assert_allclose(mimo_series(G, k)(S), Gs * k(S)[:, None, None], rtol=1e-12)
    with pytest.raises(ValueError, match="cannot multiply"):
        mimo_series(G, append(G, k))
    np.testing.assert_allclose(mimo_parallel(G, H)(S), Gs + Hs, rtol=1e-12)
    ap = append(G, k)
    assert ap.shape == (3, 3)
    np.testing.assert_allclose(ap(S)[:, :2, :2], Gs, rtol=1e-15)
    np.testing.assert_allclose(ap(S)[:, 2, 2], k(S), rtol=1e-15)
    assert np.all(ap(S)[:, 2, :2] == 0)
    # feedback: (I + G H)^-1 G pointwise
    F = G.feedback(H)
    ref = np.linalg.solve(np.eye(2) + Gs @ Hs, Gs)
    np.testing.assert_allclose(F(S), ref, rtol=1e-11)
    Fp = G.feedback(1, sign=1)
    np.testing.assert_allclose(Fp(S), np.linalg.solve(np.eye(2) - Gs, Gs), rtol=1e-11)


def test_interconnect_by_names_equals_feedback() -> None:
    plant = FOTFMatrix(G, inputs=["e1", "e2"], outputs=["y1", "y2"])
    summ = FOTFMatrix(
        [[1, 0, -1, 0], [0, 1, 0, -1]], inputs=["r1", "r2", "y1", "y2"], outputs=["e1", "e2"]
    )
    T = mimo_interconnect([plant, summ], inplist=["r1", "r2"], outlist=["y1", "y2"])
    assert T.input_labels == ["r1", "r2"] and T.output_labels == ["y1", "y2"]
    np.testing.assert_allclose(T(S), G.feedback()(S), rtol=1e-11)
    with pytest.raises(ValueError, match="neither"):
        mimo_interconnect([plant], inplist=["r1"], outlist=["y1"])


def test_integer_order_vs_python_control() -> None:
    Gi = _int_matrix()
    ss = control.ss(A_INT, B_INT, C_INT, D_INT)
    w = np.logspace(-2, 2, 50)
    ref = ss(1j * w)  # (p, m, N)
    frd = Gi.frequency_response(w)
    assert frd.input_labels == ["u[0]", "u[1]"]
    np.testing.assert_allclose(frd.frdata, ref, rtol=1e-12)
    tf = Gi.to_control()
    np.testing.assert_allclose(tf(1j * w), ref, rtol=1e-12)
    back = FOTFMatrix.from_control(tf)
    np.testing.assert_allclose(back(1j * w), np.moveaxis(ref, -1, 0), rtol=1e-12)
    # feedback vs python-control's pointwise loop
    F = Gi.feedback()
    Gw = np.moveaxis(ref, -1, 0)
    # closed on the minimal realization: expanded entry products (degree 12) would
    # lose ~3 digits near the lightly damped pair (omega ~ 1.5)
    np.testing.assert_allclose(F(1j * w), np.linalg.solve(np.eye(2) + Gw, Gw), rtol=1e-12)
    # SISO entry norms vs python-control
    g11 = control.ss(A_INT, B_INT[:, :1], C_INT[:1], D_INT[:1, :1])
    assert Gi[0, 0].to_control() is not None
    assert foc.h2norm(Gi[0, 0]) == pytest.approx(control.norm(g11, 2), rel=1e-10)


def test_mimo_norms_vs_lyapunov_and_hamiltonian() -> None:
    Gi = _int_matrix()
    P = sla.solve_continuous_lyapunov(A_INT, -B_INT @ B_INT.T)
    h2_ref = math.sqrt(float(np.trace(C_INT @ P @ C_INT.T)))
    assert Gi.h2norm() == pytest.approx(h2_ref, rel=1e-9)

    def has_axis_eig(gam: float) -> bool:  # Boyd-Balakrishnan (D = 0)
        Hm = np.block([[A_INT, B_INT @ B_INT.T / gam], [-C_INT.T @ C_INT / gam, -A_INT.T]])
        ev = np.linalg.eigvals(Hm)
        return bool(np.any(np.abs(ev.real) < 1e-9 * max(1.0, np.max(np.abs(ev)))))

    lo, hi = 1e-3, 1e3
    for _ in range(120):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if has_axis_eig(mid) else (lo, mid)
    val, wpk = Gi.hinfnorm()
    assert val == pytest.approx(hi, rel=1e-9)
    sv = np.linalg.svd(control.ss(A_INT, B_INT, C_INT, D_INT)(1j * wpk), compute_uv=False)
    assert sv[0] == pytest.approx(val, rel=1e-12)
    assert G.h2norm() == math.inf  # the constant entry
    assert FOTFMatrix([["1/(s^0.5-1)"]]).hinfnorm() == (math.inf, math.inf)


def test_fractional_h2_is_the_sum_of_entry_norms() -> None:
    M = FOTFMatrix([["1/(s^1.5+1)", "1/(s^1.2+2)"]])
    ref = math.hypot(foc.h2norm(M[0, 0]), foc.h2norm(M[0, 1]))
    assert M.h2norm() == pytest.approx(ref, rel=1e-14)
    w = np.logspace(-2, 2, 9)
    np.testing.assert_allclose(
        M.singular_values(w)[0],
        np.sqrt(np.abs(M[0, 0](1j * w)) ** 2 + np.abs(M[0, 1](1j * w)) ** 2),
        rtol=1e-13,
    )


def test_book_ch3_example1_foss_round_trip_and_stability() -> None:
    """Book §3.1 Ex. 1: immersed plate, G = 1/(l^4 + 0.5 l^3 + 0.5), l = s^0.5, stable."""
    A = [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-0.5, 0, 0, -0.5]]
    m = FOSS(A, [[0], [0], [0], [1]], [[1, 0, 0, 0]], [[0]], 0.5)
    M = FOTFMatrix(m)
    np.testing.assert_allclose(M[0, 0](S), foc.fotf("1/(s^2+0.5s^1.5+0.5)")(S), rtol=1e-12)
    rep = M.stability()
    assert rep.stable and M.is_stable()
    f = M.to_foss()
    lam = np.linalg.eigvals(f.A)
    np.testing.assert_allclose(
        np.sort(np.abs(np.angle(lam))), [0.8704, 0.8704, 2.4855, 2.4855], atol=1e-4
    )
    np.testing.assert_allclose(f(S), m(S), rtol=1e-11)


def test_realization_poles_and_transmission_zeros() -> None:
    # det = (1 - l) / ((l + 1)^2 (l + 3)) in l = s^0.5: a zero at l = 1, i.e. s = 1
    M = FOTFMatrix([["1/(s^0.5+1)", "2/(s^0.5+3)"], ["1/(s^0.5+1)", "1/(s^0.5+1)"]])
    z = M.zeros()
    np.testing.assert_allclose(z, [1.0], rtol=1e-10)
    f = M.to_foss()
    assert f.nstates == 3  # McMillan degree: (l + 1) twice merged, (l + 3)
    np.testing.assert_allclose(f(S), M(S), rtol=1e-11)
    assert M.poles().size == 0  # l = -1, -3 are not on the principal sheet
    Mi = FOTFMatrix([["1/(s+1)", "2/(s+3)"], ["1/(s+1)", "1/(s+1)"]])
    # McMillan poles: the 2 x 2 minor (1 - s)/((s + 1)^2 (s + 3)) has -1 twice
    np.testing.assert_allclose(np.sort(Mi.poles().real), [-3.0, -1.0, -1.0], rtol=1e-7)
    np.testing.assert_allclose(Mi.zeros(), [1.0], rtol=1e-10)
    with pytest.raises(ValueError, match="square"):
        FOTFMatrix([[1, "1/(s+1)"]]).zeros()


def test_time_responses_match_siso_channels() -> None:
    t = np.linspace(0, 5, 501)
    r = G.step_response(t)
    assert r.outputs.shape == (2, 2, t.size)
    assert r.output_labels == ["y1", "y2"] and r.trace_labels == ["From u1", "From u2"]
    for i in range(2):
        for j in range(2):
            ref = foc.step_response(G[i, j], t).outputs
            np.testing.assert_allclose(r.outputs[i, j], ref, rtol=1e-12, atol=1e-14)
    u = np.vstack([np.sin(t), np.ones_like(t)])
    fr = G.forced_response(t, u)
    ref = (
        foc.forced_response(G[1, 0], t, u[0]).outputs
        + foc.forced_response(G[1, 1], t, u[1]).outputs
    )
    np.testing.assert_allclose(fr.outputs[1], ref, rtol=1e-10, atol=1e-12)
    imp = G[:, "u2"].impulse_response(t)
    assert imp.outputs.shape[0] == 2


def test_analysis_functions_accept_transfer_matrices() -> None:
    Gi = _int_matrix()
    assert foc.h2norm(Gi) == Gi.h2norm()
    assert foc.hinfnorm(Gi) == Gi.hinfnorm()
    rep = foc.stability(G)
    assert rep.stable and rep.message.startswith("stable: all 4 entries")
    bad = FOTFMatrix([["1/(s^0.5+1)", "1/(s^2.3+1)"]], inputs=["a", "b"])
    r2 = foc.stability(bad)
    assert not r2.stable and "y[0] <- b" in r2.message and r2.n_unstable == 2


def test_mimo_foss_round_trip_fractional() -> None:
    """A 2 x 2 commensurate FOSS (alpha = 0.5): transfer matrix, minimal realization, poles."""
    m = FOSS(0.5 * A_INT, B_INT, C_INT, [[0.0, 0.1], [0.0, 0.0]], 0.5)
    M = FOTFMatrix(m, inputs=["f", "g"], outputs=["x", "v"])
    np.testing.assert_allclose(M(S), m(S), rtol=1e-10)
    f = M.to_foss()
    assert f.nstates == 3 and f.alpha == 0.5
    np.testing.assert_allclose(f(S), m(S), rtol=1e-9)
    np.testing.assert_allclose(
        np.sort_complex(M.poles()), np.sort_complex(m.poles()), rtol=1e-8, atol=1e-12
    )
    assert M.is_stable() == m.is_stable()
