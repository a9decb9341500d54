"""State and logic of the ABS-lab page, with no Panel or Bokeh import.

:class:`AbsSession` holds what one student's ABS page shows: the raw field values (the
rig's inputs: initial speed, control pressure, vertical loads for all wheels and per
wheel, surface, select mode, end time) as typed, the message of each bad field, the last
good pair of runs — the chosen conditions with the ECU on and with it off, for the
side-by-side comparison — and the run history. A run goes in three steps, as on every
page (:class:`vdlab.gui.common.LabPage`): :meth:`~AbsSession.validate` gives the rig with
the conditions (or None), :func:`vdlab.gui.abs_tasks.run` brakes it twice, and
:meth:`~AbsSession.accept` or :meth:`~AbsSession.reject` takes the outcome.

Units: the fields use the units they show (m/s, bar, N, s); everything is converted to SI
before it reaches the core (:mod:`vdlab.abs_bench`).
"""

from __future__ import annotations

import logging
import math

import numpy as np

from vdlab import abs_bench as core
from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.presets import DEFAULT_PRESET
from vdlab.errors import VdlabInputError
from vdlab.gui import abs_tasks as tasks
from vdlab.gui.abs_experiments import (
    MAP_CHOICE_KEYS,
    MAP_NUMBER_KEYS,
    HeatMap,
    HeatMapSettings,
)
from vdlab.gui.fields import FieldSpec, number_text, one_line, specs_by_key
from vdlab.gui.history import RunHistory, describe_changes
from vdlab.gui.worker import RunTimeout
from vdlab.tyres.longitudinal import SURFACE_NAMES
from vdlab.units import PA_PER_BAR
from vdlab.validation import require_choice

logger = logging.getLogger(__name__)

GENERAL = "general"
"""Key of :attr:`AbsSession.errors` for a message that belongs to no single field."""

MAX_END_TIME = 60.0
"""Longest run the page accepts [s] (the paper's stops last 2.5 to 12 s)."""

WHEEL_FIELD_PREFIX = "load_"
"""Per-wheel load fields are ``load_1l`` ... ``load_3r``."""

FIELDS = (
    FieldSpec("initial_speed", "Initial speed v0", "m/s",
              "Drum surface speed when the brakes are applied.", 1.0, 0.0, 60.0,
              low_inclusive=False),
    FieldSpec("control_pressure_bar", "Control pressure", "bar",
              "Pressure set at the driver's valve (gauge); the reservoir holds 8 bar.", 0.5,
              0.0, 10.0),
    FieldSpec("vertical_load", "Vertical load, all wheels", "N",
              "Sets the six strut loads at once; each can then be changed below.", 100.0,
              0.0, 20000.0),
    FieldSpec("end_time", "Longest run", "s", "The run ends when the drums stop, or at this time.",
              1.0, 0.0, MAX_END_TIME, low_inclusive=False),
)  # fmt: skip
WHEEL_FIELDS = tuple(
    FieldSpec(f"{WHEEL_FIELD_PREFIX}{label}", f"Wheel {label}", "N",
              f"Vertical load of wheel {label} (axle {label[0]}, "
              f"{'left' if label[1] == 'l' else 'right'}).", 100.0, 0.0, 20000.0)
    for label in core.WHEEL_LABELS
)  # fmt: skip
FIELD_SPECS = specs_by_key(FIELDS, WHEEL_FIELDS)
SAME_SURFACE = "same"
"""Value of a side's surface field while that side runs on the surface of both."""

CHOICES = {"surface": SURFACE_NAMES, "select": core.SELECT_MODES,
           "reference": core.REFERENCE_SOURCES,
           "surface_left": (SAME_SURFACE, *SURFACE_NAMES),
           "surface_right": (SAME_SURFACE, *SURFACE_NAMES)}  # fmt: skip
CHOICE_LABELS = {"surface": "Tyre–drum surface", "select": "Two-wheel modulators",
                 "reference": "ECU reference speed", "surface_left": "Left drums' surface",
                 "surface_right": "Right drums' surface", "preset": "Preset"}  # fmt: skip

