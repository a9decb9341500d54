"""``vdlab abs``: options, JSON and CSV fields, plots, recordings, and bad input."""

import csv
import io
import json
import subprocess
import sys

import pytest

from vdlab.abs_bench import WHEEL_LABELS
from vdlab.cli.main import main


def _json(capsys, *args):
    assert main(["abs", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_has_the_documented_fields(capsys):
    out = _json(capsys)
    for key in (
        "stopping_time",
        "stopping_distance",
        "mean_fully_developed_deceleration",
        "first_lock_time",
        "wheels",
    ):
        assert key in out
    assert len(out["wheels"]) == 6
    assert [(w["axle"], w["side"]) for w in out["wheels"]] == [
        (1, "left"), (1, "right"), (2, "left"), (2, "right"), (3, "left"), (3, "right"),
    ]  # fmt: skip
    for wheel in out["wheels"]:
        assert {"locked_time", "mean_slip", "peak_slip"} <= wheel.keys()
    assert [m["name"] for m in out["modulators"]] == ["MA", "MB", "MC"]
    assert out["abs"] == "on"


def test_abs_off_reproduces_the_paper_and_on_is_shorter(capsys):
    off = _json(capsys, "--abs", "off")
    on = _json(capsys, "--abs", "on")
    # paper section 2.3: about 12 s without ABS, about 2.5 s with (20 % allowed)
    assert off["stopping_time"] == pytest.approx(12.0, rel=0.2)
    assert on["stopping_time"] == pytest.approx(2.5, rel=0.2)
    assert off["first_lock_time"] < 1.0
    assert all(m["cycles"] == 0 for m in off["modulators"])


def test_first_lock_time_is_null_when_no_wheel_locks(capsys):
    # 2 bar: brake torque 1.6e-3 * 1.7e5 = 272 N m < peak tyre torque 435 N m
    out = _json(capsys, "--abs", "off", "--control-pressure", "2")
    assert out["first_lock_time"] is None
    assert all(w["locked_time"] == 0.0 for w in out["wheels"])


def test_conditions_reach_the_model(capsys):
    base = _json(capsys, "--abs", "off")
    faster = _json(capsys, "--abs", "off", "--initial-speed", "10")
    # 4000 N still locks: peak tyre torque 0.871 * 4000 * 0.2 = 697 N m < brake 912 N m
    heavier = _json(capsys, "--abs", "off", "--vertical-load", "4000")
    # locked stop: time ~ v0 / (mu(1) sum Fz / M), proportional to v0
    assert faster["stopping_time"] == pytest.approx(base["stopping_time"] * 10 / 14, rel=0.05)
    # the MFDD window (0.8 v0 to 0.1 v0) is all locked: d = (mu(1) 6 Fz + T_drag/R_d) / M
    drag = 5.0 / 0.29
    expected = (0.15 * 6 * 4000 + drag) / (0.15 * 6 * 2500 + drag)
    ratio = heavier["mean_fully_developed_deceleration"] / base["mean_fully_developed_deceleration"]
    assert ratio == pytest.approx(expected, rel=0.01)
    one = _json(capsys, "--abs", "on", "--vertical-load-1l", "1500", "--select", "high")
    assert one["wheels"][0]["locked_time"] > 1.0  # select-high lets the light wheel lock
    snow = _json(capsys, "--abs", "off", "--surface", "snow", "--end-time", "30")
    # snow locked mu(1) = 0.130 against the drum's 0.150: a slightly longer locked stop
    assert snow["stopping_time"] > base["stopping_time"]


def test_a_coarse_step_stays_stable_and_close(capsys):
    # the linearly implicit wheel step is stable at the ECU cycle itself (5 ms, 20 times the
    # preset's step); the hybrid ABS stop then moves by a few ECU cycles at most (10 %)
    fine = _json(capsys)
    coarse = _json(capsys, "--time-step", "0.005")
    assert coarse["stopping_time"] == pytest.approx(fine["stopping_time"], rel=0.1)


def test_csv_has_the_documented_columns_in_si(tmp_path, capsys):
    path = tmp_path / "run.csv"
    assert main(["abs", "--csv", str(path)]) == 0
    capsys.readouterr()
    with path.open() as handle:
        reader = csv.reader(handle)
        header = next(reader)
        first = next(reader)
    assert header[:3] == ["time", "vehicle_speed", "control_pressure"]
    for family in ("wheel_speed", "slip", "pseudo_slip", "chamber_pressure"):
        for label in WHEEL_LABELS:
            assert f"{family}_{label}" in header
    row = dict(zip(header, first, strict=True))
    assert float(row["vehicle_speed"]) == pytest.approx(14.0)  # m/s, not km/h
    assert float(row["time"]) == 0.0


def test_plot_is_written(tmp_path, capsys):
    path = tmp_path / "abs.png"
    assert main(["abs", "--plot", str(path)]) == 0
    assert path.stat().st_size > 10_000
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_measured_recording_results_and_overlay(tmp_path, capsys):
    recording = tmp_path / "rig.csv"
    assert main(["abs", "--abs", "off", "--csv", str(recording)]) == 0
    capsys.readouterr()
    plot = tmp_path / "overlay.png"
    assert main(["abs", "--abs", "off", "--measured", str(recording), "--json",
                 "--plot", str(plot)]) == 0  # fmt: skip
    out = json.loads(capsys.readouterr().out)
    # the recording is the simulation itself, so both sets of results agree
    assert out["stopping_time"] == pytest.approx(out["simulation"]["stopping_time"], abs=2e-3)
    assert out["source"] == str(recording)
    assert plot.stat().st_size > 10_000


def _one_error_line(capsys, args):
    """Run ``vdlab abs ARGS``: exit status 2 (returned, or from argparse) and one line."""
    try:
        status = main(["abs", *args])
    except SystemExit as stop:
        status = stop.code
    assert status == 2
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    return lines[0]


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--initial-speed", "-3"], "--initial-speed = -3 m/s is not allowed"),
        (["--initial-speed", "fast"], "--initial-speed: 'fast' is not a number"),
        (["--initial-speed", "nan"], "--initial-speed = nan"),
        (["--control-pressure", "-1"], "--control-pressure = -1 bar"),
        (["--control-pressure-bar", "11"], "--control-pressure-bar = 11 bar"),
        (["--control-pressure", "4", "--control-pressure-bar", "5"], "disagree"),
        (["--vertical-load", "-10"], "--vertical-load = -10 N"),
        (["--vertical-load", "0"], "--vertical-load = 0 N"),
        (["--vertical-load", "1e308"], "--vertical-load = 1e+308 N"),
        (["--vertical-load-1l", "-1"], "--vertical-load-1l = -1 N is not allowed"),
        (["--vertical-load-3r", "-10"], "--vertical-load-3r = -10 N"),
        (["--surface", "lava"], "--surface = 'lava'"),
        (["--surface-left", "lava"], "--surface-left = 'lava'"),
        (["--preset", "lorry"], "--preset = 'lorry'"),
        (["--abs", "maybe"], "--abs = 'maybe'"),
        (["--select", "medium"], "--select = 'medium'"),
        (["--rear-select", "medium"], "--rear-select = 'medium'"),
        (["--reference", "gps"], "--reference = 'gps'"),
        (["--end-time", "0.001"], "--end-time = 0.001 s"),
        (["--end-time", "1e6"], "--end-time = 1e+06 s"),
        (["--time-step", "1e-9"], "--time-step = 1e-09 s"),
        # the preset's 5 ms ECU cycle is not a whole number of 0.3 ms steps
        (["--time-step", "3e-4"], "--time-step = 0.0003 s is not allowed"),
        (["--cycle-time", "0"], "--cycle-time = 0 s"),
        (["--measured", "/nonexistent/file.csv"], "does not exist"),
        (["--plot", "run.txt"], "--plot = 'run.txt'"),
        (["--csv", "/nonexistent/folder/run.csv"], "--csv"),
    ],
)
def test_bad_input_gives_one_line_and_exit_2(capsys, args, fragment):
    assert fragment in _one_error_line(capsys, args)


