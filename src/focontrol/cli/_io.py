"""Model input and result output of the ``focontrol`` command.

A MODEL argument is either a model string (``"1/(0.8s^2.2+0.5s^0.9+1)"``,
parsed by :func:`focontrol.fotf`), the path of a JSON file written from
``FOTF.to_dict()`` / ``FOSS.to_dict()``, or ``-`` for such JSON on stdin.
Results go to stdout as text or, with ``--json``, as one JSON document in
which complex numbers are ``{"re": x, "im": y}`` and non-finite floats are
the strings ``"inf"``, ``"-inf"`` and ``"nan"`` (strict JSON has no
infinities; ``float("inf")`` reads them back).
"""

from __future__ import annotations

import csv
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "CLIError",
    "emit",
    "format_mapping",
    "jsonable",
    "load_model",
    "model_json",
    "model_text",
    "write_csv",
]


class CLIError(ValueError):
    """Bad command-line input: reported as one line on stderr, exit status 2."""


def _read_json(source: str) -> Any:
    try:
        text = sys.stdin.read() if source == "-" else Path(source).read_text(encoding="utf-8")
    except OSError as exc:
        raise CLIError(f"cannot read model file {source!r}: {exc.strerror or exc}") from exc
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        where = "stdin" if source == "-" else repr(source)
        raise CLIError(f"model file {where} is not valid JSON: {exc}") from exc


def load_model(text: str, name: str = "MODEL") -> Any:
    """The FOTF or FOSS named by a MODEL argument.

    Parameters
    ----------
    text : str
        Model string, path of a ``to_dict`` JSON file, or ``-`` (stdin).
    name : str
        Argument name used in error messages.

    Returns
    -------
    FOTF or FOSS
        The model.

    Raises
    ------
    CLIError
        If the file cannot be read or the string or data are not a model.
    """
    from ..lti import FOSS, FOTF, fotf

    looks_like_file = text == "-" or text.endswith(".json") or Path(text).is_file()
    if not looks_like_file:
        try:
            return fotf(text)
        except (ValueError, TypeError) as exc:
            raise CLIError(f"{name}: {exc}") from exc
    data = _read_json(text)
    kind = data.get("type") if isinstance(data, dict) else None
    readers = {"FOTF": FOTF.from_dict, "FOSS": FOSS.from_dict}
    if kind not in readers:
        raise CLIError(
            f"{name}: {text!r} is not a stored model (expected a JSON object with "
            f'"type": "FOTF" or "FOSS", from to_dict()), got type {kind!r}'
        )
    try:
        return readers[kind](data)
    except (ValueError, TypeError) as exc:
        raise CLIError(f"{name}: {text!r}: {exc}") from exc


def model_text(model: Any) -> str:
    """One-line text of a model (``repr`` of an FOTF, a summary for a FOSS)."""
    from ..lti import FOTF

    if isinstance(model, FOTF):
        return repr(model)
    return " ".join(repr(model).split())


def model_json(model: Any) -> dict[str, Any]:
    """``to_dict()`` of the model plus its one-line text under ``"text"``.

    A model without ``to_dict`` (an identified implicit transfer function)
    gives its text only.
    """
    if not hasattr(model, "to_dict"):
        return {"text": model_text(model)}
    return {"text": model_text(model), **model.to_dict()}


def jsonable(x: Any) -> Any:
    """Convert numbers, arrays, dataclasses and models to strict-JSON values.

    Parameters
    ----------
    x : object
        A nested structure of dicts, lists, tuples, numpy arrays and scalars,
        complex numbers, FOTF/FOSS models (their ``to_dict()``) and objects
        with ``to_dict()``.

    Returns
    -------
    object
        The same structure made of dict, list, str, int, float, bool, None.
    """
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        v = float(x)
        if math.isfinite(v):
            return v
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(x, (complex, np.complexfloating)):
        return {"re": jsonable(x.real), "im": jsonable(x.imag)}
    if isinstance(x, np.ndarray):
        return [jsonable(v) for v in x.tolist()]
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if x is None or isinstance(x, str):
        return x
    if hasattr(x, "to_dict"):
        return jsonable(model_json(x))
    raise TypeError(f"cannot convert {type(x).__name__} to JSON")


def format_mapping(d: dict[str, Any]) -> str:
    """``k=v, ...`` with floats to 6 significant digits (for text output)."""

    def fmt(v: Any) -> str:
        if isinstance(v, bool):
            return str(v)
        if isinstance(v, (float, np.floating)):
            return f"{float(v):.6g}"
        return str(v)

    return ", ".join(f"{k}={fmt(v)}" for k, v in d.items())


def emit(data: dict[str, Any]) -> None:
    """Print ``data`` as one strict-JSON document on stdout."""
    json.dump(jsonable(data), sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def write_csv(target: str, header: Sequence[str], columns: Sequence[Any]) -> None:
    """Write equal-length columns as CSV to a file, or stdout for ``-``.

    Values are written with ``repr`` precision (17 significant digits), so
    the file reads back to the same doubles.
    """
    cols = [np.asarray(c).ravel() for c in columns]
    rows = zip(*(c.tolist() for c in cols), strict=True)
    if target == "-":
        w = csv.writer(sys.stdout, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
        return
    try:
        with open(target, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(header)
            w.writerows(rows)
    except OSError as exc:
        raise CLIError(f"cannot write {target!r}: {exc.strerror or exc}") from exc
