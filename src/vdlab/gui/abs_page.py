"""The ABS-lab page: the paper's tri-axle workbench (section 2) in the browser.

A thin view over :class:`vdlab.gui.abs_state.AbsSession`: the rig's inputs (initial
speed, control pressure, vertical loads for all wheels and per wheel, surface, select mode,
run length) with their inline errors, an ABS on/off switch, the paper's plots for the run
shown (speeds as Figs 7/9, slip as Fig. 9, pressures as Figs 8/10), the results table
with ABS off and on side by side, and a side-by-side comparison of the two runs.
:func:`create_page` returns the page for one browser session.

Every calculation runs the conditions twice (ECU on and off, a few tens of milliseconds);
the figures are built once and only their sources' data change.
"""

from __future__ import annotations

import html

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource

from vdlab import abs_bench as core
from vdlab.gui import abs_tasks as tasks
from vdlab.gui.abs_maps import ExperimentsView
from vdlab.gui.abs_state import (
    FIELDS,
    GENERAL,
    HISTORY_COLUMNS,
    SAME_SURFACE,
    WHEEL_FIELDS,
    AbsSession,
    history_row,
)
from vdlab.gui.common import (
    LabPage,
    file_error_pane,
    general_error_pane,
    report_download,
    worker_download,
)
from vdlab.gui.history import history_table_html
from vdlab.gui.session import PageContext
from vdlab.gui.style import (
    MUTED_COLOUR,
    SERIES_COLOURS,
    LiveHTML,
    card,
    help_text,
    new_figure,
    show_error,
    style_legend,
)
from vdlab.gui.widgets import Download
from vdlab.tyres.longitudinal import SURFACE_NAMES

SIDEBAR_WIDTH = 340
VEHICLE_COLOUR = "#000000"
WHEEL_COLOUR = SERIES_COLOURS[1]
REFERENCE_COLOUR = SERIES_COLOURS[5]
PSEUDO_COLOUR = SERIES_COLOURS[2]
CONTROL_COLOUR = "#000000"
CHAMBER_COLOUR = SERIES_COLOURS[0]
RUN_NAMES = {True: "on", False: "off"}
HISTORY_ROWS_SHOWN = 6
EXPORT_TIME_BUDGET = 60.0


def create_page(session: AbsSession | None = None, context: PageContext | None = None):
    """The ABS page for one browser session (a Panel viewable)."""
    return AbsPage(session, context).layout


