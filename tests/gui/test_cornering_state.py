"""Unit tests of the cornering page's state (no Panel, no browser), on the real core."""

import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from vdlab import cornering as core
from vdlab.errors import ParameterError
from vdlab.gui import cornering_tasks as tasks
from vdlab.gui.cornering_feedback import history_row
from vdlab.gui.cornering_fields import FIELD_SPECS, OUTPUTS
from vdlab.gui.cornering_series import vehicle_outline
from vdlab.gui.cornering_state import CorneringSession
from vdlab.gui.fields import MAX_UPLOAD_BYTES
from vdlab.gui.worker import RunTimeout

API_NAMES = ("cg_to_front", "end_time", "sample_time", "frequency_hz", "steer_deg", "mass",
             "cornering_stiffness", "OverflowError", "LinAlgError", "Traceback")  # fmt: skip


@pytest.fixture
def session():
    # 2 s runs keep the tests fast; 1 ms sampling as in the app; no burst merging unless
    # a test asks for it (runs here follow each other within microseconds).
    state = CorneringSession(burst_seconds=0)
    state.set_value("end_time", 2.0)
    return state


def test_state_modules_import_no_gui_toolkit():
    # State classes import no Panel or Bokeh (docs/contributing.md: a state class holds
    # every value and runs the model; the view only forwards events). Checked in a fresh
    # interpreter, since this test process may have imported Panel for the widget tests.
    code = (
        "import sys, vdlab.gui.cornering_state, vdlab.gui.cornering_tasks, "
        "vdlab.gui.cornering_render, vdlab.gui.cornering_report; "
        "print(sorted(m for m in ('panel', 'bokeh') if m in sys.modules))"
    )
    output = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert output.strip() == "[]"


def test_default_fields_are_the_default_preset(session):
    vehicle = core.load_preset(core.DEFAULT_PRESET)
    assert session.preset == core.DEFAULT_PRESET
    for key in ("mass", "yaw_inertia", "cg_to_front", "cornering_stiffness_rear"):
        assert session.values[key] == getattr(vehicle, key)


def test_speed_unit_switch_converts_and_keeps_the_speed(session):
    session.set_value("speed", "20")
    session.set_speed_unit("km/h")
    # 20 m/s * 3.6 (km/h per m/s, exact by definition) = 72 km/h.
    assert session.values["speed"] == pytest.approx(72.0, rel=1e-12)
    assert session.speed_mps == pytest.approx(20.0, rel=1e-12)
    session.set_value("speed", "90")
    assert session.speed_mps == pytest.approx(25.0, rel=1e-12)  # 90 / 3.6


def test_calculate_matches_the_core_json(session):
    assert session.calculate()
    expected = core.run_cornering(
        core.load_preset(core.DEFAULT_PRESET), core.StepSteer(math.radians(1.0)), 20.0, 2.0,
        sample_time=0.001,
    ).to_json_dict()  # fmt: skip
    feedback = session.feedback()
    assert feedback.json == expected
    for model in feedback.models:
        run = expected["runs"][model.model]
        assert model.max_lateral_acceleration_g == run["max_lateral_acceleration_g"]
        assert model.valid == run["valid"]


def test_linear_steady_yaw_rate_matches_the_closed_form():
    # Steady-state yaw rate of the linear one-track model, [3] ch. 6 with K in
    # rad/(m/s^2): r = V delta / (L + K V^2), K = (m / L) (c / C_af - b / C_ar).
    state = CorneringSession()
    state.set_value("end_time", "8")  # transients (time constants ~0.1-0.3 s) have died out
    assert state.calculate()
    vehicle = core.load_preset(core.DEFAULT_PRESET)
    wheelbase = vehicle.cg_to_front + vehicle.cg_to_rear
    gradient = (vehicle.mass / wheelbase) * (
        vehicle.cg_to_rear / vehicle.cornering_stiffness_front
        - vehicle.cg_to_front / vehicle.cornering_stiffness_rear
    )
    expected_deg_s = math.degrees(20.0 * math.radians(1.0) / (wheelbase + gradient * 20.0**2))
    series = state.plot_series("linear", "steer_angle", "yaw_rate")
    # float32 display arrays: ~1e-7 relative; 1e-4 leaves room for the integrator.
    assert float(series["b"][-1]) == pytest.approx(expected_deg_s, rel=1e-4)
    assert float(series["a"][-1]) == pytest.approx(1.0, rel=1e-6)  # steer shown in deg


