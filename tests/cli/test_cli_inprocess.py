"""In-process checks of the ``focontrol`` command: option mapping, help, errors, I/O.

The subprocess tests (test_commands.py) run each command once; here the
cheap properties are checked by calling :func:`focontrol.cli.main.main`
directly: every tuning option reaches its keyword argument, every command's
help has an example, bad values exit with status 2 and one line, the JSON
encoding, and the identify/app commands once their library parts exist.
"""

from __future__ import annotations

import argparse
import inspect
import json
import re
import shlex
import sys
import types
import warnings
from pathlib import Path

import numpy as np
import pytest

import focontrol as foc
import focontrol.analysis
import focontrol.approx
import focontrol.design
import focontrol.ident
from focontrol.cli import main as cli_main
from focontrol.cli._io import CLIError, jsonable, load_model
from focontrol.cli.main import build_parser, main
from focontrol.cli.tune_cmd import METHODS

G = "1/(0.8s^2.2+0.5s^0.9+1)"


def _subparsers(p: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for a in p._actions:
        if isinstance(a, argparse._SubParsersAction):
            return dict(a.choices)
    return {}


def test_every_command_is_registered_with_an_example() -> None:
    cmds = _subparsers(build_parser())
    fixed = {"analyze", "bode", "nyquist", "nichols", "step", "impulse", "approx"}
    fixed |= {"discretize", "codegen", "tune", "identify", "app", "demo"}
    assert fixed <= set(cmds)
    nested = {f"tune {k}": v for k, v in _subparsers(cmds["tune"]).items()}
    for name, p in {**cmds, **nested}.items():
        if name == "sweep":
            continue  # written by its own module
        text = p.format_help()
        assert "examples:" in text and f"focontrol {name}" in text, name
        for opt in ("--json", "--debug", "--progress"):
            assert opt in text, (name, opt)


def test_help_examples_parse() -> None:
    parser = build_parser()
    cmds = _subparsers(parser)
    nested = [*cmds.values(), *_subparsers(cmds["tune"]).values()]
    examples = [parser.epilog or ""] + [p.epilog or "" for p in nested]
    lines = [ln.split("#")[0] for text in examples for ln in text.splitlines()]
    argvs = [shlex.split(ln)[1:] for ln in lines if ln.strip().startswith("focontrol ")]
    assert len(argvs) > 40
    for argv in argvs:
        if "COMMAND" in argv:
            continue
        args = parser.parse_args(argv)  # SystemExit(2) here would fail the test
        assert callable(args.func), argv


@pytest.mark.parametrize("doc", ["README.md", "docs/guide/command_line.md"])
def test_documented_command_lines_parse(doc: str) -> None:
    root = Path(__file__).resolve().parents[2]
    blocks = re.findall(r"```sh\n(.*?)```", (root / doc).read_text(encoding="utf-8"), re.S)
    lines = [ln for b in blocks for ln in b.replace("\\\n", " ").splitlines()]
    argvs = [shlex.split(ln, comments=True)[1:] for ln in lines if ln.startswith("focontrol ")]
    assert len(argvs) >= 5
    parser = build_parser()
    for argv in argvs:
        assert callable(parser.parse_args(argv).func), argv


# one command line per tuning method giving every option, and the call it must make
_TUNE_CASES = {
    "fmigo": (
        ["P", "--ms", "1.5", "--lam", "0.9", "--mp", "1.3"], {"ms": 1.5, "lam": 0.9, "mp": 1.3}
    ),
    "fmigo-rule": (["1", "2", "3", "--lam", "0.8"], {"lam": 0.8}),
    "fopd-motion": (["1", "0.4", "--wc", "10", "--pm", "70"], {"wc": 10.0, "pm": 70.0}),
    "fopi-margins": (
        ["P", "--wc", "0.2", "--pm", "60", "--lam", "0.7", "--lam-range", "0.1", "0.9",
         "--structure", "pid"],
        {"wc": 0.2, "pm": 60.0, "lam": 0.7, "lam_range": (0.1, 0.9), "structure": "pid"},
    ),
    "smith-predictor": (
        ["P", "--wc", "0.001", "--pm", "60", "--structure", "fpi", "--lam", "0.5", "--eta",
         "0.1", "--lam-range", "0.2", "0.8", "--settling-time", "900", "--tfinal", "3000"],
        {"wc": 0.001, "pm": 60.0, "structure": "fpi", "lam": 0.5, "eta": 0.1,
         "lam_range": (0.2, 0.8), "settling_time": 900.0, "tfinal": 3000.0},
    ),
    "fopid-specs": (
        ["P", "--wc", "0.02", "--pm", "60", "--no-flat-phase", "--noise", "10", "-20",
         "--disturbance", "0.01", "-20", "--lam-bounds", "0.1", "1.5", "--mu-bounds", "0.1",
         "1.2", "--n-starts", "2"],
        {"wc": 0.02, "pm": 60.0, "flat_phase": False, "noise": (10.0, -20.0),
         "disturbance": (0.01, -20.0), "lam_bounds": (0.1, 1.5), "mu_bounds": (0.1, 1.2),
         "n_starts": 2},
    ),
    "optimal": (
        ["P", "--structure", "pi", "--criterion", "ise", "--tfinal", "20", "--dt", "0.02",
         "--input", "disturbance", "--x0", "1", "0.5", "--u-limits", "-2", "2", "--maxfev", "9"],
        {"structure": "pi", "criterion": "ise", "tfinal": 20.0, "dt": 0.02,
         "input": "disturbance", "x0": [1.0, 0.5], "u_limits": (-2.0, 2.0), "maxfev": 9},
    ),
    "follc": (
        ["P", "--kss", "10", "--wc", "5", "--pm", "50", "--alpha", "flat", "--lag", "literal",
         "--alpha-max", "1.5", "--x-min", "0.001"],
        {"Kss": 10.0, "wc": 5.0, "pm": 50.0, "alpha": "flat", "lag": "literal",
         "alpha_max": 1.5, "x_min": 0.001},
    ),
    "autotune": (
        ["P", "--wc", "2.3", "--pm", "60", "--d", "6", "--delays", "0.1", "0.04",
         "--hysteresis", "0.01", "--tol", "0.002", "--zero-at", "wc", "--mu", "0.9",
         "--x-min", "0.001", "--pm-tol", "3", "--wc-tol", "0.05"],
        {"wc": 2.3, "pm": 60.0, "d": 6.0, "delays": (0.1, 0.04), "hysteresis": 0.01,
         "tol": 0.002, "zero_at": "wc", "mu": 0.9, "x_min": 0.001, "pm_tol": 3.0,
         "wc_tol": 0.05},
    ),
    "crone1": (
        ["P", "--wc", "1", "--pm", "60", "--band", "0.01", "100", "--gain-range", "0.5", "2"],
        {"wc": 1.0, "pm": 60.0, "band": (0.01, 100.0), "gain_range": (0.5, 2.0)},
    ),
    "crone2": (
        ["P", "--wc", "1", "--alpha", "1.5", "--band", "0.01", "100", "--nb", "2", "--nf", "3",
         "--gain-range", "0.5", "2"],
        {"wc": 1.0, "alpha": 1.5, "band": (0.01, 100.0), "nb": 2, "nf": 3,
         "gain_range": (0.5, 2.0)},
    ),
    "crone3": (
        ["Q", "--wc", "0.01", "--mr-db", "1", "--band", "0.001", "0.1", "--nl", "1", "--nh", "2",
         "--b", "0.1"],
        {"wc": 0.01, "mr_db": 1.0, "band": (0.001, 0.1), "nl": 1, "nh": 2, "b": 0.1},
    ),
    "qft": (
        ["Q", "--structure", "fopid", "--nh", "1", "--method", "shgo", "--maxiter", "3",
         "--seed", "4", "--x0", "1", "2"],
        {"structure": "fopid", "nh": 1, "method": "shgo", "maxiter": 3, "seed": 4,
         "x0": [1.0, 2.0]},
    ),
    "ziegler-nichols": (
        ["1", "2", "3", "--structure", "pid", "--method", "step"],
        {"structure": "pid", "method": "step"},
    ),
    "amigo": (["1", "2", "3", "--structure", "pid"], {"structure": "pid"}),
}  # fmt: skip


def test_tune_cases_cover_every_method_and_keyword() -> None:
    assert set(_TUNE_CASES) == set(METHODS)
    positional = {"plant", "plant_set", "specs", "K", "L", "T", "tau", "callback"}
    for name, m in METHODS.items():
        sig = inspect.signature(getattr(focontrol.design, m.function))
        kwargs = set(sig.parameters) - positional
        assert {o.kwarg for o in m.options} == kwargs, name
        assert set(_TUNE_CASES[name][1]) == kwargs, name


@pytest.mark.parametrize("name", sorted(_TUNE_CASES))
def test_tune_options_reach_the_function(name: str, monkeypatch, capsys, tmp_path) -> None:
    argv, expected = _TUNE_CASES[name]
    problem = tmp_path / "problem.json"
    problem.write_text(json.dumps({
        "model": "{k}*exp(-5s)/({tau}s+1)", "intervals": {"k": [2, 9.8], "tau": [380, 1200]},
        "nominal": {"k": 3.13, "tau": 433.33}, "n_grid": 2,
        "specs": {"omega": [0.001, 0.01], "wc": 0.01, "pm": 50},
    }))  # fmt: skip
    argv = [str(problem) if a == "Q" else a for a in argv]
    m = METHODS[name]
    calls = []
    ctl = foc.fopid(1.0, 1.0, 0.0, 1.0, 1.0)

    def fake(*args, **kwargs):
        calls.append((args, kwargs))
        return foc.TuningResult(ctl, {"Kp": 1.0}, {"pm": 60.0}, True, "ok")

    monkeypatch.setattr(focontrol.design, m.function, fake)
    argv = [G if a == "P" else a for a in argv]
    assert main(["tune", name, *argv, "--json"]) == 0
    ((args, kwargs),) = calls
    kwargs.pop("callback", None)
    assert kwargs == expected
    if m.plant == "model":
        assert args == (foc.fotf(G),)
    elif m.plant == "qft":
        ps, specs = args
        assert len(ps) == 5 and specs.wc == 0.01
    elif m.plant == "plant-set":
        (ps,) = args
        assert len(ps) == 5
    else:
        assert args == tuple(float(a) for a in argv[: len(args)])
        assert len(args) == (3 if m.plant == "fopdt" else 2)
    out = json.loads(capsys.readouterr().out)
    assert out["function"] == m.function and out["params"] == {"Kp": 1.0}


@pytest.mark.parametrize("name", ["amigo", "fmigo-rule", "ziegler-nichols"])
def test_tune_rules_take_the_fopdt_plant_as_a_model(name: str, monkeypatch) -> None:
    calls = []
    res = foc.TuningResult(foc.fopid(1.0, 1.0, 0.0, 1.0, 1.0), {}, {}, True, "ok")
    monkeypatch.setattr(focontrol.design, METHODS[name].function, lambda *a: calls.append(a) or res)
    assert main(["tune", name, "2*exp(-0.5s)/(3s+1)"]) == 0
    assert calls == [(foc.fotf("2*exp(-0.5s)/(3s+1)"),)]


def test_tune_defaults_left_to_the_library(monkeypatch, capsys) -> None:
    calls = []
    res = foc.TuningResult(foc.fopid(1.0, 1.0, 0.0, 1.0, 1.0), {}, {}, False, "no")

    def fake(*a, **k):
        calls.append(k)
        return res

    monkeypatch.setattr(focontrol.design, "tune_fmigo", fake)
    assert main(["tune", "fmigo", G]) == 0
    assert calls == [{}]
    assert "success     False" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["bode", G, "--omega-num", "0"], "argument --omega-num: must be >= 1, got 0"),
        (["step", G, "--tfinal", "1", "--dt", "0.3"], "--tfinal must be a whole number"),
        (["step", G, "--dt", "0.3"], "--dt needs --tfinal"),
        (["bode", G, "--omega-limits", "10", "1"], "--omega-limits must be WMIN < WMAX"),
        (["approx", G, "--band", "10", "1"], "--band must be WB < WH"),
        (["approx", G, "--method", "taylor"], "method must be one of"),
        (["discretize", G, "--dt", "0.01", "--method", "rk4"], "method must be one of"),
        (["discretize", G, "--dt", "-1"], "argument --dt: must be > 0, got -1"),
        (["tune", "fmigo", G, "--ms", "0.5"], "ms must be > 1"),
        (["tune", "amigo", "1", "x", "2"], "K L T: expected a number, got 'x'"),
        (["tune", "amigo", "1", "2"], "PLANT must be one model or the three numbers K L T"),
        (["tune", "newton", G], "invalid choice: 'newton'"),
        (["analyze", "1/(s+"], "MODEL: invalid model string"),
        (["bode", "missing.json"], "cannot read model file 'missing.json'"),
        (["tune", "fmigo", "{}.json"], "cannot read model file"),
    ],
)
def test_bad_input_exits_2_with_one_line(argv, message, capsys) -> None:
    try:
        status = main(argv)
    except SystemExit as exc:  # argparse's own usage errors
        status = exc.code
    assert status == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err
    assert len([ln for ln in err.splitlines() if "error" in ln]) == 1


