"""ABS lab: time of the page's heat map, a 9 × 7 envelope (vertical load × control
pressure), against the point-by-point way, side by side in one process.

Run with ``uv run python benchmarks/abs_heat_map.py [--repeats N] [--workers N]
[--accuracy]``. The
grid is the paper rig's (14 m/s on the drum surface, 20 s longest run) over
1000-5000 N per wheel and 2-8 bar. It times, alternately and ``--repeats`` times:

* the baseline: every point on its own (:func:`vdlab.abs_bench.envelope.evaluate_point`,
  the pressure sweep shared by the points of one load, as ``envelope`` did before):
  ABS on and off to the end, R13's full bisection from 0 to 8 bar per load;
* :func:`vdlab.abs_bench.envelope.envelope`: the points of one load evaluated together
  (the sweep bracketed by the ABS-off runs, no ABS-off run where the ECU stayed out,
  the locked slide in closed form);
* the same groups spread over ``--workers`` worker processes (the web app's pool,
  :class:`vdlab.gui.worker.WorkerPool`);
* both again with the page's preview step (:data:`~vdlab.abs_bench.envelope.HEAT_MAP_TIME_STEP`,
  1 ms against the rig's 0.25 ms), as the ABS page runs it.

and prints the times (best and worst of the repeats), the ratios, the number of
simulated runs and seconds of each way, and the largest difference between the ways'
results over the grid. ``--accuracy`` adds the preview against the full step on five
surfaces, next to what a 0.1 % change of the loads does at the full step (the ECU's own
sensitivity: the scale against which the preview's differences are to be read).
"""

from __future__ import annotations

import argparse
import time
from collections import Counter

import numpy as np

from vdlab.abs_bench import load_preset
from vdlab.abs_bench import rig as rig_module
from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope import HEAT_MAP_TIME_STEP, envelope, evaluate_point, plan_envelope
from vdlab.gui import abs_tasks
from vdlab.gui.worker import WorkerPool

LOADS = ("vertical_load", [1000.0 + 500.0 * k for k in range(9)])
PRESSURES = ("control_pressure", [2e5 + 1e5 * k for k in range(7)])


def baseline(rig) -> list:
    plan = plan_envelope(rig, LOADS, PRESSURES)
    cache: dict = {}
    return [evaluate_point(point_rig, cache) for point_rig in plan.rigs]


def in_pool(pool, rig, preview_time_step=None) -> list:
    plan = plan_envelope(rig, LOADS, PRESSURES, preview_time_step)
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
    parser.add_argument("--accuracy", action="store_true")
    args = parser.parse_args()
    rig = apply_conditions(load_preset("paper-rig"), end_time=20.0)
    evaluate_point(apply_conditions(rig, end_time=0.5), {})  # load the kernels
    evaluate_point(apply_conditions(rig, end_time=0.5, time_step=HEAT_MAP_TIME_STEP), {})
    pool = WorkerPool(args.workers, warm_up=abs_tasks.warm_up, budget=0)
    pool.wait_ready()
    times: dict = {"baseline": [], "grouped": [], "pool": [], "preview": [], "preview pool": []}
    try:
        for _ in range(args.repeats):
            for name, function in (
                ("baseline", lambda: baseline(rig)),
                ("grouped", lambda: envelope(rig, LOADS, PRESSURES)),
                ("pool", lambda: in_pool(pool, rig)),
                ("preview", lambda: envelope(rig, LOADS, PRESSURES,
                                             preview_time_step=HEAT_MAP_TIME_STEP)),
                ("preview pool", lambda: in_pool(pool, rig, HEAT_MAP_TIME_STEP)),
            ):  # fmt: skip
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
                        ("pool", f"grouped, {args.workers} worker processes"),
                        ("preview", "preview step, one process"),
                        ("preview pool", f"preview step, {args.workers} workers (the page)")):  # fmt: skip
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
    preview = envelope(rig, LOADS, PRESSURES, preview_time_step=HEAT_MAP_TIME_STEP)
    print("largest difference, preview step against the full step (paper rig, drum):")
    _differences(new, preview)
    if args.accuracy:
        _accuracy(rig)


KEYS = ("stopping_time_off", "stopping_time_on", "distance_gain", "epsilon", "k_peak")


def _differences(full, other) -> None:
    flags = ("meets_not_later", "meets_utilisation", "meets_no_lock")
    changed = sum(
        any(getattr(a, f) != getattr(b, f) for f in flags)
        for a, b in zip(full.points, other.points, strict=True)
    )
    parts = [f"{key} {np.nanmax(np.abs(full.grid(key) - other.grid(key))):.3f}" for key in KEYS]
    print("  " + ", ".join(parts) + f"; verdicts changed at {changed} points")


def _accuracy(rig) -> None:
    loads_shifted = (LOADS[0], [1.001 * v for v in LOADS[1]])
    for name in ("drum", "asphalt-dry", "snow", "magic-formula-dry", "cobblestone-wet"):
        surface_rig = apply_conditions(rig, surface=name)
        full = envelope(surface_rig, LOADS, PRESSURES)
        print(f"{name}: preview step against the full step")
        _differences(full, envelope(surface_rig, LOADS, PRESSURES,
                                    preview_time_step=HEAT_MAP_TIME_STEP))  # fmt: skip
        print(f"{name}: full step, loads 0.1 % higher (the ECU's own sensitivity)")
        _differences(full, envelope(surface_rig, loads_shifted, PRESSURES))


if __name__ == "__main__":
    main()
