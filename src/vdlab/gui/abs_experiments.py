"""The ABS page's two experiments beside the single stop, with no Panel or Bokeh import:
the envelope heat map (ABS on against off over two chosen inputs) and UNECE R13's
adhesion-utilisation test.

:class:`HeatMapSettings` reads and checks the heat map's fields (the two inputs and their
ranges, each message with the field's label and unit); :class:`HeatMap` collects the
points as the groups of :func:`vdlab.abs_bench.envelope.plan_envelope` come back from the
workers, so the page can paint the map while it fills. :func:`utilisation_summary` turns
an R13 result into what the page and the report show.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdlab.abs_bench.envelope import HEAT_MAP_TIME_STEP, EnvelopePoint, plan_envelope
from vdlab.errors import ParameterError, VdlabInputError
from vdlab.gui.fields import FieldSpec, one_line
from vdlab.units import PA_PER_BAR

MAP_AXES = {
    "vertical_load": ("Vertical load, all wheels", "N", 1.0, 100.0, 20000.0),
    "control_pressure_bar": ("Control pressure", "bar", PA_PER_BAR, 0.0, 10.0),
    "initial_speed": ("Initial speed v0", "m/s", 1.0, 0.0, 60.0),
}
"""Inputs the heat map may vary: key → (label, unit, SI per unit, low, high); the bounds
are the rig's ranges (:mod:`vdlab.abs_bench.ranges`; the load capped as the page's load
fields are, the initial speed above 0)."""

CORE_AXES = {"vertical_load": "vertical_load", "control_pressure_bar": "control_pressure",
             "initial_speed": "initial_speed"}  # fmt: skip

MAX_MAP_POINTS = 15
"""Most values of one heat-map axis [-] (a 15 × 15 map: about 225 stops each way)."""

MAP_DEFAULTS = {"map_x": "vertical_load", "map_x_from": 1000.0, "map_x_to": 5000.0,
                "map_x_points": 9, "map_y": "control_pressure_bar", "map_y_from": 2.0,
                "map_y_to": 8.0, "map_y_points": 7}  # fmt: skip
MAP_NUMBER_KEYS = tuple(f"map_{axis}_{part}" for axis in "xy" for part in ("from", "to",
                                                                         "points"))  # fmt: skip
MAP_CHOICE_KEYS = ("map_x", "map_y")


def map_field_spec(key: str, axis: str) -> FieldSpec:
    """The field ``map_x_from`` ... ``map_y_points`` for the chosen input ``axis``."""
    side = key[4]
    label, unit, _, low, high = MAP_AXES[axis]
    if key.endswith("_points"):
        return FieldSpec(key, f"Heat map {side}: points", "-",
                         f"How many values of {label.lower()} (2 to {MAX_MAP_POINTS}).", 1.0,
                         2.0, float(MAX_MAP_POINTS))  # fmt: skip
    end = "from" if key.endswith("_from") else "to"
    return FieldSpec(key, f"Heat map {side}: {label.lower()} {end}", unit,
                     f"The {'first' if end == 'from' else 'last'} value of the map's "
                     f"{side} axis.", 1.0, low, high,
                     low_inclusive=axis != "initial_speed")  # fmt: skip


@dataclass
class HeatMapSettings:
    """The heat map's inputs as typed (``values``) and their messages (``errors``)."""

    values: dict = field(default_factory=lambda: dict(MAP_DEFAULTS))
    errors: dict = field(default_factory=dict)

    def spec(self, key: str) -> FieldSpec:
        axis = self.values.get(f"map_{key[4]}")
        return map_field_spec(key, axis if axis in MAP_AXES else "vertical_load")

    def check(self) -> dict:
        """Check every heat-map field; returns (and stores) ``{key: message}``."""
        errors = {}
        for key in MAP_CHOICE_KEYS:
            if self.values.get(key) not in MAP_AXES:
                names = ", ".join(label for label, *_ in MAP_AXES.values())
                errors[key] = f"Heat map {key[-1]}: choose one of {names}"
        for key in MAP_NUMBER_KEYS:
            if key[:5] in {k[:5] for k in errors}:
                continue
            try:
                number = self.spec(key).read(self.values.get(key))
                if key.endswith("_points") and number != int(number):
                    raise ParameterError(
                        f"{self.spec(key).title}: {number:g} is not a whole number", key, number
                    )
            except VdlabInputError as error:
                errors[key] = one_line(error)
        if not errors and self.values["map_x"] == self.values["map_y"]:
            errors["map_y"] = "Heat map y: choose an input other than the x axis's"
        self.errors = errors
        return errors

    def axis(self, side: str) -> tuple[str, list]:
        """``(page key, values in the page's unit)`` of one axis (fields checked first)."""
        key = self.values[f"map_{side}"]
        start = float(self.values[f"map_{side}_from"])
        stop = float(self.values[f"map_{side}_to"])
        count = int(float(self.values[f"map_{side}_points"]))
        return key, [float(v) for v in np.linspace(start, stop, count)]

    def plan(self, rig):
        """The envelope plan over the two axes, for the page's conditions ``rig`` (None if
        a field is bad: the messages are set)."""
        if self.check():
            return None
        axes = []
        for side in "xy":
            key, values = self.axis(side)
            scale = MAP_AXES[key][2]
            axes.append((CORE_AXES[key], [v * scale for v in values]))
        try:
            # the preview step: a third to a half of the time, accuracy in its docstring
            return plan_envelope(rig, axes[0], axes[1], preview_time_step=HEAT_MAP_TIME_STEP)
        except VdlabInputError as error:
            self.errors["map_x"] = one_line(error)
            return None


