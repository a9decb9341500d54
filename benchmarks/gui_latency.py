"""Redraw latency and memory of the web app, measured in headless Chromium side by side
with a one-figure reference page.

Run: ``uv run python benchmarks/gui_latency.py [--changes 40] [--long-changes 12]
[--sessions 10] [--trace] [--screenshot docs/images/cornering-page.png]``

What it prints:

1. Speed field changed → new plot painted, for the cornering page's default run (10 s at
   1 ms, both models: 2 x 10,001 samples per trace pair): the browser records
   ``performance.now()`` when the new speed is committed (the input's change event, as on
   Enter) and again two animation frames after the non-linear trace's data source changed,
   i.e. after the frame with the new plot was painted. Side by side, interleaved change by
   change so that both see the same load of the shared machine: the reference page, one
   number field and ONE figure with two 10,001-point lines recomputed on every change (no
   model). Median (p50) and 95th percentile of each, and their ratios (goal: p50 ≤ 1.3x,
   p95 ≤ 1.5x the reference).
2. The same for a run of 1,000,001 samples per model (1,000 s at 1 ms; goal: within 2x the
   reference), with the server's part (the run in a worker) stated separately.
3. With ``--trace``: a Chromium performance trace of ten changes of each page, the
   renderer's main-thread time per change by kind (script, style and layout, paint,
   compositing), its busy and CPU time and style recalculations per change, and the
   browser's work on other threads (raster, GPU process).
4. Server memory: the server process and its workers once listening, with ``--sessions``
   open sessions, and after they are closed (the server drops a closed session after
   15 s).
"""

from __future__ import annotations

import argparse
import collections
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

from gui_servers import (
    CHROMIUM,
    CHROMIUM_ARGS,
    Server,
    children,
    free_port,
    load_line,
    percentile,
    rss_mb,
    vdlab_server,
)

MEASURE_CHANGE = """
async ([input, value, sourceName]) => {
    const source = Bokeh.documents[0].get_model_by_name(sourceName);
    const drawn = new Promise((resolve) => {
        const slot = () => {
            source.change.disconnect(slot);
            requestAnimationFrame(() => requestAnimationFrame(() => resolve(performance.now())));
        };
        source.change.connect(slot);
    });
    const start = performance.now();
    input.value = String(value);
    input.dispatchEvent(new Event("change", {bubbles: true}));
    const end = await drawn;
    return end - start;
}
"""


def serve_reference(port: int) -> None:
    """The reference page: one number field and one Bokeh figure with two 10,001-point
    lines, recomputed (two sines, no model) on every change."""
    import numpy as np
    import panel as pn
    from bokeh.models import ColumnDataSource
    from bokeh.plotting import figure

    def columns(value: float) -> dict:
        t = np.linspace(0.0, 10.0, 10_001)
        return {"t": t.astype(np.float32), "b": np.sin(value * t).astype(np.float32)}

    def session():
        sources = [ColumnDataSource(columns(20.0), name=f"run-{m}") for m in ("a", "nonlinear")]
        fig = figure(height=300, sizing_mode="stretch_width")
        for source, colour in zip(sources, ("#0072B2", "#D55E00"), strict=True):
            fig.line("t", "b", source=source, color=colour)
        field = pn.widgets.FloatInput(value=20.0, css_classes=["field-speed"])
        status = pn.pane.HTML('<span data-run="1">1</span>')

        def changed(event):
            with pn.io.hold():
                for source in sources:
                    source.data = columns(event.new)
                status.object = '<span data-run="1">1</span>'

        field.param.watch(changed, "value")
        return pn.Column(field, status, pn.pane.Bokeh(fig, sizing_mode="stretch_width"))

    pn.serve({"cornering": session}, port=port, address="127.0.0.1", show=False,
             websocket_origin=[f"127.0.0.1:{port}"])  # fmt: skip


