"""Each point's nearest points, found at once: in a grid of cells about two points wide, or
among all points when there are few. In the grid, at most :data:`CELL_MOST` points of each
of the 9 cells around a point are measured (more when more nearest are asked): where more
crowd into a cell, only the first are, and the point's row says it is not complete.

Distances are sqrt(dx dx + dy dy) with dx = other - point, the same arithmetic wherever the
plot's route compares them; rows are ordered by distance, ties in a fixed order (by index
among all points), so the same points give the same rows on every machine.
"""

from __future__ import annotations

import numpy as np

ALL_PAIRS = 2048  # up to this many points, every pair is measured
PER_CELL = 2.0  # points a grid cell holds on average
GRID_TRIES = 6
CROWDED = 0.02  # rows the grid may cut short before its cells are made smaller
CELL_MOST = 16  # points taken from each cell around a point, at least (more for more nearest)
PAIRS_AT_ONCE = 2**19  # pairs measured at once


def distances(points: np.ndarray, here: np.ndarray) -> np.ndarray:
    """Distance from ``here`` (x, y) to each of ``points``."""
    dx, dy = points[:, 0] - here[0], points[:, 1] - here[1]
    return np.sqrt(dx * dx + dy * dy)


def _pairs_distance(points: np.ndarray, point: np.ndarray, other: np.ndarray) -> np.ndarray:
    dx = points[:, 0].take(other) - points[:, 0].take(point)
    dy = points[:, 1].take(other) - points[:, 1].take(point)
    return np.sqrt(dx * dx + dy * dy)


def _first(distance: np.ndarray, other: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The k nearest of each row of candidates (a stable sort: ties in the columns' order)."""
    order = np.argsort(distance, axis=1, kind="stable")[:, :k]
    return (np.take_along_axis(distance, order, axis=1),
            np.take_along_axis(other, order, axis=1))


def _all_pairs(points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    count = len(points)
    dists, rows = [], []
    at_once = max(1, PAIRS_AT_ONCE // count)
    for first in range(0, count, at_once):
        block = np.arange(first, min(first + at_once, count))
        point = np.repeat(block, count)
        other = np.tile(np.arange(count), len(block))
        distance = _pairs_distance(points, point, other).reshape(len(block), count)
        d, r = _first(distance, other.reshape(len(block), count), k)
        dists.append(d)
        rows.append(r)
    return np.concatenate(dists), np.concatenate(rows)


def _cells(points: np.ndarray, side: float) -> tuple[np.ndarray, ...]:
    """For a grid of cells ``side`` wide: the points by cell, and for each point where the
    points of each of the 9 cells around it begin among them, and how many there are."""
    cell = np.floor((points - points.min(axis=0)) / side).astype(np.int64) + 1  # a border
    columns = int(cell[:, 1].max()) + 2
    key = cell[:, 0] * columns + cell[:, 1]
    by_key = np.argsort(key, kind="stable")
    sorted_key = key[by_key]
    around = np.array([dx * columns + dy for dx in (-1, 0, 1) for dy in (-1, 0, 1)])
    wanted = key[:, None] + around[None]
    lo = np.searchsorted(sorted_key, wanted, side="left")
    return by_key, lo, np.searchsorted(sorted_key, wanted, side="right") - lo


def _grid_rows(points: np.ndarray, cells: tuple[np.ndarray, ...], most: int, k: int,
               first: int, last: int) -> tuple[np.ndarray, np.ndarray]:
    """The rows of points first..last - 1 from the cells around each (see :func:`_cells`),
    at most ``most`` points of each cell."""
    by_key, lo, size = cells
    count = last - first
    size = np.minimum(size[first:last], most).ravel()
    lo = lo[first:last].ravel()
    slot = np.arange(size.sum()) - np.repeat(np.cumsum(size) - size, size)
    row = np.repeat(np.repeat(np.arange(count), 9), size)
    column = np.repeat(np.tile(np.arange(9) * most, count), size) + slot
    other = by_key[np.repeat(lo, size) + slot]
    distance = np.full((count, 9 * most), np.inf)
    candidates = np.repeat(np.arange(first, last)[:, None], 9 * most, axis=1)
    distance[row, column] = _pairs_distance(points, row + first, other)
    candidates[row, column] = other
    return _first(distance, candidates, k)


def nearest(points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each point's k nearest points (itself among them), as (distances, indices), each
    ``count x k`` (a row the grid could not fill ends in infinite distances, at the point
    itself), and how far each row is complete: a point nearer than that to a row's point is
    in its row, unless the row's last is at least as near."""
    count, k = len(points), min(k, len(points))
    if count <= ALL_PAIRS:
        return (*_all_pairs(points, k), np.full(count, np.inf))
    per_cell = max(PER_CELL, k / 4)
    low, high = points.min(axis=0), points.max(axis=0)
    side = float(np.sqrt(max(float(np.prod(high - low)), 0.0) / count * per_cell))
    side = max(side, float((high - low).max()) * per_cell / count, 1e-9)
    most = int(max(CELL_MOST, 4 * per_cell))  # ends taken from each cell, at most
    for attempt in range(GRID_TRIES):  # smaller cells while many rows would be cut short
        by_key, lo, size = _cells(points, side)
        crowded = (size > most).any(axis=1)  # rows that may miss a nearer end
        if crowded.mean() <= CROWDED or attempt == GRID_TRIES - 1:
            break
        side /= 2
    at_once = max(1, PAIRS_AT_ONCE // (9 * most))
    parts = [_grid_rows(points, (by_key, lo, size), most, k, first, min(first + at_once, count))
             for first in range(0, count, at_once)]
    # Every point nearer to a point than a cell's side lies in the 3 x 3 cells around it.
    reach = np.where(crowded, 0.0, side * (1 - 1e-9))
    return (np.concatenate([d for d, _ in parts]), np.concatenate([r for _, r in parts]),
            reach)
