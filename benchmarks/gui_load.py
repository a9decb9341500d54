"""Server capacity of the web app: many sessions driven without a browser.

Run: ``uv run python benchmarks/gui_load.py [--sessions 1,4,8,16] [--step-seconds 10]
[--pace 1.0]``

Each simulated student is a Bokeh session over its own websocket, spoken as the browser
speaks it (the Bokeh protocol: pull the document, announce it ready, send property
patches) but with nothing rendered; all students share one asyncio loop in this process.
A student opens the cornering page, then changes the speed field at its own pace (one
commit every ``--pace`` seconds on average, randomised) and waits for the page's new
trace data to arrive. Its latency is the time from the commit sent to the new data
received: the server's whole reaction (validation, the run in a worker process, the
decimation, the redraw message) plus the localhost round trip. The number of sessions
grows step by step, each step for ``--step-seconds``; each step prints the runs
completed per second and the latency's p50 and p95, and the memory of the server and its
workers. The capacity is the largest throughput of a step whose p95 stayed under 100 ms.
At the end every session closes and, once the server has dropped them (15 s), the memory
is measured again.

Two things a client session must do for the page to answer (both are what BokehJS does):

- send the ``document_ready`` event once the document is pulled: Panel treats a session
  as connected only then, and drops the changes of a session that is not connected (the
  full document it sends on connection carries them);
- keep reading the websocket: ``bokeh.client``'s synchronous session reads only while it
  waits for a reply of its own, and drops the server's patches that arrive meanwhile, so
  it never sees the new data (this script's earlier version completed no run).

Bounds: the server is started by this script on 127.0.0.1 (a free port, a temporary data
folder) and stopped at the end; at most 60 sessions; every step ends after its time, every
wait for a run after ``RUN_TIMEOUT`` seconds.
"""

from __future__ import annotations

import argparse
import asyncio
import random
import re
import statistics
import sys
import time

from gui_servers import children, load_line, percentile, rss_mb, vdlab_server

MAX_SESSIONS = 60
P95_LIMIT_MS = 100.0
RUN_TIMEOUT = 30.0
"""Longest wait for one run's data [s]; a run not back by then counts as timed out."""
SERVER_MS = re.compile(r"data-server-ms=(?:\"|&quot;)([0-9.]+)")
"""The page's status line carries its server time of the run shown [ms] (as HTML-escaped
text: the status block is a Panel HTML model)."""
CLOSED_WAIT = 25.0
"""Wait after closing sessions before the memory is read [s]: the server drops a closed
session after 15 s (checking every 2 s) and returns the memory 2 s later."""
MESSAGE_LIMIT = 64 * 1024 * 1024
"""Largest websocket message a student accepts [bytes] (the first document is ~5 MB)."""


