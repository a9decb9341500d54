"""The pieces every page is built on, without a browser: field reading, the run history,
decimation of plotted traces, the saved-session store."""

import sqlite3
import time

import numpy as np
import pytest

from vdlab.errors import InputFileError, ParameterError
from vdlab.gui.decimation import (
    bucket_extremes,
    decimated_indices,
    strided_indices,
    target_points,
    window_of,
)
from vdlab.gui.fields import FieldSpec, number_text, upload_text
from vdlab.gui.history import RunHistory, describe_changes, history_table_html
from vdlab.gui.store import (
    SessionStore,
    decode_state,
    encode_state,
    new_browser_id,
    storage_key,
    valid_browser_id,
)

SPEED = FieldSpec("initial_speed", "Initial speed v0", "m/s", "help", 1.0, 0.0, 60.0,
                  low_inclusive=False)  # fmt: skip


# ----------------------------------------------------------------------- fields
@pytest.mark.parametrize(
    "raw, message",
    [
        ("", "Initial speed v0 [m/s] is empty; enter a number in m/s"),
        ("  ", "Initial speed v0 [m/s] is empty; enter a number in m/s"),
        ("abc", "Initial speed v0 [m/s]: 'abc' is not a number; enter a number in m/s"),
        ("nan", "Initial speed v0 [m/s]: 'nan' is not allowed; enter a finite number in m/s"),
        ("-inf", "Initial speed v0 [m/s]: '-inf' is not allowed; enter a finite number in m/s"),
        ("0", "Initial speed v0 [m/s]: 0 m/s is not allowed; it must lie in (0, 60] m/s"),
        ("1e308", "Initial speed v0 [m/s]: 1e+308 m/s is not allowed; it must lie in (0, 60] m/s"),
        (True, "Initial speed v0 [m/s]: True is not a number"),
    ],
)
def test_a_field_words_every_bad_text_with_its_label_and_unit(raw, message):
    with pytest.raises(ParameterError) as caught:
        SPEED.read(raw)
    assert str(caught.value) == message and caught.value.parameter == "initial_speed"


def test_a_field_reads_what_a_student_types():
    assert SPEED.read(" 12.5 ") == 12.5 and SPEED.read("6e1") == 60.0 and SPEED.read(3) == 3.0


def test_a_core_error_is_renamed_to_the_field_title():
    error = ParameterError("initial_speed = 70 m/s is not allowed; at most 60", "initial_speed")
    assert SPEED.message(error) == "Initial speed v0 [m/s] = 70 m/s is not allowed; at most 60"


def test_number_text_shows_whole_numbers_without_a_point():
    assert [number_text(v) for v in (20.0, 0.001, 2059.2, None, "1e3")] == [
        "20", "0.001", "2059.2", "", "1e3"]  # fmt: skip


def test_uploads_are_refused_when_empty_huge_or_binary():
    with pytest.raises(InputFileError, match="is empty"):
        upload_text(b"", "a.csv", "steer_file", "a CSV file")
    with pytest.raises(InputFileError, match="at most 5 MiB"):
        upload_text(b"x" * (5 * 1024 * 1024 + 1), "a.csv", "steer_file", "a CSV file")
    with pytest.raises(InputFileError, match="not UTF-8 text"):
        upload_text(b"\xff\xfe\xfa", "a.csv", "steer_file", "a CSV file")
    assert upload_text("\ufefftime\n".encode(), "a.csv", "f", "a CSV") == "time\n"  # BOM dropped


# ---------------------------------------------------------------------- history
def test_a_burst_on_the_same_field_merges_and_anything_else_starts_a_row():
    history = RunHistory(burst_seconds=1.5)
    history.add({"speed": "20 m/s", "mass": "1500 kg"}, {}, now=0.0)
    history.add({"speed": "21 m/s", "mass": "1500 kg"}, {}, now=10.0)  # a new row
    _, merged = history.add({"speed": "22 m/s", "mass": "1500 kg"}, {}, now=10.5)
    assert merged and [r.number for r in history.records] == [2, 1]
    assert history.records[0].settings["speed"] == "22 m/s"
    assert history.records[0].changed == ("speed",)
    _, merged = history.add({"speed": "22 m/s", "mass": "1600 kg"}, {}, now=11.0)
    assert not merged  # another field: a new row, even within the window
    _, merged = history.add({"speed": "22 m/s", "mass": "1700 kg"}, {}, now=14.0)
    assert not merged  # the same field, but after the window
    assert [r.number for r in history.records] == [4, 3, 2, 1]


