"""The cornering page's view in-process (Panel objects, no browser): widgets forward their
text, runs redraw the Bokeh sources, messages sit next to their field."""

import io

import numpy as np
import panel as pn
import pytest
from page_actions import commit, upload

from vdlab import cornering as core
from vdlab.gui import app as app_module
from vdlab.gui.cornering_figures import CLOSE_PEAKS
from vdlab.gui.cornering_page import CorneringPage, create_page
from vdlab.gui.cornering_state import CorneringSession
from vdlab.gui.pages import PAGES, PageEntry


@pytest.fixture
def page():
    # 2 s runs keep the tests fast; every run its own history row.
    session = CorneringSession(burst_seconds=0)
    session.set_value("end_time", "2")
    return CorneringPage(session)


def test_initial_page_shows_a_run(page):
    assert page.state.run_number == 1
    assert len(page.figures.sources["nonlinear"].data["t"]) > 0
    assert 'data-run="1"' in page.status.object


def test_speed_change_recalculates_and_updates_the_sources(page):
    before = np.array(page.figures.sources["nonlinear"].data["b"])
    commit(page.fields["speed"], 30)
    assert page.state.run_number == 2
    after = np.array(page.figures.sources["nonlinear"].data["b"])
    assert after.max() > before.max()  # more speed, more yaw rate at the same steer


def test_feedback_shows_the_json_numbers(page):
    commit(page.fields["speed"], 25)
    data = page.state.outcome.json
    assert repr(data["understeer_gradient"]) in page.feedback_pane.object
    assert 'data-run="2"' in page.history_pane.object


def test_bad_text_shows_its_message_next_to_the_field_and_keeps_the_results(page):
    outcome = page.state.outcome
    commit(page.fields["mass"], "abc")
    field = page.fields["mass"]
    assert field.message.startswith("Mass m [kg]: 'abc' is not a number")
    assert page.state.outcome is outcome
    commit(page.fields["mass"], "1400")
    assert field.message == ""
    assert page.state.outcome is not outcome


def test_live_off_waits_for_the_calculate_button(page):
    page.live_box.value = False
    commit(page.fields["speed"], 12)
    assert page.state.run_number == 1
    page.calculate.clicks += 1
    assert page.state.run_number == 2


def test_speed_unit_toggle_converts_the_field_without_a_new_run(page):
    page.speed_unit.value = "km/h"
    assert float(page.fields["speed"].text) == pytest.approx(72.0)  # 20 m/s * 3.6
    assert page.fields["speed"].label == "Forward speed V_x [km/h]"
    assert page.state.run_number == 1
    commit(page.fields["speed"], 90)
    assert page.state.last_inputs.speed == pytest.approx(25.0)


def test_model_checkboxes_hide_one_colour_everywhere(page):
    from vdlab.gui.cornering_fields import format_number
    from vdlab.gui.cornering_figures import MODELS
    from vdlab.gui.style import MODEL_COLOURS

    commit(page.fields["speed"], 22)  # run 1 becomes the faded run of slot 0
    figures = page.figures

    def overlay_points():  # points per overlay row (row = slot * 2 + model: linear first)
        return [len(t) for t in figures.overlay_source.data["t"]]

    def peak_colours():
        return [figures.peak_sources[plot].data["colour"] for plot in ("first", "second")]

    def outline_colours():
        return set(figures.outline_source.data["colour"])

    def labelled():  # the peaks whose value is written next to the marker
        return {key for key, label in figures.peak_labels.items() if label.visible}

    both = overlay_points()
    assert both[0] > 0 and both[1] > 0 and not any(both[2:])  # only slot 0 in use
    assert peak_colours() == [[MODEL_COLOURS["linear"], MODEL_COLOURS["nonlinear"]]] * 2
    assert labelled() == {(plot, m) for plot in ("first", "second") for m in MODELS}
    time, value = page.state.peak("nonlinear", page.first_output.value)
    _, linear_value = page.state.peak("linear", page.first_output.value)
    label = figures.peak_labels[("first", "nonlinear")]
    # two close peaks of one sign label from the inner one (test below), else their own
    close = abs(value - linear_value) <= CLOSE_PEAKS * max(abs(value), abs(linear_value))
    inner = min(value, linear_value) if value >= 0 else max(value, linear_value)
    assert (label.x, label.y) == (time, inner if close else value)
    assert label.text.startswith(format_number(value)) and label.text.endswith(f"at {time:.3g} s")
    page.show_model["linear"].value = False
    assert all(not r.visible for r in figures.model_renderers["linear"])
    assert all(r.visible for r in figures.model_renderers["nonlinear"])
    # The outlines, faded runs and peaks of both models share sources: the hidden
    # model's rows go.
    assert overlay_points() == [0, both[1], *both[2:]]
    assert peak_colours() == [[MODEL_COLOURS["nonlinear"]]] * 2
    assert outline_colours() == {MODEL_COLOURS["nonlinear"]}
    assert labelled() == {("first", "nonlinear"), ("second", "nonlinear")}
    commit(page.fields["speed"], 24)  # a new faded run while hidden stays hidden
    assert overlay_points()[2] == 0 and overlay_points()[3] > 0
    page.show_model["linear"].value = True
    shown = overlay_points()
    assert shown[0] == both[0] and shown[2] > 0 and shown[3] > 0
    assert peak_colours() == [[MODEL_COLOURS["linear"], MODEL_COLOURS["nonlinear"]]] * 2
    assert outline_colours() == {MODEL_COLOURS["linear"], MODEL_COLOURS["nonlinear"]}
    assert len(labelled()) == 4


