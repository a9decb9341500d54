"""Saved sessions: every page's inputs, run history, overlays and uploads, in SQLite.

A browser is known by a random id (:func:`new_browser_id`, 256 bits) that the page keeps
in a cookie; the server stores each lab's state under the SHA-256 of that id, so the
database file alone does not reveal any browser's id, and only the browser holding an id
can load what was saved under it (there is no listing and no other key). A reload, a
dropped connection or a server restart brings everything back.

The database lives in the user's data directory (``platformdirs``) unless
``vdlab gui --data-dir DIR`` says otherwise; ``--no-persist`` keeps nothing.
Sessions not touched for :data:`KEEP_DAYS` days are deleted. Writes go through one
background thread per process, so the server's event loop never waits for the disk; a
burst of saves of the same page is written once.

The stored form is JSON (compressed); numpy arrays become ``{"__array__": dtype, "data":
base64}`` so that no pickle is ever read back.
"""

from __future__ import annotations

import base64
import hashlib
import json
import logging
import os
import re
import secrets
import sqlite3
import threading
import time
import zlib
from pathlib import Path

import numpy as np

logger = logging.getLogger(__name__)

KEEP_DAYS = 30
"""Saved sessions untouched this long [days] are deleted."""

WRITE_DELAY = 0.5
"""A save waits this long [s] before it is written, so that a burst of runs is written
once and the encoding does not compete with the redraw of the run that caused it."""

COOKIE_NAME = "vdlab_session"
"""Name of the cookie that holds the browser's id."""

DATABASE_NAME = "sessions.sqlite3"

_ID_PATTERN = re.compile(r"^[A-Za-z0-9_-]{43}$")
_SCHEMA = """
CREATE TABLE IF NOT EXISTS sessions (
    key TEXT NOT NULL,
    lab TEXT NOT NULL,
    updated REAL NOT NULL,
    state BLOB NOT NULL,
    PRIMARY KEY (key, lab)
)
"""


def default_data_dir() -> Path:
    """The user's data directory for vdlab (e.g. ``~/.local/share/vdlab`` on Linux)."""
    import platformdirs

    return Path(platformdirs.user_data_dir("vdlab", appauthor=False))


def new_browser_id() -> str:
    """A fresh random browser id (43 URL-safe characters, 256 bits)."""
    return secrets.token_urlsafe(32)


def valid_browser_id(text) -> bool:
    """Whether ``text`` has the form of a browser id (anything else is never looked up)."""
    return isinstance(text, str) and bool(_ID_PATTERN.match(text))


def storage_key(browser_id: str) -> str:
    """The key a browser's sessions are stored under (SHA-256 of its id)."""
    return hashlib.sha256(browser_id.encode("ascii")).hexdigest()