# errors raised by the core name the core's parameter; the page shows them at its field
_CORE_PARAMETER_TO_FIELD = {
    "initial_speed": "initial_speed",
    "control_pressure": "control_pressure_bar",
    "pneumatics.control_pressure": "control_pressure_bar",
    "end_time": "end_time",
    "ecu.cycle_time": "end_time",
    "output_step": "end_time",
    "vertical_load": "vertical_load",
    "surface": "surface",
    "surface_left": "surface_left",
    "surface_right": "surface_right",
    "select": "select",
    "ecu.select": "select",
    "reference": "reference",
    "ecu.reference": "reference",
    "preset": "preset",
}

SETTING_NAMES = {"initial_speed": "v0", "control_pressure_bar": "p_c", "vertical_load": "F_z",
                 "surface": "surface", "select": "select", "end_time": "t_max",
                 "reference": "reference", "surface_left": "left", "surface_right": "right",
                 **{f"{WHEEL_FIELD_PREFIX}{w}": f"F_z {w}" for w in core.WHEEL_LABELS}}  # fmt: skip

SERIES_UNITS = {"t": "s", "v": "m/s", "u": "m/s", "vref": "m/s", "s": "-", "ps": "-",
                "pc": "bar", "pch": "bar"}  # fmt: skip
"""Units of the plotted columns (pressures in bar, as the fields)."""


def _side_surface(friction) -> str:
    if friction is None:
        return SAME_SURFACE
    return friction.name if friction.name in SURFACE_NAMES else SAME_SURFACE


def format_number(value, digits: int = 3) -> str:
    """A number as shown on the page (``digits`` decimals), '—' for None or NaN."""
    if value is None:
        return "—"
    value = float(value)
    if not math.isfinite(value):
        return "—"
    return f"{value:.{digits}f}"


def field_for(error: VdlabInputError) -> str:
    """The page field a core error belongs to."""
    parameter = error.parameter or ""
    if parameter in FIELD_SPECS or parameter in CHOICE_LABELS:
        return parameter
    if parameter.startswith("wheel_") and parameter.endswith(".vertical_load"):
        return f"{WHEEL_FIELD_PREFIX}{parameter[6:8]}"
    return _CORE_PARAMETER_TO_FIELD.get(parameter, GENERAL)


def field_message(field: str, error: VdlabInputError) -> str:
    """A core error worded with the field's label and unit."""
    if field in FIELD_SPECS:
        return FIELD_SPECS[field].message(error)
    if field in CHOICE_LABELS:
        return one_line(error.renamed(CHOICE_LABELS[field]))
    return one_line(error)


