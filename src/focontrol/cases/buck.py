"""The DC/DC buck converter of Book Chapter 18: plant models.

:func:`buck_converter` returns, with the book's parameters (L = 3.24 mH,
C = 48 uF, R = 117 ohm, V_g = 20 V, T = 0.5 ms, Book §18.2.2):

* the switched bilinear model (18.1)-(18.4), state [i_L, v_c];
* the exact sampled model of the symmetric PWM (18.6)-(18.8), whose state
  matrix e^(AT) is the printed (18.15) only with an inductor resistance
  R_L = 0.13593 ohm (:func:`fit_inductor_resistance`; docs/errata.md
  E18.2), not the stated R_L = 0;
* the printed discrete model G(z) (18.16) and its w-plane model with the
  all-pass factorization G(w) = A(w) G_mp(w) (18.17)-(18.20).

The designs built on these models live in
:mod:`focontrol.cases.buck_designs` (linear, Book §18.3) and
:mod:`focontrol.cases.buck_sliding` (sliding surfaces, Book §18.4).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from .._typing import FloatArray
from .._validation import check_real

__all__ = [
    "BuckConverter",
    "BuckParams",
    "buck_converter",
    "fit_inductor_resistance",
    "printed_state_matrix",
]

#: State matrix of (18.15) as printed (state [i_L, v_c]).
_PHI_PRINTED = np.array([[0.3070, -0.1100], [7.4237, 0.2585]])


def printed_state_matrix() -> FloatArray:
    """State matrix of the sampled model as printed in Book (18.15).

    Parameters
    ----------
    None

    Returns
    -------
    numpy.ndarray
        2 x 2 matrix [[0.3070, -0.1100], [7.4237, 0.2585]], state [i_L, v_c].

    References
    ----------
    Book §18.2.2, eq. (18.15).
    """
    return _PHI_PRINTED.copy()


@dataclass(frozen=True)
class BuckParams:
    """Circuit parameters of the buck converter (Book §18.2.2).

    Attributes
    ----------
    L, C, R : float
        Inductance (H), capacitance (F), load resistance (ohm).
    R_L : float
        Series resistance of the inductor (ohm).
    V_g : float
        Input voltage (V).
    T : float
        Switching and sampling period (s).
    """

    L: float
    C: float
    R: float
    R_L: float
    V_g: float
    T: float


@dataclass(frozen=True)
class BuckConverter:
    """Models of the buck converter (Book §18.2).

    Attributes
    ----------
    params : BuckParams
        Circuit parameters.
    A, B : numpy.ndarray
        Switched bilinear model x' = A x + B V_g u, u in {0, 1}, state
        x = [i_L, v_c] (18.1)-(18.2); B is 2 x 1 without V_g.
    Phi : numpy.ndarray
        e^(A T), the state matrix of the exact sampled model (18.8).
    k, c, d : float, tuple, tuple
        Printed discrete model (18.16): G(z) = k (c_1 z^-1 + c_2 z^-2) /
        (d_0 + d_1 z^-1 + d_2 z^-2), k = 1e3, c = (1.0571, 1.01),
        d = (1, -0.5655, 0.8958).
    p : float
        2/T, the all-pass corner of (18.20).
    b_w, a_w : tuple of float
        Minimum-phase w-plane factor (18.19): G_mp(w) = k (w + p)
        (b_1 w + b_2) / (a_1 w^2 + a_2 w + a_3), computed from (c, d) in
        closed form, scaled by 1e4 as printed.
    """

    params: BuckParams
    A: FloatArray
    B: FloatArray
    Phi: FloatArray
    k: float
    c: tuple[float, float]
    d: tuple[float, float, float]
    p: float
    b_w: tuple[float, float]
    a_w: tuple[float, float, float]

    def sampled_step(self, x: FloatArray, duty: FloatArray) -> FloatArray:
        """One period of the exact sampled PWM model (Book (18.8)).

        Parameters
        ----------
        x : numpy.ndarray
            States [i_L, v_c] at t = kT, shape (2,) or (2, n).
        duty : numpy.ndarray
            Duty ratios d(k) in [0, 1], shape () or (n,): the switch is on
            on [kT + T(1 - d)/2, kT + T(1 + d)/2) (18.6).

        Returns
        -------
        numpy.ndarray
            x((k+1)T), exact for the switched linear circuit (no
            discontinuous-conduction mode: i_L may change sign, as in the
            bilinear model (18.1)); accuracy ~1e-15 relative.

        Raises
        ------
        ValueError
            If a duty ratio is outside [0, 1].

        References
        ----------
        Book §18.2.1, eqs. (18.6)-(18.8), with (18.7)'s v_g read as v_s.
        """
        dd = np.asarray(duty, dtype=float)
        if not np.all((dd >= 0.0) & (dd <= 1.0)):
            raise ValueError(f"duty must lie in [0, 1], got {dd!r}")
        xx = np.asarray(x, dtype=float)
        # x(k+1) = Phi x + int_{t1}^{t2} e^{A(T - tau)} B V_g dtau; with
        # F(s) = int_0^s e^{A r} dr B this is F(T - t1) - F(T - t2).
        g = self.params.V_g * (self._phi_int((1.0 + dd) / 2.0) - self._phi_int((1.0 - dd) / 2.0))
        return np.asarray(self.Phi @ xx + g)

    def _phi_int(self, frac: FloatArray) -> FloatArray:
        """F(frac T) = int_0^{frac T} e^{A r} B dr, shape (2,) + frac.shape."""
        lam, vec = np.linalg.eig(self.A)
        w = np.linalg.solve(vec, self.B[:, 0])
        s = np.asarray(frac, dtype=float) * self.params.T
        ph = np.expm1(lam * s[..., None]) / lam
        return np.asarray(np.real(np.einsum("ij,...j->i...", vec, ph * w)))


def _bilinear(L: float, C: float, R: float, R_L: float) -> tuple[FloatArray, FloatArray]:
    A = np.array([[-R_L / L, -1.0 / L], [1.0 / C, -1.0 / (R * C)]])
    B = np.array([[1.0 / L], [0.0]])
    return A, B


def buck_converter(
    *,
    R_L: float = 0.13593,
    L: float = 3.24e-3,
    C: float = 48e-6,
    R: float = 117.0,
    V_g: float = 20.0,
    T: float = 0.5e-3,
) -> BuckConverter:
    """The buck converter of Book Ch. 18 with its models.

    Parameters
    ----------
    R_L : float, default 0.13593
        Inductor series resistance in ohm, R_L >= 0. The book states
        R_L = 0, but its sampled model (18.15) is e^(AT) only for
        R_L = 0.13593 ohm (:func:`fit_inductor_resistance`,
        docs/errata.md E18.2); the default reproduces (18.15).
    L, C, R : float, defaults 3.24e-3, 48e-6, 117
        Inductance (H), capacitance (F), load (ohm); all > 0.
    V_g : float, default 20
        Input voltage (V), > 0.
    T : float, default 0.5e-3
        Switching period (s) of the 2 kHz PWM, > 0.

    Returns
    -------
    BuckConverter
        Bilinear, exact sampled, printed discrete and w-plane models. The
        discrete and w-plane models are the printed (18.16) (they do not
        depend on the arguments, as their input v-bar comes from the
        book's unpublished linearization (18.12)-(18.14)).

    Raises
    ------
    ValueError
        If an argument is out of range (the message names it).

    Notes
    -----
    Closed forms; O(1). The w-plane coefficients follow from (18.16) with
    p = 2/T by w = p (z - 1)/(z + 1): b = ((c_1 - c_2), (c_1 + c_2) p),
    a = ((d_0 - d_1 + d_2), 2 p (d_0 - d_2), (d_0 + d_1 + d_2) p^2), each
    times 1e4, which gives the printed (18.19) exactly.

    References
    ----------
    Book §18.2, eqs. (18.1)-(18.20); docs/errata.md E18.1-E18.3.

    Examples
    --------
    >>> m = buck_converter()
    >>> m.Phi.round(4).tolist()
    [[0.307, -0.11], [7.4237, 0.2585]]
    """
    rl = check_real("R_L", R_L, ge=0.0)
    ll = check_real("L", L, gt=0.0)
    cc = check_real("C", C, gt=0.0)
    rr = check_real("R", R, gt=0.0)
    vg = check_real("V_g", V_g, gt=0.0)
    tt = check_real("T", T, gt=0.0)
    A, B = _bilinear(ll, cc, rr, rl)
    phi = scipy.linalg.expm(A * tt)
    k = 1e3
    c = (1.0571, 1.01)
    d = (1.0, -0.5655, 0.8958)
    p = 2.0 / 0.5e-3
    s = 1e4
    b_w = (s * (c[0] - c[1]), s * (c[0] + c[1]) * p)
    a_w = (s * (d[0] - d[1] + d[2]), s * 2.0 * p * (d[0] - d[2]), s * (d[0] + d[1] + d[2]) * p * p)
    return BuckConverter(BuckParams(ll, cc, rr, rl, vg, tt), A, B, phi, k, c, d, p, b_w, a_w)


def fit_inductor_resistance(
    *, L: float = 3.24e-3, C: float = 48e-6, R: float = 117.0, T: float = 0.5e-3
) -> float:
    """Inductor resistance R_L for which e^(AT) is closest to Book (18.15).

    Parameters
    ----------
    L, C, R : float, defaults 3.24e-3, 48e-6, 117
        Inductance (H), capacitance (F), load (ohm); all > 0.
    T : float, default 0.5e-3
        Sampling period (s), > 0.

    Returns
    -------
    float
        R_L in ohm minimizing the Frobenius distance of e^(AT) to the
        printed matrix (0.13593 for the book's data; e^(AT) then matches
        (18.15) to 4 decimals, residual 3.6e-5).

    Raises
    ------
    ValueError
        If an argument is not > 0.

    Notes
    -----
    Bounded scalar minimization on [0, 2] ohm; about 30 2 x 2 matrix
    exponentials.

    References
    ----------
    Book §18.2.2, eq. (18.15); docs/errata.md E18.2.
    """
    ll = check_real("L", L, gt=0.0)
    cc = check_real("C", C, gt=0.0)
    rr = check_real("R", R, gt=0.0)
    tt = check_real("T", T, gt=0.0)

    def cost(rl: float) -> float:
        A, _ = _bilinear(ll, cc, rr, rl)
        return float(np.sum((scipy.linalg.expm(A * tt) - _PHI_PRINTED) ** 2))

    res = scipy.optimize.minimize_scalar(
        cost, bounds=(0.0, 2.0), method="bounded", options={"xatol": 1e-9}
    )
    return float(res.x)
