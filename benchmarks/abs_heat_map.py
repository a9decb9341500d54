"""ABS lab: time of the page's heat map, a 9 × 7 envelope (vertical load × control
pressure), against the point-by-point way, side by side in one process.

Run with ``uv run python benchmarks/abs_heat_map.py [--repeats N] [--workers N]``. The
grid is the paper rig's (14 m/s on the drum surface, 20 s longest run) over
1000-5000 N per wheel and 2-8 bar. It times, alternately and ``--repeats`` times:

* the baseline: every point on its own (:func:`vdlab.abs_bench.envelope.evaluate_point`,
  the pressure sweep shared by the points of one load, as ``envelope`` did before):
  ABS on and off to the end, R13's full bisection from 0 to 8 bar per load;
* :func:`vdlab.abs_bench.envelope.envelope`: the points of one load evaluated together
  (the sweep bracketed by the ABS-off runs, no ABS-off run where the ECU stayed out,
  the locked slide in closed form);
* the same groups spread over ``--workers`` worker processes (the web app's pool,
  :class:`vdlab.gui.worker.WorkerPool`), as the ABS page runs it.

and prints the times (best and worst of the repeats), the ratios, the number of
simulated runs and seconds of each way, and the largest difference between the two
ways' results over the grid.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter

from vdlab.abs_bench import load_preset
from vdlab.abs_bench import rig as rig_module
from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope import envelope, evaluate_point, plan_envelope
from vdlab.gui import abs_tasks
from vdlab.gui.worker import WorkerPool

LOADS = ("vertical_load", [1000.0 + 500.0 * k for k in range(9)])
PRESSURES = ("control_pressure", [2e5 + 1e5 * k for k in range(7)])


def baseline(rig) -> list:
    plan = plan_envelope(rig, LOADS, PRESSURES)
    cache: dict = {}
    return [evaluate_point(point_rig, cache) for point_rig in plan.rigs]


def in_pool(pool, rig) -> list:
    plan = plan_envelope(rig, LOADS, PRESSURES)
    futures = [
        pool.submit(abs_tasks.envelope_group, [plan.rigs[i] for i in group], budget=0)
        for group in plan.groups
    ]
    fields = [None] * len(plan.rigs)
    for group, future in zip(plan.groups, futures, strict=True):
        for index, point in zip(group, future.result(), strict=True):
            fields[index] = point
    return fields


def counted(function, *args):
    """``function(*args)`` with the number of rig runs and their simulated seconds."""
    original = rig_module.run_parameters
    counts: Counter = Counter()

    def run_parameters(p, end_speed=None, end_at=None):
        result = original(p, end_speed, end_at)
        counts["runs"] += 1
        counts["simulated"] += float(result.time[-1])
        return result

    rig_module.run_parameters = run_parameters
    try:
        return function(*args), counts
    finally:
        rig_module.run_parameters = original


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    rig = apply_conditions(load_preset("paper-rig"), end_time=20.0)
    evaluate_point(apply_conditions(rig, end_time=0.5), {})  # load the kernels
    pool = WorkerPool(args.workers, warm_up=abs_tasks.warm_up, budget=0)
    pool.wait_ready()
    times: dict = {"baseline": [], "grouped": [], "pool": []}
    try:
        for _ in range(args.repeats):
            for name, function in (
                ("baseline", lambda: baseline(rig)),
                ("grouped", lambda: envelope(rig, LOADS, PRESSURES)),
                ("pool", lambda: in_pool(pool, rig)),
            ):
                start = time.perf_counter()
                function()
                times[name].append(time.perf_counter() - start)
    finally:
        pool.close()
    old, old_counts = counted(baseline, rig)
    new, new_counts = counted(lambda: envelope(rig, LOADS, PRESSURES))
    print(f"9 x 7 heat map (vertical load x control pressure, paper rig), {args.repeats} "
          f"repeats, {args.workers} workers")  # fmt: skip
    for name, label in (("baseline", "point by point (before)"),
                        ("grouped", "grouped, one process"),
                        ("pool", f"grouped, {args.workers} worker processes")):  # fmt: skip
        best, worst = min(times[name]), max(times[name])
        ratios = [b / t for b, t in zip(times["baseline"], times[name], strict=True)]
        print(f"  {label:32s} {best:6.2f}-{worst:6.2f} s   speed-up {min(ratios):4.1f}-"
              f"{max(ratios):4.1f}x")  # fmt: skip
    for label, counts in (("before", old_counts), ("grouped", new_counts)):
        print(f"  runs {label:8s} {counts['runs']:4d}, {counts['simulated']:6.0f} s simulated")
    print("largest difference, grouped against point by point:")
    for key, unit in (("stopping_time_off", "s"), ("stopping_distance_off", "m"),
                      ("k_peak", "-"), ("epsilon", "-"), ("stopping_distance_on", "m")):  # fmt: skip
        pairs = [(a[key], b.__getattribute__(key)) for a, b in zip(old, new.points, strict=True)]
        diffs = [abs(a - b) for a, b in pairs if a is not None and b is not None]
        mismatched = sum((a is None) != (b is None) for a, b in pairs)
        print(
            f"  {key:24s} {max(diffs, default=0.0):.2e} {unit}"
            + (f" ({mismatched} stopped in one way only)" if mismatched else "")
        )


if __name__ == "__main__":
    main()
