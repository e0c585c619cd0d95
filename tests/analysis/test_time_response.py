"""Tests of focontrol.analysis.time_response (step/impulse/forced/initial)."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

import focontrol as foc
from focontrol.analysis import DelayInterpolationWarning
from focontrol.special import gl_weights
from tests._eoc import observed_order
from tests.analysis._refs import ml_mp, talbot

try:
    import focontrol.special.mittag_leffler

    HAVE_ML = True
except ImportError:  # pragma: no cover - until the special package provides it
    HAVE_ML = False
needs_ml = pytest.mark.skipif(not HAVE_ML, reason="needs focontrol.special.mittag_leffler")

# focontrol.special.mittag_leffler may report a 1e-14 (instead of 1e-15) contour
# tolerance; that is far below every tolerance asserted here


def _grid(tf: float, n: int) -> np.ndarray:
    return np.linspace(0.0, tf, n)


def _plain_gl(a, na, b, nb, u, h):
    """O(N^2) GL recursion of the equation integrated beta = max(na) times.

    a0 y + sum_i a_i I^(beta - na_i) y = sum_j b_j I^(beta - nb_j) u with the
    GL sums of Book eq. (2.34) for every I^d and y_0 = 0 (Book eq. (2.35)),
    solved sample by sample; all samples of u count.
    """
    n = u.size
    beta = max(na)
    rhs = np.zeros(n)
    for bj, gj in zip(b, nb, strict=True):
        w = gl_weights(gj - beta, n)
        rhs += bj * h ** (beta - gj) * np.array([np.dot(w[: k + 1], u[k::-1]) for k in range(n)])
    col = np.zeros(n)
    for ai, bi in zip(a, na, strict=True):
        col += ai * h ** (beta - bi) * gl_weights(bi - beta, n)
    y = np.zeros(n)
    for k in range(1, n):
        y[k] = (rhs[k] - np.dot(col[1 : k + 1], y[k - 1 :: -1][:k])) / col[0]
    return y


def _fomcon_gl(a, na, b, nb, u, h):
    """The differential-form GL recursion of fode_sol (Book eq. (13.20))."""
    n = u.size
    rhs = np.zeros(n)
    for bj, gj in zip(b, nb, strict=True):
        rhs += bj * h ** (-gj) * np.convolve(gl_weights(gj, n), u)[:n]
    wsum = np.sum([ai * h ** (-bi) * gl_weights(bi, n) for ai, bi in zip(a, na, strict=True)], 0)
    y = np.zeros(n)
    for k in range(1, n):
        y[k] = (rhs[k] - np.dot(wsum[1 : k + 1], y[k - 1 :: -1][:k])) / wsum[0]
    return y


# ------------------------------------------------------------ conventions
def test_step_response_unpacks_like_python_control() -> None:
    G = foc.fotf("1/(s^0.5 + 1)")
    resp = foc.step_response(G)
    assert isinstance(resp, control.TimeResponseData)
    t, y = foc.step_response(G)
    assert t.shape == y.shape and t[0] == 0.0
    assert np.allclose(np.diff(t), t[1] - t[0])
    _ref_t, ref_y = control.step_response(control.tf([1], [1, 1]))
    assert ref_y.ndim == y.ndim


@needs_ml
def test_step_response_records_method_choice() -> None:
    G = foc.fotf("1/(s^0.5 + 1)")
    assert foc.step_response(G, 2.0).method == "exact"
    r = foc.step_response(G, 2.0, method="gl", order=2)
    assert r.method == "gl" and r.order == 2 and "gl, order=2" in r.title
    loop = foc.feedback(foc.fotf("exp(-1s)/(s^0.5 + 1)"))
    assert foc.step_response(loop, 3.0).method == "gl"
    noncomm = foc.fotf("1/(s^1.41421356 + s^0.5 + 1)")
    assert foc.step_response(noncomm, 2.0).method == "gl"


def test_step_response_default_grid_from_slowest_pole() -> None:
    t, _ = foc.step_response(foc.fotf("1/(s + 1)"), method="gl")
    assert 6.0 <= t[-1] <= 8.0
    t2, _ = foc.step_response(foc.fotf("1/(s + 1)") * foc.fotf("exp(-2s)"), method="gl")
    assert t2[-1] == pytest.approx(t[-1] + 2.0, rel=1e-2)
    assert abs(2.0 / t2[1] - round(2.0 / t2[1])) < 1e-9  # the delay is a multiple of h
    t3, _ = foc.step_response(foc.fotf("1/(s^0.5 + 0.1)"), method="gl")
    assert t3[-1] > 100.0  # slow algebraic tail: 10 / 0.1^(1/0.5)
    # final time only: the number of samples is chosen
    t4, _ = foc.step_response(foc.fotf("1/(s + 1)"), 3.0, method="gl")
    assert t4[-1] == 3.0 and t4.size >= 101


# ------------------------------------------------------ gl: Toeplitz vs loop
@pytest.mark.parametrize(
    ("model", "a", "na", "b", "nb"),
    [
        pytest.param(
            "1/(0.8s^2.2 + 0.5s^0.9 + 1)", [0.8, 0.5, 1], [2.2, 0.9, 0], [1], [0], id="3term"
        ),
        pytest.param(
            "(s^0.5 + 1)/(0.8s^2.2 + 0.5s^0.9 + 1)", [0.8, 0.5, 1], [2.2, 0.9, 0], [1, 1], [0.5, 0],
            id="with-zero",
        ),
        pytest.param(
            "(s^1.2 + 3s^0.4 + 5)/(s^1.6 + 10s^1.2 + 35s^0.8 + 50s^0.4 + 24)",
            [1, 10, 35, 50, 24], [1.6, 1.2, 0.8, 0.4, 0], [1, 3, 5], [1.2, 0.4, 0],
            id="book-ex6",
        ),
    ],
)
def test_step_response_gl_equals_plain_recursion(model, a, na, b, nb) -> None:
    h = 0.01
    t = np.arange(600) * h
    y = foc.step_response(foc.fotf(model), t, method="gl", order=1).outputs
    ref = _plain_gl(a, na, b, nb, np.ones(t.size), h)
    assert np.max(np.abs(y - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_step_response_gl_and_fode_sol_loop_differ_by_o_h() -> None:
    # fode_sol's differential-form loop (y_0 = 0) is another first-order GL
    # scheme: it differs from the integrated form through the residual of
    # its row 0, and the difference vanishes like h
    G = foc.fotf("1/(0.8s^2.2 + 0.5s^0.9 + 1)")
    hs, diffs = [], []
    for h in (0.04, 0.02, 0.01):
        t = np.arange(round(4 / h) + 1) * h
        y = foc.step_response(G, t, method="gl", order=1).outputs
        fom = _fomcon_gl([0.8, 0.5, 1], [2.2, 0.9, 0], [1], [0], np.ones(t.size), h)
        hs.append(h)
        diffs.append(np.max(np.abs(y - fom)))
    assert observed_order(hs, diffs) >= 0.9


def test_forced_response_gl_equals_plain_recursion_random_input() -> None:
    rng = np.random.default_rng(3)
    h = 0.02
    t = np.arange(500) * h
    u = rng.normal(size=t.size)
    G = foc.fotf("(s^0.5 + 1)/(0.8s^2.2 + 0.5s^0.9 + 1)")
    y = foc.forced_response(G, t, u, method="gl", order=1).outputs
    ref = _plain_gl([0.8, 0.5, 1], [2.2, 0.9, 0], [1, 1], [0.5, 0], u, h)
    assert np.max(np.abs(y - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_forced_response_first_sample_counts() -> None:
    G = foc.fotf("1/(s^0.7 + 2)")
    t = _grid(2.0, 201)
    ys = foc.step_response(G, t, method="gl", order=1).outputs
    yf = foc.forced_response(G, t, np.ones(t.size), method="gl", order=1).outputs
    np.testing.assert_allclose(yf, ys, rtol=1e-12, atol=1e-14)
    # dropping u_0 (what fode_sol does) changes the response by O(h^alpha)
    u = np.ones(t.size)
    u[0] = 0.0
    yd = foc.forced_response(G, t, u, method="gl", order=1).outputs
    assert np.max(np.abs(yd - ys)) > 1e-3


# --------------------------------------------- gl: orders against closed forms
@pytest.mark.parametrize("order", [1, 2, 3])
@pytest.mark.parametrize("alpha", [0.5, 1.5])
def test_step_response_gl_order_closed_form(order: int, alpha: float) -> None:
    G = foc.FOTF([1.0], [0.0], [1.0, 1.0], [alpha, 0.0])
    tf = 2.0
    exact = 1.0 - ml_mp(-(tf**alpha), alpha)  # 1 - E_alpha(-t^alpha)
    hs, errs = [], []
    for n in (101, 201, 401, 801):
        y = foc.step_response(G, _grid(tf, n), method="gl", order=order).outputs
        hs.append(tf / (n - 1))
        errs.append(abs(y[-1] - exact))
    assert observed_order(hs, errs) >= order - 0.25
    assert errs[-1] < 1e-3 / 10 ** (order - 1)


@pytest.mark.parametrize("order", [1, 2, 3])
def test_impulse_response_gl_order_closed_form(order: int) -> None:
    alpha = 0.5
    G = foc.fotf("1/(s^0.5 + 1)")
    tf = 2.0
    exact = tf ** (alpha - 1) * ml_mp(-(tf**alpha), alpha, alpha)
    hs, errs = [], []
    for n in (101, 201, 401, 801):
        y = foc.impulse_response(G, _grid(tf, n), method="gl", order=order).outputs
        hs.append(tf / (n - 1))
        errs.append(abs(y[-1] - exact))
        assert y[0] == math.inf  # t^(alpha-1) singularity, limit from the right
    assert observed_order(hs, errs) >= order - 0.25


@pytest.mark.parametrize("kind", ["step", "impulse"])
@pytest.mark.parametrize("order", [1, 2, 3])
def test_response_gl_converges_to_python_control_integer_orders(kind: str, order: int) -> None:
    sys = control.tf([1, 2], [1, 3, 2.5, 1])
    G = foc.FOTF.from_control(sys)
    fn = getattr(foc, f"{kind}_response")
    ref_fn = getattr(control, f"{kind}_response")
    hs, errs = [], []
    for n in (101, 201, 401, 801):
        t = _grid(4.0, n)
        y = fn(G, t, method="gl", order=order).outputs
        ref = ref_fn(sys, t).outputs
        hs.append(t[1])
        errs.append(np.max(np.abs(y - ref)[n // 8 :]))
    assert observed_order(hs, errs) >= order - 0.25


@pytest.mark.parametrize("order", [1, 2])
def test_forced_response_gl_converges_to_python_control_impulse_like_input(order: int) -> None:
    sys = control.tf([1, 2], [1, 3, 2.5, 1])
    G = foc.FOTF.from_control(sys)

    def u_of(t: np.ndarray) -> np.ndarray:  # narrow smooth pulse at t = 0 plus a step
        return np.exp(-((t / 0.1) ** 2)) / 0.1 + 1.0

    hs, errs = [], []
    for n in (201, 401, 801):
        t = _grid(3.0, n)
        y = foc.forced_response(G, t, u_of(t), order=order).outputs
        fine = _grid(3.0, 16 * (n - 1) + 1)
        ref = control.forced_response(sys, fine, u_of(fine)).outputs[::16]
        hs.append(t[1])
        errs.append(np.max(np.abs(y - ref)))
    assert observed_order(hs, errs) >= order - 0.25


@needs_ml
def test_forced_response_exact_matches_python_control_foh() -> None:
    # "exact" is the exact response to the piecewise-linear input, which is
    # what python-control computes for integer orders
    sys = control.tf([1, 2], [1, 3, 2.5, 1])
    G = foc.FOTF.from_control(sys)
    rng = np.random.default_rng(0)
    t = _grid(5.0, 251)
    u = rng.normal(size=t.size)
    y = foc.forced_response(G, t, u, method="exact").outputs
    ref = control.forced_response(sys, t, u).outputs
    np.testing.assert_allclose(y, ref, atol=1e-10)


@needs_ml
# ------------------------------------------------- direct and improper parts
def test_step_response_biproper_gl_matches_exact() -> None:
    G = foc.fotf("(s^0.5 + 2)/(s^0.5 + 1)")
    t = _grid(2.0, 401)
    yg = foc.step_response(G, t, method="gl", order=2).outputs
    ye = foc.step_response(G, t, method="exact").outputs
    assert yg[0] == pytest.approx(1.0) and ye[0] == pytest.approx(1.0)  # direct term
    assert np.max(np.abs(yg - ye)) < 1e-4


@needs_ml
def test_step_response_improper_warns_delta_and_is_singular() -> None:
    G = foc.fotf("(s^1.5 + 2)/(s^0.5 + 1)")  # = s - s^0.5 + 1 + 1/(s^0.5 + 1)
    t = _grid(2.0, 401)
    with pytest.warns(foc.FocontrolWarning, match="Dirac delta"):
        yg = foc.step_response(G, t, method="gl", order=2).outputs
    with pytest.warns(foc.FocontrolWarning, match="Dirac delta"):
        ye = foc.step_response(G, t, method="exact").outputs
    assert yg[0] == -math.inf and ye[0] == -math.inf
    # closed form for t > 0: -t^-0.5/Gamma(0.5) + 1 + (1 - E_0.5(-t^0.5))
    tt = t[-1]
    ref = -(tt**-0.5) / math.gamma(0.5) + 1.0 + 1.0 - ml_mp(-(tt**0.5), 0.5)
    assert yg[-1] == pytest.approx(ref, abs=1e-5)
    assert ye[-1] == pytest.approx(ref, abs=1e-12)


def test_impulse_response_direct_term_warns() -> None:
    G = foc.fotf("(s + 2)/(s + 1)")
    with pytest.warns(foc.FocontrolWarning, match="Dirac delta"):
        y = foc.impulse_response(G, _grid(1.0, 101), method="gl", order=2).outputs
    assert y[-1] == pytest.approx(math.exp(-1.0), abs=1e-4)


def test_forced_response_improper_uses_derivative_of_input() -> None:
    G = foc.fotf("(s + 1)/(s^0.5 + 1)")  # improper, relative order -0.5
    t = _grid(2.0, 801)
    u = t**2
    y = foc.forced_response(G, t, u, order=2).outputs
    # reference: Talbot inversion of G(s) * 2/s^3
    ref = talbot(lambda s: (s + 1) / (s**0.5 + 1) * 2 / s**3, t[[200, 400, 800]])
    np.testing.assert_allclose(y[[200, 400, 800]], ref, atol=2e-4)


@needs_ml
# ------------------------------------------------------------------ delays
def test_step_response_delay_multiple_of_step_is_exact_shift() -> None:
    G0 = foc.fotf("1/(s^0.5 + 1)")
    G = G0 * foc.fotf("exp(-0.5s)")
    t = np.arange(301) * 0.01
    y0 = foc.step_response(G0, t, method="gl", order=2).outputs
    y = foc.step_response(G, t, method="gl", order=2).outputs
    np.testing.assert_array_equal(y[:50], 0.0)
    np.testing.assert_allclose(y[50:], y0[:-50], rtol=1e-13, atol=1e-15)
    ye = foc.step_response(G, t, method="exact").outputs
    assert np.max(np.abs(ye - y)) < 5e-4


def test_step_response_delay_not_multiple_warns_and_interpolates() -> None:
    G = foc.fotf("exp(-0.505s)/(s + 1)")
    t = np.arange(301) * 0.01
    with pytest.warns(DelayInterpolationWarning, match="not a multiple"):
        y = foc.step_response(G, t, method="gl", order=2).outputs
    ref = np.where(t > 0.505, 1.0 - np.exp(-(t - 0.505)), 0.0)
    assert np.max(np.abs(y - ref)) < 1e-2  # the kink at the delay is smeared over one step
    assert np.max(np.abs(y - ref)[60:]) < 1e-4


def test_forced_response_delay_not_multiple_warns() -> None:
    G = foc.fotf("exp(-0.123s)/(s + 1)")
    t = np.arange(201) * 0.01
    with pytest.warns(DelayInterpolationWarning):
        foc.forced_response(G, t, np.sin(t), method="gl")


def test_step_response_loop_delay_method_of_steps() -> None:
    # y' + y + y(t - 1) = u(t - 1): y = 1 - e^-(t-1) on [1, 2],
    # e^-(t-2) (t - 2 + 1 - e^-1) on [2, 3]
    T = foc.feedback(foc.fotf("exp(-1s)/(s + 1)"))
    hs, errs = [], []
    for n in (301, 601, 1201):
        t = _grid(3.0, n)
        y = foc.step_response(T, t).outputs
        tt = t[t >= 2.0]
        ref = np.exp(-(tt - 2)) * (tt - 2 + 1 - math.exp(-1))
        hs.append(t[1])
        errs.append(np.max(np.abs(y[t >= 2.0] - ref)))
        assert np.max(np.abs(y[t < 1.0 - 1e-9])) < 1e-14
    assert observed_order(hs, errs) >= 0.75


# -------------------------------------------------------------------- FOSS
def test_step_response_foss_matches_fotf_and_mimo_shape() -> None:
    G = foc.fotf("(s^0.5 + 3)/(s + 2s^0.5 + 2)")
    sys = G.to_foss()
    t = _grid(3.0, 301)
    np.testing.assert_allclose(
        foc.step_response(sys, t, method="gl", order=2).outputs,
        foc.step_response(G, t, method="gl", order=2).outputs,
        atol=1e-10,
    )
    A = np.array([[-1.0, 0.5], [0.0, -2.0]])
    C = np.array([[1.0, 0.0], [1.0, 1.0], [0.0, 2.0]])
    mimo = foc.FOSS(A, np.eye(2), C, np.zeros((3, 2)), 0.6)
    r = foc.step_response(mimo, t, method="gl", order=1)
    assert r.outputs.shape == (3, 2, t.size)
    u = np.vstack([np.ones(t.size), np.zeros(t.size)])
    r2 = foc.forced_response(mimo, t, u, method="gl", order=1)
    np.testing.assert_allclose(r2.outputs, r.outputs[:, 0, :], atol=1e-12)


@needs_ml
def test_initial_response_book_ch3_example2_exact_vs_gl() -> None:
    # spec ch01-03 §0: analytic vs GL agree to 2e-4 at t = 10 with h = 5e-4
    A = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-0.5, 0, 0, -0.5]], dtype=float)
    sys = foc.FOSS(A, [0, 0, 0, 1.0], np.eye(4), np.zeros((4, 1)), 0.5, x0=[0.1, 0, -0.01, 0])
    t = np.arange(20001) * 5e-4
    ye = foc.initial_response(sys, t).outputs
    yg = foc.initial_response(sys, t, method="gl").outputs
    assert np.max(np.abs(ye[:, -1] - yg[:, -1])) < 2e-4
    assert ye[0, 0] == pytest.approx(0.1) and ye[2, 0] == pytest.approx(-0.01)


@needs_ml
@pytest.mark.parametrize("order", [1, 2, 3])
def test_initial_response_gl_order_against_matrix_ml(order: int) -> None:
    A = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-0.5, 0, 0, -0.5]], dtype=float)
    sys = foc.FOSS(A, [0, 0, 0, 1.0], [1.0, 0, 0, 0], 0.0, 0.5, x0=[0.1, 0, -0.01, 0])
    hs, errs = [], []
    for h in (0.02, 0.01, 0.005):
        t = np.arange(round(4 / h) + 1) * h
        ye = foc.initial_response(sys, t, method="exact").outputs
        yg = foc.initial_response(sys, t, method="gl", order=order).outputs
        hs.append(h)
        errs.append(abs(ye[-1] - yg[-1]))
    assert observed_order(hs, errs) >= order - 0.25


@needs_ml
def test_initial_response_scalar_closed_form_and_defective_A() -> None:
    sys = foc.FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5)
    _t, y = foc.initial_response(sys, [0.0, 1.0], [1.0])
    assert y[1] == pytest.approx(ml_mp(-1.0, 0.5), abs=1e-13)
    # Jordan block: E(J s) = [[E, s E'], [0, E]] with s = t^alpha
    J = np.array([[-1.0, 1.0], [0.0, -1.0]])
    sj = foc.FOSS(J, [0.0, 1.0], np.eye(2), np.zeros((2, 1)), 0.7, x0=[0.0, 1.0])
    tt = np.arange(401) * 0.01
    ye = foc.initial_response(sj, tt).outputs
    yg = foc.initial_response(sj, tt, method="gl", order=2).outputs
    assert np.max(np.abs(ye - yg)) < 1e-4


@needs_ml
def test_forced_response_foss_with_initial_state_is_sum() -> None:
    A = np.array([[-1.0, 0.3], [0.0, -0.5]])
    sys = foc.FOSS(A, [0.0, 1.0], [1.0, 1.0], 0.0, 0.8)
    t = _grid(3.0, 301)
    u = np.sin(t)
    x0 = np.array([0.2, -0.1])
    both = foc.forced_response(sys, t, u, x0, order=2).outputs
    forced = foc.forced_response(sys, t, u, order=2).outputs
    free = foc.initial_response(sys, t, x0, method="gl", order=2).outputs
    np.testing.assert_allclose(both, forced + free, atol=1e-12)
    ex = foc.forced_response(sys, t, u, x0, method="exact").outputs
    assert np.max(np.abs(ex - both)) < 1e-3


# ---------------------------------------------------------------- bad input
def test_step_response_rejects_timepts() -> None:
    G = foc.fotf("1/(s + 1)")
    with pytest.raises(ValueError, match="timepts must be increasing times >= 0"):
        foc.step_response(G, [0.0, -0.1, -0.2])
    with pytest.raises(ValueError, match="timepts must be increasing times >= 0"):
        foc.step_response(G, [0.0, 0.2, 0.1], method="exact")
    with pytest.raises(ValueError, match="timepts must be > 0"):
        foc.step_response(G, -1.0)
    # points that are not a uniform grid from 0 need the exact method
    with pytest.raises(ValueError, match="method='gl' on a uniform grid from 0"):
        foc.step_response(G, [0.0, 0.1, 0.3], method="gl")
    with pytest.raises(ValueError, match="not on a uniform grid from 0"):
        foc.step_response(foc.fotf("1/(s^1.41421356 + s^0.5 + 1)"), [0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="uniform grid from 0"):
        foc.initial_response(G.to_foss(), [0.1, 0.3], [1.0], method="gl")


def test_step_response_rejects_order_and_method() -> None:
    G = foc.fotf("1/(s + 1)")
    with pytest.raises(ValueError, match="order must be >= 1"):
        foc.step_response(G, 1.0, order=0)
    with pytest.raises(ValueError, match="order must be <= 6"):
        foc.step_response(G, 1.0, order=7)
    with pytest.raises(TypeError, match="order"):
        foc.step_response(G, 1.0, order=1.5)
    with pytest.raises(ValueError, match="method must be one of"):
        foc.step_response(G, 1.0, method="rk4")
    with pytest.raises(ValueError, match="method='exact' needs a commensurate"):
        foc.step_response(foc.fotf("1/(s^1.41421356 + s^0.5 + 1)"), 1.0, method="exact")


def test_step_response_rejects_sys() -> None:
    with pytest.raises(TypeError, match="sys must be an FOTF"):
        foc.step_response([1.0], 1.0)
    with pytest.raises(ValueError, match="sys must be causal"):
        foc.step_response(foc.fotf("1/(s + 1)") / foc.fotf("exp(-1s)"), 1.0)


def test_default_forced_response_is_accurate() -> None:
    """The book's lightly damped plant driven by sin t on h = 0.02: the default was the
    order-1 GL quadrature, 0.17 off (of a response of size ~1.2); the default now is the
    exact response to the piecewise-linear input, checked against a 16x finer one."""
    G = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    t = np.linspace(0.0, 20.0, 1001)
    r = foc.forced_response(G, t, np.sin(t))
    assert r.method == "exact"
    fine = np.linspace(0.0, 20.0, 16001)
    ref = foc.forced_response(G, fine, np.sin(fine), method="exact").outputs[::16]
    assert np.max(np.abs(r.outputs - ref)) <= 2e-4 * np.max(np.abs(ref))
    # an explicit gl gets the A-stable order 2 by default
    r2 = foc.forced_response(G, t, np.sin(t), method="gl")
    assert r2.order == 2 and np.max(np.abs(r2.outputs - ref)) <= 5e-3 * np.max(np.abs(ref))


def test_forced_response_rejects_inputs() -> None:
    G = foc.fotf("1/(s + 1)")
    t = _grid(1.0, 11)
    with pytest.raises(ValueError, match="inputs must have the same length as timepts"):
        foc.forced_response(G, t, np.ones(10))
    with pytest.raises(ValueError, match="inputs must have shape"):
        foc.forced_response(G, t, np.ones((2, 11)))
    with pytest.raises(ValueError, match="inputs must contain only finite"):
        foc.forced_response(G, t, np.full(11, np.nan))


def test_forced_response_rejects_initial_state() -> None:
    G = foc.fotf("1/(s + 1)")
    t = _grid(1.0, 11)
    with pytest.raises(ValueError, match="initial_state must be 0 for a transfer function"):
        foc.forced_response(G, t, np.ones(11), [1.0])
    sys = G.to_foss()
    with pytest.raises(ValueError, match=r"initial_state must have shape \(1,\)"):
        foc.forced_response(sys, t, np.ones(11), [1.0, 2.0])


def test_initial_response_rejects_arguments() -> None:
    sys = foc.FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5)
    with pytest.raises(TypeError, match="foss must be a FOSS"):
        foc.initial_response(foc.fotf("1/(s+1)"), 1.0, [1.0])
    with pytest.raises(ValueError, match=r"initial_state must have shape \(1,\)"):
        foc.initial_response(sys, 1.0, [1.0, 0.0])
    with pytest.raises(ValueError, match="method must be one of"):
        foc.initial_response(sys, 1.0, [1.0], method="euler")


def test_step_response_accepts_python_control_and_numbers() -> None:
    t = _grid(2.0, 201)
    sys = control.tf([1], [1, 1])
    y = foc.step_response(sys, t, method="gl", order=2).outputs
    np.testing.assert_allclose(y, control.step_response(sys, t).outputs, atol=1e-4)
    np.testing.assert_allclose(foc.step_response(2.0, t).outputs, 2.0)


@needs_ml
def test_forced_response_none_uses_model_x0() -> None:
    sys = foc.FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5, x0=[1.0])
    t = _grid(1.0, 101)
    y = foc.forced_response(sys, t, np.zeros(t.size), None, method="exact").outputs
    assert y[-1] == pytest.approx(ml_mp(-1.0, 0.5), abs=1e-12)
    y0 = foc.forced_response(sys, t, np.zeros(t.size)).outputs  # default 0: zero state
    np.testing.assert_allclose(y0, 0.0)


def test_impulse_response_close_orders_fall_back_with_warning() -> None:
    G = foc.fotf("1/(s^0.5 + s^0.4999 + 1)")
    with pytest.warns(foc.AccuracyWarning, match="first-order"):
        y = foc.impulse_response(G, _grid(1.0, 101), method="gl").outputs
    assert np.all(np.isfinite(y[1:]))


# ------------------------------------------ defaults: accurate without options
_G3 = "1/(0.8s^2.2 + 0.5s^0.9 + 1)"


def _loop(kp: float) -> foc.FOTF:
    """The FOPID loop of issue 10 (kp = 0.5: poles -0.006 +- 1.46j; kp = 2.5: unstable)."""
    return foc.feedback(foc.fopid(kp, 0.3, 0.1, 0.8, 0.6) * foc.fotf(_G3))


_FAMILY = [
    pytest.param(lambda: foc.fotf(_G3), None, id="stable-3term"),
    pytest.param(
        lambda: foc.fotf("(s^1.2 + 3s^0.4 + 5)/(s^1.6 + 10s^1.2 + 35s^0.8 + 50s^0.4 + 24)"),
        4.0,
        id="book-ex6",
    ),
    pytest.param(lambda: _loop(0.5), 30.0, id="near-marginal"),
    pytest.param(lambda: _loop(2.5), 20.0, id="unstable"),
    pytest.param(lambda: _loop(0.5) * foc.fotf("exp(-0.37s)"), 20.0, id="near-marginal-delay"),
    pytest.param(lambda: foc.fotf("1/(s^2 + 0.02s + 1)"), 60.0, id="integer-lightly-damped"),
]


@needs_ml
@pytest.mark.parametrize("kind", ["step", "impulse"])
@pytest.mark.parametrize(("model", "tfinal"), _FAMILY)
def test_default_response_agrees_with_exact(model, tfinal, kind) -> None:
    # issue 10 item 1: with default arguments the response is within 1e-3 of
    # its scale of the Mittag-Leffler solution (order 1 on the default grid
    # was 0.17 off on the near-marginal loop and 1.8 on the unstable one)
    G = model()
    fn = foc.step_response if kind == "step" else foc.impulse_response
    r = fn(G, tfinal)
    idx = np.arange(1, r.time.size, max(1, r.time.size // 150))
    ref = fn(G, r.time[idx], method="exact").outputs  # exact at any times (item 9)
    err = np.max(np.abs(np.asarray(r.outputs)[idx] - ref)) / np.max(np.abs(ref))
    assert err <= 1e-3
    assert r.method == "exact" or r.order == 3


@needs_ml
def test_default_response_over_thousands_of_periods_falls_back_to_exact() -> None:
    """Poles -0.00085 +- 1.64j: the default horizon (8276 s, 2163 periods) is beyond
    what the refined order-3 step reaches at 131072 samples; it grew spuriously to an
    'estimated error' of 5e41 (SettlingMin -71196). Now the exact solution is used,
    and the only warning left is the grid's (too coarse to plot the oscillation)."""
    G = foc.fotf("1/(0.8s^2.2+0.5s^0.9+1)")
    T = foc.feedback(foc.fopid(1, 0.5, 0.2, 0.9, 0.8) * G)
    with pytest.warns(foc.AccuracyWarning, match="samples per period") as rec:
        r = foc.step_response(T)
    assert not [w for w in rec if "estimated error" in str(w.message)]
    assert r.method == "exact"
    idx = np.arange(1, r.time.size, 997)
    ref = foc.step_response(T, r.time[idx], method="exact").outputs
    assert np.max(np.abs(r.outputs[idx] - ref)) <= 1e-12
    assert r.outputs.min() >= 0.0 and r.outputs.max() < 1.5