class AbsPage(LabPage):
    """Widgets, figures and their wiring for one :class:`AbsSession`.

    Its parts are built by separate methods (``_build_widgets``, ``_build_figures``,
    ``_build_layout``) so that further experiments add their own cards to the same
    structure.
    """

    lab = "abs"

    def __init__(self, session: AbsSession | None = None, context=None):
        super().__init__(session or AbsSession(), context)

    # ------------------------------------------------------------------ widgets
    def _build_widgets(self) -> None:
        state = self.state
        self.preset = pn.widgets.Select(
            label="Preset",
            options=core.list_presets(),
            value=state.preset or None,
            description="Rig to start from; every value below can then be edited.",
            sizing_mode="stretch_width",
        )
        self.abs_switch = pn.widgets.RadioButtonGroup(
            options={"ABS on": True, "ABS off": False},
            value=bool(state.values["abs_on"]),
            color="primary",
            variant="outline",
            sizing_mode="stretch_width",
        )
        for spec in FIELDS + WHEEL_FIELDS:
            self._add_number_field(spec, state.values[spec.key])
        self.surface = pn.widgets.Select(
            label="Tyre–drum surface",
            options=list(SURFACE_NAMES),
            value=state.values["surface"],
            description="Friction–slip curve; 'drum' is calibrated to the paper's rig.",
            sizing_mode="stretch_width",
        )
        side_options = {"same as above": SAME_SURFACE, **{name: name for name in SURFACE_NAMES}}
        self.surface_left = pn.widgets.Select(
            label="Left drums' surface", options=side_options,
            value=state.values.get("surface_left", SAME_SURFACE), width=142,
            description="Wheels 1l, 2l, 3l (split μ); 'same as above' for both sides.",
            css_classes=["vdlab-surface-left"],
        )  # fmt: skip
        self.surface_right = pn.widgets.Select(
            label="Right drums' surface", options=side_options,
            value=state.values.get("surface_right", SAME_SURFACE), width=142,
            description="Wheels 1r, 2r, 3r (split μ); 'same as above' for both sides.",
            css_classes=["vdlab-surface-right"],
        )  # fmt: skip
        self.reference = pn.widgets.RadioButtonGroup(
            options={"wheel-based estimate": "wheels", "fifth wheel (drum speed)": "fifth-wheel"},
            value=state.values.get("reference", "wheels"),
            color="primary",
            variant="outline",
            sizing_mode="stretch_width",
            css_classes=["vdlab-reference"],
        )
        self.select = pn.widgets.RadioButtonGroup(
            options={"select-low": "low", "select-high": "high", "individual": "individual"},
            value=state.values["select"],
            color="primary",
            variant="outline",
            sizing_mode="stretch_width",
        )
        self.wheel = pn.widgets.Select(
            label="Wheel plotted",
            options=list(core.WHEEL_LABELS),
            value=state.values["wheel"],
            description="Wheel whose speed, slip and chamber pressure are plotted.",
            width=160,
        )
        self.calculate = pn.widgets.Button(
            label="Calculate", color="primary", sizing_mode="stretch_width", height=40
        )
        self.live_box = pn.widgets.Checkbox(
            label="Live update: recalculate on every change",
            value=True,
            css_classes=["vdlab-live"],
        )
        self.export_csv = Download(
            callback=self._csv_file,
            filename="abs.csv",
            label="Export the run shown (CSV)",
            color="light",
            sizing_mode="stretch_width",
        )
        self.general_error = general_error_pane()
        self.preset_error = file_error_pane()
        self.surface_error = file_error_pane()
        self.side_error = file_error_pane()
        self.results_pane = LiveHTML(css_classes=["vdlab-abs-results"])
        self.history_pane = LiveHTML(css_classes=["vdlab-abs-history"])
        self.report = report_download(self)
        self.experiments = ExperimentsView(self)

    # ------------------------------------------------------------------ figures
    def _build_figures(self) -> None:
        empty = {
            key: np.zeros(0, np.float32) for key in ("t", "v", "u", "vref", "s", "ps", "pc", "pch")
        }
        self.source = ColumnDataSource(dict(empty), name="abs-run")
        self.compare_sources = {
            on: ColumnDataSource(dict(empty), name=f"abs-{RUN_NAMES[on]}") for on in (True, False)
        }
        self.fig_speed = new_figure(
            "Vehicle and wheel speed (Figs 7, 9)", "Time t [s]", "Speed [m/s]", height=320
        )
        self.fig_slip = new_figure(
            "Slip (Fig. 9)", "Time t [s]", "Slip [-]", height=290, x_range=self.fig_speed.x_range
        )
        self.fig_pressure = new_figure(
            "Control and chamber pressure (Figs 8, 10)",
            "Time t [s]",
            "Pressure, gauge [bar]",
            height=290,
            x_range=self.fig_speed.x_range,
        )
        src = self.source
        self.fig_speed.line("t", "v", source=src, color=VEHICLE_COLOUR, line_width=2,
                            legend_label="vehicle (drum) speed")  # fmt: skip
        self.wheel_speed_line = self.fig_speed.line(
            "t", "u", source=src, color=WHEEL_COLOUR, line_width=2, legend_label="wheel speed × R"
        )
        self.fig_speed.line("t", "vref", source=src, color=REFERENCE_COLOUR, line_width=1.5,
                            line_dash="dashed", legend_label="ECU reference")  # fmt: skip
        self.fig_slip.line("t", "s", source=src, color=WHEEL_COLOUR, line_width=2,
                           legend_label="true slip")  # fmt: skip
        self.fig_slip.line("t", "ps", source=src, color=PSEUDO_COLOUR, line_width=1.5,
                           line_dash="dashed", legend_label="pseudo-slip (ECU)")  # fmt: skip
        self.fig_pressure.line("t", "pc", source=src, color=CONTROL_COLOUR, line_width=2,
                               legend_label="control")  # fmt: skip
        self.fig_pressure.line("t", "pch", source=src, color=CHAMBER_COLOUR, line_width=2,
                               legend_label="chamber")  # fmt: skip
        self.compare_figures = {}
        for on in (False, True):
            s = self.compare_sources[on]
            speed = new_figure(f"ABS {RUN_NAMES[on]}: speeds", "Time t [s]", "Speed [m/s]",
                               height=300)  # fmt: skip
            speed.line("t", "v", source=s, color=VEHICLE_COLOUR, line_width=2,
                       legend_label="vehicle")  # fmt: skip
            speed.line("t", "u", source=s, color=WHEEL_COLOUR, line_width=2, legend_label="wheel")
            pressure = new_figure(f"ABS {RUN_NAMES[on]}: pressures", "Time t [s]",
                                  "Pressure, gauge [bar]", height=280,
                                  x_range=speed.x_range)  # fmt: skip
            pressure.line("t", "pc", source=s, color=CONTROL_COLOUR, line_width=2,
                          legend_label="control")  # fmt: skip
            pressure.line("t", "pch", source=s, color=CHAMBER_COLOUR, line_width=2,
                          legend_label="chamber")  # fmt: skip
            self.compare_figures[on] = (speed, pressure)
        # both comparison columns on the same speed and time axes, so the stops compare
        off_speed, on_speed = self.compare_figures[False][0], self.compare_figures[True][0]
        on_speed.y_range = off_speed.y_range
        on_speed.x_range = off_speed.x_range
        self.compare_figures[True][1].x_range = off_speed.x_range
        for fig in self.all_figures()[:-3]:
            style_legend(fig)

    def all_figures(self):
        """Every Bokeh figure of the page."""
        return (
            [self.fig_speed, self.fig_slip, self.fig_pressure]
            + [fig for pair in self.compare_figures.values() for fig in pair]
            + self.experiments.figures()
        )

    # ------------------------------------------------------------------- wiring
    def _wire(self) -> None:
        self._watch_fields(self._on_field)
        self.preset.param.watch(self._on_preset, "value")
        self.surface.param.watch(lambda event: self._on_field("surface", event.new), "value")
        self.select.param.watch(lambda event: self._on_field("select", event.new), "value")
        for key in ("reference", "surface_left", "surface_right"):
            getattr(self, key).param.watch(
                lambda event, key=key: self._on_field(key, event.new), "value"
            )
        self.abs_switch.param.watch(self._on_abs_switch, "value")
        self.wheel.param.watch(self._on_wheel, "value")
        self.calculate.on_click(lambda event: self.run())

    def _on_field(self, key: str, value) -> None:
        if self._syncing:
            return
        if key.startswith("map_"):
            self.experiments.on_field(key, value)
            return
        self.state.set_value(key, value)
        if key == "vertical_load":
            self._sync_fields()  # the six wheel fields follow
        self._refresh_errors()
        self.request_run()

    def _on_preset(self, event) -> None:
        if self._syncing or event.new is None:
            return
        self.state.apply_preset(event.new)
        self._sync_fields()
        self._refresh_errors()
        self.request_run()

    def _on_abs_switch(self, event) -> None:
        # both runs are already there: switching only redraws
        self.state.values["abs_on"] = bool(event.new)
        self._draw_main()

    def _on_wheel(self, event) -> None:
        self.state.values["wheel"] = event.new
        self._draw_main()
        self._draw_comparison()

    def _sync_fields(self) -> None:
        self._syncing = True
        try:
            for key in self.fields:
                if not key.startswith("map_"):
                    self._set_field_text(key, self.state.values.get(key))
            self.surface.value = self.state.values["surface"]
            self.select.value = self.state.values["select"]
            for key in ("reference", "surface_left", "surface_right"):
                getattr(self, key).value = self.state.values.get(key)
            self.abs_switch.value = bool(self.state.values["abs_on"])
        finally:
            self._syncing = False
        self.experiments.sync()

    # --------------------------------------------------------------------- runs
    def _prepare(self):
        rig = self.state.validate()
        if rig is None:
            return None
        return rig, tasks.run, (rig,)

    # ------------------------------------------------------------------ drawing
    def _draw(self) -> None:
        self._draw_main()
        self._draw_comparison()
        self.results_pane.object = render_results(self.state.results_rows())
        self.history_pane.object = render_history(self.state.history.records)

    def _run_number(self) -> int:
        return self.state.run_count

    def _status_text(self) -> str:
        return f"Run {self.state.run_count}: {self.state.summary()}"

    def _draw_main(self) -> None:
        self.source.data = self.state.plot_series()
        state = "on" if self.state.values["abs_on"] else "off"
        wheel = self.state.values["wheel"]
        self.fig_speed.title.text = f"ABS {state}: vehicle and wheel {wheel} speed (Figs 7, 9)"
        self.fig_slip.title.text = f"ABS {state}: slip of wheel {wheel} (Fig. 9)"
        self.fig_pressure.title.text = (
            f"ABS {state}: control and chamber {wheel} pressure (Figs 8, 10)"
        )

    def _draw_comparison(self) -> None:
        for on, columns in self.state.comparison_series().items():
            self.compare_sources[on].data = columns

    def _refresh_errors(self) -> None:
        errors = self.state.errors
        self._show_field_errors()
        show_error(self.preset_error, errors.get("preset"))
        show_error(self.surface_error, errors.get("surface") or errors.get("select")
                   or errors.get("reference"))  # fmt: skip
        show_error(self.side_error, errors.get("surface_left") or errors.get("surface_right"))
        self.experiments.refresh_errors()
        show_error(self.general_error, errors.get(GENERAL))
        self.export_csv.disabled = not self.state.runs

    async def _csv_file(self):
        """The run shown as CSV (every sample, the CLI's columns), written by a worker."""
        rig = self.state.validate()
        if rig is None:
            show_error(self.general_error, "cannot export: correct the fields marked first")
            return None
        return await worker_download(
            self.context.runner, self.general_error, "cannot export", tasks.csv_text, rig,
            bool(self.state.values["abs_on"]), budget=EXPORT_TIME_BUDGET,
        )  # fmt: skip

    # ------------------------------------------------------------------- layout
    def _build_layout(self):
        wheel_grid = pn.Column(
            *(
                pn.Row(
                    self.field_boxes[f"load_{axle}l"],
                    self.field_boxes[f"load_{axle}r"],
                    margin=0,
                    sizing_mode="stretch_width",
                )
                for axle in (1, 2, 3)
            ),
            margin=0,
            sizing_mode="stretch_width",
        )
        rig_card = card(
            "Rig and conditions",
            self.preset,
            self.preset_error,
            self.abs_switch,
            self.field_boxes["initial_speed"],
            self.field_boxes["control_pressure_bar"],
            self.field_boxes["end_time"],
            self.surface,
            pn.Row(self.surface_left, self.surface_right, margin=0),
            self.side_error,
            pn.pane.HTML("Two-wheel modulators MB, MC:", styles={"font-size": "13px"}),
            self.select,
            pn.pane.HTML("ECU reference speed:", styles={"font-size": "13px"}),
            self.reference,
            self.surface_error,
        )
        load_card = card(
            "Vertical loads (strut nuts)",
            self.field_boxes["vertical_load"],
            help_text("Per wheel: axle 1 (front) to 3 (rear), left and right."),
            wheel_grid,
        )
        action_card = card(
            "Calculate",
            self.calculate,
            self.live_box,
            self.general_error,
            self.status.panel,
            self.export_csv,
            self.report,
            help_text("Save a plot as PNG with the save icon of its toolbar."),
        )
        sidebar = pn.Column(rig_card, load_card, action_card, width=SIDEBAR_WIDTH, margin=0)
        results_card = card("Results: ABS off and on", self.results_pane.panel)
        history_card = card(
            "Last runs (newest first)", self.history_pane.panel, sizing_mode="stretch_width"
        )
        plots_card = card(
            "The paper's plots for the run shown",
            self.wheel,
            pn.pane.Bokeh(self.fig_speed, sizing_mode="stretch_width"),
            pn.pane.Bokeh(self.fig_slip, sizing_mode="stretch_width"),
            pn.pane.Bokeh(self.fig_pressure, sizing_mode="stretch_width"),
        )
        compare_card = card(
            "ABS off and on, side by side",
            pn.Row(
                *(
                    pn.Column(
                        *(
                            pn.pane.Bokeh(fig, sizing_mode="stretch_width")
                            for fig in self.compare_figures[on]
                        ),  # fmt: skip
                        sizing_mode="stretch_width",
                    )
                    for on in (False, True)
                ),
                sizing_mode="stretch_width",
            ),
        )
        single = pn.Column(
            pn.Row(
                pn.Column(plots_card, sizing_mode="stretch_width"),
                pn.Column(results_card, width=430),
                sizing_mode="stretch_width",
            ),
            history_card,
            compare_card,
            sizing_mode="stretch_width",
        )
        main = pn.Tabs(
            ("Single stop", single),
            ("Heat map", self.experiments.heat_map_tab()),
            ("R13 utilisation", self.experiments.utilisation_tab()),
            sizing_mode="stretch_width",
            css_classes=["vdlab-abs-tabs"],
        )
        self.experiments.sync()
        self.experiments.draw_heat_map()
        self.experiments.draw_utilisation()
        return pn.Row(sidebar, main, sizing_mode="stretch_width", css_classes=["vdlab-abs"])


