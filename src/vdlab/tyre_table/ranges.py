"""The physical range of every parameter of the tyre lab, each with the reason for its bounds.

Every value the lab takes — the tyre, the rig, the table's motion and discretisation, the
gauges, explicit loads and measured data — is checked here and nowhere else, with one-line
:class:`~vdlab.errors.ParameterError` s naming the parameter. ``docs/tyre.md`` shows the
tables of :func:`ranges_tables_markdown` and a test keeps the two equal. Values inside the
ranges give finite, physically signed results in bounded time (the work budgets are in
:mod:`vdlab.tyre_table.budgets`); a few combinations are refused by a relation between
parameters (a load deflecting the tyre by more than its radius, a table travel shorter than
the contact length, a post strained beyond 1 %), each with its own line.

Angles are in radians in the API; :func:`in_degrees` gives the same range in degrees for the
``-deg`` options of the command line (converted with :func:`vdlab.units.deg_to_rad`, so a
value inside the degree range is inside the radian range).
"""

from __future__ import annotations

from vdlab.errors import ParameterError
from vdlab.units import deg_to_rad
from vdlab.validation import ParameterRange, ranges_table_markdown, require_integer_in_range

_DEGREES: dict[str, ParameterRange] = {}


def _angle(name: str, low_deg: float, high_deg: float, reason: str) -> ParameterRange:
    """An angle range stated in degrees, kept in radians (its degree twin for the CLI)."""
    _DEGREES[name] = ParameterRange(f"{name}_deg", low_deg, high_deg, "deg", reason=reason)
    return ParameterRange(name, deg_to_rad(low_deg), deg_to_rad(high_deg), "rad", reason=reason)


# ------------------------------------------------------------------------------- the tyre
TYRE_RANGES = (
    ParameterRange(
        "unloaded_radius",
        0.05,
        2.0,
        "m",
        reason="a 10 cm bench-test wheel up to the largest earthmover tyres (about 4 m across); "
        "a car tyre is about 0.3 m",
    ),
    ParameterRange(
        "vertical_stiffness",
        1e4,
        1e7,
        "N/m",
        reason="a soft bicycle tyre (about 5e4) to a stiff truck or earthmover tyre (about 2e6); "
        "a car tyre is about 2.5e5",
    ),
    ParameterRange(
        "contact_width",
        0.01,
        1.5,
        "m",
        reason="a 25 mm bicycle tread up to a 1.2 m flotation tyre",
    ),
    ParameterRange(
        "bristle_stiffness",
        1e5,
        1e10,
        "N/m^3",
        reason="a car tyre's c_p = k_b w is about 6e6 N/m^2 (C = 2 c_p a^2 of about 60 kN/rad "
        "at a = 7 cm [2] ch. 3, so k_b of about 4e7 at w = 16 cm); the range spans more than "
        "two decades either way",
    ),
    ParameterRange(
        "friction_coefficient",
        0.01,
        3.0,
        "",
        reason="polished ice (about 0.05) up to racing slicks on a dry track (below 2)",
    ),
    ParameterRange(
        "pressure_exponent",
        0.2,
        50.0,
        "",
        reason="n -> 0 puts the whole load at the centre; n = 50 is within 1 % of the uniform "
        "shape over the inner 90 % of the patch; 2 is Fiala's parabola [10]",
    ),
    ParameterRange(
        "carcass_lateral_stiffness",
        1e3,
        1e9,
        "N/m",
        reason="relaxation lengths C/k_c from about 70 m down to 0.1 mm for a car tyre "
        "(measured ones are 0.3-1 m); a file writes 'rigid' (the API None) for a rigid carcass",
    ),
    ParameterRange(
        "rolling_resistance_coefficient",
        0.0,
        0.5,
        "",
        reason="road tyres roll at 0.005-0.015 and a tyre in loose sand at up to about 0.3",
    ),
)

PRESSURE_PROFILE_POINTS = ParameterRange(
    "pressure_profile",
    3,
    10_000,
    "points",
    reason="a custom shape needs a leading edge, a middle and a trailing edge; more points "
    "than elements add nothing",
)
PRESSURE_PROFILE_VALUE = ParameterRange(
    "pressure_profile",
    0.0,
    1e6,
    "",
    reason="relative pressures (the shape is scaled to the load), not negative: the table "
    "cannot pull the tread",
)

