"""The app shell: a header and one tab per lab page, served by Panel's Bokeh server.

:func:`serve` starts the server (``vdlab gui`` calls it). For each browser session the
shell builds fresh page objects from the factories in :mod:`vdlab.gui.pages`, so one
student's inputs and history never appear in another's page; every page is also served
alone at ``/<slug>`` (e.g. ``/cornering``). Each session gets a
:class:`~vdlab.gui.session.PageContext`: the server's worker pool for its runs
(:mod:`vdlab.gui.worker`), the saved-session store with the browser's id from its cookie
(:mod:`vdlab.gui.store`), and the address's query string.

All JavaScript and CSS come from the server itself (Panel serves Bokeh's and its own
bundles), and the page uses system fonts only, so the app works with no network.
"""

from __future__ import annotations

import gc
import html
import logging
import socket
import threading
import time
from dataclasses import dataclass

import panel as pn
from bokeh.core.validation import silence
from bokeh.core.validation.warnings import FIXED_SIZING_MODE
from panel.io.state import set_curdoc

from vdlab import __version__
from vdlab.gui.browser_link import BrowserLink, configure_document
from vdlab.gui.pages import PAGES, PageEntry
from vdlab.gui.session import PageContext, first_values
from vdlab.gui.store import COOKIE_NAME, for_this_process, new_browser_id, valid_browser_id
from vdlab.gui.style import ERROR_COLOUR, FONT_FAMILY, MUTED_COLOUR, PAGE_CSS
from vdlab.gui.worker import InlineRunner, shared_runner

# Cards of a fixed width let their height follow their content, which Bokeh's layout check
# reports as a missing height on every page load; the layout is meant, so the check is off.
silence(FIXED_SIZING_MODE, True)

logger = logging.getLogger(__name__)

DEFAULT_PORT = 5006
"""Port ``vdlab gui`` uses unless told otherwise (Bokeh's usual one); 0 picks a free port."""

UPLOAD_MESSAGE_LIMIT = 12 * 1024 * 1024
"""Largest websocket message the server takes [bytes]: a 5 MiB upload arrives base64-
encoded (about 6.7 MiB); the pages refuse a larger file in the browser already."""

UNUSED_SESSION_LIFETIME_MS = 15_000
"""How long the server keeps a session whose browser went away [ms] (its saved state stays
in the store; this only frees the server's memory)."""

UNUSED_SESSION_CHECK_MS = 2_000
"""How often the server looks for sessions to drop [ms]."""


@dataclass
class ServeOptions:
    """What every session of a served app shares.

    Attributes
    ----------
    store : SessionStore or None
        Saved sessions (None: nothing is saved, ``--no-persist``).
    in_process : bool
        Run in the server's thread instead of worker processes (tests of the shell).
    """

    store: object | None = None
    in_process: bool = False


_OPTIONS = ServeOptions()


def _header(subtitle: str = "") -> pn.pane.HTML:
    text = (
        f'<div style="font-family:{FONT_FAMILY};white-space:nowrap">'
        '<span style="font-size:22px;font-weight:700;color:#1A3A5F">vdlab</span>'
        f'<span style="font-size:15px;color:{MUTED_COLOUR};margin-left:14px">'
        f"virtual vehicle-dynamics laboratory{html.escape(subtitle)}</span>"
        f'<span style="font-size:12px;color:{MUTED_COLOUR};margin-left:14px">v{__version__}</span>'
        "</div>"
    )
    return pn.pane.HTML(text, sizing_mode="stretch_width", margin=(8, 16, 0, 16))


def _failed_page(entry: PageEntry, error: Exception) -> pn.pane.HTML:
    message = f"The {entry.title} could not be built ({type(error).__name__}: {error})."
    return pn.pane.HTML(
        html.escape(message.splitlines()[0]),
        styles={"color": ERROR_COLOUR, "font-size": "15px"},
        margin=20,
    )


