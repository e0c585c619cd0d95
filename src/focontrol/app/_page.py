"""The designer page: Panel widgets and Bokeh figures around :mod:`._designs`.

Every number on the page comes from :func:`focontrol.app._designs.evaluate`
(the library's exact margins, M_s and stability verdict). Evaluations and
tuning runs execute in a worker thread while the page stays responsive; a
progress bar shows while they run, and a newer request supersedes an older
one. A model string that does not parse shows an inline error and keeps the
previous design on screen.
"""

from __future__ import annotations

import asyncio
import io
import math
from typing import Any

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Range1d
from bokeh.plotting import figure

from ._designs import (
    BOOK_PLANTS,
    PARAM_RANGES,
    STRUCTURES,
    TUNERS,
    Design,
    DesignReport,
    evaluate,
    export_c,
    export_json,
    export_python,
)

__all__ = ["DesignerPage", "create_page"]

#: colours of the current design and the (up to three) compared ones
_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd")
_MAX_COMPARED = 3
_M_CONTOURS_DB = (0.5, 1.0, 3.0, 6.0)


def _fmt(v: float, unit: str = "") -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if math.isnan(v):
        return "none"  # e.g. no phase crossover
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return f"{v:.4g}{unit}"


def _num(widget: Any) -> float:
    """The widget's value as a float (an empty box reads as NaN, rejected later)."""
    v = widget.value
    return float(v) if v is not None else math.nan


def _text(widget: Any) -> str:
    return str(widget.value or "").strip()


def _nichols_contour(m_db: float) -> tuple[np.ndarray, np.ndarray]:
    """Phase (deg) and gain (dB) of the loop on the contour |L/(1+L)| = M."""
    m = 10.0 ** (m_db / 20.0)
    th = np.linspace(-np.pi + 1e-3, np.pi - 1e-3, 721)
    T = m * np.exp(1j * th)
    with np.errstate(divide="ignore", invalid="ignore"):
        L = T / (1.0 - T)
    ph = np.degrees(np.angle(L))
    ph = np.where(ph > 0, ph - 360.0, ph)
    keep = np.abs(L) > 1e-6
    return ph[keep], 20.0 * np.log10(np.abs(L[keep]))