@pytest.mark.parametrize(
    "key, text, expected",
    [
        ("mass", "abc", "Mass m [kg]: 'abc' is not a number"),
        ("mass", "nan", "Mass m [kg]: 'nan' is not allowed; enter a finite number in kg"),
        ("speed", "inf", "Forward speed V_x [m/s]: 'inf' is not allowed"),
        ("end_time", "", "End time [s] is empty; enter a number in s"),
        ("sample_time", None, "Sample time [s] is empty"),
        ("steer_deg", "1,5", "write the decimal separator as a point"),
        ("cg_to_front", "-1", "CG to front axle b [m] = -1 m is not allowed"),
    ],
)
def test_bad_text_is_named_by_the_field_label_and_unit(session, key, text, expected):
    message = session.set_value(key, text)
    assert message is not None and message.startswith(FIELD_SPECS[key].title)
    assert expected in message
    assert not any(name in message for name in API_NAMES)


def test_bad_field_keeps_the_last_good_run(session):
    assert session.calculate()
    outcome, records = session.outcome, list(session.history.records)
    assert session.set_value("mass", "-5") is not None
    assert not session.calculate()
    assert session.outcome is outcome and session.history.records == records
    session.set_value("mass", "1500")
    assert "mass" not in session.errors
    assert session.calculate() and session.outcome is not outcome


def test_every_bad_field_gets_its_own_message(session):
    session.set_value("mass", "0")
    session.set_value("cg_to_rear", "-1")
    session.set_value("speed", "")
    assert set(session.errors) >= {"mass", "cg_to_rear", "speed"}
    assert session.validate() is None


def test_sample_count_is_limited_at_the_field_changed_last(session):
    session.set_value("sample_time", "0.0001")
    message = session.set_value("end_time", "1000")  # 10,000,001 samples > 1,000,001
    assert message is not None and "samples" in message and message.startswith("End time")
    assert "sample_time" not in session.errors


def test_frequency_matters_only_for_the_sine(session):
    session.set_value("frequency_hz", "abc")
    assert "frequency_hz" not in session.errors  # step steer: the field is not used
    session.set_value("steer_kind", "sine")
    assert "Frequency f [Hz]" in session.errors["frequency_hz"]


def test_a_core_error_is_shown_at_its_field_with_the_label():
    # The core names its parameter ("friction_coefficient = 5 is not allowed ..."); the page
    # shows the message at that field, by the field's label.
    state = CorneringSession()
    message = state.set_value("friction_coefficient", "5")
    assert message.startswith("Friction coefficient μ [-]")
    assert "friction_coefficient" not in message


def test_a_stopped_run_names_the_field_changed_last(session):
    assert session.calculate()
    session.set_value("cornering_stiffness_front", "1e13")
    inputs = session.validate()
    session.reject(inputs, RunTimeout(5.0))
    message = session.errors["cornering_stiffness_front"]
    assert message.startswith("Front cornering stiffness C_αf [N/rad] = 1e13")
    assert "longer than 5 s" in message


def test_a_core_error_from_the_worker_goes_to_its_field(session):
    session.set_value("speed", "30")
    session.reject(session.validate(), ParameterError("speed = 30 m/s is too fast", "speed"))
    assert session.errors["speed"] == "Forward speed V_x [m/s] = 30 m/s is too fast"


def test_history_is_newest_first_and_names_the_change(session):
    for speed in ("15", "20", "25"):
        session.set_value("speed", speed)
        assert session.calculate()
    rows = [history_row(record) for record in session.history.records]
    assert [row["run"] for row in rows] == [3, 2, 1]
    assert rows[0]["changed"] == "V_x 25 m/s"
    assert rows[-1]["changed"] == "first run"


