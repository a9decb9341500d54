"""The cornering page's figures: two time plots (or one XY plot) of the chosen outputs and
the trajectory, with the faded earlier runs, the vehicle outlines, hover and crosshair
readouts and a marker at each model's peak with its value.

The figures are built once per page; a run only replaces the data of their sources. The
time plots' sources hold what the screen can show (decimated, :mod:`vdlab.gui.decimation`)
and are re-decimated from the run's full data when the student zooms or pans.
"""

from __future__ import annotations

import html

import numpy as np
from bokeh.models import ColumnDataSource, CrosshairTool, HoverTool, Label, Span

from vdlab.gui.cornering_fields import OUTPUTS, TIME_OUTPUT, axis_label, format_number
from vdlab.gui.style import (
    MODEL_COLOURS,
    MODEL_LABELS,
    MUTED_COLOUR,
    faded,
    new_figure,
)

MODELS = ("linear", "nonlinear")
OVERLAY_STRENGTH = 0.55
LINE_WIDTHS = {"linear": 4.0, "nonlinear": 2.0}
# The linear line is drawn wider and under the non-linear one, so where both models agree
# a blue rim shows around the vermillion line instead of one hiding the other. Faded runs
# use opaque tints of the same colours at one width (thin rims of two tints read as grey).
OVERLAY_DASHES = ("dashed", "dotted", "dashdot")
_SVG_DASHES = {"dashed": "6 4", "dotted": "2 3", "dashdot": "6 3 2 3"}
OVERLAY_LEGEND_HEIGHT = 62
"""Height of the faded runs' list [px], fixed so that a new label never re-lays out the page."""
TIME_HEIGHT = 270
_EMPTY_RUN = ("t", "a", "b")
_OVERLAY_COLUMNS = ("t", "a", "b", "X", "Y")
_PEAK_KEYS = ("t", "v", "colour")
_NO_POINTS = np.zeros(0, np.float32)


def _empty(keys) -> dict:
    return {key: np.zeros(0, np.float32) for key in keys}


CLOSE_PEAKS = 0.15
"""Two peaks of one sign closer than this fraction of the larger one [-] are less than
about 25 px apart on a time plot (its range spans the peak plus padding over about 200 px):
their labels stack from the same height, or a 14 px step would not keep them apart."""


def _stack_close_labels(rows: list) -> None:
    """Anchor the value labels of two close peaks of one sign at the inner peak (the one
    nearer zero, on the side the labels go), so that their steps of 14 px stack them."""
    if any(row is None for row in rows) or len(rows) != 2:
        return
    values = [row["v"] for row in rows]
    if (values[0] >= 0) != (values[1] >= 0):
        return
    if abs(values[0] - values[1]) > CLOSE_PEAKS * max(abs(values[0]), abs(values[1])):
        return
    inner = min(values) if values[0] >= 0 else max(values)
    for row in rows:
        row["anchor"] = inner


