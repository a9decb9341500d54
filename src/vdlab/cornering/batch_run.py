"""Many non-linear cornering runs at once, by the batched kernel (:mod:`.batch_kernels`).

:func:`simulate_many` runs ``N`` vehicles (any masses, inertias, geometry, stiffnesses,
friction, speeds and step or sine amplitudes) that share the steer law's shape (a step,
or a sine of one frequency), the Dugoff tyre of W&P eq. (6) and the output grid. It keeps
what a batch table reports of each run — the last sample of every output column, the
peak ``|a_y|`` over the samples and how the run ended — not the time series.

The single run (:func:`vdlab.cornering.simulate`) integrates with adaptive DOP853 at
rtol = atol = 1e-10; here every vehicle takes the same fixed Runge-Kutta-4 steps,
:func:`substeps_for` per output interval, so that ``h |lambda_max| <= 0.05`` for the
fastest eigenvalue of every vehicle's linearised model (and ``h <= 1/(20 pi f)`` for a
sine). The two agree within 1e-8 rad/s in yaw rate (``tests/batch``). A vehicle whose run
leaves what the fixed steps cover — a state beyond the divergence limit, a non-finite
value, or a heading increment per step above 0.2 rad — gets None: its caller runs it by
the single-run model, which reports such runs in full.
"""

from __future__ import annotations

import math

import numpy as np

from vdlab.budget import MAX_FIXED_STEPS
from vdlab.cornering import batch_kernels as bk
from vdlab.cornering.kernels import car_constants, steer_constants
from vdlab.cornering.nonlinear import first_step
from vdlab.cornering.outcome import DIVERGENCE_LIMIT, FINISHED, SolverOutcome
from vdlab.cornering.result import OUTPUT_COLUMNS, CorneringResult
from vdlab.cornering.steer import SINE_KIND, STEP_KIND, SineSteer, StepSteer
from vdlab.cornering.tyre_choice import axle_tyres
from vdlab.cornering.tyre_kernels import FRICTION, FRONT, LOAD, REAR, STIFFNESS
from vdlab.integrate import sample_times
from vdlab.integrate.sampling import GRID_TOLERANCE
from vdlab.integrate.small_angle import SMALL_ANGLE

LANES = 128
"""Vehicles per kernel call [-]: the 26 work rows x 128 x 8 B = 25 kB stay in a core's L1
data cache (256 lanes measured 35 % slower here)."""

STEP_EIGENVALUE_PRODUCT = 0.05
"""Largest ``h |lambda_max|`` of a Runge-Kutta-4 step [-]: the method's local error is then
~ (0.05)^5 / 120 ~ 3e-9 of the fast mode per step, far inside 1e-8 rad/s after thousands of
steps (the tests compare with the single run)."""

MAX_HEADING_INCREMENT = SMALL_ANGLE
"""Largest heading change in one step [rad] for the kernel's polynomial cosine and sine
(:mod:`vdlab.integrate.small_angle`)."""


def batchable(steer, tyre, end_time: float, sample_time: float) -> bool:
    """Whether runs with this steer input, tyre and grid can take the batched kernel: a
    step or sine steer, the Dugoff tyre by name, and ``end_time`` a whole number of
    ``sample_time`` (a uniform grid)."""
    if type(steer) not in (StepSteer, SineSteer) or not isinstance(tyre, str):
        return False
    if tyre != "dugoff":
        return False
    intervals = float(end_time) / float(sample_time)
    return abs(intervals - round(intervals)) <= GRID_TOLERANCE and round(intervals) >= 1


def substeps_for(vehicles, steers, speeds, sample_time: float) -> int:
    """Runge-Kutta steps per output interval for a group [-] (see the module docstring)."""
    largest_step = min(
        first_step(vehicle, steer, speed) * (10.0 * STEP_EIGENVALUE_PRODUCT)
        for vehicle, steer, speed in zip(vehicles, steers, speeds, strict=True)
    )  # first_step is 0.1 / |lambda_max| (and 0.1 / (2 pi f)), capped at 0.5 s
    return max(1, math.ceil(float(sample_time) / largest_step - 1e-9))


