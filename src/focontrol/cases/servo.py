"""The mechatronic servo platform of Book Chapter 17 and its FO designs.

Plants (Book §17.2): the position servo G_1(s) = 1.4 e^(-0.05 s)/(s (0.7 s + 1))
(17.1) and the velocity servo G_2(s) = 1.4 e^(-0.05 s)/(0.7 s + 1) (17.2),
with a ``gain`` factor for the brake (the book's robustness tests use 0.5
and 2). Designs, each from one function:

* :func:`position_servo_design` -- the FOLLC of §17.2.1 (omega_cg = 2.2,
  phi_m = 80 deg, k' = 1) by :func:`focontrol.design.tune_follc`, next to
  the printed C_1(s) re-measured;
* :func:`velocity_servo_design` -- the FOLLC of §17.2.2 designed on G_2/s
  (omega_cg = 4, phi_m = 80 deg, k' = 1), next to the printed C_2(s);
* :func:`servo_relay_autotuning` -- §17.3: the relay estimates from the
  printed measurement, the PI^lambda D^mu they give, and the whole
  procedure (:func:`focontrol.design.autotune_fopid`) run on the model G_1.

The printed numbers that do not hold are listed in docs/errata.md E17.1-E17.9.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

from .._validation import check_real
from ..design._factor_loop import measure_factor_loop
from ..design.autotune import autotune_fopid, design_from_relay
from ..design.factor_tf import FactorTF
from ..design.follc import follc, tune_follc
from ..design.relay import relay_estimate
from ..design.result import TuningResult
from ..lti import FOTF, fotf

__all__ = [
    "RelayAutotuning",
    "ServoDesign",
    "position_servo",
    "position_servo_design",
    "servo_relay_autotuning",
    "velocity_servo",
    "velocity_servo_design",
]


def position_servo(gain: float = 1.0) -> FOTF:
    """Position servo G_1(s) = 1.4 gain e^(-0.05 s)/(s (0.7 s + 1)) (Book (17.1)).

    Parameters
    ----------
    gain : float, default 1
        Factor on the static gain (the brake changes it), gain > 0.

    Returns
    -------
    FOTF
        The plant; the 0.05 s delay is five samples at T = 0.01 s.

    Raises
    ------
    ValueError
        If gain <= 0.

    Notes
    -----
    Exact model, O(1).

    References
    ----------
    Book §17.2.1, eq. (17.1).
    """
    k = check_real("gain", gain, gt=0.0)
    return fotf(f"{1.4 * k!r}*exp(-0.05s)/(s*(0.7s+1))")


def velocity_servo(gain: float = 1.0) -> FOTF:
    """Velocity servo G_2(s) = 1.4 gain e^(-0.05 s)/(0.7 s + 1) (Book (17.2)).

    Parameters
    ----------
    gain : float, default 1
        Factor on the static gain, gain > 0.

    Returns
    -------
    FOTF
        The plant.

    Raises
    ------
    ValueError
        If gain <= 0.

    Notes
    -----
    Exact model, O(1).

    References
    ----------
    Book §17.2.2, eq. (17.2).
    """
    k = check_real("gain", gain, gt=0.0)
    return fotf(f"{1.4 * k!r}*exp(-0.05s)/(0.7s+1)")


@dataclass(frozen=True, eq=False)
class ServoDesign:
    """A §17.2 FOLLC design next to the book's printed controller.

    Attributes
    ----------
    plant : FOTF
        The servo plant (G_1 or G_2).
    design : TuningResult
        :func:`focontrol.design.tune_follc` at the book's specifications
        and order (for the velocity servo, on G_2/s; its controller then
        includes the 1/s).
    book_controller : FactorTF
        The printed controller C_1(s) or C_2(s).
    book : dict of str to float
        The printed controller re-measured on the exact loop: ``c_db`` and
        ``c_deg`` (C at the book's evaluation frequency ``w_eval``),
        ``l_db`` and ``l_deg`` (the loop there), ``wcp``, ``pm``, ``stable``.
    """

    plant: FOTF
    design: TuningResult
    book_controller: FactorTF
    book: dict[str, float]


def _remeasure(C: FactorTF, g: FOTF, w_eval: float) -> dict[str, float]:
    c = complex(C(1j * w_eval))
    L = C * g
    lv = complex(L(1j * w_eval))
    m = measure_factor_loop(L, w_eval)
    return {
        "w_eval": w_eval,
        "c_db": 20 * math.log10(abs(c)),
        "c_deg": math.degrees(cmath.phase(c)),
        "l_db": 20 * math.log10(abs(lv)),
        "l_deg": math.degrees(cmath.phase(lv)) - (360.0 if cmath.phase(lv) > 0 else 0.0),
        "wcp": m["wcp"],
        "pm": m["pm"],
        "stable": m["stable"],
    }


def position_servo_design(alpha: float | str | None = 0.7020, gain: float = 1.0) -> ServoDesign:
    """FOLLC of Book §17.2.1 for the position servo, and the printed C_1.

    Parameters
    ----------
    alpha : float, "flat" or None, default 0.7020
        Order passed to :func:`focontrol.design.tune_follc` (the book's
        0.7020; ``"flat"`` the smallest admissible, None the least
        high-frequency gain).
    gain : float, default 1
        Plant gain factor, gain > 0.

    Returns
    -------
    ServoDesign
        The design at omega_cg = 2.2 rad/s, phi_m = 80 deg, k' = 1
        (K_v = 1.4, docs/errata.md E17.1) and the printed
        C_1(s) = ((2.0161 s + 1)/(0.0015 s + 1))^0.7020 re-measured at
        2.2176 rad/s (the frequency the book evaluates).

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    At alpha = 0.7020, (8.7) gives x = 5.15e-3, lambda = 2.006 (the printed
    x = 7.4012e-4 belongs to alpha = 0.6886). The printed C_1 has 9.2803 dB
    (printed 9.8203) and 54.196 deg at 2.2176 rad/s; its loop crosses over at
    2.2073 rad/s with PM 80.74 deg (docs/errata.md E17.2-E17.4). About 0.2 s.

    References
    ----------
    Book §17.2.1, eqs. (17.1), C_1(s); §8.2.
    """
    g = position_servo(gain)
    res = tune_follc(g, 1.4 * float(gain), 2.2, 80.0, alpha=alpha)
    C1 = follc(1.0, 2.0161, 7.4012e-4, 0.7020)
    return ServoDesign(g, res, C1, _remeasure(C1, g, 2.2176))


def velocity_servo_design(alpha: float | str | None = 0.85, gain: float = 1.0) -> ServoDesign:
    """FOLLC with integrator of Book §17.2.2 for the velocity servo, and the printed C_2.

    Parameters
    ----------
    alpha : float, "flat" or None, default 0.85
        Order passed to :func:`focontrol.design.tune_follc` (the book's
        0.85).
    gain : float, default 1
        Plant gain factor, gain > 0.

    Returns
    -------
    ServoDesign
        The FOLLC designed on G_2/s at omega_cg = 4 rad/s, phi_m = 80 deg,
        k' = 1, with the integrator included in ``design.controller``; and
        the printed C_2(s) = (1/s)((3.1394 s + 1)/(0.0047 s + 1))^0.85
        re-measured at 4 rad/s.

    Raises
    ------
    ValueError
        If an argument is out of range.

    Notes
    -----
    (8.7) at alpha = 0.85 gives x = 1.26e-3, lambda = 3.088 (printed 0.0015
    and 3.1394). The printed C_2 has 6.662 dB and -18.287 deg at 4 rad/s
    (printed 6.6871 dB, -18.3488 deg), the loop +0.12 dB and -100.09 deg
    (docs/errata.md E17.4). About 0.2 s.

    References
    ----------
    Book §17.2.2, eq. (17.2), C_2(s); §8.2.
    """
    g = velocity_servo(gain)
    integ = fotf("1/s")
    res = tune_follc(g * integ, 1.4 * float(gain), 4.0, 80.0, alpha=alpha)
    C = res.controller
    if isinstance(C, FactorTF):
        res = TuningResult(C * integ, res.params, res.achieved, res.success, res.message)
    C2 = FactorTF(1.0, ((3.1394, 1.0, 0.0047, 1.0, 0.85),), integ)
    return ServoDesign(g, res, C2, _remeasure(C2, g, 4.0))


@dataclass(frozen=True, eq=False)
class RelayAutotuning:
    """The §17.3 relay auto-tuning, from the printed data and simulated.

    Attributes
    ----------
    estimates : dict of str to float
        From the printed measurement (d = 6, theta_a = 0.2326 s,
        a = 1.8701, T_u = 2.7571 s): ``wu``, ``gain_db``, ``phase_deg``
        (9.4)-(9.5).
    pi_slope : float
        Phase slope (s) of the printed PI^lambda (17.3) at w_u.
    book_design : TuningResult
        PI^lambda D^mu from the printed estimates with the book's
        lambda = 0.8468, lambda_1 = 1/2.3 and mu = 0.8160, re-measured on
        the model G_1.
    simulated : TuningResult
        :func:`focontrol.design.autotune_fopid` on G_1 with the book's relay
        settings (d = 6, theta(-1) = 0.1 s, theta(0) = 0.04 s).
    """

    estimates: dict[str, float]
    pi_slope: float
    book_design: TuningResult
    simulated: TuningResult


def servo_relay_autotuning(gain: float = 1.0) -> RelayAutotuning:
    """Book §17.3: relay auto-tuning of PI^lambda D^mu (omega_cg = 2.3, phi_m = 60 deg).

    Parameters
    ----------
    gain : float, default 1
        Gain factor of the simulated plant G_1, gain > 0.

    Returns
    -------
    RelayAutotuning
        The estimates from the printed measurement (w_u = 2.2789 rad/s,
        |G| = -12.2239 dB, arg G = -149.63 deg), the slope of the printed
        PI^lambda (0.1858 s, not the printed 0.2568: docs/errata.md E17.5),
        the printed design re-measured on G_1 (PM 54.4 deg at 2.83 rad/s:
        the experiment's plant is not G_1, E17.9) and the procedure run on
        G_1.

    Raises
    ------
    ValueError
        If gain <= 0.

    Notes
    -----
    The simulated procedure takes a few relay experiments (~2 s).

    References
    ----------
    Book §17.3, eqs. (17.3)-(17.5); §9.2-9.4.
    """
    g = position_servo(gain)
    wu = 2 * math.pi / 2.7571
    gu, pu = relay_estimate(1.8701, wu, 6.0, 0.2326)
    est = {"wu": wu, "gain_db": 20 * math.log10(gu), "phase_deg": pu}
    lam, lam1 = 0.8468, 1 / 2.3
    slope = lam * lam1 / (1 + (lam1 * wu) ** 2)
    book = design_from_relay(g, wu, gu, pu, -0.2568, 2.3, 60.0, zero_at="wc", lam=lam, mu=0.8160)
    sim = autotune_fopid(g, 2.3, 60.0, d=6.0, delays=(0.1, 0.04))
    return RelayAutotuning(est, slope, book, sim)
