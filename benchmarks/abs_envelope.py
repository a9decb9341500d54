"""ABS lab: the envelope requirements over the whole rig grid, and the heat map's speed.

Run with ``uv run python benchmarks/abs_envelope.py`` (about five minutes on a shared
two-core machine: 263 s for the eight surfaces but snow, 52 s for snow; ``--quick`` runs a
tenth of the grid in under a minute; ``--surfaces drum,snow`` limits the surfaces;
``--skip-utilisation`` and ``--skip-heat-map`` leave out the last two parts;
``--points FILE`` writes every point as a CSV row). For every surface with
μ_peak > μ_locked, per-wheel loads 1000-5000 N (even, left/right 2:1, axle to axle 2:1),
initial speeds 5-25 m/s, control pressures 2-8 bar and the three select modes (uneven
loads only: with equal wheels the modes coincide), it runs ABS off and on (the pressures
of one condition together, :func:`vdlab.abs_bench.envelope.evaluate_group`) and checks:

- not later: ABS on stops no later and no farther than ABS off, within one ECU cycle or 1 %
  (a select-low pair of unequal wheels: than ABS off times what select-low costs an ideal
  controller, :mod:`vdlab.abs_bench.select_low_bound`; on a surface whose locked friction
  is above 0.80 of its peak: than ABS off times what the utilisation requirement allows,
  :mod:`vdlab.abs_bench.locked_friction_bound`);
- utilisation: ε = z_AL / k_M >= 0.80 wherever ABS off locks a wheel (UNECE R13 Annex 13);
- no lock: no wheel locked for more than 0.1 s above the ECU's cut-out speed.

It prints every point that misses one, the worst point of each requirement, ε on every
surface at 2500 N and 4000 N per wheel (R13's 50 km/h, 8 bar), and the time of a 9 × 7 heat
map (vertical load × control pressure) against the one-point baseline in the same process.
"""

from __future__ import annotations

import itertools
import sys
import time

from vdlab.abs_bench import load_preset
from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope import (
    HEAT_MAP_TIME_STEP,
    EnvelopePoint,
    envelope,
    evaluate_group,
    evaluate_point,
)
from vdlab.abs_bench.layout import WHEEL_LABELS
from vdlab.abs_bench.utilisation import adhesion_utilisation
from vdlab.tyres.longitudinal import SURFACE_NAMES, surface

SURFACES = tuple(name for name in SURFACE_NAMES if surface(name).peak()[1] > surface(name).locked())
"""Every shipped surface whose friction peak is above its locked-wheel friction."""


def pattern_loads(pattern: str, load: float) -> dict:
    """Per-wheel loads of a load pattern whose heaviest wheel carries ``load`` [N]."""
    if pattern == "even":
        return {label: load for label in WHEEL_LABELS}
    if pattern == "left-right":
        return {label: load if label[1] == "l" else 0.5 * load for label in WHEEL_LABELS}
    # axle to axle: the front axle carries half of the rear's
    return {label: load * (0.5 + 0.25 * (int(label[0]) - 1)) for label in WHEEL_LABELS}


def grid(quick: bool, surfaces=SURFACES):
    """Groups of points that differ only in the control pressure [bar] (one
    :func:`evaluate_group` each): ``((surface, (pattern, select), load, speed), pressures)``."""
    loads = (1000.0, 2500.0, 4000.0, 5000.0) if not quick else (1000.0, 4000.0)
    speeds = (5.0, 10.0, 15.0, 20.0, 25.0) if not quick else (5.0, 14.0, 25.0)
    pressures = (2.0, 4.0, 6.0, 8.0) if not quick else (4.0, 8.0)
    cases = [("even", "low")] + [
        (pattern, select)
        for pattern in ("left-right", "axle")
        for select in ("low", "high", "individual")
    ]
    if quick:
        cases = [("even", "low"), ("left-right", "high"), ("axle", "individual"), ("axle", "low")]
    return [(group, pressures) for group in itertools.product(surfaces, cases, loads, speeds)]


def _surfaces(argv) -> tuple:
    for k, arg in enumerate(argv):
        if arg == "--surfaces":
            names = tuple(argv[k + 1].split(","))
            unknown = [name for name in names if name not in SURFACES]
            if unknown:
                raise SystemExit(f"--surfaces: unknown {unknown}; choose from {SURFACES}")
            return names
    return SURFACES


