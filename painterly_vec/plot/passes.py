"""Fill passes: a brush stroke as parallel passes of a narrower pen."""

from __future__ import annotations

import numpy as np

from ..packed import offsets_from_lengths
from ..shape import is_disc
from ..spline import sample_beziers, to_beziers
from .paths import Paths


def fill_passes(paths: Paths, pen_width: float, *, samples: int = 4) -> Paths:
    """Each spline path as one polyline of parallel passes that fills its brush stroke.

    A stroke of radius R needs ceil(2 R / w) passes of a pen of width w, spread so the outer
    passes' edges lie on the stroke's edges; each pass runs past the ends as far as the round
    cap reaches at its offset, and passes alternate direction so the pen goes down once per
    stroke. A one-point stroke (a disc) becomes concentric circles joined inwards.
    """
    if not paths.splines:
        raise ValueError("fill_passes takes brush strokes (spline paths), not polylines")
    if not pen_width > 0:
        raise ValueError(f"pen_width = {pen_width!r} must be positive")
    parts, where = [], []
    lengths = paths.lengths
    for radius in np.unique(paths.radii):
        for n in np.unique(lengths[paths.radii == radius]):
            index = np.nonzero((paths.radii == radius) & (lengths == n))[0]
            rows = paths.offsets[index][:, None] + np.arange(n)[None, :]
            control = paths.points[rows]
            if is_disc(n):
                points = _disc_passes(control[:, 0], float(radius), pen_width)
            else:
                points = _curve_passes(to_beziers(control), float(radius), pen_width, samples)
            parts.append(points)
            where.append(index)
    index = np.concatenate(where) if where else np.zeros(0, np.int64)
    sizes = np.zeros(len(paths), np.int64)
    sizes[index] = np.concatenate([np.full(len(p), p.shape[1]) for p in parts]) if parts else []
    offsets = offsets_from_lengths(sizes)
    points = np.zeros((offsets[-1], 2))
    for idx, block in zip(where, parts, strict=True):
        rows = offsets[idx][:, None] + np.arange(block.shape[1])[None, :]
        points[rows] = block
    return Paths(points, offsets, paths.colors, paths.radii, splines=False, ids=paths.ids)


def _curve_passes(beziers: np.ndarray, radius: float, width: float, samples: int) -> np.ndarray:
    line = sample_beziers(beziers, samples)
    tangent = np.gradient(line, axis=1)
    tangent /= np.maximum(np.linalg.norm(tangent, axis=2, keepdims=True), 1e-9)
    normal = np.stack([-tangent[..., 1], tangent[..., 0]], axis=2)
    count = max(1, int(np.ceil(2 * radius / width - 1e-9)))
    reach = max(radius - width / 2, 0.0)
    offsets = np.linspace(-reach, reach, count) if count > 1 else np.zeros(1)
    runs = []
    for j, d in enumerate(offsets):
        cap = max(np.sqrt(max(radius**2 - d**2, 0.0)) - width / 2, 0.0)
        body = line + d * normal
        head = body[:, :1] - cap * tangent[:, :1]
        tail = body[:, -1:] + cap * tangent[:, -1:]
        run = np.concatenate([head, body, tail], axis=1)
        runs.append(run if j % 2 == 0 else run[:, ::-1])
    return np.concatenate(runs, axis=1)


def _disc_passes(centres: np.ndarray, radius: float, width: float) -> np.ndarray:
    reach = max(radius - width / 2, 0.0)
    rings = int(np.ceil(reach / width - 1e-9)) if reach > 0 else 0
    angle = np.linspace(0.0, 2 * np.pi, 25)
    circle = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    radii = np.linspace(reach, 0.0, rings + 1)[:-1]
    ring_points = np.concatenate([(radii[:, None, None] * circle[None]).reshape(-1, 2),
                                  np.zeros((1, 2))])
    return centres[:, None, :] + ring_points[None]
