"""SVG for plotters: one Inkscape layer per pen (or per brush), paths drawn at the pen's width.

Each group is labelled with its number first ("2 red"), which vpype, AxiDraw and saxi read as
the layer (pen) number, and carries the pen's colour and width; the label holds nothing that
could end a G-code comment (parentheses as brackets), since ``vpype read`` then ``gwrite``
writes it into one; each path is one pen-down run
with id ``s-<group>-<n>`` in plotting order. There is no canvas rectangle: a plotter would draw
its outline.
"""

from __future__ import annotations

import numpy as np

from ..base.hexcolors import hex_color
from ..base.text import gcode_comment, slug
from ..strokes.model import Painting
from ..strokes.shape import is_disc
from ..strokes.spline import to_beziers
from ..strokes.svg import DOT, attributes_text, document_head, fmt, path_data, rounded
from .groups import PlotGroup


def _group_attributes(group: PlotGroup, number: int) -> dict[str, str]:
    attributes = {"id": f"layer-{number}-{slug(group.layer_name)}",
                  "inkscape:groupmode": "layer", "inkscape:label": gcode_comment(group.title),
                  "fill": "none"}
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
        if is_disc(n):
            data = [f"M{fmt(x)} {fmt(y)}{DOT}" for x, y in rounded(points[:, 0])]
        elif paths.splines:
            data = path_data(to_beziers(points))
        else:
            data = polyline_data(points)
        for i, d in zip(index.tolist(), data, strict=True):
            elements[i] = f'<path id="s-{number}-{i}"{stroke[i]} d="{d}"/>'
    return elements


def plot_to_svg(painting: Painting, groups: list[PlotGroup], *, width: str | None = None,
                height: str | None = None, metadata: str | None = None) -> str:
    """SVG text of plotter layers over the painting's page; ``metadata`` (an SVG
    ``<metadata>`` element) goes before them."""
    parts = document_head(painting.width, painting.height, width=width, height=height)
    if metadata:
        parts.append(metadata)
    for group in groups:
        parts.append(f"<g {attributes_text(_group_attributes(group, group.number))}>")
        parts += group_markup(group, group.number)
        parts.append("</g>")
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
