"""Plotter layers: a painting's strokes cut into one group per pen (or per brush), ordered and
filled as asked, with the pen-up travel that ordering saved."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import Painting
from ..svg import fmt
from .passes import fill_passes
from .paths import Paths, Travel, layer_paths, pen_up_travel
from .pens import Pen, assign_pens
from .route import plot_order


@dataclass(frozen=True, eq=False)
class PlotGroup:
    """One plotter layer: its name, ink (None: each path keeps its colour), width, paths."""

    number: int
    name: str
    color: tuple[int, int, int] | None
    width: float
    paths: Paths


def plot_groups(painting: Painting, *, pens: tuple[Pen, ...] | None, pen_width: float,
                units_per_mm: float, fill: bool,
                order: bool) -> tuple[list[PlotGroup], Travel | None]:
    """The painting's strokes cut into plotter layers; travel is reported when ``order`` is set.

    ``pens`` None keeps one group per brush layer in the strokes' own colours. ``pen_width``
    (source pixels) is the width of pens that do not give their own; ``units_per_mm`` converts
    theirs. A pen that no stroke chose gets no group, the others keep their numbers.
    """
    layers = [layer for layer in painting.layers if len(layer)]
    if pens is None:
        raw = [(f"brush {fmt(layer.radius)}px", None,
                pen_width if fill else 2 * layer.radius, layer_paths(layer)) for layer in layers]
    else:
        choice = [assign_pens(layer.colors, pens) for layer in layers]
        raw = []
        for number, pen in enumerate(pens):
            parts = [layer_paths(layer, np.nonzero(c == number)[0])
                     for layer, c in zip(layers, choice, strict=True)]
            width = pen_width if pen.width_mm is None else pen.width_mm * units_per_mm
            raw.append((pen.name, pen.color, width, Paths.concatenate(parts, splines=True)))
    groups, before, after = [], 0.0, 0.0
    for number, (name, color, width, paths) in enumerate(raw, start=1):
        if not len(paths):
            continue
        if fill:
            paths = fill_passes(paths, width)
        if order:
            before += pen_up_travel(paths)
            paths = plot_order(paths)
            after += pen_up_travel(paths)
        groups.append(PlotGroup(number, name, color, width, paths))
    return groups, Travel(before, after) if order else None
