"""The closed-form bound of vdlab.abs_bench.locked_friction_bound: where a surface's locked
friction is above 0.80 of its peak, the utilisation requirement itself lets ABS on stop
later than locked wheels, and "not later" allows that much."""

import dataclasses
import math

import pytest

from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope import EnvelopePoint, evaluate_point
from vdlab.abs_bench.locked_friction_bound import MINIMUM_EPSILON, locked_friction_allowance
from vdlab.abs_bench.rig import run_parameters
from vdlab.tyres.longitudinal import SURFACE_NAMES, surface


def _magic_formula_locked():
    # D sin(C atan(B s - E (B s - atan(B s)))) at s = 1 with magic-formula-dry's
    # B = 10, C = 1.9, D = 1, E = 0.97; its peak is D = 1
    b, c, d, e = 10.0, 1.9, 1.0, 0.97
    return d * math.sin(c * math.atan(b - e * (b - math.atan(b))))


def test_the_allowance_is_the_closed_form_on_magic_formula_dry(paper_rig):
    rig = apply_conditions(paper_rig, surface="magic-formula-dry", vertical_load=4000.0)
    load = 6 * 4000.0
    drag = rig.drag_torque / rig.drum_radius  # drag_damping = 0 in the preset
    locked = _magic_formula_locked()  # 0.9145
    expected = (locked * load + drag) / (MINIMUM_EPSILON * 1.0 * load + drag)
    # the curve's peak is found numerically (to 1e-9 of D, test_longitudinal_friction)
    assert locked_friction_allowance(rig) == pytest.approx(expected, rel=1e-8)
    assert 1.13 < expected < 1.15


def test_a_flat_curve_gets_the_whole_ratio(paper_rig):
    # ice: mu_locked = mu_peak = 0.05 (no peak to regulate to, not in the envelope's grid)
    rig = apply_conditions(paper_rig, surface="ice", vertical_load=2500.0)
    drag = rig.drag_torque / rig.drum_radius
    expected = (0.05 * 15000.0 + drag) / (MINIMUM_EPSILON * 0.05 * 15000.0 + drag)
    assert locked_friction_allowance(rig) == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize(
    "name", [n for n in SURFACE_NAMES if n not in ("magic-formula-dry", "ice")]
)
def test_every_other_surface_gets_no_allowance(paper_rig, name):
    curve = surface(name)
    # locked friction at most 0.80 of the peak (0.70 at the most: cobblestone-dry and
    # mathworks-table): ABS on must beat locked wheels outright
    assert curve.locked() <= MINIMUM_EPSILON * curve.peak()[1]
    rig = apply_conditions(paper_rig, surface=name, vertical_load=2500.0)
    assert locked_friction_allowance(rig) == 1.0


def test_locked_wheels_beat_a_compliant_abs_there_and_the_allowance_applies(paper_rig):
    # 4000 N, 14 m/s, 8 bar: ABS off locks every wheel and stops sooner than an ABS that
    # meets the requirement only just, M v0 / (0.80 sum(mu_peak F_z) + drag)
    rig = apply_conditions(
        paper_rig, surface="magic-formula-dry", vertical_load=4000.0, initial_speed=14.0,
        control_pressure=8e5, end_time=20.0,
    )  # fmt: skip
    drag = rig.drag_torque / rig.drum_radius
    compliant = rig.equivalent_mass * 14.0 / (MINIMUM_EPSILON * 6 * 4000.0 + drag)
    off = run_parameters(rig.replace(ecu__enabled=False))
    assert off.metrics.first_lock_time is not None
    assert off.metrics.stopping_time < compliant
    point = EnvelopePoint(x=0.0, y=0.0, **evaluate_point(rig, {}))
    assert point.locked_allowance == pytest.approx(locked_friction_allowance(rig))
    assert point.meets_not_later and point.meets_utilisation
    # the ECU's own utilisation there is above locked wheels' 0.915, and it stops sooner
    # than ABS off by itself; at 2500 N, 5 m/s and 4 bar its first cycle costs more than
    # that gains on so short a stop (0.9 s): later than ABS off by itself, not with the
    # allowance
    assert point.epsilon > _magic_formula_locked()
    rig = apply_conditions(rig, vertical_load=2500.0, initial_speed=5.0, control_pressure=4e5)
    short = EnvelopePoint(x=0.0, y=0.0, **evaluate_point(rig, {}))
    assert short.epsilon > _magic_formula_locked() and short.meets_not_later
    assert dataclasses.replace(short, locked_allowance=1.0).lateness > 1.0


def test_the_two_allowances_multiply(paper_rig):
    # magic-formula-dry, sides 2:1 under select-low: a select-low ECU at 0.80 of its bound
    # against locked wheels, F_locked / (0.80 F_select) = (F_locked / 0.80 F_ideal) x
    # (F_ideal / F_select) when the drag is left out
    loads = {w: 1000.0 if w[1] == "l" else 500.0 for w in ("1l", "1r", "2l", "2r", "3l", "3r")}
    rig = apply_conditions(
        paper_rig, surface="magic-formula-dry", wheel_loads=loads, initial_speed=5.0,
        control_pressure=8e5, end_time=20.0,
    )  # fmt: skip
    point = EnvelopePoint(x=0.0, y=0.0, **evaluate_point(rig, {}))
    assert point.select_low_allowance > 1.0 and point.locked_allowance > 1.0
    assert point.allowance == pytest.approx(
        point.select_low_allowance * point.locked_allowance, rel=1e-12
    )
    assert point.meets_not_later
