"""The ranges of the cornering lab, the solver outcomes, results in notebooks, vehicle files."""

import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from vdlab.cornering import (
    SineSteer,
    StepSteer,
    TableSteer,
    VehicleParameters,
    handling_metrics,
    list_presets,
    load_preset,
    ranges,
    read_vehicle_file,
    run_cornering,
    simulate,
    update_vehicle_file,
    write_vehicle_file,
)
from vdlab.cornering import nonlinear as nonlinear_module
from vdlab.cornering.steer import STEP_KIND
from vdlab.errors import InputFileError, NonFiniteResultError, ParameterError
from vdlab.io.steer_csv import MAX_ROWS, read_steer_csv
from vdlab.io.toml_files import update_toml_values
from vdlab.units import STANDARD_GRAVITY

DOCS = Path(__file__).resolve().parents[2] / "docs" / "cornering.md"


def test_the_docs_show_the_ranges_of_the_code():
    text = DOCS.read_text(encoding="utf-8")
    found = re.search(
        r"<!-- ranges table.*?-->\n(.*?)\n<!-- end of the ranges table -->", text, re.S
    )
    assert found is not None
    assert found.group(1).strip() == ranges.ranges_markdown()


def test_every_range_has_a_reason_and_every_preset_lies_inside():
    for entry in ranges.ALL_RANGES:
        assert entry.reason and entry.low < entry.high, entry.name
    for name in list_presets():
        vehicle = load_preset(name)  # constructing it checks every range and ratio
        for field, entry in ranges.VEHICLE_RANGES.items():
            assert entry.contains(getattr(vehicle, field)), (name, field)


def stiffest_vehicle(mass=50.0, wheelbase=1.6):
    """The corner of the ranges where the equations are stiffest: the lightest vehicle with
    the largest cornering coefficient on both axles and the smallest yaw dynamic index."""
    b = c = wheelbase / 2
    coefficient = ranges.CORNERING_COEFFICIENT.high * (1 - 1e-12)
    load = mass * STANDARD_GRAVITY / 2
    return VehicleParameters(
        mass, ranges.YAW_DYNAMIC_INDEX.low * (1 + 1e-12) * mass * b * c, b, c,
        coefficient * load, coefficient * load, ranges.FRICTION_COEFFICIENT.high,
    )  # fmt: skip


@pytest.mark.parametrize("tyre", ["dugoff", "linear"])
@pytest.mark.parametrize(
    "steer", [StepSteer(ranges.STEER_AMPLITUDE.high), SineSteer(0.5, ranges.FREQUENCY.high)]
)
def test_the_stiffest_corner_of_the_ranges_finishes(tyre, steer):
    # At the speed floor the fastest eigenvalue of W&P eqs. (11)-(12) is about
    # g * 50 / (0.2 V) = 2450 1/s; the explicit solver's steps are bounded by its stability
    # (|h lambda| of a few): some 3e3-4e4 steps over 10 s, far from the step ceiling. The
    # result is finite and, with the saturating tyre, |a_y| <= mu g.
    vehicle = stiffest_vehicle()
    result = simulate(vehicle, steer, ranges.SPEED.low, 10.0, 0.01, tyre=tyre)
    assert result.status == 0 and 1_000 < result.n_steps < 200_000
    assert np.all(np.isfinite(result.yaw_rate))
    if tyre == "dugoff":
        limit = vehicle.friction_coefficient * STANDARD_GRAVITY
        assert result.max_lateral_acceleration <= limit * (1 + 1e-9)


def test_the_other_corners_run():
    # the heaviest, longest vehicle at the top speed on ice, and the lightest kart-like one
    truck = VehicleParameters(1e5, 0.8 * 1e5 * 3 * 3, 3.0, 3.0, 6e5, 6e5, 0.01)
    kart = VehicleParameters(50.0, 5.0, 0.3, 0.4, 3000.0, 2500.0, 3.0)
    for vehicle in (truck, kart):
        for speed in (ranges.SPEED.low, ranges.SPEED.high):
            report = run_cornering(vehicle, SineSteer(0.1, 1.0), speed, 5.0, 0.01)
            for run in report.runs.values():
                assert run.status in (0, 1) and np.all(
                    np.isfinite(run.yaw_rate[: run.outcome.valid])
                )


def test_vehicle_ratios_are_refused_naming_the_field_to_change():
    car = load_preset("passenger-car")
    with pytest.raises(ParameterError, match="cornering coefficient") as caught:
        car.replace(cornering_stiffness_front=1e6)  # 105 per rad of the 9556 N front load
    assert caught.value.parameter == "cornering_stiffness_front"
    with pytest.raises(ParameterError, match="yaw dynamic index") as caught:
        car.replace(yaw_inertia=2e5)  # 73 times m b c
    assert caught.value.parameter == "yaw_inertia"


