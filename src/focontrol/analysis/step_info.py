"""Step-response characteristics of FO models and of sampled step responses.

``control.step_info`` simulates only python-control systems and does not
take a ``TimeResponseData`` (it converts its argument with ``numpy.array``).
:func:`step_info` takes an FO model (FOTF, FOSS, model string), a
python-control system, a step response from
:func:`focontrol.analysis.step_response` or ``control.step_response``, or
raw samples, and returns the same dictionary (same keys, same definitions
as ``control.step_info``, NaN where a level is never reached instead of an
IndexError), with the steady-state value taken from the model's exact DC gain
where the model is known (an FO step response can approach its final value
as slowly as t^(-alpha), so its last sample is not the steady state).
"""

from __future__ import annotations

import math
from typing import Any

import control
import numpy as np

from .._typing import ArrayLike
from .._validation import as_float_array, check_real
from ..lti import FOSS, FOTF
from ..lti._coerce import is_implicit_model
from ..lti.fotf_matrix import FOTFMatrix
from .time_response import step_response

__all__ = ["step_info"]

_KEYS = (
    "RiseTime",
    "SettlingTime",
    "SettlingMin",
    "SettlingMax",
    "Overshoot",
    "Undershoot",
    "Peak",
    "PeakTime",
    "SteadyStateValue",
)


def step_info(
    sysdata: Any,
    timepts: ArrayLike | float | None = None,
    *,
    final_output: ArrayLike | float | None = None,
    SettlingTimeThreshold: float = 0.02,
    RiseTimeLimits: tuple[float, float] = (0.1, 0.9),
) -> dict[str, float] | list[list[dict[str, float]]]:
    """Step response characteristics (rise time, settling time, overshoot, ...).

    Parameters
    ----------
    sysdata : model (FOTF, FOSS, FOTFMatrix, str, control LTI, FactorTF, ImplicitTF) or data
        A model (simulated with :func:`focontrol.analysis.step_response`
        and its defaults: accurate to about 1e-3 of the response; an
        implicit model such as ``feedback(follc(...) * G)`` needs
        ``timepts``, and its steady state is G(0)), a step
        response (focontrol's or python-control's), or samples y (shape
        (N,) or (p, m, N)) with their times in ``timepts``.
    timepts : array_like or float, optional
        For a model: as for :func:`~focontrol.analysis.step_response` (the
        default horizon follows the slowest mode). For samples: their times
        (required). Ignored for a response object.
    final_output : float or array_like, optional
        Steady-state value(s), scalar for SISO, (p, m) for MIMO. Default: the
        exact DC gain for a model or a focontrol step response; the last
        sample for other data (as ``control.step_info``).
    SettlingTimeThreshold : float, default 0.02
        Relative band of the settling time, 0 < value < 1.
    RiseTimeLimits : (float, float), default (0.1, 0.9)
        Fractions of the final value that delimit the rise time.

    Returns
    -------
    dict or list of list of dict
        ``RiseTime``, ``SettlingTime``, ``SettlingMin``, ``SettlingMax``,
        ``Overshoot``, ``Undershoot``, ``Peak``, ``PeakTime``,
        ``SteadyStateValue`` (the keys and definitions of
        ``control.step_info``); S[i][j] for input j to output i of a MIMO
        model. NaN entries where the final value is not finite (integrating
        or unstable models), as in python-control, and also where it is 0
        (only ``Peak``, ``PeakTime`` and ``SteadyStateValue`` are given then).

    Raises
    ------
    TypeError
        If ``sysdata`` is of an unsupported kind.
    ValueError
        If samples come without matching times, or a threshold is out of range.

    Notes
    -----
    The measures are read off the samples, so their resolution is that of
    the time grid (a peak time is a grid point); the response values of a
    model's default response are accurate to about 1e-3 of its scale.
    Cost: one step response, then O(N).

    References
    ----------
    Book §2.3.3.1 (transient response of FO systems) and §13.2.4
    (``step``); python-control 0.10 ``step_info``.

    Examples
    --------
    >>> import focontrol as foc
    >>> S = foc.step_info(foc.fotf("1/(s^2 + s + 1)"), 20.0)
    >>> round(S["Overshoot"], 2)  # 100 exp(-pi / sqrt(3)) = 16.30
    16.3
    """
    thr = check_real("SettlingTimeThreshold", SettlingTimeThreshold, gt=0.0, lt=1.0)
    try:
        lo, hi = (float(x) for x in RiseTimeLimits)
    except (TypeError, ValueError):
        raise TypeError(
            f"RiseTimeLimits must be a pair of floats, got {RiseTimeLimits!r}"
        ) from None
    if not 0.0 <= lo < hi <= 1.0:
        raise ValueError(
            f"RiseTimeLimits must satisfy 0 <= low < high <= 1, got {RiseTimeLimits!r}"
        )
    gains: Any = None
    if isinstance(sysdata, control.TimeResponseData):
        resp = sysdata
        gains = getattr(resp, "dcgain", None)
    elif isinstance(
        sysdata, (FOTF, FOSS, FOTFMatrix, str, control.TransferFunction, control.StateSpace)
    ):
        resp = step_response(sysdata, timepts)
        gains = resp.dcgain
    elif is_implicit_model(sysdata):  # FactorTF, ImplicitTF: timepts required
        resp = step_response(sysdata, timepts)
        gains = np.array([[_implicit_dcgain(sysdata)]])
    else:
        if timepts is None or np.ndim(timepts) == 0:
            raise ValueError("timepts must be the sample times when sysdata is an array of samples")
        y = as_float_array("sysdata", sysdata, ndim=None)
        t = as_float_array("timepts", timepts)
        if y.ndim not in (1, 3) or y.shape[-1] != t.size:
            raise ValueError(
                f"sysdata must have shape ({t.size},) or (p, m, {t.size}) to match timepts, "
                f"got {y.shape}"
            )
        resp = control.TimeResponseData(t, y.reshape(1, 1, -1) if y.ndim == 1 else y,
                                        issiso=y.ndim == 1)
    t = np.asarray(resp.time, dtype=float)
    y3 = np.asarray(resp.outputs, dtype=float)
    siso = y3.ndim == 1
    y3 = y3.reshape(1, 1, -1) if y3.ndim == 1 else y3
    if y3.ndim == 2:  # a single-trace MIMO output (p, N)
        y3 = y3[:, np.newaxis, :]
    p, m = y3.shape[:2]
    if final_output is not None:
        fin = np.broadcast_to(np.asarray(final_output, dtype=float), (p, m))
    elif gains is not None:
        fin = np.asarray(gains, dtype=float).reshape(p, m)
    else:
        fin = y3[:, :, -1]
    out = [
        [_one(t, y3[i, j], float(fin[i, j]), thr, (lo, hi)) for j in range(m)] for i in range(p)
    ]
    return out[0][0] if siso or (p == 1 and m == 1) else out


