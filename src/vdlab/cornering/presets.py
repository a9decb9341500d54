"""Vehicle files (TOML) and the presets shipped in ``vdlab/presets/cornering/``.

A vehicle file holds the keys of :data:`~vdlab.cornering.parameters.VEHICLE_FIELDS`
in SI units, plus optional ``name`` and ``description`` strings::

    name = "passenger-car"
    description = "A mid-size passenger car (mild understeer)"
    mass = 1610.0                        # [kg]
    yaw_inertia = 2059.2                 # [kg m^2]
    cg_to_front = 1.05                   # [m]
    cg_to_rear = 1.61                    # [m]
    cornering_stiffness_front = 67862.0  # [N/rad], axle
    cornering_stiffness_rear = 45714.0   # [N/rad], axle
    friction_coefficient = 0.85          # [-]

Unknown keys, missing keys and wrong types raise :class:`~vdlab.errors.InputFileError`
naming the key; values out of range raise :class:`~vdlab.errors.ParameterError`.

Preset names are lowercase words joined by hyphens (``passenger-car``); an underscore is
read as a hyphen (``passenger_car`` works too). :func:`save_vehicle_file` writes a new
vehicle file or updates an existing one in place, keeping its comments
(:func:`update_vehicle_file`, also for other labs that set a field, e.g. the tyre lab's
fitted cornering stiffness).
"""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

from vdlab.cornering.parameters import VEHICLE_FIELDS, VEHICLE_UNITS, VehicleParameters
from vdlab.errors import InputFileError, ParameterError, UnknownNameError
from vdlab.io.paths import read_text, writable_output
from vdlab.io.toml_files import parse_toml, toml_text, update_toml_values

MAX_VEHICLE_FILE_BYTES = 1 << 20
"""Largest vehicle file read [bytes] (1 MiB; a vehicle file has about 1 kB)."""

DEFAULT_PRESET = "passenger-car"
"""Name of the default vehicle (a typical passenger car)."""

TEXT_KEYS = ("name", "description")


def _preset_folder():
    return resources.files("vdlab").joinpath("presets", "cornering")


def list_presets() -> list[str]:
    """Names of the shipped cornering presets, sorted."""
    return list(_shipped_names())


# The shipped files are package data: they do not change while a process runs, and a batch
# reads a preset once per row (1,000 rows: 0.6 s of TOML parsing and folder listing).
@functools.cache
def _shipped_names() -> tuple[str, ...]:
    folder = _preset_folder()
    return tuple(
        sorted(
            entry.name[: -len(".toml")]
            for entry in folder.iterdir()
            if entry.name.endswith(".toml")
        )
    )


def load_preset(name: str) -> VehicleParameters:
    """The shipped preset ``name`` (see :func:`list_presets`; ``_`` is read as ``-``).

    Raises
    ------
    UnknownNameError
        ``name`` is not a shipped preset.
    """
    return _shipped_vehicle(preset_name(name))


@functools.cache
def _shipped_vehicle(key: str) -> VehicleParameters:  # frozen: safe to share
    text = preset_toml_text(key)
    return vehicle_from_mapping(parse_toml(text, f"preset {key!r}"), f"preset {key!r}", key)


def preset_name(name: str) -> str:
    """The shipped preset's name as listed (``_`` read as ``-``); one line if unknown.

    Raises
    ------
    UnknownNameError
        ``name`` is not a shipped preset.
    """
    names = list_presets()
    key = name.replace("_", "-") if isinstance(name, str) else name
    if key not in names:
        raise UnknownNameError(
            f"preset = {name!r} is not known; choose one of: {', '.join(names)}", "preset", name
        )
    return key


def preset_toml_text(name: str) -> str:
    """The text of a shipped preset's file, with its comments (the source of its values)."""
    key = preset_name(name)
    return _preset_folder().joinpath(f"{key}.toml").read_text(encoding="utf-8")


def vehicle_from_mapping(data: dict, source: str = "vehicle file", default_name: str = ""):
    """Build :class:`VehicleParameters` from a parsed vehicle file."""
    allowed = set(VEHICLE_FIELDS) | set(TEXT_KEYS)
    for key in data:
        if key not in allowed:
            raise InputFileError(
                f"{source}: key {key!r} is not known; allowed keys: {', '.join(VEHICLE_FIELDS)}"
                f", {', '.join(TEXT_KEYS)}",
                key,
            )
    values = {}
    for key in VEHICLE_FIELDS:
        if key not in data:
            raise InputFileError(
                f"{source}: key {key!r} is missing; it is required [{VEHICLE_UNITS[key]}]", key
            )
        value = data[key]
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputFileError(
                f"{source}: key {key!r} = {value!r} has type {type(value).__name__}; "
                f"a number [{VEHICLE_UNITS[key]}] is required",
                key,
            )
        values[key] = float(value)
    for key in TEXT_KEYS:
        if key in data and not isinstance(data[key], str):
            raise InputFileError(
                f"{source}: key {key!r} = {data[key]!r} has type {type(data[key]).__name__}; "
                "a string is required",
                key,
            )
    try:
        return VehicleParameters(**values, name=str(data.get("name", default_name)))
    except ParameterError as error:
        raise ParameterError(f"{source}: {error}", error.parameter) from None


