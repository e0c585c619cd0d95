"""C99 code generation for discrete FO filters and controllers (Book Ch. 12; the paper §5.4).

:func:`to_c` turns a :class:`~focontrol.approx.DiscreteFilter` or a
:class:`~focontrol.realtime.FOPIDController` into a self-contained C99
header and source: a state type ``{name}_t``, ``{name}_init`` and
``{name}_step`` (filters) or ``{name}_update`` (controllers). FIR filters
become a ring buffer (each sample stored twice, so the tap loop runs over a
contiguous window), IIR filters a cascade of second-order sections in
transposed direct form II (or, for very high-order filters without known
poles, one transposed direct form II). No dynamic allocation; coefficients
are printed with full precision (shortest round-trip repr, as %.17g).
"""

from __future__ import annotations

import keyword
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._validation import check_option
from ..approx.discrete_filter import DiscreteFilter
from ..realtime.fopid import FOPIDController

__all__ = [
    "CCode",
    "to_c",
]

_C_KEYWORDS = frozenset(
    [
        "auto",
        "break",
        "case",
        "char",
        "const",
        "continue",
        "default",
        "do",
        "double",
        "else",
        "enum",
        "extern",
        "float",
        "for",
        "goto",
        "if",
        "inline",
        "int",
        "long",
        "register",
        "restrict",
        "return",
        "short",
        "signed",
        "sizeof",
        "static",
        "struct",
        "switch",
        "typedef",
        "union",
        "unsigned",
        "void",
        "volatile",
        "while",
        "_Bool",
        "_Complex",
        "_Imaginary",
    ]
)

#: IIR filters above this order without stored poles use one direct form
_MAX_SOS_FROM_ROOTS = 24


@dataclass(frozen=True)
class CCode:
    """Generated C99 code: a header and a source file.

    Attributes
    ----------
    name : str
        Prefix of every generated identifier.
    dtype : str
        "double" or "float".
    header : str
        Contents of ``{name}.h``.
    source : str
        Contents of ``{name}.c`` (includes ``"{name}.h"``).
    """

    name: str
    dtype: str
    header: str = field(repr=False)
    source: str = field(repr=False)

    def __repr__(self) -> str:
        return (
            f"CCode(name={self.name!r}, dtype={self.dtype!r}, "
            f"header={len(self.header.splitlines())} lines, "
            f"source={len(self.source.splitlines())} lines)"
        )

    def write(self, directory: str | Path) -> tuple[Path, Path]:
        """Write ``{name}.h`` and ``{name}.c`` into ``directory``.

        Parameters
        ----------
        directory : str or Path
            Existing directory.

        Returns
        -------
        tuple of Path
            Paths of the header and the source.

        References
        ----------
        ISO/IEC 9899:1999 (C99).
        """
        d = Path(directory)
        h = d / f"{self.name}.h"
        c = d / f"{self.name}.c"
        h.write_text(self.header)
        c.write_text(self.source)
        return h, c


def _lit(v: float, dtype: str) -> str:
    s = repr(float(v))
    if "e" not in s and "." not in s:
        s += ".0"
    return s + ("f" if dtype == "float" else "")


def _array(vals: Any, dtype: str, per_line: int = 4) -> str:
    items = [_lit(v, dtype) for v in np.ravel(vals)]
    lines = [", ".join(items[i : i + per_line]) for i in range(0, len(items), per_line)]
    return "{\n    " + ",\n    ".join(lines) + "\n}"


def _check_name(name: str) -> str:
    if not isinstance(name, str):
        raise TypeError(f"name must be a string, got {type(name).__name__}")
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name) or name in _C_KEYWORDS:
        raise ValueError(f"name must be a C identifier (letters, digits, _), got {name!r}")
    if keyword.iskeyword(name):  # harmless in C, but keeps names portable to bindings
        raise ValueError(f"name must not be a Python keyword, got {name!r}")
    return name


