"""The one model coercion of every public entry point that takes a system.

:func:`as_model` accepts what a user writes for a model: an FOTF, a FOSS, a
model string such as ``"exp(-0.5s)/(s^0.5+1)"`` (parsed by
:func:`~focontrol.lti.parser.parse_fotf`), a real number (a static gain) or a
continuous-time python-control ``TransferFunction``/``StateSpace``.
:func:`as_fotf` does the same for entry points that need a SISO transfer
function. Both raise TypeError naming the argument and the accepted kinds.
:func:`is_implicit_model` recognizes the exact irrational models
(:class:`focontrol.ident.ImplicitTF`, :class:`focontrol.design.FactorTF`) by
their protocol, so that the analysis front doors accept them without
importing the packages that define them.
"""

from __future__ import annotations

from typing import Any

from .foss import FOSS
from .fotf import FOTF, _is_scalar

__all__ = ["MODEL_KINDS", "as_fotf", "as_model", "is_implicit_model"]

#: The accepted kinds, as error messages list them.
MODEL_KINDS = (
    "an FOTF, a FOSS, a model string, a real number, "
    "a control.TransferFunction or a control.StateSpace"
)


def _is_control_lti(x: object) -> bool:
    mod = type(x).__module__
    return mod.startswith("control") and type(x).__name__ in ("TransferFunction", "StateSpace")


def is_implicit_model(x: object) -> bool:
    """True for an exact SISO model given by its evaluation only.

    The protocol: ``x(s)`` evaluates G(s) on a complex array,
    ``x.frequency_response(omega)`` gives G(j omega) and ``x.to_frd(omega)``
    a python-control FRD; an optional ``x._exact_phase(omega)`` gives the
    continuous phase in radians. :class:`focontrol.ident.ImplicitTF` and
    :class:`focontrol.design.FactorTF` follow it; FOTF, FOSS and
    python-control systems do not count.

    Parameters
    ----------
    x : object
        Any object.

    Returns
    -------
    bool
        Whether ``x`` follows the protocol.

    References
    ----------
    Book §8.1, eq. (8.1) and §14.5, eqs. (14.17)-(14.19) (irrational FO
    models).
    """
    if isinstance(x, (FOTF, FOSS, str)) or _is_control_lti(x):
        return False
    return (
        callable(x)
        and callable(getattr(x, "frequency_response", None))
        and callable(getattr(x, "to_frd", None))
    )


def as_model(sys: Any, name: str = "sys") -> FOTF | FOSS:
    """Return ``sys`` as an FOTF or a FOSS.

    Parameters
    ----------
    sys : FOTF, FOSS, str, float, control.TransferFunction or control.StateSpace
        The model; a string is parsed with :func:`focontrol.parse_fotf`, a
        number is a static gain, a SISO transfer function becomes an FOTF and
        any other python-control system a FOSS of order 1.
    name : str, default "sys"
        Argument name used in error messages.

    Returns
    -------
    FOTF or FOSS
        The model (FOTF/FOSS inputs are returned as they are).

    Raises
    ------
    TypeError
        If ``sys`` is of another kind.
    ValueError
        If a string is not a valid model, or a python-control system is
        discrete-time.

    References
    ----------
    Book §13.2 (``fotf`` objects and model strings).
    """
    if isinstance(sys, (FOTF, FOSS)):
        return sys
    if isinstance(sys, str):
        from .parser import parse_fotf

        try:
            return parse_fotf(sys)
        except ValueError as exc:
            raise ValueError(f"{name}: {exc}") from None
    if _is_scalar(sys):
        return FOTF(float(sys))
    if _is_control_lti(sys):
        import control

        lti: Any = sys
        if not lti.isctime():
            raise ValueError(f"{name} must be a continuous-time system, got dt={lti.dt}")
        if isinstance(lti, control.TransferFunction) and lti.issiso():
            return FOTF.from_control(lti)
        ss = control.ss(lti)
        return FOSS(ss.A, ss.B, ss.C, ss.D, 1.0)
    o = FOTF._coerce(sys)  # an FPoly
    if o is not None:
        return o
    if is_implicit_model(sys):
        raise TypeError(
            f"{name} must be {MODEL_KINDS}, got the irrational model {type(sys).__name__}: "
            "this function needs a ratio of pseudo-polynomials (feedback, stability, "
            "margin, stability_margins, hinfnorm, h2norm, the frequency and time responses "
            "and step_info take it; .approximate(omega, nb, na) fits an integer-order model "
            "to it, and ImplicitTF.fit an FOTF)"
        )
    raise TypeError(f"{name} must be {MODEL_KINDS}, got {type(sys).__name__}")


def as_fotf(sys: Any, name: str = "sys") -> FOTF:
    """Return a SISO ``sys`` as an FOTF (see :func:`as_model` for the kinds).

    Parameters
    ----------
    sys : FOTF, SISO FOSS, str, float or SISO python-control system
        The model.
    name : str, default "sys"
        Argument name used in error messages.

    Returns
    -------
    FOTF
        The transfer function (a FOSS is converted with ``to_fotf``).

    Raises
    ------
    TypeError
        If ``sys`` is of another kind.
    ValueError
        If ``sys`` is MIMO, discrete-time or an invalid model string.

    References
    ----------
    Book §13.2; Book §3.1, eq. (3.7) (state space to transfer function).
    """
    m = as_model(sys, name)
    if isinstance(m, FOSS):
        if not m.issiso():
            raise ValueError(
                f"{name} must be SISO, got {m.noutputs} outputs and {m.ninputs} inputs"
            )
        g = m.to_fotf()
        assert isinstance(g, FOTF)
        return g
    return m
