"""The sweep driver: one function over many points, serially or on Dask.

Points run in-process (``scheduler=None``; neither dask nor distributed is
imported) or as Dask futures (``client.submit`` and
``distributed.as_completed``) on a ``LocalCluster`` or an existing cluster.
Dask does the scheduling, the load balancing and the recovery from lost
workers; this module only decides which points are still to be computed,
keeps a bounded number of futures in flight and records each finished row.
"""

from __future__ import annotations

import importlib
import inspect
import math
import os
import time
import traceback
import uuid
from collections.abc import Callable, Iterator, Mapping
from functools import partial
from typing import Any

from ._grid import RESERVED_COLUMNS, Point, expand, scalar
from ._keys import point_key, point_seed
from ._store import Store
from ._table import require_pandas, rows_frame

__all__ = ["sweep"]

#: futures in flight per worker thread (enough to hide the round trip)
_IN_FLIGHT_PER_THREAD = 8
#: target duration of one Dask task: faster points are grouped into chunks
_TASK_SECONDS = 0.5
#: most points per task
_MAX_CHUNK = 256


def _accepts(func: Callable[..., Any]) -> tuple[set[str] | None, bool]:
    """(keyword parameters, or None if any are accepted; has a parameter named ``seed``)."""
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):
        return None, False
    params = sig.parameters.values()
    named = {
        p.name
        for p in params
        if p.kind in (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    }
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
        return None, "seed" in named
    return named, "seed" in named


def run_point(
    func: Callable[..., Any], params: Point, seed: int | None
) -> tuple[dict[str, Any] | None, float, str | None]:
    """Call ``func(**params[, seed=seed])``: (outputs, wall time in s, error text)."""
    t0 = time.perf_counter()
    try:
        out = func(**params) if seed is None else func(**params, seed=seed)
        wall = time.perf_counter() - t0
        return _outputs(out, params), wall, None
    except Exception as exc:  # a failing point is recorded, not raised
        wall = time.perf_counter() - t0
        return None, wall, _error_text(exc)


def _error_text(exc: BaseException) -> str:
    where = traceback.extract_tb(exc.__traceback__)
    loc = f" (at {where[-1].name}, {os.path.basename(where[-1].filename)}:{where[-1].lineno})"
    return f"{type(exc).__name__}: {exc}" + (loc if where else "")


def _outputs(out: Any, params: Point) -> dict[str, Any]:
    if not isinstance(out, Mapping):
        raise TypeError(f"func must return a dict of scalars, got {type(out).__name__}")
    res = {}
    for k, v in out.items():
        if not isinstance(k, str):
            raise TypeError(f"func returned a non-string output name {k!r}")
        if k in params or k in RESERVED_COLUMNS:
            raise ValueError(
                f"func returned the output {k!r}, which is a parameter or a reserved column "
                f"({', '.join(RESERVED_COLUMNS)})"
            )
        res[k] = None if v is None else scalar(f"output {k!r}", v)
    return res


def _row(key: str, params: Point, seed: int, result: tuple[Any, float, str | None]) -> Point:
    outputs, wall, error = result
    return {"key": key, **params, **(outputs or {}), "seed": seed, "wall_time": wall,
            "error": error}  # fmt: skip


def _progress(enabled: bool, total: int, initial: int) -> Any:
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:  # the bar is optional (extra [progress])
        return None
    return tqdm(total=total, initial=initial, unit="pt", desc="sweep", leave=False)


# --------------------------------------------------------------------- executors
def _serial(
    func: Callable[..., Any], todo: list[tuple[str, Point, int]], pass_seed: bool
) -> Iterator[Point]:
    for key, params, seed in todo:
        yield _row(key, params, seed, run_point(func, params, seed if pass_seed else None))


def _distributed() -> Any:
    try:
        return importlib.import_module("distributed")
    except ImportError as exc:  # pragma: no cover - distributed is in the [dist] extra
        raise ImportError(
            "scheduler='local' or a cluster address needs dask.distributed: "
            "pip install 'focontrol[dist]'"
        ) from exc


def _cpus() -> int:
    """CPUs this process may use (the affinity mask where the OS has one)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - macOS, Windows
        return os.cpu_count() or 1


def _client(scheduler: Any) -> tuple[Any, list[Any]]:
    """(client, objects to close afterwards) for "local", an address or a Client."""
    distributed = _distributed()
    if isinstance(scheduler, distributed.Client):
        return scheduler, []
    if scheduler == "local":
        cluster = distributed.LocalCluster(
            n_workers=_cpus(),
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
        )
        client = distributed.Client(cluster)
        return client, [client, cluster]
    client = distributed.Client(scheduler)
    return client, [client]


def run_chunk(
    func: Callable[..., Any], items: list[tuple[Point, int | None]]
) -> list[tuple[dict[str, Any] | None, float, str | None]]:
    """:func:`run_point` over a chunk of points (one Dask task)."""
    return [run_point(func, params, seed) for params, seed in items]


def _chunk_size(results: list[tuple[Any, float, Any]]) -> int:
    """Points per task so that a task lasts about _TASK_SECONDS (1 for slow points)."""
    walls = [w for _, w, _ in results if math.isfinite(w)]
    if not walls:
        return 1
    mean = max(sum(walls) / len(walls), 1e-7)
    return max(1, min(_MAX_CHUNK, int(_TASK_SECONDS / mean)))


def _dask(
    func: Callable[..., Any],
    todo: list[tuple[str, Point, int]],
    pass_seed: bool,
    client: Any,
) -> Iterator[Point]:
    distributed = _distributed()
    threads = max(1, sum(client.nthreads().values()))
    window = max(16, _IN_FLIGHT_PER_THREAD * threads)
    run = uuid.uuid4().hex[:8]
    pos = 0
    chunk = 1
    meta: dict[str, list[tuple[str, Point, int]]] = {}

    def submit(n_tasks: int) -> list[Any]:
        nonlocal pos
        groups: list[list[tuple[str, Point, int]]] = []
        while len(groups) < n_tasks and pos < len(todo):
            groups.append(todo[pos : pos + chunk])
            pos += chunk
        if not groups:
            return []
        keys = [f"focontrol-sweep-{g[0][0]}-{len(g)}-{run}" for g in groups]
        args = [[(p, s if pass_seed else None) for _, p, s in g] for g in groups]
        futs: list[Any] = client.map(partial(run_chunk, func), args, key=keys, pure=False)
        for f, g in zip(futs, groups, strict=True):
            meta[f.key] = g
        return futs

    ac = distributed.as_completed(submit(window), with_results=True, raise_errors=False)
    try:
        for batch in ac.batches():
            for fut, out in batch:
                group = meta.pop(fut.key)
                if isinstance(out, BaseException):  # e.g. KilledWorker: the points failed
                    out = [(None, math.nan, _error_text(out))] * len(group)
                fut.release()
                if chunk == 1:
                    chunk = _chunk_size(out)
                for (key, params, seed), result in zip(group, out, strict=True):
                    yield _row(key, params, seed, result)
            ac.update(submit(len(batch)))
    finally:
        for fut in ac.futures:
            fut.cancel()


# --------------------------------------------------------------------- the public function
def _check_scheduler(scheduler: Any) -> None:
    """None, "local", an address with a port, or a Client (not imported for the check)."""
    if scheduler is None or scheduler == "local":
        return
    if isinstance(scheduler, str):
        if ":" not in scheduler.rsplit("/", 1)[-1] and "://" not in scheduler:
            raise ValueError(
                "scheduler must be None, 'local' or a cluster address such as "
                f"'tcp://host:8786'; got {scheduler!r}"
            )
        return
    if type(scheduler).__name__ != "Client":
        raise TypeError(
            "scheduler must be None, 'local', an address string or a distributed.Client; "
            f"got {type(scheduler).__name__}"
        )


def _plan(
    func: Any, grid: Any, seed: Any
) -> tuple[tuple[str, ...], list[tuple[str, Point, int]], bool]:
    from .._validation import check_int

    if not callable(func):
        raise TypeError(f"func must be callable, got {type(func).__name__}")
    s = check_int("seed", seed, ge=0)
    names, points = expand(grid)
    named, pass_seed = _accepts(func)
    if named is not None:
        unknown = [n for n in names if n not in named]
        if unknown:
            raise ValueError(
                f"grid parameters {unknown} are not keyword arguments of func "
                f"(it takes {sorted(named)})"
            )
    plan = []
    seen: dict[str, int] = {}
    for i, p in enumerate(points):
        key = point_key(p)
        if key in seen:
            raise ValueError(f"grid points {seen[key]} and {i} are equal ({p}); each point once")
        seen[key] = i
        plan.append((key, p, point_seed(s, key)))
    return names, plan, pass_seed


def sweep(
    func: Callable[..., Mapping[str, Any]],
    grid: Any,
    *,
    scheduler: Any = None,
    store: str | os.PathLike[str] | None = None,
    resume: bool = True,
    seed: int = 0,
    progress: bool = True,
) -> Any:
    """Run func at every point of a grid, serially or on Dask.

    Parameters
    ----------
    func : callable
        Picklable function of keyword arguments (the grid's parameter
        names) returning a dict of scalars (bool, int, float, str or
        None). If it has a parameter named ``seed`` it receives the
        point's seed (see Notes); ``**kwargs`` alone does not.
    grid : dict, list of dict or Design
        A dict of value lists (the Cartesian product, last name varying
        fastest), a list of point dicts with the same names, or a seeded
        design from :func:`latin_hypercube` or :func:`monte_carlo`.
    scheduler : None, "local", str or distributed.Client, default None
        None: in this process, one point after the other (dask is not
        imported). "local": a ``distributed.LocalCluster`` with one
        single-threaded worker process per CPU, closed at the end. An
        address such as ``"tcp://host:8786"``: that cluster. A
        ``distributed.Client``: its cluster (the client is left open).
    store : str or os.PathLike, optional
        Directory of a Parquet dataset receiving the finished rows as they
        come (see :func:`load`); None keeps them in memory only.
    resume : bool, default True
        With a store: skip the points it already holds (matched by key)
        and return them with the new ones. False: empty the store first.
    seed : int, default 0
        Sweep seed, >= 0; each point's seed is derived from it and the
        point's key.
    progress : bool, default True
        Show a tqdm progress bar (extra ``[progress]``; none if tqdm is not
        installed).

    Returns
    -------
    pandas.DataFrame
        One row per grid point, in grid order: ``key`` (16 hex digits),
        the parameters, the outputs, ``seed``, ``wall_time`` (s, inside
        the worker) and ``error`` (None, or the exception text of a point
        that raised; its outputs are then missing/NaN).

    Raises
    ------
    ValueError
        Before any work: an empty grid, a value list that is not a list or
        is empty, a reserved or non-identifier name, equal points, a grid
        name that func does not take, a negative seed, a scheduler string
        that is neither "local" nor an address, or a store written with
        another sweep seed.
    TypeError
        If func is not callable, grid is of no accepted kind or scheduler
        of no accepted type.
    ImportError
        If pandas/pyarrow (or distributed for a cluster) are missing:
        extra ``[dist]``.

    Notes
    -----
    Determinism: the key is a SHA-256 hash of the point's parameters and
    the point's seed comes from ``numpy.random.SeedSequence(seed,
    spawn_key=(key,))``, so a point gives the same row serially, on a
    local cluster or on any cluster, and in any order. Failures: an
    exception inside func is caught in the worker and recorded in
    ``error`` (type, message and the line that raised); the other points
    go on. A worker process that dies is replaced by Dask and its tasks
    run again elsewhere (a point that kills several workers ends as a
    ``KilledWorker`` error). Crash safety: with a store each finished row
    is journalled at once, so a killed sweep resumes with every finished
    point. Cost: one Dask task costs about 1 ms of CPU on an idle
    machine (6 ms measured on the loaded 2-core test machine, see
    BENCHMARKS.md), so points faster than 0.5 s are grouped into tasks of
    about 0.5 s (their rows arrive together); the driver keeps 8 tasks
    per worker thread in flight, so memory does not grow with the grid. Scripts that start a
    local cluster must guard their entry point with
    ``if __name__ == "__main__":`` (worker processes are spawned).

    References
    ----------
    Dask.distributed futures API (client.submit, as_completed),
    distributed.dask.org; the Apache Parquet format.

    Examples
    --------
    >>> import focontrol as foc
    >>> def f(a, b):
    ...     return {"s": a + b}
    >>> df = foc.sweep(f, {"a": [1, 2], "b": [10, 20]}, progress=False)
    >>> df["s"].tolist()
    [11, 21, 12, 22]
    """
    names, plan, pass_seed = _plan(func, grid, seed)
    _check_scheduler(scheduler)
    require_pandas()
    st = Store(store) if store is not None else None
    done: dict[str, Point] = {}
    if st is not None:
        if not resume:
            st.clear()
        done = st.load()
        wanted = {key: s for key, _, s in plan}
        for key, row in done.items():
            if key in wanted and row.get("seed") != wanted[key]:
                raise ValueError(
                    f"store {os.fspath(st.path)!r} holds point {key} with seed {row.get('seed')}, "
                    f"not the seed {wanted[key]} of this sweep (seed={seed}): it belongs to "
                    "another sweep; use another store or resume=False"
                )
        st.open()
    todo = [item for item in plan if item[0] not in done]
    rows: dict[str, Point] = {key: done[key] for key, _, _ in plan if key in done}
    bar = _progress(progress, len(plan), len(rows))
    closers: list[Any] = []
    try:
        if scheduler is None:
            stream = _serial(func, todo, pass_seed)
        else:
            client, closers = _client(scheduler)
            stream = _dask(func, todo, pass_seed, client)
        for row in stream:
            rows[row["key"]] = row
            if st is not None:
                st.append(row)
            if bar is not None:
                bar.update(1)
    finally:
        if st is not None:
            st.flush()
        if bar is not None:
            bar.close()
        for obj in closers:
            obj.close()
    return rows_frame([rows[key] for key, _, _ in plan], names)
