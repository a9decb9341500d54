"""A large cornering sweep: in this process against 2 local Dask workers, single runs
against the batched kernel.

Run with ``uv run python benchmarks/cornering_sweep_scale.py [--rows 100000]
[--end-time 10] [--workers 2]``. The rows share one step steer and the output grid and
differ in speed (10-35 m/s), mass and rear cornering stiffness, so the batched kernel
groups them (:mod:`vdlab.cornering.batch_run`). It times :func:`vdlab.sweep` four ways:

* ``in-process, single runs``: ``batched=False``, every row as ``vdlab cornering`` runs it;
* ``in-process, batched``: the default (groups on a thread per core);
* ``dask, single runs`` and ``dask, batched``: the same on a running LocalCluster of
  ``--workers`` processes (127.0.0.1; its start-up is printed apart).

With ``--model both`` (the command's default) each row also runs the exact linear model
row by row, which then costs more than the batched non-linear run; ``--model nonlinear``
shows the kernel's share.

and prints runs per second, the speed-up against the first and whether the Dask tables
equal the in-process ones row for row. One round: a 100,000-row sweep takes minutes.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def make_rows(count: int, end_time: float, model: str = "both") -> list:
    generator = np.random.default_rng(100)
    return [
        {"speed": round(float(speed), 3), "mass": round(float(mass), 1),
         "cornering-stiffness-rear": round(float(stiffness), 0), "steer-deg": 2.0,
         "end-time": end_time, "model": model}
        for speed, mass, stiffness in zip(generator.uniform(10.0, 35.0, count),
                                          generator.uniform(1300.0, 1900.0, count),
                                          generator.uniform(40000.0, 55000.0, count),
                                          strict=True)
    ]  # fmt: skip


def _warm(_=None):
    from vdlab import sweep

    sweep("cornering", [{"speed": 20.0 + i, "end-time": 0.1} for i in range(8)])
    return 0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rows", type=int, default=100_000)
    parser.add_argument("--end-time", type=float, default=10.0, help="simulated time [s]")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--model", default="both", choices=("both", "nonlinear"),
                        help="the rows' --model (both: each row also runs the exact linear "
                        "model, which the kernel does not batch)")  # fmt: skip
    parser.add_argument("--skip-single", action="store_true",
                        help="only the batched kernel (single runs take longest)")  # fmt: skip
    parser.add_argument("--skip-batched", action="store_true", help="only single runs")
    options = parser.parse_args()

    import pandas as pd
    from dask.distributed import Client, LocalCluster

    import vdlab.batch.distributed  # noqa: F401 - every batch module loaded before timing
    from vdlab import sweep

    rows = make_rows(options.rows, options.end_time, options.model)
    _warm()
    start = time.perf_counter()
    cluster = LocalCluster(n_workers=options.workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None, silence_logs=50)  # fmt: skip
    client = Client(cluster)
    client.run(_warm)
    print(f"{options.rows:,} cornering rows of {options.end_time:g} s at 1 ms (one step steer, "
          f"--model {options.model}), "
          f"Dask LocalCluster of {options.workers} workers started in "
          f"{time.perf_counter() - start:.1f} s")  # fmt: skip
    modes = [("in-process, batched", {}), ("dask, batched", {"scheduler": None})]
    single = [("in-process, single runs", {"batched": False}),
              ("dask, single runs", {"batched": False, "scheduler": None})]  # fmt: skip
    if options.skip_batched:
        modes = single
    elif not options.skip_single:
        modes = [single[0], *modes, single[1]]
    tables, seconds = {}, {}
    try:
        for name, keywords in modes:
            if "scheduler" in keywords:
                keywords = {**keywords, "scheduler": cluster.scheduler_address}
            start = time.perf_counter()
            tables[name] = sweep("cornering", rows, **keywords)
            seconds[name] = time.perf_counter() - start
            print(f"  {name:<26}{seconds[name]:>9.1f} s {options.rows / seconds[name]:>10,.0f} "
                  "runs/s", flush=True)  # fmt: skip
    finally:
        client.close()
        cluster.close()
    first = next(iter(seconds))
    print(f"\nspeed-up against {first}:")
    for name, value in seconds.items():
        print(f"  {name:<26}{seconds[first] / value:>6.2f}x")
    for kind in ("batched", "single runs"):
        local, remote = tables.get(f"in-process, {kind}"), tables.get(f"dask, {kind}")
        if local is not None and remote is not None:
            pd.testing.assert_frame_equal(local, remote)
            print(f"  dask table equals the in-process table row for row ({kind}): yes")
    errors = int(tables[next(iter(tables))]["error"].notna().sum())
    print(f"  rows with an error: {errors}")


if __name__ == "__main__":
    main()