class _SessionLink:
    """The per-session part of the shell: the browser id, the query, the link component."""

    def __init__(self, options: ServeOptions):
        self.options = options
        cookie = pn.state.cookies.get(COOKIE_NAME) if pn.state.curdoc else None
        self.store = for_this_process(options.store)
        persist = self.store is not None
        self.browser_id = (cookie if valid_browser_id(cookie) else new_browser_id()) if persist \
            else None  # fmt: skip
        self.query = first_values(pn.state.session_args if pn.state.curdoc else {})
        self.link = BrowserLink(browser_id=self.browser_id or "", visible=False, margin=0)
        self.active_lab = self.query.get("lab")
        if pn.state.curdoc is not None:
            configure_document(pn.state.curdoc)

    def context(self, lab: str, in_shell: bool) -> PageContext:
        runner = InlineRunner() if self.options.in_process else shared_runner()
        query = self.query if (not in_shell or self.active_lab == lab) else {}
        query = {key: value for key, value in query.items() if key != "lab"}

        def publish(text: str, lab=lab) -> None:
            if in_shell:
                if self.active_lab not in (None, lab):
                    return
                text = f"lab={lab}&{text}" if text else f"lab={lab}"
            self.link.query = text

        return PageContext(lab, runner, self.store, self.browser_id, query, publish)


def _build(entry: PageEntry, link: _SessionLink, in_shell: bool):
    try:
        return entry.load()(context=link.context(entry.slug, in_shell))
    except Exception as error:  # noqa: BLE001 - the other pages must keep working
        logger.exception("page %s failed to build", entry.slug)
        return _failed_page(entry, error)


def _loading_pane(title: str) -> pn.pane.HTML:
    """What a tab shows while its page is built (2-4 s for the ABS and tyre labs): a
    turning ring and the lab's name. The style sits in the pane itself: the page-wide
    stylesheet does not reach into a pane's shadow root."""
    text = (
        "<style>@keyframes vdlab-turn{to{transform:rotate(360deg)}}"
        ".vdlab-ring{display:inline-block;width:18px;height:18px;margin-right:10px;"
        "vertical-align:middle;border:3px solid #C8CCD0;border-top-color:#1A3A5F;"
        "border-radius:50%;animation:vdlab-turn 0.9s linear infinite}</style>"
        f'<div class="vdlab-loading" role="status" style="font-family:{FONT_FAMILY};'
        f'font-size:16px;color:{MUTED_COLOUR};padding:40px 20px">'
        f'<span class="vdlab-ring"></span>Loading the {html.escape(title)}…</div>'
    )
    return pn.pane.HTML(text, sizing_mode="stretch_width", margin=0)


def create_app(pages=PAGES, options: ServeOptions | None = None) -> pn.viewable.Viewable:
    """The shell for one session: a header and a tab per lab page.

    Tabs are built when first shown, with a loading indicator meanwhile, so a session that
    only uses the cornering lab does not pay for the others. ``?lab=<slug>`` in the
    address opens that tab (and its inputs, from the rest of the query).
    """
    pn.config.global_css = [PAGE_CSS]
    link = _SessionLink(options or _OPTIONS)
    tabs = pn.Tabs(dynamic=True, sizing_mode="stretch_width", margin=(0, 8))
    holders = []
    for entry in pages:
        holder = pn.Column(_loading_pane(entry.title), sizing_mode="stretch_width",
                           min_height=400, margin=0)  # fmt: skip
        holders.append(holder)
        tabs.append((entry.title, holder))
    slugs = [entry.slug for entry in pages]
    if link.active_lab in slugs:
        tabs.active = slugs.index(link.active_lab)
    built: set[int] = set()

    def fill(index: int) -> None:
        if index not in built:
            built.add(index)
            holders[index].objects = [_build(pages[index], link, True)]

    def fill_after_sending(index: int) -> None:
        # The build takes seconds on the event loop: the loading indicator must reach the
        # browser first, so the build runs in a later callback of the session.
        doc = pn.state.curdoc
        if doc is None or doc.session_context is None:
            fill(index)
            return

        def later() -> None:
            with set_curdoc(doc):
                fill(index)

        doc.add_next_tick_callback(later)

    def on_tab(event) -> None:
        link.active_lab = slugs[event.new]
        fill_after_sending(event.new)

    tabs.param.watch(on_tab, "active")
    # The shown tab once the browser has drawn the shell (at once outside a server).
    pn.state.onload(lambda: fill_after_sending(tabs.active))
    return pn.Column(_header(), tabs, link.link, sizing_mode="stretch_width", margin=0)


