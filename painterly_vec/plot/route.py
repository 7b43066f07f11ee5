"""Plotting order: nearest neighbour over both ends of every path, then 2-opt."""

from __future__ import annotations

import numpy as np

from .paths import Paths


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


def _two_opt(starts: np.ndarray, ends: np.ndarray, budget: int) -> tuple[np.ndarray, np.ndarray]:
    """Improve an open route of oriented paths by segment reversals (2-opt).

    Reversing positions i..j runs those paths backwards in reverse order, which changes only
    the two pen-up moves at the segment's ends (the moves inside keep their lengths). Each
    position i tries every j at once and takes the best gain. ``budget`` caps the pairs tried:
    a deterministic stand-in for a time limit, so that the same input gives the same order.
    """
    count = len(starts)
    s, e = starts.copy(), ends.copy()
    order, flipped = np.arange(count), np.zeros(count, bool)
    # hop[k]: the pen-up move after position k (none after the last).
    hop = np.append(np.linalg.norm(s[1:] - e[:-1], axis=1), 0.0)
    work, improved = 0, True
    while improved and work < budget:
        improved = False
        for i in range(count):
            # Gains of reversing i..j for j = i .. count - 1.
            new_out = np.append(np.hypot(*(s[i + 1 :] - s[i]).T), 0.0)
            gain = hop[i:] - new_out
            if i:
                gain += np.linalg.norm(s[i] - e[i - 1]) - np.hypot(*(e[i:] - e[i - 1]).T)
            best = int(np.argmax(gain))
            work += count - i
            if gain[best] > 1e-9:
                k = i + best + 1
                s[i:k], e[i:k] = e[i:k][::-1].copy(), s[i:k][::-1].copy()
                order[i:k] = order[i:k][::-1].copy()
                flipped[i:k] = ~flipped[i:k][::-1]
                hop[i : k - 1] = hop[i : k - 1][::-1].copy()
                for edge in (i - 1, k - 1):
                    if 0 <= edge < count - 1:
                        hop[edge] = np.linalg.norm(s[edge + 1] - e[edge])
                improved = True
            if work >= budget:
                break
    return order, flipped


def plot_order(paths: Paths, *, budget: int = 10_000_000) -> Paths:
    """The paths reordered, and some reversed, to shorten the pen-up travel between them.

    Nearest neighbour from the origin, trying both ends of every path, then 2-opt within
    ``budget`` pair evaluations (about a second on this project's reference machine).
    """
    if len(paths) < 2:
        return paths
    order, flipped = _nearest_neighbour(paths.starts, paths.ends)
    greedy = paths.take(order, flipped)
    order, flipped = _two_opt(greedy.starts, greedy.ends, budget)
    return greedy.take(order, flipped)
