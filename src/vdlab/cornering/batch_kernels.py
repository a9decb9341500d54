"""Many vehicles of the non-linear one-track model at once: a batched numba kernel.

The model is the one of :mod:`vdlab.cornering.kernels` (W&P eqs. (7), (13)-(17) with the
Dugoff tyre of W&P eq. (6), the same arithmetic as
:func:`~vdlab.cornering.tyre_kernels.dugoff_force`), for ``N`` parameter sets that share
the steer law's shape and the output grid. The layout is a structure of arrays with the
vehicle index innermost: every quantity is a row of ``N`` contiguous floats, and each
stage of the integrator is one loop over the vehicles without a call or a data-dependent
branch (the tyre's two regimes are a select), which LLVM turns into SIMD instructions.

Integration: the classical fixed-step Runge-Kutta method of order 4, ``substeps`` equal
steps per output interval (chosen by the caller from the fastest time constant, see
:func:`vdlab.cornering.batch_run.substeps_for`). The heading's cosine and sine at the
stages come from those at the step's start by the angle-addition formulas with
polynomial ``cos`` and ``sin`` of the small increment (no library call in the vehicle
loop); they are recomputed exactly every :data:`EXACT_TRIG_EVERY` steps, so rounding
cannot drift.

What a run keeps per vehicle: the final state, ``max |a_y|`` over the output samples and
``max(|V_y|, |r|)`` over the steps (which tells the caller whether the polynomial
increments stayed small and the run stayed below the divergence limit; a vehicle for
which either fails is run again by the single-run model).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vdlab.cornering.steer import SINE_KIND
from vdlab.integrate.fast_math import FAST_MATH
from vdlab.integrate.small_angle import small_cos_sin

(CG_TO_FRONT, CG_TO_REAR, INVERSE_MASS, INVERSE_INERTIA, SPEED, INVERSE_SPEED, STIFFNESS_FRONT,
 STIFFNESS_REAR, PEAK_FRONT, PEAK_REAR, STEER_AMPLITUDE, STEER_TAN, STEER_COS) = range(13)  # fmt: skip
"""Rows of the ``(PARAMETER_ROWS, N)`` parameter array: ``b``, ``c`` [m], ``1/m`` [1/kg],
``1/I_z`` [1/(kg m^2)], ``V_x`` [m/s], ``1/V_x`` [s/m], axle cornering stiffnesses
[N/rad], axle force peaks ``mu F_z`` [N], and the steer: a step's angle [rad], its tangent
and cosine; a sine's amplitude [rad] (tangent and cosine unused)."""

PARAMETER_ROWS = 13

(VY, YAW_RATE, HEADING, X_POSITION, Y_POSITION, PEAK, LARGEST, LARGEST_YAW_RATE, COS_PSI,
 SIN_PSI, STAGE_VY, STAGE_R, STAGE_TURN, SUM_VY, SUM_R, SUM_PSI, SUM_X, SUM_Y, K_VY, K_R,
 TAN_NOW, COS_NOW, TAN_MID, COS_MID, TAN_END, COS_END) = range(26)  # fmt: skip
"""Rows of the ``(WORK_ROWS, N)`` work array: the state ``V_y, r, psi, X, Y`` [m/s, rad/s,
rad, m, m], ``max |a_y|`` [m/s^2], ``max(|V_y|, |r|)``, ``max |r|``, ``cos(psi_n)``, ``sin(psi_n)``,
the stage state and heading increment, the Runge-Kutta sums, a stage's rates, and the steer's tangent and
cosine at the step's start, middle and end. Each loop over the vehicles stores at most
six rows: LLVM vectorises a loop only within a limit of run-time overlap checks."""

WORK_ROWS = 26

EXACT_TRIG_EVERY = 64
"""Steps between exact recomputations of ``cos(psi)``, ``sin(psi)`` [-]."""


@njit(cache=True, inline="always")
def _dugoff(tan_alpha, peak, stiffness):
    """W&P eq. (6), as :func:`~vdlab.cornering.tyre_kernels.dugoff_force` computes it,
    written as a select of its two regimes."""
    magnitude = abs(tan_alpha)
    linear = stiffness * tan_alpha
    ratio = peak / (2.0 * stiffness * magnitude)
    saturated = math.copysign(peak * (1.0 - 0.5 * ratio), tan_alpha)
    return linear if 2.0 * stiffness * magnitude <= peak else saturated


