"""Tests of focontrol.plot (Book §13.2.5 plots, §2.3.2.3 root locus)."""

from __future__ import annotations

import subprocess
import sys

import control as ct
import numpy as np
import pytest

import focontrol as foc

G = foc.fotf("1/(s^1.5+1)")
W = np.logspace(-2, 2, 200)


def test_bode_plot_draws_the_exact_response() -> None:
    cp = foc.bode_plot(G, W)
    assert isinstance(cp, ct.ControlPlot)
    mag_line = cp.lines[0, 0][0]
    x, y = mag_line.get_data()
    np.testing.assert_allclose(x, W)
    np.testing.assert_allclose(y, np.abs(G(1j * W)), rtol=1e-12)
    assert foc.analysis.bode_plot is foc.plot.bode_plot


def test_bode_plot_display_margins_uses_exact_margins() -> None:
    L = foc.fotf("exp(-0.2s)/(s^1.2+0.5s^0.6)")
    cp = foc.bode_plot(L, display_margins=True, plot_kwargs={"dB": True})
    _gm, pm, _wcg, wcp = foc.margin(L)
    title = cp.figure._suptitle.get_text()
    assert f"{pm:.4g}" in title and f"{wcp:.4g}" in title


def test_nyquist_and_nichols_plot() -> None:
    cp = foc.nyquist_plot(G, W)
    assert isinstance(cp, ct.ControlPlot)
    cp2 = foc.nichols_plot([G, ct.tf(1, [1, 1])], W, plot_kwargs={"grid": False})
    assert isinstance(cp2, ct.ControlPlot)


def test_root_locus_plot_both_planes() -> None:
    _fig, ax = foc.root_locus_plot(foc.fotf("1/(s-2s^0.5+1.25)"))
    assert len(ax.get_lines()) >= 3 and ax.get_xlabel() == "Re s"
    _fig2, ax2 = foc.root_locus_plot(foc.fotf("1/(s-2s^0.5+1.25)"), plane="lambda")
    assert "lambda" in ax2.get_title()


def test_root_locus_plot_rejects_plane() -> None:
    with pytest.raises(ValueError, match="plane must be one of 'lambda', 's'"):
        foc.root_locus_plot(G, plane="z")


def test_bode_plot_rejects_plot_kwargs() -> None:
    with pytest.raises(TypeError, match="plot_kwargs must be a dict"):
        foc.bode_plot(G, W, plot_kwargs=["dB"])  # type: ignore[arg-type]


