"""``vdlab tyre``: one output behaviour, flags named as typed, help that states ranges, bad files."""

import json
import os
import subprocess
import sys

import pandas as pd
import pytest

from vdlab import cornering
from vdlab.cli.main import build_parser, main


def run_cli(capsys, *argv):
    try:
        status = main(["tyre", *argv])
    except SystemExit as stop:  # argparse's own errors (a missing value) exit directly
        status = stop.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_csv_to_a_file_prints_a_short_summary_and_dash_prints_only_csv(capsys, tmp_path):
    status, out, _ = run_cli(capsys, "sweep", "--csv", str(tmp_path / "s.csv"))
    assert status == 0 and len(out.splitlines()) <= 3 and "49 rows" in out
    status, out, _ = run_cli(capsys, "sweep", "--slip-angles-deg", "-2:2:1", "--csv", "-")
    assert status == 0
    lines = out.splitlines()
    assert lines[0].startswith("model,slip_angle,camber,load,fx,fy") and len(lines) == 6
    status, out, err = run_cli(capsys, "sweep", "--csv", str(tmp_path / "q.csv"), "--quiet")
    assert status == 0 and out == "" and err == "" and (tmp_path / "q.csv").exists()


def test_two_outputs_on_standard_output_are_refused(capsys):
    status, _, err = run_cli(capsys, "run", "--csv", "-", "--json")
    assert status == 2 and "--csv and --json both write to standard output" in err


@pytest.mark.parametrize("command", ["run", "sweep", "strains", "fit"])
def test_plot_needs_a_path_in_every_sub_command(capsys, command):
    extra = ["data.csv"] if command == "fit" else []
    status, _, err = run_cli(capsys, command, *extra, "--plot")
    assert status == 2 and "--plot: expected one argument" in err and err.count("\n") == 1


