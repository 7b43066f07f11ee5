"""What a plot costs: per pen its strokes, pen lifts, pen-down length, pen-up travel and time.

The time is an estimate without acceleration, so a plotter takes somewhat longer: pen-down
length at the pen-down speed, pen-up travel at three times it, and a fixed time per lift.
The defaults are near AxiDraw's (its software's defaults): pen-down speed 50 mm/s, a little
under its 25% of the 8.70 in/s limit (55 mm/s); pen-up speed three times that (its 75%);
raising and lowering the pen about 0.13 s and 0.15 s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..base.hexcolors import hex_color
from ..strokes.svg import attributes_text
from .flatten import pen_down_lengths
from .groups import PlotGroup
from .paths import pen_up_travel
from .refill import DIP_ID

PEN_UP_FACTOR = 3.0
LIFT_SECONDS = 0.28
NAMESPACE = "urn:painterly-vec:plot-statistics"


@dataclass(frozen=True)
class PenStats:
    """One pen's share of a plot; lengths in millimetres."""

    number: int
    name: str
    color: str | None
    width_mm: float
    strokes: int
    lifts: int
    down_mm: float
    up_mm: float
    runs: int = 1
    dips: int = 0

    def seconds(self, speed: float) -> float:
        return (self.down_mm / speed + self.up_mm / (PEN_UP_FACTOR * speed)
                + self.lifts * LIFT_SECONDS)


@dataclass(frozen=True)
class PlotStats:
    """A plot's pens and the pen-down speed (mm/s) its time is estimated at."""

    pens: tuple[PenStats, ...]
    speed: float

    @property
    def down_mm(self) -> float:
        return sum(p.down_mm for p in self.pens)

    @property
    def up_mm(self) -> float:
        return sum(p.up_mm for p in self.pens)

    @property
    def lifts(self) -> int:
        return sum(p.lifts for p in self.pens)

    @property
    def seconds(self) -> float:
        return sum(p.seconds(self.speed) for p in self.pens)

    @property
    def refills(self) -> int:
        """Refills: dips at the well, or stops between a pen's runs."""
        return sum(p.dips or p.runs - 1 for p in self.pens)

    def lines(self) -> list[str]:
        """One line for the whole plot, then one per pen."""
        out = [f"plot: {len(self.pens)} pens, pen down {_distance(self.down_mm)}, pen up "
               f"{_distance(self.up_mm)}, {self.lifts} pen lifts, about "
               f"{_duration(self.seconds)} at {self.speed:g} mm/s"
               + (f", {self.refills} refills" if self.refills else "")]
        for pen in self.pens:
            dips = "dip" if pen.dips == 1 else "dips"
            refills = (f", {pen.dips} {dips} at the well" if pen.dips else
                       f", {pen.runs} runs" if pen.runs > 1 else "")
            # A pen found in the colours is named "pen N" already: say it once.
            named = f"pen {pen.number}" if pen.name == f"pen {pen.number}" else \
                f"pen {pen.number} {pen.name}"
            out.append(f"  {named} ({pen.color or 'stroke colours'}, "
                       f"{pen.width_mm:.2f} mm): {pen.strokes} strokes, {pen.lifts} lifts, "
                       f"down {_distance(pen.down_mm)}, up {_distance(pen.up_mm)}, "
                       f"{_duration(pen.seconds(self.speed))}{refills}")
        return out

    def metadata(self) -> str:
        """The statistics as an SVG ``<metadata>`` element (plotter tools ignore it)."""
        def number(value: float) -> str:
            return f"{value:.1f}"

        whole = {"xmlns:plot": NAMESPACE, "speed-mm-per-s": f"{self.speed:g}",
                 "pen-down-mm": number(self.down_mm), "pen-up-mm": number(self.up_mm),
                 "pen-lifts": str(self.lifts), "seconds": number(self.seconds)}
        refilled = any(p.runs > 1 or p.dips for p in self.pens)
        if refilled:  # a plot without refills keeps the attributes it always had
            whole["refills"] = str(self.refills)
        parts = ['<metadata id="plot-statistics">', f"<plot:plot {attributes_text(whole)}>"]
        for pen in self.pens:
            entry = {"number": str(pen.number), "name": pen.name, "color": pen.color or "",
                     "width-mm": f"{pen.width_mm:.3f}", "strokes": str(pen.strokes),
                     "pen-lifts": str(pen.lifts), "pen-down-mm": number(pen.down_mm),
                     "pen-up-mm": number(pen.up_mm),
                     "seconds": number(pen.seconds(self.speed))}
            if refilled:
                entry |= {"runs": str(pen.runs), "dips": str(pen.dips)}
            parts.append(f"<plot:pen {attributes_text(entry)}/>")
        parts += ["</plot:plot>", "</metadata>"]
        return "\n".join(parts)


def plot_stats(groups: list[PlotGroup], units_per_mm: float, speed: float) -> PlotStats:
    """The statistics of plotter groups (source pixels, ``units_per_mm`` of them a mm), one
    entry per pen: a pen's refill runs, each its own layer, are added up. A dip at the well
    is a pen lift with its pen-down, but no stroke."""
    by_pen: dict[int, list[PlotGroup]] = {}
    for group in groups:
        by_pen.setdefault(group.pen_number, []).append(group)
    pens = []
    for number, runs in by_pen.items():
        ids = [g.paths.ids for g in runs if g.paths.ids is not None]
        strokes = (len(np.unique(np.concatenate(ids)[np.concatenate(ids) >= 0]))
                   if len(ids) == len(runs) else sum(len(g.paths) for g in runs))
        dips = sum(int((g.paths.ids == DIP_ID).sum()) for g in runs if g.paths.ids is not None)
        first = runs[0]
        pens.append(PenStats(
            number=number, name=first.name,
            color=None if first.color is None else hex_color(first.color),
            width_mm=first.width / units_per_mm, strokes=strokes,
            lifts=sum(len(g.paths) for g in runs),
            down_mm=sum(float(pen_down_lengths(g.paths).sum()) for g in runs) / units_per_mm,
            up_mm=sum(pen_up_travel(g.paths) for g in runs) / units_per_mm,
            runs=len(runs) if dips == 0 else dips, dips=dips))
    return PlotStats(tuple(pens), speed)


def _distance(mm: float) -> str:
    return f"{mm / 1000:.1f} m" if mm >= 999.5 else f"{mm:.0f} mm"


def _duration(seconds: float) -> str:
    minutes = round(seconds / 60)
    if minutes < 1:
        return f"{seconds:.0f} s"
    return f"{minutes // 60} h {minutes % 60:02d} min" if minutes >= 60 else f"{minutes} min"
