"""Server capacity of the web app: many sessions driven without a browser.

Run: ``uv run python benchmarks/gui_load.py [--sessions 1,4,8,16,30] [--step-seconds 20]
[--pace 1.0]``

Each simulated student is a Bokeh client session over a websocket (``bokeh.client``, the
protocol the browser speaks, but nothing is rendered): it opens the cornering page, then
changes the speed field at its own pace (one commit every ``--pace`` seconds on average,
randomised) and waits for the page's new trace data to arrive. Its latency is the time
from the commit sent to the new data received: the server's whole reaction (validation,
the run in a worker process, the decimation, the redraw message) plus the localhost
round trip. The number of sessions grows step by step, each step for ``--step-seconds``;
each step prints the runs completed per second and the latency's p50 and p95, and the
memory of the server and its workers. The capacity is the largest throughput of a step
whose p95 stayed under 100 ms. At the end every session closes and, once the server has
dropped them (15 s), the memory is measured again.

Bounds: the server is started by this script on 127.0.0.1 (a free port, a temporary data
folder) and stopped at the end; at most 60 sessions; every step ends after its time.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import threading
import time

from gui_servers import children, load_line, percentile, rss_mb, vdlab_server

MAX_SESSIONS = 60
P95_LIMIT_MS = 100.0


class Student(threading.Thread):
    """One client session of the cornering page, committing speeds at its pace."""

    def __init__(self, url: str, pace: float, seed: int):
        super().__init__(daemon=True)
        # the client must know the page's model classes: Panel's, and vdlab's own widgets
        import panel.models  # noqa: F401
        from bokeh.client import pull_session

        import vdlab.gui.browser_link  # noqa: F401
        import vdlab.gui.widgets  # noqa: F401

        self.session = pull_session(url=url)
        document = self.session.document
        self.field = next(m for m in document.models
                          if "field-speed" in (getattr(m, "css_classes", None) or []))  # fmt: skip
        self.source = document.get_model_by_name("run-nonlinear")
        self.arrived = threading.Event()
        self.source.on_change("data", lambda attr, old, new: self.arrived.set())
        self.random = random.Random(seed)
        self.pace = pace
        self.latencies: list[tuple[float, float]] = []  # (when, latency [ms])
        self.stop = threading.Event()
        self.errors = 0

    def run(self) -> None:
        value = 20.0
        time.sleep(self.random.uniform(0.0, self.pace))
        while not self.stop.is_set():
            value = 20.0 + self.random.choice((0.5, 1.0, 1.5, 2.0, 2.5))
            self.arrived.clear()
            start = time.perf_counter()
            self.field.data.text = f"{value:g}"
            self.field.data.commits = self.field.data.commits + 1
            deadline = start + 30.0
            while not self.arrived.is_set() and time.perf_counter() < deadline:
                self.session.force_roundtrip()  # processes what the server sent meanwhile
                if not self.arrived.is_set():
                    time.sleep(0.001)
            if self.arrived.is_set():
                self.latencies.append((time.monotonic(), (time.perf_counter() - start) * 1e3))
            else:
                self.errors += 1
            self.stop.wait(self.random.expovariate(1.0 / self.pace))

    def close(self) -> None:
        self.stop.set()
        self.join(timeout=40)
        self.session.close()


def memory(pid: int) -> tuple[float, float]:
    """RSS of the server alone and with its workers [MB]."""
    server = rss_mb(pid)
    return server, server + sum(rss_mb(child) for child in children(pid))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sessions", default="1,4,8,16,30",
                        help="session counts of the steps, comma-separated")  # fmt: skip
    parser.add_argument("--step-seconds", type=float, default=20.0, help="length of each step")
    parser.add_argument("--pace", type=float, default=1.0,
                        help="mean seconds between one student's commits")  # fmt: skip
    parser.add_argument("--workers", type=int, default=None, help="worker processes")
    args = parser.parse_args(argv)
    steps = sorted({min(MAX_SESSIONS, max(1, int(n))) for n in args.sessions.split(",")})

    extra = ["--workers", str(args.workers)] if args.workers else []
    lines = []
    with vdlab_server(*extra) as server:
        url = server.url + "/cornering"
        base_server, base_total = memory(server.pid)
        lines.append(f"listening: server {base_server:.0f} MB, with workers {base_total:.0f} MB")
        students: list[Student] = []
        best = None
        for count in steps:
            while len(students) < count:
                student = Student(url, args.pace, seed=len(students))
                student.start()
                students.append(student)
            time.sleep(1.0)
            began = time.monotonic()
            time.sleep(args.step_seconds)
            ended = time.monotonic()
            samples = [latency for s in students for (when, latency) in s.latencies
                       if began <= when <= ended]  # fmt: skip
            server_mb, total_mb = memory(server.pid)
            if samples:
                rate = len(samples) / (ended - began)
                p50, p95 = statistics.median(samples), percentile(samples, 0.95)
                if p95 < P95_LIMIT_MS and (best is None or rate > best[1]):
                    best = (count, rate, p95)
                lines.append(
                    f"{count:3d} sessions: {rate:5.1f} runs/s, latency p50 {p50:6.1f} ms, "
                    f"p95 {p95:6.1f} ms; memory server {server_mb:5.0f} MB, with workers "
                    f"{total_mb:5.0f} MB ({(server_mb - base_server) / count:4.1f} MB per "
                    "session in the server)"
                )
            else:
                lines.append(f"{count:3d} sessions: no run completed")
            print(lines[-1], flush=True)
        errors = sum(s.errors for s in students)
        for student in students:
            student.close()
        time.sleep(25.0)  # the server drops a closed session after 15 s and trims after 2 s
        closed_server, closed_total = memory(server.pid)
    if best:
        lines.append(f"capacity: {best[1]:.1f} runs/s with p95 {best[2]:.0f} ms < 100 ms "
                     f"({best[0]} sessions)")  # fmt: skip
    else:
        lines.append("capacity: no step stayed under a p95 of 100 ms")
    lines.append(f"after all {steps[-1]} sessions closed: server {closed_server:.0f} MB, with "
                 f"workers {closed_total:.0f} MB; runs that timed out: {errors}")  # fmt: skip
    lines.append(load_line())
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
