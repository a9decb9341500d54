"""The batch API: :func:`sweep` over a grid or rows, :func:`run_batch_file` for a file."""

from __future__ import annotations

import itertools
import math

from vdlab.batch.rows import (
    FILE_PARAMETER,
    LAB_COLUMN,
    MAX_RUNS,
    SUBCOMMAND_COLUMNS,
    BatchRow,
    BatchTable,
)
from vdlab.batch.runner import RunSettings, available_cores, plan_units, run_in_process
from vdlab.errors import InputFileError, ParameterError, WorkBudgetError


def grid_rows(grid: dict) -> list:
    """The Cartesian product of a grid: ``{"speed": [10, 20], "steer-deg": [1, 2]}`` ->
    four rows, the first key varying slowest. A value that is not a list (a number, a
    text) is the same in every row.

    Raises
    ------
    ParameterError
        An empty list, or a grid that is not a dict.
    WorkBudgetError
        More than :data:`vdlab.batch.rows.MAX_RUNS` rows.
    """
    if not isinstance(grid, dict):
        raise ParameterError(
            f"grid = {type(grid).__name__} is not allowed; give a dict of lists", "grid"
        )
    axes = {}
    for key, values in grid.items():
        if isinstance(values, str | bytes) or not hasattr(values, "__iter__"):
            values = [values]
        values = list(values.tolist() if hasattr(values, "tolist") else values)
        if not values:
            raise ParameterError(f"grid[{key!r}] is an empty list; give at least one value", "grid")
        axes[key] = values
    count = math.prod(len(values) for values in axes.values())
    if count > MAX_RUNS:
        raise WorkBudgetError(
            f"grid: {count:,} runs; at most {MAX_RUNS:,} are run (use fewer values)", "grid", count
        )
    keys = list(axes)
    return [dict(zip(keys, values, strict=True)) for values in itertools.product(*axes.values())]


def sweep(
    lab,
    grid_or_rows,
    *,
    subcommand=None,
    workers=None,
    scheduler=None,
    save_runs=None,
    cache=None,
    progress=False,
    batched=True,
):
    """Run many experiments of one lab and return one tidy table.

    Parameters
    ----------
    lab : str or None
        ``"cornering"``, ``"tyre"`` ... (:data:`vdlab.batch.adapters.ADAPTERS`): the lab of
        every row without its own ``lab`` value (None: each row names its lab).
    grid_or_rows : dict, list of dict or pandas.DataFrame
        A grid, ``{option: [values]}`` (the Cartesian product is run, the first key
        varying slowest), or rows, one dict (or DataFrame row) per run. Keys are the
        command's option names without dashes: ``speed``, ``steer-deg`` (or
        ``steer_deg``), ``cg-to-front``, ``model``; a missing or None value is the
        command's default.
    subcommand : str, optional
        The sub-command (``"run"``, ``"sweep"``) or test of rows that have none.
    workers : int, optional
        Run on a ``dask.distributed`` LocalCluster of this many worker processes.
    scheduler : str, optional
        Run on the Dask scheduler at this address (``tcp://host:8786``).
    save_runs : str or path, optional
        Folder receiving each run's time series as its own CSV (column ``series_file``).
    cache : str or path, optional
        Folder of finished runs (:mod:`vdlab.batch.cache`): a row run before with the
        same options is read from it instead of run again, so an interrupted or extended
        sweep resumes where it stopped.
    progress : bool
        A progress bar on standard error when it is a terminal.
    batched : bool
        Run cornering rows that share a step or sine steer, the Dugoff tyre and the output
        grid together in the batched kernel (:mod:`vdlab.cornering.batch_run`; default);
        False runs every row exactly as its command does (``docs/batch.md``).

    Returns
    -------
    pandas.DataFrame
        One row per run in the given order: the input columns, ``error`` (missing, or
        the row's one-line message), then the results of the command's ``--json`` flattened
        with dots (``runs.nonlinear.max_lateral_acceleration``).

    Raises
    ------
    VdlabInputError
        An unknown lab, a grid or rows of the wrong kind, too many runs, a scheduler that
        cannot be reached. A bad row never raises: its message is in ``error``.
    """
    from vdlab.batch.adapters import adapter_of
    from vdlab.batch.rows import rows_from_records

    if lab is not None:
        lab = adapter_of(lab).lab
    if isinstance(grid_or_rows, dict):
        records = grid_rows(grid_or_rows)
    elif hasattr(grid_or_rows, "to_dict") or isinstance(grid_or_rows, list | tuple):
        records = grid_or_rows
    else:
        raise ParameterError(
            f"grid_or_rows = {type(grid_or_rows).__name__} is not allowed; give a dict of "
            "lists (a grid), a list of dicts or a DataFrame (rows)",
            "grid_or_rows",
        )
    batch = rows_from_records(records)
    if subcommand is not None:
        batch = _with_subcommand(batch, str(subcommand))
    settings = RunSettings(default_lab=lab, save_runs=_folder(save_runs),
                           batched=bool(batched), cache=_folder(cache, "cache"))  # fmt: skip
    return run_batch(batch, settings, workers=workers, scheduler=scheduler,
                     progress=progress)  # fmt: skip


