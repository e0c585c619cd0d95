"""Detection of a PECE run that left the method's stability region (private).

An explicit predictor-corrector applied to a stiff decaying problem (for
example D^0.4 y = -10 y with h^alpha * |lambda| above about 1.2) produces a
spurious mode that grows geometrically while the true solution decays. Such a
run must not end with ``success=True``.

A growing numerical solution alone proves nothing: D^0.5 y = +y grows like
E_0.5(t^0.5) ~ 2 e^t and is computed correctly. What separates the two is
the method's own error estimate, the difference between predictor and
corrector. On a solution the grid resolves (growing or not) it is a small
fraction of |y|, O(h^(1 + alpha)) relative; on the spurious mode it is of the
order of |y| itself, because the explicit step amplifies the stiff component
by a factor of modulus > 1 that the corrector only partly undoes. A run is
therefore stopped when, at a leaf end, all of the following hold:

- |y| exceeds ``_SCALE_FACTOR`` times the problem's initial scale (the
  initial values, the Taylor term and the first leaf of the solution);
- |y| has grown at least ``_GROWTH`` fold over the last ``_WINDOW`` leaves;
- predictor and corrector differ by more than ``_PC_RELATIVE`` of |y|
  (on the spurious mode of D^0.4 y = -10 y they differ by 2 to 10 times |y|,
  on E_0.5(t^0.5) by less than 1e-4 of it);
- the linearization does not explain the growth: the slope of f along the
  correction v = y_c - y_p, lambda = v.(f(y_c) - f(y_p)) / v.v (the
  eigenvalue when v is an eigenvector), is negative. D^alpha y = lambda y
  with real lambda < 0 decays for alpha <= 2 (E_alpha(lambda t^alpha)), so
  the growth is the method's. With lambda > 0 the solution grows by itself
  (D^alpha y = 2 y + 1 on a coarse grid also shows large predictor-corrector
  differences) and the run goes on.

The message quotes h^alpha * lambda, the z of the linear stability analysis.
Known limit: a system with 1 < alpha < 2 whose eigenvalues have negative real
parts but |arg lambda| < alpha pi / 2 grows by itself; on a grid so coarse
that predictor and corrector differ by more than 5 % of |y|, and with a
negative slope along the correction, it would be stopped as well. A growing
oscillation with eigenvalues of positive real part is not.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from .._typing import FloatArray
from ._history import _BLOCK

__all__: list[str] = []

#: |y| must exceed this multiple of the problem's initial scale.
_SCALE_FACTOR = 100.0
#: ... have grown this much over the last (up to) _WINDOW leaves ...
_GROWTH = 1.25
_WINDOW = 4
#: ... while predictor and corrector differ by this fraction of |y|.
_PC_RELATIVE = 0.05


class _GrowthMonitor:
    """Leaf-by-leaf check of a predictor-corrector run for spurious growth.

    Parameters
    ----------
    scale : float
        The problem's initial scale (max |y0|, max |Taylor term|).
    h_alpha : float
        Largest h^alpha over the components.
    alpha_max : float
        Largest order.
    """

    def __init__(self, scale: float, h_alpha: float, alpha_max: float) -> None:
        self.scale = scale
        self.h_alpha = h_alpha
        self.alpha_max = alpha_max
        self._maxima: deque[float] = deque(maxlen=_WINDOW + 1)

    def leaf(self, ymax: float) -> bool:
        """Record max |y| over the leaf just finished; True when it looks suspicious.

        Suspicious: |y| beyond the initial scale and grown over the window, so
        that :meth:`verdict` must look at the predictor-corrector difference.
        """
        if not self._maxima:
            self.scale = max(self.scale, ymax)  # first leaf: part of the scale
        self._maxima.append(ymax)
        if len(self._maxima) < 2:
            return False
        return ymax > _SCALE_FACTOR * self.scale and ymax > _GROWTH * self._maxima[0]

    def verdict(self, yp: FloatArray, yc: FloatArray, fp: FloatArray, fc: FloatArray) -> str | None:
        """Message when the suspicious leaf is spurious growth, else None.

        ``yp``/``yc`` are the predictor and corrector of the leaf's last step
        and ``fp``/``fc`` the right-hand side there.
        """
        ymax = self._maxima[-1]
        v = np.ravel(yc - yp)
        diff = float(np.max(np.abs(v)))
        if not diff > _PC_RELATIVE * ymax:
            return None
        # slope of f along the correction (the Rayleigh quotient v.J v / v.v): a
        # linearization D^alpha y = lambda y with real lambda grows only when
        # lambda > 0 (or alpha > 2), so growth with lambda < 0 is the method's
        u = v / diff  # scaled: no overflow near the end of the float range
        slope = float(np.dot(u, np.ravel(fc - fp) / diff) / np.dot(u, u))
        if slope >= 0.0 or self.alpha_max > 2.0:
            return None
        grown = ymax / self._maxima[0]
        steps = (len(self._maxima) - 1) * _BLOCK
        return (
            f"the solution grew to |y| = {ymax:.3g} ({grown:.3g}x over the last "
            f"{steps} steps, {ymax / self.scale:.3g}x its initial scale) while "
            f"predictor and corrector differ by {diff / ymax:.0%} of it: the step is "
            f"outside the stability region of the explicit method (h^alpha*df/dy ~ "
            f"{self.h_alpha * slope:.3g}, a decaying linearization); use a smaller h or the "
            "implicit method 'pi-trapz'"
        )
