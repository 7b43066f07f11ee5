"""Every snippet of the README runs: its Python blocks, and its command lines that are not
synopses (a synopsis has [options], placeholders in capitals or a machine's prompt)."""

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

README = Path(__file__).parent.parent / "README.md"
_BLOCK = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
# Lines that cannot run here, and why.
NOT_RUN = {
    "pip install": "installs the package (CI runs it)",
    "python -m pytest": "the test command itself",
    "gwrite": "needs the vpype-gcode plugin, which this project does not install",
}


def blocks(kind: str) -> list[str]:
    return [body for info, body in _BLOCK.findall(README.read_text(encoding="utf-8"))
            if info == kind]


def command_lines() -> list[str]:
    lines = []
    for body in blocks(""):
        for line in body.splitlines():
            line = line.split(" #")[0].strip()
            if not line.startswith(("painterly-vec ", "vpype ")):
                continue
            synopsis = ("[" in line or "..." in line or re.search(r"\b[A-Z][A-Z_.]+\b", line))
            if not synopsis and not any(skip in line for skip in NOT_RUN):
                lines.append(line)
    return lines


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


def test_the_readme_has_snippets_to_run():
    assert len(blocks("python")) >= 2 and len(command_lines()) >= 3


@pytest.mark.parametrize("code", blocks("python"), ids=lambda c: c.splitlines()[0][:40])
def test_python_snippet_runs(workplace, code):
    exec(compile(code, "README.md", "exec"), {"__name__": "readme"})


@pytest.mark.parametrize("line", command_lines())
def test_command_line_runs(workplace, line):
    args = shlex.split(line)
    if args[0] == "vpype":
        vpype_cli.execute(shlex.join(args[1:]))
        assert any(workplace.iterdir())
    else:
        assert main(args[1:]) == 0
    written = [a for a in args if "." in a and not a.startswith("-") and a != "photo.jpg"]
    for name in written:
        assert (workplace / name).stat().st_size > 0, name
