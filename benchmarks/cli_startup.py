"""Start-up time of the ``vdlab`` command against ``python -c "import numpy"``.

Run with ``uv run python benchmarks/cli_startup.py [--repeats N]``. Each command runs as
a user runs it, in a fresh process (the ``vdlab`` script of this environment), its
output thrown away, twice over: alone (``VDLAB_NO_DAEMON=1``: the process does all the
work itself) and with ``vdlab daemon`` running (started by this script in a folder of its
own, stopped at the end; docs/cli.md). Before timing, every command runs once, so numba's
cache of the kernels and Python's bytecode cache are warm. Then the commands run in
interleaved rounds (the machine may be shared: a slow moment hits every command of its
round alike), and the script prints the median wall time of each, its excess over the
reference ``python -c "import numpy"`` (the median of the per-round differences, with
their range) and the target:

* ``vdlab --help``: at most 0.15 s more than importing numpy,
* ``vdlab cornering``, ``vdlab abs``, ``vdlab tyre sweep`` (their default runs): at most
  0.5 s more.

The summary's verdict is the daemon's. Alone, the three runs cannot meet +0.5 s: numba
costs about 0.75 s before a cached kernel runs (its import, then the set-up of its typing
and lowering registries at the first call), whatever the command.

To see where a command's time goes alone: ``VDLAB_NO_DAEMON=1 uv run python -X importtime
-m vdlab cornering`` (imports) and ``VDLAB_NO_DAEMON=1 uv run python -m cProfile -s
cumtime -m vdlab cornering`` (the rest: mostly numba's first dispatch).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REFERENCE = ("python -c 'import numpy'", [sys.executable, "-c", "import numpy"])

COMMANDS = {
    "vdlab --help": (["--help"], 0.15),
    "vdlab cornering": (["cornering"], 0.5),
    "vdlab abs": (["abs"], 0.5),
    "vdlab tyre sweep": (["tyre", "sweep"], 0.5),
}
"""``{label: (arguments, largest excess over the reference [s])}``."""


def vdlab_script() -> list[str]:
    """The command that starts ``vdlab`` as a user does: the environment's script, or
    ``python -m vdlab`` where there is none."""
    script = Path(sys.executable).with_name("vdlab")
    return [str(script)] if script.exists() else [sys.executable, "-m", "vdlab"]


MODES = {"alone": {"VDLAB_NO_DAEMON": "1"}, "daemon": {}}
"""``{mode: environment additions}``: each command is timed in both."""


def wall_time(command: list[str], env: dict) -> float:
    """Wall time of one run of ``command`` [s] (its output discarded; it must succeed)."""
    start = time.perf_counter()
    subprocess.run(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, env=env
    )
    return time.perf_counter() - start


def daemon_status(vdlab: list[str], env: dict) -> dict:
    """``vdlab daemon status --json``, read."""
    reply = subprocess.run(
        vdlab + ["daemon", "status", "--json"], env=env, check=True, capture_output=True
    )
    return json.loads(reply.stdout)


@contextlib.contextmanager
def running_daemon(vdlab: list[str], env: dict):
    """A ``vdlab daemon`` for the benchmark's commands, stopped afterwards."""
    subprocess.run(vdlab + ["daemon", "start"], env=env, check=True, stdout=subprocess.DEVNULL)
    try:
        yield daemon_status(vdlab, env)
    finally:
        subprocess.run(vdlab + ["daemon", "stop"], env=env, stdout=subprocess.DEVNULL)


def main_benchmark(repeats: int) -> bool:
    vdlab = vdlab_script()
    folder = tempfile.mkdtemp(prefix="vdlab-bench-run-")  # made private (0700) by mkdtemp
    base = {k: v for k, v in os.environ.items() if k != "VDLAB_NO_DAEMON"}
    base["VDLAB_RUNTIME_DIR"] = folder
    runs = {REFERENCE[0]: (REFERENCE[1], base)}
    for mode, extra in MODES.items():
        for label, (arguments, _) in COMMANDS.items():
            runs[f"{label} ({mode})"] = (vdlab + arguments, {**base, **extra})
    with running_daemon(vdlab, base) as daemon:
        for command, env in runs.values():  # warm numba's cache and the bytecode cache
            wall_time(command, env)
        times = {label: [] for label in runs}
        for _ in range(repeats):
            for label, (command, env) in runs.items():
                times[label].append(wall_time(command, env))
        served = daemon_status(vdlab, base)["served"]
    shutil.rmtree(folder, ignore_errors=True)  # the daemon's socket and log
    reference = times[REFERENCE[0]]
    print(f"start-up, warm caches, median of {repeats} interleaved rounds [s]")
    print(f"   {'command':<34}{'median':>8}{'excess':>9}{'[range]':>16}{'target':>9}")
    print(f"   {REFERENCE[0]:<34}{statistics.median(reference):>8.3f}")
    verdicts = {mode: [] for mode in MODES}
    for mode in MODES:
        for label, (_, target) in COMMANDS.items():
            name = f"{label} ({mode})"
            excess = [ours - theirs for ours, theirs in zip(times[name], reference, strict=True)]
            median_excess = statistics.median(excess)
            ok = median_excess <= target
            verdicts[mode].append(ok)
            print(f"   {name:<34}{statistics.median(times[name]):>8.3f}{median_excess:>+9.3f}"
                  f"   [{min(excess):+.2f}, {max(excess):+.2f}]{'+' + format(target, 'g'):>8}  "
                  f"{'met' if ok else 'NOT MET'}")  # fmt: skip
    # --help never reaches the daemon; the other three, in every round and the warm-up.
    expected = (repeats + 1) * (len(COMMANDS) - 1)
    print(f"\nthe daemon (process {daemon['pid']}) served {served} commands ({expected} expected)")
    alone = "met" if all(verdicts["alone"]) else "NOT MET (numba's start-up; see the docstring)"
    print(f"alone: {alone}")
    ok = all(verdicts["daemon"]) and served == expected
    print(f"Summary (with the daemon): {'met' if ok else 'NOT MET'}")
    return ok


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9, help="interleaved rounds")
    main_benchmark(parser.parse_args().repeats)
