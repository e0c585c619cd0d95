"""Rows -> pandas DataFrame with a fixed column order."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

__all__ = ["require_pandas", "require_study_table", "rows_frame"]

_TAIL = ("seed", "wall_time", "error")


def require_pandas() -> Any:
    """Import pandas, or raise an ImportError naming the extra."""
    try:
        import pandas as pd
    except ImportError as exc:  # pragma: no cover - pandas is in the [dist] extra
        raise ImportError(
            "focontrol.sweep returns pandas DataFrames: pip install 'focontrol[dist]'"
        ) from exc
    return pd


def require_study_table(table: Any, columns: Sequence[str], study: str) -> None:
    """Check that ``table`` is a DataFrame with the given columns of ``study``.

    Raises a TypeError for anything but a pandas DataFrame and a ValueError
    naming the missing columns, so the figure and summary functions never
    fail deep inside pandas.
    """
    pd = require_pandas()
    if not isinstance(table, pd.DataFrame):
        raise TypeError(
            f"table must be the pandas DataFrame returned by {study}, got {type(table).__name__}"
        )
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise ValueError(f"table must come from {study}; it lacks {missing}")


def rows_frame(rows: Sequence[dict[str, Any]], names: Sequence[str] | None) -> Any:
    """DataFrame of rows: key, parameters, outputs (first-seen order), seed, wall_time, error.

    Every row is completed with None for the outputs it lacks (a failed
    point), so the table is the same whether its rows come fresh from the
    workers or back from the store.
    """
    pd = require_pandas()
    head = ["key", *(names or [])]
    if names is None:
        seen: dict[str, None] = {}
        for r in rows:
            seen.update(dict.fromkeys(r))
        head = ["key", *(c for c in seen if c not in ("key", *_TAIL))]
        outputs: list[str] = []
    else:
        out_seen: dict[str, None] = {}
        fixed = set(head) | set(_TAIL)
        for r in rows:
            out_seen.update(dict.fromkeys(c for c in r if c not in fixed))
        outputs = list(out_seen)
    columns = [*head, *outputs, *_TAIL]
    data = [[r.get(c) for c in columns] for r in rows]
    return pd.DataFrame(data, columns=columns)