class CorneringFigures:
    """The page's Bokeh figures and sources for ``overlay_limit`` faded runs."""

    def __init__(self, first: str, second: str, overlay_limit: int):
        self.overlay_limit = overlay_limit
        self.sources = {m: ColumnDataSource(_empty(_EMPTY_RUN), name=f"run-{m}") for m in MODELS}
        self.path_sources = {
            m: ColumnDataSource(_empty(("X", "Y")), name=f"path-{m}") for m in MODELS
        }
        # One source (and one glyph renderer per plot) for both models' outlines, one for
        # their peaks and one for every faded run: BokehJS re-styles every glyph renderer
        # whose data change and rewrites its position style sheet on every paint, which
        # cost more than drawing their few points (see docs/gui.md).
        self.outline_source = ColumnDataSource({"xs": [], "ys": [], "colour": []}, name="outlines")
        self._outline_rows: dict = {m: {"xs": [], "ys": []} for m in MODELS}
        self.peak_sources = {
            plot: ColumnDataSource({key: [] for key in _PEAK_KEYS}, name=f"peak-{plot}")
            for plot in ("first", "second")
        }
        self._peak_rows: dict = {}
        self.peak_labels: dict = {}
        """``(plot, model)`` → the Label with the value of the model's peak."""
        rows = [(slot, model) for slot in range(overlay_limit) for model in MODELS]
        self.overlay_source = ColumnDataSource(
            {**{key: [_NO_POINTS] * len(rows) for key in _OVERLAY_COLUMNS},
             "colour": [faded(MODEL_COLOURS[m], OVERLAY_STRENGTH) for _, m in rows],
             "dash": [OVERLAY_DASHES[slot % 3] for slot, _ in rows]},
            name="overlays",
        )  # fmt: skip
        self._overlay_rows: list[dict | None] = [None] * len(rows)
        """Each row's arrays (row = slot * 2 + model index), None for an unused slot."""
        self._shown = {m: True for m in MODELS}
        first_spec, second_spec = OUTPUTS[first], OUTPUTS[second]
        self.fig_first = new_figure(
            first_spec.label, axis_label(TIME_OUTPUT), axis_label(first_spec), height=TIME_HEIGHT
        )
        self.fig_first.name = "plot-first"
        self.fig_second = new_figure(
            second_spec.label, axis_label(TIME_OUTPUT), axis_label(second_spec),
            height=TIME_HEIGHT, x_range=self.fig_first.x_range,
        )  # fmt: skip
        self.fig_xy = new_figure(
            f"{second_spec.label} against {first_spec.label}",
            axis_label(first_spec), axis_label(second_spec), height=2 * TIME_HEIGHT,
        )  # fmt: skip
        self.fig_path = new_figure(
            "Trajectory (seen from above)", "Global X [m]", "Global Y [m], positive to the right",
            height=2 * TIME_HEIGHT, match_aspect=True,
        )  # fmt: skip
        # SAE: Y points to the right of the start heading; drawing it downwards makes the
        # plot a view from above, so a right turn looks like one.
        self.fig_path.y_range.flipped = True
        self.model_renderers: dict[str, list] = {m: [] for m in MODELS}
        self._visible: dict[str, bool] = {}
        self.overlay_renderers: list = []
        self._build_lines()
        self._build_readouts()

    def figures(self) -> dict:
        """``{"first", "second", "xy", "path"}`` → figure."""
        return {"first": self.fig_first, "second": self.fig_second, "xy": self.fig_xy,
                "path": self.fig_path}  # fmt: skip

    def _build_lines(self) -> None:
        plots = (
            (self.fig_first, "t", "a", self.sources),
            (self.fig_second, "t", "b", self.sources),
            (self.fig_xy, "a", "b", self.sources),
            (self.fig_path, "X", "Y", self.path_sources),
        )
        for fig, x, y, sources in plots:
            self.overlay_renderers.append(fig.multi_line(
                x, y, source=self.overlay_source, line_color="colour", line_dash="dash",
                line_width=2.5,
            ))  # fmt: skip
            for model in MODELS:
                line = fig.line(
                    x, y, source=sources[model], color=MODEL_COLOURS[model],
                    line_width=LINE_WIDTHS[model],
                    name=f"line-{model}",
                )  # fmt: skip
                self.model_renderers[model].append(line)
            if fig is self.fig_path:
                fig.patches("xs", "ys", source=self.outline_source, fill_color="colour",
                            fill_alpha=0.25, line_color="colour", line_width=1.5)  # fmt: skip
            # No Bokeh legend: one static HTML legend serves every plot
            # (:func:`model_legend_html`) and the faded runs are listed in HTML under the
            # trajectory (:func:`overlay_legend_html`). A Bokeh legend re-creates its items'
            # canvases whenever a renderer's data change, which cost a third of the
            # browser's script time of a run.
            for range_ in (fig.x_range, fig.y_range):
                if hasattr(range_, "only_visible"):
                    range_.only_visible = True
                # The browser's autoscaled bounds stay in the browser: sent back, they were
                # a message per range and run (10 ms of the browser's time) that the server
                # never reads; a zoom reaches the server as a RangesUpdate event.
                range_.syncable = False

    def _build_readouts(self) -> None:
        # One vertical line follows the mouse across both time plots (they share the time
        # axis); the hover box lists each model's value at that instant.
        shared = Span(dimension="height", line_color="#5F6368", line_dash="dotted")
        for name, fig, column in (("first", self.fig_first, "a"),
                                  ("second", self.fig_second, "b")):  # fmt: skip
            fig.add_tools(CrosshairTool(overlay=shared, dimensions="height"))
            lines = [renderer for model in MODELS for renderer in self.model_renderers[model]
                     if renderer in fig.renderers and hasattr(renderer.glyph, "line_width")]  # fmt: skip
            hover = HoverTool(renderers=lines, mode="vline", name=f"hover-{name}",
                              tooltips=[("t", "@t{0.000} s"), ("value", f"@{column}{{0.0000}}")])  # fmt: skip
            fig.add_tools(hover)
            source = self.peak_sources[name]
            fig.scatter("t", "v", source=source, size=9, marker="circle", fill_color="white",
                        line_color="colour", line_width=2.5)  # fmt: skip
            # The values are Label annotations, not a text glyph: BokehJS lays out a text
            # glyph's labels again in each of its five glyph views (the selected, muted,
            # ... variants) on every data change, 20 ms of the browser's CPU per run for
            # the four labels (docs/gui.md).
            for model in MODELS:
                label = Label(x=0.0, y=0.0, text="", visible=False, text_font_size="12px",
                              text_color=MODEL_COLOURS[model], text_baseline="middle",
                              name=f"peak-label-{name}-{model}")  # fmt: skip
                fig.add_layout(label)
                self.peak_labels[(name, model)] = label
        path_lines = [r for m in MODELS for r in self.model_renderers[m]
                      if r in self.fig_path.renderers and hasattr(r.glyph, "line_width")
                      and not hasattr(r.glyph, "fill_alpha")]  # fmt: skip
        self.fig_path.add_tools(HoverTool(renderers=path_lines, tooltips=[
            ("X", "@X{0.00} m"), ("Y", "@Y{0.00} m")]))  # fmt: skip

    # -------------------------------------------------------------- updates
    def set_outputs(self, first: str, second: str) -> None:
        """Titles, axis labels and hover texts of the chosen outputs."""
        first_spec, second_spec = OUTPUTS[first], OUTPUTS[second]
        self.fig_first.title.text = first_spec.label
        self.fig_first.yaxis.axis_label = axis_label(first_spec)
        self.fig_second.title.text = second_spec.label
        self.fig_second.yaxis.axis_label = axis_label(second_spec)
        self.fig_xy.title.text = f"{second_spec.label} against {first_spec.label}"
        self.fig_xy.xaxis.axis_label = axis_label(first_spec)
        self.fig_xy.yaxis.axis_label = axis_label(second_spec)
        for fig, column, spec in ((self.fig_first, "a", first_spec),
                                  (self.fig_second, "b", second_spec)):  # fmt: skip
            for tool in fig.select(type=HoverTool):
                tool.tooltips = [("t", "@t{0.000} s"),
                                 (f"{spec.label}", f"@{column}{{0.0000}} {spec.unit}")]  # fmt: skip

    def draw_run(self, state, first: str, second: str, pixels=None) -> None:
        """The current run's sources (time plots, trajectory, outlines, peaks); the traces
        the worker made are used when they were made for these outputs."""
        outcome = state.outcome
        ready = (
            outcome is not None
            and outcome.view is not None
            and outcome.traces
            and (outcome.view.first, outcome.view.second) == (first, second)
        )
        for model in MODELS:
            if ready and model in outcome.traces:
                traces = outcome.traces[model]
                self.sources[model].data = {key: traces[key] for key in ("t", "a", "b")}
                self.path_sources[model].data = {key: traces[key] for key in ("X", "Y")}
            else:
                self.sources[model].data = state.plot_series(model, first, second, pixels=pixels)
                self.path_sources[model].data = state.path_series(model, pixels=pixels)
            self._outline_rows[model] = state.vehicle_outlines(model)
        self._send_outlines()
        self.draw_peaks(state, first, second)

    def _send_outlines(self) -> None:
        # Plain lists: a few corners each, which as arrays were one websocket frame apiece.
        data = {"xs": [], "ys": [], "colour": []}
        for model in MODELS:
            if self._shown[model]:
                rows = self._outline_rows[model]
                data["xs"] += [np.asarray(x, dtype=float).tolist() for x in rows["xs"]]
                data["ys"] += [np.asarray(y, dtype=float).tolist() for y in rows["ys"]]
                data["colour"] += [MODEL_COLOURS[model]] * len(rows["xs"])
        self.outline_source.data = data

    def draw_window(self, state, first: str, second: str, window, pixels=None) -> None:
        """Re-decimate the time plots for the window ``(low, high)`` [s] a zoom shows."""
        for model in MODELS:
            self.sources[model].data = state.plot_series(
                model, first, second, window=window, pixels=pixels
            )

    def draw_peaks(self, state, first: str, second: str) -> None:
        """A marker and its value at each model's largest magnitude, per time plot."""
        for name, output in (("first", first), ("second", second)):
            unit = OUTPUTS[output].unit
            for index, model in enumerate(MODELS):
                found = state.peak(model, output)
                row = None
                if found is not None:
                    time, value, end = *found, state.end_time()
                    # The values go inside the plot: below a positive peak, above a
                    # negative one, the second model's further out so that two peaks at
                    # the same place stack; left of a peak in the run's second half.
                    step = 14 * (index + 1)
                    right_half = end is not None and time > 0.5 * end
                    row = {"t": time, "v": value,
                           "text": f"{format_number(value)} {unit} at {time:.3g} s",
                           "dx": -8 if right_half else 8, "dy": step if value >= 0 else -step,
                           "align": "right" if right_half else "left",
                           "colour": MODEL_COLOURS[model], "anchor": value}  # fmt: skip
                self._peak_rows[(name, model)] = row
            _stack_close_labels([self._peak_rows[(name, model)] for model in MODELS])
        self._send_peaks()

    def _send_peaks(self) -> None:
        for name, source in self.peak_sources.items():
            rows = [self._peak_rows.get((name, model)) for model in MODELS
                    if self._shown[model]]  # fmt: skip
            rows = [row for row in rows if row is not None]
            source.data = {key: [row[key] for row in rows] for key in _PEAK_KEYS}
            for model in MODELS:
                label, row = self.peak_labels[(name, model)], self._peak_rows.get((name, model))
                if row is None or not self._shown[model]:
                    label.visible = False
                    continue
                # Bokeh sends only the properties whose value changed; a Label's y offset
                # points up, ``dy`` [px] down.
                label.update(x=row["t"], y=row["anchor"], text=row["text"], x_offset=row["dx"],
                             y_offset=-row["dy"], text_align=row["align"], visible=True)  # fmt: skip

    def draw_overlays(self, state, slots: dict, first: str, second: str, force: bool) -> dict:
        """Show the session's overlays; only a newly kept run's rows get new data.

        ``slots`` maps an overlay's run number to its slot (kept between calls, so one run
        sends one slot's data and keeps its line dash); returns the updated mapping.
        ``force`` re-sends every slot (the outputs changed).
        """
        overlays = state.overlays
        alive = {overlay.number for overlay in overlays}
        freed = [slot for number, slot in slots.items() if number not in alive]
        slots = {number: slot for number, slot in slots.items() if number in alive}
        free = [slot for slot in range(self.overlay_limit) if slot not in slots.values()]
        changed = set()
        for slot in freed:
            for index in range(len(MODELS)):
                self._overlay_rows[slot * len(MODELS) + index] = None
                changed.add(slot * len(MODELS) + index)
        for overlay in overlays:
            fresh = overlay.number not in slots
            if fresh:
                slots[overlay.number] = free.pop(0)
            if fresh or force:
                slot = slots[overlay.number]
                for index, model in enumerate(MODELS):
                    columns = overlay.columns.get(model)
                    row = slot * len(MODELS) + index
                    self._overlay_rows[row] = (
                        None if columns is None else _overlay_data(columns, first, second)
                    )
                    changed.add(row)
        self._send_overlays(None if force else changed)
        return slots

    def _send_overlays(self, rows=None) -> None:
        """Send the overlay rows ``rows`` as a patch (None: the whole source), each empty
        if unused or its model is hidden."""

        def shown(row):
            data = self._overlay_rows[row]
            if data is None or not self._shown[MODELS[row % len(MODELS)]]:
                return dict.fromkeys(_OVERLAY_COLUMNS, _NO_POINTS)
            return data

        if rows is None:
            everything = [shown(row) for row in range(len(self._overlay_rows))]
            self.overlay_source.data = {
                **{key: [data[key] for data in everything] for key in _OVERLAY_COLUMNS},
                "colour": self.overlay_source.data["colour"],
                "dash": self.overlay_source.data["dash"],
            }
        elif rows:
            patches = {key: [] for key in _OVERLAY_COLUMNS}
            for row in sorted(rows):
                data = shown(row)
                for key in _OVERLAY_COLUMNS:
                    patches[key].append((row, data[key]))
            self.overlay_source.patch(patches)

    def apply_visibility(self, shown: dict) -> None:
        """Show each model's lines per its checkbox; its outlines, peaks and faded runs
        are left out of their shared sources.

        Only what changes is sent (the state is kept here: reading a Bokeh property back
        costs as much as setting it).
        """
        for model in MODELS:
            self._set_visible(self.model_renderers[model], shown[model])
        if dict(shown) != self._shown:
            self._shown = dict(shown)
            self._send_overlays()
            self._send_outlines()
            self._send_peaks()

    def _set_visible(self, renderers, visible: bool) -> None:
        for renderer in renderers:
            if self._visible.get(renderer.id, True) != visible:
                renderer.visible = visible
                self._visible[renderer.id] = visible


