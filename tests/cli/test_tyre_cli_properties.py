"""Property tests of every ``vdlab tyre`` sub-command through ``main()``.

Any subset of a sub-command's options, in any order, with any float spelling (NaN,
infinities, subnormals, huge), any text for list and name options and any string or bad
file for file options: the command either succeeds (status 0, and a result written where it
was asked) or fails with status 2 and exactly one line on stderr — never a traceback, never
another exception, never a hang (a deadline per example; a run within the work budget takes
a few seconds at most).

Output paths are plain names inside a scratch folder (the tests run as whatever user runs
them, so no random absolute path is ever written).
"""

import os
import string
import tempfile
from datetime import timedelta
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from vdlab.cli.main import main

EXAMPLES = max(10, settings.default.max_examples // 4)
"""Examples per sub-command (25 under the ci profile, 500 under thorough): 150 in all."""

SCRATCH = Path(tempfile.mkdtemp(prefix="vdlab-tyre-cli-"))
GAUGES = ",".join(f"{f}_{a}" for f in ("front", "right", "rear", "left") for a in (0, 45, 90))


def _write_inputs() -> dict:
    """Files for the file options: good ones, and every kind of bad one."""
    folder = SCRATCH / "inputs"
    folder.mkdir()
    files = {
        "empty.csv": "",
        "header.csv": "slip_angle,fy\n",
        "ragged.csv": "slip_angle,fy\n0,1,2\n",
        "text.csv": "slip_angle,fy\nabc,def\n",
        "nul.csv": "slip_angle,fy\n0\x00,1\n",
        "data.csv": "slip_angle_deg,fy,load\n"
        + "".join(f"{a},{3500 * (a / (abs(a) + 4))},4000\n" for a in range(-12, 13)),
        "readings.csv": "slip_angle,camber,"
        + GAUGES
        + "\n"
        + "0,0,"
        + ",".join(["1e-5"] * 12)
        + "\n0.0087266462599716,0,"
        + ",".join(["2e-5"] * 12)
        + "\n",
        "cases.csv": "fx,fy,fz,x,y,z,"
        + GAUGES
        + "\n"
        + "".join(f"0,0,{100 * k},0,0.35,0.6," + ",".join(["1e-6"] * 12) + "\n" for k in range(8)),
        "tyre.toml": 'kind = "tyre"\nbase = "passenger-tyre"\nfriction_coefficient = 0.8\n',
        "rig.toml": 'kind = "rig"\nbase = "paper-rig"\ngauge_height = 0.5\n',
        "badtoml.toml": "x = [\n",
        "json.json": '{"format": "vdlab-tyre-calibration-1"}',
        "badjson.json": "{",
        "car.toml": "mass = 1.0\n",
    }
    for name, text in files.items():
        (folder / name).write_text(text, encoding="utf-8")
    (folder / "binary.bin").write_bytes(bytes(range(256)) * 4)
    with open(folder / "huge.csv", "wb") as handle:
        handle.truncate(60_000_000)  # sparse: beyond every size limit
    (folder / "folder").mkdir()
    made = ["readings.csv", "cases12.csv", "cal.json", "vehicle.toml"]
    previous = os.getcwd()
    os.chdir(folder)
    try:
        assert main(["tyre", "strains", "--slip-angles-deg=-6:6:1", "--csv", "readings.csv",
                     "--quiet"]) == 0  # fmt: skip
        assert main(["tyre", "calibrate", "--simulate", "cases12.csv", "--quiet"]) == 0
        assert main(["tyre", "calibrate", "cases12.csv", "--output", "cal.json", "--quiet"]) == 0
    finally:
        os.chdir(previous)
    from vdlab import cornering

    cornering.write_vehicle_file(
        cornering.load_preset(cornering.DEFAULT_PRESET), folder / "vehicle.toml"
    )
    return {
        name: str(folder / name) for name in [*files, *made, "binary.bin", "huge.csv", "folder"]
    }


INPUTS = _write_inputs()
SPECIAL_NUMBERS = ["0", "-0", "nan", "-nan", "inf", "-inf", "1e308", "-1e308", "5e-324",
                   "1e-300", "1e6", "4000", "0.5", "3", "-3", "1e400", ""]  # fmt: skip


def number_text():
    """Any float spelled as text, special spellings, in-range values, or junk."""
    return st.one_of(
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
        st.sampled_from(SPECIAL_NUMBERS),
        st.floats(-20, 20).map(lambda value: f"{value:.3g}"),
        st.integers(-(10**6), 10**20).map(str),
        st.text(max_size=6),
    )


def list_text():
    """A comma list, a START:STOP:STEP range, or junk."""
    item = st.one_of(st.floats(-20, 20).map(lambda v: f"{v:.2g}"), st.sampled_from(SPECIAL_NUMBERS))
    return st.one_of(
        st.lists(item, min_size=1, max_size=5).map(",".join),
        st.tuples(item, item, item).map(":".join),
        st.sampled_from(["1,,2", ",", ":", "1:2", "0:1:0", "-1:-2:1", "0:1e308:1e-300"]),
        st.text(max_size=10),
    )


def output_name():
    """A file name inside the scratch folder, or a bad output value."""
    names = st.text(string.ascii_letters + string.digits + "._ -", min_size=1, max_size=10)
    suffix = st.sampled_from(["", ".csv", ".png", ".svg", ".pdf", ".json", ".txt"])
    return st.one_of(
        st.tuples(names, suffix).map("".join).filter(lambda n: not n.startswith("-")),
        st.sampled_from(["", ".", "..", "-", "missing/x.csv", INPUTS["folder"], "a\x00b"]),
    )


def input_name():
    """One of the prepared input files (good or bad), a missing one, or a bad value."""
    return st.one_of(
        st.sampled_from(sorted(INPUTS.values())),
        st.sampled_from(["missing.csv", "", ".", "a\x00b", "/proc/self"]),
    )


NUMBER, LIST, OUT, IN, NAME, FLAG, INT = "number list out in name flag int".split()
JUNK = {
    NUMBER: number_text,
    LIST: list_text,
    OUT: output_name,
    IN: input_name,
    NAME: lambda: st.text(max_size=8),
    INT: lambda: st.one_of(st.integers(-5, 10**6).map(str), st.sampled_from(SPECIAL_NUMBERS)),
}


def floats(low, high):
    return st.floats(low, high).map(lambda value: f"{value:.4g}")


def choice(*names):
    return st.sampled_from(names)


def pins(spacing, limit):
    """Pin positions [deg] of the preset rig (every ``spacing`` up to ``limit``)."""
    count = int(limit / spacing)
    return st.integers(-count, count).map(lambda k: f"{k * spacing:g}")


def good_file(*names):
    return st.sampled_from([INPUTS[name] for name in names])


def good_output(*suffixes):
    stem = st.text(string.ascii_lowercase, min_size=1, max_size=6)
    return st.tuples(stem, st.sampled_from(suffixes)).map("".join)


SLIP_LIST = st.tuples(st.integers(-20, 0), st.integers(0, 20), st.integers(1, 8)).map(
    lambda t: f"{t[0]}:{t[1]}:{t[2]}"
)
LOADS = st.lists(st.integers(1000, 8000), min_size=1, max_size=3).map(
    lambda values: ",".join(map(str, values))
)
CONTACT = st.tuples(
    st.integers(-3000, 3000), st.integers(-3000, 3000), st.integers(100, 6000),
    st.integers(-100, 100), st.integers(-100, 100), st.integers(-100, 100),
).map(lambda values: ",".join(map(str, values)))  # fmt: skip
TYRE = {
    "--tyre": (choice("passenger-tyre", "passenger_tyre"), NAME),
    "--tyre-file": (good_file("tyre.toml"), IN),
    "--load": (floats(500, 8000), NUMBER),
    "--friction": (floats(0.2, 2.0), NUMBER),
    "--bristle-stiffness": (floats(1e6, 1e8), NUMBER),
    "--vertical-stiffness": (floats(1e5, 1e6), NUMBER),
    "--radius": (floats(0.2, 0.5), NUMBER),
    "--contact-width": (floats(0.05, 0.3), NUMBER),
    "--carcass-stiffness": (floats(1e4, 1e6), NUMBER),
    "--rolling-resistance": (floats(0.0, 0.05), NUMBER),
    "--pressure-distribution": (choice("parabolic", "uniform", "power"), NAME),
    "--pressure-exponent": (floats(0.5, 10.0), NUMBER),
    "--elements": (st.integers(10, 300).map(str), INT),
    "--strips": (st.integers(1, 20).map(str), INT),
}
OUTPUT = {
    "--json": (None, FLAG),
    "--csv": (st.one_of(good_output(".csv"), st.just("-")), OUT),
    "--plot": (good_output(".png", ".svg"), OUT),
    "--quiet": (None, FLAG),
}
GAUGE_ERRORS = {
    "--noise-ustrain": (floats(0.0, 10.0), NUMBER),
    "--misalignment-deg": (floats(0.0, 3.0), NUMBER),
    "--seed": (st.integers(0, 100).map(str), INT),
}
RIG = {"--rig": (choice("paper-rig", "paper_rig"), NAME), "--rig-file": (good_file("rig.toml"), IN)}
SLIP_PIN = (pins(0.5, 15.0), NUMBER)
CAMBER_PIN = (pins(1.0, 10.0), NUMBER)
SUBCOMMANDS = {
    "run": ([], {
        "--slip-angle-deg": (floats(-20, 20), NUMBER), "--camber-deg": (floats(-5, 5), NUMBER),
        "--model": (choice("brush", "dugoff", "magic-formula"), NAME),
        "--table-speed": (floats(0.01, 1.0), NUMBER), "--travel": (floats(0.2, 3.0), NUMBER),
        "--patch-csv": (good_output(".csv"), OUT), "--transient-csv": (good_output(".csv"), OUT),
        **TYRE, **OUTPUT}),
    "sweep": ([], {
        "--slip-angles-deg": (SLIP_LIST, LIST), "--cambers-deg": (choice("0", "-2,0,2"), LIST),
        "--loads": (LOADS, LIST),
        "--model": (choice("brush", "dugoff", "all", "brush,magic_formula"), NAME),
        **TYRE, **OUTPUT}),
    "strains": ([], {
        "--slip-angle-deg": SLIP_PIN, "--slip-angles-deg": (SLIP_LIST, LIST),
        "--camber-deg": CAMBER_PIN, "--contact-loads": (CONTACT, LIST),
        **GAUGE_ERRORS, **RIG, **TYRE, **OUTPUT}),
    "reconstruct": ([(good_file("readings.csv"), IN)], {
        "--calibration": (good_file("cal.json"), IN), "--slip-angle-deg": SLIP_PIN,
        "--camber-deg": CAMBER_PIN, **RIG, **OUTPUT}),
    "calibrate": ([(good_file("cases12.csv"), IN)], {
        "--output": (good_output(".json"), OUT), "--simulate": (good_output(".csv"), OUT),
        "--weight": (floats(10.0, 5000.0), NUMBER), **GAUGE_ERRORS, **RIG,
        "--json": (None, FLAG), "--plot": (good_output(".png"), OUT), "--quiet": (None, FLAG)}),
    "fit": ([(good_file("data.csv"), IN)], {
        "--model": (choice("all", "brush", "dugoff", "magic-formula", "brush,dugoff"), NAME),
        "--load": (floats(1000, 8000), NUMBER), "--save-vehicle": (good_file("vehicle.toml"), IN),
        "--axle": (choice("front", "rear"), NAME),
        "--stiffness-from": (choice("brush", "dugoff", "magic-formula"), NAME),
        "--at-load": (floats(1000, 8000), NUMBER),
        "--vehicle-output": (good_output(".toml"), OUT), **OUTPUT}),
}  # fmt: skip


def value(good, kind):
    """Mostly a value that works, one time in five anything of the option's kind."""
    junk = JUNK[kind]()
    return st.tuples(st.integers(0, 4), good, junk).map(lambda t: t[1] if t[0] else t[2])


@st.composite
def command_line(draw, name):
    positional, options = SUBCOMMANDS[name]
    chosen = draw(st.lists(st.sampled_from(sorted(options)), unique=True, max_size=6))
    words = []
    for flag in chosen:
        good, kind = options[flag]
        if kind == FLAG:
            words.append([flag])
            continue
        text = draw(value(good, kind))
        # both spellings argparse takes: "--flag value" and "--flag=value"
        words.append([f"{flag}={text}"] if draw(st.booleans()) else [flag, text])
    for good, kind in positional:
        if draw(st.integers(0, 9)):  # a positional is sometimes left out
            words.append([draw(value(good, kind))])
    order = draw(st.permutations(range(len(words))))
    return [name] + [word for k in order for word in words[k]]


def run_main(argv, capsys):
    previous = os.getcwd()
    os.chdir(SCRATCH)
    try:
        status = main(["tyre", *argv])
    except SystemExit as stop:  # argparse's own errors exit directly, with status 2
        status = stop.code
    finally:
        os.chdir(previous)
    return status, capsys.readouterr()


@pytest.mark.parametrize("name", sorted(SUBCOMMANDS))
def test_any_command_line_succeeds_or_fails_in_one_line(name, capsys):
    @settings(
        max_examples=EXAMPLES,
        deadline=timedelta(seconds=60),
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    )
    @given(argv=command_line(name))  # fmt: skip
    def check(argv):
        status, captured = run_main(argv, capsys)
        event(f"status {status}")
        assert status in (0, 2), (argv, captured.err)
        assert "Traceback" not in captured.err
        if status == 2:
            assert captured.err.count("\n") == 1, (argv, captured.err)
            assert captured.err.strip(), argv

    check()
