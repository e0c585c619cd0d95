"""Grid checks shared by the ready studies: known axes, checked values, defaults."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .._validation import check_int, check_real
from ._grid import expand

__all__ = ["Axis", "int_axis", "real_axis", "study_points"]


@dataclass(frozen=True)
class Axis:
    """One study parameter: value check, default value list and nominal value."""

    check: Callable[[str, Any], Any]
    default: Sequence[Any]
    nominal: Any
    help: str


def real_axis(
    default: Sequence[float],
    nominal: float,
    help: str,
    *,
    ge: float | None = None,
    gt: float | None = None,
    le: float | None = None,
) -> Axis:
    """A real-valued axis checked with check_real and the given bounds."""
    return Axis(lambda n, v: check_real(n, v, ge=ge, gt=gt, le=le), default, nominal, help)


def int_axis(default: Sequence[int], nominal: int, help: str, *, ge: int = 0) -> Axis:
    """An integer axis (a float with an integer value is accepted) checked >= ge."""

    def check(name: str, v: Any) -> int:
        if isinstance(v, float) and v.is_integer():
            v = int(v)
        return check_int(name, v, ge=ge)

    return Axis(check, default, nominal, help)


def study_points(study: str, grid: Any, axes: Mapping[str, Axis]) -> list[dict[str, Any]]:
    """Checked points of a study grid, every axis present.

    A dict grid overrides the default value lists of the axes it names and
    the study runs the Cartesian product of all of them; a list of dicts or
    a Design is taken point by point, axes it does not name at their
    nominal value. Unknown names and bad values raise ValueError (TypeError
    for a value of the wrong kind) before any work.
    """
    if grid is None:
        grid = {}
    if isinstance(grid, Mapping):
        unknown = [n for n in grid if n not in axes]
        if not unknown:
            grid = {**{n: list(a.default) for n, a in axes.items()}, **grid}
    names, raw = expand(grid)
    unknown = [n for n in names if n not in axes]
    if unknown:
        raise ValueError(
            f"{study} has no parameter {unknown[0]!r}; its grid parameters are "
            + ", ".join(repr(a) for a in axes)
        )
    out = []
    for p in raw:
        point = {}
        for name, axis in axes.items():
            point[name] = axis.check(f"{study} {name}", p[name]) if name in p else axis.nominal
        out.append(point)
    return out
