"""Tests of the ``focontrol`` command (``focontrol demo``)."""

from __future__ import annotations

import pytest

from focontrol.cli.main import build_parser, main


def test_demo_help_lists_options(capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["demo", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for opt in ("--orders", "--memory", "--dt", "--damping", "--load-torque", "--out"):
        assert opt in out


def test_reduced_demo_writes_report(tmp_path, capsys) -> None:
    rc = main(
        ["demo", "--duration", "0.12", "--orders", "0.6", "--memory", "5", "20",
         "--no-sensitivity", "--out", str(tmp_path)]
    )  # fmt: skip
    assert rc == 0
    text = capsys.readouterr().out
    assert "res RMS" in text and "k=0.6, L/T=5" in text and "k=1 (backward)" in text
    report = (tmp_path / "paper_pidk_backlash.md").read_text()
    assert "## Model assumptions" in report and "## The paper's claims" in report
    assert "Continuous-time closed-loop stability" in report
    assert (tmp_path / "fig12_plant_bode.png").stat().st_size > 1000
    assert (tmp_path / "fig19_interpolation.png").exists()
    assert (tmp_path / "paper_pidk_metrics.json").exists()


@pytest.mark.parametrize(
    "bad",
    [["--orders", "1.5"], ["--orders", "0"], ["--memory", "0"], ["--dt", "0"], ["--damping", "-1"]],
)
def test_demo_rejects_bad_arguments(bad: list[str], capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["demo", *bad])
    assert exc.value.code == 2
    assert "error" in capsys.readouterr().err
