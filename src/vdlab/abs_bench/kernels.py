"""The rig's time loop: pneumatics, ECU, six wheels and the drum set (numba).

Fixed step ``dt``; per step: the ECU (every ``steps per cycle`` steps, its commands
reaching the modulators ``delay`` cycles later), the chambers (exact first-order factors,
:mod:`vdlab.abs_bench.pneumatics`), then the six wheels and the drums together
(:func:`~vdlab.abs_bench.wheel_kernels.coupled_step`). Measurements are recorded every
``output every`` steps and at the stop. The arrays in and out, and the names of their
entries, are those of :mod:`vdlab.abs_bench.packing`.
"""

import math
from pathlib import Path

import numpy as np
from numba import njit

from vdlab.abs_bench.ecu_kernels import (
    N_REFERENCE,
    N_STATE_CODE_ROWS,
    N_STATE_VALUE_ROWS,
    REFERENCE_ANCHOR_SPEED,
    REFERENCE_SLOPE,
    REFERENCE_SPEED,
    STATE_PREVIOUS_SPEED_ROW,
    STATE_PSEUDO_SLIP_ROW,
    STATE_REQUEST_ROW,
    ecu_cycle,
)
from vdlab.abs_bench.kernel_cache import drop_stale_cache, package_sources
from vdlab.abs_bench.packing import (
    ECU_CODE_DELAY_CYCLES,
    ECU_CODE_STEPS_PER_CYCLE,
    ECU_MINIMUM_REFERENCE_DECELERATION,
    END_AT_ALL_STANDING,
    END_AT_FIRST_LOCK,
    N_SERIES,
    N_TOTALS,
    N_WHEEL_SERIES,
    N_WHEELS,
    PNEUMATIC_AIR_PER_PASCAL,
    PNEUMATIC_CONTROL_PRESSURE,
    PNEUMATIC_CONTROL_RISE_TIME,
    PNEUMATIC_FILL_TIME_CONSTANT,
    PNEUMATIC_LINE_DELAY,
    PNEUMATIC_MODULATOR_EXHAUST_TIME_CONSTANT,
    PNEUMATIC_RELAY_EXHAUST_TIME_CONSTANT,
    PNEUMATIC_RESERVOIR_PRESSURE,
    RIG_DRAG_DAMPING,
    RIG_DRAG_TORQUE,
    RIG_DRUM_RADIUS,
    RIG_END_AT_LOCK,
    RIG_END_SPEED,
    RIG_EQUIVALENT_MASS,
    RIG_INITIAL_SPEED,
    RIG_LOCK_SLIP,
    RIG_OUTPUT_EVERY,
    RIG_SLIP_SPEED_FLOOR,
    RIG_STEPS,
    RIG_STOP_SPEED,
    RIG_TIME_STEP,
    SERIES_CONTROL_PRESSURE,
    SERIES_DISTANCE,
    SERIES_REFERENCE_SPEED,
    SERIES_TIME,
    SERIES_VEHICLE_SPEED,
    TOTAL_BRAKE_WORK,
    TOTAL_CONTACT_WORK,
    TOTAL_DRAG_WORK,
    TOTAL_SAMPLES,
    TOTAL_SLIP_WORK,
    TOTAL_STOP_TIME,
    WHEEL_BRAKE_GAIN_ROW,
    WHEEL_INERTIA_ROW,
    WHEEL_LOAD_ROW,
    WHEEL_PUSHOUT_ROW,
    WHEEL_RADIUS_ROW,
    WHEEL_SERIES_BRAKE_TORQUE,
    WHEEL_SERIES_CHAMBER_PRESSURE,
    WHEEL_SERIES_FORCE,
    WHEEL_SERIES_PSEUDO_SLIP,
    WHEEL_SERIES_SLIP,
    WHEEL_SERIES_SPEED,
)
from vdlab.abs_bench.pneumatics import BUILD, HOLD
from vdlab.abs_bench.wheel_kernels import N_SCRATCH_ROWS, coupled_step

# the loop inlines the ECU, pneumatics, wheel and tyre kernels of other modules, which
# numba's cache index does not watch: drop it when one of them is newer
_PACKAGE = Path(__file__).parent
drop_stale_cache(__file__, package_sources(_PACKAGE, _PACKAGE.parent / "tyres"))


@njit(cache=True)
def control_pressure(t, p_cmd, rise_time):
    """Control pressure of the driver's valve at time t after application [Pa]:
    ``p_cmd (1 - exp(-t / τ_c))`` (0 before the application)."""
    if t < 0.0:
        return 0.0
    if rise_time <= 0.0:
        return p_cmd
    return p_cmd * (1.0 - math.exp(-t / rise_time))


@njit(cache=True)
def chamber_step(p, mode, relay_pressure, fill_factor, relay_exhaust_factor, release_factor):
    """Chamber pressure after one step [Pa] for a modulator mode (BUILD/HOLD/RELEASE).

    The factors are ``1 - exp(-dt/τ)`` of the fill, relay-exhaust and modulator-exhaust
    time constants: each lag is advanced exactly over the step.
    """
    if mode == BUILD:
        if relay_pressure >= p:
            return p + (relay_pressure - p) * fill_factor
        return p + (relay_pressure - p) * relay_exhaust_factor
    if mode == HOLD:
        return p
    return p - p * release_factor


