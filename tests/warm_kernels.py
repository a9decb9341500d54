"""Compile the labs' numba kernels into numba's on-disk cache before the tests start.

``tests/conftest.py`` runs this file in two processes (one per half of the labs) without
coverage: numba's compiler is Python code, and under the coverage tracer a cold compile
takes about 2.6 times as long (measured: 177 s against 68 s for one cornering test on a
fresh clone). The tests then load the compiled kernels from the cache. A signature this
file does not reach is still compiled by the test that needs it, just more slowly.

Run by hand: ``uv run python tests/warm_kernels.py cornering`` (or ``other``).
"""

import math
import sys

import numpy as np


def cornering_and_handling() -> None:
    from vdlab import cornering, handling
    from vdlab.tyres.lateral import LATERAL_TYRE_MODELS
    from vdlab.tyres.magic_formula import load_tir_preset

    car = cornering.load_preset("passenger-car")
    tir = load_tir_preset("vdlab-example-mf61")
    steers = (
        cornering.StepSteer(0.01),
        cornering.SineSteer(0.01, 0.5),
        cornering.TableSteer([0.0, 0.1, 0.2], [0.0, 0.01, 0.0]),
    )
    for steer in steers:
        for tyre in (*LATERAL_TYRE_MODELS, tir):
            cornering.simulate(car, steer, 20.0, 0.05, tyre=tyre)
        cornering.simulate(car, steer, 20.0, 0.05, model="linear")
    from vdlab.cornering.batch_run import simulate_many

    for steer in steers[:2]:  # the batched kernel (step and sine)
        simulate_many([car, car], [steer, steer], [20.0, 25.0], 0.05, 0.001)
    for tyre in ("dugoff", tir):
        handling.frequency_response(car, 20.0, [1.0], "nonlinear", 0.01, tyre=tyre)
        handling.step_response(car, 20.0, 0.01, model="nonlinear", end_time=0.5, tyre=tyre)


def other_labs() -> None:
    from vdlab import abs_bench, cornering, handling, tyre_table
    from vdlab.tyres.magic_formula import load_tir_preset

    car = cornering.load_preset("passenger-car")
    rig = abs_bench.load_preset("paper-rig")
    tir = load_tir_preset("vdlab-example-mf61")
    for tyre in ("dugoff", tir):  # the closed loop's own kernel
        handling.lane_change(car, 15.0, tyre=tyre)
    for enabled in (False, True):
        abs_bench.simulate(rig, ecu__enabled=enabled, end_time=0.05)
    conditions = abs_bench.conditions.apply_conditions
    abs_bench.simulate(conditions(rig, tyre_file=tir, end_time=0.05))
    abs_bench.simulate(conditions(rig, surface_left="drum", surface_right="asphalt-dry",
                                  end_time=0.05))  # fmt: skip
    tir.forces(slip_ratio=np.array([0.0, 0.05]), slip_angle=np.array([0.0, 0.05]), load=4000.0)
    tyre, table = tyre_table.load_preset("passenger-tyre"), tyre_table.load_preset("paper-rig")
    tyre_table.run_table(tyre, math.radians(3.0), 4000.0)
    tyre_table.run_table(tyre, math.radians(3.0), 4000.0, travel=0.3)
    tyre_table.sweep_table(tyre, np.radians([-2.0, 2.0]), 4000.0)
    tyre_table.measure(table, tyre, np.radians([0.0, 1.0]), 4000.0)


GROUPS = {"cornering": cornering_and_handling, "other": other_labs}

if __name__ == "__main__":
    GROUPS[sys.argv[1]]()
