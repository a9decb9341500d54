"""The worker pool that keeps runs off the server's event loop: results, errors that keep
their parameter, a run over its time budget really stopped, the pool still serving."""

import math
import time

import numpy as np
import pytest

from vdlab.errors import ParameterError, WorkBudgetError
from vdlab.gui.worker import (
    RESULT_BUFFER_BYTES,
    InlineRunner,
    RunTimeout,
    WorkerFailure,
    WorkerPool,
)
from vdlab.validation import require_positive


@pytest.fixture(scope="module")
def pool():
    # No warm-up: these tasks need no kernels; two workers, as the smallest served pool.
    workers = WorkerPool(2, warm_up=None, budget=30.0)
    yield workers
    workers.close()


def test_a_task_returns_its_result(pool):
    assert pool.submit(math.hypot, 3.0, 4.0).result(timeout=60) == 5.0


def test_arrays_come_back_whole_and_keep_their_values_after_later_results(pool):
    # Results' arrays travel through each worker's shared block, which the worker's next
    # result overwrites: every result must own its arrays. linspace's samples are exact
    # binary fractions here (k / 2**n), so they compare exactly; the last array is larger
    # than the block and takes the pipe.
    sizes = [2**10 + 1, 2**16 + 1, 2**12 + 1, 2**14 + 1, 2**19 + 1]
    assert sizes[-1] * 8 > RESULT_BUFFER_BYTES
    results = [pool.submit(np.linspace, 0.0, 1.0, n).result(timeout=60) for n in sizes]
    for n, values in zip(sizes, results, strict=True):
        assert values.dtype == np.float64 and values.flags.writeable
        np.testing.assert_array_equal(values, np.arange(n) / (n - 1))


def test_an_input_error_comes_back_with_its_parameter_and_class(pool):
    future = pool.submit(require_positive, "mass", -1.0, "kg")
    with pytest.raises(ParameterError) as caught:
        future.result(timeout=60)
    assert caught.value.parameter == "mass" and caught.value.value == -1.0
    assert str(caught.value) == "mass = -1 kg is not allowed; it must be finite and > 0"


def test_an_unexpected_failure_is_one_line_with_the_traceback_kept(pool):
    with pytest.raises(WorkerFailure) as caught:
        pool.submit(math.sqrt, -1.0).result(timeout=60)
    assert str(caught.value) == "ValueError: math domain error"
    assert "Traceback" in caught.value.details


def test_a_run_over_its_budget_is_stopped_and_the_others_are_served(pool):
    pids = set(pool.worker_pids())
    slow = pool.submit(time.sleep, 60.0, budget=0.5)
    started = time.monotonic()
    # The other worker answers while the slow run is out.
    assert pool.submit(math.hypot, 6.0, 8.0).result(timeout=60) == 10.0
    with pytest.raises(RunTimeout) as caught:
        slow.result(timeout=60)
    # Stopped at its budget: well before the 60 s it asked for (the margin is for a
    # loaded machine starting the replacement).
    assert time.monotonic() - started < 30.0 and caught.value.seconds == 0.5
    assert pool.restarts >= 1
    # The killed worker was replaced by a new process, and the pool keeps working.
    for _ in range(4):
        assert pool.submit(math.hypot, 5.0, 12.0).result(timeout=120) == 13.0
    assert set(pool.worker_pids()) != pids


class _Asker:
    """Stands for the page that asked for a run: its done-callback names it."""

    def done(self, future) -> None:
        self.result = future.result()


def test_the_pool_lets_go_of_a_finished_task(pool):
    # A served page's run future names the page in its done-callback; a pool thread that
    # kept its last task would keep a closed session's page (and the run's result) alive.
    import gc
    import weakref

    asker = _Asker()
    future = pool.submit(math.hypot, 3.0, 4.0)
    future.add_done_callback(asker.done)
    assert future.result(timeout=60) == 5.0
    gone = weakref.ref(asker)
    del asker, future
    deadline = time.monotonic() + 30.0  # the thread lets go right after the callback ran
    while gone() is not None and time.monotonic() < deadline:
        gc.collect()
        time.sleep(0.05)
    assert gone() is None


def test_the_inline_runner_has_the_same_interface():
    runner = InlineRunner()
    assert runner.submit(math.hypot, 3.0, 4.0).result() == 5.0
    with pytest.raises(WorkBudgetError):
        runner.submit(_raise_budget).result()


def _raise_budget():
    raise WorkBudgetError("end_time: too long", "end_time")


def test_workers_exit_when_their_server_is_killed():
    import os
    import signal
    import subprocess
    import sys

    script = (
        "import time\n"
        "from vdlab.gui.worker import WorkerPool\n"
        "pool = WorkerPool(1, warm_up=None, budget=0)\n"
        "pool.wait_ready()\n"
        "pool.submit(time.sleep, 120)\n"  # busy: it does not read its pipe meanwhile
        "time.sleep(1)\n"
        "print(pool.worker_pids()[0], flush=True)\n"
        "time.sleep(120)\n"
    )
    server = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        worker = int(server.stdout.readline())
    finally:
        server.send_signal(signal.SIGKILL)  # no clean-up runs: the worker must notice itself
        server.wait(timeout=30)
    deadline = time.monotonic() + 30.0  # generous: the check runs every second
    while time.monotonic() < deadline:
        try:
            os.kill(worker, 0)
        except ProcessLookupError:
            return
        if _is_zombie(worker):
            return  # exited, waiting to be reaped by init
        time.sleep(0.2)
    os.kill(worker, signal.SIGKILL)
    pytest.fail("the worker outlived its server")


def _is_zombie(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True
