"""Shared realization of s^order: the Oustaloup filter, Tustin-discretized, as a state space."""

from __future__ import annotations

import numpy as np

from .._typing import FloatArray


def oustaloup_tustin_ss(
    order: float, dt: float, wb: float, wh: float, n: int
) -> tuple[FloatArray, FloatArray, FloatArray, float]:
    """(A, B, C, D) of the Tustin image of ``oustaloup(order, wb, wh, n)``.

    Integer orders are exact (1/s maps to the trapezoidal integrator); for
    |order| > 1 the integer part is exact and only the fraction is
    approximated (Book §12.1, the split of :func:`focontrol.oustaloup`).
    """
    import scipy.signal as ssig

    from ..approx.oustaloup import oustaloup

    g = oustaloup(order, wb, wh, n)
    num = np.asarray(g.num[0][0], dtype=float)
    den = np.asarray(g.den[0][0], dtype=float)
    A, B, C, D, _ = ssig.cont2discrete(ssig.tf2ss(num, den), dt, method="bilinear")
    return (
        np.asarray(A, dtype=np.float64),
        np.asarray(B, dtype=np.float64)[:, 0],
        np.asarray(C, dtype=np.float64)[0],
        float(np.asarray(D)[0, 0]),
    )
