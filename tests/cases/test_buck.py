"""Buck converter of Book Ch. 18: models, linear designs, sliding surfaces, PWM simulation."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate

from focontrol.cases import buck_converter, fit_inductor_resistance, printed_state_matrix

# ---------------------------------------------------------------- (a) models


def test_printed_matrix_needs_inductor_resistance() -> None:
    # e^(AT) with the stated R_L = 0 is not (18.15) ...
    phi0 = buck_converter(R_L=0.0).Phi
    np.testing.assert_allclose(phi0, [[0.31810, -0.11116], [7.50313, 0.25397]], atol=6e-6)
    assert np.max(np.abs(phi0 - printed_state_matrix())) > 0.07
    # ... but with the fitted R_L it is, to the 4 printed decimals.
    rl = fit_inductor_resistance()
    assert rl == pytest.approx(0.13593, abs=2e-5)
    phi = buck_converter(R_L=rl).Phi
    np.testing.assert_allclose(phi, printed_state_matrix(), atol=5e-5)
    np.testing.assert_allclose(buck_converter().Phi, phi, atol=1e-8)


def test_w_plane_coefficients_closed_form() -> None:
    m = buck_converter()
    assert m.p == 4e3
    np.testing.assert_allclose(m.b_w, [471.0, 8.2684e7], rtol=1e-9)
    np.testing.assert_allclose(m.a_w, [2.4613e4, 8.336e6, 2.12848e11], rtol=1e-9)


def test_all_pass_factorization_matches_g_of_z() -> None:
    # G(z) on the unit circle equals A(w) G_mp(w) at w = p (z - 1)/(z + 1).
    m = buck_converter()
    z = np.exp(1j * np.linspace(0.01, 3.0, 50))
    zi = 1 / z
    g = m.k * (m.c[0] * zi + m.c[1] * zi**2) / (m.d[0] + m.d[1] * zi + m.d[2] * zi**2)
    w = m.p * (z - 1) / (z + 1)
    a_w = (m.p - w) / (m.p + w)
    gmp = m.k * (w + m.p) * (m.b_w[0] * w + m.b_w[1]) / (m.a_w[0] * w**2 + m.a_w[1] * w + m.a_w[2])
    np.testing.assert_allclose(a_w * gmp, g, rtol=1e-12)
    np.testing.assert_allclose(a_w, zi, rtol=1e-12)


def test_sampled_step_matches_ode_integration() -> None:
    m = buck_converter()
    x0 = np.array([0.1, 5.0])
    d = 0.37
    t1, t2 = m.params.T * (1 - d) / 2, m.params.T * (1 + d) / 2
    vg = m.params.V_g

    def rhs(u: float):
        return lambda t, x: m.A @ x + m.B[:, 0] * vg * u

    x = x0
    for a, b, u in ((0.0, t1, 0.0), (t1, t2, 1.0), (t2, m.params.T, 0.0)):
        x = scipy.integrate.solve_ivp(rhs(u), (a, b), x, rtol=1e-12, atol=1e-14).y[:, -1]
    np.testing.assert_allclose(m.sampled_step(x0, d), x, rtol=1e-9)
    # vectorized form agrees with the scalar one
    xs = m.sampled_step(np.tile(x0[:, None], 3), np.array([0.0, d, 1.0]))
    np.testing.assert_allclose(xs[:, 1], x, rtol=1e-9)
    np.testing.assert_allclose(xs[:, 0], m.Phi @ x0, rtol=1e-13)


@pytest.mark.parametrize(
    ("kw", "name"), [({"R_L": -1.0}, "R_L"), ({"L": 0.0}, "L"), ({"V_g": float("nan")}, "V_g")]
)
def test_bad_model_arguments(kw: dict[str, float], name: str) -> None:
    with pytest.raises(ValueError, match=name):
        buck_converter(**kw)


def test_bad_duty() -> None:
    with pytest.raises(ValueError, match="duty"):
        buck_converter().sampled_step(np.zeros(2), 1.5)
