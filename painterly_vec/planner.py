"""Where a layer's strokes start (the grid loop of the paper's paintLayer).

The image is cut into square cells of side f_g * R centred on the grid points. A cell whose mean
difference between canvas and reference exceeds T gets one stroke, starting at its pixel of
largest difference. Unpainted canvas has an infinite difference, so the first layer covers
every cell; a cell that is wholly unpainted starts its stroke at its centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_CHUNK = 16384


@dataclass(frozen=True)
class Grid:
    """Square cells of ``step`` pixels; cell (row, col) is centred on pixel (row, col) * step."""

    step: int
    rows: int
    cols: int
    offset: int  # pixels before the first cell's centre

    @classmethod
    def for_layer(cls, shape: tuple[int, int], radius: float, grid_factor: float) -> Grid:
        step = max(1, math.floor(grid_factor * radius + 0.5))  # halves up, not to even
        offset = step // 2
        height, width = shape
        return cls(step=step, rows=-(-(height + offset) // step),
                   cols=-(-(width + offset) // step), offset=offset)

    def cells(self, image: np.ndarray) -> np.ndarray:
        """Image values by cell, rows x step x cols x step, zero outside the image."""
        height, width = image.shape
        s, o = self.step, self.offset
        padded = np.zeros((self.rows * s, self.cols * s), dtype=image.dtype)
        padded[o : o + height, o : o + width] = image
        return padded.reshape(self.rows, s, self.cols, s)

    def pixel_counts(self, shape: tuple[int, int]) -> np.ndarray:
        """How many pixels of each cell lie inside an image of ``shape``: rows x cols."""

        def extent(count: int, size: int) -> np.ndarray:
            first = np.arange(count) * self.step - self.offset
            return np.minimum(first + self.step, size) - np.maximum(first, 0)

        # float32 holds these counts exactly, in half the bytes of int64 (a fine grid has
        # about as many cells as the image has pixels).
        return np.multiply.outer(extent(self.rows, shape[0]).astype(np.float32),
                                 extent(self.cols, shape[1]).astype(np.float32))


def area_errors(cells: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The mean difference of each cell, over its pixels inside the image (``counts``, from
    :meth:`Grid.pixel_counts`)."""
    errors = cells.sum(axis=(1, 3), dtype=np.float64)
    errors /= counts
    return errors


def plan_starts(difference: np.ndarray, radius: float, grid_factor: float,
                threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """Start points (N x 2, x and y at pixel centres) and cell ids of one layer's strokes.

    ``difference`` is the H x W distance between canvas and reference, ``inf`` where the canvas
    is still unpainted.
    """
    grid = Grid.for_layer(difference.shape, radius, grid_factor)
    cells = grid.cells(difference.astype(np.float32, copy=False))
    # Cell ids are row-major numbers of the chosen cells: row * cols + col.
    counts = grid.pixel_counts(difference.shape)
    ids = np.flatnonzero(area_errors(cells, counts) > threshold)
    starts = np.empty((len(ids), 2))
    # In chunks: a fine grid chooses a cell every few pixels, and each needs working arrays.
    for first in range(0, len(ids), _CHUNK):
        part = slice(first, first + _CHUNK)
        starts[part] = _cell_starts(cells, grid, counts, ids[part], difference.shape)
    return starts, ids


def _cell_starts(cells: np.ndarray, grid: Grid, counts: np.ndarray, ids: np.ndarray,
                 shape: tuple[int, int]) -> np.ndarray:
    """The start point (x, y at pixel centres) in each chosen cell (``counts``: the pixels of
    each cell inside the image)."""
    height, width = shape
    rows, cols = np.divmod(ids, grid.cols)
    # A chosen cell's mean exceeds T >= 0, so its largest value is a pixel inside the image.
    chosen = cells[rows, :, cols, :].reshape(len(rows), grid.step * grid.step)
    best = np.argmax(chosen, axis=-1)
    y = rows * grid.step - grid.offset + best // grid.step
    x = cols * grid.step - grid.offset + best % grid.step
    # A wholly unpainted cell has nothing to choose between: start at its centre.
    unpainted = np.isinf(chosen).sum(axis=-1) == counts[rows, cols]
    y[unpainted] = np.minimum(rows[unpainted] * grid.step, height - 1)
    x[unpainted] = np.minimum(cols[unpainted] * grid.step, width - 1)
    return np.stack([x + 0.5, y + 0.5], axis=-1)
