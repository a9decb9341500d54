"""``vdlab batch FILE --output PATH``: many runs of any lab from one file, one tidy table.

Thin: :func:`vdlab.batch.run_batch_file` does the work. FILE is a CSV (one run per row)
or a TOML file (one table per run) whose columns are the commands' own option names
without the dashes, plus ``lab`` and, for a command with sub-commands, ``subcommand``
(or ``test``). docs/batch.md has the details.
"""

from __future__ import annotations

import json
import sys
import time

from vdlab.cli._common import folder_path, is_stdout

PARAMETER_FLAGS = {"file": "FILE"}
"""API parameter -> what the user typed, where it is not an option's destination."""

ERROR_LINES_SHOWN = 10
"""Rows' error lines printed on standard error (all of them are in the table)."""


def _positive_integer(text: str) -> int:
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; give 1 or more")
    return value


def add_parser(subparsers) -> None:
    """Register ``vdlab batch``."""
    from vdlab.batch.adapters import lab_names
    from vdlab.batch.table import FORMAT_NAMES, FORMATS

    parser = subparsers.add_parser(
        "batch",
        description=(
            "Run every row of FILE (a CSV, one run per row, or a TOML file, one table per "
            "run) in one process, or on Dask workers, and write one tidy table: the input "
            "columns, 'error' (a bad row's one-line message; the other rows still run), then "
            "each run's --json results flattened with dots. Columns are the commands' option "
            "names without the dashes (speed, steer-deg, cg-to-front; underscores work too), "
            f"plus lab ({', '.join(lab_names())}) and, for handling, test (step, circle ...), "
            "for tyre, subcommand (run, sweep)."
        ),
        epilog=(
            "Example: printf 'lab,speed,steer-deg\\ncornering,20,1\\ncornering,30,2\\n' > "
            "runs.csv; vdlab batch runs.csv --output results.parquet. See docs/batch.md."
        ),
    )
    parser.add_argument(
        "file",
        metavar="FILE",
        help="the batch file (.csv or .toml; - reads a CSV from standard input)",
    )
    parser.add_argument(
        "--output",
        default="-",
        metavar="PATH",
        help=f"the table: {', '.join(FORMATS)} by the suffix; - writes CSV (or --format "
        "jsonl) to standard output (default: -)",
    )
    parser.add_argument("--format", choices=FORMAT_NAMES, default=None,
                        help="the table's format, whatever the suffix")  # fmt: skip
    parser.add_argument("--lab", default=None, metavar="NAME",
                        help=f"the lab of rows without a lab cell ({', '.join(lab_names())})")  # fmt: skip
    parser.add_argument("--save-runs", metavar="DIR", type=folder_path, default=None,
                        help="keep each run's time series as its own CSV in DIR (created if "
                        "missing; column series_file names it)")  # fmt: skip
    parser.add_argument("--cache", metavar="DIR", type=folder_path, default=None,
                        help="keep each finished run in DIR and read a run made before from "
                        "it instead of running it again: an interrupted or extended batch "
                        "resumes (created if missing)")  # fmt: skip
    parser.add_argument("--single-runs", action="store_true",
                        help="run every cornering row as vdlab cornering does, also rows the "
                        "batched kernel could run together (a step or sine steer, the Dugoff "
                        "tyre, one output grid: docs/batch.md)")  # fmt: skip
    where = parser.add_argument_group("where the runs run (default: this process)")
    engine = where.add_mutually_exclusive_group()
    engine.add_argument("--workers", type=_positive_integer, default=None, metavar="N",
                        help="a Dask LocalCluster of N worker processes on this machine")  # fmt: skip
    engine.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="a running Dask scheduler (tcp://host:8786 or a scheduler file)")  # fmt: skip
    where.add_argument("--chunk-size", type=_positive_integer, default=None, metavar="ROWS",
                       help="rows per Dask task (default: about four tasks per worker)")  # fmt: skip
    output = parser.add_argument_group("output")
    output.add_argument("--json", action="store_true",
                        help="print a JSON summary (runs, errors, output, seconds)")  # fmt: skip
    output.add_argument("--quiet", action="store_true", help="print nothing but errors")
    parser.set_defaults(handler=run_command, parameter_flags=PARAMETER_FLAGS)


def run_command(arguments) -> int:
    """Handler of ``vdlab batch``."""
    from vdlab.batch import run_batch_file
    from vdlab.batch.table import ERROR_COLUMN, output_format
    from vdlab.errors import ParameterError
    from vdlab.io.paths import writable_output

    to_stdout = is_stdout(arguments.output)
    if to_stdout and arguments.json:
        raise ParameterError(
            "output = '-' and --json both write to standard output; send one of them to a file",
            "output",
            "-",
        )
    output_format(arguments.output, arguments.format)
    if not to_stdout:
        writable_output("output", arguments.output)  # refused before any run
    if arguments.chunk_size is not None and arguments.workers is None and not arguments.scheduler:
        raise ParameterError(
            "--chunk-size needs --workers or --scheduler (it sizes the Dask tasks)", "chunk_size"
        )
    start = time.perf_counter()
    frame = run_batch_file(
        arguments.file,
        arguments.output,
        lab=arguments.lab,
        format=arguments.format,
        workers=arguments.workers,
        scheduler=arguments.scheduler,
        chunk_rows=arguments.chunk_size,
        save_runs=arguments.save_runs,
        cache=arguments.cache,
        progress=not arguments.quiet,
        batched=not arguments.single_runs,
    )
    seconds = time.perf_counter() - start
    errors = [message for message in frame[ERROR_COLUMN] if isinstance(message, str)]
    if arguments.json:
        summary = {"runs": len(frame), "errors": len(errors), "output": arguments.output,
                   "seconds": round(seconds, 3)}  # fmt: skip
        json.dump(summary, sys.stdout, indent=2)
        sys.stdout.write("\n")
    if arguments.quiet:
        return 0
    for message in errors[:ERROR_LINES_SHOWN]:
        print(f"vdlab batch: {message}", file=sys.stderr)
    if len(errors) > ERROR_LINES_SHOWN:
        print(f"vdlab batch: ... and {len(errors) - ERROR_LINES_SHOWN} more errors (column "
              f"{ERROR_COLUMN})", file=sys.stderr)  # fmt: skip
    if not arguments.json:
        stream = sys.stderr if to_stdout else sys.stdout
        target = "standard output" if to_stdout else arguments.output
        print(f"vdlab batch: {len(frame):,} runs ({len(frame) - len(errors):,} ok, "
              f"{len(errors):,} with an error) in {seconds:.3g} s -> {target}", file=stream)  # fmt: skip
    return 0