def _overlay_data(columns, first: str, second: str) -> dict:
    """An overlay's five columns (t, a, b in display units; X, Y) on its own samples (an
    overlay is already decimated, and not re-decimated on zoom: it is a reference)."""
    a = columns[first] * np.float32(OUTPUTS[first].factor)
    b = columns[second] * np.float32(OUTPUTS[second].factor)
    return {"t": columns["time"], "a": a.astype(np.float32), "b": b.astype(np.float32),
            "X": columns["x"], "Y": columns["y"]}  # fmt: skip


def overlay_legend_html(state, slots: dict) -> str:
    """The faded runs' labels, newest first, each with its line dash: what differs from
    the current run (e.g. "run 4: V_x 22 m/s")."""
    items = []
    for overlay in sorted(state.overlays, key=lambda o: -o.number):
        slot = slots.get(overlay.number)
        if slot is None:
            continue
        dash = _SVG_DASHES[OVERLAY_DASHES[slot % 3]]
        lines = "".join(
            f'<line x1="0" y1="{y}" x2="34" y2="{y}" stroke="{faded(MODEL_COLOURS[m], OVERLAY_STRENGTH)}" '
            f'stroke-width="2.5" stroke-dasharray="{dash}"/>'
            for m, y in zip(MODELS, (3, 9), strict=True)
        )
        items.append(
            f'<div class="vdlab-overlay-item" data-run="{overlay.number}" '
            'style="white-space:nowrap;overflow:hidden;text-overflow:ellipsis">'
            f'<svg width="34" height="12" style="vertical-align:middle;margin-right:6px">{lines}</svg>'
            f"{html.escape(state.overlay_label(overlay))}</div>"
        )
    if not items:
        items = [f'<div style="color:{MUTED_COLOUR}">Earlier runs appear here, faded.</div>']
    return (
        f'<div class="vdlab-overlays" style="font-size:12.5px;line-height:1.6;'
        f'height:{OVERLAY_LEGEND_HEIGHT}px;overflow:hidden">{"".join(items)}</div>'
    )


def model_legend_html() -> str:
    """The legend of every plot: each model's line (the linear one wider, under the
    non-linear one) and the peak marker."""
    items = []
    for model in MODELS:
        width = LINE_WIDTHS[model]
        items.append(
            f'<span style="margin-right:18px;white-space:nowrap"><svg width="30" height="10" '
            f'style="vertical-align:middle;margin-right:5px"><line x1="0" y1="5" x2="30" y2="5" '
            f'stroke="{MODEL_COLOURS[model]}" stroke-width="{width}"/></svg>'
            f"{html.escape(MODEL_LABELS[model])} model</span>"
        )
    items.append(
        '<span style="white-space:nowrap"><svg width="14" height="14" '
        'style="vertical-align:middle;margin-right:5px"><circle cx="7" cy="7" r="4.5" '
        f'fill="white" stroke="{MUTED_COLOUR}" stroke-width="2"/></svg>'
        "largest magnitude of each model, with its value</span>"
    )
    return f'<div class="vdlab-model-legend" style="font-size:13px">{"".join(items)}</div>'
