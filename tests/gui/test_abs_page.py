"""The ABS page: in-process widget tests (real Panel widgets, no browser) and one quick
browser test through the app shell."""

import re
from urllib.parse import urlparse

import numpy as np
import pytest
from page_actions import assert_no_plot_is_squashed, commit

from vdlab import abs_bench as core
from vdlab.gui import pages
from vdlab.gui.abs_page import AbsPage, create_page
from vdlab.gui.abs_state import AbsSession


@pytest.fixture
def page():
    return AbsPage(AbsSession(burst_seconds=0))


def test_initial_page_shows_both_runs(page):
    assert page.state.run_count == 1
    on = page.compare_sources[True].data["t"]
    off = page.compare_sources[False].data["t"]
    # paper rig: about 2.5 s with ABS, about 12 s without (the sources end at the stop)
    assert on[-1] == pytest.approx(2.5, rel=0.2)
    assert off[-1] == pytest.approx(12.0, rel=0.2)
    assert "ABS off" in page.results_pane.object and "ABS on" in page.results_pane.object


def test_changing_a_field_recalculates_into_the_same_sources(page):
    source = page.source
    before = np.array(source.data["v"])
    commit(page.fields["initial_speed"], 10.0)
    assert page.state.run_count == 2
    assert page.source is source
    assert source.data["v"][0] == pytest.approx(10.0)
    assert not np.array_equal(before[:10], source.data["v"][:10])


def test_abs_switch_redraws_without_a_new_run(page):
    page.abs_switch.value = False
    assert page.state.run_count == 1
    # ABS off: the chamber follows the control pressure up to 6 bar
    # ... settled long before the drums stop (first-order lag: 1 - p/p_final = 5e-4 after 1 s)
    assert page.source.data["pch"][-1] == pytest.approx(6.0, rel=1e-3)
    assert "ABS off" in page.fig_speed.title.text
    page.abs_switch.value = True
    regulating = page.source.data["t"] < 2.0  # before the low-speed cut-out
    assert page.source.data["pch"][regulating].max() < 4.0  # modulated below the command


def test_bad_input_shows_inline_message_next_to_its_field(page):
    data_before = page.source.data
    commit(page.fields["load_2r"], -100.0)
    field = page.fields["load_2r"]
    assert field.message.startswith("Wheel 2r [N]: -100 N is not allowed")
    assert page.source.data is data_before  # the last good results stay
    assert page.state.run_count == 1
    commit(page.fields["load_2r"], 2000.0)
    assert field.message == ""
    assert page.state.run_count == 2


def test_all_wheel_load_field_fills_the_six_fields(page):
    commit(page.fields["vertical_load"], 3200.0)
    assert all(page.fields[f"load_{w}"].text == "3200" for w in core.WHEEL_LABELS)


def test_select_and_surface_reach_the_model(page):
    commit(page.fields["load_1l"], 1500.0)
    low = page.state.runs[True].metrics.wheel("1l").locked_time
    page.select.value = "high"
    high = page.state.runs[True].metrics.wheel("1l").locked_time
    assert high > low  # select-high lets the light wheel lock
    page.surface.value = "asphalt-dry"
    assert page.state.runs[True].parameters.friction.name == "asphalt-dry"


def test_live_off_waits_for_the_button(page):
    page.live_box.value = False
    commit(page.fields["control_pressure_bar"], 4.0)
    assert page.state.run_count == 1
    page.calculate.clicks += 1
    assert page.state.run_count == 2


def test_wheel_choice_changes_the_plotted_wheel(page):
    commit(page.fields["load_3r"], 1500.0)
    page.abs_switch.value = False
    page.wheel.value = "3r"
    run = page.state.runs[False]
    # the source is float32 (relative rounding 2**-24 ≈ 6e-8)
    np.testing.assert_allclose(page.source.data["u"], run.wheel_speed[:, 5], rtol=1e-6)


def test_every_axis_label_carries_a_unit(page):
    for fig in page.all_figures():
        for axis in (*fig.xaxis, *fig.yaxis):
            assert re.search(r"\[[^\]]+\]", axis.axis_label), axis.axis_label


def test_export_gives_the_csv_of_the_run_shown(page):
    import asyncio

    text = asyncio.run(page._csv_file()).getvalue()
    assert text.splitlines()[0].startswith("time,vehicle_speed,control_pressure")


def test_the_history_shows_every_run_newest_first(page):
    commit(page.fields["initial_speed"], 10)
    assert 'data-run="2"' in page.history_pane.object
    assert page.history_pane.object.index('data-run="2"') < page.history_pane.object.index(
        'data-run="1"'
    )


def test_registry_lists_the_page_and_sessions_are_separate():
    entry = next(e for e in pages.PAGES if e.slug == "abs")
    assert entry.load() is create_page
    first, second = create_page(), create_page()
    assert first is not second and first.objects[0] is not second.objects[0]


@pytest.mark.browser
def test_abs_page_renders_in_the_browser(gui_server, new_page, bokeh_data):
    page, requests = new_page(gui_server.page_url("abs"))
    page.wait_for_selector("text=Results: ABS off and on", timeout=30_000)
    times = bokeh_data(page, "abs-on", "t")
    assert times[-1] == pytest.approx(2.5, rel=0.2)  # the paper's ABS stop
    # everything the page loads comes from the local server
    local = urlparse(gui_server.url).netloc  # http, ws and blob URLs of the server itself
    foreign = [url for url in requests if urlparse(url.replace("blob:", "")).netloc != local]
    assert requests and not foreign


@pytest.mark.browser
def test_reference_switch_and_heat_map_in_the_browser(gui_server, new_page, bokeh_data):
    from browser_actions import set_field, wait_for_run

    # a small map from the address (3 loads x 2 pressures), as a shared link gives it
    query = "map_x_from=2000&map_x_to=4000&map_x_points=3&map_y_from=4&map_y_points=2"
    page, _ = new_page(gui_server.page_url("abs") + "?" + query)
    wait_for_run(page, 1)
    page.locator(".vdlab-reference button", has_text="fifth wheel").first.click()
    wait_for_run(page, 2)
    page.locator(".bk-tab", has_text="Heat map").first.click()
    set_field(page, "map_y_to", "abc")
    page.locator(
        ".vdlab-error-text", has_text="Heat map y: control pressure to [bar]"
    ).first.wait_for(timeout=30_000)
    set_field(page, "map_y_to", "8")
    page.get_by_role("button", name="Compute the heat map").click()
    page.locator('span[data-done="6"][data-total="6"]').first.wait_for(timeout=120_000)
    gains = bokeh_data(page, "abs-heat-map", "gain")
    # 8 bar locks every wheel without ABS at these loads: ABS saves metres of distance
    assert len(gains) == 6 and all(gain > 1.0 for gain in gains[3:])


def test_no_plot_is_squashed(page):
    assert_no_plot_is_squashed(page.layout)
