"""Clamped uniform B-splines as exact cubic Bezier segments.

A stroke with n control points is the clamped uniform B-spline of degree min(3, n - 1) over
them: it starts at the first control point, ends at the last, and has n - 3 cubic pieces (one
quadratic or linear piece for n = 3 or 2, raised to a cubic). The conversion is linear in the
control points, so each point count has one matrix, applied to a whole layer at once.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .model import Layer


def segment_count(n_points: int) -> int:
    """How many cubic Bezier segments a stroke of ``n_points`` control points becomes."""
    return max(n_points - 3, 1) if n_points > 1 else 0


def _basis(knots: np.ndarray, degree: int, n: int, u: np.ndarray) -> np.ndarray:
    """Cox-de Boor: the n B-spline basis functions at parameters u (u inside the knot range)."""
    last = len(knots) - 2
    span = np.clip(np.searchsorted(knots, u, side="right") - 1, 0, last)
    # Degree 0, then raise; the final knot interval is closed on the right.
    span = np.where(u >= knots[-1], np.searchsorted(knots, knots[-1]) - 1, span)
    values = np.zeros((len(u), len(knots) - 1))
    values[np.arange(len(u)), span] = 1.0
    for d in range(1, degree + 1):
        nxt = np.zeros((len(u), len(knots) - 1 - d))
        for i in range(len(knots) - 1 - d):
            left_den = knots[i + d] - knots[i]
            right_den = knots[i + d + 1] - knots[i + 1]
            if left_den > 0:
                nxt[:, i] += (u - knots[i]) / left_den * values[:, i]
            if right_den > 0:
                nxt[:, i] += (knots[i + d + 1] - u) / right_den * values[:, i + 1]
        values = nxt
    return values[:, :n]


def clamped_knots(n_points: int) -> tuple[np.ndarray, int]:
    """The knot vector and degree of the clamped uniform B-spline over ``n_points`` points."""
    degree = min(3, n_points - 1)
    inner = np.arange(1, n_points - degree, dtype=float)
    end = float(n_points - degree)
    knots = np.concatenate([np.zeros(degree + 1), inner, np.full(degree + 1, end)])
    return knots, degree


@cache
def bezier_matrix(n_points: int) -> np.ndarray:
    """The (3 k + 1) x n matrix mapping n control points to the points of k cubic Beziers.

    Row 0 is the start point; rows 3 i + 1 .. 3 i + 3 are segment i's two handles and its end.
    """
    if n_points < 2:
        raise ValueError("a spline needs at least two control points")
    knots, degree = clamped_knots(n_points)
    count = segment_count(n_points)
    # Bezier points of a cubic on [a, b] from its values at four parameters: B = W^-1 P.
    s = np.array([0.0, 1 / 3, 2 / 3, 1.0])
    bernstein = np.stack([(1 - s) ** 3, 3 * s * (1 - s) ** 2, 3 * s**2 * (1 - s), s**3], axis=1)
    to_bezier = np.linalg.inv(bernstein)
    rows = [np.eye(n_points)[:1]]
    for seg in range(count):
        u = seg + s * 1.0
        values = _basis(knots, degree, n_points, u)
        rows.append((to_bezier @ values)[1:])
    matrix = np.concatenate(rows)
    matrix[np.abs(matrix) < 1e-14] = 0.0
    matrix.setflags(write=False)
    return matrix


def to_beziers(points: np.ndarray) -> np.ndarray:
    """Bezier points, shape (m, 3 k + 1, 2), for m strokes of n control points, shape (m, n, 2)."""
    points = np.asarray(points, dtype=float)
    return np.matmul(bezier_matrix(points.shape[1]), points)


def evaluate_bezier(bezier: np.ndarray, samples_per_segment: int = 16) -> np.ndarray:
    """Points along a stroke's Bezier chain (3 k + 1, 2), for drawing and tests."""
    s = np.linspace(0.0, 1.0, samples_per_segment + 1)[:, None]
    out = []
    for i in range(0, len(bezier) - 1, 3):
        p0, p1, p2, p3 = bezier[i : i + 4]
        out.append((1 - s) ** 3 * p0 + 3 * s * (1 - s) ** 2 * p1 + 3 * s**2 * (1 - s) * p2
                   + s**3 * p3)
    return np.concatenate(out)


def layer_beziers(layer: Layer, start: int = 0,
                  stop: int | None = None) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Strokes ``start:stop`` of a layer by control-point count: {n: (indices, Beziers)}.

    Indices count from ``start``; one-point strokes map to their single point (m x 1 x 2).
    """
    lengths = layer.lengths[start:stop]
    offsets = layer.offsets[start:]
    groups = {}
    for n in np.unique(lengths):
        index = np.nonzero(lengths == n)[0]
        rows = offsets[index][:, None] + np.arange(n)[None, :]
        points = layer.points[rows]
        groups[int(n)] = (index, points if n == 1 else to_beziers(points))
    return groups
