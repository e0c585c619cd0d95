"""Shared machinery of the FODE time steppers (Book §2.2, §13.3.2).

The Caputo problem D^alpha_i y_i = f_i(t, y), y_i^(k)(t0) = y0[i, k], is
handled in its Volterra form

    y_i(t) = T_i(t) + 1/Gamma(alpha_i) int_{t0}^t (t - s)^(alpha_i - 1) f_i(s, y(s)) ds,

with the Taylor polynomial T_i(t) = sum_{k < ceil(alpha_i)} y0[i, k] (t - t0)^k / k!
(spec ch01-03 §1.11: Caputo initial conditions through the Taylor term).
This module holds the validated problem (:class:`_Problem`: grid, Taylor
term, the right-hand side and Jacobian wrapped for the float and array
stepping paths), the method base classes and the raw outcome of a run; the
loops themselves are in :mod:`focontrol.fode._stepper`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._typing import FloatArray, IntArray
from ._history import _Memory

__all__ = [
    "FodeMethod",
]


#: Systems up to this size (without an ensemble) step with Python floats.
_SMALL = 8
#: Relative step of the forward-difference Jacobian.
_SQRT_EPS = math.sqrt(float(np.finfo(np.float64).eps))


class _StepFailure(Exception):
    """Raised inside a stepper to stop with success=False (never escapes)."""


class _Problem:
    """A validated Caputo FODE system (or ensemble of systems) on a uniform grid.

    Internally every signal is stored over ``n_cols = n * k`` columns, component
    i of ensemble member j in column ``i * k + j`` (k = 1 without an ensemble).
    """

    def __init__(
        self,
        fun: Callable[..., Any],
        t0: float,
        h: float,
        n_steps: int,
        y0: FloatArray,
        alpha: FloatArray,
        jac: Callable[..., Any] | None,
        vectorized: bool = False,
    ) -> None:
        self._fun = fun
        self._jac = jac
        self.t0 = t0
        self.h = h
        self.n_steps = n_steps
        self.size = n_steps + 1
        self.vectorized = vectorized
        if y0.ndim == 2:
            y0 = y0[:, :, None]
        self.n = y0.shape[0]
        self.k = y0.shape[2]
        self.n_cols = self.n * self.k
        self.y0 = y0  # shape (n, m, k)
        self.alpha = alpha
        self.t: FloatArray = t0 + h * np.arange(n_steps + 1, dtype=np.float64)
        self.nfev = 0
        self.has_jac = jac is not None
        self.h_alpha: FloatArray = h**alpha
        #: step with Python floats (small systems, no ensemble)
        self.use_lists = not vectorized and self.n <= _SMALL

    # --- grouping of components with equal orders -------------------------
    def groups(self) -> list[tuple[float, IntArray]]:
        """Distinct orders and the components that share them."""
        out: list[tuple[float, IntArray]] = []
        for a in np.unique(self.alpha):
            out.append((float(a), np.flatnonzero(self.alpha == a).astype(np.int64)))
        return out

    def columns(self, arr: FloatArray) -> FloatArray:
        """Per-component array (n, ...) spread over the columns: shape (..., n_cols)."""
        rep = np.repeat(np.asarray(arr, dtype=np.float64), self.k, axis=0)
        return np.ascontiguousarray(np.moveaxis(rep, 0, -1))

    def y0_cols(self) -> FloatArray:
        """Initial values y(t0) per column, shape (n_cols,)."""
        return np.ascontiguousarray(self.y0[:, 0, :].reshape(self.n_cols))

    def taylor(self) -> FloatArray:
        """Taylor term T_i(t_n) per column, shape (N + 1, n_cols)."""
        tau = self.t - self.t0
        out = np.zeros((self.size, self.n, self.k))
        for i in range(self.n):
            mi = math.ceil(self.alpha[i])
            for k in range(min(mi, self.y0.shape[1])):
                if np.any(self.y0[i, k] != 0.0):
                    out[:, i, :] += tau[:, None] ** k / math.factorial(k) * self.y0[i, k][None, :]
        return out.reshape(self.size, self.n_cols)

    # --- right-hand side and Jacobian ---------------------------------------
    def _shape_error(self, what: str, want: tuple[int, ...], got: tuple[int, ...]) -> ValueError:
        return ValueError(f"{what} must return an array of shape {want}, got shape {got}")

    def _coerce(self, out: Any) -> FloatArray:
        """fun's value as float64 of shape (n,), or a ValueError naming the shape."""
        arr = np.asarray(out, dtype=np.float64)
        if arr.shape != (self.n,) and not (self.n == 1 and arr.size == 1):
            raise self._shape_error("fun", (self.n,), arr.shape)
        return arr.reshape(self.n)

    def scalar_value(self, out: Any, r: Any = None) -> float:
        """Slow path of :meth:`scalar_rhs`: fun's value ``out`` (its item ``r``) as a float."""
        if type(r) is not float or r - r != 0.0:
            r = float(self._coerce(out)[0])
        if r - r != 0.0:
            raise _StepFailure("fun returned a non-finite value")
        return float(r)

    def scalar_rhs(self) -> Callable[[float, float], float]:
        """fun for n = 1 as a float -> float function (counts calls, checks finiteness)."""
        fun, array, ndarray, value = self._fun, np.array, np.ndarray, self.scalar_value

        def f(t: float, v: float) -> float:
            self.nfev += 1
            out = fun(t, array([v]))
            r = out.item() if type(out) is ndarray and out.size == 1 else None
            if type(r) is not float or r - r != 0.0:
                return value(out, r)
            return r

        return f

    def list_value(self, out: Any) -> list[float]:
        """Slow path of :meth:`list_rhs`: fun's value as floats, checked."""
        vals: list[float] = self._coerce(out).tolist()
        if not all(math.isfinite(v) for v in vals):
            raise _StepFailure("fun returned a non-finite value")
        return vals

    def list_rhs(self) -> Callable[[float, list[float]], list[float]]:
        """fun for a small system as a list -> list function (counts, checks)."""
        fun, array, ndarray, f64 = self._fun, np.array, np.ndarray, np.dtype(np.float64)
        shape = (self.n,)

        def f(t: float, y: list[float]) -> list[float]:
            self.nfev += 1
            out = fun(t, array(y))
            if type(out) is ndarray and out.shape == shape and out.dtype is f64:
                vals: list[float] = out.tolist()
                total = sum(vals)
                if total - total == 0.0:
                    return vals
            return self.list_value(out)

        return f

    def f_array(self, t: float, y: FloatArray) -> FloatArray:
        """fun at a state of shape (n, k); returns shape (n, k)."""
        self.nfev += 1
        if self.vectorized:
            arr = np.asarray(self._fun(t, y.copy()), dtype=np.float64)
            if arr.shape != (self.n, self.k):
                if self.n == 1 and arr.shape == (self.k,):
                    arr = arr.reshape(1, self.k)
                else:
                    raise self._shape_error("fun (vectorized)", (self.n, self.k), arr.shape)
        else:
            arr = np.asarray(self._fun(t, y[:, 0].copy()), dtype=np.float64)
            if arr.shape != (self.n,) and not (self.n == 1 and arr.size == 1):
                raise self._shape_error("fun", (self.n,), arr.shape)
            arr = arr.reshape(self.n, 1)
        if not np.isfinite(arr).all():
            raise _StepFailure("fun returned a non-finite value")
        return arr

    def _user_jac(self, t: float, y: FloatArray) -> FloatArray:
        """User Jacobian as shape (k, n, n); y has shape (n,) or (n, k)."""
        assert self._jac is not None
        jac = np.asarray(self._jac(t, y.copy()), dtype=np.float64)
        n, k = self.n, self.k
        if self.vectorized:
            if jac.shape == (n, n):
                jac = np.broadcast_to(jac[None], (k, n, n))
            elif jac.shape == (n, n, k):
                jac = np.moveaxis(jac, 2, 0)
            else:
                raise ValueError(
                    f"jac (vectorized) must return an array of shape ({n}, {n}, {k}) "
                    f"or ({n}, {n}), got shape {jac.shape}"
                )
        elif jac.shape != (n, n):
            if n == 1 and jac.size == 1:
                jac = jac.reshape(1, 1)
            else:
                raise self._shape_error("jac", (n, n), jac.shape)
            jac = jac[None]
        else:
            jac = jac[None]
        if not np.all(np.isfinite(jac)):
            raise _StepFailure("jac returned a non-finite value")
        return jac

    def jac_list(self, t: float, y: list[float], fy: list[float]) -> FloatArray:
        """df/dy (n, n) at a float state: user ``jac`` or forward differences."""
        if self._jac is not None:
            user: FloatArray = self._user_jac(t, np.array(y))[0]
            return user
        n = self.n
        jac = np.empty((n, n))
        f = self.list_rhs()
        for c in range(n):
            dk = _SQRT_EPS * max(1.0, abs(y[c]))
            yk = list(y)
            yk[c] += dk
            fk = f(t, yk)
            for r in range(n):
                jac[r, c] = (fk[r] - fy[r]) / dk
        return jac

    def jac_array(self, t: float, y: FloatArray, fy: FloatArray) -> FloatArray:
        """df/dy per member, shape (k, n, n): user ``jac`` or forward differences."""
        if self._jac is not None:
            return self._user_jac(t, y if self.vectorized else y[:, 0])
        jac = np.empty((self.k, self.n, self.n))
        for c in range(self.n):
            dk = _SQRT_EPS * np.maximum(1.0, np.abs(y[c]))
            yk = y.copy()
            yk[c] += dk
            jac[:, :, c] = ((self.f_array(t, yk) - fy) / dk).T
        return jac