class _Block:
    """C fragments of one filter: struct members, init code, step function."""

    def __init__(self, filt: DiscreteFilter, prefix: str, dtype: str, stype: str) -> None:
        self.prefix = prefix
        t = dtype
        static = "static "
        self.kind: str
        if filt.is_fir:
            self.kind = "fir"
            m = filt.length
            self.members = [f"{t} {prefix}buf[{2 * m}];", f"int {prefix}pos;"]
            self.init = [
                f"for (i = 0; i < {2 * m}; ++i) st->{prefix}buf[i] = 0;",
                f"st->{prefix}pos = 0;",
            ]
            self.consts = f"static const {t} {prefix}taps[{m}] = {_array(filt.b[::-1], t)};\n"
            self.body = (
                f"{static}{t} {prefix}step_impl({stype} *st, {t} x)\n"
                "{\n"
                f"    int p = st->{prefix}pos;\n"
                "    int i;\n"
                f"    {t} acc = 0;\n"
                f"    const {t} *w;\n"
                f"    st->{prefix}buf[p] = x;\n"
                f"    st->{prefix}buf[p + {m}] = x;\n"
                f"    w = st->{prefix}buf + p + 1;\n"
                f"    for (i = 0; i < {m}; ++i) acc += {prefix}taps[i] * w[i];\n"
                "    ++p;\n"
                f"    st->{prefix}pos = (p == {m}) ? 0 : p;\n"
                "    return acc;\n"
                "}\n"
            )
        elif filt.has_zpk or filt.order <= _MAX_SOS_FROM_ROOTS:
            self.kind = "sos"
            sos = filt.sos()
            ns = sos.shape[0]
            coef = np.column_stack([sos[:, 0], sos[:, 1], sos[:, 2], sos[:, 4], sos[:, 5]])
            self.members = [f"{t} {prefix}z[{ns}][2];"]
            self.init = [
                f"for (i = 0; i < {ns}; ++i) {{ st->{prefix}z[i][0] = 0; "
                f"st->{prefix}z[i][1] = 0; }}"
            ]
            rows = ",\n    ".join("{" + ", ".join(_lit(v, t) for v in row) + "}" for row in coef)
            self.consts = f"static const {t} {prefix}sos[{ns}][5] = {{\n    {rows}\n}};\n"
            self.body = (
                f"{static}{t} {prefix}step_impl({stype} *st, {t} x)\n"
                "{\n"
                "    int i;\n"
                f"    {t} y = x, u;\n"
                f"    for (i = 0; i < {ns}; ++i) {{\n"
                f"        const {t} *c = {prefix}sos[i];\n"
                f"        {t} *z = st->{prefix}z[i];\n"
                "        u = y;\n"
                "        y = c[0] * u + z[0];\n"
                "        z[0] = c[1] * u - c[3] * y + z[1];\n"
                "        z[1] = c[2] * u - c[4] * y;\n"
                "    }\n"
                "    return y;\n"
                "}\n"
            )
        else:
            self.kind = "df2t"
            n = filt.order + 1
            b = np.concatenate([filt.b, np.zeros(n - filt.b.size)])
            a = np.concatenate([filt.a, np.zeros(n - filt.a.size)])
            self.members = [f"{t} {prefix}z[{n - 1}];"]
            self.init = [f"for (i = 0; i < {n - 1}; ++i) st->{prefix}z[i] = 0;"]
            self.consts = (
                f"static const {t} {prefix}b[{n}] = {_array(b, t)};\n"
                f"static const {t} {prefix}a[{n}] = {_array(a, t)};\n"
            )
            self.body = (
                f"{static}{t} {prefix}step_impl({stype} *st, {t} x)\n"
                "{\n"
                "    int i;\n"
                f"    {t} *z = st->{prefix}z;\n"
                f"    {t} y = {prefix}b[0] * x + z[0];\n"
                f"    for (i = 0; i < {n - 2}; ++i)\n"
                f"        z[i] = {prefix}b[i + 1] * x + z[i + 1] - {prefix}a[i + 1] * y;\n"
                f"    z[{n - 2}] = {prefix}b[{n - 1}] * x - {prefix}a[{n - 1}] * y;\n"
                "    return y;\n"
                "}\n"
            )


def _header(name: str, dtype: str, members: list[str], protos: list[str], doc: str) -> str:
    guard = f"{name.upper()}_H"
    mem = "\n".join(f"    {m}" for m in members) if members else "    int unused;"
    pr = "\n".join(protos)
    return (
        f"/* {name}.h -- generated by focontrol.codegen.to_c. {doc} */\n"
        f"#ifndef {guard}\n#define {guard}\n\n"
        '#ifdef __cplusplus\nextern "C" {\n#endif\n\n'
        f"typedef struct {name}_s {{\n{mem}\n}} {name}_t;\n\n"
        f"{pr}\n\n"
        "#ifdef __cplusplus\n}\n#endif\n\n"
        f"#endif /* {guard} */\n"
    )


