"""Throughput of the batched non-linear cornering kernel in vehicle-steps per second.

Run with ``uv run python benchmarks/cornering_batch_kernel.py [--vehicles 1024]
[--end-time 10] [--rounds 3]``. One vehicle-step is one vehicle advanced by one output
interval (1 ms here; the kernel takes one Runge-Kutta-4 step per interval at this grid).
Printed side by side, in interleaved rounds (the machine may be shared):

* ``kernel, 1 thread``: :func:`vdlab.cornering.batch_kernels.integrate_many` over the
  vehicles in chunks of :data:`~vdlab.cornering.batch_run.LANES` lanes;
* ``kernel, N threads``: the same chunks on a thread pool (the kernel releases the GIL);
* ``simulate_many``: the kernel plus each vehicle's last-sample columns and result;
* ``single runs``: :func:`vdlab.cornering.simulate` vehicle by vehicle (adaptive DOP853
  with dense output; a sample of the vehicles), counted in the same unit: samples.

Wall-clock figures (best round and the range) and, for the one-thread figures, CPU time
(which other work on the machine does not add to). The goal is 5e7 vehicle-steps/s on 2
cores. The script also checks the kernel against the single runs (max |delta r|).
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from vdlab.cornering import StepSteer, load_preset, simulate
from vdlab.cornering import batch_kernels as kernels
from vdlab.cornering.batch_run import LANES, parameter_rows, simulate_many
from vdlab.cornering.steer import STEP_KIND
from vdlab.cornering.tyre_choice import axle_tyres

SAMPLE_TIME = 0.001
SINGLE_SAMPLE = 32
"""Vehicles run one by one for the single-run figure and the accuracy check."""


def fleet(count: int):
    """``count`` vehicles: masses 0.8-1.3 x, stiffness ratios 0.8-1.2, speeds 10-35 m/s."""
    generator = np.random.default_rng(5)
    base = load_preset("passenger-car")
    vehicles, speeds = [], []
    for mass, stiffness, speed in zip(generator.uniform(0.8, 1.3, count),
                                      generator.uniform(0.8, 1.2, count),
                                      generator.uniform(10.0, 35.0, count), strict=True):  # fmt: skip
        vehicles.append(base.replace(
            mass=base.mass * mass, yaw_inertia=base.yaw_inertia * mass,
            cornering_stiffness_rear=base.cornering_stiffness_rear * stiffness,
        ))  # fmt: skip
        speeds.append(float(speed))
    return vehicles, speeds


def kernel_chunks(vehicles, speeds, steer):
    tyres = [axle_tyres(vehicle, "dugoff") for vehicle in vehicles]
    steers = [steer] * len(vehicles)
    return [
        parameter_rows(steers[start : start + LANES], speeds[start : start + LANES],
                       tyres[start : start + LANES])
        for start in range(0, len(vehicles), LANES)
    ]  # fmt: skip


def run_chunk(parameters, samples):
    work = kernels.new_work(parameters.shape[1])
    kernels.integrate_many(parameters, STEP_KIND, 0.0, SAMPLE_TIME, samples, 1, work)
    return work


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--vehicles", type=int, default=1024)
    parser.add_argument("--end-time", type=float, default=10.0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=3)
    options = parser.parse_args()
    steer = StepSteer(0.03)
    vehicles, speeds = fleet(options.vehicles)
    samples = int(round(options.end_time / SAMPLE_TIME)) + 1
    steps = (samples - 1) * options.vehicles
    chunks = kernel_chunks(vehicles, speeds, steer)
    run_chunk(chunks[0], 3)  # load the kernel
    simulate(vehicles[0], steer, speeds[0], 0.1)
    pool = ThreadPoolExecutor(max_workers=options.threads)
    figures = {"kernel, 1 thread": [], f"kernel, {options.threads} threads": [],
               "simulate_many": [], "single runs": []}  # fmt: skip
    cpu = {"kernel, 1 thread": [], "single runs": []}
    for _ in range(options.rounds):
        start, start_cpu = time.perf_counter(), time.process_time()
        for parameters in chunks:
            run_chunk(parameters, samples)
        figures["kernel, 1 thread"].append(steps / (time.perf_counter() - start))
        cpu["kernel, 1 thread"].append(steps / (time.process_time() - start_cpu))
        start = time.perf_counter()
        list(pool.map(run_chunk, chunks, [samples] * len(chunks)))
        figures[f"kernel, {options.threads} threads"].append(steps / (time.perf_counter() - start))
        start = time.perf_counter()
        batched = simulate_many(vehicles, [steer] * len(vehicles), speeds, options.end_time,
                                SAMPLE_TIME)  # fmt: skip
        figures["simulate_many"].append(steps / (time.perf_counter() - start))
        start, start_cpu = time.perf_counter(), time.process_time()
        singles = [simulate(vehicle, steer, speed, options.end_time, SAMPLE_TIME)
                   for vehicle, speed in zip(vehicles[:SINGLE_SAMPLE], speeds[:SINGLE_SAMPLE],
                                             strict=True)]  # fmt: skip
        single_steps = (samples - 1) * SINGLE_SAMPLE
        figures["single runs"].append(single_steps / (time.perf_counter() - start))
        cpu["single runs"].append(single_steps / (time.process_time() - start_cpu))
    pool.shutdown()
    deviation = max(abs(b.final["yaw_rate"] - s.final["yaw_rate"])
                    for b, s in zip(batched, singles, strict=False))  # fmt: skip
    print(f"{options.vehicles:,} vehicles x {options.end_time:g} s at {SAMPLE_TIME * 1e3:g} ms "
          f"(step steer), {LANES} lanes per kernel call; vehicle-steps per second:")  # fmt: skip
    for name, values in figures.items():
        extra = ""
        if name in cpu:
            extra = f"   per CPU-second {max(cpu[name]):.3g}"
        print(f"  {name:<22}{max(values):>10.3g}  [{min(values):.3g}-{max(values):.3g}]{extra}")
    best = max(figures[f"kernel, {options.threads} threads"])
    print(f"  kernel / single runs (wall, best): {best / max(figures['single runs']):.1f}x; "
          f"goal 5e7 on 2 cores: {'met' if best >= 5e7 else 'NOT MET'}")  # fmt: skip
    print(f"  max |r_batched - r_single| over {SINGLE_SAMPLE} vehicles: {deviation:.2e} rad/s")


if __name__ == "__main__":
    main()
