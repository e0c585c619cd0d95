"""FO LTI models: FPoly, FOTF, FOSS, the model parser (Book Ch. 2-3, §13.2).

Pseudo-/quasi-polynomials (:class:`FPoly`), SISO fractional-order transfer
functions (:class:`FOTF`, :func:`fotf`), commensurate-order state space
(:class:`FOSS`), the model-string parser, commensurate-order tools,
interconnections and dictionary serialization. Imports no higher layer;
``FOTF.is_stable`` imports :mod:`focontrol.analysis` lazily.
"""

from __future__ import annotations

from .commensurate import (
    MAX_LAMBDA_DEGREE,
    CommensurateForm,
    commensurate_base,
    lambda_polynomial,
    principal_sheet_roots,
)
from .foss import FOSS, ctrb, is_controllable, is_observable, obsv, realize
from .fotf import FOTF, fotf
from .fotf_matrix import FOTFMatrix, append, mimo_interconnect, mimo_parallel, mimo_series
from .fpoly import ORDER_TOL, FPoly
from .interconnect import feedback, parallel, series
from .parser import parse_fotf
from .sheet_roots import MAX_SHEET_ROOTS, SheetCount, count_sheet_roots, sheet_roots

__all__ = [
    "FOSS",
    "FOTF",
    "MAX_LAMBDA_DEGREE",
    "MAX_SHEET_ROOTS",
    "ORDER_TOL",
    "CommensurateForm",
    "FOTFMatrix",
    "FPoly",
    "SheetCount",
    "append",
    "commensurate_base",
    "count_sheet_roots",
    "ctrb",
    "feedback",
    "fotf",
    "is_controllable",
    "is_observable",
    "lambda_polynomial",
    "mimo_interconnect",
    "mimo_parallel",
    "mimo_series",
    "obsv",
    "parallel",
    "parse_fotf",
    "principal_sheet_roots",
    "realize",
    "series",
    "sheet_roots",
]