@njit(cache=True)
def _record(
    row, time, v, distance, pc, v_ref, omega, radius, pseudo, pressure, torque, force,
    modes, v_floor, series, wheel_series, valve_modes,
):  # fmt: skip
    series[row, SERIES_TIME] = time
    series[row, SERIES_VEHICLE_SPEED] = v
    series[row, SERIES_DISTANCE] = distance
    series[row, SERIES_CONTROL_PRESSURE] = pc
    series[row, SERIES_REFERENCE_SPEED] = v_ref
    for i in range(N_WHEELS):
        u = omega[i] * radius[i]
        wheel_series[WHEEL_SERIES_SPEED, row, i] = u
        wheel_series[WHEEL_SERIES_SLIP, row, i] = (v - u) / max(v, v_floor)
        wheel_series[WHEEL_SERIES_PSEUDO_SLIP, row, i] = pseudo[i]
        wheel_series[WHEEL_SERIES_CHAMBER_PRESSURE, row, i] = pressure[i]
        wheel_series[WHEEL_SERIES_BRAKE_TORQUE, row, i] = torque[i]
        wheel_series[WHEEL_SERIES_FORCE, row, i] = force[i]
        valve_modes[row, i] = modes[i]


@njit(cache=True)
def run_rig(
    rig,
    wheels,
    friction_kinds,
    friction_coefficients,
    friction_sizes,
    pneumatics,
    ecu,
    ecu_wheels,
    ecu_codes,
):
    """Simulate one braking run (the arrays of :func:`vdlab.abs_bench.packing.pack_rig`).

    Returns
    -------
    series : (rows, N_SERIES) time, drum speed, distance, control pressure, reference
    wheel_series : (N_WHEEL_SERIES, rows, 6) wheel speed × radius, true slip, pseudo-slip,
        chamber pressure, brake torque, contact force
    valve_modes : (rows, 6) int8, each chamber's modulator mode
    totals : (N_TOTALS,) the work terms [J], the stop time [s] (-1 if the drums did not
        stop) and the number of recorded rows
    air : (6,) air drawn by each chamber [kg]
    """
    dt = rig[RIG_TIME_STEP]
    n_steps = int(rig[RIG_STEPS])
    out_every = int(rig[RIG_OUTPUT_EVERY])
    v_floor = rig[RIG_SLIP_SPEED_FLOOR]
    stop_speed = rig[RIG_STOP_SPEED]
    end_speed = rig[RIG_END_SPEED]
    end_at = int(rig[RIG_END_AT_LOCK])
    lock_slip = rig[RIG_LOCK_SLIP]
    mass = rig[RIG_EQUIVALENT_MASS]
    drum_radius = rig[RIG_DRUM_RADIUS]
    drag_torque = rig[RIG_DRAG_TORQUE]
    drag_damping = rig[RIG_DRAG_DAMPING]
    radius = wheels[WHEEL_RADIUS_ROW].copy()
    inertia = wheels[WHEEL_INERTIA_ROW].copy()
    load = wheels[WHEEL_LOAD_ROW].copy()
    brake_gain = wheels[WHEEL_BRAKE_GAIN_ROW]
    pushout = wheels[WHEEL_PUSHOUT_ROW].copy()
    steps_per_cycle = ecu_codes[ECU_CODE_STEPS_PER_CYCLE]
    delay_cycles = ecu_codes[ECU_CODE_DELAY_CYCLES]

    n_out = n_steps // out_every + 2
    series = np.empty((n_out, N_SERIES))
    wheel_series = np.empty((N_WHEEL_SERIES, n_out, N_WHEELS))
    valve_modes = np.empty((n_out, N_WHEELS), dtype=np.int8)
    totals = np.zeros(N_TOTALS)
    air = np.zeros(N_WHEELS)

    p_cmd = pneumatics[PNEUMATIC_CONTROL_PRESSURE]
    rise = pneumatics[PNEUMATIC_CONTROL_RISE_TIME]
    p_res = pneumatics[PNEUMATIC_RESERVOIR_PRESSURE]
    line_delay = pneumatics[PNEUMATIC_LINE_DELAY]
    fill_factor = 1.0 - math.exp(-dt / pneumatics[PNEUMATIC_FILL_TIME_CONSTANT])
    relay_exhaust_factor = 1.0 - math.exp(-dt / pneumatics[PNEUMATIC_RELAY_EXHAUST_TIME_CONSTANT])
    release_factor = 1.0 - math.exp(-dt / pneumatics[PNEUMATIC_MODULATOR_EXHAUST_TIME_CONSTANT])
    air_per_pa = pneumatics[PNEUMATIC_AIR_PER_PASCAL]

    v = rig[RIG_INITIAL_SPEED]
    omega = np.empty(N_WHEELS)
    for i in range(N_WHEELS):
        omega[i] = v / radius[i]
    pressure = np.zeros(N_WHEELS)
    torque = np.zeros(N_WHEELS)
    force = np.zeros(N_WHEELS)
    brake_work = np.zeros(N_WHEELS)
    omega_old = np.empty(N_WHEELS)
    scratch = np.zeros((N_SCRATCH_ROWS, N_WHEELS))
    speeds = np.empty(N_WHEELS)
    reference = np.zeros(N_REFERENCE)
    reference[REFERENCE_SPEED] = v
    reference[REFERENCE_ANCHOR_SPEED] = v
    reference[REFERENCE_SLOPE] = ecu[ECU_MINIMUM_REFERENCE_DECELERATION]
    wheel_codes = np.zeros((N_STATE_CODE_ROWS, N_WHEELS), dtype=np.int64)
    wheel_values = np.zeros((N_STATE_VALUE_ROWS, N_WHEELS))
    for i in range(N_WHEELS):
        wheel_values[STATE_PREVIOUS_SPEED_ROW, i] = omega[i] * radius[i]
    history = np.full((delay_cycles + 1, N_WHEELS), BUILD, dtype=np.int64)
    modes = np.full(N_WHEELS, BUILD, dtype=np.int64)
    history_index = 0
    distance = 0.0
    stop_time = -1.0

    _record(
        0, 0.0, v, 0.0, control_pressure(0.0, p_cmd, rise), v, omega, radius,
        wheel_values[STATE_PSEUDO_SLIP_ROW], pressure, torque, force, modes, v_floor,
        series, wheel_series, valve_modes,
    )  # fmt: skip
    row = 1
    for n in range(n_steps):
        t = n * dt
        if n % steps_per_cycle == 0:
            for i in range(N_WHEELS):
                speeds[i] = omega[i] * radius[i]
            ecu_cycle(
                t, speeds, v, pressure, pushout, ecu, ecu_wheels, ecu_codes, reference,
                wheel_codes, wheel_values,
            )  # fmt: skip
            for i in range(N_WHEELS):
                history[history_index, i] = wheel_codes[STATE_REQUEST_ROW, i]
            # the command issued delay_cycles cycles ago reaches the valves now
            oldest = (history_index + 1) % (delay_cycles + 1)
            for i in range(N_WHEELS):
                modes[i] = history[oldest, i]
            history_index = oldest
        relay = min(control_pressure(t + dt - line_delay, p_cmd, rise), p_res)
        for i in range(N_WHEELS):
            p_new = chamber_step(
                pressure[i], modes[i], relay, fill_factor, relay_exhaust_factor, release_factor
            )
            if p_new > pressure[i]:
                air[i] += air_per_pa * (p_new - pressure[i])
            pressure[i] = p_new
            torque[i] = brake_gain[i] * max(p_new - pushout[i], 0.0)
        for i in range(N_WHEELS):
            omega_old[i] = omega[i]
        v_new, drag = coupled_step(
            omega, v, radius, inertia, load, torque, friction_kinds, friction_coefficients,
            friction_sizes, mass, drum_radius, drag_torque, drag_damping, v_floor, dt, force,
            brake_work, scratch,
        )  # fmt: skip
        v_mid = 0.5 * (v + v_new)
        total_force = 0.0
        for i in range(N_WHEELS):
            total_force += force[i]
            totals[TOTAL_BRAKE_WORK] += brake_work[i]
            slip_speed = v_mid - 0.5 * (omega_old[i] + omega[i]) * radius[i]
            totals[TOTAL_SLIP_WORK] += force[i] * slip_speed * dt
        totals[TOTAL_CONTACT_WORK] += total_force * v_mid * dt
        totals[TOTAL_DRAG_WORK] += drag * v_mid * dt
        distance += v_mid * dt
        stopped = v_new <= end_speed
        if end_at == END_AT_FIRST_LOCK:
            for i in range(N_WHEELS):
                if (v_new - omega[i] * radius[i]) / max(v_new, v_floor) >= lock_slip:
                    stopped = True
        elif end_at == END_AT_ALL_STANDING:
            standing = True
            for i in range(N_WHEELS):
                standing = standing and omega[i] == 0.0
            stopped = stopped or standing
        if stopped and v_new <= stop_speed:
            stop_time = t + dt * (v - stop_speed) / max(v - v_new, 1e-300)
        v = v_new
        if stopped or (n + 1) % out_every == 0:
            _record(
                row, (n + 1) * dt, v, distance, control_pressure((n + 1) * dt, p_cmd, rise),
                reference[REFERENCE_SPEED], omega, radius, wheel_values[STATE_PSEUDO_SLIP_ROW],
                pressure, torque, force, modes, v_floor, series, wheel_series, valve_modes,
            )  # fmt: skip
            row += 1
        if stopped:
            break
    totals[TOTAL_STOP_TIME] = stop_time
    totals[TOTAL_SAMPLES] = row
    return series, wheel_series, valve_modes, totals, air