def reference_server() -> Server:
    port = free_port()
    return Server([sys.executable, __file__, "--serve-reference", str(port)], port)


def open_page(browser, url: str, viewport=(1500, 1100)):
    context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
    page = context.new_page()
    page.goto(url, timeout=120_000)
    page.wait_for_function("() => window.Bokeh && Bokeh.documents.length > 0", timeout=120_000)
    page.locator("span[data-run]").first.wait_for(timeout=120_000)
    return context, page


def speed_input(page):
    return page.locator(".field-speed input").first.element_handle()


def commit(page, key: str, value, timeout: float = 120.0) -> None:
    """Type a value into a number field and wait until the run it starts is shown."""
    status = page.locator("span[data-calculations]").first
    before = status.get_attribute("data-calculations")
    field = page.locator(f".field-{key} input").first
    field.fill(str(value))
    field.press("Enter")
    deadline = time.monotonic() + timeout
    while status.get_attribute("data-calculations") == before:
        if time.monotonic() > deadline:
            raise RuntimeError(f"no run after {key} = {value}")
        time.sleep(0.05)


def interleaved(page, reference, changes: int, pause: float, offset: float = 0.0):
    """``changes`` speed changes on each page, alternating; latencies [ms] of both."""
    speed, reference_speed = speed_input(page), speed_input(reference)
    for warm_up in (21, 22):  # the first changes may still compile or allocate
        page.evaluate(MEASURE_CHANGE, [speed, warm_up + offset, "run-nonlinear"])
        reference.evaluate(MEASURE_CHANGE, [reference_speed, warm_up, "run-nonlinear"])
    latencies, baseline = [], []
    for index in range(changes):
        value = 20.0 + 0.25 * (index % 8 + 1) + (0.01 if index % 16 >= 8 else 0.0)
        time.sleep(pause)
        latencies.append(page.evaluate(MEASURE_CHANGE, [speed, value + offset, "run-nonlinear"]))
        time.sleep(pause)
        baseline.append(reference.evaluate(MEASURE_CHANGE,
                                           [reference_speed, value, "run-nonlinear"]))  # fmt: skip
    return latencies, baseline


def ratio_lines(label: str, latencies, baseline, goal_p50, goal_p95) -> list[str]:
    p50, p95 = statistics.median(latencies), percentile(latencies, 0.95)
    r50, r95 = statistics.median(baseline), percentile(baseline, 0.95)
    return [
        f"  {label:26s}: p50 {p50:6.1f} ms, p95 {p95:6.1f} ms, max {max(latencies):6.1f} ms",
        f"  {'reference, interleaved':26s}: p50 {r50:6.1f} ms, p95 {r95:6.1f} ms",
        f"  {'ratio to the reference':26s}: p50 {p50 / r50:.2f} (goal ≤ {goal_p50}), "
        f"p95 {p95 / r95:.2f} (goal ≤ {goal_p95})",
    ]


# ---------------------------------------------------------------- tracing
_KINDS = {
    "script": ("FunctionCall", "EvaluateScript", "RunMicrotasks", "v8.run", "V8.Execute",
               "TimerFire", "FireAnimationFrame", "EventDispatch", "v8.callFunction"),
    "style and layout": ("UpdateLayoutTree", "Layout", "Document::updateStyle",
                         "LocalFrameView::UpdateStyleAndLayout", "ParseAuthorStyleSheet",
                         "CSSParserImpl::parseStyleSheet"),
    "paint": ("Paint", "PrePaint", "PaintImage", "Layerize", "Canvas2DResourceProvider::ProduceCanvasResource"),
    "compositing": ("Commit", "LayerTreeHost::DoUpdateLayers", "UpdateLayer", "CompositeLayers"),
}  # fmt: skip


