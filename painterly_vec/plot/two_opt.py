"""2-opt on an open route of oriented paths, in rounds of many moves at once.

Reversing positions i..j runs those paths backwards in reverse order, which changes only the
two pen-up moves at the segment's ends: e(i - 1) -> s(i) and e(j) -> s(j + 1) become
e(i - 1) -> e(j) and s(i) -> s(j + 1). A move is tried when its new moves join path ends that
are among each other's nearest, :data:`MIN_NEIGHBOURS` or more (the usual candidate lists of
2-opt: a long new move rarely gains). Each round measures such moves on the same route (after
the first, only those that may have changed), then makes at once the gaining moves that lie
apart or one inside another, greatest gain first (their gains then add up, made innermost
first); rounds go on until none gains. Every step is a whole-array operation but the choice
of the moves to make together.
"""

from __future__ import annotations

import bisect

import numpy as np

from .near import nearest

MIN_GAIN = 1e-9
# Nearest path ends a new move may join: at least MIN_NEIGHBOURS, more on short routes (all
# of them on the shortest), so that a round measures about PAIRS_PER_ROUND moves.
MIN_NEIGHBOURS = 8
PAIRS_PER_ROUND = 40_000


def _neighbours(starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of path ends (2 p: path p's start, 2 p + 1 its end), each with one of its nearest,
    both of other paths."""
    points = np.stack([starts, ends], axis=1).reshape(-1, 2)
    k = max(MIN_NEIGHBOURS, PAIRS_PER_ROUND // len(points)) + 2
    _, near, _ = nearest(points, k)
    k = near.shape[1]
    first = np.repeat(np.arange(len(points)), k)
    second = near.reshape(-1)
    # Each pair once (one may be among the other's nearest and not the other way round).
    pair = np.unique(np.minimum(first, second) * len(points) + np.maximum(first, second))
    first, second = np.divmod(pair, len(points))
    other = first // 2 != second // 2
    return first[other], second[other]


def _moves(first: np.ndarray, second: np.ndarray, order: np.ndarray,
           flipped: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The moves (i, j) whose new moves would join the pairs of path ends (from
    :func:`_neighbours`) on today's route, and the pairs (their places) that make one."""
    count = len(order)
    place, turned = np.empty(count, np.int64), np.empty(count, bool)
    place[order], turned[order] = np.arange(count), flipped
    path_a, path_b = first >> 1, second >> 1
    at_a, at_b = place.take(path_a), place.take(path_b)
    # Is the end the one the pen leaves its path at (e), or the one it comes to (s)?
    leaves = (first & 1).astype(bool) != turned.take(path_a)
    same = np.flatnonzero(leaves == ((second & 1).astype(bool) != turned.take(path_b)))
    low, high = np.minimum(at_a, at_b).take(same), np.maximum(at_a, at_b).take(same)
    leaves = leaves.take(same)
    # e(low) -> e(high) reverses low + 1..high; s(low) -> s(high) reverses low..high - 1.
    return low + leaves, high - 1 + leaves, same


def _distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|points[a] - points[b]| for points given as their x and y rows."""
    dx = points[0].take(a) - points[0].take(b)
    dy = points[1].take(a) - points[1].take(b)
    return np.sqrt(dx * dx + dy * dy)


def _gains(s: np.ndarray, e: np.ndarray, hop: np.ndarray, i: np.ndarray,
           j: np.ndarray) -> np.ndarray:
    """The pen-up travel that reversing i..j saves, for each move (``s``, ``e``: x and y
    rows of the starts and ends by position)."""
    last = len(hop) - 1
    after, before = np.minimum(j + 1, last), np.maximum(i - 1, 0)
    gain = np.where(j < last, hop.take(j) - _distance(s, after, i), 0.0)
    return np.where(i > 0, gain + (hop.take(before) - _distance(e, j, before)), gain)


def _independent(gain: np.ndarray, i: np.ndarray, j: np.ndarray) -> list[tuple[int, int]]:
    """The gaining moves taken greatest gain first (then least i, least j), each kept if none
    of the pen-up moves a kept one changes (at i - 1 and j) lies from its i - 1 to its j: kept
    moves are then apart or one inside another, and their gains add up when made innermost
    first. Returned innermost (shortest) first."""
    good = np.flatnonzero(gain > MIN_GAIN)
    good = good[np.lexsort((j[good], i[good], -gain[good]))]
    changed: list[int] = []  # the pen-up moves the kept moves change, in order
    kept = []
    for first, last in zip(i[good].tolist(), j[good].tolist(), strict=True):
        at = bisect.bisect_left(changed, first - 1)
        if at < len(changed) and changed[at] <= last:
            continue
        changed[at:at] = [first - 1, last]
        kept.append((last - first, first, last))
    return [(first, last) for _, first, last in sorted(kept)]


def two_opt(starts: np.ndarray, ends: np.ndarray, budget: int) -> tuple[np.ndarray, np.ndarray]:
    """The order of the paths (and which run backwards) after 2-opt on their route.

    ``budget`` caps the moves measured (all rounds together): a deterministic stand-in for a
    time limit, so that the same input gives the same order.
    """
    count = len(starts)
    order, flipped = np.arange(count), np.zeros(count, bool)
    if count < 3:
        return order, flipped
    first, second = _neighbours(starts, ends)
    # Only the pairs whose move may have changed are measured again: those that gained last
    # round, and those with an end on a path at or beside a span reversed since.
    measure = np.arange(len(first))
    s, e = starts.copy(), ends.copy()
    work = 0
    while work < budget and len(measure):
        # hop[k]: the pen-up move after position k (none after the last).
        hop = np.append(np.hypot(*(s[1:] - e[:-1]).T), 0.0)
        i, j, made = _moves(first.take(measure), second.take(measure), order, flipped)
        work += len(i)
        gain = _gains(s.T.copy(), e.T.copy(), hop, i, j)
        moves = _independent(gain, i, j)
        if not moves:
            break
        take = np.arange(count)  # position p takes the path at position take[p]
        turn = np.zeros(count, bool)
        changed = np.zeros(count + 1, np.int64)
        for a, b in moves:  # innermost first: a move inside another is reversed with it
            take[a : b + 1] = take[a : b + 1][::-1]
            turn[a : b + 1] = ~turn[a : b + 1][::-1]
            changed[max(a - 1, 0)] += 1
            changed[min(b + 2, count)] -= 1
        touched = np.zeros(count, bool)
        touched[order[np.cumsum(changed[:-1]) > 0]] = True  # the paths, by number
        s, e = np.where(turn[:, None], e[take], s[take]), np.where(turn[:, None], s[take], e[take])
        order, flipped = order[take], flipped[take] ^ turn
        again = touched.take(first >> 1) | touched.take(second >> 1)
        again[measure.take(made.compress(gain > MIN_GAIN))] = True
        measure = np.flatnonzero(again)
    return order, flipped
