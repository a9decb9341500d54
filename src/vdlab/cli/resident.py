"""The CLI's resident process, client side: hand a command to a warm ``vdlab daemon``.

A fresh ``vdlab cornering`` spends about a second before its first step: importing numba
(about 0.3 s over numpy) and numba's set-up of its typing and lowering registries at the
first call of a cached kernel (about 0.45 s, with ``scipy.linalg`` for its BLAS check),
then the cache loads. None of it depends on the command. ``vdlab daemon start`` pays it
once: a background process imports the labs, loads every default command's kernels, and
waits on a Unix socket. Each later ``vdlab`` command (this module, standard library only)
connects, passes its arguments, working folder, environment and its standard input,
output and error (the file descriptors themselves, ``SCM_RIGHTS``), and the daemon forks
a child that runs the command exactly as the command line would, writing straight to the
caller's terminal, pipe or file. The client forwards Ctrl-C, Ctrl-Z and ``kill`` to that
child and exits with its status. The run also keeps the caller's umask, niceness, resource limits
and ignored signals (:func:`process_settings`).

The client runs the command itself, as before, when there is no daemon, when the daemon
declines (vdlab's files changed since it started; the caller's ``NUMBA_*``/``PYTHON*``
environment, warning options or ``-O``/``-X`` modes differ from the daemon's; its
resource limits are above the daemon's), on platforms without ``fork`` and descriptor
passing (Windows), for ``vdlab gui`` and ``vdlab daemon``, and when ``VDLAB_NO_DAEMON``
is set. The socket lives in a folder only its user can open
(:func:`runtime_dir`); the daemon also checks the caller's user id.

The wire format is frames of a 4-byte big-endian length and a JSON object.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import stat
import struct
import sys
from pathlib import Path

NOT_DELEGATED = frozenset({"gui", "daemon"})
"""Commands that always run in the calling process: the web app is a long-lived server of
its own, and ``daemon`` manages the resident process."""

DISABLE_VARIABLE = "VDLAB_NO_DAEMON"
"""Set (to anything but empty) to run every command in its own process."""

RUNTIME_VARIABLE = "VDLAB_RUNTIME_DIR"
"""Overrides the folder of the daemon's socket and log (:func:`runtime_dir`)."""

REPLY_TIMEOUT = 10.0
"""How long the client waits for the daemon's first reply [s]. The daemon answers at once
(it forks and the child reports its pid before running); a daemon that does not is
treated as absent, and the command runs in the calling process. If the child starts
after the client gave up, its first message fails on the closed socket and it runs
nothing, so a command never runs twice."""

FORWARDED_SIGNALS = ("SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT")

IN_DAEMON = False
"""True in the daemon and its children (:mod:`vdlab.cli.resident_server`), which never
delegate."""

LONGEST_SOCKET_PATH = 107
"""The longest Unix socket path the system takes [bytes] (Linux's 108 with its NUL)."""

_HEADER = struct.Struct(">I")


def available() -> bool:
    """Whether this platform can pass file descriptors to a forked process (Linux, macOS)."""
    return hasattr(os, "fork") and hasattr(socket, "AF_UNIX") and hasattr(socket, "send_fds")


def runtime_dir() -> Path:
    """The folder of the daemon's socket and log: ``$VDLAB_RUNTIME_DIR``, else
    ``$XDG_RUNTIME_DIR/vdlab``, else ``<temp>/vdlab-<uid>``."""
    explicit = os.environ.get(RUNTIME_VARIABLE)
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_RUNTIME_DIR")
    if xdg:
        return Path(xdg) / "vdlab"
    import tempfile

    return Path(tempfile.gettempdir()) / f"vdlab-{os.getuid()}"


def private_folder_problem(folder: Path) -> str | None:
    """Why ``folder`` cannot hold the socket (not a folder, another user's, or open to
    others), or None when it is this user's alone."""
    try:
        info = folder.lstat()
    except FileNotFoundError:
        return f"{folder} does not exist"
    if not stat.S_ISDIR(info.st_mode):
        return f"{folder} is not a folder"
    if info.st_uid != os.getuid():
        return f"{folder} belongs to another user (uid {info.st_uid})"
    if info.st_mode & 0o077:
        return f"{folder} is open to other users (mode {stat.S_IMODE(info.st_mode):o}; 700 needed)"
    return None


def environment_key() -> str:
    """A short name for this Python and this vdlab: one daemon serves one environment."""
    import hashlib

    import vdlab

    identity = "\0".join(
        [
            os.path.realpath(sys.prefix),  # the environment, however its python is named
            os.path.dirname(os.path.abspath(vdlab.__file__)),
            vdlab.__version__,
            f"{sys.version_info[:3]}",
        ]
    )
    return hashlib.sha256(identity.encode()).hexdigest()[:12]


def socket_path(folder: Path | None = None) -> Path:
    """The daemon's socket for this environment."""
    return (runtime_dir() if folder is None else folder) / f"cli-{environment_key()}.sock"


