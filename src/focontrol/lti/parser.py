"""Parser of FO model strings such as ``(s^0.5+1)/(0.8s^2.2+0.5s^0.9+1)``.

The text is a rational expression in ``s`` with real exponents, evaluated
with :class:`~focontrol.lti.fotf.FOTF` algebra (Book §13.2: building models
from ``s = fotf('s')``). Grammar (whitespace allowed between any tokens)::

    expr    := term (("+" | "-") term)*
    term    := unary (("*" | "/") unary | unary_implicit)*
    unary   := ("+" | "-") unary | power
    power   := primary (("^" | "**") unary)?          # right-associative
    primary := NUMBER | "s" | "e" | "exp" "(" expr ")" | "(" expr ")"

Implicit multiplication applies before ``s``, ``e``, ``exp`` and ``(``
(``0.8s^2.2``, ``2(s+1)``, ``(s+1)(s+2)``, ``2exp(-s)``); it has the same
precedence as ``*`` and ``/`` (left to right). An exponent must be a
constant, except ``e^(-L s)``; ``exp(a s + b)`` needs an argument affine in
s. ``exp(-L s)`` with L > 0 is a delay. Errors raise ``ValueError`` whose
message repeats the text with a caret under the offending position.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from .fotf import _ONE, FOTF
from .fpoly import FPoly

__all__ = ["parse_fotf"]

_TOKEN = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<name>[A-Za-z_]\w*)
  | (?P<pow>\*\*|\^)
  | (?P<op>[-+*/()])
    """,
    re.VERBOSE,
)

_MAX_DEPTH = 100
_MAX_LEN = 100_000


@dataclass(frozen=True)
class _Tok:
    kind: str  # "num", "s", "e", "exp", "pow", one of "+-*/()", or "end"
    text: str
    pos: int


def _error(text: str, pos: int, msg: str) -> ValueError:
    shown = "".join(c if c.isprintable() else " " for c in text)
    return ValueError(f"invalid model string: {msg} at position {pos}\n  {shown}\n  {' ' * pos}^")


def _tokenize(text: str) -> list[_Tok]:
    toks: list[_Tok] = []
    pos = 0
    n = len(text)
    while pos < n:
        m = _TOKEN.match(text, pos)
        if m is None:
            raise _error(text, pos, f"unexpected character {text[pos]!r}")
        kind = m.lastgroup
        tok = m.group()
        if kind == "name":
            low = tok.lower()
            if low not in ("s", "e", "exp"):
                raise _error(text, pos, f"unknown name {tok!r} (allowed: s, exp, e)")
            toks.append(_Tok(low, tok, pos))
        elif kind == "op":
            toks.append(_Tok(tok, tok, pos))
        elif kind in ("num", "pow"):
            toks.append(_Tok(str(kind), tok, pos))
        pos = m.end()
    toks.append(_Tok("end", "", n))
    return toks


def _constant(g: FOTF) -> float | None:
    """Value of a constant model, else None."""
    g = g.simplify()
    if g.delay or not g.num.is_constant() or not g.den.is_constant():
        return None
    return 0.0 if g.num.is_zero() else float(g.num.coeffs[0] / g.den.coeffs[0])


def _affine(g: FOTF) -> tuple[float, float] | None:
    """(a, b) with g = a s + b, else None."""
    g = g.simplify()
    if g.delay or g.has_loop_delay() or not g.den.is_constant():
        return None
    d = float(g.den.coeffs[0])
    a = b = 0.0
    for c, o, _ in g.num.terms():
        if o == 1.0:
            a = c / d
        elif o == 0.0:
            b = c / d
        else:
            return None
    return a, b