def test_import_plot_is_light() -> None:
    """focontrol.plot imports neither matplotlib nor control until a plot is drawn."""
    code = (
        "import sys, focontrol.plot;"
        "print(','.join(m for m in ('matplotlib', 'control') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


# ---------------------------------------------------- issue 10 items 13 and 14
PHASE_CASES = [
    # model, closed-form phase in degrees (principal branch, continuous, anchored at w -> 0)
    ("s^0.5", lambda w: np.full_like(w, 45.0)),
    ("1/s^1.5", lambda w: np.full_like(w, -135.0)),
    (
        "1/(s^1.5+1)",
        lambda w: (
            -np.degrees(
                np.arctan2(np.sin(0.75 * np.pi) * w**1.5, 1 + np.cos(0.75 * np.pi) * w**1.5)
            )
        ),
    ),
    ("exp(-2s)/(s+1)", lambda w: -np.degrees(np.arctan(w) + 2 * w)),
    (
        "(s^2+0.1s+1)/(s^0.5+1)^3",
        lambda w: np.degrees(
            np.unwrap(np.angle(1 - w**2 + 0.1j * w))
            - 3 * np.arctan2(np.sqrt(w) * np.sin(np.pi / 4), 1 + np.sqrt(w) * np.cos(np.pi / 4))
        ),
    ),
]


@pytest.mark.parametrize(("text", "ref"), PHASE_CASES, ids=[c[0] for c in PHASE_CASES])
def test_bode_phase_is_the_exact_anchored_phase(text: str, ref: object) -> None:
    """s^0.5 is drawn at +45 deg (python-control's own unwrapping gave -315)."""
    import matplotlib.pyplot as plt

    w = np.logspace(-3, 2, 150)
    cp = foc.bode_plot(text, w)
    x, y = cp.lines[1, 0][0].get_data()
    np.testing.assert_allclose(x, w)
    np.testing.assert_allclose(y, ref(w), atol=1e-9)  # type: ignore[operator]
    cp = foc.bode_plot(text, w, plot_kwargs={"deg": False})
    np.testing.assert_allclose(
        cp.lines[1, 0][0].get_ydata(),
        np.radians(ref(w)),
        atol=1e-11,  # type: ignore[operator]
    )
    # the Nichols chart uses the same phase
    cp = foc.nichols_plot(text, w, plot_kwargs={"grid": False})
    np.testing.assert_allclose(cp.lines[0][0].get_xdata(), ref(w), atol=1e-9)  # type: ignore[operator]
    plt.close("all")


def test_bode_phase_of_a_list_and_python_control_options() -> None:
    import matplotlib.pyplot as plt

    w = np.logspace(-2, 2, 50)
    cp = foc.bode_plot(["s^0.5", "1/s^1.5"], w)
    ys = [ln.get_ydata() for ln in cp.lines[1, 0]]
    np.testing.assert_allclose(ys[0], 45.0, atol=1e-12)
    np.testing.assert_allclose(ys[1], -135.0, atol=1e-12)
    # wrap_phase asks for python-control's convention: left as python-control draws it
    cp = foc.bode_plot("s^0.5", w, plot_kwargs={"wrap_phase": True})
    np.testing.assert_allclose(cp.lines[1, 0][0].get_ydata(), 45.0, atol=1e-12)
    plt.close("all")


NYQ = ["1/(s^1.5+1)", "exp(-1s)/(s^0.5+1)", "2/s^1.5", "(s+1)/s^0.5", "5exp(-1s)/(s^0.5+1)"]


@pytest.mark.parametrize("text", NYQ)
def test_nyquist_plot_no_spurious_encirclement_warning(text: str) -> None:
    """python-control warned 'non-integer encirclements' on every FO curve."""
    import warnings

    import matplotlib.pyplot as plt

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        cp = foc.nyquist_plot(text)
    assert cp.lines[0][0][0].get_label() == repr(foc.fotf(text))
    plt.close("all")


@pytest.mark.parametrize(
    ("sys", "count"),
    [
        (ct.tf(10, [1, 3, 3, 1]), 2),  # closed loop s^3+3s^2+3s+11: 2 RHP poles
        (ct.tf([1, 2], [1, -1]), -1),  # one open-loop RHP pole, stable closed loop
        (ct.tf(1, [1, 2, 1]), 0),
        ("1/(s^1.5+1)", 0),
        ("4/(s^2.5+s^1.5+1)", None),  # decided below by the closed-loop test
    ],
)
def test_nyquist_count_is_the_argument_principle(sys: object, count: int | None) -> None:
    from focontrol.plot._freq import _nyquist_responses

    r = _nyquist_responses(sys, None, None, 1000)[0]
    if isinstance(sys, ct.TransferFunction):
        assert r.count == ct.nyquist_response(sys).count == count
    else:
        g = foc.fotf(sys)
        z = foc.stability(foc.feedback(g)).n_unstable
        p = foc.stability(g).n_unstable
        assert r.count == z - p
        if count is not None:
            assert r.count == count
    np.testing.assert_allclose(r.response, foc.frequency_response(sys, r.contour.imag).frdata[0, 0])


def test_frequency_response_labels_are_model_strings() -> None:
    """Legends and FRD sysname show the model string, not sys[0]."""
    import matplotlib.pyplot as plt

    frd = foc.frequency_response("1/(s^0.5+1)", W)
    assert frd.sysname == "1/(s^0.5 + 1)"
    named = ct.tf(1, [1, 1], name="plant")
    assert foc.frequency_response(named, W).sysname == "plant"
    assert foc.frequency_response(G, W, name="G").sysname == "G"
    cp = foc.bode_plot([G, "s^0.5", named], W)
    assert [ln.get_label() for ln in cp.lines[0, 0]] == [repr(G), "s^0.5", "plant"]
    cp = foc.nichols_plot([G, "s^0.5"], W, plot_kwargs={"grid": False})
    assert [ln[0].get_label() for ln in cp.lines] == [repr(G), "s^0.5"]
    plt.close("all")
