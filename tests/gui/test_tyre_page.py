"""The tyre page: in-process widget tests (real Panel widgets, no browser) and one quick
browser test through the app shell."""

import re
from urllib.parse import urlparse

import numpy as np
import pytest
from page_actions import assert_no_plot_is_squashed, commit, upload

from vdlab.gui import pages
from vdlab.gui.tyre_page import TyrePage, create_page
from vdlab.gui.tyre_state import TyreSession


@pytest.fixture(scope="module")
def page():
    return TyrePage(TyreSession())


def test_initial_page_shows_a_run(page):
    assert page.state.run_count >= 1
    assert len(page.patch_source.data["x"]) == 200
    # the travel is sampled once per element length (1.06 mm): within two samples of 1.2 m
    assert page.build_up_source.data["travel"][-1] == pytest.approx(1.2, abs=2e-3)
    assert "vdlab-tyre-forces" in page.forces_pane.object
    assert page.strains_pane.object.count("<tr") == 13  # header + twelve gauges


def test_slip_pin_reruns_into_the_same_sources(page):
    source = page.patch_source
    count = page.state.run_count
    page.pins["slip_deg"].value = -6.0
    assert page.state.run_count == count + 1
    assert page.patch_source is source
    assert page.point_source.data["fy"][0] < 0  # negative slip: force to the left
    page.pins["camber_deg"].value = 2.0
    assert page.state.run_count == count + 2
    assert "camber 2 deg" in page.fig_patch.title.text


def test_bad_field_shows_inline_message_and_keeps_results(page):
    before = page.patch_source.data
    count = page.state.run_count
    commit(page.fields["travel"], 0.05)
    field = page.fields["travel"]
    assert "contact length" in field.message
    assert page.patch_source.data is before and page.state.run_count == count
    commit(page.fields["travel"], 1.0)
    assert field.message == "" and page.state.run_count == count + 1


def test_fit_upload_fills_the_table_and_the_plot(page):
    slip = np.radians(np.linspace(-8, 8, 17))
    fy = 3000 * np.tanh(slip * 20)
    text = "slip_angle,fy\n" + "".join(
        f"{a:.17g},{f:.17g}\n" for a, f in zip(slip, fy, strict=True)
    )
    assert page.fit_area.objects == [page.fit_placeholder]  # no empty plot before a fit
    upload(page.fit_upload, text.encode(), "mine.csv")
    assert page.fit_area.objects == [page.fit_plot]
    assert "mine.csv" in page.fit_pane.object
    assert len(page.fit_data_source.data["slip"]) == 17
    assert len(page.fit_sources["magic-formula"].data["slip"]) > 0
    assert not page.vehicle_download.disabled
    # points in any order are sorted before fitting (the fit's notes say so), not refused
    upload(page.fit_upload, b"slip_angle,fy\n0.2,1\n0.1,2\n0.3,3\n0.4,4\n0.5,5\n0.6,6\n",
           "unsorted.csv")  # fmt: skip
    assert not page.fit_error.visible and page.state.fit.report.notes
    upload(page.fit_upload, b"", "empty.csv")
    assert page.fit_error.visible and "empty" in page.fit_error.object
    assert page.fit_area.objects == [page.fit_plot]  # the last good fit stays


def test_a_bad_vehicle_file_is_reported_at_its_field_and_blocks_the_download(page):
    upload(page.vehicle_upload, b"mass = [", "car.toml")
    assert page.vehicle_error.visible and "Vehicle file to update" in page.vehicle_error.object
    assert page.vehicle_download.disabled
    from vdlab import cornering

    good = cornering.vehicle_to_toml_text(cornering.load_preset("oversteer_car")).encode()
    upload(page.vehicle_upload, good, "car.toml")
    if page.state.fit.report is not None:
        assert not page.vehicle_download.disabled
    assert not page.vehicle_error.visible


def test_every_axis_label_carries_a_unit(page):
    for fig in page.all_figures():
        for axis in (*fig.xaxis, *fig.yaxis):
            assert re.search(r"\[[^\]]+\]", axis.axis_label), axis.axis_label


def test_registry_lists_the_page_and_sessions_are_separate():
    entry = next(e for e in pages.PAGES if e.slug == "tyre")
    assert entry.load() is create_page
    first, second = create_page(), create_page()
    assert first is not second and first.objects[0] is not second.objects[0]


@pytest.mark.browser
def test_tyre_page_renders_in_the_browser(gui_server, new_page, bokeh_data):
    page, requests = new_page(gui_server.page_url("tyre"))
    page.wait_for_selector("text=What the table shows", timeout=30_000)
    brush = bokeh_data(page, "tyre-sweep-brush", "fy")
    # the browser holds the brush sweep: odd, saturating near mu F_z = 4000 N
    assert brush[-1] == pytest.approx(-brush[0]) and 3000 < brush[-1] <= 4000 * (1 + 1e-12)
    local = urlparse(gui_server.url).netloc
    foreign = [url for url in requests if urlparse(url.replace("blob:", "")).netloc != local]
    assert requests and not foreign


def test_no_plot_is_squashed(page):
    assert_no_plot_is_squashed(page.layout)