# -------------------------------------------------------- the table's motion and the patch
LOAD = ParameterRange(
    "load",
    1.0,
    1e6,
    "N",
    reason="1 N (a light weight on the rig) up to an earthmover tyre's 100 t; a load that "
    "deflects the tyre by its radius is refused as well",
)
SLIP_ANGLE = _angle(
    "slip_angle",
    -89.0,
    89.0,
    "the kinematics use tan(alpha), which grows without bound at 90 deg; 89 deg "
    "(tan = 57) is far beyond full sliding of any tyre (10-20 deg); the rig's pins stop at "
    "its slip_pin_range",
)
CAMBER = _angle(
    "camber",
    -30.0,
    30.0,
    "a flat-crowned car tyre on a flat table: beyond about 30 deg it would run on its "
    "sidewall; the rig's pins stop at its camber_pin_range",
)
ELEMENTS = ParameterRange(
    "elements",
    10,
    10_000,
    "",
    reason="10 elements resolve the adhesion and sliding zones coarsely; 200 meet the Fiala "
    "closed form to 0.015 % of the peak, 10,000 to far less than any measurement",
)
STRIPS = ParameterRange(
    "strips",
    1,
    200,
    "",
    reason="1 strip without camber (uniform across the width); 15 resolve the cambered "
    "patch, 200 change its forces by less than 0.1 %",
)
TABLE_SPEED = ParameterRange(
    "table_speed",
    1e-4,
    100.0,
    "m/s",
    reason="a hand-cranked table (0.1 mm/s) up to a flat-track machine (tens of m/s); the "
    "brush is rate independent, the speed only sets the time axis",
)
TRAVEL = ParameterRange(
    "travel",
    1e-3,
    1000.0,
    "m",
    reason="the paper's table moves about a metre; 1 km is thousands of relaxation lengths "
    "of any tyre. At least one contact length is required as well",
)

OPERATION_RANGES = (LOAD, SLIP_ANGLE, CAMBER, ELEMENTS, STRIPS, TABLE_SPEED, TRAVEL)

# -------------------------------------------------------------------------------- the rig
SECTION_RANGES = (
    ParameterRange(
        "section_width",
        0.005,
        1.0,
        "m",
        reason="a 5 mm bar up to a 1 m box girder: any post a table rig can carry",
    ),
    ParameterRange(
        "section_depth",
        0.005,
        1.0,
        "m",
        reason="as section_width",
    ),
    ParameterRange(
        "wall_thickness",
        1e-4,
        0.5,
        "m",
        reason="a 0.1 mm foil upwards; it must also be less than half the smaller side",
    ),
)
RIG_RANGES = (
    ParameterRange(
        "contact_offset_x",
        -5.0,
        5.0,
        "m",
        reason="an arm of a few metres at most; the paper's rig holds the wheel close to the post",
    ),
    ParameterRange("contact_offset_y", -5.0, 5.0, "m", reason="as contact_offset_x"),
    ParameterRange(
        "gauge_height",
        0.01,
        5.0,
        "m",
        reason="the gauge section must sit above the table top; 5 m is a tall frame",
    ),
    ParameterRange(
        "camber_pivot_height",
        0.0,
        5.0,
        "m",
        reason="0 (the pivot on the table top) up to a tall frame",
    ),
    ParameterRange(
        "youngs_modulus",
        1e8,
        1.2e12,
        "Pa",
        reason="soft plastics (0.1 GPa) up to tungsten carbide (about 0.7 TPa); steel is 210 GPa",
    ),
    ParameterRange(
        "poissons_ratio",
        0.0,
        0.5,
        "",
        high_inclusive=False,
        reason="0.5 is an incompressible solid, where G = E / (2 (1 + nu)) loses its meaning; "
        "metals are about 0.3",
    ),
    _angle(
        "slip_pin_spacing",
        0.01,
        45.0,
        "drilled holes 0.01 deg apart are beyond any workshop; 45 deg leaves one pin either way",
    ),
    _angle("camber_pin_spacing", 0.01, 30.0, "as slip_pin_spacing, within the camber range"),
    _angle(
        "slip_pin_range",
        0.0,
        89.0,
        "the pins cannot reach beyond the slip-angle range",
    ),
    _angle("camber_pin_range", 0.0, 30.0, "the pins cannot reach beyond the camber range"),
    TABLE_SPEED,
    ParameterRange(
        "table_travel",
        0.01,
        1000.0,
        "m",
        reason="the stroke of the table top; the paper's is about a metre",
    ),
    ParameterRange(
        "bridge_excitation",
        0.1,
        50.0,
        "V",
        reason="quarter bridges run at 1-10 V; more heats the gauges [52]",
    ),
    ParameterRange(
        "gauge_factor",
        0.5,
        100.0,
        "",
        reason="metal foil gauges have about 2 [51], semiconductor gauges up to about 150; 100 "
        "keeps the quarter bridge's denominator positive over the readings' range",
    ),
)

