"""FO PID-type controllers as FOTF models (Book Chapter 4, §15.5, §16.4, §16.7).

Constructors of the controllers used by the tuning methods of Chapters 5-7
and 16: the parallel PI^lambda D^mu of (4.18) and its special cases, the
FPI (K_p s + K_i)/s^lambda of (16.9), Lurie's TID, and Bode's ideal loop
(omega_c/s)^alpha of §4.1 and (15.21) as a reference model, plus the
"standard" parameterizations of §4.3 (eqs. (4.15), (4.16), (4.18)).
All controllers are exact FOTFs: no approximation is made here
(realizations are in :mod:`focontrol.approx` and :mod:`focontrol.realtime`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import check_option, check_real
from ..lti.fotf import FOTF
from ..lti.fpoly import FPoly

__all__ = [
    "StandardForm",
    "fopd",
    "fopi",
    "fopid",
    "fpi",
    "from_standard_form",
    "ideal_loop",
    "standard_form",
    "tid",
]


def _gain(name: str, x: object) -> float:
    return check_real(name, x)


def _order(name: str, x: object, hi: float = 2.0) -> float:
    return check_real(name, x, ge=0.0, le=hi)


def _times_pi_factor(c: FOTF, eta: float) -> FOTF:
    if eta == 0.0:
        return c
    return c * FOTF(FPoly([1.0, eta], [1.0, 0.0]), None, FPoly([1.0], [1.0]))


def fopid(Kp: float, Ki: float, Kd: float, lam: float = 1.0, mu: float = 1.0) -> FOTF:
    """Parallel PI^lambda D^mu controller Kp + Ki s^-lam + Kd s^mu.

    Parameters
    ----------
    Kp, Ki, Kd : float
        Proportional, integral and derivative gains (any real values).
    lam : float, default 1
        Integration order, 0 <= lam <= 2.
    mu : float, default 1
        Differentiation order, 0 <= mu <= 2.

    Returns
    -------
    FOTF
        (Kd s^(lam+mu) + Kp s^lam + Ki) / s^lam (simplified: zero terms are
        dropped, equal orders merged).

    Raises
    ------
    ValueError
        If an order is outside [0, 2] or a value is not finite.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    lam = mu = 1 is the integer PID (4.14); Book Fig. 4.7 (the (lam, mu)
    plane). The model is exact; cost O(1).

    References
    ----------
    Book §4.3.2, eqs. (4.17)-(4.18); §13.4.3, eq. (13.53); Book Ch. 7,
    eq. (7.1).

    Examples
    --------
    >>> fopid(0.6152, 0.01, 4.3867, 0.8968, 0.4773)(1j).real > 0
    True
    """
    kp, ki, kd = _gain("Kp", Kp), _gain("Ki", Ki), _gain("Kd", Kd)
    lm, m = _order("lam", lam), _order("mu", mu)
    num = FPoly([kd, kp, ki], [lm + m, lm, 0.0])
    if num.is_zero():
        return FOTF(0.0)
    return FOTF(num, None, FPoly([1.0], [lm]))


def fopi(Kp: float, Ki: float, lam: float = 1.0, *, eta: float = 0.0) -> FOTF:
    """PI^lambda controller Kp + Ki s^-lam, optionally times (s + eta)/s.

    Parameters
    ----------
    Kp, Ki : float
        Proportional and integral gains (Kp = 0 gives the FO integrator
        Ki/s^lam of Book eq. (16.38)).
    lam : float, default 1
        Integration order, 0 <= lam <= 2.
    eta : float, default 0
        Corner of the low-frequency "PI factor" (s + eta)/s, eta >= 0
        (Book §16.4.2, (16.15)); 0 leaves it out.

    Returns
    -------
    FOTF
        The controller.

    Raises
    ------
    ValueError
        If ``lam`` is outside [0, 2] or ``eta`` < 0.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    The parallel form (5.2) of Chapter 5: K_i = K_p/T_i in terms of the
    integral time of the tuning rule (5.27) (docs/errata.md E4.16).
    Exact; cost O(1).

    References
    ----------
    Book §5.2, eqs. (5.1)-(5.2); §16.7, eqs. (16.38), (16.41), (16.50);
    docs/errata.md E4.16.
    """
    kp, ki = _gain("Kp", Kp), _gain("Ki", Ki)
    lm = _order("lam", lam)
    e = check_real("eta", eta, ge=0.0)
    return _times_pi_factor(fopid(kp, ki, 0.0, lm, 0.0), e)


def fpi(Kp: float, Ki: float, lam: float, *, eta: float = 0.0) -> FOTF:
    """FPI controller (Kp s + Ki)/s^lam of the canal chapter.

    Parameters
    ----------
    Kp, Ki : float
        Gains; K_i = K_p/T_i in the book's notation (16.8).
    lam : float
        Order, 0 <= lam <= 2: lam = 1 is a PI, lam = 0 a PD.
    eta : float, default 0
        Corner of the low-frequency PI factor (s + eta)/s (16.15), eta >= 0.

    Returns
    -------
    FOTF
        Kp s^(1-lam) + Ki s^(-lam), times (s + eta)/s if eta > 0.

    Raises
    ------
    ValueError
        If ``lam`` is outside [0, 2] or ``eta`` < 0.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    High-frequency slope 20(1 - lam) dB/dec, low-frequency phase -90 lam
    degrees. Exact; cost O(1).

    References
    ----------
    Book §16.4.1, eqs. (16.8)-(16.9); §16.4.2, eq. (16.15).

    Examples
    --------
    >>> fpi(3.2, 2.0, 0.37)
    (3.2s + 2)/(s^0.37)
    """
    kp, ki = _gain("Kp", Kp), _gain("Ki", Ki)
    lm = _order("lam", lam)
    e = check_real("eta", eta, ge=0.0)
    num = FPoly([kp, ki], [1.0, 0.0])
    if num.is_zero():
        return FOTF(0.0)
    return _times_pi_factor(FOTF(num, None, FPoly([1.0], [lm])), e)


def fopd(Kp: float, Kd: float, mu: float = 1.0, *, form: str = "parallel") -> FOTF:
    """PD^mu controller Kp + Kd s^mu or Kp (1 + Kd s^mu).

    Parameters
    ----------
    Kp, Kd : float
        Gains.
    mu : float, default 1
        Differentiation order, 0 <= mu <= 2.
    form : {"parallel", "series"}, default "parallel"
        "parallel": Kp + Kd s^mu; "series": Kp (1 + Kd s^mu), the form (6.1)
        of Chapter 6 used by :func:`tune_fopd_motion`.

    Returns
    -------
    FOTF
        The controller.

    Raises
    ------
    ValueError
        If ``mu`` is outside [0, 2] or ``form`` is unknown.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    Exact; cost O(1).

    References
    ----------
    Book §6.1, eq. (6.1); §4.3.2 (lam = 0 in (4.18)).

    Examples
    --------
    >>> fopd(84.56, 0.0534, 0.8593, form="series")
    (4.515504s^0.8593 + 84.56)
    """
    kp, kd = _gain("Kp", Kp), _gain("Kd", Kd)
    m = _order("mu", mu)
    f = check_option("form", form, ("parallel", "series"))
    if f == "series":
        kd = kp * kd
    num = FPoly([kd, kp], [m, 0.0])
    if num.is_zero():
        return FOTF(0.0)
    return FOTF(num)


def tid(Kt: float, n: float, Ki: float, Kd: float) -> FOTF:
    """Tilted-integral-derivative controller Kt s^(-1/n) + Ki/s + Kd s.

    Parameters
    ----------
    Kt : float
        Gain of the "tilted" term.
    n : float
        Tilt: the tilted term has order -1/n, n > 1 (typically 2 to 9).
    Ki, Kd : float
        Integral and derivative gains.

    Returns
    -------
    FOTF
        (Kd s^2 + Kt s^(1-1/n) + Ki)/s.

    Raises
    ------
    ValueError
        If ``n`` <= 1.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    Lurie's TID (US patent 5,371,670, 1994): the proportional term of a PID
    is replaced by the tilted one, whose magnitude falls at -20/n dB/dec.
    Exact; cost O(1).

    References
    ----------
    Lurie (1994), cited in Book §1.2 as a fractional PID variant; Book
    §4.3.2 (the (lam, mu) plane).
    """
    kt, ki, kd = _gain("Kt", Kt), _gain("Ki", Ki), _gain("Kd", Kd)
    nn = check_real("n", n, gt=1.0)
    num = FPoly([kd, kt, ki], [2.0, 1.0 - 1.0 / nn, 0.0])
    if num.is_zero():
        return FOTF(0.0)
    return FOTF(num, None, FPoly([1.0], [1.0]))


def ideal_loop(wc: float, alpha: float) -> FOTF:
    """Bode's ideal loop transfer function (wc/s)^alpha.

    Parameters
    ----------
    wc : float
        Gain-crossover frequency in rad/s, wc > 0.
    alpha : float
        Slope order, 0 < alpha < 2 (the loop falls at -20 alpha dB/dec).

    Returns
    -------
    FOTF
        wc^alpha / s^alpha; its phase margin is 180 (1 - alpha/2) degrees at
        every gain.

    Raises
    ------
    ValueError
        If ``wc`` <= 0 or ``alpha`` is outside (0, 2).
    TypeError
        If an argument is not a real number.

    Notes
    -----
    The reference loop of §4.1 and of the flexible-arm design of §15.5,
    where R_e(s) = K_c s^alpha' with alpha' = 2 phi_m/pi and
    K_c = wc^(2-alpha')/omega_0^2 (corrected (15.27), docs/errata.md E14.13)
    makes K_c omega_0^2/s^2 R_e = ideal_loop(wc, 2 - alpha'). Exact; O(1).

    References
    ----------
    Book §2.3.4 and §4.1 (M4.1); §15.5, eqs. (15.19)-(15.27); errata
    docs/errata.md E14.13.

    Examples
    --------
    >>> import focontrol as foc
    >>> round(foc.margin(ideal_loop(6.0, 1.15))[1], 9)
    76.5
    """
    w = check_real("wc", wc, gt=0.0)
    a = check_real("alpha", alpha, gt=0.0, lt=2.0)
    return FOTF(FPoly([w**a], [0.0]), None, FPoly([1.0], [a]))


@dataclass(frozen=True)
class StandardForm:
    """Standard parameterization of a PI^lambda D^mu (Book §4.3).

    C(s) = k [(s/wf)^(lam+mu) + 2 delta (s/wf)^lam + 1] / s^lam, which for
    lam = mu = 1 is (4.15): k ((s/wc)^2 + 2 delta_c s/wc + 1)/s.

    Attributes
    ----------
    k : float
        Gain (= Ki).
    wf : float
        Frequency of the magnitude minimum region (rad/s),
        (Ki/Kd)^(1/(lam+mu)); sqrt(Ki/Kd) for the PID.
    delta : float
        Damping-like coefficient Kp wf^lam/(2 Ki); Kp/(2 sqrt(Ki Kd)) for
        the PID (4.15) as corrected (docs/errata.md E4.4).
    lam, mu : float
        Orders.
    zeros : tuple of complex or None
        For lam = mu = 1, the zeros -a, -b of the form (4.16)
        C = Kd (s + a)(s + b)/s; None otherwise.
    """

    k: float
    wf: float
    delta: float
    lam: float
    mu: float
    zeros: tuple[complex, complex] | None


def standard_form(
    Kp: float, Ki: float, Kd: float, lam: float = 1.0, mu: float = 1.0
) -> StandardForm:
    """Convert parallel PI^lambda D^mu gains to the standard form.

    Parameters
    ----------
    Kp : float
        Proportional gain.
    Ki, Kd : float
        Integral and derivative gains, both > 0.
    lam, mu : float, default 1
        Orders, 0 < lam, mu <= 2.

    Returns
    -------
    StandardForm
        k, wf, delta (and the (4.16) zeros for the integer PID).

    Raises
    ------
    ValueError
        If Ki or Kd is not positive or an order is out of range.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    (4.18) is garbled in the book; the reading used, by analogy with
    (4.15), is k [(s/wf)^(lam+mu) + 2 delta (s/wf)^lam + 1]/s^lam
    (docs/errata.md E4.6), so Ki = k, Kd = k/wf^(lam+mu),
    Kp = 2 k delta/wf^lam. Exact; O(1).

    References
    ----------
    Book §4.3.1, eqs. (4.14)-(4.16); §4.3.2, eq. (4.18); errata
    docs/errata.md E4.4 and E4.6.

    Examples
    --------
    >>> f = standard_form(2.0, 1.0, 1.0)
    >>> f.k, f.wf, f.delta
    (1.0, 1.0, 1.0)
    """
    kp = _gain("Kp", Kp)
    ki = check_real("Ki", Ki, gt=0.0)
    kd = check_real("Kd", Kd, gt=0.0)
    lm = check_real("lam", lam, gt=0.0, le=2.0)
    m = check_real("mu", mu, gt=0.0, le=2.0)
    wf = (ki / kd) ** (1.0 / (lm + m))
    delta = kp * wf**lm / (2.0 * ki)
    zeros: tuple[complex, complex] | None = None
    if lm == 1.0 and m == 1.0:
        r = np.roots([1.0, kp / kd, ki / kd]).astype(complex)
        zeros = (complex(r[0]), complex(r[1]))
    return StandardForm(ki, wf, delta, lm, m, zeros)


def from_standard_form(
    k: float, wf: float, delta: float, lam: float = 1.0, mu: float = 1.0
) -> tuple[float, float, float]:
    """Parallel gains (Kp, Ki, Kd) of a standard-form PI^lambda D^mu.

    Parameters
    ----------
    k : float
        Gain, k > 0.
    wf : float
        Frequency parameter in rad/s, wf > 0.
    delta : float
        Damping-like coefficient.
    lam, mu : float, default 1
        Orders, 0 < lam, mu <= 2.

    Returns
    -------
    Kp, Ki, Kd : float
        2 k delta/wf^lam, k and k/wf^(lam+mu): ``fopid(Kp, Ki, Kd, lam,
        mu)`` is the controller.

    Raises
    ------
    ValueError
        If ``k`` or ``wf`` is not positive or an order is out of range.
    TypeError
        If an argument is not a real number.

    Notes
    -----
    Inverse of :func:`standard_form` (same reading of (4.18)). Exact; O(1).

    References
    ----------
    Book §4.3.1, eq. (4.15); §4.3.2, eq. (4.18); docs/errata.md E4.4,
    E4.6.
    """
    kk = check_real("k", k, gt=0.0)
    w = check_real("wf", wf, gt=0.0)
    d = _gain("delta", delta)
    lm = check_real("lam", lam, gt=0.0, le=2.0)
    m = check_real("mu", mu, gt=0.0, le=2.0)
    return 2.0 * kk * d / w**lm, kk, kk / w ** (lm + m)
