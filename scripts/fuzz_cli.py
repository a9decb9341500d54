"""Fuzz every ``vdlab`` command with bad and extreme input and classify the outcomes.

The bad-input rule of every command: any bad value gets ONE line on stderr naming the
parameter as the user typed it (the flag, or the file), the value and what is allowed, exit
status 2; never a traceback, a hang, NaN/inf printed with exit status 0, or an absurd value
silently accepted; values inside the documented ranges work.

The commands and their options come from the parsers themselves
(``vdlab.cli.main.COMMANDS``, each module's ``add_parser``), so a new command or option is
covered without editing this file. For every option a list of values is generated from its
kind (number, string/list, choice, input file, output file) and from the range its help
text states (``in [a, b] unit``); each case runs in its own process with a timeout and a
memory cap, ``--jobs`` at a time.

Usage::

    uv run python scripts/fuzz_cli.py                      # every command, about 1000 cases
    uv run python scripts/fuzz_cli.py --commands "tyre run" cornering --per-option 3
    uv run python scripts/fuzz_cli.py --list               # print the cases, run none

``--mode fork`` (the default) forks each case from one interpreter that has imported the
labs already (a fresh ``python -m vdlab`` costs several seconds of imports per case);
``--mode exec`` starts a fresh interpreter per case; ``--mode daemon`` too, with a
``vdlab daemon`` running (started in a folder of the script's own and stopped at the end),
so each case runs in a fork of the daemon as a user's command would. Each failure is
written with the command line that reproduces it (``uv run vdlab ...``, run from the fixture folder).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import importlib.util
import json
import os
import re
import resource
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from collections import Counter, defaultdict
from dataclasses import asdict, dataclass, field
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")  # a bare --plot must not open a window
for _threads in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")  # one core per case: the machine is shared

REPO = Path(__file__).resolve().parents[1]
PRESETS = REPO / "src" / "vdlab" / "presets"

# ------------------------------------------------------------------------------ values
EXTREME_FLOATS = (
    "0", "-0", "1e-300", "5e-324", "1e308", "-1e308", "nan", "inf", "-inf", "1e-9", "1e12",
)  # fmt: skip
"""Extreme floats: zero of both signs, subnormal and tiny, the largest, non-finite, huge."""

MALFORMED = ("", " ", "1,,2", "abc", "1:2:0", "1e999")
"""Malformed strings: empty, blank, an empty list item, not a number, a zero step, overflow."""

LIST_SPECS = ("0:1e9:1e-6", "-1e308:1e308:1", "1,nan,2", "5:1:1")
"""List options (``START:STOP:STEP`` or comma lists): huge counts, non-finite items, reversed."""

INTEGERS = ("0", "-1", "2.5", "10000000", "99999999999999999999")
"""Extra values of whole-number options."""

NONFINITE = {"nan", "inf", "-inf", "1e999", "-nan", "+inf"}
FLOAT_TEXT = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$", re.IGNORECASE)
RANGE_IN_HELP = re.compile(r"in \[\s*([^,\]\s]+)\s*,\s*([^\]\s]+)\s*\]")
NONFINITE_OUTPUT = re.compile(r"(?<![A-Za-z_])[+-]?(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)
COUPLED = re.compile(r" with |budget| (more|less|shorter|longer|larger|smaller) than ")
"""Words of a message that refuses a value because of another parameter (a coupled limit)."""
MEMORY_SIGNS = ("MemoryError", "Cannot allocate memory", "std::bad_alloc", "ArrayMemoryError")

OUTPUT_DESTS = {
    "csv", "plot", "output", "out", "simulate", "patch_csv", "transient_csv", "vehicle_output",
}  # fmt: skip
"""Destinations of options that write a file."""

FIXTURE_OF_DEST = {
    "vehicle": "vehicle.toml",
    "save_vehicle": "vehicle.toml",
    "steer_file": "steer.csv",
    "tyre_file": "tyre.toml",
    "rig_file": "rig.toml",
    "calibration": "calibration.json",
    "readings": "readings.csv",
    "cases": "cases.csv",
    "data": "fit.csv",
    "tir_file": "tyre.tir",
    "measured": "measured.csv",
}
"""The valid input file each file option is fuzzed from (built by :func:`make_fixtures`)."""

WARM_KERNELS = Path(__file__).resolve().parents[1] / "tests" / "warm_kernels.py"
"""The suite's kernel warm-up (every compiled specialisation the labs use)."""

POSITIONAL_FIXTURES = {("batch", "file"): "batch.csv", ("report", "session"): "session.json"}
"""The input file of commands whose positional argument is a file."""

TIR_TYRE_COMMANDS = ("cornering", "handling", "abs")
"""Commands whose ``--tyre-file`` is a Magic Formula ``.tir``, not a tyre-lab TOML."""


