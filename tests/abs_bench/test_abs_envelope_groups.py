"""The envelope's shortcuts give the points that running each one on its own gives.

:func:`~vdlab.abs_bench.envelope.evaluate_group` evaluates the points of a grid that
differ only in the control pressure together: one pressure sweep bracketed by the
ABS-off runs, no ABS-off run where the ECU stayed out, and the locked slide of an ABS-off
run in closed form. Each shortcut is checked here against the plain way
(:func:`~vdlab.abs_bench.envelope.evaluate_point`, full runs).
"""

import pytest

from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope import (
    ecu_stayed_out,
    evaluate_group,
    evaluate_point,
    locked_slide,
    plan_envelope,
)
from vdlab.abs_bench.rig import run_parameters
from vdlab.abs_bench.utilisation import (
    PRESSURE_TOLERANCE,
    adhesion_coefficient,
    lock_pressure_guess,
)

# 4 bar at 4000 N locks no wheel (the ECU stays out); 6 and 8 bar lock every wheel early
PRESSURES = (4e5, 6e5, 8e5)


@pytest.fixture(scope="module")
def both_ways(paper_rig):
    rigs = [apply_conditions(paper_rig, vertical_load=4000.0, control_pressure=p)
            for p in PRESSURES]  # fmt: skip
    return evaluate_group(rigs), [evaluate_point(rig, {}) for rig in rigs], rigs


def test_the_ecu_on_fields_are_those_of_the_plain_way(both_ways):
    grouped, plain, _ = both_ways
    for fast, slow in zip(grouped, plain, strict=True):
        for key in ("stopping_time_on", "stopping_distance_on", "z_abs", "longest_lock"):
            assert fast[key] == slow[key]  # the same ECU-on run


def test_where_the_ecu_stayed_out_its_run_is_the_abs_off_run(both_ways):
    grouped, plain, rigs = both_ways
    assert ecu_stayed_out(run_parameters(rigs[0]))
    assert not plain[0]["abs_off_locks"]
    # the ECU acts only through its valves: the same physics, to the last bit
    assert grouped[0]["stopping_distance_off"] == plain[0]["stopping_distance_off"]
    assert grouped[0]["stopping_time_off"] == plain[0]["stopping_time_off"]


def test_the_locked_slide_in_closed_form_is_the_simulated_one(both_ways):
    grouped, plain, rigs = both_ways
    for fast, slow in zip(grouped[1:], plain[1:], strict=True):
        assert slow["abs_off_locks"] and fast["abs_off_locks"]
        # constant deceleration once every wheel is locked (drag_damping = 0): the
        # integrator is exact for it; what differs is the last 0.05 m/s, where the
        # simulation regularises the slip of a locked wheel (a few ms at ~1.9 m/s²)
        assert fast["stopping_time_off"] == pytest.approx(slow["stopping_time_off"], abs=0.03)
        # and its distance, under a centimetre of 50 m
        assert fast["stopping_distance_off"] == pytest.approx(
            slow["stopping_distance_off"], abs=0.01
        )


def test_the_bracketed_sweep_finds_the_same_adhesion_coefficient(both_ways):
    grouped, plain, _ = both_ways
    # both bracket the lock pressure (4.8 bar) to 500 Pa: k differs by at most the
    # braking rate's change over that width, about 500 Pa / 4.8 bar of k
    for fast, slow in zip(grouped, plain, strict=True):
        assert fast["k_peak"] == pytest.approx(slow["k_peak"], rel=PRESSURE_TOLERANCE / 4.8e5)


def test_a_locked_slide_that_outlasts_the_run_ends_at_its_end_time(paper_rig):
    # 1000 N per wheel on the drum: the locked drums slow at ~0.5 m/s² and still turn
    # after 6 s; the closed form gives the distance at 6 s
    rig = apply_conditions(paper_rig, vertical_load=1000.0, end_time=6.0, abs_on=False)
    full = run_parameters(rig)
    cut = run_parameters(rig, end_speed=0.8 * rig.initial_speed)
    slide = locked_slide(cut)
    assert full.metrics.stopping_time is None and slide.stopping_time is None
    # the same constant-deceleration slide, integrated exactly by both: equal to rounding
    assert slide.stopping_distance == pytest.approx(full.metrics.stopping_distance, rel=1e-9)


def test_a_grid_over_load_and_pressure_makes_one_group_per_load(paper_rig):
    plan = plan_envelope(paper_rig, ("control_pressure", [2e5, 4e5, 8e5]),
                         ("vertical_load", [2000.0, 4000.0]))  # fmt: skip
    assert plan.groups == ((0, 1, 2), (3, 4, 5))
    plan = plan_envelope(paper_rig, ("initial_speed", [8.0, 12.0]),
                         ("vertical_load", [2000.0, 4000.0]))  # fmt: skip
    assert plan.groups == ((0,), (1,), (2,), (3,))


@pytest.mark.parametrize("load", [1000.0, 5000.0])
def test_the_quasi_static_lock_pressure_is_near_the_swept_one(paper_rig, load):
    rig = apply_conditions(paper_rig, vertical_load=load)
    swept = adhesion_coefficient(rig)[1]
    # the brake torque that holds the tyre at its peak while the wheel slows with the
    # drums, against the sweep's dynamic lock (bracketed to 500 Pa): within 1 % (the
    # guess only saves runs, but a poor one would save none)
    assert lock_pressure_guess(rig) == pytest.approx(swept, rel=0.01)


@pytest.mark.parametrize("load", [1000.0, 4000.0])
def test_a_sweep_whose_runs_end_at_their_lock_finds_the_same_coefficient(paper_rig, load):
    rig = apply_conditions(paper_rig, vertical_load=load)
    whole, short = [], []
    full = adhesion_coefficient(rig, record=whole)
    early = adhesion_coefficient(rig, record=short, end_at_lock=True)
    # the same bisection: a run that locks says so however early it ends, and the rates
    # the sweep keeps are those of runs without a lock, simulated alike to the window
    assert early == full
    assert [s.locks for s in short] == [s.locks for s in whole]
    assert any(s.locks for s in short) and any(not s.locks for s in short)
    for fast, slow in zip(short, whole, strict=True):
        if not slow.locks:
            assert fast.rate == slow.rate
