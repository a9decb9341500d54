"""What every lab page shares: the build order, runs off the event loop, the saved
session and the address bar, and a few small panes.

Every page view (:mod:`vdlab.gui.cornering_page`, :mod:`vdlab.gui.handling_page`,
:mod:`vdlab.gui.abs_page`, :mod:`vdlab.gui.tyre_page`) is a :class:`LabPage`: it restores the browser's saved session
and the address's query into its state, builds its widgets, figures and wiring, runs once
and lays itself out. A run goes through :meth:`LabPage.request_run`: the state's inputs
are checked at once (messages next to the fields), the work goes to the page's runner —
a worker process when served — and the result is drawn when it comes back. One run at a
time per page: changes that arrive while a run is out are merged into one run after it.
"""

from __future__ import annotations

import html
import io
import logging
import time
from functools import partial

import panel as pn
from bokeh.core.property.validation import validate
from panel.io.state import set_curdoc

from vdlab.gui.fields import number_text, one_line
from vdlab.gui.session import PageContext, local_context
from vdlab.gui.style import ERROR_COLOUR, MUTED_COLOUR, LiveHTML, show_error
from vdlab.gui.widgets import Download, NumberField
from vdlab.gui.worker import REPORT_TIME_BUDGET

logger = logging.getLogger(__name__)

BUSY_DELAY_MS = 250
"""A run still out after this long [ms] shows "Calculating…" (a quick one shows nothing,
so the page does not flicker)."""


