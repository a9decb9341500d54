"""Property tests of the tyre lab's API: any input gives a sane result or one input error.

For any floats (NaN, infinities, subnormals, huge values), any integers and any strings the
outcome is either a result that passes the sanity checks — finite; |F_y| <= mu F_z (each
bristle's force is bounded by mu times its pressure); without camber F_y has the sign of the
slip angle (docs/conventions.md); a noiseless forward-inverse round trip returns the loads —
or a :class:`~vdlab.errors.VdlabInputError` whose message is one line. Never another
exception, never a hang (each example runs under the profile's deadline; the transient, up
to its work budget of a few seconds, under a longer one).
"""

import math
from datetime import timedelta

import numpy as np
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from vdlab.errors import VdlabInputError
from vdlab.io.toml_files import parse_toml
from vdlab.tyre_table import (
    TableRigParameters,
    TyreCurveData,
    TyreParameters,
    fit_tyre_curves,
    load_preset,
    ranges,
    read_calibration_cases,
    read_loads,
    read_readings,
    read_tyre_curve,
    reconstruct,
    run_table,
    transient_build_up,
    tyre_from_dict,
)

EXAMPLES = max(20, settings.default.max_examples // 2)
"""Examples per property (50 under the ci profile, 1000 under thorough)."""

TYRE_FIELDS = [entry.name for entry in ranges.TYRE_RANGES]
RIG_FIELDS = [entry.name for entry in ranges.RIG_RANGES]
# summing thousands of bristle forces, each within its limit, can exceed mu F_z by rounding
ROUNDING = 1e-9


def anything_float():
    """Any float at all, or one inside a range (so that results are reached too)."""
    return st.one_of(
        st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True),
        st.sampled_from([0.0, -0.0, 5e-324, 1e-300, 1e308, -1e308, math.nan, math.inf]),
    )


def mostly(good, bad):
    """``good`` nine times in ten, else ``bad`` (duplicates in ``one_of`` do not weigh)."""
    return st.tuples(st.integers(0, 9), good, bad).map(lambda t: t[1] if t[0] else t[2])


def in_or_out(entry, low=None, high=None):
    """Mostly values inside ``entry``'s range (or its part [low, high]), sometimes anything."""
    low = entry.low if low is None else low
    high = entry.high if high is None else high
    inside = st.floats(low, high, allow_nan=False, exclude_max=not entry.high_inclusive)
    return mostly(inside, anything_float())


def some_fields(names):
    """A few of the parameter fields, each mostly inside its range."""
    return st.dictionaries(
        st.sampled_from(names), st.just(None), max_size=3
    ).flatmap(lambda chosen: st.fixed_dictionaries(
        {name: in_or_out(ranges.RANGES[name]) for name in chosen}))  # fmt: skip


def one_line(error: VdlabInputError) -> None:
    message = str(error)
    assert message and "\n" not in message
    event(f"refused: {type(error).__name__} {error.parameter}")


def check_forces(forces, tyre, slip, camber):
    values = [forces.fx, forces.fy, forces.fz, forces.mx, forces.my]
    assert np.all(np.isfinite(values))
    assert forces.fz > 0.0
    assert abs(forces.fy) <= tyre.friction_coefficient * forces.fz * (1 + ROUNDING)
    if forces.mz is not None:
        assert math.isfinite(forces.mz)
    if camber == 0.0 and slip != 0.0 and forces.fy != 0.0:
        assert math.copysign(1.0, forces.fy) == math.copysign(1.0, slip)


@settings(max_examples=EXAMPLES, suppress_health_check=[HealthCheck.too_slow])
@given(
    fields=some_fields(TYRE_FIELDS),
    slip=in_or_out(ranges.SLIP_ANGLE),
    load=mostly(in_or_out(ranges.LOAD, 1.0, 8000.0), in_or_out(ranges.LOAD)),
    camber=st.one_of(st.just(0.0), in_or_out(ranges.CAMBER)),
    model=mostly(
        st.sampled_from(["brush", "dugoff", "magic-formula", "magic_formula"]), st.text(max_size=8)
    ),  # fmt: skip
    elements=mostly(st.integers(10, 400), st.integers()),
    strips=mostly(st.one_of(st.none(), st.integers(1, 30)), st.integers()),
)
def test_a_steady_run_is_sane_or_one_input_error(fields, slip, load, camber, model, elements,
                                                 strips):  # fmt: skip
    try:
        tyre = TyreParameters(**fields)
        run = run_table(tyre, slip, load, camber, model, None, 0.1, elements, strips)
    except VdlabInputError as error:
        one_line(error)
        return
    event("result")
    check_forces(run.forces, tyre, run.slip_angle, run.camber)


@settings(max_examples=EXAMPLES // 2, deadline=timedelta(seconds=30),
          suppress_health_check=[HealthCheck.too_slow])  # fmt: skip