@dataclass(frozen=True)
class _Outcome:
    """Raw result of a stepper: y (n_cols, steps done + 1), success, message."""

    y: FloatArray
    success: bool
    message: str


class FodeMethod(ABC):
    """Base class of the methods of :func:`focontrol.solve_fode`.

    Subclasses are frozen dataclasses holding parameters only; they state
    their ``name`` (the registry key), their nominal convergence ``order``
    and the order expected for a given alpha (:meth:`order_for`).
    """

    @property
    @abstractmethod
    def name(self) -> str:
        """Registry name of the method."""

    @property
    @abstractmethod
    def order(self) -> float:
        """Nominal convergence order (for smooth D^alpha y)."""

    def order_for(self, alpha: float) -> float:
        """Convergence order expected at order ``alpha`` (smooth D^alpha y)."""
        return self.order

    def _check_alpha(self, alpha: FloatArray) -> None:
        """Raise ValueError if the method does not support these orders."""
        if np.any(alpha <= 0):
            raise ValueError(f"alpha must be > 0 for method {self.name!r}, got {alpha.tolist()}")

    @abstractmethod
    def _solve(self, prob: _Problem) -> _Outcome:
        """Run the stepper on a validated problem."""


@dataclass(frozen=True)
class _NewtonMethod(FodeMethod):
    """Base of the implicit steppers: Newton parameters and their checks."""

    tol: float = 1e-10
    """Relative Newton tolerance on the update."""
    max_iter: int = 20
    """Newton iterations allowed per step."""

    def __post_init__(self) -> None:
        if not (isinstance(self.tol, (int, float)) and self.tol > 0):
            raise ValueError(f"tol must be > 0, got {self.tol!r}")
        if isinstance(self.max_iter, bool) or not isinstance(self.max_iter, int):
            raise TypeError(f"max_iter must be an integer, got {self.max_iter!r}")
        if self.max_iter < 1:
            raise ValueError(f"max_iter must be >= 1, got {self.max_iter}")


