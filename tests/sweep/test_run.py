"""focontrol.sweep: serial vs Dask, worker loss, crash and resume, failing points, bad grids."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import focontrol as foc
from focontrol.sweep._keys import point_key, point_seed

from ._funcs import Interrupt, flaky, noisy, slow

pytest.importorskip("pandas")
pytest.importorskip("pyarrow")

ROOT = Path(__file__).resolve().parents[2]
GRID = {"a": [0.5, 1.0, 1.5, 2.0], "b": [1, 2, 3]}


def _same(x: Any, y: Any) -> None:
    """Equal tables apart from the measured wall time."""
    import pandas as pd

    pd.testing.assert_frame_equal(x.drop(columns="wall_time"), y.drop(columns="wall_time"))


def test_sweep_table_layout_and_seeds() -> None:
    df = foc.sweep(noisy, GRID, progress=False, seed=7)
    assert list(df.columns) == ["key", "a", "b", "s", "noise", "big", "tag", "seed", "wall_time",
                                "error"]  # fmt: skip
    assert len(df) == 12 and df["error"].isna().all()
    # Cartesian order, last name fastest
    assert df["a"].tolist() == [0.5] * 3 + [1.0] * 3 + [1.5] * 3 + [2.0] * 3
    assert df["b"].tolist() == [1, 2, 3] * 4
    np.testing.assert_array_equal(df["s"], df["a"] * df["b"])
    # the seed is a function of (sweep seed, key) only: recomputed independently
    for _, row in df.iterrows():
        p = {"a": row["a"], "b": row["b"]}
        assert row["key"] == point_key(p)
        assert row["seed"] == point_seed(7, row["key"])
        assert row["noise"] == np.random.default_rng(row["seed"]).standard_normal()
    assert (df["wall_time"] >= 0).all()


def test_sweep_rows_do_not_depend_on_grid_order() -> None:
    pts = [{"a": a, "b": b} for a in GRID["a"] for b in GRID["b"]]
    fwd = foc.sweep(noisy, pts, progress=False)
    rev = foc.sweep(noisy, pts[::-1], progress=False)
    _same(fwd, rev.iloc[::-1].reset_index(drop=True))
    other = foc.sweep(noisy, pts, progress=False, seed=1)
    assert (other["seed"] != fwd["seed"]).all()


def test_point_key_is_stable() -> None:
    assert point_key({"a": 1, "b": 2.5}) == point_key({"b": 2.5, "a": 1.0})
    assert point_key({"a": 1}) != point_key({"a": 2})
    assert point_key({"a": "1"}) != point_key({"a": 1})
    # a fixed value: the same in every process and Python session
    assert point_key({"k": 0.6, "memory": 100}) == "af8ac7c912f2e6f9"


def test_sweep_serial_equals_local_cluster(client: Any, cluster: Any) -> None:
    serial = foc.sweep(noisy, GRID, progress=False, seed=3)
    on_client = foc.sweep(noisy, GRID, scheduler=client, progress=False, seed=3)
    _same(serial, on_client)
    by_address = foc.sweep(noisy, GRID, scheduler=cluster.scheduler_address, progress=False,
                           seed=3)  # fmt: skip
    _same(serial, by_address)


def test_sweep_survives_a_killed_worker(client: Any, tmp_path: Path) -> None:
    grid = {"a": [0.25 * i for i in range(15)], "b": [1, 2, 3, 4]}
    pids = client.run(os.getpid)
    out: dict[str, Any] = {}

    def work() -> None:
        out["df"] = foc.sweep(slow, grid, scheduler=client, progress=False,
                              store=tmp_path / "kill.parquet")  # fmt: skip

    th = threading.Thread(target=work)
    th.start()
    journal = tmp_path / "kill.parquet"
    t0 = time.monotonic()
    busy: list[str] = []
    while time.monotonic() - t0 < 60:  # some rows finished and a worker busy with more
        done = sum(len(f.read_text().splitlines()) for f in journal.glob("_journal-*"))
        busy = [w for w, keys in client.processing().items() if keys and w in pids]
        if done >= 5 and busy:
            break
        time.sleep(0.02)
    assert busy and th.is_alive(), "the sweep ended before a worker could be killed"
    victim = pids[busy[0]]
    os.kill(victim, signal.SIGKILL)
    th.join(timeout=120)
    assert not th.is_alive()
    df = out["df"]
    assert victim not in client.run(os.getpid).values()
    assert len(df) == 60 and df["key"].is_unique and df["error"].isna().all()
    _same(df, foc.sweep(noisy, grid, progress=False))
    stored = foc.sweep.load(tmp_path / "kill.parquet")
    assert len(stored) == 60 and stored["key"].is_unique


def test_sweep_records_failing_points() -> None:
    df = foc.sweep(flaky, {"x": [4.0, -1.0, 9.0, -2.0]}, progress=False)
    assert df["root"].tolist()[::2] == [2.0, 3.0]
    assert df["root"].isna().tolist() == [False, True, False, True]
    err = df["error"].tolist()
    assert err[0] is None or err[0] != err[0]  # None/NaN: no error
    assert err[1].startswith("ValueError: x must be >= 0, got -1.0 (at flaky, _funcs.py:")
    assert "got -2.0" in err[3]


def test_sweep_records_bad_outputs() -> None:
    df = foc.sweep(lambda x: [x], {"x": [1]}, progress=False)
    assert "func must return a dict of scalars, got list" in df["error"][0]
    df = foc.sweep(lambda x: {"x": 2}, {"x": [1]}, progress=False)
    assert "output 'x'" in df["error"][0]
    df = foc.sweep(lambda x: {"y": np.ones(2)}, {"x": [1]}, progress=False)
    assert "must be a scalar" in df["error"][0]


def test_sweep_interrupted_and_resumed_equals_uninterrupted(tmp_path: Path) -> None:
    store = tmp_path / "res.parquet"
    with pytest.raises(KeyboardInterrupt):
        foc.sweep(Interrupt(6), GRID, store=store, progress=False)
    assert len(foc.sweep.load(store)) == 5
    calls = Interrupt(10**9)
    resumed = foc.sweep(calls, GRID, store=store, progress=False)
    assert calls.calls == 12 - 5
    _same(resumed, foc.sweep(noisy, GRID, progress=False))
    again = foc.sweep(calls, GRID, store=store, progress=False)
    assert calls.calls == 7  # nothing recomputed
    _same(again, resumed)
    pd = pytest.importorskip("pandas")
    assert len(pd.read_parquet(store)) == 12


def test_sweep_killed_process_loses_no_finished_row(tmp_path: Path) -> None:
    store = tmp_path / "killed.parquet"
    grid = {"a": [0.1 * i for i in range(40)], "b": [1]}
    code = (
        "import sys; sys.path.insert(0, sys.argv[1]);"
        "import focontrol as foc; from tests.sweep._funcs import slow;"
        f"foc.sweep(slow, {grid!r}, store=sys.argv[2], progress=False)"
    )
    proc = subprocess.Popen([sys.executable, "-c", code, str(ROOT), str(store)])
    t0 = time.monotonic()
    lines = 0
    while time.monotonic() - t0 < 60 and lines < 6:
        lines = sum(len(f.read_text().splitlines()) for f in store.glob("_journal-*"))
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    kept = foc.sweep.load(store)
    assert lines >= 6 and len(kept) >= lines and kept["key"].is_unique
    resumed = foc.sweep(slow, grid, store=store, progress=False)
    _same(resumed, foc.sweep(noisy, grid, progress=False))
    assert not list(store.glob("_journal-*"))  # folded into parts


def test_sweep_store_of_another_seed_is_refused(tmp_path: Path) -> None:
    store = tmp_path / "s.parquet"
    foc.sweep(noisy, GRID, store=store, progress=False, seed=1)
    with pytest.raises(ValueError, match="belongs to another sweep"):
        foc.sweep(noisy, GRID, store=store, progress=False, seed=2)
    fresh = foc.sweep(noisy, GRID, store=store, progress=False, seed=2, resume=False)
    assert len(foc.sweep.load(store)) == 12
    _same(fresh, foc.sweep(noisy, GRID, progress=False, seed=2))


class _Counter:
    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, a: float = 0.0, b: float = 0.0) -> dict[str, float]:
        self.calls += 1
        return {"y": a + b}


@pytest.mark.parametrize(
    ("grid", "match"),
    [
        pytest.param({}, "empty dict", id="empty-dict"),
        pytest.param([], "empty list", id="empty-list"),
        pytest.param({"a": []}, r"grid\['a'\] is empty", id="empty-values"),
        pytest.param({"a": 1.0}, r"grid\['a'\] must be a list of values, got float", id="scalar"),
        pytest.param({"a": "123"}, r"must be a list of values, got str", id="string"),
        pytest.param({"a": np.ones((2, 2))}, "1-D list", id="2d-array"),
        pytest.param({"a": [1, [2]]}, "must be a scalar", id="nested"),
        pytest.param({"c": [1]}, r"\['c'\] are not keyword arguments of func", id="unknown-name"),
        pytest.param({"seed": [1]}, "reserved", id="reserved"),
        pytest.param([{"a": 1}, {"b": 2}], r"grid\[1\] must be a dict with the names", id="ragged"),
        pytest.param([{"a": 1}, {"a": 1.0}], "are equal", id="duplicate"),
        pytest.param([3], "non-empty dicts", id="not-dicts"),
    ],
)
def test_sweep_rejects_bad_grid_before_work(grid: Any, match: str, tmp_path: Path) -> None:
    f = _Counter()
    with pytest.raises(ValueError, match=match):
        foc.sweep(f, grid, progress=False, store=tmp_path / "never")
    assert f.calls == 0 and not (tmp_path / "never").exists()


def test_sweep_rejects_bad_arguments() -> None:
    with pytest.raises(TypeError, match="grid must be a dict of value lists"):
        foc.sweep(noisy, 3, progress=False)
    with pytest.raises(TypeError, match="func must be callable"):
        foc.sweep(3, GRID, progress=False)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="seed must be >= 0"):
        foc.sweep(noisy, GRID, seed=-1, progress=False)
    with pytest.raises(ValueError, match="must be a directory"):
        foc.sweep(noisy, GRID, store=__file__, progress=False)
    with pytest.raises(ValueError, match="scheduler must be None, 'local' or a cluster address"):
        foc.sweep(noisy, GRID, scheduler="locall", progress=False)
    with pytest.raises(TypeError, match="scheduler must be None"):
        foc.sweep(noisy, GRID, scheduler=2, progress=False)


def test_sweep_progress_bar_runs(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("tqdm")
    df = foc.sweep(noisy, GRID, progress=True)
    assert len(df) == 12


def test_import_is_lazy_and_package_is_callable() -> None:
    # a fresh interpreter: attribute access first, then the import statement
    code = (
        "import sys, focontrol as foc;"
        "heavy = {'dask', 'distributed', 'pandas', 'pyarrow'};"
        "assert not heavy & set(sys.modules), 'import focontrol';"
        "s = foc.sweep;"
        "assert not {'dask', 'distributed', 'pandas'} & set(sys.modules), 'foc.sweep';"
        "import focontrol.sweep as fs;"
        "assert foc.sweep is s is fs and callable(s) and s.sweep is fs.sweep;"
        "assert s.latin_hypercube is fs.latin_hypercube and 'sweep' in dir(foc);"
        "df = foc.sweep(lambda a: {'y': 2 * a}, {'a': [1, 2]}, progress=False);"
        "assert df['y'].tolist() == [2, 4];"
        "assert not {'dask', 'distributed'} & set(sys.modules), 'serial run';"
        "print('ok')"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "ok"
    # here the import statement ran first (module-level import above): the same object
    import focontrol.sweep as fs

    assert foc.sweep is fs and foc.sweep.monte_carlo is fs.monte_carlo
    assert foc.sweep(noisy, {"a": [1.0], "b": [2]}, progress=False)["s"].tolist() == [2.0]


def _kw(**params: Any) -> dict[str, Any]:
    return {"n": len(params)}


def _kw_seed(seed: int, **params: Any) -> dict[str, Any]:
    return {"n": len(params), "s": seed}


def test_sweep_passes_the_seed_only_to_a_seed_parameter() -> None:
    df = foc.sweep(_kw, {"a": [1], "b": [2]}, progress=False)
    assert df["n"].tolist() == [2] and df["error"].isna().all()
    df = foc.sweep(_kw_seed, {"a": [1], "b": [2]}, progress=False, seed=4)
    assert df["n"].tolist() == [2] and df["s"].tolist() == df["seed"].tolist()
