"""Implicit Grünwald–Letnikov (first-order Lubich) scheme for Caputo FODEs.

Book §2.2.2, eqs. (2.33)–(2.38) apply the GL difference to the FODE; with
Caputo initial conditions it is applied to y - T (spec ch01-03 §1.11, the
Taylor-polynomial caveat). Here it is used in the equivalent integral form
y_n = T_n + h^alpha sum_{j=0}^{n} w^{(-alpha)}_{n-j} f_j (GL weights of order
-alpha, Book eq. (2.42)), solved implicitly (eq. (2.35), not the lagged
variant (2.38)) with Newton steps and the nested FFT memory sums.
"""

from __future__ import annotations

from dataclasses import dataclass

from .._typing import FloatArray
from ..special.weights import gl_weights
from ._base import _kernel_memory, _NewtonMethod, _Outcome, _Problem
from ._stepper import march_implicit

__all__ = [
    "GL",
]


@dataclass(frozen=True)
class GL(_NewtonMethod):
    """Implicit Grünwald–Letnikov scheme (backward-Euler type, order 1).

    Parameters
    ----------
    tol : float, default 1e-10
        Newton stops when the update is below ``tol * (1 + max|y|)``.
    max_iter : int, default 20
        Newton iterations per step.

    Notes
    -----
    First order for any alpha > 0 and very robust (it is the fractional
    backward Euler method: A-stable for 0 < alpha <= 1). Cost O(N log^2 N).
    """

    @property
    def name(self) -> str:
        """Registry name, ``"gl"``."""
        return "gl"

    @property
    def order(self) -> float:
        """Order 1."""
        return 1.0

    def _solve(self, prob: _Problem) -> _Outcome:
        memory = _kernel_memory(prob, lambda a, m: gl_weights(-a, m))
        taylor = prob.taylor()
        h_a = prob.columns(prob.h_alpha)

        def offsets(f0: FloatArray) -> list[FloatArray]:
            return [taylor]

        return march_implicit(
            prob, memory, offsets, h_a, h_a, self.tol, self.max_iter, store_y=False
        )
