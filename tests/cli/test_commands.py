"""Every ``focontrol`` sub-command through the installed entry point.

All command lines run once, concurrently, in a module fixture; the tests
compare their JSON and CSV against the library's values computed here, and
check the exit status and the one-line message of bad input and the
progress bar (on a pseudo-terminal only, or when asked).
"""

from __future__ import annotations

import csv
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

import focontrol as foc
import focontrol.design
import focontrol.ident
from focontrol.cli.tune_cmd import METHODS

from ._cli import Done, Job, run_batch

G = "1/(0.8s^2.2+0.5s^0.9+1)"
G_ID = "1.5*exp(-0.5s)/(2s^0.8+1)"  # step data for identify (FO-FOPDT)
OPT = ("tune", "optimal", "1/(s+1)^3", "--structure", "pi", "--maxfev", "8")
DEMO = ("--duration", "0.05", "--orders", "0.6", "--memory", "5", "20", "--no-sensitivity")
HAS_IDENT = any(hasattr(focontrol.ident, f) for f in ("fit_fotf_time", "fit_fotf_frequency"))
HAS_APP = importlib.util.find_spec("focontrol.app") is not None
HAS_SWEEP = importlib.util.find_spec("focontrol.cli.sweep_cmd") is not None


def _argv(*parts: str) -> tuple[str, ...]:
    """Command line from words and space-separated option strings (no quoting needed)."""
    return tuple(w for part in parts for w in part.split())


def _jobs(model_json: str) -> dict[str, Job]:
    jobs = {
        "analyze": Job(_argv("analyze", G, "--json --plot figs")),
        "bode": Job(_argv("bode", G, "--omega-num 50 --margins --json --out bode.png")),
        "nyquist": Job(
            _argv("nyquist", G, "--omega-limits 0.1 10 --omega-num 20 --csv nyq.csv --out nyq.pdf")
        ),
        "nichols": Job(_argv("nichols", G, "--omega-num 20 --json")),
        "step": Job(_argv("step", G, "--tfinal 5 --dt 0.05 --json --out step.png")),
        "impulse": Job(_argv("impulse", G, "--tfinal 5 --dt 0.05 --method gl")),
        "approx": Job(
            _argv("approx - --method oustaloup-refined --band 0.01 100 --order 3 --json"),
            stdin=model_json,
        ),
        "discretize": Job(
            _argv("discretize model.json --dt 0.01 --method tustin-cfe --n 4 --json")
        ),
        "codegen": Job(
            _argv("codegen s^0.5 --dt 0.01 --method sts --n 8 --name half --out c --json")
        ),
        "tune_amigo": Job(_argv("tune amigo 1 0.5 2 --structure pid --json --save c.json")),
        "tune_optimal_tty": Job((*OPT, "--json"), tty=True),
        "identify": Job(("identify", "data.csv", "--json", "--save", "fit.json")),
        "demo": Job(("demo", *DEMO, "--json", "--out", "demo")),
        "bad_model": Job(("analyze", "1/(s+")),
    }
    # a port out of range is refused before any server starts (with or without the app)
    jobs["app"] = Job(("app", "--no-browser", "--port", "70000"))
    if HAS_SWEEP:
        jobs["sweep_help"] = Job(("sweep", "--help"))
    return jobs


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, Done], Path]:
    d = tmp_path_factory.mktemp("cli")
    text = json.dumps(foc.fotf(G).to_dict())
    (d / "model.json").write_text(text)
    t = 0.05 * np.arange(201)
    y = foc.step_response(foc.fotf(G_ID), t).outputs
    rows = "\n".join(f"{a!r},1.0,{b!r}" for a, b in zip(t.tolist(), y.tolist(), strict=True))
    (d / "data.csv").write_text("t,u,y\n" + rows + "\n")
    return run_batch(_jobs(text), d), d


def _ok(runs: tuple[dict[str, Done], Path], key: str) -> Done:
    r = runs[0][key]
    assert r.returncode == 0, r.stderr
    return r


def _close(a: object, b: object) -> None:
    np.testing.assert_allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=1e-12)


def _num(v: object) -> float:
    return float(v)  # type: ignore[arg-type]  # "inf"/"nan" strings read back


