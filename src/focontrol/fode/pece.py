"""Fractional Adams–Bashforth–Moulton predictor-corrector (PECE) method.

Diethelm, Ford and Freed (2002, 2004): the product-rectangle rule predicts
y_n from the Volterra form of the Caputo problem (Book §2.2; spec ch01-03
§1.9), the product-trapezoidal rule corrects it, with ``corrector_iterations``
P(EC)^mu E sweeps. Both memory sums share one stored history of f values and
use the nested FFT splitting (Garrappa's fde12 uses the same idea).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._typing import FloatArray
from ._base import FodeMethod, _kernel_memory, _Outcome, _Problem
from ._stepper import march_pece
from ._weights import rectangle_weights, trapezoid_weights
from .product_integration import _trapezoid_start_terms

__all__ = [
    "PECE",
]


@dataclass(frozen=True)
class PECE(FodeMethod):
    """Fractional Adams–Bashforth–Moulton predictor-corrector.

    Parameters
    ----------
    corrector_iterations : int, default 1
        Number mu of corrector sweeps (PECE is mu = 1).

    Notes
    -----
    Explicit: mu + 1 evaluations of fun per step, no Jacobian. Order
    min(2, 1 + mu * alpha) when D^alpha y is twice continuously
    differentiable (Diethelm, Ford, Freed 2004; Garrappa 2010), so small
    alpha needs several sweeps for order 2. Conditionally stable: stiff
    problems need a small step or an implicit method. A run whose step is
    outside the stability region (|y| far beyond its initial scale and still
    growing while predictor and corrector disagree by more than 5 % of it)
    stops with ``success=False`` and says so; a genuinely growing solution
    that the grid resolves is not affected. Cost O(N log^2 N).
    """

    corrector_iterations: int = 1
    """Corrector sweeps mu."""

    def __post_init__(self) -> None:
        mu = self.corrector_iterations
        if isinstance(mu, bool) or not isinstance(mu, int):
            raise TypeError(f"corrector_iterations must be an integer, got {mu!r}")
        if mu < 1:
            raise ValueError(f"corrector_iterations must be >= 1, got {mu}")

    @property
    def name(self) -> str:
        """Registry name, ``"pece"``."""
        return "pece"

    @property
    def order(self) -> float:
        """Nominal order 2; see :meth:`order_for`."""
        return 2.0

    def order_for(self, alpha: float) -> float:
        """Order min(2, 1 + mu * alpha)."""
        return min(2.0, 1.0 + self.corrector_iterations * alpha)

    def _solve(self, prob: _Problem) -> _Outcome:
        memory = _kernel_memory(
            prob, lambda a, m: np.vstack([rectangle_weights(a, m), trapezoid_weights(a, m)])
        )
        corr, a0 = _trapezoid_start_terms(prob)
        taylor = prob.taylor()
        h_a = prob.columns(prob.h_alpha)

        def offsets(f0: FloatArray) -> list[FloatArray]:
            return [taylor, taylor + h_a * corr * f0]

        return march_pece(
            prob, memory, offsets, [h_a, h_a], h_a * a0, self.corrector_iterations
        )
