"""Bad input in the browser: every field of every page refuses bad values next to the field
and the page calculates afterwards; an upload over the limit never leaves the browser and
an empty one is named; the lab report downloads with its figures."""

import pytest
from browser_actions import calculations, set_field, wait_for_message, wait_for_run

from vdlab.gui.abs_state import FIELD_SPECS as ABS_FIELDS
from vdlab.gui.cornering_fields import FIELD_SPECS as CORNERING_FIELDS
from vdlab.gui.fields import MAX_UPLOAD_BYTES
from vdlab.gui.tyre_state import FIELD_SPECS as TYRE_FIELDS

pytestmark = pytest.mark.browser


BAD_TEXTS = {
    "abc": "'abc' is not a number",
    "nan": "'nan' is not allowed",
    "inf": "'inf' is not allowed",
    "-inf": "'-inf' is not allowed",
    "": "is empty",
    "1,5": "write the decimal separator as a point",
}


def message_of(page, title: str, text: str):
    return page.locator(".vdlab-error-text").filter(has_text=title).filter(has_text=text).first


@pytest.mark.parametrize(
    "slug, fields, ranged",
    [("cornering", CORNERING_FIELDS, "steer_deg"), ("abs", ABS_FIELDS, "initial_speed"),
     ("tyre", TYRE_FIELDS, "load")],
)  # fmt: skip
def test_every_field_refuses_bad_values_next_to_it_and_the_page_calculates_after(
    gui_server, new_page, slug, fields, ranged
):
    page, _ = new_page(gui_server.page_url(slug))
    wait_for_run(page, 1)
    shown = [key for key in fields if page.locator(f".field-{key} input").first.is_visible()]
    kinds = list(BAD_TEXTS)
    # Live update off, so that restoring each field does not start a run: every field gets
    # a bad value (the kinds in turn) and the first field every kind; each message must
    # name its field by label and unit.
    page.locator(".vdlab-live input").first.click()
    batch = [(key, kinds[index % len(kinds)]) for index, key in enumerate(shown)]
    batch += [(shown[0], text) for text in kinds]
    for key, text in batch:
        good = page.locator(f".field-{key} input").first.input_value()
        set_field(page, key, text)
        message_of(page, fields[key].title, BAD_TEXTS[text]).wait_for(timeout=60_000)
        set_field(page, key, good)
    assert "Traceback" not in page.content()
    # after the whole batch, with good values back, the page still calculates; then a
    # huge value in live mode is refused or stopped, never a traceback
    before = calculations(page)
    page.get_by_role("button", name="Calculate" if slug != "tyre" else "Run the table").click()
    wait_for_calculations(page, before + 1)
    page.locator(".vdlab-live input").first.click()
    set_field(page, ranged, "1e308")
    message_of(page, fields[ranged].title, "is not allowed").wait_for(timeout=60_000)
    assert "Traceback" not in page.content()


def wait_for_calculations(page, count: int) -> None:
    for _ in range(1200):
        if calculations(page) >= count:
            return
        page.wait_for_timeout(100)
    raise AssertionError(f"the page did not calculate ({calculations(page)} < {count})")


def test_an_upload_over_the_limit_is_refused_in_the_browser(gui_server, new_page, tmp_path):
    page, requests = new_page(gui_server.page_url("cornering"))
    wait_for_run(page, 1)
    page.locator("text=CSV file").first.click()
    big = tmp_path / "big.csv"
    big.write_bytes(b"time,steer_angle\n" + b"0,0\n" * (MAX_UPLOAD_BYTES // 4 + 10))
    page.locator(".upload-steer input[type=file]").set_input_files(str(big))
    refused = page.locator(".upload-steer .vdlab-upload-refused").first
    refused.wait_for(timeout=30_000)
    assert "at most 5.0 MiB is accepted. Nothing was sent." in refused.text_content()
    # the connection survived (a 20 MB message used to close it): the page still calculates
    page.locator("text=Step").first.click()
    wait_for_run(page, 2)
    empty = tmp_path / "empty.csv"
    empty.write_bytes(b"")
    page.locator("text=CSV file").first.click()
    page.locator(".upload-steer input[type=file]").set_input_files(str(empty))
    wait_for_message(page, "is empty")


def test_the_lab_report_downloads_with_its_figures(gui_server, new_page):
    page, _ = new_page(gui_server.page_url("cornering"))
    wait_for_run(page, 1)
    set_field(page, "speed", 22)
    wait_for_run(page, 2)
    with page.expect_download(timeout=180_000) as caught:
        page.locator(".vdlab-report button").first.click()
    download = caught.value
    assert download.suggested_filename == "vdlab-cornering-report.html"
    text = open(download.path(), encoding="utf-8").read()
    assert text.startswith("<!DOCTYPE html>") and "data:image/png;base64," in text
    assert text.count('data-run="') >= 2 and "Understeer gradient K" in text


@pytest.mark.parametrize("slug", ["abs", "tyre"])
def test_the_status_line_wraps_inside_the_sidebar_at_1366x768(gui_server, new_page, slug,
                                                              tmp_path):  # fmt: skip
    # The status line sat in a one-line box that does not wrap: in these pages' sidebar
    # its text ran past the sidebar's edge and was cut off.
    page, _ = new_page(gui_server.page_url(slug), viewport=(1366, 768))
    wait_for_run(page, 1)
    status = page.locator(".vdlab-status").first
    box = status.evaluate(
        "element => { const root = element.shadowRoot || element;"
        " const text = root.querySelector('span[data-run]').parentElement;"
        " return [text.scrollWidth, text.clientWidth, getComputedStyle(text).whiteSpace]; }"
    )
    status.scroll_into_view_if_needed()
    page.screenshot(path=str(tmp_path / f"{slug}-1366.png"))
    scroll_width, client_width, white_space = box
    assert white_space == "normal"
    assert scroll_width <= client_width, box
