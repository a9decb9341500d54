"""The cornering lab in batches: ``vdlab cornering`` rows.

A row runs as ``vdlab cornering`` with the row's options would
(:func:`vdlab.cli.cornering.report_from_arguments`). Rows whose non-linear run the
batched kernel covers (:func:`vdlab.cornering.batch_run.batchable`: a step, or a sine of
one frequency, the Dugoff tyre, one uniform output grid) share a :meth:`group_key`; the
runner gives such groups to :meth:`run_group`, which integrates their non-linear runs
together (:func:`vdlab.cornering.batch_run.simulate_many`) and the rest of each row —
its linear run, metrics and warnings — as the command does.
"""

from __future__ import annotations

from vdlab.batch.adapters import OUTPUT_OPTIONS, LabRun
from vdlab.errors import VdlabInputError


class CorneringAdapter:
    """Rows of ``lab = cornering`` (see :mod:`vdlab.batch.adapters`)."""

    lab = "cornering"
    module = "vdlab.cli.cornering"
    command = "cornering"
    subcommands = ()
    excluded = OUTPUT_OPTIONS | {"plot_vars", "save_vehicle"}

    def run(self, arguments) -> LabRun:
        """One row as ``vdlab cornering --json`` runs it."""
        from vdlab.cli.cornering import report_from_arguments

        report = report_from_arguments(arguments)
        return LabRun(report.to_json_dict(), report.to_csv)

    def group_key(self, arguments):
        """What rows must share to run in one batched computation, or None: the steer
        kind (and a sine's frequency), the end and sample times, for rows with a
        non-linear run of the Dugoff tyre."""
        from vdlab.cli.cornering import models_of, tyre_of

        kind = arguments.input or ("csv" if arguments.steer_file is not None else "step")
        if kind not in ("step", "sine") or arguments.steer_file is not None:
            return None
        if tyre_of(arguments) != "dugoff" or "nonlinear" not in models_of(arguments):
            return None
        frequency = float(arguments.frequency_hz) if kind == "sine" else None
        return (kind, frequency, float(arguments.end_time), float(arguments.sample_time))

    def run_group(self, rows: list) -> list:
        """Rows of one :meth:`group_key`: per row a :class:`LabRun` (the same ``--json``
        keys as :meth:`run`; no time series) or the row's ``VdlabInputError``."""
        from vdlab.cli.cornering import build_steer, build_vehicle
        from vdlab.cornering.batch_run import batchable, simulate_many
        from vdlab.cornering.ranges import check_run_inputs

        outcomes: list = [None] * len(rows)
        ready = []  # (position, vehicle, steer, speed)
        for position, arguments in enumerate(rows):
            try:
                vehicle, steer = build_vehicle(arguments), build_steer(arguments)
                speed = check_run_inputs(vehicle, steer, arguments.speed, arguments.end_time,
                                         arguments.sample_time)  # fmt: skip
            except VdlabInputError as error:
                outcomes[position] = error
                continue
            if batchable(steer, "dugoff", arguments.end_time, arguments.sample_time):
                ready.append((position, vehicle, steer, speed))
        first = rows[ready[0][0]] if ready else None
        batched = []
        if ready:
            batched = simulate_many(
                [vehicle for _, vehicle, _, _ in ready],
                [steer for _, _, steer, _ in ready],
                [speed for _, _, _, speed in ready],
                first.end_time,
                first.sample_time,
            )
        for (position, vehicle, steer, speed), result in zip(ready, batched, strict=True):
            if result is not None:
                outcomes[position] = _report(rows[position], vehicle, steer, speed, result)
        for position, arguments in enumerate(rows):
            if outcomes[position] is None:  # not covered by the kernel: the single run
                outcomes[position] = _single(self, arguments)
        return outcomes


def _report(arguments, vehicle, steer, speed, result):
    """The row's :class:`LabRun` with its non-linear run from the batched kernel."""
    from vdlab.cli.cornering import models_of
    from vdlab.cornering import run_cornering

    try:
        report = run_cornering(
            vehicle, steer, speed, arguments.end_time, sample_time=arguments.sample_time,
            models=models_of(arguments), tyre="dugoff", runs={"nonlinear": result},
        )  # fmt: skip
    except VdlabInputError as error:
        return error
    return LabRun(report.to_json_dict(), None)


def _single(adapter, arguments):
    try:
        return adapter.run(arguments)
    except Exception as error:  # noqa: BLE001 - the runner reports it on the row
        return error


ADAPTER = CorneringAdapter()
