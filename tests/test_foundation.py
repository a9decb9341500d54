"""The shared error, range, budget and path machinery every lab uses."""

import json
import math
import os

import pytest

from vdlab.budget import MAX_SAMPLES, require_within_budget
from vdlab.cli._common import NEGATIVE_VALUE, cli_error
from vdlab.cli.main import main
from vdlab.errors import InputFileError, ParameterError, WorkBudgetError
from vdlab.io.paths import read_text, readable_file, writable_output
from vdlab.validation import ParameterRange, ranges_table_markdown, require_integer_in_range

MASS = ParameterRange("mass", 50.0, 1e5, "kg", reason="a go-kart to a loaded truck")


def test_a_range_accepts_its_bounds_and_names_the_parameter_outside():
    assert MASS.check(50.0) == 50.0 and MASS.check(1e5) == 1e5
    for bad in (49.9, 1e6, math.nan, math.inf, -math.inf, "abc", None):
        with pytest.raises(ParameterError) as caught:
            MASS.check(bad)
        assert str(caught.value).startswith("mass = ")
        assert caught.value.parameter == "mass"
        assert "\n" not in str(caught.value)


def test_a_range_in_another_unit_scales_its_bounds():
    pressure = ParameterRange("control_pressure", 1e5, 1e6, "Pa")
    in_bar = pressure.scaled(1e-5, "bar", "control_pressure_bar")
    assert in_bar.describe() == "[1, 10] bar"
    with pytest.raises(ParameterError, match=r"control_pressure_bar = 11 bar .*\[1, 10\] bar"):
        in_bar.check(11.0)


def test_ranges_table_lists_every_entry_with_its_reason():
    table = ranges_table_markdown([MASS])
    assert "| `mass` | [50, 100000] kg | a go-kart to a loaded truck |" in table


def test_whole_numbers_only():
    assert require_integer_in_range("elements", 200.0, 10, 2000) == 200
    for bad in (200.5, 9, 2001, math.nan, True):
        with pytest.raises(ParameterError, match="elements"):
            require_integer_in_range("elements", bad, 10, 2000)


def test_renamed_puts_the_flag_in_place_of_the_api_name():
    error = ParameterError("frequency = 0 Hz is not allowed; it must be > 0", "frequency", 0.0)
    assert str(error.renamed("--frequency-hz")).startswith("--frequency-hz = 0 Hz")
    # a message that does not start with the name gets it as a prefix
    other = ParameterError("rig file x.toml: bad", "radius")
    assert str(other.renamed("--radius")) == "--radius: rig file x.toml: bad"
    assert cli_error(error, {"speed": "--speed"}) is error


def test_budget_refuses_over_the_limit_and_nan():
    require_within_budget("end_time", MAX_SAMPLES, MAX_SAMPLES, "output samples", "raise it")
    for estimate in (MAX_SAMPLES + 1, math.nan):
        with pytest.raises(WorkBudgetError, match="end_time: .*budget.*raise sample_time"):
            require_within_budget(
                "end_time", estimate, MAX_SAMPLES, "output samples", "raise sample_time"
            )


def test_paths_missing_folder_and_writable(tmp_path):
    with pytest.raises(InputFileError, match="does not exist"):
        readable_file("vehicle", tmp_path / "nope.toml")
    with pytest.raises(InputFileError, match="is a folder"):
        readable_file("vehicle", tmp_path)
    with pytest.raises(InputFileError, match="is a folder"):
        writable_output("csv", tmp_path)
    with pytest.raises(InputFileError, match="does not exist"):
        writable_output("csv", tmp_path / "no" / "out.csv")
    for blank in ("", " ", "\t"):  # blanks only: a typing slip, not a name
        with pytest.raises(InputFileError, match="not a file path"):
            writable_output("csv", blank)
    binary = tmp_path / "b.bin"
    binary.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(InputFileError, match="not UTF-8"):
        read_text("vehicle", binary)
    assert writable_output("csv", tmp_path / "out.csv") == tmp_path / "out.csv"
    if os.geteuid() != 0:  # root may write anywhere
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        with pytest.raises(InputFileError, match="permission"):
            writable_output("csv", locked / "x.csv")


@pytest.mark.parametrize("text", ["-5", "-5e3", "-.5", "-inf", "-NaN", "-12:12:0.5"])
def test_negative_numbers_are_values(text):
    assert NEGATIVE_VALUE.match(text)
    assert not NEGATIVE_VALUE.match("--speed") and not NEGATIVE_VALUE.match("-h")


def test_cli_without_a_command_is_one_line_with_status_2(capsys):
    with pytest.raises(SystemExit) as caught:
        main([])
    assert caught.value.code == 2
    error = capsys.readouterr().err.strip()
    assert error.count("\n") == 0 and "choose a command: cornering" in error


def test_cli_version(capsys):
    from vdlab import __version__

    with pytest.raises(SystemExit) as caught:
        main(["--version"])
    assert caught.value.code == 0
    assert capsys.readouterr().out.strip() == f"vdlab {__version__}"


def test_cli_negative_value_reaches_the_range_check_and_names_the_flag(capsys):
    assert main(["cornering", "--speed", "-5e3"]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("vdlab cornering: error: --speed = -5000")


def test_cli_json_errors_are_json_objects(capsys):
    assert main(["cornering", "--friction", "9", "--json"]) == 2
    error = json.loads(capsys.readouterr().err)
    assert error["error"]["parameter"] == "friction_coefficient"
    assert error["error"]["value"] == 9.0
    assert error["error"]["message"].startswith("--friction = 9")
    with pytest.raises(SystemExit):  # an argparse error too
        main(["cornering", "--model", "quantum", "--json"])
    error = json.loads(capsys.readouterr().err)
    assert error["error"]["parameter"] == "--model" and "quantum" in error["error"]["message"]


def test_a_device_is_not_read_and_a_huge_file_is_refused_unread(tmp_path):
    # /dev/zero never ends: reading it would hang
    with pytest.raises(InputFileError, match="not a regular file"):
        read_text("vehicle", "/dev/zero")
    sparse = tmp_path / "huge.toml"
    with open(sparse, "wb") as handle:
        handle.truncate(3_000_000)
    with pytest.raises(InputFileError, match=r"has 3\.0 MB; at most 1 MB is read"):
        read_text("vehicle", sparse, max_bytes=1_000_000)
