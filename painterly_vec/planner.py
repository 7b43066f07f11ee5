"""Where a layer's strokes start (the grid loop of the paper's paintLayer).

The image is cut into square cells of side f_g * R centred on the grid points. A cell whose mean
difference between canvas and reference exceeds T gets one stroke, starting at its pixel of
largest difference. Unpainted canvas has an infinite difference, so the first layer covers
every cell; among equal (infinite) differences the pixel nearest the cell's centre wins.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Stands in for the unpainted canvas's infinite difference while ranking pixels.
_UNPAINTED = 1e7
_TIE_BREAK = 1e-6


@dataclass(frozen=True)
class Grid:
    """Square cells of ``step`` pixels; cell (row, col) is centred on pixel (row, col) * step."""

    step: int
    rows: int
    cols: int
    offset: int  # pixels before the first cell's centre

    @classmethod
    def for_layer(cls, shape: tuple[int, int], radius: float, grid_factor: float) -> Grid:
        step = max(1, round(grid_factor * radius))
        offset = step // 2
        height, width = shape
        return cls(step=step, rows=-(-(height + offset) // step),
                   cols=-(-(width + offset) // step), offset=offset)

    def cells(self, image: np.ndarray, fill: float) -> np.ndarray:
        """Image values by cell: rows x cols x step^2, padded with ``fill`` outside the image."""
        height, width = image.shape
        s, o = self.step, self.offset
        padded = np.full((self.rows * s, self.cols * s), fill, dtype=image.dtype)
        padded[o : o + height, o : o + width] = image
        return padded.reshape(self.rows, s, self.cols, s).transpose(0, 2, 1, 3).reshape(
            self.rows, self.cols, s * s)

    def centre_distance(self) -> np.ndarray:
        """Distance of each pixel of a cell (flattened like :meth:`cells`) from its centre."""
        s, o = self.step, self.offset
        yy, xx = np.mgrid[0:s, 0:s]
        return np.hypot(yy - o, xx - o).ravel()


def area_errors(difference: np.ndarray, grid: Grid) -> np.ndarray:
    """The mean difference of each cell (over the cell's pixels inside the image)."""
    total = grid.cells(difference.astype(np.float64), 0.0).sum(axis=-1)
    count = grid.cells(np.ones(difference.shape, dtype=np.float64), 0.0).sum(axis=-1)
    return total / count


def plan_starts(difference: np.ndarray, radius: float, grid_factor: float,
                threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """Start points (N x 2, x and y at pixel centres) and cell ids of one layer's strokes.

    ``difference`` is the H x W distance between canvas and reference, ``inf`` where the canvas
    is still unpainted.
    """
    grid = Grid.for_layer(difference.shape, radius, grid_factor)
    errors = area_errors(difference, grid)
    rows, cols = np.nonzero(errors > threshold)
    ranked = np.where(np.isfinite(difference), difference.astype(np.float64), _UNPAINTED)
    cells = grid.cells(ranked, -np.inf)[rows, cols] - _TIE_BREAK * grid.centre_distance()
    best = np.argmax(cells, axis=-1)
    y = rows * grid.step - grid.offset + best // grid.step
    x = cols * grid.step - grid.offset + best % grid.step
    starts = np.stack([x + 0.5, y + 0.5], axis=-1).astype(np.float64)
    return starts, (rows * grid.cols + cols).astype(np.int64)
