"""The paper's paint() and paintLayer(): orchestration only.

Layers go from the largest brush to the smallest. Each layer's strokes are planned and traced
against the canvas as it was before the layer, then drawn in a seeded random order.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from .colors import jitter_colors
from .images import as_rgb8
from .model import Layer, Painting
from .planner import plan_starts
from .raster import CairoCanvas
from .reference import Reference, build_reference, distance, to_features
from .seeding import JITTER, keyed_order, keyed_uniform
from .style import Style, load_style
from .trace import trace_strokes

LayerCallback = Callable[[int, Layer, Reference], None]


def paint(image: np.ndarray, style: str | Path | Style = "impressionist", *, seed: int = 0,
          on_layer: LayerCallback | None = None) -> Painting:
    """Paint an image (H x W x 3 uint8 RGB; grey, RGBA and 16-bit are converted) in a style.

    ``on_layer(number, layer, reference)`` is called after each layer is painted (number from 1).

    Examples
    --------
    >>> import numpy as np
    >>> image = np.full((32, 48, 3), 200, dtype=np.uint8)
    >>> painting = paint(image, "impressionist", seed=1)
    >>> painting.width, painting.height, len(painting.layers)
    (48, 32, 3)
    """
    source = as_rgb8(image)
    style = load_style(style)
    height, width = source.shape[:2]
    canvas = CairoCanvas(width, height)
    painted_rgb: np.ndarray | None = None
    painted = np.zeros((height, width), dtype=bool)
    layers = []
    for number, radius in enumerate(style.radii, start=1):
        reference = build_reference(source, radius, style)
        difference = np.full((height, width), np.inf, dtype=np.float32)
        if painted_rgb is not None:
            gap = distance(reference.features, to_features(painted_rgb, style.distance))
            difference[painted] = gap[painted]
        layer = paint_layer(reference, difference, radius, style, seed=seed, number=number)
        canvas.draw_layer(layer)
        painted_rgb, painted = canvas.composite(style.canvas)
        layers.append(layer)
        if on_layer is not None:
            on_layer(number, layer, reference)
    return Painting(width=width, height=height, canvas=style.canvas, layers=tuple(layers))


def paint_layer(reference: Reference, difference: np.ndarray, radius: float, style: Style, *,
                seed: int, number: int) -> Layer:
    """One layer's strokes, in drawing order, planned against ``difference`` (inf: unpainted)."""
    starts, ids = plan_starts(difference, radius, style.grid, style.threshold)
    points, offsets = trace_strokes(starts, reference, difference, radius, style)
    rows = np.clip(starts[:, 1].astype(np.int64), 0, reference.shape[0] - 1)
    cols = np.clip(starts[:, 0].astype(np.int64), 0, reference.shape[1] - 1)
    colors = reference.image[rows, cols]
    if style.has_jitter:
        colors = jitter_colors(colors, style, keyed_uniform(seed, number, ids, JITTER, 6))
    else:
        colors = np.clip(np.rint(colors), 0, 255).astype(np.uint8)
    layer = Layer(radius=radius, opacity=style.opacity, points=points, offsets=offsets,
                  colors=colors, ids=ids)
    return reorder(layer, keyed_order(seed, number, ids))


def reorder(layer: Layer, order: np.ndarray) -> Layer:
    """The same strokes drawn in another order."""
    lengths = layer.lengths[order]
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    rows = np.arange(offsets[-1]) - np.repeat(offsets[:-1] - layer.offsets[order], lengths)
    return Layer(radius=layer.radius, opacity=layer.opacity, points=layer.points[rows],
                 offsets=offsets, colors=layer.colors[order], ids=layer.ids[order])
