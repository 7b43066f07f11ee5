"""SVG for plotters: one Inkscape layer per pen (or per brush), paths drawn at the pen's width.

Each group is labelled with its number first ("2 red"), which vpype, AxiDraw and saxi read as
the layer (pen) number, and carries the pen's colour and width; each path is one pen-down run
with id ``s-<group>-<n>`` in plotting order. There is no canvas rectangle: a plotter would draw
its outline.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from .hexcolors import hex_color
from .limits import check_plot_points, fill_point_count
from .model import Painting
from .plot import Paths, Pen, assign_pens, fill_passes, layer_paths, pen_up_travel, plot_order
from .spline import to_beziers
from .svg import attributes_text, document_head, fmt, path_data, rounded


@dataclass(frozen=True, eq=False)
class PlotGroup:
    """One plotter layer: its name, ink (None: each path keeps its colour), width, paths."""

    number: int
    name: str
    color: tuple[int, int, int] | None
    width: float
    paths: Paths


@dataclass(frozen=True)
class Travel:
    """Pen-up travel in the order as painted and as plotted (in source pixels from
    :func:`plot_groups`, in millimetres from :class:`~painterly_vec.export.Export`)."""

    before: float
    after: float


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
    if fill:  # counted before any pass is made: a very thin pen would need gigabytes
        check_plot_points(sum(fill_point_count(p.radii, np.diff(p.offsets), w)
                              for _, _, w, p in raw))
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


def _group_attributes(group: PlotGroup, number: int) -> dict[str, str]:
    slug = re.sub(r"[^a-z0-9]+", "-", group.name.lower()).strip("-") or "pen"
    attributes = {"id": f"layer-{number}-{slug}", "inkscape:groupmode": "layer",
                  "inkscape:label": f"{number} {group.name}", "fill": "none"}
    if group.color is not None:
        attributes["stroke"] = hex_color(group.color)
    attributes |= {"stroke-width": fmt(group.width), "stroke-linecap": "round",
                   "stroke-linejoin": "round"}
    return attributes


def polyline_data(points: np.ndarray) -> list[str]:
    """The ``d`` attribute of each polyline of m x n x 2 points: M, then L and n - 1 points."""
    template = "M{} {}L" + "{} {} " * (points.shape[1] - 1)
    # Every number is followed by a space or "L", so whole numbers drop ".0" in one pass.
    return [template.format(*numbers).replace(".0 ", " ").replace(".0L", "L").rstrip()
            for numbers in rounded(points.reshape(len(points), -1))]


def group_markup(group: PlotGroup, number: int) -> list[str]:
    """The group's paths in order: Beziers for splines, M/L for polylines.

    A one-point path is a line 0.01 long, which round caps draw as a dot of the pen's width and
    a plotter as the pen touching down once (plotting tools drop lines of zero length); as a
    path it inherits the group's ink, which a filled circle would not.
    """
    paths = group.paths
    lengths = np.diff(paths.offsets)
    elements = [""] * len(paths)
    stroke = ([""] * len(paths) if group.color is not None else
              [f' stroke="{hex_color(c)}"' for c in paths.colors.tolist()])
    for n in np.unique(lengths).tolist():
        index = np.nonzero(lengths == n)[0]
        rows = paths.offsets[index][:, None] + np.arange(n)[None, :]
        points = paths.points[rows]
        if n == 1:
            data = [f"M{fmt(x)} {fmt(y)}h0.01" for x, y in rounded(points[:, 0])]
        elif paths.splines:
            data = path_data(to_beziers(points))
        else:
            data = polyline_data(points)
        for i, d in zip(index.tolist(), data, strict=True):
            elements[i] = f'<path id="s-{number}-{i}"{stroke[i]} d="{d}"/>'
    return elements


def plot_to_svg(painting: Painting, groups: list[PlotGroup], *, width: str | None = None,
                height: str | None = None) -> str:
    """SVG text of plotter layers over the painting's page."""
    parts = document_head(painting.width, painting.height, width=width, height=height)
    for group in groups:
        parts.append(f"<g {attributes_text(_group_attributes(group, group.number))}>")
        parts += group_markup(group, group.number)
        parts.append("</g>")
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
