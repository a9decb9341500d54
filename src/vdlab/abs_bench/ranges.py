"""The physical range of every parameter of the ABS rig, stated once, with its reason.

:mod:`vdlab.abs_bench.parameters` checks every field against these entries (and nowhere
else); ``docs/abs.md`` shows the table :func:`ranges_markdown` generates, and a test keeps
the two equal. Values inside the ranges run: finite, physically signed results within
the work budget of :mod:`vdlab.budget` (a run longer than the budget is refused before it
starts, with what to change).

Wider than the rig itself on purpose: a student may set a wheel from a scaled rig up to a
truck's, as long as the model stays meaningful there.
"""

from __future__ import annotations

from vdlab.tyres.longitudinal import COEFFICIENT_RANGES
from vdlab.validation import ParameterRange, ranges_table_markdown

_R = ParameterRange

RUN_RANGES = {
    r.name: r
    for r in (
        _R("initial_speed", 0.0, 60.0, "m/s", low_inclusive=False,
           reason="from a standstill up to 216 km/h, twice a heavy vehicle's top speed; the "
           "drums are truck rims, not built for more"),
        _R("end_time", 0.0, 600.0, "s", low_inclusive=False,
           reason="ten minutes: the slowest stop on the shipped surfaces (ice, 1000 N per "
           "wheel, 25 m/s, wheels locked) takes about 170 s"),
        _R("time_step", 1e-5, 5e-3, "s",
           reason="10 us resolves every time constant of the rig by far (the results converge "
           "from 0.25 ms on); 5 ms is the ECU's own cycle, the coarsest step that can sample it"),
        _R("output_step", 1e-5, 1.0, "s",
           reason="a whole number of time steps, from every step to one sample a second"),
        _R("stop_speed", 0.0, 1.0, "m/s", low_inclusive=False,
           reason="the drums count as stopped below it; above walking pace the stop would "
           "end the run too early"),
        _R("slip_speed_floor", 1e-3, 1.0, "m/s",
           reason="regularises the slip near standstill; below 1 mm/s the slip mode's "
           "eigenvalue exceeds 10^7 /s, above 1 m/s it changes the physics of the stop"),
        _R("lock_slip", 0.5, 1.0, "",
           reason="a wheel past half its speed lost to slip is far beyond every friction peak"),
    )
}  # fmt: skip

DRUM_RANGES = {
    r.name: r
    for r in (
        _R("equivalent_mass", 100.0, 50000.0, "kg",
           reason="from one light trailer axle to a fully laden 40 t combination's share of "
           "a tri-axle"),
        _R("drum_radius", 0.1, 1.5, "m",
           reason="from a small roller to a large chassis dynamometer's drum"),
        _R("drag_torque", 0.0, 1000.0, "N m",
           reason="bearings and belts; 1000 N m would stop the paper rig's drums alone in 10 s"),
        _R("drag_damping", 0.0, 1000.0, "N m s/rad",
           reason="viscous drag of the same order as the constant one"),
    )
}  # fmt: skip

WHEEL_RANGES = {
    r.name: r
    for r in (
        _R("radius", 0.1, 0.6, "m",
           reason="from a scaled rig wheel to a large truck tyre (315/80 R22.5: 0.53 m)"),
        _R("inertia", 0.05, 50.0, "kg m²",
           reason="from a scaled wheel to a truck wheel with its brake drum (about 20 kg m²)"),
        _R("vertical_load", 100.0, 50000.0, "N",
           reason="a wheel must press on its drum (0 N is no contact); 50 kN is a twin-tyred "
           "truck axle's share per wheel and more"),
        _R("brake_gain", 1e-5, 5e-2, "N m/Pa",
           reason="from a small disc brake to a 22.5 in truck disc brake (about 25 kN m at "
           "8 bar: 3e-2 N m/Pa)"),
        _R("pushout_pressure", 0.0, 1e5, "Pa",
           reason="return-spring threshold of a brake chamber: 0.2-0.5 bar is typical"),
    )
}  # fmt: skip

