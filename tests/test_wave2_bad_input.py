"""Bad input to the public functions added in the second wave: a clear error naming the argument.

Each row is a call that must fail with the given type and a message that names
what is wrong (argument, value or expected kind), never an error from deep
inside numpy, scipy or pandas.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from focontrol import app, cases, design, ident, lti, nonlinear

pytest.importorskip("pandas")
from focontrol import plot, sweep

M = lti.FOTFMatrix([["1/(s+1)"]])

CASES: list[tuple[str, Callable[[], Any], type[Exception], str]] = [
    ("append", lambda: lti.append(M, "x"), ValueError, "invalid model string"),
    ("mimo_parallel", lambda: lti.mimo_parallel(M, lti.FOTFMatrix([["1", "1"]])), ValueError,
     r"shapes \(1, 1\) and \(1, 2\)"),
    ("crone1", lambda: design.crone1("1/(s+1)", -1.0, 60.0), ValueError, "wc must be > 0"),
    ("follc_alpha_min", lambda: design.follc_alpha_min("x"), TypeError,  # type: ignore[arg-type]
     "z must be a complex number"),
    ("follc_characteristics", lambda: design.follc_characteristics(1.0, 2.0, 0.5), ValueError,
     "x must be < 1"),
    ("fopid_standard", lambda: design.fopid_standard(1.0, -1.0, 0.5, 1.0, 10.0, 0.5),
     ValueError, "Ti must be > 0"),
    ("lead_lag_standard_form",
     lambda: design.lead_lag_standard_form(1.0, -1.0, 0.5, 1.0, 0.1, 0.5), ValueError,
     "lam1 must be > 0"),
    ("qft_bounds", lambda: design.qft_bounds("x", None), ValueError,  # type: ignore[arg-type]
     "plant_set"),
    ("qft_slack", lambda: design.qft_slack([1.0], "x", None), ValueError,  # type: ignore[arg-type]
     "plant_set"),
    ("measure_qft", lambda: design.measure_qft(None, "x", None), TypeError,  # type: ignore[arg-type]
     "controller must be a FactorTF"),
    ("bounded_warburg", lambda: ident.bounded_warburg(-1.0, 1.0), ValueError, "Rw must be > 0"),
    ("piezo_beam_tf", lambda: ident.piezo_beam_tf(length=-1.0), ValueError,
     "length must be > 0"),
    ("rc_line_impedance", lambda: ident.rc_line_impedance(0.0, 1.0), ValueError,
     "R must be > 0"),
    ("fit_inductor_resistance", lambda: cases.fit_inductor_resistance(L=-1.0), ValueError,
     "L must be > 0"),
    ("position_servo_design", lambda: cases.position_servo_design(alpha=-1.0), ValueError,
     "alpha must be > 0"),
    ("velocity_servo_design", lambda: cases.velocity_servo_design(gain=-1.0), ValueError,
     "gain must be > 0"),
    ("velocity_servo", lambda: cases.velocity_servo(gain=0.0), ValueError, "gain must be > 0"),
    ("servo_relay_autotuning", lambda: cases.servo_relay_autotuning(gain=-2.0), ValueError,
     "gain must be > 0"),
    ("pidk_heatmap", lambda: plot.pidk_heatmap("x"), TypeError,
     "table must be the pandas DataFrame returned by paper_pidk_study"),
    ("robustness_histograms", lambda: plot.robustness_histograms("x"), TypeError,
     "returned by fopid_robustness_study"),
    ("robustness_summary", lambda: sweep.robustness_summary("x"), TypeError,
     "returned by fopid_robustness_study"),
    ("latin_hypercube", lambda: sweep.latin_hypercube({"a": (0, 1)}, 0), ValueError,
     "n must be >= 1"),
    ("fractional_surface_margins", lambda: nonlinear.fractional_surface_margins(-1.0, 0.5),
     ValueError, "m must be > 0"),
    ("integer_reaching_time", lambda: nonlinear.integer_reaching_time(1.0, -1.0, 1.0),
     ValueError, "phi must be > 0"),
    ("mit_frozen_stability",
     lambda: nonlinear.mit_frozen_stability(1.0, 1.0, 1.0, -1.0, 1.0), ValueError,
     "gamma must be > 0"),
    ("serve", lambda: app.serve(port=-3), ValueError, r"port must be an integer in \[0, 65535\]"),
]


@pytest.mark.parametrize(("name", "call", "exc", "match"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_named(name: str, call: Callable[[], Any], exc: type[Exception],
                            match: str) -> None:
    with pytest.raises(exc, match=match):
        call()


def test_study_tables_missing_columns_are_named() -> None:
    import pandas as pd

    from focontrol.sweep._paper import PIDK_AXES

    with pytest.raises(ValueError, match=r"lacks \['rms_ratio'\]"):
        plot.pidk_heatmap(pd.DataFrame({c: [1.0] for c in PIDK_AXES}))
    with pytest.raises(ValueError, match="lacks"):
        sweep.robustness_summary(pd.DataFrame({"pm": [60.0]}))


def test_load_of_a_missing_store_says_so(tmp_path: Path) -> None:
    # it used to return an empty table, hiding a mistyped path
    with pytest.raises(ValueError, match="does not exist"):
        sweep.load(tmp_path / "nowhere.parquet")
