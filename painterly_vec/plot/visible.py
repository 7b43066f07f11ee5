"""What later strokes leave visible: an id buffer of the painting's strokes, in painting order.

Every stroke is drawn opaque at its brush's width (what it covers in the painting, and what its
fill passes cover) without anti-aliasing, in a colour that encodes its number, so each pixel
holds the last stroke painted over it. Visibility follows the painting's order rather than the
plot's: the plot then shows what the painting shows whatever order its pens go in.
"""

from __future__ import annotations

import numpy as np

from ..strokes.model import Painting
from ..strokes.raster import label_buffer
from .cut import Test

# The id buffer's cells are at most half the pen's width, and at most a source pixel, across.
CELLS_PER_PEN = 2.0
MAX_ID_SIDE = 16384


def id_scale(painting: Painting, pen_width: float) -> float:
    """Id buffer pixels per source pixel for a pen ``pen_width`` source pixels wide."""
    scale = max(1.0, CELLS_PER_PEN / pen_width)
    return min(scale, MAX_ID_SIDE / max(painting.width, painting.height))


def id_buffer(painting: Painting, scale: float) -> np.ndarray:
    """Per pixel, 1 + the number of the last stroke painted over it (0: bare canvas)."""
    return label_buffer(painting.layers, painting.width, painting.height, scale=scale)


def visible_test(labels: np.ndarray, scale: float, ids: np.ndarray) -> Test:
    """The test of a point of path ``owner`` lying where its stroke (``ids[owner]``) is on
    top; points off the page fail it."""
    height, width = labels.shape

    def keep(points: np.ndarray, owner: np.ndarray) -> np.ndarray:
        column = np.floor(points[:, 0] * scale).astype(np.int64)
        row = np.floor(points[:, 1] * scale).astype(np.int64)
        on_page = (column >= 0) & (column < width) & (row >= 0) & (row < height)
        top = np.zeros(len(points), np.int64)
        top[on_page] = labels[row[on_page], column[on_page]]
        return on_page & (top == ids[owner] + 1)
    return keep