def test_the_history_survives_its_saved_form():
    history = RunHistory()
    for index in range(3):
        history.add({"speed": f"{20 + index} m/s"}, {"k": index}, now=100.0 * index)
    again = RunHistory()
    again.restore(history.to_saved())
    assert again.records == history.records and again.count == 3
    again.restore({"records": [{"garbage": 1}], "count": "x"} | {"count": 0})
    assert again.records == []


def test_changes_are_listed_short():
    settings = {"vehicle": "truck", "mass": "9000 kg", "cg": "2 m", "speed": "20 m/s"}
    grouped = (("vehicle", ("mass", "cg")),)
    names = {"mass": "m", "speed": "V_x"}
    assert describe_changes(settings, ("vehicle", "mass", "cg"), names, grouped) == "vehicle truck"
    text = describe_changes(settings, ("mass", "cg", "speed", "vehicle"), names, limit=3)
    assert text == "m 9000 kg, cg 2 m, + 2 more"
    assert describe_changes(settings, (), names) == "same inputs"


def test_the_history_table_has_a_fixed_height_and_escapes_text():
    history = RunHistory()
    history.add({"speed": "<b>20</b>"}, {}, now=0.0)
    block = history_table_html(history.records, ("run", "speed"),
                               lambda r: {"run": r.number, "speed": r.settings["speed"]},
                               "t", height=170)  # fmt: skip
    assert "height:170px" in block and "&lt;b&gt;20" in block and "<b>20" not in block


# ------------------------------------------------------------------- decimation
def test_decimation_keeps_ends_extremes_and_the_budget():
    rng = np.random.default_rng(1)
    trace = np.cumsum(rng.normal(size=1_000_001)).astype(np.float32)
    spike = trace.copy()
    spike[123_457] = 1e6  # a one-sample spike must survive
    indices = decimated_indices((trace, spike), target_points(800))
    assert indices[0] == 0 and indices[-1] == trace.size - 1
    assert np.all(np.diff(indices) > 0)
    assert indices.size <= 2 * 1600 + 6  # two traces of 2 points per pixel, ends, extremes
    assert trace[indices].max() == trace.max() and trace[indices].min() == trace.min()
    assert 123_457 in indices


def test_decimation_of_a_window_and_of_non_finite_traces():
    time_ = np.linspace(0.0, 10.0, 10_001)
    start, stop = window_of(time_, 2.0, 3.0)
    assert time_[start] <= 2.0 - 0.05 and time_[stop - 1] >= 3.0 + 0.05
    trace = np.sin(time_)
    trace[5_000:] = np.nan  # a diverged run
    indices = decimated_indices((trace,), 200, start=0, stop=trace.size)
    assert indices.size <= 200 + 4 and np.nanmax(trace[indices]) == np.nanmax(trace)
    assert decimated_indices((np.zeros(50),), 200).size == 50  # short traces are kept


def test_decimation_keeps_the_finite_extremes_next_to_nan_and_infinity():
    # The extremes are searched in place when every value is finite and NaN-aware
    # otherwise; both must pick what numpy's nanargmin/nanargmax pick.
    trace = np.sin(np.linspace(0.0, 20.0, 20_001))
    trace[7_000] = 1.5  # the maximum, a single sample
    with_nan = trace.copy()
    with_nan[12_000:] = np.nan
    with_infinity = trace.copy()
    with_infinity[3_000] = -np.inf
    for values in (trace, with_nan, with_infinity):
        indices = decimated_indices((values,), 200)
        strided = strided_indices((values,), 200)
        for kept in (indices, strided):
            assert np.nanargmin(values) in kept and np.nanargmax(values) in kept
    assert decimated_indices((np.full(1_000, np.nan),), 200).tolist() == [0, 999]  # ends only


