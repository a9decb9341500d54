"""The CLI's resident process, server side: ``python -m vdlab.cli.resident_server``.

Started by ``vdlab daemon start`` (:mod:`vdlab.cli.daemon`) in a session of its own. It
warms the models (:data:`WARM_UP`: each lab's default command, run once with its output
thrown away, so numba's kernels are loaded or compiled), then serves the socket of
:mod:`vdlab.cli.resident`: for each command a forked child takes the caller's standard
streams, folder and environment, runs :func:`vdlab.cli.main.main` and reports its exit
status. The daemon itself stays single-threaded, so every fork is safe.

It stops on ``vdlab daemon stop`` or SIGTERM, after :data:`DEFAULT_IDLE_MINUTES` without a
command, and at the first request after any of vdlab's source files changed (that
request is declined and the client runs it itself, on the new code).
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import io
import math
import os
import signal
import socket
import struct
import sys
import time
from pathlib import Path

from vdlab.cli import resident

DEFAULT_IDLE_MINUTES = 60.0
"""Minutes without a command after which the daemon exits (its memory, about 180 MB,
goes back to the system)."""

WARM_UP = (
    ["cornering"],
    ["cornering", "--model", "nonlinear", "--tyre", "magic-formula"],
    ["abs"],
    ["tyre", "sweep"],
    ["handling", "step"],
)
"""Commands run once at start so their kernels are in memory before the first fork; other
options load their kernels in the child (from numba's cache: milliseconds)."""

REQUEST_TIMEOUT = 5.0
"""How long a connected client may take to send its request [s]."""


def log(message: str) -> None:
    """One timestamped line on the daemon's log (its standard error)."""
    stamp = time.strftime("%Y-%m-%d %H:%M:%S")
    print(f"{stamp} vdlab daemon[{os.getpid()}]: {message}", file=sys.stderr, flush=True)


def source_stamp(package: Path | None = None) -> tuple[int, int, int]:
    """``(files, newest mtime [ns], total size [bytes])`` of the ``.py`` files under
    ``package`` (default: vdlab's own folder): any edit, added or removed file changes it."""
    if package is None:
        import vdlab

        package = Path(vdlab.__file__).parent
    count = newest = size = 0
    stack = [package]
    while stack:
        with os.scandir(stack.pop()) as entries:
            for entry in entries:
                if entry.is_dir(follow_symlinks=False):
                    if entry.name != "__pycache__":
                        stack.append(Path(entry.path))
                elif entry.name.endswith(".py"):
                    info = entry.stat()
                    count += 1
                    newest = max(newest, info.st_mtime_ns)
                    size += info.st_size
    return count, newest, size


def warm_up() -> float:
    """Run :data:`WARM_UP` with output discarded; returns the time taken [s]. A warm-up
    that fails is logged and does not stop the daemon."""
    start = time.perf_counter()
    for argv in WARM_UP:
        sink = io.StringIO()
        with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
            status = _run_main(list(argv))
        if status != 0:
            log(f"warm-up 'vdlab {' '.join(argv)}' gave {status}: {sink.getvalue()[-300:]}")
    return time.perf_counter() - start


def peer_uid(connection: socket.socket) -> int | None:
    """The connecting process's user id (Linux), or None where the system cannot tell."""
    if not hasattr(socket, "SO_PEERCRED"):
        return None
    credentials = connection.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, 12)
    _, uid, _ = struct.unpack("3i", credentials)
    return uid


