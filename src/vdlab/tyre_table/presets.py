"""Tyre and rig files (TOML) and the presets shipped in ``vdlab/presets/tyre_table/``.

A file has ``kind = "tyre"`` or ``kind = "rig"``, optional ``name`` and ``description``, and
the fields of :class:`~vdlab.tyre_table.tyre.TyreParameters` or
:class:`~vdlab.tyre_table.rig.TableRigParameters` in SI units. Pin angles may be given in
degrees with the suffix ``_deg`` (``slip_pin_spacing_deg = 0.5``). The rig's post section is
the table ``[section]`` with ``shape, width, depth, wall_thickness``. Unknown keys, a
missing ``kind``, wrong types and values outside the ranges of
:mod:`vdlab.tyre_table.ranges` raise :class:`~vdlab.errors.InputFileError` naming the file
and the key. Preset names are words joined by hyphens (``passenger-tyre``); an underscore
is read as a hyphen.

A file may state only what differs from a preset: ``base = "passenger-tyre"`` (a preset of
the same kind) supplies the other keys. Without ``base``, keys the file leaves out come
from the default preset (``passenger-tyre``, ``paper-rig``) with a
:class:`TableFileWarning` that lists them, so a forgotten key never passes unnoticed.
``carcass_lateral_stiffness = "rigid"`` states a rigid carcass.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from importlib import resources

from vdlab.errors import InputFileError, ParameterError, UnknownNameError
from vdlab.io.paths import read_text
from vdlab.io.toml_files import parse_toml, warn_left_out
from vdlab.tyre_table.post_section import PostSection
from vdlab.tyre_table.rig import TableRigParameters
from vdlab.tyre_table.tyre import TyreParameters

DEFAULT_TYRE = "passenger-tyre"
DEFAULT_RIG = "paper-rig"
PRESET_KINDS = ("tyre", "rig")
DEGREE_KEYS = ("slip_pin_spacing", "camber_pin_spacing", "slip_pin_range", "camber_pin_range")
SECTION_KEYS = ("shape", "width", "depth", "wall_thickness")
MAX_FILE_BYTES = 1 << 20
"""Largest tyre or rig file read [bytes] (a parameter file has a few hundred bytes)."""
RIGID_CARCASS = "rigid"
_OPTIONAL_TYRE_KEYS = ("name", "pressure_exponent", "pressure_profile")
"""Keys a tyre file may leave out without a warning: a label, and the shape parameters
that only ``"power"`` and ``"custom"`` distributions read (checked by the distribution)."""


class TableFileWarning(UserWarning):
    """A tyre or rig file without ``base`` left out keys that the default preset supplied."""


def _folder():
    return resources.files("vdlab").joinpath("presets", "tyre_table")


def _kinds() -> dict:
    """``{preset name: kind}`` of every shipped preset."""
    found = {}
    for entry in _folder().iterdir():
        if entry.name.endswith(".toml"):
            kind = parse_toml(entry.read_text(encoding="utf-8"), entry.name).get("kind")
            found[entry.name[: -len(".toml")]] = kind
    return found


def list_presets(kind: str | None = None) -> list[str]:
    """Names of the shipped presets of ``kind`` (``"tyre"``, ``"rig"``; None: all), sorted."""
    if kind is not None and kind not in PRESET_KINDS:
        raise UnknownNameError(
            f"kind = {kind!r} is not known; choose one of: {', '.join(PRESET_KINDS)}", "kind", kind
        )
    return sorted(name for name, found in _kinds().items() if kind is None or found == kind)


def _check_type(key, value, expected, source):
    if expected is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if not isinstance(value, expected) or isinstance(value, bool):
        raise InputFileError(
            f"{source}: key {key!r} = {value!r} has the wrong type; expected "
            f"{'a number' if expected is float else 'text'}",
            source_parameter(source),
        )
    return value


def source_parameter(source: str, default: str | None = None) -> str:
    """The parameter a file's description starts with (``"tyre_file"`` of
    ``"tyre_file = 'x.toml'"``), for errors that name the option the file came from;
    ``default`` (else ``source`` itself) when it names none."""
    if " = " in source:
        return source.split(" = ", 1)[0]
    return source if default is None else default


def _parse(text: str, source: str) -> dict:
    """The TOML ``text``; malformed TOML is one line naming the file's parameter."""
    try:
        return parse_toml(text, source)
    except InputFileError as error:
        raise InputFileError(error.message, source_parameter(source)) from None