def test_only_run_one_is_the_first_run_however_long_the_history():
    state = CorneringSession(burst_seconds=0)
    state.set_value("end_time", "0.5")
    for speed in range(10, 19):
        state.set_value("speed", str(speed))
        state.calculate()
    rows = [history_row(record) for record in state.history.records]
    assert [row["changed"] for row in rows if row["changed"] == "first run"] == ["first run"]
    assert rows[-1]["run"] == 1 and rows[-2]["changed"] == "V_x 11 m/s"


def test_a_preset_change_is_one_name_not_seven(session):
    assert session.calculate()
    session.apply_preset("oversteer_car")
    assert session.calculate()
    assert history_row(session.history.records[0])["changed"] == "vehicle oversteer-car"


def test_a_burst_on_one_field_is_one_history_row_and_no_overlays():
    state = CorneringSession(burst_seconds=1.5)
    state.set_value("end_time", "0.5")
    state.calculate()
    first = state.history.records[0].time
    for index in range(10):  # ten spinner clicks, 0.2 s apart
        state.set_value("speed", str(21 + index))
        inputs = state.validate()
        state.accept(inputs, tasks.run(inputs), now=first + 2.0 + 0.2 * index)
    assert [record.number for record in state.history.records] == [2, 1]
    assert state.history.records[0].settings["speed"] == "30 m/s"
    assert state.history.records[0].merged == 10
    assert [overlay.number for overlay in state.overlays] == [1]  # the run before the burst


def test_overlays_are_decimated_labelled_and_bounded(session):
    session.overlay_limit = 2
    for speed in ("15", "20", "25", "30"):
        session.set_value("speed", speed)
        assert session.calculate()
    assert [overlay.number for overlay in session.overlays] == [3, 2]
    overlay = session.overlays[0]
    time = overlay.columns["nonlinear"]["time"]
    # every k-th sample plus each column's extremes: about OVERLAY_POINTS, plus at most
    # two per column (13 columns)
    assert time.dtype == np.float32 and time.size <= tasks.OVERLAY_POINTS + 2 * 13 + 1
    assert time[0] == 0.0 and time[-1] == pytest.approx(2.0)
    assert session.overlay_label(overlay) == "run 3: V_x 25 m/s"
    full = session.outcome.columns["nonlinear"]["yaw_rate"]
    assert overlay.columns["nonlinear"]["yaw_rate"].max() <= full.max()
    session.clear_overlays()
    assert session.overlays == []


def test_plots_are_decimated_but_keep_every_peak(session):
    session.set_value("end_time", "10")
    session.set_value("steer_kind", "sine")
    session.set_value("frequency_hz", "2")
    assert session.calculate()
    full = session.outcome.columns["nonlinear"]
    series = session.plot_series("nonlinear", "yaw_rate", "lateral_acceleration", pixels=500)
    # 2 points per pixel per trace, two traces: at most 2 * 2 * 500 points (+ both ends)
    assert series["t"].size <= 2 * 2 * 500 + 2 < full["time"].size
    yaw_deg = full["yaw_rate"] * np.float32(OUTPUTS["yaw_rate"].factor)
    assert series["a"].max() == yaw_deg.max() and series["a"].min() == yaw_deg.min()
    assert series["b"].max() == full["lateral_acceleration"].max()
    zoomed = session.plot_series("nonlinear", "yaw_rate", "lateral_acceleration",
                                 window=(4.0, 4.5), pixels=500)  # fmt: skip
    # the window's 501 samples all fit: a zoom shows every sample of it
    assert zoomed["t"][0] <= 4.0 and zoomed["t"][-1] >= 4.5
    assert np.all(np.diff(zoomed["t"]) < 0.0011)


def test_peak_marker_is_the_largest_magnitude(session):
    assert session.calculate()
    time, value = session.peak("linear", "yaw_rate")
    full = np.degrees(session.outcome.columns["linear"]["yaw_rate"].astype(float))
    # the peak of a float32 column, shown in deg/s: the same number within float32 rounding
    assert value == pytest.approx(full[np.argmax(np.abs(full))], rel=1e-6)
    assert 0.0 <= time <= 2.0


