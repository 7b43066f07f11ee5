"""Pen paths packed like a brush layer, and the pen-up travel between them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import Layer
from ..packed import Packed, gather, join


@dataclass(frozen=True)
class Travel:
    """Pen-up travel in the order as painted and as plotted (in source pixels from
    :func:`plot_groups`, in millimetres from :class:`~painterly_vec.export.Export`)."""

    before: float
    after: float


@dataclass(frozen=True, eq=False)
class Paths(Packed):
    """Pen paths packed like a layer: path i is ``points[offsets[i]:offsets[i + 1]]``.

    ``splines`` tells whether the points are B-spline control points (written as Beziers) or
    a polyline; ``radii`` is each path's brush radius, ``colors`` its colour and ``ids`` the
    number of the painting's stroke it draws (strokes counted in painting order), which stays
    with every piece a stroke is cut into.
    """

    points: np.ndarray
    offsets: np.ndarray
    colors: np.ndarray
    radii: np.ndarray
    splines: bool
    ids: np.ndarray | None = None

    @classmethod
    def concatenate(cls, parts: list[Paths], splines: bool) -> Paths:
        if not parts:
            return cls(np.zeros((0, 2)), np.zeros(1, np.int64), np.zeros((0, 3), np.uint8),
                       np.zeros(0), splines, np.zeros(0, np.int64))
        ids = (None if any(p.ids is None for p in parts)
               else np.concatenate([p.ids for p in parts]))
        points, offsets = join(parts)
        return cls(points=points, offsets=offsets,
                   colors=np.concatenate([p.colors for p in parts]),
                   radii=np.concatenate([p.radii for p in parts]), splines=splines, ids=ids)

    def select(self, order: np.ndarray, flipped: np.ndarray | None = None) -> Paths:
        """The paths ``order`` names, in that order, those with ``flipped`` set reversed.

        Reversing the control points of a clamped uniform B-spline gives the same curve run
        backwards, so splines and polylines reverse alike.
        """
        order = np.asarray(order, dtype=np.int64)
        rows, offsets = gather(self.offsets, order, reverse=flipped)
        return Paths(self.points[rows], offsets, self.colors[order],
                     self.radii[order], self.splines,
                     None if self.ids is None else self.ids[order])


def layer_paths(layer: Layer, index: np.ndarray | None = None, *, first_id: int = 0) -> Paths:
    """A layer's strokes (or those at ``index``) as spline paths; stroke i gets id
    ``first_id + i``."""
    full = Paths(layer.points, layer.offsets, layer.colors,
                 np.full(len(layer), layer.radius), splines=True,
                 ids=first_id + np.arange(len(layer), dtype=np.int64))
    return full if index is None else full.select(index)


def pen_up_travel(paths: Paths) -> float:
    """The pen-up distance of drawing the paths in order: end of one to start of the next."""
    if len(paths) < 2:
        return 0.0
    return float(np.linalg.norm(paths.starts[1:] - paths.ends[:-1], axis=1).sum())