def _fields(cls) -> dict:
    return {f.name: f for f in dataclasses.fields(cls)}


def _build(cls, values: dict, source: str):
    """``cls(**values)``, a bad value becoming one line naming the file."""
    try:
        return cls(**values)
    except ParameterError as error:
        raise InputFileError(f"{source}: {error}", source_parameter(source), error.value) from None


def tyre_from_dict(data: dict, source: str = "tyre_file") -> TyreParameters:
    """A :class:`TyreParameters` from the keys of a tyre file; ``source`` names the file
    in messages (``"tyre_file = 'my.toml'"``)."""
    _require_kind(data, "tyre", source)
    fields = _fields(TyreParameters)
    values = {}
    for key, value in data.items():
        if key in ("description", "kind", "base"):
            continue
        if key not in fields:
            raise InputFileError(f"{source}: unknown key {key!r}", source_parameter(source))
        if key in ("name", "pressure_distribution"):
            values[key] = _check_type(key, value, str, source)
        elif key == "carcass_lateral_stiffness" and isinstance(value, str):
            if value != RIGID_CARCASS:
                raise InputFileError(
                    f"{source}: key {key!r} = {value!r}; give a stiffness [N/m] or "
                    f"{RIGID_CARCASS!r}",
                    source_parameter(source),
                )
            values[key] = None
        elif key == "pressure_profile":
            if not isinstance(value, list):
                raise InputFileError(
                    f"{source}: key {key!r} must be a list of numbers", source_parameter(source)
                )
            values[key] = tuple(_check_type(key, item, float, source) for item in value)
        else:
            values[key] = _check_type(key, value, float, source)
    base = _base(data, "tyre", source, DEFAULT_TYRE, values, _OPTIONAL_TYRE_KEYS)
    return _build(TyreParameters, {**_field_values(base), "name": "", **values}, source)


def rig_from_dict(data: dict, source: str = "rig_file") -> TableRigParameters:
    """A :class:`TableRigParameters` from the keys of a rig file."""
    _require_kind(data, "rig", source)
    fields = _fields(TableRigParameters)
    values = {}
    for key, value in data.items():
        if key in ("description", "kind", "base"):
            continue
        if key == "section":
            if not isinstance(value, dict):
                raise InputFileError(
                    f"{source}: [section] must be a table", source_parameter(source)
                )
            values["section"] = value  # built below, on the base's section
            continue
        name = key[: -len("_deg")] if key.endswith("_deg") and key[:-4] in DEGREE_KEYS else key
        if name not in fields or name == "section":
            raise InputFileError(f"{source}: unknown key {key!r}", source_parameter(source))
        if name == "name":
            values[name] = _check_type(key, value, str, source)
            continue
        number = _check_type(key, value, float, source)
        values[name] = math.radians(number) if name != key else number
    section = values.get("section", {})
    needed = SECTION_KEYS[:3] if section.get("shape") == "solid" else SECTION_KEYS
    missing_section = (
        [f"[section] {key}" for key in needed if key not in section] if section else ["[section]"]
    )
    base = _base(data, "rig", source, DEFAULT_RIG, values, ("name", "section"), missing_section)
    if section:
        values["section"] = _section_from_dict(section, source, base.section)
    return _build(TableRigParameters, {**_field_values(base), "name": "", **values}, source)


def _field_values(parameters) -> dict:
    return {f.name: getattr(parameters, f.name) for f in dataclasses.fields(parameters)}