def test_debug_shows_the_exception() -> None:
    with pytest.raises(ValueError, match="invalid model string"):
        main(["analyze", "1/(s+", "--debug"])
    with pytest.raises(CLIError, match=r"cannot read model file 'missing\.json'"):
        main(["--debug", "bode", "missing.json"])


def test_numerical_failure_exits_1(monkeypatch, capsys) -> None:
    def fail(*a, **k):
        raise foc.NumericalError("the Toeplitz solve failed")

    monkeypatch.setattr(focontrol.analysis, "step_response", fail)
    assert main(["step", G]) == 1
    assert capsys.readouterr().err.strip() == (
        "focontrol step: numerical failure: the Toeplitz solve failed"
    )


def test_library_warning_is_one_line(monkeypatch, capsys) -> None:
    real = focontrol.approx.discretize

    def warn(*a, **k):
        warnings.warn("band reaches above Nyquist\nsecond line", foc.AccuracyWarning, stacklevel=2)
        return real(0.5, 0.1, method="gl", N=3)

    monkeypatch.setattr(focontrol.approx, "discretize", warn)
    assert main(["discretize", "s^0.5", "--dt", "0.1"]) == 0
    err = capsys.readouterr().err
    assert err.strip() == "focontrol: warning: band reaches above Nyquist"