def _filter_code(filt: DiscreteFilter, name: str, dtype: str) -> CCode:
    t = dtype
    blk = _Block(filt, "f_", t, f"{name}_t")
    init = "\n".join(f"    {line}" for line in blk.init)
    doc = (
        f"DiscreteFilter ({filt.method or 'user'}, {'FIR' if filt.is_fir else 'IIR'}, "
        f"order {filt.order}, dt = {filt.dt!r} s, realized as {blk.kind})."
    )
    header = _header(
        name,
        t,
        blk.members,
        [
            f"/* Reset the state to zero. */\nvoid {name}_init({name}_t *st);",
            f"/* Push one input sample, return one output sample. */\n"
            f"{t} {name}_step({name}_t *st, {t} x);",
        ],
        doc,
    )
    source = (
        f"/* {name}.c -- generated by focontrol.codegen.to_c. {doc} */\n"
        f'#include "{name}.h"\n\n'
        f"{blk.consts}\n{blk.body}\n"
        f"void {name}_init({name}_t *st)\n{{\n    int i;\n{init}\n    (void)i;\n}}\n\n"
        f"{t} {name}_step({name}_t *st, {t} x)\n{{\n    return f_step_impl(st, x);\n}}\n"
    )
    return CCode(name=name, dtype=t, header=header, source=source)


def _controller_code(ctl: FOPIDController, name: str, dtype: str) -> CCode:
    t = dtype
    blocks: list[_Block] = []
    dblk = iblk = None
    if ctl.d_filter is not None:
        dblk = _Block(ctl.d_filter, "d_", t, f"{name}_t")
        blocks.append(dblk)
    if ctl.i_filter is not None:
        iblk = _Block(ctl.i_filter, "i_", t, f"{name}_t")
        blocks.append(iblk)
    members = [m for b in blocks for m in b.members]
    members += [f"{t} acc;", f"{t} q_prev;", f"{t} aw;", f"{t} bias;", "int sat;"]
    members += [
        f"{t} u_last; /* last output, held when a sample is rejected */",
        "int status; /* 0: last sample used; 1: setpoint, 2: measurement not finite */",
        "unsigned long rejected_samples; /* non-finite samples since init */",
    ]
    init_lines = [line for b in blocks for line in b.init]
    init_lines += [
        "st->acc = 0;",
        "st->q_prev = 0;",
        "st->aw = 0;",
        "st->bias = 0;",
        "st->sat = 0;",
        "st->u_last = 0;",
        "st->status = 0;",
        "st->rejected_samples = 0;",
    ]
    init = "\n".join(f"    {line}" for line in init_lines)

    def L(v: float) -> str:
        return _lit(v, t)

    body = [f"    {t} e, u, us;", f"    {t} q = 0;", "    int sat = 0;"]
    body += [
        "    if (!isfinite(r) || !isfinite(y)) {",
        "        st->status = isfinite(y) ? 1 : 2;",
        "        ++st->rejected_samples;",
        "        return st->u_last;",
        "    }",
        "    st->status = 0;",
        "    e = r - y;",
        "    u = KP * (BW * r - y) + st->bias;",
    ]
    if dblk is not None:
        d_in = "-y" if ctl.derivative_on == "measurement" else "CW * r - y"
        body.append(f"    u += KD * d_step_impl(st, {d_in});")
    if ctl.Ki != 0.0:
        kb = "KB * st->aw" if ctl.anti_windup == "back-calculation" else L(0.0)
        if ctl.integral == "split":
            v = "i_step_impl(st, e)" if iblk is not None else "e"
            body.append(f"    q = {v} + {kb};")
        else:
            body.append(f"    q = e + {kb};")
        if ctl.anti_windup == "conditional":
            body.append(f"    if (st->sat != 0 && q * (({t})st->sat) > 0) q = 0;")
        if ctl.integral == "split":
            if ctl.integrator == "trapezoidal":
                body.append(f"    st->acc = st->acc + {L(0.5)} * DT * (q + st->q_prev);")
            else:
                body.append("    st->acc = st->acc + DT * q;")
            body.append("    st->q_prev = q;")
            body.append("    u += KI * st->acc;")
        else:
            body.append("    u += KI * i_step_impl(st, q);")
    body.append("    us = u;")
    if ctl.u_max is not None:
        body.append("    if (us > UMAX) { us = UMAX; sat = 1; }")
        if ctl.u_min is not None:
            body.append("    else if (us < UMIN) { us = UMIN; sat = -1; }")
    elif ctl.u_min is not None:
        body.append("    if (us < UMIN) { us = UMIN; sat = -1; }")
    body.append(f"    st->sat = {'sat' if ctl.Ki > 0 else '-sat'};")
    body.append("    st->aw = us - u;")
    body.append("    st->u_last = us;")
    body.append("    return us;")
    consts = [
        f"#define KP ({L(ctl.Kp)})",
        f"#define KI ({L(ctl.Ki)})",
        f"#define KD ({L(ctl.Kd)})",
        f"#define BW ({L(ctl.b)})",
        f"#define CW ({L(ctl.c)})",
        f"#define DT ({L(ctl.dt)})",
        f"#define KB ({L(ctl.tracking_gain)})",
    ]
    if ctl.u_max is not None:
        consts.append(f"#define UMAX ({L(ctl.u_max)})")
    if ctl.u_min is not None:
        consts.append(f"#define UMIN ({L(ctl.u_min)})")
    doc = (
        f"FOPIDController (Kp={ctl.Kp!r}, Ki={ctl.Ki!r}, Kd={ctl.Kd!r}, lam={ctl.lam!r}, "
        f"mu={ctl.mu!r}, dt={ctl.dt!r}, method={ctl.method!r}, integral={ctl.integral!r}, "
        f"anti_windup={ctl.anti_windup!r})."
    )
    header = _header(
        name,
        t,
        members,
        [
            f"/* Reset every state to zero. */\nvoid {name}_init({name}_t *st);",
            "/* One control step: returns u_k for setpoint r_k and measurement y_k.\n"
            "   A NaN or infinite input is rejected: no state changes, the last output\n"
            "   is returned, st->status is set (1 setpoint, 2 measurement) and\n"
            "   st->rejected_samples counts it. */\n"
            f"{t} {name}_update({name}_t *st, {t} setpoint, {t} measurement);",
        ],
        doc,
    )
    source = (
        f"/* {name}.c -- generated by focontrol.codegen.to_c. {doc} */\n"
        f'#include "{name}.h"\n#include <math.h>\n\n'
        "#ifdef __FAST_MATH__\n"
        f'#error "{name}.c rejects NaN/inf samples with isfinite(): compile without -ffast-math"\n'
        "#endif\n\n"
        + "\n".join(consts)
        + "\n\n"
        + "".join(b.consts + "\n" + b.body + "\n" for b in blocks)
        + f"void {name}_init({name}_t *st)\n{{\n    int i;\n{init}\n    (void)i;\n}}\n\n"
        + f"{t} {name}_update({name}_t *st, {t} setpoint, {t} measurement)\n{{\n"
        + f"    {t} r = setpoint;\n    {t} y = measurement;\n"
        + "\n".join(body)
        + "\n}\n"
    )
    return CCode(name=name, dtype=t, header=header, source=source)


