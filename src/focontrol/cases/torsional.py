"""The paper's three-inertia torsional plant with gear backlash (paper §5.1-§5.2, Table 1).

Motor J_m drives the gear J_g through a gear mesh of stiffness K_g acting
through a dead zone of half-width delta (backlash band [-delta, +delta],
paper Figs. 10-11); the gear drives the load J_l through the shaft K_s.
Input: motor torque T_m (limited to +-3.84 N m, paper §5.5) and the load
(disturbance) torque T_l; output: motor speed omega_m.

Corrections (docs/errata.md P-9-P-13): the denominator term
K_g (J_m J_l + J_g + J_l) of eq. (30) is dimensionally wrong and reads
K_g J_l (J_m + J_g) here (P-11); the CDM gains of eq. (31) use the
motor-side inertia of the *two-inertia* design model, J_M = J_m + J_g
(P-9), which reproduces the printed K_d = -0.003 (literally, J_m gives
+0.000618); K_p = 0.97542 from Table 1, not the printed 0.979 (P-10); the
gear ratio 1:2 of §5.1 is not in the model, so Table 1 is read as already
reflected to one side (P-12); delta = 0.5 deg is read as the half-width
(P-13).

Beyond the paper (which neglects friction), the plant carries gear-mesh
and shaft damping, viscous and Coulomb friction, encoder quantization and
a computation delay as parameters; ``preset="paper"`` switches all of
them off. Why the default has mesh damping: a recomputation shows that at
T = 1 ms the undamped, engaged plant closed with any PID^k is unstable at
z = -1; see :mod:`focontrol.cases.paper_pidk` and the demo report.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

from .._typing import FloatArray
from .._validation import check_int, check_option, check_real
from ..lti import FOTF

__all__ = [
    "STATE_NAMES",
    "TorsionalParams",
    "TorsionalPlant",
    "torsional_three_inertia",
]

#: state vector of the nonlinear model
STATE_NAMES: tuple[str, ...] = (
    "theta_m - theta_g",
    "omega_m",
    "theta_g - theta_l",
    "omega_g",
    "omega_l",
    "theta_m",
)


@dataclass(frozen=True)
class TorsionalParams:
    """Physical parameters of the three-inertia plant (SI units).

    Attributes
    ----------
    J_m, J_g, J_l : float
        Motor, gear and load inertias in kg m^2 (Table 1: 0.0007, 0.0034,
        0.0029).
    K_g, K_s : float
        Gear-mesh and shaft stiffness in N m/rad (Table 1: 3000, 198.49).
    delta_deg : float
        Backlash half-width in degrees (Table 1: 0.5).
    c_g, c_s : float
        Gear-mesh and shaft damping in N m s/rad (mesh damping acts only
        while the teeth are in contact).
    b_m, b_g, b_l : float
        Viscous friction of motor, gear and load to ground, N m s/rad.
    tau_c : float
        Coulomb friction torque on the load, N m (regularized by tanh).
    coulomb_speed : float
        Speed in rad/s over which the Coulomb torque rises (tanh width).
    torque_limit : float
        Motor torque limit in N m (paper §5.5: 3.84).
    encoder_ppr : int or None
        Encoder pulses per revolution of the speed sensor (paper: 8000); the
        speed is the backward difference of the counted angle. None: ideal
        speed measurement (tacho-generator without noise).
    delay_samples : int
        Computation delay in samples between measurement and torque output.
    """

    J_m: float = 0.0007
    J_g: float = 0.0034
    J_l: float = 0.0029
    K_g: float = 3000.0
    K_s: float = 198.49
    delta_deg: float = 0.5
    c_g: float = 0.5
    c_s: float = 0.0
    b_m: float = 1e-3
    b_g: float = 0.0
    b_l: float = 1e-3
    tau_c: float = 0.05
    coulomb_speed: float = 0.01
    torque_limit: float = 3.84
    encoder_ppr: int | None = 8000
    delay_samples: int = 0

    def as_dict(self) -> dict[str, Any]:
        """Parameters as a plain dict (a copy)."""
        return asdict(self)


_PAPER_ZERO = {
    "c_g": 0.0,
    "c_s": 0.0,
    "b_m": 0.0,
    "b_g": 0.0,
    "b_l": 0.0,
    "tau_c": 0.0,
    "encoder_ppr": None,
    "delay_samples": 0,
}


@dataclass(frozen=True)
class TorsionalPlant:
    """Three-inertia torsional plant with dead-zone gear backlash.

    Attributes
    ----------
    params : TorsionalParams
        Physical parameters (``params.as_dict()`` for a dict).
    preset : str
        "default" (damped, with friction and encoder) or "paper"
        (friction-free, ideal sensor, as the paper's model).
    """

    params: TorsionalParams = field(default_factory=TorsionalParams)
    preset: str = "default"

    # ---------------------------------------------------------------- derived
    @property
    def delta(self) -> float:
        """Backlash half-width in rad."""
        return math.radians(self.params.delta_deg)

    @property
    def encoder_step(self) -> float | None:
        """Encoder angle quantum 2 pi / ppr in rad (None: ideal sensor)."""
        ppr = self.params.encoder_ppr
        return None if ppr is None else 2.0 * math.pi / ppr

    @property
    def gear_damping_ratio(self) -> float:
        """Damping ratio of the motor-gear mesh, c_g / (2 sqrt(K_g J_m J_g/(J_m+J_g)))."""
        p = self.params
        m = p.J_m * p.J_g / (p.J_m + p.J_g)
        return p.c_g / (2.0 * math.sqrt(p.K_g * m))

    # ---------------------------------------------------------------- linear models
    def _eq30_coefficients(self) -> tuple[FloatArray, FloatArray]:
        p = self.params
        jm, jg, jl, kg, ks = p.J_m, p.J_g, p.J_l, p.K_g, p.K_s
        num = np.array([jg * jl, 0.0, (ks + kg) * jl + ks * jg, 0.0, kg * ks])
        den = np.array(
            [
                jm * jg * jl,
                0.0,
                ks * (jg + jl) * jm + kg * jl * (jm + jg),
                0.0,
                (jm + jg + jl) * ks * kg,
            ]
        )
        return num, den

    def state_space(self, *, damping: bool = True) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Linear (gear engaged, no backlash) model (A, B, C); inputs [T_m, T_l].

        Parameters
        ----------
        damping : bool, default True
            Include c_g, c_s and the viscous frictions (Coulomb excluded).

        Returns
        -------
        tuple of numpy.ndarray
            A (6, 6), B (6, 2), C (1, 6) with y = omega_m, states
            :data:`STATE_NAMES`.

        References
        ----------
        The paper §5.2, Figs. 10-11.
        """
        p = self.params
        cg, cs, bm, bg, bl = (p.c_g, p.c_s, p.b_m, p.b_g, p.b_l) if damping else (0.0,) * 5
        A = np.zeros((6, 6))
        A[0, 1], A[0, 3] = 1.0, -1.0
        A[1, 0] = -p.K_g / p.J_m
        A[1, 1] = -(cg + bm) / p.J_m
        A[1, 3] = cg / p.J_m
        A[2, 3], A[2, 4] = 1.0, -1.0
        A[3, 0] = p.K_g / p.J_g
        A[3, 1] = cg / p.J_g
        A[3, 2] = -p.K_s / p.J_g
        A[3, 3] = -(cg + cs + bg) / p.J_g
        A[3, 4] = cs / p.J_g
        A[4, 2] = p.K_s / p.J_l
        A[4, 3] = cs / p.J_l
        A[4, 4] = -(cs + bl) / p.J_l
        A[5, 1] = 1.0
        B = np.zeros((6, 2))
        B[1, 0] = 1.0 / p.J_m
        B[4, 1] = -1.0 / p.J_l
        C = np.zeros((1, 6))
        C[0, 1] = 1.0
        return A, B, C

    def linear_model(self, *, damping: bool = False) -> FOTF:
        """Transfer function T_m -> omega_m with the gear engaged (eq. (30)).

        Parameters
        ----------
        damping : bool, default False
            False: the corrected eq. (30) (friction-free, as the paper).
            True: include this plant's damping and viscous friction.

        Returns
        -------
        FOTF
            Integer-order model (J_g J_l s^4 + ... + K_g K_s) /
            (s (J_m J_g J_l s^4 + ... + (J_m+J_g+J_l) K_s K_g)).

        Notes
        -----
        Exact coefficients (no root finding); O(1).

        References
        ----------
        The paper eq. (30) with docs/errata.md P-11.

        Examples
        --------
        >>> G = torsional_three_inertia().linear_model()
        >>> round(abs(G(10j)), 4)
        14.2744
        """
        if not damping:
            num, den = self._eq30_coefficients()
            return FOTF(num, [4.0, 3.0, 2.0, 1.0, 0.0], den, [5.0, 4.0, 3.0, 2.0, 1.0])
        import control

        A, B, C = self.state_space(damping=True)
        keep = [0, 1, 2, 3, 4]  # theta_m is not needed for omega_m
        ss = control.ss(A[np.ix_(keep, keep)], B[keep, :1], C[:, keep], [[0.0]])
        return FOTF.from_control(control.minreal(control.tf(ss), verbose=False))

    def two_inertia_model(self) -> FOTF:
        """Design model of eq. (31): motor and gear lumped, rigid mesh.

        Returns
        -------
        FOTF
            (J_l s^2 + K_s) / (s (J_M J_l s^2 + (J_M + J_l) K_s)),
            J_M = J_m + J_g.

        References
        ----------
        The paper §5.3 (P.276).
        """
        p = self.params
        jm = p.J_m + p.J_g
        return FOTF([p.J_l, p.K_s], [2.0, 0.0], [jm * p.J_l, (jm + p.J_l) * p.K_s], [3.0, 1.0])

    def _biquad_roots(self, coeffs: FloatArray) -> FloatArray:
        a, b, c = float(coeffs[0]), float(coeffs[2]), float(coeffs[4])
        disc = math.sqrt(b * b - 4.0 * a * c)
        # x = -s^2 = omega^2: a x^2 - b x + c = 0; stable form of the two roots
        q = 0.5 * (b + disc)
        out: FloatArray = np.sqrt(np.sort(np.array([c / q, q / a])))
        return out

    def resonances(self) -> FloatArray:
        """Resonance frequencies omega_o1 < omega_o2 in rad/s (poles of eq. (30)).

        Returns
        -------
        numpy.ndarray, shape (2,)
            Torsion mode and gear (backlash) mode; Table 1: 341.507 and
            2275.580 rad/s.

        Notes
        -----
        Closed form of the biquadratic; O(1).

        References
        ----------
        The paper eq. (30) (corrected, docs/errata.md P-11).
        """
        return self._biquad_roots(self._eq30_coefficients()[1])

    def antiresonances(self) -> FloatArray:
        """Anti-resonance frequencies omega_h1 < omega_h2 in rad/s (zeros of eq. (30)).

        Returns
        -------
        numpy.ndarray, shape (2,)
            Table 1: 252.760 and 972.260 rad/s.

        Notes
        -----
        Closed form of the biquadratic; O(1).

        References
        ----------
        The paper eq. (30); docs/errata.md P-11.
        """
        return self._biquad_roots(self._eq30_coefficients()[0])

    def cdm_pid_gains(self, *, lumped: bool = True) -> tuple[float, float, float]:
        """CDM gains (K_p, K_i, K_d) of the set-point-I PID, eq. (31).

        Parameters
        ----------
        lumped : bool, default True
            Use the two-inertia motor-side inertia J_M = J_m + J_g in K_d
            (what reproduces the printed K_d = -0.003); False: eq. (31)
            literally with J_m (K_d = +0.000618).

        Returns
        -------
        tuple of float
            K_p = (10 sqrt 2 / 11) sqrt(J_l K_s), K_i = 4 K_s / 11,
            K_d = 5 J_l / 11 - J_M. Table 1: (0.975418, 72.17818,
            -0.0027818).

        Notes
        -----
        CDM with stability indices gamma = (2.5, 2, 2) on the I-PD loop of
        the two-inertia model (the paper §5.3); O(1). The printed K_p = 0.979
        (eq. (35)) is 0.37 % above the Table 1 value (P-10).

        References
        ----------
        The paper eqs. (31), (35); docs/errata.md P-9, P-10.
        """
        p = self.params
        jm = p.J_m + p.J_g if lumped else p.J_m
        kp = 10.0 * math.sqrt(2.0) / 11.0 * math.sqrt(p.J_l * p.K_s)
        ki = 4.0 / 11.0 * p.K_s
        kd = 5.0 / 11.0 * p.J_l - jm
        return kp, ki, kd

    # ---------------------------------------------------------------- nonlinear model
    def gear_torque(self, twist: float, slip: float) -> float:
        """Mesh torque K_g dz(twist; delta) + c_g slip while in contact."""
        d = self.delta
        p = self.params
        if twist > d:
            return p.K_g * (twist - d) + p.c_g * slip
        if twist < -d:
            return p.K_g * (twist + d) + p.c_g * slip
        if d == 0.0:  # no gap: the teeth touch at zero twist
            return p.c_g * slip
        return 0.0

    def rhs(self, t: float, x: FloatArray, u: FloatArray) -> FloatArray:
        """Nonlinear right-hand side dx/dt for x = STATE_NAMES, u = [T_m, T_l].

        Parameters
        ----------
        t : float
            Time (unused; the model is autonomous).
        x : numpy.ndarray, shape (6,)
            State.
        u : numpy.ndarray, shape (2,)
            Motor torque (already limited) and load torque.

        Returns
        -------
        numpy.ndarray, shape (6,)
            Time derivative.

        References
        ----------
        The paper §5.2, Figs. 10-11 (dead-zone backlash); docs/errata.md P-13.
        """
        p = self.params
        tw, wm, ts_, wg, wl = float(x[0]), float(x[1]), float(x[2]), float(x[3]), float(x[4])
        tg = self.gear_torque(tw, wm - wg)
        tsh = p.K_s * ts_ + p.c_s * (wg - wl)
        fr = p.tau_c * math.tanh(wl / p.coulomb_speed) if p.tau_c else 0.0
        return np.array(
            [
                wm - wg,
                (float(u[0]) - tg - p.b_m * wm) / p.J_m,
                wg - wl,
                (tg - tsh - p.b_g * wg) / p.J_g,
                (tsh - float(u[1]) - p.b_l * wl - fr) / p.J_l,
                wm,
            ]
        )

    def block(
        self,
        dt: float,
        *,
        substeps: int = 20,
        outputs: tuple[str, ...] = ("omega_m", "theta_m", "omega_l"),
        name: str = "plant",
    ) -> Any:
        """The plant as a sampled python-control block.

        Parameters
        ----------
        dt : float
            Sampling period in seconds.
        substeps : int, default 20
            RK4 steps per period.
        outputs : tuple of str, default ("omega_m", "theta_m", "omega_l")
            Output signals, any of "omega_m", "theta_m", "omega_l",
            "omega_g".
        name : str, default "plant"
            Block name.

        Returns
        -------
        control.NonlinearIOSystem
            Inputs T_m, T_l; the chosen outputs
            (:func:`focontrol.sim.sampled_plant`).

        Raises
        ------
        ValueError
            If an output name is unknown.

        References
        ----------
        Book §13.3; the paper §5.2.
        """
        from ..sim.blocks import sampled_plant

        where = {"omega_m": 1, "theta_m": 5, "omega_l": 4, "omega_g": 3}
        for o in outputs:
            check_option("outputs", o, tuple(where))
        idx = np.array([where[o] for o in outputs])
        return sampled_plant(
            self.rhs,
            dt,
            states=list(STATE_NAMES),
            inputs=["T_m", "T_l"],
            outputs=list(outputs),
            output=lambda t, x: np.asarray(x[idx], dtype=float),
            substeps=substeps,
            name=name,
        )


def torsional_three_inertia(
    *,
    preset: str = "default",
    J_m: float | None = None,
    J_g: float | None = None,
    J_l: float | None = None,
    K_g: float | None = None,
    K_s: float | None = None,
    delta_deg: float | None = None,
    c_g: float | None = None,
    c_s: float | None = None,
    b_m: float | None = None,
    b_g: float | None = None,
    b_l: float | None = None,
    tau_c: float | None = None,
    coulomb_speed: float | None = None,
    torque_limit: float | None = None,
    encoder_ppr: int | str | None = "preset",
    delay_samples: int | None = None,
) -> TorsionalPlant:
    """Three-inertia torsional plant of the paper (Table 1).

    Parameters
    ----------
    preset : {"default", "paper"}, default "default"
        Values of every parameter left as None. "paper": Table 1 with no
        damping, no friction, ideal speed sensor and no computation delay
        (the paper's model, §5.2). "default": Table 1 plus gear-mesh
        damping c_g = 0.5 N m s/rad (mesh damping ratio 0.19), viscous
        friction b_m = b_l = 1e-3 N m s/rad, load Coulomb friction
        tau_c = 0.05 N m, an 8000 pulse/rev encoder and no computation
        delay.
    J_m, J_g, J_l : float, optional
        Inertias in kg m^2, > 0.
    K_g, K_s : float, optional
        Stiffnesses in N m/rad, > 0.
    delta_deg : float, optional
        Backlash half-width in degrees, >= 0.
    c_g, c_s : float, optional
        Mesh and shaft damping in N m s/rad, >= 0.
    b_m, b_g, b_l : float, optional
        Viscous friction coefficients, >= 0.
    tau_c : float, optional
        Load Coulomb friction in N m, >= 0.
    coulomb_speed : float, optional
        tanh width of the Coulomb friction in rad/s, > 0 (default 0.01).
    torque_limit : float, optional
        Motor torque limit in N m, > 0 (inf allowed; default 3.84).
    encoder_ppr : int or None, optional
        Encoder pulses per revolution (>= 1), or None for an ideal speed
        sensor; "preset" (the default) takes the preset's value.
    delay_samples : int, optional
        Computation delay in samples, >= 0.

    Returns
    -------
    TorsionalPlant
        The plant; ``linear_model()``, ``resonances()``,
        ``antiresonances()``, ``cdm_pid_gains()``, ``rhs``, ``block``.

    Raises
    ------
    ValueError
        If an inertia or stiffness is <= 0, a damping, friction or the
        backlash width is < 0, or the preset is unknown.

    Notes
    -----
    Table 1 resonances 341.51 and 2275.58 rad/s (54.35, 362.17 Hz),
    anti-resonances 252.76 and 972.26 rad/s. O(1).

    References
    ----------
    The paper §5.1-§5.2, Table 1, eq. (30); docs/errata.md P-9-P-13.

    Examples
    --------
    >>> plant = torsional_three_inertia()
    >>> [round(w, 2) for w in plant.resonances()]
    [341.51, 2275.58]
    """
    name = check_option("preset", preset, ("default", "paper"))
    base = TorsionalParams()
    values = base.as_dict()
    if name == "paper":
        values.update(_PAPER_ZERO)
    given: dict[str, Any] = {
        "J_m": J_m,
        "J_g": J_g,
        "J_l": J_l,
        "K_g": K_g,
        "K_s": K_s,
        "delta_deg": delta_deg,
        "c_g": c_g,
        "c_s": c_s,
        "b_m": b_m,
        "b_g": b_g,
        "b_l": b_l,
        "tau_c": tau_c,
        "coulomb_speed": coulomb_speed,
        "torque_limit": torque_limit,
        "delay_samples": delay_samples,
    }
    for key, val in given.items():
        if val is not None:
            values[key] = val
    if not (isinstance(encoder_ppr, str) and encoder_ppr == "preset"):
        values["encoder_ppr"] = encoder_ppr
    for key in ("J_m", "J_g", "J_l", "K_g", "K_s", "coulomb_speed"):
        values[key] = check_real(key, values[key], gt=0.0)
    for key in ("delta_deg", "c_g", "c_s", "b_m", "b_g", "b_l", "tau_c"):
        values[key] = check_real(key, values[key], ge=0.0)
    values["torque_limit"] = check_real(
        "torque_limit", values["torque_limit"], gt=0.0, finite=False
    )
    if values["encoder_ppr"] is not None:
        values["encoder_ppr"] = check_int("encoder_ppr", values["encoder_ppr"], ge=1)
    values["delay_samples"] = check_int("delay_samples", values["delay_samples"], ge=0)
    return TorsionalPlant(params=replace(base, **values), preset=name)
