"""docs/ is a manual and one page of figures: every option of every command is in the manual,
and every benchmark script is on the figures' page with its command."""

from __future__ import annotations

from pathlib import Path

import pytest

from painterly_vec.cli.main import _build_parser as build_parser

ROOT = Path(__file__).parents[1]
BENCHMARKS = ROOT / "docs" / "benchmarks.md"
MANUAL = [ROOT / "README.md",
          *sorted(page for page in (ROOT / "docs").glob("*.md") if page != BENCHMARKS)]


def commands() -> dict:
    parser = build_parser()
    return next(a for a in parser._actions if a.dest == "command").choices


@pytest.mark.parametrize("name", sorted(commands()))
def test_every_option_of_every_command_is_in_the_manual(name):
    text = "\n".join(page.read_text(encoding="utf-8") for page in MANUAL)
    missing = []
    for action in commands()[name]._actions:
        flags = [flag for flag in action.option_strings if flag != "--help" and flag != "-h"]
        if flags and not any(f"{flag} " in text or f"{flag}`" in text or f"{flag}=" in text
                             or f"{flag}]" in text for flag in flags):
            missing.append(flags[-1])
    assert not missing, f"{name}: {missing}"


def test_every_benchmark_script_is_on_the_figures_page_with_its_command():
    text = BENCHMARKS.read_text(encoding="utf-8")
    scripts = sorted(path.name for path in (ROOT / "bench").glob("*.py")
                     if not path.name.startswith("_"))
    assert scripts
    assert [s for s in scripts if f"python bench/{s}" not in text] == []