def fixture_of(command: str, dest: str) -> str | None:
    """The valid input file of option ``dest`` of ``command``."""
    if dest == "tyre_file" and command.split()[0] in TIR_TYRE_COMMANDS:
        return "tyre.tir"
    if (command, dest) in POSITIONAL_FIXTURES:
        return POSITIONAL_FIXTURES[(command, dest)]
    return FIXTURE_OF_DEST.get(dest)


BASE_ARGS = {
    "tyre reconstruct": ["readings.csv"],
    "tyre calibrate": ["cases.csv"],
    "tyre fit": ["fit.csv"],
    "tyre curves": ["tyre.tir"],
    "tyre info": ["tyre.tir"],
    "abs envelope": ["--x", "vertical-load=2000:4000:2000"],
    "batch": ["batch.csv"],
    "report": ["session.json", "--out", "report.html"],
    "gui": ["--no-browser", "--port", "0"],
}
"""Arguments a sub-command needs to run at all (its positional files)."""

NEEDS = {
    ("cornering", "--steer-file"): ["--input", "csv"],
    ("cornering", "--frequency-hz"): ["--input", "sine"],
    ("tyre run", "--transient-csv"): ["--travel", "0.3"],
    ("tyre fit", "--vehicle-output"): ["--save-vehicle", "vehicle.toml"],
    ("tyre fit", "--axle"): ["--save-vehicle", "vehicle.toml", "--vehicle-output", "v2.toml"],
    ("tyre fit", "--at-load"): ["--save-vehicle", "vehicle.toml", "--vehicle-output", "v2.toml"],
    ("tyre fit", "--stiffness-from"): [
        "--save-vehicle", "vehicle.toml", "--vehicle-output", "v2.toml",
    ],
    ("tyre calibrate", "--weight"): ["--simulate", "sim.csv"],
    ("tyre calibrate", "--noise-ustrain"): ["--simulate", "sim.csv"],
    ("tyre calibrate", "--misalignment-deg"): ["--simulate", "sim.csv"],
}  # fmt: skip
"""Companion arguments an option takes effect only with."""

ALSO_FILE = {("abs", "--preset"): "abs-rig.toml"}
"""String options that also take a file: fuzzed as both."""

SLOW_GROUPS = ("abs", "gui", "batch")
"""Command groups reported apart (being reworked)."""


@dataclass
class Case:
    """One command line to run and what its outcome must be."""

    command: str  # "tyre run"
    parameter: str  # the flag or positional as the user types it, e.g. "--mass", "readings"
    value: str  # the value as typed, or a file case's description
    argv: list[str]  # after "vdlab"
    expect: str  # "error": must be refused; "ok": must work; "any": either, but cleanly
    names: list[str] = field(default_factory=list)  # what the error line must contain (any)
    timeout: float = 60.0

    @property
    def group(self) -> str:
        return self.command.split()[0]

    def command_line(self) -> str:
        return "uv run vdlab " + " ".join(shlex.quote(word) for word in self.argv)


@dataclass
class Outcome:
    case: Case
    kind: str
    status: int | None
    seconds: float
    peak_mb: float
    stderr: str
    stdout_tail: str

    def as_row(self) -> dict:
        row = asdict(self.case)
        row.update(
            kind=self.kind,
            status=self.status,
            seconds=round(self.seconds, 2),
            peak_mb=round(self.peak_mb),
            stderr=self.stderr[-2000:],
            stdout_tail=self.stdout_tail,
            command_line=self.case.command_line(),
        )
        return row


# ---------------------------------------------------------------------- the parsers
def commands(selected: list[str] | None = None) -> dict[str, argparse.ArgumentParser]:
    """``{"cornering": parser, "tyre run": parser, ...}``: every leaf command of ``vdlab``
    (of the groups in ``selected`` only, when given: only their modules are imported)."""
    from vdlab.cli.main import COMMANDS, build_parser

    groups = {word.split()[0] for word in selected} if selected else set(COMMANDS)
    leaves = {}

    def walk(parser, words):
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not subs and words:
            leaves[" ".join(words)] = parser
        for action in subs:
            for name, sub in action.choices.items():
                walk(sub, [*words, name])

    for group in COMMANDS:  # in the order of vdlab --help
        if group in groups:
            top = build_parser(group, lazy=True)
            (chooser,) = [a for a in top._actions if isinstance(a, argparse._SubParsersAction)]
            walk(chooser.choices[group], [group])
    return leaves


