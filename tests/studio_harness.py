"""The studio run as its users run it: ``painterly-vec studio`` in a child process on a free
port of 127.0.0.1 (under the memory and CPU limits of :mod:`tests.limited`), and Debian's
Chromium driven by Playwright."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

from .limited import _limits

ROOT = Path(__file__).parents[1]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


def need_the_browser() -> None:
    """Skip the calling test module where the studio's packages or Chromium are missing; in CI,
    which installs them all, fail instead."""
    pytest.importorskip("starlette")
    pytest.importorskip("playwright")
    if not Path(CHROMIUM).exists():
        if os.environ.get("CI"):
            raise RuntimeError(f"{CHROMIUM} is missing; .ci/run installs Debian's chromium")
        pytest.skip("chromium is not installed", allow_module_level=True)


def child_env() -> dict[str, str]:
    """The environment of a child that imports this checkout's painterly_vec."""
    path = os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))
    return {**os.environ, "PYTHONPATH": path, "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1"}


@contextmanager
def studio_server(*args: str, limited: bool = True, limits: Callable[[], None] | None = None
                  ) -> Iterator[tuple[str, subprocess.Popen]]:
    """The studio's address while it runs (``args`` added to its command line), under the
    limits of :mod:`tests.limited` (or ``limits``, a function the child runs first); stopped
    with SIGTERM after, as Ctrl-C stops it."""
    process = subprocess.Popen(
        [sys.executable, "-m", "painterly_vec", "studio", "--port", "0", "--no-browser",
         *args], stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, stdin=subprocess.DEVNULL,
        text=True, env=child_env(), preexec_fn=limits or (_limits if limited else None))
    try:
        assert process.stderr is not None
        said = []  # what it says before its address (a warning)
        while True:
            line = process.stderr.readline()
            assert line, f"no address: {''.join(said)}"
            if found := re.search(r"studio at (http://\S+/)", line):
                break
            said.append(line)
        process.said = said  # type: ignore[attr-defined]
        yield found.group(1), process
    finally:
        process.terminate()
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
        process.rest = process.stderr.read() if process.stderr else ""  # type: ignore[attr-defined]


@contextmanager
def chromium() -> Iterator[object]:
    """A headless Chromium (Debian's), through Playwright."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        try:
            yield browser
        finally:
            browser.close()


def wait_until(condition, timeout: float = 20.0, step: float = 0.05):
    """Poll ``condition`` until it gives something true; that value, or AssertionError."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(step)
    raise AssertionError(f"not within {timeout} s: {condition}")


# A painting slow enough to be cancelled half way, yet light for the page: astronaut at every
# pixel with 225 brushes from radius 8 to 5.7 (about 9 s), of which only the first paints
# (4,225 strokes); its grids' cells (1.6 million) stay within the stroke bound.
BRUSHES = 225
# The threshold first: the brushes alone, at the style's threshold, would be a long painting.
LONG = {"threshold": "100000", "radii": ", ".join(f"{8 - i / 96:g}" for i in range(BRUSHES))}


def set_field(page, name: str, value: str) -> None:
    """A control changed as a person changes it: a new value, then its change event (set
    from a script: Playwright's fill waits for frames, which a painting's layers delay)."""
    page.evaluate("([id, value]) => { const input = document.getElementById(id); "
                  "input.value = value; input.dispatchEvent(new Event('change', "
                  "{bubbles: true})); }", [f"field-{name}", value])


def start_a_long_painting(page, timeout: float = 20.0) -> None:
    """The full-size astronaut with the slow settings, its first layer arrived. The fields
    are set in one script, so that no painting starts with some of them only (the brushes
    without the threshold would paint for minutes, and a cancel waits for a layer's end)."""
    page.select_option("#example", "astronaut")
    page.evaluate("(fields) => { for (const [id, value] of fields) { "
                  "const input = document.getElementById(id); input.value = value; } "
                  "for (const [id] of fields) document.getElementById(id).dispatchEvent("
                  "new Event('change', {bubbles: true})); }",
                  [["work-size", "full"], *([f"field-{name}", value]
                                            for name, value in LONG.items())])
    page.click("#open-example")
    wait_until(lambda: page.evaluate("studio.arrived.length") >= 1, timeout=timeout)