def render_results(rows) -> str:
    """The results table (quantity, unit, ABS off, ABS on) as HTML."""
    if not rows:
        return ""
    head = "".join(
        f'<th style="text-align:{align};padding:3px 8px;border-bottom:1px solid #DADCE0">'
        f"{text}</th>"
        for text, align in (
            ("", "left"),
            ("unit", "left"),
            ("ABS off", "right"),
            ("ABS on", "right"),
        )  # fmt: skip
    )
    body = []
    for index, (name, unit, off, on) in enumerate(rows):
        background = "#F6F8FB" if index % 2 else "white"
        body.append(
            f'<tr style="background:{background}" data-quantity="{html.escape(name)}">'
            f'<td style="padding:2px 8px">{html.escape(name)}</td>'
            f'<td style="padding:2px 8px;color:{MUTED_COLOUR}">{html.escape(unit)}</td>'
            f'<td style="padding:2px 8px;text-align:right;white-space:nowrap" data-run="off">'
            f"{html.escape(off)}</td>"
            f'<td style="padding:2px 8px;text-align:right;white-space:nowrap" data-run="on">'
            f"{html.escape(on)}</td>"
            "</tr>"
        )
    return (
        '<table class="vdlab-abs-table" style="border-collapse:collapse;font-size:13px;'
        f'width:100%"><thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody></table>'
    )


def render_history(records, limit: int | None = HISTORY_ROWS_SHOWN) -> str:
    """The ABS history table (newest first) as HTML; ``limit`` rows (None: all)."""
    return history_table_html(records, HISTORY_COLUMNS, history_row,
                              "vdlab-abs-history-table", limit, 170 if limit else None)  # fmt: skip
