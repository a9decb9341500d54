"""``vdlab daemon start|stop|restart|status``: the resident process that makes commands start fast.

See :mod:`vdlab.cli.resident` for what it does and when a command runs without it.
"""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
import time

from vdlab.cli import resident
from vdlab.cli._common import number
from vdlab.errors import ParameterError

LONGEST_IDLE_MINUTES = 7 * 24 * 60.0
"""The largest ``--idle-minutes``: a week (a daemon is for a working session)."""

START_WAIT_SECONDS = 600.0
"""Longest wait for a new daemon to answer [s]: its warm-up loads the kernels from numba's
cache in a few seconds, but compiles them first after an install (minutes on 2 cores)."""


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser(
        "daemon",
        description=(
            "Keep a warm vdlab in the background, so that each command starts in a few "
            "hundredths of a second instead of about one (numba's start-up, paid once). "
            "Commands use it when it runs and run by themselves when it does not; "
            "VDLAB_NO_DAEMON=1 makes them always run by themselves."
        ),
    )
    actions = parser.add_subparsers(dest="action", metavar="ACTION")
    start = actions.add_parser(
        "start", help="start the daemon (if none runs) and wait until it is warm"
    )
    start.set_defaults(handler=run_start)
    stop = actions.add_parser("stop", help="stop the daemon (runs in progress finish)")
    stop.set_defaults(handler=run_stop)
    restart = actions.add_parser(
        "restart", help="stop the daemon and start a new one (after editing vdlab, say)"
    )
    restart.set_defaults(handler=run_restart)
    for starting in (start, restart):
        starting.add_argument(
            "--idle-minutes",
            type=number,
            default=60.0,
            help="stop after this many minutes without a command",
        )
    status = actions.add_parser("status", help="whether a daemon runs: pid, uptime, commands")
    status.add_argument("--json", action="store_true", help="print the status as JSON")
    status.set_defaults(handler=run_status)
    parser.set_defaults(
        handler=lambda _arguments: parser.error("choose start, stop, restart or status")
    )


def _running() -> dict | None:
    try:
        return resident.control("status")
    except OSError:
        return None


def _check_platform() -> None:
    if not resident.available():
        raise ParameterError(
            f"daemon = 'start' is not available on {sys.platform}: it needs fork and Unix "
            "sockets that pass file descriptors (Linux, macOS); commands run by themselves",
            "daemon",
            "start",
        )


def _prepare_folder():
    folder = resident.runtime_dir()
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
    except OSError as error:
        problem = f"it cannot be made ({error.strerror})"
    else:
        problem = resident.private_folder_problem(folder)
    if problem:
        raise ParameterError(
            f"{resident.RUNTIME_VARIABLE} = {str(folder)!r} cannot hold the daemon's socket: "
            f"{problem}",
            resident.RUNTIME_VARIABLE,
            str(folder),
        )
    return folder


def run_start(arguments) -> int:
    _check_platform()
    idle = arguments.idle_minutes
    if not (0 < idle <= LONGEST_IDLE_MINUTES):
        raise ParameterError(
            f"idle_minutes = {idle!r} is not allowed; give minutes above 0 and at most "
            f"{LONGEST_IDLE_MINUTES:g} (a week)",
            "idle_minutes",
            idle,
        )
    folder = _prepare_folder()
    path = resident.socket_path(folder)
    if len(os.fsencode(path)) > resident.LONGEST_SOCKET_PATH:
        raise ParameterError(
            f"{resident.RUNTIME_VARIABLE} = {str(folder)!r} is too long for a socket path "
            f"({len(os.fsencode(path))} bytes with the socket's name; at most "
            f"{resident.LONGEST_SOCKET_PATH}): choose a shorter folder",
            resident.RUNTIME_VARIABLE,
            str(folder),
        )
    with _start_lock(folder):  # two starts at once: the second finds the first's daemon
        existing = _running()
        if existing:
            print(
                f"vdlab daemon: already running (process {existing['pid']}), {existing['socket']}"
            )
            return 0
        return _spawn(folder, idle)


@contextlib.contextmanager
def _start_lock(folder):
    import fcntl

    with open(resident.socket_path(folder).with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def _spawn(folder, idle: float) -> int:
    log = resident.log_path(folder)
    command = [
        sys.executable, "-m", "vdlab.cli.resident_server",
        "--socket", str(resident.socket_path(folder)), "--idle-minutes", repr(idle),
    ]  # fmt: skip
    with open(log, "a") as log_file:
        process = subprocess.Popen(
            command,
            stdin=subprocess.DEVNULL,
            stdout=log_file,
            stderr=log_file,
            start_new_session=True,  # not stopped by the terminal's Ctrl-C or hang-up
        )
    print("vdlab daemon: warming the models ...", file=sys.stderr, flush=True)
    deadline = time.monotonic() + START_WAIT_SECONDS
    while time.monotonic() < deadline:
        status = _running()
        if status:
            print(
                f"vdlab daemon: running (process {status['pid']}, warmed in "
                f"{status['warm_up_s']:.1f} s); stops after {idle:g} min without a command"
            )
            return 0
        if process.poll() is not None:
            print(f"vdlab daemon: the daemon stopped at start; see {log}", file=sys.stderr)
            return 1
        time.sleep(0.1)
    process.terminate()
    print(f"vdlab daemon: not ready after {START_WAIT_SECONDS:g} s; see {log}", file=sys.stderr)
    return 1


STOP_WAIT_SECONDS = 15.0
"""Longest wait for a stopped daemon to exit [s] (it answers, then leaves its loop)."""


def _stop() -> int | None:
    """Stop the daemon and wait until its process has exited; its pid, or None if none
    ran."""
    try:
        pid = int(resident.control("stop")["pid"])
    except OSError:
        return None
    deadline = time.monotonic() + STOP_WAIT_SECONDS
    while time.monotonic() < deadline and _alive(pid):
        time.sleep(0.02)
    return pid


def _alive(pid: int) -> bool:
    """Whether process ``pid`` still runs (an exited child of this process, waiting to be
    reaped, does not: it is reaped here)."""
    try:
        if os.waitpid(pid, os.WNOHANG)[0] == pid:
            return False
    except ChildProcessError:  # not this process's child: ask the system
        pass
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def run_stop(arguments) -> int:
    pid = _stop()
    print("vdlab daemon: none running" if pid is None else f"vdlab daemon: stopped (process {pid})")
    return 0


def run_restart(arguments) -> int:
    pid = _stop()
    if pid is not None:
        print(f"vdlab daemon: stopped (process {pid})")
    return run_start(arguments)


def run_status(arguments) -> int:
    status = _running()
    if arguments.json:
        print(json.dumps({"running": status is not None, **(status or {})}, indent=2))
        return 0
    if status is None:
        print("vdlab daemon: none running (commands run by themselves)")
        return 0
    print(
        f"vdlab daemon: running (process {status['pid']}) for {status['uptime_s'] / 60:.1f} "
        f"min, {status['served']} commands served, warmed in {status['warm_up_s']:.1f} s\n"
        f"  socket {status['socket']}\n  log    {status['log']}"
    )
    if status.get("stale"):
        print(
            "  vdlab's source files changed since it started: it will run no more commands "
            "and stops at the next one ('vdlab daemon restart' starts a fresh one)"
        )
    return 0
