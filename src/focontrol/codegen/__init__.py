"""focontrol.codegen: C99 code for discrete FO filters and controllers.

Book Ch. 12 and the paper §5.4: :func:`to_c` emits a header and a source
with no dynamic allocation for a :class:`~focontrol.approx.DiscreteFilter`
or a :class:`~focontrol.realtime.FOPIDController`.
"""

from __future__ import annotations

from .c import CCode, to_c

__all__: list[str] = [
    "CCode",
    "to_c",
]
