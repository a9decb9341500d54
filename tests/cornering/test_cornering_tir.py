"""Cornering runs with the tyres of a ``.tir`` file (two per axle at the static loads)."""

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from vdlab.cli.main import main
from vdlab.cornering import StepSteer, handling_metrics, run_cornering, simulate
from vdlab.cornering.tyre_choice import axle_tyres
from vdlab.errors import InputFileError, UnknownNameError
from vdlab.tyres.magic_formula import MagicFormulaTyre, load_tir_preset

PRESETS = Path(__file__).resolve().parents[2] / "src" / "vdlab" / "presets" / "tir"
MF61 = PRESETS / "vdlab-example-mf61.tir"
SHIFTS = ("PHY1", "PHY2", "PHY3", "PVY1", "PVY2", "PVY3", "PVY4")


@pytest.fixture(scope="module")
def unshifted_file(tmp_path_factory):
    """The MF 6.1 example with its horizontal and vertical shifts set to zero: the axle's
    slope at zero slip is then exactly twice the tyre's ``-Kya`` ([2] (4.E25))."""
    text = MF61.read_text()
    for key in SHIFTS:
        text = re.sub(rf"(?m)^{key}(\s*)=\s*\S+", rf"{key}\g<1>= 0", text)
    path = tmp_path_factory.mktemp("tir") / "unshifted.tir"
    path.write_text(text)
    return path


def test_linear_stiffness_is_the_pky_formula_at_the_static_load(car, unshifted_file):
    tyres = axle_tyres(car, unshifted_file)
    # MF 6.1 at zero camber and INFLPRES = NOMPRES (dpi = 0), LFZO = LKY = 1 [2] (4.E25):
    # Kya = PKY1 Fz0 sin(PKY4 atan(Fz / (PKY2 Fz0))), Fz = half the axle's static load.
    pky1, pky2, pky4, fz0 = -18.0, 2.2, 2.0, 4000.0  # the file's values
    for axle, load in (("front", car.static_load_front), ("rear", car.static_load_rear)):
        fz = 0.5 * load
        kya = pky1 * fz0 * math.sin(pky4 * math.atan(fz / (pky2 * fz0)))
        print(
            f"{axle}: Fz = {load:.6g}/2 = {fz:.6g} N; Kya = {pky1} * {fz0:g} * sin({pky4} * "
            f"atan({fz:.6g} / ({pky2} * {fz0:g}))) = {kya:.8g} N/rad; C = -2 Kya = "
            f"{-2 * kya:.8g} N/rad"
        )
        used = getattr(tyres.vehicle, f"cornering_stiffness_{axle}")
        # rel 1e-12: the same closed form, evaluated in a different order
        assert used == pytest.approx(-2.0 * kya, rel=1e-12)
    # the linear run uses them: its steady yaw rate is that of these stiffnesses
    assert handling_metrics(tyres.vehicle, 20.0).understeer_gradient != pytest.approx(
        handling_metrics(car, 20.0).understeer_gradient, rel=1e-3
    )


def test_with_shifts_the_stiffness_is_the_slope_at_zero_slip(car):
    tyre = load_tir_preset("vdlab-example-mf61")
    tyres = axle_tyres(car, tyre)
    axle = tyre.axle(car.static_load_front)
    step = 1e-5  # central difference: truncation ~ step^2 F''' / 6, far below rel 1e-6
    slope = (axle.lateral_force(step) - axle.lateral_force(-step)) / (2 * step)
    assert tyres.vehicle.cornering_stiffness_front == pytest.approx(float(slope), rel=1e-6)
    # the shift PHY1 = 0.001 rad lowers the slope a little below 2 Kya
    assert tyres.vehicle.cornering_stiffness_front == pytest.approx(
        axle.cornering_stiffness, rel=5e-3
    )


@pytest.fixture(scope="module")
def small_steer_runs():
    from vdlab.cornering import load_preset

    car = load_preset("passenger-car")
    steer = StepSteer(math.radians(0.05))
    return {
        model: simulate(car, steer, 20.0, 3.0, 0.01, model=model, tyre=MF61)
        for model in ("linear", "nonlinear")
    }


def test_nonlinear_run_at_small_steer_matches_the_linear_one(small_steer_runs):
    linear, nonlinear = small_steer_runs["linear"], small_steer_runs["nonlinear"]
    scale = np.max(np.abs(linear.yaw_rate))
    # 0.05 deg of steer: slip angles ~1e-4 rad, where the axle force departs from its
    # tangent by ~ (B alpha)^2 ~ 1e-6 relative; 1e-4 of the peak leaves room for the solver.
    assert np.max(np.abs(nonlinear.yaw_rate - linear.yaw_rate)) < 1e-4 * scale
    assert nonlinear.lateral_acceleration[-1] == pytest.approx(
        linear.lateral_acceleration[-1], rel=1e-4
    )
    assert nonlinear.tyres.from_file and "vdlab-example-mf61.tir" in nonlinear.tyre


