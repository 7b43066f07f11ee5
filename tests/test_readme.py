"""Every snippet of the README and docs/ runs: their Python blocks, and their command lines
that are not synopses (a synopsis has [options], placeholders in capitals or a machine's
prompt), a block's lines in order in one folder."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import cv2
import numpy as np
import pytest
import vpype_cli

from painterly_vec.cli import main

from .conftest import small_photo

ROOT = Path(__file__).parent.parent
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
_BLOCK = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
# Lines that cannot run here, and why.
NOT_RUN = {
    "pip install": "installs the package (CI runs it)",
    "python -m pytest": "the test command itself",
    "painterly-vec studio": "serves until stopped (tests/test_studio.py runs it)",
}


def blocks(kind: str) -> list[tuple[str, str]]:
    """(page name, block text) of every fenced block of this kind."""
    return [(page.name, body) for page in PAGES
            for info, body in _BLOCK.findall(page.read_text(encoding="utf-8")) if info == kind]


def runnable(line: str) -> bool:
    synopsis = "[" in line or "..." in line or re.search(r"\b[A-Z][A-Z_.]+\b", line)
    return (line.startswith(("painterly-vec ", "vpype ")) and not synopsis
            and not any(skip in line for skip in NOT_RUN))


def command_blocks() -> list[tuple[str, list[str]]]:
    """Per block with something to run: its page and its runnable lines, in order."""
    found = []
    for page, body in blocks(""):
        lines = [line.split(" #")[0].strip() for line in body.splitlines()]
        if lines := [line for line in lines if runnable(line)]:
            found.append((page, lines))
    return found


@pytest.fixture
def workplace(tmp_path, monkeypatch) -> Path:
    """A folder with the files the snippets name: photo.jpg and a short clip.mp4."""
    monkeypatch.chdir(tmp_path)
    photo = small_photo("astronaut", 96)
    cv2.imwrite("photo.jpg", photo[..., ::-1])
    writer = cv2.VideoWriter("clip.mp4", cv2.VideoWriter_fourcc(*"mp4v"), 25, (96, 96))
    for shift in range(6):
        writer.write(np.roll(photo, 2 * shift, axis=1)[..., ::-1].copy())
    writer.release()
    return tmp_path


def test_the_pages_have_snippets_to_run():
    assert len(blocks("python")) >= 2 and len(command_blocks()) >= 3


@pytest.mark.parametrize(("page", "code"), blocks("python"),
                         ids=lambda v: v if v.endswith(".md") else v.splitlines()[0][:40])
def test_python_snippet_runs(workplace, page, code):
    exec(compile(code, page, "exec"), {"__name__": "snippet"})


@pytest.mark.parametrize(("page", "lines"), [
    # vpype's own reading of an SVG takes seconds: such blocks are among the slow tests.
    pytest.param(page, lines, marks=[pytest.mark.slow] * any(line.startswith("vpype read")
                                                            for line in lines))
    for page, lines in command_blocks()], ids=lambda v: v if isinstance(v, str) else v[0][:40])
def test_command_lines_run(workplace, page, lines):
    for line in lines:
        args = shlex.split(line)
        if args[0] == "vpype":
            vpype_cli.execute(shlex.join(args[1:]))
        else:
            assert main(args[1:]) == 0, f"{page}: {line}"
        written = [a for a in args[1:] if re.fullmatch(r"[\w/-]*[A-Za-z][\w/-]*\.[A-Za-z]+", a)
                   and not (workplace / a).is_dir() and a != "photo.jpg"]
        for name in written:
            assert (workplace / name).stat().st_size > 0, f"{page}: {line}: {name}"