# ------------------------------------------------------------------ encoding
def _encode_value(value):
    if isinstance(value, np.ndarray):
        array = np.ascontiguousarray(value)
        return {
            "__array__": array.dtype.str,
            "shape": list(array.shape),
            "data": base64.b64encode(array.tobytes()).decode("ascii"),
        }
    if isinstance(value, dict):
        return {str(key): _encode_value(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_encode_value(item) for item in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return {"__float__": repr(value)}
    return value


def _decode_value(value):
    if isinstance(value, dict):
        if "__array__" in value:
            dtype = np.dtype(value["__array__"])
            if dtype.kind not in "fiub":
                raise ValueError("only numeric arrays are stored")
            data = base64.b64decode(value["data"])
            return np.frombuffer(data, dtype=dtype).reshape(value["shape"]).copy()
        if "__float__" in value:
            return float(value["__float__"])
        return {key: _decode_value(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_decode_value(item) for item in value]
    return value


def encode_state(state: dict) -> bytes:
    """A lab's saved state as compressed JSON bytes (arrays as base64)."""
    text = json.dumps(_encode_value(state), separators=(",", ":"), allow_nan=False)
    return zlib.compress(text.encode("utf-8"), 6)


def decode_state(blob: bytes) -> dict:
    """The state :func:`encode_state` wrote."""
    value = _decode_value(json.loads(zlib.decompress(blob).decode("utf-8")))
    if not isinstance(value, dict):
        raise ValueError("a saved state is a JSON object")
    return value


SESSION_FILE_FORMAT = "vdlab-session"


def session_file_text(labs: dict) -> str:
    """A session as a JSON file (``{lab: saved state}``; arrays as base64), for
    ``vdlab report FILE`` or to keep."""
    from vdlab import __version__

    data = {"format": SESSION_FILE_FORMAT, "vdlab": __version__, "labs": _encode_value(labs)}
    return json.dumps(data, indent=1, allow_nan=False)


def labs_from_session_file(text: str) -> dict:
    """``{lab: saved state}`` of a :func:`session_file_text` (ValueError if it is not one)."""
    data = json.loads(text)
    if not isinstance(data, dict) or data.get("format") != SESSION_FILE_FORMAT:
        raise ValueError("not a vdlab session file")
    labs = _decode_value(data.get("labs"))
    if not isinstance(labs, dict) or not labs:
        raise ValueError("the session file holds no lab")
    return labs


# --------------------------------------------------------------------- store
class SessionStore:
    """The saved sessions of every browser, in one SQLite file.

    Parameters
    ----------
    folder : path
        Directory of the database (created, private to the user).
    keep_days : float
        Sessions untouched this long are deleted (at start and hourly).
    """

    def __init__(self, folder, keep_days: float = KEEP_DAYS):
        self.folder = Path(folder)
        self.pid = os.getpid()
        """The process that opened the store (a forked process has no writer thread)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        try:
            os.chmod(self.folder, 0o700)
        except OSError:
            pass
        self.path = self.folder / DATABASE_NAME
        self.keep_days = keep_days
        self._pending: dict[tuple[str, str], dict] = {}
        # the batch being written: a load in that window must see it, not the row before
        self._writing: dict[tuple[str, str], dict] = {}
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._idle = threading.Event()
        self._idle.set()
        self._closed = False
        self._flushing = False
        self._last_purge = 0.0
        with self._connect() as connection:
            connection.execute("PRAGMA journal_mode=WAL")
            connection.execute(_SCHEMA)
        try:
            os.chmod(self.path, 0o600)
        except OSError:
            pass
        self.purge()
        self._thread = threading.Thread(target=self._write_loop, name="vdlab-store", daemon=True)
        self._thread.start()

    def _connect(self) -> sqlite3.Connection:
        connection = sqlite3.connect(self.path, timeout=10.0, isolation_level=None)
        connection.execute("PRAGMA busy_timeout=10000")
        connection.execute("PRAGMA synchronous=NORMAL")
        return connection

    # ---------------------------------------------------------------- reading
    def load(self, browser_id: str, lab: str) -> dict | None:
        """The state saved for ``lab`` under ``browser_id`` (None if none or unreadable)."""
        if not valid_browser_id(browser_id):
            return None
        key = storage_key(browser_id)
        with self._lock:
            pending = self._pending.get((key, lab), self._writing.get((key, lab)))
        if pending is not None:
            return pending
        with self._connect() as connection:
            row = connection.execute(
                "SELECT state, updated FROM sessions WHERE key = ? AND lab = ?", (key, lab)
            ).fetchone()
        if row is None or time.time() - row[1] > self.keep_days * 86400.0:
            return None
        try:
            return decode_state(row[0])
        except (ValueError, TypeError, KeyError, zlib.error):
            logger.warning("a saved %s session could not be read and is ignored", lab)
            return None

    def labs(self, browser_id: str) -> dict[str, dict]:
        """Every lab's saved state of ``browser_id`` (for the lab report)."""
        if not valid_browser_id(browser_id):
            return {}
        self.flush()
        key = storage_key(browser_id)
        with self._connect() as connection:
            rows = connection.execute(
                "SELECT lab, state FROM sessions WHERE key = ? ORDER BY lab", (key,)
            ).fetchall()
        found = {}
        for lab, blob in rows:
            try:
                found[lab] = decode_state(blob)
            except (ValueError, TypeError, KeyError, zlib.error):
                continue
        return found

    # ---------------------------------------------------------------- writing
    def save(self, browser_id: str, lab: str, state: dict) -> None:
        """Queue ``state`` to be written for ``lab`` under ``browser_id`` (returns at once;
        a later save of the same page replaces a queued one)."""
        if not valid_browser_id(browser_id) or self._closed:
            return
        with self._lock:
            self._pending[(storage_key(browser_id), lab)] = state
            self._idle.clear()
        self._wake.set()

    def flush(self, timeout: float = 10.0) -> bool:
        """Wait until every queued save is written; False if that took over ``timeout``."""
        self._flushing = True
        try:
            self._wake.set()
            return self._idle.wait(timeout)
        finally:
            self._flushing = False

    def _write_loop(self) -> None:
        connection = self._connect()
        try:
            while True:
                self._wake.wait(timeout=3600.0)
                self._wake.clear()
                if not self._closed and not self._flushing:
                    time.sleep(WRITE_DELAY)
                with self._lock:
                    batch, self._pending = self._pending, {}
                    self._writing = batch
                for (key, lab), state in batch.items():
                    try:
                        blob = encode_state(state)
                        connection.execute(
                            "INSERT OR REPLACE INTO sessions (key, lab, updated, state) "
                            "VALUES (?, ?, ?, ?)",
                            (key, lab, time.time(), blob),
                        )
                    except (sqlite3.Error, ValueError, TypeError):
                        logger.exception("a %s session could not be saved", lab)
                with self._lock:
                    self._writing = {}
                    if not self._pending:
                        self._idle.set()
                if time.time() - self._last_purge > 3600.0:
                    self.purge(connection)
                if self._closed:
                    return
        finally:
            connection.close()

    def purge(self, connection: sqlite3.Connection | None = None) -> int:
        """Delete the sessions untouched for :attr:`keep_days`; the number deleted."""
        self._last_purge = time.time()
        cutoff = time.time() - self.keep_days * 86400.0
        own = connection is None
        connection = connection or self._connect()
        try:
            cursor = connection.execute("DELETE FROM sessions WHERE updated < ?", (cutoff,))
            return cursor.rowcount
        except sqlite3.Error:
            logger.exception("old sessions could not be deleted")
            return 0
        finally:
            if own:
                connection.close()

    def close(self) -> None:
        """Write what is queued and stop the writer thread."""
        self.flush()
        self._closed = True
        self._wake.set()
        self._thread.join(timeout=10.0)


_STORES: dict[tuple[int, str], SessionStore] = {}
_STORES_LOCK = threading.Lock()


def for_this_process(store: SessionStore | None) -> SessionStore | None:
    """``store``, or in a server process forked after it was opened (``--num-procs``) the
    same folder's store of this process: a fork has no writer thread (saves would only
    queue) and must not share the parent's SQLite connections."""
    if store is None or store.pid == os.getpid():
        return store
    return store_at(store.folder)


def close_process_stores() -> None:
    """Write what is queued and close the stores this process opened with ``store_at``."""
    with _STORES_LOCK:
        mine = [key for key in _STORES if key[0] == os.getpid()]
        stores = [_STORES.pop(key) for key in mine]
    for store in stores:
        store.close()


def store_at(folder) -> SessionStore:
    """The :class:`SessionStore` of ``folder`` for this process (opened on first use; a
    forked server process opens its own)."""
    key = (os.getpid(), str(Path(folder).resolve()))
    with _STORES_LOCK:
        store = _STORES.get(key)
        if store is None:
            store = _STORES[key] = SessionStore(folder)
        return store
