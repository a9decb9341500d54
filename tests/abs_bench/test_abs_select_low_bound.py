"""The closed-form bound of select-low (vdlab.abs_bench.select_low_bound) against the
simulation: no select-low ECU stops sooner than it, and where locked wheels beat it the
envelope's "not later" allows what select-low costs."""

import dataclasses

import pytest

from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope import EnvelopePoint, evaluate_point
from vdlab.abs_bench.layout import MODULATOR_WHEEL_INDICES, WHEEL_LABELS
from vdlab.abs_bench.rig import run_parameters
from vdlab.abs_bench.select_low_bound import select_low_bound


def _loads(pattern, load):
    if pattern == "left-right":
        return {w: load if w[1] == "l" else 0.5 * load for w in WHEEL_LABELS}
    return {w: load * (0.5 + 0.25 * (int(w[0]) - 1)) for w in WHEEL_LABELS}


def _rig(paper_rig, surface, pattern, load, speed, pressure, select="low"):
    return apply_conditions(
        paper_rig, end_time=60.0, surface=surface, wheel_loads=_loads(pattern, load),
        initial_speed=speed, control_pressure=pressure, select=select, rear_select=select,
    )  # fmt: skip


def test_the_bound_is_twice_the_lighter_wheel_of_each_select_low_pair(paper_rig):
    rig = _rig(paper_rig, "asphalt-dry", "left-right", 4000.0, 14.0, 8e5)
    mu = rig.friction.peak()[1]
    drag = rig.drag_torque / rig.drum_radius  # drag_damping = 0 in the preset
    bound = select_low_bound(rig)
    # left wheels 4000 N, right 2000 N: MC (1l, 2l) and MB (1r, 2r) are equal pairs, MA
    # (3l, 3r) brakes at twice its 2000 N wheel
    assert bound.ideal_force == pytest.approx(mu * 18000.0 + drag, rel=1e-12)
    assert bound.select_force == pytest.approx(mu * 16000.0 + drag, rel=1e-12)
    assert bound.shortest_time == pytest.approx(
        rig.equivalent_mass * 14.0 / bound.select_force, rel=1e-12
    )
    # equal loads, select-high and individual control: select-low costs nothing (the
    # same sum, added in another order: equal to rounding)
    even = apply_conditions(rig, vertical_load=3000.0)
    assert select_low_bound(even).allowance == pytest.approx(1.0, abs=1e-12)
    for select in ("high", "individual"):
        other = _rig(paper_rig, "asphalt-dry", "left-right", 4000.0, 14.0, 8e5, select)
        assert select_low_bound(other).allowance == pytest.approx(1.0, abs=1e-12)


SIMULATED = [
    (surface, pattern, load, speed, pressure)
    for surface in ("asphalt-dry", "mathworks-table", "magic-formula-dry", "drum")
    for pattern in ("left-right", "axle")
    for load, speed, pressure in ((4000.0, 14.0, 8e5), (2500.0, 5.0, 4e5))
]


@pytest.mark.parametrize("surface, pattern, load, speed, pressure", SIMULATED)
def test_no_select_low_stop_beats_the_bound(paper_rig, surface, pattern, load, speed, pressure):
    rig = _rig(paper_rig, surface, pattern, load, speed, pressure)
    bound = select_low_bound(rig)
    run = run_parameters(rig.replace(ecu__enabled=True))
    # the bound holds while each pair's lighter wheel turns; while it is locked its brake
    # passes less than its pressure's torque and the heavier wheel may pass up to its own
    # peak: at most (peak_heavy - peak_light) for as long as the lighter one is locked
    peaks = [c.peak()[1] * w.vertical_load
             for c, w in zip(rig.wheel_frictions(), rig.wheels, strict=True)]  # fmt: skip
    extra = 0.0
    for a, b in MODULATOR_WHEEL_INDICES:
        light, heavy = (a, b) if peaks[a] <= peaks[b] else (b, a)
        extra += (peaks[heavy] - peaks[light]) * run.metrics.wheel(WHEEL_LABELS[light]).locked_time
    impulse = rig.equivalent_mass * rig.initial_speed  # the drums' momentum, stopped
    assert impulse <= bound.select_force * run.metrics.stopping_time + extra


def test_where_locked_wheels_beat_every_select_low_ecu_the_allowance_applies(paper_rig):
    # magic-formula-dry, mu(1)/mu_peak = 0.915: the conventional brake's locked wheels stop
    # the drums sooner than any select-low ECU can (the bound), so "not later" against
    # ABS off alone could not be met by any controller of this layout
    rig = _rig(paper_rig, "magic-formula-dry", "left-right", 1000.0, 25.0, 8e5)
    bound = select_low_bound(rig)
    off = run_parameters(rig.replace(ecu__enabled=False))
    assert off.metrics.stopping_time < bound.shortest_time
    # with the allowance the ECU meets it: it uses its bound as well as locked wheels use
    # the adhesion
    point = EnvelopePoint(x=0.0, y=0.0, **evaluate_point(rig, {}))
    assert point.select_low_allowance == pytest.approx(bound.allowance)
    assert point.meets_not_later


def test_the_allowance_turns_select_low_misses_into_passes_only_for_unequal_pairs(paper_rig):
    # dry asphalt, sides 2:1, 5 m/s, 4 bar: the ECU at 0.80 of its bound stops 2.6
    # tolerances later than ABS off (a miss without the allowance of 1.125)
    rig = _rig(paper_rig, "asphalt-dry", "left-right", 2500.0, 5.0, 4e5)
    point = EnvelopePoint(x=0.0, y=0.0, **evaluate_point(rig, {}))
    assert point.meets_not_later
    assert dataclasses.replace(point, select_low_allowance=1.0).lateness > 1.0