class DesignerPage:
    """State, widgets and callbacks of one browser session's designer."""

    def __init__(self) -> None:
        first = next(iter(BOOK_PLANTS.values()))
        self.design = Design(first, "PI^lam D^mu",
                             {"Kp": 1.2, "Ki": 1.0, "Kd": 1.0, "lam": 0.9, "mu": 1.0}, "current")
        self.report: DesignReport | None = None
        self.compared: list[tuple[Design, DesignReport]] = []
        self._generation = 0

        self.case = pn.widgets.Select(label="Book case", options=list(BOOK_PLANTS), width=330)
        self.plant = pn.widgets.TextInput(label="Plant G(s)", value=first, width=330,
                                          css_classes=["fc-plant"])
        self.structure = pn.widgets.Select(label="Controller structure", options=list(STRUCTURES),
                                           value=self.design.structure, width=330)
        self.sliders = {
            name: pn.widgets.EditableFloatSlider(
                label=name, start=lo, end=hi, step=0.01, value=self.design.params.get(name, dflt),
                width=330, css_classes=[f"fc-param-{name}"],
            )
            for name, (lo, hi, dflt) in PARAM_RANGES.items()
        }
        self.tuner = pn.widgets.Select(label="Tuning method", options=list(TUNERS), width=330)
        self.spec_wc = pn.widgets.FloatInput(label="wc (rad/s)", value=1.0, start=1e-6, width=105)
        self.spec_pm = pn.widgets.FloatInput(label="pm (deg)", value=60.0, start=1.0, end=179.0,
                                             width=105)
        self.spec_ms = pn.widgets.FloatInput(label="Ms", value=1.4, start=1.05, width=105)
        self.tune_button = pn.widgets.Button(label="Tune", color="primary", width=330,
                                             css_classes=["fc-tune"])
        self.compare_button = pn.widgets.Button(label="Add to comparison", width=160,
                                                css_classes=["fc-compare"])
        self.clear_button = pn.widgets.Button(label="Clear comparison", width=160)
        self.dt = pn.widgets.FloatInput(label="C code: dt (s)", value=0.01, start=1e-6, width=330)
        self.progress = pn.indicators.Progress(active=False, visible=False, width=330,
                                               css_classes=["fc-progress"])
        self.status = pn.pane.Markdown("", width=330, css_classes=["fc-status"])
        self.error = pn.pane.Alert("", alert_type="danger", visible=False, width=330,
                                   css_classes=["fc-error"])
        self.metrics = pn.pane.HTML("", css_classes=["fc-metrics"], sizing_mode="stretch_width")
        self.downloads = pn.Row(
            pn.widgets.FileDownload(callback=self._json_file, filename="design.json",
                                    label="JSON", color="success", width=100,
                                    css_classes=["fc-export-json"]),
            pn.widgets.FileDownload(callback=self._python_file, filename="design.py",
                                    label="Python", width=100, css_classes=["fc-export-py"]),
            pn.widgets.FileDownload(callback=self._c_file, filename="controller.c",
                                    label="C code", width=100, css_classes=["fc-export-c"]),
        )
        self._build_figures()
        self._show_structure()

        self.case.param.watch(self._on_case, "value")
        self.plant.param.watch(self._on_change, "value")
        self.structure.param.watch(self._on_structure, "value")
        for s in self.sliders.values():
            s.param.watch(self._on_change, "value_throttled")
            s.param.watch(self._on_typed, "value")
        self.tuner.param.watch(self._on_tuner, "value")
        self.tune_button.on_click(self._on_tune)
        self.compare_button.on_click(self._on_compare)
        self.clear_button.on_click(self._on_clear)
        self._on_tuner()

    # ------------------------------------------------------------------ layout
    def _build_figures(self) -> None:
        tools = "pan,wheel_zoom,box_zoom,reset,save"
        self.src = [ColumnDataSource(data={"w": [], "mag": [], "ph": [], "t": [], "y": [],
                                           "yl": []}) for _ in _COLOURS]
        self.f_mag = figure(height=220, sizing_mode="stretch_width", x_axis_type="log",
                            title="Bode: |L(jw)| (dB)", tools=tools)
        self.f_ph = figure(height=220, sizing_mode="stretch_width", x_axis_type="log",
                           x_range=self.f_mag.x_range, title="Bode: arg L(jw) (deg)", tools=tools)
        self.f_nic = figure(height=440, sizing_mode="stretch_width",
                            title="Nichols chart with M contours", tools=tools,
                            x_axis_label="phase (deg)", y_axis_label="gain (dB)")
        self.f_step = figure(height=260, sizing_mode="stretch_width", title="Set-point step",
                             tools=tools, x_axis_label="t (s)")
        self.f_load = figure(height=260, sizing_mode="stretch_width",
                             title="Load step at the plant input", tools=tools,
                             x_axis_label="t (s)")
        for m_db in _M_CONTOURS_DB:
            ph, g = _nichols_contour(m_db)
            self.f_nic.line(ph, g, color="#aaaaaa", line_dash="dashed",
                            legend_label="M contours 0.5/1/3/6 dB")
        self.f_nic.scatter([-180.0], [0.0], marker="cross", size=14, color="black")
        self.f_nic.x_range = Range1d(start=-360.0, end=0.0)
        self.f_nic.y_range = Range1d(start=-40.0, end=40.0)
        for i, (src, colour) in enumerate(zip(self.src, _COLOURS, strict=True)):
            label = "current" if i == 0 else f"compared {i}"
            width = 2.5 if i == 0 else 1.5
            self.f_mag.line("w", "mag", source=src, color=colour, line_width=width,
                            legend_label=label)
            self.f_ph.line("w", "ph", source=src, color=colour, line_width=width)
            self.f_nic.line("ph", "mag", source=src, color=colour, line_width=width)
            self.f_step.line("t", "y", source=src, color=colour, line_width=width,
                             legend_label=label)
            self.f_load.line("t", "yl", source=src, color=colour, line_width=width)
        for f in (self.f_mag, self.f_step, self.f_nic):
            f.legend.location = "top_right"
            f.legend.click_policy = "hide"

    def view(self) -> Any:
        """The page layout."""
        sidebar = [
            pn.pane.Markdown("### Plant"), self.case, self.plant, self.error,
            pn.pane.Markdown("### Controller"), self.structure, *self.sliders.values(),
            pn.pane.Markdown("### Tuning"), self.tuner,
            pn.Row(self.spec_wc, self.spec_pm, self.spec_ms), self.tune_button,
            self.progress, self.status,
            pn.pane.Markdown("### Compare and export"),
            pn.Row(self.compare_button, self.clear_button), self.dt, self.downloads,
        ]
        main = [
            self.metrics,
            pn.Row(pn.Column(pn.pane.Bokeh(self.f_mag), pn.pane.Bokeh(self.f_ph),
                             sizing_mode="stretch_width"),
                   pn.pane.Bokeh(self.f_nic), sizing_mode="stretch_width"),
            pn.Row(pn.pane.Bokeh(self.f_step), pn.pane.Bokeh(self.f_load),
                   sizing_mode="stretch_width"),
        ]
        return pn.template.BootstrapTemplate(
            title="focontrol FOPID designer", sidebar=sidebar, main=main, sidebar_width=370,
        )

    # --------------------------------------------------------------- callbacks
    def _show_structure(self) -> None:
        names = STRUCTURES[self.structure.value][1]
        for name, s in self.sliders.items():
            s.visible = name in names

    def _on_case(self, event: Any) -> None:
        self.plant.value = BOOK_PLANTS[event.new]

    def _on_structure(self, event: Any) -> None:
        self._show_structure()
        self._on_change(event)

    def _on_typed(self, event: Any) -> None:
        # a value typed in the box (not a drag) has no throttled event
        if event.obj.value_throttled != event.new:
            self._on_change(event)

    def _on_tuner(self, *_: Any) -> None:
        specs = TUNERS[self.tuner.value].specs
        self.spec_wc.visible = "wc" in specs
        self.spec_pm.visible = "pm" in specs
        self.spec_ms.visible = "ms" in specs

    def _current_design(self) -> Design:
        names = STRUCTURES[self.structure.value][1]
        params = {n: _num(self.sliders[n]) for n in names}
        return Design(_text(self.plant), str(self.structure.value), params, "current")

    def _on_change(self, *_: Any) -> None:
        try:
            design = self._current_design()
            design.plant_model()
        except ValueError as exc:
            self._show_error(str(exc))
            return

        async def run() -> None:
            await self._evaluate_and_show(design)

        pn.state.execute(run)

    def _show_error(self, text: str) -> None:
        self.error.object = text
        self.error.visible = True

    def _busy(self, on: bool, text: str = "") -> None:
        self.progress.visible = on
        self.progress.active = on
        if on:
            self.progress.value = -1
        self.status.object = text

    async def _evaluate_and_show(self, design: Design) -> None:
        self._generation += 1
        gen = self._generation
        self._busy(True, "computing ...")
        try:
            report = await asyncio.to_thread(evaluate, design)
        except (ValueError, ArithmeticError) as exc:
            if gen == self._generation:
                self._busy(False)
                self._show_error(f"cannot evaluate this design: {exc}")
            return
        if gen != self._generation:  # a newer request superseded this one
            return
        self.design, self.report = design, report
        self.error.visible = False
        self._busy(False)
        self._redraw()

    def _on_tune(self, *_: Any) -> None:
        try:
            self._current_design().plant_model()
        except ValueError as exc:
            self._show_error(str(exc))
            return
        pn.state.execute(self._tune)

    async def _tune(self) -> None:
        from ._designs import tune

        tuner = TUNERS[self.tuner.value]
        specs = {"wc": _num(self.spec_wc), "pm": _num(self.spec_pm), "ms": _num(self.spec_ms)}
        state = {"nfev": 0}

        def callback(progress: Any) -> None:
            state["nfev"] = int(progress.nfev)

        self._busy(True, f"tuning with {tuner.name} ...")
        self.tune_button.disabled = True
        task = asyncio.ensure_future(
            asyncio.to_thread(tune, tuner.name, _text(self.plant), specs, callback)
        )
        while not task.done():
            await asyncio.sleep(0.2)
            if tuner.slow:
                self.status.object = f"tuning with {tuner.name}: {state['nfev']} simulations"
        self.tune_button.disabled = False
        try:
            design, message = task.result()
        except (ValueError, ArithmeticError) as exc:
            self._busy(False)
            self._show_error(f"tuning failed: {exc}")
            return
        if design is None:
            self._busy(False)
            self._show_error(f"tuning failed: {message}")
            return
        self.structure.param.update(value=design.structure)
        self._show_structure()
        for name, value in design.params.items():
            self.sliders[name].param.update(value=value)
        await self._evaluate_and_show(design)
        self.status.object = f"tuned: {message}"

    def _on_compare(self, *_: Any) -> None:
        if self.report is None:
            return
        label = f"{self.design.structure} " + ", ".join(
            f"{k}={v:.3g}" for k, v in self.design.params.items())
        entry = (Design(self.design.plant, self.design.structure, dict(self.design.params),
                        label), self.report)
        self.compared = [*self.compared, entry][-_MAX_COMPARED:]
        self._redraw()

    def _on_clear(self, *_: Any) -> None:
        self.compared = []
        self._redraw()

    # ----------------------------------------------------------------- drawing
    @staticmethod
    def _data(report: DesignReport | None) -> dict[str, Any]:
        if report is None:
            return {"w": [], "mag": [], "ph": [], "t": [], "y": [], "yl": []}
        n = len(report.t)
        m = len(report.omega)
        # one source feeds both the frequency and the time figures: pad to equal length
        size = max(n, m)

        def pad(a: np.ndarray) -> np.ndarray:
            return np.concatenate([a, np.full(size - len(a), np.nan)]) if len(a) < size else a

        return {"w": pad(report.omega), "mag": pad(report.mag_db), "ph": pad(report.phase_deg),
                "t": pad(report.t), "y": pad(report.y_step), "yl": pad(report.y_load)}

    def _redraw(self) -> None:
        reports = [self.report] + [r for _, r in self.compared]
        with pn.io.hold():
            for i, src in enumerate(self.src):
                src.data = self._data(reports[i] if i < len(reports) else None)
            self.metrics.object = self._metrics_html()

    def _metrics_html(self) -> str:
        rows = [("current", self.design, self.report)] + [
            (f"compared {i + 1}", d, r) for i, (d, r) in enumerate(self.compared)
        ]
        head = ("<tr><th></th><th>design</th><th>stable</th><th>phase margin</th>"
                "<th>gain margin</th><th>w_cp (rad/s)</th><th>w_cg (rad/s)</th><th>Ms</th></tr>")
        body = []
        for i, (name, d, r) in enumerate(rows):
            if r is None:
                continue
            params = ", ".join(f"{k}={v:.4g}" for k, v in d.params.items())
            body.append(
                f'<tr data-row="{i}"><td style="color:{_COLOURS[i]}">&#9632; {name}</td>'
                f"<td>{d.structure}: {params}</td>"
                f'<td data-metric="stable">{_fmt(r.stable)}</td>'
                f'<td data-metric="pm">{_fmt(r.pm, " deg")}</td>'
                f'<td data-metric="gm_db">{_fmt(r.gm_db, " dB")}</td>'
                f'<td data-metric="wcp">{_fmt(r.wcp)}</td>'
                f'<td data-metric="wcg">{_fmt(r.wcg)}</td>'
                f'<td data-metric="ms">{_fmt(r.ms)}</td></tr>'
            )
        verdict = "" if self.report is None else (
            f'<p class="fc-verdict">{self.report.stability_message}</p>')
        return (f'<table class="fc-table" style="width:100%">{head}{"".join(body)}</table>'
                f"{verdict}")

    # ----------------------------------------------------------------- exports
    def _json_file(self) -> io.StringIO:
        return io.StringIO(export_json(self.design, self.report))

    def _python_file(self) -> io.StringIO:
        return io.StringIO(export_python(self.design))

    def _c_file(self) -> io.StringIO:
        return io.StringIO(export_c(self.design, _num(self.dt)))


def create_page() -> Any:
    """A new designer page for one browser session.

    Returns
    -------
    panel.template.BootstrapTemplate
        The page, with the first book case evaluated.

    References
    ----------
    Book Ch. 4-7 (FOPID design), §13.2 (Xue's FOTF viewer, which this
    replaces).
    """
    page = DesignerPage()
    page.report = evaluate(page.design)
    page._redraw()
    return page.view()
