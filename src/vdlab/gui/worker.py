"""Runs off the server's event loop: worker processes with a time budget per run.

A served class shares one server. A run executes in a worker process, never on the
thread that answers the browsers, so one student's pathological input cannot freeze the
others' pages. Each run has a time budget (:data:`RUN_TIME_BUDGET`); a run that exceeds
it is really stopped — its worker process is killed and a fresh one started — and the
run's future fails with :class:`RunTimeout`, which the page turns into a message naming
the field that caused it. Processes rather than threads: a numba kernel in a loop cannot
be interrupted from another thread, a process can be killed. Each worker loads the
numerical kernels from numba's on-disk cache once, when it starts (:func:`warm_up`).

:class:`WorkerPool` serves the app; :class:`InlineRunner` runs in the calling thread
(notebooks, scripts and in-process tests) with the same interface, so a page does not
know which it has.
"""

from __future__ import annotations

import importlib
import itertools
import logging
import multiprocessing
import os
import pickle
import queue
import signal
import threading
import time
import traceback
from concurrent.futures import Future
from dataclasses import dataclass
from multiprocessing import shared_memory

from vdlab.errors import VdlabInputError

logger = logging.getLogger(__name__)

RUN_TIME_BUDGET = 5.0
"""Longest a page's run may take [s] before it is stopped: the labs' runs take
milliseconds to a few hundred milliseconds, so this only stops a pathological case."""

REPORT_TIME_BUDGET = 120.0
"""Longest the lab report may take [s] (it re-runs the current inputs and draws every
figure with matplotlib, a few seconds)."""

PARENT_CHECK_SECONDS = 1.0
"""How often a worker checks that its server process is still there [s]."""

START_TIMEOUT = 300.0
"""Longest a new worker may take to load the models [s] (the first start after an
install compiles the kernels, tens of seconds on a slow machine)."""


RESULT_BUFFER_BYTES = 4 * 1024 * 1024
"""Size of each worker's shared-memory block for its results' arrays [bytes]: the
cornering page's default run (both models, 10,001 samples of 13 float32 columns and the
drawn traces) is about 1.1 MB; a result whose arrays do not fit goes through the pipe
(0: every result does). Only the pages a result touches use memory."""


def default_worker_count() -> int:
    """Worker processes for this machine: its cores, at least 2 (so that one stopped run
    never leaves the class without a worker) and at most 4 (each costs about 150 MB)."""
    return max(2, min(4, os.cpu_count() or 2))


class RunTimeout(Exception):
    """A run took longer than its time budget and was stopped.

    Attributes
    ----------
    seconds : float
        The budget it exceeded [s].
    """

    def __init__(self, seconds: float):
        super().__init__(f"the run took longer than {seconds:g} s and was stopped")
        self.seconds = seconds


class WorkerFailure(Exception):
    """A run failed in the worker with an unexpected exception (not bad input).

    The message is the exception's type and first line; :attr:`details` holds the
    worker's traceback for the server log.
    """

    def __init__(self, message: str, details: str = ""):
        super().__init__(message)
        self.details = details


def _call(function_path: str, args: tuple):
    module_name, _, name = function_path.partition(":")
    function = getattr(importlib.import_module(module_name), name)
    return function(*args)


def _error_payload(error: BaseException):
    # VdlabInputError keeps its parameter and value only in attributes, which pickling an
    # exception drops; they travel as plain data and are rebuilt in the server.
    if isinstance(error, VdlabInputError):
        value = error.value if isinstance(error.value, bool | int | float | str) else None
        cls = type(error)
        return ("input", cls.__module__, cls.__qualname__, error.message, error.parameter, value)
    first = str(error).strip().splitlines()
    text = f"{type(error).__name__}: {first[0]}" if first else type(error).__name__
    return ("failure", text, traceback.format_exc())


def _rebuild_error(payload) -> BaseException:
    if payload[0] == "input":
        _, module_name, name, message, parameter, value = payload
        try:
            cls = getattr(importlib.import_module(module_name), name)
        except (ImportError, AttributeError):
            cls = VdlabInputError
        if not (isinstance(cls, type) and issubclass(cls, VdlabInputError)):
            cls = VdlabInputError
        return cls(message, parameter, value)
    _, text, details = payload
    return WorkerFailure(text, details)