PNEUMATIC_RANGES = {
    r.name: r
    for r in (
        _R("control_pressure", 0.0, 10e5, "Pa",
           reason="gauge; a trailer's control line carries up to 8.5 bar [7], 10 bar covers "
           "every air-brake system"),
        _R("control_rise_time", 0.0, 2.0, "s",
           reason="0 for a step; R13's actuation takes 0.2 s [7]; 2 s is a very slow pedal"),
        _R("reservoir_pressure", 1e5, 12.5e5, "Pa",
           reason="gauge; air-brake reservoirs run at 8-10 bar, compressors cut out by 12.5"),
        _R("line_delay", 0.0, 1.0, "s",
           reason="dead time of the control line: tens of ms on a rig, 0.15-0.3 s on a long "
           "truck combination"),
        _R("fill_time_constant", 0.005, 2.0, "s",
           reason="R13 Annex 6 lets the slowest chamber take 0.6 s to 75 % [7] (a time "
           "constant of about 0.43 s); 5 ms is faster than any valve"),
        _R("relay_exhaust_time_constant", 0.005, 2.0, "s",
           reason="as the fill time constant"),
        _R("modulator_exhaust_time_constant", 0.005, 2.0, "s",
           reason="as the fill time constant"),
        _R("modulator_delay", 0.0, 0.1, "s",
           reason="solenoid switching of an ABS modulator: a few ms to tens of ms"),
        _R("chamber_volume", 1e-5, 5e-3, "m³",
           reason="brake chambers hold 0.2-1.5 l; the range spans ten times either way"),
        _R("air_temperature", 223.15, 373.15, "K",
           reason="-50 to +100 °C: the air in a brake system in any climate"),
    )
}  # fmt: skip

ECU_RANGES = {
    r.name: r
    for r in (
        _R("cycle_time", 1e-3, 0.05, "s",
           reason="ABS ECUs decide every 5-10 ms; 50 ms is too slow to catch a lock"),
        _R("deceleration_threshold", 0.0, 200.0, "m/s²", low_inclusive=False,
           reason="the -a floor: wheel decelerations of a locking wheel reach hundreds of m/s²"),
        _R("acceleration_threshold", 0.0, 200.0, "m/s²", low_inclusive=False,
           reason="+a, a wheel re-accelerating after a release"),
        _R("strong_acceleration_threshold", 0.0, 500.0, "m/s²", low_inclusive=False,
           reason="+A, above +a"),
        _R("slip_threshold", 0.0, 1.0, "", low_inclusive=False, high_inclusive=False,
           reason="lambda1, a slip ratio"),
        _R("deep_slip_threshold", 0.0, 1.0, "", low_inclusive=False,
           reason="lambda2, a slip ratio above lambda1"),
        _R("reference_deceleration_limit", 0.0, 100.0, "m/s²", low_inclusive=False,
           reason="the reference may not fall faster; 10 g is beyond any tyre"),
        _R("locked_reference_deceleration", 0.0, 100.0, "m/s²", low_inclusive=False,
           reason="the reference's slowest slope; at most the limit above"),
        _R("cutout_speed", 0.0, 5.0, "m/s",
           reason="wheel sensors fail near standstill; above 18 km/h the ECU would give up "
           "too early"),
        _R("pulse_build_time", 1e-3, 1.0, "s",
           reason="at least one ECU cycle of the re-application in small steps"),
        _R("pulse_hold_time", 1e-3, 1.0, "s", reason="as the pulse build time"),
        _R("plausibility_margin", 0.0, 2.0, "",
           reason="relative error allowed in the ECU's calibration of the brakes"),
        _R("deceleration_margin", 0.0, 100.0, "m/s²",
           reason="-a above the estimated vehicle deceleration"),
        _R("slip_speed_difference", 0.0, 5.0, "m/s",
           reason="speed difference added to the slip thresholds (a slip ratio at walking pace "
           "is noise)"),
        _R("rebuild_fraction", 0.0, 1.0, "",
           reason="fraction of the last trip pressure restored at once after a re-grip"),
        _R("slip_rate_threshold", 0.0, 10.0, "1/s",
           reason="rate of slip growth (times v_ref) added to -a"),
        _R("pulse_pressure_step", 0.0, 1.0, "", low_inclusive=False,
           reason="largest rise per build pulse, as a fraction of the last trip pressure"),
        _R("hold_speed", 0.0, 10.0, "m/s",
           reason="below it the ECU holds instead of probing upwards"),
        _R("select_low_slip_limit", 0.0, 1.0, "", high_inclusive=False,
           reason="modified select-low: the deepest slip of the wheel nearer to lock before "
           "it governs its pair (0: pure select-low); a slip ratio below lock"),
    )
}  # fmt: skip

ALL_RANGES = (
    tuple(RUN_RANGES.values())
    + tuple(DRUM_RANGES.values())
    + tuple(WHEEL_RANGES.values())
    + tuple(PNEUMATIC_RANGES.values())
    + tuple(ECU_RANGES.values())
    + tuple(COEFFICIENT_RANGES.values())
)
"""Every range of the ABS lab, in the order of the docs' table."""


def ranges_markdown() -> str:
    """The Markdown table of :data:`ALL_RANGES` that ``docs/abs.md`` shows."""
    return ranges_table_markdown(ALL_RANGES)
