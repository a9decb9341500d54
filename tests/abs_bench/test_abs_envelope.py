"""The rig's envelope: ABS against the conventional brake over a reduced grid.

``benchmarks/abs_envelope.py`` runs the whole grid (every surface with μ_peak > μ_locked,
1000-5000 N, 5-25 m/s, 2-8 bar, the select modes, uneven loads) and prints its worst
points; here a reduced grid keeps the three requirements of
:mod:`vdlab.abs_bench.envelope` from regressing, and the conditions that still favour
locked wheels are checked for the reason docs/abs.md gives.
"""

import dataclasses
import itertools

import pytest

from vdlab.abs_bench import envelope
from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope import (
    HEAT_MAP_TIME_STEP,
    EnvelopePoint,
    evaluate_point,
    plan_envelope,
)
from vdlab.abs_bench.layout import WHEEL_LABELS

GRID_SURFACES = ("drum", "asphalt-dry", "asphalt-wet", "snow", "concrete-dry", "cobblestone-wet")
GRID = list(itertools.product(GRID_SURFACES, (1500.0, 4000.0), (10.0, 20.0), (4e5, 8e5)))
_CACHE: dict = {}


def _point(rig, **conditions):
    point_rig = apply_conditions(rig, end_time=200.0, **conditions)
    return EnvelopePoint(x=0.0, y=0.0, **evaluate_point(point_rig, _CACHE))


@pytest.mark.parametrize("surface, load, speed, pressure", GRID)
def test_the_requirements_hold_with_equal_loads(paper_rig, surface, load, speed, pressure):
    point = _point(paper_rig, surface=surface, vertical_load=load, initial_speed=speed,
                   control_pressure=pressure)  # fmt: skip
    # not later than the conventional brake: within one ECU cycle or 1 %
    assert point.meets_not_later, point.lateness
    # R13 utilisation where the conventional brake locks a wheel (0.80, R13 asks 0.75)
    if point.abs_off_locks:
        assert point.epsilon >= 0.80
    # no wheel locked for more than 0.1 s above the cut-out speed
    assert point.longest_lock <= 0.1


# the points where the first build-up used to hold a wheel past its peak at a pressure
# above the lock pressure (docs/abs.md, the envelope's misses): drum, equal loads, 5 m/s
# (epsilon 0.52-0.74, locks of 0.101-0.108 s), 5000 N at 15 m/s and 6 bar (epsilon 0.695)
FIRST_CYCLE_POINTS = [
    (5000.0, 5.0, 8e5),
    (4000.0, 5.0, 6e5),
    (2500.0, 5.0, 4e5),
    (5000.0, 15.0, 6e5),
]


@pytest.mark.parametrize("load, speed, pressure", FIRST_CYCLE_POINTS)
def test_the_first_cycle_releases_a_diverging_wheel_in_time(paper_rig, load, speed, pressure):
    point = _point(paper_rig, surface="drum", vertical_load=load, initial_speed=speed,
                   control_pressure=pressure)  # fmt: skip
    assert point.abs_off_locks and point.epsilon >= 0.80
    assert point.meets_not_later and point.longest_lock <= 0.1


def test_select_high_with_the_front_axle_light_on_cobblestone_is_not_later(paper_rig):
    # was 4.2 tolerances later than ABS off (axle 2:1, select-high, 5000 N, 5 m/s, 8 bar)
    loads = {w: 5000.0 * (0.5 + 0.25 * (int(w[0]) - 1)) for w in WHEEL_LABELS}
    point = _point(paper_rig, surface="cobblestone-dry", wheel_loads=loads, initial_speed=5.0,
                   control_pressure=8e5, select="high", rear_select="high")  # fmt: skip
    assert point.meets_not_later and point.meets_no_lock


@pytest.mark.parametrize("surface", ["drum", "asphalt-dry", "snow"])
@pytest.mark.parametrize("pattern", ["left-right", "axle"])
def test_the_requirements_hold_with_uneven_loads_and_wheel_by_wheel_control(
    paper_rig, surface, pattern
):
    # 2:1 between the sides, or from the front axle to the rear; each wheel governed on
    # its own (the 6S/6M variant), as the rear axle's pair is
    if pattern == "left-right":
        loads = {w: 4000.0 if w[1] == "l" else 2000.0 for w in WHEEL_LABELS}
    else:
        loads = {w: 2000.0 * (1 + 0.5 * (int(w[0]) - 1)) for w in WHEEL_LABELS}
    point = _point(paper_rig, surface=surface, wheel_loads=loads, initial_speed=14.0,
                   control_pressure=8e5, select="individual", rear_select="individual")  # fmt: skip
    assert point.meets_not_later and point.meets_no_lock
    assert point.abs_off_locks and point.epsilon >= 0.80