def test_vehicle_outline_points_along_the_heading():
    # Nose = CG + (b + 0.8 m) along the heading; SAE heading pi/2 points along +Y.
    xs, ys = vehicle_outline(10.0, 5.0, 0.0, 1.2, 1.5)
    assert xs.max() == pytest.approx(10.0 + 1.2 + 0.8)
    xs, ys = vehicle_outline(10.0, 5.0, math.pi / 2, 1.2, 1.5)
    assert ys.max() == pytest.approx(5.0 + 1.2 + 0.8)
    assert xs.mean() == pytest.approx(10.0, abs=1e-9)  # symmetric about the heading line


def test_csv_export_is_the_core_csv(session, tmp_path):
    assert session.calculate()
    path = tmp_path / "core.csv"
    inputs = session.last_inputs
    core.run_cornering(inputs.vehicle, inputs.steer, inputs.speed, inputs.end_time,
                       sample_time=inputs.sample_time, tyre=inputs.tyre).to_csv(path)  # fmt: skip
    text = tasks.csv_text(inputs)
    assert text == path.read_text(encoding="utf-8")
    assert text.count("\n") == 1 + 2 * 2001  # header, every sample of both models


def test_vehicle_toml_round_trip(session):
    session.set_value("mass", "1234.5")
    text = session.vehicle_toml_text()
    other = CorneringSession()
    assert other.load_vehicle_toml(text.encode("utf-8"), "mine.toml")
    assert other.values["mass"] == 1234.5 and other.preset == ""


def test_bad_vehicle_toml_names_the_key_and_keeps_the_fields(session):
    before = dict(session.values)
    assert not session.load_vehicle_toml(b"mass = 1500.0\nwheels = 4\n", "bad.toml")
    assert "wheels" in session.errors["vehicle_file"]
    assert session.errors["vehicle_file"].startswith("Vehicle file (TOML)")
    assert session.values == before
    assert session.calculate()  # an upload error does not block runs


@pytest.mark.parametrize("content", [b"", b"\xff\xfe\x00bin", b"time,steer_angle\n"])
def test_any_upload_content_is_a_message(session, content):
    assert not session.load_steer_csv(content, "x.csv")
    assert session.errors["steer_file"].startswith("Steer file (CSV)")
    assert not session.load_vehicle_toml(content, "x.toml")
    assert session.errors["vehicle_file"].startswith("Vehicle file (TOML)")


def test_steer_csv_in_degrees_is_converted(session):
    text = "time,steer_deg\n0,0\n0.5,2\n2,2\n"
    assert session.load_steer_csv(text.encode(), "ramp.csv")
    assert session.values["steer_kind"] == "csv"
    assert session.calculate()
    steer = session.outcome.columns["linear"]["steer_angle"]
    # Linear interpolation of the table: 1 deg at 0.25 s (index 250 at 1 ms sampling);
    # float32 columns round to 6e-8, 1e-5 also covers 250 * 0.001 s not being 0.25 exactly
    assert math.degrees(float(steer[250])) == pytest.approx(1.0, rel=1e-5)
    assert math.degrees(float(steer[-1])) == pytest.approx(2.0, rel=1e-6)


def test_bad_steer_csv_names_the_uploaded_file(session):
    assert not session.load_steer_csv(b"time,steer_angle\n0,0\n1,nan\n", "broken.csv")
    assert "broken.csv" in session.errors["steer_file"]
    assert "vdlab-upload" not in session.errors["steer_file"]  # not the temporary copy


def test_oversized_steer_csv_is_refused_without_a_file_left(session):
    folder = Path(tempfile.gettempdir())
    before = set(folder.glob("vdlab-upload-*"))
    assert not session.load_steer_csv(b"0" * (MAX_UPLOAD_BYTES + 1), "huge.csv")
    assert "at most 5 MiB" in session.errors["steer_file"]
    session.load_steer_csv(b"time,steer_angle\n0,0\n1,0.01\n", "ok.csv")
    assert set(folder.glob("vdlab-upload-*")) == before  # temporary folders are removed


def test_csv_steer_without_a_file_blocks_only_csv_runs(session):
    session.set_value("steer_kind", "csv")
    assert "steer_file" in session.errors and not session.calculate()
    session.set_value("steer_kind", "step")
    assert session.calculate()


def test_unknown_preset_is_a_message_not_a_crash(session):
    session.apply_preset("no-such-car")
    assert "no-such-car" in session.errors["preset"]
    assert session.calculate()