def test_divergence_above_the_critical_speed_is_status_1():
    vehicle = load_preset("oversteer-car")
    speed = 2.0 * handling_metrics(vehicle, 20.0).critical_speed
    report = run_cornering(vehicle, StepSteer(math.radians(1.0)), speed, 200.0, sample_time=0.1)
    linear, nonlinear = report.runs["linear"], report.runs["nonlinear"]
    assert linear.status == 1 and linear.success and linear.diverged_at is not None
    assert "diverged" in linear.message and str(f"{linear.diverged_at:g}") in linear.message
    assert nonlinear.status == 0  # the tyres saturate: the car spins, bounded
    warnings_text = " ".join(report.warnings)
    assert "linear run diverged" in warnings_text and "nonlinear run diverged" not in warnings_text


def test_a_step_size_collapse_is_an_error_not_a_divergence(car, monkeypatch):
    # Tolerances below rounding make every step fail its error test: the step size
    # collapses. That is a solver failure, said so, never "diverged beyond 1e6".
    monkeypatch.setattr(nonlinear_module, "RELATIVE_TOLERANCE", 1e-300)
    monkeypatch.setattr(nonlinear_module, "ABSOLUTE_TOLERANCE", 1e-300)
    with pytest.raises(NonFiniteResultError, match="step size collapsed") as caught:
        simulate(car, StepSteer(0.01), 20.0, 1.0)
    assert "diverged" not in str(caught.value) and "\n" not in str(caught.value)
    assert caught.value.result.status == -1 and caught.value.result.n_rejected_steps > 0


def test_the_step_ceiling_is_an_error_that_says_so(car, monkeypatch):
    monkeypatch.setattr(nonlinear_module, "MAX_ADAPTIVE_STEPS", 10)
    with pytest.raises(NonFiniteResultError, match="step ceiling") as caught:
        run_cornering(car, SineSteer(0.01, 0.5), 20.0, 10.0)
    result = caught.value.result
    assert result.status == -2 and result.n_steps + result.n_rejected_steps == 10


class NanStep(StepSteer):
    """A steer input whose kernel spec is broken: NaN (a plug-in gone wrong)."""

    def kernel_spec(self):
        # the step's own (read-only) empty tables: other array types would compile the
        # kernels anew for this test (47 s cold, twice that under coverage)
        kind, _, table_time, table_steer = super().kernel_spec()
        assert kind == STEP_KIND
        return kind, np.array([math.nan, math.nan, math.nan]), table_time, table_steer


def test_non_finite_results_are_errors(car):
    with pytest.raises(NonFiniteResultError, match="NaN or infinity"):
        simulate(car, NanStep(0.01), 20.0, 1.0)


class Ramp:
    """A steer input written against the SteerInput protocol: a ramp to ``final`` at
    ``duration``, held after (given to the kernels as a two-point table)."""

    def __init__(self, final, duration):
        self.table = TableSteer([0.0, duration], [0.0, final])

    def steer_angle(self, time):
        return self.table.steer_angle(time)

    def describe(self):
        return "ramp"

    def reference_steer(self, end_time):
        return self.table.reference_steer(end_time)

    @property
    def breakpoints(self):
        return self.table.breakpoints

    def kernel_spec(self):
        return self.table.kernel_spec()

    def exosystem(self):
        return self.table.exosystem()

    def exosystem_resets(self):
        return self.table.exosystem_resets()


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_any_steer_input_of_the_protocol_runs(car, model):
    ramp = simulate(car, Ramp(0.02, 1.0), 20.0, 3.0, 0.01, model=model)
    table = simulate(car, TableSteer([0.0, 1.0], [0.0, 0.02]), 20.0, 3.0, 0.01, model=model)
    np.testing.assert_array_equal(ramp.yaw_rate, table.yaw_rate)  # the same input, exactly
    with pytest.raises(ParameterError, match="steer"):
        simulate(car, object(), 20.0, 1.0)


def test_the_validity_limit_of_the_report_is_the_one_used(car):
    # a 1 deg step at 20 m/s reaches 0.25 g: valid at 0.4 g, not at 0.2 g
    steer = StepSteer(math.radians(1.0))
    assert not run_cornering(car, steer, 20.0, 5.0, 0.01).warnings
    strict = run_cornering(car, steer, 20.0, 5.0, 0.01, validity_limit_g=0.2)
    assert sum("0.2 g validity limit" in text for text in strict.warnings) == 2
    assert strict.to_json_dict()["runs"]["linear"]["valid"] is False


