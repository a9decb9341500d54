"""State and logic of the cornering-lab page, with no Panel or Bokeh import.

:class:`CorneringSession` holds everything one student's page shows: the raw field
values (W&P [1] Fig. 17, fields A and B) as typed, the message of each bad field, the
last good run, the run history (Fig. 18) and the earlier runs kept as faded overlays
(field F). A run goes in three steps, so that the page can run it in a worker process
(:mod:`vdlab.gui.worker`): :meth:`~CorneringSession.validate` gives the run's inputs
(or None, with the messages set), :func:`vdlab.gui.cornering_tasks.run` computes, and
:meth:`~CorneringSession.accept` (or :meth:`~CorneringSession.reject`) takes the outcome.
:meth:`~CorneringSession.calculate` does all three at once, in the calling thread.

Units: the fields use the units they show (degrees, Hz, m/s or km/h, s); everything is
converted to SI before it reaches the core (:mod:`vdlab.cornering`). Signs are SAE
(``docs/conventions.md``): positive steer and yaw rate turn the vehicle to the right.
"""

from __future__ import annotations

import logging
import tempfile
from dataclasses import dataclass
from pathlib import Path

from vdlab import cornering as core
from vdlab.errors import InputFileError, ParameterError, VdlabInputError, WorkBudgetError
from vdlab.gui import cornering_saved as saved
from vdlab.gui import cornering_series as series
from vdlab.gui import cornering_tasks as tasks
from vdlab.gui.cornering_feedback import Feedback, describe_against, feedback_from_json
from vdlab.gui.cornering_fields import (
    FIELD_SPECS,
    GENERAL,
    MAX_PAGE_SAMPLES,
    NONLINEAR_TYRES,
    SPEED_UNITS,
    STEER_KINDS,
    VEHICLE_FIELDS,
    VEHICLE_KEYS,
    field_message,
    field_of,
    field_title,
    format_number,
    speed_spec,
)
from vdlab.gui.cornering_tasks import CorneringOutcome, RunInputs
from vdlab.gui.cornering_tyre_file import NO_TYRE_FILE, TYRE_FILE_CHOICE, TyreFile
from vdlab.gui.decimation import strided_indices
from vdlab.gui.fields import one_line, safe_file_name, upload_text
from vdlab.gui.history import RunHistory
from vdlab.gui.worker import RunTimeout
from vdlab.units import deg_to_rad, kph_to_mps, mps_to_kph

logger = logging.getLogger(__name__)

DEFAULT_VALUES = {
    "steer_kind": "step",
    "steer_deg": 1.0,
    "frequency_hz": 0.5,
    "speed": 20.0,
    "speed_unit": "m/s",
    "end_time": 10.0,
    "sample_time": 0.001,
    "tyre": "dugoff",
}
"""Field B and the choices as a new page starts (a 1° step at 20 m/s for 10 s at 1 ms)."""

_UPLOAD_ERRORS = ("vehicle_file", "steer_file", "tyre_file", "preset")
TYRE_CHOICES = (*NONLINEAR_TYRES, TYRE_FILE_CHOICE)
"""The non-linear model's tyre choices: the laws, and the uploaded ``.tir`` file."""


@dataclass(frozen=True)
class OverlayRun:
    """An earlier run kept as a faded overlay: decimated float32 columns per model."""

    number: int
    settings: dict
    columns: dict  # model -> {column -> float32 array}