def test_select_high_lets_the_weaker_wheel_lock_and_the_rule_counts_the_governing_one(paper_rig):
    loads = {w: 4000.0 if w[1] == "l" else 2000.0 for w in WHEEL_LABELS}
    rig = apply_conditions(paper_rig, wheel_loads=loads, rear_select="high", surface="asphalt-dry")
    point = _point(rig)
    assert point.meets_no_lock  # the governing (left, heavier) rear wheel does not lock
    from vdlab.abs_bench import simulate

    # ... while the light rear wheel does, for most of the stop
    assert simulate(rig).metrics.wheel("3r").locked_time > 0.5


def test_a_surface_whose_locked_friction_is_near_its_peak_favours_locked_wheels(paper_rig):
    # magic-formula-dry: mu(1) / mu_peak = 0.915. With the wheels locked the drums are
    # braked at 0.915 of the best rate from the first tenth of a second; the ABS reaches
    # about 0.95 of it, but from 5 m/s its first cycle (the release that keeps the wheels
    # turning) is a large part of the stop and costs more than it gains back: it stops a
    # little later (from 10 m/s on it catches up, within the tolerance). The utilisation
    # requirement (0.80) itself allows that: "not later" compares with ABS off times
    # (0.915 F + drag) / (0.80 F + drag) there (vdlab.abs_bench.locked_friction_bound).
    common = dict(surface="magic-formula-dry", vertical_load=4000.0, control_pressure=8e5)
    slow = _point(paper_rig, initial_speed=5.0, **common)
    faster = _point(paper_rig, initial_speed=10.0, **common)
    rig = apply_conditions(paper_rig, **common)
    ratio = rig.friction.locked() / rig.friction.peak()[1]
    assert ratio > 0.9
    assert slow.epsilon > ratio  # better than a locked wheel while it cycles ...
    # ... later overall from 5 m/s than ABS off alone,
    assert dataclasses.replace(slow, locked_allowance=1.0).lateness > 1.0
    assert slow.stopping_distance_on < 1.05 * slow.stopping_distance_off  # by under 5 %
    assert slow.locked_allowance > 1.1 and slow.meets_not_later  # within the allowance
    assert faster.meets_not_later


def test_select_low_across_uneven_loads_costs_distance_where_locked_friction_is_high(paper_rig):
    # A pair with loads F and F/2 under select-low brakes both wheels at the light one's
    # limit: about 2 eps mu_peak F/2 against mu_peak F/2 (the heavy wheel, unlocked) +
    # mu(1) F/2 (the light one, locked) without ABS; ABS loses when mu(1)/mu_peak > 2 eps - 1,
    # about 0.8. On dry asphalt (mu(1)/mu_peak = 0.65) it still wins; with individual
    # control it wins on both.
    loads = {w: 4000.0 if w[1] == "l" else 2000.0 for w in WHEEL_LABELS}
    common = dict(wheel_loads=loads, initial_speed=14.0, control_pressure=4e5)
    asphalt = _point(paper_rig, surface="asphalt-dry", rear_select="low", **common)
    assert asphalt.meets_not_later
    individual = _point(paper_rig, surface="magic-formula-dry", rear_select="individual",
                        **common)  # fmt: skip
    low = _point(paper_rig, surface="magic-formula-dry", rear_select="low", **common)
    assert individual.stopping_distance_on < low.stopping_distance_on
    assert low.stopping_distance_on > low.stopping_distance_off


def test_an_envelope_over_two_inputs(paper_rig):
    result = envelope(
        paper_rig, ("vertical_load", [2000.0, 4000.0]), ("control_pressure", [4e5, 8e5])
    )
    assert result.grid("stopping_distance_on").shape == (2, 2)
    # 4 bar at 4000 N locks no wheel (592 N m < 697 N m): the ECU stays out, the runs agree
    quiet = result.points[1]
    assert not quiet.abs_off_locks
    assert quiet.stopping_distance_on == pytest.approx(quiet.stopping_distance_off, rel=1e-12)
    # 8 bar locks: ABS saves distance
    assert result.points[3].distance_gain > 0.3
    worst = result.worst()
    assert worst["lateness"][0] <= 1.0 and worst["longest_lock"][0] <= 0.1


def test_the_preview_step_coarsens_every_point_only_where_the_rig_allows_it(paper_rig):
    axes = (("vertical_load", [2000.0, 4000.0]), ("control_pressure", [4e5, 8e5]))
    plan = plan_envelope(paper_rig, *axes, preview_time_step=HEAT_MAP_TIME_STEP)
    assert {rig.time_step for rig in plan.rigs} == {HEAT_MAP_TIME_STEP}
    assert {rig.ecu.cycle_time for rig in plan.rigs} == {paper_rig.ecu.cycle_time}
    # a 2.5 ms ECU cycle is no multiple of 1 ms: the rig's own step stays
    odd = paper_rig.replace(ecu__cycle_time=2.5e-3, output_step=2.5e-4)
    plan = plan_envelope(odd, *axes, preview_time_step=HEAT_MAP_TIME_STEP)
    assert {rig.time_step for rig in plan.rigs} == {paper_rig.time_step}
    # a step finer than the rig's is no preview
    plan = plan_envelope(paper_rig, *axes, preview_time_step=1e-4)
    assert {rig.time_step for rig in plan.rigs} == {paper_rig.time_step}
