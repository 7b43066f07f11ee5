"""The paper's paint() and paintLayer(): orchestration only.

Layers go from the largest brush to the smallest. Each layer's strokes are planned and traced
against the canvas as it was before the layer, then drawn in a seeded random order.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .images import as_rgb8
from .jitter import jitter_colors
from .model import Layer, Painting
from .planner import plan_starts
from .raster import CairoCanvas, composite
from .reference import Reference, build_reference, distance, to_features
from .seeding import JITTER, keyed_order, keyed_uniform
from .style import Style, load_style
from .trace import trace_strokes

_BAND_ROWS = 64
_CHUNK = 4096

LayerCallback = Callable[[int, Layer, Reference], None]


def paint(image: np.ndarray, style: str | Path | Style = "impressionist", *, seed: int = 0,
          on_layer: LayerCallback | None = None,
          timings: dict[str, float] | None = None) -> Painting:
    """Paint an image (H x W x 3 uint8 RGB; grey, RGBA and 16-bit are converted) in a style.

    ``on_layer(number, layer, reference)`` is called after each layer is painted (number from
    1). ``timings``, if given, accumulates the seconds spent in each stage ("reference",
    "planning" for planning and tracing, "rendering").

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
    canvas = guide_canvas(width, height)
    layers: list[Layer] = []
    for number, radius in enumerate(style.radii, start=1):
        with _timed(timings, "reference"):
            reference = build_reference(source, radius, style)
        with _timed(timings, "planning"):
            if layers:
                difference = canvas_difference(canvas, reference, style)
            else:
                difference = np.full((height, width), np.inf, dtype=np.float32)
            layer = paint_layer(reference, difference, radius, style, seed=seed, number=number)
        with _timed(timings, "rendering"):
            canvas.draw_layer(layer)
        layers.append(layer)
        if on_layer is not None:
            on_layer(number, layer, reference)
        del reference, difference  # free this layer's images before the next are made
    return Painting(width=width, height=height, canvas=style.canvas, layers=tuple(layers))


def guide_canvas(width: int, height: int) -> CairoCanvas:
    """The canvas that layers are planned against.

    It only guides later layers: a pixel counts as painted when a stroke covers its centre,
    which halves cairo's work. Outputs are rendered anti-aliased.
    """
    return CairoCanvas(width, height, antialias="none", tolerance=0.25)


def canvas_difference(canvas: CairoCanvas, reference: Reference, style: Style) -> np.ndarray:
    """|reference - canvas| per pixel; infinite where nothing is painted yet (the paper's C).

    Computed in bands of rows so that no float copy of the whole canvas is ever made.
    """
    bgra = canvas.bgra()
    difference = np.empty(bgra.shape[:2], dtype=np.float32)
    for top in range(0, len(bgra), _BAND_ROWS):
        band = slice(top, top + _BAND_ROWS)
        rgb, painted = composite(bgra[band], style.canvas)
        gap = distance(to_features(rgb, style.distance), reference.features[band], scratch=True)
        gap[~painted] = np.inf
        difference[band] = gap
    return difference


@contextmanager
def _timed(timings: dict[str, float] | None, stage: str) -> Iterator[None]:
    if timings is None:
        yield
        return
    started = time.perf_counter()
    try:
        yield
    finally:
        timings[stage] = timings.get(stage, 0.0) + time.perf_counter() - started


def paint_layer(reference: Reference, difference: np.ndarray, radius: float, style: Style, *,
                seed: int, number: int) -> Layer:
    """One layer's strokes, in drawing order, planned against ``difference`` (inf: unpainted)."""
    starts, ids = plan_starts(difference, radius, style.grid, style.threshold)
    # Put the starts in drawing order first, so the traced strokes need no reordering.
    order = keyed_order(seed, number, ids)
    starts, ids = starts[order], ids[order]
    # In chunks, so that the working arrays of strokes in flight stay small.
    return Layer.concatenate([
        _strokes(starts[i : i + _CHUNK], ids[i : i + _CHUNK], reference, difference, radius,
                 style, seed=seed, number=number)
        for i in range(0, max(len(starts), 1), _CHUNK)])


def _strokes(starts: np.ndarray, ids: np.ndarray, reference: Reference, difference: np.ndarray,
             radius: float, style: Style, *, seed: int, number: int) -> Layer:
    """The strokes from some start points: traced, then coloured (and jittered)."""
    points, offsets = trace_strokes(starts, reference, difference, radius, style)
    colors = reference.image[starts[:, 1].astype(np.int64), starts[:, 0].astype(np.int64)]
    if style.has_jitter:
        colors = jitter_colors(colors, style, keyed_uniform(seed, number, ids, JITTER, 6))
    return Layer(radius=radius, opacity=style.opacity, points=points, offsets=offsets,
                 colors=colors, ids=ids)
