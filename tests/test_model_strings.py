"""Every public entry point that takes a model accepts a model string (issue 10 item 11).

One coercion (``focontrol.lti._coerce.as_model``) serves them all; each row
calls the entry point with the string and with the parsed FOTF and compares.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import matplotlib
import numpy as np
import pytest

import focontrol as foc
from focontrol.lti._coerce import as_fotf, as_model
from focontrol.sim import fo_block

matplotlib.use("Agg")

TEXT = "1/(s^1.5+0.8s^0.5+1)"
LOOP = "2exp(-0.1s)/(s^1.2+s^0.6+0.5)"
W = np.logspace(-2, 2, 9)


def _same(a: Any, b: Any) -> None:
    if isinstance(a, foc.FOTF):
        assert a == b
    elif hasattr(a, "frdata"):
        np.testing.assert_array_equal(a.frdata, b.frdata)
    elif hasattr(a, "outputs"):
        np.testing.assert_array_equal(a.outputs, b.outputs)
    elif isinstance(a, foc.StabilityReport):
        assert (a.stable, a.marginal, a.method, a.n_unstable) == (
            b.stable,
            b.marginal,
            b.method,
            b.n_unstable,
        )
    elif hasattr(a, "b") and hasattr(a, "a"):
        np.testing.assert_array_equal(a.b, b.b)
        np.testing.assert_array_equal(a.a, b.a)
    elif hasattr(a, "gains") and hasattr(a, "poles"):
        np.testing.assert_array_equal(a.poles, b.poles)
    elif hasattr(a, "num") and hasattr(a, "den") and not isinstance(a, foc.FOTF):
        np.testing.assert_array_equal(np.asarray(a.num, dtype=object).shape, np.shape(b.num))
    else:
        np.testing.assert_array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


ROWS: list[tuple[str, Callable[[Any], Any]]] = [
    ("frequency_response", lambda m: foc.frequency_response(m, W)),
    ("margin", lambda m: foc.margin(LOOP if m is TEXT else foc.fotf(LOOP))),
    ("stability_margins", lambda m: foc.stability_margins(m)),
    ("stability", lambda m: foc.stability(m)),
    ("is_stable", lambda m: foc.is_stable(m)),
    ("hinfnorm", lambda m: foc.hinfnorm(m)),
    ("h2norm", lambda m: foc.h2norm(m)),
    ("root_locus", lambda m: foc.root_locus(m, [0.5, 1.0, 2.0])),
    ("step_response", lambda m: foc.step_response(m, np.linspace(0, 2, 41))),
    ("impulse_response", lambda m: foc.impulse_response(m, np.linspace(0, 2, 41))),
    ("approximate", lambda m: foc.approximate(m)),
    ("reduce_h2", lambda m: foc.reduce_h2(m, 0, 1).model),
    ("discretize", lambda m: foc.discretize(m, 0.01, method="tustin-cfe")),
    ("fo_block", lambda m: fo_block(m, 0.01, method="tustin-cfe").nstates),
    ("feedback", lambda m: foc.feedback(m, 1)),
    ("series", lambda m: foc.series(m, m)),
    ("parallel", lambda m: foc.parallel(m, 2.0)),
    ("smith_predictor", lambda m: foc.smith_predictor(foc.fopi(1.0, 1.0, 0.9), m)),
]


@pytest.mark.parametrize(("name", "call"), ROWS, ids=[r[0] for r in ROWS])
def test_entry_point_accepts_model_string(name: str, call: Callable[[Any], Any]) -> None:
    _same(call(TEXT), call(foc.fotf(TEXT)))


@pytest.mark.parametrize("plot", [foc.bode_plot, foc.nyquist_plot, foc.nichols_plot])
def test_plots_accept_model_string(plot: Callable[..., Any]) -> None:
    import matplotlib.pyplot as plt

    cp = plot(TEXT, W)
    labels = [ln.get_label() for ln in np.ravel(cp.lines)[0]]
    assert labels[0] == repr(foc.fotf(TEXT))
    plt.close("all")


def test_bode_display_margins_accepts_model_string() -> None:
    import matplotlib.pyplot as plt

    cp = foc.bode_plot(LOOP, display_margins=True)
    _, pm, _, _ = foc.margin(foc.fotf(LOOP))
    assert f"{pm:.4g} deg" in cp.figure._suptitle.get_text()
    plt.close("all")


def test_root_locus_plot_accepts_model_string() -> None:
    import matplotlib.pyplot as plt

    foc.root_locus_plot(TEXT, [0.5, 1.0])
    plt.close("all")


def test_one_coercion_kinds() -> None:
    """Strings, numbers, FOTF, FOSS, python-control systems; one error message."""
    import control

    assert as_model(TEXT) == foc.fotf(TEXT)
    assert as_fotf(2.5) == foc.FOTF(2.5)
    assert as_fotf(control.tf([1.0], [1.0, 1.0])) == foc.fotf("1/(s+1)")
    ss = foc.FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5)
    assert as_model(ss) is ss
    assert as_fotf(ss) == foc.fotf("1/(s^0.5+1)")
    with pytest.raises(TypeError, match="plant must be an FOTF, a FOSS, a model string"):
        as_fotf([1, 2], "plant")
    with pytest.raises(ValueError, match="sys: invalid model string"):
        as_model("1/(s+")
