"""``focontrol --version`` and ``python -m focontrol`` (issue 10 item 17)."""

from __future__ import annotations

import subprocess
import sys
from importlib import metadata

import focontrol


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", *args], capture_output=True, text=True, timeout=120, check=False
    )


def test_version_flag_prints_installed_version() -> None:
    out = _run("focontrol", "--version")
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == f"focontrol {metadata.version('focontrol')}"
    assert metadata.version("focontrol") == focontrol.__version__


def test_python_dash_m_runs_the_command() -> None:
    out = _run("focontrol", "--help")
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("usage: focontrol")
    assert "--version" in out.stdout
    bad = _run("focontrol")  # a command is required: argparse usage error, exit 2
    assert bad.returncode == 2
    assert "COMMAND" in bad.stderr
