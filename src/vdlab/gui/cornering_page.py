"""The cornering-lab page: the paper's Fig. 17 interface (W&P [1], fields A–G) in the
browser.

A thin view over :class:`vdlab.gui.cornering_state.CorneringSession`: widgets copy their
text into the session, a run goes to the page's runner (a worker process when served,
:class:`vdlab.gui.common.LabPage`) and its outcome replaces the data of the existing
Bokeh sources (:mod:`vdlab.gui.cornering_figures`), the feedback field (Fig. 18) and the
history table (:mod:`vdlab.gui.cornering_render`). :func:`create_page` returns the page
for one browser session.
"""

from __future__ import annotations

import html
import logging

import panel as pn
from bokeh.events import RangesUpdate

from vdlab import cornering as core
from vdlab.gui import cornering_tasks as tasks
from vdlab.gui.common import (
    LabPage,
    file_error_pane,
    general_error_pane,
    report_download,
    text_download,
    worker_download,
)
from vdlab.gui.cornering_fields import (
    GENERAL,
    INPUT_FIELDS,
    NONLINEAR_TYRES,
    OUTPUTS,
    SPEED_UNITS,
    VEHICLE_FIELDS,
    axis_label,
    speed_spec,
)
from vdlab.gui.cornering_figures import (
    MODELS,
    CorneringFigures,
    model_legend_html,
    overlay_legend_html,
)
from vdlab.gui.cornering_render import render_feedback, render_history
from vdlab.gui.cornering_state import CorneringSession
from vdlab.gui.cornering_tyre_file import TYRE_FILE_CHOICE, TYRE_FILE_OPTION
from vdlab.gui.fields import MAX_UPLOAD_BYTES, upload_limit_text
from vdlab.gui.session import PageContext
from vdlab.gui.style import MODEL_LABELS, MUTED_COLOUR, LiveHTML, card, help_text, show_error
from vdlab.gui.widgets import Download, UploadField

logger = logging.getLogger(__name__)

SIDEBAR_WIDTH = 330
STEER_CSV_HELP = (
    "CSV with a header line: columns time [s] and steer_angle [rad], or time [s] and "
    f"steer_deg [deg]. At most {upload_limit_text()}."
)
TYRE_FILE_HELP = (
    "A Pacejka Magic Formula tyre property file (MF 5.2 / PAC2002, MF 6.1, MF 6.2): two "
    "such tyres per axle at the static loads. The linear model then uses the file's "
    f"cornering stiffnesses. At most {upload_limit_text()}."
)
EXPORT_TIME_BUDGET = 60.0
"""Longest the CSV export may take [s] (it re-runs the inputs and writes every sample)."""


def create_page(session: CorneringSession | None = None, context: PageContext | None = None):
    """The cornering page for one browser session (a Panel viewable)."""
    return CorneringPage(session, context).layout