def documented_range(action) -> tuple[float, float] | None:
    """The ``in [a, b]`` range in an option's help, as floats, if it states one."""
    found = RANGE_IN_HELP.search(action.help or "")
    if not found:
        return None
    try:
        low, high = float(found.group(1)), float(found.group(2))
    except ValueError:
        return None
    return (low, high) if low <= high else None


def option_kind(command: str, action) -> str:
    """number, integer, choice, string, input-file, output-file or flag."""
    dest = action.dest
    if action.nargs == 0:
        return "flag"
    if dest in OUTPUT_DESTS or (dest == "save_vehicle" and command == "cornering"):
        return "output-file"
    if dest in FIXTURE_OF_DEST:
        return "input-file"
    metavar = str(action.metavar or "")
    if metavar == "DIR" and command != "report":
        return "folder"  # written into (created if missing); report only reads its own
    if dest in FREE_TEXT_DESTS:
        return "free-text"
    if action.type is Path or "PATH" in metavar or "FILE" in metavar:
        return (
            "output-file" if re.search(r"\b(write|save)", action.help or "", re.I) else "input-file"
        )
    if action.choices:
        return "choice"
    type_name = getattr(action.type, "__name__", "")
    if type_name == "int":
        return "integer"
    if type_name in ("number", "float"):
        return "number"
    if metavar in ("N", "S", "M/S", "BAR", "DEG", "HZ", "MU", "INT"):
        return "number"
    return "string"


def rotate(values, count: int | None, key: str) -> list[str]:
    """``count`` of ``values`` starting at a place fixed by ``key``: shared options of
    several commands get different values in each, and every run the same ones."""
    values = list(values)
    if count is None or count >= len(values):
        return values
    start = sum(key.encode()) % len(values)
    return [values[(start + i) % len(values)] for i in range(count)]


def value_expectation(text: str, valid_range) -> str:
    """Whether ``text`` must be refused ("error"), must work ("ok"), or may do either."""
    stripped = text.strip().lower()
    if stripped in NONFINITE or not FLOAT_TEXT.match(stripped):
        return "error"
    if valid_range is not None:
        low, high = valid_range
        return "ok" if low <= float(stripped) <= high else "error"
    if abs(float(stripped)) >= 1e100:
        return "error"  # no quantity of a lab is that large in SI units
    return "any"  # zero or tiny may be fine (an angle, an offset) where no range is stated


def edge_values(valid_range) -> list[tuple[str, str]]:
    """The documented bounds (must work) and a value just outside each (must be refused)."""
    low, high = valid_range
    cases = [(repr(low), "ok"), (repr(high), "ok")]
    above = high * 10 if high > 0 else high + 1
    below = low / 10 if low > 0 else (low * 10 if low < 0 else -1.0)
    cases += [(repr(above), "error"), (repr(below), "error")]
    return cases


FREE_TEXT_DESTS = ("allow_origin",)
"""String options where most text is valid (a host name): only malformed text must fail."""

FOLDER_CASES = (
    ("a new folder", "new-folder", "ok"),
    ("an existing folder", "folder", "ok"),
    ("a file, not a folder", "empty.txt", "error"),
    ("under a file", "empty.txt/sub", "error"),
    ("the empty name", "", "error"),
)
"""Cases of an option naming a folder to write into (``--save-runs DIR``, ``--cache DIR``)."""


def file_cases(kind: str, fixture: str | None) -> list[tuple[str, str, str]]:
    """``(description, path to give, expectation)`` of the file cases of a file option."""
    if kind == "output-file":
        return [
            ("a folder", "folder", "error"),
            ("in a missing folder", "missing-folder/out.csv", "error"),
            ("the empty name", "", "error"),
            ("/dev/full", "/dev/full", "error"),
        ]
    cases = [
        ("missing", "missing.toml", "error"),
        ("a folder", "folder", "error"),
        ("/dev/zero", "/dev/zero", "error"),
        ("an empty file", "empty.txt", "error"),
        ("a binary file", "binary.bin", "error"),
        ("a 12 MB file", "big.txt", "error"),
        ("the empty name", "", "error"),
    ]
    if fixture:
        cases.append(("a key missing", f"nokey-{fixture}", "error"))
        cases.append(("non-finite values", f"nan-{fixture}", "error"))
        cases.append(("the valid file", fixture, "ok"))
    return cases


def generate_cases(
    selected: list[str] | None = None, per_option: int | None = 4, timeout: float = 60.0
) -> list[Case]:
    """Every case of every selected command (all when ``selected`` is None): the defaults,
    then each option's values."""
    cases = []
    for command, parser in commands(selected).items():
        if selected and not any(command == s or command.startswith(s + " ") for s in selected):
            continue
        base = BASE_ARGS.get(command, [])
        # a server that starts is stopped 3 s after it says "serving on"; its warm-up (the
        # models compiled) takes a while on a busy machine
        case_timeout = max(timeout, 90.0) if command == "gui" else timeout
        cases.append(
            Case(command, "(defaults)", "", [*command.split(), *base], "ok", [], case_timeout)
        )
        for action in parser._actions:
            if action.dest in ("help", "version") or isinstance(action, argparse._SubParsersAction):
                continue
            if option_kind(command, action) != "flag":
                cases += option_cases(command, action, per_option, case_timeout)
    return cases