def test_plot_works_without_a_display(tmp_path):
    # a headless machine: no DISPLAY, no MPLBACKEND; the figure is still written
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MPLBACKEND")}
    path = tmp_path / "run.svg"
    done = subprocess.run(
        [sys.executable, "-m", "vdlab", "tyre", "run", "--slip-angle-deg", "3", "--plot", str(path)],
        capture_output=True, text=True, env=env, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert path.read_text().startswith("<?xml") and f"wrote {path}" in done.stdout


def test_every_list_option_takes_a_range(capsys):
    status, out, _ = run_cli(
        capsys, "sweep", "--slip-angles-deg", "0:4:2", "--cambers-deg=-2:2:2",
        "--loads", "3000:5000:1000", "--json",
    )  # fmt: skip
    rows = json.loads(out)["rows"]
    assert status == 0 and len(rows) == 3 * 3 * 3
    assert sorted({row["load"] for row in rows}) == [3000.0, 4000.0, 5000.0]


@pytest.mark.parametrize(
    "argv, line",
    [
        (["sweep", "--loads", "1,,2"], "--loads = '1,,2' is not allowed; item 2 is empty"),
        (["sweep", "--cambers-deg", "1,x"], "--cambers-deg = '1,x' is not allowed; item 2"),
        (["sweep", "--slip-angles-deg", "0:1e308:1e-300"], "at most 100000"),
        (["strains", "--contact-loads", "0,0,-1,0,0,0"], "--contact-loads fz = -1 N"),
        (["run", "--radius", "1e308"], "--radius = 1e+308 m is not allowed"),
        (["run", "--friction", "1e308"], "--friction = 1e+308 is not allowed"),
        (["run", "--travel", "1e308"], "--travel = 1e+308 m is not allowed"),
        (["run", "--travel", "900"], "--travel: the run would need"),
        (["run", "--elements", "10000000"], "--elements = 10000000 is not allowed"),
        (["run", "--strips", "10000000"], "--strips = 10000000 is not allowed"),
        (["strains", "--slip-angle-deg", "1e308"], "--slip-angle-deg = 1e+308 deg"),
        (["strains", "--seed", "-1"], "--seed = -1 is not allowed"),
        (["strains", "--noise-ustrain", "inf"], "--noise-ustrain = inf"),
        (["run", "--tyre", "nope"], "--tyre = 'nope' is not known"),
        (["strains", "--rig", "passenger-tyre"], "--rig = 'passenger-tyre' is not known"),
        (["run", "--load", "1e5"], "--load = 100000 N deflects the tyre"),
        (["sweep", "--loads", "1e5"], "--loads = 100000 N deflects the tyre"),
        (["run", "--camber-deg", "3", "--model", "dugoff"], "--camber-deg = 0.0523599 rad"),
        (["reconstruct", "r.csv", "--slip-angle-deg", "200"], "--slip-angle-deg = 200 deg"),
    ],
)
def test_bad_values_name_the_flag_typed(capsys, argv, line):
    status, out, err = run_cli(capsys, *argv)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and line in err


def test_deprecated_spellings_still_work_and_say_so(capsys):
    status, out, err = run_cli(capsys, "run", "--speed", "0.2", "--travel", "1", "--json")
    assert status == 0 and json.loads(out)["transient"]["table_speed"] == 0.2
    assert "--speed is deprecated; use --table-speed" in err
    status, _, err = run_cli(capsys, "run", "--speed", "0")
    assert status == 2 and "--speed = 0 m/s is not allowed" in err  # the spelling typed
    status, out, err = run_cli(capsys, "run", "--pressure", "uniform", "--json")
    assert status == 0 and "--pressure is deprecated; use --pressure-distribution" in err


def test_the_tyre_presets_are_listed_under_tyre(capsys):
    assert main(["presets", "tyre"]) == 0
    out = capsys.readouterr().out
    assert "passenger-tyre" in out and "paper-rig" in out
    assert main(["presets", "tyre_table", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"tyre_table": ["paper-rig", "passenger-tyre"]}
    # the old names still find the presets
    status, out, _ = run_cli(capsys, "run", "--tyre", "passenger_tyre", "--json")
    assert status == 0 and json.loads(out)["tyre"] == "passenger-tyre"


def test_help_gives_unit_range_and_default_of_every_option():
    parser = build_parser()
    tyre = parser._subparsers._group_actions[0].choices["tyre"]
    commands = tyre._subparsers._group_actions[0].choices
    lab = ("run", "sweep", "strains", "reconstruct", "calibrate", "fit")
    assert set(lab) <= set(commands)
    for name in lab:
        command = commands[name]
        text = command.format_help()
        assert " X " not in text and " X\n" not in text, name
        for action in command._actions:
            if action.option_strings and action.dest not in ("help",) and action.help:
                if action.help.startswith("deprecated"):
                    continue
                assert "default" in action.help or action.nargs == 0 or action.default is None, (
                    name,
                    action.dest,
                )
    run_help = commands["run"].format_help()
    assert "[0.01, 3]" in run_help and "passenger-tyre: 1" in run_help
    assert "[-89, 89] deg" in run_help and "[0.0001, 100] m/s" in run_help


@pytest.mark.parametrize(
    "option, content, fragment",
    [
        ("--tyre-file", None, "does not exist"),
        ("--tyre-file", "folder", "is a folder"),
        ("--tyre-file", b"\x00\xff\xfe binary", "is not UTF-8 text"),
        ("--tyre-file", "x = [", "is not valid TOML"),
        ("--tyre-file", 'kind = "rig"\n', "a tyre file needs kind"),
        (
            "--rig-file",
            'kind = "rig"\nbase = "paper-rig"\ngauge_height = 0\n',
            "gauge_height = 0 m is not allowed",
        ),
        ("--calibration", "{not json", "is not valid JSON"),
        ("--calibration", '{"format": "other"}', "is not a vdlab tyre calibration"),
    ],
)
def test_every_file_option_names_itself_and_the_file(capsys, tmp_path, option, content, fragment):
    path = tmp_path / "input.file"
    if content == "folder":
        path.mkdir()
    elif isinstance(content, bytes):
        path.write_bytes(content)
    elif content is not None:
        path.write_text(content)
    if option == "--calibration":
        readings = tmp_path / "r.csv"
        assert main(["tyre", "strains", "--csv", str(readings), "--quiet"]) == 0
        argv = ["reconstruct", str(readings), option, str(path)]
    elif option == "--rig-file":
        argv = ["strains", option, str(path)]
    else:
        argv = ["run", option, str(path)]
    status, _, err = run_cli(capsys, *argv)
    assert status == 2 and err.count("\n") == 1
    assert f"{option} = '{path}'" in err and fragment in err


def test_a_file_that_leaves_keys_out_says_so_in_one_line(capsys, tmp_path):
    path = tmp_path / "t.toml"
    path.write_text('kind = "tyre"\nfriction_coefficient = 0.7\n')
    status, out, err = run_cli(capsys, "run", "--tyre-file", str(path), "--quiet")
    # the run goes on with the preset's values; the warning is one line, no source line
    assert status == 0 and err.count("\n") == 1
    assert err.startswith("vdlab tyre: warning: ") and "leaves out 7 value(s)" in err
    path.write_text('kind = "tyre"\nbase = "passenger-tyre"\nfriction_coefficient = 0.7\n')
    status, out, err = run_cli(capsys, "run", "--tyre-file", str(path), "--quiet")
    assert status == 0 and err == ""


def test_a_huge_data_file_is_refused_before_it_is_read(capsys, tmp_path):
    path = tmp_path / "huge.csv"
    with open(path, "wb") as handle:
        handle.truncate(30_000_000)  # sparse: 30 MB of zeros
    status, _, err = run_cli(capsys, "fit", str(path))
    assert status == 2 and "has 30.0 MB; at most 20 MB is read" in err


def test_fit_sorts_and_averages_and_updates_the_vehicle_keeping_comments(capsys, tmp_path):
    slips = [4, -4, 0, 2, 2, -2, 6, -6, 8, -8]
    frame = pd.DataFrame({"slip_angle_deg": slips})
    frame["fy"] = [2900, -2900, 0, 1900, 1940, -1920, 3400, -3400, 3700, -3700]
    frame["load"] = 4000.0
    data = tmp_path / "data.csv"
    frame.to_csv(data, index=False)
    vehicle = tmp_path / "car.toml"
    text = cornering.vehicle_to_toml_text(cornering.load_preset(cornering.DEFAULT_PRESET))
    vehicle.write_text("# my car\n" + text)
    status, out, _ = run_cli(
        capsys, "fit", str(data), "--model", "dugoff", "--stiffness-from", "dugoff",
        "--save-vehicle", str(vehicle), "--axle", "rear",
    )  # fmt: skip
    assert status == 0
    assert "note: at 4000 N: sorted the 10 points by slip angle; averaged 1 repeated" in out
    assert f"updated {vehicle}: cornering_stiffness_rear: 45714 -> " in out
    assert vehicle.read_text().startswith("# my car\n")


def test_save_vehicle_that_does_not_exist_says_how_to_make_one(capsys, tmp_path):
    data = tmp_path / "d.csv"
    assert main(["tyre", "sweep", "--csv", str(data), "--quiet"]) == 0
    status, _, err = run_cli(capsys, "fit", str(data), "--save-vehicle", str(tmp_path / "no.toml"))
    assert status == 2 and "vdlab cornering --preset" in err and "--save-vehicle" in err


def test_json_errors_name_the_flag(capsys):
    status, _, err = run_cli(capsys, "run", "--radius", "0", "--json")
    error = json.loads(err)["error"]
    assert status == 2 and error["message"].startswith("--radius = 0 m")