class CorneringPage(LabPage):
    """Widgets, figures and their wiring for one :class:`CorneringSession`."""

    lab = "cornering"

    def __init__(self, session: CorneringSession | None = None, context=None):
        self._slot_of: dict[int, int] = {}
        self._window = None
        super().__init__(session or CorneringSession(), context)

    # ------------------------------------------------------------------ widgets
    def _build_widgets(self) -> None:
        state = self.state
        self.preset = pn.widgets.Select(
            label="Preset", options=core.list_presets(), value=state.preset or None,
            description="Vehicle to start from; every value below can then be edited.",
            sizing_mode="stretch_width",
        )  # fmt: skip
        for spec in VEHICLE_FIELDS + INPUT_FIELDS:
            self._add_number_field(spec, state.values[spec.key])
        self.fields["speed"].label = speed_spec(state.values["speed_unit"]).title
        self.vehicle_upload = UploadField(
            label="Load a vehicle file (TOML)", accept=".toml", max_bytes=MAX_UPLOAD_BYTES,
            description="A vehicle file as vdlab cornering --vehicle reads it.",
            sizing_mode="stretch_width", css_classes=["upload-vehicle"],
        )  # fmt: skip
        self.vehicle_download = Download(
            callback=self._vehicle_file, filename="vehicle.toml", label="Save vehicle (TOML)",
            color="light", sizing_mode="stretch_width",
        )  # fmt: skip
        self.steer_kind = pn.widgets.RadioButtonGroup(
            options={"Step": "step", "Sine": "sine", "CSV file": "csv"},
            value=state.values["steer_kind"], color="primary", variant="outline",
            sizing_mode="stretch_width",
        )  # fmt: skip
        self.steer_upload = UploadField(
            label="Steer history (CSV)", accept=".csv,text/csv", max_bytes=MAX_UPLOAD_BYTES,
            description=STEER_CSV_HELP, sizing_mode="stretch_width",
            css_classes=["upload-steer"],
        )  # fmt: skip
        self.steer_csv_help = help_text(STEER_CSV_HELP)
        self.speed_unit = pn.widgets.RadioButtonGroup(
            options=list(SPEED_UNITS), value=state.values["speed_unit"], color="primary",
            variant="outline", width=120, align="end", margin=(5, 10, 12, 0),
        )  # fmt: skip
        self.tyre = pn.widgets.Select(
            label="Non-linear tyre model",
            options={**{name: name for name in NONLINEAR_TYRES},
                     TYRE_FILE_OPTION: TYRE_FILE_CHOICE},
            value=state.values["tyre"],
            description="Tyre of the non-linear model; dugoff is W&P eq. (6).",
            sizing_mode="stretch_width",
        )  # fmt: skip
        self.tyre_upload = UploadField(
            label="Tyre property file (.tir)", accept=".tir", max_bytes=MAX_UPLOAD_BYTES,
            description=TYRE_FILE_HELP, sizing_mode="stretch_width",
            css_classes=["upload-tyre"],
        )  # fmt: skip
        self.tyre_file_status = pn.pane.HTML("", styles={"color": MUTED_COLOUR,
                                                         "font-size": "13px"})  # fmt: skip
        self.tyre_file_error = file_error_pane()
        self.calculate = pn.widgets.Button(
            label="Calculate", color="primary", sizing_mode="stretch_width", height=40
        )
        self.live_box = pn.widgets.Checkbox(label="Live update: recalculate on every change",
                                            value=True, css_classes=["vdlab-live"])  # fmt: skip
        output_options = {axis_label(spec): key for key, spec in OUTPUTS.items()}
        self.first_output = pn.widgets.Select(
            label="First output", options=output_options, value="lateral_velocity",
            sizing_mode="stretch_width",
        )  # fmt: skip
        self.second_output = pn.widgets.Select(
            label="Second output", options=output_options, value="yaw_rate",
            sizing_mode="stretch_width",
        )  # fmt: skip
        self.plot_mode = pn.widgets.RadioButtonGroup(
            options={"Time histories": "time", "XY: second vs first": "xy"}, value="time",
            color="primary", variant="outline", sizing_mode="stretch_width",
        )  # fmt: skip
        self.show_model = {
            model: pn.widgets.Checkbox(label=f"{MODEL_LABELS[model]} model", value=True)
            for model in MODELS
        }
        self.keep_overlays = pn.widgets.Checkbox(label="Keep earlier runs (faded)",
                                                 value=state.keep_overlays)  # fmt: skip
        self.clear_overlays = pn.widgets.Button(label="Clear earlier runs", color="light")
        self.export_csv = Download(
            callback=self._csv_file, filename="cornering.csv", label="Export run (CSV)",
            color="light", sizing_mode="stretch_width",
        )  # fmt: skip
        self.report = report_download(self)
        self.general_error = general_error_pane()
        self.vehicle_file_error = file_error_pane()
        self.steer_file_error = file_error_pane()
        self.steer_file_status = pn.pane.HTML("", styles={"color": MUTED_COLOUR,
                                                          "font-size": "13px"})  # fmt: skip
        self.feedback_pane = LiveHTML(css_classes=["vdlab-feedback"])
        self.history_pane = LiveHTML(css_classes=["vdlab-history"])
        self.overlay_legend = LiveHTML(css_classes=["vdlab-overlay-legend"])
        self._update_steer_visibility()

    # ------------------------------------------------------------------ figures
    def _build_figures(self) -> None:
        self.figures = CorneringFigures(
            self.first_output.value, self.second_output.value, self.state.overlay_limit
        )
        self.figures.set_outputs(self.first_output.value, self.second_output.value)
        self.plot_panes = {
            name: pn.pane.Bokeh(fig, sizing_mode="stretch_width")
            for name, fig in self.figures.figures().items()
        }

    # ------------------------------------------------------------------- wiring
    def _wire(self) -> None:
        self._watch_fields(self._on_field)
        self.preset.param.watch(self._on_preset, "value")
        self.vehicle_upload.param.watch(self._on_vehicle_upload, "uploads")
        self.steer_upload.param.watch(self._on_steer_upload, "uploads")
        self.tyre_upload.param.watch(self._on_tyre_upload, "uploads")
        self.steer_kind.param.watch(self._on_steer_kind, "value")
        self.speed_unit.param.watch(self._on_speed_unit, "value")
        self.tyre.param.watch(lambda event: self._on_field("tyre", event.new), "value")
        self.calculate.on_click(lambda event: self.run())
        for widget in (self.first_output, self.second_output):
            widget.param.watch(self._on_outputs, "value")
        self.plot_mode.param.watch(self._on_plot_mode, "value")
        for checkbox in self.show_model.values():
            checkbox.param.watch(lambda event: self._apply_visibility(), "value")
        self.keep_overlays.param.watch(self._on_keep_overlays, "value")
        self.clear_overlays.on_click(self._on_clear_overlays)
        self.figures.fig_first.on_event(RangesUpdate, self._on_zoom)

    def _on_field(self, key: str, value) -> None:
        if self._syncing:
            return
        self.state.set_value(key, value)
        self._refresh_errors()
        self.request_run()

    def _on_preset(self, event) -> None:
        if self._syncing or event.new is None:
            return
        self.state.apply_preset(event.new)
        self._sync_fields()
        self.request_run()

    def _on_vehicle_upload(self, event) -> None:
        data = self.vehicle_upload.content()
        ok = self.state.load_vehicle_toml(
            b"" if data is None else data, self.vehicle_upload.filename or "vehicle.toml"
        )
        if ok:
            self._syncing = True
            try:
                self.preset.value = None
            finally:
                self._syncing = False
            self._sync_fields()
            self.request_run()
        else:
            self._refresh_errors()

    def _on_steer_upload(self, event) -> None:
        data = self.steer_upload.content()
        name = self.steer_upload.filename or "steer.csv"
        if self.state.load_steer_csv(b"" if data is None else data, name):
            self._syncing = True
            try:
                self.steer_kind.value = "csv"
            finally:
                self._syncing = False
            self._update_steer_visibility()
            self.request_run()
        self._refresh_errors()

    def _on_tyre_upload(self, event) -> None:
        data = self.tyre_upload.content()
        name = self.tyre_upload.filename or "tyre.tir"
        if self.state.load_tyre_file(b"" if data is None else data, name):
            self._syncing = True
            try:
                self.tyre.value = TYRE_FILE_CHOICE
            finally:
                self._syncing = False
            self.request_run()
        self._refresh_errors()

    def _on_steer_kind(self, event) -> None:
        self._update_steer_visibility()
        if self._syncing:
            return
        self.state.set_value("steer_kind", event.new)
        self._refresh_errors()
        self.request_run()

    def _on_speed_unit(self, event) -> None:
        self.state.set_speed_unit(event.new)
        self.fields["speed"].label = speed_spec(event.new).title
        self._set_field_text("speed", self.state.values["speed"])
        self._refresh_errors()

    def _on_outputs(self, event) -> None:
        first, second = self.first_output.value, self.second_output.value
        with pn.io.hold():
            self.figures.set_outputs(first, second)
            self._window = None
            self.figures.draw_run(self.state, first, second, self._pixels())
            self._slot_of = self.figures.draw_overlays(self.state, self._slot_of, first, second,
                                                       force=True)  # fmt: skip
            self._apply_visibility()

    def _on_plot_mode(self, event) -> None:
        # The unused figures leave the layout rather than being hidden: BokehJS repaints
        # a hidden figure whose data changes.
        self.plot_column.objects = self._plots_for_mode(event.new)

    def _plots_for_mode(self, mode: str) -> list:
        if mode == "xy":
            return [self.plot_panes["xy"]]
        return [self.plot_panes["first"], self.plot_panes["second"]]

    def _on_keep_overlays(self, event) -> None:
        self.state.keep_overlays = event.new
        if not event.new:
            self._on_clear_overlays(None)

    def _on_clear_overlays(self, event) -> None:
        self.state.clear_overlays()
        with pn.io.hold():
            self._draw_overlays()
        self._after_run()

    def _on_zoom(self, event) -> None:
        """Re-decimate the time plots for the window shown (full data, 2 points a pixel)."""
        if self.state.outcome is None:
            return
        x0, x1 = event.x0, event.x1
        time = self.state.outcome.columns["nonlinear"]["time"]
        full = x0 is None or x1 is None or (x0 <= float(time[0]) and x1 >= float(time[-1]))
        window = None if full else (float(x0), float(x1))
        if window == self._window:
            return
        self._window = window
        first, second = self.first_output.value, self.second_output.value
        if self.state.outcome.complete or window is None:
            self.figures.draw_window(self.state, first, second, window, self._pixels())
            return
        self._zoom_long_run(window, first, second)

    def _zoom_long_run(self, window, first, second) -> None:
        # A long run's overview lacks the detail of a narrow window: the worker re-runs
        # it and returns the window's samples.
        def show(done) -> None:
            if self._window != window or done.exception() is not None:
                return
            columns = done.result()
            for model in MODELS:
                self.figures.sources[model].data = self.state.plot_series(
                    model, first, second, columns[model], pixels=self._pixels()
                )

        self.run_task(tasks.window_columns, self.state.last_inputs, window[0], window[1],
                      (first, second), 2 * self._pixels_or_default(), done=show)  # fmt: skip

    def _pixels_or_default(self) -> int:
        return self._pixels() or 1000

    def _pixels(self) -> int | None:
        """The time plots' width in the browser [pixels] (None before it has reported)."""
        try:
            width = self.figures.fig_first.inner_width
        except Exception:  # noqa: BLE001 - Bokeh raises UnsetValueError until the browser reports
            return None
        return int(width) if width else None

    def _sync_fields(self) -> None:
        """Copy the session's values into the widgets without starting runs."""
        self._syncing = True
        try:
            for key in self.fields:
                self._set_field_text(key, self.state.values[key])
            if self.state.preset:
                self.preset.value = self.state.preset
            self.tyre.value = self.state.values["tyre"]
        finally:
            self._syncing = False
        self._refresh_errors()

    def _update_steer_visibility(self) -> None:
        kind = self.steer_kind.value
        self.field_boxes["frequency_hz"].visible = kind == "sine"
        self.field_boxes["steer_deg"].visible = kind != "csv"
        for widget in (self.steer_upload, self.steer_file_status, self.steer_csv_help):
            widget.visible = kind == "csv"

    # ------------------------------------------------------------------- runs
    def _prepare(self):
        inputs = self.state.validate()
        if inputs is None:
            return None
        view = tasks.PlotView(self.first_output.value, self.second_output.value, self._pixels())
        return inputs, tasks.run, (inputs, view)

    # ------------------------------------------------------------------ drawing
    def _draw(self) -> None:
        first, second = self.first_output.value, self.second_output.value
        self._window = None
        self.figures.draw_run(self.state, first, second, self._pixels())
        self._draw_overlays()
        feedback = self.state.feedback()
        if feedback is not None:
            self.feedback_pane.object = render_feedback(feedback)
            self.history_pane.object = render_history(self.state.history.records)

    def _draw_overlays(self) -> None:
        first, second = self.first_output.value, self.second_output.value
        self._slot_of = self.figures.draw_overlays(self.state, self._slot_of, first, second,
                                                   force=False)  # fmt: skip
        self.overlay_legend.object = overlay_legend_html(self.state, self._slot_of)
        self._apply_visibility()

    def _apply_visibility(self) -> None:
        shown = {model: box.value for model, box in self.show_model.items()}
        self.figures.apply_visibility(shown)

    def _run_number(self) -> int:
        return self.state.run_number

    def _refresh_errors(self) -> None:
        errors = self.state.errors
        self._show_field_errors()
        show_error(self.vehicle_file_error, errors.get("vehicle_file") or errors.get("preset"))
        show_error(self.steer_file_error,
                   errors.get("steer_file") if self.steer_kind.value == "csv" else None)  # fmt: skip
        if self.state.table_steer is not None:
            self.steer_file_status.object = f"Loaded: {html.escape(self.state.steer_file_name)}"
        show_error(self.general_error, errors.get(GENERAL) or errors.get("tyre"))
        show_error(self.tyre_file_error, errors.get("tyre_file_use") or errors.get("tyre_file"))
        status = self.state.tyre_file_status()
        self.tyre_file_status.object = (
            f'<span class="vdlab-tyre-file-status">{html.escape(status)}</span>' if status else ""
        )
        vehicle_bad = any(spec.key in errors for spec in VEHICLE_FIELDS)
        self.vehicle_download.disabled = vehicle_bad
        self.export_csv.disabled = self.state.last_inputs is None

    # ---------------------------------------------------------------- downloads
    def _vehicle_file(self):
        return text_download(self.state.vehicle_toml_text, self.vehicle_file_error, "cannot save")

    async def _csv_file(self):
        """The current run as ``vdlab cornering --csv`` writes it (every sample, float64),
        written by a worker."""
        return await worker_download(
            self.context.runner, self.general_error, "cannot export", tasks.csv_text,
            self.state.last_inputs, budget=EXPORT_TIME_BUDGET,
        )  # fmt: skip

    # ------------------------------------------------------------------- layout
    def _build_layout(self):
        vehicle_card = card(
            "Vehicle parameters", self.preset,
            *(self.field_boxes[spec.key] for spec in VEHICLE_FIELDS),
            self.vehicle_upload, self.vehicle_file_error, self.vehicle_download, letter="A",
        )  # fmt: skip
        input_card = card(
            "Steer input and speed", self.steer_kind, self.field_boxes["steer_deg"],
            self.field_boxes["frequency_hz"], self.steer_csv_help, self.steer_upload,
            self.steer_file_status, self.steer_file_error,
            pn.Row(self.field_boxes["speed"], self.speed_unit, margin=0,
                   sizing_mode="stretch_width"),
            self.field_boxes["end_time"], self.field_boxes["sample_time"], self.tyre,
            self.tyre_upload, self.tyre_file_status, self.tyre_file_error,
            letter="B",
        )  # fmt: skip
        sidebar = pn.Column(vehicle_card, input_card, width=SIDEBAR_WIDTH, margin=0)
        calculate_card = card(
            "Calculate", self.calculate, self.live_box, self.general_error, self.status.panel,
            self.export_csv, self.report,
            help_text("Save a plot as PNG with the save icon of its toolbar."),
            letter="E/G", width=250, sizing_mode="fixed",
        )  # fmt: skip
        outputs_card = card(
            "Results to plot", self.first_output, self.second_output, self.plot_mode,
            letter="C",
        )  # fmt: skip
        overlay_card = card(
            "Models shown", *self.show_model.values(), self.keep_overlays, self.clear_overlays,
            help_text("Earlier runs are faded and labelled with what differed."),
            letter="F", width=250, sizing_mode="fixed",
        )  # fmt: skip
        feedback_card = card(
            "Feedback", self.feedback_pane.panel,
            pn.pane.HTML("<b>Last runs</b> (newest first)", margin=(6, 10, 0, 10)),
            self.history_pane.panel, letter="D",
        )  # fmt: skip
        self.plot_column = pn.Column(*self._plots_for_mode(self.plot_mode.value),
                                     sizing_mode="stretch_width")  # fmt: skip
        plots = pn.Row(self.plot_column,
                       pn.Column(self.plot_panes["path"], self.overlay_legend.panel,
                                 sizing_mode="stretch_width"),
                       sizing_mode="stretch_width")  # fmt: skip
        main = pn.Column(
            pn.Row(calculate_card, outputs_card, overlay_card, sizing_mode="stretch_width"),
            feedback_card,
            card("Plots", pn.pane.HTML(model_legend_html(), margin=(2, 10)), plots,
                 sizing_mode="stretch_width"),
            sizing_mode="stretch_width",
        )  # fmt: skip
        return pn.Row(sidebar, main, sizing_mode="stretch_width",
                      css_classes=["vdlab-cornering"])  # fmt: skip
