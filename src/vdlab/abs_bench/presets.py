"""Rig files (TOML) and the presets shipped in ``vdlab/presets/abs/``.

A rig file has the tables ``[run]``, ``[drums]``, ``[surface]``, ``[wheels]`` (all six,
with optional per-wheel tables ``[wheels.2r]``), ``[pneumatics]`` and ``[ecu]``; every key
is a field of :class:`~vdlab.abs_bench.parameters.RigParameters` or of its parts, in SI
units (see ``presets/abs/paper-rig.toml``). ``[surface]`` holds either ``name`` (one of
:data:`~vdlab.tyres.longitudinal.SURFACE_NAMES`) or ``model`` and ``coefficients``
(for ``table``: ``slip`` and ``mu`` lists); ``[surface.left]`` and ``[surface.right]``
(the same keys) give one side of the drums its own surface (split μ). Instead of a
surface, ``[tyre]`` ``file = "my.tir"`` puts a ``.tir`` tyre on all six wheels (a path
relative to the rig file's folder; see docs/abs.md).

A complete file states every key. A file may instead name a preset to start from,
``base = "paper-rig"``, and give only what differs. A file that is neither complete nor
based on a preset is read as based on ``paper-rig``, with a :class:`RigFileWarning`
listing what was taken from it; an empty file is refused. Every error names the file and
the table: ``rig file 'x.toml' [wheels] radius = 0 m is not allowed; ...``.
"""

from __future__ import annotations

from dataclasses import fields
from importlib import resources
from pathlib import Path

from vdlab.abs_bench.layout import WHEEL_LABELS
from vdlab.abs_bench.parameters import (
    EcuParameters,
    PneumaticParameters,
    RigParameters,
    WheelParameters,
)
from vdlab.errors import InputFileError, UnknownNameError, VdlabInputError
from vdlab.io.paths import read_text
from vdlab.io.toml_files import parse_toml, warn_left_out
from vdlab.tyres.longitudinal import FrictionCurve, surface
from vdlab.tyres.magic_formula import read_tyre


class RigFileWarning(UserWarning):
    """A rig file left keys out and they were taken from a preset (the message lists them)."""


DEFAULT_PRESET = "paper-rig"

_RUN_KEYS = (
    "initial_speed",
    "end_time",
    "time_step",
    "output_step",
    "stop_speed",
    "slip_speed_floor",
    "lock_slip",
)
_DRUM_KEYS = ("equivalent_mass", "drum_radius", "drag_torque", "drag_damping")
_TABLES = (
    "name", "description", "base", "run", "drums", "surface", "tyre", "wheels", "pneumatics",
    "ecu",
)  # fmt: skip
_WHEEL_KEYS = tuple(f.name for f in fields(WheelParameters))
_PNEUMATIC_KEYS = tuple(f.name for f in fields(PneumaticParameters))
_ECU_KEYS = tuple(f.name for f in fields(EcuParameters))
_SURFACE_KEYS = ("name", "model", "coefficients", "slip", "mu", "label")


def _folder():
    return resources.files("vdlab").joinpath("presets", "abs")


def list_presets() -> list[str]:
    """Names of the shipped ABS-rig presets, sorted."""
    return sorted(e.name[:-5] for e in _folder().iterdir() if e.name.endswith(".toml"))


def load_preset(name: str = DEFAULT_PRESET) -> RigParameters:
    """The shipped preset ``name`` (see :func:`list_presets`; ``_`` reads as ``-``)."""
    names = list_presets()
    key = str(name).replace("_", "-")
    if key not in names:
        raise UnknownNameError(
            f"preset = {name!r} is not known; choose one of: {', '.join(names)}", "preset", name
        )
    text = _folder().joinpath(f"{key}.toml").read_text(encoding="utf-8")
    source = f"preset {key!r}"
    return rig_from_mapping(parse_toml(text, source), source)


def read_rig_file(path) -> RigParameters:
    """Read a rig file (TOML, see the module docstring) into :class:`RigParameters`."""
    text = read_text("rig_file", path)
    source = f"rig file {str(path)!r}"
    return rig_from_mapping(parse_toml(text, source), source, folder=Path(path).parent)


