"""The arrays the rig's numba kernels read and write, and the names of their entries.

A numba kernel takes arrays, not dataclasses; every entry of those arrays has a named
index here, next to the function that fills it (:func:`pack_rig`) and the one that reads
the kernel's output back (:func:`unpack_samples`). The kernels
(:mod:`vdlab.abs_bench.kernels`, :mod:`~vdlab.abs_bench.wheel_kernels`,
:mod:`~vdlab.abs_bench.ecu_kernels`) import the same names, so no module reads another's
array by a bare number.

Inputs of :func:`vdlab.abs_bench.kernels.run_rig`:

- ``rig`` (``RIG_*``): the drums and the run, floats;
- ``wheels`` (``WHEEL_*_ROW`` rows × 6 wheels): each wheel's own values;
- ``friction_kinds``, ``friction_coefficients`` (6 × the longest), ``friction_sizes``:
  each contact's friction curve, packed as :meth:`~vdlab.tyres.longitudinal.FrictionCurve.
  packed` does for one;
- ``pneumatics`` (``PNEUMATIC_*``): the driver's valve, lines, relay valve and chambers;
- ``ecu`` (``ECU_*``): thresholds and times; ``ecu_codes`` (``ECU_CODE_*``): switches,
  select modes and whole-cycle counts.

Outputs: ``series`` (samples × ``SERIES_*`` columns), ``wheel_series``
(``WHEEL_SERIES_*`` × samples × 6), ``valve_modes`` (samples × 6), ``totals``
(``TOTAL_*``) and the air drawn by each chamber (6).
"""

from __future__ import annotations

import math

import numpy as np

from vdlab.abs_bench.layout import REFERENCE_CODES, SELECT_CODES, WHEEL_LABELS
from vdlab.abs_bench.pneumatics import AIR_GAS_CONSTANT

N_WHEELS = len(WHEEL_LABELS)

# --- rig: the drums and the run
RIG_INITIAL_SPEED = 0
RIG_EQUIVALENT_MASS = 1
RIG_DRUM_RADIUS = 2
RIG_DRAG_TORQUE = 3
RIG_DRAG_DAMPING = 4
RIG_TIME_STEP = 5
RIG_STOP_SPEED = 6
RIG_SLIP_SPEED_FLOOR = 7
RIG_STEPS = 8  # number of steps of the longest run (a whole number stored as a float)
RIG_OUTPUT_EVERY = 9  # steps between recorded samples (whole)
RIG_END_SPEED = 10  # the run also ends when the drum speed falls to this (<= stop speed)
RIG_END_AT_LOCK = 11  # one of the END_AT_* codes below (a whole number stored as a float)
RIG_LOCK_SLIP = 12  # the true slip at which a wheel counts as locked [-]
N_RIG = 13

END_AT_NO_LOCK = 0  # the run ends at the stop, end_speed or end_time only
END_AT_FIRST_LOCK = 1  # ... or once a wheel's true slip reaches lock_slip
END_AT_ALL_STANDING = 2  # ... or once every wheel stands still (omega = 0)
END_AT_CODES = {None: END_AT_NO_LOCK, "first-lock": END_AT_FIRST_LOCK,
                "all-standing": END_AT_ALL_STANDING}  # fmt: skip
"""The ``end_at`` choices of :func:`pack_rig`."""

# --- wheels: one row per quantity, one column per wheel
WHEEL_RADIUS_ROW = 0
WHEEL_INERTIA_ROW = 1
WHEEL_LOAD_ROW = 2
WHEEL_BRAKE_GAIN_ROW = 3
WHEEL_PUSHOUT_ROW = 4
N_WHEEL_ROWS = 5

# --- pneumatics
PNEUMATIC_CONTROL_PRESSURE = 0
PNEUMATIC_CONTROL_RISE_TIME = 1
PNEUMATIC_RESERVOIR_PRESSURE = 2
PNEUMATIC_LINE_DELAY = 3
PNEUMATIC_FILL_TIME_CONSTANT = 4
PNEUMATIC_RELAY_EXHAUST_TIME_CONSTANT = 5
PNEUMATIC_MODULATOR_EXHAUST_TIME_CONSTANT = 6
PNEUMATIC_AIR_PER_PASCAL = 7  # air mass one chamber draws per pascal of rise [kg/Pa]
N_PNEUMATIC = 8

