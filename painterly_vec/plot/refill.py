"""Refills: a pen's plot cut into runs of at most so much pen-down, for brushes and dip pens.

Each pen's paths, in plotting order, are taken into runs greedily: a run ends before the path
that would take it past the length (a path is never cut, so a path longer than the length is
a run of its own). With a paint well, every run starts with a dip there: a small loop drawn
pen down at the well, in the pen's own layer, so the pen-up travel to the well and back and
the dips' pen-down are part of the plot and its estimate. Without one, each run is a layer of
its own, to stop at (AxiDraw's ``!`` pause, see :mod:`.axidraw`) and refill.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..base.page import MM_PER_UNIT, parse_length
from ..errors import OptionError, Setting
from .flatten import pen_down_lengths
from .paths import Paths

DIP_DIAMETER_MM = 4.0
DIP_POINTS = 13  # a closed loop of 12 segments
MAX_RUNS = 10_000
DIP_ID = -1  # the id of a dip path: no stroke of the painting


@dataclass(frozen=True)
class Refill:
    """At most ``length_mm`` of pen-down a run; ``well_mm`` the paint well (x, y) from the
    painting's top-left corner, in mm (None: each run a layer of its own)."""

    length_mm: float
    well_mm: tuple[float, float] | None = None

    @classmethod
    def from_options(cls, refill: str | None, well: str | None) -> Refill | None:
        """``refill`` a length ("300mm"), ``well`` "X,Y" (lengths, mm if bare, may be
        negative: a well beside the paper); :class:`OptionError` if either is wrong."""
        if refill is None:
            if well is not None:
                raise OptionError(Setting("well"), " applies to refills: give ",
                                  Setting("refill"), ", the pen-down length between visits to "
                                  "the well")
            return None
        length = parse_length(refill, what=Setting("refill")).mm
        return cls(length, None if well is None else parse_point(well))


# A coordinate of the well: a signed number, and a unit (mm if none).
_COORDINATE = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z]*)\s*")
WELL_REACH_MM = 1e6  # a well within a kilometre of the page, as pages are bounded


def parse_point(text: str) -> tuple[float, float]:
    """``well``: "X,Y", each a length (mm if bare) that may be zero or negative.

    Examples
    --------
    >>> parse_point("-15mm, 2cm")
    (-15.0, 20.0)
    """
    parts = str(text).split(",")
    well = Setting("well", repr(text))
    if len(parts) != 2:
        raise OptionError(well, " must be X,Y, e.g. 10mm,20mm")
    values = []
    for part in parts:
        match = _COORDINATE.fullmatch(part)
        unit = (match.group(2) or "mm").lower() if match else ""
        if not match or unit not in MM_PER_UNIT:
            raise OptionError(well, f": {part.strip()!r} is not a length such as -20mm or "
                              f"1.5in (units: {', '.join(MM_PER_UNIT)})")
        mm = float(match.group(1)) * MM_PER_UNIT[unit]
        if not abs(mm) <= WELL_REACH_MM:  # also nan
            raise OptionError(well, f": {part.strip()!r} is more than "
                              f"{WELL_REACH_MM / 1000:g} m from the page's corner")
        values.append(mm + 0.0)  # -0.0 as 0.0
    return values[0], values[1]


def split_runs(lengths: np.ndarray, limit: float) -> np.ndarray:
    """The run each path falls in (0, 1, ...): a run ends before the path that would take its
    pen-down past ``limit``; a path is never cut."""
    run = np.zeros(len(lengths), np.int64)
    number, total = 0, 0.0
    for i, length in enumerate(lengths.tolist()):
        if total > 0 and total + length > limit:
            number, total = number + 1, 0.0
        run[i] = number
        total += length
    return run


def dip_path(well: tuple[float, float], diameter: float, *, splines: bool,
             color: np.ndarray, radius: float) -> Paths:
    """A dip at the well (source pixels): a closed loop of ``diameter``, pen down."""
    angle = np.linspace(0.0, 2 * np.pi, DIP_POINTS)
    points = np.stack([well[0] + diameter / 2 * np.cos(angle),
                       well[1] + diameter / 2 * np.sin(angle)], axis=1)
    return Paths(points, np.array([0, len(points)], np.int64), color[None].astype(np.uint8),
                 np.array([radius]), splines, np.array([DIP_ID], np.int64))


def runs(paths: Paths, refill: Refill, units_per_mm: float) -> list[Paths]:
    """The paths cut into runs (see :func:`split_runs`), each with its dip first if the refill
    has a well; :class:`OptionError` past ``MAX_RUNS`` runs."""
    if not len(paths):
        return []
    run = split_runs(pen_down_lengths(paths), refill.length_mm * units_per_mm)
    count = int(run[-1]) + 1
    if count > MAX_RUNS:
        raise OptionError(Setting("refill", f"{refill.length_mm:g}"), " mm would cut a pen's "
                          f"plot into {count:,} runs; at most {MAX_RUNS:,} (give a longer "
                          "refill)")
    starts = np.searchsorted(run, np.arange(count + 1))
    parts = [paths.take(np.arange(starts[k], starts[k + 1])) for k in range(count)]
    if refill.well_mm is None:
        return parts
    well = (refill.well_mm[0] * units_per_mm, refill.well_mm[1] * units_per_mm)
    color = paths.colors[0] if len(paths.colors) else np.zeros(3, np.uint8)
    dip = dip_path(well, DIP_DIAMETER_MM * units_per_mm, splines=paths.splines, color=color,
                   radius=float(paths.radii.max()))
    with_dips = []
    for part in parts:
        with_dips += [dip, part]
    return [Paths.concatenate(with_dips)]
