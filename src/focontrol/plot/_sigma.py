"""Singular-value plot of MIMO FO transfer matrices (Book §13.2.5, ``sigma``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._typing import ArrayLike
from .._validation import as_float_array, check_int

__all__ = ["singular_values_plot"]


def singular_values_plot(
    sys: Any,
    omega: ArrayLike | None = None,
    *,
    omega_limits: tuple[float, float] = (1e-3, 1e3),
    omega_num: int = 500,
    dB: bool = True,
) -> Any:
    """Singular values sigma_i(G(j omega)) of a transfer matrix against frequency.

    Parameters
    ----------
    sys : FOTFMatrix, FOSS, FOTF or anything FOTFMatrix accepts
        The system (a SISO model gives |G(j omega)|).
    omega : array_like of float, optional
        Frequencies in rad/s, > 0; default ``omega_num`` points log spaced
        over ``omega_limits``.
    omega_limits : (float, float), default (1e-3, 1e3)
        Band of the default grid.
    omega_num : int, default 500
        Number of default points.
    dB : bool, default True
        Magnitude axis in dB (python-control's ``singular_values_plot``
        convention).

    Returns
    -------
    control.ControlPlot
        python-control's figure object (``.figure``, ``.axes``, ``.lines``).

    Raises
    ------
    ValueError
        If a frequency is not > 0 or ``omega_num`` < 2.

    Notes
    -----
    The exact response is evaluated (:meth:`FOTFMatrix.singular_values`,
    one SVD per frequency) and drawn by ``control.singular_values_plot``.

    References
    ----------
    Book §13.2.5 (``sigma``); python-control 0.10
    ``singular_values_response``/``singular_values_plot``.
    """
    import control

    from ..lti.fotf_matrix import FOTFMatrix

    G = sys if isinstance(sys, FOTFMatrix) else FOTFMatrix(sys)
    if omega is None:
        n = check_int("omega_num", omega_num, ge=2)
        w = np.geomspace(float(omega_limits[0]), float(omega_limits[1]), n)
    else:
        w = as_float_array("omega", omega)
    sv = G.singular_values(w)
    data = control.FrequencyResponseData(
        sv[:, None, :].astype(complex),
        w,
        outputs=[f"sigma[{k}]" for k in range(sv.shape[0])],
        inputs=1,
        name=G.name,
        plot_type="svplot",
    )
    return control.singular_values_plot(data, dB=dB)
