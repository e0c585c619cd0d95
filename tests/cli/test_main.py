"""``focontrol demo`` options (its run through the entry point: test_commands.py)."""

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


@pytest.mark.parametrize(
    "bad",
    [["--orders", "1.5"], ["--orders", "0"], ["--memory", "0"], ["--dt", "0"], ["--damping", "-1"]],
)
def test_demo_rejects_bad_arguments(bad: list[str], capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["demo", *bad])
    assert exc.value.code == 2
    assert "error" in capsys.readouterr().err
