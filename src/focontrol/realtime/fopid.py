"""Streaming fractional-order PID controller, one sample in, one out (Book Ch. 12; the paper §5).

:class:`FOPIDController` realizes the parallel PI^lambda D^mu law

    u = Kp (b r - y) + Ki I^lambda (r - y) + Kd D^mu (c r - y)

with the fractional operators discretized by :func:`focontrol.discretize`
(default: the paper's sampling-time-scaling FIR, eqs. (23)–(34)), setpoint
weights b, c, the derivative optionally on the measurement only, output
limits with anti-windup and a bumpless reset. A non-finite sample (NaN or
+-inf setpoint or measurement) is rejected: the state is left untouched,
the previous output is held and the rejection is flagged, so one bad
sensor reading cannot poison every later output. The paper's set-point-I
structure (§5.3: I on the error, P and D^k on the measured speed) is
``b=0, c=0`` (or ``derivative_on="measurement"``).
"""

from __future__ import annotations

import math
from typing import Any

from .._validation import check_int, check_option, check_real
from ..approx.discrete_filter import DiscreteFilter, FilterStream
from ..approx.discretize import discretize

__all__ = [
    "FOPIDController",
]

_BACKWARD_EULER = ("gl", "lubich")


class FOPIDController:
    """Real-time FO-PID: ``u = update(setpoint, measurement)``.

    Parameters
    ----------
    Kp, Ki, Kd : float
        Proportional, integral and derivative gains (any sign; the paper's
        design has Kd < 0).
    lam : float
        Integral order lambda, 0 < lam < 2.
    mu : float
        Derivative order mu > 0 (within the method's range).
    dt : float
        Sampling period in seconds, dt > 0.
    method : str, default "sts"
        Discretization of the fractional operators (any
        :func:`focontrol.discretize` method).
    memory : float, optional
        Memory length in seconds for FIR methods (paper eq. (33)).
    N : int, optional
        Number of past samples (FIR methods) or order (IIR methods).
    u_min, u_max : float, optional
        Output limits.
    b, c : float, default 1.0
        Setpoint weights of the P and D terms.
    derivative_on : {"error", "measurement"}, default "error"
        D acts on c r - y ("error") or on -y only ("measurement", c ignored).
    anti_windup : {"conditional", "back-calculation", "none"}, default "conditional"
        Conditional integration freezes the integrator input while the
        previous output was saturated in the direction it pushes;
        back-calculation adds ``tracking_gain * (u_sat - u)`` of the previous
        sample to the integrator input.
    tracking_gain : float, optional
        Back-calculation gain; default 1/Kp (tracking time = Kp/Ki), or
        1/|Ki| when Kp = 0.
    integral : {"split", "direct"}, default "split"
        "split": I^lam = (1/s) s^(1-lam), an exact integer integrator after a
        D^(1-lam) filter, so the short-memory truncation keeps integral
        action (zero steady-state error). "direct": one I^lam filter
        (paper eq. (23) for "sts"), whose truncated memory gives a finite DC
        gain.

    Attributes
    ----------
    d_filter : DiscreteFilter or None
        Filter of D^mu (None when Kd = 0).
    i_filter : DiscreteFilter or None
        Filter of D^(1-lam) ("split"; None when lam = 1) or I^lam ("direct").
    integrator : str or None
        "trapezoidal" or "backward-euler" rule of the integer integrator
        ("split" only): backward Euler for "gl"/"lubich", trapezoidal
        otherwise (the paper's trapezoidal rule).
    last_sample_rejected : bool
        True when the last ``update`` got a non-finite setpoint or
        measurement and held the previous output.
    rejected_samples : int
        Number of rejected samples since construction or the last
        :meth:`reset`.
    status : str
        "ok", or what the last ``update`` rejected (e.g.
        "rejected: measurement = nan; output held at 0.5").

    Raises
    ------
    ValueError
        If a gain or order is out of range, u_min >= u_max, or the method
        rejects an order or option.

    Notes
    -----
    Sample rejection: ``update`` checks both inputs with ``math.isfinite``
    before touching any state. A rejected sample leaves the filter
    histories, the integrator and the anti-windup state as they were and
    returns the last output (0, or ``u0`` of a bumpless :meth:`reset`,
    before the first accepted sample); the next finite sample continues as
    if the bad one had never arrived. The generated C code
    (:func:`focontrol.codegen.to_c`) does the same.

    Each ``update`` costs O(memory) for FIR methods (one dot product per
    fractional filter on preallocated ring buffers) or O(order) for IIR
    methods, and allocates no arrays. The arithmetic is that of
    :meth:`DiscreteFilter.lfilter` on the same inputs, so an unsaturated run
    equals the vectorized offline law to rounding.

    References
    ----------
    Book §12.2 (discrete FO operators); the paper §5.3–§5.4, eqs. (31)–(35)
    (set-point-I PID^k, memory length) with docs/errata.md P-14–P-16;
    K. J. Åström, T. Hägglund, *Advanced PID
    Control* (2006), §3.5 (anti-windup).

    Examples
    --------
    >>> ctl = FOPIDController(1.0, 0.5, 0.1, 0.8, 0.6, 0.01, memory=1.0)
    >>> u = ctl.update(1.0, 0.0)
    """

    __slots__ = (
        "Kd",
        "Ki",
        "Kp",
        "_acc",
        "_aw",
        "_b",
        "_bias",
        "_c",
        "_d_meas",
        "_dstream",
        "_istream",
        "_kb",
        "_mode_aw",
        "_n_rejected",
        "_q_prev",
        "_rejected",
        "_sat",
        "_split",
        "_status",
        "_trap",
        "_u_last",
        "d_filter",
        "dt",
        "i_filter",
        "integrator",
        "lam",
        "method",
        "mu",
        "u_max",
        "u_min",
    )

    def __init__(
        self,
        Kp: float,
        Ki: float,
        Kd: float,
        lam: float,
        mu: float,
        dt: float,
        *,
        method: str = "sts",
        memory: float | None = None,
        N: int | None = None,
        u_min: float | None = None,
        u_max: float | None = None,
        b: float = 1.0,
        c: float = 1.0,
        derivative_on: str = "error",
        anti_windup: str = "conditional",
        tracking_gain: float | None = None,
        integral: str = "split",
    ) -> None:
        self.Kp = check_real("Kp", Kp)
        self.Ki = check_real("Ki", Ki)
        self.Kd = check_real("Kd", Kd)
        self.lam = check_real("lam", lam, gt=0.0, lt=2.0)
        self.mu = check_real("mu", mu, gt=0.0)
        self.dt = check_real("dt", dt, gt=0.0)
        self.method = method
        self._b = check_real("b", b)
        self._c = check_real("c", c)
        self._d_meas = check_option("derivative_on", derivative_on, ("error", "measurement")) == (
            "measurement"
        )
        self._mode_aw = check_option(
            "anti_windup", anti_windup, ("back-calculation", "conditional", "none")
        )
        self._split = check_option("integral", integral, ("direct", "split")) == "split"
        self.u_min = None if u_min is None else check_real("u_min", u_min)
        self.u_max = None if u_max is None else check_real("u_max", u_max)
        if self.u_min is not None and self.u_max is not None and not self.u_min < self.u_max:
            raise ValueError(
                f"u_min must be < u_max, got u_min={self.u_min:g}, u_max={self.u_max:g}"
            )
        if N is not None:
            check_int("N", N, ge=1)
        if tracking_gain is None:
            kb = 1.0 / self.Kp if self.Kp > 0 else 1.0 / abs(self.Ki) if self.Ki != 0 else 0.0
        else:
            kb = check_real("tracking_gain", tracking_gain, ge=0.0)
        self._kb = kb
        opts: dict[str, Any] = {}
        if memory is not None:
            opts["memory"] = memory
        if N is not None:
            opts["N"] = N
        self.d_filter: DiscreteFilter | None = None
        if self.Kd != 0.0:
            self.d_filter = discretize(self.mu, self.dt, method=method, **opts)
        self.i_filter: DiscreteFilter | None = None
        self.integrator: str | None = None
        if self.Ki != 0.0:
            if self._split:
                frac = 1.0 - self.lam
                if abs(frac) > 1e-12:
                    self.i_filter = discretize(frac, self.dt, method=method, **opts)
                self.integrator = "backward-euler" if method in _BACKWARD_EULER else "trapezoidal"
            else:
                self.i_filter = discretize(-self.lam, self.dt, method=method, **opts)
        self._trap = self.integrator == "trapezoidal"
        self._dstream: FilterStream | None = (
            None if self.d_filter is None else self.d_filter.stream()
        )
        self._istream: FilterStream | None = (
            None if self.i_filter is None else self.i_filter.stream()
        )
        self._acc = 0.0
        self._q_prev = 0.0
        self._aw = 0.0
        self._sat = 0
        self._bias = 0.0
        self._u_last = 0.0
        self._rejected = False
        self._n_rejected = 0
        self._status = "ok"

    def __repr__(self) -> str:
        lim = f", u_min={self.u_min:g}" if self.u_min is not None else ""
        lim += f", u_max={self.u_max:g}" if self.u_max is not None else ""
        return (
            f"FOPIDController(Kp={self.Kp:g}, Ki={self.Ki:g}, Kd={self.Kd:g}, lam={self.lam:g}, "
            f"mu={self.mu:g}, dt={self.dt:g}, method={self.method!r}{lim})"
        )

    # ------------------------------------------------------------------ options
    @property
    def b(self) -> float:
        """Setpoint weight of the P term."""
        return self._b

    @property
    def c(self) -> float:
        """Setpoint weight of the D term (unused with derivative on measurement)."""
        return self._c

    @property
    def derivative_on(self) -> str:
        """ "error" or "measurement"."""
        return "measurement" if self._d_meas else "error"

    @property
    def anti_windup(self) -> str:
        """Anti-windup scheme."""
        return self._mode_aw

    @property
    def tracking_gain(self) -> float:
        """Back-calculation gain."""
        return self._kb

    @property
    def integral(self) -> str:
        """ "split" or "direct" realization of I^lam."""
        return "split" if self._split else "direct"

    @property
    def bias(self) -> float:
        """Constant output offset set by a bumpless :meth:`reset`."""
        return self._bias

    @property
    def last_sample_rejected(self) -> bool:
        """Whether the last ``update`` rejected a non-finite input (output held)."""
        return self._rejected

    @property
    def rejected_samples(self) -> int:
        """Non-finite samples rejected since construction or the last :meth:`reset`."""
        return self._n_rejected

    @property
    def status(self) -> str:
        """ "ok" or a description of the last rejected sample."""
        return self._status

    # ------------------------------------------------------------------ run
    def reset(
        self, u0: float | None = None, setpoint: float = 0.0, measurement: float = 0.0
    ) -> None:
        """Clear the state, or initialize it for a bumpless transfer.

        Parameters
        ----------
        u0 : float, optional
            Output to continue from (e.g. the manual output). None clears
            every state to zero.
        setpoint, measurement : float, default 0.0
            Values assumed held before the next call; the filter histories
            are set to their steady state for them.

        Returns
        -------
        None

        Raises
        ------
        ValueError
            If ``u0``, ``setpoint`` or ``measurement`` is not finite.

        Notes
        -----
        Also clears the sample-rejection flag and counter; the held output
        becomes ``u0`` (0 without it). With ``u0``, the integrator
        ("split") or an output bias ("direct", or Ki = 0) absorbs the
        difference, so that the next ``update`` with the same setpoint and
        measurement returns u0 (within the limits).

        References
        ----------
        K. J. Åström, T. Hägglund, *Advanced PID Control* (2006), §13.5
        (bumpless transfer).
        """
        r = check_real("setpoint", setpoint)
        y = check_real("measurement", measurement)
        u_target = None if u0 is None else check_real("u0", u0)
        e = r - y
        d_in = -y if self._d_meas else self._c * r - y
        self._acc = 0.0
        self._q_prev = 0.0
        self._aw = 0.0
        self._sat = 0
        self._bias = 0.0
        self._u_last = 0.0 if u_target is None else u_target
        self._rejected = False
        self._n_rejected = 0
        self._status = "ok"
        if self._dstream is not None:
            self._dstream.reset(d_in if u0 is not None else 0.0)
        if self._istream is not None:
            self._istream.reset(e if u0 is not None else 0.0)
        if u_target is None:
            return
        u_nom = self.Kp * (self._b * r - y)
        if self.d_filter is not None:
            u_nom += self.Kd * self.d_filter.dcgain() * d_in
        v0 = e if self.i_filter is None else self.i_filter.dcgain() * e
        if self._split and self.Ki != 0.0:
            self._q_prev = v0
            # the next update with the held inputs adds dt * v0 (both rules)
            self._acc = (u_target - u_nom) / self.Ki - self.dt * v0
        else:
            if self.Ki != 0.0:
                u_nom += self.Ki * v0
            self._bias = u_target - u_nom

    def update(self, setpoint: float, measurement: float) -> float:
        """Compute the control output for one sample.

        Parameters
        ----------
        setpoint : float
            Reference r_k.
        measurement : float
            Measured output y_k.

        Returns
        -------
        float
            Control signal u_k, clipped to [u_min, u_max]; the previous
            output when ``setpoint`` or ``measurement`` is NaN or +-inf
            (the sample is rejected, see :attr:`last_sample_rejected`).

        Notes
        -----
        A rejected sample changes no controller state except the rejection
        flag, counter and :attr:`status`. O(memory) (FIR methods) or
        O(order) (IIR methods) floating-point operations; no array
        allocation.

        References
        ----------
        Book §12.2; the paper §5.3–§5.4.
        """
        r = setpoint
        y = measurement
        if not (math.isfinite(r) and math.isfinite(y)):
            return self._reject(r, y)
        self._rejected = False
        e = r - y
        u = self.Kp * (self._b * r - y) + self._bias
        ds = self._dstream
        if ds is not None:
            u += self.Kd * ds.step(-y if self._d_meas else self._c * r - y)
        if self.Ki != 0.0:
            kb_term = self._kb * self._aw if self._mode_aw == "back-calculation" else 0.0
            if self._split:
                ist = self._istream
                q = (ist.step(e) if ist is not None else e) + kb_term
                if self._sat != 0 and self._mode_aw == "conditional" and q * self._sat > 0:
                    q = 0.0
                if self._trap:
                    acc = self._acc + 0.5 * self.dt * (q + self._q_prev)
                else:
                    acc = self._acc + self.dt * q
                self._acc = acc
                self._q_prev = q
                u += self.Ki * acc
            else:
                q = e + kb_term
                if self._sat != 0 and self._mode_aw == "conditional" and q * self._sat > 0:
                    q = 0.0
                u += self.Ki * self._istream.step(q)  # type: ignore[union-attr]
        us = u
        sat = 0
        if self.u_max is not None and us > self.u_max:
            us = self.u_max
            sat = 1
        elif self.u_min is not None and us < self.u_min:
            us = self.u_min
            sat = -1
        # sign convention: sat * (direction the integrator input pushes u) > 0 -> freeze
        self._sat = sat if self.Ki > 0 else -sat
        self._aw = us - u
        self._u_last = us
        self._status = "ok"
        return us

    def _reject(self, r: float, y: float) -> float:
        bad = "measurement" if not math.isfinite(y) else "setpoint"
        self._rejected = True
        self._n_rejected += 1
        v = y if bad == "measurement" else r
        self._status = f"rejected: {bad} = {v!r}; output held at {self._u_last!r}"
        return self._u_last

    @property
    def memory_samples(self) -> int:
        """Largest FIR length among the fractional filters (0 for IIR)."""
        n = 0
        for f in (self.d_filter, self.i_filter):
            if f is not None and f.is_fir:
                n = max(n, f.length)
        return n