# --- ECU values (floats)
ECU_CYCLE_TIME = 0
ECU_DECELERATION_THRESHOLD = 1
ECU_ACCELERATION_THRESHOLD = 2
ECU_STRONG_ACCELERATION_THRESHOLD = 3
ECU_SLIP_THRESHOLD = 4
ECU_DEEP_SLIP_THRESHOLD = 5
ECU_REFERENCE_DECELERATION_LIMIT = 6
ECU_CUTOUT_SPEED = 7
ECU_SLIP_SPEED_FLOOR = 8
ECU_MINIMUM_REFERENCE_DECELERATION = 9
ECU_PLAUSIBILITY_MARGIN = 10
ECU_DECELERATION_MARGIN = 11
ECU_SLIP_SPEED_DIFFERENCE = 12
ECU_DRAG_DECELERATION = 13  # drum drag force over the mass the ECU is calibrated for [m/s²]
ECU_REBUILD_FRACTION = 14
ECU_SLIP_RATE_THRESHOLD = 15
ECU_PULSE_PRESSURE_STEP = 16
ECU_HOLD_SPEED = 17
ECU_SELECT_LOW_SLIP_LIMIT = 18
N_ECU = 19
ECU_BRAKE_DECELERATION_ROW = 0  # per wheel: brake gain / (radius × mass) [m/s² per Pa]
ECU_INERTIA_DECELERATION_ROW = 1  # per wheel: inertia / (radius² × mass) [-]
N_ECU_WHEEL_ROWS = 2

# --- ECU codes (integers)
ECU_CODE_ENABLED = 0
ECU_CODE_REFERENCE = 1  # REFERENCE_CODES: 0 wheels, 1 fifth wheel
ECU_CODE_SELECT_MA = 2  # SELECT_CODES of MA, MB, MC (in MODULATOR_NAMES order)
ECU_CODE_SELECT_MB = 3
ECU_CODE_SELECT_MC = 4
ECU_CODE_STEPS_PER_CYCLE = 5
ECU_CODE_DELAY_CYCLES = 6
ECU_CODE_PULSE_BUILD_CYCLES = 7
ECU_CODE_PULSE_HOLD_CYCLES = 8
N_ECU_CODES = 9

# --- outputs: scalar series (columns of ``series``)
SERIES_TIME = 0
SERIES_VEHICLE_SPEED = 1
SERIES_DISTANCE = 2
SERIES_CONTROL_PRESSURE = 3
SERIES_REFERENCE_SPEED = 4
N_SERIES = 5

# --- outputs: per-wheel series (first index of ``wheel_series``)
WHEEL_SERIES_SPEED = 0
WHEEL_SERIES_SLIP = 1
WHEEL_SERIES_PSEUDO_SLIP = 2
WHEEL_SERIES_CHAMBER_PRESSURE = 3
WHEEL_SERIES_BRAKE_TORQUE = 4
WHEEL_SERIES_FORCE = 5
N_WHEEL_SERIES = 6

# --- outputs: totals of the run
TOTAL_CONTACT_WORK = 0
TOTAL_DRAG_WORK = 1
TOTAL_BRAKE_WORK = 2
TOTAL_SLIP_WORK = 3
TOTAL_STOP_TIME = 4  # -1 if the drums did not stop within the run
TOTAL_SAMPLES = 5  # number of recorded samples (whole)
N_TOTALS = 6

ENERGY_TOTALS = {
    "contact_work": TOTAL_CONTACT_WORK,
    "drag_work": TOTAL_DRAG_WORK,
    "brake_work": TOTAL_BRAKE_WORK,
    "slip_work": TOTAL_SLIP_WORK,
}
"""The work terms of a run [J] and their entries in ``totals``."""

BYTES_PER_SAMPLE = 8 * (N_SERIES + N_WHEEL_SERIES * N_WHEELS) + N_WHEELS
"""Memory one recorded sample takes in the kernel's output [bytes]."""


def whole_multiple(value: float, unit: float) -> int:
    """``value / unit`` rounded to a whole number, at least 1."""
    return max(1, int(round(value / unit)))