def test_common_options_before_or_after_the_command(capsys) -> None:
    p = build_parser()
    assert p.parse_args(["--json", "bode", G]).json is True
    assert p.parse_args(["bode", G, "--json"]).json is True
    a = p.parse_args(["bode", G])
    assert (a.json, a.debug, a.progress) == (False, False, None)
    assert p.parse_args(["--progress", "bode", G, "--no-progress"]).progress is False


def test_load_model_sources(tmp_path, monkeypatch) -> None:
    g = foc.fotf("exp(-0.5s)/(s^0.5+1)")
    assert load_model("exp(-0.5s)/(s^0.5+1)") == g
    f = tmp_path / "g.json"
    f.write_text(json.dumps(g.to_dict()))
    assert load_model(str(f)) == g
    s = foc.FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5)
    f2 = tmp_path / "s.json"
    f2.write_text(json.dumps(s.to_dict()))
    assert isinstance(load_model(str(f2)), foc.FOSS)
    monkeypatch.setattr(sys, "stdin", types.SimpleNamespace(read=lambda: json.dumps(g.to_dict())))
    assert load_model("-") == g
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(CLIError, match="is not valid JSON"):
        load_model(str(tmp_path / "bad.json"))
    (tmp_path / "other.json").write_text('{"type": "TF"}')
    with pytest.raises(CLIError, match="not a stored model"):
        load_model(str(tmp_path / "other.json"))
    with pytest.raises(CLIError, match="cannot read model file"):
        load_model(str(tmp_path / "none.json"))