class CorneringSession:
    """Everything one student's cornering page holds, independent of any GUI toolkit.

    Parameters
    ----------
    preset : str, optional
        Vehicle preset to start from (default ``core.DEFAULT_PRESET``).
    overlay_limit : int
        Earlier runs kept as faded overlays.
    burst_seconds : float
        Runs this close together that change the same fields are one history row
        (:class:`~vdlab.gui.history.RunHistory`).
    """

    def __init__(self, preset: str | None = None, overlay_limit: int = 3,
                 burst_seconds: float | None = None):  # fmt: skip
        self.overlay_limit = overlay_limit
        self.values: dict = dict(DEFAULT_VALUES)
        self.errors: dict[str, str] = {}
        self.preset = ""
        self.table_steer = None
        self.steer_file_name = ""
        self.steer_file_text = ""
        self.tyre_file: TyreFile | None = None
        self.outcome: CorneringOutcome | None = None
        self.last_inputs: RunInputs | None = None
        self.history = RunHistory() if burst_seconds is None else RunHistory(burst_seconds)
        self.overlays: list[OverlayRun] = []
        self.keep_overlays = True
        self.changed_since_run: list[str] = []
        self.apply_preset(preset or core.DEFAULT_PRESET)

    # ------------------------------------------------------------------ inputs
    def set_value(self, key: str, value) -> str | None:
        """Store one field's raw value (text as typed, or a number); return its message."""
        self.values[key] = value
        self._changed(key)
        self.validate()
        return self.errors.get(key)

    def _changed(self, key: str) -> None:
        if key in self.changed_since_run:
            self.changed_since_run.remove(key)
        self.changed_since_run.append(key)

    def apply_preset(self, name: str) -> None:
        """Fill field A with a preset's values (an unknown name is shown at the preset)."""
        try:
            vehicle = core.load_preset(name)
        except VdlabInputError as error:
            self.errors["preset"] = field_message("preset", error)
            return
        self.errors.pop("preset", None)
        self.preset = name
        self._set_vehicle(vehicle)
        self._changed("preset")

    def _set_vehicle(self, vehicle) -> None:
        for key in VEHICLE_KEYS:
            self.values[key] = float(getattr(vehicle, key))
        self.values["vehicle_name"] = getattr(vehicle, "name", "") or ""
        self._base_vehicle = vehicle
        self.validate()

    def load_vehicle_toml(self, data: bytes | str, filename: str = "vehicle.toml") -> bool:
        """Replace field A by an uploaded vehicle TOML file; False (and a message) if bad."""
        try:
            text = upload_text(data, filename, "vehicle_file", "a vehicle TOML file")
            vehicle = core.vehicle_from_toml_text(text)
        except VdlabInputError as error:
            self.errors["vehicle_file"] = field_message("vehicle_file", error)
            return False
        self.errors.pop("vehicle_file", None)
        self.preset = ""
        if not getattr(vehicle, "name", ""):
            vehicle = vehicle.replace(name=safe_file_name(filename, "vehicle.toml"))
        self._set_vehicle(vehicle)
        self._changed("vehicle_file")
        return True

    def vehicle_toml_text(self) -> str:
        """The vehicle of field A as TOML text, for the download button.

        Raises ``VdlabInputError`` if a field of A is invalid (nothing valid to save).
        """
        return core.vehicle_to_toml_text(self._vehicle())

    def load_steer_csv(self, data: bytes | str, filename: str = "steer.csv") -> bool:
        """Read an uploaded steer CSV (at most 5 MiB); True if good.

        The file is written only inside a ``TemporaryDirectory`` that is removed when
        reading ends, and parsed by the core's ``read_steer_csv``.
        """
        try:
            text = upload_text(data, filename, "steer_file", "a steer CSV file")
            with tempfile.TemporaryDirectory(prefix="vdlab-upload-") as folder:
                path = Path(folder) / safe_file_name(filename, "steer.csv")
                path.write_text(text, encoding="utf-8")
                try:
                    steer = core.read_steer_csv(path)
                except VdlabInputError as error:
                    # Name the student's file, not the temporary copy.
                    message = one_line(error).replace(str(path), filename)
                    raise InputFileError(message, "steer_file") from None
        except VdlabInputError as error:
            self.errors["steer_file"] = field_message("steer_file", error)
            return False
        except (OSError, ValueError) as error:
            self.errors["steer_file"] = (
                f"Steer file (CSV): {filename!r} cannot be read: {one_line(error)}"
            )
            return False
        self.errors.pop("steer_file", None)
        self.table_steer = steer
        self.steer_file_name = filename
        self.steer_file_text = text
        self.values["steer_kind"] = "csv"
        self._changed("steer_file")
        self.validate()
        return True

    def load_tyre_file(self, data: bytes | str, filename: str = "tyre.tir") -> bool:
        """Read an uploaded tyre property file (``.tir``, at most 5 MiB); True if good.

        A good file becomes the non-linear model's tyre (the tyre choice switches to it);
        a bad one leaves the file loaded before, if any, in use, with the message at the
        field."""
        try:
            tyre_file = TyreFile.from_upload(data, filename)
        except VdlabInputError as error:
            self.errors["tyre_file"] = field_message("tyre_file", error)
            return False
        except (OSError, ValueError) as error:  # anything else the parser meets
            self.errors["tyre_file"] = (
                f"Tyre file (.tir): {filename!r} cannot be read: {one_line(error)}"
            )
            return False
        self.errors.pop("tyre_file", None)
        self.tyre_file = tyre_file
        self.values["tyre"] = TYRE_FILE_CHOICE
        self._changed("tyre_file")
        self.validate()
        return True

    def tyre_file_status(self) -> str:
        """The loaded file and the stiffnesses it gives the linear model ("" if none)."""
        if self.tyre_file is None:
            return ""
        try:
            vehicle = self._vehicle()
        except VdlabInputError:
            vehicle = None
        return self.tyre_file.status(vehicle)

    def set_speed_unit(self, unit: str) -> None:
        """Switch the speed field's unit, converting its value so the speed is kept."""
        if unit not in SPEED_UNITS or unit == self.values["speed_unit"]:
            return
        try:
            speed = speed_spec(self.values["speed_unit"]).read(self.values.get("speed"))
        except VdlabInputError:
            speed = None
        if speed is not None:
            converted = mps_to_kph(speed) if unit == "km/h" else kph_to_mps(speed)
            self.values["speed"] = round(converted, 6)
        self.values["speed_unit"] = unit
        self.validate()

    @property
    def speed_mps(self) -> float:
        """Forward speed of the speed field [m/s] (raises if the field is invalid)."""
        speed = speed_spec(self.values["speed_unit"]).read(self.values.get("speed"))
        return kph_to_mps(speed) if self.values["speed_unit"] == "km/h" else speed

    def number(self, key: str) -> float:
        """A number field's value in its unit (raises ``ParameterError`` if bad)."""
        if key == "speed":
            return speed_spec(self.values["speed_unit"]).read(self.values.get("speed"))
        return FIELD_SPECS[key].read(self.values.get(key))

    # ------------------------------------------------------------- validation
    def validate(self) -> RunInputs | None:
        """Check every field; set :attr:`errors` per field; the run's inputs if all good."""
        for key in list(self.errors):
            if key not in (*_UPLOAD_ERRORS, GENERAL):
                del self.errors[key]
        vehicle = self._check_vehicle()
        steer = self._check(self._steer, "steer_deg")
        speed = self._check(lambda: self.speed_mps, "speed")
        end_time = self._check(lambda: self.number("end_time"), "end_time")
        sample_time = self._check(lambda: self.number("sample_time"), "sample_time")
        if end_time is not None and sample_time is not None and sample_time > 0:
            samples = end_time / sample_time + 1
            if samples > MAX_PAGE_SAMPLES:
                key = self._latest_of("end_time", "sample_time")
                self.errors[key] = (
                    f"{field_title(key)}: {format_number(end_time)} s at "
                    f"{format_number(sample_time)} s gives {samples:.4g} samples; the page "
                    f"runs at most {MAX_PAGE_SAMPLES:,}: raise the sample time or shorten "
                    "the end time (the CLI takes longer runs)"
                )
                sample_time = None
        tyre = self._check_tyre(vehicle)
        if self.values.get("steer_kind") == "csv" and self.table_steer is None:
            self.errors.setdefault(
                "steer_file", "Steer file (CSV): no file loaded; upload one or choose Step/Sine"
            )
        if self.blocking_errors() or None in (vehicle, steer, speed, end_time, sample_time, tyre):
            return None
        return RunInputs(vehicle, steer, speed, end_time, sample_time, tyre, self._settings())

    def _check_tyre(self, vehicle):
        """The run's ``tyre=``: a law's name, or the uploaded file's tyre (checked on
        ``vehicle``: its stiffness at the static loads must lie in the lab's range)."""
        tyre = self.values.get("tyre")
        if self.errors.get("tyre_file") == NO_TYRE_FILE:
            del self.errors["tyre_file"]  # said again below if a file is still wanted
        if tyre not in TYRE_CHOICES:
            self.errors["tyre"] = (
                f"Non-linear tyre model: {tyre!r} is not known; choose one of: "
                f"{', '.join(TYRE_CHOICES)}"
            )
            return None
        if tyre != TYRE_FILE_CHOICE:
            return tyre
        if self.tyre_file is None:
            self.errors.setdefault("tyre_file", NO_TYRE_FILE)
            return None
        if vehicle is not None:
            try:
                self.tyre_file.axle_tyres(vehicle)
            except VdlabInputError as error:
                self.errors["tyre_file_use"] = field_message("tyre_file", error)
                return None
        return self.tyre_file.tyre

    def _latest_of(self, *keys) -> str:
        for key in reversed(self.changed_since_run):
            if key in keys:
                return key
        return keys[-1]

    def blocking_errors(self) -> dict[str, str]:
        """The messages that stop a run: a failed upload does not (the fields keep their
        last values), a steer-file message only while the steer kind is "csv"."""
        ignored = {"vehicle_file", "preset", GENERAL}
        if self.values.get("steer_kind") != "csv":
            ignored.add("steer_file")
        if self.values.get("tyre") != TYRE_FILE_CHOICE or self.tyre_file is not None:
            ignored.add("tyre_file")  # a bad new file: the one loaded before stays in use
        return {key: message for key, message in self.errors.items() if key not in ignored}

    def _check(self, function, key):
        try:
            return function()
        except VdlabInputError as error:
            field = field_of(error, key)
            self.errors[field] = field_message(field, error, self.values["speed_unit"])
            return None

    def _check_vehicle(self):
        # Each field is tried alone on the last good vehicle, so every bad field gets its
        # own message at once (the dataclass itself stops at the first bad one).
        changes = {}
        for spec in VEHICLE_FIELDS:
            try:
                value = spec.read(self.values.get(spec.key))
                self._base_vehicle.replace(**{spec.key: value})
                changes[spec.key] = value
            except VdlabInputError as error:
                field = field_of(error, spec.key)
                self.errors[field] = field_message(field, error)
        if len(changes) < len(VEHICLE_KEYS):
            return None
        try:
            return self._base_vehicle.replace(**changes)
        except VdlabInputError as error:
            field = field_of(error, self._latest_of(*VEHICLE_KEYS))
            self.errors[field] = field_message(field, error)
            return None

    def _vehicle(self):
        changes = {spec.key: spec.read(self.values.get(spec.key)) for spec in VEHICLE_FIELDS}
        return self._base_vehicle.replace(**changes)

    def _steer(self):
        kind = self.values.get("steer_kind")
        if kind == "csv":
            if self.table_steer is None:
                raise InputFileError("no steer CSV file loaded", "steer_file")
            return self.table_steer
        steer_deg = self.number("steer_deg")
        if kind == "step":
            return core.StepSteer(deg_to_rad(steer_deg))
        if kind == "sine":
            frequency = self._check(lambda: self.number("frequency_hz"), "frequency_hz")
            if frequency is None:
                return None
            return core.SineSteer(deg_to_rad(steer_deg), frequency)
        raise ParameterError(
            f"steer_kind = {kind!r} is not known; choose one of: {', '.join(STEER_KINDS)}",
            "steer_kind",
        )

    def _settings(self) -> dict:
        """The run's inputs as shown to the student (for the history and overlay labels)."""
        settings = {"vehicle": self.values.get("vehicle_name") or self.preset or "custom"}
        for spec in VEHICLE_FIELDS:
            text = format_number(self.number(spec.key), 5)
            settings[spec.key] = f"{text} {spec.unit}" if spec.unit != "-" else text
        kind = self.values["steer_kind"]
        steer_deg = format_number(self.number("steer_deg")) if kind != "csv" else ""
        if kind == "step":
            settings["steer"] = f"step {steer_deg}°"
        elif kind == "sine":
            settings["steer"] = f"sine {steer_deg}° {format_number(self.number('frequency_hz'))} Hz"
        else:
            settings["steer"] = f"file {self.steer_file_name}"
        settings["speed"] = f"{format_number(self.number('speed'), 5)} {self.values['speed_unit']}"
        settings["end_time"] = f"{format_number(self.number('end_time'))} s"
        settings["sample_time"] = f"{format_number(self.number('sample_time'))} s"
        tyre = self.values["tyre"]
        settings["tyre"] = (
            self.tyre_file.label if tyre == TYRE_FILE_CHOICE and self.tyre_file else tyre
        )
        return settings

    # ------------------------------------------------------------ calculation
    def calculate(self) -> bool:
        """Validate, run both models in this thread and take the outcome; True if good.

        On bad input or a failed run the messages are set and the last good run, the
        history and the overlays stay as they were.
        """
        inputs = self.validate()
        if inputs is None:
            return False
        try:
            outcome = tasks.run(inputs)
        except Exception as error:  # noqa: BLE001 - every failure becomes a message
            self.reject(inputs, error)
            return False
        self.accept(inputs, outcome)
        return True

    def accept(self, inputs: RunInputs, outcome: CorneringOutcome, now: float | None = None,
               restoring: bool = False) -> None:  # fmt: skip
        """Take a run's outcome: it becomes the current run, joins the history (merged into
        the newest row if it continues a burst) and the previous run becomes an overlay.

        ``restoring``: the first run after a reload, which shows the saved newest run
        again; it joins the history only if its inputs differ from that run's.
        """
        self.errors.pop(GENERAL, None)
        newest = self.history.newest
        if not (restoring and newest is not None and newest.settings == inputs.settings):
            summary = {key: value for key, value in outcome.json.items() if key != "vehicle"}
            previous = (self.outcome, self.last_inputs, newest.number if newest else 0)
            _, merged = self.history.add(inputs.settings, summary, now)
            if not merged and previous[0] is not None and self.keep_overlays:
                self._push_overlay(previous[2], previous[0], previous[1])
        self.outcome = outcome
        self.last_inputs = inputs
        self.changed_since_run = []

    # ------------------------------------------------------ saved state, query
    def to_saved(self) -> dict:
        """The session as the store keeps it (:func:`~vdlab.gui.cornering_saved.saved_state`)."""
        return saved.saved_state(self)

    def restore(self, data: dict) -> None:
        """Take back :meth:`to_saved`'s data."""
        saved.restore_state(self, data)

    def query(self) -> dict:
        """``{key: text}`` of the inputs, for the address bar."""
        return saved.query_of(self)

    def apply_query(self, query: dict) -> None:
        """Fill the fields from an address's query."""
        saved.apply_query(self, query)

    def reject(self, inputs: RunInputs | None, error: BaseException) -> None:
        """Show why a run failed at its field; the last good run stays on the page."""
        unit = self.values["speed_unit"]
        if isinstance(error, RunTimeout):
            field = self._latest_of(*FIELD_SPECS, "steer_file", "tyre_file", "tyre") if (
                self.changed_since_run) else GENERAL  # fmt: skip
            if field in FIELD_SPECS:
                shown = self.values.get(field)
                what = f"{field_title(field, unit)} = {shown}"
            else:
                what = field_title(field, unit) if field != GENERAL else "These inputs"
            self.errors[field if field in FIELD_SPECS else GENERAL] = (
                f"{what}: the run took longer than {error.seconds:g} s and was stopped; "
                "choose a value that needs less work (the last good run is still shown)"
            )
        elif isinstance(error, WorkBudgetError | VdlabInputError):
            field = field_of(error, self._latest_of(*FIELD_SPECS) if self.changed_since_run
                             else GENERAL)  # fmt: skip
            self.errors[field] = field_message(field, error, unit)
        else:
            logger.error("cornering run failed: %s", one_line(error))
            self.errors[GENERAL] = (
                f"The calculation failed ({one_line(error)}); the server log has the details."
            )

    def _push_overlay(self, number, outcome: CorneringOutcome, inputs: RunInputs) -> None:
        columns = {}
        for model, cols in outcome.columns.items():
            indices = outcome.overlay_indices.get(model)
            if indices is None:  # an outcome made without them (a test's)
                traces = [values for name, values in cols.items() if name != "time"]
                indices = strided_indices(traces, tasks.OVERLAY_POINTS)
            columns[model] = {name: values[indices] for name, values in cols.items()}
        overlay = OverlayRun(number or 0, inputs.settings, columns)
        self.overlays = [overlay, *self.overlays][: self.overlay_limit]

    def clear_overlays(self) -> None:
        """Forget the faded overlays (the history is kept)."""
        self.overlays = []

    def overlay_label(self, overlay: OverlayRun) -> str:
        """Legend text of an overlay: its run number and what differs from the current run."""
        current = self.last_inputs.settings if self.last_inputs else {}
        return f"run {overlay.number}: {describe_against(overlay.settings, current)}"

    # ---------------------------------------------------------------- outputs
    def feedback(self) -> Feedback | None:
        """Field D for the current (last good) run, or None before the first run."""
        return feedback_from_json(self.outcome.json) if self.outcome is not None else None

    @property
    def run_number(self) -> int:
        """Number of the run shown (its history row), 0 before the first."""
        return self.history.newest.number if self.history.newest else 0

    def _columns(self, model: str):
        if self.outcome is None or model not in self.outcome.columns:
            return None
        return self.outcome.columns[model]

    def plot_series(self, model: str, first: str, second: str, columns=None,
                    window=None, pixels=None) -> dict:  # fmt: skip
        """The time plots' arrays of one model (:func:`~vdlab.gui.cornering_series.time_series`);
        ``columns`` defaults to the current run."""
        columns = self._columns(model) if columns is None else columns
        return series.time_series(columns, first, second, window, pixels)

    def path_series(self, model: str, columns=None, pixels=None) -> dict:
        """The trajectory of one model (:func:`~vdlab.gui.cornering_series.path_series`)."""
        columns = self._columns(model) if columns is None else columns
        return series.path_series(columns, pixels)

    def vehicle_outlines(self, model: str, instants: int = 5) -> dict:
        """Vehicle outlines at ``instants`` evenly spaced times of ``model``'s trajectory."""
        columns = self._columns(model)
        vehicle = self.last_inputs.vehicle if self.last_inputs is not None else None
        return series.vehicle_outlines(columns, vehicle, instants)

    def end_time(self) -> float | None:
        """End time of the run shown [s], or None."""
        return self.last_inputs.end_time if self.last_inputs is not None else None

    def peak(self, model: str, output: str) -> tuple[float, float] | None:
        """``(time [s], value)`` of the largest magnitude of ``output`` (display units) in
        the current run of ``model``."""
        return series.peak(self._columns(model), output)