@given(
    slip=in_or_out(ranges.SLIP_ANGLE),
    travel=mostly(in_or_out(ranges.TRAVEL, 0.2, 20.0), in_or_out(ranges.TRAVEL)),
    speed=in_or_out(ranges.TABLE_SPEED),
    camber=st.one_of(st.just(0.0), in_or_out(ranges.CAMBER)),
    elements=mostly(st.integers(10, 300), st.integers()),
    stiffness=st.one_of(st.none(), in_or_out(ranges.RANGES["carcass_lateral_stiffness"])),
)
def test_a_transient_run_is_sane_or_one_input_error(slip, travel, speed, camber, elements,
                                                    stiffness):  # fmt: skip
    try:
        tyre = load_preset().replace(carcass_lateral_stiffness=stiffness)
        run = transient_build_up(tyre, slip, 4000.0, travel, camber, speed, elements)
    except VdlabInputError as error:
        one_line(error)
        return
    event("result")
    columns = [run.travel, run.time, run.fx, run.fy, run.mz, run.carcass_deflection]
    assert all(np.all(np.isfinite(column)) for column in columns)
    assert np.all(np.abs(run.fy) <= tyre.friction_coefficient * 4000.0 * (1 + ROUNDING))
    assert np.all(np.diff(run.travel) > 0.0)


@settings(max_examples=EXAMPLES, suppress_health_check=[HealthCheck.too_slow])
@given(
    fields=some_fields(RIG_FIELDS),
    # mostly loads a table rig sees (a post strained beyond 1 % is refused), rows of anything
    loads=st.lists(
        mostly(
            st.tuples(
                st.floats(-5e3, 5e3),
                st.floats(-5e3, 5e3),
                st.floats(1.0, 8e3),
                *(st.floats(-500.0, 500.0),) * 3,
            ),
            st.tuples(*(anything_float(),) * 6),
        ),
        min_size=1,
        max_size=4,
    ),  # fmt: skip
    pin=st.integers(-40, 40),
    camber_pin=st.integers(-12, 12),
)
def test_the_gauge_chain_round_trips_or_refuses(fields, loads, pin, camber_pin):
    try:
        rig = TableRigParameters(**fields)
        slip = pin * rig.slip_pin_spacing
        camber = camber_pin * rig.camber_pin_spacing
        readings = read_loads(rig, loads, slip, camber)
        back = reconstruct(rig, readings.strains, readings.slip_angle, readings.camber)
    except VdlabInputError as error:
        one_line(error)
        return
    event("result")
    assert np.all(np.isfinite(readings.strains)) and np.all(np.isfinite(readings.voltages))
    # noiseless: the inverse returns the loads; the error is rounding amplified by the
    # matrix's condition number (1.4 for the preset, below 1e6 for any rig in range), relative
    # to the largest load component
    scale = np.max(np.abs(readings.section_loads)) + np.max(np.abs(readings.contact_loads))
    error = np.max(np.abs(back.contact_loads - readings.contact_loads))
    assert error <= 1e-6 * scale * max(back.condition_number, 1.0)


@settings(max_examples=EXAMPLES, suppress_health_check=[HealthCheck.too_slow])
@given(
    points=st.lists(st.tuples(anything_float(), anything_float()), min_size=0, max_size=30),
    curve=st.sampled_from([True, True, True, False]),
    models=st.sampled_from([["brush"], ["dugoff"], ["magic-formula"], ["brush", "dugoff"]]),
    load=mostly(in_or_out(ranges.LOAD, 1e3, 8e3), st.one_of(st.none(), in_or_out(ranges.LOAD))),
)
def test_a_fit_is_finite_or_one_input_error(points, curve, models, load):
    if curve:  # a real tyre curve with the random points as noise on it
        slip = np.radians(np.linspace(-12, 12, max(len(points), 1)))
        noise = np.array([p[1] for p in points] or [0.0])
        fy = 3500.0 * np.tanh(8 * slip) + np.nan_to_num(noise, posinf=1e9, neginf=-1e9) % 300.0
    else:
        slip = np.array([p[0] for p in points])
        fy = np.array([p[1] for p in points])
    try:
        report = fit_tyre_curves(TyreCurveData(slip, fy), models, load)
    except VdlabInputError as error:
        one_line(error)
        return
    event("result")
    for fit in report.fits:
        values = [*fit.parameters.values(), *fit.uncertainties.values(), fit.fy_rms]
        assert np.all(np.isfinite(values)) and fit.cornering_stiffness > 0.0


@settings(max_examples=EXAMPLES, suppress_health_check=[HealthCheck.too_slow])
@given(text=st.text(max_size=300), header=st.sampled_from(["", "tyre", "readings", "cases"]))
def test_any_text_as_a_data_or_tyre_file_is_read_or_refused_in_one_line(text, header):
    prefix = {
        "": "",
        "tyre": "slip_angle_deg,fy,mz,load\n",
        "readings": "slip_angle,camber," + ",".join(
            f"{f}_{a}" for f in ("front", "right", "rear", "left") for a in (0, 45, 90)) + "\n",
        "cases": "fx,fy,fz,x,y,z\n",
    }[header]  # fmt: skip
    for reader in (read_tyre_curve, read_readings, read_calibration_cases):
        try:
            reader(text=prefix + text)
        except VdlabInputError as error:
            one_line(error)
    try:
        tyre_from_dict(
            parse_toml('kind = "tyre"\nbase = "passenger-tyre"\n' + text), "tyre_file = 'x.toml'"
        )
    except VdlabInputError as error:
        one_line(error)


@given(name=st.text(max_size=30))
@settings(max_examples=EXAMPLES)
def test_any_preset_name_is_found_or_refused(name):
    try:
        preset = load_preset(name)
    except VdlabInputError as error:
        one_line(error)
        return
    assert preset.name in ("passenger-tyre", "paper-rig")