@njit(cache=True, inline="always")
def _rates(i, vy, r, heading_offset, tan_delta, cos_delta, p, w):
    """``(dV_y/dt, dr/dt, dX/dt, dY/dt, a_y)`` of vehicle ``i`` (W&P eqs. (7), (13)-(17))
    at a stage with heading ``psi_n + heading_offset``."""
    inverse_speed = p[INVERSE_SPEED, i]
    b, c = p[CG_TO_FRONT, i], p[CG_TO_REAR, i]
    u_front = (b * r + vy) * inverse_speed
    tan_front = (tan_delta - u_front) / (1.0 + u_front * tan_delta)
    tan_rear = (c * r - vy) * inverse_speed
    force_f = _dugoff(tan_front, p[PEAK_FRONT, i], p[STIFFNESS_FRONT, i])
    force_r = _dugoff(tan_rear, p[PEAK_REAR, i], p[STIFFNESS_REAR, i])
    front = force_f * cos_delta
    lateral = (front + force_r) * p[INVERSE_MASS, i]
    yaw = (b * front - c * force_r) * p[INVERSE_INERTIA, i]
    speed = p[SPEED, i]
    cos_d, sin_d = small_cos_sin(heading_offset)
    cos_psi, sin_psi = w[COS_PSI, i], w[SIN_PSI, i]
    cos_stage = cos_psi * cos_d - sin_psi * sin_d
    sin_stage = sin_psi * cos_d + cos_psi * sin_d
    d_x = speed * cos_stage - vy * sin_stage
    d_y = vy * cos_stage + speed * sin_stage
    return lateral - speed * r, yaw, d_x, d_y, lateral


@njit(cache=True, inline="always")
def _sine_rows(t, p, w, tan_row, cos_row, omega):
    """A sine steer's tangent and cosine at ``t`` per vehicle, as the single run's
    :func:`~vdlab.cornering.kernels.steer_at` computes them (``cos = sqrt(1 - sin^2)``)."""
    wave = math.sin(omega * t)
    for i in range(p.shape[1]):
        sin_delta = math.sin(p[STEER_AMPLITUDE, i] * wave)
        cos_delta = math.sqrt(1.0 - sin_delta * sin_delta)
        w[cos_row, i] = cos_delta
        w[tan_row, i] = sin_delta / cos_delta


@njit(cache=True, inline="always")
def _stage_rates(p, w, tan_row, cos_row, first, weight):
    """The rates of every vehicle at the stage state (the state itself for the ``first``
    stage): into the ``K_*`` rows, and added to the Runge-Kutta sums with ``weight``
    (``first``: the sums start)."""
    for i in range(p.shape[1]):
        if first:
            vy, r, turn = w[VY, i], w[YAW_RATE, i], 0.0
            sum_vy = sum_r = sum_x = sum_y = 0.0
        else:
            vy, r, turn = w[STAGE_VY, i], w[STAGE_R, i], w[STAGE_TURN, i]
            sum_vy, sum_r, sum_x, sum_y = w[SUM_VY, i], w[SUM_R, i], w[SUM_X, i], w[SUM_Y, i]
        k_vy, k_r, k_x, k_y, lateral = _rates(i, vy, r, turn, w[tan_row, i], w[cos_row, i], p, w)
        w[SUM_VY, i] = sum_vy + weight * k_vy
        w[SUM_R, i] = sum_r + weight * k_r
        w[SUM_X, i] = sum_x + weight * k_x
        w[SUM_Y, i] = sum_y + weight * k_y
        w[K_VY, i] = k_vy
        w[K_R, i] = lateral if first else k_r  # the first stage's a_y, for the peak


@njit(cache=True, inline="always")
def _next_stage(p, w, first, weight, advance):
    """The next stage's state ``y_n + advance k`` and heading increment, and the heading
    rate ``r`` of this stage added to its sum with ``weight``."""
    for i in range(p.shape[1]):
        if first:
            r_stage, k_r, sum_psi = w[YAW_RATE, i], w[SUM_R, i], 0.0
        else:
            r_stage, k_r, sum_psi = w[STAGE_R, i], w[K_R, i], w[SUM_PSI, i]
        vy, r = w[VY, i], w[YAW_RATE, i]
        k_vy = w[K_VY, i]
        w[SUM_PSI, i] = sum_psi + weight * r_stage
        w[STAGE_TURN, i] = advance * r_stage
        w[STAGE_VY, i] = vy + advance * k_vy
        w[STAGE_R, i] = r + advance * k_r


@njit(cache=True, inline="always")
def _finish_step(p, w, sixth):
    """The step: ``y_n + h/6 (k1 + 2 k2 + 2 k3 + k4)`` (the sums), and ``cos(psi)``,
    ``sin(psi)`` turned by the heading's increment. (Two loops: each stores at most six
    rows, within LLVM's limit of run-time overlap checks for vectorising a loop.)"""
    for i in range(p.shape[1]):
        w[VY, i] = w[VY, i] + sixth * w[SUM_VY, i]
        w[YAW_RATE, i] = w[YAW_RATE, i] + sixth * w[SUM_R, i]
        w[X_POSITION, i] = w[X_POSITION, i] + sixth * w[SUM_X, i]
        w[Y_POSITION, i] = w[Y_POSITION, i] + sixth * w[SUM_Y, i]
    for i in range(p.shape[1]):
        turn = sixth * (w[SUM_PSI, i] + w[STAGE_R, i])
        cos_psi, sin_psi = w[COS_PSI, i], w[SIN_PSI, i]
        cos_d, sin_d = small_cos_sin(turn)
        w[HEADING, i] = w[HEADING, i] + turn
        w[COS_PSI, i] = cos_psi * cos_d - sin_psi * sin_d
        w[SIN_PSI, i] = sin_psi * cos_d + cos_psi * sin_d


