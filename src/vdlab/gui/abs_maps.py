"""The ABS page's experiment tabs: the envelope heat map and the R13 utilisation test.

:class:`ExperimentsView` belongs to one :class:`vdlab.gui.abs_page.AbsPage`: its widgets,
figures and wiring. The heat map's work goes to the page's runner one group of points at
a time per worker (the points that share a pressure sweep,
:func:`vdlab.abs_bench.envelope.plan_envelope`), so that the map fills cell by cell with
its progress shown and a run of another student waits at most one group; the test runs
as one task. Both results are kept in the saved session and go into the lab report.
"""

from __future__ import annotations

import html
import math
from functools import partial

import numpy as np
import panel as pn
from bokeh.models import ColorBar, ColumnDataSource, HoverTool, LinearColorMapper, Span

from vdlab.gui import abs_tasks as tasks
from vdlab.gui.abs_experiments import (
    MAP_AXES,
    MAP_NUMBER_KEYS,
    utilisation_rows,
    utilisation_summary,
)
from vdlab.gui.common import file_error_pane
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

GROUP_TIME_BUDGET = 60.0
"""Longest one group of heat-map points may take in a worker [s] (a 9-point row of the
paper rig takes about one second)."""

UTILISATION_TIME_BUDGET = 60.0
"""Longest the R13 test may take [s] (a dozen short runs, about a second)."""

GAIN_PALETTE = ("#B2182B", "#EF8A62", "#FDDBC7", "#F7F7F7", "#D1E5F0", "#67A9CF", "#2166AC")
EPSILON_PALETTE = ("#FFFFCC", "#D9F0A3", "#ADDD8E", "#78C679", "#41AB5D", "#238443")
"""Light to mid green: the cell's black text stays readable on every colour."""


def _map_figure(title: str, colour_title: str, palette):
    fig = new_figure(title, "x", "y", height=330, tools="save,reset")
    mapper = LinearColorMapper(palette=list(palette), low=0.0, high=1.0, nan_color="#E8EAED")
    fig.add_layout(ColorBar(color_mapper=mapper, title=colour_title, width=10), "right")
    fig.grid.visible = False
    return fig, mapper


