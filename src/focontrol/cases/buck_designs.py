"""Linear Bode-ideal-loop designs for the buck converter (Book §18.3).

Four voltage compensators for the printed plant G(z) of (18.16), each
designed for the reference loop K_c/w^lambda (K_c = omega_c^lambda,
lambda = 2(pi - phi_m)/pi, (18.22)):

* D_o -- minimum-phase compensation K_c/(w^lambda G_mp(w)) (18.21); the
  all-pass A(w) of (18.20) stays in the loop (18.23);
* D_1 -- the Smith-predictor structure of Fig. 18.3 with A(w) in place of
  the delay (18.24)-(18.25);
* D_2 -- phase-lag compensation: D_o designed for phi'_m = phi_m - angle
  A(j omega_c) (18.26);
* D(z) -- the discrete Bode ideal loop K_c/Delta(z)^lambda (18.27)-(18.28).

Each design is reported twice: in the w plane (closed form, margins by
:func:`focontrol.margin`) and as the causal digital controller the book
implements, with the fractional part discretized by CFE + Tustin of order
5 (:func:`focontrol.discretize`, method "tustin-cfe") and the integer
part of lambda by Tustin (D_o, D_1) or by the forward-rectangular rule
(D(z), which supplies the z^-1 that 1/G(z) lacks; docs/errata.md E18.6).
Under Tustin the all-pass A(w) is exactly z^-1, so G_mp(z) = z G(z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from .._typing import FloatArray
from .._validation import check_int, check_real
from ..analysis import margin
from ..approx import DiscreteFilter, discretize
from ..design import ideal_loop
from ..lti import fotf
from .buck import BuckConverter, buck_converter

__all__ = ["BuckLinearDesign", "BuckLinearDesigns", "bode_ideal_parameters", "buck_linear_designs"]


@dataclass(frozen=True)
class BuckLinearDesign:
    """One linear compensator of Book §18.3.

    Attributes
    ----------
    name : str
        "D_o", "D_1", "D_2" or "D_z".
    K_c, lam : float
        Gain and order of the reference loop K_c/w^lam used.
    pm_w, wc_w : float
        Phase margin (deg) and gain crossover (rad/s) of the design loop:
        the w-plane loop (D_1: the nominal loop K_c/w^lam the predictor
        shapes; D_z: K_c/Delta(z)^lam with the Tustin Delta, exact order,
        which is what the book's 63.92 deg at 1.31e3 rad/s measures).
    controller : DiscreteFilter
        Digital controller from the voltage error to v-bar (input of
        (18.16)), sampling period T.
    loop : DiscreteFilter
        Digital loop controller x G(z).
    pm_z, wc_z : float
        Phase margin (deg) and crossover (rad/s) of ``loop``, the
        implemented digital loop (smallest margin over its crossovers).
    """

    name: str
    K_c: float
    lam: float
    pm_w: float
    wc_w: float
    controller: DiscreteFilter
    loop: DiscreteFilter
    pm_z: float
    wc_z: float


@dataclass(frozen=True)
class BuckLinearDesigns:
    """The four designs of Book §18.3 and the all-pass phase they face.

    Attributes
    ----------
    D_o, D_1, D_2, D_z : BuckLinearDesign
        The designs (see the module docstring).
    allpass_phase : float
        angle A(j omega_c) in degrees (-37.556 at omega_c = 1360).
    phi_m_lag : float
        phi'_m = phi_m - angle A(j omega_c), the D_2 specification (deg).
    """

    D_o: BuckLinearDesign
    D_1: BuckLinearDesign
    D_2: BuckLinearDesign
    D_z: BuckLinearDesign
    allpass_phase: float
    phi_m_lag: float


def _phase_margin(loop: DiscreteFilter) -> tuple[float, float]:
    """Smallest phase margin over the gain crossovers of a digital loop.

    Crossovers are bracketed on 4000 log-spaced frequencies in
    [1e-3, 0.9999] pi/T and refined by brentq (1e-12 relative); (inf,
    nan) without crossover.
    """
    wn = math.pi / loop.dt
    w = np.geomspace(1e-3 * wn, 0.9999 * wn, 4000)
    mag = np.abs(loop.frequency_response(w)) - 1.0
    best = (math.inf, math.nan)
    for i in np.nonzero(np.sign(mag[:-1]) != np.sign(mag[1:]))[0]:
        wc = scipy.optimize.brentq(
            lambda x: float(np.abs(loop.frequency_response(x))) - 1.0, w[i], w[i + 1], rtol=1e-12
        )
        pm = 180.0 + math.degrees(float(np.angle(loop.frequency_response(wc))))
        pm = (pm + 180.0) % 360.0 - 180.0
        if pm < best[0]:
            best = (pm, float(wc))
    return best


def _add(a: FloatArray, b: FloatArray) -> FloatArray:
    """Sum of two polynomials in ascending powers of z^-1."""
    out = np.zeros(max(a.size, b.size))
    out[: a.size] += a
    out[: b.size] += b
    return out


def bode_ideal_parameters(phi_m: float, omega_c: float) -> tuple[float, float]:
    """Gain and order of Bode's ideal loop K_c/w^lambda (Book (18.22)).

    Parameters
    ----------
    phi_m : float
        Phase margin in degrees, 0 < phi_m < 180.
    omega_c : float
        Gain-crossover frequency in rad/s, > 0.

    Returns
    -------
    K_c : float
        omega_c^lambda.
    lam : float
        2 (pi - phi_m)/pi with phi_m in rad, i.e. (180 - phi_m)/90.

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    Exact; O(1). phi_m = 64 deg, omega_c = 1360 give lam = 1.28889,
    K_c = 10934 (printed 1.29 and 1.1e4).

    References
    ----------
    Book §18.3, eq. (18.22).
    """
    pm = check_real("phi_m", phi_m, gt=0.0, lt=180.0)
    wc = check_real("omega_c", omega_c, gt=0.0)
    lam = (180.0 - pm) / 90.0
    return wc**lam, lam


def buck_linear_designs(
    model: BuckConverter | None = None,
    *,
    phi_m: float = 64.0,
    omega_c: float = 1360.0,
    printed: bool = True,
    N: int = 5,
) -> BuckLinearDesigns:
    """The four linear designs of Book §18.3 for the printed G(z).

    Parameters
    ----------
    model : BuckConverter, optional
        Plant models (default :func:`focontrol.cases.buck_converter`);
        its printed G(z) and T are used.
    phi_m : float, default 64
        Phase-margin specification in degrees, 0 < phi_m < 180.
    omega_c : float, default 1360
        Crossover specification in rad/s, 0 < omega_c < pi/T.
    printed : bool, default True
        Use the book's rounded parameters (K_c = 1.1e4, lam = 1.29; D_2:
        K_c = 532, lam = 0.87) when the specifications are the book's;
        False: the unrounded values of (18.22).
    N : int, default 5
        Order of the CFE + Tustin approximations, N >= 1.

    Returns
    -------
    BuckLinearDesigns
        The designs with their design-loop and digital margins. With the
        defaults, design loops: D_o 26.40 deg at 1357.9 rad/s (printed
        26.21, docs/errata.md E18.5); D_1 nominal 63.9 deg at 1357.9; D_2
        64.17 deg at 1359.0 (printed 64.01 at 1.36e3); D_z 63.9 deg at
        1309.1 (printed 63.92 at 1.31e3); all-pass phase -37.556 deg.
        Implemented with CFE + Tustin order 5: D_o 26.37 deg at 1309.6,
        D_1 54.4 deg at 908.6 (printed 63.65 at 1.2e3, not reproduced),
        D_2 64.15 deg at 1310.5, D_z 44.3 deg at 1366.7 (the
        forward-rectangular integrator lags by omega T/2 = 19.6 deg).

    Raises
    ------
    ValueError
        If an argument is out of range (the message names it), or if
        D_2's order phi'_m leaves (0, 2).
    TypeError
        If ``model`` is not a BuckConverter.

    Notes
    -----
    Closed forms plus four CFE filters and four margin computations; a few
    milliseconds.

    References
    ----------
    Book §18.3, eqs. (18.21)-(18.28), §18.5.1; docs/errata.md E18.4-E18.6.
    """
    m = buck_converter() if model is None else model
    if not isinstance(m, BuckConverter):
        raise TypeError(f"model must be a BuckConverter, got {type(model).__name__}")
    T = 0.5e-3
    wc_spec = check_real("omega_c", omega_c, gt=0.0, lt=math.pi / T)
    order = check_int("N", N, ge=1)
    kc, lam = bode_ideal_parameters(phi_m, wc_spec)
    ang_a = -2.0 * math.degrees(math.atan(wc_spec / m.p))
    phi_lag = float(phi_m) - ang_a
    if not 0.0 < phi_lag < 180.0:
        raise ValueError(f"phi_m = {phi_m!r} gives phi'_m = {phi_lag!r} outside (0, 180) for D_2")
    kc2, lam2 = bode_ideal_parameters(phi_lag, wc_spec)
    book = printed and float(phi_m) == 64.0 and wc_spec == 1360.0
    if book:
        kc, lam, kc2, lam2 = 1.1e4, 1.29, 532.0, 0.87
    # Polynomials in q = z^-1 (ascending powers).
    g_num = m.k * np.array([0.0, m.c[0], m.c[1]])
    g_den = np.array(m.d)
    ap = fotf(f"(-s+{m.p!r})/(s+{m.p!r})")

    def design(
        name: str,
        k_gain: float,
        order_: float,
        num: FloatArray,
        den: FloatArray,
        pm_w: float,
        wc_w: float,
    ) -> BuckLinearDesign:
        ctrl = DiscreteFilter(num, den, dt=T, method="tustin-cfe")
        loop = DiscreteFilter(
            np.convolve(num, g_num), np.convolve(den, g_den), dt=T, method="tustin-cfe"
        )
        pm_z, wc_z = _phase_margin(loop)
        return BuckLinearDesign(
            name, k_gain, order_, pm_w, wc_w, ctrl, loop, float(pm_z), float(wc_z)
        )

    def cfe_int(
        alpha: float, integ: tuple[FloatArray, FloatArray]
    ) -> tuple[FloatArray, FloatArray]:
        """s^-alpha: CFE + Tustin of the fractional part times ``integ`` if alpha > 1."""
        if alpha > 1.0:
            f = discretize(-(alpha - 1.0), T, method="tustin-cfe", N=order)
            return np.convolve(f.b, integ[0]), np.convolve(f.a, integ[1])
        f = discretize(-alpha, T, method="tustin-cfe", N=order)
        return f.b, f.a

    tust = (T / 2.0 * np.array([1.0, 1.0]), np.array([1.0, -1.0]))
    fr = (T * np.array([0.0, 1.0]), np.array([1.0, -1.0]))
    inv_n, inv_d = np.array(m.d), m.k * np.array(m.c)  # 1/G_mp(z) = 1/(z G(z))
    wc1 = kc ** (1.0 / lam)
    # D_o = K_c s^-lam / G_mp; the loop is K_c s^-lam z^-1, i.e. (18.23).
    l0n, l0d = cfe_int(lam, tust)
    l0n = kc * l0n
    _, pm_o, _, wco = margin(ideal_loop(wc1, lam) * ap)
    d_o = design("D_o", kc, lam, np.convolve(l0n, inv_n), np.convolve(l0d, inv_d), pm_o, wco)
    # D_1 = D_o/(1 + D_o G_mp (1 - z^-1)) = L0/(G_mp (1 + L0 (1 - z^-1))), (18.24).
    pred = _add(l0d, np.convolve(l0n, [1.0, -1.0]))
    _, pm_1, _, wc_1 = margin(ideal_loop(wc1, lam))
    d_1 = design("D_1", kc, lam, np.convolve(l0n, inv_n), np.convolve(pred, inv_d), pm_1, wc_1)
    # D_2 = K_c2 s^-lam2 / G_mp, designed for phi'_m, (18.26).
    l2n, l2d = cfe_int(lam2, tust)
    _, pm_2, _, wc_2 = margin(ideal_loop(kc2 ** (1.0 / lam2), lam2) * ap)
    d_2 = design(
        "D_2", kc2, lam2, kc2 * np.convolve(l2n, inv_n), np.convolve(l2d, inv_d), pm_2, wc_2
    )
    # D(z) = K_c Delta^-lam / G(z), (18.28): the forward-rectangular z^-1 cancels
    # the z^+1 of 1/G(z) = 1/(z^-1 G_mp(z)), so D(z) = K_c [FR z] CFE / G_mp.
    if lam <= 1.0:
        raise ValueError(
            f"the discrete Bode-ideal design needs lambda > 1 (causality), got {lam!r}"
        )
    zn, zd = cfe_int(lam, (fr[0][1:], fr[1]))
    # Design loop K_c/Delta(z)^lam with the Tustin Delta (non-causal with 1/G):
    # |Delta(e^{j w T})| = (2/T) tan(w T/2), phase exactly -lam 90 deg.
    _, pm_z0, _, wc_tust = margin(ideal_loop(wc1, lam))
    wc_z0 = 2.0 / T * math.atan(wc_tust * T / 2.0)
    d_z = design("D_z", kc, lam, kc * np.convolve(zn, inv_n), np.convolve(zd, inv_d), pm_z0, wc_z0)
    return BuckLinearDesigns(d_o, d_1, d_2, d_z, ang_a, phi_lag)