def _with_subcommand(batch: BatchTable, word: str) -> BatchTable:
    rows = []
    for row in batch.rows:
        if any(str(row.cells.get(name, "")).strip() for name in SUBCOMMAND_COLUMNS):
            rows.append(row)
        else:
            rows.append(BatchRow(row.index, row.label, {"subcommand": word, **row.cells},
                                 row.problem))  # fmt: skip
    columns = batch.columns if "subcommand" in batch.columns else ["subcommand", *batch.columns]
    return BatchTable(rows, columns, batch.source)


def _folder(folder, parameter="save_runs"):
    if folder is None:
        return None
    from vdlab.batch.runner import check_series_folder

    return str(check_series_folder(folder, parameter).resolve())  # the same on workers


def run_batch(batch, settings, *, workers=None, scheduler=None, threads=None, progress=False,
              chunk_rows=None):  # fmt: skip
    """Run a :class:`~vdlab.batch.rows.BatchTable` and return its table (a DataFrame).

    ``progress``: True (a bar on a terminal) or a callable ``progress(rows_done)``.
    ``chunk_rows``: rows per Dask task (default: about 4 tasks per worker).
    """
    from vdlab.batch.table import result_table

    units = plan_units(batch, settings)
    bar = _progress_bar(len(batch.rows)) if progress is True else None
    report = bar.update if bar is not None else (progress if callable(progress) else None)
    try:
        if workers is not None or scheduler is not None:
            from vdlab.batch.distributed import run_on_dask

            records = run_on_dask(batch, units, settings, workers=workers, scheduler=scheduler,
                                  progress=report, chunk_rows=chunk_rows)  # fmt: skip
        else:
            threads = available_cores() if threads is None else max(1, int(threads))
            records = run_in_process(batch, units, settings, threads, report)
    finally:
        if bar is not None:
            bar.close()
    return result_table(batch, records)


def run_batch_file(path, output=None, *, lab=None, format=None, **options):  # noqa: A002
    """Run a batch file (CSV or TOML, :mod:`vdlab.batch.rows`) and return its table;
    with ``output``, also write it there (``.csv``, ``.jsonl``, ``.parquet``, by the
    suffix or ``format``). ``options`` as :func:`sweep` (``workers``, ``scheduler``,
    ``save_runs``, ``cache``, ``progress``, ``batched``)."""
    from vdlab.batch.adapters import adapter_of
    from vdlab.batch.rows import read_batch_file
    from vdlab.batch.table import output_format, write_table

    chosen = output_format(output, format) if output is not None else None
    if lab is not None:
        lab = adapter_of(lab).lab
    batch = read_batch_file(path)
    if lab is None and LAB_COLUMN not in batch.columns:
        # every row would fail alike: say it once, before any run
        raise InputFileError(
            f"{FILE_PARAMETER} = {batch.source!r} has no {LAB_COLUMN} column; add one "
            f"(cornering, handling, abs, tyre) or give the lab of every row (--lab NAME)",
            FILE_PARAMETER,
            batch.source,
        )
    settings = RunSettings(
        default_lab=lab,
        save_runs=_folder(options.pop("save_runs", None)),
        cache=_folder(options.pop("cache", None), "cache"),
        batched=bool(options.pop("batched", True)),
    )
    frame = run_batch(batch, settings, **options)
    if output is not None:
        write_table(frame, output, chosen)
    return frame


def _progress_bar(total: int):
    """A tqdm bar on standard error when it is a terminal, else None."""
    import sys

    if not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc="vdlab batch", unit="run", file=sys.stderr, leave=False)
