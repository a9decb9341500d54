"""End-to-end tests of the cornering page in headless Chromium.

They check what only a browser shows: the page loads and draws, every request stays on
the local server, the numbers on the page are the CLI's ``--json`` numbers, a bad field
shows its message while the page keeps working, and two browsers keep separate histories.
"""

import json
import subprocess
import sys
from urllib.parse import urlparse

import pytest
from browser_actions import history_runs, set_field, wait_for_message, wait_for_run

from vdlab.gui.cornering_fields import format_number

pytestmark = pytest.mark.browser


def shown_values(page) -> dict:
    """The feedback numbers on the page: key -> (exact value, text shown)."""
    return page.evaluate(
        """() => {
            const found = {};
            const walk = (root) => {
                root.querySelectorAll('.fb-value').forEach((span) => {
                    found[span.dataset.key] = [span.dataset.value, span.textContent];
                });
                root.querySelectorAll('*').forEach((el) => el.shadowRoot && walk(el.shadowRoot));
            };
            walk(document);
            return found;
        }"""
    )


def cli_json(*arguments) -> dict:
    completed = subprocess.run(
        [sys.executable, "-m", "vdlab", "cornering", "--json", *arguments],
        capture_output=True, text=True, check=True, timeout=120,
    )  # fmt: skip
    return json.loads(completed.stdout)


def test_feedback_equals_the_cli_and_the_page_stays_offline(gui_server, new_page, bokeh_data):
    page, requests = new_page(gui_server.page_url("cornering"))
    wait_for_run(page, 1)
    before = bokeh_data(page, "run-nonlinear", "b")
    set_field(page, "speed", 25)
    wait_for_run(page, 2)
    set_field(page, "steer_deg", 1.5)
    wait_for_run(page, 3)
    after = bokeh_data(page, "run-nonlinear", "b")
    # decimated to about two points per pixel of the plot, far fewer than 10,001 samples
    assert 100 < len(after) < 10_001
    assert max(after) > max(before)  # larger steer and speed: more yaw rate

    expected = cli_json("--speed", "25", "--steer-deg", "1.5", "--end-time", "10")
    shown = shown_values(page)
    pairs = {key: expected[key] for key in ("understeer_gradient", "understeer_gradient_deg_per_g")}
    for speed_key in ("critical_speed", "characteristic_speed"):
        if expected[speed_key] is not None:
            pairs[speed_key] = expected[speed_key]
    for model, run in expected["runs"].items():
        pairs[f"{model}.max_lateral_acceleration"] = run["max_lateral_acceleration"]
        pairs[f"{model}.max_lateral_acceleration_g"] = run["max_lateral_acceleration_g"]
    for key, value in pairs.items():
        exact, text = shown[key]
        assert float(exact) == value, key  # the very number the CLI prints
        assert text == format_number(value), key
    verdict = page.locator('[data-key="steer_characteristic"]').first.text_content()
    assert verdict == expected["steer_characteristic"]
    local = urlparse(gui_server.url).netloc
    foreign = [url for url in requests if urlparse(url.replace("blob:", "")).netloc != local]
    assert requests and not foreign


def test_bokeh_keeps_a_style_sheet_whose_text_is_unchanged(gui_server, new_page):
    # BokehJS rewrites every renderer's position sheet on each paint; the page's fix
    # (browser_link.KEEP_UNCHANGED_STYLE_SHEETS) skips a rewrite with the same text, so
    # the sheet's text node stays the same object, and still writes a changed text.
    page, _ = new_page(gui_server.page_url("cornering"))
    wait_for_run(page, 1)
    kept, changed = page.evaluate("""() => {
        const sheet = new (Bokeh.require("core/dom").InlineStyleSheet)(":host { left: 1px; }");
        const node = sheet.el.firstChild;
        sheet.replace(":host { left: 1px; }");
        const kept = sheet.el.firstChild === node;
        sheet.replace(":host { left: 2px; }");
        return [kept, sheet.css === ":host { left: 2px; }"];
    }""")
    assert kept and changed


def test_a_pan_redecimates_the_window_shown(gui_server, new_page, bokeh_data):
    # The plots' ranges are not synced back to the server (cornering_figures); a pan
    # still reaches it as a RangesUpdate event and the time plots are re-decimated from
    # the full data for the window shown.
    page, _ = new_page(gui_server.page_url("cornering"))
    wait_for_run(page, 1)
    left, top, width, height = page.evaluate("""() => {
        const figure = Bokeh.documents[0].get_model_by_name("plot-first");
        const view = Object.values(Bokeh.index)[0].owner.find_one(figure);
        const page_box = view.el.getBoundingClientRect(), frame = view.frame.bbox;
        return [page_box.left + frame.left, page_box.top + frame.top, frame.width,
                frame.height];
    }""")
    page.mouse.move(left + 0.5 * width, top + 0.5 * height)
    page.mouse.down()
    page.mouse.move(left + 0.3 * width, top + 0.5 * height, steps=5)
    page.mouse.up()
    low, high = page.evaluate("""() => {
        const range = Bokeh.documents[0].get_model_by_name("plot-first").x_range;
        return [range.start, range.end];
    }""")
    assert low > 1.0  # panned by a fifth of the 11 s shown
    expected = low - 0.05 * (high - low)  # the window's margin (decimation.window_of)
    page.wait_for_function(
        "(first) => Bokeh.documents[0].get_model_by_name('run-nonlinear').data.t[0] > first",
        arg=expected - 0.5,
    )
    time = bokeh_data(page, "run-nonlinear", "t")
    # the sample before the margin's edge is kept too: two samples of 1 ms
    assert time[0] == pytest.approx(expected, abs=0.0021) and time[-1] == pytest.approx(10.0)