def test_saved_state_brings_back_inputs_history_overlays_and_uploads(session):
    session.load_steer_csv(b"time,steer_deg\n0,0\n1,1\n2,1\n", "ramp.csv")
    session.set_value("steer_kind", "step")
    for speed in ("18", "22"):
        session.set_value("speed", speed)
        assert session.calculate()
    saved = session.to_saved()
    other = CorneringSession()
    other.restore(saved)
    assert other.values["speed"] == "22" and other.values["end_time"] == 2.0
    assert [r.number for r in other.history.records] == [2, 1]
    assert [o.number for o in other.overlays] == [1]
    np.testing.assert_array_equal(other.overlays[0].columns["linear"]["yaw_rate"],
                                  session.overlays[0].columns["linear"]["yaw_rate"])  # fmt: skip
    assert other.steer_file_name == "ramp.csv" and other.table_steer is not None
    # the first run after a reload shows the newest run again without a new row
    inputs = other.validate()
    other.accept(inputs, tasks.run(inputs), restoring=True)
    assert [r.number for r in other.history.records] == [2, 1]


def test_query_reproduces_the_inputs():
    state = CorneringSession()
    state.apply_preset("oversteer_car")
    for key, text in (("mass", "1700"), ("speed", "72"), ("steer_deg", "2.5")):
        state.set_value(key, text)
    state.set_speed_unit("km/h")
    query = state.query()
    other = CorneringSession()
    other.apply_query(query)
    assert other.preset == "oversteer_car" and other.values["speed_unit"] == "km/h"
    assert other.validate().settings == state.validate().settings


def test_a_bad_query_value_is_shown_at_its_field():
    state = CorneringSession()
    state.apply_query({"mass": "abc", "tyre": "nonsense", "unknown": "1"})
    assert state.errors["mass"].startswith("Mass m [kg]")
    assert state.values["tyre"] == "dugoff"  # an unknown choice is ignored


def test_every_field_has_a_label_and_unit():
    for spec in FIELD_SPECS.values():
        assert spec.label and spec.unit and spec.help


def test_a_tyre_file_upload_is_the_tyre_of_both_models_and_a_bad_one_keeps_it(session):
    from vdlab.cornering.tyre_choice import axle_tyres
    from vdlab.tyres.magic_formula import MagicFormulaTyre

    tir = Path(core.__file__).resolve().parents[1] / "presets/tir/vdlab-example-mf61.tir"
    session.set_value("tyre", "tir")  # chosen before any file: said at the file's field
    assert session.validate() is None and "no file loaded" in session.errors["tyre_file"]
    assert session.load_tyre_file(tir.read_bytes(), "my-tyre.tir")
    inputs = session.validate()
    assert isinstance(inputs.tyre, MagicFormulaTyre) and session.values["tyre"] == "tir"
    assert inputs.settings["tyre"] == "my-tyre.tir (MF 6.1)"
    # the status line gives the stiffnesses the linear model then uses: the file's
    used = axle_tyres(inputs.vehicle, inputs.tyre).vehicle
    assert f"C_αf = {used.cornering_stiffness_front:.5g} N/rad" in session.tyre_file_status()
    for data, text in ((b"", "is empty"), (b"[MODEL]\nFITTYP = 61\n", "FNOMIN is missing"),
                       (b"\xff\xfe", "UTF-8"), (b"x" * (MAX_UPLOAD_BYTES + 1), "MiB")):  # fmt: skip
        assert not session.load_tyre_file(data, "bad.tir")
        message = session.errors["tyre_file"]
        assert message.startswith("Tyre file (.tir):") and text in message, message
        assert session.validate() is not None  # the file loaded before stays in use
        assert session.tyre_file.name == "my-tyre.tir"
    # saved and restored with the session (a reload); a law chosen again needs no file
    restored = CorneringSession()
    restored.restore(session.to_saved())
    assert restored.values["tyre"] == "tir" and restored.tyre_file.text == tir.read_text()
    assert "tyre" not in restored.query()  # a file cannot travel in an address
    session.set_value("tyre", "fiala")
    assert session.validate().tyre == "fiala"