def to_c(obj: DiscreteFilter | FOPIDController, name: str, dtype: str = "double") -> CCode:
    """Generate a self-contained C99 implementation of a filter or controller.

    Parameters
    ----------
    obj : DiscreteFilter or FOPIDController
        What to implement.
    name : str
        C identifier used as prefix: ``{name}_t``, ``{name}_init`` and
        ``{name}_step`` (filter) or ``{name}_update`` (controller).
    dtype : {"double", "float"}, default "double"
        Arithmetic and storage type.

    Returns
    -------
    CCode
        ``header`` and ``source`` text (``CCode.write(dir)`` saves them).

    Raises
    ------
    TypeError
        If ``obj`` is neither a DiscreteFilter nor an FOPIDController.
    ValueError
        If ``name`` is not a C identifier or ``dtype`` not "double"/"float".

    Notes
    -----
    FIR: ring buffer of 2M samples, M multiply-adds per step. IIR: the
    second-order sections of :meth:`DiscreteFilter.sos` (poles and zeros
    kept from the design when known), 5 multiplies per section, the same
    recursion as ``scipy.signal.sosfilt``; filters above order 24 without
    known poles use one transposed direct form II, the recursion of
    ``scipy.signal.lfilter``. Controllers mirror
    :meth:`FOPIDController.update` operation by operation, including the
    rejection of non-finite samples: ``isfinite`` (C99 ``<math.h>``
    macro) on both inputs, the last output held, ``status`` (0 ok, 1
    setpoint, 2 measurement) and ``rejected_samples`` in the state struct;
    ``{name}_init`` clears them. The controller source refuses to compile
    with ``-ffast-math`` (which would remove the check). No dynamic
    allocation, no library calls; compiles with ``gcc -std=c99 -pedantic``.

    References
    ----------
    Book §12.2 (discrete implementations); the paper §5.4, eqs. (33)–(34)
    (FIR realization with memory length L).

    Examples
    --------
    >>> import focontrol as foc
    >>> code = to_c(foc.discretize(0.5, 0.01, method="sts", N=10), "dhalf")
    >>> "dhalf_step" in code.header
    True
    """
    nm = _check_name(name)
    dt = check_option("dtype", dtype, ("double", "float"))
    if isinstance(obj, DiscreteFilter):
        return _filter_code(obj, nm, dt)
    if isinstance(obj, FOPIDController):
        return _controller_code(obj, nm, dt)
    raise TypeError(f"obj must be a DiscreteFilter or an FOPIDController, got {type(obj).__name__}")
