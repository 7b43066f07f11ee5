"""Spline paths as polylines: points along their Bezier chains, as the pen runs them."""

from __future__ import annotations

import numpy as np

from ..strokes.packed import offsets_from_lengths
from ..strokes.shape import is_disc
from ..strokes.spline import sample_beziers, to_beziers
from .paths import Paths


def to_polylines(paths: Paths, *, samples: int = 8) -> Paths:
    """Spline paths as polylines of ``samples`` points per Bezier segment (one-point paths
    stay single points: dots). Polylines are returned as they are."""
    if not paths.splines:
        return paths
    lengths = paths.lengths
    blocks, where = [], []
    for n in np.unique(lengths).tolist():
        index = np.nonzero(lengths == n)[0]
        rows = paths.offsets[index][:, None] + np.arange(n)[None, :]
        control = paths.points[rows]
        blocks.append(control if is_disc(n) else sample_beziers(to_beziers(control), samples))
        where.append(index)
    sizes = np.zeros(len(paths), np.int64)
    for index, block in zip(where, blocks, strict=True):
        sizes[index] = block.shape[1]
    offsets = offsets_from_lengths(sizes)
    points = np.zeros((int(offsets[-1]), 2))
    for index, block in zip(where, blocks, strict=True):
        rows = offsets[index][:, None] + np.arange(block.shape[1])[None, :]
        points[rows] = block
    return Paths(points, offsets, paths.colors, paths.radii, False, paths.ids)


def pen_down_lengths(paths: Paths, *, samples: int = 8) -> np.ndarray:
    """The length of each path as the pen draws it (splines measured along their curves)."""
    lines = to_polylines(paths, samples=samples) if paths.splines else paths
    steps = np.linalg.norm(np.diff(lines.points, axis=0), axis=1)
    # Steps from one path's end to the next path's start are pen-up moves, not ink.
    steps[lines.offsets[1:-1] - 1] = 0.0
    totals = np.zeros(len(lines))
    if len(steps):
        owner = np.repeat(np.arange(len(lines)), lines.lengths)[:-1]
        np.add.at(totals, owner, steps)
    return totals
