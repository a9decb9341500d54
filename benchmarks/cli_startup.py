"""Start-up time of the ``vdlab`` command against ``python -c "import numpy"``.

Run with ``uv run python benchmarks/cli_startup.py [--repeats N]``. Each command runs as
a user runs it, in a fresh process (the ``vdlab`` script of this environment), its
output thrown away. Before timing, every command runs once, so numba's cache of the
kernels and Python's bytecode cache are warm. Then the commands run in interleaved
rounds (the machine may be shared: a slow moment hits every command of its round alike),
and the script prints the median wall time of each, its excess over the reference
``python -c "import numpy"`` (the median of the per-round differences, with their
range) and the target:

* ``vdlab --help``: at most 0.15 s more than importing numpy,
* ``vdlab cornering``, ``vdlab abs``, ``vdlab tyre sweep`` (their default runs): at most
  0.5 s more.

To see where a command's time goes: ``uv run python -X importtime -m vdlab cornering``
(imports) and ``uv run python -m cProfile -s cumtime -m vdlab cornering`` (the rest:
mostly numba's first dispatch, which loads its typing registries once per process).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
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


def wall_time(command: list[str]) -> float:
    """Wall time of one run of ``command`` [s] (its output discarded; it must succeed)."""
    start = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - start


def main_benchmark(repeats: int) -> bool:
    vdlab = vdlab_script()
    runs = {REFERENCE[0]: REFERENCE[1]}
    runs.update({label: vdlab + arguments for label, (arguments, _) in COMMANDS.items()})
    for command in runs.values():  # warm numba's cache and the bytecode cache
        wall_time(command)
    times = {label: [] for label in runs}
    for _ in range(repeats):
        for label, command in runs.items():
            times[label].append(wall_time(command))
    reference = times[REFERENCE[0]]
    print(f"start-up, warm caches, median of {repeats} interleaved rounds [s]")
    print(f"   {'command':<28}{'median':>8}{'excess':>9}{'[range]':>16}{'target':>9}")
    print(f"   {REFERENCE[0]:<28}{statistics.median(reference):>8.3f}")
    verdicts = []
    for label, (_, target) in COMMANDS.items():
        excess = [ours - theirs for ours, theirs in zip(times[label], reference, strict=True)]
        median_excess = statistics.median(excess)
        ok = median_excess <= target
        verdicts.append(ok)
        print(f"   {label:<28}{statistics.median(times[label]):>8.3f}{median_excess:>+9.3f}"
              f"   [{min(excess):+.2f}, {max(excess):+.2f}]{'+' + format(target, 'g'):>8}  "
              f"{'met' if ok else 'NOT MET'}")  # fmt: skip
    print(f"\nSummary: {'met' if all(verdicts) else 'NOT MET'}")
    return all(verdicts)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9, help="interleaved rounds")
    main_benchmark(parser.parse_args().repeats)
