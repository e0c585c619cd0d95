"""Sets of uncertain plants for robust design (Book §10.1.3, §10.2.1).

A :class:`PlantSet` is a finite list of plant models with one nominal
member: the "known range of variation" of a CRONE 3 design (§10.1.3) and
the plant template 𝒢 of QFT (§10.2.1), whose frequency responses at a
design frequency form the template on the Nichols chart.
:func:`uncertain_plant` builds it from a parametric model with interval
parameters (gain, time constant, delay, ...), sampled on a grid that
contains every vertex of the parameter box.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._typing import ArrayLike, ComplexArray
from .._validation import as_float_array, check_int, check_real
from ..lti.fotf import FOTF
from ._specs import as_plant

__all__ = ["PlantSet", "uncertain_plant"]


@dataclass(frozen=True, eq=False)
class PlantSet:
    """A finite set of plant models with a nominal member.

    Parameters
    ----------
    plants : tuple of FOTF
        The plants (at least one).
    nominal : int, default 0
        Index of the nominal plant G_0 in ``plants``.
    params : tuple of dict, default ()
        The parameter values of each plant (empty when not parametric).

    Attributes
    ----------
    plants, nominal, params
        As given.

    Returns
    -------
    PlantSet
        The (immutable) set; ``len(ps)`` plants, ``ps.template(omega)``
        their responses.

    Raises
    ------
    ValueError
        If the set is empty, ``nominal`` is out of range or ``params`` has
        the wrong length.

    Notes
    -----
    Evaluation is exact (``FOTF.__call__``); O(plants x frequencies).

    References
    ----------
    Book §10.1.3 (plant parameters "within a known range"); §10.2.1
    (plant template and nominal plant).
    """

    plants: tuple[FOTF, ...]
    nominal: int = 0
    params: tuple[dict[str, float], ...] = field(default=())

    def __post_init__(self) -> None:
        ps = tuple(as_plant(p, f"plants[{i}]") for i, p in enumerate(self.plants))
        if not ps:
            raise ValueError("plants must contain at least one plant")
        n = check_int("nominal", self.nominal, ge=0, le=len(ps) - 1)
        if self.params and len(self.params) != len(ps):
            raise ValueError(
                f"params must have one entry per plant ({len(ps)}), got {len(self.params)}"
            )
        object.__setattr__(self, "plants", ps)
        object.__setattr__(self, "nominal", n)
        object.__setattr__(self, "params", tuple(dict(p) for p in self.params))

    def __len__(self) -> int:
        return len(self.plants)

    @property
    def nominal_plant(self) -> FOTF:
        """The nominal plant G_0."""
        return self.plants[self.nominal]

    def template(self, omega: ArrayLike) -> ComplexArray:
        """G_i(j omega): array of shape (len(omega), len(self)), exact."""
        w = as_float_array("omega", omega, ndim=1)
        out = np.empty((w.size, len(self.plants)), dtype=complex)
        for i, g in enumerate(self.plants):
            out[:, i] = np.asarray(g(1j * w), dtype=complex)
        return out

    def __repr__(self) -> str:
        return f"PlantSet({len(self.plants)} plants, nominal={self.plants[self.nominal]!r})"


def as_plant_set(plants: Any, name: str = "plant_set") -> PlantSet:
    """A PlantSet from a PlantSet, one plant, or a sequence (first = nominal)."""
    if isinstance(plants, PlantSet):
        return plants
    if isinstance(plants, (list, tuple)):
        if not plants:
            raise ValueError(f"{name} must contain at least one plant")
        return PlantSet(tuple(as_plant(p, f"{name}[{i}]") for i, p in enumerate(plants)))
    return PlantSet((as_plant(plants, name),))


def uncertain_plant(
    model: Callable[..., Any],
    intervals: Mapping[str, Sequence[float]],
    *,
    nominal: Mapping[str, float] | None = None,
    n_grid: int = 3,
) -> PlantSet:
    """Plant set of a parametric model with interval parameters.

    Parameters
    ----------
    model : callable
        ``model(**values)`` returns the plant (FOTF, model string or
        python-control system) for one value of each parameter, e.g.
        ``lambda k, tau: fotf(f"{k}*exp(-5s)/({tau}s+1)")``.
    intervals : mapping of str to (lo, hi)
        The parameter box, lo <= hi (finite).
    nominal : mapping of str to float, optional
        The nominal parameters (inside the box); default the box centre.
    n_grid : int, default 3
        Points per interval (evenly spaced, ends included, so every vertex
        of the box is in the set), 2 <= n_grid <= 50; a degenerate
        interval lo == hi gives one point.

    Returns
    -------
    PlantSet
        The nominal plant first, then the grid points (n_grid^p plants for
        p parameters); ``params`` holds each plant's values.

    Raises
    ------
    ValueError
        If an interval is empty or not finite, the nominal is outside the
        box or names other parameters, or the grid would exceed 20000
        plants.
    TypeError
        If ``model`` is not callable or returns something that is not a
        plant.

    Notes
    -----
    The vertices matter because the extreme responses of the plants of
    Book (10.16) (gain and time constant in intervals) lie on the edges of
    the box; the interior grid points fill the template. Cost: one model
    call per plant.

    References
    ----------
    Book §10.2.1 (templates); §10.2.2, eq. (10.16) (k in [2, 9.8],
    tau in [380, 1200] s).
    """
    if not callable(model):
        raise TypeError(f"model must be callable, got {type(model).__name__}")
    n = check_int("n_grid", n_grid, ge=2, le=50)
    if not isinstance(intervals, Mapping) or not intervals:
        raise ValueError(
            f"intervals must be a non-empty mapping name -> (lo, hi), got {intervals!r}"
        )
    axes: dict[str, np.ndarray[Any, Any]] = {}
    for k, iv in intervals.items():
        try:
            lo, hi = (float(v) for v in iv)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"intervals[{k!r}] must be (lo, hi), got {iv!r}") from exc
        if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
            raise ValueError(f"intervals[{k!r}] must be finite with lo <= hi, got {iv!r}")
        axes[k] = np.array([lo]) if lo == hi else np.linspace(lo, hi, n)
    total = math.prod(a.size for a in axes.values())
    if total > 20000:
        raise ValueError(f"the grid has {total} plants (> 20000); lower n_grid")
    if nominal is None:
        nom = {k: 0.5 * (a[0] + a[-1]) for k, a in axes.items()}
    else:
        if set(nominal) != set(axes):
            raise ValueError(
                f"nominal must give exactly the parameters {sorted(axes)}, got {sorted(nominal)}"
            )
        nom = {}
        for k, a in axes.items():
            v = check_real(f"nominal[{k!r}]", nominal[k])
            if not a[0] <= v <= a[-1]:
                raise ValueError(f"nominal[{k!r}] = {v:g} is outside [{a[0]:g}, {a[-1]:g}]")
            nom[k] = v
    names = list(axes)
    pts = [nom] + [
        dict(zip(names, map(float, c), strict=True)) for c in itertools.product(*axes.values())
    ]
    plants = tuple(as_plant(model(**p), f"model({p})") for p in pts)
    return PlantSet(plants, 0, tuple(pts))