def trace_summary(browser, url: str, changes: int = 10) -> dict:
    """Per change [ms]: the renderer main thread's time by kind (self time of the named
    events), its total busy time, and the busy time of the other threads."""
    context, page = open_page(browser, url)
    speed = speed_input(page)
    for value in (21, 22, 23):
        page.evaluate(MEASURE_CHANGE, [speed, value, "run-nonlinear"])
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "trace.json"
        browser.start_tracing(page=page, path=str(path), categories=[
            "devtools.timeline", "disabled-by-default-devtools.timeline", "v8.execute",
            "toplevel", "blink", "cc"])  # fmt: skip
        for index in range(changes):
            time.sleep(0.4)
            page.evaluate(MEASURE_CHANGE, [speed, 20 + 0.25 * (index % 8 + 1), "run-nonlinear"])
        browser.stop_tracing()
        data = json.loads(path.read_text())
    context.close()
    events = data["traceEvents"] if isinstance(data, dict) else data
    threads = {(e["pid"], e["tid"]): e["args"]["name"] for e in events
               if e.get("ph") == "M" and e.get("name") == "thread_name"}  # fmt: skip
    main = sorted((e for e in events if e.get("ph") == "X" and "dur" in e
                   and threads.get((e["pid"], e["tid"])) == "CrRendererMain"),
                  key=lambda e: (e["ts"], -e["dur"]))  # fmt: skip
    self_time: collections.Counter = collections.Counter()
    stack: list = []
    for event in main:
        while stack and stack[-1]["ts"] + stack[-1]["dur"] <= event["ts"]:
            stack.pop()
        if stack:
            self_time[stack[-1]["name"]] -= event["dur"]
        self_time[event["name"]] += event["dur"]
        stack.append(event)
    summary = {kind: sum(self_time[name] for name in names) / 1000.0 / changes
               for kind, names in _KINDS.items()}  # fmt: skip
    busy: collections.Counter = collections.Counter()
    cpu = 0
    for event in events:
        if event.get("ph") == "X" and event.get("name") == "ThreadControllerImpl::RunTask":
            thread = threads.get((event["pid"], event["tid"]), "?")
            busy[thread] += event["dur"]
            if thread == "CrRendererMain":
                cpu += event.get("tdur", 0)
    summary["main thread busy"] = busy["CrRendererMain"] / 1000.0 / changes
    # Thread time: what the page's work costs, less dependent on the machine's load than
    # the wall-clock busy time.
    summary["main thread CPU"] = cpu / 1000.0 / changes
    summary["style recalculations"] = (
        sum(1 for e in main if e["name"] == "UpdateLayoutTree") / changes
    )
    summary["other threads busy"] = (
        sum(value for name, value in busy.items() if name not in ("CrRendererMain", "?"))
        / 1000.0
        / changes
    )
    summary["style sheets parsed"] = (
        sum(1 for e in events if e.get("name") == "CSSParserImpl::parseStyleSheet") / changes
    )
    return summary


