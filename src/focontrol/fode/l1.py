"""Implicit L1 scheme for Caputo FODEs of order 0 < alpha < 1.

The L1 formula approximates the Caputo derivative (Book §2.1, eq. (2.10);
spec ch01-03 §1.6) by integrating the piecewise-linear interpolant of y:

    D^alpha y(t_n) ~ h^-alpha / Gamma(2 - alpha) sum_{j=0}^{n-1} b_j (y_{n-j} - y_{n-j-1}),

b_j = (j+1)^(1-alpha) - j^(1-alpha). Setting it equal to f(t_n, y_n) gives an
implicit step solved by Newton's method; the sum over past y values is a
memory sum evaluated with the nested FFT splitting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._typing import FloatArray
from ._base import _group_arrays, _kernel_memory, _NewtonMethod, _Outcome, _Problem
from ._stepper import march_implicit
from ._weights import l1_weights

__all__ = [
    "L1",
]


@dataclass(frozen=True)
class L1(_NewtonMethod):
    """Implicit L1 scheme, 0 < alpha < 1 (order 2 - alpha).

    Parameters
    ----------
    tol : float, default 1e-10
        Newton stops when the update is below ``tol * (1 + max|y|)``.
    max_iter : int, default 20
        Newton iterations per step.

    Notes
    -----
    Order 2 - alpha when y is twice continuously differentiable; for the
    typical non-smooth solutions (y - y0 ~ t^alpha) the error at a fixed
    t > 0 is O(h) (Stynes et al., SIAM J. Numer. Anal. 55, 2017). Only
    0 < alpha < 1. Cost O(N log^2 N).
    """

    @property
    def name(self) -> str:
        """Registry name, ``"l1"``."""
        return "l1"

    @property
    def order(self) -> float:
        """Nominal order 1 (the worst case, alpha -> 1); see :meth:`order_for`."""
        return 1.0

    def order_for(self, alpha: float) -> float:
        """Order 2 - alpha for a smooth solution."""
        return 2.0 - alpha

    def _check_alpha(self, alpha: FloatArray) -> None:
        if np.any(alpha <= 0) or np.any(alpha >= 1):
            raise ValueError(
                f"alpha must be in (0, 1) for method 'l1', got {alpha.tolist()}"
            )

    def _solve(self, prob: _Problem) -> _Outcome:
        memory = _kernel_memory(prob, lambda a, m: l1_weights(a, m)[1])
        bcoef = prob.columns(_group_arrays(prob, lambda a, m: l1_weights(a, m)[0]))
        start = bcoef * prob.y0_cols()
        gamma = prob.columns(np.array([math.gamma(2.0 - a) for a in prob.alpha]) * prob.h_alpha)

        def offsets(f0: FloatArray) -> list[FloatArray]:
            return [start]

        return march_implicit(
            prob, memory, offsets, np.full(prob.n_cols, -1.0), gamma, self.tol, self.max_iter,
            store_y=True,
        )