def option_cases(command: str, action, per_option: int | None, timeout: float) -> list[Case]:
    """The cases of one option (or positional argument) of ``command``."""
    kind = option_kind(command, action)
    words, base = command.split(), BASE_ARGS.get(command, [])
    positional = not action.option_strings
    flag = action.dest if positional else max(action.option_strings, key=len)
    if positional:  # the error may call it by its name or its metavar
        names = [action.dest, str(action.metavar or action.dest)]
    else:
        names = list(action.option_strings)
    extra = NEEDS.get((command, flag), [])
    cases = []

    def add(value, expect, shown=None, must_name=None):
        if positional:
            rest = [word for word in base if word != fixture_of(command, action.dest)]
            argv = [*words, *rest, *extra, value]
        else:
            argv = [*words, *base, *extra, f"{flag}={value}"]
        shown = value if shown is None else shown
        cases.append(Case(command, flag, shown, argv, expect, must_name or names, timeout))

    if kind == "free-text":
        for value in ("lab.example.org", "lab.example.org:8443"):
            add(value, "ok")
        for value in ("", "a b", "host:99999", "1,,2", "1:2:0"):
            add(value, "error")
        return cases
    if kind == "folder":  # any name is a folder name; what can go wrong is the file system
        for description, path, expect in FOLDER_CASES:
            add(path, expect, shown=description, must_name=names + ([path] if path else []))
        return cases
    if kind in ("input-file", "output-file") or (command, flag) in ALSO_FILE:
        fixture = fixture_of(command, action.dest) or ALSO_FILE.get((command, flag))
        file_kind = "output-file" if kind == "output-file" else "input-file"
        for description, path, expect in file_cases(file_kind, fixture):
            if path == "" and action.nargs == "?":
                expect = "any"  # --plot= is the bare --plot (a window, or a default name)
            if command == "batch" and path.startswith(("nokey-", "nan-")):
                # a batch's missing column is the command's default; a NaN cell is that
                # row's error in the table, the other rows still run (exit status 0)
                expect = "any"
            # the error may name the flag or the file (a bad file's content)
            add(path, expect, shown=description, must_name=names + ([path] if path else []))
        if kind in ("input-file", "output-file"):
            return cases
    valid_range = documented_range(action)
    if kind == "choice":
        values = ["not-a-choice", ""]
    elif kind == "integer":
        values = rotate([*EXTREME_FLOATS, *MALFORMED, *INTEGERS], per_option, command + flag)
    elif kind == "number":
        values = rotate([*EXTREME_FLOATS, *MALFORMED], per_option, command + flag)
    else:  # names, lists: every kind of bad text
        values = rotate([*EXTREME_FLOATS, *MALFORMED, *LIST_SPECS], per_option, command + flag)
    for value in values:
        expect = "error" if kind == "choice" else value_expectation(value, valid_range)
        if kind == "string" and expect == "ok":
            expect = "any"  # one number may not be a whole list (six contact loads, say)
        if kind == "integer" and expect != "error" and not re.match(r"^-?\d+$", value):
            expect = "error"  # 2.5 is not a whole number
        add(value, expect)
    if valid_range is not None:
        for value, expect in edge_values(valid_range):
            if kind == "string" and expect == "ok":
                expect = "any"  # one item of a list option may not be a whole list
            if kind == "integer" and float(value).is_integer():
                value = str(int(float(value)))
            add(value, expect)
    return cases