def test_the_labels_of_two_close_peaks_stack_from_the_inner_one():
    from vdlab.gui.cornering_figures import _stack_close_labels

    def rows(*values):
        return [{"v": v, "anchor": v} for v in values]

    close = rows(-1.859, -1.965)  # the lateral velocities of a 30 m/s step: 5.4 % apart
    _stack_close_labels(close)
    assert [row["anchor"] for row in close] == [-1.859, -1.859]  # above a negative peak
    positive = rows(9.923, 9.907)
    _stack_close_labels(positive)
    assert [row["anchor"] for row in positive] == [9.907, 9.907]  # below a positive peak
    for apart in (rows(10.0, 8.0), rows(1.0, -1.0)):  # 20 % apart; opposite sides
        _stack_close_labels(apart)
        assert [row["anchor"] for row in apart] == [row["v"] for row in apart]
    one = [None, {"v": 2.0, "anchor": 2.0}]  # a hidden or empty model
    _stack_close_labels(one)
    assert one[1]["anchor"] == 2.0


def test_every_axis_label_carries_a_unit(page):
    for fig in page.figures.figures().values():
        for axis in (*fig.xaxis, *fig.yaxis):
            assert axis.axis_label.endswith("]") or "positive to the right" in axis.axis_label


def test_output_choice_and_xy_mode(page):
    page.first_output.value = "lateral_acceleration"
    full = page.state.outcome.columns["linear"]["lateral_acceleration"]
    drawn = np.asarray(page.figures.sources["linear"].data["a"])
    assert drawn.max() == full.max()  # decimated, but the peak is kept
    assert page.figures.fig_first.yaxis[0].axis_label == "Lateral acceleration a_y [m/s²]"
    page.plot_mode.value = "xy"
    assert page.plot_column.objects == [page.plot_panes["xy"]]


def test_earlier_runs_become_overlays_listed_newest_first(page):
    for speed in (22, 24, 26):
        commit(page.fields["speed"], speed)
    text = page.overlay_legend.object
    assert text.index("run 3:") < text.index("run 2:") < text.index("run 1:")
    assert "V_x 24 m/s" in text
    page.clear_overlays.clicks += 1
    assert page.state.overlays == [] and "run 3:" not in page.overlay_legend.object


def test_zoom_redecimates_the_window(page):
    from bokeh.events import RangesUpdate

    page.figures.fig_first.x_range.start = 0.5
    page._on_zoom(RangesUpdate(page.figures.fig_first, x0=0.5, x1=0.7, y0=0.0, y1=1.0))
    time = np.asarray(page.figures.sources["nonlinear"].data["t"])
    # the window's 201 samples (and the margin) are all drawn, every 1 ms
    assert time[0] <= 0.5 and time[-1] >= 0.7 and np.all(np.diff(time) < 0.0011)


