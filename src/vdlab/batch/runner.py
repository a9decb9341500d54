"""Running a batch in this process: read each row by its command, plan, run, collect.

A row is read by its lab's command (:mod:`vdlab.batch.options`) and run by its adapter
(:mod:`vdlab.batch.adapters`); its record is the command's ``--json`` dictionary flattened
(:func:`vdlab.batch.table.flatten`) or its one-line error. Nothing a row does stops
another row.

The plan splits the rows into *units*: one row, or a group of rows an adapter runs
together (cornering rows sharing a steer input and a time grid, in the batched kernel),
at most :data:`GROUP_LANES` rows each, formed from the whole batch in its order. The same
plan runs in this process or on Dask workers (:mod:`vdlab.batch.distributed`), chunked by
whole units, so the results are the same row for row whatever runs them.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from vdlab.batch.adapters import adapter_of
from vdlab.batch.options import command_options
from vdlab.batch.rows import LAB_COLUMN, RESERVED_COLUMNS, SUBCOMMAND_COLUMNS
from vdlab.batch.table import ERROR_COLUMN, flatten
from vdlab.errors import ParameterError, VdlabInputError

GROUP_LANES = 128
"""Most rows of one batched group (the lanes of one kernel call) [-]: the kernel's work
rows for 128 vehicles stay in a core's L1 data cache
(:data:`vdlab.cornering.batch_run.LANES`)."""

MIN_GROUP = 8
"""Fewest rows sharing a steer input and a time grid that run as a batched group; fewer
run one by one, exactly as their command runs them [-]."""

SERIES_COLUMN = "series_file"
"""Column naming each run's time-series file (with ``save_runs``)."""


@dataclass(frozen=True)
class Unit:
    """Rows run together: ``kind`` ``"single"`` (one row) or ``"group"`` (one batched
    computation); ``indices`` their positions in the batch."""

    kind: str
    indices: tuple


@dataclass(frozen=True)
class RunSettings:
    """How rows run: the lab of rows without a ``lab`` cell, the folder for each run's time
    series (None: not kept), whether rows may run in batched groups and the folder of
    finished runs (:mod:`vdlab.batch.cache`; None: every row runs)."""

    default_lab: str | None = None
    save_runs: str | None = None
    batched: bool = True
    cache: str | None = None


class _RowError(Exception):
    """A row's one-line message (already prefixed by the row's label)."""


def prepare(row, settings: RunSettings):
    """``(adapter, options, arguments, lab)`` of a row, read by its command.

    Raises
    ------
    _RowError
        The row's one-line message: no or an unknown lab, a sub-command missing or not
        allowed, an unknown column, a cell of the wrong type or not among the choices.
    """
    if row.problem:
        raise _RowError(row.problem)
    lab = _cell(row, LAB_COLUMN) or settings.default_lab
    if not lab:
        raise _RowError(
            f"{row.label}: no lab; give a {LAB_COLUMN} column (cornering, tyre, ...) or a "
            "default lab (vdlab batch --lab NAME)"
        )
    try:
        adapter = adapter_of(lab)
    except VdlabInputError as error:
        raise _RowError(f"{row.label}, column {LAB_COLUMN}: {error.message}") from None
    words = (adapter.command,)
    given = [(name, _cell(row, name)) for name in SUBCOMMAND_COLUMNS if _cell(row, name)]
    if adapter.subcommands:
        if not given:
            column = getattr(adapter, "subcommand_column", "subcommand")
            raise _RowError(
                f"{row.label}: lab {adapter.lab} needs a {column} column: "
                f"{', '.join(adapter.subcommands)}"
            )
        name, value = given[0]
        word = str(value).strip().lower().replace("_", "-")
        if word not in adapter.subcommands:
            raise _RowError(
                f"{row.label}, column {name}: {value!r} is not allowed for lab {adapter.lab}; "
                f"choose one of {', '.join(adapter.subcommands)}"
            )
        words += (word,)
    elif given:
        raise _RowError(
            f"{row.label}, column {given[0][0]}: lab {adapter.lab} has no sub-commands or "
            "tests; leave it empty"
        )
    options = command_options(adapter.module, words, frozenset(adapter.excluded))
    cells = {name: value for name, value in row.cells.items() if name not in RESERVED_COLUMNS}
    try:
        arguments = options.parse(cells)
    except ParameterError as error:
        raise _RowError(f"{row.label}, {error.message}") from None
    return adapter, options, arguments, adapter.lab


