"""The trip of a cornering run to a worker process and back, step by step.

Run: ``uv run python benchmarks/gui_worker_transfer.py [--runs 40]``

One worker (:class:`vdlab.gui.worker.WorkerPool`), the cornering page's default run (10 s
at 1 ms, both models, traces for an 800-pixel plot). Prints the outcome's size, its
pickle and unpickle times, and medians over ``--runs`` round trips of: an empty task,
the same outcome returned again (the transfer alone), and a fresh run with the worker's
time stamps (request to the worker, the run in the worker, the result back); then the
same run in this process. ``--pipe`` sends every result through the pipe (no shared
memory block), as before the shared blocks.
"""

from __future__ import annotations

import argparse
import pickle
import statistics
import time

_KEPT: dict = {}


def nothing() -> None:
    """An empty task (the pool's own round trip)."""


def kept_outcome(inputs, view):
    """The run's outcome, computed once per worker and returned again after."""
    from vdlab.gui import cornering_tasks as tasks

    if "outcome" not in _KEPT:
        _KEPT["outcome"] = tasks.run(inputs, view)
    return _KEPT["outcome"]


def stamped_run(inputs, view):
    """A fresh run with the worker's clock [s] before and after it."""
    from vdlab.gui import cornering_tasks as tasks

    started = time.perf_counter()
    outcome = tasks.run(inputs, view)
    return started, time.perf_counter(), outcome


def _median_ms(values) -> str:
    return f"{statistics.median(values) * 1e3:6.2f} ms (min {min(values) * 1e3:6.2f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=40, help="round trips timed per kind")
    parser.add_argument("--pipe", action="store_true", help="results through the pipe only")
    args = parser.parse_args()

    from vdlab import cornering as core
    from vdlab.gui import cornering_tasks as tasks
    from vdlab.gui import worker
    from vdlab.gui.cornering_state import CorneringSession

    inputs = CorneringSession().validate()
    view = tasks.PlotView(core.OUTPUT_COLUMNS[1], core.OUTPUT_COLUMNS[2], 800)
    outcome = tasks.run(inputs, view)
    data = pickle.dumps(outcome, protocol=5)
    dumps, loads, local = [], [], []
    for _ in range(args.runs):
        started = time.perf_counter()
        pickle.dumps(outcome, protocol=5)
        dumps.append(time.perf_counter() - started)
        started = time.perf_counter()
        pickle.loads(data)
        loads.append(time.perf_counter() - started)
        started = time.perf_counter()
        tasks.run(inputs, view)
        local.append(time.perf_counter() - started)
    print(f"outcome pickled: {len(data):,} bytes; pickle {_median_ms(dumps)}, "
          f"unpickle {_median_ms(loads)}")  # fmt: skip

    if args.pipe:
        worker.RESULT_BUFFER_BYTES = 0  # every result's arrays overflow the block
    pool = worker.WorkerPool(1, warm_up=worker.warm_up)
    try:
        pool.wait_ready()
        skip = 5  # the worker's first runs fill its memory
        for name, function, task_args in [
            ("empty task", nothing, ()),
            ("the same outcome again", kept_outcome, (inputs, view)),
        ]:
            times = []
            for _ in range(args.runs + skip):
                started = time.perf_counter()
                pool.submit(function, *task_args).result()
                times.append(time.perf_counter() - started)
            print(f"round trip, {name:24s}: {_median_ms(times[skip:])}")
        to_worker, in_worker, back = [], [], []
        for _ in range(args.runs + skip):
            started = time.perf_counter()
            run_started, run_ended, _ = pool.submit(stamped_run, inputs, view).result()
            ended = time.perf_counter()
            to_worker.append(run_started - started)
            in_worker.append(run_ended - run_started)
            back.append(ended - run_ended)
        print(f"a fresh run: to the worker {_median_ms(to_worker[skip:])}, "
              f"the run {_median_ms(in_worker[skip:])}, back {_median_ms(back[skip:])}")  # fmt: skip
        print(f"the same run in this process: {_median_ms(local)}")
    finally:
        pool.close()


if __name__ == "__main__":
    main()
