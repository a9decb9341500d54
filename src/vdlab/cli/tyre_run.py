"""``vdlab tyre run`` and ``vdlab tyre sweep``: the brush tyre on the moving table.

``run``: one slip angle and camber — steady forces and moments, the contact-patch picture
and, with ``--travel``, the force build-up. ``sweep``: steady forces over lists of slip
angles, cambers and loads for one or more models. Thin: options become
:mod:`vdlab.tyre_table` calls.
"""

from __future__ import annotations

import math
from pathlib import Path

from vdlab.cli._common import number
from vdlab.cli.tyre_options import (
    DeprecatedAlias,
    add_output_options,
    add_tyre_options,
    allowed,
    allowed_deg,
    build_tyre,
    degrees,
    name_flag,
    parse_values,
)
from vdlab.cli.tyre_outputs import Outputs, format_number
from vdlab.errors import ParameterError
from vdlab.tyre_table import ranges
from vdlab.tyre_table.table import TABLE_MODELS


def register(commands) -> None:
    """Add ``run`` and ``sweep`` to the ``vdlab tyre`` sub-commands."""
    _add_run(commands)
    _add_sweep(commands)


def _add_run(commands) -> None:
    parser = commands.add_parser(
        "run",
        help="one slip angle and camber: forces, moments, contact patch, build-up",
        description=(
            "One table run: steady forces and moments at the contact centre (SAE tyre axes), "
            "the contact-patch picture and, with --travel, the force build-up as the table "
            "moves."
        ),
        epilog="Example: vdlab tyre run --slip-angle-deg -4 --camber-deg 2 --travel 1.2 --json",
    )
    group = parser.add_argument_group("setting")
    group.add_argument(
        "--slip-angle-deg",
        type=number,
        default=0.0,
        metavar="DEG",
        help=f"slip angle [deg], {allowed_deg('slip_angle')} (default: 0)",
    )
    group.add_argument(
        "--camber-deg",
        type=number,
        default=0.0,
        metavar="DEG",
        help=f"camber angle [deg], {allowed_deg('camber')} (brush only; default: 0)",
    )
    group.add_argument(
        "--model", choices=TABLE_MODELS, default="brush", help="tyre model (default: brush)"
    )
    group.add_argument(
        "--speed", dest="table_speed", type=number, action=DeprecatedAlias,
        new_flag="--table-speed",
    )  # fmt: skip
    group.add_argument(
        "--table-speed",
        type=number,
        default=0.1,
        metavar="M/S",
        help=f"table speed [m/s] (the time axis of the build-up), {allowed('table_speed')} "
        "(default: 0.1)",
    )
    group.add_argument(
        "--travel",
        type=number,
        default=None,
        metavar="M",
        help=f"table travel [m] for the force build-up (brush), {allowed('travel')} and at "
        "least one contact length (default: none, the steady state only)",
    )
    add_tyre_options(parser)
    add_output_options(parser, "the steady row")
    files = parser.add_argument_group("more files")
    files.add_argument("--patch-csv", metavar="PATH", help="write the patch picture as CSV")
    files.add_argument(
        "--transient-csv", metavar="PATH", help="write the build-up as CSV (needs --travel)"
    )
    parser.set_defaults(
        handler=run_command,
        parameter_flags={"slip_angle": "--slip-angle-deg", "camber": "--camber-deg"},
    )