def _exp_of(a: float, b: float) -> FOTF:
    """exp(a s + b) as a model: a <= 0 is a delay, a > 0 non-causal."""
    with np.errstate(over="ignore", under="ignore"):
        k = float(np.exp(b))
    if not math.isfinite(k) or k == 0.0:
        raise ValueError(f"exp({b!r}) is out of the floating-point range")
    if a <= 0:
        return FOTF._make(FPoly._raw(np.array([k]), np.zeros(1), np.zeros(1)), _ONE, -a)
    return FOTF._make(
        FPoly._raw(np.array([k]), np.zeros(1), np.zeros(1)),
        FPoly._raw(np.ones(1), np.zeros(1), np.array([a])),
        0.0,
    )


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.toks = _tokenize(text)
        self.i = 0
        self.depth = 0

    @property
    def tok(self) -> _Tok:
        return self.toks[self.i]

    def fail(self, msg: str, tok: _Tok | None = None) -> ValueError:
        t = tok or self.tok
        return _error(self.text, t.pos, msg)

    def take(self, kind: str) -> _Tok:
        t = self.tok
        if t.kind != kind:
            raise self.fail(f"expected {kind!r}, found {t.text or 'end of text'!r}")
        self.i += 1
        return t

    def apply(self, tok: _Tok, fn: str, a: FOTF, b: FOTF) -> FOTF:
        try:
            if fn == "+":
                return a + b
            if fn == "-":
                return a - b
            if fn == "*":
                return a * b
            if fn == "/":
                return a / b
            return self.power(tok, a, b)
        except ZeroDivisionError:
            raise self.fail("division by a zero model", tok) from None
        except (ValueError, ArithmeticError) as exc:
            raise self.fail(str(exc).split("\n")[0], tok) from None

    def power(self, tok: _Tok, base: FOTF, expo: FOTF) -> FOTF:
        p = _constant(expo)
        if p is not None:
            return base**p
        k = _constant(base)
        aff = _affine(expo)
        if k is not None and k > 0 and aff is not None:
            # k^(a s + b) = exp(a ln k s + b ln k)
            return _exp_of(aff[0] * math.log(k), aff[1] * math.log(k))
        raise ValueError("the exponent must be a real constant (or a*s for a power of e)")

    def parse(self) -> FOTF:
        if not self.text.strip():
            raise _error(self.text, 0, "empty model string")
        g = self.expr()
        if self.tok.kind != "end":
            raise self.fail(f"unexpected {self.tok.text!r}")
        return g

    def enter(self) -> None:
        self.depth += 1
        if self.depth > _MAX_DEPTH:
            raise self.fail(f"expression nested deeper than {_MAX_DEPTH} levels")

    def expr(self) -> FOTF:
        self.enter()
        g = self.term()
        while self.tok.kind in ("+", "-"):
            op = self.take(self.tok.kind)
            h = self.term()
            g = self.apply(op, op.kind, g, h)
        self.depth -= 1
        return g

    def term(self) -> FOTF:
        g = self.unary()
        while True:
            t = self.tok
            if t.kind in ("*", "/"):
                self.i += 1
                h = self.unary()
                g = self.apply(t, t.kind, g, h)
            elif t.kind in ("s", "e", "exp", "("):
                h = self.unary()
                g = self.apply(t, "*", g, h)
            elif t.kind == "num":
                raise self.fail("a number cannot follow here (missing operator?)")
            else:
                return g

    def unary(self) -> FOTF:
        t = self.tok
        if t.kind in ("+", "-"):
            self.i += 1
            self.enter()
            g = self.unary()
            self.depth -= 1
            return -g if t.kind == "-" else g
        return self.pow_()

    def pow_(self) -> FOTF:
        base = self.primary()
        t = self.tok
        if t.kind == "pow":
            self.i += 1
            self.enter()
            expo = self.unary()
            self.depth -= 1
            return self.apply(t, "^", base, expo)
        return base

    def primary(self) -> FOTF:
        t = self.tok
        if t.kind == "num":
            self.i += 1
            v = float(t.text)
            if not math.isfinite(v):
                raise self.fail(f"number {t.text!r} is out of the floating-point range", t)
            return FOTF(v)
        if t.kind == "s":
            self.i += 1
            return FOTF.s
        if t.kind == "e":
            self.i += 1
            return FOTF(math.e)
        if t.kind == "exp":
            self.i += 1
            self.take("(")
            arg_tok = self.tok
            arg = self.expr()
            self.take(")")
            aff = _affine(arg)
            if aff is None:
                raise self.fail("exp() needs an argument of the form a*s + b", arg_tok)
            try:
                return _exp_of(*aff)
            except ValueError as exc:
                raise self.fail(str(exc), arg_tok) from None
        if t.kind == "(":
            self.i += 1
            g = self.expr()
            self.take(")")
            return g
        if t.kind == "end":
            raise self.fail("unexpected end of text")
        raise self.fail(f"unexpected {t.text!r}")


def parse_fotf(text: str) -> FOTF:
    """Parse a model string into an FOTF.

    Parameters
    ----------
    text : str
        Rational expression in ``s`` with real exponents: numbers
        (``1.5``, ``2e-3``), ``s``, ``+ - * /``, ``^`` or ``**``,
        parentheses, implicit multiplication (``0.8s^2.2``), ``exp(-L s)``
        for a delay and ``e``. Whitespace is allowed between tokens.

    Returns
    -------
    FOTF
        The simplified model.

    Raises
    ------
    ValueError
        For a syntax error, an unknown name, a non-constant exponent, a
        division by a zero model, or an out-of-range number; the message
        shows the text and a caret under the offending position.
    TypeError
        If ``text`` is not a string.

    Notes
    -----
    Recursive descent, O(len(text)) plus the cost of the implied algebra.
    ``repr(G)`` of any FOTF parses back to an equal model (floats are
    printed with ``repr`` precision).

    References
    ----------
    Book §13.2 (models built from ``s = fotf('s')``, Ex. 12 with the errata
    docs/errata.md E13.19).

    Examples
    --------
    >>> parse_fotf("exp(-0.5s)/(s+1)")
    1/(s + 1)*exp(-0.5s)
    """
    if not isinstance(text, str):
        raise TypeError(f"text must be a str, got {type(text).__name__}")
    if len(text) > _MAX_LEN:
        raise ValueError(f"text must have at most {_MAX_LEN} characters, got {len(text)}")
    try:
        return _Parser(text).parse()
    except RecursionError:  # pragma: no cover - guarded by _MAX_DEPTH
        raise ValueError("invalid model string: expression nested too deeply") from None
    except ZeroDivisionError as exc:
        raise ValueError(f"invalid model string: {exc}\n  {text}") from None
    except ArithmeticError as exc:
        raise ValueError(f"invalid model string: {exc}\n  {text}") from None
