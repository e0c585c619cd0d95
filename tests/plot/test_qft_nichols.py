"""Nichols chart with QFT bounds (Book Fig. 10.11)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from focontrol import fotf
from focontrol.design import FactorTF, QFTSpecs, qft_bounds, uncertain_plant
from focontrol.plot import nichols_bounds_plot


def test_draws_bounds_templates_and_loop() -> None:
    ps = uncertain_plant(lambda k: fotf(f"{k}/(s+1)"), {"k": (1.0, 4.0)}, n_grid=3)
    specs = QFTSpecs(omega=[0.5, 2.0], stability=3.0, sensitivity=[-10.0, 6.0])
    b = qft_bounds(ps, specs, phase_step=10.0, gain_step=1.0)
    C = FactorTF(5.0, ((1.0, 1.0, 1.0, 0.0, 1.0),))
    fig, ax = nichols_bounds_plot(b, C * ps.nominal_plant)
    # 2 bound curves per frequency + 2 templates + loop + its points
    assert len(ax.lines) == 2 * 2 + 2 + 2
    y = ax.lines[0].get_ydata()
    assert np.nanmax(y) == pytest.approx(np.nanmax(b.upper[0]))
    plt.close(fig)
    with pytest.raises(TypeError, match="QFTBounds"):
        nichols_bounds_plot(object())