class LabPage:
    """Skeleton of one lab page over a state object.

    Subclasses set :attr:`lab` (the slug) and implement ``_build_widgets``,
    ``_build_figures``, ``_wire``, ``_refresh_errors``, ``_draw``, ``_build_layout``
    (returning the Panel viewable, stored as :attr:`layout`) and the run's three steps:
    ``_prepare()`` returns ``(inputs, function, args)`` (optionally with a fourth item,
    the run's time budget [s]) or None (bad input: the messages
    are set), ``state.accept(inputs, outcome)`` and ``state.reject(inputs, error)``. The
    state implements ``to_saved()``, ``restore(saved)``, ``query()`` and
    ``apply_query(query)``. ``_syncing`` is True while the page copies state values into
    its widgets, so that their watchers do not start runs.
    """

    lab: str = ""

    def __init__(self, state, context: PageContext | None = None) -> None:
        self.state = state
        self.context = context or local_context(self.lab)
        self._syncing = False
        self._busy = False
        self._rerun = False
        self._busy_timer = None
        self._started = 0.0
        self.server_ms = 0.0
        """The server's time of the last run [ms]: from the request to the redraw sent."""
        self.calculations = 0
        """Runs drawn on this page."""
        self._doc = pn.state.curdoc
        self._restoring = self._restore()
        self.fields: dict[str, NumberField] = {}
        self.errors: dict[str, pn.pane.HTML] = {}
        self.field_boxes: dict[str, pn.Column] = {}
        # The status line wraps: in the ABS and tyre pages' narrow sidebar one line was
        # cut off at the sidebar's edge.
        self.status = LiveHTML(styles={"color": MUTED_COLOUR, "font-size": "13px",
                                       "white-space": "normal", "overflow-wrap": "anywhere",
                                       "min-height": "20px"},
                               css_classes=["vdlab-status"])  # fmt: skip
        self._build_widgets()
        self._build_figures()
        self._wire()
        self.layout = self._build_layout()
        self.start_run()

    # ------------------------------------------------------------ saved state
    def _restore(self) -> bool:
        restored = False
        saved = self.context.saved()
        if saved:
            try:
                self.state.restore(saved)
                restored = True
            except Exception:  # noqa: BLE001 - a bad saved state must not stop the page
                logger.exception("%s: the saved session could not be restored", self.lab)
        if self.context.query:
            self.state.apply_query(self.context.query)
        return restored

    def _after_run(self) -> None:
        try:
            self.context.save(self.state.to_saved())
            self.context.publish_query(self.state.query())
        except Exception:  # noqa: BLE001 - saving must never break the page
            logger.exception("%s: the session could not be saved", self.lab)

    # -------------------------------------------------------------------- runs
    @property
    def live(self) -> bool:
        """Whether changes recalculate at once (the page's Live update box)."""
        checkbox = getattr(self, "live_box", None)
        return True if checkbox is None else bool(checkbox.value)

    def request_run(self) -> None:
        """Recalculate after a change, if Live update is on."""
        if self.live:
            self.start_run()

    def start_run(self) -> None:
        """Check the inputs and start a run (or merge into the one that is out)."""
        if self._busy:
            self._rerun = True
            return
        try:
            prepared = self._prepare()
        except Exception as error:  # noqa: BLE001 - never a traceback on the page
            logger.exception("%s: preparing a run failed", self.lab)
            self.state.reject(None, error)
            prepared = None
        if prepared is None:
            self._refresh_errors()
            self._show_status()
            return
        inputs, function, args, *budget = prepared
        budget = budget[0] if budget else None
        self._started = time.perf_counter()
        if self.context.in_process or self._doc is None or self._doc.session_context is None:
            future = self.context.runner.submit(function, *args, budget=budget)
            self._finish(inputs, future)
            return
        self._busy = True
        self._busy_timer = self._doc.add_timeout_callback(self._show_busy, BUSY_DELAY_MS)
        future = self.context.runner.submit(function, *args, budget=budget)
        future.add_done_callback(partial(self._schedule_finish, inputs))

    def _schedule_finish(self, inputs, future) -> None:
        # Called in a worker thread: hand the result to the document's event loop.
        try:
            self._doc.add_next_tick_callback(partial(self._finish_on_loop, inputs, future))
        except Exception:  # noqa: BLE001 - the session closed meanwhile
            logger.debug("%s: a run finished after its session closed", self.lab)

    def _finish_on_loop(self, inputs, future) -> None:
        with set_curdoc(self._doc):
            self._finish(inputs, future)

    def _finish(self, inputs, future) -> None:
        self._busy = False
        if self._busy_timer is not None:
            try:
                self._doc.remove_timeout_callback(self._busy_timer)
            except (ValueError, AttributeError):
                pass
            self._busy_timer = None
        try:
            outcome = future.result()
        except Exception as error:  # noqa: BLE001 - shown next to its field
            self.state.reject(inputs, error)
            ok = False
        else:
            try:
                self.state.accept(inputs, outcome, restoring=self._restoring)
                self.calculations += 1
                ok = True
            except Exception as error:  # noqa: BLE001 - never a traceback on the page
                logger.exception("%s: a run's result could not be shown", self.lab)
                self.state.reject(inputs, error)
                ok = False
        self._restoring = False
        # The page makes every value it sends itself (arrays of the right type, known
        # names): Bokeh's check of each property set is skipped, a third of the server's
        # time of a redraw. The address bar's query goes in the same message as the
        # plots: a second message made the browser handle a second patch while painting.
        with pn.io.hold(), validate(False):
            self._refresh_errors()
            if ok:
                self._draw()
            self.server_ms = (time.perf_counter() - self._started) * 1000.0
            self._show_status()
            if ok:
                self._after_run()
        if self._rerun:
            self._rerun = False
            self.start_run()

    def run(self) -> None:
        """Calculate now with the current fields (the Calculate button)."""
        self.start_run()

    def run_task(self, function, *args, done, budget=None) -> None:
        """Run ``function(*args)`` on the page's runner and call ``done(future)`` on the
        page's event loop when it finishes (at once when the runner is in-process): for
        work beside the main run (a fit, a zoom into a long run)."""
        future = self.context.runner.submit(function, *args, budget=budget)
        if self.context.in_process or self._doc is None or self._doc.session_context is None:
            done(future)
            return

        def hand_over(finished) -> None:
            try:
                self._doc.add_next_tick_callback(partial(self._call_on_loop, done, finished))
            except Exception:  # noqa: BLE001 - the session closed meanwhile
                logger.debug("%s: a task finished after its session closed", self.lab)

        future.add_done_callback(hand_over)

    def _call_on_loop(self, function, *args) -> None:
        with set_curdoc(self._doc):
            with pn.io.hold():
                function(*args)

    def _show_busy(self) -> None:
        self._busy_timer = None
        if self._busy:
            self.status.object = (
                '<span class="vdlab-busy" role="status">'
                '<span class="vdlab-spinner"></span> Calculating…</span>'
            )

    def _show_status(self) -> None:
        """The status line under the Calculate button: the run shown (``data-run``), how
        many runs were drawn (``data-calculations``) and the server's time of the last one
        (``data-server-ms``), with the lab's one-line summary."""
        number = self._run_number()
        if not number:
            return
        self.status.object = (
            f'<span data-run="{number}" data-calculations="{self.calculations}" '
            f'data-server-ms="{self.server_ms:.1f}">{html.escape(self._status_text())}</span>'
        )

    def _run_number(self) -> int:
        """The number of the run shown (0 before the first)."""
        return 0

    def _status_text(self) -> str:
        """The status line's text."""
        return f"Showing run {self._run_number()}"

    # ------------------------------------------------------------------ fields
    def _add_number_field(self, spec, value) -> None:
        """A number field for ``spec`` (label with its unit, its message under it), stored
        in :attr:`fields` and :attr:`field_boxes` under ``spec.key``."""
        widget = NumberField(
            label=spec.title,
            text=number_text(value),
            step=spec.step,
            description=spec.help,
            sizing_mode="stretch_width",
            css_classes=[f"field-{spec.key}"],
            margin=(5, 10),
        )
        self.fields[spec.key] = widget
        self.field_boxes[spec.key] = widget

    def _watch_fields(self, handler) -> None:
        """Call ``handler(key, text)`` on every commit of a number field."""
        for key, widget in self.fields.items():
            widget.param.watch(lambda event, key=key: handler(key, self.fields[key].text),
                               "commits")  # fmt: skip

    def _show_field_errors(self) -> None:
        """Each field's message from the state (number fields show theirs themselves, other
        fields in the error pane under them, :attr:`errors`)."""
        errors = self.state.errors
        for key, widget in self.fields.items():
            message = errors.get(key) or ""
            if widget.message != message:
                widget.message = message
        for key, pane in self.errors.items():
            show_error(pane, errors.get(key))

    def _set_field_text(self, key: str, value) -> None:
        widget = self.fields[key]
        text = number_text(value)
        if widget.text != text:
            widget.text = text