# -------------------------------------------------------------------------- fixtures
def make_fixtures(folder: Path) -> None:
    """The valid input files, their broken variants, and the bad files, in ``folder``."""
    if (folder / "fit.csv").exists() and (folder / "nan-fit.csv").exists():
        return  # made by an earlier run: --fixtures FOLDER reuses them
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(PRESETS / "cornering" / "passenger-car.toml", folder / "vehicle.toml")
    shutil.copy(PRESETS / "tyre_table" / "passenger-tyre.toml", folder / "tyre.toml")
    shutil.copy(PRESETS / "tyre_table" / "paper-rig.toml", folder / "rig.toml")
    shutil.copy(PRESETS / "abs" / "paper-rig.toml", folder / "abs-rig.toml")
    shutil.copy(PRESETS / "tir" / "vdlab-example-mf61.tir", folder / "tyre.tir")
    (folder / "steer.csv").write_text("time,steer_deg\n0,0\n0.5,1\n1,1\n2,0\n")
    (folder / "measured.csv").write_text(
        "time,vehicle_speed\n"
        + "".join(f"{0.1 * i:.1f},{max(0.0, 20 - 4 * i):.1f}\n" for i in range(8))
    )
    (folder / "batch.csv").write_text("lab,speed,end-time\ncornering,20,1\ncornering,25,1\n")
    _write_session_file(folder / "session.json")
    (folder / "folder").mkdir(exist_ok=True)
    (folder / "empty.txt").write_bytes(b"")
    (folder / "binary.bin").write_bytes(bytes(range(256)) * 64)
    (folder / "big.txt").write_bytes((b"1,2,3,4,5,6,7,8,9,10\n") * (12 * 2**20 // 21))
    produced = [
        ["tyre", "strains", "--slip-angles-deg", "-4:4:2", "--csv", "readings.csv", "--quiet"],
        ["tyre", "calibrate", "--simulate", "cases.csv", "--seed", "1"],
        ["tyre", "calibrate", "cases.csv", "--output", "calibration.json", "--quiet"],
        ["tyre", "sweep", "--slip-angles-deg", "-8:8:1", "--csv", "fit.csv", "--quiet"],
    ]
    for argv in produced:
        done = subprocess.run(
            [sys.executable, "-m", "vdlab", *argv], cwd=folder, capture_output=True, text=True
        )
        if done.returncode != 0:
            raise SystemExit(f"fixture {' '.join(argv)} failed: {done.stderr.strip()}")
    for name in FIXTURE_OF_DEST.values():
        if (folder / name).exists():
            _write_broken_variants(folder, name)
    _write_broken_variants(folder, "abs-rig.toml")


def _write_session_file(path: Path) -> None:
    """A saved web-app session of one cornering run (what ``vdlab report FILE`` reads)."""
    from vdlab.gui.cornering_state import CorneringSession
    from vdlab.gui.store import session_file_text

    session = CorneringSession(burst_seconds=0)
    session.set_value("end_time", "1")
    session.calculate()
    path.write_text(session_file_text({"cornering": session.to_saved()}), encoding="utf-8")


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _write_broken_variants(folder: Path, name: str) -> None:
    """``nokey-NAME`` (the first key or numeric column removed) and ``nan-NAME`` (numbers -> nan)."""
    text = (folder / name).read_text()
    if name.endswith(".json"):
        data = json.loads(text)
        first = next(iter(data))
        nokey = {k: v for k, v in data.items() if k != first}
        (folder / f"nokey-{name}").write_text(json.dumps(nokey))
        nan_text = re.sub(r"(?<=[:\[, ])-?\d+\.\d+(e[+-]?\d+)?", "NaN", text, count=3)
    elif name.endswith(".csv"):
        lines = text.splitlines()
        rows = [line.split(",") for line in lines]
        # the first column of numbers (a leading text column such as ``model`` is a label)
        drop = next((i for i, cell in enumerate(rows[1]) if _is_number(cell)), 0)
        nokey = [r[:drop] + r[drop + 1 :] for r in rows]
        (folder / f"nokey-{name}").write_text("\n".join(",".join(r) for r in nokey) + "\n")
        rows[1] = [rows[1][0]] + ["nan"] * (len(rows[1]) - 1)
        nan_text = "\n".join(",".join(r) for r in rows) + "\n"
    else:  # TOML and .tir: key = value lines
        lines = text.splitlines()
        keyed = [i for i, line in enumerate(lines) if re.match(r"^\s*[A-Za-z_][\w-]*\s*=", line)]
        if name.endswith(".tir"):  # the coefficients that shape every curve, not the header
            keyed = [i for i in keyed if re.match(r"^\s*(PCY1|PDY1|PKY1|PCX1)\b", lines[i])]
        else:  # a number the model needs, not a name or a note
            keyed = [i for i in keyed if re.match(r"^[^=]*=\s*-?\d", lines[i])]
        nokey = [line for i, line in enumerate(lines) if not keyed or i != keyed[0]]
        (folder / f"nokey-{name}").write_text("\n".join(nokey) + "\n")
        quoted = "nan" if name.endswith(".toml") else "NaN"
        nan_lines = list(lines)
        for i in keyed[:4]:
            key, _, value = nan_lines[i].partition("=")
            if re.match(r"^\s*-?\d", value):
                nan_lines[i] = f"{key}= {quoted}"
        nan_text = "\n".join(nan_lines) + "\n"
    (folder / f"nan-{name}").write_text(nan_text)


# --------------------------------------------------------------------------- running
def classify(case: Case, status: int | None, stdout: str, stderr: str, timed_out: bool) -> str:
    """The kind of an outcome (see the module docstring)."""
    if timed_out:
        if case.command == "gui" and "serving on" in stdout:
            return "ok" if case.expect != "error" else "accepted-bad"
        return "hang"
    if any(sign in stderr for sign in MEMORY_SIGNS):
        return "memory"
    if "Traceback (most recent call last)" in stderr:
        return "traceback"
    if status == 0:
        if NONFINITE_OUTPUT.search(stdout):
            return "nan-out"
        if case.expect == "error" and WARNED.search(stderr):
            return "warned"  # ran on, and said in one line what it assumed
        return "accepted-bad" if case.expect == "error" else "ok"
    if status == 2:
        lines = [line for line in stderr.splitlines() if line.strip()]
        lines = [line for line in lines if " is deprecated; use " not in line]
        if len(lines) != 1:
            return "multi-line-error"
        line = lines[0]
        if case.names and not any(name and name in line for name in case.names):
            if case.expect == "ok" and COUPLED.search(line):
                return "coupled-limit"
            if case.parameter != "(defaults)":
                return "message-names-something-else"
        if case.expect == "ok":
            # a documented bound refused because of another parameter's value (a coupled
            # limit, "... with the front axle load ...") is not a broken range
            return "coupled-limit" if COUPLED.search(line) else "refused-in-range"
        return "clean-error"
    if status is not None and status < 0:
        return f"signal-{-status}"
    return f"exit-{status}"


def _child(case: Case, folder: Path, out: Path, err: Path, memory_bytes: int) -> None:
    """In a forked child: run ``vdlab`` in this process and leave with its exit status."""
    status = 1
    try:
        os.setpgrp()
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
        os.chdir(folder)
        null = os.open(os.devnull, os.O_RDONLY)
        os.dup2(null, 0)
        os.dup2(os.open(out, os.O_WRONLY | os.O_CREAT | os.O_TRUNC), 1)
        os.dup2(os.open(err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC), 2)
        # the files, whatever the parent had made of sys.stdout (pytest's capture, say)
        sys.stdin = open(0, closefd=False)
        sys.stdout = open(1, "w", closefd=False)
        sys.stderr = open(2, "w", closefd=False)
        from vdlab.cli.main import main

        try:
            status = main(case.argv)
        except SystemExit as leaving:
            code = leaving.code
            status = code if isinstance(code, int) else (0 if code is None else 1)
            if isinstance(code, str):
                print(code, file=sys.stderr)
        except BaseException:
            traceback.print_exc()
            status = 1
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(status if isinstance(status, int) else 1)


def _start(case, folder, scratch, memory_bytes, mode):
    out = scratch / f"{id(case)}.out"
    err = scratch / f"{id(case)}.err"
    # the web app's worker pool starts its processes by spawning, which a child forked
    # from this script cannot do (multiprocessing refuses: the child is mid-bootstrap)
    if mode == "fork" and case.command != "gui":
        pid = os.fork()
        if pid == 0:
            _child(case, folder, out, err, memory_bytes)
        return pid, out, err

    def limit():
        os.setpgrp()
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))

    process = subprocess.Popen(
        [sys.executable, "-m", "vdlab", *case.argv],
        cwd=folder,
        stdin=subprocess.DEVNULL,
        stdout=open(out, "w"),
        stderr=open(err, "w"),
        preexec_fn=limit,
    )
    # Held until run_cases reaps it: a Popen dropped while running is reaped by the next
    # Popen's clean-up, and run_cases's own wait4 would then find no such child.
    _LAUNCHED[process.pid] = process
    return process.pid, out, err