class AbsSession:
    """Everything one student's ABS page holds, independent of any GUI toolkit.

    Parameters
    ----------
    preset : str, optional
        Rig preset to start from (default ``paper-rig``).
    """

    def __init__(self, preset: str | None = None, burst_seconds: float | None = None):
        self.values: dict = {"abs_on": True, "wheel": "1l"}
        self.errors: dict[str, str] = {}
        self.preset = ""
        self.rig = None
        self.runs: dict[bool, core.AbsRunResult] = {}
        self.history = RunHistory() if burst_seconds is None else RunHistory(burst_seconds)
        self.changed_since_run: list[str] = []
        self.map_settings = HeatMapSettings()
        """The heat map's fields (:mod:`vdlab.gui.abs_experiments`)."""
        self.heat_map: HeatMap | None = None
        """The last heat map (possibly still filling), or None."""
        self.utilisation: dict | None = None
        """The last R13 utilisation result (:func:`~vdlab.gui.abs_experiments.utilisation_summary`)."""
        self.apply_preset(preset or DEFAULT_PRESET)

    @property
    def run_count(self) -> int:
        """Number of the run shown (its history row), 0 before the first."""
        return self.history.newest.number if self.history.newest else 0

    # ------------------------------------------------------------------ inputs
    def apply_preset(self, name: str) -> None:
        """Fill the fields with a preset's values (an unknown name is shown at the preset)."""
        try:
            rig = core.load_preset(name)
        except VdlabInputError as error:
            self.errors["preset"] = field_message("preset", error)
            return
        self.errors.pop("preset", None)
        self.preset = name
        self.rig = rig
        loads = [w.vertical_load for w in rig.wheels]
        self.values.update(
            initial_speed=rig.initial_speed,
            control_pressure_bar=rig.pneumatics.control_pressure / PA_PER_BAR,
            vertical_load=loads[0],
            end_time=rig.end_time,
            surface=rig.friction.name if rig.friction.name in SURFACE_NAMES else "drum",
            select=rig.ecu.select,
            reference=rig.ecu.reference,
            surface_left=_side_surface(rig.friction_left),
            surface_right=_side_surface(rig.friction_right),
            abs_on=rig.ecu.enabled,
        )
        for label, load in zip(core.WHEEL_LABELS, loads, strict=True):
            self.values[f"{WHEEL_FIELD_PREFIX}{label}"] = load
        self._changed("preset")
        self.validate()

    def _changed(self, key: str) -> None:
        if key in self.changed_since_run:
            self.changed_since_run.remove(key)
        self.changed_since_run.append(key)

    def set_value(self, key: str, value) -> str | None:
        """Store one field's raw value; return its message (or None) at once.

        Setting ``vertical_load`` sets the six wheel loads too.
        """
        self.values[key] = value
        self._changed(key)
        if key == "vertical_load":
            try:
                number = self.number(key)
            except VdlabInputError:
                number = None
            if number is not None:
                for label in core.WHEEL_LABELS:
                    self.values[f"{WHEEL_FIELD_PREFIX}{label}"] = number
        self.validate()
        return self.errors.get(key)

    def number(self, key: str) -> float:
        """A number field's value in its unit (raises ``ParameterError`` if bad)."""
        return FIELD_SPECS[key].read(self.values.get(key))

    def check_fields(self) -> dict:
        """Check every field on its own; returns (and stores) the messages."""
        errors = {k: v for k, v in self.errors.items() if k in ("preset", GENERAL)}
        for key in FIELD_SPECS:
            try:
                self.number(key)
            except VdlabInputError as error:
                errors[key] = one_line(error)
        for key, choices in CHOICES.items():
            try:
                require_choice(key, self.values.get(key), choices)
            except VdlabInputError as error:
                errors[key] = field_message(key, error)
        # the heat map's own fields: shown at once, but they never stop a run
        errors.update(self.map_settings.check())
        self.errors = errors
        return errors

    def validate(self):
        """The rig with the fields' conditions, or None (the messages are set)."""
        errors = self.check_fields()
        blocking = [k for k in errors if k not in ("preset", GENERAL) and not k.startswith("map_")]
        if blocking or self.rig is None:
            return None
        try:
            return self.conditions()
        except VdlabInputError as error:
            field = field_for(error)
            self.errors[field] = field_message(field, error)
            return None

    def conditions(self):
        """The rig with the fields' conditions (raises VdlabInputError if one is bad)."""
        loads = {label: self.number(f"{WHEEL_FIELD_PREFIX}{label}") for label in core.WHEEL_LABELS}
        sides = {f"surface_{side}": self.values.get(f"surface_{side}", SAME_SURFACE)
                 for side in ("left", "right")}  # fmt: skip
        return apply_conditions(
            self.rig,
            initial_speed=self.number("initial_speed"),
            control_pressure=self.number("control_pressure_bar") * PA_PER_BAR,
            wheel_loads=loads,
            surface=self.values["surface"],
            select=self.values["select"],
            reference=self.values.get("reference", "wheels"),
            end_time=self.number("end_time"),
            **{key: value for key, value in sides.items() if value != SAME_SURFACE},
        )

    def settings(self) -> dict:
        """The run's inputs as shown (for the history's "changed" column)."""
        settings = {key: f"{number_text(self.number(key))} {FIELD_SPECS[key].unit}"
                    for key in ("initial_speed", "control_pressure_bar", "end_time")}  # fmt: skip
        loads = [f"{number_text(self.number(f'{WHEEL_FIELD_PREFIX}{w}'))} N"
                 for w in core.WHEEL_LABELS]  # fmt: skip
        # the six loads as one value while they are equal (a change of all six is one change)
        settings["vertical_load"] = loads[0] if len(set(loads)) == 1 else "per wheel"
        for label, load in zip(core.WHEEL_LABELS, loads, strict=True):
            settings[f"{WHEEL_FIELD_PREFIX}{label}"] = load
        settings["surface"] = str(self.values["surface"])
        settings["select"] = str(self.values["select"])
        settings["reference"] = str(self.values.get("reference", "wheels"))
        for side in ("left", "right"):
            settings[f"surface_{side}"] = str(self.values.get(f"surface_{side}", SAME_SURFACE))
        return settings

    # ------------------------------------------------------------- calculation
    def calculate(self) -> bool:
        """Validate and run the conditions with the ECU on and off in this thread; False
        (results kept) on bad input."""
        rig = self.validate()
        if rig is None:
            return False
        try:
            runs = tasks.run(rig)
        except Exception as error:  # noqa: BLE001 - every failure becomes a message
            self.reject(rig, error)
            return False
        self.accept(rig, runs)
        return True

    def accept(self, rig, runs: dict, now: float | None = None, restoring: bool = False):
        """Take a pair of runs: shown, and added to the history (merged into the newest
        row if it continues a burst; after a reload, only if the inputs differ)."""
        self.errors.pop(GENERAL, None)
        self.runs = runs
        settings = self.settings()
        newest = self.history.newest
        if not (restoring and newest is not None and newest.settings == settings):
            self.history.add(settings, summary_of(runs), now)
        self.changed_since_run = []

    def reject(self, rig, error: BaseException) -> None:
        """Show why a run failed at its field; the last good runs stay on the page."""
        if isinstance(error, RunTimeout):
            key = next((k for k in reversed(self.changed_since_run) if k in FIELD_SPECS), None)
            what = (f"{FIELD_SPECS[key].title} = {self.values.get(key)}" if key
                    else "These conditions")  # fmt: skip
            self.errors[key or GENERAL] = (
                f"{what}: the run took longer than {error.seconds:g} s and was stopped; "
                "choose a value that needs less work (the last good runs are still shown)"
            )
        elif isinstance(error, VdlabInputError):
            field = field_for(error)
            self.errors[field] = field_message(field, error)
        else:
            logger.error("ABS run failed: %s", one_line(error))
            self.errors[GENERAL] = (
                f"The calculation failed ({one_line(error)}); the server log has the details."
            )

    # ------------------------------------------------------------ experiments
    def set_map_value(self, key: str, value) -> str | None:
        """Store one heat-map field's raw value; return its message (or None)."""
        self.map_settings.values[key] = value
        self.check_fields()
        return self.errors.get(key)

    def start_heat_map(self):
        """The envelope plan of the heat map for the current conditions (and an empty
        :attr:`heat_map` to fill), or None when a field is bad (the messages are set)."""
        rig = self.validate()
        if rig is None:
            self.errors.setdefault(GENERAL, "Correct the fields marked before the heat map")
            return None
        plan = self.map_settings.plan(rig)
        self.errors.update(self.map_settings.errors)
        if plan is None:
            return None
        self.heat_map = HeatMap.start(self.map_settings, plan)
        return plan

    def experiment_error(self, what: str, error: BaseException, budget: float) -> str:
        """The message of a failed heat map or utilisation test (never a traceback)."""
        if isinstance(error, RunTimeout):
            return (f"{what}: a part took longer than {error.seconds:g} s and was stopped; "
                    "use fewer points or a shorter longest run")  # fmt: skip
        if isinstance(error, VdlabInputError):
            field = field_for(error)
            if field in FIELD_SPECS or field in CHOICE_LABELS:
                return f"{what}: {field_message(field, error)}"
            return f"{what}: {one_line(error)}"
        logger.error("ABS %s failed: %s", what, one_line(error))
        return f"{what} failed ({one_line(error)}); the server log has the details."

    @property
    def result(self):
        """The run shown in the main plots (ECU on or off as the switch says), or None."""
        return self.runs.get(bool(self.values["abs_on"]))

    # ---------------------------------------------------------------- outputs
    def plot_series(self, abs_on: bool | None = None, wheel: str | None = None) -> dict:
        """Columns for the paper's plots (speeds, slip, pressures) of one run.

        Keys (float32): ``t`` [s], ``v`` drum speed, ``u`` the wheel's speed × radius,
        ``vref`` the ECU's reference [m/s]; ``s`` true slip, ``ps`` pseudo-slip [-];
        ``pc`` control pressure, ``pch`` the wheel's chamber pressure [bar].
        """
        run = self.runs.get(bool(self.values["abs_on"]) if abs_on is None else abs_on)
        if run is None:
            return {key: np.zeros(0, np.float32) for key in SERIES_UNITS}
        i = core.WHEEL_LABELS.index(wheel or self.values["wheel"])
        columns = {
            "t": run.time,
            "v": run.vehicle_speed,
            "u": run.wheel_speed[:, i],
            "vref": run.reference_speed,
            "s": run.slip[:, i],
            "ps": run.pseudo_slip[:, i],
            "pc": run.control_pressure / PA_PER_BAR,
            "pch": run.chamber_pressure[:, i] / PA_PER_BAR,
        }
        return {key: np.asarray(value, dtype=np.float32) for key, value in columns.items()}

    def comparison_series(self, wheel: str | None = None) -> dict:
        """``{True: columns, False: columns}`` of :meth:`plot_series` for ECU on and off."""
        return {on: self.plot_series(on, wheel) for on in (True, False)}

    def results_rows(self) -> list[tuple[str, str, str, str]]:
        """The results table: (quantity, unit, ECU off, ECU on), as shown."""
        if not self.runs:
            return []
        rows = results_rows(self.runs[False].metrics, self.runs[True].metrics)
        forces = [self.runs[on].side_forces() for on in (False, True)]
        sides = [(name, "N", *(f"{f[key]:.0f}" for f in forces))
                 for key, name in (("left", "Braking force, left (mean)"),
                                   ("right", "Braking force, right (mean)"),
                                   ("difference", "Braking force, left − right"))]  # fmt: skip
        # after the stop's figures, before the per-wheel rows: the split-μ experiment's
        # result is read at a glance
        return rows[:5] + sides + rows[5:]

    def history_rows(self) -> list[dict]:
        """The history table, newest first (:func:`history_row`)."""
        return [history_row(record) for record in self.history.records]

    def summary(self) -> str:
        """One line comparing the two stops, e.g. for the page's status."""
        if not self.runs:
            return ""
        off, on = self.runs[False].metrics, self.runs[True].metrics
        if off.stopping_time is None or on.stopping_time is None:
            return "The drums did not stop within the run in at least one case."
        return (
            f"ABS on stops in {on.stopping_time:.2f} s over {on.stopping_distance:.1f} m; "
            f"ABS off in {off.stopping_time:.2f} s over {off.stopping_distance:.1f} m."
        )

    # ------------------------------------------------------ saved state, query
    def to_saved(self) -> dict:
        """The session as the store keeps it (fields, preset, history)."""
        keys = (*FIELD_SPECS, *CHOICES, "abs_on", "wheel")
        return {"version": 1, "preset": self.preset,
                "values": {key: self.values.get(key) for key in keys},
                "map": dict(self.map_settings.values),
                "heat_map": None if self.heat_map is None else self.heat_map.to_saved(),
                "utilisation": self.utilisation,
                "history": self.history.to_saved()}  # fmt: skip

    def restore(self, data: dict) -> None:
        """Take back :meth:`to_saved`'s data (unknown parts are skipped)."""
        if not isinstance(data, dict) or data.get("version") != 1:
            return
        if data.get("preset"):
            self.apply_preset(str(data["preset"]))
        values = data.get("values") or {}
        for key in (*FIELD_SPECS, *CHOICES, "abs_on", "wheel"):
            if values.get(key) is not None:
                self.values[key] = values[key]
        for key, value in (data.get("map") or {}).items():
            if key in (*MAP_NUMBER_KEYS, *MAP_CHOICE_KEYS) and value is not None:
                self.map_settings.values[key] = value
        if data.get("heat_map"):
            self.heat_map = HeatMap.from_saved(data["heat_map"])
        if isinstance(data.get("utilisation"), dict):
            self.utilisation = data["utilisation"]
        self.history.restore(data.get("history") or {})
        self.changed_since_run = []
        self.validate()

    def query(self) -> dict:
        """``{key: text}`` of the inputs, for the address bar."""
        query = {"preset": self.preset} if self.preset else {}
        for key in FIELD_SPECS:
            query[key] = number_text(self.values.get(key))
        for key in CHOICES:
            query[key] = self.values.get(key)
        query["abs"] = "on" if self.values.get("abs_on") else "off"
        for key in (*MAP_CHOICE_KEYS, *MAP_NUMBER_KEYS):
            query[key] = number_text(self.map_settings.values.get(key))
        return {key: str(value) for key, value in query.items() if value is not None}

    def apply_query(self, query: dict) -> None:
        """Fill the fields from an address's query (a bad value is shown at its field)."""
        if query.get("preset"):
            self.apply_preset(query["preset"])
        if "vertical_load" in query:
            self.set_value("vertical_load", query["vertical_load"])
        for key in FIELD_SPECS:
            if key in query and key != "vertical_load":
                self.values[key] = query[key]
                self._changed(key)
        for key, choices in CHOICES.items():
            if query.get(key) in choices:
                self.values[key] = query[key]
        if query.get("abs") in ("on", "off"):
            self.values["abs_on"] = query["abs"] == "on"
        for key in (*MAP_CHOICE_KEYS, *MAP_NUMBER_KEYS):
            if key in query:
                # kept as typed: a bad value is shown at its field
                self.map_settings.values[key] = query[key]
        self.validate()


