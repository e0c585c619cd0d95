"""Generalized Randles circuit of Book §14.3 (electrochemical impedance).

Four fractional elements: FE_1 in series with FE_2 parallel to (FE_3 +
FE_4), so Z = Z_1 + Z_2 (Z_3 + Z_4)/(Z_2 + Z_3 + Z_4). The book's values
(FE_1: 100, order 0; FE_2: 1e4, 0.75; FE_3: 1e5, 0; FE_4: sqrt(2) 1e3,
0.5) reproduce its fractional differential equation and Z(s) only when the
listed b_i tau_i^alpha_i are *impedance* coefficients, Z_i = (b_i
tau_i^alpha_i) s^-alpha_i (docs/errata.md E14.3); read as admittances, as
eq. (14.7) states, the same numbers give another circuit (high-frequency
impedance 1/100 ohm instead of 100 ohm). The exact impedance is
(100 s^1.25 + sqrt(2) s^0.75 + 10010 s^0.5 + 100 sqrt(2)) /
(s^1.25 + (sqrt(2)/100) s^0.75 + 0.1 s^0.5); the book prints 0.0141 for
sqrt(2)/100.

:func:`randles_study` fits it with :func:`focontrol.ident.fit_fotf_frequency`
(Sanathanan-Koerner) in s^0.25 with n = m = 5, which recovers the exact
coefficients, and in s^0.5 and s (the integer-order fit of the book, 4th
order), which are far worse.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._typing import ComplexArray, FloatArray
from .._validation import check_int, check_option
from ..lti import FOTF

__all__ = [
    "RandlesCircuit",
    "RandlesStudy",
    "randles_circuit",
    "randles_study",
]

_R2 = math.sqrt(2.0)


@dataclass(frozen=True)
class RandlesCircuit:
    """The generalized Randles circuit with the book's element values.

    Attributes
    ----------
    elements : tuple of (float, float)
        (b_i tau_i^alpha_i, alpha_i) of FE_1..FE_4.
    convention : str
        "impedance" (Z_i = coef s^-alpha, reproduces the book) or
        "admittance" (Y_i = coef s^alpha, eq. (14.7) literally).
    impedance : FOTF
        Z(s) of the circuit, exact.
    printed : FOTF
        The printed Z(s) of Book L6721 (with 0.0141 and 1.414, 141.4).
    exact_coefficients : tuple of (str, float)
        Non-zero coefficients of the exact Z in the parametrization of
        :func:`focontrol.ident.fit_fotf_frequency` with q = 0.25, n = m = 5
        (``a5`` = 100 for s^1.25, ..., ``b5`` = 1 fixed).
    source : str
        Where the numbers are printed and which corrections apply.
    """

    elements: tuple[tuple[float, float], ...]
    convention: str
    impedance: FOTF
    printed: FOTF
    exact_coefficients: tuple[tuple[str, float], ...]
    source: str


def randles_circuit(convention: str = "impedance") -> RandlesCircuit:
    """The generalized Randles circuit of Book §14.3, Fig. 14.4.

    Parameters
    ----------
    convention : {"impedance", "admittance"}, default "impedance"
        How the listed element values are read: impedances
        Z_i = c_i s^-alpha_i (the reading that reproduces the book's FDE and
        Z(s), docs/errata.md E14.3) or admittances Y_i = c_i s^alpha_i (eq.
        (14.7) literally).

    Returns
    -------
    RandlesCircuit
        Elements, exact impedance (FOTF algebra of
        Z_1 + Z_2 (Z_3 + Z_4)/(Z_2 + Z_3 + Z_4)), the printed Z and the exact
        q = 0.25 coefficients.

    Raises
    ------
    ValueError
        If ``convention`` is not one of the two readings.

    References
    ----------
    Book §14.3, eqs. (14.6)-(14.11), L6707-L6721; docs/errata.md E14.3.
    """
    conv = check_option("convention", convention, ("admittance", "impedance"))
    elements = ((100.0, 0.0), (1e4, 0.75), (1e5, 0.0), (_R2 * 1e3, 0.5))
    if conv == "impedance":
        z = [FOTF(c, [-a], 1.0) for c, a in elements]
    else:
        z = [FOTF(1.0, None, c, [a]) for c, a in elements]
    Z = z[0] + z[1] * (z[2] + z[3]) / (z[1] + z[2] + z[3])
    printed = FOTF(
        [100.0, 1.414, 1.001e4, 141.4],
        [1.25, 0.75, 0.5, 0.0],
        [1.0, 0.0141, 0.1],
        [1.25, 0.75, 0.5],
    )
    exact = (
        ("a0", 100.0 * _R2),
        ("a2", 10010.0),
        ("a3", _R2),
        ("a5", 100.0),
        ("b2", 0.1),
        ("b3", _R2 / 100.0),
    )
    return RandlesCircuit(
        elements=elements,
        convention=conv,
        impedance=Z,
        printed=printed,
        exact_coefficients=exact,
        source=(
            "Book §14.3 (L6710-L6721); element values read as impedance coefficients "
            "(docs/errata.md E14.3); 0.0141 = sqrt(2)/100 rounded"
        ),
    )


@dataclass(frozen=True)
class RandlesStudy:
    """Reproduced numbers of the Randles identification (Book §14.3).

    Attributes
    ----------
    points : int
        Log-spaced frequencies over 1e-5..1e5 Hz.
    params : tuple of (str, float)
        Coefficients of the SK fit in s^0.25, n = m = 5 (noise-free data).
    max_rel_error : float
        Largest relative error of its non-zero coefficients against the exact
        values (book: the fit equals Z to its printed digits).
    max_spurious : tuple of float
        max |spurious coefficient| / max |coefficient| of numerator and
        denominator (book: 1e-7 .. 1e-16 values).
    fits : tuple of (float, int, float, float, bool)
        (q, n = m, max relative response error, cond, success) for q = 0.25,
        0.5 and 1 (the integer-order 4th-order fit of the book).
    printed_rel_error : float
        Largest relative difference between the printed and the exact Z over
        the grid (rounding of 0.0141).
    """

    points: int
    params: tuple[tuple[str, float], ...]
    max_rel_error: float
    max_spurious: tuple[float, float]
    fits: tuple[tuple[float, int, float, float, bool], ...]
    printed_rel_error: float


def _resp(g: FOTF, w: FloatArray) -> ComplexArray:
    return np.asarray(g.frequency_response(w), dtype=complex)


def randles_study(points: int = 201) -> RandlesStudy:
    """Identify the Randles impedance in s^0.25, s^0.5 and s (about 1 s).

    Parameters
    ----------
    points : int, default 201
        Number of log-spaced frequencies over 1e-5..1e5 Hz (the book does
        not say), >= 20.

    Returns
    -------
    RandlesStudy
        Recovery of the exact coefficients and the comparison of the bases.

    Raises
    ------
    ValueError
        If ``points`` < 20.

    Notes
    -----
    Noise-free data of the exact Z, relative weights 1/|Z|^2, SK followed by
    Levenberg-Marquardt (:func:`focontrol.ident.fit_fotf_frequency`). The
    relative response error of the fits is max |Z_fit/Z - 1| on the grid.
    The condition numbers depend on the basis (focontrol uses an Arnoldi
    basis), so they are not the book's 1.1e12 / 3.6e13 / 5.4e21.

    References
    ----------
    Book §14.2-§14.3, eqs. (14.3)-(14.5), L6727-L6761; docs/errata.md E14.3.
    """
    from ..ident import fit_fotf_frequency

    n_pts = check_int("points", points, ge=20)
    rc = randles_circuit()
    w = 2 * np.pi * np.logspace(-5, 5, n_pts)
    Z = _resp(rc.impedance, w)
    wt = 1.0 / np.abs(Z) ** 2
    fits = []
    main = None
    for q, n in ((0.25, 5), (0.5, 4), (1.0, 4)):
        r = fit_fotf_frequency(w, Z, q=q, n=n, m=n, weights=wt)
        err = float(np.max(np.abs(_resp(r.model, w) / Z - 1.0)))
        fits.append((q, n, err, float(r.cond), bool(r.success)))
        if main is None:
            main = r
    assert main is not None
    p = {k: float(v) for k, v in main.params.items()}
    exact = dict(rc.exact_coefficients)
    rel = max(abs(p[k] / v - 1.0) for k, v in exact.items())
    num = [k for k in p if k.startswith("a")]
    den = [k for k in p if k.startswith("b")]
    sp_n = max(abs(p[k]) for k in num if k not in exact) / max(abs(p[k]) for k in num)
    sp_d = max(abs(p[k]) for k in den if k not in exact) / max([1.0] + [abs(p[k]) for k in den])
    pe = float(np.max(np.abs(_resp(rc.printed, w) / Z - 1.0)))
    return RandlesStudy(
        points=n_pts,
        params=tuple(p.items()),
        max_rel_error=rel,
        max_spurious=(sp_n, sp_d),
        fits=tuple(fits),
        printed_rel_error=pe,
    )
