"""Plotting order: nearest neighbour over both ends of every path, then 2-opt (:mod:`.two_opt`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .paths import Paths
from .two_opt import two_opt

# Nearest path ends looked up at once for every end; a step finds its choice among them
# unless they are all taken or two free ends tie.
NEAR = 16


class _Tree:
    """The k-d tree of the free path ends as the step-by-step search keeps it: rebuilt without
    the taken paths once they are half of it (so a step costs about log n rather than n), and
    asked in the same way, so that ties go the same way whenever it is asked."""

    def __init__(self, points: np.ndarray) -> None:
        self.points, self.count = points, len(points) // 2
        self.alive = np.arange(len(points))
        self.taken_since = 0
        self.tree: Any = None  # a cKDTree once asked

    def taken(self, free: np.ndarray) -> None:
        """One more path taken: rebuild (when asked next) once the taken are half the tree."""
        self.taken_since += 2
        if self.taken_since * 2 > len(self.alive) and free.any():
            self.alive = self.alive[free[self.alive % self.count]]
            self.tree, self.taken_since = None, 0

    def nearest(self, here: np.ndarray, free: np.ndarray) -> int:
        """The nearest free end to ``here``: the first free of the tree's k nearest."""
        from scipy.spatial import cKDTree

        if self.tree is None:
            self.tree = cKDTree(self.points[self.alive])
        k = 8
        while True:
            _, found = self.tree.query(here, k=min(k, len(self.alive)))
            candidates = self.alive[np.atleast_1d(found)]
            open_ = free[candidates % self.count]
            if open_.any():
                return int(candidates[np.argmax(open_)])
            k *= 4


def _alone_nearest(row: list[int], distance: list[float], free: list[bool],
                   count: int) -> int:
    """The nearest free end in a row of an end's nearest, -1 unless it is the only free one
    at its distance and nearer than the row's last."""
    for at, end in enumerate(row):
        if free[end % count]:
            d = distance[at]
            if d >= distance[-1]:
                return -1
            for other, tie in zip(row[at + 1 :], distance[at + 1 :], strict=True):
                if tie > d:
                    break
                if free[other % count]:
                    return -1
            return end
    return -1


def _nearest_neighbour(starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Greedy order from the origin: always the nearest free path end, drawn from that end.

    Each end's :data:`NEAR` nearest are found at once; a step whose choice is not plain among
    them (all taken, or two free ends equally near) asks the k-d tree of the free ends
    (:class:`_Tree`), which breaks ties as it always did.
    """
    from scipy.spatial import cKDTree

    count = len(starts)
    order = np.empty(count, np.int64)
    flipped = np.zeros(count, bool)
    if not count:
        return order, flipped
    # End j of the tree is path j % count's start (j < count) or its end.
    points = np.concatenate([starts, ends])
    k = min(NEAR, len(points))
    distance, near = cKDTree(points).query(points, k=k)
    # Flat lists (one Python object each, not one list a row): a row is sliced when needed.
    rows, distances = near.ravel().tolist(), distance.ravel().tolist()
    free, free_list = np.ones(count, bool), [True] * count
    tree = _Tree(points)
    end = tree.nearest(np.zeros(2), free)
    for step in range(count):
        path = end % count
        order[step], flipped[step] = path, end >= count
        free[path], free_list[path] = False, False
        tree.taken(free)
        if step + 1 == count:
            break
        leave = path if end >= count else path + count  # the end the pen leaves it at
        row = slice(leave * k, leave * k + k)
        end = _alone_nearest(rows[row], distances[row], free_list, count)
        if end < 0:
            end = tree.nearest(points[leave], free)
    return order, flipped


def plot_order(paths: Paths, *, budget: int = 10_000_000) -> Paths:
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
