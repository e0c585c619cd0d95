"""FO operators, nonlinear elements and sampled plants as python-control blocks (Book §13.3).

Book §13.3 simulates nonlinear fractional-order systems as block diagrams
(Simulink with the ``fo_diff`` operator block, §13.3.1, and loops closed
through nonlinear elements, §13.3.2). Here the blocks are discrete-time
:class:`control.NonlinearIOSystem` objects with named signals, so a diagram
is composed with :func:`control.interconnect` (signals connected by name)
and run with :func:`control.input_output_response`; focontrol has no
block-diagram engine of its own.

* :func:`fo_block` -- s^alpha, an FOTF or any :class:`DiscreteFilter` from
  :func:`focontrol.discretize` (FIR: the last M inputs are the state; IIR:
  a state-space realization).
* Static nonlinearities (``dt=None``, usable in any diagram):
  :func:`saturation`, :func:`dead_zone`, :func:`quantizer`.
* Stateful nonlinearities (discrete, period ``dt``): :func:`backlash`
  (play / hysteresis), :func:`relay` (with hysteresis), and
  :func:`unit_delay` (one-sample computation delay; also the discrete
  analogue of the low-pass filter Book §13.3.1 appends to break algebraic
  loops).
* :func:`sampled_plant` -- a continuous nonlinear ODE dx/dt = f(t, x, u)
  advanced over each sample by fixed-step RK4 sub-steps with the input held
  (zero-order hold); its output depends on the state only, so it breaks
  algebraic loops. A non-finite or exploding state raises
  :class:`~focontrol.NumericalError` with the time of divergence.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .._errors import NumericalError
from .._typing import FloatArray
from .._validation import check_int, check_option, check_real

__all__ = [
    "backlash",
    "dead_zone",
    "fo_block",
    "quantizer",
    "relay",
    "sampled_plant",
    "saturation",
    "unit_delay",
]

#: |state| above which a sampled plant is declared divergent
DIVERGENCE_LIMIT = 1e12


def _signal_list(name: str, spec: str | Sequence[str], n: int | None = None) -> list[str]:
    names = [spec] if isinstance(spec, str) else [str(s) for s in spec]
    if not names or any(not s for s in names):
        raise ValueError(f"{name} must be a non-empty signal name or list of names, got {spec!r}")
    if n is not None and len(names) != n:
        raise ValueError(f"{name} must name {n} signal(s), got {len(names)}: {names!r}")
    return names


def _dt(name: str, dt: Any) -> float:
    return check_real(name, dt, gt=0.0)


def _siso_block(
    updfcn: Callable[[float, FloatArray, FloatArray, Any], FloatArray] | None,
    outfcn: Callable[[float, FloatArray, FloatArray, Any], FloatArray],
    inputs: str,
    outputs: str,
    name: str | None,
    *,
    states: int | list[str] | None = None,
    dt: float | None = None,
) -> Any:
    """One-input, one-output ``control.nlsys`` block with validated signal names.

    Without ``updfcn`` and ``dt`` it is a memoryless block (``dt=None``: fits
    continuous and discrete diagrams).
    """
    import control

    return control.nlsys(
        updfcn,
        outfcn,
        inputs=_signal_list("inputs", inputs, 1),
        outputs=_signal_list("outputs", outputs, 1),
        states=states,
        dt=dt,
        name=name,
    )


def _shift_in(m: int) -> Callable[[float, FloatArray, FloatArray, Any], FloatArray]:
    """State update of an m-sample shift register: x_0 <- u, x_j <- x_{j-1}."""

    def upd(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
        out = np.empty(m)
        out[0] = u[0]
        out[1:] = x[:-1]
        return out

    return upd


def _filter_of(op: Any, dt: float | None, method: str, memory: float | None, N: int | None) -> Any:
    from ..approx.discrete_filter import DiscreteFilter
    from ..approx.discretize import discretize

    if isinstance(op, DiscreteFilter):
        if dt is not None and abs(op.dt - dt) > 1e-12 * dt:
            raise ValueError(f"dt must equal the filter's sampling period {op.dt:g}, got {dt:g}")
        return op
    if dt is None:
        raise ValueError("dt must be given when op is an order or an FOTF, got None")
    opts: dict[str, Any] = {}
    if memory is not None:
        opts["memory"] = memory
    if N is not None:
        opts["N"] = N
    return discretize(op, dt, method=method, **opts)


def fo_block(
    op: Any,
    dt: float | None = None,
    *,
    method: str = "sts",
    memory: float | None = None,
    N: int | None = None,
    inputs: str = "u",
    outputs: str = "y",
    name: str | None = None,
) -> Any:
    """FO operator or FOTF as a discrete python-control block.

    Parameters
    ----------
    op : float, FOTF or DiscreteFilter
        Order alpha of s^alpha (alpha > 0 derivative, alpha < 0 integral),
        an FOTF, or an already discretized filter.
    dt : float, optional
        Sampling period in seconds, dt > 0; required unless ``op`` is a
        DiscreteFilter (then it must match the filter's period).
    method : str, default "sts"
        Any :func:`focontrol.discretize` method (default: the paper's
        sampling-time-scaling FIR, eqs. (33)-(34)).
    memory : float, optional
        FIR memory length L in seconds (paper eq. (32)); L >= dt.
    N : int, optional
        FIR past samples or IIR order, passed to :func:`discretize`.
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name (python-control generates one if None).

    Returns
    -------
    control.NonlinearIOSystem
        Discrete-time SISO block y_k = sum_j b_j u_{k-j} - sum_i a_i y_{k-i},
        with direct feedthrough b_0.

    Raises
    ------
    ValueError
        If dt is missing or does not match the filter, or the
        discretization rejects ``op`` or its options.

    Notes
    -----
    FIR filters keep the last M inputs as the state (one shift and one dot
    product per sample, O(M)); IIR filters use the controllable-canonical
    realization of ``scipy.signal.tf2ss`` (O(n^2) per sample). The block's
    output equals ``filter.lfilter`` on the same samples. The feedthrough
    b_0 means a loop through this block needs a strictly proper element
    (a :func:`sampled_plant` or :func:`unit_delay`) to avoid an algebraic
    loop.

    References
    ----------
    Book §13.3.1 (fractional-order operator block); the paper eqs.
    (21)-(24), (33)-(34) with docs/errata.md P-14-P-16.

    Examples
    --------
    >>> blk = fo_block(0.5, 0.001, memory=0.1, inputs="e", outputs="d")
    >>> blk.nstates
    100
    """
    import scipy.signal as ssig
    if N is not None:
        check_int("N", N, ge=1)
    filt = _filter_of(op, None if dt is None else _dt("dt", dt), method, memory, N)
    b = np.asarray(filt.b, dtype=float)
    a = np.asarray(filt.a, dtype=float)
    period = float(filt.dt)
    if filt.is_fir:
        m = b.size - 1
        b0 = float(b[0])
        tail = b[1:].copy()
        if m == 0:
            return _siso_block(
                None, lambda t, x, u, p: np.array([b0 * u[0]]), inputs, outputs, name, dt=period
            )

        def out_fir(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
            return np.array([b0 * u[0] + float(tail @ x)])

        return _siso_block(
            _shift_in(m),
            out_fir,
            inputs,
            outputs,
            name,
            states=[f"u[k-{j}]" for j in range(1, m + 1)],
            dt=period,
        )
    n = max(a.size, b.size)
    bb = np.concatenate([b, np.zeros(n - b.size)])
    aa = np.concatenate([a, np.zeros(n - a.size)])
    A, B, C, D = ssig.tf2ss(bb, aa)
    A = np.asarray(A, dtype=float)
    Bv = np.asarray(B, dtype=float)[:, 0]
    Cv = np.asarray(C, dtype=float)[0]
    d0 = float(np.asarray(D)[0, 0])

    def upd_iir(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
        out: FloatArray = A @ x + Bv * u[0]
        return out

    def out_iir(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
        return np.array([float(Cv @ x) + d0 * u[0]])

    return _siso_block(
        upd_iir,
        out_iir,
        inputs,
        outputs,
        name,
        states=A.shape[0],
        dt=period,
    )


def saturation(
    lower: float,
    upper: float,
    *,
    inputs: str = "u",
    outputs: str = "y",
    name: str | None = None,
) -> Any:
    """Saturation y = min(max(u, lower), upper) as a static block.

    Parameters
    ----------
    lower, upper : float
        Limits, lower < upper (either may be infinite).
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Static block (no state, ``dt=None``: fits continuous and discrete
        diagrams).

    Raises
    ------
    ValueError
        If lower >= upper or a limit is NaN.

    Notes
    -----
    O(1) per evaluation.

    References
    ----------
    Book §13.3.2 (nonlinear elements in FO block diagrams), §13.4
    (actuator limits |u| <= u_max).

    Examples
    --------
    >>> sat = saturation(-3.84, 3.84, inputs="v", outputs="T_m")
    """
    lo = check_real("lower", lower, finite=False)
    hi = check_real("upper", upper, finite=False)
    if not lo < hi:
        raise ValueError(f"lower must be < upper, got lower={lo:g}, upper={hi:g}")
    return _siso_block(
        None, lambda t, x, u, p: np.array([min(max(float(u[0]), lo), hi)]), inputs, outputs, name
    )


def dead_zone(
    width: float,
    *,
    inputs: str = "u",
    outputs: str = "y",
    name: str | None = None,
) -> Any:
    """Dead zone of half-width ``width`` as a static block.

    Parameters
    ----------
    width : float
        Half-width delta >= 0: y = 0 for |u| <= delta, y = u - delta sign(u)
        outside (the paper's gear backlash band [-delta, +delta], §5.2).
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Static block (``dt=None``).

    Raises
    ------
    ValueError
        If width < 0.

    Notes
    -----
    O(1) per evaluation; continuous and slope 1 outside the band.

    References
    ----------
    The paper §5.2, Fig. 11 (dead-zone model of the gear backlash);
    Book §13.3.2.
    """
    d = check_real("width", width, ge=0.0)

    def out(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
        v = float(u[0])
        return np.array([v - d if v > d else v + d if v < -d else 0.0])

    return _siso_block(None, out, inputs, outputs, name)


def quantizer(
    step: float,
    *,
    mode: str = "round",
    inputs: str = "u",
    outputs: str = "y",
    name: str | None = None,
) -> Any:
    """Uniform quantizer (encoder counts, DA/AD converters) as a static block.

    Parameters
    ----------
    step : float
        Quantization step q > 0 (e.g. 2 pi / 8000 rad for an 8000
        pulse/rev encoder).
    mode : {"round", "floor"}, default "round"
        y = q round(u/q) (converter) or q floor(u/q) (a counter that
        registers completed pulses).
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Static block (``dt=None``).

    Raises
    ------
    ValueError
        If step <= 0 or mode is unknown.

    Notes
    -----
    O(1) per evaluation; error in [-q/2, q/2] ("round") or [0, q) ("floor").

    References
    ----------
    The paper §5.5 (two 8000 pulse/rev encoders as speed sensors);
    docs/errata.md P-19.
    """
    q = check_real("step", step, gt=0.0)
    fn = math.floor if check_option("mode", mode, ("floor", "round")) == "floor" else round
    return _siso_block(
        None, lambda t, x, u, p: np.array([q * fn(float(u[0]) / q)]), inputs, outputs, name
    )


def backlash(
    width: float,
    dt: float,
    *,
    inputs: str = "u",
    outputs: str = "y",
    name: str | None = None,
) -> Any:
    """Backlash (play) element: output follows the input after a gap.

    Parameters
    ----------
    width : float
        Total play w >= 0: the output stays put while the input moves
        inside [y - w/2, y + w/2] and is dragged along outside it.
    dt : float
        Sampling period in seconds, dt > 0.
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete block with one state (the last output, 0 unless the
        simulation's ``initial_state`` says otherwise);
        y_k = min(max(y_{k-1}, u_k - w/2), u_k + w/2).

    Raises
    ------
    ValueError
        If width < 0 or dt <= 0.

    Notes
    -----
    O(1) per sample. With w = 0 it is the identity. This is the
    position-type backlash (hysteresis) of a gear train seen from the
    driven side; the paper's torque model (a spring acting through a dead
    zone) is :func:`dead_zone` or the plant of
    :func:`focontrol.cases.torsional_three_inertia`.

    References
    ----------
    Book §13.3.2 (nonlinear elements in block diagrams); the paper §5.2.
    """
    w = check_real("width", width, ge=0.0)
    half = 0.5 * w
    period = _dt("dt", dt)

    def out(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
        v = float(u[0])
        return np.array([min(max(float(x[0]), v - half), v + half)])

    return _siso_block(
        lambda t, x, u, p: out(t, x, u, p),
        out,
        inputs,
        outputs,
        name,
        states=["y_prev"],
        dt=period,
    )


def relay(
    on: float,
    off: float,
    dt: float,
    *,
    upper: float = 0.0,
    lower: float = 0.0,
    inputs: str = "u",
    outputs: str = "y",
    name: str | None = None,
) -> Any:
    """Relay with hysteresis: switches on above ``upper``, off below ``lower``.

    Parameters
    ----------
    on, off : float
        Output values in the on and off states.
    dt : float
        Sampling period in seconds, dt > 0.
    upper, lower : float, default 0.0
        Switching thresholds, lower <= upper (equal: an ideal relay).
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete block with one state (1.0 on, 0.0 off; off unless the
        simulation's ``initial_state`` says otherwise).

    Raises
    ------
    ValueError
        If lower > upper or dt <= 0.

    Notes
    -----
    O(1) per sample. u >= upper switches on, u <= lower switches off, in
    between the state is kept (with lower = upper = 0: on for u >= 0).

    References
    ----------
    Book §9.2, eqs. (9.4)-(9.5) (relay test with hysteresis); Book §13.3.2.
    """
    hi_v = check_real("on", on)
    lo_v = check_real("off", off)
    up = check_real("upper", upper)
    lw = check_real("lower", lower)
    if not lw <= up:
        raise ValueError(f"lower must be <= upper, got lower={lw:g}, upper={up:g}")
    period = _dt("dt", dt)

    def state(x: FloatArray, u: FloatArray) -> float:
        v = float(u[0])
        if v >= up:
            return 1.0
        if v <= lw:
            return 0.0
        return float(x[0])

    return _siso_block(
        lambda t, x, u, p: np.array([state(x, u)]),
        lambda t, x, u, p: np.array([hi_v if state(x, u) > 0.5 else lo_v]),
        inputs,
        outputs,
        name,
        states=["on"],
        dt=period,
    )


def unit_delay(
    dt: float,
    *,
    samples: int = 1,
    inputs: str = "u",
    outputs: str = "y",
    name: str | None = None,
) -> Any:
    """Delay of ``samples`` sampling periods, y_k = u_{k-samples}.

    Parameters
    ----------
    dt : float
        Sampling period in seconds, dt > 0.
    samples : int, default 1
        Number of periods, >= 1 (one-sample computation delay by default).
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete block without feedthrough (breaks algebraic loops).

    Raises
    ------
    ValueError
        If dt <= 0 or samples < 1.

    Notes
    -----
    O(samples) per step (a shift register).

    References
    ----------
    Book §13.3.1 (a low-pass element appended to avoid algebraic loops);
    the paper §5.4 (one-sample computation delay of the digital loop).
    """
    period = _dt("dt", dt)
    n = check_int("samples", samples, ge=1)

    return _siso_block(
        _shift_in(n),
        lambda t, x, u, p: np.array([x[-1]]),
        inputs,
        outputs,
        name,
        states=n,
        dt=period,
    )


def rk4_hold(
    rhs: Callable[[float, FloatArray, FloatArray], FloatArray],
    t: float,
    x: FloatArray,
    u: FloatArray,
    dt: float,
    substeps: int,
) -> FloatArray:
    """Advance dx/dt = rhs(t, x, u) over [t, t + dt] by RK4, u held."""
    h = dt / substeps
    y = np.array(x, dtype=float)
    tt = t
    for _ in range(substeps):
        k1 = rhs(tt, y, u)
        k2 = rhs(tt + 0.5 * h, y + 0.5 * h * k1, u)
        k3 = rhs(tt + 0.5 * h, y + 0.5 * h * k2, u)
        k4 = rhs(tt + h, y + h * k3, u)
        y = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        tt += h
    return y


def check_finite_state(x: FloatArray, t: float, what: str, limit: float = DIVERGENCE_LIMIT) -> None:
    """Raise NumericalError naming the time if x is non-finite or beyond ``limit``."""
    with np.errstate(invalid="ignore", over="ignore"):
        bad = not (np.all(np.isfinite(x)) and float(np.max(np.abs(x), initial=0.0)) <= limit)
    if bad:
        raise NumericalError(
            f"{what} diverged at t = {t:.6g} s (state non-finite or beyond {limit:g}); "
            "the closed loop is unstable or the sub-step is too coarse"
        )


def sampled_plant(
    rhs: Callable[[float, FloatArray, FloatArray], FloatArray],
    dt: float,
    *,
    states: int | Sequence[str],
    inputs: str | Sequence[str],
    outputs: str | Sequence[str],
    output: Callable[[float, FloatArray], FloatArray] | None = None,
    substeps: int = 10,
    name: str | None = None,
    divergence_limit: float = DIVERGENCE_LIMIT,
) -> Any:
    """Continuous nonlinear plant sampled with a zero-order hold.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, x, u) -> dx/dt`` (arrays of shape (n,), (m,) -> (n,)).
    dt : float
        Sampling period in seconds, dt > 0.
    states : int or sequence of str
        Number of states or their names.
    inputs, outputs : str or sequence of str
        Signal names.
    output : callable, optional
        ``output(t, x) -> y``; default y = x (then ``outputs`` must name
        every state).
    substeps : int, default 10
        RK4 steps per sampling period, >= 1.
    name : str, optional
        Block name.
    divergence_limit : float, default 1e12
        A state beyond this magnitude (or non-finite) raises.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete block: x_{k+1} = Phi_dt(x_k; u_k) (RK4, u held over the
        period), y_k = output(t_k, x_k), no feedthrough.

    Raises
    ------
    ValueError
        If dt <= 0, substeps < 1 or the signal lists do not fit.
    focontrol.NumericalError
        (during the simulation) If the state diverges; the message names
        the time.

    Notes
    -----
    Fixed-step RK4, global error O((dt/substeps)^4) for smooth right-hand
    sides; non-smooth ones (dead zones, Coulomb friction) reduce the order
    at the switching instants. Cost: 4 * substeps evaluations of rhs per
    sample.

    References
    ----------
    Book §13.3 (block-diagram simulation of nonlinear systems); the paper
    §5.2 (the sampled torsional plant, T = 1 ms).

    Examples
    --------
    >>> import numpy as np
    >>> p = sampled_plant(lambda t, x, u: -x + u, 0.01, states=1,
    ...                   inputs="u", outputs="y")
    >>> p.nstates
    1
    """
    import control

    period = _dt("dt", dt)
    n_sub = check_int("substeps", substeps, ge=1)
    lim = check_real("divergence_limit", divergence_limit, gt=0.0)
    if isinstance(states, int):
        n = check_int("states", states, ge=1)
        state_spec: int | list[str] = n
    else:
        state_spec = _signal_list("states", states)
        n = len(state_spec)
    in_names = _signal_list("inputs", inputs)
    out_names = _signal_list("outputs", outputs, None if output is not None else n)
    label = name or "sampled plant"

    def upd(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
        xn = rk4_hold(rhs, float(t), np.asarray(x, dtype=float), np.asarray(u), period, n_sub)
        check_finite_state(xn, float(t) + period, label, lim)
        return xn

    if output is None:

        def out(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
            return np.asarray(x, dtype=float)

    else:
        g = output

        def out(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
            return np.atleast_1d(np.asarray(g(float(t), np.asarray(x, dtype=float)), dtype=float))

    return control.nlsys(
        upd,
        out,
        inputs=in_names,
        outputs=out_names,
        states=state_spec,
        dt=period,
        name=name,
    )
