"""``focontrol analyze MODEL``: poles, stability, margins, norms and DC gain.

Calls :func:`focontrol.stability` (Matignon's test or the argument
principle, named in the output), :func:`focontrol.stability_margins` (MODEL
read as the loop L(s); crossovers by root finding on the exact response),
:func:`focontrol.hinfnorm`, :func:`focontrol.h2norm` and ``dcgain()``; with
``--plot DIR`` also writes the Bode, Nyquist, Nichols and step figures.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np

from ._args import add_command
from ._io import CLIError, emit, load_model, model_json
from ._progress import Progress

__all__ = ["add_parser", "analyze_model", "run"]

_FIGURES = ("bode", "nyquist", "nichols", "step")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``analyze``."""
    p = add_command(
        subparsers,
        "analyze",
        help="poles, stability verdict, margins, norms and DC gain of a model",
        description=(
            "Exact analysis of MODEL: poles on the principal sheet and the stability "
            "verdict with the test used (Matignon on the commensurate polynomial, or the "
            "argument principle for non-commensurate orders and delays); gain, phase and "
            "stability margins of MODEL as the loop L(s); H-infinity and H2 norms; DC gain."
        ),
        examples="""
            focontrol analyze "1/(0.8s^2.2+0.5s^0.9+1)"
            focontrol analyze "exp(-0.2s)/(s^1.5+0.8s^0.7+1)" --json
            focontrol analyze loop.json --plot figures/     # bode/nyquist/nichols/step .png
        """,
    )
    p.add_argument("model", metavar="MODEL")
    p.add_argument(
        "--plot", metavar="DIR", help="also write bode.png, nyquist.png, nichols.png, step.png"
    )
    p.set_defaults(func=run)
    return p


def _margins(model: Any) -> dict[str, Any]:
    from ..analysis import stability_margins

    gm, pm, sm, wpc, wgc, wms = stability_margins(model)
    gm_db = 20 * math.log10(gm) if gm > 0 and math.isfinite(gm) else math.inf
    return {"gm": gm, "gm_db": gm_db, "pm": pm, "sm": sm, "wcg": wpc, "wcp": wgc, "wms": wms}


def _norms(model: Any) -> dict[str, Any]:
    from ..analysis import h2norm, hinfnorm

    hinf, w_peak = hinfnorm(model)
    return {"hinf": hinf, "hinf_omega": w_peak, "h2": h2norm(model)}


def _dcgain(model: Any) -> Any:
    g = model.dcgain()
    arr = np.asarray(g)
    return float(arr) if arr.ndim == 0 and np.isrealobj(arr) else arr


def _section(fn: Any, model: Any) -> Any:
    """``fn(model)``, or ``{"error": message}`` where the quantity is not defined."""
    try:
        return fn(model)
    except ValueError as exc:
        return {"error": str(exc).splitlines()[0]}


def analyze_model(model: Any, bar: Progress | None = None) -> dict[str, Any]:
    """The analysis of a model as a dict (the JSON of ``analyze`` without figures).

    A quantity the library declines for this model (margins of a non-causal
    loop, norms of an improper one, ...) is ``{"error": message}``.
    """
    from ..analysis import stability

    def step(label: str) -> None:
        if bar is not None:
            bar.stage(label)
            bar.update()

    if bar is not None:
        bar.stage("stability")
    rep = stability(model)
    step("margins")
    margins = _section(_margins, model)
    step("norms")
    norms = _section(_norms, model)
    step("DC gain")
    out: dict[str, Any] = {
        "command": "analyze",
        "model": model_json(model),
        "stability": {
            "stable": bool(rep.stable),
            "marginal": bool(rep.marginal),
            "method": rep.method,
            "q": rep.q,
            "n_unstable": rep.n_unstable,
            "min_angle_margin": rep.min_angle_margin,
            "message": rep.message,
        },
        "poles": np.asarray(rep.poles),
        "margins": margins,
        "norms": norms,
        "dcgain": _section(_dcgain, model),
    }
    if rep.method == "matignon":
        out["lambda_roots"] = np.asarray(rep.roots)
    return out


def _write_figures(model: Any, folder: str, bar: Progress) -> list[str]:
    from .. import plot
    from ..analysis import step_response
    from .plots import save_figure, time_plot

    d = Path(folder)
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CLIError(f"--plot: cannot create {folder!r}: {exc.strerror or exc}") from exc
    makers = {
        "bode": lambda: plot.bode_plot(model, display_margins=True),
        "nyquist": lambda: plot.nyquist_plot(model),
        "nichols": lambda: plot.nichols_plot(model),
        "step": lambda: time_plot(step_response(model)),
    }
    paths = []
    for name in _FIGURES:
        bar.stage(f"{name} figure")
        path = str(d / f"{name}.png")
        save_figure(makers[name](), path)
        paths.append(path)
        bar.update()
    return paths


def _c(z: complex) -> str:
    if abs(z.imag) < 1e-12 * max(1.0, abs(z)):
        return f"{z.real:.6g}"
    return f"{z.real:.6g} {'+' if z.imag >= 0 else '-'} {abs(z.imag):.6g}j"


def _at(w: float, what: str) -> str:
    return f"at {w:.6g} rad/s" if math.isfinite(w) else f"(no {what})"


def _margin_lines(m: dict[str, Any]) -> list[str]:
    if "error" in m:
        return [f"margins    not defined: {m['error']}"]
    return [
        f"margins    gain {m['gm']:.6g} ({m['gm_db']:.4g} dB) {_at(m['wcg'], 'phase crossover')}; "
        f"phase {m['pm']:.6g} deg {_at(m['wcp'], 'gain crossover')}",
        f"           stability margin {m['sm']:.6g} {_at(m['wms'], 'minimum of |1 + L|')} "
        "(MODEL read as the loop L(s))",
    ]


def _text(res: dict[str, Any]) -> str:
    st, n, dc = res["stability"], res["norms"], res["dcgain"]
    verdict = "stable" if st["stable"] else ("marginally stable" if st["marginal"] else "UNSTABLE")
    if st["method"] == "not-defined":
        verdict = "not defined"
    how = st["method"] + (f", q = {st['q']:g}" if st["q"] is not None else "")
    poles = ", ".join(_c(complex(p)) for p in res["poles"]) or "none found"
    lines = [
        f"model      {res['model']['text']}",
        f"stability  {verdict} ({how})",
        f"           {st['message']}",
        f"poles      {poles}",
        *_margin_lines(res["margins"]),
        f"norms      not defined: {n['error']}"
        if "error" in n
        else f"norms      H-inf {n['hinf']:.6g} {_at(n['hinf_omega'], 'peak')}; H2 {n['h2']:.6g}",
        f"DC gain    {dc:.6g}" if isinstance(dc, float) else f"DC gain    {dc}",
    ]
    if res.get("figures"):
        lines.append("figures    " + ", ".join(res["figures"]))
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Analyze MODEL and print the result."""
    model = load_model(args.model)
    total = 4 + (len(_FIGURES) if args.plot else 0)
    with Progress(args, total=total, desc="analyze", unit="step", delay=0.5) as bar, bar.busy():
        res = analyze_model(model, bar)
        if args.plot:
            res["figures"] = _write_figures(model, args.plot, bar)
    if args.json:
        emit(res)
    else:
        print(_text(res))
    return 0