class Server:
    """The daemon's state: its socket, start-up settings and counters."""

    def __init__(self, path: Path, idle_seconds: float):
        self.path = path
        self.idle_seconds = idle_seconds
        self.started = time.time()
        self.served = 0
        self.warm_up_seconds = 0.0
        self.stamp = source_stamp()
        self.interpreter = resident.interpreter_settings()
        self.listener: socket.socket | None = None
        self.running = True
        self.live: dict[int, int] = {}
        """A descriptor of each running child's connection, kept to report a death by
        signal."""
        self.wake_fds: tuple[int, int] = ()

    def bind(self) -> bool:
        """Listen on :attr:`path`: bound under a temporary name and renamed, so a client
        finds a socket that answers or none. False (and nothing bound) when another
        daemon already answers there."""
        try:
            other = resident.control("status", self.path, timeout=2.0)
        except OSError:
            other = None
        if other:
            log(f"process {other.get('pid')} already serves {self.path}: stopping")
            return False
        # No longer than the final name: a socket path has at most 107 bytes.
        temporary = self.path.with_name(f".{os.getpid() % 10**8}.tmp")
        with contextlib.suppress(FileNotFoundError):
            temporary.unlink()
        listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        listener.bind(str(temporary))
        os.chmod(temporary, 0o600)
        listener.listen(64)
        os.replace(temporary, self.path)
        self.listener = listener
        self.inode = self.path.stat().st_ino
        return True

    def release(self) -> None:
        """Remove the socket, if it is still this daemon's (a newer one may have taken it)."""
        if self.listener is None:
            return
        with contextlib.suppress(OSError):
            if self.path.stat().st_ino == self.inode:
                self.path.unlink()
        self.listener.close()

    def status(self) -> dict:
        import vdlab

        return {
            "pid": os.getpid(),
            "socket": str(self.path),
            "log": str(resident.log_path(self.path.parent)),
            "python": sys.executable,
            "vdlab": vdlab.__version__,
            "started": self.started,
            "uptime_s": time.time() - self.started,
            "served": self.served,
            "stale": source_stamp() != self.stamp,
            "warm_up_s": self.warm_up_seconds,
            "idle_timeout_s": self.idle_seconds,
        }

    def serve(self) -> None:
        """Accept requests until stopped, idle or stale; reap children as they end."""
        import select

        wake_read, wake_write = os.pipe()
        for fd in (wake_read, wake_write):
            os.set_blocking(fd, False)
        self.wake_fds = (wake_read, wake_write)
        signal.set_wakeup_fd(wake_write)  # SIGCHLD wakes the select below
        signal.signal(signal.SIGCHLD, lambda _number, _frame: None)
        last_request = time.monotonic()
        while self.running:
            remaining = self.idle_seconds - (time.monotonic() - last_request)
            if remaining <= 0 and not self.live:
                log(f"no request for {self.idle_seconds / 60:g} min: stopping")
                return
            ready, _, _ = select.select([self.listener, wake_read], [], [], max(remaining, 1.0))
            if wake_read in ready:
                with contextlib.suppress(BlockingIOError):
                    while os.read(wake_read, 4096):
                        pass
            self.reap()
            if self.listener not in ready:
                continue
            try:
                connection, _ = self.listener.accept()
            except (BlockingIOError, InterruptedError):  # pragma: no cover
                continue
            with connection:
                try:
                    if self.handle(connection):
                        last_request = time.monotonic()
                except Exception:  # one bad request must not end the daemon for everyone
                    import traceback

                    log(f"request failed:\n{traceback.format_exc()}")

    def reap(self) -> None:
        """Collect the children that ended. One killed by a signal (SIGTERM, a crash, the
        out-of-memory killer) could not report its status: tell its client the signal, so
        that the command line ends by it too."""
        while True:
            try:
                pid, wait_status = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                return
            if pid == 0:
                return
            fd = self.live.pop(pid, None)
            if fd is None:
                continue
            with socket.socket(fileno=fd) as connection:
                if os.WIFSIGNALED(wait_status):
                    number = os.WTERMSIG(wait_status)
                    log(f"process {pid} ended by signal {number}")
                    with contextlib.suppress(OSError):
                        connection.setblocking(True)  # the child is gone: no one shares it
                        resident.send_frame(connection, {"signal": number})

    def handle(self, connection: socket.socket) -> bool:
        """Answer one connection; True when it ran a command (what the idle time counts)."""
        uid = peer_uid(connection)
        if uid is not None and uid != os.getuid():
            log(f"refused a connection from uid {uid}")
            return False
        connection.settimeout(REQUEST_TIMEOUT)
        try:
            request, fds = resident.receive_frame(connection, max_fds=3)
        except (OSError, ValueError) as error:
            log(f"unreadable request: {error}")
            return False
        try:
            if request is None:
                return False
            if "control" in request:
                with contextlib.suppress(OSError):  # a caller that left before the reply
                    self.control(connection, request["control"])
                return False
            reason = self.decline_reason(request, fds)
            if reason:
                log(f"declined 'vdlab {' '.join(request.get('argv', []))}': {reason}")
                with contextlib.suppress(OSError):
                    resident.send_frame(connection, {"decline": reason})
                return False
            return self.fork_run(connection, request, fds)
        finally:
            for fd in fds:
                with contextlib.suppress(OSError):
                    os.close(fd)

    def control(self, connection: socket.socket, action: str) -> None:
        if action == "status":
            resident.send_frame(connection, self.status())
        elif action == "stop":
            resident.send_frame(connection, {"stopping": True, "pid": os.getpid()})
            log("stopped by 'vdlab daemon stop'")
            self.running = False
        else:
            resident.send_frame(connection, {"error": f"unknown control {action!r}"})

    def decline_reason(self, request: dict, fds: list[int]) -> str | None:
        """Why the caller must run this request itself, or None to run it here."""
        if len(fds) != 3 or not isinstance(request.get("argv"), list):
            return "a request needs the arguments and three standard streams"
        if source_stamp() != self.stamp:
            self.running = False
            return "vdlab's source files changed since the daemon started (it stops now)"
        above = limits_above_the_daemons(request.get("process", {}).get("limits", {}))
        if above:
            return f"the daemon cannot give a run the caller's limits ({', '.join(above)})"
        if request.get("interpreter") != self.interpreter:
            return (
                "the caller's NUMBA_*/PYTHON* variables, -W options or -O/-X modes differ "
                "from the daemon's"
            )
        return None

    def fork_run(self, connection: socket.socket, request: dict, fds: list[int]) -> bool:
        """Run the request in a forked child; False (and a decline) when the system can
        start no process now, so that the caller runs the command itself."""
        try:
            pid = os.fork()
        except OSError as error:
            log(f"cannot fork: {error}")
            with contextlib.suppress(OSError):
                resident.send_frame(connection, {"decline": f"the daemon cannot fork: {error}"})
            return False
        if pid == 0:  # the child: never returns
            status = 1
            try:
                status = run_child(self, connection, request, fds)
            finally:
                os._exit(status)
        # A raw duplicate: socket.dup() would set the timeout again, and with it the
        # non-blocking flag that parent and child share on this connection.
        self.live[pid] = os.dup(connection.fileno())
        log(f"process {pid}: vdlab {' '.join(request['argv'])}")  # before the count: a
        self.served += 1  # status that shows the run finds its line in the log
        return True


