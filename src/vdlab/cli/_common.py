"""Pieces every ``vdlab`` command shares: the parser, the number type, file outputs.

- :class:`VdlabArgumentParser`: argparse with one-line errors (exit status 2, no usage
  block), negative numbers (``-5``, ``-5e3``, ``-inf``, ``-12:12:0.5``) read as values,
  and help texts that show each option's default.
- :func:`number`: the argparse type of every numeric option; nan and inf reach the API,
  which names them.
- :func:`write_output`: write a file the user named (``-`` is standard output), every OS
  problem one line naming the option.
- :func:`cli_error`: a core error renamed to the flag the user typed.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from vdlab.errors import InputFileError, VdlabInputError

STDOUT = "-"
"""The file name that means standard output (``--csv -``)."""

# '-' then a digit, '.digit', inf or nan: a negative value (or range), not an option.
NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d|inf|nan)", re.IGNORECASE)


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Help with each option's default appended when its text does not state one."""

    def _get_help_string(self, action):
        text = action.help or ""
        default = action.default
        if (
            "default" in text.lower()
            or default is None
            or default is False
            or default is argparse.SUPPRESS
            or default == []
            or action.option_strings == []
        ):
            return text
        return f"{text} (default: %(default)s)"


class VdlabArgumentParser(argparse.ArgumentParser):
    """argparse with vdlab's error contract: one line on stderr, exit status 2.

    With ``--json`` on the command line the line is a JSON object
    ``{"error": {"parameter", "value", "message"}}`` (:func:`print_error`).
    """

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_VALUE

    def error(self, message):
        parameter = None
        found = re.match(r"argument ([^:]+): ", message)
        if found:
            parameter = found.group(1).split("/")[-1]
        print_error(self.prog, VdlabInputError(f"{message} (see {self.prog} --help)", parameter))
        raise SystemExit(2)


JSON_ERRORS = False
"""Whether errors are printed as JSON (set by :func:`vdlab.cli.main.main` from ``--json``)."""


def print_error(prog: str, error: VdlabInputError) -> None:
    """Print ``error`` on stderr: ``prog: error: message``, or a JSON object with ``--json``."""
    if JSON_ERRORS:
        print(json.dumps({"error": error.as_dict()}), file=sys.stderr)
    else:
        print(f"{prog}: error: {error.message}", file=sys.stderr)


def option_names(parser: argparse.ArgumentParser) -> dict:
    """``{dest: "--flag"}`` for every option of ``parser`` (the longest spelling)."""
    names = {}
    for action in parser._actions:
        if action.option_strings and action.dest not in ("help", "version"):
            names[action.dest] = max(action.option_strings, key=len)
    return names


def cli_error(error: VdlabInputError, flags: dict) -> VdlabInputError:
    """``error`` with its parameter called by the flag the user typed, when known.

    ``flags`` maps API parameter names to flags (``{"friction_coefficient": "--friction"}``).
    """
    flag = flags.get(error.parameter or "")
    return error.renamed(flag) if flag else error


def number(text: str) -> float:
    """argparse type: any float spelling (nan and inf reach the API, which names them)."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def folder_path(text: str) -> Path:
    """argparse type of a folder option: the empty name is refused (``Path("")`` would
    silently be the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("the empty name is not a folder; give a folder's path")
    return Path(text)


def is_stdout(path) -> bool:
    """Whether an output option asks for standard output (``-``)."""
    return str(path) == STDOUT


def require_plot_suffix(path, parameter: str = "plot") -> None:
    """Refuse a figure path whose suffix no figure is written as (``None`` passes).

    Raises
    ------
    ParameterError
        Naming ``parameter``, the path and the suffixes allowed.
    """
    from vdlab.errors import ParameterError
    from vdlab.plotting.style import PLOT_SUFFIXES

    if path is not None and Path(path).suffix.lower() not in PLOT_SUFFIXES:
        raise ParameterError(
            f"{parameter} = {str(path)!r} is not allowed; the file must end in "
            f"{', '.join(PLOT_SUFFIXES)}",
            parameter,
            str(path),
        )


def write_output(action, path, parameter) -> None:
    """Run ``action(target)``, which writes to ``target``: the checked path, or
    ``sys.stdout`` when ``path`` is ``-`` (``None`` when ``path`` is None: a plot window). Any OS problem becomes a one-line input error
    naming the option ``parameter`` (exit status 2 in the CLI)."""
    from vdlab.io.paths import writable_output

    if path is None or is_stdout(path):
        action(sys.stdout if path is not None else None)
        return
    target = writable_output(parameter, path)
    try:
        action(target)
    except OSError as error:
        raise InputFileError(
            f"{parameter} = {str(path)!r} cannot be written: {error.strerror or error}",
            parameter,
            str(path),
        ) from None