def summary_of(runs: dict) -> dict:
    """The history's record of a pair of runs: stopping time and distance, MFDD and first
    lock with the ECU off and on (plain numbers, None where undefined)."""
    summary = {}
    for on, name in ((False, "off"), (True, "on")):
        metrics = runs[on].metrics
        summary[name] = {
            "stopping_time": metrics.stopping_time,
            "stopping_distance": metrics.stopping_distance,
            "mfdd": metrics.mean_fully_developed_deceleration,
            "first_lock_time": metrics.first_lock_time,
        }
    return summary


HISTORY_COLUMNS = ("run", "changed", "v0", "p_c", "stop off / on [s]", "distance off / on [m]",
                   "MFDD off / on [m/s²]", "first lock off / on [s]")  # fmt: skip


def history_row(record) -> dict:
    """One row of the ABS history table (:data:`HISTORY_COLUMNS`)."""
    if record.number == 1 and not record.changed:
        changed = "first run"
    else:
        changed = describe_changes(record.settings, record.changed, SETTING_NAMES,
                                   grouped=(("vertical_load", tuple(
                                       f"{WHEEL_FIELD_PREFIX}{w}" for w in core.WHEEL_LABELS)),))  # fmt: skip
    off, on = record.summary.get("off", {}), record.summary.get("on", {})

    def pair(key, digits=2):
        return f"{format_number(off.get(key), digits)} / {format_number(on.get(key), digits)}"

    values = (record.number, changed, record.settings.get("initial_speed", ""),
              record.settings.get("control_pressure_bar", ""), pair("stopping_time"),
              pair("stopping_distance", 1), pair("mfdd"), pair("first_lock_time", 3))  # fmt: skip
    return dict(zip(HISTORY_COLUMNS, values, strict=True))