_LAUNCHED: dict[int, subprocess.Popen] = {}


def _warm_up(folder: Path) -> None:
    """Run one default case of each lab in this process, so forked cases start compiled."""
    from vdlab.cli.main import main

    here = os.getcwd()
    saved = os.dup(1), os.dup(2)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.chdir(folder)
        os.dup2(null, 1)
        os.dup2(null, 2)
        # every kernel specialisation the suite warms, then each command's default run:
        # a case that compiled cold would be killed by its timeout before it could cache
        warm = importlib.util.spec_from_file_location("warm_kernels", WARM_KERNELS)
        module = importlib.util.module_from_spec(warm)
        warm.loader.exec_module(module)
        for step in (module.cornering_and_handling, module.other_labs):
            try:
                step()
            except BaseException:  # a failing warm-up only makes the cases slower
                pass
        for argv in (
            ["cornering"], ["cornering", "--tyre-file", "tyre.tir"], ["handling", "step"],
            ["handling", "lane-change"], ["abs"], ["abs", "utilisation"],
            ["abs", "envelope", *BASE_ARGS["abs envelope"]], ["tyre", "run"], ["tyre", "sweep"],
            ["tyre", "strains"], ["presets"],
        ):  # fmt: skip
            try:
                main(argv)
            except BaseException:
                pass
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.chdir(here)