def test_path_string_and_parsed_file_give_the_same_run(car, small_steer_runs):
    steer = StepSteer(math.radians(0.05))
    parsed = MagicFormulaTyre.from_file(MF61)
    for choice in (str(MF61), parsed):
        run = simulate(car, steer, 20.0, 3.0, 0.01, model="nonlinear", tyre=choice)
        np.testing.assert_array_equal(run.yaw_rate, small_steer_runs["nonlinear"].yaw_rate)


def test_report_feedback_uses_the_file(car):
    report = run_cornering(car, StepSteer(math.radians(1)), 20.0, 1.0, 0.01, tyre=MF61)
    data = report.to_json_dict()
    tyres = axle_tyres(car, MF61)
    expected = handling_metrics(tyres.vehicle, 20.0)
    assert data["understeer_gradient"] == pytest.approx(expected.understeer_gradient, rel=1e-12)
    assert data["tyre"]["model"] == "tir" and data["tyre"]["version"] == "6.1"
    front = data["tyre"]["axles"]["front"]
    assert front["cornering_stiffness"] == tyres.vehicle.cornering_stiffness_front
    assert "C_f from the file" in report.summary_text()


def test_bad_tyre_choices_are_one_line(car, tmp_path):
    steer = StepSteer(0.01)
    not_tir = tmp_path / "notes.tir"
    not_tir.write_text("hello = world\n")
    for choice, error in (
        (tmp_path / "missing.tir", InputFileError),
        (not_tir, InputFileError),
        ("michelin", UnknownNameError),
    ):
        with pytest.raises(error) as raised:
            simulate(car, steer, 20.0, 1.0, 0.1, model="nonlinear", tyre=choice)
        message = str(raised.value)
        assert "\n" not in message and ("tyre" in message)


def test_cli_tyre_file(capsys, tmp_path):
    status = main(
        ["cornering", "--tyre-file", str(MF61), "--end-time", "1", "--sample-time", "0.1",
         "--json"]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert status == 0
    data = json.loads(out)
    assert data["tyre"]["file"].endswith("vdlab-example-mf61.tir")
    assert set(data["runs"]) == {"linear", "nonlinear"}
    status = main(["cornering", "--tyre-file", str(tmp_path / "none.tir"), "--end-time", "1"])
    err = capsys.readouterr().err
    assert status == 2 and "--tyre-file" in err and len(err.strip().splitlines()) == 1


def test_bulk_and_sample_by_sample_axle_forces_agree(car):
    from vdlab.cornering.tyre_kernels import FIRST_COEFFICIENT, FRONT, REAR, bulk_axle_force
    from vdlab.tyres.mf_kernels import axle_curve_force

    for name in ("vdlab-example-mf61", "chrono-mf-185-80r14"):
        tyre = load_tir_preset(name)
        tyres = axle_tyres(car, tyre)
        tan_alpha = np.tan(np.radians(np.linspace(-80.0, 80.0, 321)))
        for row, load in ((FRONT, car.static_load_front), (REAR, car.static_load_rear)):
            bulk = bulk_axle_force(tyres.code, tyres.table, row, tan_alpha)
            # the full evaluator of two tyres at half the load, the mirrored one included
            full = tyre.axle(load).lateral_force(np.arctan(tan_alpha))
            kernel = [axle_curve_force(tyres.table, row, FIRST_COEFFICIENT, t) for t in tan_alpha]
            # the same arithmetic in another order: rounding only (1e-9 of the peak)
            scale = np.max(np.abs(full))
            np.testing.assert_allclose(bulk, full, rtol=0, atol=1e-9 * scale)
            np.testing.assert_allclose(kernel, full, rtol=0, atol=1e-9 * scale)


def test_a_file_read_again_is_parsed_again_only_when_its_text_changed(
    car, tmp_path, unshifted_file
):
    path = tmp_path / "edited.tir"
    text = unshifted_file.read_text()
    path.write_text(text)
    first, again = axle_tyres(car, path), axle_tyres(car, str(path))
    assert again.tyre is first.tyre  # same text: the tyre parsed before
    # PKY1 (the cornering stiffness factor, [2] (4.E25)) halved: without shifts the axle's
    # stiffness is 2 (-Kya), proportional to PKY1, so it halves too, at once, although the path and (within a clock tick) the modification time are equal.
    path.write_text(re.sub(r"(?m)^PKY1(\s*)=\s*\S+", r"PKY1\g<1>= -9", text))
    edited = axle_tyres(car, path)
    assert edited.tyre is not first.tyre
    assert edited.vehicle.cornering_stiffness_front == pytest.approx(
        0.5 * first.vehicle.cornering_stiffness_front,
        rel=1e-12,  # rounding only
    )
    path.write_text("not a tyre file\n")
    with pytest.raises(InputFileError, match="^tyre_file"):
        axle_tyres(car, path)
