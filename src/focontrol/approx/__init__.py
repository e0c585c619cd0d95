"""focontrol.approx: integer-order approximation and discretization of FO operators."""

from __future__ import annotations

from .approximate import approximate
from .classical import carlson, charef, matsuda
from .continued_fraction import cfe
from .discrete_filter import DiscreteFilter, FilterStream
from .discretize import (
    GL,
    IRID,
    SRID,
    STS,
    AlAlaouiCFE,
    DiscretizationMethod,
    Lubich,
    OustaloupMatched,
    OustaloupTustin,
    TustinCFE,
    discretize,
    discretize_methods,
    irid_folpf,
)
from .fitting import fit_frequency
from .oustaloup import oustaloup, oustaloup_refined
from .reduction import ReductionResult, reduce_h2

__all__: list[str] = [
    "GL",
    "IRID",
    "SRID",
    "STS",
    "AlAlaouiCFE",
    "DiscreteFilter",
    "DiscretizationMethod",
    "FilterStream",
    "Lubich",
    "OustaloupMatched",
    "OustaloupTustin",
    "ReductionResult",
    "TustinCFE",
    "approximate",
    "carlson",
    "cfe",
    "charef",
    "discretize",
    "discretize_methods",
    "fit_frequency",
    "irid_folpf",
    "matsuda",
    "oustaloup",
    "oustaloup_refined",
    "reduce_h2",
]