def _add_sweep(commands) -> None:
    parser = commands.add_parser(
        "sweep",
        help="forces and moments over slip angles, cambers and loads",
        description=(
            "Steady forces and moments over slip angles, cambers and loads, as a tidy table. "
            "Every list is START:STOP:STEP (STOP included) or a comma list; a negative start "
            "works with '=' or a space."
        ),
        epilog="Example: vdlab tyre sweep --slip-angles-deg -12:12:0.5 --model all --loads 3000,5000",
    )
    group = parser.add_argument_group("sweep")
    group.add_argument(
        "--slip-angles-deg",
        default="-12:12:0.5",
        metavar="LIST",
        help=f"slip angles [deg], each {allowed_deg('slip_angle')} (default: -12:12:0.5)",
    )
    group.add_argument(
        "--cambers-deg",
        default="0",
        metavar="LIST",
        help=f"camber angles [deg], each {allowed_deg('camber')} (default: 0)",
    )
    group.add_argument(
        "--loads",
        default=None,
        metavar="LIST",
        help=f"normal loads [N], each {allowed('load')} (default: --load)",
    )
    group.add_argument(
        "--model",
        default="brush",
        metavar="MODELS",
        help=f"{', '.join(TABLE_MODELS)}, a comma list of them, or all (default: brush)",
    )
    group.add_argument("--overlay-tir", type=Path, metavar="FILE.tir",
                       help="add a tyre property file's pure-slip curve (model tir) at each "
                       "load and camber")  # fmt: skip
    add_tyre_options(parser)
    add_output_options(parser)
    parser.set_defaults(
        handler=sweep_command,
        parameter_flags={"slip_angle": "--slip-angles-deg", "tir": "--overlay-tir"},
    )


def parse_models(text: str, choices) -> list[str]:
    """``all`` or a comma list of model names (an underscore read as a hyphen)."""
    from vdlab.validation import require_choice

    if text.strip() == "all":
        return list(choices)
    names = [part.strip().replace("_", "-") for part in text.split(",")]
    return [require_choice("model", name, choices) for name in names]


# ------------------------------------------------------------------------------ commands
def table_run_from_arguments(arguments):
    """The :class:`~vdlab.tyre_table.TableRun` of ``vdlab tyre run``'s options (``vdlab
    batch`` runs its rows through it); its ``to_json_dict()`` is what ``--json`` prints."""
    from vdlab.tyre_table import run_table

    slip = degrees(arguments.slip_angle_deg, "slip_angle_deg", "slip_angle")
    camber = degrees(arguments.camber_deg, "camber_deg", "camber")
    return run_table(
        build_tyre(arguments),
        slip,
        arguments.load,
        camber,
        model=arguments.model,
        travel=arguments.travel,
        table_speed=arguments.table_speed,
        elements=arguments.elements,
        strips=arguments.strips,
    )


def run_command(arguments) -> int:
    """Handler of ``vdlab tyre run``."""
    outputs = Outputs(arguments, ("csv", "patch_csv", "transient_csv"))
    degrees(arguments.slip_angle_deg, "slip_angle_deg", "slip_angle")
    degrees(arguments.camber_deg, "camber_deg", "camber")
    if arguments.transient_csv is not None and arguments.travel is None:
        raise ParameterError("--transient-csv needs --travel (the table travel [m])", "travel")
    if arguments.patch_csv is not None and arguments.model != "brush":
        raise ParameterError("--patch-csv needs the brush model", "patch_csv")
    run = table_run_from_arguments(arguments)
    outputs.table("csv", run)
    outputs.table("patch_csv", run.patch)
    outputs.table("transient_csv", run.transient)
    outputs.figure(run)
    if outputs.json(run.to_json_dict()):
        return 0
    outputs.text(run_text(run))
    return 0


def run_text(run) -> str:
    """The text report of a :class:`~vdlab.tyre_table.TableRun`."""
    f = run.forces
    lines = [
        f"tyre {run.tyre.name or '(custom)'}, model {run.model}: slip angle "
        f"{math.degrees(run.slip_angle):g} deg, camber {math.degrees(run.camber):g} deg, "
        f"load {run.load:g} N",
        "steady forces at the contact centre (SAE tyre axes):",
        f"  fx = {format_number(f.fx)} N   fy = {format_number(f.fy)} N   "
        f"fz = {format_number(f.fz)} N (load)",
        f"  mx = {format_number(f.mx)} N m   my = {format_number(f.my)} N m   "
        f"mz = {format_number(f.mz)} N m",
        f"  pneumatic trail = {format_number(f.pneumatic_trail)} m",
    ]
    if run.patch is not None:
        geometry = run.patch.geometry
        lines.append(
            f"contact length {geometry.contact_length:.4g} m, cornering stiffness "
            f"{run.tyre.cornering_stiffness(run.load):.5g} N/rad, adhesion over "
            f"{100 * run.patch.adhesion_fraction:.1f} % of the patch"
        )
    if run.transient is not None:
        t = run.transient
        lines.append(
            f"build-up over {t.travel[-1]:.3g} m of table travel: fy reaches 63 % at "
            f"{format_number(t.relaxation_length, 3)} m, stays within 1 % from "
            f"{format_number(t.travel_to_reach(0.01), 3)} m (final {t.fy[-1]:.5g} N)"
        )
    return "\n".join(lines)


