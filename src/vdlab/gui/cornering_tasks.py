"""The cornering page's work, run in a worker process (:mod:`vdlab.gui.worker`).

Each function takes a :class:`RunInputs` (validated SI inputs, picklable) and returns
plain data: the feedback exactly as ``vdlab cornering --json`` prints it, and the output
columns as float32 for drawing — every sample up to :data:`FULL_RESOLUTION_SAMPLES`, each
bucket's extremes beyond (a zoom then asks for its window, :func:`window_columns`).
The CSV export re-runs the same inputs and writes every sample in float64, exactly as the
CLI does. No Panel import: the state and the tests call these directly too.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field

import numpy as np

from vdlab import cornering as core
from vdlab.gui.decimation import bucket_extremes, decimated_indices, strided_indices, window_of

FULL_RESOLUTION_SAMPLES = 200_001
"""Runs up to this many samples come back whole (float32: about 10 MB for both models at
the limit, 1 MB for the default run); longer ones as a selection of
:data:`OVERVIEW_POINTS` points per column."""

OVERVIEW_POINTS = 4_000
"""Points kept per column of a long run's overview (twice a wide screen's pixels)."""

OVERLAY_POINTS = 2_000
"""Samples kept of a run that becomes a faded overlay: every k-th one and each column's
extremes (:func:`~vdlab.gui.decimation.strided_indices`); a visual reference, kept small
per session."""

PLOT_COLUMNS = tuple(name for name in core.OUTPUT_COLUMNS)


@dataclass(frozen=True)
class PlotView:
    """What the page shows when it asks for a run: the two outputs and the plot width
    [pixels] (None: not known yet), so that the worker returns the traces ready to draw."""

    first: str
    second: str
    pixels: int | None = None


@dataclass(frozen=True)
class RunInputs:
    """Validated, SI inputs of one run, plus the settings as the student typed them.

    ``settings`` maps a setting's key to its shown text (``{"speed": "20 m/s", ...}``);
    the history and the overlay labels compare them.
    """

    vehicle: object
    steer: object
    speed: float
    end_time: float
    sample_time: float
    tyre: str
    settings: dict = field(default_factory=dict)

    @property
    def samples(self) -> int:
        """Output samples of the run (both models have the same)."""
        return int(round(self.end_time / self.sample_time)) + 1


@dataclass(frozen=True)
class CorneringOutcome:
    """What a run sends back to the page.

    Attributes
    ----------
    json : dict
        ``CorneringReport.to_json_dict()``: the feedback, the numbers the CLI prints.
    columns : dict
        ``{model: {column: float32 array}}`` in SI units.
    complete : bool
        True if ``columns`` hold every sample; False for a long run's overview.
    samples : int
        Samples of the run (of each model).
    view : PlotView or None
        The outputs the traces below were made for.
    traces : dict
        ``{model: {"t", "a", "b", "X", "Y"}}``: the plots' arrays for :attr:`view`,
        decimated to the plot's width (:mod:`vdlab.gui.cornering_series`).
    overlay_indices : dict
        ``{model: indices}`` of the samples kept when the run becomes an overlay.
    """

    json: dict
    columns: dict
    complete: bool
    samples: int
    view: PlotView | None = None
    traces: dict = field(default_factory=dict)
    overlay_indices: dict = field(default_factory=dict)


def _report(inputs: RunInputs):
    return core.run_cornering(
        inputs.vehicle,
        inputs.steer,
        inputs.speed,
        inputs.end_time,
        sample_time=inputs.sample_time,
        models=core.CORNERING_MODELS,
        tyre=inputs.tyre,
    )


def _float32_columns(run, indices=None) -> dict:
    if indices is None:
        return {name: np.asarray(values, dtype=np.float32) for name, values in run.columns.items()}
    return {
        name: np.asarray(values[indices], dtype=np.float32) for name, values in run.columns.items()
    }


def run(inputs: RunInputs, view: PlotView | None = None) -> CorneringOutcome:
    """Run both models and return the feedback, the columns, and (for ``view``) the
    traces ready to draw: the decimation is done here, in the worker, so that the
    server's event loop only hands the arrays to the browser."""
    from vdlab.gui.cornering_series import path_series, time_series

    report = _report(inputs)
    samples = len(next(iter(report.runs.values())).columns["time"])
    complete = samples <= FULL_RESOLUTION_SAMPLES
    columns, traces, overlay_indices = {}, {}, {}
    for model, result in report.runs.items():
        if complete:
            columns[model] = _float32_columns(result)
        else:
            picks = [result.columns[name] for name in PLOT_COLUMNS if name != "time"]
            columns[model] = _float32_columns(result, bucket_extremes(picks, OVERVIEW_POINTS))
        kept = [values for name, values in columns[model].items() if name != "time"]
        overlay_indices[model] = strided_indices(kept, OVERLAY_POINTS).astype(np.int32)
        if view is not None:
            traces[model] = {
                **time_series(columns[model], view.first, view.second, pixels=view.pixels),
                **path_series(columns[model], pixels=view.pixels),
            }
    return CorneringOutcome(report.to_json_dict(), columns, complete, samples, view, traces,
                            overlay_indices)  # fmt: skip


def window_columns(inputs: RunInputs, low: float, high: float, names, points: int) -> dict:
    """A long run's columns ``names`` (and time) over ``[low, high]`` [s], decimated to
    ``points`` per column: ``{model: {column: float32 array}}``."""
    report = _report(inputs)
    columns = {}
    for model, result in report.runs.items():
        time = result.columns["time"]
        start, stop = window_of(time, low, high)
        traces = [result.columns[name] for name in names]
        indices = decimated_indices(traces, points, start, stop)
        columns[model] = {
            name: np.asarray(result.columns[name][indices], dtype=np.float32)
            for name in ("time", *names)
        }
    return columns


def csv_text(inputs: RunInputs) -> str:
    """The run as ``vdlab cornering --csv`` writes it: every sample, float64."""
    buffer = io.StringIO()
    _report(inputs).to_csv(buffer)
    return buffer.getvalue()


def report_for(inputs: RunInputs):
    """The core's full :class:`~vdlab.cornering.CorneringReport` of the inputs (for the lab
    report's figures)."""
    return _report(inputs)


def warm_up() -> None:
    """Run both models once, briefly, so that their kernels are loaded."""
    vehicle = core.load_preset(core.DEFAULT_PRESET)
    core.run_cornering(vehicle, core.StepSteer(0.01), 20.0, 0.05, models=core.CORNERING_MODELS)
