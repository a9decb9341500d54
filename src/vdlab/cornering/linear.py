"""The linear one-track model, W&P eqs. (11)-(12), solved exactly.

State ``[V_y, r]`` (lateral velocity [m/s], yaw rate [rad/s]), input the steer angle
``delta`` [rad], constant forward speed ``V_x`` (SAE axes, ``docs/conventions.md``):

    m dV_y/dt + (C_f + C_r)/V_x V_y + (m V_x + (C_f b - C_r c)/V_x) r = C_f delta     (11)
    I_z dr/dt + (C_f b - C_r c)/V_x V_y + (C_f b^2 + C_r c^2)/V_x r = C_f b delta    (12)

with the linear tyre, W&P eq. (5), and small-angle slips ``alpha_f = delta - (V_y + b r)/V_x``,
``alpha_r = (c r - V_y)/V_x``.

Notes
-----
Exact solution: the heading ``psi`` (``dpsi/dt = r``) and an exosystem that generates the
steer input (:meth:`~vdlab.cornering.steer.SteerInput.exosystem`) are appended to the
state, giving an autonomous system ``dz/dt = M z``; each step is ``z <- expm(M h) z``
(:mod:`vdlab.integrate.exact_linear`), exact to rounding for step and sine inputs and for
piecewise-linear tables (the ramp slope is reset at every knot, and the steps are aligned
with the knots).

The global position, W&P eqs. (14)-(15), is not linear in ``psi``; it is integrated by
4-point Gauss-Legendre quadrature over every internal step, with the state at the nodes
taken exactly from ``expm(M c_q h) z`` — local error ``O(h^9)``, i.e. at rounding level
for steps up to :data:`MAX_INTERNAL_STEP`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vdlab.cornering.kernels import steer_constants, steer_rows
from vdlab.cornering.outcome import (
    DIVERGED,
    DIVERGENCE_LIMIT,
    FINISHED,
    SolverOutcome,
    describe_stop,
)
from vdlab.cornering.result import (
    FORCE_FRONT_ROW,
    FORCE_REAR_ROW,
    LATERAL_ACCELERATION_ROW,
    OUTPUT_COLUMNS,
    SIDESLIP_ROW,
    SLIP_FRONT_ROW,
    SLIP_REAR_ROW,
    STEER_ROW,
    VY_ROW,
    YAW_RATE_ROW,
)
from vdlab.integrate import (
    apply_transition,
    augmented_exponentials,
    build_time_grid,
    gauss_legendre_rule,
)
from vdlab.integrate.fast_math import FAST_MATH
from vdlab.integrate.small_angle import turned_cos_sin

MAX_INTERNAL_STEP = 1.0e-2
"""Longest quadrature step for the global position [s]; the state itself is exact."""

QUADRATURE_NODES = 4
"""Gauss-Legendre nodes per internal step for the global position [-]."""


def state_matrices(vehicle, speed):
    """State matrix ``A`` [1/s and 1/m] and input vector ``B`` of W&P eqs. (11)-(12).

    Parameters
    ----------
    vehicle : VehicleParameters
    speed : float
        Forward speed ``V_x`` [m/s], > 0.

    Returns
    -------
    A : (2, 2) ndarray
    B : (2,) ndarray
        ``d[V_y, r]/dt = A [V_y, r] + B delta``.
    """
    m, inertia = vehicle.mass, vehicle.yaw_inertia
    b, c = vehicle.cg_to_front, vehicle.cg_to_rear
    cf, cr = vehicle.cornering_stiffness_front, vehicle.cornering_stiffness_rear
    v = float(speed)
    a = np.array(
        [
            [-(cf + cr) / (m * v), -(cf * b - cr * c) / (m * v) - v],
            [-(cf * b - cr * c) / (inertia * v), -(cf * b * b + cr * c * c) / (inertia * v)],
        ]
    )
    return a, np.array([cf / m, cf * b / inertia])


def augmented_matrix(vehicle, speed, exosystem_matrix, exosystem_output):
    """``M`` of ``d[V_y, r, psi, w]/dt = M [V_y, r, psi, w]``, with ``delta = c . w``."""
    a, b = state_matrices(vehicle, speed)
    size = exosystem_matrix.shape[0]
    matrix = np.zeros((3 + size, 3 + size))
    matrix[:2, :2] = a
    matrix[2, 1] = 1.0  # dpsi/dt = r
    matrix[:2, 3:] = np.outer(b, exosystem_output)
    matrix[3:, 3:] = exosystem_matrix
    return matrix


@njit(cache=True, inline="always")
def _position_rates(nodes, z, speed, weights):
    """Gauss-Legendre mean of dX/dt and dY/dt over a step (nodes = expm(M c_q h))."""
    n = z.shape[0]
    mean_x = 0.0
    mean_y = 0.0
    # One exact cosine and sine per step; the nodes' headings are turned from it.
    psi_start = z[2]
    cos_start, sin_start = math.cos(psi_start), math.sin(psi_start)
    for q in range(nodes.shape[0]):
        vy = 0.0
        psi = 0.0
        for j in range(n):
            vy += nodes[q, 0, j] * z[j]
            psi += nodes[q, 2, j] * z[j]
        cos_psi, sin_psi = turned_cos_sin(cos_start, sin_start, psi_start, psi)
        mean_x += weights[q] * (speed * cos_psi - vy * sin_psi)
        mean_y += weights[q] * (vy * cos_psi + speed * sin_psi)
    return mean_x, mean_y


# Fast math: 160 -> 104 ns per step measured (the node sums vectorise).
@njit(cache=True, fastmath=FAST_MATH)
def march_linear(
    table,
    count,
    regular_step,
    regular_substeps,
    regular_transition,
    regular_nodes,
    special_intervals,
    special_offsets,
    special_kinds,
    kind_lengths,
    kind_transitions,
    kind_nodes,
    special_breakpoints,
    reset_values,
    initial_state,
    speed,
    weights,
):
    """Exact march of the augmented state, into the state rows of ``table``.

    Returns ``(valid, steps)``: the number of samples computed before a divergence (the
    states after them are NaN) and of exact steps taken.
    """
    n = initial_state.shape[0]
    out = table[VY_ROW : VY_ROW + 5]
    z = initial_state.copy()
    new = np.empty(n)
    x_pos = 0.0
    y_pos = 0.0
    out[:, 0] = 0.0
    steps = 0
    special = 0
    n_special = special_intervals.shape[0]
    for k in range(count - 1):
        if special < n_special and special_intervals[special] == k:
            for p in range(special_offsets[special], special_offsets[special + 1]):
                kind = special_kinds[p]  # pieces of equal length share their matrices
                rate_x, rate_y = _position_rates(kind_nodes[kind], z, speed, weights)
                x_pos += kind_lengths[kind] * rate_x
                y_pos += kind_lengths[kind] * rate_y
                apply_transition(kind_transitions[kind], z, new)
                z[:] = new
                steps += 1
                knot = special_breakpoints[p]
                if knot >= 0 and reset_values.shape[0] > 0:
                    z[3:] = reset_values[knot]
            special += 1
        else:
            for _ in range(regular_substeps):
                rate_x, rate_y = _position_rates(regular_nodes, z, speed, weights)
                x_pos += regular_step * rate_x
                y_pos += regular_step * rate_y
                apply_transition(regular_transition, z, new)
                z[:] = new
            steps += regular_substeps
        finite = math.isfinite(x_pos) and math.isfinite(y_pos) and math.isfinite(z[2])
        if not (abs(z[0]) < DIVERGENCE_LIMIT and abs(z[1]) < DIVERGENCE_LIMIT and finite):
            out[:, k + 1 :] = np.nan
            return k + 1, steps
        out[0, k + 1] = z[0]
        out[1, k + 1] = z[1]
        out[2, k + 1] = z[2]
        out[3, k + 1] = x_pos
        out[4, k + 1] = y_pos
    return count, steps


# error_model="numpy": no zero-division check (and branch) per division.
@njit(cache=True, error_model="numpy")
def linear_rows(table, valid_stop, car):
    """Slips, axle forces and ``a_y`` of the linear model (W&P eqs. (5), (11)) from the
    state and steer rows, and the argument ``V_y / V_x`` of the sideslip's arctangent.

    ``car`` is ``(b, c, C_f, C_r, 1/m, 1/V_x)``. Returns ``(max |a_y|, finite)`` over the
    samples before ``valid_stop``: the peak found in the same pass.
    """
    b, c, stiffness_f, stiffness_r, inverse_mass, inverse_speed = car
    peak = 0.0
    checksum = 0.0
    for q in range(table.shape[1]):
        vy = table[VY_ROW, q]
        r = table[YAW_RATE_ROW, q]
        alpha_f = table[STEER_ROW, q] - (vy + b * r) * inverse_speed
        alpha_r = (c * r - vy) * inverse_speed
        force_f = stiffness_f * alpha_f
        force_r = stiffness_r * alpha_r
        lateral = (force_f + force_r) * inverse_mass
        table[LATERAL_ACCELERATION_ROW, q] = lateral
        table[SIDESLIP_ROW, q] = vy * inverse_speed
        table[SLIP_FRONT_ROW, q] = alpha_f
        table[SLIP_REAR_ROW, q] = alpha_r
        table[FORCE_FRONT_ROW, q] = force_f
        table[FORCE_REAR_ROW, q] = force_r
        if q < valid_stop:
            peak = max(peak, abs(lateral))
            checksum += lateral
    return peak, math.isfinite(checksum)


def solve_linear(vehicle, steer, speed, times, sample_time, table=None):
    """Exact response of the linear model on the output instants ``times``.

    Parameters
    ----------
    vehicle : VehicleParameters
    steer : SteerInput
    speed : float
        Forward speed ``V_x`` [m/s].
    times : array
        Output instants from :func:`vdlab.integrate.sample_times` [s].
    sample_time : float
        Their nominal spacing [s].
    table : (13, len(times)) array, optional
        Output table whose state rows (``V_y, r, psi, X, Y``) are filled; a new one if None.

    Returns
    -------
    table : (13, len(times)) ndarray
        The state rows filled, NaN after a divergence (above the critical speed).
    outcome : SolverOutcome
    """
    exo_matrix, exo_output, exo_start = steer.exosystem()
    matrix = augmented_matrix(vehicle, speed, exo_matrix, exo_output)
    grid = build_time_grid(times, sample_time, MAX_INTERNAL_STEP, steer.breakpoints)
    fractions, weights = gauss_legendre_rule(QUADRATURE_NODES)
    regular = augmented_exponentials(
        matrix, np.concatenate(([grid.regular_step], fractions * grid.regular_step))
    )
    # Pieces of (nearly) equal length share one set of exponentials: a table sampled on
    # the output grid needs one set, not one per knot. Lengths equal to 1e-15 s are merged.
    kind_lengths, special_kinds = np.unique(np.round(grid.special_lengths, 15), return_inverse=True)
    special = augmented_exponentials(
        matrix, np.concatenate((kind_lengths, np.outer(kind_lengths, fractions).ravel()))
    )
    kind_transitions = np.ascontiguousarray(special[: kind_lengths.size])
    kind_nodes = np.ascontiguousarray(
        special[kind_lengths.size :].reshape(kind_lengths.size, QUADRATURE_NODES, *matrix.shape)
    )
    resets = np.asarray(steer.exosystem_resets(), dtype=float).reshape(-1, exo_start.size)
    initial = np.concatenate((np.zeros(3), exo_start))
    if table is None:
        table = np.empty((len(OUTPUT_COLUMNS), len(grid.times)))
    valid, steps = march_linear(
        table,
        len(grid.times),
        grid.regular_step,
        grid.regular_substeps,
        np.ascontiguousarray(regular[0]),
        np.ascontiguousarray(regular[1:]),
        grid.special_intervals,
        grid.special_offsets,
        special_kinds.astype(np.int64).ravel(),
        kind_lengths,
        kind_transitions,
        kind_nodes,
        grid.special_breakpoints,
        np.ascontiguousarray(resets),
        initial,
        float(speed),
        weights,
    )
    status = FINISHED if valid == len(grid.times) else DIVERGED
    stopped_at = float(grid.times[valid]) if valid < len(grid.times) else None
    outcome = SolverOutcome(
        status=status,
        message=describe_stop(status, stopped_at, int(steps)),
        n_steps=int(steps),
        n_rejected_steps=0,
        n_evaluations=0,
        valid=int(valid),
        stopped_at=stopped_at,
    )
    return table, outcome


def linear_columns(table, times, vehicle, steer, speed, valid_stop):
    """Fill every row of ``table`` but the states: time, steer, the small-angle slips,
    forces, ``a_y`` and sideslip of the linear model.

    Returns ``(max |a_y|, finite)`` over the samples before ``valid_stop``.
    """
    kind, params, table_time, table_steer = steer.kernel_spec()
    steer_rows(table, 0, times.size, times, int(kind), steer_constants(kind, params),
               np.ascontiguousarray(table_time, dtype=float),
               np.ascontiguousarray(table_steer, dtype=float))  # fmt: skip
    car = (
        float(vehicle.cg_to_front),
        float(vehicle.cg_to_rear),
        float(vehicle.cornering_stiffness_front),
        float(vehicle.cornering_stiffness_rear),
        1.0 / vehicle.mass,
        1.0 / speed,
    )
    peak, finite = linear_rows(table, valid_stop, car)
    np.arctan(table[SIDESLIP_ROW], out=table[SIDESLIP_ROW])
    return peak, finite


def simulate_linear(vehicle, steer, speed, times, sample_time):
    """The linear model's run: ``(table, outcome, max |a_y|, finite)``
    (:func:`solve_linear`, then :func:`linear_columns`)."""
    table = np.empty((len(OUTPUT_COLUMNS), times.size))
    table, outcome = solve_linear(vehicle, steer, speed, times, sample_time, table)
    peak, finite = linear_columns(table, times, vehicle, steer, speed, outcome.valid)
    return table, outcome, peak, finite