def _cell(row, name):
    value = row.cells.get(name, "")
    return value.strip() if isinstance(value, str) else value


def plan_units(batch, settings: RunSettings) -> list:
    """The units of a batch, in the order of their first row (see the module docstring)."""
    groups: dict = {}
    singles = []
    for row in batch.rows:
        key = None
        if settings.batched and settings.save_runs is None:
            try:
                adapter, _, arguments, lab = prepare(row, settings)
                if hasattr(adapter, "group_key"):
                    own = adapter.group_key(arguments)
                    key = None if own is None else (lab, own)
            except (_RowError, VdlabInputError):
                key = None
        if key is None:
            singles.append(Unit("single", (row.index,)))
        else:
            groups.setdefault(key, []).append(row.index)
    units = list(singles)
    for indices in groups.values():
        if len(indices) < MIN_GROUP:
            units += [Unit("single", (index,)) for index in indices]
            continue
        for start in range(0, len(indices), GROUP_LANES):
            units.append(Unit("group", tuple(indices[start : start + GROUP_LANES])))
    units.sort(key=lambda unit: unit.indices[0])
    return units


def run_unit(rows_by_index: dict, unit: Unit, settings: RunSettings, total: int) -> list:
    """``[(index, record), ...]`` of one unit's rows (``total``: rows in the batch, for
    the series files' names)."""
    if unit.kind == "group":
        return _run_group(rows_by_index, unit, settings)
    row = rows_by_index[unit.indices[0]]
    return [(row.index, run_row(row, settings, total))]


def run_row(row, settings: RunSettings, total: int = 0) -> dict:
    """One row's record: its flattened ``--json`` dictionary, or its error message."""
    try:
        adapter, options, arguments, lab = prepare(row, settings)
    except _RowError as error:
        return {
            LAB_COLUMN: _cell(row, LAB_COLUMN) or settings.default_lab,
            ERROR_COLUMN: str(error),
        }
    key = None
    if settings.cache is not None:
        from vdlab.batch.cache import cached_record, run_key

        key = run_key(options.words, arguments)
        record = cached_record(settings.cache, key)
        if record is not None and (
            settings.save_runs is None
            or (Path(settings.save_runs) / str(record.get(SERIES_COLUMN, ""))).is_file()
        ):
            return record
    try:
        lab_run = adapter.run(arguments)
    except VdlabInputError as error:
        return {LAB_COLUMN: lab, ERROR_COLUMN: _run_message(row, error, options, arguments)}
    except Exception as error:  # noqa: BLE001 - a batch never stops for one row
        return {LAB_COLUMN: lab, ERROR_COLUMN: _internal_message(row, error)}
    record = _record(lab_run.json, lab)
    if settings.save_runs is not None and lab_run.write_series is not None:
        record[SERIES_COLUMN] = _save_series(row, lab_run, settings.save_runs, total)
    if key is not None:
        from vdlab.batch.cache import keep_record

        keep_record(settings.cache, key, record)
    return record


def _run_group(rows_by_index, unit, settings) -> list:
    rows = [rows_by_index[index] for index in unit.indices]
    prepared = [prepare(row, settings) for row in rows]  # planned: every row reads
    records = {}
    keys = {}
    if settings.cache is not None:  # rows run before are read, as single rows are
        from vdlab.batch.cache import cached_record, run_key

        for row, (_, options, arguments, _) in zip(rows, prepared, strict=True):
            keys[row.index] = run_key(options.words, arguments)
            record = cached_record(settings.cache, keys[row.index])
            if record is not None:
                records[row.index] = record
    pending = [(row, entry) for row, entry in zip(rows, prepared, strict=True)
               if row.index not in records]  # fmt: skip
    adapter = prepared[0][0]
    try:
        outcomes = adapter.run_group([arguments for _, (_, _, arguments, _) in pending])
    except Exception:  # noqa: BLE001 - the group's rows then run one by one
        outcomes = None
    for position, (row, (_, options, arguments, lab)) in enumerate(pending):
        if outcomes is None:
            records[row.index] = run_row(row, settings)
            continue
        outcome = outcomes[position]
        if isinstance(outcome, VdlabInputError):
            record = {LAB_COLUMN: lab, ERROR_COLUMN: _run_message(row, outcome, options, arguments)}
        elif isinstance(outcome, Exception):
            record = {LAB_COLUMN: lab, ERROR_COLUMN: _internal_message(row, outcome)}
        else:
            record = _record(outcome.json, lab)
            if settings.cache is not None:
                from vdlab.batch.cache import keep_record

                keep_record(settings.cache, keys[row.index], record)
        records[row.index] = record
    return [(row.index, records[row.index]) for row in rows]