# ----------------------------------------------------------------- memory
def memory_line(pid: int) -> str:
    workers = children(pid)
    total = rss_mb(pid) + sum(rss_mb(child) for child in workers)
    return (f"server {rss_mb(pid):6.1f} MB (private {rss_mb(pid, 'RssAnon'):5.1f}), "
            f"with its {len(workers)} worker processes {total:6.1f} MB")  # fmt: skip


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--changes", type=int, default=40, help="speed changes timed")
    parser.add_argument("--long-changes", type=int, default=12,
                        help="speed changes timed with the 1e6-sample run")  # fmt: skip
    parser.add_argument("--pause", type=float, default=0.3,
                        help="seconds between changes (a student's pace)")  # fmt: skip
    parser.add_argument("--sessions", type=int, default=10, help="sessions for the memory figure")
    parser.add_argument("--trace", action="store_true", help="also trace both pages")
    parser.add_argument("--screenshot", type=Path, help="also save a page screenshot here")
    parser.add_argument("--serve-reference", type=int, metavar="PORT", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.serve_reference:
        serve_reference(args.serve_reference)
        return 0

    from playwright.sync_api import sync_playwright

    lines = []
    with vdlab_server() as server, reference_server() as reference:
        memory_start = memory_line(server.pid)
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            context, page = open_page(browser, server.url + "/cornering")
            reference_context, reference_page = open_page(browser, reference.url + "/cornering")
            latencies, baseline = interleaved(page, reference_page, args.changes, args.pause)
            points = page.evaluate(
                "() => ['linear', 'nonlinear'].map(m => "
                "Bokeh.documents[0].get_model_by_name('run-' + m).data.t.length)"
            )
            lines.append(f"cornering page, {args.changes} speed changes, 10 s run at 1 ms, both "
                         f"models (10,001 samples each, {points[0]} + {points[1]} points drawn)")  # fmt: skip
            lines += ratio_lines("change -> new plot drawn", latencies, baseline, 1.3, 1.5)
            if args.screenshot:
                take_screenshot(page, args.screenshot)

            commit(page, "end_time", 1000)
            long_latencies, long_baseline = interleaved(
                page, reference_page, args.long_changes, args.pause, offset=0.005
            )
            points = page.evaluate(
                "() => Bokeh.documents[0].get_model_by_name('run-nonlinear').data.t.length"
            )
            lines.append(f"the same with 1,000,001 samples per model (1,000 s at 1 ms; "
                         f"{points} points drawn per model), {args.long_changes} changes")  # fmt: skip
            lines += ratio_lines("change -> new plot drawn", long_latencies, long_baseline, 2.0,
                                 "-")  # fmt: skip
            lines.append(
                f"  {'server part alone':26s}: {worker_time_ms():6.1f} ms (the run of both models "
                "for 1,000 s in this process, median of 3)"
            )
            commit(page, "end_time", 10)
            context.close()
            reference_context.close()

            if args.trace:
                lines.append("Chromium trace, 10 changes each, per change [ms]:")
                for name, url in (("vdlab", server.url + "/cornering"),
                                  ("reference", reference.url + "/cornering")):  # fmt: skip
                    summary = trace_summary(browser, url)
                    lines.append(f"  {name:9s} " + ", ".join(
                        f"{kind} {value:.1f}" for kind, value in summary.items()))  # fmt: skip

            contexts = []
            for _ in range(args.sessions):
                context, page = open_page(browser, server.url + "/cornering")
                commit(page, "speed", 22)  # one overlay kept as well
                contexts.append(context)
            time.sleep(2.0)
            memory_open = memory_line(server.pid)
            for context in contexts:
                context.close()
            browser.close()
        time.sleep(25.0)  # closed sessions are dropped after 15 s, memory trimmed after
        memory_closed = memory_line(server.pid)

    lines.append(f"memory once listening (workers loaded): {memory_start}")
    lines.append(f"memory with {args.sessions} open sessions        : {memory_open}")
    lines.append(f"memory 25 s after they closed        : {memory_closed}")
    lines.append(load_line())
    print("\n".join(lines))
    return 0


def worker_time_ms() -> float:
    """The run of a 1e6-sample job as a worker does it, in this process [ms]."""
    from vdlab.gui import cornering_tasks as tasks
    from vdlab.gui.cornering_state import CorneringSession

    session = CorneringSession()
    session.set_value("end_time", 1000)
    inputs = session.validate()
    view = tasks.PlotView("lateral_velocity", "yaw_rate", 1000)
    times = []
    for _ in range(3):
        start = time.perf_counter()
        tasks.run(inputs, view)
        times.append((time.perf_counter() - start) * 1000.0)
    return statistics.median(times)


def take_screenshot(page, path: Path) -> None:
    """A README screenshot: a second run at another speed shows the faded overlay."""
    commit(page, "speed", 25)
    page.mouse.move(0, 0)
    time.sleep(0.5)
    path.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(path), full_page=True)
    print(f"screenshot saved to {path}")


if __name__ == "__main__":
    sys.exit(main())