def test_results_in_a_notebook(car):
    report = run_cornering(car, StepSteer(math.radians(1.0)), 20.0, 5.0, 0.01)
    result = report.runs["nonlinear"]
    for text in (repr(report), repr(result)):
        assert "\n" not in text and len(text) < 400 and "array" not in text
    assert "V_x = 20 m/s" in repr(result) and "status 0" in repr(result)
    html = report._repr_html_()
    assert "<table" in html and "understeer gradient K" in html and "rad/(m/s^2)" in html
    assert "<table" in result._repr_html_() and "m/s^2" in result._repr_html_()
    figure = report.plot()
    from matplotlib.figure import Figure

    assert isinstance(figure, Figure) and len(figure.axes) == 3
    assert isinstance(result.plot(("yaw_rate", "y")), Figure)
    # the warnings show in the notebook table too
    fast = run_cornering(load_preset("oversteer-car"), StepSteer(0.003), 35.0, 2.0, 0.01)
    assert "critical speed" in fast._repr_html_()


def test_the_old_plot_module_still_works_and_warns(car, tmp_path):
    import importlib
    import sys

    sys.modules.pop("vdlab.cornering_plots", None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        module = importlib.import_module("vdlab.cornering_plots")
    assert any(issubclass(item.category, DeprecationWarning) for item in caught)
    report = run_cornering(car, StepSteer(0.01), 20.0, 1.0, 0.01)
    module.plot_report(report, tmp_path / "old.png")
    assert (tmp_path / "old.png").read_bytes()[:4] == b"\x89PNG"


def test_updating_a_vehicle_file_keeps_its_comments(tmp_path):
    path = tmp_path / "car.toml"
    text = (
        "# my car, measured 2024\n"
        'name = "mine"  # label\n'
        "mass = 1500.0          # [kg] with driver\n"
        "yaw_inertia = 2500.0\n"
        "cg_to_front = 1.2\ncg_to_rear = 1.4\n"
        "cornering_stiffness_front = 80000.0   # from the tyre lab\n"
        "cornering_stiffness_rear = 90000.0\nfriction_coefficient = 0.9\n"
    )
    path.write_text(text)
    vehicle, changed = update_vehicle_file(path, {"cornering_stiffness_front": 120000.0})
    assert changed == ["cornering_stiffness_front: 80000 -> 120000 N/rad"]
    assert path.read_text() == text.replace("80000.0   #", "120000.0   #")
    assert read_vehicle_file(path) == vehicle and vehicle.cornering_stiffness_front == 120000.0
    # nothing to change: the file is left as it is
    assert update_vehicle_file(path, vehicle)[1] == []
    # a value out of range is refused before anything is written
    before = path.read_text()
    with pytest.raises(ParameterError, match="cornering_stiffness_rear"):
        update_vehicle_file(path, {"cornering_stiffness_rear": 1e9})
    with pytest.raises(InputFileError, match="colour"):
        update_vehicle_file(path, {"colour": 1.0})
    assert path.read_text() == before


def test_update_toml_values_edits_only_the_value():
    text = 'a = 1.0 # one\nlabel = "x # not a comment"\n[table]\na = 5\n'
    assert (
        update_toml_values(text, {"a": 2.5})
        == 'a = 2.5 # one\nlabel = "x # not a comment"\n[table]\na = 5\n'
    )
    assert update_toml_values("a = 1.0\n", {"b": 3.0}) == "a = 1.0\nb = 3.0\n"
    # a quoted string may hold a '#': it is the value, not a comment
    assert update_toml_values(text, {"label": "y"}).splitlines()[1] == 'label = "y"'
    # a key only inside a table is added at the top level, the table left alone
    assert update_toml_values("a = 1\n[t]\nb = 2\n", {"b": 3}) == "a = 1\nb = 3\n[t]\nb = 2\n"
    with pytest.raises(InputFileError, match="not valid TOML"):
        update_toml_values("a = = 1\n", {"a": 3})


def test_write_vehicle_file_refuses_a_folder(tmp_path):
    with pytest.raises(InputFileError, match="folder"):
        write_vehicle_file(load_preset("passenger-car"), tmp_path)


def test_huge_and_strange_steer_files(tmp_path):
    rows = tmp_path / "long.csv"
    rows.write_text("time,steer_angle\n" + "".join(f"{i},0\n" for i in range(MAX_ROWS + 1)))
    with pytest.raises(InputFileError, match="more than 100,000 data rows"):
        read_steer_csv(rows)
    big = tmp_path / "big.csv"
    big.write_bytes(b"#" * (11 << 20))
    with pytest.raises(InputFileError, match="at most 10 MB is read"):
        read_steer_csv(big)
    with pytest.raises(InputFileError, match="not a regular file"):
        read_steer_csv("/dev/zero")
    close = tmp_path / "close.csv"
    close.write_text("time,steer_angle\n0,0\n1e-9,0.01\n")
    with pytest.raises(InputFileError, match="at least 1e-06 s apart"):
        read_steer_csv(close)
    far = tmp_path / "far.csv"
    far.write_text("time,steer_angle\n0,0\n1e6,0.01\n")
    with pytest.raises(InputFileError, match="table_time|time"):
        read_steer_csv(far)