def test_preset_switch_loads_its_values(page):
    other = next(name for name in core.list_presets() if name != core.DEFAULT_PRESET)
    page.preset.value = other
    vehicle = core.load_preset(other)
    assert float(page.fields["mass"].text) == vehicle.mass
    assert page.state.run_number == 2


def test_exports_give_the_core_texts(page):
    text = page._vehicle_file().getvalue()
    assert core.vehicle_from_toml_text(text).mass == page.state.last_inputs.vehicle.mass


def test_uploads_go_through_the_widgets(page):
    upload(page.steer_upload, b"time,steer_deg\n0,0\n1,1.5\n2,1.5\n", "ramp.csv")
    assert page.steer_kind.value == "csv" and page.state.run_number == 2
    upload(page.vehicle_upload, b"this is not toml [", "bad.toml")
    assert page.vehicle_file_error.visible
    upload(page.vehicle_upload, b"", "empty.toml")
    assert "empty" in page.vehicle_file_error.object


def test_create_page_gives_separate_sessions():
    first, second = create_page(), create_page()
    assert first is not second


def test_every_listed_page_builds_and_a_typo_is_an_error():
    for entry in PAGES:
        assert callable(entry.load())
    with pytest.raises(ModuleNotFoundError):
        PageEntry("nope", "Nope lab", "vdlab.gui.nope_page").load()


def test_a_failing_page_shows_one_line_not_a_traceback():
    pane = app_module._failed_page(PAGES[0], RuntimeError("boom\nsecond line"))
    assert "boom" in pane.object and "second line" not in pane.object


def test_the_shell_builds_with_every_tab():
    options = app_module.ServeOptions(store=None, in_process=True)
    shell = app_module.create_app(PAGES, options)
    tabs = shell.objects[1]
    assert [name for name, _ in zip(tabs._names, tabs.objects, strict=True)] == [
        entry.title for entry in PAGES
    ]


def test_a_tab_shows_a_loading_indicator_until_its_page_is_built():
    options = app_module.ServeOptions(store=None, in_process=True)
    shell = app_module.create_app(PAGES, options)
    tabs = shell.objects[1]
    slugs = [entry.slug for entry in PAGES]
    abs_tab = tabs.objects[slugs.index("abs")]
    (loading,) = abs_tab.objects
    assert 'role="status"' in loading.object and "Loading the ABS lab" in loading.object
    # The shown tab is built (outside a server at once); a tab is built when first shown.
    assert not isinstance(tabs.objects[0].objects[0], pn.pane.HTML)
    tabs.active = slugs.index("abs")
    assert abs_tab.objects[0] is not loading and "Loading" not in str(abs_tab.objects[0])


def test_websocket_origins():
    assert app_module.allowed_origins("127.0.0.1", 5006) == ["127.0.0.1:5006", "localhost:5006"]
    assert "lab.example.org:5006" in app_module.allowed_origins(
        "127.0.0.1", 5006, ["lab.example.org"]
    )


def test_downloads_send_nothing_on_failure(page):
    from vdlab.gui.common import text_download

    def broken():
        raise ValueError("no good")

    assert text_download(broken, page.general_error, "cannot export") is None
    assert "cannot export: no good" in page.general_error.object
    assert isinstance(text_download(lambda: "ok", page.general_error, "x"), io.StringIO)


def test_time_plots_read_out_values_and_mark_each_models_peak(page):
    # For Fig. 19 a student compares peaks: hovering gives the values at an instant, and
    # each model's largest magnitude is marked with its value.
    from bokeh.models import HoverTool

    for fig in (page.figures.fig_first, page.figures.fig_second):
        hovers = [tool for tool in fig.tools if isinstance(tool, HoverTool)]
        assert hovers and any(name == "t" for name, _ in hovers[0].tooltips)
    output = page.first_output.value
    # Both models' markers share one source per plot (a row per shown model, in this
    # order); each value is a Label beside its marker.
    marker = page.figures.peak_sources["first"].data
    for row, model in enumerate(("linear", "nonlinear")):
        time, value = page.state.peak(model, output)
        assert marker["t"][row] == time and marker["v"][row] == value
        assert page.figures.peak_labels[("first", model)].text