def run_cases(
    cases: list[Case],
    folder: Path,
    jobs: int = 2,
    memory_mb: int = 3000,
    mode: str = "fork",
    progress=None,
) -> list[Outcome]:
    """Run ``cases`` from ``folder``, ``jobs`` at a time; return their outcomes in order."""
    memory_bytes = memory_mb * 2**20
    scratch = Path(tempfile.mkdtemp(prefix="vdlab-fuzz-"))
    pending = list(enumerate(cases))[::-1]
    running = {}  # pid -> (index, case, start, out, err, served_at)
    outcomes: list[Outcome | None] = [None] * len(cases)
    try:
        while pending or running:
            while pending and len(running) < jobs:
                index, case = pending.pop()
                pid, out, err = _start(case, folder, scratch, memory_bytes, mode)
                running[pid] = [index, case, time.monotonic(), out, err, None]
            finished = False
            for pid, entry in list(running.items()):
                index, case, start, out, err, served_at = entry
                done_pid, wait_status, usage = os.wait4(pid, os.WNOHANG)
                elapsed = time.monotonic() - start
                timed_out = False
                if done_pid == 0:
                    if case.command == "gui" and served_at is None and _serving(out):
                        entry[5] = served_at = time.monotonic()
                    overdue = elapsed > case.timeout
                    served = served_at is not None and time.monotonic() - served_at > 3
                    if not (overdue or served):
                        continue
                    _kill_group(pid)
                    done_pid, wait_status, usage = os.wait4(pid, 0)
                    timed_out = True
                status = os.waitstatus_to_exitcode(wait_status) if not timed_out else None
                stdout = out.read_text(errors="replace") if out.exists() else ""
                stderr = err.read_text(errors="replace") if err.exists() else ""
                kind = classify(case, status, stdout, stderr, timed_out)
                outcomes[index] = Outcome(
                    case, kind, status, elapsed, usage.ru_maxrss / 1024, stderr.strip(),
                    stdout[-300:],
                )  # fmt: skip
                for path in (out, err):
                    path.unlink(missing_ok=True)
                del running[pid]
                launched = _LAUNCHED.pop(pid, None)
                if launched is not None:  # reaped here: its Popen must not wait for it
                    launched.returncode = os.waitstatus_to_exitcode(wait_status)
                finished = True
                if progress:
                    progress(outcomes[index])
            if not finished:
                time.sleep(0.05)
    finally:
        for pid in list(running):
            _kill_group(pid)
            os.waitpid(pid, 0)
        shutil.rmtree(scratch, ignore_errors=True)
    return [o for o in outcomes if o is not None]


def _serving(out: Path) -> bool:
    try:
        return "serving on" in out.read_text(errors="replace")
    except OSError:
        return False


def _kill_group(pid: int) -> None:
    """Stop a case and whatever it started (it leads its own process group)."""
    for target in (lambda: os.killpg(pid, signal.SIGKILL), lambda: os.kill(pid, signal.SIGKILL)):
        try:
            target()
            return
        except (ProcessLookupError, PermissionError):
            continue


# --------------------------------------------------------------------------- reports
WARNED = re.compile(r"^vdlab [\w ]+: warning: .*(leaves out|taken from)", re.MULTILINE)
"""A run that went on with a file's missing keys filled in, saying which in one line."""
GOOD_KINDS = ("ok", "clean-error", "coupled-limit", "warned")
"""Outcomes that keep the bad-input rule (a coupled limit is listed for review)."""


def summary_table(outcomes: list[Outcome]) -> str:
    """Markdown table of counts per kind (rows) and command group (columns)."""
    groups = sorted({o.case.group for o in outcomes})
    counts = defaultdict(Counter)
    for outcome in outcomes:
        counts[outcome.kind][outcome.case.group] += 1
    kinds = sorted(counts, key=lambda k: (k not in GOOD_KINDS, k))
    lines = [
        "| kind | " + " | ".join(groups) + " | all |",
        "|---|" + "---|" * (len(groups) + 1),
    ]
    for kind in kinds:
        cells = [str(counts[kind][g]) for g in groups]
        lines.append(f"| {kind} | " + " | ".join(cells) + f" | {sum(counts[kind].values())} |")
    totals = Counter(o.case.group for o in outcomes)
    lines.append(
        "| **cases** | " + " | ".join(str(totals[g]) for g in groups) + f" | {len(outcomes)} |"
    )
    return "\n".join(lines)


