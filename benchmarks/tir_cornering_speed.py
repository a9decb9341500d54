"""Cornering lab: a 10 s non-linear run with the tyres of a ``.tir`` file against Dugoff.

Run with ``uv run python benchmarks/tir_cornering_speed.py``. Prints, side by side in one
process, the time of one 10 s non-linear run at 20 m/s of the default car with 10,001
samples (2 deg, 0.5 Hz sine and 2 deg step) by :func:`vdlab.cornering.simulate` with

* ``tyre="dugoff"`` (W&P eq. (6)), the baseline;
* the MF 6.1 example file already read (a :class:`~vdlab.tyres.magic_formula.MagicFormulaTyre`);
* the same file given as a path (read and parsed in each run);

and the ratio to the Dugoff run (target: within 3x). Timings are minima over
interleaved rounds, ratios the median of the rounds' ratios with their range in brackets,
because the machine may be shared.

Where a step run's extra cost came from: not the integrator (the step takes as many
DOP853 steps with either tyre, about 42, against some 250 for the sine) nor the tyre law in
the right-hand side (a few hundred evaluations), but the work per output sample and per
run, which the cheap Dugoff step run (about 1.5-2.5 ms) does not hide: the axle force
evaluated in bulk at the 10,001 samples (numpy's scalar float64 ``sin`` and a masked
pick of the curvature: 2.7 of 7.4 ms; now the half-angle tangent and an exact 0/1
multiplication, about half that), and, for a path, parsing the file at every run (about
4 ms; now parsed again only when its text changed).
"""

from __future__ import annotations

import statistics

from _timing import best_of
from vdlab.cornering import SineSteer, StepSteer, load_preset, simulate
from vdlab.tyres.magic_formula import load_tir_preset
from vdlab.units import deg_to_rad

TARGET_RATIO = 3.0
ROUNDS = 7


def main() -> None:
    car = load_preset("passenger-car")
    tyre = load_tir_preset("vdlab-example-mf61")
    path = tyre.tir.source
    inputs = {
        "sine 2 deg 0.5 Hz": SineSteer(deg_to_rad(2.0), 0.5),
        "step 2 deg": StepSteer(deg_to_rad(2.0)),
    }
    choices = {"dugoff": "dugoff", ".tir (parsed)": tyre, ".tir (path)": path}
    met = True
    for label, steer in inputs.items():
        runs = {
            name: (
                lambda c=choice, s=steer: simulate(car, s, 20.0, 10.0, 0.001, "nonlinear", tyre=c)
            )
            for name, choice in choices.items()
        }
        for run in runs.values():
            run()  # compile or load the kernels
        best = dict.fromkeys(runs, float("inf"))
        ratios = {name: [] for name in runs}
        for _ in range(ROUNDS):
            times = {name: best_of(run, 3) for name, run in runs.items()}
            for name, value in times.items():
                best[name] = min(best[name], value)
                ratios[name].append(value / times["dugoff"])
        steps = runs["dugoff"]().n_steps, runs[".tir (parsed)"]().n_steps
        print(f"10 s run, 10,001 samples, {label} (steps: dugoff {steps[0]}, .tir {steps[1]}):")
        for name in runs:
            low, high = min(ratios[name]), max(ratios[name])
            median = statistics.median(ratios[name])
            line = f"  {name:14s} {best[name] * 1e3:8.2f} ms  x{median:5.2f} [{low:.2f}-{high:.2f}]"
            if name != "dugoff":
                ok = median <= TARGET_RATIO
                met &= ok
                line += f"  (target <= {TARGET_RATIO:g}x: {'met' if ok else 'NOT MET'})"
            print(line)
    print(f"summary: .tir run within {TARGET_RATIO:g}x of Dugoff: {'met' if met else 'NOT MET'}")


if __name__ == "__main__":
    main()
