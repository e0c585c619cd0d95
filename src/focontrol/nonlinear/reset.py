"""Reset integrators: Clegg, generalized and fractional (Book §11.3).

Three devices that integrate their input and are reset when the input
crosses zero:

* the Clegg integrator (Book §11.3.2): y = integral of x since the last
  zero crossing of x; describing function (11.42)-(11.43),
  N = 4/(pi w) (1 - j pi/4), |N| = 1.6190/w, arg N = -38.15 deg;
* the generalized reset integrator (Book §11.3.3, (11.44)-(11.45)) with a
  phase lag tunable from 0 to 51.76 deg for theta in (-pi/2, pi/2)
  (docs/errata.md, E11.8);
* the fractional reset integrator (Book §11.3.4): I^alpha x re-referenced
  to zero at each zero crossing, output (11.48) and describing function
  (11.49)-(11.50) as corrected in docs/errata.md, E11.9-E11.10.

Each is a discrete ``focontrol.sim``-style block
(:class:`control.NonlinearIOSystem`, signals by name). Between two samples
the input is the quadratic through the last three samples; the zero
crossing is the root of that quadratic inside the step (closed form, so the
reset instant is exact for the interpolant: error O(dt^3) for a smooth
input), and the integral up to and after the crossing is the exact integral
of the quadratic (global error O(dt^3)). :func:`reset_response` runs the
same step on an array, and :func:`describing_function` measures the first
harmonic of the simulated periodic response.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._typing import FloatArray
from .._validation import check_int, check_option, check_real

__all__ = [
    "GRI_MAX_LAG_DEG",
    "GRI_MAX_LAG_THETA",
    "ResetResponse",
    "clegg_df",
    "clegg_integrator",
    "describing_function",
    "fractional_reset_df",
    "fractional_reset_integrator",
    "generalized_reset_df",
    "generalized_reset_integrator",
    "reset_response",
]

#: theta of the generalized reset integrator with the largest lag, -arcsin(pi/4)
GRI_MAX_LAG_THETA = -math.asin(math.pi / 4.0)
#: its lag in degrees (51.76), from (11.45)
GRI_MAX_LAG_DEG = -math.degrees(
    math.atan2(
        -(math.pi / 4) * math.cos(GRI_MAX_LAG_THETA),
        1 + (math.pi / 4) * math.sin(GRI_MAX_LAG_THETA),
    )
)

_KINDS = ("clegg", "generalized", "fractional")
# state layout shared by the three devices
_C, _U1, _U0, _N, _TR, _TRP, _H, _SIG, _NRES, _Z1, _Z0, _ZR = range(12)
_HEAD = 12
_STATE_NAMES = [
    "c",
    "u_prev",
    "u_prev2",
    "n",
    "t_reset",
    "t_reset_prev",
    "h",
    "sigma",
    "n_resets",
    "z_prev",
    "z_prev2",
    "z_reset",
]


def _omega(omega: Any) -> float:
    return check_real("omega", omega, gt=0.0)


def _theta(theta: Any) -> float:
    th = check_real("theta", theta)
    if not -math.pi / 2 < th < math.pi / 2:
        raise ValueError(f"theta must lie in (-pi/2, pi/2) (Book (11.44)), got {th:g}")
    return th


def _alpha(alpha: Any) -> float:
    return check_real("alpha", alpha, gt=0.0, lt=2.0)


def clegg_df(omega: float) -> complex:
    """Describing function of the Clegg integrator, Book (11.42).

    Parameters
    ----------
    omega : float
        Input frequency in rad/s, > 0.

    Returns
    -------
    complex
        N = 4/(pi omega) (1 - j pi/4): |N| = sqrt(1 + (4/pi)^2)/omega
        = 1.6190/omega, arg N = -arctan(pi/4) = -38.15 deg, independent of
        the amplitude.

    Raises
    ------
    ValueError
        If omega <= 0.

    References
    ----------
    Book §11.3.2, eqs. (11.41)-(11.43); J. C. Clegg, AIEE Trans. 77 (1958).
    """
    w = _omega(omega)
    return complex(4.0 / (math.pi * w) * (1.0 - 1j * math.pi / 4.0))


def generalized_reset_df(omega: float, theta: float) -> complex:
    """Describing function of the generalized reset integrator, Book (11.45).

    Parameters
    ----------
    omega : float
        Input frequency in rad/s, > 0.
    theta : float
        Phase parameter of (11.44), -pi/2 < theta < pi/2.

    Returns
    -------
    complex
        N = 4/(pi omega) (1 - j (pi/4) e^{j theta}). The lag -arg N runs from
        0 deg (theta -> +-pi/2) to 51.76 deg at theta = -arcsin(pi/4)
        (:data:`GRI_MAX_LAG_THETA`); theta = 0 is the Clegg integrator.

    Raises
    ------
    ValueError
        If omega <= 0 or theta is outside (-pi/2, pi/2).

    References
    ----------
    Book §11.3.3, eqs. (11.44)-(11.45), Fig. 11.16, with docs/errata.md,
    E11.8 (the range of the lag).
    """
    w = _omega(omega)
    th = _theta(theta)
    return complex(
        4.0 / (math.pi * w) * (1.0 - 1j * (math.pi / 4.0) * complex(math.cos(th), math.sin(th)))
    )


def fractional_reset_df(omega: float, alpha: float) -> complex:
    """Describing function of the fractional reset integrator, Book (11.49).

    Parameters
    ----------
    omega : float
        Input frequency in rad/s, > 0.
    alpha : float
        Integration order, 0 < alpha < 2 (the book plots [0, 1.5]).

    Returns
    -------
    complex
        N = 4/(pi omega^alpha) [sin(alpha pi/2) + (pi/4) e^{-j alpha pi/2}].
        Its argument is minus (11.50): -arctan((pi/4)/(1 + (pi/4)
        cot(alpha pi/2))), a lag of 38.15 deg at alpha = 1 (Clegg) and
        74.72 deg at alpha = 1.5; the magnitude falls by 20 alpha dB/dec.

    Raises
    ------
    ValueError
        If omega <= 0 or alpha is outside (0, 2).

    References
    ----------
    Book §11.3.4, eqs. (11.46)-(11.50), with docs/errata.md, E11.9-E11.10.
    """
    w = _omega(omega)
    a = _alpha(alpha)
    h = a * math.pi / 2.0
    return complex(
        4.0
        / (math.pi * w**a)
        * (math.sin(h) + (math.pi / 4.0) * complex(math.cos(h), -math.sin(h)))
    )


# --------------------------------------------------------------------- stepping


def _interpolant(now: float, last: float, before: float, n: int) -> tuple[float, float]:
    """(b, c) of p(s) = last + b s + c s^2 through the samples at s = -1, 0, 1.

    With fewer than three samples (n < 2) the line through the last two.
    """
    if n >= 2:
        return 0.5 * (now - before), 0.5 * (now - 2.0 * last + before)
    return now - last, 0.0


def _crossing(u1: float, b: float, cc: float, u2: float) -> float:
    """Root in (0, 1] of u1 + b s + cc s^2 (u1 and u2 = p(1) of opposite sign)."""
    s_lin = u1 / (u1 - u2)
    if abs(cc) <= 1e-12 * (abs(b) + abs(u1)):
        return s_lin
    disc = b * b - 4.0 * cc * u1
    if disc < 0.0:
        return s_lin
    q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    roots = [
        r
        for r in ((q / cc) if cc else math.inf, (u1 / q) if q else math.inf)
        if -1e-9 <= r <= 1 + 1e-9
    ]
    if not roots:
        return s_lin
    return min(max(min(roots, key=lambda r: abs(r - s_lin)), 0.0), 1.0)


class _Device:
    """One step of a reset device: (t_k, state_k, u_k) -> (state_{k+1}, y_k)."""

    def __init__(
        self,
        kind: str,
        dt: float,
        theta: float,
        filt: tuple[FloatArray, FloatArray, FloatArray, float] | None,
    ) -> None:
        self.kind = kind
        self.dt = dt
        self.cos_th = math.cos(theta)
        self.sin_th = math.sin(theta)
        self.filt = filt
        self.nf = 0 if filt is None else filt[0].shape[0]

    @property
    def nstates(self) -> int:
        return _HEAD + self.nf

    def initial(self) -> FloatArray:
        x = np.zeros(self.nstates)
        x[_TR] = x[_TRP] = 0.0
        return x

    def step(self, t: float, x: FloatArray, u: float) -> tuple[FloatArray, float]:
        dt = self.dt
        xn = np.array(x, dtype=float)
        u1, u0, n = float(x[_U1]), float(x[_U0]), round(float(x[_N]))
        c = float(x[_C])
        crossed = False
        s = 1.0
        if n >= 1:
            b, cc = _interpolant(u, u1, u0, n)

            def integ(sv: float) -> float:
                return dt * sv * (u1 + sv * (0.5 * b + sv * cc / 3.0))

            crossed = (u1 > 0.0 and u <= 0.0) or (u1 < 0.0 and u >= 0.0)
            if crossed:
                s = _crossing(u1, b, cc, u)
                at = c + integ(s)
                c = integ(1.0) - integ(s)
                xn[_TRP] = x[_TR]
                xn[_TR] = t - dt + s * dt
                xn[_H] = abs(at)
                xn[_NRES] = min(float(x[_NRES]) + 1.0, 2.0)
            else:
                c = c + integ(1.0)
        sig = float(x[_SIG])
        if u != 0.0 and (crossed or sig == 0.0):
            sig = math.copysign(1.0, u)
        elif crossed:
            sig = -sig
        xn[_SIG] = sig
        xn[_C] = c
        xn[_U0], xn[_U1], xn[_N] = u1, u, min(n + 1, 2)
        if self.kind == "clegg":
            y = c
        elif self.kind == "generalized":
            y = self.cos_th * c + (1.0 - self.cos_th) * 0.5 * float(xn[_H]) * sig
            if xn[_NRES] >= 2:
                half = float(xn[_TR] - xn[_TRP])
                y += self.sin_th * half / math.pi * u
        else:
            assert self.filt is not None
            A, B, C, D = self.filt
            xf = x[_HEAD:]
            z = float(C @ xf) + float(D) * u
            zr = float(x[_ZR])
            if crossed:
                z1 = float(x[_Z1])
                bz, cz = _interpolant(z, z1, float(x[_Z0]), n)
                zr = z1 + s * (bz + s * cz)
            xn[_ZR] = zr
            xn[_Z0], xn[_Z1] = x[_Z1], z
            xn[_HEAD:] = A @ xf + B * u
            y = z - zr
        return xn, y


def _fractional_filter(
    alpha: float, dt: float, wb: float, wh: float, N: int
) -> tuple[FloatArray, FloatArray, FloatArray, float]:
    from ._ops import oustaloup_tustin_ss

    return oustaloup_tustin_ss(-alpha, dt, wb, wh, N)


def _device(kind: str, dt: Any, theta: Any, alpha: Any, band: tuple[Any, Any], N: Any) -> _Device:
    k = check_option("kind", kind, _KINDS)
    period = check_real("dt", dt, gt=0.0)
    th = _theta(theta) if k == "generalized" else 0.0
    filt = None
    if k == "fractional":
        a = _alpha(alpha)
        wb = check_real("wb", band[0], gt=0.0)
        wh = check_real("wh", band[1], gt=0.0)
        if not wb < wh:
            raise ValueError(f"wb must be < wh, got wb={wb:g}, wh={wh:g}")
        if not wh < math.pi / period:
            raise ValueError(
                f"wh must be below the Nyquist frequency pi/dt = {math.pi / period:g}, got {wh:g}"
            )
        filt = _fractional_filter(a, period, wb, wh, check_int("N", N, ge=1))
    return _Device(k, period, th, filt)


def _block(dev: _Device, inputs: str, outputs: str, name: str | None) -> Any:
    from ..sim.blocks import _siso_block

    def upd(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
        return dev.step(float(t), x, float(u[0]))[0]

    def out(t: float, x: FloatArray, u: FloatArray, p: Any) -> FloatArray:
        return np.array([dev.step(float(t), x, float(u[0]))[1]])

    states = _STATE_NAMES + [f"xf[{i}]" for i in range(dev.nf)]
    return _siso_block(upd, out, inputs, outputs, name, states=states, dt=dev.dt)


def clegg_integrator(
    dt: float, *, inputs: str = "u", outputs: str = "y", name: str | None = None
) -> Any:
    """Clegg integrator as a discrete python-control block, Book §11.3.2.

    Parameters
    ----------
    dt : float
        Sampling period in seconds, dt > 0.
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete block, y_k = integral of u from the last zero crossing of u
        to t_k (0 before the first sample), with direct feedthrough. Start
        it from the zero state (the default ``initial_state``). The state
        named ``t_reset`` holds the last reset instant.

    Raises
    ------
    ValueError
        If dt <= 0.

    Notes
    -----
    Between samples u is the quadratic through the last three samples; the
    crossing is its root in the step (closed form) and the integral is
    exact for it: reset instants and output have error O(dt^3) for a smooth
    input. O(1) per sample.

    References
    ----------
    Book §11.3.2, Fig. 11.13, eq. (11.41); J. C. Clegg, AIEE Trans. 77 (1958).
    """
    return _block(_device("clegg", dt, 0.0, 1.0, (1.0, 2.0), 1), inputs, outputs, name)


def generalized_reset_integrator(
    theta: float, dt: float, *, inputs: str = "u", outputs: str = "y", name: str | None = None
) -> Any:
    """Generalized reset integrator with tunable lag, Book §11.3.3.

    Parameters
    ----------
    theta : float
        Phase parameter of (11.44), -pi/2 < theta < pi/2 (0: Clegg).
    dt : float
        Sampling period in seconds, dt > 0.
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete block with direct feedthrough,
        y = cos(theta) c + sin(theta) (T_h/pi) u + (1 - cos(theta)) (H/2) sgn,
        where c is the Clegg output, T_h the duration of the last
        half-wave, H the magnitude of c at the last reset and sgn the sign
        of the current half-wave. For u = A sin(w t) this is exactly (11.44)
        from the second reset on.

    Raises
    ------
    ValueError
        If theta is outside (-pi/2, pi/2) or dt <= 0.

    Notes
    -----
    The book defines the device only by its steady-state waveform (11.44)
    for a sinusoidal input. This realization measures the half-period
    (pi/w) and the half-wave integral (2A/w) online, so its describing
    function is (11.45) for every amplitude and frequency; for other inputs
    it is one causal reading of (11.44), not a unique one. O(1) per sample.

    References
    ----------
    Book §11.3.3, eqs. (11.44)-(11.45), Figs. 11.15-11.16, with
    docs/errata.md, E11.8.
    """
    return _block(_device("generalized", dt, theta, 1.0, (1.0, 2.0), 1), inputs, outputs, name)


def fractional_reset_integrator(
    alpha: float,
    dt: float,
    *,
    wb: float = 1e-2,
    wh: float = 1e2,
    N: int = 5,
    inputs: str = "u",
    outputs: str = "y",
    name: str | None = None,
) -> Any:
    """Fractional reset integrator, Book §11.3.4 (Fig. 11.17).

    Parameters
    ----------
    alpha : float
        Integration order, 0 < alpha < 2.
    dt : float
        Sampling period in seconds, dt > 0.
    wb, wh : float, default 1e-2, 1e2
        Band of the Oustaloup approximation of s^-alpha, 0 < wb < wh < pi/dt.
    N : int, default 5
        Oustaloup order (zero/pole pairs), >= 1.
    inputs, outputs : str, default "u", "y"
        Signal names.
    name : str, optional
        Block name.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete block with direct feedthrough, y = z - z(t_r): z is
        I^alpha u (Oustaloup filter, Tustin-discretized) and z(t_r) its value
        at the last zero crossing of u (quadratic interpolation). For
        u = A sin(w t) in steady state this is (11.48) with its factor A.

    Raises
    ------
    ValueError
        If alpha is outside (0, 2), dt <= 0, or the band is invalid.

    Notes
    -----
    The re-referencing of (11.48) drops the decaying term of the causal
    fractional integral on purpose (docs/errata.md, E11.11). Accuracy is
    that of the Oustaloup filter inside [wb, wh] (about 0.5 deg of phase for
    N = 5 on four decades) plus O(dt^2) from Tustin. O(N^2) per sample.

    References
    ----------
    Book §11.3.4, eqs. (11.46)-(11.50), Fig. 11.17, with docs/errata.md,
    E11.9-E11.11; Book §12.1 (Oustaloup filter).
    """
    return _block(_device("fractional", dt, 0.0, alpha, (wb, wh), N), inputs, outputs, name)


# ---------------------------------------------------------------------- arrays


@dataclass(frozen=True)
class ResetResponse:
    """Response of a reset integrator to a sampled input.

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Sample instants.
    y : numpy.ndarray, shape (n,)
        Output samples.
    reset_times : numpy.ndarray, shape (r,)
        Interpolated zero-crossing instants of the input (the resets).
    kind : str
        "clegg", "generalized" or "fractional".
    """

    t: FloatArray = field(repr=False)
    y: FloatArray = field(repr=False)
    reset_times: FloatArray = field(repr=False)
    kind: str


def reset_response(
    t: Any,
    u: Any,
    kind: str = "clegg",
    *,
    theta: float = 0.0,
    alpha: float = 1.0,
    wb: float = 1e-2,
    wh: float = 1e2,
    N: int = 5,
) -> ResetResponse:
    """Response of a reset integrator to samples u(t_k) on a uniform grid.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform, increasing sample instants (n >= 2).
    u : array_like, shape (n,)
        Input samples.
    kind : {"clegg", "generalized", "fractional"}, default "clegg"
        The device.
    theta : float, default 0.0
        Phase parameter of the generalized device, in (-pi/2, pi/2).
    alpha : float, default 1.0
        Order of the fractional device, in (0, 2).
    wb, wh : float, default 1e-2, 1e2
        Oustaloup band of the fractional device.
    N : int, default 5
        Oustaloup order of the fractional device.

    Returns
    -------
    ResetResponse
        Output samples and the reset instants; the same numbers as the
        block (:func:`clegg_integrator` etc.) run by
        :func:`control.input_output_response` on the same samples.

    Raises
    ------
    ValueError
        If t is not uniform, the shapes differ, u is not finite, or a device
        parameter is invalid.

    References
    ----------
    Book §11.3.2-11.3.4, eqs. (11.41), (11.44), (11.48).
    """
    tt = np.asarray(t, dtype=float)
    if tt.ndim != 1 or tt.size < 2 or not np.all(np.isfinite(tt)):
        raise ValueError(f"t must be a finite 1-D grid of >= 2 samples, got shape {tt.shape}")
    steps = np.diff(tt)
    dt = float(steps.mean())
    if not dt > 0.0 or np.max(np.abs(steps - dt)) > 1e-9 * dt:
        raise ValueError("t must be uniform and increasing")
    uu = np.asarray(u, dtype=float)
    if uu.shape != tt.shape:
        raise ValueError(f"u must have the shape of t {tt.shape}, got {uu.shape}")
    if not np.all(np.isfinite(uu)):
        raise ValueError("u must be finite")
    dev = _device(kind, dt, theta, alpha, (wb, wh), N)
    x = dev.initial()
    y = np.empty_like(uu)
    resets: list[float] = []
    for k in range(tt.size):
        xn, y[k] = dev.step(float(tt[k]), x, float(uu[k]))
        if xn[_TR] != x[_TR] or (xn[_NRES] != x[_NRES]):
            resets.append(float(xn[_TR]))
        x = xn
    return ResetResponse(t=tt, y=y, reset_times=np.asarray(resets), kind=dev.kind)


def describing_function(
    kind: str,
    omega: float,
    amplitude: float = 1.0,
    *,
    theta: float = 0.0,
    alpha: float = 1.0,
    samples_per_period: int = 400,
    periods: int | None = None,
    wb: float = 1e-2,
    wh: float = 1e2,
    N: int = 5,
) -> complex:
    """Describing function measured on the simulated periodic response.

    Parameters
    ----------
    kind : {"clegg", "generalized", "fractional"}
        The device.
    omega : float
        Input frequency in rad/s, > 0 (inside [wb, wh] for "fractional").
    amplitude : float, default 1.0
        Input amplitude A > 0 of x = A sin(omega t).
    theta : float, default 0.0
        Phase parameter of the generalized device.
    alpha : float, default 1.0
        Order of the fractional device.
    samples_per_period : int, default 400
        Even number of samples per period, >= 8.
    periods : int, optional
        Simulated periods; the last one is analysed. Default 4 (40 for
        "fractional", whose Oustaloup filter has slow modes near wb).
    wb, wh : float, default 1e-2, 1e2
        Oustaloup band of the fractional device.
    N : int, default 5
        Oustaloup order of the fractional device.

    Returns
    -------
    complex
        N = Y1 / A with Y1 the complex first harmonic of the output (the
        phasor convention of (11.42): x = A sin has phasor A).

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    The samples sit at t_k = (k + 1/2) dt, so every input zero crossing (a
    jump of the output) falls half-way between two samples; the periodic
    rectangle rule is then O(dt^2) accurate despite the jumps. Cost:
    O(samples_per_period * periods) steps.

    References
    ----------
    Book §11.3.2-11.3.4, eqs. (11.42), (11.45), (11.49).
    """
    w = _omega(omega)
    amp = check_real("amplitude", amplitude, gt=0.0)
    m = check_int("samples_per_period", samples_per_period, ge=8)
    if m % 2:
        raise ValueError(f"samples_per_period must be even, got {m}")
    k = check_option("kind", kind, _KINDS)
    default = 40 if k == "fractional" else 4
    p = default if periods is None else check_int("periods", periods, ge=2)
    T = 2.0 * math.pi / w
    dt = T / m
    tk = (np.arange(m * p) + 0.5) * dt
    res = reset_response(tk, amp * np.sin(w * tk), k, theta=theta, alpha=alpha, wb=wb, wh=wh, N=N)
    tl, yl = tk[-m:], res.y[-m:]
    c = 2.0 / m * complex(np.sum(yl * np.exp(-1j * w * tl)))
    return complex(1j * c / amp)
