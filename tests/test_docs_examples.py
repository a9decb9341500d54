"""Every command line and Python block of the README and the lab pages runs as printed.

Each page's console lines run in order in one scratch folder (a later line may read the file
an earlier one wrote, as a reader following the page would), through the CLI's own entry
point; ``> FILE`` redirections are honoured. Python blocks run in the same folder. Pages with
a test of their own that also checks the printed figures are listed in ``OWN_TESTS``.
"""

import contextlib
import io
import re
import shlex
from pathlib import Path

import pytest

from vdlab.cli import resident
from vdlab.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
OWN_TESTS = {
    "docs/tyre.md": "tests/tyre_table/test_tyre_docs_examples.py",
    "docs/handling.md": "tests/handling/test_handling_docs.py",
    "docs/tir.md": "tests/tyres/test_tir_docs.py",
    "docs/batch.md": "tests/batch/test_batch_docs.py",
}
PAGES = sorted(
    str(path.relative_to(ROOT))
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    if str(path.relative_to(ROOT)) not in OWN_TESTS
)
#: commands a page shows that start a server or open a browser: checked by tests/gui
SERVES = ("gui",)


def blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", text, re.DOTALL)


def command_lines(text: str) -> list[str]:
    lines = []
    for block in blocks(text, "console") + blocks(text, "bash"):
        for line in block.splitlines():
            line = line.removeprefix("$ ")
            if line.startswith("uv run vdlab ") or line.startswith("vdlab "):
                lines.append(line)
    return lines


def run_line(line: str) -> tuple[int, str]:
    words = shlex.split(line, comments=True)
    words = words[words.index("vdlab") + 1 :]
    target = None
    if ">" in words:
        at = words.index(">")
        words, target = words[:at], words[at + 1]
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        status = main(words)
    if target:
        Path(target).write_text(printed.getvalue(), encoding="utf-8")
    return status, printed.getvalue()


def page_cases():
    for page in PAGES:
        text = (ROOT / page).read_text(encoding="utf-8")
        lines = [
            line
            for line in command_lines(text)
            if line.split()[line.split().index("vdlab") + 1] not in SERVES
        ]
        if lines or blocks(text, "python"):
            yield page


@pytest.mark.parametrize("page", list(page_cases()))
def test_the_page_runs_as_printed(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # The lines run here, their output captured; a daemon's run would write to this
    # process's own standard output instead. 'vdlab daemon start/stop' still run.
    monkeypatch.setenv(resident.DISABLE_VARIABLE, "1")
    text = (ROOT / page).read_text(encoding="utf-8")
    try:
        for line in command_lines(text):
            if line.split()[line.split().index("vdlab") + 1] in SERVES:
                continue
            status, _ = run_line(line)
            assert status == 0, f"{page}: {line}"
    finally:  # a page that starts a daemon and fails before stopping it
        with contextlib.suppress(OSError):
            resident.control("stop")
    for number, block in enumerate(blocks(text, "python")):
        exec(compile(block, f"{page}, Python block {number + 1}", "exec"), {})


def test_pages_have_examples_and_the_own_tests_exist():
    assert "README.md" in list(page_cases())
    assert all((ROOT / test).is_file() for test in OWN_TESTS.values())
