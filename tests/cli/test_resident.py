"""The resident process, ``vdlab daemon``: a command run in it is the command run alone.

The reference in every comparison is the same command in its own process
(``VDLAB_NO_DAEMON=1``): byte-equal output, equal exit status and error line. That a
command really ran in the daemon is read from the daemon's own count of commands served.
One daemon serves the module (its start is a warm-up of about a second on a warm kernel
cache); the tests that stop or replace a daemon start their own in another folder.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from vdlab.cli import resident, resident_server

pytestmark = pytest.mark.skipif(not resident.available(), reason="needs fork and SCM_RIGHTS")

VDLAB = [sys.executable, "-m", "vdlab"]
STOP_WAIT_SECONDS = 15.0
"""How long a stopped daemon may take to exit [s] (it answers, then leaves its loop)."""


def private_folder(tmp_path_factory, name: str) -> Path:
    folder = tmp_path_factory.mktemp(name)
    folder.chmod(0o700)
    return folder


def environment(folder: Path, **extra) -> dict:
    env = {k: v for k, v in os.environ.items() if k != resident.DISABLE_VARIABLE}
    env[resident.RUNTIME_VARIABLE] = str(folder)
    env.update(extra)
    return env


def vdlab(args, env, **kwargs) -> subprocess.CompletedProcess:
    kwargs.setdefault("timeout", 300)
    if "stdout" not in kwargs and "stderr" not in kwargs:
        kwargs["capture_output"] = True
    return subprocess.run(VDLAB + list(args), env=env, **kwargs)


def alone(args, env, **kwargs) -> subprocess.CompletedProcess:
    """``args`` in a process of its own: the reference."""
    return vdlab(args, {**env, resident.DISABLE_VARIABLE: "1"}, **kwargs)


def status_of(env) -> dict:
    result = vdlab(["daemon", "status", "--json"], env, text=True)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def process_gone(pid: int) -> bool:
    deadline = time.monotonic() + STOP_WAIT_SECONDS
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        # The daemon is our grandchild's child: once it exits, init reaps it.
        time.sleep(0.05)
    return False


def start_daemon(env, *extra) -> dict:
    started = vdlab(["daemon", "start", *extra], env, text=True, timeout=900)
    assert started.returncode == 0, started.stderr
    assert "running (process" in started.stdout
    status = status_of(env)
    assert status["running"]
    return status


def stop_daemon(env, pid: int) -> None:
    stopped = vdlab(["daemon", "stop"], env, text=True)
    assert stopped.returncode == 0, stopped.stderr
    if not process_gone(pid):
        os.kill(pid, signal.SIGKILL)
        pytest.fail(f"the daemon {pid} did not exit within {STOP_WAIT_SECONDS} s of 'stop'")


@pytest.fixture(scope="module")
def daemon(tmp_path_factory):
    folder = private_folder(tmp_path_factory, "run")
    env = environment(folder)
    status = start_daemon(env)
    yield env
    stop_daemon(env, status["pid"])


def log_lines(env) -> list[str]:
    return resident.log_path(Path(env[resident.RUNTIME_VARIABLE])).read_text().splitlines()


def served(env) -> int:
    return status_of(env)["served"]


def test_a_command_in_the_daemon_prints_what_it_prints_alone(daemon):
    before = served(daemon)
    ours = vdlab(["cornering", "--json"], daemon)
    assert served(daemon) == before + 1  # it ran there
    reference = alone(["cornering", "--json"], daemon)
    assert ours.returncode == reference.returncode == 0
    assert ours.stdout == reference.stdout
    assert json.loads(ours.stdout)["runs"]["linear"]["max_lateral_acceleration"] > 0


@pytest.mark.parametrize(
    "args",
    [
        ["cornering", "--speed", "nan"],
        ["cornering", "--speed", "nan", "--json"],
        ["abs", "--load", "-5"],
        ["cornering", "--no-such-option"],
        ["tyre"],
    ],
)
def test_bad_input_gives_the_same_line_and_status(daemon, args):
    ours = vdlab(args, daemon, text=True)
    reference = alone(args, daemon, text=True)
    assert ours.returncode == reference.returncode == 2
    assert ours.stderr == reference.stderr
    assert ours.stderr.count("\n") == 1 and "Traceback" not in ours.stderr
    assert ours.stdout == reference.stdout


def test_csv_to_standard_output_and_to_a_file_in_the_callers_folder(daemon, tmp_path):
    ours = vdlab(["cornering", "--csv", "-"], daemon)
    reference = alone(["cornering", "--csv", "-"], daemon)
    assert ours.returncode == 0 and ours.stdout == reference.stdout
    # The header and 10,001 samples (10 s at 1 ms) of each of the two models.
    assert ours.stdout.count(b"\n") == 1 + 2 * 10_001
    (tmp_path / "mine").mkdir()
    (tmp_path / "theirs").mkdir()
    vdlab(["abs", "--csv", "out.csv", "--quiet"], daemon, cwd=tmp_path / "mine", check=True)
    alone(["abs", "--csv", "out.csv", "--quiet"], daemon, cwd=tmp_path / "theirs", check=True)
    assert (tmp_path / "mine/out.csv").read_bytes() == (tmp_path / "theirs/out.csv").read_bytes()


def test_standard_input_reaches_the_command(daemon):
    rows = "lab,speed,model\ncornering,20,linear\ncornering,40,linear\ncornering,-3,linear\n"
    before = served(daemon)
    ours = vdlab(["batch", "-", "--output", "-", "--quiet"], daemon, input=rows, text=True)
    assert served(daemon) == before + 1
    reference = alone(["batch", "-", "--output", "-", "--quiet"], daemon, input=rows, text=True)
    assert ours.returncode == reference.returncode
    assert ours.stdout == reference.stdout
    assert len(ours.stdout.splitlines()) == 4  # header and three rows, the bad one named
    assert "speed" in ours.stdout.splitlines()[3]


def test_the_callers_environment_reaches_the_command(daemon, tmp_path):
    # The web app's data folder follows XDG_DATA_HOME, which the daemon did not start with.
    session = "a" * 43
    env = {**daemon, "XDG_DATA_HOME": str(tmp_path / "data")}
    ours = vdlab(["report", session, "--out", "x.html"], env, text=True, cwd=tmp_path)
    assert ours.returncode == 2
    assert str(tmp_path / "data" / "vdlab") in ours.stderr


@pytest.mark.parametrize(
    "setting", [{"NUMBA_OPT": "2"}, {"PYTHONHASHSEED": "7"}, {"PYTHONWARNINGS": "error"}]
)
def test_other_interpreter_settings_run_the_command_alone(daemon, setting):
    before = served(daemon)
    ours = vdlab(["cornering", "--json"], {**daemon, **setting})
    assert served(daemon) == before  # declined: these act only when a process starts
    assert ours.returncode == 0
    assert ours.stdout == alone(["cornering", "--json"], daemon).stdout


def test_python_options_run_the_command_alone(daemon):
    before = served(daemon)
    ours = subprocess.run(
        [sys.executable, "-O", "-m", "vdlab", "cornering", "--json"], env=daemon,
        capture_output=True, timeout=300,
    )  # fmt: skip
    assert served(daemon) == before and ours.returncode == 0


def test_the_client_imports_neither_numpy_nor_numba(daemon):
    code = (
        "import sys; from vdlab.cli.main import main; status = main(['cornering', '--quiet']);"
        "print('LOADED', 'numpy' in sys.modules, 'numba' in sys.modules, status)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], env=daemon, capture_output=True, text=True, timeout=120
    )
    assert result.stdout.strip().splitlines()[-1] == "LOADED False False 0"


LONG_BATCH_ROWS = 20_000
"""Non-linear cornering runs one at a time: about 500 a second in a warm process, so the
batch lasts some 40 s and a signal lands mid-batch."""


def start_long_batch(daemon, folder: Path, preexec_fn=None) -> tuple[subprocess.Popen, int]:
    """A long ``vdlab batch`` through the daemon: the client and the daemon's child."""
    rows = [f"cornering,{10 + i % 30},nonlinear" for i in range(LONG_BATCH_ROWS)]
    (folder / "rows.csv").write_text("\n".join(["lab,speed,model", *rows]) + "\n")
    args = ["batch", "rows.csv", "--output", "out.csv", "--single-runs", "--quiet"]
    before = served(daemon)
    client = subprocess.Popen(
        VDLAB + args, env=daemon, cwd=folder, stderr=subprocess.DEVNULL, preexec_fn=preexec_fn
    )
    deadline = time.monotonic() + 60
    while served(daemon) == before and time.monotonic() < deadline:
        time.sleep(0.05)
    runs = [line for line in log_lines(daemon) if line.endswith(": vdlab " + " ".join(args))]
    return client, int(runs[-1].split("process ")[1].split(":")[0])