def _exit_with_parent(parent_pid: int) -> None:
    # A server killed outright (SIGKILL) cannot stop its workers; a worker busy loading
    # the models or in a long run would not notice the closed pipe, so it watches.
    while True:
        time.sleep(PARENT_CHECK_SECONDS)
        if os.getppid() != parent_pid:
            os._exit(0)


def _send_result(connection, task_id: int, value, block) -> None:
    """Send a task's result: its arrays through the shared block when they fit (pickle
    protocol 5, out-of-band buffers), the rest through the pipe.

    Through the pipe alone a default cornering run's 1.1 MB took 3-5 ms (pickled into
    one bytes object, written in 64 kB pieces the server reads one by one); copied into
    shared memory it takes a few tenths of a millisecond.
    """
    if block is not None:
        buffers: list[pickle.PickleBuffer] = []
        header = pickle.dumps(value, protocol=5, buffer_callback=buffers.append)
        views = [buffer.raw() for buffer in buffers]
        if sum(view.nbytes for view in views) <= block.size:
            sizes, offset = [], 0
            for view in views:
                block.buf[offset : offset + view.nbytes] = view
                offset += view.nbytes
                sizes.append(view.nbytes)
            connection.send((task_id, "shared", (header, sizes)))
            return
    connection.send((task_id, "value", value))


def _read_result(kind: str, payload, block):
    """The value of a reply of ``kind`` "value" or "shared" (its arrays copied out of
    the worker's block, which the worker overwrites with its next result)."""
    if kind == "value":
        return payload
    header, sizes = payload
    buffers, offset = [], 0
    for size in sizes:
        buffers.append(bytearray(block.buf[offset : offset + size]))
        offset += size
    return pickle.loads(header, buffers=buffers)