def test_a_window_plot_without_a_display_is_refused(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    line = _one_error_line(capsys, ["--plot"])
    assert "no display" in line and "--plot run.png" in line


def test_csv_to_standard_output_carries_only_the_csv(capsys):
    assert main(["abs", "--abs", "off", "--csv", "-"]) == 0
    out = capsys.readouterr().out
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0][:3] == ["time", "vehicle_speed", "control_pressure"]
    assert float(rows[1][1]) == pytest.approx(14.0)  # m/s, the first sample
    assert all(len(row) == len(rows[0]) for row in rows)  # no summary line mixed in


def test_quiet_prints_nothing(tmp_path, capsys):
    path = tmp_path / "run.csv"
    assert main(["abs", "--quiet", "--csv", str(path)]) == 0
    assert capsys.readouterr().out == ""
    assert path.stat().st_size > 10_000


def test_help_states_units_ranges_and_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["abs", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "[m/s] (paper rig 14); allowed (0, 60] m/s" in text
    assert "gauge [bar] (paper rig 6); allowed [0, 10] bar" in text
    assert "utilisation" in text and "envelope" in text


def test_control_pressure_bar_and_its_old_name_agree(capsys):
    old = _json(capsys, "--abs", "off", "--control-pressure", "4")
    new = _json(capsys, "--abs", "off", "--control-pressure-bar", "4")
    assert old == new
    assert new["control_pressure"] == 4e5  # Pa in the JSON, as before


def test_split_surface_shows_the_side_forces(capsys):
    # left drums on dry asphalt, right on snow; MA (rear axle) select-high lets the snow
    # wheel lock, select-low follows it
    low = _json(capsys, "--surface-left", "asphalt-dry", "--surface-right", "snow",
                "--rear-select", "low")  # fmt: skip
    high = _json(capsys, "--surface-left", "asphalt-dry", "--surface-right", "snow",
                 "--rear-select", "high")  # fmt: skip
    assert low["surface"] == "asphalt-dry/snow"
    for out in (low, high):
        forces = out["side_forces"]
        assert forces["difference"] == pytest.approx(forces["left"] - forces["right"])
        # snow's peak mu 0.19 against asphalt's 1.17: the left side brakes harder
        assert forces["left"] > 2 * forces["right"]
    # select-high brakes the rear axle by its asphalt wheel: more force on the left, a
    # larger side-to-side difference, a shorter stop
    assert high["side_forces"]["difference"] > low["side_forces"]["difference"]
    assert high["stopping_distance"] < low["stopping_distance"]
    assert high["wheels"][5]["locked_time"] > low["wheels"][5]["locked_time"]


def test_fifth_wheel_reference(capsys):
    out = _json(capsys, "--reference", "fifth-wheel")
    assert out["reference"] == "fifth-wheel"
    estimate = _json(capsys)
    assert estimate["reference"] == "wheels"
    # on the paper rig the two references stop alike: down to 3 m/s they part by 2 %
    # (1.93 s against 1.89 s); below it one cycle's timing decides: the fifth-wheel run's
    # pulsed build meets the peak at 2.5 m/s and its wheels lock for 0.05 s (measured
    # 2.60 s against 2.47 s in all, 5 %), hence 6 %
    assert out["stopping_time"] == pytest.approx(estimate["stopping_time"], rel=0.06)


def test_utilisation_json_keys_and_values(capsys):
    assert main(["abs", "utilisation", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"k_peak", "z_abs", "epsilon", "surface"} <= out.keys()
    assert out["surface"] == "drum"
    assert out["epsilon"] == pytest.approx(out["z_abs"] / out["k_peak"], rel=1e-12)
    # six equal wheels: k is the drum curve's peak mu_max = 0.871 less what the wheels'
    # inertia takes (I a / R^2 per wheel, about 0.4 %), found to the sweep's 5 mbar
    assert out["k_peak"] == pytest.approx(0.871, rel=0.01)
    assert out["epsilon"] >= 0.80


def test_utilisation_keeps_options_given_before_its_name(capsys):
    assert main(["abs", "--surface", "snow", "utilisation", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["surface"] == "snow"


def test_envelope_json_csv_and_plot(tmp_path, capsys):
    plot = tmp_path / "envelope.png"
    table = tmp_path / "envelope.csv"
    args = ["abs", "envelope", "--x", "vertical-load=2000:4000:2000",
            "--y", "control-pressure-bar=4,8", "--csv", str(table), "--plot", str(plot)]  # fmt: skip
    assert main([*args, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["x"] == {"name": "vertical-load", "unit": "N", "values": [2000.0, 4000.0]}
    assert out["y"]["values"] == [4.0, 8.0] and out["y"]["unit"] == "bar"
    assert len(out["points"]) == 4
    for point in out["points"]:
        assert {"stopping_time_off", "stopping_time_on", "stopping_distance_off",
                "stopping_distance_on", "epsilon", "vertical-load",
                "control-pressure-bar"} <= point.keys()  # fmt: skip
    with table.open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 4 and float(rows[3]["control-pressure-bar"]) == 8.0
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--x", "mass=1:2:1"], "--x = 'mass=1:2:1' is not allowed"),
        (["--x", "vertical-load=5000:1000:500"], "START <= STOP"),
        (["--x", "vertical-load=0:5000:1000"], "the value 0 is not allowed"),
        (["--x", "vertical-load=1000:5000:0.01"], "at most 200"),
        (["--x", "initial-speed=5:25:5", "--y", "initial-speed=5:25:5"], "different inputs"),
        (["--x", "initial-speed=5:25:5", "--plot"], "expected one argument"),
        ([], "--x"),
    ],
)
def test_bad_envelope_input_gives_one_line(capsys, args, fragment):
    assert fragment in _one_error_line(capsys, ["envelope", *args])


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("time,wheel_speed_1l\n0,1\n1,0\n", "missing column"),
        ("time,vehicle_speed,wheel_speed_1l\n1,1,1\n0,1,1\n2,0,0\n", "not strictly increasing"),
        ("time,vehicle_speed,wheel_speed_1l\n0,1,1\n1,NaN,1\n2,0,0\n", "finite"),
        ("time,vehicle_speed,wheel_speed_1l\n0,14,14\n1,-0.5,0\n2,0,0\n", "magnitudes"),
        (
            "time,vehicle_speed,wheel_speed_1l,valve_mode_1l\n0,1,1,0\n1,0.5,0.5,7\n2,0,0,0\n",
            "valve modes are 0",
        ),
    ],
)
def test_bad_recording_gives_one_line_and_exit_2(tmp_path, capsys, text, fragment):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    assert fragment in _one_error_line(capsys, ["--measured", str(path)])


def test_bad_rig_file_names_the_file_and_the_table(tmp_path, capsys):
    path = tmp_path / "rig.toml"
    path.write_text('base = "paper-rig"\n[wheels]\nradius = 0.0\n')
    line = _one_error_line(capsys, ["--preset", str(path)])
    assert f"--preset: rig file {str(path)!r} [wheels] radius = 0 m is not allowed" in line


def test_a_partial_rig_file_warns_on_one_line(tmp_path, capsys):
    path = tmp_path / "rig.toml"
    path.write_text("[run]\ninitial_speed = 10.0\n")
    assert main(["abs", "--preset", str(path), "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["initial_speed"] == 10.0
    warnings = captured.err.strip().splitlines()
    assert len(warnings) == 1 and warnings[0].startswith("vdlab abs: warning: rig file")


def test_the_installed_command_runs_without_traceback():
    # one real process, to see the entry point and the exit status as a shell does
    done = subprocess.run(
        [sys.executable, "-m", "vdlab", "abs", "--vertical-load", "-1"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
