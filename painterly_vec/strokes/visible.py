"""A painting without the strokes that later ones hide wholly: what ``--visible-only`` writes.

Most strokes of an opaque style end under later ones (63% of astronaut's in Impressionist).
Which show is read from an id buffer at :data:`SUPERSAMPLE` times the painting's size (at most
:data:`MAX_ID_PIXELS` pixels): the
strokes of opaque layers drawn in painting order, opaque and unantialiased, each in a colour
that encodes its number; a stroke is kept when it is on top at one pixel centre at least.
Strokes of translucent layers are all kept, and hide nothing: what lies under them shows
through. A stroke that shows only in the antialiased fringe of its edge is left out; the
painting's render moves by a fraction of a grey level (the tests hold it within 0.5).
"""

from __future__ import annotations

import numpy as np

from .model import Layer, Painting
from .raster import label_buffer

# At twice the size, dots of radius 2 that show only at their edges were left out: the render
# moved by a grey level on Pointillist paintings; at four times, by 0.24.
SUPERSAMPLE = 4.0
# The id buffer's pixels at most (256 MB of labels): a photo painted at its working size has
# strokes as many pixels wide as its side is past the working size, so less supersampling
# finds the same strokes.
MAX_ID_PIXELS = 64_000_000


def visible_painting(painting: Painting) -> Painting:
    """``painting`` with only the strokes that show (see the module's docstring); the layers,
    their order and every kept stroke as they were."""
    opaque = [layer for layer in painting.layers if layer.opacity >= 1.0]
    if not any(len(layer) for layer in opaque):
        return painting
    scale = min(SUPERSAMPLE, (MAX_ID_PIXELS / (painting.width * painting.height)) ** 0.5)
    labels = label_buffer(opaque, painting.width, painting.height, scale=scale)
    shown = np.zeros(sum(len(layer) for layer in opaque) + 1, dtype=bool)
    shown[np.unique(labels)] = True
    del labels
    layers, first = [], 1  # label 0 is the bare canvas
    for layer in painting.layers:
        if layer.opacity < 1.0:
            layers.append(layer)
            continue
        layers.append(_kept(layer, shown[first : first + len(layer)]))
        first += len(layer)
    return Painting(width=painting.width, height=painting.height, canvas=painting.canvas,
                    layers=tuple(layers))


def _kept(layer: Layer, shown: np.ndarray) -> Layer:
    return layer if shown.all() else layer.take(np.flatnonzero(shown))
