"""Polylines cut to where a test holds: to the page, or to what later strokes leave visible.

Each polyline is sampled at most ``step`` apart and kept in runs of consecutive points that
pass the test; every end of a run that the test cut is moved, by bisection on the segment
it lies on, to where the test changes (to 2^-24 of that segment), whatever the sampling. A
run of one point is dropped unless its path is a dot (a one-point path), kept or dropped whole.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..strokes.packed import offsets_from_lengths
from ..strokes.shape import disc_mask
from .paths import Paths

# keep(points (n x 2), path index (n,)) -> bool (n,)
Test = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _resample(paths: Paths, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Points at most ``step`` apart along each polyline (the original points among them),
    and the index of the path each belongs to."""
    lengths = paths.lengths
    owner = np.repeat(np.arange(len(paths)), lengths)
    if not len(owner):
        return paths.points, owner
    along = np.diff(paths.points, axis=0)  # each segment, to the next point
    gaps = np.linalg.norm(along, axis=1)
    within = owner[1:] == owner[:-1]
    pieces = np.where(within, np.maximum(1, np.ceil(gaps / step)), 1).astype(np.int64)
    # Point i is followed by pieces[i] - 1 points inside the segment to point i + 1.
    counts = np.append(pieces, 1)
    start = np.repeat(np.arange(len(owner)), counts)
    first = np.cumsum(counts) - counts  # where each point's own samples begin
    t = (np.arange(len(start)) - first.take(start)) / counts.take(start)
    along = np.concatenate([along, np.zeros((1, 2))])  # the last point stays where it is
    points = paths.points.take(start, axis=0) + t[:, None] * along.take(start, axis=0)
    return points, owner.take(start)


def _bisect(outside: np.ndarray, inside: np.ndarray, owner: np.ndarray, keep: Test,
            iterations: int = 24) -> np.ndarray:
    for _ in range(iterations):
        middle = (outside + inside) / 2
        kept = keep(middle, owner)
        inside = np.where(kept[:, None], middle, inside)
        outside = np.where(kept[:, None], outside, middle)
    return inside


def cut_polylines(paths: Paths, keep: Test, step: float) -> Paths:
    """The parts of each polyline where ``keep`` holds, as new paths in the same order (each
    keeping its path's colour, radius and id)."""
    if paths.splines:
        raise ValueError("cut_polylines takes polylines; flatten spline paths first")
    if not step > 0:
        raise ValueError(f"step = {step!r} must be positive")
    points, owner = _resample(paths, step)
    if not len(owner):
        return paths
    kept = keep(points, owner)
    same = owner[1:] == owner[:-1]
    start = kept & ~np.concatenate([[False], same & kept[:-1]])
    end = kept & ~np.concatenate([same & kept[1:], [False]])
    run = np.cumsum(start) - 1  # run number of every kept point
    # A run end that the test cut (not the path's own end) gets a point where it changes.
    cut_before = start & np.concatenate([[False], same])
    cut_after = end & np.concatenate([same, [False]])
    before = np.nonzero(cut_before)[0]
    after = np.nonzero(cut_after)[0]
    head = _bisect(points[before - 1], points[before], owner[before], keep)
    tail = _bisect(points[after + 1], points[after], owner[after], keep)
    index = np.nonzero(kept)[0]
    order_key = np.concatenate([index * 3 + 1, before * 3, after * 3 + 2])
    all_points = np.concatenate([points[index], head, tail])
    all_runs = np.concatenate([run[index], run[before], run[after]])
    order = np.argsort(order_key, kind="stable")
    all_points, all_runs = all_points[order], all_runs[order]
    run_owner = owner[start]
    sizes = np.bincount(all_runs, minlength=int(start.sum()))
    good = (sizes >= 2) | disc_mask(paths.lengths[run_owner])
    # A run of one sample on a longer path is a bit shorter than the step: drop it.
    point_good = good[all_runs]
    all_points, all_runs = all_points[point_good], all_runs[point_good]
    sizes, run_owner = sizes[good], run_owner[good]
    offsets = offsets_from_lengths(sizes)
    return Paths(all_points, offsets, paths.colors[run_owner], paths.radii[run_owner], False,
                 None if paths.ids is None else paths.ids[run_owner])


def inside_page(width: float, height: float, margin: float = 0.0) -> Test:
    """The test of lying on the page, 0..width x 0..height (source pixels), at least
    ``margin`` inside its edges."""
    def keep(points: np.ndarray, owner: np.ndarray) -> np.ndarray:
        x, y = points[:, 0], points[:, 1]
        return ((x >= margin) & (x <= width - margin) & (y >= margin)
                & (y <= height - margin))
    return keep


def join_along_edge(paths: Paths, width: float, height: float, gap: float | np.ndarray, *,
                    margin: float = 0.0) -> Paths:
    """Consecutive pieces of one stroke joined where both ends of the gap between them lie on
    the page's edge, less than ``gap`` (a number, or one per piece) apart: the pen then runs
    along the edge, inside the stroke, rather than lifting between every pass the edge cut."""
    if len(paths) < 2 or paths.ids is None:
        return paths
    ends, starts = paths.ends[:-1], paths.starts[1:]

    def on_edge(points: np.ndarray) -> np.ndarray:
        x, y = points[:, 0], points[:, 1]
        near = 1e-3  # source pixels; cut ends lie within 2^-24 of a segment of the edge
        return ((np.abs(x - margin) < near) | (np.abs(x - width + margin) < near)
                | (np.abs(y - margin) < near) | (np.abs(y - height + margin) < near))

    join = ((paths.ids[1:] == paths.ids[:-1]) & on_edge(ends) & on_edge(starts)
            & (np.linalg.norm(starts - ends, axis=1) < np.broadcast_to(gap, len(paths))[:-1]))
    first = np.concatenate([[True], ~join])  # pieces that begin a joined path
    offsets = np.append(paths.offsets[:-1][first], paths.offsets[-1])
    return Paths(paths.points, offsets, paths.colors[first], paths.radii[first], False,
                 paths.ids[first])