def test_jsonable_is_strict_json() -> None:
    data = jsonable(
        {"a": np.array([1.0, np.inf]), "b": 1 - 2j, "c": (np.float64(np.nan), -np.inf),
         "d": np.int64(3), "e": np.bool_(True)}
    )  # fmt: skip
    assert json.loads(json.dumps(data, allow_nan=False)) == {
        "a": [1.0, "inf"], "b": {"re": 1.0, "im": -2.0}, "c": ["nan", "-inf"], "d": 3, "e": True
    }  # fmt: skip
    with pytest.raises(TypeError, match="cannot convert object"):
        jsonable(object())


def test_phase_is_anchored_at_the_low_frequency_asymptote(capsys) -> None:
    assert main(["bode", "2/s^2.5", "--omega-limits", "0.1", "10", "--omega-num", "5"]) == 0
    rows = [ln.split(",") for ln in capsys.readouterr().out.splitlines()[1:]]
    np.testing.assert_allclose([float(r[4]) for r in rows], -225.0, rtol=1e-12)  # not +135
    np.testing.assert_allclose(
        [float(r[3]) for r in rows], 20 * np.log10(2 / np.geomspace(0.1, 10, 5) ** 2.5)
    )


def test_analyze_text_names_the_method(capsys) -> None:
    assert main(["analyze", "exp(-0.2s)/(s^1.5+0.8s^0.7+1)"]) == 0
    out = capsys.readouterr().out
    rep = foc.stability(foc.fotf("exp(-0.2s)/(s^1.5+0.8s^0.7+1)"))
    assert f"stability  {'stable' if rep.stable else 'UNSTABLE'} ({rep.method}" in out
    assert "margins    gain" in out and "H-inf" in out and "DC gain    1" in out


