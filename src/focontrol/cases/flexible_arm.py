"""Single-link flexible robot arm of Book Chapter 15.

Plant: the lumped model of §15.3 (a motor, gear ratio n, and a massless
link of stiffness c with a tip mass m; Table 15.1), its transfer functions
(15.5)-(15.8), the inner motor loop M(s) = 1/(1 + gamma s)^2 of §15.4.1 and
the plant the outer controller sees with that inner loop and the
simplifying positive feedback of §15.4.2,
P(s) = G_b M/(1 - G_b M) = omega_0^2 / (s [gamma^2 s^3 + 2 gamma s^2 +
(1 + gamma^2 omega_0^2) s + 2 gamma omega_0^2]) (type 1, not the ideal
double integrator omega_0^2/s^2).

Study (:func:`flexible_arm_study`): the outer FO derivative R_e = K_c s^alpha
by Bode's ideal loop (§15.5) with the corrected gain
K_c = omega_cg^(2 - alpha)/omega_0^2 (docs/errata.md E14.13), the exact
overshoot 4.918 % of the ideal loop for every payload (the book says 0,
E14.14), the PD comparison (15.28) read with a position error (E14.16), the
final controller 0.25 + 0.02 s^0.85 (15.37) on P(s) (E14.20), the
interlacing property and the spillover test of Lemma 15.1 on a
distributed beam, and a digital s^0.85 = s s^-0.15 regenerated and checked
stable -- the printed 5th-order R_d(z) has a pole at z = 1.0204 (E14.19).
Corrections: the PD gains of Table 15.1 do not follow from (15.13)-(15.14)
(E14.11); Coulomb compensation switches on the velocity sign (E14.10).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize as sopt

from .._typing import FloatArray
from .._validation import check_int, check_real
from ..lti import FOTF

__all__ = [
    "PRINTED_RD",
    "FlexibleArm",
    "FlexibleArmStudy",
    "beam_mode_frequencies",
    "flexible_arm",
    "flexible_arm_study",
]

#: the printed R_d(z) of Book §15.6.3 (L7306): (b, a) in powers of z^-1
PRINTED_RD: tuple[tuple[float, ...], tuple[float, ...]] = (
    (0.3725, -1.5523, 2.5363, -2.0182, 0.7740, -0.1124),
    (1.0, -4.3462, 7.4747, -6.3441, 2.6488, -0.4332),
)


def _poly(coeffs: list[float]) -> FOTF:
    """Polynomial (descending integer powers) as an FOTF numerator over 1."""
    n = len(coeffs) - 1
    return FOTF([float(c) for c in coeffs], [float(n - k) for k in range(n + 1)], 1.0)


def _ratio(num: list[float], den: list[float]) -> FOTF:
    nn = len(num) - 1
    nd = len(den) - 1
    return FOTF(
        [float(c) for c in num],
        [float(nn - k) for k in range(nn + 1)],
        [float(c) for c in den],
        [float(nd - k) for k in range(nd + 1)],
    )


@dataclass(frozen=True)
class FlexibleArm:
    """Lumped single-link flexible arm (Book §15.3-§15.4, Table 15.1).

    Attributes
    ----------
    J, nu, K, n : float
        Motor inertia (kg m^2), viscous friction (N m s), servo constant
        K = k_e k_m (N m/V) and gear ratio.
    c, m, l : float
        Link stiffness (N m), tip mass (kg), link length (m).
    gamma : float
        Time constant of the inner loop M(s) = 1/(1 + gamma s)^2, s.
    omega0 : float
        First natural frequency sqrt(c/(m l^2)) (15.6), rad/s.
    link : FOTF
        G_b = theta_t/theta_m = omega0^2/(s^2 + omega0^2) (15.5).
    motor_tf, tip_tf : FOTF
        theta_m/V (15.7) and theta_t/V (15.8).
    inner_loop : FOTF
        M(s) (15.11).
    inner_loop_table : FOTF
        The compensated motor (15.12) closed by the PD of Table 15.1,
        K K_p/(J s^2 + (nu + K K_v) s + K K_p): damping ratio 0.50, not
        critically damped (docs/errata.md E14.11).
    outer_plant : FOTF
        P(s) = G_b M/(1 - G_b M), the plant of the outer loop with the
        simplifying feedback and the real inner loop.
    ideal_plant : FOTF
        omega0^2/s^2 (15.15), the plant with M = 1.
    pd_gains : tuple of float
        (K_p, K_v) of the inner PD from (15.13)-(15.14) for this gamma.
    pd_gains_table : tuple of float
        (K_p, K_v) printed in Table 15.1 (1, 0.025), which do not follow from
        (15.13)-(15.14) (docs/errata.md E14.11).
    source : str
        Where the numbers come from.
    """

    J: float
    nu: float
    K: float
    n: float
    c: float
    m: float
    l: float
    gamma: float
    omega0: float
    link: FOTF
    motor_tf: FOTF
    tip_tf: FOTF
    inner_loop: FOTF
    inner_loop_table: FOTF
    outer_plant: FOTF
    ideal_plant: FOTF
    pd_gains: tuple[float, float]
    pd_gains_table: tuple[float, float]
    source: str


def flexible_arm(m: float = 1.9, *, gamma: float = 0.022) -> FlexibleArm:
    """The single-link flexible arm of Book Ch. 15 with tip mass ``m``.

    Parameters
    ----------
    m : float, default 1.9
        Tip mass in kg, m > 0 (the book simulates 0.6, 1.9, 3.2 and 6 kg).
    gamma : float, default 0.022
        Inner-loop time constant in s, gamma > 0 (Table 15.1).

    Returns
    -------
    FlexibleArm
        Table 15.1: J = 24.24e-4 kg m^2, nu = 51.66e-4 N m s, K = 3.399
        N m/V, n = 50, c = 443.597 N m, l = 0.866 m; omega0 = 17.644 rad/s at
        m = 1.9 kg (book 17.7).

    Raises
    ------
    ValueError
        If ``m`` or ``gamma`` is not positive.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    (15.7)-(15.8) re-derived from (15.1), (15.2) and (15.4); P(s) derived
    from G_b and M. Exact FOTF algebra, O(1).

    References
    ----------
    Book §15.3-§15.4, eqs. (15.1)-(15.15), Table 15.1; docs/errata.md
    E14.10, E14.11.
    """
    mm = check_real("m", m, gt=0.0)
    g = check_real("gamma", gamma, gt=0.0)
    J, nu, K, n = 24.24e-4, 51.66e-4, 3.399, 50.0
    c, l = 443.597, 0.866
    w2 = c / (mm * l * l)
    n2 = n * n
    den = [J * n2, nu * n2, J * n2 * w2 + c, nu * n2 * w2, 0.0]
    return FlexibleArm(
        J=J,
        nu=nu,
        K=K,
        n=n,
        c=c,
        m=mm,
        l=l,
        gamma=g,
        omega0=math.sqrt(w2),
        link=_ratio([w2], [1.0, 0.0, w2]),
        motor_tf=_ratio([K * n, 0.0, K * n * w2], den),
        tip_tf=_ratio([K * n * w2], den),
        inner_loop=_ratio([1.0], [g * g, 2.0 * g, 1.0]),
        inner_loop_table=_ratio([K * 1.0], [J, nu + K * 0.025, K * 1.0]),
        outer_plant=_ratio([w2], [g * g, 2.0 * g, 1.0 + g * g * w2, 2.0 * g * w2, 0.0]),
        ideal_plant=_ratio([w2], [1.0, 0.0, 0.0]),
        pd_gains=(J / (K * g * g), (2.0 * J / g - nu) / K),
        pd_gains_table=(1.0, 0.025),
        source="Book Table 15.1 (L7000-L7004); P(s) derived from (15.5) and (15.11)",
    )


def _pole_eq(b: float, mn: float) -> float:
    # 1 + cos b cosh b + mn b (cos b sinh b - sin b cosh b), divided by cosh b
    t = math.tanh(b)
    return 1.0 / math.cosh(b) + math.cos(b) + mn * b * (math.cos(b) * t - math.sin(b))


def _zero_eq(b: float, mn: float) -> float:
    # sin b cosh b - cos b sinh b + 2 mn b sin b sinh b, divided by cosh b
    t = math.tanh(b)
    return math.sin(b) - math.cos(b) * t + 2.0 * mn * b * math.sin(b) * t


def beam_mode_frequencies(mn: float, modes: int = 6) -> tuple[FloatArray, FloatArray]:
    """Poles and zeros of G_Gamma for a beam with a tip mass (normalized).

    Parameters
    ----------
    mn : float
        Normalized tip mass m/(rho L), mn >= 0.
    modes : int, default 6
        Number of poles (and zeros) returned, 1 <= modes <= 20.

    Returns
    -------
    poles, zeros : numpy.ndarray
        omega_i = beta_i^2 (rho A = EI = L = 1) of the clamped-free beam
        with tip mass, 1 + cos b cosh b + mn b (cos b sinh b - sin b cosh b)
        = 0, and the zeros varpi_i of the pinned-free beam with tip mass,
        sin b cosh b - cos b sinh b + 2 mn b sin b sinh b = 0 (the rigid
        zero at 0 excluded).

    Raises
    ------
    ValueError
        If ``mn`` < 0 or ``modes`` is out of range.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    Sign changes on a grid of step 0.01 in beta, refined by Brent's method
    to 1e-14; the equations are divided by cosh b to avoid overflow.
    Interlacing (15.29) holds when omega_{i-1} < varpi_i < omega_i.

    References
    ----------
    Book §15.6.1, eq. (15.29), Fig. 15.13.
    """
    mass = check_real("mn", mn, ge=0.0)
    k = check_int("modes", modes, ge=1, le=20)
    out = []
    for fun in (_pole_eq, _zero_eq):
        roots: list[float] = []
        b = np.arange(1e-3, 4.0 * (k + 2), 0.01)
        v = np.array([fun(float(x), mass) for x in b])
        for i in np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1])):
            roots.append(float(sopt.brentq(fun, b[i], b[i + 1], args=(mass,), xtol=1e-14)))
            if len(roots) == k:
                break
        out.append(np.asarray(roots) ** 2)
    return out[0], out[1]


@dataclass(frozen=True)
class FlexibleArmStudy:
    """Reproduced numbers of the flexible-arm study (Book Ch. 15).

    Attributes
    ----------
    omega0 : float
        First natural frequency at 1.9 kg, rad/s (book 17.7).
    masses, omega0_by_mass : tuple of float
        Simulated payloads (kg) and their omega0.
    alpha : float
        Order of R_e = K_c s^alpha, alpha = 2 phi_m/pi (15.21), phi_m = 76.5.
    kc : float
        Corrected K_c = omega_cg^(2 - alpha)/omega0^2 for omega_cg = 6.
    kc_printed_rule : float
        omega_cg/omega0^2 of the printed (15.27) (the book's 0.02, rounded).
    wcg_book_kc : float
        Crossover of the ideal loop with the book's K_c = 0.02, rad/s.
    pm_ideal : float
        Phase margin of K_c omega0^2 s^(alpha - 2), degrees.
    overshoot_ideal, tn_peak, tn_10, tn_90 : float
        Ideal closed-loop step 1 - E_{2-alpha}(-t_n^{2-alpha}) (15.25)-(15.26):
        overshoot %, normalized peak time and 10 % / 90 % times.
    peak_by_mass : tuple of float
        Peak of the physical step for each payload (K_c = 0.02): all equal.
    pd_ideal, pd_real : tuple of float
        (omega_cg, phase margin) of the PD (15.28) on omega0^2/s^2 and on P(s).
    final_real : tuple of (float, float, float)
        (m, omega_cg, pm) of R_e = 0.25 + 0.02 s^0.85 (15.37) on P(s).
    final_steps : tuple of (float, float, float)
        (m, overshoot %, time to 90 % in s) of the unit step of (15.37) on
        P(s) (exact FO step response, about 1e-3 accurate).
    fo_only_at_10 : float
        Output at t = 10 s of the FO-only R_e = 0.02 s^0.85 on P(s): the
        loop is about 0.45 s^-0.15 at low frequency, so it creeps (the book's
        "settling time gets longer").
    final_ideal : tuple of float
        (omega_cg, pm) of (15.37) on omega0^2/s^2.
    interlacing : tuple of (float, bool)
        (mn, interlacing holds for six modes) for the normalized beam.
    spillover : tuple of (float, bool)
        (c_hat/c, closed loop stable) of the six-mode beam with (15.37) and
        the estimator (15.32), M = 1, beam mn = 1 scaled to omega0 (Lemma
        15.1: stable for c_hat >= c; here also unstable for c_hat < c).
    printed_rd_max_pole : float
        Largest |pole| of the printed R_d(z) (1.0204: unstable).
    printed_rd_gain_1 : float
        |R_d(e^{j T})| of the printed filter at 1 rad/s (ideal 1).
    rd_max_pole : float
        Largest |pole| of the regenerated 5th-order R_d(z), kept in
        second-order sections (inside 1).
    rd_rounded_max_pole : float
        Largest |pole| of the same filter expanded to one polynomial in
        z^-1 with 4-decimal coefficients, as printed.
    rd_max_rel_error : float
        max |R_d(e^{j w T})/(j w)^-0.15 - 1| of the regenerated filter over
        0.1-10 rad/s.
    controller_rel_error_wcg : float
        |R_e(z)/(0.25 + 0.02 (j w)^0.85) - 1| of (15.38) at omega_cg = 6.
    """

    omega0: float
    masses: tuple[float, ...]
    omega0_by_mass: tuple[float, ...]
    alpha: float
    kc: float
    kc_printed_rule: float
    wcg_book_kc: float
    pm_ideal: float
    overshoot_ideal: float
    tn_peak: float
    tn_10: float
    tn_90: float
    peak_by_mass: tuple[float, ...]
    pd_ideal: tuple[float, float]
    pd_real: tuple[float, float]
    final_real: tuple[tuple[float, float, float], ...]
    final_steps: tuple[tuple[float, float, float], ...]
    fo_only_at_10: float
    final_ideal: tuple[float, float]
    interlacing: tuple[tuple[float, bool], ...]
    spillover: tuple[tuple[float, bool], ...]
    printed_rd_max_pole: float
    printed_rd_gain_1: float
    rd_max_pole: float
    rd_rounded_max_pole: float
    rd_max_rel_error: float
    controller_rel_error_wcg: float


def _ideal_step(tn: float, a: float) -> float:
    from ..special import mittag_leffler

    return 1.0 - float(np.real(mittag_leffler(-(tn**a), a)))


def _physical_peak(k: float, a2: float) -> float:
    """Peak of 1 - E_a2(-k t^a2) found in physical time (no normalization)."""
    sc = k ** (-1.0 / a2)
    r = sopt.minimize_scalar(
        lambda t: -_ideal_step(t / sc, a2),
        bounds=(2.0 * sc, 6.0 * sc),
        method="bounded",
        options={"xatol": 1e-12 * sc},
    )
    return -float(r.fun)


def _step_over_t90(re: FOTF, P: FOTF) -> tuple[float, float]:
    """(overshoot %, first time at 90 %) of the unit step of R_e P/(1 + R_e P)."""
    from ..analysis import step_response

    t = np.linspace(0.0, 3.0, 3001)
    y = np.asarray(step_response(re * P / (1 + re * P), t).outputs, dtype=float)
    return max(0.0, float(np.max(y)) - 1.0) * 100.0, float(t[int(np.argmax(y >= 0.9))])


def _margin(L: FOTF) -> tuple[float, float]:
    from ..analysis import margin

    _gm, pm, _wpc, wgc = margin(L)
    return float(wgc), float(pm)


def _spillover_stable(arm: FlexibleArm, re: FOTF, ratio: float, mn: float) -> bool:
    from ..analysis import stability

    p, z = beam_mode_frequencies(mn, 6)
    scale = arm.omega0 / p[0]
    s2 = _poly([1.0, 0.0, 0.0])
    D = _poly([1.0])
    N = _poly([1.0])
    for w in p * scale:
        D = D * _poly([1.0, 0.0, float(w) ** 2])
    for w in z[:5] * scale:
        N = N * _poly([1.0, 0.0, float(w) ** 2])
    # characteristic equation of (15.34): c_hat R_e D + c (1 - R_e) s^2 N = 0
    char = ratio * re * D + (1 - re) * s2 * N
    return bool(stability(FOTF(1.0) / char).stable)


def _sos_response(sos: FloatArray, w: FloatArray, T: float) -> FloatArray:
    import scipy.signal as ssig
    _, h = ssig.sosfreqz(sos, worN=w * T)
    return np.asarray(h)


def _rd_response(b: FloatArray, a: FloatArray, w: FloatArray, T: float) -> FloatArray:
    zi = np.exp(-1j * w * T)
    return np.asarray(np.polyval(b[::-1], zi) / np.polyval(a[::-1], zi))


def flexible_arm_study() -> FlexibleArmStudy:
    """Run the flexible-arm study of Book Ch. 15 (about 3 s).

    Parameters
    ----------
    None

    Returns
    -------
    FlexibleArmStudy
        The reproduced numbers (see its attributes).

    Notes
    -----
    Specifications phi_m = 76.5 deg, omega_cg = 6 rad/s (L7097). The ideal
    step is evaluated through the Mittag-Leffler function (15.25) to about
    1e-14; margins by :func:`focontrol.margin`; the spillover test by
    :func:`focontrol.stability` (argument principle) on the exact
    characteristic quasi-polynomial. The digital s^-0.15 is fitted with
    :func:`focontrol.approx.fit_frequency` (orders 5/5, 10^-2..10^2 rad/s,
    stable poles) and discretized by Tustin prewarped at omega_cg with
    T = 0.002 s (python-control ``sample_system``).

    References
    ----------
    Book §15.5-§15.6, eqs. (15.18)-(15.38), Table 15.1; docs/errata.md
    E14.13, E14.14, E14.16, E14.19, E14.20.
    """
    import scipy.signal as ssig

    from ..analysis import step_response
    from ..approx import fit_frequency
    from ..design import fopid

    arm = flexible_arm()
    w0 = arm.omega0
    masses = (0.6, 1.9, 3.2, 6.0)
    arms = [flexible_arm(m) for m in masses]
    pm_spec, wcg = 76.5, 6.0
    alpha = 2.0 * pm_spec / 180.0
    a2 = 2.0 - alpha
    kc = wcg**a2 / w0**2
    L_book = FOTF(0.02 * w0**2, -a2, 1.0)
    wg_book, pm_ideal = _margin(L_book)

    def neg(t: float) -> float:
        return -_ideal_step(t, a2)

    res = sopt.minimize_scalar(neg, bounds=(2.0, 6.0), method="bounded", options={"xatol": 1e-10})
    tn_peak = float(res.x)
    over = (-float(res.fun) - 1.0) * 100.0
    tn10 = float(sopt.brentq(lambda t: _ideal_step(t, a2) - 0.1, 1e-4, 1.0, xtol=1e-14))
    tn90 = float(sopt.brentq(lambda t: _ideal_step(t, a2) - 0.9, 0.5, 3.0, xtol=1e-14))
    peaks = tuple(_physical_peak(0.02 * x.omega0**2, a2) for x in arms)
    # (15.28) read as u = 0.305 (r - theta_t) - 0.013 dtheta_t: loop 0.305 + 0.013 s
    pd = fopid(0.305, 0.0, 0.013)
    re = FOTF([0.25, 0.02], [0.0, 0.85], 1.0)
    final_real = tuple((a.m, *_margin(re * a.outer_plant)) for a in arms[:3])
    final_steps = tuple((a.m, *_step_over_t90(re, a.outer_plant)) for a in arms[:3])
    ro = FOTF(0.02, [0.85], 1.0)
    yo = step_response(ro * arm.outer_plant / (1 + ro * arm.outer_plant), np.linspace(0, 10, 2001))
    inter = []
    for mn in (100.0, 10.0, 1.0, 0.5, 0.1):
        p, z = beam_mode_frequencies(mn, 6)
        inter.append((mn, bool(np.all(p[:-1] < z[:-1]) and np.all(z[:-1] < p[1:]))))
    spill = tuple((r, _spillover_stable(arm, re, r, 1.0)) for r in (0.5, 0.9, 1.0, 1.5))
    b, a = (np.asarray(v) for v in PRINTED_RD)
    T = 0.002
    w = np.logspace(-2, 2, 400)
    fit = fit_frequency(w, (1j * w) ** -0.15, 5, 5, stable=True)
    # Tustin prewarped at wcg, pole by pole: s = c (z - 1)/(z + 1), c = wcg/tan(wcg T/2)
    cw = wcg / math.tan(wcg * T / 2.0)
    zz, pz, kz = ssig.bilinear_zpk(
        np.asarray(fit.zeros()), np.asarray(fit.poles()), float(np.real(fit.num[0][0][0])), cw / 2.0
    )
    sos = ssig.zpk2sos(zz, pz, kz)
    sec_poles = np.concatenate([np.roots(sec[3:]) for sec in sos])
    wt = np.logspace(-1, 1, 200)
    hz = _sos_response(sos, wt, T)
    rel = float(np.max(np.abs(hz / (1j * wt) ** -0.15 - 1.0)))
    zc = np.exp(1j * wcg * T)
    rez = 0.25 + 0.02 * (1 - 1 / zc) / T * _sos_response(sos, np.array([wcg]), T)[0]
    # the same filter expanded to one 5th-order polynomial with 4 decimals, as printed
    _bz, az = ssig.zpk2tf(zz, pz, kz)
    az4 = np.round(np.real(az) / np.real(az[0]), 4)
    return FlexibleArmStudy(
        omega0=w0,
        masses=masses,
        omega0_by_mass=tuple(x.omega0 for x in arms),
        alpha=alpha,
        kc=kc,
        kc_printed_rule=wcg / w0**2,
        wcg_book_kc=wg_book,
        pm_ideal=pm_ideal,
        overshoot_ideal=over,
        tn_peak=tn_peak,
        tn_10=tn10,
        tn_90=tn90,
        peak_by_mass=peaks,
        pd_ideal=_margin(pd * arm.ideal_plant),
        pd_real=_margin(pd * arm.outer_plant),
        final_real=final_real,
        final_steps=final_steps,
        fo_only_at_10=float(np.asarray(yo.outputs)[-1]),
        final_ideal=_margin(re * arm.ideal_plant),
        interlacing=tuple(inter),
        spillover=spill,
        printed_rd_max_pole=float(np.max(np.abs(np.roots(a)))),
        printed_rd_gain_1=float(np.abs(_rd_response(b, a, np.array([1.0]), T))[0]),
        rd_max_pole=float(np.max(np.abs(sec_poles))),
        rd_rounded_max_pole=float(np.max(np.abs(np.roots(az4)))),
        rd_max_rel_error=rel,
        controller_rel_error_wcg=float(abs(rez / (0.25 + 0.02 * (1j * wcg) ** 0.85) - 1.0)),
    )