def _limit_value(value: int) -> float:
    import resource

    return math.inf if value == resource.RLIM_INFINITY else value


MEMORY_HEADROOM = 1 << 30
"""Room a run must have above the daemon's own size [bytes] under a caller's memory limit
(``ulimit -v``, ``-d``): a fork starts as large as the warm daemon, a fresh process far
smaller, so a tighter limit is met by running the command alone."""

MEMORY_LIMITS = {"RLIMIT_AS": "VmSize", "RLIMIT_DATA": "VmData"}
"""Each memory limit and the line of ``/proc/self/status`` it bounds."""


def _own_memory() -> dict[str, int]:
    """``{"VmSize": bytes, "VmData": bytes}`` of this process (empty off Linux)."""
    sizes = {}
    with contextlib.suppress(OSError):
        for line in Path("/proc/self/status").read_text().splitlines():
            name, _, value = line.partition(":")
            if name in MEMORY_LIMITS.values():
                sizes[name] = int(value.split()[0]) * 1024
    return sizes


def limits_above_the_daemons(limits: dict) -> list[str]:
    """The caller's resource limits that this daemon cannot give a run: above its own hard
    limits (a forked child can lower its limits, not raise them), or memory limits with
    less than :data:`MEMORY_HEADROOM` above its size."""
    import resource

    above = []
    sizes = _own_memory()
    for name, (soft, hard) in limits.items():
        number = getattr(resource, name, None)
        if number is None:
            continue
        ceiling = _limit_value(resource.getrlimit(number)[1])
        if max(_limit_value(soft), _limit_value(hard)) > ceiling:
            above.append(name)
        elif name in MEMORY_LIMITS and MEMORY_LIMITS[name] in sizes:
            if _limit_value(soft) < sizes[MEMORY_LIMITS[name]] + MEMORY_HEADROOM:
                above.append(name)
    return above


def take_process_settings(settings: dict) -> None:
    """In the child: the caller's umask, niceness, limits and ignored signals
    (:func:`vdlab.cli.resident.process_settings`)."""
    import resource

    if "umask" in settings:
        os.umask(int(settings["umask"]))
    if "niceness" in settings:
        with contextlib.suppress(OSError):  # a less nice caller than the daemon: as it is
            os.setpriority(os.PRIO_PROCESS, 0, int(settings["niceness"]))
    for name, (soft, hard) in settings.get("limits", {}).items():
        number = getattr(resource, name, None)
        if number is not None:
            resource.setrlimit(number, (int(soft), int(hard)))
    for name in settings.get("ignored_signals", []):
        number = getattr(signal, name, None)
        if number is not None:
            signal.signal(number, signal.SIG_IGN)


def _text_stream(fd: int, mode: str, settings: dict):
    """A standard stream on ``fd`` made as Python makes it for the caller: its encoding and
    errors, ``newline="\\n"`` (POSIX), line buffering and, under ``-u`` or
    ``PYTHONUNBUFFERED``, unbuffered writes."""
    raw = io.FileIO(fd, mode, closefd=False)
    write_through = bool(settings.get("write_through")) and mode == "w"
    if write_through:
        layer = raw
    elif mode == "r":
        layer = io.BufferedReader(raw)
    else:
        layer = io.BufferedWriter(raw)
    line_buffering = settings.get("line_buffering")
    if line_buffering is None:
        line_buffering = os.isatty(fd) or fd == 2
    return io.TextIOWrapper(
        layer,
        encoding=settings.get("encoding") or "utf-8",
        errors=settings.get("errors") or "strict",
        newline="\n",
        line_buffering=bool(line_buffering),
        write_through=write_through,
    )


