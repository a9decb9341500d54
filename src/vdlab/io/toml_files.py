"""Small TOML helpers: read with the standard library, write flat tables, update values.

Writing supports what parameter files need — strings, booleans, integers, floats
(written with ``repr`` so they read back bit for bit) and one level of ``[table]`` —
so no third-party TOML writer is required. :func:`update_toml_values` changes top-level
values of an existing file's text in place, keeping its comments and layout.
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path

from vdlab.errors import InputFileError


def parse_toml(text: str, source: str = "TOML text") -> dict:
    """Parse TOML ``text``; :class:`InputFileError` naming ``source`` if it is malformed."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputFileError(f"{source} is not valid TOML: {error}", "file") from None


def read_toml(path) -> dict:
    """Read the TOML file at ``path`` into a dictionary.

    Raises
    ------
    InputFileError
        The file cannot be read or is not valid TOML.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise InputFileError(
            f"file {str(path)!r} cannot be read: {getattr(error, 'strerror', None) or error}",
            "file",
        ) from None
    return parse_toml(text, source=f"file {str(path)!r}")


def _format_value(key: str, value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        return repr(value)
    if isinstance(value, str):
        escaped = (value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")).replace(
            "\t", "\\t"
        )
        return f'"{escaped}"'
    raise TypeError(f"TOML value of {key!r} has unsupported type {type(value).__name__}")


def _format_key(key: str) -> str:
    bare = key and all(ch.isalnum() or ch in "-_" for ch in key) and key.isascii()
    return key if bare else _format_value(key, key)


def toml_text(data: dict, comment: str = "") -> str:
    """Format a flat dictionary (values, or one level of sub-tables) as TOML text.

    Parameters
    ----------
    data : dict
        Keys to scalars (str, bool, int, float) or to dicts of scalars (written as tables).
    comment : str
        Lines written first, each prefixed with ``# ``.
    """
    lines = [f"# {line}".rstrip() for line in comment.splitlines()] if comment else []
    tables = {key: value for key, value in data.items() if isinstance(value, dict)}
    for key, value in data.items():
        if key not in tables:
            lines.append(f"{_format_key(key)} = {_format_value(key, value)}")
    for name, table in tables.items():
        lines.extend(["", f"[{_format_key(name)}]"])
        for key, value in table.items():
            lines.append(f"{_format_key(key)} = {_format_value(key, value)}")
    return "\n".join(lines) + "\n"


_KEY_LINE = (
    r"^(?P<lead>[ \t]*)(?P<key>{key})(?P<equals>[ \t]*=[ \t]*)"
    r"(?P<value>\"(?:[^\"\\\r\n]|\\.)*\"|'[^'\r\n]*'|[^#\s\"'][^#\r\n]*?)"
    r"(?P<tail>[ \t]*(?:#[^\r\n]*)?)$"
)
"""A ``key = value  # comment`` line: the value a quoted string (which may hold ``#``)
or a bare number or boolean."""


def update_toml_values(text: str, values: dict, source: str = "TOML text") -> str:
    """``text`` with the top-level keys of ``values`` set, comments and layout kept.

    Each key's line keeps its indentation, spacing and trailing comment; only the value
    between ``=`` and the comment changes. Keys that are not in the text are added after
    its last top-level key. Values are formatted as :func:`toml_text` formats them.

    Raises
    ------
    InputFileError
        ``text`` is not valid TOML, or a value's line is not one this editing can read.
    """
    parse_toml(text, source)
    head, tables = _split_tables(text)
    for key, value in values.items():
        pattern = re.compile(_KEY_LINE.format(key=re.escape(_format_key(key))), re.MULTILINE)
        match = pattern.search(head)  # once at most: the text is valid TOML
        formatted = _format_value(key, value)
        if match is not None:
            head = head[: match.start("value")] + formatted + head[match.end("value") :]
            continue
        line = f"{_format_key(key)} = {formatted}"
        if head and not head.endswith("\n"):
            head += "\n"
        head += line + "\n"
    updated = head + tables
    parsed = parse_toml(updated, source)
    for key, value in values.items():  # a line this simple editing misread is refused
        if parsed.get(key) != value:
            raise InputFileError(f"{source}: key {key!r} could not be updated in place", key)
    return updated


def _split_tables(text: str):
    """``(top-level part, rest)``: the text before the first ``[table]`` header, and after."""
    header = re.search(r"^[ \t]*\[", text, re.MULTILINE)
    if header is None:
        return text, ""
    return text[: header.start()], text[header.start() :]


def warn_left_out(source: str, missing: list, preset: str, category, stacklevel: int = 3) -> None:
    """Warn (``category``) that the file ``source`` left out the keys ``missing``, which the
    preset ``preset`` supplied, and how to say so in the file (``base = "PRESET"``)."""
    import warnings

    shown = ", ".join(missing[:6]) + (" ..." if len(missing) > 6 else "")
    warnings.warn(
        f"{source} leaves out {len(missing)} value(s), taken from the {preset} preset: "
        f'{shown}; add base = "{preset}" to the file to say so',
        category,
        stacklevel=stacklevel + 1,
    )
