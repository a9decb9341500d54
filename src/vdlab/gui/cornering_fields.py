"""The cornering page's fields and outputs, with no Panel import: what each is called on
the page, its unit, and how a core error is mapped to the field it belongs to.

The fields are those of the paper's Fig. 17 (W&P [1]): A, the vehicle parameters; B, the
steer input and speed. The outputs are what field C offers to plot, each in the unit the
page shows (angles in degrees, rates in deg/s, everything else SI).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from vdlab.cornering import VEHICLE_FIELDS as CORE_VEHICLE_FIELDS
from vdlab.errors import VdlabInputError
from vdlab.gui.fields import FieldSpec, one_line, specs_by_key
from vdlab.tyres.lateral import LATERAL_TYRE_MODELS
from vdlab.units import rad_to_deg

MAX_PAGE_SAMPLES = 1_000_001
"""Most samples one run of the page may produce (1,000 s at 1 ms): a run this long still
answers within the per-run time budget; the CLI and the API allow more
(:data:`vdlab.budget.MAX_SAMPLES`)."""

STEER_KINDS = ("step", "sine", "csv")
SPEED_UNITS = ("m/s", "km/h")
NONLINEAR_TYRES = tuple(name for name in LATERAL_TYRE_MODELS if name != "linear")
GENERAL = "general"
"""Key of a message that belongs to no single field."""

VEHICLE_FIELDS = (
    FieldSpec("mass", "Mass m", "kg", "Total vehicle mass.", 10.0),
    FieldSpec("yaw_inertia", "Yaw inertia I_z", "kg m²",
              "Moment of inertia about the vertical axis through the centre of gravity.", 10.0),
    FieldSpec("cg_to_front", "CG to front axle b", "m",
              "Distance from the CG to the front axle.", 0.01),
    FieldSpec("cg_to_rear", "CG to rear axle c", "m", "Distance from the CG to the rear axle.",
              0.01),
    FieldSpec("cornering_stiffness_front", "Front cornering stiffness C_αf", "N/rad",
              "Cornering stiffness of the front axle (both tyres together).", 1000.0),
    FieldSpec("cornering_stiffness_rear", "Rear cornering stiffness C_αr", "N/rad",
              "Cornering stiffness of the rear axle (both tyres together).", 1000.0),
    FieldSpec("friction_coefficient", "Friction coefficient μ", "-",
              "Tyre-road friction; limits the non-linear tyre force to μ F_z.", 0.05),
)  # fmt: skip
"""Field A of Fig. 17, in the order of :data:`vdlab.cornering.VEHICLE_FIELDS`."""

INPUT_FIELDS = (
    FieldSpec("steer_deg", "Steer angle / amplitude δ", "deg",
              "Road-wheel steer angle of the step, or the amplitude of the sine. "
              "Positive turns right.", 0.5, -45.0, 45.0),
    FieldSpec("frequency_hz", "Frequency f", "Hz", "Frequency of the sine steer input.", 0.1),
    FieldSpec("speed", "Forward speed V_x", "m/s", "Constant forward speed, in the unit chosen.",
              1.0),
    FieldSpec("end_time", "End time", "s", "Length of the simulated manoeuvre.", 1.0),
    FieldSpec("sample_time", "Sample time", "s",
              "Spacing of the output samples (1 ms by default).", 0.001),
)  # fmt: skip
"""Field B of Fig. 17 (the steer kind, the speed unit and the tyre are choices)."""

FIELD_SPECS = specs_by_key(VEHICLE_FIELDS, INPUT_FIELDS)
VEHICLE_KEYS = tuple(spec.key for spec in VEHICLE_FIELDS)
assert VEHICLE_KEYS == tuple(CORE_VEHICLE_FIELDS), "field A follows the core's vehicle fields"

CHOICE_LABELS = {
    "steer_file": "Steer file (CSV)",
    "vehicle_file": "Vehicle file (TOML)",
    "tyre_file": "Tyre file (.tir)",
    "tyre": "Non-linear tyre model",
    "steer_kind": "Steer input",
    "preset": "Preset",
}
"""Labels of the fields that are not numbers (uploads and choices)."""

# Errors raised by the core name the core's parameter; the page shows each at its field.
CORE_PARAMETER_TO_FIELD = {
    **{key: key for key in VEHICLE_KEYS},
    "amplitude": "steer_deg",
    "steer_deg": "steer_deg",
    "frequency": "frequency_hz",
    "speed": "speed",
    "end_time": "end_time",
    "sample_time": "sample_time",
    "time": "steer_file",
    "steer_angle": "steer_file",
    "time_step": "steer_file",
    "points": "steer_file",
    "tyre": "tyre",
    "model": "tyre",
}


def speed_spec(unit: str) -> FieldSpec:
    """The speed field in the unit chosen by its toggle (m/s or km/h)."""
    return dataclasses.replace(FIELD_SPECS["speed"], unit=unit)


def field_of(error: VdlabInputError, default: str = GENERAL) -> str:
    """The page field a core error belongs to (``default`` if none)."""
    parameter = error.parameter or ""
    if parameter in FIELD_SPECS or parameter in CHOICE_LABELS:
        return parameter
    return CORE_PARAMETER_TO_FIELD.get(parameter, default)


def field_message(field: str, error: VdlabInputError, speed_unit: str = "m/s") -> str:
    """A core error's message worded for the page: the field's label and unit in place of
    the API name (``"Mass m [kg] = 0 kg is not allowed; ..."``)."""
    if field == "speed":
        return speed_spec(speed_unit).message(error)
    if field in FIELD_SPECS:
        return FIELD_SPECS[field].message(error)
    if field in CHOICE_LABELS:
        return one_line(error.renamed(CHOICE_LABELS[field]))
    return one_line(error)


def field_title(field: str, speed_unit: str = "m/s") -> str:
    """How the page names a field in a message ("Mass m [kg]", "Steer file (CSV)")."""
    if field == "speed":
        return speed_spec(speed_unit).title
    if field in FIELD_SPECS:
        return FIELD_SPECS[field].title
    return CHOICE_LABELS.get(field, field)


@dataclass(frozen=True)
class OutputSpec:
    """An output column as plotted: label, display unit and the factor from SI to it."""

    column: str
    label: str
    unit: str
    factor: float


_RAD_TO_DEG = rad_to_deg(1.0)  # [deg/rad]
OUTPUTS = {
    "steer_angle": OutputSpec("steer_angle", "Steer angle δ", "deg", _RAD_TO_DEG),
    "lateral_velocity": OutputSpec("lateral_velocity", "Lateral velocity V_y", "m/s", 1.0),
    "yaw_rate": OutputSpec("yaw_rate", "Yaw rate dψ/dt", "deg/s", _RAD_TO_DEG),
    "heading": OutputSpec("heading", "Heading ψ", "deg", _RAD_TO_DEG),
    "x": OutputSpec("x", "Global X", "m", 1.0),
    "y": OutputSpec("y", "Global Y", "m", 1.0),
    "lateral_acceleration": OutputSpec(
        "lateral_acceleration", "Lateral acceleration a_y", "m/s²", 1.0
    ),
    "sideslip_angle": OutputSpec("sideslip_angle", "Sideslip angle β", "deg", _RAD_TO_DEG),
    "slip_angle_front": OutputSpec("slip_angle_front", "Front slip angle α_f", "deg", _RAD_TO_DEG),
    "slip_angle_rear": OutputSpec("slip_angle_rear", "Rear slip angle α_r", "deg", _RAD_TO_DEG),
    "lateral_force_front": OutputSpec("lateral_force_front", "Front lateral force F_yf", "N", 1.0),
    "lateral_force_rear": OutputSpec("lateral_force_rear", "Rear lateral force F_yr", "N", 1.0),
}
"""The outputs a student can plot (field C), each in the unit it is shown in."""

TIME_OUTPUT = OutputSpec("time", "Time t", "s", 1.0)


def axis_label(spec: OutputSpec) -> str:
    """Axis label with its unit, e.g. ``"Yaw rate dψ/dt [deg/s]"``."""
    return f"{spec.label} [{spec.unit}]"


def format_number(value, digits: int = 4) -> str:
    """A number as shown on the page: ``digits`` significant digits, '—' for None."""
    if value is None:
        return "—"
    value = float(value)
    if not math.isfinite(value):
        return str(value)
    return f"{value:.{digits}g}"


SETTING_NAMES = {
    "vehicle": "vehicle",
    "mass": "m",
    "yaw_inertia": "I_z",
    "cg_to_front": "b",
    "cg_to_rear": "c",
    "cornering_stiffness_front": "C_αf",
    "cornering_stiffness_rear": "C_αr",
    "friction_coefficient": "μ",
    "steer": "steer",
    "speed": "V_x",
    "end_time": "t_end",
    "sample_time": "Δt",
    "tyre": "tyre",
}
"""Short names of a run's settings in the history's "changed" column and overlay labels."""
