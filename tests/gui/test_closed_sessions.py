"""A closed browser session leaves nothing behind in the server: once the server drops it,
its page object, its layout and its Bokeh document can be collected (a class of 30 closing
their tabs must give the memory back)."""

from __future__ import annotations

import gc
import time
import weakref

import pytest
from bokeh_clients import open_and_close

SESSION_LIFETIME_MS = 300
"""How long the test's server keeps a session after its client left [ms] (the app's 15 s
would only make the test wait)."""


@pytest.fixture
def served_cornering(monkeypatch):
    """An in-process server of the cornering page alone; yields (url, built) where
    ``built`` collects weak references to each session's page, layout and document."""
    import panel as pn

    import vdlab.gui.cornering_page as cornering_page
    from vdlab.gui.app import free_port, serve
    from vdlab.gui.pages import PageEntry

    built: list[dict] = []

    def recording_create_page(session=None, context=None):
        page = cornering_page.CorneringPage(session, context)
        built.append({"page": weakref.ref(page), "layout": weakref.ref(page.layout),
                      "document": weakref.ref(pn.state.curdoc)})  # fmt: skip
        return page.layout

    monkeypatch.setattr(cornering_page, "create_page", recording_create_page)
    entry = PageEntry("cornering", "Cornering lab", "vdlab.gui.cornering_page")
    port = free_port()
    server = serve(port=port, show=False, threaded=True, pages=(entry,), in_process=True,
                   session_lifetime_ms=SESSION_LIFETIME_MS)  # fmt: skip
    try:
        _wait_until_serving(f"http://127.0.0.1:{port}")
        yield f"http://127.0.0.1:{port}/cornering", built
    finally:
        server.stop()


def _wait_until_serving(url: str, timeout: float = 120.0) -> None:
    import urllib.error
    import urllib.request

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            urllib.request.urlopen(url + "/not-a-page", timeout=5)
        except urllib.error.HTTPError:
            return  # it answers (404)
        except OSError:
            time.sleep(0.1)
    raise RuntimeError("the in-process server did not start")


def _collected(ref, timeout: float = 120.0) -> bool:
    # Generous: the server drops the session at its next check (every 300 ms here) and a
    # loaded machine may take seconds to get there.
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        gc.collect()
        if ref() is None:
            return True
        time.sleep(0.1)
    return False


def _open_and_close(url: str) -> None:
    def shows_the_page(document):
        assert document.get_model_by_name("run-nonlinear") is not None

    open_and_close(url, shows_the_page)


def test_a_closed_session_is_collected(served_cornering):
    url, built = served_cornering
    for _ in range(3):
        _open_and_close(url)
    assert len(built) == 3
    for session in built:
        assert _collected(session["page"]), "a closed session's page object stays in memory"
        assert _collected(session["layout"]), "a closed session's layout stays in memory"
    # Panel's one busy-indicator timer keeps the context (and so the emptied document) of
    # the session it was last started in, which depends on timing (and on the tests this
    # process ran before): at most that one document may stay.
    kept = [session for session in built if not _collected(session["document"], timeout=20.0)]
    assert len(kept) <= 1, f"{len(kept)} closed sessions' documents stay in memory"


def test_the_server_looks_for_closed_sessions_as_configured():
    # Bokeh takes these under its own keyword names only; under the command line's names
    # they were ignored (a check every 17 s), so this reads what Bokeh's application got.
    from vdlab.gui.app import (
        UNUSED_SESSION_CHECK_MS,
        UNUSED_SESSION_LIFETIME_MS,
        free_port,
        serve,
    )

    server = serve(port=free_port(), show=False, start=False)
    try:
        assert server._tornado._check_unused_sessions_milliseconds == UNUSED_SESSION_CHECK_MS
        assert server._tornado._unused_session_lifetime_milliseconds == UNUSED_SESSION_LIFETIME_MS
    finally:
        server.stop()


def test_closing_tabs_does_not_flood_the_log():
    # Bokeh and Panel each warn once per message to a tab that just closed (a class closing
    # its tabs: hundreds of lines); the log keeps one summary a minute instead.
    import logging

    from vdlab.gui.app import CLOSED_TAB_LOGGERS, configure_logging

    class Keep(logging.Handler):
        def __init__(self):
            super().__init__()
            self.messages = []

        def emit(self, record):
            self.messages.append(record.getMessage())

    configure_logging()  # replaces the root's handlers, so the capture comes after it
    kept = Keep()
    logging.getLogger().addHandler(kept)
    try:
        for name in CLOSED_TAB_LOGGERS:
            for _ in range(50):
                logging.getLogger(name).warning("Failed sending message as connection was closed")
        logging.getLogger("panel.io.document").warning("another warning")
    finally:
        logging.getLogger().removeHandler(kept)
    assert kept.messages == ["another warning"]
