"""Conservation, bounds and convergence of the rig model; ABS against the conventional brake."""

import numpy as np
import pytest

from vdlab.abs_bench import simulate
from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.metrics import travelled_distance
from vdlab.tyres.longitudinal import surface


def _energy_mismatch(rig, abs_on, dt):
    e = simulate(rig, ecu__enabled=abs_on, time_step=dt).energies
    drum_loss = e["initial_kinetic_energy_drums"] - e["final_kinetic_energy_drums"]
    wheel_loss = e["initial_kinetic_energy_wheels"] - e["final_kinetic_energy_wheels"]
    drum_error = e["contact_work"] + e["drag_work"] - drum_loss
    wheel_error = e["brake_work"] + e["slip_work"] - wheel_loss - e["contact_work"]
    return drum_error / drum_loss, wheel_error / drum_loss


@pytest.mark.parametrize("abs_on", [False, True])
@pytest.mark.parametrize("dt", [2.5e-4, 1.25e-4])
def test_energy_balance_of_the_drums_and_the_wheels(paper_rig, abs_on, dt):
    # The drums' lost kinetic energy = contact work + drag work; the contact work = brake
    # work + tyre slip work + the wheels' lost kinetic energy. The coupled step uses one
    # force per contact in both the wheel's and the drums' update (and the brake's static
    # torque in a locking step), so the discrete balances close to round-off at any step:
    # measured 2e-12 and 4e-14 of the drums' energy; bound 1e-10.
    drum, wheel = _energy_mismatch(paper_rig, abs_on, dt)
    assert abs(drum) < 1e-10
    assert abs(wheel) < 1e-10


def test_energy_balance_from_the_recorded_series(paper_rig):
    # independent of the kernel's own sums: integrate the recorded forces (1 ms samples)
    r = simulate(paper_rig, ecu__enabled=False)
    power = r.longitudinal_force.sum(axis=1) * r.vehicle_speed
    drag = paper_rig.drag_torque / paper_rig.drum_radius * r.vehicle_speed
    work = np.trapezoid(power + drag, r.time)
    drum_loss = (
        0.5 * paper_rig.equivalent_mass * (r.vehicle_speed[0] ** 2 - r.vehicle_speed[-1] ** 2)
    )
    # trapezoid on 1 ms samples through the fast lock transient: 0.5 % is ample
    assert work == pytest.approx(drum_loss, rel=5e-3)


def test_wheel_never_outruns_the_drum(paper_rig, run_abs_on, run_abs_off):
    # no drive torque: the peripheral speed may exceed the drum speed only by the integration
    # error, one step of deceleration, dt * a_max = 2.5e-4 s * 7 m/s² ~ 2e-3 m/s
    tolerance = paper_rig.time_step * 7.0
    for r in (run_abs_on, run_abs_off):
        excess = r.wheel_speed - r.vehicle_speed[:, None]
        assert excess.max() < tolerance


def test_distance_is_the_integral_of_the_drum_speed(run_abs_on):
    r = run_abs_on
    # trapezoid on the 1 ms samples against the kernel's per-step sum: O(dt_out^2 a') error
    np.testing.assert_allclose(travelled_distance(r.time, r.vehicle_speed), r.distance, atol=2e-3)
    # the stop is placed inside the last step, when the drum moves below 0.01 m/s: at most
    # 0.01 m/s * 0.25 ms = 2.5e-6 m before the last sample
    assert r.metrics.stopping_distance == pytest.approx(r.distance[-1], abs=2.5e-6)


def test_locked_stop_converges_as_the_step_shrinks(paper_rig):
    # smooth trajectory (no ECU): first order, so successive differences of the stopping
    # time halve with the step (ratio 2 +- 25 %); the change from 0.25 to 0.125 ms is 2.9 ms
    # in 11.8 s (2.4e-4 relative, measured; most of it from the lock transient at 0.27 s)
    times = [
        simulate(paper_rig, ecu__enabled=False, time_step=dt).metrics.stopping_time
        for dt in (2.5e-4, 1.25e-4, 6.25e-5)
    ]
    first, second = times[1] - times[0], times[2] - times[1]
    assert first / second == pytest.approx(2.0, rel=0.25)
    assert abs(first) < 3e-4 * times[0]


def test_abs_stop_converges_to_within_the_sampled_ecu_scatter(paper_rig):
    # With the ECU on, a threshold crossing can move by one 5 ms cycle when the step
    # changes, and the cycle pattern after it shifts: the stop converges only to within
    # that scatter, a few per cent (benchmarks/abs_speed.py prints the sequence).
    times = [
        simulate(paper_rig, time_step=dt).metrics.stopping_time for dt in (2.5e-4, 1.25e-4, 6.25e-5)
    ]
    assert max(times) - min(times) < 0.04 * times[-1]


@pytest.mark.parametrize("initial_speed", [8.0, 14.0, 20.0])
@pytest.mark.parametrize("pressure_bar", [3.5, 6.0, 8.0])
@pytest.mark.parametrize("load", [2000.0, 3000.0])
def test_abs_never_stops_later_than_the_conventional_brake(
    paper_rig, initial_speed, pressure_bar, load
):
    conditions = dict(
        initial_speed=initial_speed, control_pressure=pressure_bar * 1e5, vertical_load=load,
        end_time=40.0,
    )  # fmt: skip
    on = simulate(apply_conditions(paper_rig, abs_on=True, **conditions)).metrics
    off = simulate(apply_conditions(paper_rig, abs_on=False, **conditions)).metrics
    assert on.stopped and off.stopped
    # "stop later on the drum surface": the distance. Where the conventional brake locks no
    # wheel (low pressure, high load) both runs brake alike and the ECU may only step in at
    # walking speed, costing millimetres: 0.5 % of slack covers that.
    assert on.stopping_distance <= 1.005 * off.stopping_distance
    if off.first_lock_time is not None and off.first_lock_time < 1.0:
        # the conventional brake locks early: then ABS must win in time as well
        assert on.stopping_time < off.stopping_time


