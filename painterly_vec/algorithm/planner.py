"""Where a layer's strokes start (the grid loop of the paper's paintLayer).

Grid points are f_g * R apart; each has a cell around it, and a cell whose error is over the
threshold gets one stroke, starting at its pixel of largest difference. Two readings of the cell
test (the style's ``cell_test``):

* "author", the author's program (``Painter.doLayer``): grid step g = max(int(f_g R), 1) from
  pixel 0; a cell is the pixels x - g/2 .. x + g/2 (integer division, both ends included,
  clipped to the image), painted when the SUM of its differences exceeds T g^2. A cell of
  (g + 1)^2 pixels against g^2 makes the test finer than the text's: 0.44 T at g = 2. Where the
  author's last cell ends short of the image's edge, one more row or column of cells is added.
* "text", the paper's text: square cells of g = f_g R pixels centred on the grid points,
  painted when their MEAN difference exceeds T.

Unpainted canvas has an infinite difference, so the first layer covers every cell; a cell that is
wholly unpainted starts its stroke at its centre.

Either test may take a threshold ``scale`` per pixel (an emphasis map's, see
:mod:`painterly_vec.algorithm.emphasis`): a cell is held to T times the scale at its grid point.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import OptionError, Setting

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


def cell_count(shape: tuple[int, int], radius: float, grid_factor: float,
               cell_test: str = "text") -> int:
    """How many cells a layer of brush ``radius`` has on an image of ``shape``: the strokes of
    a layer on bare canvas."""
    if cell_test == "author":
        step = max(int(radius * grid_factor), 1)
        return len(_author_centres(shape[0], step)) * len(_author_centres(shape[1], step))
    grid = Grid.for_layer(shape, radius, grid_factor)
    return grid.rows * grid.cols


def stroke_bound(shape: tuple[int, int], radii: Sequence[float], grid_factor: float,
                 cell_test: str, max_strokes: int) -> int:
    """The most strokes layers of these brushes can make on an image of ``shape`` (a stroke
    a cell of each layer's grid); :class:`OptionError` if that is more than ``max_strokes``,
    before anything is painted."""
    bound = sum(cell_count(shape, radius, grid_factor, cell_test) for radius in radii)
    if bound > max_strokes:
        brushes = (", ".join(f"{radius:g}" for radius in radii) if len(radii) <= 6 else
                   f"{max(radii):g} to {min(radii):g} ({len(radii)} brushes)")  # one line
        raise OptionError(f"painting {shape[1]} x {shape[0]} pixels with brushes of radius "
                          f"{brushes} may make {bound:,} strokes (one a cell of each layer's "
                          f"grid), more than the limit of {max_strokes:,}; ",
                          Setting("max_strokes", str(bound)), " allows it, or a smaller "
                          "working size or larger brushes")
    return bound


def area_errors(cells: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The mean difference of each cell, over its pixels inside the image (``counts``, from
    :meth:`Grid.pixel_counts`)."""
    errors = cells.sum(axis=(1, 3), dtype=np.float64)
    errors /= counts
    return errors


def plan_starts(difference: np.ndarray, radius: float, grid_factor: float,
                threshold: float, cell_test: str = "text",
                scale: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Start points (N x 2, x and y at pixel centres) and cell ids of one layer's strokes.

    ``difference`` is the H x W distance between canvas and reference, ``inf`` where the canvas
    is still unpainted. Cell ids are row-major numbers of the grid's cells: row * cols + col.
    ``scale`` (H x W, positive, or None for 1 everywhere) multiplies the threshold per cell.
    """
    if cell_test == "author":
        return _author_starts(difference, radius, grid_factor, threshold, scale)
    grid = Grid.for_layer(difference.shape, radius, grid_factor)
    cells = grid.cells(difference.astype(np.float32, copy=False))
    counts = grid.pixel_counts(difference.shape)
    limits = threshold if scale is None else threshold * _at_points(
        scale, np.arange(grid.rows) * grid.step, np.arange(grid.cols) * grid.step)
    ids = np.flatnonzero(area_errors(cells, counts) > limits)
    starts = np.empty((len(ids), 2))
    # In chunks: a fine grid chooses a cell every few pixels, and each needs working arrays.
    for first in range(0, len(ids), _CHUNK):
        part = slice(first, first + _CHUNK)
        starts[part] = _cell_starts(cells, grid, counts, ids[part], difference.shape)
    return starts, ids


def _at_points(scale: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """The scale at the grid points (rows x cols; points past the image's edge take the edge's
    value)."""
    height, width = scale.shape
    return scale[np.ix_(np.minimum(rows, height - 1), np.minimum(cols, width - 1))]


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


def _author_starts(difference: np.ndarray, radius: float, grid_factor: float,
                   threshold: float, scale: np.ndarray | None
                   ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`plan_starts` with the author's cells: sums over x - g/2 .. x + g/2 against T g^2."""
    step = max(int(radius * grid_factor), 1)
    half = step // 2
    height, width = difference.shape
    centre_y, centre_x = _author_centres(height, step), _author_centres(width, step)
    # In bands of grid rows, so that the partial sums stay a small fraction of the image; a
    # one-pixel cell's sum is its pixel.
    band = max(1, _CHUNK // len(centre_x))
    sums = difference if step == 1 else np.concatenate([
        _window_sums(_window_sums(difference, centre_y[top : top + band], half, axis=0),
                     centre_x, half, axis=1)
        for top in range(0, len(centre_y), band)])
    limits: float | np.ndarray = threshold * step * step
    if scale is not None:
        limits = limits * _at_points(scale, centre_y, centre_x)
    ids = np.flatnonzero(sums > limits)  # inf (unpainted) always is
    starts = np.empty((len(ids), 2))
    # Each chosen cell gathers its (g + 1)^2 window: as many cells at once as keep that small.
    chunk = max(1, _CHUNK // (2 * half + 1) ** 2)
    for first in range(0, len(ids), chunk):
        rows, cols = np.divmod(ids[first : first + chunk], len(centre_x))
        starts[first : first + chunk] = _largest_in_windows(
            difference, centre_y[rows], centre_x[cols], half)
    return starts, ids


def _author_centres(size: int, step: int) -> np.ndarray:
    """Grid points 0, g, 2g, ... below ``size``, and one more where the last window ends short
    of the image: the author's grid leaves those last pixels to later layers, but the first layer
    must cover every pixel."""
    centres = np.arange(0, size, step)
    if centres[-1] + step // 2 < size - 1:
        centres = np.append(centres, centres[-1] + step)
    return centres


def _window_sums(values: np.ndarray, centres: np.ndarray, half: int, axis: int) -> np.ndarray:
    """Sums of ``values`` over centre - half .. centre + half along ``axis`` (clipped)."""
    shape = list(values.shape)
    shape[axis] = len(centres)
    sums = np.zeros(shape)
    for shift in range(-half, half + 1):
        index = centres + shift
        inside = (index >= 0) & (index < values.shape[axis])
        if axis == 0:
            sums[inside] += values[index[inside]]
        else:
            sums[:, inside] += values[:, index[inside]]
    return sums


def _largest_in_windows(difference: np.ndarray, ys: np.ndarray, xs: np.ndarray,
                        half: int) -> np.ndarray:
    """The pixel of largest difference in each window (x, y at pixel centres): the first in
    x-major order among equals, as the author's loop finds it; a wholly unpainted window's
    centre."""
    height, width = difference.shape
    shifts = np.arange(-half, half + 1)
    cols, rows = xs[:, None] + shifts, ys[:, None] + shifts  # n x w each
    col_in, row_in = (cols >= 0) & (cols < width), (rows >= 0) & (rows < height)
    # n x w(x) x w(y): x-major, so that argmax meets equal values in the author's order.
    window = difference[np.clip(rows, 0, height - 1)[:, None, :],
                        np.clip(cols, 0, width - 1)[:, :, None]]
    inside = col_in[:, :, None] & row_in[:, None, :]
    window = np.where(inside, window, np.float32(-1))
    best = np.argmax(window.reshape(len(xs), -1), axis=-1)
    x = cols[np.arange(len(xs)), best // len(shifts)]
    y = rows[np.arange(len(xs)), best % len(shifts)]
    unpainted = np.isinf(window).sum(axis=(1, 2)) == inside.sum(axis=(1, 2))
    x[unpainted] = np.minimum(xs[unpainted], width - 1)
    y[unpainted] = np.minimum(ys[unpainted], height - 1)
    return np.stack([x + 0.5, y + 0.5], axis=-1)