class Student:
    """One session of the cornering page over a websocket, committing speeds at its pace."""

    def __init__(self, ws_url: str, pace: float, seed: int):
        self.ws_url = ws_url
        self.random = random.Random(seed)
        self.pace = pace
        self.latencies: list[tuple[float, float, float]] = []  # (when, latency, server [ms])
        self.server_ms = float("nan")
        self.errors = 0
        self.arrived = asyncio.Event()
        self.closing = False

    async def open(self) -> None:
        # the client document must know the page's model classes: Panel's and vdlab's
        import panel.models  # noqa: F401
        from bokeh.client.websocket import WebSocketClientConnectionWrapper
        from bokeh.document import Document
        from bokeh.events import DocumentReady
        from bokeh.protocol import Protocol
        from bokeh.protocol.receiver import Receiver
        from bokeh.util.token import generate_jwt_token, generate_session_id
        from tornado.websocket import websocket_connect

        import vdlab.gui.browser_link  # noqa: F401
        import vdlab.gui.widgets  # noqa: F401

        token = generate_jwt_token(generate_session_id())
        connection = await websocket_connect(self.ws_url, subprotocols=["bokeh", token],
                                             max_message_size=MESSAGE_LIMIT)  # fmt: skip
        self.socket = WebSocketClientConnectionWrapper(connection)
        self.protocol = Protocol()
        self.receiver = Receiver(self.protocol)
        await self._expect("ACK")
        await self.protocol.create("PULL-DOC-REQ").send(self.socket)
        reply = await self._expect("PULL-DOC-REPLY")
        self.document = Document()
        reply.push_to_document(self.document)
        self.field = next(m for m in self.document.models
                          if "field-speed" in (getattr(m, "css_classes", None) or []))  # fmt: skip
        self.source_id = self.document.get_model_by_name("run-nonlinear").id
        self.outbox = []
        self.document.on_change(self.outbox.append)
        self.document.callbacks.send_event(DocumentReady())
        await self._send_outbox()
        self.reader = asyncio.create_task(self._read())

    async def _pop(self):
        while True:
            fragment = await self.socket.read_message()
            if fragment is None:
                return None
            message = await self.receiver.consume(fragment)
            if message is not None:
                return message

    async def _expect(self, kind: str):
        message = await self._pop()
        if message is None or message.msgtype != kind:
            raise RuntimeError(f"expected {kind} from the server, got {message!r}")
        return message

    async def _send_outbox(self) -> None:
        events, self.outbox[:] = list(self.outbox), []
        if events:
            await self.protocol.create("PATCH-DOC", events).send(self.socket)

    async def _read(self) -> None:
        # The patches are only looked at, not applied: the student needs to know that the
        # run's data came, not to hold them (that would be the benchmark's CPU, not the
        # server's).
        while True:
            message = await self._pop()
            if message is None:
                return
            if message.msgtype != "PATCH-DOC":
                continue
            for event in message.content.get("events", []):
                model = event.get("model") or {}
                if event.get("kind") == "ColumnDataChanged" and model.get("id") == self.source_id:
                    self.arrived.set()
                new = event.get("new")
                if isinstance(new, str) and (found := SERVER_MS.search(new)):
                    self.server_ms = float(found.group(1))

    async def run(self) -> None:
        await asyncio.sleep(self.random.uniform(0.0, self.pace))
        while not self.closing:
            value = 20.0 + self.random.choice((0.5, 1.0, 1.5, 2.0, 2.5))
            self.arrived.clear()
            self.server_ms = float("nan")
            start = time.perf_counter()
            self.field.data.text = f"{value:g}"
            self.field.data.commits = self.field.data.commits + 1
            await self._send_outbox()
            try:
                await asyncio.wait_for(self.arrived.wait(), RUN_TIMEOUT)
            except TimeoutError:
                self.errors += 1
            else:
                latency = (time.perf_counter() - start) * 1e3
                # the status line comes in the same message as the data, read by now
                self.latencies.append((time.monotonic(), latency, self.server_ms))
            await asyncio.sleep(self.random.expovariate(1.0 / self.pace))

    def close(self) -> None:
        self.closing = True
        self.reader.cancel()
        self.socket.close()


def memory(pid: int) -> tuple[float, float]:
    """RSS of the server alone and with its workers [MB]."""
    server = rss_mb(pid)
    return server, server + sum(rss_mb(child) for child in children(pid))