# ----------------------------------------------------------------------------- the gauges
NOISE = ParameterRange(
    "noise",
    0.0,
    1e-4,
    "strain",
    reason="a good strain channel reads to about 1e-6 (1 microstrain); 1e-4 is a tenth of "
    "the preset's readings at 4 kN",
)
MISALIGNMENT = _angle(
    "misalignment",
    -45.0,
    45.0,
    "the error of one gauge's angle; a gauge glued 45 deg off is a different gauge",
)
MISALIGNMENT_SPREAD = _angle(
    "misalignment_spread",
    0.0,
    10.0,
    "the standard deviation of the simulated gauge errors; careful bonding gives well under "
    "1 deg, 10 deg is a crooked rosette (draws beyond 45 deg are then 4.5 sigma away)",
)
STRAIN = ParameterRange(
    "strain",
    -0.01,
    0.01,
    "",
    reason="the post's strain from the loads: 1 % is beyond the yield of any metal post and "
    "the linear range of foil gauges (3-5 % at most [51])",
)
READING = ParameterRange(
    "strains",
    -0.015,
    0.015,
    "",
    reason="a gauge reading: the post's 1 % and the noise (10 standard deviations of the "
    "largest); the quarter bridge's 4 + 2 k eps [50] stays at 1 or more for k <= 100",
)
SEED = ParameterRange(
    "seed",
    0,
    2**63 - 1,
    "",
    reason="any non-negative integer seeds numpy's generator",
)
GAUGE_RANGES = (NOISE, MISALIGNMENT, MISALIGNMENT_SPREAD, STRAIN, READING, SEED)

# --------------------------------------------------------- explicit loads, data, calibration
CONTACT_FORCE = ParameterRange(
    "contact_force",
    -1e6,
    1e6,
    "N",
    reason="the horizontal forces fx, fy of an explicit load: no more than the largest load",
)
CONTACT_MOMENT = ParameterRange(
    "contact_moment",
    -1e6,
    1e6,
    "N m",
    reason="mx, my, mz of an explicit load: 1 MN at an arm of 1 m",
)
MEASURED_FORCE = ParameterRange(
    "fy",
    -1e7,
    1e7,
    "N",
    reason="a measured lateral force: at most 3 x the largest load (mu <= 3)",
)
MEASURED_MOMENT = ParameterRange(
    "mz",
    -1e6,
    1e6,
    "N m",
    reason="a measured aligning moment: 1 MN at an arm of 1 m",
)
CALIBRATION_WEIGHT = ParameterRange(
    "weight",
    1.0,
    1e5,
    "N",
    reason="hanging weights from 0.1 kg to 10 t; the strains scale with them",
)
CALIBRATION_LEVER = ParameterRange(
    "lever",
    0.01,
    2.0,
    "m",
    reason="the loading bar's arm: 0 would put the cases on one point (collinear)",
)
CASE_POINT = ParameterRange(
    "points",
    -10.0,
    10.0,
    "m",
    reason="where a calibration force acts, relative to the gauge section: on the rig",
)
DATA_RANGES = (
    CONTACT_FORCE, CONTACT_MOMENT, MEASURED_FORCE, MEASURED_MOMENT,
    CALIBRATION_WEIGHT, CALIBRATION_LEVER, CASE_POINT,
)  # fmt: skip

