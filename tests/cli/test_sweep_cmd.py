"""``focontrol sweep STUDY``: the ready studies from the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from focontrol.cli.main import main

pytest.importorskip("pandas")


def test_sweep_paper_prints_ratio_table_and_writes_outputs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    csv = tmp_path / "p.csv"
    png = tmp_path / "heat.png"
    rc = main(["sweep", "paper", "--orders", "0.6", "--memory", "5", "20", "--duration", "0.05",
               "--store", str(tmp_path / "p.parquet"), "--csv", str(csv), "--figure", str(png),
               "--no-progress"])  # fmt: skip
    assert rc == 0
    out = capsys.readouterr().out
    assert "residual RMS of PID^k / PID (k = 1)" in out and "3 runs" in out
    assert csv.read_text().splitlines()[0].startswith("key,k,memory,damping")
    assert png.stat().st_size > 1000
    rc = main(["sweep", "paper", "--orders", "0.6", "--memory", "5", "20", "--duration", "0.05",
               "--store", str(tmp_path / "p.parquet"), "--json"])  # fmt: skip
    data = json.loads(capsys.readouterr().out)
    assert rc == 0 and data["points"] == 3 and data["column_values"] == [5.0, 20.0]


def test_sweep_fmigo_and_robustness(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["sweep", "fmigo", "--lam", "1", "--tau", "0.1", "0.3", "0.5", "0.7", "0.9",
               "--L", "1", "--json"])  # fmt: skip
    data = json.loads(capsys.readouterr().out)
    assert rc == 0 and data["n"] == 5 and data["printed"]["a"] == 0.2978
    rc = main(["sweep", "robustness", "--n", "2", "--design", "lhs", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert rc == 0 and data["points"] == 2 and data["stable_fraction"] == 1.0


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        pytest.param(["paper", "--orders", "1.5"], "k must be <= 1", id="k-range"),
        pytest.param(["paper", "--rows", "nope"], "index must be one of", id="rows"),
        pytest.param(["fmigo", "--tau", "1.2"], "tau must be < 1", id="tau"),
    ],
)
def test_sweep_rejects_bad_values(argv: list[str], match: str,
                                  capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    rc = main(["sweep", *argv, "--duration", "0.05"] if argv[0] == "paper" else ["sweep", *argv])
    assert rc == 2 and match in capsys.readouterr().err


def test_sweep_rejects_bad_range(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["sweep", "robustness", "--K", "3:2"])
    assert exc.value.code == 2 and "LOW < HIGH" in capsys.readouterr().err