def test_analyze_reports_what_is_not_defined(capsys) -> None:
    assert main(["analyze", "exp(0.5s)/(s+1)", "--json"]) == 0  # non-causal
    out = json.loads(capsys.readouterr().out)
    assert "non-causal" in out["margins"]["error"] and "non-causal" in out["norms"]["error"]
    assert out["stability"]["stable"] is False
    assert main(["analyze", "exp(0.5s)/(s+1)"]) == 0
    text = capsys.readouterr().out
    assert "margins    not defined: stability margins are not defined" in text


def test_identify_calls_the_library_when_it_exists(tmp_path, monkeypatch, capsys) -> None:
    seen = {}
    model = foc.fotf("1/(s^0.5+1)")

    def fit_time(t, u, y, **kw):
        seen["time"] = (t, u, y, kw)
        return types.SimpleNamespace(model=model, params={"a": 0.5}, cost=1e-3, success=True,
                                     message="converged")  # fmt: skip

    def fit_freq(w, H, **kw):
        seen["freq"] = (w, H, kw)
        return types.SimpleNamespace(model=model, params={}, success=True, message="ok")

    monkeypatch.setattr(focontrol.ident, "fit_fotf_time", fit_time, raising=False)
    monkeypatch.setattr(focontrol.ident, "fit_fotf_frequency", fit_freq, raising=False)
    (tmp_path / "t.csv").write_text("t,u,y\n0,1,0\n0.1,1,0.2\n")
    assert main(["identify", str(tmp_path / "t.csv"), "--structure", "K/(s^a+1)", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["domain"] == "time" and out["params"] == {"a": 0.5} and out["cost"] == 1e-3
    _, _, y, kw = seen["time"]
    np.testing.assert_array_equal(y, [0.0, 0.2])
    assert kw == {"structure": "K/(s^a+1)"}
    (tmp_path / "f.csv").write_text("w,mag_db,phase_deg\n1,0,-90\n10,-20,-180\n")
    assert main(["identify", str(tmp_path / "f.csv"), "--q", "0.5", "--n", "2"]) == 0
    _, H, kw = seen["freq"]
    np.testing.assert_allclose(H, [-1j, -0.1], atol=1e-15)
    assert kw == {"q": 0.5, "n": 2}
    assert main(["identify", str(tmp_path / "t.csv"), "--p0", "K=1", "a=0.5", "--json"]) == 0
    assert seen["time"][3] == {"p0": {"K": 1.0, "a": 0.5}}
    capsys.readouterr()
    assert main(["identify", str(tmp_path / "t.csv"), "--p0", "K"]) == 2
    assert "--p0: expected NAME=VALUE, got 'K'" in capsys.readouterr().err
    assert main(["identify", str(tmp_path / "t.csv"), "--bounds", "K=1"]) == 2
    assert "--bounds: expected NAME=LO:HI, got 'K=1'" in capsys.readouterr().err
    (tmp_path / "x.csv").write_text("a,b\n1,2\n")
    assert main(["identify", str(tmp_path / "x.csv")]) == 2
    assert "cannot tell the kind of data" in capsys.readouterr().err


@pytest.mark.skipif(
    not hasattr(focontrol.ident, "fit_fotf_frequency"), reason="no frequency-domain fit yet"
)
def test_identify_frequency_equals_library(tmp_path, capsys) -> None:
    w = np.logspace(-2, 2, 40)
    H = foc.fotf("1/(s+0.8s^0.5+1)")(1j * w)
    lines = [f"{a!r},{b.real!r},{b.imag!r}" for a, b in zip(w.tolist(), H.tolist(), strict=True)]
    (tmp_path / "f.csv").write_text("w,re,im\n" + "\n".join(lines) + "\n")
    argv = ["identify", str(tmp_path / "f.csv"), "--q", "0.5", "--n", "0", "--m", "2"]
    assert main([*argv, "--method", "levy", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ref = focontrol.ident.fit_fotf_frequency(w, H, q=0.5, n=0, m=2, method="levy")
    assert out["domain"] == "frequency" and out["method"] == ref.method
    assert out["params"] == pytest.approx(ref.params, rel=1e-12)
    assert out["params"] == pytest.approx({"a0": 1.0, "b0": 1.0, "b1": 0.8}, rel=1e-9)
    assert main(argv) == 0
    assert "params    a0 = 1 +-" in capsys.readouterr().out
    assert main(["identify", str(tmp_path / "f.csv"), "--q", "0.5"]) == 2
    assert "frequency data need --n" in capsys.readouterr().err
    assert main(["identify", str(tmp_path / "f.csv"), "--n", "0", "--p0", "K=1"]) == 2
    assert "--p0 is an option of time-domain fits" in capsys.readouterr().err


def test_app_calls_serve(monkeypatch) -> None:
    calls = []
    fake = types.ModuleType("focontrol.app")
    fake.serve = lambda **kw: calls.append(kw)  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "focontrol.app", fake)
    assert main(["app", "--port", "5010", "--no-browser"]) == 0
    assert calls == [{"port": 5010, "address": "localhost", "show": False}]


def test_missing_command_module_is_skipped(monkeypatch) -> None:
    monkeypatch.setattr(cli_main, "COMMAND_MODULES", ("analyze", "not_written_yet"))
    assert set(_subparsers(build_parser())) == {"analyze"}


def test_optional_command_with_missing_dependency_says_why(monkeypatch, capsys) -> None:
    real = cli_main.importlib.import_module

    def imp(name, package=None):
        if name.endswith(".sweep_cmd"):
            raise ModuleNotFoundError("No module named 'pandas'", name="pandas")
        return real(name, package)

    monkeypatch.setattr(cli_main.importlib, "import_module", imp)
    monkeypatch.setattr(cli_main, "COMMAND_MODULES", ("sweep_cmd",))
    assert main(["sweep", "anything"]) == 2
    assert "sweep is not available: No module named 'pandas'" in capsys.readouterr().err


def test_progress_bar_when_asked_off_a_terminal(capsys) -> None:
    argv = ["tune", "optimal", "1/(s+1)^2", "--structure", "pi", "--maxfev", "4"]
    assert main([*argv, "--progress"]) == 0
    assert "tune optimal:" in capsys.readouterr().err  # capsys: stderr is not a terminal
    assert main(argv) == 0
    assert "tune optimal:" not in capsys.readouterr().err
    assert main(["--progress", *argv, "--no-progress"]) == 0
    assert capsys.readouterr().err == ""


def test_no_tqdm_means_no_bar(monkeypatch, capsys) -> None:
    monkeypatch.setitem(sys.modules, "tqdm", None)  # import tqdm -> ImportError
    argv = ["tune", "optimal", "1/(s+1)^2", "--structure", "pi", "--maxfev", "3"]
    assert main([*argv, "--progress"]) == 0
    err = capsys.readouterr().err
    assert err.strip() == (
        "focontrol: note: no progress bar: tqdm is not installed "
        "(pip install 'focontrol[progress]')"
    )
