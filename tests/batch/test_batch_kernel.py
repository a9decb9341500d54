"""The batched non-linear cornering kernel against the single-run model, vehicle by vehicle,
and its use by sweeps (rows sharing a steer law and the output grid)."""

import math

import pytest

from vdlab import sweep
from vdlab.cornering import SineSteer, StepSteer, batch_run, load_preset, simulate
from vdlab.cornering.batch_run import batchable, simulate_many, substeps_for

YAW_RATE_TOLERANCE = 1e-8
"""[rad/s]: the accuracy the single run is held to against a tight reference
(``docs/cornering.md``); two methods within it of the same solution agree to 2e-8 at
worst, and the cases here are well inside (measured below 1e-9)."""

LATERAL_VELOCITY_TOLERANCE = 5e-8
"""[m/s]: for the oversteer car sliding at 10 m/s sideways the single run itself is
1.8e-8 m/s off a reference at rtol = atol = 1e-13 (the batched run 1e-10): measured."""

POSITION_TOLERANCE = 1e-6
"""[m]: X and Y integrate the heading over ~100 m; 1e-8 rad/s in r is ~1e-7 m there."""

BASE = load_preset("passenger-car")

VEHICLES = [
    (BASE, 20.0),
    (BASE.replace(mass=1.3 * BASE.mass, yaw_inertia=1.3 * BASE.yaw_inertia), 12.0),
    (BASE.replace(cornering_stiffness_front=0.8 * BASE.cornering_stiffness_front,
                  cornering_stiffness_rear=1.2 * BASE.cornering_stiffness_rear), 31.0),
    (load_preset("oversteer-car"), 25.0),
    (BASE, 4.0),  # slow: the fastest eigenvalue (~C/(m V)) sets the sub-steps
]  # fmt: skip
"""(vehicle, speed [m/s]): different masses, stiffnesses and speeds, under- and oversteer."""

END_TIME = 4.0


def _compare(batched, single):
    final, expected = batched.final, single.final
    assert abs(final["yaw_rate"] - expected["yaw_rate"]) <= YAW_RATE_TOLERANCE
    assert abs(final["lateral_velocity"] - expected["lateral_velocity"]) <= (
        LATERAL_VELOCITY_TOLERANCE
    )
    for name in ("x", "y"):
        assert abs(final[name] - expected[name]) <= POSITION_TOLERANCE, name
    # The peak over the same samples of nearly the same a_y: relative 1e-7 (a_y ~ C/m * slip).
    assert math.isclose(batched.max_lateral_acceleration, single.max_lateral_acceleration,
                        rel_tol=1e-7)  # fmt: skip
    # The other columns of the last sample come from the state by the same code.
    for name in ("lateral_force_front", "slip_angle_rear", "steer_angle", "time"):
        assert math.isclose(final[name], expected[name], rel_tol=1e-6, abs_tol=1e-9), name


@pytest.mark.parametrize(
    "steers",
    [
        [StepSteer(amplitude) for amplitude in (0.035, 0.01, 0.05, 0.02, 0.03)],
        [SineSteer(amplitude, 0.5) for amplitude in (0.035, 0.01, 0.04, 0.02, 0.03)],
    ],
    ids=["step", "sine"],
)
def test_each_vehicle_matches_its_single_run(steers):
    vehicles = [vehicle for vehicle, _ in VEHICLES]
    speeds = [speed for _, speed in VEHICLES]
    results = simulate_many(vehicles, steers, speeds, END_TIME, 0.001)
    for result, vehicle, steer, speed in zip(results, vehicles, steers, speeds, strict=True):
        assert result is not None
        assert "Runge-Kutta-4" in result.message and result.status == 0
        _compare(result, simulate(vehicle, steer, speed, END_TIME, 0.001))


def test_a_coarse_output_grid_takes_sub_steps_and_stays_as_accurate():
    vehicles = [vehicle for vehicle, _ in VEHICLES]
    speeds = [speed for _, speed in VEHICLES]
    steers = [StepSteer(0.03)] * len(vehicles)
    assert substeps_for(vehicles, steers, speeds, 0.05) > 1
    results = simulate_many(vehicles, steers, speeds, END_TIME, 0.05)
    for result, vehicle, speed in zip(results, vehicles, speeds, strict=True):
        _compare(result, simulate(vehicle, StepSteer(0.03), speed, END_TIME, 0.05))


def test_what_the_kernel_covers():
    assert batchable(StepSteer(0.01), "dugoff", 10.0, 0.001)
    assert batchable(SineSteer(0.01, 1.0), "dugoff", 10.0, 0.001)
    assert not batchable(StepSteer(0.01), "fiala", 10.0, 0.001)  # other tyres: single runs
    assert not batchable(StepSteer(0.01), "dugoff", 10.0, 0.003)  # a shorter last interval


@pytest.fixture(scope="module")
def rows():
    """Eight rows (a batched group) of different speeds, masses and steers, one grid."""
    return [
        {"speed": speed, "mass": mass, "steer-deg": steer, "end-time": 2.0}
        for speed, mass, steer in zip(
            (12, 18, 24, 30, 14, 20, 26, 33), (1400, 1500, 1610, 1700) * 2,
            (0.5, 1, 1.5, 2, 2.5, 3, 1.2, 0.8), strict=True,
        )
    ]  # fmt: skip


@pytest.fixture(scope="module")
def single_table(rows):
    return sweep("cornering", rows, batched=False)


def test_a_sweep_runs_a_group_in_the_kernel_and_agrees_with_single_runs(rows, single_table):
    table = sweep("cornering", rows)
    assert table["error"].isna().all()
    assert table["runs.nonlinear.message"].str.contains("batched").all()
    assert not single_table["runs.nonlinear.message"].str.contains("batched").any()
    differences = (table["runs.nonlinear.final.yaw_rate"]
                   - single_table["runs.nonlinear.final.yaw_rate"]).abs()  # fmt: skip
    assert differences.max() <= YAW_RATE_TOLERANCE
    # Everything but the non-linear run is computed as the command computes it.
    for column in table.columns:
        if column.startswith("runs.nonlinear") or column.startswith("warnings"):
            continue
        assert table[column].equals(single_table[column]), column


def test_rows_the_kernel_does_not_cover_run_alone_and_equal_their_command(
    rows, single_table, monkeypatch
):
    monkeypatch.setattr(batch_run, "MAX_HEADING_INCREMENT", 0.0)  # no run qualifies
    table = sweep("cornering", rows)
    assert table.equals(single_table)


def test_the_batch_command_groups_rows_unless_told_single_runs(tmp_path):
    import pandas as pd

    from vdlab.cli.main import main

    source = tmp_path / "rows.csv"
    source.write_text("speed,steer-deg,end-time\n"
                      + "".join(f"{12 + 2 * i},1.5,0.5\n" for i in range(8)))  # fmt: skip
    for flags, batched in (([], True), (["--single-runs"], False)):
        output = tmp_path / f"out{len(flags)}.csv"
        assert main(["batch", str(source), "--lab", "cornering", "--output", str(output),
                     "--quiet", *flags]) == 0  # fmt: skip
        messages = pd.read_csv(output)["runs.nonlinear.message"]
        assert messages.str.contains("batched").all() == batched