def main() -> None:
    quick = "--quick" in sys.argv
    surfaces = _surfaces(sys.argv)
    rig = load_preset("paper-rig").replace(end_time=200.0)
    worst: dict = {}
    count = 0
    start = time.perf_counter()
    log = None
    if "--points" in sys.argv:
        # every point, one CSV row each, for the docs' tables
        log = open(sys.argv[sys.argv.index("--points") + 1], "w")  # noqa: SIM115
        print("surface,pattern,select,load,speed,pressure,lateness,epsilon,off_locks,longest_lock,"
              "select_low_allowance,locked_allowance", file=log)  # fmt: skip
    print("points missing a requirement:")
    for (name, (pattern, select), load, speed), pressures in grid(quick, surfaces):
        group_rig = apply_conditions(
            rig, surface=name, select=select, rear_select=select, initial_speed=speed,
            wheel_loads=pattern_loads(pattern, load),
        )  # fmt: skip
        group = [apply_conditions(group_rig, control_pressure=p * 1e5) for p in pressures]
        for pressure, fields in zip(pressures, evaluate_group(group), strict=True):
            count += 1
            _report(EnvelopePoint(x=load, y=pressure, **fields), log, worst, name, pattern,
                    select, load, speed, pressure)  # fmt: skip
    elapsed = time.perf_counter() - start
    print(f"\n{count} points, {worst.get('missing', 0)} missing a requirement, {elapsed:.0f} s")
    print("worst point of each requirement:")
    for key, label in (
        ("lateness", "not later (at most 1):       "),
        ("epsilon", "epsilon (at least 0.80):     "),
        ("longest_lock", "longest lock (at most 0.1 s):"),
    ):
        if key in worst:
            print(f"  {label} {worst[key][0]:7.3f}  {worst[key][1]}")

    if "--skip-utilisation" not in sys.argv:
        _utilisation_table(rig, surfaces)
    if "--skip-heat-map" not in sys.argv:
        _heat_map_time(rig)


def _report(point, log, worst, name, pattern, select, load, speed, pressure) -> None:
    """Log one point, keep the worst of each requirement and print it if it misses one."""
    if log is not None:
        print(name, pattern, select, load, speed, pressure, point.lateness, point.epsilon,
              point.abs_off_locks, point.longest_lock, point.select_low_allowance, point.locked_allowance, sep=",",
              file=log, flush=True)  # fmt: skip
    tag = f"{name:17s} {pattern:10s} {select:10s} F={load:5.0f} N v0={speed:4.1f} p={pressure:3.1f}"
    for key, value in (
        ("lateness", point.lateness),
        ("epsilon", point.epsilon if point.abs_off_locks else None),
        ("longest_lock", point.longest_lock),
    ):
        if value is None:
            continue
        better = min if key == "epsilon" else max
        if key not in worst or better(value, worst[key][0]) == value:
            worst[key] = (value, tag)
    if not (point.meets_not_later and point.meets_utilisation and point.meets_no_lock):
        worst["missing"] = worst.get("missing", 0) + 1
        print(
            f"  {tag}: lateness {point.lateness:6.2f}, epsilon "
            f"{'-' if point.epsilon is None else f'{point.epsilon:.3f}'} "
            f"(off locks: {point.abs_off_locks}), longest lock {point.longest_lock:.3f} s",
            flush=True,
        )


def _utilisation_table(rig, surfaces) -> None:
    print("\nadhesion utilisation, 14 m/s (R13's 50 km/h), 8 bar, equal loads")
    print(f"  {'surface':17s} {'load [N]':>8s} {'k_peak':>7s} {'z_abs':>7s} {'epsilon':>8s}")
    for name in surfaces:
        for load in (2500.0, 4000.0):
            result = adhesion_utilisation(
                apply_conditions(
                    rig, surface=name, vertical_load=load, initial_speed=14.0, control_pressure=8e5
                )  # fmt: skip
            )
            print(f"  {name:17s} {load:8.0f} {result.k_peak:7.4f} {result.z_abs:7.4f} "
                  f"{result.epsilon:8.4f}")  # fmt: skip


def _heat_map_time(rig) -> None:
    one = apply_conditions(rig, end_time=20.0)
    started = time.perf_counter()
    evaluate_point(one, {})
    single = time.perf_counter() - started
    started = time.perf_counter()
    envelope(
        one,
        ("vertical_load", [1000.0 + 500.0 * k for k in range(9)]),
        ("control_pressure", [2e5 + 1e5 * k for k in range(7)]),
    )
    heat_map = time.perf_counter() - started
    started = time.perf_counter()
    envelope(
        one,
        ("vertical_load", [1000.0 + 500.0 * k for k in range(9)]),
        ("control_pressure", [2e5 + 1e5 * k for k in range(7)]),
        preview_time_step=HEAT_MAP_TIME_STEP,
    )
    preview = time.perf_counter() - started
    print(
        f"\nheat map 9 x 7 (load x pressure, paper rig): {heat_map:.2f} s at the rig's step, "
        f"{preview:.2f} s at the page's preview step, one process, against "
        f"{single * 1e3:.0f} ms for one point with its pressure sweep ({heat_map / single:.1f}x, "
        f"{preview / single:.1f}x; target about 1 s; benchmarks/abs_heat_map.py for the pool)"
    )


if __name__ == "__main__":
    main()
