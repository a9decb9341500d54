"""A served class: one student's pathological run is stopped at the per-run time limit and
its field named, while another student's page keeps redrawing. The server of this module
has a short time limit, so that a long but legitimate run stands in for a pathological
one on any machine."""

import time

import pytest
from browser_actions import set_field, shown_run, wait_for_message, wait_for_run

from conftest import start_gui_server, stop_gui_server
from vdlab.gui.history import BURST_SECONDS

pytestmark = pytest.mark.browser

TIME_LIMIT = 0.25
"""Per-run time limit of this module's server [s]. The stopped run, 1,000,001 samples of a
10 Hz sine (the page's longest run at the cornering lab's highest frequency, both models),
takes 0.63 s of CPU in one process on the 2-core development machine (at a limit of 1 s it
finished in time once the models got faster), and longer when loaded; the page's ordinary
runs take 10-25 ms on the server, a margin of ten for a machine shared with other jobs."""


@pytest.fixture(scope="module")
def server():
    started = start_gui_server(["--time-limit", str(TIME_LIMIT)])
    yield started
    stop_gui_server(started)


def test_a_stopped_run_names_its_field_while_another_session_redraws(server, new_page):
    slow, _ = new_page(server.page_url("cornering"))
    other, _ = new_page(server.page_url("cornering"))
    wait_for_run(slow, 1)
    wait_for_run(other, 1)
    slow.locator("text=Sine").first.click()
    wait_for_run(slow, 2)
    # a pause as a student's: a change of the same setting within the history's burst
    # window would replace run 2 instead of making run 3
    time.sleep(BURST_SECONDS + 0.5)
    set_field(slow, "frequency_hz", 10)
    wait_for_run(slow, 3)
    set_field(slow, "end_time", 1000)  # 1,000,001 samples of a 10 Hz sine: over the limit
    set_field(other, "speed", 23)
    wait_for_run(other, 2)  # the other student's run is drawn meanwhile
    message = wait_for_message(slow, "was stopped")
    assert message.text_content().startswith("⚠ End time [s] = 1000")
    assert f"longer than {TIME_LIMIT:g} s" in message.text_content()
    assert shown_run(slow) == 3  # the last good run stays on the page
    set_field(slow, "end_time", 10)  # and the page calculates again
    wait_for_run(slow, 4)
    time.sleep(BURST_SECONDS + 0.5)  # past the other page's burst window: a new run
    set_field(other, "speed", 24)
    wait_for_run(other, 3)