def test_default_step_response_of_loop_delay_model_converges() -> None:
    # a loop delay has no exact method: the default agrees with a 16x finer
    # order-3 reference (the delay-free part carries the starting weights)
    L = foc.feedback(foc.fopi(1.0, 0.5, 0.8) * foc.fotf("exp(-0.3s)/(2s^1.3 + 1)"))
    r = foc.step_response(L, 15.0)
    h = r.time[1] / 16
    t = np.arange((r.time.size - 1) * 16 + 1) * h
    ref = foc.step_response(L, t, method="gl", order=3).outputs[::16]
    assert np.max(np.abs(r.outputs - ref)) <= 1e-3 * np.max(np.abs(ref))


def test_loop_delay_gl_is_exact_before_the_loop_delay() -> None:
    # before t = 0.3 + 0.3 the loop has not closed: the response is that of
    # the open forward path C G exp(-0.3 s), whose exact form is known
    C, G = foc.fopi(1.0, 0.5, 0.8), foc.fotf("exp(-0.3s)/(2s^1.3 + 1)")
    L = foc.feedback(C * G)
    t = np.arange(601) * 0.001
    y = foc.step_response(L, t, method="gl", order=3).outputs
    ref = foc.step_response(C * G, t, method="exact").outputs
    assert np.max(np.abs(y - ref)) <= 1e-6