TIR_SLIP_RATIO = ParameterRange(
    "slip_ratio",
    -1.0,
    10.0,
    "",
    reason="longitudinal slip of a .tir evaluation: -1 is a locked wheel; 10 a wheel spinning "
    "eleven times faster than it rolls, far past any measured tyre curve",
)
TIR_LOAD = ParameterRange(
    "load",
    0.0,
    1e6,
    "N",
    reason="normal load of a .tir evaluation: 0 (the tyre lifts off) to 1 MN, more than an "
    "aircraft tyre carries",
)
TIR_PRESSURE = ParameterRange(
    "pressure",
    1e4,
    2e6,
    "Pa",
    reason="inflation pressure: 0.1 bar (a nearly flat tyre) to 20 bar (above truck and most "
    "aircraft tyres)",
)
TIR_SPEED = ParameterRange(
    "speed",
    0.01,
    150.0,
    "m/s",
    reason="forward speed of a .tir evaluation: 1 cm/s to 540 km/h (a landing aircraft is "
    "about 80 m/s)",
)
TIR_INPUT_RANGES = (TIR_SLIP_RATIO, TIR_LOAD, TIR_PRESSURE, TIR_SPEED)
"""The inputs of ``vdlab tyre curves`` (a .tir file's Magic Formula) that the file's own
validity ranges do not bound: outside its ranges a file is extrapolated with a warning,
outside these the input is refused."""

RANGE_GROUPS = {
    "tyre": TYRE_RANGES + (PRESSURE_PROFILE_POINTS,),
    "operation": OPERATION_RANGES,
    "rig": tuple(entry for entry in RIG_RANGES if entry is not TABLE_SPEED) + SECTION_RANGES,
    "gauges": GAUGE_RANGES,
    "data": DATA_RANGES,
}
"""Every range of the lab by topic, as ``docs/tyre.md`` shows them."""

RANGES = {entry.name: entry for group in RANGE_GROUPS.values() for entry in group}
"""Every range by parameter name (``pressure_profile``: the number of points)."""


def in_degrees(name: str, label: str | None = None) -> ParameterRange:
    """The range of the angle ``name`` in degrees (e.g. for ``--slip-angle-deg``)."""
    entry = _DEGREES[name]
    if label is None:
        return entry
    return ParameterRange(label, entry.low, entry.high, "deg", reason=entry.reason)


def check(name: str, value, label: str | None = None) -> float:
    """``value`` as a float if it lies in the range of ``name``, else one line naming
    ``label`` (default: ``name``)."""
    return RANGES[name].check(value, label)


def check_count(name: str, value, label: str | None = None) -> int:
    """``value`` as an int if it is a whole number in the range of ``name``."""
    entry = RANGES[name]
    return require_integer_in_range(label or name, value, int(entry.low), int(entry.high))


def check_fields(instance, ranges, names: dict | None = None) -> None:
    """Check the numeric fields of a frozen parameter dataclass against ``ranges`` (field =
    range name, or ``names[range name]``) and store each as a float; None is left alone
    (an optional field)."""
    names = names or {}
    for entry in ranges:
        field = names.get(entry.name, entry.name)
        value = getattr(instance, field)
        if value is not None:
            object.__setattr__(instance, field, entry.check(value))


def check_deflection(load: float, deflection: float, radius: float) -> None:
    """Refuse a load that deflects the tyre by its radius or more (the tread would fold)."""
    if not deflection < radius:
        raise ParameterError(
            f"load = {load:g} N deflects the tyre by {deflection:g} m, more than its radius "
            f"{radius:g} m; lower the load or raise vertical_stiffness",
            "load",
            load,
        )


def ranges_tables_markdown() -> str:
    """The ranges tables of ``docs/tyre.md``: one Markdown table per topic; angles are shown
    in degrees (the API takes radians)."""
    titles = {
        "tyre": "The tyre (`TyreParameters`)",
        "operation": "The run: load, angles, table motion, discretisation",
        "rig": "The rig (`TableRigParameters`, `PostSection`)",
        "gauges": "The gauges",
        "data": "Explicit loads, measured data, calibration cases",
    }
    parts = []
    for key, group in RANGE_GROUPS.items():
        shown = [in_degrees(entry.name, entry.name) if entry.name in _DEGREES else entry
                 for entry in group]  # fmt: skip
        parts.append(f"**{titles[key]}**\n\n{ranges_table_markdown(shown)}")
    return "\n\n".join(parts)
