"""A Bokeh client session as a test drives a served page without a browser."""

from __future__ import annotations

import threading


def open_and_close(url: str, check=None) -> None:
    """Pull the document of ``url`` over a websocket, call ``check(document)`` if given,
    and close the session.

    In a thread of its own: ``bokeh.client`` runs an event loop of its own, which asyncio
    refuses in a thread where one already runs (Playwright's, once a browser test ran in
    the same test process).
    """
    failures: list[BaseException] = []

    def client():
        # The client must know the page's model classes (Panel's and vdlab's own widgets).
        import panel.models  # noqa: F401
        from bokeh.client import pull_session

        import vdlab.gui.browser_link  # noqa: F401
        import vdlab.gui.widgets  # noqa: F401

        try:
            session = pull_session(url=url)
            try:
                if check is not None:
                    check(session.document)
            finally:
                session.close()
        except BaseException as error:  # noqa: BLE001 - re-raised in the test's thread
            failures.append(error)

    thread = threading.Thread(target=client)
    thread.start()
    thread.join()
    if failures:
        raise failures[0]