def write_reports(outcomes: list[Outcome], folder: Path, seconds: float) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    failures = [o.as_row() for o in outcomes if o.kind not in GOOD_KINDS]
    (folder / "failures.json").write_text(json.dumps(failures, indent=1))
    with open(folder / "failures.csv", "w", newline="") as handle:
        writer = csv.DictWriter(
            handle, ["kind", "command", "parameter", "value", "status", "seconds", "peak_mb",
                     "command_line", "stderr"], extrasaction="ignore",
        )  # fmt: skip
        writer.writeheader()
        for row in failures:
            row = dict(row, stderr=row["stderr"].splitlines()[-1] if row["stderr"] else "")
            writer.writerow(row)
    table = summary_table(outcomes)
    (folder / "summary.md").write_text(f"{len(outcomes)} cases in {seconds:.0f} s\n\n{table}\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--commands", nargs="*", help='commands to fuzz ("cornering", "tyre run")')
    parser.add_argument("--per-option", type=int, default=4, help="values per option (0: all)")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per case")
    parser.add_argument("--jobs", type=int, default=2, help="cases at a time")
    parser.add_argument("--memory-mb", type=int, default=3000, help="address-space cap per case")
    parser.add_argument("--mode", choices=("fork", "exec", "daemon"), default="fork")
    parser.add_argument("--output", type=Path, default=Path("fuzz-report"), help="report folder")
    parser.add_argument("--fixtures", type=Path, help="folder for the input files (default: temp)")
    parser.add_argument("--list", action="store_true", help="print the cases and stop")
    args = parser.parse_args(argv)
    cases = generate_cases(args.commands, args.per_option or None, args.timeout)
    if args.list:
        for case in cases:
            print(f"{case.expect:5} {case.command_line()}")
        print(f"{len(cases)} cases", file=sys.stderr)
        return 0
    folder = args.fixtures or Path(tempfile.mkdtemp(prefix="vdlab-fuzz-fixtures-"))
    make_fixtures(folder)
    print(f"{len(cases)} cases; fixtures in {folder}", file=sys.stderr)
    if args.mode == "daemon":  # their stop and start would pull the daemon from under the rest
        cases = [case for case in cases if case.command.split()[0] != "daemon"]
        print(f"{len(cases)} cases without those of 'vdlab daemon' itself", file=sys.stderr)
    if args.mode == "fork":
        _warm_up(folder)
    with _daemon_for(args.mode) as daemon_status:
        return _run_and_report(cases, folder, args, daemon_status)


@contextlib.contextmanager
def _daemon_for(mode: str):
    """A private folder for daemons (the cases of ``vdlab daemon start`` start real ones,
    stopped at the end); with ``--mode daemon``, a daemon there for the cases (yields a
    function returning its status), otherwise None."""
    os.environ["VDLAB_RUNTIME_DIR"] = tempfile.mkdtemp(prefix="vdlab-fuzz-run-")
    os.environ.pop("VDLAB_NO_DAEMON", None)
    vdlab = [sys.executable, "-m", "vdlab", "daemon"]
    if mode == "daemon":
        subprocess.run([*vdlab, "start", "--idle-minutes", "600"], check=True)

    def status():
        reply = subprocess.run([*vdlab, "status", "--json"], capture_output=True, check=True)
        return json.loads(reply.stdout)

    try:
        yield status if mode == "daemon" else None
    finally:
        subprocess.run([*vdlab, "stop"], check=False, stdout=subprocess.DEVNULL)


def _run_and_report(cases, folder, args, daemon_status) -> int:
    started = time.monotonic()
    done = Counter()

    def progress(outcome):
        done[outcome.kind] += 1
        total = sum(done.values())
        if outcome.kind not in GOOD_KINDS:
            print(f"[{total}/{len(cases)}] {outcome.kind}: {outcome.case.command_line()}",
                  file=sys.stderr, flush=True)  # fmt: skip
        elif total % 50 == 0:
            print(f"[{total}/{len(cases)}] {dict(done)}", file=sys.stderr, flush=True)

    outcomes = run_cases(cases, folder, args.jobs, args.memory_mb, args.mode, progress)
    seconds = time.monotonic() - started
    write_reports(outcomes, args.output, seconds)
    print(summary_table(outcomes))
    print(f"\n{len(outcomes)} cases in {seconds:.0f} s; failures in {args.output}/failures.csv")
    if daemon_status is not None:
        served = daemon_status()["served"]
        delegated = sum(case.command.split()[0] not in ("gui", "daemon") for case in cases)
        print(f"the daemon served {served} of the {delegated} cases it could take")
    return 0 if all(o.kind in GOOD_KINDS for o in outcomes) else 1


if __name__ == "__main__":
    sys.exit(main())
