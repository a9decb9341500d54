"""File paths the user gives: checked before use, each problem one line naming the option.

Missing, a folder, unreadable, not writable, an output that is a folder: each becomes an
:class:`~vdlab.errors.InputFileError` whose message names the parameter and the path.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from vdlab.errors import InputFileError


def readable_file(parameter: str, path) -> Path:
    """``path`` as a :class:`~pathlib.Path` if it names a readable file, else one line."""
    try:
        path = Path(path)
    except TypeError:
        raise InputFileError(
            f"{parameter} = {path!r} is not a file path", parameter, repr(path)
        ) from None
    text = str(path)
    if not text or "\x00" in text:
        raise InputFileError(f"{parameter} = {text!r} is not a file path", parameter, text)
    if path.is_dir():
        raise InputFileError(
            f"{parameter} = {text!r} is a folder; a file is required", parameter, text
        )
    if not path.exists():
        raise InputFileError(f"{parameter} = {text!r} does not exist", parameter, text)
    if not os.access(path, os.R_OK):
        raise InputFileError(f"{parameter} = {text!r} cannot be read (permission)", parameter, text)
    return path


def read_text(parameter: str, path, max_bytes: int = 50 << 20) -> str:
    """The UTF-8 text of a file the user named, every failure one line.

    Refuses what is not a regular file (a device such as ``/dev/zero`` or a pipe would
    never end or would block) and reads at most ``max_bytes + 1`` bytes whatever the file
    claims its size is; ``max_bytes`` (default 50 MiB) keeps a wrong file (a video, a disk
    image) from filling the memory.

    Raises
    ------
    InputFileError
        Missing, a folder, not a regular file, unreadable, too large, not UTF-8.
    """
    path = readable_file(parameter, path)
    text = str(path)
    try:
        status = path.stat()
        if not stat.S_ISREG(status.st_mode):
            raise InputFileError(f"{parameter} = {text!r} is not a regular file", parameter, text)
        if status.st_size > max_bytes:  # refused before anything is read
            raise InputFileError(
                f"{parameter} = {text!r} has {status.st_size / 1e6:.1f} MB; at most "
                f"{max_bytes / 1e6:.0f} MB is read",
                parameter,
                text,
            )
        with open(path, "rb") as handle:
            data = handle.read(max_bytes + 1)
    except OSError as error:
        raise InputFileError(
            f"{parameter} = {text!r} cannot be read: {error.strerror or error}", parameter, text
        ) from None
    if len(data) > max_bytes:  # the file grew while it was read
        raise InputFileError(
            f"{parameter} = {text!r} has more than {max_bytes / 1e6:.0f} MB; it is not read",
            parameter,
            text,
        )
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputFileError(f"{parameter} = {text!r} is not UTF-8 text", parameter, text) from None


def writable_output(parameter: str, path) -> Path:
    """``path`` as a :class:`~pathlib.Path` if a file can be written there, else one line.

    Refuses an empty name, a folder, a missing parent folder and a place without write
    permission; an existing file is overwritten.
    """
    text = str(path)
    # a name of blanks only is a typing slip, not a file anyone would look for
    if not text.strip() or "\x00" in text:
        raise InputFileError(f"{parameter} = {text!r} is not a file path", parameter, text)
    path = Path(path)
    if path.is_dir():
        raise InputFileError(
            f"{parameter} = {text!r} is a folder; give a file name inside it", parameter, text
        )
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise InputFileError(
            f"{parameter} = {text!r}: the folder {str(parent)!r} does not exist", parameter, text
        )
    target = path if path.exists() else parent
    if not os.access(target, os.W_OK):
        raise InputFileError(
            f"{parameter} = {text!r} cannot be written (permission)", parameter, text
        )
    return path