def _base(data, kind, source, default, values, optional=(), extra_missing=()):
    """The preset a file's missing keys come from: its ``base`` (silently), else ``default``
    with a :class:`TableFileWarning` listing each key it supplied."""
    base_name = data.get("base")
    if base_name is not None:
        if not isinstance(base_name, str) or preset_name(base_name) not in list_presets(kind):
            raise InputFileError(
                f"{source}: key 'base' = {base_name!r} is not a {kind} preset; "
                f"choose one of: {', '.join(list_presets(kind))}",
                source_parameter(source),
            )
        return load_preset(base_name, kind)
    cls = TyreParameters if kind == "tyre" else TableRigParameters
    missing = [f.name for f in dataclasses.fields(cls)
               if f.name not in values and f.name not in optional] + list(extra_missing)  # fmt: skip
    if not missing:
        return cls()
    warn_left_out(source, missing, default, TableFileWarning)
    return load_preset(default, kind)


def _section_from_dict(data: dict, source: str, base: PostSection) -> PostSection:
    values = _field_values(base)
    for key, value in data.items():
        if key not in SECTION_KEYS:
            raise InputFileError(
                f"{source}: unknown key {key!r} in [section]", source_parameter(source)
            )
        values[key] = _check_type(key, value, str if key == "shape" else float, source)
    return _build(PostSection, values, f"{source} [section]")


def _require_kind(data: dict, kind: str, source: str) -> None:
    found = data.get("kind")
    if found != kind:
        raise InputFileError(
            f"{source}: key 'kind' = {found!r}; a {kind} file needs kind = \"{kind}\"",
            source_parameter(source),
        )


def preset_name(name) -> str:
    """The preset's name as shipped: an underscore is read as a hyphen."""
    return str(name).strip().lower().replace("_", "-")


def _preset_data(name: str, kind: str | None) -> tuple[str, dict]:
    kinds = _kinds()
    wanted = preset_name(name)
    names = sorted(n for n, found in kinds.items() if kind is None or found == kind)
    if wanted not in names:
        label = f"{kind}_preset" if kind else "preset"
        raise UnknownNameError(
            f"{label} = {name!r} is not known; choose one of: {', '.join(names)}", label, name
        )
    text = _folder().joinpath(f"{wanted}.toml").read_text(encoding="utf-8")
    return wanted, _parse(text, f"preset {wanted!r}")


def load_preset(name: str = DEFAULT_TYRE, kind: str | None = None):
    """The shipped preset ``name``: a :class:`TyreParameters` for a tyre preset (the
    default, ``passenger-tyre``), a :class:`TableRigParameters` for a rig preset
    (``paper-rig``). ``kind`` (``"tyre"`` or ``"rig"``) refuses a preset of the other kind.
    See :func:`list_presets`."""
    if kind is not None and kind not in PRESET_KINDS:
        raise UnknownNameError(
            f"kind = {kind!r} is not known; choose one of: {', '.join(PRESET_KINDS)}", "kind", kind
        )
    wanted, data = _preset_data(name, kind)
    source = f"preset {wanted!r}"
    if data.get("kind") == "rig":
        return rig_from_dict(data, source)
    return tyre_from_dict(data, source)


def load_rig_preset(name: str = DEFAULT_RIG) -> TableRigParameters:
    """The shipped rig ``name`` (see ``list_presets("rig")``)."""
    return load_preset(name, "rig")


def load_tyre_preset(name: str = DEFAULT_TYRE) -> TyreParameters:
    """Deprecated spelling of :func:`load_preset` for tyres."""
    warnings.warn(
        "load_tyre_preset is deprecated; use vdlab.tyre_table.load_preset",
        DeprecationWarning,
        stacklevel=2,
    )
    return load_preset(name, "tyre")


def read_tyre_file(path, parameter: str = "tyre_file") -> TyreParameters:
    """Read a tyre TOML file; every problem is one line naming ``parameter`` and the file."""
    source = f"{parameter} = {str(path)!r}"
    return tyre_from_dict(_parse(read_text(parameter, path, MAX_FILE_BYTES), source), source)


def read_rig_file(path, parameter: str = "rig_file") -> TableRigParameters:
    """Read a rig TOML file; every problem is one line naming ``parameter`` and the file."""
    source = f"{parameter} = {str(path)!r}"
    return rig_from_dict(_parse(read_text(parameter, path, MAX_FILE_BYTES), source), source)