def test_bad_text_shows_its_message_and_the_page_keeps_working(gui_server, new_page):
    page, _ = new_page(gui_server.page_url("cornering"))
    wait_for_run(page, 1)
    set_field(page, "mass", "abc")
    message = wait_for_message(page, "Mass m [kg]")
    assert "'abc' is not a number" in message.text_content()
    assert "Traceback" not in page.content()
    assert history_runs(page) == [1]  # the last good results stay
    set_field(page, "mass", 1500)
    wait_for_run(page, 2)
    assert page.locator(".vdlab-error-text", has_text="Mass m").count() == 0


def test_two_browsers_keep_separate_histories(gui_server, new_page):
    first, _ = new_page(gui_server.page_url("cornering"))
    second, _ = new_page(gui_server.page_url("cornering"))
    wait_for_run(first, 1)
    wait_for_run(second, 1)
    set_field(first, "speed", 15)
    wait_for_run(first, 2)
    set_field(first, "end_time", 5)  # another field: another row
    wait_for_run(first, 3)
    assert history_runs(first) == [3, 2, 1]
    assert history_runs(second) == [1]
    assert first.locator(".field-speed input").first.input_value() == "15"
    assert second.locator(".field-speed input").first.input_value() == "20"


def test_the_shell_shows_the_cornering_tab_and_opens_the_tab_of_the_address(gui_server, new_page):
    page, _ = new_page(gui_server.url + "/")
    page.get_by_text("Cornering lab").first.wait_for(timeout=60_000)
    wait_for_run(page, 1)
    page, _ = new_page(gui_server.url + "/?lab=abs&initial_speed=10")
    page.get_by_text("Results: ABS off and on").first.wait_for(timeout=60_000)
    assert page.locator(".field-initial_speed input").first.input_value() == "10"


def test_a_tir_upload_drives_both_models_names_a_bad_file_and_survives_a_reload(
    gui_server, new_page, tmp_path
):
    from pathlib import Path

    from vdlab.cornering import handling_metrics, load_preset
    from vdlab.cornering.tyre_choice import axle_tyres

    tir = Path(__file__).resolve().parents[2] / "src/vdlab/presets/tir/vdlab-example-mf61.tir"
    page, _ = new_page(gui_server.page_url("cornering"))
    wait_for_run(page, 1)
    chooser = page.locator(".upload-tyre input[type=file]")
    bad = tmp_path / "bad.tir"
    bad.write_text("this is not a tyre file\n")
    chooser.set_input_files(str(bad))
    message = wait_for_message(page, "Tyre file (.tir): bad.tir")
    assert "is not a tyre property file" in message.text_content()
    assert "Traceback" not in page.content()
    chooser.set_input_files(str(tir))
    wait_for_run(page, 2)
    status = page.locator(".vdlab-tyre-file-status").first
    assert "vdlab-example-mf61.tir (MF 6.1)" in status.text_content()
    assert page.locator(".vdlab-error-text", has_text="Tyre file").count() == 0
    # The feedback (linear model) uses the file's axle stiffnesses at the static loads of
    # the default car (passenger-car, 20 m/s), not the car's own: K from those stiffnesses.
    car = load_preset("passenger-car")
    with_file = handling_metrics(axle_tyres(car, tir).vehicle, 20.0).understeer_gradient
    assert float(shown_values(page)["understeer_gradient"][0]) == with_file
    assert with_file != handling_metrics(car, 20.0).understeer_gradient
    # A reload brings the file back from the session store.
    page.goto(gui_server.page_url("cornering"))
    wait_for_run(page, 2)
    status = page.locator(".vdlab-tyre-file-status").first
    assert "vdlab-example-mf61.tir (MF 6.1)" in status.text_content()
    assert float(shown_values(page)["understeer_gradient"][0]) == with_file


def test_at_1366x768_the_history_shows_six_runs_and_a_burst_is_one_row(gui_server, new_page):
    # A laptop's screen: all six rows of "Last runs" inside the table's box, the last
    # column (valid) inside the window; ten spinner presses on the speed are one change.
    page, _ = new_page(gui_server.page_url("cornering"), viewport=(1366, 768))
    wait_for_run(page, 1)
    for number, speed in enumerate((21, 22, 23, 24, 25), start=2):
        set_field(page, "speed", speed)
        wait_for_run(page, number)
        page.wait_for_timeout(1600)  # past the history's 1.5 s burst: one row per change
    assert history_runs(page) == [6, 5, 4, 3, 2, 1]
    table = page.locator("table.vdlab-history-table").first
    box = table.locator("xpath=..").bounding_box()  # the block of fixed height that scrolls
    rows = table.locator("tbody tr")
    for index in range(rows.count()):
        row = rows.nth(index).bounding_box()
        assert row["y"] + row["height"] <= box["y"] + box["height"] + 1  # 1 px: rounding
    valid = table.locator("th").last
    assert valid.inner_text().strip() == "valid"
    header = valid.bounding_box()
    assert header["x"] + header["width"] <= 1366
    field = page.locator(".field-speed input").first
    field.click()
    for _ in range(10):
        field.press("ArrowUp")
    page.get_by_text("V_x 35 m/s").first.wait_for(timeout=60_000)
    # One new row (the table keeps the six newest); the oldest one shown keeps its label.
    assert history_runs(page) == [7, 6, 5, 4, 3, 2]
    assert "first run" not in table.inner_text()