def test_bucket_extremes_keep_each_bucket_s_minimum_and_maximum():
    trace = np.sin(np.linspace(0.0, 50.0, 100_001))
    trace[31_234] = 3.0  # single-sample spikes, the run's extremes
    other = np.cos(np.linspace(0.0, 50.0, 100_001))
    other[77_777] = -4.0
    indices = bucket_extremes((trace, other), 400)
    assert indices[0] == 0 and indices[-1] == 100_000
    assert 31_234 in indices and 77_777 in indices
    assert indices.size <= 2 * 400 + 2  # the budget per trace, and the ends
    # each of the 200 equal buckets keeps its own extremes: the drawn envelope is exact
    buckets = np.array_split(np.arange(100_001), 200)
    for bucket in buckets[::37]:
        assert bucket[np.argmax(trace[bucket])] in indices
        assert bucket[np.argmin(other[bucket])] in indices
    diverged = trace.copy()
    diverged[60_000:] = np.nan  # a diverged run's gap is kept as NaN points
    kept = diverged[bucket_extremes((diverged,), 400)]
    assert np.isnan(kept).any() and np.nanmax(kept) == 3.0
    assert bucket_extremes((np.zeros(50),), 400).size == 50  # short traces are kept


def test_strided_selection_keeps_every_extreme():
    trace = np.sin(np.linspace(0.0, 50.0, 100_000))
    indices = strided_indices((trace, -trace), 1000)
    assert indices.size <= 1000 + 5 and trace[indices].max() == trace.max()


# ------------------------------------------------------------------------ store
def test_ids_are_random_and_checked():
    first, second = new_browser_id(), new_browser_id()
    assert first != second and valid_browser_id(first)
    for bad in ("", "x" * 43 + "'", "../../etc", None, 42, "a" * 42):
        assert not valid_browser_id(bad)


def test_states_round_trip_with_arrays_and_non_finite_numbers():
    state = {"a": np.arange(5, dtype=np.float32), "b": [1, {"c": float("inf")}], "d": "text"}
    back = decode_state(encode_state(state))
    np.testing.assert_array_equal(back["a"], state["a"])
    assert back["a"].dtype == np.float32 and back["b"][1]["c"] == float("inf")
    with pytest.raises(ValueError):
        decode_state(encode_state({"x": np.array(["text"], dtype=object)}))


def test_only_the_id_that_saved_a_session_reads_it(tmp_path):
    store = SessionStore(tmp_path)
    mine, other = new_browser_id(), new_browser_id()
    store.save(mine, "cornering", {"speed": "25"})
    assert store.flush()
    assert store.load(mine, "cornering") == {"speed": "25"}
    assert store.load(other, "cornering") is None and store.load(mine, "abs") is None
    assert store.load("not-an-id", "cornering") is None
    rows = sqlite3.connect(store.path).execute("SELECT key FROM sessions").fetchall()
    assert rows == [(storage_key(mine),)]  # the id itself is never stored
    assert mine not in store.path.read_bytes().decode("latin-1")
    store.close()
    reopened = SessionStore(tmp_path)  # a server restart
    assert reopened.labs(mine) == {"cornering": {"speed": "25"}}
    reopened.close()


def test_stale_sessions_expire(tmp_path):
    store = SessionStore(tmp_path, keep_days=1.0)
    old, new = new_browser_id(), new_browser_id()
    store.save(old, "abs", {"x": 1})
    store.save(new, "abs", {"x": 2})
    store.flush()
    with sqlite3.connect(store.path) as connection:  # the old one untouched for two days
        connection.execute("UPDATE sessions SET updated = ? WHERE key = ?",
                           (time.time() - 2 * 86400.0, storage_key(old)))  # fmt: skip
    assert store.load(old, "abs") is None
    assert store.purge() == 1 and store.load(new, "abs") == {"x": 2}
    store.close()


def test_a_load_while_its_save_is_being_written_sees_the_new_state(tmp_path, monkeypatch):
    """A reload right after a run must get that run, also while its save is on its way to
    the database (the write thread has taken it off the queue but not written it yet)."""
    import threading

    from vdlab.gui import store as store_module

    written, release = threading.Event(), threading.Event()
    real = store_module.encode_state

    def slow_encode(state):
        written.set()
        release.wait(10.0)
        return real(state)

    monkeypatch.setattr(store_module, "encode_state", slow_encode)
    monkeypatch.setattr(store_module, "WRITE_DELAY", 0.0)
    sessions = store_module.SessionStore(tmp_path)
    browser = "b" * 43  # the form of a browser id
    sessions.save(browser, "cornering", {"run": 3})
    assert written.wait(10.0)  # the batch is off the queue, not yet in the database
    assert sessions.load(browser, "cornering") == {"run": 3}
    release.set()
    assert sessions.flush(10.0)
    assert sessions.load(browser, "cornering") == {"run": 3}
