"""The tyre lab's parameter ranges: stated once, shown in the docs, and working at their bounds.

Values inside the ranges must give finite, physically signed results: |F_y| <= mu F_z (each
bristle's force is limited by mu times its pressure, so the sum is limited by mu F_z), and
without camber F_y has the sign of the slip angle (W&P eq. (7) [1], docs/conventions.md).
"""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from vdlab.errors import ParameterError, WorkBudgetError
from vdlab.tyre_table import (
    PostSection,
    TableRigParameters,
    TyreParameters,
    load_preset,
    ranges,
    read_loads,
    steady_state,
    sweep_table,
    transient_build_up,
)
from vdlab.tyre_table.budgets import MAX_BRISTLE_UPDATES

DOCS = Path(__file__).resolve().parents[2] / "docs" / "tyre.md"
# |F_y| <= mu F_z holds per bristle; summing 200 x 15 floating-point terms can exceed it by
# rounding only, far below 1e-9 relative
ROUNDING = 1e-9


def test_the_docs_show_the_ranges_tables_of_the_code():
    text = DOCS.read_text(encoding="utf-8")
    found = re.search(
        r"<!-- ranges tables:.*?-->\n(.*?)\n<!-- end of ranges tables -->", text, re.DOTALL
    )
    assert found is not None
    assert found.group(1) == ranges.ranges_tables_markdown()


def test_every_range_states_its_reason_and_a_real_interval():
    for entry in ranges.RANGES.values():
        assert len(entry.reason) > 10, entry.name
        assert entry.low < entry.high, entry.name


def sane(forces, tyre, slip, camber=0.0):
    values = [forces.fx, forces.fy, forces.fz, forces.mx, forces.my, forces.mz]
    assert np.all(np.isfinite(values))
    assert abs(forces.fy) <= tyre.friction_coefficient * forces.fz * (1 + ROUNDING)
    if camber == 0.0 and slip != 0.0:
        assert math.copysign(1.0, forces.fy) == math.copysign(1.0, slip)


def end_value(entry, end):
    """The bound itself, or the float next to it inside an open bound."""
    if end == "low":
        return entry.low if entry.low_inclusive else math.nextafter(entry.low, entry.high)
    return entry.high if entry.high_inclusive else math.nextafter(entry.high, entry.low)


def safe_load(tyre):
    # a deflection of 20 % of the radius at most (the load is also refused beyond the radius)
    return float(np.clip(0.2 * tyre.unloaded_radius * tyre.vertical_stiffness, 1.0, 4000.0))


@pytest.mark.parametrize("entry", ranges.TYRE_RANGES, ids=lambda entry: entry.name)
@pytest.mark.parametrize("end", ["low", "high"])
def test_each_tyre_parameter_works_at_both_ends_of_its_range(entry, end):
    tyre = TyreParameters(**{entry.name: end_value(entry, end)})
    for slip in (-0.3, 0.05):
        forces, _ = steady_state(tyre, slip, safe_load(tyre))
        sane(forces, tyre, slip)


@pytest.mark.parametrize("end", ["low", "high"])
def test_all_tyre_parameters_at_one_end_together(end):
    values = {entry.name: end_value(entry, end) for entry in ranges.TYRE_RANGES}
    tyre = TyreParameters(**values)
    for camber in (0.0, ranges.CAMBER.low, ranges.CAMBER.high):
        for slip in (ranges.SLIP_ANGLE.low, 0.01, ranges.SLIP_ANGLE.high):
            forces, _ = steady_state(tyre, slip, safe_load(tyre), camber)
            sane(forces, tyre, slip, camber)


def test_the_finest_patch_at_the_largest_camber_works():
    tyre = load_preset()
    forces, patch = steady_state(tyre, 0.1, 4000.0, ranges.CAMBER.high, elements=10_000, strips=200)
    sane(forces, tyre, 0.1, ranges.CAMBER.high)
    assert patch.geometry.pressure.shape == (200, 10_000)


def test_the_lightest_load_on_the_widest_cambered_tyre_touches_the_table():
    # 1 N on a stiff, wide tyre at 30 deg: the touching wedge is far narrower than the tread,
    # and the strips cover just it (b^2 sin(gamma) / 2 = delta w)
    tyre = TyreParameters(contact_width=1.5, vertical_stiffness=1e7)
    forces, patch = steady_state(tyre, 0.05, 1.0, ranges.CAMBER.high, strips=15)
    sane(forces, tyre, 0.05, ranges.CAMBER.high)
    touching = math.sqrt(2 * 1.0 / 1e7 * 1.5 / math.sin(ranges.CAMBER.high))
    geometry = patch.geometry
    assert geometry.strip_width * geometry.y.size == pytest.approx(touching, rel=1e-12)


