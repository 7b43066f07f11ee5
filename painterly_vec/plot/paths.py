"""Pen paths packed like a brush layer, and the pen-up travel between them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..strokes.model import Layer
from ..strokes.packed import Packed


@dataclass(frozen=True)
class Travel:
    """Pen-up travel in the order as painted and as plotted (in source pixels from
    :func:`plot_groups`, in millimetres from :class:`~painterly_vec.export.outputs.Export`)."""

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

    ITEM_FIELDS = ("colors", "radii", "ids")

    @classmethod
    def empty(cls, splines: bool) -> Paths:
        """No paths."""
        return cls(np.zeros((0, 2)), np.zeros(1, np.int64), np.zeros((0, 3), np.uint8),
                   np.zeros(0), splines, np.zeros(0, np.int64))


def layer_paths(layer: Layer, index: np.ndarray | None = None, *, first_id: int = 0) -> Paths:
    """A layer's strokes (or those at ``index``) as spline paths; stroke i gets id
    ``first_id + i``."""
    full = Paths(layer.points, layer.offsets, layer.colors,
                 np.full(len(layer), layer.radius), splines=True,
                 ids=first_id + np.arange(len(layer), dtype=np.int64))
    return full if index is None else full.take(index)


def pen_up_travel(paths: Paths) -> float:
    """The pen-up distance of drawing the paths in order: end of one to start of the next."""
    if len(paths) < 2:
        return 0.0
    return float(np.linalg.norm(paths.starts[1:] - paths.ends[:-1], axis=1).sum())