async def drive(server, steps, step_seconds: float, pace: float) -> list[str]:
    ws_url = server.url.replace("http://", "ws://") + "/cornering/ws"
    base_server, base_total = memory(server.pid)
    lines = [f"listening: server {base_server:.0f} MB, with workers {base_total:.0f} MB"]
    print(lines[-1], flush=True)
    # One session opened and closed first: the first session imports the pages' modules
    # and fills the server's caches, which stay; the memory once it is dropped is what
    # the closed sessions of the class should fall back to.
    first = Student(ws_url, pace, seed=-1)
    await first.open()
    first.close()
    await asyncio.sleep(CLOSED_WAIT)
    warm_server, warm_total = memory(server.pid)
    lines.append(f"one session opened and closed: server {warm_server:.0f} MB, with workers "
                 f"{warm_total:.0f} MB")  # fmt: skip
    print(lines[-1], flush=True)
    students: list[Student] = []
    tasks = []
    best = None
    previous = None  # (sessions, server RSS [MB]) of the step before
    for count in steps:
        while len(students) < count:
            student = Student(ws_url, pace, seed=len(students))
            await student.open()
            students.append(student)
            tasks.append(asyncio.create_task(student.run()))
        await asyncio.sleep(1.0)
        began = time.monotonic()
        await asyncio.sleep(step_seconds)
        ended = time.monotonic()
        samples = [(latency, server_ms) for s in students
                   for (when, latency, server_ms) in s.latencies if began <= when <= ended]  # fmt: skip
        server_mb, total_mb = memory(server.pid)
        # Memory per session: the growth from the step before over the sessions added (the
        # first session also loads the pages' modules, so it is not counted as one).
        per_session = ""
        if previous is not None:
            added_mb = (server_mb - previous[1]) / (count - previous[0])
            per_session = f", {added_mb:.1f} MB per added session"
        previous = (count, server_mb)
        if samples:
            rate = len(samples) / (ended - began)
            latencies = [latency for latency, _ in samples]
            server_times = [ms for _, ms in samples if ms == ms]  # NaN: status not seen
            p95 = percentile(latencies, 0.95)
            p95_server = percentile(server_times, 0.95) if server_times else float("nan")
            if p95_server < P95_LIMIT_MS and (best is None or rate > best[1]):
                best = (count, rate, p95_server, p95)
            lines.append(
                f"{count:3d} sessions: {rate:5.1f} runs/s; commit -> data p50 "
                f"{statistics.median(latencies):6.1f} ms, p95 {p95:6.1f} ms; server time p50 "
                f"{statistics.median(server_times) if server_times else float('nan'):5.1f} ms, "
                f"p95 {p95_server:5.1f} ms; server {server_mb:4.0f} MB, with workers "
                f"{total_mb:4.0f} MB{per_session}"
            )
        else:
            lines.append(f"{count:3d} sessions: no run completed")
        print(lines[-1], flush=True)
    errors = sum(s.errors for s in students)
    open_server, _ = memory(server.pid)
    for student in students:
        student.close()
    for task in tasks:
        task.cancel()
    await asyncio.gather(*tasks, return_exceptions=True)
    await asyncio.sleep(CLOSED_WAIT)
    closed_server, closed_total = memory(server.pid)
    if best:
        lines.append(f"capacity: {best[1]:.1f} runs/s with a p95 server time of {best[2]:.0f} ms "
                     f"< 100 ms ({best[0]} sessions; commit -> data p95 {best[3]:.0f} ms)")  # fmt: skip
    else:
        lines.append("capacity: no step stayed under a p95 server time of 100 ms")
    lines.append(
        f"{steps[-1]} sessions open: server {open_server:.0f} MB; all closed: server "
        f"{closed_server:.0f} MB, with workers {closed_total:.0f} MB (one session opened and "
        f"closed: {warm_server:.0f} MB; returned {open_server - closed_server:.0f} of "
        f"{open_server - warm_server:.0f} MB); runs that timed out: {errors}"
    )
    print("\n".join(lines[-2:]), flush=True)
    return lines


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sessions", default="1,4,8,16",
                        help="session counts of the steps, comma-separated")  # fmt: skip
    parser.add_argument("--step-seconds", type=float, default=10.0, help="length of each step")
    parser.add_argument("--pace", type=float, default=1.0,
                        help="mean seconds between one student's commits")  # fmt: skip
    parser.add_argument("--workers", type=int, default=None, help="worker processes")
    args = parser.parse_args(argv)
    steps = sorted({min(MAX_SESSIONS, max(1, int(n))) for n in args.sessions.split(",")})

    extra = ["--workers", str(args.workers)] if args.workers else []
    with vdlab_server(*extra) as server:
        lines = asyncio.run(drive(server, steps, args.step_seconds, args.pace))
    lines.append(load_line())
    print(lines[-1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