def create_single_page(entry: PageEntry, options: ServeOptions | None = None):
    """One lab page alone under the shell's header (served at ``/<slug>``)."""
    pn.config.global_css = [PAGE_CSS]
    link = _SessionLink(options or _OPTIONS)
    return pn.Column(_header(f" — {entry.title}"), _build(entry, link, False), link.link,
                     sizing_mode="stretch_width")  # fmt: skip


def build_routes(pages=PAGES, options: ServeOptions | None = None) -> dict:
    """URL routes: ``/`` the shell with all tabs, ``/<slug>`` each page alone.

    Values are functions, called once per browser session.
    """
    routes = {"/": lambda: _served(lambda: create_app(pages, options))}
    for entry in pages:
        routes[f"/{entry.slug}"] = lambda entry=entry: _served(
            lambda: create_single_page(entry, options)
        )
    return routes


def _served(build):
    if pn.state.curdoc is not None and pn.state.curdoc.session_context is not None:
        pn.state.on_session_destroyed(_session_closed)
    return build()


# ------------------------------------------------------------------ memory
_TRIM_LOCK = threading.Lock()
_TRIM_DUE = [0.0]


def _session_closed(session_context) -> None:
    """After sessions close, return their memory to the system (once, a little later)."""
    with _TRIM_LOCK:
        first = _TRIM_DUE[0] == 0.0
        _TRIM_DUE[0] = time.monotonic() + 2.0
    if first:
        threading.Thread(target=_trim_later, name="vdlab-trim", daemon=True).start()


def _trim_later() -> None:
    while True:
        with _TRIM_LOCK:
            wait = _TRIM_DUE[0] - time.monotonic()
            if wait <= 0:
                _TRIM_DUE[0] = 0.0
                break
        time.sleep(wait)
    release_memory()


def release_memory() -> None:
    """Collect the cycles left by closed sessions and hand the freed heap back to the
    system (``malloc_trim`` on glibc), so the server's memory falls after a class."""
    gc.collect()
    try:
        import ctypes

        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):
        pass


# ------------------------------------------------------------------ logging
CLOSED_TAB_LOGGERS = ("bokeh.server.views.ws", "panel.io.document")
"""The loggers that warn once per message sent to a tab that just closed."""


class _ClosedConnectionFilter(logging.Filter):
    """Bokeh warns once per message sent to a tab that just closed; a class closing its
    tabs floods the log. The warnings are counted and summarised once a minute."""

    def __init__(self):
        super().__init__()
        self.count = 0
        self.since = time.monotonic()

    def filter(self, record: logging.LogRecord) -> bool:
        if "connection was closed" not in record.getMessage():
            return True
        self.count += 1
        if time.monotonic() - self.since >= 60.0:
            record.msg = f"{self.count} messages to closed tabs were dropped in the last minute"
            record.args = ()
            record.levelno, record.levelname = logging.INFO, "INFO"
            self.count = 0
            self.since = time.monotonic()
            return True
        return False


