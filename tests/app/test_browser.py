"""The designer in a real headless Chromium (Debian's package, never a download).

Skipped with the reason when Chromium or Playwright is missing; CI installs
Chromium (``.ci/run``), so there they run.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

import focontrol as foc

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
pytestmark = [
    pytest.mark.skipif(not os.path.exists(CHROMIUM), reason="Debian's chromium is not installed"),
]
sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")
expect = sync_api.expect
pytest.importorskip("panel", reason="the [app] extra (panel) is not installed")

BOOK = "1/(0.8s^2.2+0.5s^0.9+1)"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def server() -> Iterator[str]:
    port = _free_port()
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.Popen(
        [sys.executable, "-m", "focontrol.app", "--port", str(port), "--no-browser",
         "--address", "localhost"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
    )
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            out = proc.stdout.read().decode() if proc.stdout else ""
            raise RuntimeError(f"designer exited: {out}")
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
        time.sleep(0.3)
    else:
        proc.kill()
        raise RuntimeError("designer did not start in 90 s")
    yield f"http://localhost:{port}/"
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        yield b
        b.close()


@pytest.fixture()
def page(server: str, browser: Any, tmp_path: Path) -> Iterator[Any]:
    ctx = browser.new_context(accept_downloads=True, viewport={"width": 1500, "height": 1100})
    pg = ctx.new_page()
    pg.set_default_timeout(60_000)
    pg.goto(server)
    pg.wait_for_selector("td[data-metric='pm']")
    yield pg
    ctx.close()


def _cell(pg: Any, name: str, row: int = 0) -> Any:
    return pg.locator(f"tr[data-row='{row}'] td[data-metric='{name}']")


def _metric(pg: Any, name: str, row: int = 0) -> str:
    return str(_cell(pg, name, row).inner_text())


def _set_plant(pg: Any, text: str) -> None:
    box = pg.locator(".fc-plant input")
    box.fill(text)
    box.press("Enter")


def test_page_loads_with_the_library_margins(page: Any) -> None:
    L = foc.fopid(1.2, 1.0, 1.0, 0.9, 1.0) * foc.fotf(BOOK)
    _, pm, _, _ = foc.margin(L)
    assert _metric(page, "pm") == f"{pm:.4g} deg"
    assert _metric(page, "stable") == "yes"
    assert page.locator(".bk-Canvas, canvas").count() > 0


def test_tuning_run_shows_library_margins(page: Any) -> None:
    plant = "exp(-0.5s)/(2s+1)"
    _set_plant(page, plant)
    L0 = foc.fopid(1.2, 1.0, 1.0, 0.9, 1.0) * foc.fotf(plant)
    expect(_cell(page, "pm")).to_have_text(f"{foc.margin(L0)[1]:.4g} deg")
    page.locator(".fc-tune button").click()
    ref = foc.tune_fmigo(foc.fotf(plant), 1.4)
    _, pm, _, _ = foc.margin(ref.controller * foc.fotf(plant))
    expect(_cell(page, "pm")).to_have_text(f"{pm:.4g} deg", timeout=120_000)
    ms = foc.hinfnorm(foc.feedback(1.0, ref.controller * foc.fotf(plant)))[0]
    expect(_cell(page, "ms")).to_have_text(f"{ms:.4g}")
    assert "PI^lam" in page.locator("tr[data-row='0']").inner_text()


def test_slider_change_updates_plot_and_metrics(page: Any) -> None:
    before = _metric(page, "pm")
    box = page.locator(".fc-param-Kp input").first
    box.fill("2.5")
    box.press("Enter")
    L = foc.fopid(2.5, 1.0, 1.0, 0.9, 1.0) * foc.fotf(BOOK)
    _, pm, _, _ = foc.margin(L)
    expect(_cell(page, "pm")).to_have_text(f"{pm:.4g} deg")
    assert _metric(page, "pm") != before


def test_bad_model_string_shows_error_and_keeps_design(page: Any) -> None:
    before = _metric(page, "pm")
    _set_plant(page, "1/(s^0.5+")
    expect(page.locator(".fc-error")).to_contain_text("not a model")
    assert _metric(page, "pm") == before


def test_json_export_downloads_a_file_that_parses_back(page: Any, tmp_path: Path) -> None:
    from focontrol.app._designs import design_from_json

    with page.expect_download() as info:
        page.locator(".fc-export-json button, .fc-export-json a").first.click()
    path = tmp_path / "design.json"
    info.value.save_as(path)
    text = path.read_text()
    d = design_from_json(text)
    assert d.plant == BOOK and d.params["Kp"] == 1.2
    assert json.loads(text)["metrics"]["stable"] is True