def vehicle_from_toml_text(text: str, source: str = "vehicle file") -> VehicleParameters:
    """Parse a vehicle file's text (e.g. an upload) into :class:`VehicleParameters`."""
    return vehicle_from_mapping(parse_toml(text, source), source)


def read_vehicle_file(path) -> VehicleParameters:
    """Read a vehicle TOML file (see the module docstring).

    Raises
    ------
    InputFileError
        The file is missing, a folder, unreadable, not TOML, or has a bad key.
    ParameterError
        A value outside its range (:mod:`vdlab.cornering.ranges`).
    """
    source = f"vehicle file {str(path)!r}"
    return vehicle_from_mapping(
        parse_toml(read_text("vehicle", path, MAX_VEHICLE_FILE_BYTES), source), source
    )


def vehicle_to_toml_text(vehicle: VehicleParameters, description: str = "") -> str:
    """The vehicle file text of ``vehicle`` (floats written to read back exactly)."""
    data = {}
    if vehicle.name:
        data["name"] = vehicle.name
    if description:
        data["description"] = description
    data.update({key: float(getattr(vehicle, key)) for key in VEHICLE_FIELDS})
    units = ", ".join(f"{key} [{VEHICLE_UNITS[key]}]" for key in VEHICLE_FIELDS)
    return toml_text(data, comment=f"vdlab cornering vehicle file. SI units: {units}.")


def write_vehicle_file(vehicle: VehicleParameters, path, description: str = "") -> None:
    """Write ``vehicle`` as a new TOML vehicle file at ``path`` (replacing any file there)."""
    target = writable_output("vehicle_file", path)
    _write_text(target, vehicle_to_toml_text(vehicle, description))


def update_vehicle_file(path, changes, output_path=None):
    """Set fields of an existing vehicle file, keeping its comments, order and layout.

    Parameters
    ----------
    path : path
        The vehicle file to start from.
    changes : dict or VehicleParameters
        Field name -> new value in SI units (:data:`VEHICLE_FIELDS`, or ``name``), or a
        whole vehicle whose differing fields are written.
    output_path : path, optional
        Where to write the result (default: ``path`` itself).

    Returns
    -------
    vehicle : VehicleParameters
        The vehicle the file now holds (checked against the ranges before writing).
    changed : list of str
        One line per changed field, e.g. ``"cornering_stiffness_front: 67862 -> 120000
        N/rad"``; empty when nothing changed.

    Raises
    ------
    InputFileError, ParameterError
        The file cannot be read or written, a key is unknown, or a value is out of range.
    """
    source = f"vehicle file {str(path)!r}"
    text = read_text("vehicle", path, MAX_VEHICLE_FILE_BYTES)
    old = vehicle_from_mapping(parse_toml(text, source), source)
    if isinstance(changes, VehicleParameters):
        wanted = {field: getattr(changes, field) for field in VEHICLE_FIELDS}
        if changes.name:
            wanted["name"] = changes.name
    else:
        wanted = dict(changes)
    for key in wanted:
        if key not in (*VEHICLE_FIELDS, "name"):
            raise InputFileError(
                f"{key} is not a vehicle field; allowed: {', '.join(VEHICLE_FIELDS)}, name", key
            )
    new = old.replace(**{key: value for key, value in wanted.items()})
    values, changed = {}, []
    for key in (*VEHICLE_FIELDS, "name"):
        before, after = getattr(old, key), getattr(new, key)
        if key in wanted and after != before:
            values[key] = float(after) if key != "name" else after
            unit = f" {VEHICLE_UNITS[key]}" if key in VEHICLE_UNITS else ""
            changed.append(f"{key}: {before!r} -> {after!r}{unit}" if key == "name" else
                           f"{key}: {before:.10g} -> {after:.10g}{unit}")  # fmt: skip
    target = writable_output("vehicle_file", output_path if output_path is not None else path)
    if values or output_path is not None:
        _write_text(target, update_toml_values(text, values, source))
    return new, changed


def save_vehicle_file(vehicle: VehicleParameters, path, template: str | None = None) -> list:
    """Write ``vehicle`` to ``path``: update the file in place if it is already a vehicle
    file (:func:`update_vehicle_file`, comments kept); else write a new one, from
    ``template`` when given (the text of the preset or file the vehicle came from, so that
    its comments and sources are kept) with the differing values set.

    Returns
    -------
    list of str
        The changed fields of an updated file (empty for a new file or no change).
    """
    if Path(path).is_file():
        return update_vehicle_file(path, vehicle)[1]
    target = writable_output("vehicle_file", path)
    if template is None:
        _write_text(target, vehicle_to_toml_text(vehicle))
        return []
    source = "vehicle template"
    base = vehicle_from_mapping(parse_toml(template, source), source)
    values = {
        field: float(getattr(vehicle, field))
        for field in VEHICLE_FIELDS
        if getattr(vehicle, field) != getattr(base, field)
    }
    if vehicle.name and vehicle.name != base.name:
        values["name"] = vehicle.name
    _write_text(target, update_toml_values(template, values, source))
    return []


def _write_text(target, text: str) -> None:
    try:
        Path(target).write_text(text, encoding="utf-8")
    except OSError as error:
        raise InputFileError(
            f"vehicle_file = {str(target)!r} cannot be written: {error.strerror or error}",
            "vehicle_file",
            str(target),
        ) from None