def log_path(folder: Path | None = None) -> Path:
    """The daemon's log for this environment."""
    return socket_path(folder).with_suffix(".log")


HARMLESS_VARIABLES = frozenset(
    {"PYTHONUNBUFFERED", "PYTHONDONTWRITEBYTECODE", "PYTHONIOENCODING", "PYTHONSTARTUP"}
)
"""``PYTHON*`` variables a forked run need not share with the daemon: the child's streams
are made for the caller (its encodings passed along), and the others act only at an
interactive prompt or when compiling bytecode."""


def interpreter_settings() -> dict:
    """What a process fixes when it starts and a forked child cannot change: the
    ``NUMBA_*`` and ``PYTHON*`` variables (but :data:`HARMLESS_VARIABLES`), Python's
    ``-W`` options and its ``-O``, ``-X dev`` and ``-X utf8`` modes."""
    variables = {
        name: value
        for name, value in os.environ.items()
        if name.startswith(("NUMBA_", "PYTHON")) and name not in HARMLESS_VARIABLES
    }
    flags = [sys.flags.optimize, sys.flags.dev_mode, sys.flags.utf8_mode]
    return {"variables": variables, "warnoptions": list(sys.warnoptions), "flags": flags}


LIMITS = ("RLIMIT_AS", "RLIMIT_DATA", "RLIMIT_CPU", "RLIMIT_FSIZE", "RLIMIT_NOFILE")
"""The caller's resource limits (``ulimit -v``, ``-t``, ``-f``, ``-n``) that its run keeps."""


def process_settings() -> dict:
    """What else of the calling process its run keeps: the umask (so files are made with
    the caller's permissions), the niceness (``nice vdlab ...``), the resource limits of
    :data:`LIMITS`, and which of :data:`FORWARDED_SIGNALS` it ignores (``nohup``, a
    background job's SIGINT)."""
    import resource

    mask = os.umask(0o022)
    os.umask(mask)
    limits = {
        name: list(resource.getrlimit(getattr(resource, name)))
        for name in LIMITS
        if hasattr(resource, name)
    }
    ignored = [
        name
        for name in FORWARDED_SIGNALS
        if hasattr(signal, name) and signal.getsignal(getattr(signal, name)) == signal.SIG_IGN
    ]
    return {"umask": mask, "niceness": os.nice(0), "limits": limits, "ignored_signals": ignored}


def send_frame(connection: socket.socket, message: dict, fds: list[int] | None = None) -> None:
    """Send one frame (and, with ``fds``, those file descriptors along with it)."""
    data = json.dumps(message).encode()
    frame = _HEADER.pack(len(data)) + data
    if fds:
        sent = socket.send_fds(connection, [frame], fds)
        if sent < len(frame):
            connection.sendall(frame[sent:])
    else:
        connection.sendall(frame)


def _receive_exactly(
    connection: socket.socket, count: int, max_fds: int = 0
) -> tuple[bytes | None, list[int]]:
    """``count`` bytes, never more (the next frame may follow at once), with the file
    descriptors that came along; ``(None, fds)`` at the end of the stream."""
    fds: list[int] = []
    data = b""
    while len(data) < count:
        if max_fds and not data:
            chunk, received, _, _ = socket.recv_fds(connection, count - len(data), max_fds)
            fds.extend(received)
        else:
            chunk = connection.recv(count - len(data))
        if not chunk:
            return None, fds
        data += chunk
    return data, fds


def receive_frame(connection: socket.socket, max_fds: int = 0) -> tuple[dict | None, list[int]]:
    """One frame and the file descriptors that came with it; ``(None, [])`` at the end of
    the stream. The descriptors of a frame cut short, late or unreadable are closed."""
    header, fds = _receive_exactly(connection, _HEADER.size, max_fds)
    try:
        body = None
        if header is not None:
            (length,) = _HEADER.unpack(header)
            body, _ = _receive_exactly(connection, length)
        message = None if body is None else json.loads(body)
    except BaseException:
        _close_all(fds)
        raise
    if message is None:
        _close_all(fds)
        return None, []
    return message, fds


def _close_all(fds: list[int]) -> None:
    for fd in fds:
        try:
            os.close(fd)
        except OSError:
            pass


def connect(path: Path | None = None, timeout: float | None = REPLY_TIMEOUT) -> socket.socket:
    """A connection to the daemon (``OSError`` when none answers at ``path``)."""
    path = socket_path() if path is None else path
    problem = private_folder_problem(path.parent)
    if problem:
        raise ConnectionRefusedError(problem)
    connection = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    connection.settimeout(timeout)
    try:
        connection.connect(str(path))
    except OSError:
        connection.close()
        raise
    return connection


def control(action: str, path: Path | None = None, timeout: float = REPLY_TIMEOUT) -> dict:
    """Send ``{"control": action}`` (``status`` or ``stop``) and return the reply."""
    with connect(path, timeout) as connection:
        send_frame(connection, {"control": action})
        reply, _ = receive_frame(connection)
    if reply is None:
        raise ConnectionResetError("the daemon closed the connection without a reply")
    return reply


