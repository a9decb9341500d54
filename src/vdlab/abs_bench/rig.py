"""The rig assembled: pack the parameters, run the numba loop, wrap the result."""

from __future__ import annotations

import numpy as np

from vdlab.abs_bench.kernels import run_rig
from vdlab.abs_bench.metrics import compute_metrics
from vdlab.abs_bench.packing import (
    BYTES_PER_SAMPLE,
    ENERGY_TOTALS,
    SERIES_CONTROL_PRESSURE,
    SERIES_DISTANCE,
    SERIES_REFERENCE_SPEED,
    SERIES_TIME,
    SERIES_VEHICLE_SPEED,
    TOTAL_SAMPLES,
    TOTAL_STOP_TIME,
    WHEEL_SERIES_BRAKE_TORQUE,
    WHEEL_SERIES_CHAMBER_PRESSURE,
    WHEEL_SERIES_FORCE,
    WHEEL_SERIES_PSEUDO_SLIP,
    WHEEL_SERIES_SLIP,
    WHEEL_SERIES_SPEED,
    pack_rig,
    sample_count,
    step_count,
)
from vdlab.abs_bench.parameters import RigParameters
from vdlab.abs_bench.results import AbsRunResult
from vdlab.budget import (
    MAX_FIXED_STEPS,
    MAX_OUTPUT_BYTES,
    MAX_SAMPLES,
    require_within_budget,
)
from vdlab.errors import NonFiniteResultError


def simulate(parameters: RigParameters | None = None, **changes) -> AbsRunResult:
    """Run one braking experiment on the simulated ABS workbench.

    Parameters
    ----------
    parameters : RigParameters, optional
        The rig and the run (default: ``RigParameters()``, the paper rig's values).
    **changes
        Field replacements passed to :meth:`RigParameters.replace`, e.g.
        ``ecu__enabled=False``, ``pneumatics__control_pressure=4e5``,
        ``wheel_2r__vertical_load=3000``.

    Returns
    -------
    AbsRunResult
        The measurements from brake application (t = 0) until the drums stop (or
        ``end_time``), with their :class:`~vdlab.abs_bench.metrics.AbsMetrics`.

    Notes
    -----
    Fixed-step, linearly implicit integration of the six wheels and the drums with a
    Coulomb lock (see :mod:`vdlab.abs_bench.dynamics`), exact first-order pneumatic
    factors and a sampled ECU; the step ``time_step`` must divide the ECU cycle.
    Convergence with the step is shown by ``benchmarks/abs_speed.py``.
    """
    p = parameters if parameters is not None else RigParameters()
    if changes:
        p = p.replace(**changes)
    return run_parameters(p)


MAX_RIG_STEPS = 20_000_000
"""Most integration steps one rig run may take [-]: about 20 s of computing on a shared
two-core machine, 330 times the paper run at the default step (the shared ceiling is
:data:`vdlab.budget.MAX_FIXED_STEPS`)."""


def check_budget(p: RigParameters) -> None:
    """Refuse, before it starts, a run that would exceed the work budgets: steps
    (:data:`MAX_RIG_STEPS`), recorded samples (:data:`vdlab.budget.MAX_SAMPLES`) and
    output memory (:data:`vdlab.budget.MAX_OUTPUT_BYTES`)."""
    steps = step_count(p.end_time, p.time_step)
    require_within_budget(
        "time_step", steps, min(MAX_RIG_STEPS, MAX_FIXED_STEPS), "integration steps",
        f"raise time_step (now {p.time_step:g} s) or shorten end_time (now {p.end_time:g} s)",
    )  # fmt: skip
    samples = sample_count(p)
    advice = f"raise output_step (now {p.output_step:g} s) or shorten end_time"
    require_within_budget("output_step", samples, MAX_SAMPLES, "recorded samples", advice)
    require_within_budget(
        "output_step", samples * BYTES_PER_SAMPLE, MAX_OUTPUT_BYTES, "bytes of output", advice
    )


def _require_finite_result(result) -> None:
    for name in ("vehicle_speed", "distance", "wheel_speed", "chamber_pressure"):
        values = getattr(result, name)
        if not np.all(np.isfinite(values)):
            raise NonFiniteResultError(
                f"{name}: the run produced non-finite values; the parameters lie inside their "
                "ranges, so this is a defect of the model, please report it with the rig",
                name,
            )


def run_parameters(
    p: RigParameters, end_speed: float | None = None, end_at: str | None = None
) -> AbsRunResult:
    """Run the rig ``p`` as it is (no changes); ``end_speed`` [m/s] ends the run early
    when the drum speed falls to it, ``end_at`` ("first-lock", "all-standing") at a lock
    (see :func:`~vdlab.abs_bench.packing.pack_rig`).

    Raises
    ------
    WorkBudgetError
        The run would exceed a work budget (:func:`check_budget`).
    NonFiniteResultError
        The run produced NaN or infinity.
    """
    check_budget(p)
    series, wheel_series, modes, totals, air = run_rig(**pack_rig(p, end_speed, end_at))
    rows = int(totals[TOTAL_SAMPLES])
    cut = slice(0, rows)
    time = series[cut, SERIES_TIME].copy()
    v = series[cut, SERIES_VEHICLE_SPEED].copy()
    distance = series[cut, SERIES_DISTANCE].copy()
    u = wheel_series[WHEEL_SERIES_SPEED, cut].copy()
    radius = np.array([w.radius for w in p.wheels])
    inertia = np.array([w.inertia for w in p.wheels])
    energies = {name: float(totals[k]) for name, k in ENERGY_TOTALS.items()}
    omega_end = u[-1] / radius
    energies["initial_kinetic_energy_drums"] = 0.5 * p.equivalent_mass * p.initial_speed**2
    energies["final_kinetic_energy_drums"] = 0.5 * p.equivalent_mass * float(v[-1]) ** 2
    energies["initial_kinetic_energy_wheels"] = float(
        np.sum(0.5 * inertia * (p.initial_speed / radius) ** 2)
    )
    energies["final_kinetic_energy_wheels"] = float(np.sum(0.5 * inertia * omega_end**2))
    stop_time = float(totals[TOTAL_STOP_TIME])
    valve_mode = modes[cut].copy()
    metrics = compute_metrics(
        time,
        v,
        u,
        distance=distance,
        valve_mode=valve_mode,
        stop_time=stop_time if stop_time >= 0 else None,
        stop_speed=p.stop_speed,
        lock_slip=p.lock_slip,
        air_used=float(np.sum(air)),
    )
    result = AbsRunResult(
        time=time,
        vehicle_speed=v,
        distance=distance,
        control_pressure=series[cut, SERIES_CONTROL_PRESSURE].copy(),
        reference_speed=series[cut, SERIES_REFERENCE_SPEED].copy(),
        wheel_speed=u,
        slip=wheel_series[WHEEL_SERIES_SLIP, cut].copy(),
        pseudo_slip=wheel_series[WHEEL_SERIES_PSEUDO_SLIP, cut].copy(),
        chamber_pressure=wheel_series[WHEEL_SERIES_CHAMBER_PRESSURE, cut].copy(),
        brake_torque=wheel_series[WHEEL_SERIES_BRAKE_TORQUE, cut].copy(),
        longitudinal_force=wheel_series[WHEEL_SERIES_FORCE, cut].copy(),
        valve_mode=valve_mode,
        energies=energies,
        air_used=air.copy(),
        metrics=metrics,
        parameters=p,
    )
    _require_finite_result(result)
    return result