@dataclass
class HeatMap:
    """A heat map being filled: the axes (page units) and the points that came back."""

    x_key: str
    x_values: list
    y_key: str
    y_values: list
    points: list
    groups_done: int = 0
    groups: int = 0
    failed: str = ""

    @classmethod
    def start(cls, settings: HeatMapSettings, plan) -> HeatMap:
        x_key, x_values = settings.axis("x")
        y_key, y_values = settings.axis("y")
        return cls(x_key, x_values, y_key, y_values, [None] * len(plan.rigs), 0,
                   len(plan.groups))  # fmt: skip

    def take(self, plan, group: tuple, fields: list) -> None:
        """Store the points of one finished group."""
        for index, point in zip(group, fields, strict=True):
            x, y = plan.coordinates[index]
            self.points[index] = EnvelopePoint(x=x, y=y, **point).to_json_dict()
        self.groups_done += 1

    @property
    def finished(self) -> bool:
        return self.groups_done >= self.groups and not self.failed

    @property
    def done_points(self) -> int:
        return sum(point is not None for point in self.points)

    def grid(self, quantity: str) -> np.ndarray:
        """(len(y), len(x)) of ``gain`` (d_off - d_on [m]), ``epsilon`` [-] or a key of
        :meth:`EnvelopePoint.to_json_dict`; NaN where missing."""
        values = []
        for point in self.points:
            if point is None:
                values.append(math.nan)
            elif quantity == "gain":
                values.append(point["stopping_distance_off"] - point["stopping_distance_on"])
            else:
                value = point.get(quantity)
                values.append(math.nan if value is None else float(value))
        return np.array(values, dtype=float).reshape(len(self.y_values), len(self.x_values))

    def to_saved(self) -> dict:
        return {"x_key": self.x_key, "x_values": self.x_values, "y_key": self.y_key,
                "y_values": self.y_values, "points": self.points, "groups": self.groups,
                "groups_done": self.groups_done, "failed": self.failed}  # fmt: skip

    @classmethod
    def from_saved(cls, data) -> HeatMap | None:
        try:
            heat_map = cls(str(data["x_key"]), list(data["x_values"]), str(data["y_key"]),
                           list(data["y_values"]), list(data["points"]),
                           int(data["groups_done"]), int(data["groups"]),
                           str(data.get("failed", "")))  # fmt: skip
        except (KeyError, TypeError, ValueError):
            return None
        if heat_map.x_key not in MAP_AXES or heat_map.y_key not in MAP_AXES:
            return None
        if len(heat_map.points) != len(heat_map.x_values) * len(heat_map.y_values):
            return None
        if not heat_map.finished and not heat_map.failed:
            # saved while it was filling: nothing computes it after a reload
            heat_map.failed = "interrupted before it was complete; compute it again"
        return heat_map

    def axis_title(self, side: str) -> str:
        label, unit, *_ = MAP_AXES[self.x_key if side == "x" else self.y_key]
        return f"{label} [{unit}]"

    def table_rows(self) -> list:
        """(x, y, d_off, d_on, gain, ε) per point, as text (for the report)."""
        rows = []
        for point, (y, x) in zip(self.points, ((y, x) for y in self.y_values
                                               for x in self.x_values), strict=True):  # fmt: skip
            if point is None:
                continue
            eps = point.get("epsilon")
            rows.append((f"{x:g}", f"{y:g}", f"{point['stopping_distance_off']:.2f}",
                         f"{point['stopping_distance_on']:.2f}",
                         f"{point['stopping_distance_off'] - point['stopping_distance_on']:.2f}",
                         "—" if eps is None else f"{eps:.3f}"))  # fmt: skip
        return rows


def utilisation_summary(result) -> dict:
    """What the page and the report show of an R13 result: plain numbers and the sweep."""
    return {
        "k_peak": result.k_peak,
        "z_abs": result.z_abs,
        "epsilon": result.epsilon,
        "surface": result.surface,
        "lock_pressure_bar": None if result.lock_pressure is None
        else result.lock_pressure / PA_PER_BAR,
        "runs": result.runs,
        "sweep": [(s.pressure / PA_PER_BAR, bool(s.locks), s.rate) for s in result.sweep],
    }  # fmt: skip


def utilisation_rows(summary: dict) -> list:
    """(quantity, value, unit) rows of :func:`utilisation_summary`."""
    lock = summary.get("lock_pressure_bar")
    return [
        ("Adhesion coefficient k_peak (k_M)", f"{summary['k_peak']:.4f}", "-"),
        ("Braking rate with ABS z_abs (z_AL)", f"{summary['z_abs']:.4f}", "-"),
        ("Adhesion utilisation ε = z_abs / k_peak", f"{summary['epsilon']:.3f}", "-"),
        ("Largest pressure without a lock", "— (none locks)" if lock is None else f"{lock:.3f}",
         "bar"),
        ("Surface", str(summary["surface"]), ""),
        ("Runs (pressure sweep + ABS)", str(summary["runs"]), ""),
    ]  # fmt: skip
