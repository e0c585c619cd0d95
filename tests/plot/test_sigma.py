"""Singular-value plot of FO transfer matrices."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

import focontrol as foc
from focontrol.plot import singular_values_plot


def test_singular_values_plot_draws_the_exact_singular_values() -> None:
    G = foc.FOTFMatrix([["1/(s^0.5+1)", "0.5/(s^1.2+2)"], [1, "2/(s^1.5+s^0.5+1)"]])
    w = np.logspace(-2, 2, 40)
    cp = singular_values_plot(G, w)
    lines = cp.lines[0]
    assert len(lines) == 2
    sv = G.singular_values(w)
    for k in range(2):
        np.testing.assert_allclose(lines[k].get_ydata(), 20 * np.log10(sv[k]), rtol=1e-12)
        np.testing.assert_allclose(lines[k].get_xdata(), w, rtol=1e-15)
    # a SISO model: |G(j omega)|
    cp1 = singular_values_plot("1/(s^0.5+1)", w, dB=False)
    g = foc.fotf("1/(s^0.5+1)")
    np.testing.assert_allclose(cp1.lines[0][0].get_ydata(), np.abs(g(1j * w)), rtol=1e-12)
    import matplotlib.pyplot as plt

    plt.close("all")


def test_singular_values_plot_bad_input() -> None:
    with pytest.raises(ValueError, match="omega_num"):
        singular_values_plot("1/(s+1)", omega_num=1)
    with pytest.raises(ValueError, match="omega"):
        singular_values_plot("1/(s+1)", [-1.0, 1.0])
