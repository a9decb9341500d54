"""Each command imports only what it runs (start-up time: ``benchmarks/cli_startup.py``).

Every case runs the command in a fresh interpreter and lists the modules it ended up
with; the lab modules and libraries a command does not use must be absent. Untimed."""

import json
import subprocess
import sys

import pytest

PROBE = """
import contextlib, io, json, sys
from vdlab.cli.main import main
for argv in json.loads(sys.argv[1]):
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        try:
            status = main(argv)
        except SystemExit as stop:
            status = stop.code
    assert status in (0, None), (argv, status)
print(json.dumps(sorted(sys.modules)))
"""

LIBRARIES = ("numba", "scipy", "pandas", "pyarrow", "matplotlib", "dask", "panel", "bokeh")


def modules_after(*commands) -> set:
    """The modules a fresh interpreter holds after running ``commands`` (lists of words)."""
    completed = subprocess.run(
        [sys.executable, "-c", PROBE, json.dumps(list(commands))],
        capture_output=True, text=True, check=True, timeout=300,
    )  # fmt: skip
    return set(json.loads(completed.stdout))


def loaded(modules: set, prefixes) -> list:
    return sorted(m for m in modules if any(m == p or m.startswith(p + ".") for p in prefixes))


def test_the_help_loads_no_numerical_library_and_no_lab():
    modules = modules_after(["--help"], ["cornering", "--help"], ["batch", "--help"])
    assert loaded(modules, LIBRARIES) == []
    assert loaded(modules, ["vdlab.cornering.kernels", "vdlab.abs_bench", "vdlab.tyre_table",
                            "vdlab.handling", "vdlab.batch.runner"]) == []  # fmt: skip


@pytest.mark.parametrize(
    ("command", "absent"),
    [
        (["cornering", "--end-time", "0.5", "--quiet"],
         ["vdlab.abs_bench", "vdlab.tyre_table", "vdlab.handling", "vdlab.batch",
          "vdlab.plotting.cornering", "pandas", "pyarrow", "matplotlib", "dask", "tqdm"]),
        (["abs", "--quiet"],
         ["vdlab.cornering", "vdlab.tyre_table", "vdlab.handling", "vdlab.batch", "pandas",
          "pyarrow", "matplotlib", "dask"]),
        (["tyre", "sweep"],
         ["vdlab.cornering", "vdlab.abs_bench", "vdlab.handling", "vdlab.batch", "pandas",
          "pyarrow", "matplotlib", "dask"]),
    ],
    ids=["cornering", "abs", "tyre-sweep"],
)  # fmt: skip
def test_a_lab_command_loads_no_other_lab_and_no_library_it_does_not_use(command, absent):
    assert loaded(modules_after(command), absent) == []