@njit(cache=True, inline="always")
def _track(p, w, record):
    """``max |a_y|`` (the first stage's, in ``K_R``, at an output sample: ``record`` 1),
    ``max(|V_y|, |r|)`` and ``max |r|`` of the step's start."""
    for i in range(p.shape[1]):
        peak, largest, lateral = w[PEAK, i], w[LARGEST, i], w[K_R, i]
        vy, r, largest_r = w[VY, i], w[YAW_RATE, i], w[LARGEST_YAW_RATE, i]
        w[PEAK, i] = max(peak, record * abs(lateral))
        w[LARGEST, i] = max(largest, max(abs(vy), abs(r)))
        w[LARGEST_YAW_RATE, i] = max(largest_r, abs(r))


# Fast math: 30 % more vehicle-steps per CPU-second measured, agreement unchanged.
@njit(cache=True, nogil=True, error_model="numpy", fastmath=FAST_MATH)
def integrate_many(p, steer_kind, omega, sample_time, samples, substeps, w):
    """Integrate ``N`` vehicles from straight running over ``samples`` output instants.

    Parameters
    ----------
    p : (PARAMETER_ROWS, N) float array
        The vehicles, rows :data:`CG_TO_FRONT` ... :data:`STEER_COS`.
    steer_kind : int
        ``STEP_KIND`` or ``SINE_KIND`` (:mod:`vdlab.cornering.steer`).
    omega : float
        A sine's ``2 pi f`` [rad/s] (unused for a step).
    sample_time : float
        Output spacing [s]; the samples are ``0, h, ..., (samples - 1) h``.
    samples : int
        Output instants, the first at t = 0 [-].
    substeps : int
        Runge-Kutta steps per output interval [-].
    w : (WORK_ROWS, N) float array
        Work rows (:func:`new_work`); on return, rows :data:`VY` ... :data:`Y_POSITION`
        hold the state at the last sample, :data:`PEAK` ``max |a_y|`` over the samples
        [m/s^2], :data:`LARGEST` ``max(|V_y|, |r|)`` and :data:`LARGEST_YAW_RATE`
        ``max |r|`` over the steps (NaN if a state was NaN).
    """
    n = p.shape[1]
    h = sample_time / substeps
    half, sixth = 0.5 * h, h / 6.0
    sine = steer_kind == SINE_KIND
    for i in range(n):
        w[TAN_NOW, i] = w[TAN_MID, i] = w[TAN_END, i] = p[STEER_TAN, i]
        w[COS_NOW, i] = w[COS_MID, i] = w[COS_END, i] = p[STEER_COS, i]
    if sine:
        _sine_rows(0.0, p, w, TAN_END, COS_END, omega)
    for step in range((samples - 1) * substeps):
        sample = step // substeps
        within = step - sample * substeps
        t = sample * sample_time + within * h
        if sine:  # the end of the last step is this step's start
            w[TAN_NOW] = w[TAN_END]
            w[COS_NOW] = w[COS_END]
            _sine_rows(t + half, p, w, TAN_MID, COS_MID, omega)
            _sine_rows(t + h, p, w, TAN_END, COS_END, omega)
        if step % EXACT_TRIG_EVERY == 0:
            for i in range(n):
                w[COS_PSI, i] = math.cos(w[HEADING, i])
                w[SIN_PSI, i] = math.sin(w[HEADING, i])
        _stage_rates(p, w, TAN_NOW, COS_NOW, True, 1.0)
        _track(p, w, 1.0 if within == 0 else 0.0)  # the step starts at an output sample
        _next_stage(p, w, True, 1.0, half)
        _stage_rates(p, w, TAN_MID, COS_MID, False, 2.0)
        _next_stage(p, w, False, 2.0, half)
        _stage_rates(p, w, TAN_MID, COS_MID, False, 2.0)
        _next_stage(p, w, False, 2.0, h)
        _stage_rates(p, w, TAN_END, COS_END, False, 1.0)
        _finish_step(p, w, sixth)
    _stage_rates(p, w, TAN_END, COS_END, True, 1.0)  # the last sample
    _track(p, w, 1.0)


def new_work(vehicles: int) -> np.ndarray:
    """The zeroed ``(WORK_ROWS, vehicles)`` work array of :func:`integrate_many`."""
    return np.zeros((WORK_ROWS, vehicles))
