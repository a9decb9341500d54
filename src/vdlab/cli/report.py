"""``vdlab report``: the lab report of a saved web-app session, as one HTML file.

The session is named by its id (the ``vdlab_session`` cookie of the browser, shown at the
foot of each lab page) and read from the web app's data folder, or given as a session
file (JSON, the page's "Session file" download). The report is the one the page's "Lab
report" button makes: parameters, inputs, feedback, the whole run history and the
figures, with the date and the vdlab version.
"""

from __future__ import annotations

from pathlib import Path

from vdlab.cli._common import folder_path
from vdlab.errors import InputFileError, ParameterError, UnknownNameError

MAX_SESSION_FILE_BYTES = 64 * 1024 * 1024
"""Largest session file read [bytes] (a session with every upload at its limit fits)."""


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser(
        "report",
        description=(
            "Write the lab report of a saved web-app session (every lab it used) as one "
            "self-contained HTML file: parameters, inputs, feedback, run history, figures."
        ),
    )
    parser.add_argument(
        "session",
        metavar="SESSION_ID|FILE",
        help="a session id (the page shows it) or a saved session file (.json)",
    )
    parser.add_argument(
        "--out", required=True, help="the HTML file to write ('-': standard output)"
    )
    parser.add_argument(
        "--data-dir",
        type=folder_path,
        default=None,
        metavar="DIR",
        help="the web app's folder of saved sessions (default: the user's data folder)",
    )
    parser.set_defaults(handler=run)


def _is_session_file(source: str) -> bool:
    path = Path(source)
    return path.suffix.lower() == ".json" or path.exists()


def session_labs(source: str, data_dir: Path | None = None) -> dict:
    """``{lab: saved state}`` of a session id or a session file.

    Raises
    ------
    InputFileError
        A file that cannot be read or is not a session file.
    UnknownNameError
        An id with no saved session (in ``data_dir``).
    """
    from vdlab.gui.store import (
        SessionStore,
        default_data_dir,
        labs_from_session_file,
        valid_browser_id,
    )

    path = Path(source)
    if _is_session_file(source):
        from vdlab.io.paths import read_text

        text = read_text("session", path, MAX_SESSION_FILE_BYTES)
        try:
            return labs_from_session_file(text)
        except (ValueError, TypeError, KeyError) as error:
            raise InputFileError(
                f"session = {source!r} is not a vdlab session file ({error})", "session", source
            ) from None
    if not valid_browser_id(source):
        raise UnknownNameError(
            f"session = {source!r} is neither a session file nor a session id (43 letters, "
            "digits, '-' and '_')",
            "session",
            source,
        )
    folder = data_dir if data_dir is not None else default_data_dir()
    if not (folder / "sessions.sqlite3").exists():
        raise UnknownNameError(
            f"session = {source!r}: no saved sessions in {str(folder)!r} (give --data-dir)",
            "session",
            source,
        )
    store = SessionStore(folder)
    try:
        labs = store.labs(source)
    finally:
        store.close()
    if not labs:
        raise UnknownNameError(
            f"session = {source!r} has no saved session in {str(folder)!r} (sessions are kept "
            "30 days)",
            "session",
            source,
        )
    return labs


def run(args) -> int:
    from vdlab.cli._common import write_output
    from vdlab.gui.report import session_report_html

    labs = session_labs(args.session, args.data_dir)
    if args.data_dir is not None and _is_session_file(args.session):
        raise ParameterError(
            f"data_dir = {str(args.data_dir)!r} is not used with a session file; give it "
            "with a session id only",
            "data_dir",
            str(args.data_dir),
        )
    text = session_report_html(labs)

    def write(target) -> None:
        if hasattr(target, "write"):
            target.write(text)
        else:
            Path(target).write_text(text, encoding="utf-8")

    write_output(write, args.out, "out")
    if args.out != "-":
        print(f"vdlab report: wrote {args.out} ({', '.join(labs)})")
    return 0
