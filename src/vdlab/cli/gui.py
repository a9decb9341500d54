"""``vdlab gui``: serve the web app (Panel + Bokeh) and open the browser on it.

By default the server listens on 127.0.0.1 only (this machine). ``--host 0.0.0.0``
serves a class on the local network: students open ``http://<this machine>:<port>/``.
Every browser tab is its own session; each browser's work is saved (``--data-dir``,
``--no-persist``) and comes back after a reload or a server restart. Runs execute in
worker processes (``--workers``); ``--num-procs`` starts several server processes.
"""

from __future__ import annotations

import os
import re
import socket

from vdlab.cli._common import folder_path
from vdlab.errors import ParameterError
from vdlab.validation import require_in_range, require_integer_in_range

DEFAULT_HOST = "127.0.0.1"
MAX_PROCESSES = 64


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser(
        "gui",
        description=(
            "Start vdlab's web app on a local server and open the browser on it. "
            "By default only this machine can connect (127.0.0.1); use --host 0.0.0.0 "
            "to serve a class on the local network (docs/gui.md: serving a class, behind "
            "a reverse proxy)."
        ),
    )
    parser.add_argument(
        "--host",
        default=DEFAULT_HOST,
        help="address to listen on (default 127.0.0.1: this machine only); 0.0.0.0 opens "
        "the app to the local network, for a class",
    )
    parser.add_argument(
        "--port",
        type=int,
        default=None,
        help="TCP port; 0 picks a free one (default: 5006, or a free port if 5006 is taken)",
    )
    parser.add_argument("--no-browser", action="store_true", help="do not open a browser window")
    parser.add_argument(
        "--allow-origin",
        action="append",
        default=[],
        metavar="NAME[:PORT]",
        help="a further host name students use to reach the server, e.g. a reverse "
        "proxy's (repeatable)",
    )
    parser.add_argument(
        "--data-dir",
        type=folder_path,
        default=None,
        metavar="DIR",
        help="folder of the saved sessions (default: the user's data folder, e.g. "
        "~/.local/share/vdlab)",
    )
    parser.add_argument(
        "--no-persist",
        action="store_true",
        help="save nothing: a reload starts afresh (the address still holds the inputs)",
    )
    parser.add_argument(
        "--num-procs",
        type=int,
        default=1,
        metavar="N",
        help="server processes (forked after the port is bound; each has its own workers)",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes per server process that run the labs (default: the "
        "machine's cores, 2 to 4)",
    )
    parser.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="SECONDS",
        help="longest a student's run may take before it is stopped and its field named "
        "(default 5 s)",
    )
    parser.set_defaults(handler=run)


