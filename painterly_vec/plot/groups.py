"""Plotter layers: a painting's strokes cut into one group per pen (or per brush), ordered and
filled as asked, with the pen-up travel that ordering saved."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..base.limits import check_plot_points
from ..strokes.model import Painting
from ..strokes.packed import offsets_from_lengths
from ..strokes.svg import fmt
from .cut import cut_polylines, inside_page, join_along_edge
from .flatten import to_polylines
from .passes import fill_passes, fill_point_count
from .paths import Paths, Travel, layer_paths, pen_up_travel
from .pens import Pen, assign_pens
from .refill import Refill, runs
from .route import plot_order
from .visible import id_buffer, id_scale, visible_test

# Fill passes stay this far (source pixels) inside the page: a run along the edge itself
# would be cut into pieces by vpype's crop to the page. It survives the SVG's two decimals.
EDGE_MARGIN = 0.01


@dataclass(frozen=True, eq=False)
class PlotGroup:
    """One plotter layer: its name, ink (None: each path keeps its colour), width, paths.

    ``pen`` is the number of the pen (or brush) whose plot it is, when that is not ``number``;
    ``run`` (k, n) says the layer is run k of that pen's n refill runs; ``label`` is the
    layer's name when not "number name".
    """

    number: int
    name: str
    color: tuple[int, int, int] | None
    width: float
    paths: Paths
    pen: int | None = None
    run: tuple[int, int] | None = None
    label: str | None = None

    @property
    def layer_name(self) -> str:
        """The pen's name, and the run if the layer is one: "red run 2/5"."""
        return self.name if self.run is None else f"{self.name} run {self.run[0]}/{self.run[1]}"

    @property
    def title(self) -> str:
        """The layer's name, its number first: "3 red", or as ``label`` has it."""
        return self.label or f"{self.number} {self.layer_name}"

    @property
    def pen_number(self) -> int:
        return self.number if self.pen is None else self.pen


def plot_groups(painting: Painting, *, pens: tuple[Pen, ...] | None, pen_width: float,
                units_per_mm: float, fill: bool, order: bool, visible_only: bool = False,
                refill: Refill | None = None) -> tuple[list[PlotGroup], Travel | None]:
    """The painting's strokes cut into plotter layers; travel is reported when ``order`` is set.

    ``pens`` None keeps one group per brush layer in the strokes' own colours. ``pen_width``
    (source pixels) is the width of pens that do not give their own; ``units_per_mm`` converts
    theirs. A pen that no stroke chose gets no group, and the others are numbered from 1 in
    their order without a gap (the plot of "6 pens" where one takes nothing has pens 1 to 5). Fill
    passes are cut to the page; ``visible_only`` cuts every path to where its stroke is on top
    in the painting (see :mod:`.visible`), which also keeps it on the page. ``refill`` cuts
    each pen's plot into runs (see :mod:`.refill`): with a well, in the pen's layer, each run
    after a dip; without, each run a layer, all then numbered in plotting order.
    """
    raw = _pen_paths(painting, pens, pen_width, units_per_mm, fill)
    if fill:  # counted before any pass is made: a very thin pen would need gigabytes
        check_plot_points(sum(fill_point_count(p.radii, p.lengths, w)
                              for _, _, w, p in raw))
    on_top = None
    if visible_only and raw:
        labels_scale = id_scale(painting, min(width for _, _, width, _ in raw))
        on_top = (id_buffer(painting, labels_scale), labels_scale)
    groups, before, after = [], 0.0, 0.0
    number = 0  # the pens (or brushes) that draw something, counted
    for name, color, width, paths in raw:
        if not len(paths):
            continue
        paths = _drawn_paths(paths, width, painting, fill, on_top)
        if not len(paths):
            continue
        number += 1
        if order:
            before += _travel(paths, refill, units_per_mm)
            paths = plot_order(paths)
            after += _travel(paths, refill, units_per_mm)
        groups += _pen_groups(number, name, color, width, paths, refill, units_per_mm)
    if refill is not None and refill.well_mm is None:
        groups = [replace(group, number=n) for n, group in enumerate(groups, start=1)]
    return groups, Travel(before, after) if order else None


# A pen's (or brush's) plot before it is cut: name, ink, width (source pixels), paths.
_PenPaths = tuple[str, tuple[int, int, int] | None, float, Paths]


def _pen_paths(painting: Painting, pens: tuple[Pen, ...] | None, pen_width: float,
               units_per_mm: float, fill: bool) -> list[_PenPaths]:
    """The strokes sorted into one entry per brush layer (``pens`` None) or per pen, each
    stroke numbered by its place in the painting; a pen no stroke chose has no paths."""
    first_ids = offsets_from_lengths([len(layer) for layer in painting.layers])
    layers = [(layer, int(first)) for layer, first in zip(painting.layers, first_ids,
                                                           strict=False) if len(layer)]
    if pens is None:
        return [(f"brush {fmt(layer.radius)}px", None,
                 pen_width if fill else 2 * layer.radius, layer_paths(layer, first_id=first))
                for layer, first in layers]
    choice = [assign_pens(layer.colors, pens) for layer, _ in layers]
    raw: list[_PenPaths] = []
    for number, pen in enumerate(pens):
        parts = [layer_paths(layer, np.nonzero(c == number)[0], first_id=first)
                 for (layer, first), c in zip(layers, choice, strict=True)]
        width = pen_width if pen.width_mm is None else pen.width_mm * units_per_mm
        raw.append((pen.name, pen.color, width,
                    Paths.concatenate(parts) if parts else Paths.empty(splines=True)))
    return raw


def _drawn_paths(paths: Paths, width: float, painting: Painting, fill: bool,
                 on_top: tuple[np.ndarray, float] | None) -> Paths:
    """A pen's paths as it draws them: filled with passes if asked, then cut to where their
    strokes show (``on_top``: the id buffer and its scale) or, filled, to the page."""
    if fill:
        paths = fill_passes(paths, width)
    if on_top is not None:
        labels, labels_scale = on_top
        assert paths.ids is not None  # layer_paths numbers every stroke
        shows = visible_test(labels, labels_scale, paths.ids)
        return cut_polylines(to_polylines(paths), shows, step=1 / labels_scale)
    if fill:
        # A pass reaches up to a brush radius past the page; vpype would crop it there
        # into many pieces, and a plotter would draw off the paper.
        w, h = painting.width, painting.height
        paths = cut_polylines(paths, inside_page(w, h, EDGE_MARGIN), step=np.inf)
        # Within a stroke's diameter of each other, two cut ends on the edge are joined
        # by a run along the edge that stays inside the stroke.
        paths = join_along_edge(paths, w, h, gap=2 * paths.radii + width,
                                margin=EDGE_MARGIN)
    return paths


def _pen_groups(number: int, name: str, color: tuple[int, int, int] | None, width: float,
                paths: Paths, refill: Refill | None, units_per_mm: float) -> list[PlotGroup]:
    """A pen's layer, or with ``refill`` one layer per run between refills."""
    if refill is None:
        return [PlotGroup(number, name, color, width, paths)]
    pieces = runs(paths, refill, units_per_mm)
    count = len(pieces)
    return [PlotGroup(number, name, color, width, piece, pen=number,
                      run=None if count == 1 else (k, count))
            for k, piece in enumerate(pieces, start=1)]


def _travel(paths: Paths, refill: Refill | None, units_per_mm: float) -> float:
    """The pen-up travel of plotting the paths in order: with a well, visits to it included."""
    if refill is None or refill.well_mm is None:
        return pen_up_travel(paths)
    return sum(pen_up_travel(run) for run in runs(paths, refill, units_per_mm))