def _worker_main(connection, warm_up_path: str | None, parent_pid: int | None = None,
                 block_name: str | None = None) -> None:  # fmt: skip
    """A worker process: load the models, then run tasks until told to stop (or until
    the server process that started it is gone). ``block_name`` names the shared memory
    block its results' arrays go through (None: everything through the pipe)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl+C stops the server, which stops us
    block = shared_memory.SharedMemory(block_name) if block_name else None
    if parent_pid is not None:
        threading.Thread(target=_exit_with_parent, args=(parent_pid,), daemon=True).start()
    if warm_up_path:
        try:
            _call(warm_up_path, ())
        except Exception:  # noqa: BLE001 - a failed warm-up only makes the first run slower
            logger.exception("worker warm-up failed")
    connection.send(("ready", os.getpid()))
    while True:
        try:
            message = connection.recv()
        except (EOFError, OSError):
            return  # the server went away
        if message is None:
            return
        task_id, function_path, args = message
        try:
            _send_result(connection, task_id, _call(function_path, args), block)
        except BaseException as error:  # noqa: BLE001 - every failure goes back as data
            try:
                connection.send((task_id, "error", _error_payload(error)))
            except (EOFError, OSError):
                return


def function_path(function) -> str:
    """``"module:name"`` of a module-level function (what a worker imports and calls)."""
    return f"{function.__module__}:{function.__qualname__}"


@dataclass
class _Task:
    function: str
    args: tuple
    budget: float
    future: Future


class InlineRunner:
    """Runs each task at once in the calling thread (no time budget, nothing killed).

    For notebooks, scripts and in-process tests; :meth:`submit` returns a future that is
    already done.
    """

    runs_in_process = True

    def submit(self, function, *args, budget: float | None = None) -> Future:
        future: Future = Future()
        future.set_running_or_notify_cancel()
        try:
            future.set_result(function(*args))
        except Exception as error:  # noqa: BLE001 - the caller reads it from the future
            future.set_exception(error)
        return future

    def close(self) -> None:
        """Nothing to stop."""


class WorkerPool:
    """Worker processes that run tasks with a time budget each.

    Parameters
    ----------
    size : int
        Number of worker processes (default :func:`default_worker_count`).
    warm_up : callable or None
        A module-level function each worker calls once when it starts (loads the
        kernels); default :func:`warm_up`, None for none.
    budget : float
        Time budget [s] of a task submitted without one (default :data:`RUN_TIME_BUDGET`).

    Tasks wait in one queue and go to the first idle worker. A task that exceeds its
    budget fails with :class:`RunTimeout`; its worker is killed and replaced, and the
    other workers go on serving. :attr:`restarts` counts the replaced workers.
    """

    runs_in_process = False

    def __init__(self, size: int | None = None, warm_up="default",
                 budget: float = RUN_TIME_BUDGET):  # fmt: skip
        self.size = size or default_worker_count()
        if warm_up == "default":
            warm_up = globals()["warm_up"]
        self._warm_up = function_path(warm_up) if warm_up is not None else None
        self.budget = budget
        self._context = multiprocessing.get_context("spawn")
        self._queue: queue.Queue = queue.Queue()
        self._ids = itertools.count(1)
        self._closed = False
        self.restarts = 0
        self._processes: dict[int, multiprocessing.Process] = {}
        self._blocks: dict[int, shared_memory.SharedMemory] = {}
        self._lock = threading.Lock()
        self._ready = threading.Condition(self._lock)
        self._ready_slots: set[int] = set()
        self._threads = [
            threading.Thread(target=self._serve, args=(slot,), name=f"vdlab-worker-{slot}",
                             daemon=True)
            for slot in range(self.size)
        ]  # fmt: skip
        for thread in self._threads:
            thread.start()

    # ------------------------------------------------------------------ interface
    def submit(self, function, *args, budget: float | None = None) -> Future:
        """Queue ``function(*args)`` for a worker; the future holds its result or error.

        ``function`` must be a module-level function (the worker imports it by name) and
        ``args`` and the result must pickle. ``budget`` [s] counts from the moment a
        worker starts the task (None: the pool's :attr:`budget`; 0: no limit).
        """
        future: Future = Future()
        if self._closed:
            future.set_exception(RuntimeError("the worker pool is closed"))
            return future
        budget = self.budget if budget is None else budget
        self._queue.put(_Task(function_path(function), args, budget, future))
        return future

    def wait_ready(self, timeout: float = START_TIMEOUT) -> bool:
        """Wait until every worker has loaded the models; False after ``timeout`` [s]."""
        with self._ready:
            return self._ready.wait_for(lambda: len(self._ready_slots) >= self.size, timeout)

    def worker_pids(self) -> list[int]:
        """Process ids of the live workers."""
        with self._lock:
            return [p.pid for p in self._processes.values() if p.is_alive() and p.pid]

    def close(self) -> None:
        """Stop every worker (queued tasks fail)."""
        self._closed = True
        for _ in self._threads:
            self._queue.put(None)
        with self._lock:
            processes = list(self._processes.values())
        for process in processes:
            process.kill()
        for process in processes:
            process.join(timeout=5)
        with self._lock:
            blocks = list(self._blocks.values())
            self._blocks.clear()
        for block in blocks:
            _release(block)

    # ------------------------------------------------------------------ workers
    def _start(self, slot: int):
        parent, child = self._context.Pipe()
        block = self._block(slot)
        process = self._context.Process(
            target=_worker_main,
            args=(child, self._warm_up, os.getpid(), block.name if block else None),
            name=f"vdlab-worker-{slot}",
            daemon=True,
        )  # fmt: skip
        process.start()
        child.close()
        with self._lock:
            self._processes[slot] = process
        if not parent.poll(START_TIMEOUT):
            process.kill()
            raise RuntimeError("a worker process did not start")
        parent.recv()  # ("ready", pid)
        with self._ready:
            self._ready_slots.add(slot)
            self._ready.notify_all()
        return process, parent

    def _block(self, slot: int):
        """The slot's shared memory block for results (made once; None if the system has
        none or :data:`RESULT_BUFFER_BYTES` is 0, then results go through the pipe)."""
        if RESULT_BUFFER_BYTES <= 0:
            return None
        with self._lock:
            block = self._blocks.get(slot)
            if block is None and not self._closed:
                try:
                    block = self._blocks[slot] = shared_memory.SharedMemory(
                        create=True, size=RESULT_BUFFER_BYTES
                    )
                except OSError:
                    logger.warning("no shared memory for worker %d: results use the pipe", slot)
            return block

    def _stop(self, slot: int, process, connection) -> None:
        process.kill()
        process.join(timeout=5)
        connection.close()
        with self._lock:
            self._processes.pop(slot, None)
            self._ready_slots.discard(slot)

    def _serve(self, slot: int) -> None:
        process = connection = None
        while True:
            if process is None and not self._closed:
                try:
                    process, connection = self._start(slot)
                except (OSError, RuntimeError, EOFError):
                    logger.exception("worker %d could not start; retrying in 5 s", slot)
                    process = connection = None
                    time.sleep(5.0)
                    continue
            task = self._queue.get()
            if task is None:
                break
            process, connection = self._run(slot, process, connection, task)
            # The thread waits for the next task holding nothing of this one: its future
            # names the page that asked (a closed session would stay in memory) and holds
            # the result.
            del task
        if process is not None:
            try:
                connection.send(None)
            except OSError:
                pass
            self._stop(slot, process, connection)

    def _run(self, slot: int, process, connection, task: _Task):
        """Run one task on the slot's worker; returns the slot's (process, connection),
        both None once the worker was stopped."""
        if not task.future.set_running_or_notify_cancel():
            return process, connection
        try:
            connection.send((next(self._ids), task.function, task.args))
            ready = connection.poll(task.budget if task.budget > 0 else None)
            reply = connection.recv() if ready else None
        except (EOFError, OSError, BrokenPipeError):
            logger.error("worker %d died during a run; starting a new one", slot)
            self._stop(slot, process, connection)
            self.restarts += 1
            task.future.set_exception(WorkerFailure("the worker process stopped"))
            return None, None
        if reply is None:
            logger.warning(
                "a run exceeded its %g s budget (%s); its worker was stopped",
                task.budget,
                task.function,
            )
            # Killed before the future fails: when the page learns of it, the run
            # really is stopped.
            self._stop(slot, process, connection)
            self.restarts += 1
            task.future.set_exception(RunTimeout(task.budget))
            return None, None
        _, kind, payload = reply
        if kind == "error":
            task.future.set_exception(_rebuild_error(payload))
            return process, connection
        try:
            value = _read_result(kind, payload, self._blocks.get(slot))
        except Exception as error:  # noqa: BLE001 - the slot's thread must go on serving
            task.future.set_exception(WorkerFailure(f"the result could not be read: {error}"))
        else:
            task.future.set_result(value)
        return process, connection


def _release(block: shared_memory.SharedMemory) -> None:
    try:
        block.close()
        block.unlink()
    except (OSError, BufferError):
        pass


def warm_up() -> None:
    """Load every lab's numerical kernels (from numba's on-disk cache) with one short run
    each, so that no student's first run pays for it."""
    from vdlab.gui.abs_tasks import warm_up as abs_warm_up
    from vdlab.gui.cornering_tasks import warm_up as cornering_warm_up
    from vdlab.gui.handling_tasks import warm_up as handling_warm_up
    from vdlab.gui.tyre_tasks import warm_up as tyre_warm_up

    cornering_warm_up()
    handling_warm_up()
    abs_warm_up()
    tyre_warm_up()


_SHARED: dict[int, WorkerPool | InlineRunner] = {}
_SHARED_LOCK = threading.Lock()
_SHARED_OPTIONS: dict = {"size": None, "budget": RUN_TIME_BUDGET}


def configure_shared_pool(size: int | None = None, budget: float = RUN_TIME_BUDGET) -> None:
    """Set the number of workers and the per-run time budget [s] of :func:`shared_runner`
    (before its first use)."""
    _SHARED_OPTIONS.update(size=size, budget=budget)


def shared_runner():
    """The server process's worker pool, started on first use.

    Keyed by process id: with several server processes (``vdlab gui --num-procs``) each
    forked process starts its own pool.
    """
    pid = os.getpid()
    with _SHARED_LOCK:
        runner = _SHARED.get(pid)
        if runner is None:
            runner = _SHARED[pid] = WorkerPool(_SHARED_OPTIONS["size"],
                                               budget=_SHARED_OPTIONS["budget"])  # fmt: skip
        return runner


def close_shared_runner() -> None:
    """Stop this process's worker pool, if it was started."""
    with _SHARED_LOCK:
        runner = _SHARED.pop(os.getpid(), None)
    if runner is not None:
        runner.close()
