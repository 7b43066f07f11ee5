"""Fill passes: a brush stroke as parallel passes of a narrower pen, and how many points they
take, counted before any is made (a very thin pen would need gigabytes)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..base.limits import check_fill_passes
from ..strokes.packed import offsets_from_lengths
from ..strokes.shape import disc_mask, is_disc, segment_counts
from ..strokes.spline import sample_beziers, to_beziers
from .paths import Paths

RING_POINTS = 25  # around each ring of a disc's passes, the first point repeated last


def fill_pass_counts(radii: ArrayLike, pen_width: float) -> np.ndarray:
    """ceil(2 R / w) passes of a pen of width w for each brush radius R (capped far above any
    limit, so that a pen of width 1e-300 still gives a number)."""
    passes = np.ceil(2 * np.asarray(radii, dtype=np.float64) / pen_width - 1e-9)
    return np.clip(np.nan_to_num(passes, posinf=2.0**62), 1, 2.0**62)


def disc_ring_counts(radii: ArrayLike, pen_width: float) -> np.ndarray:
    """The rings that fill a disc of each radius: a pen width apart, inwards from where the
    pen's edge runs along the disc's (none when the pen covers the disc)."""
    reach = np.maximum(np.asarray(radii, dtype=np.float64) - pen_width / 2, 0.0)
    return np.where(reach > 0, np.ceil(reach / pen_width - 1e-9), 0)


def fill_point_count(radii: ArrayLike, lengths: ArrayLike, pen_width: float,
                     samples: int = 4) -> int:
    """How many points :func:`fill_passes` makes for paths of these radii and control-point
    counts, with ``limits.check_fill_passes`` applied to each radius; counted, not made."""
    radii = np.asarray(radii, dtype=np.float64)
    lengths = np.asarray(lengths, dtype=np.int64)
    if not pen_width > 0 or not len(radii):
        return 0
    passes = fill_pass_counts(radii, pen_width)
    widest = int(np.argmax(passes))
    check_fill_passes(int(passes[widest]), float(radii[widest]))
    # A curve: each pass runs along samples points per segment plus the end, and two caps.
    curves = passes * (samples * segment_counts(lengths) + 3)
    # A disc: its rings, joined inwards to its centre.
    discs = RING_POINTS * disc_ring_counts(radii, pen_width) + 1
    return int(np.where(disc_mask(lengths), discs, curves).sum())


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
    count = int(fill_pass_counts(radius, width))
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
    rings = int(disc_ring_counts(radius, width))
    angle = np.linspace(0.0, 2 * np.pi, RING_POINTS)
    circle = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    radii = np.linspace(reach, 0.0, rings + 1)[:-1]
    ring_points = np.concatenate([(radii[:, None, None] * circle[None]).reshape(-1, 2),
                                  np.zeros((1, 2))])
    return centres[:, None, :] + ring_points[None]