class ExperimentsView:
    """The heat map and utilisation tabs of one ABS page."""

    def __init__(self, page) -> None:
        self.page = page
        self.state = page.state
        self._token = 0
        self._plan = None
        self._pending: list = []
        self._in_flight = 0
        self._build_widgets()
        self._build_figures()
        self._wire()

    # ------------------------------------------------------------------ widgets
    def _build_widgets(self) -> None:
        settings = self.state.map_settings
        options = {label: key for key, (label, *_) in MAP_AXES.items()}
        self.map_x = pn.widgets.Select(label="Heat map x: input", options=options,
                                       value=settings.values.get("map_x"), width=200)  # fmt: skip
        self.map_y = pn.widgets.Select(label="Heat map y: input", options=options,
                                       value=settings.values.get("map_y"), width=200)  # fmt: skip
        for key in MAP_NUMBER_KEYS:
            self.page._add_number_field(settings.spec(key), settings.values.get(key))
        self.map_error = file_error_pane()
        self.compute_map = pn.widgets.Button(label="Compute the heat map", color="primary",
                                             width=220, css_classes=["vdlab-heat-map-run"])  # fmt: skip
        self.map_progress = LiveHTML(css_classes=["vdlab-heat-map-progress"],
                                     styles={"color": MUTED_COLOUR, "font-size": "13px"})  # fmt: skip
        self.run_utilisation = pn.widgets.Button(
            label="Run the R13 utilisation test", color="primary", width=260,
            css_classes=["vdlab-utilisation-run"],
        )  # fmt: skip
        self.utilisation_error = file_error_pane()
        self.utilisation_pane = LiveHTML(css_classes=["vdlab-utilisation"])

    def _build_figures(self) -> None:
        empty = {key: np.zeros(0) for key in ("x", "y", "gain", "epsilon", "d_off", "d_on",
                                              "gain_text", "epsilon_text")}  # fmt: skip
        empty["gain_text"] = empty["epsilon_text"] = []
        self.map_source = ColumnDataSource(dict(empty), name="abs-heat-map")
        titles = {side: MAP_AXES[self.state.map_settings.values.get(f"map_{side}")
                                 if self.state.map_settings.values.get(f"map_{side}") in MAP_AXES
                                 else "vertical_load"] for side in "xy"}  # fmt: skip
        self._initial_titles = {side: f"{label} [{unit}]" for side, (label, unit, *_)
                                in titles.items()}  # fmt: skip
        self.fig_gain, self.gain_mapper = _map_figure(
            "Stopping-distance gain, ABS off − on [m]", "[m]", GAIN_PALETTE
        )
        self.fig_epsilon, self.epsilon_mapper = _map_figure(
            "Adhesion utilisation ε = z_abs / k_peak [-]", "[-]", EPSILON_PALETTE
        )
        hover = [("x", "@x{0.[00]}"), ("y", "@y{0.[00]}"), ("ABS off", "@d_off{0.00} m"),
                 ("ABS on", "@d_on{0.00} m"), ("gain", "@gain{0.00} m"),
                 ("ε", "@epsilon{0.000}")]  # fmt: skip
        for fig in (self.fig_gain, self.fig_epsilon):
            fig.xaxis.axis_label = self._initial_titles["x"]
            fig.yaxis.axis_label = self._initial_titles["y"]
        self.rects = {}
        for fig, column, mapper in ((self.fig_gain, "gain", self.gain_mapper),
                                    (self.fig_epsilon, "epsilon", self.epsilon_mapper)):  # fmt: skip
            self.rects[column] = fig.rect("x", "y", width=1.0, height=1.0, source=self.map_source,
                                          fill_color={"field": column, "transform": mapper},
                                          line_color="white")  # fmt: skip
            fig.text("x", "y", text=f"{column}_text", source=self.map_source,
                     text_align="center", text_baseline="middle", text_font_size="10.5px")  # fmt: skip
            fig.add_tools(HoverTool(tooltips=hover, renderers=[self.rects[column]]))
        self.sweep_sources = {
            locks: ColumnDataSource({"p": np.zeros(0), "z": np.zeros(0)}, name=f"abs-sweep-{locks}")
            for locks in (False, True)
        }  # fmt: skip
        self.fig_sweep = new_figure("R13 pressure sweep (ECU off) and the ABS's rate",
                                    "Control pressure [bar]", "Braking rate z [-]", height=300)  # fmt: skip
        self.fig_sweep.scatter("p", "z", source=self.sweep_sources[False], size=8,
                               color=SERIES_COLOURS[0], legend_label="no lock")  # fmt: skip
        self.fig_sweep.scatter("p", "z", source=self.sweep_sources[True], size=8, marker="x",
                               color=SERIES_COLOURS[3], legend_label="a wheel locks")  # fmt: skip
        self.k_span = Span(dimension="width", line_color=SERIES_COLOURS[0], line_dash="dashed",
                           location=math.nan)  # fmt: skip
        self.z_span = Span(dimension="width", line_color="#000000", location=math.nan)
        self.fig_sweep.add_layout(self.k_span)
        self.fig_sweep.add_layout(self.z_span)
        self.fig_sweep.add_tools(HoverTool(tooltips=[("p", "@p{0.000} bar"), ("z", "@z{0.0000}")]))
        style_legend(self.fig_sweep)

    def figures(self):
        return [self.fig_gain, self.fig_epsilon, self.fig_sweep]

    # ------------------------------------------------------------------- wiring
    def _wire(self) -> None:
        self.map_x.param.watch(lambda event: self._on_axis("map_x", event.new), "value")
        self.map_y.param.watch(lambda event: self._on_axis("map_y", event.new), "value")
        self.compute_map.on_click(lambda event: self.start_heat_map())
        self.run_utilisation.on_click(lambda event: self.start_utilisation())

    def on_field(self, key: str, text) -> None:
        """A heat-map number field was committed."""
        self.state.set_map_value(key, text)
        self.page._refresh_errors()

    def _on_axis(self, key: str, value) -> None:
        if self.page._syncing:
            return
        settings = self.state.map_settings
        settings.values[key] = value
        side = key[-1]
        # a new input starts from its own usual range
        defaults = {"vertical_load": (1000, 5000), "control_pressure_bar": (2, 8),
                    "initial_speed": (5, 25)}[value]  # fmt: skip
        for part, number in zip(("from", "to"), defaults, strict=True):
            settings.values[f"map_{side}_{part}"] = number
        self.sync()
        self.state.check_fields()
        self.page._refresh_errors()

    def sync(self) -> None:
        """Copy the heat-map settings into the widgets (labels follow the chosen input)."""
        settings = self.state.map_settings
        page = self.page
        page._syncing = True
        try:
            self.map_x.value = settings.values.get("map_x")
            self.map_y.value = settings.values.get("map_y")
            for key in MAP_NUMBER_KEYS:
                page.fields[key].label = settings.spec(key).title
                page._set_field_text(key, settings.values.get(key))
        finally:
            page._syncing = False

    def refresh_errors(self) -> None:
        errors = self.state.errors
        show_error(self.map_error, errors.get("map_x") or errors.get("map_y"))

    # ----------------------------------------------------------------- heat map
    def start_heat_map(self) -> None:
        """Plan the heat map and hand its groups to the runner (a few at a time)."""
        plan = self.state.start_heat_map()
        self.page._refresh_errors()
        if plan is None:
            show_error(self.map_error, self.state.errors.get(
                "map_x", "Correct the fields marked first (their messages say how)"))  # fmt: skip
            return
        show_error(self.map_error, None)
        self._token += 1
        self._plan = plan
        self._pending = list(plan.groups)
        self._in_flight = 0
        self.compute_map.disabled = True
        self.draw_heat_map()
        self._submit_more(self._token)

    def _workers(self) -> int:
        return max(1, int(getattr(self.page.context.runner, "size", 1)))

    def _submit_more(self, token: int) -> None:
        # at most one group per worker in the queue: another student's run waits behind
        # one group, not the whole map
        while token == self._token and self._pending and self._in_flight < self._workers():
            group = self._pending.pop(0)
            self._in_flight += 1
            rigs = [self._plan.rigs[i] for i in group]
            self.page.run_task(tasks.envelope_group, rigs, budget=GROUP_TIME_BUDGET,
                               done=partial(self._group_done, token, group))  # fmt: skip

    def _group_done(self, token: int, group, future) -> None:
        if token != self._token:
            return  # a newer map replaced this one
        self._in_flight -= 1
        heat_map = self.state.heat_map
        try:
            heat_map.take(self._plan, group, future.result())
        except Exception as error:  # noqa: BLE001 - shown next to the button
            heat_map.failed = self.state.experiment_error("Heat map", error, GROUP_TIME_BUDGET)
            self._pending = []
        if heat_map.failed or (not self._pending and self._in_flight == 0):
            self.compute_map.disabled = False
            self.page._after_run()
        self.draw_heat_map()
        self._submit_more(token)

    def draw_heat_map(self) -> None:
        heat_map = self.state.heat_map
        if heat_map is None:
            return
        xs, ys = np.meshgrid(heat_map.x_values, heat_map.y_values)
        gain, epsilon = heat_map.grid("gain"), heat_map.grid("epsilon")
        d_off, d_on = heat_map.grid("stopping_distance_off"), heat_map.grid("stopping_distance_on")

        def texts(values, digits, quiet=None):
            out = ["" if not math.isfinite(v) else f"{v:.{digits}f}" for v in values.ravel()]
            if quiet is not None:
                out = [f"({t})" if t and q else t for t, q in zip(out, quiet, strict=True)]
            return out

        # ε where ABS off locks no wheel is no R13 figure (its test needs a pressure that
        # locks): shown in brackets
        quiet = [point is not None and not point["abs_off_locks"] for point in heat_map.points]

        # where ABS off still turns at the run's end its distance is a lower bound
        gain_text = [
            f"≥{text}" if text and point is not None and point["stopping_time_off"] is None
            else text
            for text, point in zip(texts(gain, 1), heat_map.points, strict=True)
        ]  # fmt: skip
        self.map_source.data = {
            "x": xs.ravel(), "y": ys.ravel(), "gain": gain.ravel(), "epsilon": epsilon.ravel(),
            "d_off": d_off.ravel(), "d_on": d_on.ravel(), "gain_text": gain_text,
            "epsilon_text": texts(epsilon, 2, quiet),
        }  # fmt: skip
        width = _cell(heat_map.x_values)
        height = _cell(heat_map.y_values)
        for rect in self.rects.values():
            rect.glyph.width, rect.glyph.height = width, height
        finite = gain[np.isfinite(gain)]
        if finite.size:
            reach = max(abs(float(finite.min())), abs(float(finite.max())), 1e-3)
            self.gain_mapper.low, self.gain_mapper.high = -reach, reach
        self.epsilon_mapper.low, self.epsilon_mapper.high = 0.5, 1.0
        for fig in (self.fig_gain, self.fig_epsilon):
            fig.xaxis.axis_label = heat_map.axis_title("x")
            fig.yaxis.axis_label = heat_map.axis_title("y")
        done, total = heat_map.done_points, len(heat_map.points)
        if heat_map.failed:
            text = f"{done} of {total} points; {heat_map.failed}"
        elif heat_map.finished:
            text = f"All {total} points computed (ABS on and off, and R13's ε at each)."
        else:
            text = f"Computing: {done} of {total} points…"
        self.map_progress.object = (
            f'<span data-done="{done}" data-total="{total}">{html.escape(text)}</span>'
        )

    # -------------------------------------------------------------- utilisation
    def start_utilisation(self) -> None:
        rig = self.state.validate()
        self.page._refresh_errors()
        if rig is None:
            show_error(self.utilisation_error, "Correct the fields marked first")
            return
        show_error(self.utilisation_error, None)
        self.run_utilisation.disabled = True
        self.utilisation_pane.object = '<span class="vdlab-busy">Running the sweep…</span>'
        self.page.run_task(tasks.utilisation, rig, budget=UTILISATION_TIME_BUDGET,
                           done=self._utilisation_done)  # fmt: skip

    def _utilisation_done(self, future) -> None:
        self.run_utilisation.disabled = False
        try:
            self.state.utilisation = utilisation_summary(future.result())
        except Exception as error:  # noqa: BLE001 - shown next to the button
            message = self.state.experiment_error("R13 test", error, UTILISATION_TIME_BUDGET)
            show_error(self.utilisation_error, message)
            self.utilisation_pane.object = ""
            return
        self.page._after_run()
        self.draw_utilisation()

    def draw_utilisation(self) -> None:
        summary = self.state.utilisation
        if not summary:
            return
        self.utilisation_pane.object = render_utilisation(summary)
        for locks, source in self.sweep_sources.items():
            rows = [(p, z) for p, lock, z in summary.get("sweep", [])
                    if bool(lock) == locks and z is not None]  # fmt: skip
            source.data = {"p": np.array([r[0] for r in rows], float),
                           "z": np.array([r[1] for r in rows], float)}  # fmt: skip
        self.k_span.location = summary["k_peak"]
        self.z_span.location = summary["z_abs"]

    # ------------------------------------------------------------------- layout
    def heat_map_tab(self):
        boxes = self.page.field_boxes
        axis_rows = [
            pn.Row(select, boxes[f"map_{side}_from"], boxes[f"map_{side}_to"],
                   boxes[f"map_{side}_points"], sizing_mode="stretch_width")
            for side, select in (("x", self.map_x), ("y", self.map_y))
        ]  # fmt: skip
        controls = card(
            "Heat map: ABS on against off over two inputs",
            help_text(
                "Every other condition is the page's (sidebar). Each cell runs the "
                "stop with ABS on and off and measures R13's ε (about 1 s per row "
                "of 9 points on a shared machine)."
            ),  # fmt: skip
            *axis_rows,
            pn.Row(self.compute_map, self.map_progress.panel, sizing_mode="stretch_width"),
            self.map_error,
        )
        maps = pn.Row(
            pn.pane.Bokeh(self.fig_gain, sizing_mode="stretch_width"),
            pn.pane.Bokeh(self.fig_epsilon, sizing_mode="stretch_width"),
            sizing_mode="stretch_width",
        )
        return pn.Column(controls, card("Heat maps (hover a cell for its values)", maps),
                         sizing_mode="stretch_width")  # fmt: skip

    def utilisation_tab(self):
        return pn.Column(
            card(
                "Adhesion utilisation (UNECE R13 Annex 13)",
                help_text(
                    "k_peak: the best braking rate a constant pressure reaches without "
                    "a lock (ECU off, pressure sweep); z_abs: the rate with the ABS; "
                    "both over 0.8 v0 to 0.4 v0. R13 asks ε ≥ 0.75."
                ),  # fmt: skip
                self.run_utilisation,
                self.utilisation_error,
                pn.Row(
                    pn.Column(self.utilisation_pane.panel, width=430),
                    pn.pane.Bokeh(self.fig_sweep, sizing_mode="stretch_width"),
                    sizing_mode="stretch_width",
                ),  # fmt: skip
            ),
            sizing_mode="stretch_width",
        )


def _cell(values) -> float:
    if len(values) < 2:
        return 1.0
    return abs(float(values[1]) - float(values[0])) or 1.0


def render_utilisation(summary: dict) -> str:
    """The R13 result as an HTML table (quantity, value, unit)."""
    rows = "".join(
        f'<tr data-quantity="{html.escape(name)}"><td style="padding:2px 8px">'
        f'{html.escape(name)}</td><td style="padding:2px 8px;text-align:right">'
        f'{html.escape(value)}</td><td style="padding:2px 8px;color:{MUTED_COLOUR}">'
        f"{html.escape(unit)}</td></tr>"
        for name, value, unit in utilisation_rows(summary)
    )
    return (
        '<table class="vdlab-utilisation-table" style="border-collapse:collapse;'
        f'font-size:13px;width:100%">{rows}</table>'
    )