def test_the_shortest_and_a_long_travel_run():
    tyre = load_preset()
    contact = 2 * tyre.half_contact_length(4000.0)
    short = transient_build_up(tyre, 0.05, 4000.0, contact)
    long = transient_build_up(tyre, 0.05, 4000.0, 50.0, table_speed=ranges.TABLE_SPEED.low)
    for run in (short, long):
        assert np.all(np.isfinite(run.fy)) and np.all(np.isfinite(run.time))
    # 50 m is about a hundred relaxation lengths: the build-up is complete (to 1e-6 here)
    assert long.fy[-1] == pytest.approx(long.steady.fy, rel=1e-6)


@pytest.mark.parametrize("entry", ranges.RIG_RANGES, ids=lambda entry: entry.name)
@pytest.mark.parametrize("end", ["low", "high"])
def test_each_rig_parameter_works_at_both_ends_of_its_range(entry, end):
    rig = TableRigParameters(**{entry.name: end_value(entry, end)})
    # 10 N pushing up at the contact: within 1 % strain even on the softest post
    readings = read_loads(rig, [[5.0, -5.0, 10.0, 0.1, -0.1, 0.1]], 0.0, 0.0)
    assert np.all(np.isfinite(readings.strains)) and np.all(np.isfinite(readings.voltages))


@pytest.mark.parametrize("end", ["low", "high"])
def test_post_sections_at_both_ends(end):
    width, depth, _ = ranges.SECTION_RANGES
    section = PostSection("solid", getattr(width, end), getattr(depth, end))
    rig = TableRigParameters(section=section)
    readings = read_loads(rig, [[0.0, 0.0, 10.0, 0.0, 0.0, 0.0]], 0.0, 0.0)
    assert np.all(np.isfinite(readings.strains))


@pytest.mark.parametrize(
    "call, fragment",
    [
        (lambda: steady_state(TyreParameters(vertical_stiffness=1e4), 0.0, 4000.0), "radius"),
        (lambda: transient_build_up(load_preset(), 0.05, 4000.0, 0.1), "contact length"),
        (
            lambda: read_loads(
                TableRigParameters(youngs_modulus=1e8), [[0, 0, 1e5, 0, 0, 0]], 0.0, 0.0
            ),
            "strain the post",
        ),
        (lambda: read_loads(load_preset("paper-rig"), [[0, 0, 4000, 0, 0, 0]], 0.06, 0.0), "pin"),
    ],
    ids=["deflection", "travel", "post", "pins"],
)
def test_relations_between_parameters_are_one_line_each(call, fragment):
    with pytest.raises(ParameterError) as caught:
        call()
    assert fragment in str(caught.value) and "\n" not in str(caught.value)


def test_runs_beyond_the_work_budget_are_refused_before_they_start():
    tyre = load_preset()
    with pytest.raises(WorkBudgetError, match=r"^travel: .*shorten travel"):
        transient_build_up(tyre, 0.05, 4000.0, 1000.0, elements=10_000)
    slips = np.radians(np.linspace(-10, 10, 20_001))
    cambers = np.radians(np.linspace(-3, 3, 13))
    with pytest.raises(WorkBudgetError, match="bristle updates"):
        sweep_table(tyre, slips, [4000.0], cambers)
    # the estimate that refused it: 20,001 x 13 points x 15 strips x 200 elements x 11 passes
    assert 20_001 * 13 * 15 * 200 * 11 > MAX_BRISTLE_UPDATES


def test_a_patch_too_large_for_one_point_names_the_patch_not_the_list():
    tyre = load_preset()
    # 1 point x 10,000 strips x 10,000 elements = 1e8 x 1 pass is at the budget; with
    # camber's 11 passes it is over for a single slip angle: the patch is the cause
    with pytest.raises(WorkBudgetError, match=r"^strips: "):
        sweep_table(tyre, np.radians([1.0]), [4000.0], [0.05], strips=10_000, elements=10_000)
    # many points of an ordinary patch: the list is the cause
    with pytest.raises(WorkBudgetError, match=r"^slip_angle: "):
        sweep_table(tyre, np.radians(np.linspace(-10, 10, 20_001)), [4000.0], [0.05])