def configure_logging(level: int = logging.INFO) -> None:
    """The server log: one line per event with its time, level and source; Bokeh's warnings
    about closed tabs summarised; the per-request access log off."""
    from bokeh.util.logconfig import basicConfig

    basicConfig(format="%(asctime)s %(levelname)s %(name)s: %(message)s", level=level,
                force=True)  # fmt: skip
    logging.getLogger("tornado.access").setLevel(logging.WARNING)
    logging.getLogger("bokeh").setLevel(logging.WARNING)
    panel_logger = logging.getLogger("panel")
    panel_logger.handlers.clear()
    panel_logger.propagate = True
    panel_logger.setLevel(logging.WARNING)
    # Both Bokeh's websocket handler and Panel's message writer warn about a closed tab.
    closed_tabs = _ClosedConnectionFilter()
    for name in CLOSED_TAB_LOGGERS:
        logger_of = logging.getLogger(name)
        for old in [f for f in logger_of.filters if isinstance(f, _ClosedConnectionFilter)]:
            logger_of.removeFilter(old)
        logger_of.addFilter(closed_tabs)


# -------------------------------------------------------------------- serve
def free_port(host: str = "127.0.0.1") -> int:
    """A TCP port that is free on ``host`` right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((host if host != "0.0.0.0" else "", 0))
        return sock.getsockname()[1]


def allowed_origins(host: str, port: int, extra=()) -> list[str]:
    """Websocket origins to accept: the host itself, or all of this machine's names and
    addresses when serving a class on ``0.0.0.0`` (plus any ``extra`` names)."""
    names = {host, "localhost", "127.0.0.1"}
    if host in ("0.0.0.0", "::"):
        names.discard(host)
        hostname = socket.gethostname()
        names.update({hostname, socket.getfqdn()})
        try:
            for info in socket.getaddrinfo(hostname, None, socket.AF_INET):
                names.add(info[4][0])
        except OSError:
            pass
        names.update(_outbound_addresses())
    names.update(extra)
    return sorted(f"{name}:{port}" if ":" not in name else name for name in names if name)


def _outbound_addresses() -> set[str]:
    # The address other machines reach us at: the one a UDP socket would use (no packet
    # is sent by connect on a datagram socket).
    addresses = set()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        try:
            sock.connect(("10.255.255.255", 1))
            addresses.add(sock.getsockname()[0])
        except OSError:
            pass
    return addresses


def serve(
    host: str = "127.0.0.1",
    port: int = DEFAULT_PORT,
    show: bool = True,
    threaded: bool = False,
    extra_origins=(),
    pages=PAGES,
    start: bool = True,
    store=None,
    num_procs: int = 1,
    in_process: bool = False,
    session_lifetime_ms: int = UNUSED_SESSION_LIFETIME_MS,
):
    """Start the app's server (blocks unless ``threaded``); returns the server object.

    Parameters
    ----------
    host : str
        Address to bind; ``127.0.0.1`` (default) is this machine only, ``0.0.0.0`` serves
        a class on the local network.
    port : int
        TCP port; 0 picks a free one.
    show : bool
        Open the system browser on the page.
    threaded : bool
        Run the server in a background thread (tests, notebooks) and return at once.
    extra_origins : iterable of str
        Further host names (``name`` or ``name:port``) the page may be opened from.
    store : SessionStore, optional
        Where sessions are saved (None: nothing is saved).
    num_procs : int
        Server processes (forked after the port is bound; each has its own workers).
    in_process : bool
        Run the labs in the server's thread instead of worker processes.
    session_lifetime_ms : int
        How long a session whose browser went away is kept [ms] (its saved state stays).
    """
    global _OPTIONS
    _OPTIONS = ServeOptions(store=store, in_process=in_process)
    if port == 0:
        port = free_port(host)
    origins = allowed_origins(host, port, extra_origins)
    return pn.serve(
        build_routes(pages),
        address=host,
        port=port,
        show=show,
        start=start,
        threaded=threaded,
        title="vdlab",
        websocket_origin=origins,
        websocket_max_message_size=UPLOAD_MESSAGE_LIMIT,
        # Bokeh's own names: ``check_unused_sessions`` (the command line's) would be taken
        # as a Tornado setting and ignored, leaving Bokeh's 17 s check.
        check_unused_sessions_milliseconds=min(UNUSED_SESSION_CHECK_MS, session_lifetime_ms),
        unused_session_lifetime_milliseconds=session_lifetime_ms,
        num_procs=num_procs,
        verbose=False,
    )
