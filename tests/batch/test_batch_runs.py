"""Batch runs against the commands they stand for: the same results, bad rows kept in
their row, the table's files, kept time series and resumed runs."""

import json
import math

import pandas as pd
import pytest

from vdlab import sweep
from vdlab.batch import grid_rows, run_batch_file
from vdlab.batch.table import flatten
from vdlab.cli.main import main
from vdlab.errors import InputFileError

SHORT = {"end-time": 1.0, "sample-time": 0.01}
"""A short run: the comparisons below concern bookkeeping, not the dynamics."""


def _command_json(capsys, *argv):
    assert main([*argv, "--json"]) == 0
    return flatten(json.loads(capsys.readouterr().out))


@pytest.fixture(scope="module")
def cornering_table():
    grid = {"speed": [15.0, 25.0], "steer-deg": [1, 2], **SHORT}
    return sweep("cornering", grid)


def test_grid_rows_are_the_cartesian_product_first_key_slowest():
    assert grid_rows({"a": [1, 2], "b": [3, 4], "c": 5}) == [
        {"a": 1, "b": 3, "c": 5},
        {"a": 1, "b": 4, "c": 5},
        {"a": 2, "b": 3, "c": 5},
        {"a": 2, "b": 4, "c": 5},
    ]


def test_each_sweep_row_is_exactly_what_the_command_prints(cornering_table, capsys):
    assert len(cornering_table) == 4
    assert cornering_table["error"].isna().all()
    row = cornering_table.iloc[3]  # speed 25, steer 2
    expected = _command_json(capsys, "cornering", "--speed", "25", "--steer-deg", "2",
                             "--end-time", "1", "--sample-time", "0.01")  # fmt: skip
    for key, value in expected.items():
        column = key if key in cornering_table else None
        assert column is not None, key
        if isinstance(value, float):
            assert row[column] == value, key  # the same code on the same inputs: bit-equal
        elif value is None:
            assert row[column] is None or (isinstance(row[column], float) and
                                           math.isnan(row[column])), key  # fmt: skip
        else:
            assert row[column] == value, key


def test_results_differ_between_rows_as_the_inputs_do(cornering_table):
    peak = cornering_table["runs.nonlinear.max_lateral_acceleration"]
    # A larger steer at the same speed turns harder (W&P eq. (13): a_y grows with steer).
    assert peak[1] > peak[0] and peak[3] > peak[2]


def test_bad_rows_keep_their_message_and_never_stop_the_others():
    rows = [
        {"speed": 20, **SHORT},
        {"speed": "fast", **SHORT},
        {"speed": 20, "colour": "red", **SHORT},
        {"speed": 1e9, **SHORT},
        {"speed": 22, **SHORT},
    ]
    table = sweep("cornering", rows)
    errors = list(table["error"])
    assert pd.isna(errors[0]) and pd.isna(errors[4])
    assert "row 2, column speed: 'fast' is not a number" in errors[1]
    assert "row 3, column colour: not an option of vdlab cornering" in errors[2]
    assert "steer-deg" in errors[2]  # the allowed columns are named
    assert errors[3].startswith("row 4: ") and "speed" in errors[3]
    assert all("\n" not in message for message in errors if isinstance(message, str))
    assert math.isfinite(table["runs.nonlinear.max_lateral_acceleration"][4])


def test_a_row_naming_no_lab_and_an_unknown_lab_are_row_errors():
    table = sweep(None, [{"speed": 20}, {"lab": "boat"}, {"lab": "cornering", **SHORT}])
    assert "no lab" in table["error"][0]
    assert "lab = 'boat' is not allowed" in table["error"][1]
    assert pd.isna(table["error"][2])


def test_every_lab_runs_from_one_file(tmp_path, capsys):
    path = tmp_path / "mixed.csv"
    path.write_text(
        "lab,test,subcommand,speed,load,slip-angle-deg,radius\n"
        "handling,circle,,,,,40\n"
        "tyre,,run,,3000,4,\n"
        "cornering,,,20,,,\n"
        "tyre,,,,,,\n"
    )
    table = run_batch_file(path)
    assert table["error"][:3].isna().all()
    assert "needs a subcommand column: run, sweep" in table["error"][3]
    tyre = _command_json(capsys, "tyre", "run", "--load", "3000", "--slip-angle-deg", "4")
    key = next(key for key, value in tyre.items() if isinstance(value, float))
    assert table[key][1] == tyre[key]
    circle = _command_json(capsys, "handling", "circle", "--radius", "40")
    key = next(key for key, value in circle.items() if isinstance(value, float))
    assert table[key][0] == circle[key]


def test_abs_rows_run_the_workbench_as_vdlab_abs(capsys):
    table = sweep("abs", [{"initial-speed": 12, "abs": "off"}, {"abs": "maybe"}])
    expected = _command_json(capsys, "abs", "--initial-speed", "12", "--abs", "off")
    for key, value in expected.items():
        if isinstance(value, float):
            assert table[key][0] == value, key
    assert "'maybe'" in table["error"][1]


@pytest.mark.parametrize("suffix", [".csv", ".jsonl", ".parquet"])
def test_the_table_files_read_back_as_the_table(tmp_path, cornering_table, suffix):
    from vdlab.batch.table import output_format, write_table

    path = tmp_path / f"out{suffix}"
    write_table(cornering_table, path, output_format(path))
    if suffix == ".csv":
        back = pd.read_csv(path)
    elif suffix == ".jsonl":
        back = pd.read_json(path, lines=True, precise_float=True)
    else:
        back = pd.read_parquet(path)
    assert list(back.columns) == list(cornering_table.columns)
    column = "runs.nonlinear.max_lateral_acceleration"
    # CSV and JSON write floats with round-trip repr: the values come back exactly.
    assert list(back[column]) == list(cornering_table[column])
    assert not list(tmp_path.glob(".*.tmp"))  # the temporary file was renamed


