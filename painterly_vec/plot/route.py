"""Plotting order: nearest neighbour over both ends of every path, then 2-opt (:mod:`.two_opt`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .near import distances, nearest
from .paths import Paths
from .two_opt import two_opt

# Nearest path ends looked up at once for every end; a step finds its choice among them
# unless they are all taken or the nearest free one is beyond where its row is complete.
NEAR = 16
# Past this many kept ends, a step that looks among all of them asks a k-d tree (SciPy's,
# imported then) rather than measuring them all.
TREE_ENDS = 20_000


class _Free:
    """The free path ends, for a step that looks among all of them: the nearest, the first
    of equals. Kept (their points copied in order) without the taken ends once they are half
    of those kept."""

    def __init__(self, points: np.ndarray) -> None:
        self.points, self.count = points, len(points) // 2
        self._keep(np.arange(len(points)))

    def _keep(self, ends: np.ndarray) -> None:
        self.kept, self.kept_points = ends, self.points[ends]
        self.tree: Any = None  # a k-d tree of the kept ends, once asked
        self.open = np.ones(len(ends), bool)  # is the kept end's path still free?
        self.where = np.full(len(self.points), -1)  # each end's place among the kept
        self.where[ends] = np.arange(len(ends))
        self.taken_since = 0

    def take(self, path: int) -> None:
        for end in (path, path + self.count):
            if self.where[end] >= 0:
                self.open[self.where[end]] = False
        self.taken_since += 2
        if self.taken_since * 2 > len(self.kept):
            self._keep(self.kept[self.open])

    def nearest(self, here: np.ndarray) -> int:
        if len(self.kept) > TREE_ENDS:
            return self._tree_nearest(here)
        distance = distances(self.kept_points, here)
        distance[~self.open] = np.inf
        return int(self.kept[np.argmin(distance)])

    def _tree_nearest(self, here: np.ndarray) -> int:
        from scipy.spatial import cKDTree

        if self.tree is None:
            self.tree = cKDTree(self.kept_points)
        k = NEAR
        while True:  # at least half the kept ends are free: a few rounds at most
            k = min(k, len(self.kept))
            distance, found = self.tree.query(here, k=k)
            distance, found = np.atleast_1d(distance), np.atleast_1d(found)
            open_ = self.open[found]
            if open_.any():
                best = distance[open_].min()
                if k == len(self.kept) or distance[-1] > best:
                    return int(self.kept[found[open_ & (distance == best)]].min())
            k *= 4


def _row_nearest(row: list[int], distance: list[float], free: list[bool], count: int,
                 reach: float) -> int:
    """The nearest free end in a row of an end's nearest, the first by number of equals;
    -1 unless it is nearer than the row's last and than ``reach`` (then every end as near is
    in the row)."""
    for at, end in enumerate(row):
        if free[end % count]:
            d = distance[at]
            if d >= distance[-1] or d >= reach:
                return -1
            for other, tie in zip(row[at + 1 :], distance[at + 1 :], strict=True):
                if tie > d:
                    break
                if free[other % count] and other < end:
                    end = other
            return end
    return -1


def _nearest_neighbour(starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Greedy order from the origin: always the nearest free path end (the first of equals:
    starts by path, then ends), drawn from that end.

    Each end's :data:`NEAR` nearest are found at once (:func:`.near.nearest`); a step whose
    choice is not plain among them looks among all the free ends (:class:`_Free`).
    """
    count = len(starts)
    order = np.empty(count, np.int64)
    flipped = np.zeros(count, bool)
    if not count:
        return order, flipped
    # End j is path j % count's start (j < count) or its end.
    points = np.concatenate([starts, ends])
    distance, near, reach = nearest(points, NEAR)
    k = near.shape[1]
    # Flat lists (one Python object each, not one list a row): a row is sliced when needed.
    rows, distances_, reaches = near.ravel().tolist(), distance.ravel().tolist(), reach.tolist()
    free, free_list = _Free(points), [True] * count
    end = free.nearest(np.zeros(2))
    for step in range(count):
        path = end % count
        order[step], flipped[step] = path, end >= count
        free.take(path)
        free_list[path] = False
        if step + 1 == count:
            break
        leave = path if end >= count else path + count  # the end the pen leaves it at
        row = slice(leave * k, leave * k + k)
        end = _row_nearest(rows[row], distances_[row], free_list, count, reaches[leave])
        if end < 0:
            end = free.nearest(points[leave])
    return order, flipped


def plot_order(paths: Paths, *, budget: int = 3_000_000) -> Paths:
    """The paths reordered, and some reversed, to shorten the pen-up travel between them.

    Nearest neighbour from the origin, trying both ends of every path, then 2-opt (see
    :mod:`.two_opt`) within ``budget`` moves measured.
    """
    if len(paths) < 2:
        return paths
    order, flipped = _nearest_neighbour(paths.starts, paths.ends)
    greedy = paths.take(order, flipped)
    order, flipped = two_opt(greedy.starts, greedy.ends, budget)
    return greedy.take(order, flipped)
