"""What a stroke's shape is: a disc or a curve, and how many Bezier segments it draws.

A stroke is the control points of a clamped uniform B-spline (:mod:`.spline`) drawn at the
brush radius R with round caps. A stroke of one control point has no curve: it is a disc of
radius R (the SVG's ``<circle>``, cairo's arc, a plotter's dot, a fill's rings); two or more
points are a curve of :func:`segment_counts` cubic Bezier segments. Writers, counters and
tracers ask this module which a stroke is, one vectorized test for a whole layer.

A style chooses how its strokes are traced, :class:`StrokeShape` (its ``stroke`` key).
"""

from __future__ import annotations

from enum import StrEnum

import numpy as np
from numpy.typing import ArrayLike

DISC_POINTS = 1  # the control points of a disc


class StrokeShape(StrEnum):
    """A style's ``stroke``: what :mod:`.trace` makes of each start point. A ``str`` equal to
    its TOML text ("spline", "circle", "line"), so a style file reads and writes as before."""

    SPLINE = "spline"  # curves along the isocontours, control points R apart (the paper's)
    CIRCLE = "circle"  # discs: each stroke its start point alone
    LINE = "line"  # straight strokes 4 R long centred on the start; a disc where it is flat

    @property
    def spacing(self) -> float:
        """How far apart consecutive control points are traced, in brush radii (a line's two
        ends; a disc has none, and takes a curve's)."""
        return 4.0 if self is StrokeShape.LINE else 1.0


STROKE_SHAPES = tuple(shape.value for shape in StrokeShape)


def is_disc(n_points: int) -> bool:
    """Whether a stroke of ``n_points`` control points is a disc."""
    return n_points == DISC_POINTS


def disc_mask(lengths: ArrayLike) -> np.ndarray:
    """Which strokes of these control-point counts are discs (booleans, one per stroke)."""
    return np.asarray(lengths) == DISC_POINTS


def disc_offsets(count: int) -> np.ndarray:
    """The offsets of ``count`` discs packed one after the other: 0, 1, .. count."""
    return np.arange(count + 1, dtype=np.int64) * DISC_POINTS


def segment_count(n_points: int) -> int:
    """How many cubic Bezier segments a stroke of ``n_points`` control points becomes: a disc
    none, two or three points one (a line or a quadratic, raised), n > 3 points n - 3."""
    return max(n_points - 3, 1) if n_points > DISC_POINTS else 0


def segment_counts(lengths: ArrayLike) -> np.ndarray:
    """:func:`segment_count` of each control-point count in an integer array."""
    lengths = np.asarray(lengths, dtype=np.int64)
    return np.where(lengths > DISC_POINTS, np.maximum(lengths - 3, 1), 0)