def sweep_from_arguments(arguments):
    """``(sweep, (slips, cambers, loads, models))``: the
    :class:`~vdlab.tyre_table.TyreSweep` of ``vdlab tyre sweep``'s options and the number
    of values of each list (``vdlab batch`` runs its rows through it)."""
    import numpy as np

    from vdlab.tyre_table import sweep_table
    from vdlab.units import deg_to_rad

    slips = parse_values(
        arguments.slip_angles_deg, "slip_angles_deg", ranges.in_degrees("slip_angle")
    )
    cambers = parse_values(arguments.cambers_deg, "cambers_deg", ranges.in_degrees("camber"))
    if arguments.loads is not None:
        loads = parse_values(arguments.loads, "loads", ranges.LOAD)
        name_flag(arguments, "load", "--loads")
    else:
        loads = [arguments.load]
    models = parse_models(arguments.model, TABLE_MODELS)
    name_flag(arguments, "cambers", "--cambers-deg")
    if any(camber != 0.0 for camber in cambers):
        name_flag(arguments, "camber", "--cambers-deg")
    sweep = sweep_table(
        build_tyre(arguments),
        deg_to_rad(np.asarray(slips)),
        loads,
        deg_to_rad(np.asarray(cambers)),
        models,
        arguments.elements,
        arguments.strips,
        tir=arguments.overlay_tir,
    )
    return sweep, (len(slips), len(cambers), len(loads), len(models))


def sweep_json_dict(sweep) -> dict:
    """What ``vdlab tyre sweep --json`` prints: ``{"rows": [one dict per row]}``."""
    from vdlab.tyre_table.table import SWEEP_COLUMNS

    values = [sweep.columns[name].tolist() for name in SWEEP_COLUMNS]  # Python scalars
    return {
        "rows": [dict(zip(SWEEP_COLUMNS, row, strict=True)) for row in zip(*values, strict=True)]
    }


def sweep_text(sweep) -> str:
    """The whole sweep as an aligned text table (``%.6g``), one line per row: what
    ``vdlab tyre sweep`` prints without an output file (no pandas: the command starts
    faster)."""
    from vdlab.tyre_table.table import SWEEP_COLUMNS

    def cell(value) -> str:
        if isinstance(value, str):
            return value
        return "NaN" if math.isnan(value) else f"{value:.6g}"

    columns = [[name, *(cell(value) for value in sweep.columns[name].tolist())]
               for name in SWEEP_COLUMNS]  # fmt: skip
    widths = [max(len(text) for text in column) for column in columns]
    left = [name == "model" for name in SWEEP_COLUMNS]  # names read best left-aligned
    return "\n".join(
        " ".join(text.ljust(width) if flush_left else text.rjust(width)
                 for text, width, flush_left in zip(line, widths, left, strict=True))
        for line in zip(*columns, strict=True)
    )  # fmt: skip


def sweep_command(arguments) -> int:
    """Handler of ``vdlab tyre sweep``."""
    outputs = Outputs(arguments)
    sweep, counts = sweep_from_arguments(arguments)
    outputs.table("csv", sweep)
    outputs.figure(sweep)
    if outputs.json(sweep_json_dict(sweep)):
        return 0
    if outputs.quiet or outputs.stdout_taken:
        return 0
    outputs.text(sweep_summary(sweep, *counts), sweep_text(sweep))
    return 0


def sweep_summary(sweep, slips: int, cambers: int, loads: int, models: int) -> str:
    """A few lines: the sweep's size and each curve's largest |F_y|."""
    lines = [
        f"sweep: {slips} slip angle(s) x {cambers} camber(s) x {loads} load(s) x "
        f"{models} model(s) = {len(sweep)} rows"
    ]
    for quantity, value, unit in sweep.rows()[2:]:
        lines.append(f"  {quantity}: {value:.5g} {unit}")
    return "\n".join(lines)