FILE_PARAMETER = "rig_file"
"""The parameter every rig-file error names (the CLI shows it as the option that named
the file); the message itself names the file, the table and the key."""


def _fail(source, where, message, parameter=None, value=None):
    location = f" [{where}]" if where else ""
    raise InputFileError(f"{source}{location} {message}", FILE_PARAMETER, value)


def _table(data, key, source):
    value = data.get(key, {})
    if not isinstance(value, dict):
        _fail(source, key, "must be a table", key)
    return value


def _check_keys(table, allowed, where, source):
    for key in table:
        if key not in allowed:
            _fail(source, where, f"has an unknown key {key!r}; allowed: {', '.join(allowed)}", key)


def _build(source, where, factory, values):
    """``factory(**values)`` with any error named by the file and the table."""
    try:
        return factory(**values)
    except VdlabInputError as error:
        raise type(error)(
            f"{source} [{where}] {error.message}", FILE_PARAMETER, error.value
        ) from None
    except TypeError as error:  # a value of the wrong type the dataclasses did not catch
        _fail(source, where, f"has a value of the wrong type: {error}", "file")


def _friction(table, source, where) -> FrictionCurve:
    own = {k: v for k, v in table.items() if not isinstance(v, dict)}
    _check_keys(own, _SURFACE_KEYS, where, source)
    if "name" in own:
        _check_keys(own, ("name",), where, source)
        return _build(source, where, surface, {"name": own["name"]})
    model = own.get("model", "burckhardt")
    if model == "table":
        _check_keys(own, ("model", "slip", "mu", "label"), where, source)
        return _build(
            source,
            where,
            FrictionCurve.from_table,
            {
                "slip": own.get("slip", []),
                "mu": own.get("mu", []),
                "name": own.get("label", "table"),
            },
        )
    _check_keys(own, ("model", "coefficients", "label"), where, source)
    return _build(
        source,
        where,
        FrictionCurve,
        {
            "model": model,
            "coefficients": own.get("coefficients", ()),
            "name": own.get("label", str(model)),
        },
    )


def _tyre(table, source, folder, has_surface):
    """The ``.tir`` tyre a ``[tyre]`` table names (None without one)."""
    if not table:
        return None
    _check_keys(table, ("file",), "tyre", source)
    if "file" not in table:
        _fail(source, "tyre", 'needs file = "FILE.tir"', "file")
    if has_surface:
        _fail(source, "tyre", "and [surface] both set the contact; give one of them", "tyre")
    name = table["file"]
    if not isinstance(name, str):
        _fail(source, "tyre", f"file = {name!r} must be a path (a string)", "file", name)
    path = Path(name)
    if not path.is_absolute() and folder is not None:
        path = Path(folder) / path
    try:
        return read_tyre(path)
    except VdlabInputError as error:
        raise InputFileError(f"{source} [tyre] {error.message}", FILE_PARAMETER, name) from None


def _missing(data) -> list[str]:
    """The keys a complete rig file states and ``data`` does not, as ``[table] key``."""
    missing = []
    for table, keys in (
        ("run", _RUN_KEYS), ("drums", _DRUM_KEYS), ("pneumatics", _PNEUMATIC_KEYS),
        ("ecu", _ECU_KEYS),
    ):  # fmt: skip
        given = data.get(table, {}) if isinstance(data.get(table), dict) else {}
        missing += [f"[{table}] {key}" for key in keys if key not in given]
    wheels = data.get("wheels", {}) if isinstance(data.get("wheels"), dict) else {}
    for key in _WHEEL_KEYS:
        if key not in wheels and not all(
            isinstance(wheels.get(label), dict) and key in wheels[label] for label in WHEEL_LABELS
        ):
            missing.append(f"[wheels] {key}")
    if not data.get("surface"):
        missing.append("[surface]")
    return missing


