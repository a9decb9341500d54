"""The ``vdlab gui`` command line: defaults, port choice and every network or folder input
refused with one line and exit status 2 (no server is started), and several server
processes (`--num-procs`) that save sessions and stop together."""

import socket

import pytest
from bokeh_clients import open_and_close

from conftest import start_gui_server, stop_gui_server
from vdlab.cli import gui as gui_cli
from vdlab.cli.main import build_parser, main
from vdlab.gui.app import DEFAULT_PORT


def test_defaults_bind_to_this_machine_only():
    arguments = build_parser().parse_args(["gui"])
    assert arguments.host == "127.0.0.1"
    assert arguments.port is None and arguments.no_browser is False
    assert arguments.num_procs == 1 and arguments.no_persist is False
    assert arguments.handler is gui_cli.run


def test_classroom_options_parse():
    arguments = build_parser().parse_args(
        ["gui", "--host", "0.0.0.0", "--port", "8080", "--no-browser", "--allow-origin", "lab",
         "--num-procs", "2", "--workers", "3", "--data-dir", "/tmp/x", "--time-limit", "2"]
    )  # fmt: skip
    assert (arguments.host, arguments.port, arguments.no_browser) == ("0.0.0.0", 8080, True)
    assert arguments.allow_origin == ["lab"] and arguments.num_procs == 2
    assert arguments.workers == 3 and str(arguments.data_dir) == "/tmp/x"


def test_port_choice():
    assert gui_cli._choose_port("127.0.0.1", 8123) == 8123
    picked = gui_cli._choose_port("127.0.0.1", 0)
    assert 0 < picked < 65536
    with socket.socket() as busy:
        try:
            busy.bind(("127.0.0.1", DEFAULT_PORT))
        except OSError:
            pass  # another program holds it: taken either way
        # The default port is taken: a free one is chosen instead of failing.
        assert gui_cli._choose_port("127.0.0.1", None) != DEFAULT_PORT


@pytest.mark.parametrize(
    "arguments, expected",
    [
        (["--port", "70000"], "vdlab gui: error: --port = 70000 is not allowed"),
        (["--host", ""], "vdlab gui: error: --host = '' is not allowed"),
        (["--host", "999.1.1.1"], "vdlab gui: error: --host = '999.1.1.1' is not an address"),
        (["--host", "no such host.invalid"], "vdlab gui: error: --host = 'no such host.invalid'"),
        (["--num-procs", "0"], "vdlab gui: error: --num-procs = 0 is not allowed"),
        (["--workers", "-1"], "vdlab gui: error: --workers = -1 is not allowed"),
        (["--time-limit", "nan"], "vdlab gui: error: --time-limit = nan is not allowed"),
    ],
)
def test_bad_network_and_process_options_are_one_line_and_exit_status_2(
    capsys, arguments, expected
):
    assert main(["gui", "--no-browser", *arguments]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and error.startswith(expected), error
    assert "Traceback" not in error


def test_a_data_dir_that_is_a_file_is_one_line(capsys, tmp_path):
    a_file = tmp_path / "file"
    a_file.write_text("x")
    assert main(["gui", "--no-browser", "--port", "0", "--data-dir", str(a_file)]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "--data-dir" in error and "is a file" in error


def test_an_empty_data_folder_name_is_refused_not_read_as_the_current_folder(capsys):
    from vdlab.cli.main import main as cli_main

    for argv in (
        ["gui", "--no-browser", "--data-dir="],
        ["report", "x", "--out", "-", "--data-dir", " "],
    ):
        try:
            status = cli_main(argv)
        except SystemExit as stop:
            status = stop.code
        err = capsys.readouterr().err
        assert status == 2 and err.count("\n") == 1 and "--data-dir" in err, (argv, err)


def test_a_bad_extra_origin_and_a_data_folder_beside_a_session_file_are_refused(capsys, tmp_path):
    from vdlab.cli.gui import check_origin
    from vdlab.cli.main import main as cli_main
    from vdlab.errors import ParameterError

    for good in ("lab.example.org", "lab.example.org:443", "10.0.0.5:5006", "*"):
        assert check_origin(good) == good
    for bad in ("1,,2", "a b", "host:99999", "host:1:2", ""):
        with pytest.raises(ParameterError, match="^allow_origin = "):
            check_origin(bad)
    session = tmp_path / "s.json"
    session.write_text('{"format": "vdlab-session", "labs": {"cornering": {}}}', encoding="utf-8")
    # a session file carries its data: a data folder beside it would be ignored, so say so
    status = cli_main(["report", str(session), "--out", "-", "--data-dir", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 2 and "--data-dir" in err and "session id only" in err


def test_several_server_processes_save_sessions_and_stop_together():
    # --num-procs forks the server after the port is bound: each process must open its own
    # session store (a fork has no writer thread: nothing was saved), and a SIGTERM to the
    # first must stop them all (orphans kept serving the port).
    import sqlite3
    import time

    server = start_gui_server(["--num-procs", "2", "--workers", "1"])
    database = server.data_dir / "sessions.sqlite3"
    try:
        for _ in range(4):  # the connections spread over both processes
            open_and_close(server.page_url("cornering"))
        deadline = time.monotonic() + 120.0  # generous: each page's first run is saved
        saved = 0
        while saved == 0 and time.monotonic() < deadline:
            with sqlite3.connect(database) as connection:
                saved = connection.execute("SELECT COUNT(*) FROM sessions").fetchone()[0]
            time.sleep(0.5)
        assert saved >= 1
    finally:
        output = stop_gui_server(server, remove_data=False)  # waits for every process's output
    assert "Starting 2 processes" in output
    with sqlite3.connect(database) as connection:
        assert connection.execute("SELECT COUNT(*) FROM sessions").fetchone()[0] >= 1
