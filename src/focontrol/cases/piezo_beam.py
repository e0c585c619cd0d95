"""Flexible beam with a piezoelectric actuator, Book §14.4.

Plant: the corrected distributed-parameter transfer function (14.17), tip
acceleration over actuator voltage, of the clamped beam of Tables 14.1-14.3
(:func:`focontrol.ident.piezo_beam_tf`; five terms of N(s) lost an "h" in
print, the x_1 and x_2 terms have opposite signs, beta^4 = -rho A s^2/EI and
N/D is the acceleration, not the displacement: docs/errata.md E14.6, E14.7).

Study: :func:`piezo_beam_study` fits commensurate models in s^2, s and
s^0.5 for several n = m to the *analytic* model over 0.1-100 Hz, in the
manner of Tables 14.4 and 14.5. The book's Table 14.4 comes from measured
frequency responses, which are not available, so its numbers cannot be
reproduced; Table 14.5's depend on an unstated grid and on how the
infinite resonance peaks of the undamped model are handled, so only
trends are comparable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize as sopt

from .._typing import FloatArray
from .._validation import check_int
from ..ident import ImplicitTF

__all__ = [
    "PiezoBeamStudy",
    "piezo_beam",
    "piezo_beam_study",
]

#: (q, n = m) pairs of the book's Table 14.5
TABLE_14_5: tuple[tuple[float, int], ...] = (
    (2.0, 5),
    (1.0, 10),
    (1.0, 12),
    (1.0, 16),
    (1.0, 18),
    (0.5, 10),
    (0.5, 12),
    (0.5, 16),
    (0.5, 18),
    (0.5, 20),
)


def piezo_beam() -> ImplicitTF:
    """The beam with piezo actuator of Book §14.4 with Tables 14.1-14.3.

    Parameters
    ----------
    None

    Returns
    -------
    ImplicitTF
        Tip acceleration over voltage, (m/s^2)/V: rho A = 0.7245 kg/m (Table
        14.1's rho is already the mass per length), EI = 22.2589 N m^2,
        L = 1.3 m, tip mass 0.048 kg (the accelerometer), C_a = E_a d_31 w
        (t_a + t_b)/2 = 1.5947e-3 N m/V, patch from 8 to 30 mm.

    References
    ----------
    Book §14.4, eqs. (14.12)-(14.17), Tables 14.1-14.3; docs/errata.md
    E14.6, E14.7.
    """
    from ..ident import piezo_beam_tf

    return piezo_beam_tf()


@dataclass(frozen=True)
class PiezoBeamStudy:
    """Reproduced numbers of the beam study (Book §14.4).

    Attributes
    ----------
    natural_frequencies : tuple of float
        Resonances (roots of D on the imaginary axis) below 210 Hz, Hz.
    gains : tuple of (float, float)
        (f in Hz, G(j 2 pi f)) of the analytic model (real: undamped).
    points : int
        Log-spaced frequencies over 0.1-100 Hz used for the fits.
    table : tuple of (float, int, float, bool)
        (q, n = m, J, success): J = sum |H - H_fit|^2 / sum |H|^2 over the
        grid for the SK fits of :func:`focontrol.ident.fit_fotf_frequency`
        (relative weights 1/|H|^2); success False when the least-squares
        problem is numerically singular (the fit may still be close).
    measured_available : bool
        False: the measured responses of Table 14.4 are not available.
    """

    natural_frequencies: tuple[float, ...]
    gains: tuple[tuple[float, float], ...]
    points: int
    table: tuple[tuple[float, int, float, bool], ...]
    measured_available: bool


def _char_d(f: float) -> float:
    """D of (14.17) at s = j 2 pi f (beta real there), Table 14.1-14.3 values."""
    rho_a, ei, ln, mt = 0.7245, 22.2589, 1.3, 0.048
    b = float((rho_a * (2 * math.pi * f) ** 2 / ei) ** 0.25)
    x = b * ln
    # divided by cosh(x) to stay finite
    t = math.tanh(x)
    return 2 * rho_a * (1 / math.cosh(x) + math.cos(x)) - 2 * b * mt * (
        math.sin(x) - math.cos(x) * t
    )


def _resonances(fmax: float) -> tuple[float, ...]:
    """Natural frequencies (roots of D on the imaginary axis) below fmax, Hz."""
    f = np.linspace(0.05, fmax, 20001)
    v = np.array([_char_d(float(x)) for x in f])
    out = []
    for i in np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1])):
        out.append(float(sopt.brentq(_char_d, f[i], f[i + 1], xtol=1e-12)))
    return tuple(out)


def piezo_beam_study(
    *, points: int = 400, table: tuple[tuple[float, int], ...] = TABLE_14_5
) -> PiezoBeamStudy:
    """Fit the analytic beam model in s^2, s and s^0.5 (Table 14.5 style).

    Parameters
    ----------
    points : int, default 400
        Log-spaced frequencies over 0.1-100 Hz, >= 50.
    table : tuple of (float, int), default TABLE_14_5
        (q, n = m) pairs to fit; the default is Table 14.5's set (about 30 s;
        the n = m = 18, q = 0.5 fit alone takes about 10 s).

    Returns
    -------
    PiezoBeamStudy
        Resonances, reference gains and the error table.

    Raises
    ------
    ValueError
        If ``points`` < 50 or a (q, n) pair is out of range.
    TypeError
        If ``table`` is not a tuple of pairs.

    Notes
    -----
    The measured data of Table 14.4 are not available: only the analytic
    model (14.17), corrected, is fitted. The grid points never fall on a
    resonance, where the undamped response is infinite.

    References
    ----------
    Book §14.4, Tables 14.4-14.5, L6797-L6869; docs/errata.md E14.6, E14.7.
    """
    from ..ident import fit_fotf_frequency

    n_pts = check_int("points", points, ge=50)
    if not isinstance(table, tuple) or not all(isinstance(p, tuple) and len(p) == 2 for p in table):
        raise TypeError(f"table must be a tuple of (q, n) pairs, got {table!r}")
    G = piezo_beam()
    w: FloatArray = 2 * math.pi * np.logspace(-1, 2, n_pts)
    H = np.asarray(G.frequency_response(w), dtype=complex)
    wt = 1.0 / np.abs(H) ** 2
    rows = []
    for q, n in table:
        r = fit_fotf_frequency(w, H, q=float(q), n=int(n), m=int(n), weights=wt)
        Hf = np.asarray(r.model.frequency_response(w), dtype=complex)
        J = float(np.sum(np.abs(H - Hf) ** 2) / np.sum(np.abs(H) ** 2))
        rows.append((float(q), int(n), J, bool(r.success)))
    fs = (0.1, 1.0, 10.0, 100.0)
    g = np.real(np.asarray(G.frequency_response(2 * math.pi * np.asarray(fs))))
    return PiezoBeamStudy(
        natural_frequencies=_resonances(210.0),
        gains=tuple((f, float(v)) for f, v in zip(fs, g, strict=True)),
        points=n_pts,
        table=tuple(rows),
        measured_available=False,
    )
