"""The documentation site builds with warnings as errors (light gallery run)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

pytest.importorskip("sphinx")
pytest.importorskip("sphinx_gallery")


def test_docs_build_without_warnings(tmp_path: Path) -> None:
    env = dict(os.environ, FOCONTROL_DOCS_GALLERY="light", MPLBACKEND="Agg")
    env["FOCONTROL_OUT"] = str(tmp_path / "example_out")
    out = tmp_path / "html"
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-E",
         "-d", str(tmp_path / "doctrees"), "-b", "html", str(ROOT / "docs"), str(out)],
        capture_output=True, text=True, env=env, timeout=540, check=False,
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    index = (out / "index.html").read_text(encoding="utf-8")
    assert "focontrol" in index
    # the API reference lists the public functions, generated from the docstrings
    api = (out / "api" / "generated" / "focontrol.analysis.step_response.html")
    assert api.exists()
    # the light gallery executed the tour and drew its figures
    assert list((out / "_images").glob("sphx_glr_tour_*.png"))