def run_child(server: Server, connection: socket.socket, request: dict, fds: list[int]) -> int:
    """In the forked child: take the caller's streams, folder and environment, report the
    pid, run the command, report its exit status; returns that status."""
    signal.set_wakeup_fd(-1)
    server.listener.close()
    for fd in server.wake_fds:
        os.close(fd)
    for other in server.live.values():  # the connections of the daemon's other runs
        os.close(other)
    for number in (signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT, signal.SIGCHLD):
        signal.signal(number, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    for target, fd in enumerate(fds):
        os.dup2(fd, target)
        os.close(fd)
    streams = request.get("streams", {})
    sys.stdin = _text_stream(0, "r", streams.get("stdin", {}))
    sys.stdout = _text_stream(1, "w", streams.get("stdout", {}))
    sys.stderr = _text_stream(2, "w", streams.get("stderr", {}))
    connection.settimeout(None)
    try:
        resident.send_frame(connection, {"pid": os.getpid()})
    except OSError:
        return 1  # the client gave up waiting and runs the command itself
    finished = _end_with_the_client(connection)
    take_process_settings(request.get("process", {}))
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["environment"])
    argv = [str(word) for word in request["argv"]]
    sys.argv = ["vdlab", *argv]
    status = _run_main(argv)
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):
            stream.flush()
    finished.set()  # from here the client may leave: that is no longer an abandoned run
    with contextlib.suppress(OSError):
        resident.send_frame(connection, {"status": status})
    return status


def _end_with_the_client(connection: socket.socket):
    """Stop this run if the client goes away unannounced (``kill -9``, a closed terminal):
    a thread waits on the connection, where the client never writes; the end of the stream
    means it is gone, and a SIGTERM ends the run as it would have ended the client.
    Returns the event to set once the run is done (the client leaving is then normal)."""
    import threading

    finished = threading.Event()

    def watch():
        import select

        while True:
            try:
                if not connection.recv(1):
                    break
            except (BlockingIOError, InterruptedError):  # not blocking after all: wait
                select.select([connection], [], [])
            except OSError:
                break
        if not finished.is_set():
            os.kill(os.getpid(), signal.SIGTERM)

    threading.Thread(target=watch, name="vdlab-client-watch", daemon=True).start()
    return finished


def _run_main(argv: list[str]) -> int:
    """:func:`vdlab.cli.main.main` with what the interpreter would do around it: the exit
    status of ``SystemExit``, 130 on Ctrl-C, a traceback and 1 on a crash."""
    from vdlab.cli.main import main

    try:
        return int(main(argv) or 0)
    except SystemExit as stop:
        code = stop.code
        if code is None:
            return 0
        if isinstance(code, int):
            return code
        print(code, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        import traceback

        traceback.print_exc()  # what Python prints when Ctrl-C ends a command
        return 130
    except BaseException:
        import traceback

        traceback.print_exc()
        return 1


def parse_arguments(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m vdlab.cli.resident_server")
    parser.add_argument("--socket", type=Path, default=None, help="socket path")
    parser.add_argument("--idle-minutes", type=float, default=DEFAULT_IDLE_MINUTES)
    parser.add_argument("--no-warm-up", action="store_true", help="skip the warm-up runs")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    arguments = parse_arguments(argv)
    path = resident.socket_path() if arguments.socket is None else arguments.socket
    problem = resident.private_folder_problem(path.parent)
    if problem:
        log(f"cannot serve: {problem}")
        return 2
    resident.IN_DAEMON = True
    server = Server(path, arguments.idle_minutes * 60.0)

    def stop(_signal_number, _frame):
        log("stopped by SIGTERM")
        server.release()
        os._exit(0)

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if not arguments.no_warm_up:
        server.warm_up_seconds = warm_up()
        log(f"warmed the models in {server.warm_up_seconds:.1f} s")
    os.chdir("/")  # the daemon holds no user's folder; each run goes to its caller's
    gc.collect()
    gc.freeze()  # the warm heap stays shared with the children (copy-on-write)
    if not server.bind():
        return 0
    log(f"serving {path}")
    try:
        server.serve()
    finally:
        server.release()
    return 0


if __name__ == "__main__":
    sys.exit(main())
