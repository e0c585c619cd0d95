"""Implicit product-integration trapezoidal rule for Caputo FODEs.

The method of Garrappa (2015, 2018 §3.2): in the Volterra form of the Caputo
problem (Book §2.2.1–2.2.2; spec ch01-03 §1.9, §1.11) f(s, y(s)) is replaced
by its piecewise-linear interpolant on the uniform grid and the weakly
singular kernel is integrated exactly. Each step solves a small nonlinear
system by Newton's method; the memory sums use the nested FFT splitting of
:mod:`focontrol.fode._history`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .._typing import FloatArray
from ._base import _group_arrays, _kernel_memory, _NewtonMethod, _Outcome, _Problem
from ._stepper import march_implicit
from ._weights import trapezoid_start, trapezoid_weights

__all__ = [
    "PITrapz",
]


@dataclass(frozen=True)
class PITrapz(_NewtonMethod):
    """Implicit product-integration trapezoidal rule (Newton steps).

    Parameters
    ----------
    tol : float, default 1e-10
        Newton stops when the update is below ``tol * (1 + max|y|)``.
    max_iter : int, default 20
        Newton iterations per step before the step is declared failed.

    Notes
    -----
    Order 2 when D^alpha y = f(t, y(t)) is twice continuously differentiable
    (e.g. the Diethelm benchmark); for solutions like E_alpha(lambda t^alpha),
    whose right-hand side behaves like t^alpha at 0, the order is 1 + alpha
    (alpha < 1). Any alpha > 0. The iteration matrix I - h^alpha a_0 J is
    kept between steps (simplified Newton) and refreshed when the iteration
    stalls, from ``jac`` when given (else forward differences), so ``jac`` is
    called a few times per run, not per step. The Newton guess extrapolates
    f linearly from the last two steps, so on a fine grid one update
    usually meets ``tol``. Cost O(N log^2 N) for the memory plus about 2
    evaluations of fun per step (3 on coarse grids).
    """

    @property
    def name(self) -> str:
        """Registry name, ``"pi-trapz"``."""
        return "pi-trapz"

    @property
    def order(self) -> float:
        """Nominal order 2."""
        return 2.0

    def _solve(self, prob: _Problem) -> _Outcome:
        memory = _kernel_memory(prob, trapezoid_weights)
        corr, a0 = _trapezoid_start_terms(prob)
        taylor = prob.taylor()
        h_a = prob.columns(prob.h_alpha)

        def offsets(f0: FloatArray) -> list[FloatArray]:
            return [taylor + h_a * corr * f0]

        return march_implicit(
            prob, memory, offsets, h_a, h_a * a0, self.tol, self.max_iter, store_y=False
        )


def _trapezoid_start_terms(prob: _Problem) -> tuple[FloatArray, FloatArray]:
    """Product-trapezoid terms shared with PECE's corrector.

    Returns ``corr`` (N + 1, n_cols), the extra weight of f_0 at step n (its
    weight is :func:`trapezoid_start`; the memory sum already counts a_n f_0),
    and ``a0`` (n_cols,), the weight of the implicit term f_n.
    """
    corr = _group_arrays(prob, lambda a, m: trapezoid_start(a, m) - trapezoid_weights(a, m))
    a0 = _group_arrays(prob, lambda a, m: trapezoid_weights(a, 1))[:, 0]
    return prob.columns(corr), prob.columns(a0)