def test_ctrl_c_stops_the_run_in_the_daemon(daemon, tmp_path):
    client, child = start_long_batch(daemon, tmp_path)
    time.sleep(0.5)  # the child is in its runs
    start = time.monotonic()
    client.send_signal(signal.SIGINT)
    client.wait(timeout=30)
    assert client.returncode == -signal.SIGINT  # as Python itself ends on Ctrl-C
    assert time.monotonic() - start < 10  # the run stopped; it did not finish its rows
    assert process_gone(child)
    table = tmp_path / "out.csv"
    assert not table.exists() or len(table.read_text().splitlines()) <= LONG_BATCH_ROWS


def test_a_run_whose_client_is_killed_stops(daemon, tmp_path):
    client, child = start_long_batch(daemon, tmp_path)
    client.kill()  # SIGKILL: no chance to forward anything
    client.wait(timeout=30)
    assert process_gone(child)  # it noticed the closed connection


def niceness_of(pid: int) -> int:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return int(fields[16])  # field 19 of proc(5); the split dropped pid and name


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_the_run_keeps_the_callers_niceness_and_ignored_hang_up(daemon, tmp_path):
    def nice_and_nohup():
        os.nice(5)
        signal.signal(signal.SIGHUP, signal.SIG_IGN)

    client, child = start_long_batch(daemon, tmp_path, preexec_fn=nice_and_nohup)
    try:
        assert niceness_of(child) == min(19, niceness_of(os.getpid()) + 5)  # 19: the nicest
        client.send_signal(signal.SIGHUP)  # ignored by the caller: the run goes on
        time.sleep(1.0)
        assert client.poll() is None and not process_gone_now(child)
    finally:
        client.send_signal(signal.SIGINT)
        client.wait(timeout=30)
    assert process_gone(child)


