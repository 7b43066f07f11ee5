"""What every command shows while it works: one way for all, drawn by tqdm.

A counted step (a video's frames, a painting's layers, a batch's images, a timelapse's frames)
is a :class:`Progress`: on a terminal one line that tqdm redraws, with the count, the rate and
the time left, at most :data:`REFRESH_SECONDS` apart, on the count that comes after; off a
terminal (a log, a pipe) one plain line a :meth:`Progress.milestone` (a video's segment) or a
minute; with ``-q`` nothing. A step with no count (the PDF, a plot's route) is a
:meth:`Reporter.step`: its name on a terminal until it ends, nothing elsewhere.
:meth:`Reporter.note` prints a line without breaking the one being redrawn.

Why tqdm (docs/architecture.md gives the figures): it has no dependencies of its own, draws on
any stream it is given, and its lock lets a thread that watches a job update the line that the
main thread writes notes above.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import MutableMapping
from typing import Any, TextIO

from tqdm import tqdm

from .common import PROG

# A terminal line is redrawn by the first count at least this long after the last redraw
# (tqdm's mininterval): twice a second while frames come fast, every frame when they are slow.
REFRESH_SECONDS = 0.5
# Off a terminal, a line at least this often while counts come.
LINE_SECONDS = 60.0
COUNTED = "{desc}: {n_fmt}/{total_fmt} {unit}, {speed} {unit}/s, {remaining} left{postfix}"
UNCOUNTED = "{desc} ..."


class _Bar(tqdm):
    """tqdm with the rate as ``12.5`` (tqdm pads it to five places): ``{speed}``."""

    monitor_interval = 0  # no monitor thread: every redraw comes with a count

    @property
    def format_dict(self) -> MutableMapping[str, Any]:
        values = super().format_dict
        rate = values.get("rate")
        if rate is None and values.get("elapsed"):
            rate = values["n"] / values["elapsed"]
        values["speed"] = f"{rate:.2f}" if rate else "?"
        return values


class _Sink:
    """Where the bar of a stream that is no terminal draws: nowhere (its lines are ours)."""

    def write(self, text: str) -> None:
        pass

    def flush(self) -> None:
        pass


class Reporter:
    """How one command reports: on ``stream`` (standard error), quiet or not, its lines
    starting with ``name`` (the program's).

    A terminal gets redrawn lines; any other stream plain ones; ``quiet`` nothing.
    """

    def __init__(self, quiet: bool = False, stream: TextIO | None = None,
                 name: str = PROG) -> None:
        self.stream, self.name = stream or sys.stderr, name
        self.quiet = quiet
        self.terminal = not quiet and _is_terminal(self.stream)

    def count(self, what: str, unit: str, total: int | None = None) -> Progress:
        """A counted step (``total`` may come later, through :meth:`Progress.start`)."""
        return Progress(self, what, unit, total)

    def step(self, what: str) -> Step:
        """A step without a count, ``what`` it does ("making the PDF") shown until it is
        closed (or its ``with`` ends)."""
        return Step(self, what)

    def steps(self, after: Progress | None = None) -> Steps:
        """A library's ``on_step(what, done, total)``, shown: see :class:`Steps` (``after``,
        the count its steps follow, is closed when the first begins, and at the end)."""
        return Steps(self, after)

    def note(self, line: str) -> None:
        """A line of its own, above a line being redrawn."""
        if self.quiet:
            return
        if self.terminal:
            tqdm.write(line, file=self.stream)
        else:
            print(line, file=self.stream, flush=True)


class Step:
    """A step of a :class:`Reporter` without a count: its name on a terminal until it ends
    (nothing elsewhere: a log gets the command's summary)."""

    def __init__(self, reporter: Reporter, what: str) -> None:
        self.bar: _Bar | None = None
        if reporter.terminal:
            columns, rows = _shape(reporter.stream)
            self.bar = _Bar(total=None, desc=f"{reporter.name}: {what}", bar_format=UNCOUNTED,
                            file=reporter.stream, leave=False, ncols=columns, nrows=rows)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def __enter__(self) -> Step:
        return self

    def __exit__(self, *exception: object) -> None:
        self.close()


class Progress:
    """A counted step of a :class:`Reporter`: :meth:`start` with the total once known, then
    :meth:`update` with the count done (from any thread), :meth:`close` at the end."""

    def __init__(self, reporter: Reporter, what: str, unit: str, total: int | None) -> None:
        self.reporter, self.what, self.unit = reporter, what, unit
        self.bar: _Bar | None = None
        self.begun = False  # once: a closed count stays closed
        self.lock = threading.Lock()
        self.last_line = 0.0
        if total is not None:
            self.start(total)

    def start(self, total: int, done: int = 0) -> None:
        """Begin the count at ``done`` of ``total`` (a resumed job's finished frames)."""
        if self.reporter.quiet or self.begun:
            return
        self.begun = True
        terminal = self.reporter.terminal
        columns, rows = _shape(self.reporter.stream)
        self.bar = _Bar(total=total, initial=done, desc=f"{self.reporter.name}: {self.what}",
                        unit=self.unit, bar_format=COUNTED,
                        file=self.reporter.stream if terminal else _Sink(),
                        leave=False, miniters=1, ncols=columns, nrows=rows,
                        mininterval=REFRESH_SECONDS if terminal else LINE_SECONDS)
        self.last_line = time.monotonic()

    def update(self, done: int, detail: str = "") -> None:
        """The count is ``done`` now (a lower one is ignored); ``detail`` follows it."""
        with self.lock:
            if self.bar is None or done <= self.bar.n:
                return
            if detail:
                self.bar.set_postfix_str(detail, refresh=False)
            self.bar.update(done - self.bar.n)
            if not self.reporter.terminal and time.monotonic() - self.last_line >= LINE_SECONDS:
                self._line()

    def restart(self) -> None:
        """Nothing is counted yet: the clock starts again, so that the rate and the time
        left are the count's own, not the steps' before it."""
        with self.lock:
            if self.bar is not None and self.bar.n == 0:
                self.bar.reset()

    def milestone(self, what: str = "") -> None:
        """A step within the count is done (a segment): off a terminal, a line saying so."""
        with self.lock:
            if self.bar is not None and not self.reporter.terminal:
                self._line(what)

    def _line(self, what: str = "") -> None:
        assert self.bar is not None
        self.last_line = time.monotonic()
        text = str(self.bar)
        print(f"{text} ({what})" if what else text, file=self.reporter.stream, flush=True)

    def close(self) -> None:
        """The end: a terminal's line is cleared (the command's summary follows)."""
        with self.lock:
            if self.bar is not None:
                self.bar.close()
                self.bar = None


class Steps:
    """A library's ``on_step(what, done, total)`` (a pipeline's, a plot's) shown as it goes:
    a step with a ``total`` counted in frames, one without named; each closed when the next
    begins, the last by :meth:`close`."""

    WORDS = {"PDF": "making the PDF", "timelapse": "timelapse",
             "plot": "making the plot (pens, cuts, plotting order)",
             "visible": "cutting the strokes to what shows", "refine": "refining"}
    UNITS = {"refine": "moves"}  # what a step with a total counts (frames otherwise)

    def __init__(self, reporter: Reporter, after: Progress | None = None) -> None:
        self.reporter = reporter
        self.what: str | None = None
        self.shown: Progress | Step | None = after

    def __call__(self, what: str, done: int, total: int) -> None:
        if what != self.what:
            self.close()
            self.what = what
            words = self.WORDS.get(what, what)
            self.shown = (self.reporter.count(words, self.UNITS.get(what, "frames"), total)
                          if total
                          else self.reporter.step(words))
        if isinstance(self.shown, Progress):
            if done:
                self.shown.update(done)
            else:  # a step before the count's first (refining's preparations)
                self.shown.restart()

    def close(self) -> None:
        if self.shown is not None:
            self.shown.close()
        self.what = self.shown = None

    def __enter__(self) -> Steps:
        return self

    def __exit__(self, *exception: object) -> None:
        self.close()


def _shape(stream: TextIO) -> tuple[int, int]:
    """The terminal's columns and rows as tqdm takes them, 80 x 24 where it says none: a new
    pseudo-terminal says 0 x 0, where tqdm would draw nothing."""
    try:
        size = os.get_terminal_size(stream.fileno())
    except (AttributeError, ValueError, OSError):
        size = os.terminal_size((0, 0))
    return size.columns or 80, size.lines or 24


def _is_terminal(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # closed, or no file behind it
        return False
