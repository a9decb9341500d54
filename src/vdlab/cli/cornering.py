"""``vdlab cornering``: the one-track model lab from the command line (W&P sections 4-6).

Thin: it turns options into the API's objects (:mod:`vdlab.cornering`), runs
:func:`~vdlab.cornering.run_cornering` and prints its summary or JSON; ``--csv`` (``-``:
standard output), ``--plot`` and ``--save-vehicle`` write files. Degrees appear only in
``--steer-deg``; everything else is SI. The help text of every number gives its unit,
default and allowed range, taken from :mod:`vdlab.cornering.ranges`.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from vdlab.cli._common import is_stdout, require_plot_suffix
from vdlab.cli._common import number as _number
from vdlab.cli._common import write_output as _write
from vdlab.cornering import ranges
from vdlab.errors import ParameterError
from vdlab.plotting.style import PLOT_SUFFIXES
from vdlab.tyres.lateral import LATERAL_TYRE_MODELS

MODEL_CHOICES = (*ranges.CORNERING_MODELS, "both")
INPUT_CHOICES = ("step", "sine", "csv")
TYRE_CHOICES = LATERAL_TYRE_MODELS

PROGRESS_MIN_SAMPLES = 1_000_000
"""Runs with at least this many samples show a progress bar on a terminal [-]."""

VEHICLE_OPTIONS = (
    ("mass", "--mass", "vehicle mass m"),
    ("yaw_inertia", "--yaw-inertia", "yaw moment of inertia I_z"),
    ("cg_to_front", "--cg-to-front", "distance CG to front axle b"),
    ("cg_to_rear", "--cg-to-rear", "distance CG to rear axle c"),
    ("cornering_stiffness_front", "--cornering-stiffness-front",
     "front axle cornering stiffness C_af (both tyres)"),
    ("cornering_stiffness_rear", "--cornering-stiffness-rear",
     "rear axle cornering stiffness C_ar (both tyres)"),
    ("friction_coefficient", "--friction", "tyre-road friction coefficient mu"),
)  # fmt: skip

PARAMETER_FLAGS = {
    "frequency": "--frequency-hz",
    "vehicle_file": "--save-vehicle",
    "amplitude": "--steer-deg",
}
"""API parameter -> the flag that sets it, where the two names differ."""


def _range_help(text: str, entry, default=None) -> str:
    shown = "from the preset" if default is None else f"{default:g}"
    unit = f" [{entry.unit}]" if entry.unit else " [-]"
    return f"{text}{unit}, in {entry.describe()} (default: {shown})"


def add_parser(subparsers) -> None:
    """Register ``vdlab cornering``."""
    from vdlab.cornering.presets import DEFAULT_PRESET, list_presets

    parser = subparsers.add_parser(
        "cornering",
        description=(
            "Simulate the one-track model of Wideberg & Pintado (2004), sections 4-6, at "
            "constant forward speed and print the feedback field: understeer gradient, "
            "critical/characteristic speed, maximum lateral acceleration and the 0.4 g "
            "validity alert. SAE axes: positive steer and yaw rate turn right. The ranges "
            "and their reasons: docs/cornering.md."
        ),
        epilog=(
            f"Vehicle values come from --preset (default {DEFAULT_PRESET}) or --vehicle; "
            "explicit options override them. Examples: vdlab cornering --input sine "
            "--steer-deg 2 --frequency-hz 0.5 --speed 20 --json; vdlab cornering --preset "
            "light-truck --save-vehicle truck.toml"
        ),
    )
    run = parser.add_argument_group("experiment")
    run.add_argument("--model", choices=MODEL_CHOICES, default="both",
                     help="linear (W&P eqs. (11)-(12)), nonlinear (eqs. (16)-(17)) or both")  # fmt: skip
    run.add_argument(
        "--input",
        choices=INPUT_CHOICES,
        default=None,
        help="steer input: step (W&P eq. (1)), sine (eq. (2)) or csv (--steer-file); default "
        "step, or csv when --steer-file is given",
    )
    run.add_argument("--steer-deg", type=_number, default=1.0,
                     help=_range_help("step size or sine amplitude, road-wheel angle",
                                      ranges.STEER_DEG, 1.0))  # fmt: skip
    run.add_argument("--frequency-hz", type=_number, default=0.5,
                     help=_range_help("sine frequency", ranges.FREQUENCY, 0.5))  # fmt: skip
    run.add_argument(
        "--steer-file",
        type=Path,
        metavar="PATH",
        help="CSV with columns time,steer_angle [s, rad] or time,steer_deg [s, deg]; at most "
        f"{ranges.TABLE_POINTS.high:,.0f} rows, instants >= {ranges.TABLE_SPACING.low:g} s apart",
    )
    run.add_argument("--speed", type=_number, default=20.0,
                     help=_range_help("forward speed V_x", ranges.SPEED, 20.0))  # fmt: skip
    run.add_argument("--end-time", type=_number, default=10.0,
                     help=_range_help("end time", ranges.END_TIME, 10.0))  # fmt: skip
    run.add_argument(
        "--sample-time",
        type=_number,
        default=0.001,
        help=_range_help("output spacing (accuracy does not depend on it; at most 10 million "
                         "samples)", ranges.SAMPLE_TIME, 0.001),
    )  # fmt: skip
    run.add_argument("--tyre", choices=TYRE_CHOICES, default="dugoff",
                     help="tyre of the non-linear model: dugoff = W&P eq. (6) (default: "
                     "dugoff)")  # fmt: skip
    run.add_argument("--tyre-file", type=Path, metavar="FILE.tir",
                     help="tyre property file (MF 5.2/6.1/6.2): two such tyres per axle at "
                     "their static loads in the non-linear model; the linear model and the "
                     "feedback use its cornering stiffness at those loads (replaces --tyre)")  # fmt: skip
    vehicle = parser.add_argument_group("vehicle (SI units; override --preset/--vehicle)")
    source = vehicle.add_mutually_exclusive_group()
    source.add_argument("--preset", metavar="NAME",
                        help=f"shipped vehicle: {', '.join(list_presets())} (default: "
                        f"{DEFAULT_PRESET})")  # fmt: skip
    source.add_argument("--vehicle", type=Path, metavar="PATH", help="vehicle TOML file")
    ratios = {
        "yaw_inertia": f"; I_z / (m b c) in {ranges.YAW_DYNAMIC_INDEX.describe()}",
        "cornering_stiffness_front": f"; C / F_z in {ranges.CORNERING_COEFFICIENT.describe()}",
        "cornering_stiffness_rear": f"; C / F_z in {ranges.CORNERING_COEFFICIENT.describe()}",
    }
    for field, flag, text in VEHICLE_OPTIONS:
        entry = ranges.VEHICLE_RANGES[field]
        vehicle.add_argument(
            flag,
            dest=field,
            type=_number,
            metavar=flag[2:].upper().replace("-", "_"),
            help=_range_help(text, entry).replace(
                " (default:", ratios.get(field, "") + " (default:"
            ),
        )
    vehicle.add_argument(
        "--save-vehicle",
        type=Path,
        metavar="FILE",
        help="write the vehicle (preset or file, with the options above) to FILE as TOML and "
        "stop; an existing vehicle file is updated in place, its comments kept",
    )
    output = parser.add_argument_group("output")
    output.add_argument("--json", action="store_true", help="print one JSON object")
    output.add_argument("--csv", type=Path, metavar="PATH",
                        help="write tidy CSV (SI units); - writes it to standard output "
                        "(and no summary)")  # fmt: skip
    output.add_argument("--plot", type=Path, metavar="PATH",
                        help=f"write a figure ({', '.join(PLOT_SUFFIXES)})")  # fmt: skip
    output.add_argument(
        "--plot-vars",
        default="lateral_velocity,yaw_rate",
        metavar="A,B",
        help="the two outputs plotted against time (default: lateral_velocity,yaw_rate)",
    )
    output.add_argument("--quiet", action="store_true",
                        help="print no summary and no 'wrote' lines (errors still go to "
                        "standard error)")  # fmt: skip
    parser.set_defaults(handler=run_command, parameter_flags=PARAMETER_FLAGS)


def build_vehicle(arguments):
    """The vehicle: preset or file, then explicit options."""
    from vdlab.cornering import DEFAULT_PRESET, load_preset, read_vehicle_file

    if arguments.vehicle is not None:
        vehicle = read_vehicle_file(arguments.vehicle)
    else:
        vehicle = load_preset(arguments.preset or DEFAULT_PRESET)
    changes = {
        field: getattr(arguments, field)
        for field, _, _ in VEHICLE_OPTIONS
        if getattr(arguments, field) is not None
    }
    return vehicle.replace(**changes) if changes else vehicle


def build_steer(arguments):
    """The steer input from ``--input``, ``--steer-deg``, ``--frequency-hz``, ``--steer-file``."""
    from vdlab.cornering import SineSteer, StepSteer, read_steer_csv
    from vdlab.units import deg_to_rad

    kind = arguments.input or ("csv" if arguments.steer_file is not None else "step")
    if kind == "csv":
        if arguments.steer_file is None:
            raise ParameterError(
                "--input csv needs --steer-file PATH (a CSV with time,steer_angle)", "steer_file"
            )
        return read_steer_csv(arguments.steer_file)
    if arguments.steer_file is not None:
        raise ParameterError(
            f"--steer-file is given but --input is {kind}; use --input csv", "steer_file"
        )
    # Checked here in degrees, the unit the user typed (the steer's own check is in rad).
    amplitude = deg_to_rad(ranges.STEER_DEG.check(arguments.steer_deg))
    if kind == "sine":
        return SineSteer(amplitude, arguments.frequency_hz)
    return StepSteer(amplitude)


def _plot_variables(text: str):
    from vdlab.cornering.result import OUTPUT_COLUMNS

    names = [name.strip() for name in text.split(",")]
    if len(names) != 2 or any(name not in OUTPUT_COLUMNS for name in names):
        raise ParameterError(
            f"plot_vars = {text!r} is not allowed; give two of: {', '.join(OUTPUT_COLUMNS[1:])}",
            "plot_vars",
            text,
        )
    return names


def _check_outputs(arguments) -> None:
    """Refuse conflicting or impossible outputs before any work."""
    require_plot_suffix(arguments.plot)
    if arguments.csv is not None and is_stdout(arguments.csv) and arguments.json:
        raise ParameterError(
            "csv = '-' and --json both write to standard output; send one of them to a file",
            "csv",
            "-",
        )


def _progress_bar(long_run: bool, end_time: float):
    """``(progress(model, t), close())``: a tqdm bar per model on standard error, or
    ``(None, None)`` for a short run or when standard error is not a terminal (a pipe, a
    file, a test)."""
    if not long_run or not sys.stderr.isatty():
        return None, None
    from tqdm import tqdm

    bars = {}
    layout = "{desc}: {percentage:3.0f}% |{bar}| {n:.0f}/{total:.0f} s [{elapsed}<{remaining}]"

    def progress(model, t):
        bar = bars.get(model)
        if bar is None:
            bar = bars[model] = tqdm(total=end_time, desc=f"{model} run", bar_format=layout,
                                     file=sys.stderr, leave=False)  # fmt: skip
        bar.update(t - bar.n)

    def close():
        for bar in bars.values():
            bar.close()

    return progress, close


def save_vehicle(arguments) -> int:
    """``--save-vehicle FILE``: write or update the vehicle file, say what was done."""
    from vdlab.cornering.presets import (
        DEFAULT_PRESET,
        MAX_VEHICLE_FILE_BYTES,
        preset_toml_text,
        save_vehicle_file,
    )
    from vdlab.io.paths import read_text

    vehicle = build_vehicle(arguments)
    path = arguments.save_vehicle
    existed = path.is_file()
    if arguments.vehicle is not None:
        template = read_text("vehicle", arguments.vehicle, MAX_VEHICLE_FILE_BYTES)
    else:
        template = preset_toml_text(arguments.preset or DEFAULT_PRESET)
    changed = save_vehicle_file(vehicle, path, template)
    if not arguments.quiet:
        if not existed:
            print(f"wrote {path} (vehicle {vehicle.name or 'from the options'})")
        elif changed:
            print(f"updated {path}: " + "; ".join(changed))
        else:
            print(f"{path} already holds this vehicle; nothing changed")
    return 0


def models_of(arguments) -> tuple:
    """The models ``--model`` names: ``("linear", "nonlinear")`` for ``both``."""
    return ranges.CORNERING_MODELS if arguments.model == "both" else (arguments.model,)


def tyre_of(arguments):
    """The tyre of the non-linear model: ``--tyre-file`` if given, else ``--tyre``."""
    tyre_file = getattr(arguments, "tyre_file", None)
    return arguments.tyre if tyre_file is None else tyre_file


def report_from_arguments(arguments, progress=None):
    """The :class:`~vdlab.cornering.CorneringReport` of the experiment the options describe,
    as ``vdlab cornering`` computes it (``vdlab batch`` runs its rows through it)."""
    from vdlab.cornering import run_cornering

    return run_cornering(
        build_vehicle(arguments),
        build_steer(arguments),
        arguments.speed,
        arguments.end_time,
        sample_time=arguments.sample_time,
        models=models_of(arguments),
        tyre=tyre_of(arguments),
        progress=progress,
    )


def run_command(arguments) -> int:
    """Handler of ``vdlab cornering``."""
    if arguments.save_vehicle is not None:
        return save_vehicle(arguments)
    from vdlab.cornering import run_cornering
    from vdlab.integrate import sample_count

    _check_outputs(arguments)
    plot_vars = _plot_variables(arguments.plot_vars)
    vehicle = build_vehicle(arguments)
    steer = build_steer(arguments)
    models = models_of(arguments)
    ranges.END_TIME.check(arguments.end_time)
    ranges.SAMPLE_TIME.check(arguments.sample_time)
    long_run = sample_count(arguments.end_time, arguments.sample_time) >= PROGRESS_MIN_SAMPLES
    progress, close = _progress_bar(long_run, float(arguments.end_time))
    try:
        report = run_cornering(
            vehicle,
            steer,
            arguments.speed,
            arguments.end_time,
            sample_time=arguments.sample_time,
            models=models,
            tyre=tyre_of(arguments),
            progress=progress,
        )
    finally:
        if close is not None:
            close()
    written = []
    if arguments.csv is not None:
        _write(report.to_csv, arguments.csv, "csv")
        if not is_stdout(arguments.csv):
            written.append(f"wrote {arguments.csv}")
    if arguments.plot is not None:
        from vdlab.plotting.cornering import save_report_plot

        _write(lambda target: save_report_plot(report, target, plot_vars), arguments.plot, "plot")
        written.append(f"wrote {arguments.plot}")
    if arguments.json:
        json.dump(report.to_json_dict(), sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
    elif not arguments.quiet and not (arguments.csv is not None and is_stdout(arguments.csv)):
        print(report.summary_text())
    if not arguments.quiet and not arguments.json:
        # With the CSV on standard output, the other lines must not mix into it.
        stream = (
            sys.stderr if arguments.csv is not None and is_stdout(arguments.csv) else sys.stdout
        )
        for line in written:
            print(line, file=stream)
    return 0
