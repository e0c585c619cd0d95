"""Stability of the irrational models: FactorTF products and ImplicitTF closed loops.

A :class:`~focontrol.design.FactorTF` k prod((a s + b)/(c s + d))^e G(s)
has its singularities where G has poles and at the branch points -b/a,
-d/c of the factors, which lie on the closed negative real axis (a, b, c,
d >= 0); only a branch point at s = 0 (b = 0 with e < 0, or d = 0 with
e > 0) touches the stability boundary, and it does so as an integrator does
(marginal, Book §8.1, §9.1). So the verdict is the FOTF part's, with s = 0
added when a factor is singular there.

A closed loop built by :func:`focontrol.feedback` from FactorTF, FOTF or
numeric paths remembers its loop L (a FactorTF, see
:attr:`focontrol.ident.ImplicitTF.loop`); its right-half-plane poles are the
zeros of 1 + L, counted by the Nyquist criterion (argument principle on the
imaginary axis with the integrator indentation, Book §2.3.2.3, eqs.
(2.64)-(2.69)). Any other implicit model is given by its evaluation only:
its poles are not known, and the report says that it is not decided instead
of guessing.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._errors import NumericalError
from .stability import StabilityReport

__all__: list[str] = []

_EMPTY = np.zeros(0, dtype=complex)


def _factor_report(H: Any) -> StabilityReport:
    """Open-loop verdict of a FactorTF: its FOTF part plus the factors' branch point at 0."""
    from .stability import stability

    at_zero = [f for f in H.factors if (f[1] == 0.0 and f[4] < 0) or (f[3] == 0.0 and f[4] > 0)]
    if H.rest is not None:
        rep = stability(H.rest)
        if rep.method == "not-defined":
            return rep
        stable, marginal, n_unst = rep.stable, rep.marginal, rep.n_unstable
        poles, what = rep.poles, f"its FOTF part: {rep.message}"
    else:
        stable, marginal, n_unst, poles, what = True, False, 0, _EMPTY, "no FOTF part"
    if at_zero and n_unst == 0:
        stable, marginal = False, True
        poles = np.r_[poles, 0.0 + 0.0j]
    if at_zero:
        zero = (
            f"{len(at_zero)} factor(s) singular at s = 0 (a fractional integrator "
            "((lambda s + 1)/s)^e, as in the PI^lambda term of Book eq. (9.2)); "
        )
    else:
        zero = "no factor singular at s = 0; "
    if stable:
        verdict = "stable"
    elif marginal:
        verdict = "marginally stable (a singularity on the imaginary axis)"
    else:
        verdict = f"unstable ({n_unst} pole(s) in Re s > 0)"
    msg = (
        f"{verdict}: the factors' branch points -b/a, -d/c lie on the negative real axis; "
        f"{zero}{what}"
    )
    return StabilityReport(stable, marginal, "factor-poles", None, _EMPTY, poles, n_unst, None, msg)


def _loop_reference(L: Any) -> float:
    """Geometric mean of the loop's break frequencies (1 rad/s without any)."""
    br = [w for w in L._break_frequencies() if math.isfinite(w) and w > 0]
    return math.exp(sum(math.log(w) for w in br) / len(br)) if br else 1.0


def _closed_loop_report(L: Any) -> StabilityReport:
    """Closed-loop verdict: the zeros of 1 + L in Re s > 0 by the Nyquist criterion."""
    from ..design._factor_loop import nyquist_unstable

    z = nyquist_unstable(L, _loop_reference(L))
    if not math.isfinite(z):
        raise NumericalError(
            "the Nyquist count of 1 + L is not an integer: a closed-loop pole lies on or "
            "next to the imaginary axis (or the open loop's unstable poles are not decided), "
            f"so the stability of the closed loop of L = {L!r} is not decided"
        )
    n = int(z)
    if n == 0:
        msg = "stable: 1 + L has no zero in Re s > 0 (Nyquist criterion on the exact loop)"
    else:
        msg = f"unstable: 1 + L has {n} zero(s) in Re s > 0 (Nyquist criterion on the exact loop)"
    return StabilityReport(n == 0, False, "nyquist", None, _EMPTY, _EMPTY, n, None, msg)


def implicit_stability(sys: Any) -> StabilityReport:
    """Stability report of a FactorTF, or of an ImplicitTF (see the module docstring)."""
    from ..design.factor_tf import FactorTF

    if isinstance(sys, FactorTF):
        return _factor_report(sys)
    loop = getattr(sys, "loop", None)
    if isinstance(loop, FactorTF):
        return _closed_loop_report(loop)
    msg = (
        f"not decided: {sys!r} is given by its evaluation G(s) only, so its poles are not "
        "known. Build closed loops with focontrol.feedback from FOTF or FactorTF paths "
        "(then the Nyquist criterion decides them; the sensitivity 1/(1 + L) is "
        "feedback(1, L)), or fit an FOTF to it (ImplicitTF.fit) and test that"
    )
    return StabilityReport(False, False, "not-decided", None, _EMPTY, _EMPTY, math.nan, None, msg)