def step_count(end_time: float, time_step: float) -> int:
    """Number of fixed steps that cover ``end_time`` [-]."""
    return int(math.ceil(end_time / time_step - 1e-9))


def pack_rig(parameters, end_speed: float | None = None, end_at: str | None = None) -> dict:
    """The kernel's input arrays for a :class:`~vdlab.abs_bench.parameters.RigParameters`.

    Parameters
    ----------
    parameters : RigParameters
    end_speed : float, optional
        Drum speed at which to end the run early [m/s] (default: the stop speed); the
        adhesion-utilisation experiment ends its runs below its measuring window.
    end_at : {None, "first-lock", "all-standing"}
        Also end the run at the first step after which a wheel's true slip reaches
        ``lock_slip``, or after which every wheel stands still (:data:`END_AT_CODES`): an
        envelope's pressure sweep needs no more of a run than its lock, and of a locked
        conventional stop the rest is in closed form.

    Returns
    -------
    dict of keyword arguments for :func:`vdlab.abs_bench.kernels.run_rig`.
    """
    p = parameters
    dt = p.time_step
    ecu = p.ecu
    pn = p.pneumatics
    rig = np.zeros(N_RIG)
    rig[RIG_INITIAL_SPEED] = p.initial_speed
    rig[RIG_EQUIVALENT_MASS] = p.equivalent_mass
    rig[RIG_DRUM_RADIUS] = p.drum_radius
    rig[RIG_DRAG_TORQUE] = p.drag_torque
    rig[RIG_DRAG_DAMPING] = p.drag_damping
    rig[RIG_TIME_STEP] = dt
    rig[RIG_STOP_SPEED] = p.stop_speed
    rig[RIG_SLIP_SPEED_FLOOR] = p.slip_speed_floor
    rig[RIG_STEPS] = step_count(p.end_time, dt)
    rig[RIG_OUTPUT_EVERY] = whole_multiple(p.output_step, dt)
    rig[RIG_END_SPEED] = p.stop_speed if end_speed is None else max(end_speed, p.stop_speed)
    rig[RIG_END_AT_LOCK] = END_AT_CODES[end_at]
    rig[RIG_LOCK_SLIP] = p.lock_slip

    wheels = np.zeros((N_WHEEL_ROWS, N_WHEELS))
    for i, wheel in enumerate(p.wheels):
        wheels[WHEEL_RADIUS_ROW, i] = wheel.radius
        wheels[WHEEL_INERTIA_ROW, i] = wheel.inertia
        wheels[WHEEL_LOAD_ROW, i] = wheel.vertical_load
        wheels[WHEEL_BRAKE_GAIN_ROW, i] = wheel.brake_gain
        wheels[WHEEL_PUSHOUT_ROW, i] = wheel.pushout_pressure

    curves = [curve.packed() for curve in p.wheel_frictions()]
    longest = max(coefficients.size for _, coefficients in curves)
    kinds = np.array([kind for kind, _ in curves], dtype=np.int64)
    sizes = np.array([coefficients.size for _, coefficients in curves], dtype=np.int64)
    coefficients = np.zeros((N_WHEELS, longest))
    for i, (_, values) in enumerate(curves):
        coefficients[i, : values.size] = values

    pneumatics = np.zeros(N_PNEUMATIC)
    pneumatics[PNEUMATIC_CONTROL_PRESSURE] = pn.control_pressure
    pneumatics[PNEUMATIC_CONTROL_RISE_TIME] = pn.control_rise_time
    pneumatics[PNEUMATIC_RESERVOIR_PRESSURE] = pn.reservoir_pressure
    pneumatics[PNEUMATIC_LINE_DELAY] = pn.line_delay
    pneumatics[PNEUMATIC_FILL_TIME_CONSTANT] = pn.fill_time_constant
    pneumatics[PNEUMATIC_RELAY_EXHAUST_TIME_CONSTANT] = pn.relay_exhaust_time_constant
    pneumatics[PNEUMATIC_MODULATOR_EXHAUST_TIME_CONSTANT] = pn.modulator_exhaust_time_constant
    pneumatics[PNEUMATIC_AIR_PER_PASCAL] = pn.chamber_volume / (
        AIR_GAS_CONSTANT * pn.air_temperature
    )

    values = np.zeros(N_ECU)
    values[ECU_CYCLE_TIME] = ecu.cycle_time
    values[ECU_DECELERATION_THRESHOLD] = ecu.deceleration_threshold
    values[ECU_ACCELERATION_THRESHOLD] = ecu.acceleration_threshold
    values[ECU_STRONG_ACCELERATION_THRESHOLD] = ecu.strong_acceleration_threshold
    values[ECU_SLIP_THRESHOLD] = ecu.slip_threshold
    values[ECU_DEEP_SLIP_THRESHOLD] = ecu.deep_slip_threshold
    values[ECU_REFERENCE_DECELERATION_LIMIT] = ecu.reference_deceleration_limit
    values[ECU_CUTOUT_SPEED] = ecu.cutout_speed
    values[ECU_SLIP_SPEED_FLOOR] = p.slip_speed_floor
    values[ECU_MINIMUM_REFERENCE_DECELERATION] = ecu.locked_reference_deceleration
    values[ECU_PLAUSIBILITY_MARGIN] = ecu.plausibility_margin
    values[ECU_DECELERATION_MARGIN] = ecu.deceleration_margin
    values[ECU_SLIP_SPEED_DIFFERENCE] = ecu.slip_speed_difference
    values[ECU_REBUILD_FRACTION] = ecu.rebuild_fraction
    values[ECU_SLIP_RATE_THRESHOLD] = ecu.slip_rate_threshold
    values[ECU_PULSE_PRESSURE_STEP] = ecu.pulse_pressure_step
    values[ECU_HOLD_SPEED] = ecu.hold_speed
    values[ECU_SELECT_LOW_SLIP_LIMIT] = ecu.select_low_slip_limit
    values[ECU_DRAG_DECELERATION] = p.drag_torque / (p.drum_radius * p.equivalent_mass)
    # the ECU's calibration: what a pascal of chamber pressure and a m/s² of wheel
    # acceleration mean for the vehicle's deceleration (an EBS knows its brakes)
    ecu_wheels = np.zeros((N_ECU_WHEEL_ROWS, N_WHEELS))
    for i, wheel in enumerate(p.wheels):
        ecu_wheels[ECU_BRAKE_DECELERATION_ROW, i] = wheel.brake_gain / (
            wheel.radius * p.equivalent_mass
        )
        ecu_wheels[ECU_INERTIA_DECELERATION_ROW, i] = wheel.inertia / (
            wheel.radius**2 * p.equivalent_mass
        )

    codes = np.zeros(N_ECU_CODES, dtype=np.int64)
    codes[ECU_CODE_ENABLED] = 1 if ecu.enabled else 0
    codes[ECU_CODE_REFERENCE] = REFERENCE_CODES[ecu.reference]
    codes[ECU_CODE_SELECT_MA] = SELECT_CODES[ecu.rear_select]
    codes[ECU_CODE_SELECT_MB] = SELECT_CODES[ecu.select]
    codes[ECU_CODE_SELECT_MC] = SELECT_CODES[ecu.select]
    codes[ECU_CODE_STEPS_PER_CYCLE] = whole_multiple(ecu.cycle_time, dt)
    codes[ECU_CODE_DELAY_CYCLES] = int(math.ceil(pn.modulator_delay / ecu.cycle_time - 1e-9))
    codes[ECU_CODE_PULSE_BUILD_CYCLES] = whole_multiple(ecu.pulse_build_time, ecu.cycle_time)
    codes[ECU_CODE_PULSE_HOLD_CYCLES] = whole_multiple(ecu.pulse_hold_time, ecu.cycle_time)

    return {
        "rig": rig,
        "wheels": wheels,
        "friction_kinds": kinds,
        "friction_coefficients": coefficients,
        "friction_sizes": sizes,
        "pneumatics": pneumatics,
        "ecu": values,
        "ecu_wheels": ecu_wheels,
        "ecu_codes": codes,
    }


def sample_count(parameters) -> int:
    """Rows the kernel allocates for the recorded samples of a run [-]."""
    steps = step_count(parameters.end_time, parameters.time_step)
    return steps // whole_multiple(parameters.output_step, parameters.time_step) + 2
