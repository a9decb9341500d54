"""The ECU: it stays out while no wheel tends to lock, its reference follows the drum, the
Bosch cycle is recognisable [6], and the fifth-wheel reference is the drum speed."""

import numpy as np
import pytest

from vdlab.abs_bench import simulate
from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.pneumatics import BUILD, HOLD, RELEASE
from vdlab.abs_bench.utilisation import adhesion_utilisation


@pytest.mark.parametrize(
    "conditions",
    [
        # the drum at 4000 N and 4 bar: brake 1.6e-3 * 3.7e5 = 592 N m against a peak tyre
        # torque 0.871 * 4000 * 0.2 = 697 N m, no wheel locks (at 14 and at 8 m/s)
        {"vertical_load": 4000.0, "initial_speed": 14.0, "control_pressure": 4e5},
        {"vertical_load": 4000.0, "initial_speed": 8.0, "control_pressure": 4e5},
        # 25 m/s, 5000 N, 5 bar on the drum: 752 N m against 871 N m, a hard stop
        # (11.3 m/s^2) without a lock
        {"vertical_load": 5000.0, "initial_speed": 25.0, "control_pressure": 5e5},
        # dry asphalt's peak at slip 0.17: a wheel may slip a lot and still grip
        {"vertical_load": 4000.0, "initial_speed": 20.0, "control_pressure": 6e5,
         "surface": "asphalt-dry"},
    ],
)  # fmt: skip
def test_no_intervention_while_no_wheel_tends_to_lock(paper_rig, conditions):
    off = simulate(apply_conditions(paper_rig, abs_on=False, **conditions))
    on = simulate(apply_conditions(paper_rig, abs_on=True, **conditions))
    assert off.metrics.first_lock_time is None
    # the ECU never leaves "build": the two runs are the same run
    assert np.all(on.valve_mode == BUILD)
    np.testing.assert_array_equal(on.vehicle_speed, off.vehicle_speed)


@pytest.mark.parametrize("surface", ["drum", "asphalt-dry", "asphalt-wet", "snow"])
def test_the_reference_follows_the_drum(paper_rig, surface):
    r = simulate(apply_conditions(paper_rig, surface=surface, end_time=60.0))
    # The estimate follows the fastest wheel while one builds pressure: with six equal
    # wheels every one runs near the friction peak, so the estimate can sit below the drum
    # speed by up to the peak's slip (0.12 on the drum, 0.17 on dry asphalt). Measured
    # above 2.5 m/s; bound: the peak slip + 0.03. (The reference limited to 7 m/s² it
    # replaces ran 20-30 % above the drum at 4000 N.) Below, at the end of the stop where
    # the ECU holds instead of building (hold_speed 2 m/s), the estimate follows the
    # re-applied wheels down and sits up to 0.2 below the drum on the drum surface
    # (docs/abs.md).
    moving = r.vehicle_speed > 2.5
    error = np.abs(r.reference_speed[moving] - r.vehicle_speed[moving]) / r.vehicle_speed[moving]
    assert error.max() <= r.parameters.friction.peak()[0] + 0.03


def test_the_fifth_wheel_reference_is_the_drum_speed(paper_rig):
    r = simulate(paper_rig, ecu__reference="fifth-wheel")
    # read at the last ECU cycle: at most one cycle old, i.e. 5 ms of deceleration
    lag = r.reference_speed - r.vehicle_speed
    assert np.all(lag >= -1e-12)
    assert lag.max() <= paper_rig.ecu.cycle_time * 25.0  # 25 m/s^2: the largest slope


def test_the_bosch_cycle_is_recognisable(paper_rig):
    # each cycle: pressure reduction (release), a hold while the wheel re-accelerates,
    # then the re-application (build, then build in small steps: build and hold alternating)
    modes = simulate(paper_rig).valve_mode[:, 0]
    changes = modes[np.concatenate(([True], modes[1:] != modes[:-1]))]
    text = "".join("BHR"[m] for m in changes)
    releases = text.count("R")
    assert releases >= 5
    # a release is followed by a hold (recovery) far more often than by an immediate build
    assert text.count("RH") >= 0.8 * releases
    # the small steps: build-hold alternations between releases
    assert text.count("BHB") >= releases
    assert {BUILD, HOLD, RELEASE} <= set(np.unique(modes))


@pytest.mark.parametrize(
    "conditions",
    [
        # the conditions that showed utilisations of 0.64 and 0.68-0.70 before the
        # reference and the thresholds were reworked
        {"surface": "asphalt-dry", "vertical_load": 3200.0, "initial_speed": 11.0,
         "control_pressure": 8e5},
        {"vertical_load": 4000.0, "initial_speed": 14.0, "control_pressure": 8e5},
        {"vertical_load": 4000.0, "initial_speed": 25.0, "control_pressure": 8e5},
    ],
)  # fmt: skip
def test_utilisation_where_it_used_to_collapse(paper_rig, conditions):
    rig = apply_conditions(paper_rig, **conditions)
    assert adhesion_utilisation(rig).epsilon >= 0.80
    r = simulate(rig)
    # never coasting: once applied, the chambers are not all vented below the push-out
    # pressure for more than 0.1 s while the drums turn faster than 1 m/s
    vented = (r.chamber_pressure < rig.wheels[0].pushout_pressure).all(axis=1)
    applied = np.maximum.accumulate(r.chamber_pressure.max(axis=1)) > 0.5 * 6e5
    vented &= (r.vehicle_speed > 1.0) & applied
    longest = 0.0
    run = 0.0
    for k in range(1, vented.size):
        run = run + (r.time[k] - r.time[k - 1]) if vented[k] and vented[k - 1] else 0.0
        longest = max(longest, run)
    assert longest <= 0.1


def test_the_first_build_up_releases_a_diverging_wheel_and_holds_one_that_grips():
    # the cycle's table (docs/abs.md): from BUILD, a < -a is a hold, unless the wheel
    # diverges (its deceleration growing as past the friction peak): then a release
    from vdlab.abs_bench.ecu_kernels import (
        PHASE_BUILD,
        PHASE_HOLD_DECEL,
        PHASE_RELEASE,
        REQUEST_HOLD,
        REQUEST_RELEASE,
        wheel_logic,
    )

    common = (0, 0, -25.0, 0.05, -20.0, 4.0, 30.0, 0.15, 0.4)
    held = wheel_logic(PHASE_BUILD, *common, False)
    released = wheel_logic(PHASE_BUILD, *common, True)
    assert held[0] == PHASE_HOLD_DECEL and held[3] == REQUEST_HOLD
    assert released[0] == PHASE_RELEASE and released[3] == REQUEST_RELEASE
    # above -a the wheel follows the drums: no decision, diverging or not
    assert wheel_logic(PHASE_BUILD, 0, 0, -15.0, 0.05, -20.0, 4.0, 30.0, 0.15, 0.4, True)[0] == (
        PHASE_BUILD
    )