def state_of(pid: int) -> str:
    return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]


def wait_for_state(pid: int, wanted: str, seconds: float = 10.0) -> bool:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if (state_of(pid) == "T") == (wanted == "T"):
            return True
        time.sleep(0.02)
    return False


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_ctrl_z_suspends_the_run_and_fg_resumes_it(daemon, tmp_path):
    # In a process group of its own whose parent (this test) is in the same session: the
    # group is not orphaned, so the system lets SIGTSTP stop it as a shell's job.
    client, child = start_long_batch(daemon, tmp_path, preexec_fn=os.setpgrp)
    try:
        client.send_signal(signal.SIGTSTP)
        assert wait_for_state(client.pid, "T") and wait_for_state(child, "T")
        client.send_signal(signal.SIGCONT)  # what the shell's fg or bg sends
        assert wait_for_state(client.pid, "running") and wait_for_state(child, "running")
    finally:
        client.send_signal(signal.SIGCONT)
        client.send_signal(signal.SIGINT)
        client.wait(timeout=30)
    assert client.returncode == -signal.SIGINT
    assert process_gone(child)


def process_gone_now(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def test_files_are_made_with_the_callers_umask(daemon, tmp_path):
    made = {}
    for name, run in (("mine", vdlab), ("theirs", alone)):
        (tmp_path / name).mkdir()
        run(["abs", "--csv", "out.csv", "--quiet"], daemon, cwd=tmp_path / name, check=True,
            preexec_fn=lambda: os.umask(0o077))  # fmt: skip
        made[name] = (tmp_path / name / "out.csv").stat().st_mode & 0o777
    assert made == {"mine": 0o600, "theirs": 0o600}


def test_the_run_keeps_the_callers_file_size_limit(daemon, tmp_path):
    import resource

    def small_files():
        resource.setrlimit(
            resource.RLIMIT_FSIZE, (4096, resource.getrlimit(resource.RLIMIT_FSIZE)[1])
        )

    results = {}
    for name, run in (("mine", vdlab), ("theirs", alone)):
        (tmp_path / name).mkdir()
        results[name] = run(["cornering", "--csv", "out.csv"], daemon, cwd=tmp_path / name,
                            text=True, preexec_fn=small_files)  # fmt: skip
        assert (tmp_path / name / "out.csv").stat().st_size <= 4096  # the full table is 4 MB
    assert results["mine"].returncode == results["theirs"].returncode != 0
    assert results["mine"].stderr == results["theirs"].stderr


def test_a_caller_allowed_more_than_the_daemon_runs_alone():
    import resource

    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    assert resident_server.limits_above_the_daemons({"RLIMIT_NOFILE": [soft, hard]}) == []
    if hard != resource.RLIM_INFINITY:
        above = resident_server.limits_above_the_daemons({"RLIMIT_NOFILE": [soft, hard + 1]})
        assert above == ["RLIMIT_NOFILE"]
    infinite = [resource.RLIM_INFINITY, resource.RLIM_INFINITY]
    cpu_hard = resource.getrlimit(resource.RLIMIT_CPU)[1]
    expected = [] if cpu_hard == resource.RLIM_INFINITY else ["RLIMIT_CPU"]
    assert resident_server.limits_above_the_daemons({"RLIMIT_CPU": infinite}) == expected


def test_start_again_finds_the_running_daemon(daemon):
    pid = status_of(daemon)["pid"]
    again = vdlab(["daemon", "start"], daemon, text=True)
    assert again.returncode == 0 and f"already running (process {pid})" in again.stdout
    assert status_of(daemon)["pid"] == pid


@pytest.mark.parametrize("minutes", ["0", "-1", "nan", "inf", "10081", "1e300"])
def test_start_refuses_an_idle_time_outside_0_to_a_week(daemon, minutes):
    result = alone(["daemon", "start", "--idle-minutes", minutes], daemon, text=True)
    assert result.returncode == 2
    assert result.stderr.startswith("vdlab daemon: error: --idle-minutes = ")
    assert "above 0 and at most 10080 (a week)" in result.stderr
    assert result.stderr.count("\n") == 1


def daemons_serving(folder: Path) -> list[int]:
    """Process ids of the daemons whose socket is in ``folder`` (from /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                words = (entry / "cmdline").read_bytes().split(b"\0")
            except OSError:
                continue
            if b"vdlab.cli.resident_server" in words and any(
                word.startswith(str(folder).encode()) for word in words
            ):
                found.append(int(entry.name))
    return found


@pytest.mark.skipif(not Path("/proc/self/cmdline").exists(), reason="reads /proc")
def test_two_starts_at_once_leave_one_daemon(tmp_path_factory):
    folder = private_folder(tmp_path_factory, "twice")
    env = environment(folder)
    starts = [
        subprocess.Popen(VDLAB + ["daemon", "start"], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL, text=True)
        for _ in range(2)
    ]  # fmt: skip
    printed = [start.communicate(timeout=900)[0] for start in starts]
    assert [start.returncode for start in starts] == [0, 0]
    assert sum("already running" in text for text in printed) == 1
    pid = status_of(env)["pid"]
    assert daemons_serving(folder) == [pid]
    stop_daemon(env, pid)


def test_restart_replaces_the_daemon(tmp_path_factory):
    folder = private_folder(tmp_path_factory, "restart")
    env = environment(folder)
    first = start_daemon(env)["pid"]
    restarted = vdlab(["daemon", "restart", "--idle-minutes", "5"], env, text=True, timeout=900)
    assert restarted.returncode == 0, restarted.stderr
    assert f"stopped (process {first})" in restarted.stdout
    status = status_of(env)
    assert status["pid"] != first and status["idle_timeout_s"] == 300.0
    assert process_gone(first)  # stop waits for the old process to exit
    stop_daemon(env, status["pid"])


def test_after_stop_commands_run_alone_and_the_socket_is_gone(tmp_path_factory):
    folder = private_folder(tmp_path_factory, "stop")
    env = environment(folder)
    status = start_daemon(env)
    socket_file = Path(status["socket"])
    assert socket_file.parent == folder and socket_file.exists()
    stop_daemon(env, status["pid"])
    assert not socket_file.exists()
    assert status_of(env) == {"running": False}
    ours = vdlab(["cornering", "--json"], env)
    assert ours.returncode == 0 and ours.stdout == alone(["cornering", "--json"], env).stdout


def test_an_idle_daemon_stops_by_itself(tmp_path_factory):
    folder = private_folder(tmp_path_factory, "idle")
    env = environment(folder)
    status = start_daemon(env, "--idle-minutes", "0.02")  # 1.2 s
    assert process_gone(status["pid"])
    assert not Path(status["socket"]).exists()
    log = resident.log_path(folder).read_text()
    assert "no request for 0.02 min: stopping" in log


def test_a_folder_open_to_others_is_refused(tmp_path):
    folder = tmp_path / "shared"
    folder.mkdir(mode=0o755)
    folder.chmod(0o755)
    assert "open to other users (mode 755" in resident.private_folder_problem(folder)
    env = environment(folder)
    result = alone(["daemon", "start"], env, text=True)
    assert result.returncode == 2
    assert "cannot hold the daemon's socket" in result.stderr
    assert resident.private_folder_problem(tmp_path / "missing").endswith("does not exist")
    (tmp_path / "a-file").write_text("")
    result = alone(["daemon", "start"], environment(tmp_path / "a-file"), text=True)
    assert result.returncode == 2 and result.stderr.count("\n") == 1
    assert "cannot hold the daemon's socket: it cannot be made (File exists)" in result.stderr


def test_source_stamp_changes_with_any_source_edit(tmp_path):
    package = tmp_path / "pkg"
    (package / "sub" / "__pycache__").mkdir(parents=True)
    (package / "a.py").write_text("x = 1\n")
    (package / "sub" / "b.py").write_text("y = 2\n")
    first = resident_server.source_stamp(package)
    assert first[0] == 2
    (package / "sub" / "__pycache__" / "b.cpython-311.pyc").write_bytes(b"compiled")
    (package / "notes.txt").write_text("not code")
    assert resident_server.source_stamp(package) == first  # caches and data do not count
    (package / "sub" / "b.py").write_text("y = 3\n")  # same size, newer
    os.utime(package / "sub" / "b.py", ns=(first[1] + 10**9, first[1] + 10**9))
    second = resident_server.source_stamp(package)
    assert second != first
    (package / "c.py").write_text("")
    assert resident_server.source_stamp(package)[0] == 3


def test_a_stale_daemon_declines_and_stops(tmp_path, monkeypatch):
    server = resident_server.Server(tmp_path / "x.sock", idle_seconds=60.0)
    request = {"argv": ["cornering"], "interpreter": resident.interpreter_settings()}
    assert server.decline_reason(request, [0, 1, 2]) is None
    monkeypatch.setattr(resident_server, "source_stamp", lambda: (0, 0, 0))
    assert server.status()["stale"] is True
    assert "source files changed" in server.decline_reason(request, [0, 1, 2])
    assert server.running is False


# ---------------------------------------------------------------- in-process unit tests
def test_frames_carry_large_messages_and_file_descriptors(tmp_path):
    import socket

    left, right = socket.socketpair()
    with left, right, open(tmp_path / "f", "w") as handle:
        message = {"environment": {"BIG": "x" * 300_000}, "argv": ["cornering"]}
        sender = __import__("threading").Thread(
            target=resident.send_frame, args=(left, message, [handle.fileno()])
        )
        sender.start()
        received, fds = resident.receive_frame(right, max_fds=3)
        sender.join()
        assert received == message
        assert len(fds) == 1
        assert os.fstat(fds[0]).st_ino == os.fstat(handle.fileno()).st_ino  # the same file
        os.close(fds[0])


def test_frames_sent_back_to_back_are_read_one_by_one():
    # A fast run's pid and status reach the client in one read; neither may be lost.
    import socket

    left, right = socket.socketpair()
    with left, right:
        resident.send_frame(left, {"pid": 12})
        resident.send_frame(left, {"status": 2})
        left.shutdown(socket.SHUT_WR)
        assert resident.receive_frame(right) == ({"pid": 12}, [])
        assert resident.receive_frame(right) == ({"status": 2}, [])
        assert resident.receive_frame(right) == (None, [])


def test_a_truncated_frame_reads_as_the_end_of_the_stream():
    import socket
    import struct

    left, right = socket.socketpair()
    with right:
        left.sendall(struct.pack(">I", 100) + b'{"argv": ')
        left.close()
        assert resident.receive_frame(right) == (None, [])


def handled(server, message=None, raw: bytes | None = None, fds=None) -> dict | None:
    """What ``server`` replies to one request over a socket pair (None: no reply)."""
    import socket

    client, daemon_side = socket.socketpair()
    with client, daemon_side:
        if raw is not None:
            client.sendall(raw)
        else:
            resident.send_frame(client, message, fds)
        client.shutdown(socket.SHUT_WR)
        server.handle(daemon_side)
        daemon_side.shutdown(socket.SHUT_WR)
        reply, _ = resident.receive_frame(client)
    return reply


def test_a_caller_that_leaves_before_the_reply_does_not_stop_the_server(tmp_path):
    import socket

    server = resident_server.Server(tmp_path / "x.sock", idle_seconds=60.0)
    client, daemon_side = socket.socketpair()
    with daemon_side:
        resident.send_frame(client, {"control": "status"})
        client.close()
        assert server.handle(daemon_side) is False  # no exception: the reply had no reader
    assert server.running


def test_only_commands_count_as_activity(tmp_path, monkeypatch):
    import socket

    server = resident_server.Server(tmp_path / "x.sock", idle_seconds=60.0)
    monkeypatch.setattr(server, "fork_run", lambda *args: True)  # as if it ran
    for request, fds, counted in (
        ({"control": "status"}, None, False),
        ({"argv": ["cornering"], "interpreter": resident.interpreter_settings()}, [0, 1, 2], True),
    ):
        client, daemon_side = socket.socketpair()
        with client, daemon_side:
            resident.send_frame(client, request, fds)
            assert server.handle(daemon_side) is counted


def test_the_server_answers_status_stop_and_bad_requests(tmp_path):
    server = resident_server.Server(tmp_path / "x.sock", idle_seconds=60.0)
    status = handled(server, {"control": "status"})
    assert status["pid"] == os.getpid() and status["served"] == 0 and not status["stale"]
    assert handled(server, {"control": "restart"}) == {"error": "unknown control 'restart'"}
    no_streams = handled(server, {"argv": ["cornering"]})
    assert no_streams == {"decline": "a request needs the arguments and three standard streams"}
    assert handled(server, raw=b"\x00\x00\x00\x05nope!") is None  # not JSON: logged, no crash
    assert server.running
    assert handled(server, {"control": "stop"}) == {"stopping": True, "pid": os.getpid()}
    assert server.running is False


@pytest.mark.parametrize(
    ("raised", "status", "printed"),
    [
        (SystemExit(None), 0, ""),
        (SystemExit(3), 3, ""),
        (SystemExit("a message"), 1, "a message\n"),
        (KeyboardInterrupt(), 130, ""),
        (RuntimeError("boom"), 1, "RuntimeError: boom"),
    ],
)
def test_a_forked_run_ends_with_the_status_python_would_give(monkeypatch, capsys, raised,
                                                             status, printed):  # fmt: skip
    import vdlab.cli.main

    def main(argv):
        raise raised

    monkeypatch.setattr(vdlab.cli.main, "main", main)
    assert resident_server._run_main(["cornering"]) == status
    assert printed in capsys.readouterr().err


# ------------------------------------------------- the edges a code review found
@pytest.mark.parametrize("name", ["SIGTERM", "SIGHUP", "SIGQUIT"])
def test_a_run_ended_by_a_signal_ends_the_command_line_by_it(daemon, tmp_path, name):
    number = getattr(signal, name)
    client, child = start_long_batch(daemon, tmp_path)
    client.send_signal(number)  # forwarded; the run dies by it, as a lone command would
    client.wait(timeout=30)
    assert client.returncode == -number
    assert process_gone(child)


def test_a_run_killed_outright_ends_the_command_line_the_same_way(daemon, tmp_path):
    client, child = start_long_batch(daemon, tmp_path)
    os.kill(child, signal.SIGKILL)  # what the out-of-memory killer does
    client.wait(timeout=30)
    assert client.returncode == -signal.SIGKILL
    assert f"process {child} ended by signal {int(signal.SIGKILL)}" in log_lines(daemon)[-1]


@pytest.mark.parametrize("closed", [0, 1])
def test_a_caller_with_a_closed_stream_runs_alone(daemon, closed):
    args = ["batch", "-"] if closed == 0 else ["cornering", "--json"]
    before = served(daemon)
    ours = vdlab(args, daemon, text=True, preexec_fn=lambda: os.close(closed))
    assert served(daemon) == before
    reference = alone(args, daemon, text=True, preexec_fn=lambda: os.close(closed))
    assert ours.returncode == reference.returncode == (2 if closed == 0 else 0)
    assert ours.stderr == reference.stderr and "Traceback" not in ours.stderr


def test_standard_input_keeps_its_line_endings(daemon):
    rows = "lab,speed\rcornering,20\rcornering,25\r"  # carriage returns only
    ours = vdlab(["batch", "-", "--quiet"], daemon, input=rows, text=True)
    reference = alone(["batch", "-", "--quiet"], daemon, input=rows, text=True)
    assert ours.returncode == reference.returncode == 2
    assert ours.stderr == reference.stderr


@pytest.mark.parametrize("unbuffered", ["", "1"])
def test_output_and_errors_interleave_as_alone(daemon, tmp_path, unbuffered):
    (tmp_path / "rows.csv").write_text("lab,speed\ncornering,20\ncornering,25\n")
    env = {**daemon, "PYTHONUNBUFFERED": unbuffered}
    runs = [
        run(
            ["batch", "rows.csv"],
            env,
            cwd=tmp_path,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            capture_output=False,
        )  # fmt: skip
        for run in (vdlab, alone)
    ]
    # The summary line ends with its own duration; everything else is equal, in order.
    untimed = [re.sub(rb"in [0-9.]+ s ->", b"in T s ->", run.stdout) for run in runs]
    assert untimed[0] == untimed[1]
    assert untimed[0].count(b"\n") == 4  # the table's three lines and the summary


def test_a_reader_that_leaves_early_is_no_error(daemon):
    results = []
    for run in (vdlab, alone):
        reader_gone = subprocess.Popen(["true"], stdin=subprocess.PIPE)
        reader_gone.wait()
        result = run(["cornering", "--json"], daemon, stdout=reader_gone.stdin,
                     stderr=subprocess.PIPE)  # fmt: skip
        reader_gone.stdin.close()
        results.append((result.returncode, result.stderr))
    assert results[0] == results[1] == (0, b"")


def test_a_tight_memory_limit_runs_alone(daemon):
    import resource

    limit = 1_200 * 2**20  # room for a fresh command, less than the daemon's size + 1 GiB
    before = served(daemon)

    def tight():
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    ours = vdlab(["cornering", "--json"], daemon, preexec_fn=tight)
    assert served(daemon) == before and ours.returncode == 0
    assert ours.stdout == alone(["cornering", "--json"], daemon).stdout


def test_a_runtime_folder_too_long_for_a_socket_is_refused(tmp_path):
    folder = tmp_path / ("x" * 100)
    folder.mkdir(mode=0o700)
    result = alone(["daemon", "start"], environment(folder), text=True)
    assert result.returncode == 2 and result.stderr.count("\n") == 1
    assert "is too long for a socket path" in result.stderr and "at most 107" in result.stderr


def test_an_unreadable_frame_closes_the_descriptors_it_brought():
    import socket
    import struct

    def open_fds() -> int:
        return len(os.listdir("/proc/self/fd"))

    read_end, write_end = os.pipe()
    left, right = socket.socketpair()
    with left, right:
        before = open_fds()
        socket.send_fds(left, [struct.pack(">I", 5)], [read_end])
        left.sendall(b"nope!")  # a body that is not JSON
        with pytest.raises(ValueError):
            resident.receive_frame(right, max_fds=3)
        assert open_fds() == before  # the passed descriptor was closed, not leaked
    os.close(read_end)
    os.close(write_end)