def rig_from_mapping(data: dict, source: str = "rig file", folder=None) -> RigParameters:
    """Build :class:`RigParameters` from a parsed rig file (see the module docstring);
    ``folder`` is where a relative ``[tyre] file`` is looked for (default: the current one).

    Keys the file leaves out come from its ``base`` preset; without one, from
    ``paper-rig`` with a :class:`RigFileWarning` that lists them.
    """
    if not data:
        _fail(source, "", "is empty; a rig file states the rig (see presets/abs/paper-rig.toml)")
    for key in data:
        if key not in _TABLES:
            _fail(source, "", f"has an unknown table or key {key!r}; allowed: {', '.join(_TABLES)}",
                  key)  # fmt: skip
    base_name = data.get("base")
    if base_name is not None:
        if not isinstance(base_name, str):
            _fail(source, "", f"base = {base_name!r} must be a preset name", "base", base_name)
        base = load_preset(base_name)
    else:
        base = RigParameters()
        missing = _missing(data)
        if missing:
            warn_left_out(source, missing, "paper-rig", RigFileWarning, stacklevel=2)
    run = _table(data, "run", source)
    drums = _table(data, "drums", source)
    _check_keys(run, _RUN_KEYS, "run", source)
    _check_keys(drums, _DRUM_KEYS, "drums", source)
    wheels_table = _table(data, "wheels", source)
    common = {k: v for k, v in wheels_table.items() if not isinstance(v, dict)}
    _check_keys(common, _WHEEL_KEYS, "wheels", source)
    for key, value in wheels_table.items():
        if isinstance(value, dict) and key not in WHEEL_LABELS:
            _fail(source, f"wheels.{key}", f"is not a wheel; wheels are {', '.join(WHEEL_LABELS)}",
                  key)  # fmt: skip
    wheels = []
    for label, default in zip(WHEEL_LABELS, base.wheels, strict=True):
        own = wheels_table.get(label, {})
        _check_keys(own, _WHEEL_KEYS, f"wheels.{label}", source)
        where = f"wheels.{label}" if own else "wheels"
        values = {f.name: getattr(default, f.name) for f in fields(WheelParameters)}
        wheels.append(_build(source, where, WheelParameters, {**values, **common, **own}))
    pneumatics = _table(data, "pneumatics", source)
    ecu = _table(data, "ecu", source)
    _check_keys(pneumatics, _PNEUMATIC_KEYS, "pneumatics", source)
    _check_keys(ecu, _ECU_KEYS, "ecu", source)
    pneumatic_values = {k: getattr(base.pneumatics, k) for k in _PNEUMATIC_KEYS}
    ecu_values = {k: getattr(base.ecu, k) for k in _ECU_KEYS}
    surface_table = _table(data, "surface", source)
    sides = {}
    for side in ("left", "right"):
        if side in surface_table:
            if not isinstance(surface_table[side], dict):
                _fail(source, f"surface.{side}", "must be a table", side)
            sides[side] = _friction(surface_table[side], source, f"surface.{side}")
    for key, value in surface_table.items():
        if isinstance(value, dict) and key not in ("left", "right"):
            _fail(source, f"surface.{key}", "is not a side; sides are left, right", key)
    own_surface = {k: v for k, v in surface_table.items() if not isinstance(v, dict)}
    friction = _friction(own_surface, source, "surface") if own_surface else base.friction
    tyre = _tyre(_table(data, "tyre", source), source, folder, bool(surface_table))
    parts = {
        "tyre": tyre if tyre is not None else (None if surface_table else base.tyre),
        "wheels": tuple(wheels),
        "friction": friction,
        "friction_left": sides.get("left", base.friction_left if not own_surface else None),
        "friction_right": sides.get("right", base.friction_right if not own_surface else None),
        "pneumatics": _build(
            source, "pneumatics", PneumaticParameters, {**pneumatic_values, **pneumatics}
        ),  # fmt: skip
        "ecu": _build(source, "ecu", EcuParameters, {**ecu_values, **ecu}),
    }
    top = {k: getattr(base, k) for k in _RUN_KEYS + _DRUM_KEYS}
    top.update(run)
    top.update(drums)
    try:
        return RigParameters(**top, **parts)
    except VdlabInputError as error:
        name = (error.parameter or "").split(".")[-1]
        where = "drums" if name in _DRUM_KEYS else ("ecu" if name == "cycle_time" else "run")
        raise type(error)(
            f"{source} [{where}] {error.message}", FILE_PARAMETER, error.value
        ) from None
    except TypeError as error:
        _fail(source, "run", f"has a value of the wrong type: {error}", "file")
