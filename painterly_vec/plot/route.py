"""Plotting order: nearest neighbour over both ends of every path, then 2-opt (:mod:`.two_opt`)."""

from __future__ import annotations

import numpy as np

from .paths import Paths
from .two_opt import two_opt


def _nearest_neighbour(starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Greedy order from the origin: always the nearest free path end, drawn from that end.

    Path ends are looked up in a k-d tree, rebuilt without the taken paths once they are half
    of it, so a step costs about log n rather than n.
    """
    from scipy.spatial import cKDTree

    count = len(starts)
    order = np.empty(count, np.int64)
    flipped = np.zeros(count, bool)
    # End j of the tree is path j % count's start (j < count) or its end.
    points = np.concatenate([starts, ends])
    free = np.ones(count, bool)
    alive = np.arange(2 * count)
    if not count:
        return order, flipped
    tree = cKDTree(points)
    taken_since = 0
    here = np.zeros(2)
    for step in range(count):
        k = 8
        while True:
            _, found = tree.query(here, k=min(k, len(alive)))
            candidates = alive[np.atleast_1d(found)]
            open_ = free[candidates % count]
            if open_.any():
                end = int(candidates[np.argmax(open_)])
                break
            k *= 4
        path, flip = end % count, end >= count
        order[step], flipped[step] = path, flip
        here = starts[path] if flip else ends[path]
        free[path] = False
        taken_since += 2
        if taken_since * 2 > len(alive) and free.any():
            alive = alive[free[alive % count]]
            tree, taken_since = cKDTree(points[alive]), 0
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
