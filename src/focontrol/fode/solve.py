"""Entry point of the nonlinear Caputo FODE solvers and their registry.

Book §2.2 (FODEs and their GL solution, spec ch01-03 §1.9–1.12) and §13.3.2
(nonlinear FODEs, spec ch13 §1.11) solve such equations by block diagrams of
fractional operators; here they are solved directly on a uniform grid with
product-integration, predictor-corrector, L1 or GL time steppers whose memory
sums use nested FFT blocks (O(N log^2 N)).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._typing import ArrayLike, FloatArray, RhsFunction
from .._validation import as_float_array, check_option, check_real
from ._base import FodeMethod, _Problem
from .gl import GL
from .l1 import L1
from .pece import PECE
from .product_integration import PITrapz

__all__ = [
    "FodeResult",
    "solve_fode",
]

#: Method names accepted by :func:`solve_fode` and their default instances.
_METHODS: dict[str, Callable[[], FodeMethod]] = {
    "gl": GL,
    "l1": L1,
    "pece": PECE,
    "pi-trapz": PITrapz,
}


@dataclass(frozen=True)
class FodeResult:
    """Solution of a fractional differential equation on a grid.

    Attributes
    ----------
    t : numpy.ndarray, shape (m,)
        Time points (uniform, t[0] is the initial time).
    y : numpy.ndarray, shape (n, m)
        Solution; column k is y(t[k]).
    method : str
        Name of the method used.
    success : bool
        True when the end of the interval was reached.
    message : str
        What happened; on failure, the step and time where it failed (then
        ``t`` and ``y`` hold the steps computed before it).
    nfev : int
        Number of evaluations of the right-hand side.
    """

    t: FloatArray = field(repr=False)
    y: FloatArray = field(repr=False)
    method: str
    success: bool
    message: str
    nfev: int

    def __repr__(self) -> str:
        return (
            f"FodeResult(method={self.method!r}, success={self.success}, "
            f"message={self.message!r}, t.shape={self.t.shape}, y.shape={self.y.shape}, "
            f"nfev={self.nfev})"
        )


def _resolve_method(method: Any) -> FodeMethod:
    if isinstance(method, FodeMethod):
        return method
    if isinstance(method, str):
        key = check_option("method", method.lower(), _METHODS)
        return _METHODS[key]()
    listed = ", ".join(repr(k) for k in sorted(_METHODS))
    raise TypeError(
        f"method must be one of {listed} or a FodeMethod instance; "
        f"got {type(method).__name__}"
    )


def _validate_orders_and_y0(alpha: Any, y0: Any) -> tuple[FloatArray, FloatArray]:
    """Return alpha of shape (n,) and y0 of shape (n, m), m = ceil(max alpha)."""
    a = as_float_array("alpha", alpha, ndim=None)
    if a.ndim > 1:
        raise ValueError(f"alpha must be a scalar or 1-dimensional, got shape {a.shape}")
    if np.any(a <= 0):
        raise ValueError(f"alpha must be > 0, got {a.tolist()}")
    y = as_float_array("y0", y0, ndim=None)
    if y.ndim == 0:
        y = y.reshape(1)
    if y.ndim > 2:
        raise ValueError(f"y0 must be 1- or 2-dimensional, got shape {y.shape}")
    n = y.shape[0]
    if n == 0:
        raise ValueError("y0 must have at least one component, got shape (0,)")
    if a.ndim == 0:
        a = np.full(n, float(a))
    elif a.shape[0] != n:
        raise ValueError(
            f"alpha must be a scalar or have one order per component ({n}), "
            f"got shape {a.shape}"
        )
    m = max(1, math.ceil(float(np.max(a))))
    if y.ndim == 1:
        full = np.zeros((n, m))
        full[:, 0] = y
        return a, full
    if y.shape[1] != m:
        raise ValueError(
            f"y0 must have shape ({n},) or ({n}, {m}) for max alpha = {np.max(a):g}, "
            f"got {y.shape}"
        )
    for i in range(n):
        mi = max(1, math.ceil(float(a[i])))
        if np.any(y[i, mi:] != 0):
            raise ValueError(
                f"y0[{i}, {mi}:] must be 0: component {i} has alpha = {a[i]:g}, "
                f"so only {mi} initial value(s) apply, got {y[i].tolist()}"
            )
    return a, y


def _validate_ensemble(alpha: Any, y0: Any) -> tuple[FloatArray, FloatArray]:
    """Return alpha (n,) and y0 (n, m, k) for ``vectorized=True``."""
    y = as_float_array("y0", y0, ndim=None)
    if y.ndim not in (2, 3) or y.shape[-1] == 0:
        raise ValueError(
            "with vectorized=True, y0 must have shape (n, k) or (n, m, k) "
            f"(k ensemble members), got shape {y.shape}"
        )
    if y.ndim == 2:
        a, first = _validate_orders_and_y0(alpha, y[:, 0])
        full = np.zeros((*first.shape, y.shape[1]))
        full[:, 0, :] = y
        return a, full
    members = [_validate_orders_and_y0(alpha, y[:, :, j])[1] for j in range(y.shape[2])]
    a = _validate_orders_and_y0(alpha, y[:, :, 0])[0]
    return a, np.stack(members, axis=2)


def solve_fode(
    fun: RhsFunction,
    t_span: tuple[float, float],
    y0: ArrayLike,
    alpha: float | ArrayLike,
    *,
    h: float,
    method: str | FodeMethod = "pi-trapz",
    jac: Callable[[float, FloatArray], ArrayLike] | None = None,
    vectorized: bool = False,
) -> FodeResult:
    """Solve a Caputo FODE system D^alpha_i y_i = f_i(t, y).

    Parameters
    ----------
    fun : callable
        ``fun(t, y) -> array of shape (n,)`` (a scalar is accepted for n = 1),
        with y of shape (n,).
    t_span : (float, float)
        Initial and final time, t0 < tf; t0 is the Caputo lower terminal.
    y0 : array_like, shape (n,) or (n, m)
        Initial values y_i(t0); with m = ceil(max alpha) columns, column k
        holds the k-th derivative y_i^(k)(t0) (zero beyond ceil(alpha_i) - 1).
        Shape (n,) means zero initial derivatives.
    alpha : float or array_like, shape (n,)
        Caputo order, one for all components or one per component, > 0.
    h : float
        Largest step, 0 < h <= tf - t0. The grid is uniform with
        N = ceil((tf - t0) / h) steps of (tf - t0) / N, so it ends at tf.
    method : str or FodeMethod, default "pi-trapz"
        ``"pi-trapz"``: implicit product trapezoidal rule with Newton, order 2
        (``PITrapz``); ``"pece"``: fractional Adams–Bashforth–Moulton
        predictor-corrector, explicit, order min(2, 1 + mu alpha)
        (``PECE(corrector_iterations=mu)``); ``"l1"``: implicit L1 scheme,
        0 < alpha < 1, order 2 - alpha (``L1``); ``"gl"``: implicit
        Grünwald–Letnikov, order 1 (``GL``). A method instance sets options.
    jac : callable, optional
        ``jac(t, y) -> (n, n)`` Jacobian df/dy for the implicit methods;
        forward differences when omitted. Ignored by "pece". It is evaluated
        only when the Newton iteration matrix is refreshed (at the first step
        and when the iteration stalls), so it costs nothing per step.
    vectorized : bool, default False
        Solve an ensemble of k problems (initial conditions or parameters) at
        once. ``y0`` then has shape (n, k) (or (n, m, k) with initial
        derivatives), column j holding member j; ``fun(t, y)`` receives y of
        shape (n, k) and returns shape (n, k); ``jac(t, y)`` returns shape
        (n, n, k) (or (n, n) when shared). Each member follows the steps of
        its own solve: "pece" gives the same values to rounding, the
        implicit methods to within their Newton tolerance (a member stops
        iterating when it has converged). The per-step cost of the loop is
        paid once for the whole ensemble. Parameters that differ between
        members are arrays of shape (k,) inside ``fun``. A failure of any
        member stops the whole ensemble at that step.

    Returns
    -------
    FodeResult
        ``t`` (N + 1,), ``y`` (n, N + 1) (``(n, k, N + 1)`` with
        ``vectorized=True``), ``method``, ``success``, ``message``, ``nfev``
        (calls of ``fun``). A Newton failure or a non-finite value of fun
        gives ``success=False`` with the failing step in ``message`` and the
        solution up to the step before it. So does a ``"pece"`` run whose
        step lies outside the method's stability region: when |y| has grown
        far beyond the problem's initial scale while predictor and corrector
        disagree by a sizeable fraction of it (a spurious mode of the
        explicit method, e.g. D^0.4 y = -10 y at h^0.4 * 10 > 1.2), the run
        stops with a message saying so. A solution that genuinely grows and
        is resolved by the grid (D^0.5 y = y) is not affected.

    Raises
    ------
    TypeError
        If ``fun`` or ``jac`` is not callable, or ``method`` has a wrong type.
    ValueError
        If ``t_span``, ``h``, ``alpha`` or ``y0`` are invalid, alpha is outside
        what the method supports, or ``fun`` (``jac``) returns a wrong shape.

    Notes
    -----
    Per step the loop runs only ``fun``, a dot product of fewer than 16
    history terms and the Newton update: the far part of every history sum
    is added in blocks (dense products for short blocks, FFT convolutions
    for long ones). Systems with n <= 8 are stepped on Python floats, so
    the overhead per step is a few microseconds besides ``fun`` itself
    (measured in BENCHMARKS.md); with ``vectorized=True`` it is shared by
    the k members of the ensemble.

    The orders are those for a twice continuously differentiable
    D^alpha y(t) = f(t, y(t)); when it behaves like t^alpha at t0 (e.g.
    y = E_alpha(lambda t^alpha)) the product-integration orders drop to
    1 + alpha. The memory sums use the nested block splitting of Hairer,
    Lubich and Schlichte, each block's effect on later steps being one FFT
    convolution (:func:`focontrol.special.causal_convolve`): O(N log^2 N)
    work and O(nN) memory for N steps, instead of O(N^2).

    References
    ----------
    Book §2.2.1–2.2.2, eqs. (2.24), (2.33)–(2.38) with spec ch01-03 §1.11
    (Caputo initial conditions through the Taylor term) and §4 item 20
    (implicit form of (2.35)); Book §13.3.2 (spec ch13 §1.11).
    K. Diethelm, N. J. Ford, A. D. Freed, Nonlinear Dyn. 29 (2002) 3-22;
    Numer. Algorithms 36 (2004) 31-52. R. Garrappa, "Numerical solution of
    fractional differential equations: a survey and a software tutorial",
    Mathematics 6 (2018) 16. E. Hairer, C. Lubich, M. Schlichte, SIAM J. Sci.
    Stat. Comput. 6 (1985) 532-541.

    Examples
    --------
    >>> res = solve_fode(lambda t, y: -y, (0.0, 1.0), [1.0], 0.5, h=0.01)
    >>> res.success, res.y.shape
    (True, (1, 101))
    >>> round(float(res.y[0, -1]), 3)  # E_0.5(-1) = 0.4276
    0.428
    """
    if not callable(fun):
        raise TypeError(f"fun must be callable, got {type(fun).__name__}")
    if jac is not None and not callable(jac):
        raise TypeError(f"jac must be callable or None, got {type(jac).__name__}")
    if not isinstance(vectorized, (bool, np.bool_)):
        raise TypeError(f"vectorized must be True or False, got {vectorized!r}")
    m = _resolve_method(method)
    span = as_float_array("t_span", t_span)
    if span.shape != (2,):
        raise ValueError(f"t_span must be a pair (t0, tf), got shape {span.shape}")
    t0, tf = float(span[0]), float(span[1])
    if not tf > t0:
        raise ValueError(f"t_span must have tf > t0, got ({t0:g}, {tf:g})")
    width = tf - t0
    step = check_real("h", h, gt=0.0)
    if step > width * (1.0 + 1e-12):
        raise ValueError(f"h must be <= tf - t0 = {width:g}, got {step:g}")
    if vectorized:
        a, y_init = _validate_ensemble(alpha, y0)
    else:
        a, y_init = _validate_orders_and_y0(alpha, y0)
    m._check_alpha(a)
    n_steps = max(1, math.ceil(width / step * (1.0 - 1e-12)))
    prob = _Problem(fun, t0, width / n_steps, n_steps, y_init, a, jac, bool(vectorized))
    out = m._solve(prob)
    k = out.y.shape[1]
    y_out = out.y.reshape(prob.n, prob.k, k) if vectorized else out.y
    return FodeResult(
        t=prob.t[:k].copy(),
        y=y_out,
        method=m.name,
        success=out.success,
        message=out.message,
        nfev=prob.nfev,
    )