def file_error_pane() -> pn.pane.HTML:
    """A hidden one-line error pane for a file or selector (filled by ``show_error``)."""
    return pn.pane.HTML(
        "", visible=False, styles={"color": ERROR_COLOUR, "font-size": "13px"},
        sizing_mode="stretch_width",
    )  # fmt: skip


def general_error_pane() -> pn.pane.HTML:
    """The hidden page-wide error line (an error that belongs to no single field)."""
    return pn.pane.HTML(
        "",
        visible=False,
        styles={"color": ERROR_COLOUR, "font-size": "14px"},
        sizing_mode="stretch_width",
        css_classes=["vdlab-general-error"],
    )


async def worker_download(runner, error_pane, failure: str, function, *args, budget=None):
    """A download of the text ``function(*args)`` returns, computed by ``runner`` (a worker
    when served) without blocking the page; for an async ``FileDownload`` callback.

    A failure is shown as ``"{failure}: {error}"`` in ``error_pane`` and nothing is
    downloaded (None, see :class:`~vdlab.gui.widgets.Download`).
    """
    import asyncio

    try:
        text = await asyncio.wrap_future(runner.submit(function, *args, budget=budget))
    except Exception as error:  # noqa: BLE001 - shown inline, never as a traceback
        show_error(error_pane, f"{failure}: {one_line(error)}")
        return None
    show_error(error_pane, None)
    return io.StringIO(text) if isinstance(text, str) else io.BytesIO(text)


def report_download(page) -> Download:
    """The page's "Lab report (HTML)" button: a self-contained report of the session,
    written by a worker (:func:`vdlab.gui.report.session_report`)."""
    from vdlab.gui import report

    error = file_error_pane()

    async def make():
        return await worker_download(
            page.context.runner, error, "cannot write the report", report.lab_report_html,
            page.lab, page.state.to_saved(), budget=REPORT_TIME_BUDGET,
        )  # fmt: skip

    button = Download(
        callback=make, filename=f"vdlab-{page.lab}-report.html", label="Lab report (HTML)",
        color="light", sizing_mode="stretch_width", css_classes=["vdlab-report"],
        description="The parameters, inputs, feedback, every run and each figure, in one "
        "HTML file to hand in.",
    )  # fmt: skip
    page.report_error = error

    def session_file():
        from vdlab.gui.store import session_file_text

        return io.StringIO(session_file_text({page.lab: page.state.to_saved()}))

    keep = Download(
        callback=session_file, filename=f"vdlab-{page.lab}-session.json",
        label="Session file (JSON)", color="light", sizing_mode="stretch_width",
        description="Everything of this page, to keep or for vdlab report FILE.",
    )  # fmt: skip
    return pn.Column(button, keep, error, margin=0, sizing_mode="stretch_width")


def text_download(make_text, error_pane: pn.pane.HTML, failure: str) -> io.StringIO | None:
    """A download of the text ``make_text()`` returns (for a ``FileDownload`` callback).

    Any error is shown as ``"{failure}: {error}"`` in ``error_pane`` (never a traceback on
    the page) and nothing is downloaded (None: Panel then sends no file at all, rather
    than an empty one).
    """
    try:
        text = make_text()
    except Exception as error:  # noqa: BLE001 - shown inline, never as a traceback
        show_error(error_pane, f"{failure}: {one_line(error)}")
        return None
    show_error(error_pane, None)
    return io.StringIO(text)