@needs_ml
def test_exact_response_at_non_uniform_times() -> None:
    # issue 10 item 9: Mittag-Leffler evaluation needs no grid
    G = foc.fotf("(s^0.5 + 1)/(s^1.5 + 0.5s^0.5 + 1)*exp(-0.2s)")
    tu = np.linspace(0.0, 5.0, 51)
    pts = np.array([0.1, 0.2, 0.7, 1.3, 4.9, 5.0])
    for fn in (foc.step_response, foc.impulse_response):
        full = fn(G, tu, method="exact").outputs
        at_pts = full[np.rint(pts * 10).astype(int)]
        y = fn(G, pts, method="exact").outputs
        np.testing.assert_allclose(y, at_pts, rtol=1e-13, atol=1e-15)
        # method "auto" takes them too (exact is the only method for them)
        assert fn(G, pts).method == "exact"
    sys = foc.FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5)
    y = foc.initial_response(sys, [0.5, 1.0], [1.0], method="exact").outputs
    assert y[1] == pytest.approx(ml_mp(-1.0, 0.5), abs=1e-12)


def test_response_labels_and_plot() -> None:
    # issue 10 item 13: python-control's plot needs the labels
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    G = foc.fotf("1/(s^0.5 + 1)")
    r = foc.step_response(G, 2.0)
    assert r.output_labels == ["y[0]"] and r.input_labels == ["u[0]"]
    assert r.sysname == repr(G) and repr(G) in r.title
    r.plot()
    foc.impulse_response(G, 2.0).plot()
    t = _grid(2.0, 101)
    fr = foc.forced_response(G, t, np.sin(t))
    assert fr.input_labels == ["u[0]"]
    fr.plot()
    A = np.array([[-1.0, 0.5], [0.0, -2.0]])
    mimo = foc.FOSS(A, np.eye(2), np.eye(2), np.zeros((2, 2)), 0.6)
    rm = foc.step_response(mimo, 2.0)
    assert rm.output_labels == ["y[0]", "y[1]"] and rm.trace_labels == ["From u[0]", "From u[1]"]
    rm.plot()
    foc.initial_response(mimo, 2.0, [1.0, 1.0]).plot()
    plt.close("all")


def test_coarse_grid_order3_instability_is_not_the_default() -> None:
    # the third-order formula grows spuriously for a mode with damping ratio
    # 0.01 at w h = 1; an explicit "gl" defaults to the A-stable order 2 and
    # "auto" refines out of the unstable range
    g = foc.fotf("1/(s^2 + 0.02s + 1)")
    t = np.arange(0.0, 400.0, 1.0)
    assert np.max(np.abs(foc.step_response(g, t, method="gl", order=3).outputs)) > 1e3
    assert np.max(np.abs(foc.step_response(g, t, method="gl").outputs)) < 2.5
    # a lambda-degree of 22 on 2000 points is too costly for the exact default
    g22 = g * foc.fotf("(s^0.1 + 1)/(s^0.1 + 1.000001)")
    t = np.arange(0.0, 2000.0, 1.0)
    r = foc.step_response(g22, t)
    assert r.method == "gl" and r.order == 3
    ref = foc.step_response(g, t[::20], method="exact").outputs
    assert np.max(np.abs(r.outputs[::20] - ref)) <= 2e-3 * np.max(np.abs(ref))