def _implicit_dcgain(sys: Any) -> float:
    """The steady state G(0) of an implicit model, NaN when it is not a finite real."""
    from ._implicit_margins import dc_value

    v = dc_value(sys)
    real = np.isfinite(v) and abs(v.imag) <= 1e-6 * max(abs(v), 1e-300)
    return float(v.real) if real else math.nan


def _first(mask: Any) -> int | None:
    idx = np.flatnonzero(mask)
    return int(idx[0]) if idx.size else None


def _one(
    t: Any, y: Any, final: float, thr: float, limits: tuple[float, float]
) -> dict[str, float]:
    """control.step_info's definitions on one trace; NaN where a level is never reached."""
    nan = math.nan
    k_peak = int(np.argmax(np.abs(y)))
    res = dict.fromkeys(_KEYS, nan)
    res.update(Peak=float(abs(y[k_peak])), PeakTime=float(t[k_peak]), SteadyStateValue=final)
    if final == 0.0 or not math.isfinite(final):
        return res  # no relative measures
    sgn = math.copysign(1.0, final)
    lo = _first(sgn * (y - limits[0] * final) >= 0)
    hi = _first(sgn * (y - limits[1] * final) >= 0)
    if lo is not None and hi is not None:
        res["RiseTime"] = float(t[hi] - t[lo])
        res["SettlingMin"] = float(min(np.min(y[hi:]), final))
        res["SettlingMax"] = float(max(np.max(y[hi:]), final))
    outside = np.flatnonzero(np.abs(y / final - 1.0) >= thr)
    settled = 0 if outside.size == 0 else int(outside[-1]) + 1
    if settled < t.size:
        res["SettlingTime"] = float(t[settled])
    dy = abs(float(np.max(sgn * y))) - abs(final)
    res["Overshoot"] = float(abs(100.0 * dy / final)) if dy > 0 else 0.0
    y_us = float(y[int(np.argmin(sgn * y))])
    res["Undershoot"] = float(-100.0 * y_us / final) if sgn * y_us < 0 else 0.0
    return res
