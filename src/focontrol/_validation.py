"""Parameter validation at the public boundary.

Every public focontrol function validates its arguments once, with these
helpers, and passes trusted values to private implementations. One message
shape everywhere: ``"alpha must be > 0, got -0.5"``. A value of the wrong kind
raises ``TypeError``; the right kind with a wrong value raises ``ValueError``.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Iterable
from numbers import Integral, Real
from typing import Any

import numpy as np

from ._typing import ComplexArray, FloatArray

__all__ = [
    "as_complex_array",
    "as_float_array",
    "check_int",
    "check_option",
    "check_real",
    "check_uniform_grid",
]


def _fmt(x: Any) -> str:
    return repr(x) if isinstance(x, str) else str(x)


def check_real(
    name: str,
    x: Any,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    finite: bool = True,
) -> float:
    """Return ``x`` as a float after checking its kind and range.

    Parameters
    ----------
    name : str
        Argument name used in the error message.
    x : object
        Value to check; a real number (bool is rejected).
    gt, ge, lt, le : float, optional
        Strict and non-strict bounds.
    finite : bool, default True
        Reject inf and NaN.

    Returns
    -------
    float
        The checked value.

    Raises
    ------
    TypeError
        If ``x`` is not a real number.
    ValueError
        If ``x`` is out of range or not finite.
    """
    if isinstance(x, bool) or not isinstance(x, (Real, np.floating, np.integer)):
        if isinstance(x, np.ndarray) and x.ndim == 0 and np.isrealobj(x):
            x = x.item()
        else:
            raise TypeError(f"{name} must be a real number, got {type(x).__name__} {_fmt(x)}")
    v = float(x)
    if math.isnan(v) or (finite and math.isinf(v)):
        raise ValueError(f"{name} must be finite, got {v}")
    if gt is not None and not v > gt:
        raise ValueError(f"{name} must be > {gt:g}, got {v:g}")
    if ge is not None and not v >= ge:
        raise ValueError(f"{name} must be >= {ge:g}, got {v:g}")
    if lt is not None and not v < lt:
        raise ValueError(f"{name} must be < {lt:g}, got {v:g}")
    if le is not None and not v <= le:
        raise ValueError(f"{name} must be <= {le:g}, got {v:g}")
    return v


def check_int(name: str, x: Any, *, ge: int | None = None, le: int | None = None) -> int:
    """Return ``x`` as an int (via ``operator.index``); bools and floats are rejected.

    Parameters
    ----------
    name : str
        Argument name used in the error message.
    x : object
        Value to check.
    ge, le : int, optional
        Inclusive bounds.

    Returns
    -------
    int
        The checked value.

    Raises
    ------
    TypeError
        If ``x`` is not an integer.
    ValueError
        If ``x`` is out of range.
    """
    if isinstance(x, bool) or not isinstance(x, (Integral, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(x).__name__} {_fmt(x)}")
    v = operator.index(x)
    if ge is not None and v < ge:
        raise ValueError(f"{name} must be >= {ge}, got {v}")
    if le is not None and v > le:
        raise ValueError(f"{name} must be <= {le}, got {v}")
    return v


def check_option(name: str, x: Any, options: Iterable[str]) -> str:
    """Return ``x`` if it is one of ``options``.

    Parameters
    ----------
    name : str
        Argument name used in the error message.
    x : object
        Value to check.
    options : iterable of str
        Allowed values.

    Returns
    -------
    str
        The checked value.

    Raises
    ------
    TypeError
        If ``x`` is not a string.
    ValueError
        If ``x`` is not among ``options``.
    """
    opts = sorted(options)
    listed = ", ".join(repr(o) for o in opts)
    if not isinstance(x, str):
        raise TypeError(f"{name} must be one of {listed}; got {type(x).__name__} {_fmt(x)}")
    if x not in opts:
        raise ValueError(f"{name} must be one of {listed}; got {x!r}")
    return x


def _numeric_array(name: str, x: Any) -> Any:
    """``np.asarray(x)``; TypeError unless it is a bool/int/float/complex array."""
    try:
        arr = np.asarray(x)
    except Exception as exc:  # pragma: no cover - numpy raises many kinds
        raise TypeError(f"{name} must be array-like, got {type(x).__name__}") from exc
    if arr.dtype == object or arr.dtype.kind not in "biufc":
        raise TypeError(f"{name} must be numeric, got array of dtype {arr.dtype}")
    return arr


def _as_array(name: str, x: Any, dtype: type, ndim: int | None, finite: bool) -> Any:
    arr = _numeric_array(name, x)
    if dtype is float and arr.dtype.kind == "c":
        if np.any(arr.imag != 0):
            raise TypeError(f"{name} must be real, got complex values")
        arr = arr.real
    arr = arr.astype(dtype, copy=False)
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {arr.shape}")
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must contain only finite values")
    return arr


def as_float_array(name: str, x: Any, *, ndim: int | None = 1, finite: bool = True) -> FloatArray:
    """Return ``x`` as a float64 array of the given dimension.

    Parameters
    ----------
    name : str
        Argument name used in the error message.
    x : array_like
        Real values.
    ndim : int or None, default 1
        Required number of dimensions; None accepts any.
    finite : bool, default True
        Reject inf and NaN.

    Returns
    -------
    numpy.ndarray
        float64 array.

    Raises
    ------
    TypeError
        If ``x`` is not numeric or has non-zero imaginary parts.
    ValueError
        If the dimension is wrong or a value is not finite.
    """
    out: FloatArray = _as_array(name, x, float, ndim, finite)
    return out


def as_complex_array(
    name: str, x: Any, *, ndim: int | None = 1, finite: bool = True
) -> ComplexArray:
    """Return ``x`` as a complex128 array of the given dimension.

    Parameters
    ----------
    name : str
        Argument name used in the error message.
    x : array_like
        Real or complex values.
    ndim : int or None, default 1
        Required number of dimensions; None accepts any.
    finite : bool, default True
        Reject inf and NaN.

    Returns
    -------
    numpy.ndarray
        complex128 array.

    Raises
    ------
    TypeError
        If ``x`` is not numeric.
    ValueError
        If the dimension is wrong or a value is not finite.
    """
    out: ComplexArray = _as_array(name, x, complex, ndim, finite)
    return out


def check_uniform_grid(name: str, t: Any, *, rtol: float = 1e-9) -> tuple[FloatArray, float]:
    """Check that ``t`` is a uniform grid starting at 0 and return ``(t, h)``.

    Parameters
    ----------
    name : str
        Argument name used in the error message.
    t : array_like
        Time points t_k = k*h (see docs/conventions.md, time grids).
    rtol : float, default 1e-9
        Relative tolerance on the spacing.

    Returns
    -------
    t : numpy.ndarray
        The grid as float64.
    h : float
        The step.

    Raises
    ------
    ValueError
        If ``t`` has fewer than two points, does not start at 0 or is not uniform.
    """
    arr = as_float_array(name, t)
    if arr.size < 2:
        raise ValueError(f"{name} must have at least 2 points, got {arr.size}")
    h = float(arr[1] - arr[0])
    if not h > 0:
        raise ValueError(f"{name} must be increasing, got step {h:g}")
    if abs(arr[0]) > rtol * h:
        raise ValueError(f"{name} must start at 0, got {arr[0]:g}")
    k = np.arange(arr.size)
    if np.max(np.abs(arr - k * h)) > rtol * max(1.0, float(arr[-1])) + 1e-12 * h * arr.size:
        raise ValueError(f"{name} must be uniformly spaced with step {h:g}")
    return arr, h