def _record(data: dict, lab: str) -> dict:
    record = flatten(data)
    record[LAB_COLUMN] = lab
    record[ERROR_COLUMN] = None
    return record


def _run_message(row, error, options, arguments) -> str:
    from vdlab.cli._common import cli_error

    return f"{row.label}: {cli_error(error, options.flags(arguments)).message}"


def _internal_message(row, error) -> str:
    text = " ".join(str(error).split()) or type(error).__name__
    return f"{row.label}: the run failed ({type(error).__name__}: {text}); please report it"


def series_file_name(row, total: int) -> str:
    """The file a row's time series is kept in: ``row-0042.csv``, or the TOML table's name
    (letters, digits, ``-``, ``_`` and ``.`` kept)."""
    name = row.cells.get("name", "")
    if isinstance(name, str) and name.strip():
        safe = "".join(c if c.isalnum() or c in "-_." else "-" for c in name.strip())
        return f"{row.index + 1:0{len(str(max(total, 1)))}d}-{safe.strip('.')}.csv"
    return f"row-{row.index + 1:0{len(str(max(total, 1)))}d}.csv"


def _save_series(row, lab_run, folder, total) -> str:
    name = series_file_name(row, total)
    lab_run.write_series(Path(folder) / name)
    return name


def check_series_folder(folder, parameter: str = "save_runs") -> Path:
    """The folder for the runs' time series (or, ``parameter="cache"``, the finished
    runs), created if missing.

    Raises
    ------
    InputFileError
        A file of that name exists, or the folder cannot be made or written.
    """
    from vdlab.errors import InputFileError

    path = Path(folder)
    if path.exists() and not path.is_dir():
        raise InputFileError(
            f"{parameter} = {str(folder)!r} is a file; give a folder", parameter, str(folder)
        )
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputFileError(
            f"{parameter} = {str(folder)!r} cannot be made: {error.strerror or error}",
            parameter,
            str(folder),
        ) from None
    if not os.access(path, os.W_OK):
        raise InputFileError(
            f"{parameter} = {str(folder)!r} cannot be written (permission)", parameter,
            str(folder),
        )  # fmt: skip
    return path


def available_cores() -> int:
    """Cores this process may run on [-]."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def run_in_process(batch, units, settings: RunSettings, threads: int = 1, progress=None) -> list:
    """Every row's record, in the batch's order.

    ``threads`` > 1 runs the batched groups on that many threads (their kernel releases
    the GIL) while the single rows run here; ``progress(rows_done)`` after each unit.
    """
    rows_by_index = {row.index: row for row in batch.rows}
    total = len(batch.rows)
    records: list = [None] * total

    def collect(pairs):
        for index, record in pairs:
            records[index] = record
        if progress is not None:
            progress(len(pairs))

    groups = [unit for unit in units if unit.kind == "group"]
    singles = [unit for unit in units if unit.kind != "group"]
    if threads <= 1 or not groups:
        for unit in units:
            collect(run_unit(rows_by_index, unit, settings, total))
        return records
    from concurrent.futures import ThreadPoolExecutor, as_completed

    with ThreadPoolExecutor(max_workers=threads) as pool:
        futures = [pool.submit(run_unit, rows_by_index, unit, settings, total) for unit in groups]
        for unit in singles:
            collect(run_unit(rows_by_index, unit, settings, total))
        for future in as_completed(futures):
            collect(future.result())
    return records