def test_analyze_json_equals_library(runs) -> None:
    out = json.loads(_ok(runs, "analyze").stdout)
    g = foc.fotf(G)
    rep = foc.stability(g)
    assert out["stability"]["stable"] is True and out["stability"]["method"] == rep.method
    assert out["stability"]["q"] == pytest.approx(rep.q)
    poles = np.array([complex(p["re"], p["im"]) for p in out["poles"]])
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(rep.poles), rtol=1e-12)
    gm, pm, sm, wpc, wgc, wms = foc.stability_margins(g)
    m = out["margins"]
    _close([m["gm"], m["pm"], m["sm"], m["wcg"], m["wcp"], m["wms"]], [gm, pm, sm, wpc, wgc, wms])
    hinf, wpk = foc.hinfnorm(g)
    _close([out["norms"]["hinf"], out["norms"]["hinf_omega"]], [hinf, wpk])
    _close(out["norms"]["h2"], foc.h2norm(g))
    _close(out["dcgain"], g.dcgain())
    assert foc.FOTF.from_dict({k: v for k, v in out["model"].items() if k != "text"}) == g
    d = runs[1]
    for name in ("bode", "nyquist", "nichols", "step"):
        assert (d / "figs" / f"{name}.png").read_bytes()[:4] == b"\x89PNG"


def test_frequency_commands_equal_library(runs) -> None:
    g = foc.fotf(G)
    out = json.loads(_ok(runs, "bode").stdout)
    frd = foc.frequency_response(g, omega_num=50)
    _close(out["omega"], frd.omega)
    H = np.asarray(frd.complex).ravel()
    _close(out["re"], H.real)
    _close(out["mag_db"], 20 * np.log10(np.abs(H)))
    # the exact anchored phase; for this G (starting at 0 deg) also the unwrapped angle
    np.testing.assert_allclose(out["phase_deg"], np.degrees(np.unwrap(np.angle(H))), atol=1e-9)
    nic = json.loads(_ok(runs, "nichols").stdout)
    _close(nic["im"], np.asarray(foc.frequency_response(g, omega_num=20).complex).imag.ravel())
    _ok(runs, "nyquist")
    d = runs[1]
    rows = list(csv.DictReader((d / "nyq.csv").open()))
    w = np.array([float(r["omega"]) for r in rows])
    frd = foc.frequency_response(g, omega_limits=(0.1, 10), omega_num=20)
    _close(w, frd.omega)
    _close([float(r["im"]) for r in rows], np.asarray(frd.complex).imag.ravel())
    assert (d / "bode.png").read_bytes()[:4] == b"\x89PNG"
    assert (d / "nyq.pdf").read_bytes()[:4] == b"%PDF"


def test_time_commands_equal_library(runs) -> None:
    g = foc.fotf(G)
    t = 0.05 * np.arange(101)
    out = json.loads(_ok(runs, "step").stdout)
    ref = foc.step_response(g, t)
    assert out["method"] == ref.method
    _close(out["t"], ref.time)
    _close(out["y"], ref.outputs)
    r = _ok(runs, "impulse")
    rows = list(csv.reader(r.stdout.splitlines()))
    assert rows[0] == ["t", "y"]
    ref = foc.impulse_response(g, t, method="gl", order=1)
    _close([float(row[1]) for row in rows[1:]], ref.outputs)
    assert (runs[1] / "step.png").read_bytes()[:4] == b"\x89PNG"


def test_approx_discretize_codegen_equal_library(runs) -> None:
    g = foc.fotf(G)
    out = json.loads(_ok(runs, "approx").stdout)  # model from JSON on stdin
    tf = foc.approximate(g, "oustaloup-refined", 0.01, 100, 3)
    _close(out["num"], tf.num[0][0])
    _close(out["den"], tf.den[0][0])
    out = json.loads(_ok(runs, "discretize").stdout)  # model from a to_dict file
    f = foc.discretize(g, 0.01, method="tustin-cfe", N=4)
    _close(out["b"], f.b)
    _close(out["a"], f.a)
    assert out["stable"] == f.is_stable() and out["dt"] == 0.01
    assert out["accurate_band"] == pytest.approx(list(f.accurate_band(0.1)), rel=1e-12)
    out = json.loads(_ok(runs, "codegen").stdout)
    code = foc.to_c(foc.discretize(foc.fotf("s^0.5"), 0.01, method="sts", N=8), "half")
    d = runs[1]
    assert (d / out["header"]).read_text() == code.header
    assert (d / out["source"]).read_text() == code.source


