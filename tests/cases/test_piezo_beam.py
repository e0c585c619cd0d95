"""Beam with piezo actuator of Book §14.4 (analytic model; measured data unavailable)."""

from __future__ import annotations

import numpy as np
import pytest

from focontrol.cases import piezo_beam, piezo_beam_study


def test_piezo_beam_reference_values() -> None:
    G = piezo_beam()
    f = np.array([0.1, 1.0, 10.0, 100.0])
    g = G.frequency_response(2 * np.pi * f)
    ref = np.array([-8.0026e-7, -1.2902e-4, 1.0105e-2, 0.26355])
    assert np.real(g) == pytest.approx(ref, rel=1e-4)
    assert np.max(np.abs(np.imag(g))) < 1e-12 * np.max(np.abs(g))


def test_piezo_beam_resonances_and_small_table() -> None:
    r = piezo_beam_study(points=200, table=((2.0, 5), (0.5, 10), (0.5, 12)))
    assert r.natural_frequencies == pytest.approx(
        (1.672, 10.618, 30.015, 59.285, 98.638, 148.14, 207.83), abs=1e-2
    )
    assert not r.measured_available
    J = {(q, n): j for q, n, j, _ok in r.table}
    # more terms in s^0.5 fit better (Table 14.5 trend)
    assert J[(0.5, 12)] < J[(0.5, 10)]


@pytest.mark.slow
def test_piezo_beam_table_14_5_trend() -> None:
    r = piezo_beam_study()
    J = {(q, n): j for q, n, j, _ok in r.table}
    half = [J[(0.5, n)] for n in (10, 12, 16, 18)]
    assert np.all(np.diff(np.log(half)) < 0)
    assert J[(0.5, 18)] < 1e-8


def test_piezo_beam_bad_input() -> None:
    with pytest.raises(ValueError, match="points"):
        piezo_beam_study(points=3)
    with pytest.raises(TypeError, match="table"):
        piezo_beam_study(table=((0.5,),))  # type: ignore[arg-type]