def _kernel_memory(prob: _Problem, kernels: Callable[[float, int], FloatArray]) -> _Memory:
    """History sums against ``kernels(alpha, N + 1)`` (one row or several) per order."""
    groups = []
    for a, idx in prob.groups():
        cols = (idx[:, None] * prob.k + np.arange(prob.k)[None, :]).reshape(-1)
        groups.append((cols.astype(np.int64), np.atleast_2d(kernels(a, prob.size))))
    return _Memory(groups, prob.n_cols, prob.n_steps)


def _failed(prob: _Problem, y: FloatArray, n: int, exc: _StepFailure) -> _Outcome:
    """Outcome for a failure while computing step n: keep steps 0..n-1 (and y0).

    ``y`` is time-major, shape (N + 1, n_cols).
    """
    return _Outcome(
        y[: max(n, 1)].T.copy(), False, f"step {n} (t = {prob.t[n]:.6g}) failed: {exc}"
    )


def _group_arrays(
    prob: _Problem, make: Callable[[float, int], FloatArray]
) -> FloatArray:
    """Stack a per-order array ``make(alpha, N + 1)`` into shape (n, N + 1)."""
    out = np.empty((prob.n, prob.n_steps + 1))
    for a, idx in prob.groups():
        out[idx] = make(a, prob.n_steps + 1)
    return out
