"""Time-stepping loops shared by the FODE methods (private).

Every method of :func:`focontrol.solve_fode` is a march over the grid in which
step n needs history sums S_n^(r) = sum_{j<n} k^(r)_{n-j} s_j of a stored
signal s (f values, or y values for L1) and a value

    v^(r)_n = O^(r)_n + c^(r) * S_n^(r)

(``offsets`` O, ``scales`` c; e.g. the Taylor term plus h^alpha times the
memory). PECE predicts with kernel 0 and corrects with kernel 1; the implicit
methods solve y_n = v_n + gamma f(t_n, y_n) by simplified Newton from f
extrapolated linearly over the last two steps, which on a fine grid meets the
tolerance at the first update: two calls of f per step.

The far field of the sums comes in blocks from :class:`._history._Memory`;
per step only the user's f, a dot product over the current leaf (fewer than
``_BLOCK`` terms) and the Newton update remain; the offsets, scales and far
field are combined once per leaf in numpy, and the near-field kernels carry
the scale. Small systems (n <= 8, no ensemble) run that per-step path on
Python floats, which avoids numpy's call overhead on tiny arrays (about 1 us
per operation), with fun and the first Newton update inlined; ensembles
(``vectorized``) and larger systems run it on arrays of shape (n, k).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from itertools import repeat
from operator import add, mul, sub
from typing import Any

import numpy as np

from .._typing import FloatArray
from ._base import _SQRT_EPS, _failed, _Outcome, _Problem, _StepFailure
from ._growth import _GrowthMonitor
from ._history import _BLOCK, _Memory

__all__: list[str] = []

#: Unit roundoff scale of the secant test in :meth:`_ScalarNewton.solve`.
_EPS = float(np.finfo(np.float64).eps)

#: Offsets O^(r) of every kernel, shape (N + 1, n_cols), from f(t0, y0) per column.
Offsets = Callable[[FloatArray], list[FloatArray]]

_DONE = "The solver reached the end of the interval."


def _finite(values: list[float]) -> bool:
    total = sum(values)
    return total - total == 0.0 or all(math.isfinite(v) for v in values)


def _stop(prob: _Problem, y: FloatArray, n: int, message: str) -> _Outcome:
    """Outcome for a run stopped after step n (steps 0..n kept)."""
    return _Outcome(
        y[: n + 1].T.copy(), False, f"stopped at step {n} (t = {prob.t[n]:.6g}): {message}"
    )


def _monitor(prob: _Problem) -> _GrowthMonitor:
    scale = float(np.max(np.abs(prob.taylor()))) if prob.size else 0.0
    return _GrowthMonitor(
        max(scale, float(np.max(np.abs(prob.y0)))), float(np.max(prob.h_alpha)),
        float(np.max(prob.alpha)),
    )


# --- predictor-corrector -------------------------------------------------------


def march_pece(
    prob: _Problem, memory: _Memory, offsets: Offsets, scales: list[FloatArray],
    gamma: FloatArray, mu: int,
) -> _Outcome:
    """PECE: predictor v^(0)_n, then mu sweeps y = v^(1)_n + gamma f(t_n, y)."""
    if prob.use_lists and prob.n == 1:
        return _pece_scalar(prob, memory, offsets, scales, gamma, mu)
    if prob.use_lists:
        return _pece_lists(prob, memory, offsets, scales, gamma, mu)
    return _pece_arrays(prob, memory, offsets, scales, gamma, mu)


def _pece_scalar(
    prob: _Problem, memory: _Memory, offsets: Offsets, scales: list[FloatArray],
    gamma: FloatArray, mu: int,
) -> _Outcome:
    size = prob.size
    f = prob.scalar_rhs()
    y = np.empty((size, 1))
    y0 = float(prob.y0_cols()[0])
    y[0, 0] = y0
    t_all = prob.t
    try:
        f0 = f(float(t_all[0]), y0)
    except _StepFailure as exc:
        return _failed(prob, y, 0, exc)
    # v^(r)_n = (O^(r)_n + c^(r) F^(r)_n) + sum_j (c^(r) k^(r)_{n-j}) f_j, the first
    # part per leaf in numpy (F = far field), the near sum with the kernels scaled
    pre_all = np.stack(offsets(np.array([f0])), axis=1)[:, :, 0]  # (N + 1, 2)
    scl = np.array([scales[0][0], scales[1][0]])
    kp, kc = _scaled_near(memory, [scales[0][:1], scales[1][:1]])[0]
    g = float(gamma[0])
    far, signal = memory.far, memory.signal
    monitor = _monitor(prob)
    # fun inlined (as in Problem.scalar_rhs): this loop is the hot path of n = 1
    fun, empty, value = prob._fun, np.empty, prob.scalar_value
    fsum, fmap, fmul = sum, map, mul
    yp = fp = yn = fn = 0.0
    for a in range(0, size, _BLOCK):
        b = min(a + _BLOCK, size)
        tl = t_all[a:b].tolist()
        pl, cl = (pre_all[a:b] + scl * far[a:b, :, 0]).T.tolist()
        cur: list[float] = []
        ys: list[float] = []
        d0 = 0
        if a == 0:
            cur.append(f0)
            ys.append(y0)
            d0 = 1
        push_y, push_f = ys.append, cur.append
        try:
            for tn, p0, c0, kpd, kcd in zip(
                tl[d0:], pl[d0:], cl[d0:], kp[d0:], kc[d0:], strict=False
            ):
                yp = p0 + fsum(fmap(fmul, kpd, cur))
                base = c0 + fsum(fmap(fmul, kcd, cur))
                arg = empty(1)  # a fresh array for fun (faster than array([yp]))
                arg[0] = yp
                out = fun(tn, arg)
                try:
                    fp = out.item()
                except (AttributeError, ValueError):  # not an array of one element
                    fp = value(out)
                if type(fp) is not float or fp - fp != 0.0:
                    fp = value(out, fp)
                yn = base + g * fp
                if mu > 1:
                    for _ in range(mu - 1):
                        yn = base + g * f(tn, yn)
                if yn - yn != 0.0:
                    raise _StepFailure("the solution is not finite")
                arg = empty(1)
                arg[0] = yn
                out = fun(tn, arg)
                try:
                    fn = out.item()
                except (AttributeError, ValueError):
                    fn = value(out)
                if type(fn) is not float or fn - fn != 0.0:
                    fn = value(out, fn)
                push_y(yn)
                push_f(fn)
        except _StepFailure as exc:
            prob.nfev += (len(ys) - d0) * 2 + 1  # the failing step made at least one call
            y[a : a + len(ys), 0] = ys
            return _failed(prob, y, a + len(ys), exc)
        prob.nfev += (b - a - d0) * 2
        y[a:b, 0] = ys
        signal[a:b, 0] = cur
        memory.close_leaf(b)
        if monitor.leaf(max(map(abs, ys))):
            msg = monitor.verdict(
                np.array([yp]), np.array([yn]), np.array([fp]), np.array([fn])
            )
            if msg is not None:
                return _stop(prob, y, b - 1, msg)
    return _Outcome(y.T.copy(), True, _DONE)


def _scaled_near(memory: _Memory, scales: list[FloatArray]) -> list[list[list[list[float]]]]:
    """Near-field kernels times the scales: ``out[c][r][d] = [c_r k_d, ..., c_r k_1]``."""
    near = memory.near_lists()
    return [
        [[[float(scales[r][c]) * v for v in ks] for ks in near[c][r]] for r in range(memory.n_ker)]
        for c in range(memory.n_cols)
    ]


def _stacked_near(memory: _Memory, scales: list[FloatArray]) -> list[list[list[float]]]:
    """Scaled near-field kernels by step: ``out[d][r * n_cols + c] = [c k_d, ..., c k_1]``."""
    near = _scaled_near(memory, scales)
    return [
        [near[c][r][d] for r in range(memory.n_ker) for c in range(memory.n_cols)]
        for d in range(_BLOCK + 1)
    ]


def _by_step(memory: _Memory) -> list[list[list[list[float]]]]:
    """Near-field kernels ordered for the float path: ``out[r][d][c] = [k_d..k_1]``."""
    near = memory.near_lists()
    return [
        [[near[c][r][d] for c in range(memory.n_cols)] for d in range(_BLOCK + 1)]
        for r in range(memory.n_ker)
    ]


def _pece_lists(
    prob: _Problem, memory: _Memory, offsets: Offsets, scales: list[FloatArray],
    gamma: FloatArray, mu: int,
) -> _Outcome:
    # the per-component work goes through map() (C loops, no Python frames); the
    # predictor and corrector values of all components come from one map chain
    n, size = prob.n, prob.size
    f = prob.list_rhs()
    fun, value = prob._fun, prob.list_value
    array, ndarray, f64 = np.array, np.ndarray, np.dtype(np.float64)
    shape = (n,)
    fsum, fmap, fadd, fmul, lappend = sum, map, add, mul, list.append
    y = np.empty((size, n))
    y0 = prob.y0_cols().tolist()
    y[0] = y0
    t_all = prob.t
    try:
        f0 = f(float(t_all[0]), y0)
    except _StepFailure as exc:
        return _failed(prob, y, 0, exc)
    pre_all = np.stack(offsets(np.array(f0)), axis=1)  # (N + 1, 2, n): O^(r)_n
    scl = np.stack(scales)  # (2, n)
    kern = _stacked_near(memory, scales)  # kern[d][r * n + c]
    muls = [mul] * (2 * n)
    g = gamma.tolist()
    far, signal = memory.far, memory.signal
    y_flat = y.reshape(-1)  # a view
    monitor = _monitor(prob)
    yp: list[float] = y0
    fp: list[float] = f0
    yn, fn = y0, f0
    for a in range(0, size, _BLOCK):
        b = min(a + _BLOCK, size)
        tl = t_all[a:b].tolist()
        # O^(r)_n + c^(r) F^(r)_n as rows [r * n + c]
        pre = (pre_all[a:b] + scl * far[a:b]).reshape(b - a, 2 * n).tolist()
        cur: list[list[float]] = [[] for _ in range(n)]
        both = cur + cur  # the signal of component c for either kernel
        rows: list[float] = []  # y_n of the leaf, flat
        d0 = 0
        if a == 0:
            any(fmap(lappend, cur, f0))
            rows.extend(y0)
            d0 = 1
        try:
            for tn, p0, kd in zip(tl[d0:], pre[d0:], kern[d0:], strict=False):
                vals = list(fmap(fadd, p0, fmap(fsum, fmap(fmap, muls, kd, both))))
                yp, base = vals[:n], vals[n:]
                out = fun(tn, array(yp))
                if type(out) is ndarray and out.shape == shape and out.dtype is f64:
                    fp = out.tolist()
                    total = fsum(fp)
                    if total - total != 0.0:
                        fp = value(out)
                else:
                    fp = value(out)
                yn = list(fmap(fadd, base, fmap(fmul, g, fp)))
                for _ in range(mu - 1):
                    yn = list(fmap(fadd, base, fmap(fmul, g, f(tn, yn))))
                total = fsum(yn)
                if total - total != 0.0 and not _finite(yn):
                    raise _StepFailure("the solution is not finite")
                out = fun(tn, array(yn))
                if type(out) is ndarray and out.shape == shape and out.dtype is f64:
                    fn = out.tolist()
                    total = fsum(fn)
                    if total - total != 0.0:
                        fn = value(out)
                else:
                    fn = value(out)
                rows.extend(yn)
                any(fmap(lappend, cur, fn))  # cur[c].append(fn[c]) for every c
        except _StepFailure as exc:
            done = len(rows) // n
            prob.nfev += (done - d0) * 2 + 1  # the failing step made at least one call
            y_flat[a * n : (a + done) * n] = rows
            return _failed(prob, y, a + done, exc)
        prob.nfev += (b - a - d0) * 2
        y_flat[a * n : b * n] = rows
        signal[a:b] = np.array(cur).T
        memory.close_leaf(b)
        if monitor.leaf(max(fmap(abs, rows))):
            msg = monitor.verdict(np.array(yp), np.array(yn), np.array(fp), np.array(fn))
            if msg is not None:
                return _stop(prob, y, b - 1, msg)
    return _Outcome(y.T.copy(), True, _DONE)


def _pece_arrays(
    prob: _Problem, memory: _Memory, offsets: Offsets, scales: list[FloatArray],
    gamma: FloatArray, mu: int,
) -> _Outcome:
    n, k, size = prob.n, prob.k, prob.size
    y = np.empty((size, prob.n_cols))
    y[0] = prob.y0_cols()
    t_all = prob.t
    try:
        f0 = prob.f_array(float(t_all[0]), y[0].reshape(n, k))
    except _StepFailure as exc:
        return _failed(prob, y, 0, exc)
    memory.push(0, f0.reshape(-1))
    off_p, off_c = offsets(f0.reshape(-1))
    sp, sc = scales
    g = gamma.reshape(n, k)
    monitor = _monitor(prob)
    for m in range(1, size):
        tn = float(t_all[m])
        sums = memory.sums(m)
        yp = (off_p[m] + sp * sums[0]).reshape(n, k)
        base = (off_c[m] + sc * sums[1]).reshape(n, k)
        try:
            yn = yp
            fp = yp
            for sweep in range(mu):
                fy = prob.f_array(tn, yn)
                if sweep == 0:
                    fp = fy
                yn = base + g * fy
            if not np.all(np.isfinite(yn)):
                raise _StepFailure("the solution is not finite")
            fn = prob.f_array(tn, yn)
        except _StepFailure as exc:
            return _failed(prob, y, m, exc)
        y[m] = yn.reshape(-1)
        memory.push(m, fn.reshape(-1))
        if (m + 1) % _BLOCK == 0 or m == size - 1:
            a = (m // _BLOCK) * _BLOCK
            if monitor.leaf(float(np.max(np.abs(y[a : m + 1])))):
                msg = monitor.verdict(yp, yn, fp, fn)
                if msg is not None:
                    return _stop(prob, y, m, msg)
    return _Outcome(y.T.copy(), True, _DONE)


# --- implicit steps (simplified Newton) ------------------------------------------


class _ScalarNewton:
    """Solve y = R + gamma * f(t, y) for one equation on Python floats.

    1 / (1 - gamma J) is kept between steps and refreshed only when the
    iteration stalls (J from ``jac`` when given, else a forward difference).
    The stopping rules are those of :class:`_ListNewton`.
    """

    def __init__(
        self, prob: _Problem, f: Callable[[float, float], float], gamma: float, tol: float,
        max_iter: int,
    ) -> None:
        self.prob = prob
        self.f = f
        self.gamma = gamma
        self.tol = tol
        self.max_iter = max_iter
        self.inv = math.nan

    def _factor(self, t: float, y: float, fy: float) -> None:
        if self.prob.has_jac:
            jac = float(self.prob._user_jac(t, np.array([y]))[0, 0, 0])
        else:
            dk = _SQRT_EPS * max(1.0, abs(y))
            jac = (self.f(t, y + dk) - fy) / dk
        den = 1.0 - self.gamma * jac
        if den == 0.0 or not math.isfinite(1.0 / den):
            raise _StepFailure("singular Newton matrix")
        self.inv = 1.0 / den

    def solve(self, t: float, rhs: float, y: float, fy: float) -> tuple[float, float]:
        """Return (y, f(t, y)) solving the step equation; ``fy = f(t, y_guess)``.

        f at the accepted iterate y - dy comes from the secant through the
        last two iterates, f(y) - (f(y) - f(y_prev)) / (y - y_prev) * dy,
        instead of one more call of f, when |dy| |y - y_prev| <= eps (1 +
        |y|)^2: its error |f''| |dy| |y - y_prev| / 2 plus a rounding of
        eps |f| |dy / (y - y_prev)| is then at the level of rounding (for
        |f''| of the order of |f| / (1 + |y|)^2). Otherwise (coarse steps,
        acceptance at the first update) f is called.
        """
        g, tol, f = self.gamma, self.tol, self.f
        y_prev = f_prev = math.nan  # the iterate before y (none yet)
        for attempt in range(2):
            fresh = False
            if self.inv != self.inv or attempt == 1:  # nan: no matrix yet
                self._factor(t, y, fy)
                fresh = True
            inv = self.inv
            prev = math.inf
            for _ in range(self.max_iter):
                dy = inv * (y - rhs - g * fy)
                y_new = y - dy
                size = abs(dy)
                scale = tol * (1.0 + abs(y_new))
                rate = size / prev  # 0 on the first iteration (prev = inf)
                if size <= scale or (
                    0.0 < rate < 1.0 and rate / (1.0 - rate) * size <= scale
                ):  # converged, directly or by the contraction estimate
                    last = abs(y - y_prev)  # nan if there is no earlier iterate
                    if last > 0.0 and size * last <= _EPS * (1.0 + abs(y_new)) ** 2:
                        return y_new, fy - (fy - f_prev) / (y - y_prev) * dy
                    return y_new, f(t, y_new)
                y_prev, f_prev = y, fy
                y = y_new
                fy = f(t, y)
                if not size < math.inf or (rate > 0.5 and not fresh):
                    break  # stalled with an old matrix: refresh it
                prev = size
            if fresh and attempt == 1:
                break
        raise _StepFailure(f"Newton iteration did not converge in {self.max_iter} iterations")


class _ListNewton:
    """Solve y = R + gamma * f(t, y) for a small system held as Python floats.

    The inverse of the iteration matrix I - diag(gamma) J is kept between
    steps and refreshed only when the iteration stalls (J from ``jac`` when
    given, else forward differences): a user ``jac`` costs nothing per step.
    Stops when the update is below ``tol * (1 + max|y|)``, directly or by the
    contraction estimate rate / (1 - rate) * |update|.
    """

    def __init__(
        self, prob: _Problem, f: Callable[[float, list[float]], list[float]],
        gamma: list[float], tol: float, max_iter: int,
    ) -> None:
        self.prob = prob
        self.f = f
        self.gamma = gamma
        self.tol = tol
        self.max_iter = max_iter
        self.inv: list[list[float]] | None = None

    def _factor(self, t: float, y: list[float], fy: list[float]) -> None:
        jac = self.prob.jac_list(t, y, fy)
        mat = np.eye(self.prob.n) - np.array(self.gamma)[:, None] * jac
        try:
            inv = np.linalg.inv(mat)
        except np.linalg.LinAlgError as exc:
            raise _StepFailure("singular Newton matrix") from exc
        if not np.all(np.isfinite(inv)):
            raise _StepFailure("singular Newton matrix")
        self.inv = inv.tolist()

    def solve(
        self, t: float, rhs: list[float], y: list[float], fy: list[float]
    ) -> tuple[list[float], list[float]]:
        """Return (y, f(t, y)) solving the step equation; ``fy = f(t, y_guess)``."""
        g, muls = self.gamma, [mul] * self.prob.n
        for attempt in range(2):
            fresh = False
            if self.inv is None or attempt == 1:
                self._factor(t, y, fy)
                fresh = True
            inv = self.inv
            assert inv is not None
            prev = math.inf
            for _ in range(self.max_iter):
                res = list(map(sub, map(sub, y, rhs), map(mul, g, fy)))
                dy = list(map(sum, map(map, muls, inv, repeat(res))))
                y = list(map(sub, y, dy))
                fy = self.f(t, y)
                size = max(map(abs, dy))
                scale = self.tol * (1.0 + max(map(abs, y)))
                if size <= scale:
                    return y, fy
                rate = size / prev  # 0 on the first iteration (prev = inf)
                if 0.0 < rate < 1.0 and rate / (1.0 - rate) * size <= scale:
                    return y, fy  # contraction estimate of the remaining error
                if not size < math.inf or (rate > 0.5 and not fresh):
                    break  # stalled with an old matrix: refresh it
                prev = size
            if fresh and attempt == 1:
                break
        raise _StepFailure(f"Newton iteration did not converge in {self.max_iter} iterations")


class _ArrayNewton:
    """Solve Y = R + gamma * f(t, Y) for Y of shape (n, k), member by member.

    Same strategy as :class:`_ListNewton` with one iteration matrix per
    ensemble member; a member that has converged keeps its value, and the
    iteration stops when every member has. The matrices are refreshed
    together (when any member stalls), so a member's iterates can differ from
    those of its own solve by the Newton tolerance.
    """

    def __init__(self, prob: _Problem, gamma: FloatArray, tol: float, max_iter: int) -> None:
        self.prob = prob
        self.gamma = gamma  # (n, k)
        self.tol = tol
        self.max_iter = max_iter
        self.inv: FloatArray | None = None

    def _factor(self, t: float, y: FloatArray, fy: FloatArray) -> None:
        jac = self.prob.jac_array(t, y, fy)  # (k, n, n)
        mat = np.eye(self.prob.n)[None] - self.gamma.T[:, :, None] * jac
        try:
            inv = np.linalg.inv(mat)
        except np.linalg.LinAlgError as exc:
            raise _StepFailure("singular Newton matrix") from exc
        if not np.all(np.isfinite(inv)):
            raise _StepFailure("singular Newton matrix")
        self.inv = np.asarray(inv, dtype=np.float64)

    def solve(
        self, t: float, rhs: FloatArray, y: FloatArray, fy: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """Return (Y, f(t, Y)) solving the step equation; ``fy = f(t, Y_guess)``."""
        for attempt in range(2):
            fresh = False
            if self.inv is None or attempt == 1:
                self._factor(t, y, fy)
                fresh = True
            inv = self.inv
            assert inv is not None
            prev = np.full(self.prob.k, math.inf)
            done = np.zeros(self.prob.k, dtype=bool)
            for _ in range(self.max_iter):
                res = y - rhs - self.gamma * fy
                dy: FloatArray = np.einsum("jil,lj->ij", inv, res)
                dy[:, done] = 0.0  # converged members keep their value
                y = y - dy
                fy = self.prob.f_array(t, y)
                size = np.max(np.abs(dy), axis=0)
                scale = self.tol * (1.0 + np.max(np.abs(y), axis=0))
                with np.errstate(divide="ignore", invalid="ignore"):
                    rate = size / prev
                    done |= (size <= scale) | (
                        (rate > 0.0) & (rate < 1.0) & (rate / (1.0 - rate) * size <= scale)
                    )
                if done.all():
                    return y, fy
                if not np.all(np.isfinite(size)):
                    break
                if not fresh and bool(np.any((rate > 0.5) & ~done)):
                    break
                prev = size
            if fresh and attempt == 1:
                break
        raise _StepFailure(f"Newton iteration did not converge in {self.max_iter} iterations")


def march_implicit(
    prob: _Problem, memory: _Memory, offsets: Offsets, scale: FloatArray,
    gamma: FloatArray, tol: float, max_iter: int, store_y: bool,
) -> _Outcome:
    """March y_n = v_n + gamma f(t_n, y_n), v_n = O_n + c S_n, n = 1..N.

    ``memory`` stores f_n (or y_n when ``store_y``); the Newton initial guess
    is v_n + gamma (2 f_{n-1} - f_{n-2}) (f linearly extrapolated; v_n + gamma
    f_0 at n = 1), within O(gamma h^2 f'') of y_n on a smooth solution, so that
    on fine grids the first update usually meets the tolerance: two
    evaluations of f per step, and a result closer to the exact root of the
    step equation than from the guess v_n + gamma f_{n-1}.
    """
    if prob.use_lists and prob.n == 1:
        return _implicit_scalar(prob, memory, offsets, scale, gamma, tol, max_iter, store_y)
    if prob.use_lists:
        return _implicit_lists(prob, memory, offsets, scale, gamma, tol, max_iter, store_y)
    return _implicit_arrays(prob, memory, offsets, scale, gamma, tol, max_iter, store_y)


def _implicit_scalar(
    prob: _Problem, memory: _Memory, offsets: Offsets, scale: FloatArray,
    gamma: FloatArray, tol: float, max_iter: int, store_y: bool,
) -> _Outcome:
    size = prob.size
    f = prob.scalar_rhs()
    y = np.empty((size, 1))
    y0 = float(prob.y0_cols()[0])
    y[0, 0] = y0
    t_all = prob.t
    try:
        f_prev = f(float(t_all[0]), y0)
    except _StepFailure as exc:
        return _failed(prob, y, 0, exc)
    (off,) = offsets(np.array([f_prev]))
    kern = _scaled_near(memory, [scale])[0][0]  # c k_d .. c k_1
    sv, g = float(scale[0]), float(gamma[0])
    newton = _ScalarNewton(prob, f, g, tol, max_iter)
    fsum, fmap, fmul, fabs = sum, map, mul, abs
    # fun inlined (as in Problem.scalar_rhs) on the fast path below
    fun, empty, value = prob._fun, np.empty, prob.scalar_value
    far, signal = memory.far, memory.signal
    first = y0 if store_y else f_prev
    f_old = f_prev
    for a in range(0, size, _BLOCK):
        b = min(a + _BLOCK, size)
        tl = t_all[a:b].tolist()
        pre = (off[a:b, 0] + sv * far[a:b, 0, 0]).tolist()  # O_n + c F_n
        cur: list[float] = []
        ys: list[float] = []
        d0 = 0
        if a == 0:
            cur.append(first)
            ys.append(y0)
            d0 = 1
        slow = 0  # steps that went through newton.solve (it counts its own calls)
        inv = newton.inv
        try:
            for tn, p0, kd in zip(tl[d0:], pre[d0:], kern[d0:], strict=False):
                rhs = p0 + fsum(fmap(fmul, kd, cur))
                guess = rhs + g * (f_prev + (f_prev - f_old))
                f_old = f_prev
                arg = empty(1)  # a fresh array for fun (faster than array([guess]))
                arg[0] = guess
                out = fun(tn, arg)
                try:
                    fg = out.item()
                except (AttributeError, ValueError):  # not an array of one element
                    fg = value(out)
                if type(fg) is not float or fg - fg != 0.0:
                    fg = value(out, fg)
                # the first Newton update; accepted as newton.solve would accept it
                dy = inv * (guess - rhs - g * fg)
                yn = guess - dy
                if fabs(dy) <= tol * (1.0 + fabs(yn)):
                    arg = empty(1)
                    arg[0] = yn
                    out = fun(tn, arg)
                    try:
                        f_prev = out.item()
                    except (AttributeError, ValueError):
                        f_prev = value(out)
                    if type(f_prev) is not float or f_prev - f_prev != 0.0:
                        f_prev = value(out, f_prev)
                else:  # more updates, a refresh of the matrix, or none yet (inv nan)
                    yn, f_prev = newton.solve(tn, rhs, guess, fg)
                    inv = newton.inv
                    slow += 1
                ys.append(yn)
                cur.append(yn if store_y else f_prev)
        except _StepFailure as exc:
            prob.nfev += (len(ys) - d0) * 2 - slow + 1  # the failing step made a call
            y[a : a + len(ys), 0] = ys
            return _failed(prob, y, a + len(ys), exc)
        prob.nfev += (b - a - d0) * 2 - slow
        y[a:b, 0] = ys
        signal[a:b, 0] = cur
        memory.close_leaf(b)
    return _Outcome(y.T.copy(), True, _DONE)


def _implicit_lists(
    prob: _Problem, memory: _Memory, offsets: Offsets, scale: FloatArray,
    gamma: FloatArray, tol: float, max_iter: int, store_y: bool,
) -> _Outcome:
    n, size = prob.n, prob.size
    f = prob.list_rhs()
    y = np.empty((size, n))
    y0 = prob.y0_cols().tolist()
    y[0] = y0
    t_all = prob.t
    try:
        f_prev = f(float(t_all[0]), y0)
    except _StepFailure as exc:
        return _failed(prob, y, 0, exc)
    (off,) = offsets(np.array(f_prev))
    kern = _stacked_near(memory, [scale])  # kern[d][c] = [c k_d .. c k_1]
    g = gamma.tolist()
    newton = _ListNewton(prob, f, g, tol, max_iter)
    far, signal = memory.far, memory.signal
    fsum, fmap, fadd, fsub, fmul, lappend = sum, map, add, sub, mul, list.append
    fmax, fabs, frepeat = max, abs, repeat
    # fun inlined (as in Problem.list_rhs) on the fast path below
    fun, value = prob._fun, prob.list_value
    array, ndarray, f64 = np.array, np.ndarray, np.dtype(np.float64)
    shape = (n,)
    muls = [mul] * n
    first = y0 if store_y else f_prev
    f_old = f_prev
    y_flat = y.reshape(-1)  # a view
    for a in range(0, size, _BLOCK):
        b = min(a + _BLOCK, size)
        tl = t_all[a:b].tolist()
        pre = (off[a:b] + scale * far[a:b, 0]).tolist()  # [d][c]: O_n + c F_n
        cur: list[list[float]] = [[] for _ in range(n)]
        rows: list[float] = []  # y_n of the leaf, flat
        d0 = 0
        if a == 0:
            any(fmap(lappend, cur, first))
            rows.extend(y0)
            d0 = 1
        slow = 0  # steps that went through newton.solve (it counts its own calls)
        inv = newton.inv
        try:
            for tn, p0, kd in zip(tl[d0:], pre[d0:], kern[d0:], strict=False):
                rhs = list(fmap(fadd, p0, fmap(fsum, fmap(fmap, muls, kd, cur))))
                trend = fmap(fadd, f_prev, fmap(fsub, f_prev, f_old))  # 2 f_{n-1} - f_{n-2}
                guess = list(fmap(fadd, rhs, fmap(fmul, g, trend)))
                f_old = f_prev
                out = fun(tn, array(guess))
                if type(out) is ndarray and out.shape == shape and out.dtype is f64:
                    fg = out.tolist()
                    total = fsum(fg)
                    if total - total != 0.0:
                        fg = value(out)
                else:
                    fg = value(out)
                if inv is not None:  # the first update, accepted as newton.solve would
                    res = list(fmap(fsub, fmap(fsub, guess, rhs), fmap(fmul, g, fg)))
                    dy = list(fmap(fsum, fmap(fmap, muls, inv, frepeat(res))))
                    yn = list(fmap(fsub, guess, dy))
                    if fmax(fmap(fabs, dy)) <= tol * (1.0 + fmax(fmap(fabs, yn))):
                        out = fun(tn, array(yn))
                        if type(out) is ndarray and out.shape == shape and out.dtype is f64:
                            f_prev = out.tolist()
                            total = fsum(f_prev)
                            if total - total != 0.0:
                                f_prev = value(out)
                        else:
                            f_prev = value(out)
                        rows.extend(yn)
                        any(fmap(lappend, cur, yn if store_y else f_prev))
                        continue
                yn, f_prev = newton.solve(tn, rhs, guess, fg)
                inv = newton.inv
                slow += 1
                rows.extend(yn)
                any(fmap(lappend, cur, yn if store_y else f_prev))  # cur[c].append(...)
        except _StepFailure as exc:
            done = len(rows) // n
            prob.nfev += (done - d0) * 2 - slow + 1  # the failing step made a call
            y_flat[a * n : (a + done) * n] = rows
            return _failed(prob, y, a + done, exc)
        prob.nfev += (b - a - d0) * 2 - slow
        y_flat[a * n : b * n] = rows
        signal[a:b] = np.array(cur).T
        memory.close_leaf(b)
    return _Outcome(y.T.copy(), True, _DONE)


def _implicit_arrays(
    prob: _Problem, memory: _Memory, offsets: Offsets, scale: FloatArray,
    gamma: FloatArray, tol: float, max_iter: int, store_y: bool,
) -> _Outcome:
    n, k, size = prob.n, prob.k, prob.size
    y = np.empty((size, prob.n_cols))
    y[0] = prob.y0_cols()
    t_all = prob.t
    try:
        f_prev: Any = prob.f_array(float(t_all[0]), y[0].reshape(n, k))
    except _StepFailure as exc:
        return _failed(prob, y, 0, exc)
    memory.push(0, y[0] if store_y else f_prev.reshape(-1))
    (off,) = offsets(f_prev.reshape(-1))
    g = gamma.reshape(n, k)
    newton = _ArrayNewton(prob, g, tol, max_iter)
    f_old = f_prev
    for m in range(1, size):
        tn = float(t_all[m])
        rhs = (off[m] + scale * memory.sums(m)[0]).reshape(n, k)
        try:
            guess = rhs + g * (f_prev + (f_prev - f_old))
            f_old = f_prev
            f_guess = prob.f_array(tn, guess)
            yn, fn = newton.solve(tn, rhs, guess, f_guess)
        except _StepFailure as exc:
            return _failed(prob, y, m, exc)
        y[m] = yn.reshape(-1)
        memory.push(m, y[m] if store_y else fn.reshape(-1))
        f_prev = fn
    return _Outcome(y.T.copy(), True, _DONE)
