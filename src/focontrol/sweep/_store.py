"""Crash-safe Parquet store of finished sweep rows.

The store is a directory holding a Parquet dataset (``part-*.parquet``, one
file per flush; readable with ``pandas.read_parquet(path)``) and a
write-ahead journal (``_journal-*.jsonl``; names starting with ``_`` are
skipped by Parquet readers). Each finished row is appended to the journal
and flushed to the operating system at once, so killing the sweeping
process loses no finished row; every ``flush_rows`` rows (and at the end)
the journal is written out as a new part file (to a temporary name, then
renamed) and removed. A crash between the two leaves a row in both places;
:meth:`Store.load` keeps one row per key.
"""

from __future__ import annotations

import json
import math
import os
import uuid
from pathlib import Path
from typing import IO, Any

__all__ = ["Store", "load"]

_PART = "part-"
_JOURNAL = "_journal-"


def _require_pyarrow() -> Any:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as exc:  # pragma: no cover - pyarrow is in the [dist] extra
        raise ImportError("a sweep store needs pyarrow: pip install 'focontrol[dist]'") from exc
    return pa, pq


def _jsonable(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return {"__float__": repr(v)}
    return v


def _unjson(v: Any) -> Any:
    if isinstance(v, dict) and "__float__" in v:
        return float(v["__float__"])
    return v


class Store:
    """Append-only Parquet dataset of sweep rows keyed by ``row["key"]``.

    Parameters
    ----------
    path : str or os.PathLike
        Dataset directory (created if missing).
    flush_rows : int, default 500
        Journal rows per Parquet part file.
    """

    def __init__(self, path: str | os.PathLike[str], *, flush_rows: int = 500) -> None:
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise ValueError(f"store must be a directory (a Parquet dataset), got the file {path}")
        self.flush_rows = flush_rows
        self._rows: list[dict[str, Any]] = []
        self._journal: IO[str] | None = None
        self._journal_path: Path | None = None

    # ---------------------------------------------------------------- reading
    def _files(self, prefix: str, suffix: str) -> list[Path]:
        if not self.path.is_dir():
            return []
        return sorted(p for p in self.path.iterdir() if p.name.startswith(prefix)
                      and p.name.endswith(suffix))  # fmt: skip

    def load(self) -> dict[str, dict[str, Any]]:
        """Every stored row by key (parts first, then journals; one row per key)."""
        rows: dict[str, dict[str, Any]] = {}
        parts = self._files(_PART, ".parquet")
        if parts:
            _, pq = _require_pyarrow()
            for f in parts:
                for r in pq.read_table(f).to_pylist():
                    rows.setdefault(r["key"], r)
        for f in self._files(_JOURNAL, ".jsonl"):
            with f.open(encoding="utf-8") as fh:
                for line in fh:
                    try:
                        r = {k: _unjson(v) for k, v in json.loads(line).items()}
                    except ValueError:  # a line cut by a crash
                        continue
                    rows.setdefault(r["key"], r)
        return rows

    def clear(self) -> None:
        """Remove the dataset's part and journal files (and nothing else)."""
        for f in (*self._files(_PART, ".parquet"), *self._files(_JOURNAL, ".jsonl")):
            f.unlink()

    # ---------------------------------------------------------------- writing
    def open(self) -> None:
        """Create the directory and fold journals left by a crash into a part."""
        self.path.mkdir(parents=True, exist_ok=True)
        stale = self._files(_JOURNAL, ".jsonl")
        if stale:
            rows = list(self.load().values())
            parts = {r["key"] for f in self._files(_PART, ".parquet")
                     for r in _read_keys(f)}  # fmt: skip
            self._write_part([r for r in rows if r["key"] not in parts])
            for f in stale:
                f.unlink()

    def append(self, row: dict[str, Any]) -> None:
        """Journal one finished row now; write a part every ``flush_rows`` rows."""
        if self._journal is None:
            self._journal_path = self.path / f"{_JOURNAL}{uuid.uuid4().hex}.jsonl"
            self._journal = self._journal_path.open("w", encoding="utf-8")
        line = json.dumps({k: _jsonable(v) for k, v in row.items()}, allow_nan=False)
        self._journal.write(line + "\n")
        self._journal.flush()
        self._rows.append(row)
        if len(self._rows) >= self.flush_rows:
            self.flush()

    def flush(self) -> None:
        """Write the journalled rows as one Parquet part and drop the journal."""
        if self._rows:
            self._write_part(self._rows)
            self._rows = []
        if self._journal is not None:
            self._journal.close()
            self._journal = None
            if self._journal_path is not None:
                self._journal_path.unlink()
                self._journal_path = None

    def _write_part(self, rows: list[dict[str, Any]]) -> None:
        if not rows:
            return
        pa, pq = _require_pyarrow()
        table = pa.Table.from_pylist(rows)
        fields = []
        for f in table.schema:
            if pa.types.is_null(f.type):
                fields.append(pa.field(f.name, pa.string() if f.name == "error" else pa.float64()))
            else:
                fields.append(f)
        table = table.cast(pa.schema(fields))
        name = f"{_PART}{len(self._files(_PART, '.parquet')):05d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = self.path / f"_tmp-{name}"
        pq.write_table(table, tmp)
        os.replace(tmp, self.path / name)


def _read_keys(f: Path) -> list[dict[str, Any]]:
    _, pq = _require_pyarrow()
    return list(pq.read_table(f, columns=["key"]).to_pylist())


def load(store: str | os.PathLike[str]) -> Any:
    """Read a sweep store into a pandas DataFrame, one row per point.

    Parameters
    ----------
    store : str or os.PathLike
        The directory given as ``store=`` to :func:`focontrol.sweep`.

    Returns
    -------
    pandas.DataFrame
        Every finished row (also those still in the journal of a killed
        sweep), in storage order, columns as the sweep returns them.

    Raises
    ------
    ValueError
        If the path is a file or does not exist.
    ImportError
        If pandas or pyarrow (extra ``[dist]``) is missing.

    References
    ----------
    Apache Parquet format specification (parquet.apache.org).
    """
    from ._table import require_pandas, rows_frame

    require_pandas()
    if not os.path.exists(store):
        raise ValueError(f"store {os.fspath(store)!r} does not exist (no sweep has written it)")
    rows = list(Store(store).load().values())
    return rows_frame(rows, None)
