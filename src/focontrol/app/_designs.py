"""What the designer page computes, with no user interface in it.

A :class:`Design` is a plant string, a controller structure and its
parameters; :func:`evaluate` turns it into everything the page shows (exact
margins, M_s, the stability verdict, Bode, Nichols, set-point and load
responses) by calling the public library only, and the ``export_*``
functions write the design as JSON, a Python snippet or C code. Keeping this
apart from :mod:`focontrol.app._page` lets the numbers be tested without a
browser, and guarantees the page shows exactly what the library computes.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._typing import FloatArray

__all__ = [
    "BOOK_PLANTS",
    "STRUCTURES",
    "TUNERS",
    "Design",
    "DesignReport",
    "Tuner",
    "design_from_json",
    "evaluate",
    "export_c",
    "export_json",
    "export_python",
    "parse_plant",
    "tune",
]

#: plants of the book offered in the page's menu: label -> model string
BOOK_PLANTS: dict[str, str] = {
    "Book §2.3 Example: 1/(0.8s^2.2+0.5s^0.9+1)": "1/(0.8s^2.2+0.5s^0.9+1)",
    "Book Ch. 5 FOPDT: exp(-0.5s)/(2s+1)": "exp(-0.5s)/(2s+1)",
    "Book Ch. 5 lag-dominant: exp(-s)/(s+1)^3": "exp(-s)/(s+1)^3",
    "Book §13.4 Example 21: 1/(s+1)^5": "1/(s+1)^5",
    "Book §16.3 laboratory canal: 0.6 exp(-2.6s)/((1+10s)(1+s))": (
        "0.6*exp(-2.6s)/((1+10s)*(1+s))"
    ),
    "FO plant 1/(s^1.5+0.6s^0.5+1)": "1/(s^1.5+0.6s^0.5+1)",
}

#: controller structures: name -> (constructor name, parameter names)
STRUCTURES: dict[str, tuple[str, tuple[str, ...]]] = {
    "PI^lam D^mu": ("fopid", ("Kp", "Ki", "Kd", "lam", "mu")),
    "PI^lam": ("fopi", ("Kp", "Ki", "lam")),
    "FPI (Kp s + Ki)/s^lam": ("fpi", ("Kp", "Ki", "lam")),
    "PD^mu": ("fopd", ("Kp", "Kd", "mu")),
}

#: slider ranges per parameter (the sliders also accept typed values outside)
PARAM_RANGES: dict[str, tuple[float, float, float]] = {
    "Kp": (0.0, 10.0, 1.0),
    "Ki": (0.0, 10.0, 0.5),
    "Kd": (0.0, 10.0, 0.2),
    "lam": (0.05, 2.0, 1.0),
    "mu": (0.05, 2.0, 1.0),
}


@dataclass(frozen=True)
class Design:
    """One design: a plant, a controller structure and its parameters.

    Attributes
    ----------
    plant : str
        Model string of the plant (any string :func:`focontrol.fotf` parses).
    structure : str
        A key of :data:`STRUCTURES`.
    params : dict of str to float
        The structure's parameters, keyed as its constructor's arguments.
    label : str
        Name shown in legends and the comparison table.
    """

    plant: str
    structure: str = "PI^lam D^mu"
    params: dict[str, float] = field(default_factory=dict)
    label: str = "design"

    def __post_init__(self) -> None:
        if self.structure not in STRUCTURES:
            raise ValueError(
                f"structure must be one of {sorted(STRUCTURES)}, got {self.structure!r}"
            )
        names = STRUCTURES[self.structure][1]
        missing = [n for n in names if n not in self.params]
        if missing:
            raise ValueError(f"params of {self.structure!r} must include {missing}")
        for name in names:
            v = self.params[name]
            if not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"parameter {name} must be a finite number, got {v!r}")

    def controller(self) -> Any:
        """The controller as an FOTF."""
        from .. import design

        ctor, names = STRUCTURES[self.structure]
        return getattr(design, ctor)(*(float(self.params[n]) for n in names))

    def plant_model(self) -> Any:
        """The plant as an FOTF."""
        return parse_plant(self.plant)


@dataclass(frozen=True)
class DesignReport:
    """Everything the page shows for one design (all from the library).

    Attributes
    ----------
    gm, pm, wcg, wcp : float
        :func:`focontrol.margin` of the loop L = C G (gm as a ratio, pm in
        degrees, phase- and gain-crossover frequencies in rad/s).
    gm_db : float
        20 log10 gm.
    ms : float
        Maximum sensitivity sup |1/(1 + L(j w))|.
    stable : bool
        Verdict of :func:`focontrol.stability` on the closed loop.
    stability_message : str
        The report's explanation, with the method used.
    omega : numpy.ndarray
        Frequency grid (rad/s) of the Bode and Nichols data.
    mag_db, phase_deg : numpy.ndarray
        Loop magnitude in dB and exact continuous phase in degrees.
    t : numpy.ndarray
        Time grid of the responses.
    y_step : numpy.ndarray
        Set-point step response of T = L/(1 + L); ``t``, ``y_step`` and
        ``y_load`` are empty when the closed loop is not stable.
    y_load : numpy.ndarray
        Response to a unit load step at the plant input, G/(1 + L).
    """

    gm: float
    pm: float
    wcg: float
    wcp: float
    gm_db: float
    ms: float
    stable: bool
    stability_message: str
    omega: FloatArray
    mag_db: FloatArray
    phase_deg: FloatArray
    t: FloatArray
    y_step: FloatArray
    y_load: FloatArray

    def metrics(self) -> dict[str, float | bool | str]:
        """The scalar results, for the comparison table and the JSON export."""
        return {
            "gm": self.gm,
            "gm_db": self.gm_db,
            "pm": self.pm,
            "wcg": self.wcg,
            "wcp": self.wcp,
            "ms": self.ms,
            "stable": self.stable,
        }


def parse_plant(text: str) -> Any:
    """Parse a plant string; a clear ValueError if it is not a model.

    Parameters
    ----------
    text : str
        Model string such as ``"exp(-0.5s)/(2s+1)"``.

    Returns
    -------
    FOTF
        The parsed model.

    Raises
    ------
    ValueError
        If the string does not parse, with the parser's reason.
    """
    from ..lti import fotf

    if not isinstance(text, str) or not text.strip():
        raise ValueError("plant must be a model string such as 'exp(-0.5s)/(2s+1)', got ''")
    try:
        return fotf(text)
    except (ValueError, TypeError, ZeroDivisionError) as exc:
        raise ValueError(f"plant {text!r} is not a model: {exc}") from exc


def _continuous_phase(loop: Any, omega: FloatArray) -> FloatArray:
    """Exact principal-branch phase in degrees, continuous in omega (Book §2.3.3)."""
    from ..analysis.frequency import _exact_phase

    return np.asarray(np.degrees(_exact_phase(loop, omega)), dtype=float)


def _response_horizon(wcp: float, wcg: float) -> float:
    """A time horizon that shows the closed loop settle: ~ 40 / crossover."""
    w = wcp if math.isfinite(wcp) and wcp > 0 else (wcg if math.isfinite(wcg) else 1.0)
    return float(min(max(40.0 / max(w, 1e-6), 1.0), 1e4))


def evaluate(design: Design, *, omega_num: int = 400) -> DesignReport:
    """Margins, M_s, stability and responses of a design (Book §2.3, Ch. 4-7).

    Parameters
    ----------
    design : Design
        The design to evaluate.
    omega_num : int, optional
        Number of frequencies of the Bode/Nichols data (default 400).

    Returns
    -------
    DesignReport
        All quantities shown on the page.

    Raises
    ------
    ValueError
        If the plant string does not parse.

    References
    ----------
    Book §2.3.2 (stability), §2.3.3 (frequency and time responses), Ch. 4
    (M_s and margins as design specifications).
    """
    from ..analysis import hinfnorm, margin, stability, step_response
    from ..lti import feedback

    G = design.plant_model()
    C = design.controller()
    L = C * G
    gm, pm, wcg, wcp = (float(v) for v in margin(L))
    report = stability(feedback(L))
    S = feedback(1.0, L)
    ms = float(hinfnorm(S)[0]) if report.stable else math.inf
    finite = [w for w in (wcg, wcp) if math.isfinite(w) and w > 0]
    wmid = float(np.sqrt(np.prod(finite) ** (1.0 / len(finite)))) if finite else 1.0
    omega = np.logspace(np.log10(wmid) - 3, np.log10(wmid) + 2.5, omega_num)
    h = np.asarray(L.frequency_response(omega))
    with np.errstate(divide="ignore"):
        mag_db = 20.0 * np.log10(np.abs(h))
    phase = _continuous_phase(L, omega)
    horizon = _response_horizon(wcp, wcg)
    t = np.linspace(0.0, horizon, 1001)
    if report.stable:
        y_step = np.asarray(step_response(feedback(L), t).outputs, dtype=float)
        y_load = np.asarray(step_response(feedback(G, C), t).outputs, dtype=float)
    else:  # an unstable loop has no response to show (never a NaN curve)
        t = y_step = y_load = np.empty(0)
    return DesignReport(
        gm=gm, pm=pm, wcg=wcg, wcp=wcp,
        gm_db=20.0 * math.log10(gm) if gm > 0 and math.isfinite(gm) else math.inf,
        ms=ms, stable=bool(report.stable), stability_message=report.message,
        omega=omega, mag_db=mag_db, phase_deg=phase, t=t, y_step=y_step, y_load=y_load,
    )


@dataclass(frozen=True)
class Tuner:
    """A tuning method offered on the page.

    Attributes
    ----------
    name : str
        Label in the menu.
    structure : str
        The structure (key of :data:`STRUCTURES`) whose parameters it returns.
    specs : tuple of str
        Names of the specifications it asks for (``"wc"``, ``"pm"``, ``"ms"``).
    run : callable
        ``run(plant, specs, callback)`` returning a TuningResult.
    slow : bool
        True if it optimizes by simulation (the page shows progress).
    """

    name: str
    structure: str
    specs: tuple[str, ...]
    run: Callable[[Any, dict[str, float], Any], Any]
    slow: bool = False


def _tune_fmigo(plant: Any, specs: dict[str, float], callback: Any) -> Any:
    from ..design import tune_fmigo

    return tune_fmigo(plant, specs.get("ms", 1.4))


def _tune_specs(plant: Any, specs: dict[str, float], callback: Any) -> Any:
    from ..design import tune_fopid_specs

    return tune_fopid_specs(plant, specs["wc"], specs["pm"])


def _tune_fpi(plant: Any, specs: dict[str, float], callback: Any) -> Any:
    from ..design import tune_fopi_margins

    return tune_fopi_margins(plant, specs["wc"], specs["pm"], structure="fpi")


def _tune_itae(plant: Any, specs: dict[str, float], callback: Any) -> Any:
    from ..design import tune_optimal

    return tune_optimal(plant, "fopid", "itae", maxfev=400, callback=callback)


#: tuning methods offered on the page, by menu label
TUNERS: dict[str, Tuner] = {
    t.name: t
    for t in (
        Tuner("F-MIGO PI^lam (Ch. 5)", "PI^lam", ("ms",), _tune_fmigo),
        Tuner("five specifications (Ch. 7)", "PI^lam D^mu", ("wc", "pm"), _tune_specs),
        Tuner("FPI from wc and pm (§16.4)", "FPI (Kp s + Ki)/s^lam", ("wc", "pm"), _tune_fpi),
        Tuner("ITAE-optimal FOPID (§13.4)", "PI^lam D^mu", (), _tune_itae, slow=True),
    )
}


def tune(
    tuner: str, plant: str, specs: dict[str, float], callback: Any = None
) -> tuple[Design | None, str]:
    """Run a tuning method on a plant string.

    Parameters
    ----------
    tuner : str
        A key of :data:`TUNERS`.
    plant : str
        Plant model string.
    specs : dict of str to float
        The tuner's specifications (``wc`` rad/s, ``pm`` degrees, ``ms``).
    callback : callable, optional
        Progress callback of the slow (simulation-based) tuners.

    Returns
    -------
    design : Design or None
        The tuned design, or None if the tuning failed.
    message : str
        The tuning result's message.

    Raises
    ------
    ValueError
        If the tuner is unknown or the plant string does not parse.

    References
    ----------
    Book Ch. 5 (F-MIGO), Ch. 7 (five specifications), §13.4 (optimal
    design), §16.4 (FPI from margins).
    """
    if tuner not in TUNERS:
        raise ValueError(f"tuner must be one of {sorted(TUNERS)}, got {tuner!r}")
    t = TUNERS[tuner]
    res = t.run(parse_plant(plant), specs, callback)
    names = STRUCTURES[t.structure][1]
    params = {n: float(res.params[n]) for n in names if n in res.params}
    if not res.success or len(params) != len(names) or not all(
        math.isfinite(v) for v in params.values()
    ):
        return None, str(res.message)
    return Design(plant, t.structure, params, label=tuner), str(res.message)


def export_json(design: Design, report: DesignReport | None = None) -> str:
    """The design (and its re-measured metrics) as JSON text.

    Parameters
    ----------
    design : Design
        The design.
    report : DesignReport, optional
        Its evaluation; its metrics are included when given.

    Returns
    -------
    str
        JSON text that :func:`design_from_json` reads back.

    References
    ----------
    Book Ch. 4 (the FOPID parameters).
    """
    data: dict[str, Any] = {
        "focontrol_design": 1,
        "plant": design.plant,
        "structure": design.structure,
        "constructor": STRUCTURES[design.structure][0],
        "params": dict(design.params),
        "label": design.label,
        "controller": design.controller().to_dict(),
    }
    if report is not None:
        data["metrics"] = {
            k: (v if not isinstance(v, float) or math.isfinite(v) else str(v))
            for k, v in report.metrics().items()
        }
    return json.dumps(data, indent=2)


def design_from_json(text: str) -> Design:
    """Read a design written by :func:`export_json`.

    Parameters
    ----------
    text : str
        JSON text.

    Returns
    -------
    Design
        The design.

    Raises
    ------
    ValueError
        If the text is not a focontrol design.

    References
    ----------
    Book Ch. 4.
    """
    try:
        data = json.loads(text)
        return Design(
            str(data["plant"]), str(data["structure"]),
            {k: float(v) for k, v in data["params"].items()}, str(data.get("label", "design")),
        )
    except (KeyError, TypeError, AttributeError, json.JSONDecodeError) as exc:
        raise ValueError(f"not a focontrol design: {exc}") from exc


def export_python(design: Design) -> str:
    """A Python script that rebuilds and checks the design.

    Parameters
    ----------
    design : Design
        The design.

    Returns
    -------
    str
        Source code using the public focontrol API.

    References
    ----------
    Book Ch. 4.
    """
    ctor, names = STRUCTURES[design.structure]
    args = ", ".join(f"{n}={design.params[n]!r}" for n in names)
    return (
        '"""Design exported from the focontrol designer."""\n'
        "import focontrol as foc\n\n"
        f"G = foc.fotf({design.plant!r})\n"
        f"C = foc.{ctor}({args})\n"
        "L = C * G\n"
        "gm, pm, wcg, wcp = foc.margin(L)\n"
        "print(f'gain margin {gm:.4g}, phase margin {pm:.4g} deg')\n"
        "print(foc.stability(foc.feedback(L)).message)\n"
        "r = foc.step_response(foc.feedback(L))\n"
    )


def _stream_gains(design: Design) -> tuple[float, float, float, float, float]:
    """(Kp, Ki, Kd, lam, mu) of the parallel PI^lam D^mu equal to the design.

    PI^lam is Kd = 0, PD^mu is Ki = 0, and the FPI (Kp s + Ki)/s^lam is
    Ki s^-lam + Kp s^(1-lam): for lam < 1 a D^(1-lam) term of gain Kp, for
    lam = 1 the PI. An FPI with lam > 1 has no such form.
    """
    p = design.params
    if design.structure == "PI^lam D^mu":
        return p["Kp"], p["Ki"], p["Kd"], p["lam"], p["mu"]
    if design.structure == "PI^lam":
        return p["Kp"], p["Ki"], 0.0, p["lam"], 1.0
    if design.structure == "PD^mu":
        return p["Kp"], 0.0, p["Kd"], 1.0, p["mu"]
    lam = p["lam"]
    if abs(lam - 1.0) < 1e-12:
        return p["Kp"], p["Ki"], 0.0, 1.0, 1.0
    if lam < 1.0:
        return 0.0, p["Ki"], p["Kp"], lam, 1.0 - lam
    raise ValueError(
        f"an FPI with lam = {lam:g} > 1 has a fractional integral Kp s^(1-lam) that the "
        "streaming PI^lam D^mu cannot realize; discretize it with focontrol.discretize"
    )


def export_c(design: Design, dt: float, name: str = "focontrol_controller") -> str:
    """C99 code of the design's controller discretized at step dt.

    Every structure is written as the parallel PI^lam D^mu of
    :class:`focontrol.realtime.FOPIDController` (the paper's
    sampling-time-scaling realization, memory min(1000 dt, 10 s)), whose
    generated C computes the same outputs as the Python controller.

    Parameters
    ----------
    design : Design
        The design.
    dt : float
        Sampling period in seconds, > 0.
    name : str, optional
        C identifier prefix.

    Returns
    -------
    str
        Header and source, concatenated.

    Raises
    ------
    ValueError
        If ``dt`` is not positive, or an FPI has lam > 1.

    References
    ----------
    Book §12.2; the paper eqs. (23), (33)-(34).
    """
    from ..codegen import to_c
    from ..realtime import FOPIDController

    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
    kp, ki, kd, lam, mu = _stream_gains(design)
    ctl = FOPIDController(kp, ki, kd, lam, mu, dt, memory=min(1000 * dt, 10.0))
    code = to_c(ctl, name)
    return f"{code.header}\n/* ---- {name}.c ---- */\n{code.source}"