def simulate_many(vehicles, steers, speeds, end_time, sample_time=0.001) -> list:
    """The non-linear runs of many vehicles with the Dugoff tyre, batched.

    Parameters
    ----------
    vehicles : sequence of VehicleParameters
    steers : sequence of StepSteer, or of SineSteer of one frequency
    speeds : sequence of float
        Forward speeds [m/s], checked by the caller
        (:func:`vdlab.cornering.ranges.check_run_inputs`).
    end_time, sample_time : float
        The shared output grid [s]; :func:`batchable` must hold.

    Returns
    -------
    list
        Per vehicle a :class:`~vdlab.cornering.CorneringResult` of the non-linear model
        whose ``columns`` hold the last sample only (and ``peak_lateral_acceleration``
        the peak over all samples), or None where the single run must decide (see the
        module docstring).
    """
    vehicles, steers = list(vehicles), list(steers)
    speeds = [float(speed) for speed in speeds]
    if not vehicles:
        return []
    kinds = {steer.kernel_spec()[0] for steer in steers}
    frequencies = {getattr(steer, "frequency", None) for steer in steers}
    if len(kinds) != 1 or len(frequencies) != 1:
        raise ValueError("simulate_many needs one steer kind (and one sine frequency)")
    kind = kinds.pop()
    times = sample_times(end_time, sample_time)
    substeps = substeps_for(vehicles, steers, speeds, sample_time)
    if (times.size - 1) * substeps > MAX_FIXED_STEPS:
        return [None] * len(vehicles)
    tyres = [axle_tyres(vehicle, "dugoff") for vehicle in vehicles]
    results: list = []
    for start in range(0, len(vehicles), LANES):
        lanes = slice(start, start + LANES)
        results += _run_lanes(steers[lanes], speeds[lanes], tyres[lanes], kind, times,
                              float(sample_time), substeps)  # fmt: skip
    return results


def parameter_rows(steers, speeds, tyres) -> np.ndarray:
    """The ``(PARAMETER_ROWS, N)`` parameters of :func:`.batch_kernels.integrate_many`,
    the same floats the single run's kernels read (the vehicles as ``tyres[i].vehicle``,
    :func:`~vdlab.cornering.tyre_choice.axle_tyres`)."""
    p = np.zeros((bk.PARAMETER_ROWS, len(tyres)))
    for i, (steer, speed, tyre) in enumerate(zip(steers, speeds, tyres, strict=True)):
        car = car_constants(tyre.vehicle, speed)
        p[bk.CG_TO_FRONT : bk.INVERSE_SPEED + 1, i] = car
        table = tyre.table
        p[bk.STIFFNESS_FRONT, i] = table[FRONT, STIFFNESS]
        p[bk.STIFFNESS_REAR, i] = table[REAR, STIFFNESS]
        p[bk.PEAK_FRONT, i] = table[FRONT, FRICTION] * table[FRONT, LOAD]
        p[bk.PEAK_REAR, i] = table[REAR, FRICTION] * table[REAR, LOAD]
        kind, params, _, _ = steer.kernel_spec()
        amplitude, tangent, cosine = steer_constants(kind, params)
        p[bk.STEER_AMPLITUDE, i] = amplitude
        if kind == STEP_KIND:
            p[bk.STEER_TAN, i], p[bk.STEER_COS, i] = tangent, cosine
    return p


def _run_lanes(steers, speeds, tyres, kind, times, sample_time, substeps) -> list:
    from vdlab.cornering.simulation import output_columns

    p = parameter_rows(steers, speeds, tyres)
    omega = steer_constants(kind, steers[0].kernel_spec()[1])[1] if kind == SINE_KIND else 0.0
    work = bk.new_work(len(tyres))
    bk.integrate_many(p, kind, omega, sample_time, times.size, substeps, work)
    steps = (times.size - 1) * substeps
    h = sample_time / substeps
    results = []
    for i, (steer, speed, tyre) in enumerate(zip(steers, speeds, tyres, strict=True)):
        state = work[bk.VY : bk.Y_POSITION + 1, i]
        largest, peak = float(work[bk.LARGEST, i]), float(work[bk.PEAK, i])
        covered = (
            np.all(np.isfinite(state))
            and math.isfinite(peak)
            and largest < DIVERGENCE_LIMIT
            and float(work[bk.LARGEST_YAW_RATE, i]) * h <= MAX_HEADING_INCREMENT
        )
        if not covered:
            results.append(None)
            continue
        last = output_columns(tyre.vehicle, steer, speed, times[-1:], state[:, None],
                              "nonlinear", tyre)  # fmt: skip
        if not all(math.isfinite(float(values[0])) for values in last.values()):
            results.append(None)
            continue
        outcome = SolverOutcome(
            status=FINISHED,
            message=f"reached the end time in {steps:,} fixed Runge-Kutta-4 steps (batched)",
            n_steps=steps,
            n_rejected_steps=0,
            n_evaluations=4 * steps,
            valid=int(times.size),
        )
        results.append(
            CorneringResult(
                model="nonlinear",
                tyre=tyre.label,
                vehicle=tyre.vehicle,
                steer=steer,
                speed=speed,
                columns={name: last[name] for name in OUTPUT_COLUMNS},
                outcome=outcome,
                peak_lateral_acceleration=peak,
                tyres=tyre,
            )
        )
    return results
