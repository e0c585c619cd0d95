"""focontrol.sweep: parameter sweeps and Monte-Carlo studies, serial or on Dask.

``focontrol.sweep(func, grid, ...)`` runs ``func`` at every point of a grid
(a dict of value lists, a list of point dicts, or a seeded design from
:func:`latin_hypercube` / :func:`monte_carlo`) in this process, on a
``distributed.LocalCluster`` or on an existing Dask cluster, and returns a
pandas DataFrame; with ``store=`` the finished rows go to a Parquet dataset
as they come, and a killed sweep resumes where it stopped (extra
``[dist]``: dask[distributed], pandas, pyarrow).

The package is itself callable: ``focontrol.sweep(...)`` is
:func:`focontrol.sweep.sweep`, while ``focontrol.sweep.latin_hypercube``
and the ready studies are its attributes. (The package module's class is a
``ModuleType`` subclass with ``__call__``; one object serves both uses
whichever way it was imported.) Importing it loads neither dask nor pandas.

Ready studies (also ``focontrol sweep STUDY`` on the command line):

* :func:`paper_pidk_study` -- the paper's PID^k backlash experiment over
  k x L/T x mesh damping x backlash x computation delay x encoder,
  residual vibration against the integer PID (k = 1);
* :func:`fmigo_rule_study` -- F-MIGO over the Chapter 5 FOPDT batch and a
  refit of the rule (5.27);
* :func:`fopid_robustness_study` -- Monte-Carlo robustness of a FOPID
  design over a parametric uncertain plant.
"""

from __future__ import annotations

import os
import sys
import types
from collections.abc import Callable, Mapping
from typing import Any

from ._fmigo import FmigoFit, fit_fmigo_rule, fmigo_rule_study
from ._grid import Design, latin_hypercube, monte_carlo
from ._paper import paper_pidk_study, pidk_ratio_table
from ._robust import fopid_robustness_study, robustness_summary
from ._run import sweep
from ._store import load

__all__ = [
    "Design",
    "FmigoFit",
    "fit_fmigo_rule",
    "fmigo_rule_study",
    "fopid_robustness_study",
    "latin_hypercube",
    "load",
    "monte_carlo",
    "paper_pidk_study",
    "pidk_ratio_table",
    "robustness_summary",
    "sweep",
]


class _CallableModule(types.ModuleType):
    """The package module, callable as :func:`sweep` (same arguments)."""

    def __call__(
        self,
        func: Callable[..., Mapping[str, Any]],
        grid: Any,
        *,
        scheduler: Any = None,
        store: str | os.PathLike[str] | None = None,
        resume: bool = True,
        seed: int = 0,
        progress: bool = True,
    ) -> Any:
        return sweep(
            func, grid, scheduler=scheduler, store=store, resume=resume, seed=seed,
            progress=progress,
        )  # fmt: skip


sys.modules[__name__].__class__ = _CallableModule
