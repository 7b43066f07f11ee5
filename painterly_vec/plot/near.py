"""Each point's nearest points, found at once: in a grid of cells about two points wide, or
among all points when there are few. At most :data:`MOST_PAIRS` pairs a point are measured in
the grid: where more points crowd into a few cells, only the first of each cell are.

Distances are sqrt(dx dx + dy dy) with dx = other - point, the same arithmetic wherever the
plot's route compares them; rows are ordered by distance, then by index.
"""

from __future__ import annotations

import numpy as np

ALL_PAIRS = 2048  # up to this many points, every pair is measured
PER_CELL = 2.0  # points a grid cell holds on average
MOST_PAIRS = 72  # pairs a point, at most, measured in the grid
PAIRS_AT_ONCE = 2**19  # pairs measured at once when every pair is


def distances(points: np.ndarray, here: np.ndarray) -> np.ndarray:
    """Distance from ``here`` (x, y) to each of ``points``."""
    dx, dy = points[:, 0] - here[0], points[:, 1] - here[1]
    return np.sqrt(dx * dx + dy * dy)


def _pairs_distance(points: np.ndarray, point: np.ndarray, other: np.ndarray) -> np.ndarray:
    dx = points[:, 0].take(other) - points[:, 0].take(point)
    dy = points[:, 1].take(other) - points[:, 1].take(point)
    return np.sqrt(dx * dx + dy * dy)


def _rows(point: np.ndarray, other: np.ndarray, distance: np.ndarray, count: int,
          k: int) -> tuple[np.ndarray, np.ndarray]:
    """The pairs (point, other) as rows of each point's k nearest (fewer padded with the point
    itself at an infinite distance)."""
    order = np.lexsort((other, distance, point))
    point, other, distance = point[order], other[order], distance[order]
    first = np.searchsorted(point, np.arange(count))
    rank = np.arange(len(point)) - first[point]
    near = rank < k
    rows = np.repeat(np.arange(count)[:, None], k, axis=1)
    dist = np.full((count, k), np.inf)
    rows[point[near], rank[near]] = other[near]
    dist[point[near], rank[near]] = distance[near]
    return dist, rows


def _all_pairs(points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    count = len(points)
    dists, rows = [], []
    at_once = max(1, PAIRS_AT_ONCE // count)
    for first in range(0, count, at_once):
        block = np.arange(first, min(first + at_once, count))
        point = np.repeat(block, count)
        other = np.tile(np.arange(count), len(block))
        d, r = _rows(point - first, other, _pairs_distance(points, point, other), len(block), k)
        dists.append(d)
        rows.append(r)
    return np.concatenate(dists), np.concatenate(rows)


def nearest(points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Each point's k nearest points (itself among them), as (distances, indices), each
    ``count x k``, and how far each row is complete: a point nearer than that to a row's
    point is in its row, unless the row's last is at least as near."""
    count, k = len(points), min(k, len(points))
    if count <= ALL_PAIRS:
        return (*_all_pairs(points, k), np.inf)
    low, high = points.min(axis=0), points.max(axis=0)
    side = float(np.sqrt(max(float(np.prod(high - low)), 0.0) / count * PER_CELL))
    side = max(side, float((high - low).max()) * PER_CELL / count, 1e-9)
    cell = np.floor((points - low) / side).astype(np.int64) + 1  # a border of empty cells
    columns = int(cell[:, 1].max()) + 2
    key = cell[:, 0] * columns + cell[:, 1]
    by_key = np.argsort(key, kind="stable")
    sorted_key = key[by_key]
    around = np.array([dx * columns + dy for dx in (-1, 0, 1) for dy in (-1, 0, 1)])
    wanted = key[:, None] + around[None]
    lo = np.searchsorted(sorted_key, wanted, side="left").ravel()
    size = np.searchsorted(sorted_key, wanted, side="right").ravel() - lo
    reach = side * (1 - 1e-9)
    if size.sum() > MOST_PAIRS * count:
        # Crowded cells (many ends at one place): the first few of each, rows not complete.
        size, reach = np.minimum(size, MOST_PAIRS // len(around)), 0.0
    point = np.repeat(np.repeat(np.arange(count), len(around)), size)
    other = by_key[np.repeat(lo - np.cumsum(size) + size, size) + np.arange(size.sum())]
    dist, rows = _rows(point, other, _pairs_distance(points, point, other), count, k)
    # Every point nearer to a point than a cell's side lies in the 3 x 3 cells around it.
    return dist, rows, reach