def _standard_fds_open() -> bool:
    """Whether descriptors 0, 1 and 2 were all open when this process started (Python
    then made its standard streams of them) and still are. A caller that closed one
    (``<&-``, ``>&-``) runs the command itself: whatever file took that number since
    (the connection, say) is not the caller's stream."""
    for fd, stream in ((0, sys.__stdin__), (1, sys.__stdout__), (2, sys.__stderr__)):
        try:
            if stream is None or stream.fileno() != fd:
                return False
            os.fstat(fd)
        except (OSError, ValueError):
            return False
    return True


def _stream_settings() -> dict:
    """How Python made this process's standard streams (encoding, errors, buffering), so
    that the run's are made alike."""
    settings = {}
    for name in ("stdin", "stdout", "stderr"):
        stream = getattr(sys, name)
        settings[name] = {
            "encoding": getattr(stream, "encoding", None) or "utf-8",
            "errors": getattr(stream, "errors", None) or "strict",
            "line_buffering": bool(getattr(stream, "line_buffering", False)),
            "write_through": bool(getattr(stream, "write_through", False)),
        }
    return settings


def may_delegate(command: str | None) -> bool:
    """Whether to offer a command line naming ``command`` (None: no known command) to a
    daemon: it is not one of :data:`NOT_DELEGATED`, the platform can, and
    ``VDLAB_NO_DAEMON`` is not set."""
    return (
        command is not None
        and command not in NOT_DELEGATED
        and not os.environ.get(DISABLE_VARIABLE)
        and not IN_DAEMON
        and available()
    )


def delegate(argv: list[str]) -> int | None:
    """Run ``argv`` in the daemon and return its exit status; None when no daemon takes it
    (the caller then runs the command itself)."""
    path = socket_path()
    if not path.exists() or not _standard_fds_open():
        return None
    try:
        folder = os.getcwd()
    except OSError:  # the working folder was removed: let the command say so itself
        return None
    try:
        connection = connect(path)
    except OSError:
        return None
    with connection:
        request = {
            "argv": argv,
            "cwd": folder,
            "environment": dict(os.environ),
            "interpreter": interpreter_settings(),
            "streams": _stream_settings(),
            "process": process_settings(),
        }
        try:
            send_frame(connection, request, [0, 1, 2])
            reply, _ = receive_frame(connection)
        except (OSError, ValueError):  # no answer, or not one of a daemon's
            return None
        if reply is None or "pid" not in reply:
            return None  # declined (stale or another interpreter setting) or gone
        return _wait_for_status(connection, int(reply["pid"]))


def _die_as(signal_number: int) -> int:
    """End this process by ``signal_number``, as the run ended (a shell, ``timeout`` or a
    script sees the same death); 128 + the number if the signal does not end it."""
    for step in (
        lambda: signal.signal(signal_number, signal.SIG_DFL),  # not allowed for SIGKILL
        sys.stdout.flush,
        lambda: os.kill(os.getpid(), signal_number),
    ):
        try:
            step()
        except (OSError, ValueError):
            pass
    return 128 + signal_number


def _wait_for_status(connection: socket.socket, child: int) -> int:
    """Forward signals to the daemon's ``child`` until it reports its exit status."""

    forwarded = set()

    def forward(signal_number, _frame):
        forwarded.add(signal_number)
        with contextlib.suppress(ProcessLookupError):
            os.kill(child, signal_number)

    def suspend(signal_number, _frame):
        # Ctrl-Z: stop the run, then this process as the terminal asked; on fg or bg
        # (SIGCONT) this process goes on from here and lets the run go on too.
        with contextlib.suppress(ProcessLookupError):
            os.kill(child, signal.SIGSTOP)
        signal.signal(signal_number, signal.SIG_DFL)
        os.kill(os.getpid(), signal_number)
        signal.signal(signal_number, suspend)
        with contextlib.suppress(ProcessLookupError):
            os.kill(child, signal.SIGCONT)

    previous = {}
    for name in FORWARDED_SIGNALS:
        number = getattr(signal, name, None)
        if number is not None and signal.getsignal(number) != signal.SIG_IGN:
            previous[number] = signal.signal(number, forward)
    stop_number = getattr(signal, "SIGTSTP", None)
    if stop_number is not None and signal.getsignal(stop_number) != signal.SIG_IGN:
        previous[stop_number] = signal.signal(stop_number, suspend)
    try:
        connection.settimeout(None)
        reply, _ = receive_frame(connection)
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
    if reply is not None and "signal" in reply:
        return _die_as(int(reply["signal"]))
    if reply is None or "status" not in reply:
        print(
            f"vdlab: the run in the daemon (process {child}) ended without an exit status; "
            f"see its log, {log_path()}",
            file=sys.stderr,
        )
        return 1
    status = int(reply["status"])
    if status == 130 and signal.SIGINT in forwarded:
        # As Python itself ends on Ctrl-C: killed by SIGINT, so a calling shell or script
        # sees an interrupted command (and stops its loop), not merely a failed one.
        return _die_as(signal.SIGINT)
    return status
