"""Rasterizing a plot with cairo directly: what its SVG shows, without parsing the SVG.

A plot with pen passes holds millions of points; cairosvg takes about twenty seconds to read
such an SVG back, cairo draws the same paths from numpy buffers in about one.
"""

from __future__ import annotations

import numpy as np

from ..strokes.cairo_lib import lib
from ..strokes.model import Layer, Painting
from ..strokes.packed import offsets_from_lengths
from ..strokes.raster import CairoCanvas
from ..strokes.shape import disc_mask
from .groups import PlotGroup


def _draw_polylines(canvas: CairoCanvas, group: PlotGroup, colors: np.ndarray) -> None:
    """Stroke each polyline: a cairo path of MOVE_TO then LINE_TO rows (two 16-byte rows a
    point), all in one buffer, each path handed to cairo as a slice of it."""
    paths = group.paths
    # A one-point path is drawn twice, a zero-length line: a dot, as in the SVG.
    lengths = paths.lengths
    points = np.repeat(paths.points, np.repeat(np.where(disc_mask(lengths), 2, 1), lengths),
                       axis=0)
    lengths = np.maximum(lengths, 2)
    offsets = offsets_from_lengths(lengths)
    data = np.zeros((2 * len(points), 2), dtype=np.float64)
    headers = data.view(np.int32).reshape(-1, 4)
    headers[0::2, 0] = lib.CAIRO_PATH_LINE_TO
    headers[2 * offsets[:-1], 0] = lib.CAIRO_PATH_MOVE_TO
    headers[0::2, 1] = 2
    data[1::2] = points
    canvas.stroke_paths(data, 2 * offsets, colors, width=group.width)


def render_plot(painting: Painting, groups: list[PlotGroup], *, scale: float = 1.0,
                background: tuple[int, int, int] = (255, 255, 255)) -> np.ndarray:
    """The plot's groups drawn in order over ``background``: H x W x 3 uint8 RGB."""
    canvas = CairoCanvas(painting.width, painting.height, scale=scale, background=background)
    for group in groups:
        paths = group.paths
        colors = (paths.colors if group.color is None
                  else np.tile(np.array(group.color, np.uint8), (len(paths), 1)))
        if paths.splines:
            ids = np.arange(len(paths)) if paths.ids is None else paths.ids  # kept, not renumbered
            canvas.draw_layer(Layer(radius=group.width / 2, opacity=1.0, points=paths.points,
                                    offsets=paths.offsets, colors=colors, ids=ids))
        else:
            _draw_polylines(canvas, group, colors)
    return canvas.to_rgb()