def test_tune_equals_library_and_saves_controller(runs) -> None:
    out = json.loads(_ok(runs, "tune_amigo").stdout)
    res = foc.amigo(1.0, 0.5, 2.0, structure="pid")
    assert out["params"] == pytest.approx(res.params, rel=1e-12)
    assert out["success"] == res.success and out["message"] == res.message
    saved = json.loads((runs[1] / "c.json").read_text())
    assert foc.FOTF.from_dict(saved) == res.controller
    out = json.loads(_ok(runs, "tune_optimal_tty").stdout)  # stdout a pipe, stderr a TTY
    res = foc.tune_optimal("1/(s+1)^3", "pi", maxfev=8)
    assert out["params"] == pytest.approx(res.params, rel=1e-10)
    assert _num(out["achieved"]["itae"]) == pytest.approx(res.achieved["itae"], rel=1e-10)


def test_progress_bar_on_a_terminal(runs) -> None:
    # off a terminal there is no bar unless asked: test_cli_inprocess.py (stderr captured)
    tty = _ok(runs, "tune_optimal_tty")
    assert "tune optimal:" in tty.stderr and "/8 [" in tty.stderr and "eval" in tty.stderr
    assert "tune optimal" not in tty.stdout  # the result itself is not on the terminal
    for key in ("step", "tune_amigo", "codegen"):  # short work, stderr a pipe: nothing
        assert runs[0][key].stderr == "", key


def test_demo_writes_report_and_json(runs) -> None:
    r = _ok(runs, "demo")
    out = json.loads(r.stdout)  # with --json the table goes to stderr
    assert out["command"] == "demo" and {"k=0.6, L/T=5", "k=0.6, L/T=20"} <= set(out["metrics"])
    assert "res RMS" in r.stderr and "k=1 (backward)" in r.stderr
    d = runs[1] / "demo"
    assert json.loads((d / "paper_pidk_metrics.json").read_text()) == out["metrics"]
    report = (d / "paper_pidk_backlash.md").read_text()
    assert "## Model assumptions" in report and "## The paper's claims" in report
    assert "Continuous-time closed-loop stability" in report
    assert (d / "fig12_plant_bode.png").stat().st_size > 1000
    assert (d / "fig19_interpolation.png").exists()


def test_identify_equals_library(runs) -> None:
    r = runs[0]["identify"]
    if not HAS_IDENT:
        assert r.returncode == 2
        assert "identification is not available in this version" in r.stderr
        assert len(r.stderr.strip().splitlines()) == 1
        return
    out = json.loads(_ok(runs, "identify").stdout)
    rows = np.loadtxt(runs[1] / "data.csv", delimiter=",", skiprows=1)
    ref = focontrol.ident.fit_fotf_time(rows[:, 0], rows[:, 1], rows[:, 2])
    assert out["domain"] == "time" and out["success"] == ref.success
    assert out["params"] == pytest.approx(ref.params, rel=1e-9)
    assert out["params"] == pytest.approx({"K": 1.5, "L": 0.5, "T": 2.0, "alpha": 0.8}, rel=1e-3)
    assert out["stderr"] == pytest.approx(ref.stderr, rel=1e-6)
    saved = foc.FOTF.from_dict(json.loads((runs[1] / "fit.json").read_text()))
    assert saved == ref.model


def test_app_bad_port_or_not_available(runs) -> None:
    r = runs[0]["app"]
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    if HAS_APP:
        assert "port must be an integer in [0, 65535], got 70000" in r.stderr
    else:
        assert "designer is not available" in r.stderr


@pytest.mark.skipif(not HAS_SWEEP, reason="focontrol.cli.sweep_cmd not written yet")
def test_sweep_is_registered(runs) -> None:
    assert "usage: focontrol sweep" in _ok(runs, "sweep_help").stdout


def test_bad_input_one_line_exit_2(runs) -> None:
    r = runs[0]["bad_model"]
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().splitlines() == [
        "focontrol analyze: error: MODEL: invalid model string: unexpected end of text "
        "at position 5"
    ]


def test_every_tuning_method_has_a_command() -> None:
    names = {m.function for m in METHODS.values()}
    tuning = {
        n
        for n in focontrol.design.__all__
        if n.startswith(("tune_", "autotune_")) or n.endswith("_rule")
    } | {"ziegler_nichols", "amigo"}
    assert tuning <= names, f"no 'focontrol tune' command for {sorted(tuning - names)}"
