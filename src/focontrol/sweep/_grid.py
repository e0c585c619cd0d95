"""Sweep grids: Cartesian products, point lists and seeded random designs.

A grid becomes a tuple of points (``dict`` of parameter name -> scalar) in a
fixed order, checked once before any work starts. :class:`Design` holds the
points of :func:`latin_hypercube` and :func:`monte_carlo`; both draw their
uniforms from ``numpy.random.default_rng(seed)`` only, so a design is the
same on every machine and with every scheduler.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from numbers import Integral, Real
from typing import Any

import numpy as np

from .._validation import check_int

__all__ = ["RESERVED_COLUMNS", "Design", "latin_hypercube", "monte_carlo"]

#: result columns that a parameter may not be named after
RESERVED_COLUMNS: tuple[str, ...] = ("error", "key", "seed", "wall_time")

Point = dict[str, Any]


@dataclass(frozen=True)
class Design:
    """A seeded random design: fixed points drawn once from a distribution.

    Attributes
    ----------
    kind : str
        ``"latin_hypercube"`` or ``"monte_carlo"``.
    names : tuple of str
        Parameter names, in the order given.
    points : tuple of dict
        The points, each a dict name -> float.
    seed : int
        Seed of the generator that drew them.
    """

    kind: str
    names: tuple[str, ...]
    points: tuple[Point, ...] = field(repr=False)
    seed: int = 0

    def __len__(self) -> int:
        return len(self.points)

    def __repr__(self) -> str:
        return (
            f"Design(kind={self.kind!r}, n={len(self.points)}, names={self.names!r}, "
            f"seed={self.seed})"
        )


def _sampler(name: str, spec: Any) -> Any:
    """Inverse CDF u -> value of one dimension: (low, high) or a scipy.stats distribution."""
    ppf = getattr(spec, "ppf", None)
    if callable(ppf):
        return lambda u: np.asarray(ppf(u), dtype=float)
    if isinstance(spec, (tuple, list)) and len(spec) == 2:
        lo, hi = spec
        if all(isinstance(v, (Real, np.floating, np.integer)) and not isinstance(v, bool)
               for v in (lo, hi)):  # fmt: skip
            flo, fhi = float(lo), float(hi)
            if math.isfinite(flo) and math.isfinite(fhi) and flo < fhi:
                return lambda u: flo + (fhi - flo) * u
    raise ValueError(
        f"distributions[{name!r}] must be a (low, high) pair of finite numbers with "
        f"low < high, or a frozen scipy.stats distribution; got {spec!r}"
    )


def _design_specs(arg: str, distributions: Any) -> list[tuple[str, Any]]:
    if not isinstance(distributions, Mapping):
        raise TypeError(
            f"{arg} must be a dict of parameter name -> (low, high) or distribution, "
            f"got {type(distributions).__name__}"
        )
    if not distributions:
        raise ValueError(f"{arg} must name at least one parameter, got an empty dict")
    out = []
    for name, spec in distributions.items():
        _check_name(name)
        out.append((name, _sampler(name, spec)))
    return out


def _design(kind: str, arg: str, distributions: Any, n: int, seed: int) -> Design:
    specs = _design_specs(arg, distributions)
    count = check_int("n", n, ge=1)
    s = check_int("seed", seed, ge=0)
    rng = np.random.default_rng(s)
    cols = []
    for _name, ppf in specs:
        if kind == "latin_hypercube":
            u = (rng.permutation(count) + rng.random(count)) / count
        else:
            u = rng.random(count)
        vals = np.asarray(ppf(u), dtype=float)
        if not np.all(np.isfinite(vals)):
            raise ValueError(f"distributions[{_name!r}] gave non-finite values on (0, 1)")
        cols.append(vals)
    names = tuple(name for name, _ in specs)
    points = tuple(
        {name: float(col[i]) for name, col in zip(names, cols, strict=True)} for i in range(count)
    )
    return Design(kind, names, points, s)


def latin_hypercube(distributions: Mapping[str, Any], n: int, *, seed: int = 0) -> Design:
    """Latin-hypercube design of n points over independent parameters.

    Parameters
    ----------
    distributions : dict
        Parameter name -> ``(low, high)`` (uniform) or a frozen
        ``scipy.stats`` distribution (sampled through its ``ppf``).
    n : int
        Number of points, n >= 1.
    seed : int, default 0
        Seed of ``numpy.random.default_rng``; the same seed gives the same
        points everywhere.

    Returns
    -------
    Design
        ``n`` points; every parameter has exactly one point in each of the
        n equal-probability strata.

    Raises
    ------
    ValueError
        If the dict is empty, a name is reserved or not an identifier, or a
        bound pair is not finite with low < high.
    TypeError
        If ``distributions`` is not a dict or ``n``/``seed`` not integers.

    Notes
    -----
    Stratum i of a parameter is (i + U)/n with U uniform on [0, 1), the
    strata permuted independently per parameter (McKay, Beckman and
    Conover's design). O(n d).

    References
    ----------
    M. D. McKay, R. J. Beckman, W. J. Conover, "A comparison of three
    methods for selecting values of input variables in the analysis of
    output from a computer code", Technometrics 21 (1979) 239-245.

    Examples
    --------
    >>> d = latin_hypercube({"K": (2.75, 3.75), "L": (45.0, 55.0)}, 8, seed=1)
    >>> len(d), d.names
    (8, ('K', 'L'))
    """
    return _design("latin_hypercube", "distributions", distributions, n, seed)


def monte_carlo(distributions: Mapping[str, Any], n: int, *, seed: int = 0) -> Design:
    """Monte-Carlo design: n independent random points.

    Parameters
    ----------
    distributions : dict
        Parameter name -> ``(low, high)`` (uniform) or a frozen
        ``scipy.stats`` distribution (sampled through its ``ppf``).
    n : int
        Number of points, n >= 1.
    seed : int, default 0
        Seed of ``numpy.random.default_rng``; the same seed gives the same
        points everywhere.

    Returns
    -------
    Design
        ``n`` independent draws.

    Raises
    ------
    ValueError
        If the dict is empty, a name is reserved or not an identifier, or a
        bound pair is not finite with low < high.
    TypeError
        If ``distributions`` is not a dict or ``n``/``seed`` not integers.

    Notes
    -----
    Inverse-CDF sampling of one uniform stream, parameter after parameter
    in dict order. Statistics of the results converge as O(n^-1/2).
    O(n d).

    References
    ----------
    Book §10 and §15 judge robustness over sets of uncertain plants; the
    sampling is the standard inverse-transform method.

    Examples
    --------
    >>> d = monte_carlo({"K": (2.75, 3.75)}, 100, seed=3)
    >>> all(2.75 <= p["K"] < 3.75 for p in d.points)
    True
    """
    return _design("monte_carlo", "distributions", distributions, n, seed)


# --------------------------------------------------------------------- normalization
def _check_name(name: Any) -> str:
    if not isinstance(name, str) or not name.isidentifier():
        raise ValueError(f"grid parameter names must be identifiers (keyword names), got {name!r}")
    if name in RESERVED_COLUMNS:
        listed = ", ".join(repr(c) for c in RESERVED_COLUMNS)
        raise ValueError(f"grid parameter {name!r} is reserved for a result column ({listed})")
    return name


def scalar(where: str, v: Any) -> Any:
    """``v`` as a plain Python bool, int, float or str; ValueError otherwise."""
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (Integral, np.integer)):
        return int(v)
    if isinstance(v, (Real, np.floating)):
        return float(v)
    if isinstance(v, str):
        return v
    raise ValueError(f"{where} must be a scalar (bool, int, float or str), got {v!r}")


def _values(name: str, values: Any) -> list[Any]:
    if isinstance(values, np.ndarray):
        if values.ndim != 1:
            raise ValueError(
                f"grid[{name!r}] must be a 1-D list of values, got shape {values.shape}"
            )
        values = values.tolist()
    if not isinstance(values, (list, tuple, range)):
        raise ValueError(
            f"grid[{name!r}] must be a list of values, got {type(values).__name__} {values!r}"
        )
    if len(values) == 0:
        raise ValueError(f"grid[{name!r}] is empty: the Cartesian product has no points")
    return [scalar(f"grid[{name!r}] entries", v) for v in values]


def expand(grid: Any) -> tuple[tuple[str, ...], tuple[Point, ...]]:
    """Parameter names and the points of a grid, in sweep order.

    Parameters
    ----------
    grid : dict, list of dict or Design
        A dict of value lists (Cartesian product, the last name varying
        fastest), a list of point dicts with the same names, or a Design.

    Returns
    -------
    names : tuple of str
        Parameter names.
    points : tuple of dict
        The points.

    Raises
    ------
    ValueError
        If the grid is empty, a value list is not a list or empty, a name
        is reserved or not an identifier, points have different names, a
        value is not a scalar, or two points are equal.
    TypeError
        If ``grid`` is none of the accepted kinds.
    """
    if isinstance(grid, Design):
        names, points = grid.names, grid.points
    elif isinstance(grid, Mapping):
        if not grid:
            raise ValueError("grid must name at least one parameter, got an empty dict")
        names = tuple(_check_name(n) for n in grid)
        axes = [_values(n, grid[n]) for n in names]
        points = tuple(dict(zip(names, combo, strict=True)) for combo in itertools.product(*axes))
    elif isinstance(grid, Sequence) and not isinstance(grid, (str, bytes)):
        if len(grid) == 0:
            raise ValueError("grid must hold at least one point, got an empty list")
        first = grid[0]
        if not isinstance(first, Mapping) or not first:
            raise ValueError(f"grid points must be non-empty dicts, got {first!r}")
        names = tuple(_check_name(n) for n in first)
        pts = []
        for i, p in enumerate(grid):
            if not isinstance(p, Mapping) or set(p) != set(names):
                raise ValueError(
                    f"grid[{i}] must be a dict with the names of grid[0] {sorted(names)}, got {p!r}"
                )
            pts.append({n: scalar(f"grid[{i}][{n!r}]", p[n]) for n in names})
        points = tuple(pts)
    else:
        raise TypeError(
            "grid must be a dict of value lists, a list of dicts or a Design "
            "(latin_hypercube, monte_carlo), got " + type(grid).__name__
        )
    return names, points