def check_host(host: str) -> str:
    """``host`` if it names an address of this machine to listen on, else a one-line
    ``ParameterError`` (an empty name, one that does not resolve, one not on this machine)."""
    if not isinstance(host, str) or not host.strip():
        raise ParameterError(
            "host = '' is not allowed; give an address to listen on, e.g. 127.0.0.1 (this "
            "machine only) or 0.0.0.0 (the local network)",
            "host",
            host,
        )
    try:
        infos = socket.getaddrinfo(host, None, type=socket.SOCK_STREAM)
    except (OSError, UnicodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise ParameterError(
            f"host = {host!r} is not an address of this machine ({reason}); use e.g. "
            "127.0.0.1 or 0.0.0.0",
            "host",
            host,
        ) from None
    family, _, _, _, address = infos[0]
    try:
        with socket.socket(family, socket.SOCK_STREAM) as sock:
            sock.bind((address[0], 0))
    except OSError as error:
        raise ParameterError(
            f"host = {host!r} cannot be listened on ({error.strerror or error}); use an "
            "address of this machine, e.g. 127.0.0.1 or 0.0.0.0",
            "host",
            host,
        ) from None
    return host


def _choose_port(host: str, port: int | None) -> int:
    from vdlab.gui.app import DEFAULT_PORT, free_port

    if port is not None:
        port = require_integer_in_range("port", port, 0, 65535)
        return port if port != 0 else free_port(host)
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
            sock.bind((host if host != "0.0.0.0" else "", DEFAULT_PORT))
        return DEFAULT_PORT
    except OSError:
        return free_port(host)


def _open_store(args):
    if args.no_persist:
        return None
    from vdlab.gui.store import SessionStore, default_data_dir
    from vdlab.io.paths import writable_output

    folder = args.data_dir if args.data_dir is not None else default_data_dir()
    if folder.exists() and not folder.is_dir():
        raise ParameterError(
            f"data_dir = {str(folder)!r} is a file, not a folder; give a folder for the saved "
            "sessions (or --no-persist)",
            "data_dir",
            str(folder),
        )
    try:
        folder.mkdir(parents=True, exist_ok=True)
        writable_output("data_dir", folder / "sessions.sqlite3")
        return SessionStore(folder)
    except OSError as error:
        raise ParameterError(
            f"data_dir = {str(folder)!r} cannot hold the saved sessions "
            f"({error.strerror or error}); give another folder or --no-persist",
            "data_dir",
            str(folder),
        ) from None


def _stop_with_parent() -> None:
    """In a forked server process: receive SIGTERM when the parent ends (Linux)."""
    import ctypes
    import signal

    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


_ORIGIN = re.compile(r"^(\*|[A-Za-z0-9]([A-Za-z0-9.-]*[A-Za-z0-9])?)(:(\d{1,5}|\*))?$")


def check_origin(origin: str) -> str:
    """A host name (or ``*``) with an optional port, as the browser sends it in ``Origin``."""
    found = _ORIGIN.match(origin)
    port = found.group(4) if found else None
    if not found or (port not in (None, "*") and not 1 <= int(port) <= 65535):
        raise ParameterError(
            f"allow_origin = {origin!r} is not allowed; give a host name with an optional "
            "port, such as lab.example.org or lab.example.org:443",
            "allow_origin",
            origin,
        )
    return origin


def run(args) -> int:
    host = check_host(args.host)
    port = _choose_port(host, args.port)
    num_procs = require_integer_in_range("num_procs", args.num_procs, 1, MAX_PROCESSES)
    for origin in args.allow_origin:
        check_origin(origin)
    if args.workers is not None:
        require_integer_in_range("workers", args.workers, 1, MAX_PROCESSES)
    from vdlab.gui.worker import RUN_TIME_BUDGET

    time_limit = RUN_TIME_BUDGET
    if args.time_limit is not None:
        time_limit = require_in_range("time_limit", args.time_limit, 0.01, 3600.0, "s")
    store = _open_store(args)

    from vdlab.gui.app import configure_logging, serve
    from vdlab.gui.worker import close_shared_runner, configure_shared_pool, shared_runner

    configure_logging()
    configure_shared_pool(args.workers, time_limit)
    print("vdlab gui: loading the models ...", flush=True)
    if num_procs == 1:
        # The workers load the models before the server listens, so that no student's
        # first run waits for them (with several server processes each forks its own).
        shared_runner().wait_ready()
    shown_host = "localhost" if host in ("127.0.0.1", "0.0.0.0") else host
    print(f"vdlab gui: serving on http://{shown_host}:{port}/ (press Ctrl+C to stop)", flush=True)
    if host == "0.0.0.0":
        print(
            "vdlab gui: open to the local network; students use http://<this machine's "
            f"address>:{port}/",
            flush=True,
        )
    where = f"saved in {store.folder}" if store is not None else "not saved (--no-persist)"
    print(f"vdlab gui: sessions are {where}", flush=True)
    import signal
    import sys

    # A terminated server (a service manager, a test) stops its workers and writes the
    # queued saves, as Ctrl+C does.
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(0))
    if num_procs > 1:
        # The forked server processes stop with the first one: its SIGTERM ends only
        # itself (Tornado keeps their ids to itself), and orphans would keep the port.
        os.register_at_fork(after_in_child=_stop_with_parent)
    try:
        serve(
            host=host,
            port=port,
            show=not args.no_browser,
            extra_origins=args.allow_origin,
            store=store,
            num_procs=num_procs,
        )
    except KeyboardInterrupt:
        pass
    except OSError as error:
        raise ParameterError(
            f"port = {port}: cannot listen on {host}:{port} ({error.strerror or error}); "
            "choose another --port or --host",
            "port",
        ) from None
    finally:
        close_shared_runner()
        if store is not None:
            from vdlab.gui.store import close_process_stores

            close_process_stores()  # a forked server process's own store
            store.close()
    return 0