def test_save_runs_keeps_each_series_as_the_command_writes_it(tmp_path, capsys):
    folder = tmp_path / "runs"
    table = sweep("cornering", [{"speed": 20, **SHORT}], save_runs=folder)
    assert table["series_file"][0] == "row-1.csv"
    assert main(["cornering", "--speed", "20", "--end-time", "1", "--sample-time", "0.01",
                 "--csv", str(tmp_path / "own.csv"), "--quiet"]) == 0  # fmt: skip
    assert (folder / "row-1.csv").read_bytes() == (tmp_path / "own.csv").read_bytes()


def test_a_cached_run_is_read_not_run_and_equals_the_run(tmp_path, monkeypatch):
    rows = [{"speed": 20, **SHORT}, {"speed": 21, **SHORT}]
    cache = tmp_path / "cache"
    first = sweep("cornering", rows[:1], cache=cache)
    from vdlab.batch.cornering_adapter import CorneringAdapter

    original = CorneringAdapter.run
    ran = []

    def counting(self, arguments):
        ran.append(arguments.speed)
        return original(self, arguments)

    monkeypatch.setattr(CorneringAdapter, "run", counting)
    # "20.0" is the same run as 20: the key is built from the parsed options.
    resumed = sweep("cornering", [{"speed": "20.0", **SHORT}, rows[1]], cache=cache)
    assert ran == [21.0]
    column = "runs.nonlinear.max_lateral_acceleration"
    assert resumed[column][0] == first[column][0]


def test_the_batch_command_writes_the_table_and_a_summary(tmp_path, capsys):
    path = tmp_path / "runs.toml"
    path.write_text('lab = "cornering"\nend-time = 1.0\n[slow]\nspeed = 10\n[quick]\nspeed = "x"\n')
    out = tmp_path / "table.parquet"
    assert main(["batch", str(path), "--output", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["runs"] == 2 and summary["errors"] == 1
    table = pd.read_parquet(out)
    assert list(table["name"]) == ["slow", "quick"]
    assert "run [quick], column speed" in table["error"][1]


def test_the_batch_command_to_stdout_and_its_input_errors(tmp_path, capsys):
    path = tmp_path / "runs.csv"
    path.write_text("speed,end-time\n20,1\n")
    assert main(["batch", str(path), "--lab", "cornering", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.out.startswith("lab,speed,end-time,error,") and captured.err == ""
    assert main(["batch", str(tmp_path / "none.csv"), "--output", str(tmp_path / "t.csv")]) == 2
    assert not (tmp_path / "t.csv").exists()
    assert main(["batch", str(path), "--output", str(tmp_path / "t.xlsx")]) == 2
    assert "--output" in capsys.readouterr().err
    assert main(["batch", str(path), "--json", "--output", str(tmp_path / "t.txt")]) == 2
    error = json.loads(capsys.readouterr().err)["error"]
    assert error["parameter"] == "output" and error["message"].startswith("--output = ")


def test_parquet_and_dask_without_their_libraries_say_which_extra_to_install(monkeypatch):
    import importlib.util

    from vdlab.batch.distributed import connect
    from vdlab.batch.table import output_format
    from vdlab.errors import InputFileError

    real = importlib.util.find_spec
    absent = {"pyarrow", "distributed"}
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *rest: None if name in absent else real(name, *rest))  # fmt: skip
    with pytest.raises(InputFileError, match=r"output = 'x.parquet' needs pyarrow.*vdlab\[scale\]"):
        output_format("x.parquet")
    with pytest.raises(InputFileError, match=r"workers = '2' needs distributed"):
        connect(workers=2)
    assert output_format("x.csv") == "csv"


def test_progress_counts_every_row_once_and_no_bar_off_a_terminal(monkeypatch):
    import io

    from vdlab.batch.api import _progress_bar, run_batch
    from vdlab.batch.rows import rows_from_records
    from vdlab.batch.runner import RunSettings

    done = []
    rows = rows_from_records([{"speed": 20, **SHORT}, {"speed": "x"}, {"speed": 21, **SHORT}])
    run_batch(rows, RunSettings(default_lab="cornering"), progress=done.append)
    assert sum(done) == 3
    monkeypatch.setattr("sys.stderr", io.StringIO())  # not a terminal
    assert _progress_bar(3) is None


def test_a_file_without_a_lab_column_or_default_is_refused_before_any_run(tmp_path):
    path = tmp_path / "runs.csv"
    path.write_text("speed,steer-deg\n20,1\n25,2\n")
    # every row would carry the same "no lab" error: one line for the file instead
    with pytest.raises(InputFileError, match=r"runs.csv' has no lab column; add one"):
        run_batch_file(path)
    table = run_batch_file(path, lab="cornering")  # a default lab makes it runnable
    assert list(table["error"].isna()) == [True, True]


@pytest.mark.parametrize("option", ["--save-runs", "--cache"])
def test_an_empty_folder_name_is_refused(option, capsys, tmp_path):
    path = tmp_path / "runs.csv"
    path.write_text("lab,speed\ncornering,20\n")
    # Path("") would be the current folder: the runs' files would land where the user stands
    try:
        status = main(["batch", str(path), f"{option}="])
    except SystemExit as stop:
        status = stop.code
    err = capsys.readouterr().err
    assert status == 2 and option in err and err.count("\n") == 1
