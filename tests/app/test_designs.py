"""The designer's computations equal the library's (no browser needed)."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

import focontrol as foc
from focontrol.app._designs import (
    BOOK_PLANTS,
    STRUCTURES,
    Design,
    design_from_json,
    evaluate,
    export_c,
    export_json,
    export_python,
    parse_plant,
    tune,
)

BOOK = "1/(0.8s^2.2+0.5s^0.9+1)"
PARAMS = {"Kp": 1.2, "Ki": 1.0, "Kd": 1.0, "lam": 0.9, "mu": 1.0}


def test_report_equals_library_values() -> None:
    d = Design(BOOK, "PI^lam D^mu", PARAMS)
    r = evaluate(d)
    L = foc.fopid(1.2, 1.0, 1.0, 0.9, 1.0) * foc.fotf(BOOK)
    gm, pm, wcg, wcp = foc.margin(L)
    assert (r.gm, r.pm, r.wcg, r.wcp) == (gm, pm, wcg, wcp)
    assert r.ms == foc.hinfnorm(foc.feedback(1.0, L))[0]
    assert r.stable is foc.stability(foc.feedback(L)).stable is True
    # the Bode data are the exact response; the step is the library's response
    h = L.frequency_response(r.omega)
    np.testing.assert_allclose(r.mag_db, 20 * np.log10(np.abs(h)), rtol=1e-13)
    np.testing.assert_allclose(np.exp(1j * np.radians(r.phase_deg)), h / np.abs(h), atol=1e-9)
    ref = foc.step_response(foc.feedback(L), r.t).outputs
    np.testing.assert_allclose(r.y_step, ref, atol=1e-12)
    assert abs(r.y_step[-1] - 1.0) < 0.02  # integral action


DEFAULTS = {"Kp": 0.5, "Ki": 0.2, "Kd": 0.1, "lam": 0.9, "mu": 0.5}


def r_params(names: tuple[str, ...]) -> dict[str, float]:
    return {n: DEFAULTS[n] for n in names}


def test_every_book_case_and_structure_evaluates() -> None:
    cases = [(plant, "PI^lam") for plant in BOOK_PLANTS.values()]
    cases += [("exp(-s)/(s+1)^3", s) for s in STRUCTURES if s != "PI^lam"]
    for plant, structure in cases:
        names = STRUCTURES[structure][1]
        r = evaluate(Design(plant, structure, r_params(names)))
        assert r.pm == foc.margin(Design(plant, structure, r_params(names)).controller()
                                  * foc.fotf(plant))[1] or math.isnan(r.pm)
        assert np.all(np.isfinite(r.y_step))
        assert (len(r.t) == 0) == (not r.stable)


def test_unstable_design_has_no_response_curve() -> None:
    r = evaluate(Design("1/(s-1)", "PI^lam", {"Kp": 0.1, "Ki": 0.01, "lam": 1.0}))
    assert r.stable is False
    assert r.t.size == 0 and r.y_step.size == 0
    assert math.isinf(r.ms)


def test_bad_inputs_are_named() -> None:
    with pytest.raises(ValueError, match="plant 'exp\\(\\(' is not a model"):
        parse_plant("exp((")
    with pytest.raises(ValueError, match="structure must be one of"):
        Design(BOOK, "PID++", PARAMS)
    with pytest.raises(ValueError, match="must include"):
        Design(BOOK, "PI^lam D^mu", {"Kp": 1.0})
    with pytest.raises(ValueError, match="finite number"):
        Design(BOOK, "PI^lam", {"Kp": math.nan, "Ki": 1.0, "lam": 1.0})
    with pytest.raises(ValueError, match="dt must be a positive"):
        export_c(Design(BOOK, "PI^lam D^mu", PARAMS), -1.0)
    with pytest.raises(ValueError, match="tuner must be one of"):
        tune("magic", BOOK, {})
    with pytest.raises(ValueError, match="not a focontrol design"):
        design_from_json("{}")


def test_json_export_round_trip_and_metrics() -> None:
    d = Design(BOOK, "PI^lam D^mu", PARAMS, "mine")
    r = evaluate(d)
    text = export_json(d, r)
    back = design_from_json(text)
    assert back == d
    import json

    data = json.loads(text)
    assert data["metrics"]["pm"] == r.pm
    assert foc.FOTF.from_dict(data["controller"]) == d.controller()


def test_python_export_runs(tmp_path: object) -> None:
    d = Design("exp(-0.5s)/(2s+1)", "PI^lam", {"Kp": 1.0, "Ki": 0.8, "lam": 0.9})
    src = export_python(d)
    proc = subprocess.run([sys.executable, "-c", src], capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    pm = evaluate(d).pm
    assert f"phase margin {pm:.4g} deg" in proc.stdout


def test_c_export_for_each_structure() -> None:
    from focontrol.app._designs import _stream_gains

    w = np.logspace(-2, 1, 7)
    for structure, (_, names) in STRUCTURES.items():
        params = {n: {"Kp": 1.0, "Ki": 0.5, "Kd": 0.2, "lam": 0.8, "mu": 0.6}[n] for n in names}
        d = Design(BOOK, structure, params)
        code = export_c(d, 0.01, "ctl")
        assert "ctl" in code and "#include" in code
        # the streamed PI^lam D^mu is the same controller
        kp, ki, kd, lam, mu = _stream_gains(d)
        np.testing.assert_allclose(foc.fopid(kp, ki, kd, lam, mu)(1j * w), d.controller()(1j * w),
                                   rtol=1e-12)
    with pytest.raises(ValueError, match=r"lam = 1.5 > 1"):
        export_c(Design(BOOK, "FPI (Kp s + Ki)/s^lam", {"Kp": 1.0, "Ki": 1.0, "lam": 1.5}), 0.01)


def test_fast_tuner_gives_the_library_design() -> None:
    plant = "exp(-0.5s)/(2s+1)"
    d, message = tune("F-MIGO PI^lam (Ch. 5)", plant, {"ms": 1.4})
    assert d is not None, message
    ref = foc.tune_fmigo(foc.fotf(plant), 1.4)
    for k, v in d.params.items():
        assert v == float(ref.params[k])
