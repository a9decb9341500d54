"""Entry point of the ``vdlab`` command.

Each command lives in its own module exposing ``add_parser(subparsers)``, which
registers the sub-command and sets ``handler`` (a function of the parsed arguments
returning an exit status) as its default. Only the module of the command being run is
imported, so ``vdlab --help`` and each command start without loading the other labs.
With ``vdlab daemon start``, commands run in a warm resident process instead
(:mod:`vdlab.cli.resident`). Bad input is reported as one line on stderr with exit
status 2 and no traceback; with ``--json`` that line is a JSON object
``{"error": {"parameter", "value", "message"}}``.
"""

from __future__ import annotations

import contextlib
import importlib
import sys
import warnings

from vdlab import __version__
from vdlab.cli import _common, resident
from vdlab.cli.compile_notice import announce_first_compile
from vdlab.errors import VdlabInputError

COMMANDS = {
    "cornering": (
        "vdlab.cli.cornering",
        "one-track (bicycle) model: step/sine/CSV steer, linear and non-linear",
    ),
    "handling": (
        "vdlab.cli.handling",
        "the standard handling tests: frequency response, stability, ISO manoeuvres",
    ),
    "abs": (
        "vdlab.cli.abs",
        "the ABS lab: brake the simulated tri-axle rig on its drums, with or without ABS",
    ),
    "tyre": (
        "vdlab.cli.tyre",
        "sliding-table tyre lab: brush tyre, strain-gauge post, calibration, fitting",
    ),
    "batch": (
        "vdlab.cli.batch",
        "many runs of any lab from a CSV or TOML file into one table (in-process or Dask)",
    ),
    "presets": ("vdlab.cli.presets", "list the shipped presets of every lab"),
    "daemon": (
        "vdlab.cli.daemon",
        "keep a warm vdlab in the background so that commands start fast",
    ),
    "gui": ("vdlab.cli.gui", "start the web app (all three labs) in the browser"),
    "report": ("vdlab.cli.report", "write the lab report of a saved web-app session (HTML)"),
}
"""``{command: (module, one-line help)}``; a missing module is an error, not a skip."""


def _command_in(argv: list[str]) -> str | None:
    """The command named on the command line (the first word that is not an option)."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in COMMANDS else None
    return None


def build_parser(command: str | None = None, *, lazy: bool = False):
    """The ``vdlab`` parser (a :class:`~vdlab.cli._common.VdlabArgumentParser`).

    With ``lazy``, only ``command``'s module is imported and registered in full (none when
    ``command`` is None); the other commands appear by name and help line. Without it,
    every command is registered in full (for tests and documentation tools).
    """
    parser = _common.VdlabArgumentParser(
        prog="vdlab",
        description="vdlab: a virtual vehicle-dynamics laboratory (cornering, ABS and tyre labs).",
        epilog=(
            "Run 'vdlab COMMAND --help' for the options of a command. Many commands in a "
            "row: 'vdlab daemon start' keeps a warm vdlab in the background, and each "
            "command then starts in a few hundredths of a second instead of about one."
        ),
    )
    parser.add_argument("--version", action="version", version=f"vdlab {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module_name, help_text) in COMMANDS.items():
        if name == command or not lazy:
            importlib.import_module(module_name).add_parser(subparsers)
        else:
            subparsers.add_parser(name, help=help_text, add_help=False)
    return parser


def _flags_of(parser, arguments) -> dict:
    """``{API parameter: flag}`` of the command that ran: its options' destinations, its
    sub-command's, and the extra names a command sets as ``parameter_flags``."""
    import argparse

    flags = {}
    current = parser
    while current is not None:
        flags.update(_common.option_names(current))
        chosen = None
        for action in current._actions:
            if isinstance(action, argparse._SubParsersAction):
                name = getattr(arguments, action.dest, None)
                chosen = action.choices.get(name) if name else None
        current = chosen
    flags.update(getattr(arguments, "parameter_flags", None) or {})
    return flags


@contextlib.contextmanager
def _one_line_warnings(prefix: str):
    """Warnings (a file that left out keys, a value near a limit) as one line each on
    stderr, ``PREFIX: warning: message``, instead of Python's file-and-source-line form."""

    def show(message, category, filename, lineno, file=None, line=None):
        print(f"{prefix}: warning: {message}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def _closed_streams_to_null() -> None:
    """A standard stream the caller closed (``<&-``, ``>&-``) is None in Python: read it as
    empty and write it to the null device, rather than fail with a traceback."""
    import os

    for name, mode in (("stdin", "r"), ("stdout", "w"), ("stderr", "w")):
        if getattr(sys, name) is None:
            setattr(sys, name, open(os.devnull, mode))


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    _closed_streams_to_null()
    command = _command_in(argv)
    if resident.may_delegate(command):
        status = resident.delegate(argv)
        if status is not None:
            return status
    _common.JSON_ERRORS = "--json" in argv
    parser = build_parser(command, lazy=True)
    arguments = parser.parse_args(argv)
    if arguments.command is None:
        parser.error(f"choose a command: {', '.join(COMMANDS)}")
    handler = getattr(arguments, "handler", None)
    if handler is None:  # a command's parser always sets one; kept for safety
        parser.error(f"the command {arguments.command!r} has no handler")
    if not getattr(arguments, "quiet", False):
        announce_first_compile()
    try:
        with _one_line_warnings(f"vdlab {arguments.command}"):
            status = int(handler(arguments) or 0)
        sys.stdout.flush()  # a reader that left (| head) shows here, not at Python's exit
        return status
    except VdlabInputError as error:
        flags = _flags_of(parser, arguments)
        _common.print_error(f"vdlab {arguments.command}", _common.cli_error(error, flags))
        return 2
    except BrokenPipeError:
        _discard_standard_output()
        return 0


def _discard_standard_output() -> None:
    """After the reader of standard output left: send what is still buffered to the null
    device, so that Python's own flush at exit raises nothing (Python's documented recipe
    for SIGPIPE). A stream without a descriptor (a test's capture) is left alone."""
    import os

    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, sys.stdout.fileno())
        os.close(null)
    except (OSError, ValueError):
        pass


if __name__ == "__main__":
    sys.exit(main())
