"""Bad-input checks for public entry points not covered in their package's tests.

Each case asserts the exception type and that the message names the argument.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import focontrol as foc

G = foc.fotf("1/(s^0.5+1)")


def test_gl_weights_rejects_alpha() -> None:
    with pytest.raises(ValueError, match="alpha must be finite"):
        foc.gl_weights(math.nan, 5)


def test_gl_weights_rejects_n() -> None:
    with pytest.raises(ValueError, match="n must be >= 0, got -1"):
        foc.gl_weights(0.5, -1)
    with pytest.raises(TypeError, match="n must be an integer"):
        foc.gl_weights(0.5, 2.0)  # type: ignore[arg-type]


def test_impulse_response_rejects_timepts() -> None:
    # any increasing times go to the exact method; gl needs a uniform grid from 0
    with pytest.raises(ValueError, match="timepts must be a uniform grid from 0 for method='gl'"):
        foc.impulse_response(G, [0.0, 0.1, 0.3], method="gl")
    with pytest.raises(ValueError, match="timepts must be increasing times >= 0"):
        foc.impulse_response(G, [0.0, 0.3, 0.1])


def test_impulse_response_rejects_method() -> None:
    with pytest.raises(ValueError, match="method must be one of 'auto', 'exact', 'gl'"):
        foc.impulse_response(G, np.linspace(0.0, 1.0, 11), method="rk4")


@pytest.mark.parametrize("plot", [foc.nyquist_plot, foc.nichols_plot])
def test_plots_reject_omega(plot: object) -> None:
    with pytest.raises(ValueError, match="omega must contain values > 0"):
        plot(G, omega=[-1.0, 1.0])  # type: ignore[operator]


@pytest.mark.parametrize("plot", [foc.nyquist_plot, foc.nichols_plot])
def test_plots_reject_sysdata(plot: object) -> None:
    with pytest.raises(TypeError, match="sysdata must be an FOTF"):
        plot(3j)  # type: ignore[operator]


def test_fpi_rejects_lam() -> None:
    with pytest.raises(ValueError, match=r"lam must be >= 0, got -0\.5"):
        foc.fpi(1.0, 1.0, -0.5)
    with pytest.raises(ValueError, match="lam must be finite"):
        foc.fpi(1.0, 1.0, math.nan)


def test_from_standard_form_rejects_k_and_wf() -> None:
    with pytest.raises(ValueError, match="k must be > 0, got -1"):
        foc.from_standard_form(-1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="wf must be > 0, got 0"):
        foc.from_standard_form(1.0, 0.0, 1.0)


def test_smith_predictor_rejects_controller() -> None:
    with pytest.raises(ValueError, match="unknown name 'x'"):
        foc.smith_predictor("x", foc.fotf("1/(s+1)"))
