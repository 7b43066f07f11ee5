"""Spline paths as polylines: points along their Bezier chains, as the pen runs them."""

from __future__ import annotations

import numpy as np

from ..packed import offsets_from_lengths
from ..spline import to_beziers
from .paths import Paths


def bezier_points(beziers: np.ndarray, samples: int) -> np.ndarray:
    """Points along each Bezier chain (m x (3 k + 1) x 2) -> m x (k samples + 1) x 2."""
    t = np.linspace(0.0, 1.0, samples, endpoint=False)
    basis = np.stack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3], axis=1)
    k = (beziers.shape[1] - 1) // 3
    segments = beziers[:, 3 * np.arange(k)[:, None] + np.arange(4)]  # m x k x 4 x 2
    along = np.einsum("tc,mkcd->mktd", basis, segments).reshape(len(beziers), -1, 2)
    return np.concatenate([along, beziers[:, -1:]], axis=1)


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
        blocks.append(control if n == 1 else bezier_points(to_beziers(control), samples))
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