def results_rows(off, on) -> list[tuple[str, str, str, str]]:
    """The results table of two runs' metrics: (quantity, unit, ECU off, ECU on)."""

    def both(getter, digits=3):
        return format_number(getter(off), digits), format_number(getter(on), digits)

    rows = [
        ("Stopping time", "s", *both(lambda m: m.stopping_time, 2)),
        ("Stopping distance", "m", *both(lambda m: m.stopping_distance, 2)),
        ("MFDD (UNECE R13)", "m/s²", *both(lambda m: m.mean_fully_developed_deceleration, 2)),
        ("First wheel lock", "s", *both(lambda m: m.first_lock_time, 3)),
        ("Air used", "g", *both(lambda m: None if m.air_used is None else m.air_used * 1e3, 1)),
    ]
    for label in core.WHEEL_LABELS:
        rows.append((f"Wheel {label}: locked", "s",
                     *both(lambda m, w=label: m.wheel(w).locked_time, 2)))  # fmt: skip
        rows.append((f"Wheel {label}: mean / peak slip", "-",
                     *(f"{format_number(m.wheel(label).mean_slip)} / "
                       f"{format_number(m.wheel(label).peak_slip)}" for m in (off, on))))  # fmt: skip
    for name in core.MODULATOR_NAMES:
        rows.append((f"{name} ({'+'.join(core.MODULATOR_WHEELS[name])}): ABS cycles",
                     "count (per s)",
                     *(f"{m.modulator(name).cycles} ({m.modulator(name).cycles_per_second:.2f}/s)"
                       for m in (off, on))))  # fmt: skip
    return rows