@pytest.mark.parametrize("select", ["low", "high", "individual"])
def test_no_wheel_stays_locked_with_abs_on(paper_rig, select):
    # unequal loads, as the strut nuts may set them: the light wheels are the first to lock
    loads = {"1l": 1800.0, "2r": 3200.0, "3l": 2200.0}
    rig = apply_conditions(paper_rig, abs_on=True, wheel_loads=loads, select=select)
    r = simulate(rig)
    active = r.reference_speed > rig.ecu.cutout_speed
    locked = (r.slip >= rig.lock_slip) & active[:, None]
    fraction = locked.sum(axis=0) / active.sum()
    if select == "high":
        # select-high follows the better wheel of MB and MC: the light 1l may lock for a
        # good part of the stop (the handbook [6]: "the other wheel may lock"), the rear one
        # not
        assert fraction[4] < 0.1
    else:
        assert np.all(fraction < 0.1)


def _select_runs(rig, surface, select_low_slip_limit=None):
    # MC serves 1l and 2l; 1l is light (1500 N against 2500 N)
    if select_low_slip_limit is not None:
        rig = rig.replace(ecu__select_low_slip_limit=select_low_slip_limit)
    return {
        select: simulate(
            apply_conditions(
                rig, abs_on=True, wheel_loads={"1l": 1500.0}, select=select, surface=surface
            )
        ).metrics
        for select in ("low", "high", "individual")
    }


def test_select_high_lets_the_light_wheel_lock_and_shortens_the_stop_on_asphalt(paper_rig):
    # [6]: select-low is governed by the wheel that locks first (longer
    # stop); select-high by the better-gripping wheel (shorter stop, the other may lock).
    runs = _select_runs(paper_rig, "asphalt-dry")
    assert runs["high"].wheel("1l").locked_time > 10 * runs["low"].wheel("1l").locked_time
    assert runs["high"].stopping_distance < runs["low"].stopping_distance
    # wheel-by-wheel control uses both wheels fully: no longer than either
    assert runs["individual"].stopping_distance <= runs["high"].stopping_distance


def _ideal_pair_forces(friction, light, heavy):
    """Braking forces of a select-low and a select-high pair of equal brakes on wheels of
    loads ``light`` < ``heavy`` [N], each wheel at its peak or locked: select-low holds both
    at the torque the light wheel's peak allows, select-high holds the heavy wheel at its
    peak and lets the light one lock."""
    mu_peak = friction.peak()[1]
    return 2.0 * mu_peak * light, mu_peak * heavy + friction.locked() * light


def test_select_high_gains_less_on_the_drum_where_a_locked_wheel_has_little_friction(paper_rig):
    # On the calibrated drum surface mu(1)/mu_max = 0.15/0.871: ideally the locked light
    # wheel loses more than the heavy one gains (pair forces 2612 N against 2402 N with
    # select-low ahead), while on dry asphalt (0.76/1.17) select-high is ahead (4065 N against
    # 3510 N). The ECU's select-low cycles on the light wheel (38 cycles against 16), which
    # costs it about that margin on the drum, so the simulated stops come out within 2 % of
    # each other there; what the physics fixes is that select-high gains clearly less on the
    # drum than on asphalt.
    low_drum, high_drum = _ideal_pair_forces(surface("drum"), 1500.0, 2500.0)
    low_asphalt, high_asphalt = _ideal_pair_forces(surface("asphalt-dry"), 1500.0, 2500.0)
    assert high_drum < low_drum and high_asphalt > low_asphalt
    drum = _select_runs(paper_rig, "drum", select_low_slip_limit=0.0)
    asphalt = _select_runs(paper_rig, "asphalt-dry", select_low_slip_limit=0.0)
    assert drum["high"].wheel("1l").locked_time > 10 * drum["low"].wheel("1l").locked_time
    gain_drum = drum["high"].stopping_distance / drum["low"].stopping_distance
    gain_asphalt = asphalt["high"].stopping_distance / asphalt["low"].stopping_distance
    # measured 0.985 against 0.961: more than half of asphalt's gain is lost on the drum
    assert 1.0 - gain_drum < 0.5 * (1.0 - gain_asphalt)
    assert drum["individual"].stopping_distance < drum["low"].stopping_distance


def test_vertical_load_changes_the_locked_stop_as_friction_predicts(paper_rig):
    # locked wheels: deceleration ~ mu(1) * sum(Fz) / M, so doubling the loads about halves the
    # locked-stop time (drag and the lock transient make it not exact: 10 %)
    base = simulate(apply_conditions(paper_rig, abs_on=False, vertical_load=2000.0)).metrics
    double = simulate(apply_conditions(paper_rig, abs_on=False, vertical_load=4000.0)).metrics
    assert base.stopping_time / double.stopping_time == pytest.approx(2.0, rel=0.1)


def test_locked_stop_matches_the_constant_deceleration_closed_form(paper_rig):
    # ABS off, wheels locked from ~0.27 s: d = (mu(1) * 6 Fz + T_drag / R_d) / M
    r = simulate(paper_rig, ecu__enabled=False)
    mu_locked = paper_rig.friction.locked()
    d = (mu_locked * 6 * 2500.0 + paper_rig.drag_torque / paper_rig.drum_radius) / 2000.0
    # MFDD is measured between 0.8 v0 and 0.1 v0, all of it with the wheels locked
    assert r.metrics.mean_fully_developed_deceleration == pytest.approx(d, rel=2e-3)
