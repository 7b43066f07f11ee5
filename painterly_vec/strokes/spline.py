"""Clamped uniform B-splines as exact cubic Bezier segments.

A stroke with n control points is the clamped uniform B-spline of degree min(3, n - 1) over
them: it starts at the first control point, ends at the last, and has n - 3 cubic pieces (one
quadratic or linear piece for n = 3 or 2, raised to a cubic).

Segment s of a cubic stroke depends on control points s .. s + 3 only, and its three Bezier
points (two handles and its end) are fixed combinations of them that depend only on how near
the segment is to the clamped ends: at most two segments from the start and three from the
end differ from the uniform middle. So there are eleven 3 x 4 blocks in all (nine cubic ones,
one each for n = 2 and 3), computed once in exact rational arithmetic, and a whole layer is
converted with a few vectorized operations: time and memory linear in its control points.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache
from typing import TYPE_CHECKING

import numpy as np

from .packed import offsets_from_lengths
from .shape import segment_counts

if TYPE_CHECKING:
    from .model import Layer

# Block ids: cubic segments 3 * min(s, 2) + min(k - s, 3) - 1 (k segments), then n = 2 and 3.
_LINEAR, _QUADRATIC = 9, 10


def clamped_knots(n_points: int) -> tuple[np.ndarray, int]:
    """The knot vector and degree of the clamped uniform B-spline over ``n_points`` points."""
    degree = min(3, n_points - 1)
    inner = np.arange(1, n_points - degree, dtype=float)
    end = float(n_points - degree)
    knots = np.concatenate([np.zeros(degree + 1), inner, np.full(degree + 1, end)])
    return knots, degree


def _blossom(u: list[Fraction], xs: tuple[Fraction, Fraction, Fraction]) -> list[Fraction]:
    """Weights of control points 0..3 in the blossom f(xs) of a cubic on [u[3], u[4]].

    ``u`` holds the seven local knots u[0..6] (u[0] unused) around the segment; de Boor's
    triangle with a different parameter at each level gives the blossom.
    """
    rows = [[Fraction(int(i == j)) for j in range(4)] for i in range(4)]
    for r, x in enumerate(xs, start=1):
        for j in range(3, r - 1, -1):
            alpha = (x - u[j]) / (u[j + 4 - r] - u[j])
            rows[j] = [(1 - alpha) * a + alpha * b for a, b in zip(rows[j - 1], rows[j],
                                                                    strict=True)]
    return rows[3]


@cache
def _blocks() -> np.ndarray:
    """The (11, 3, 4) weights of each block's handles and end on its four control points."""
    blocks = np.zeros((11, 3, 4))
    for before in range(3):  # min(s, 2)
        for after in range(1, 4):  # min(k - s, 3)
            # Knots t[s + m] - s for m = 0..6, clamped at the start and the end.
            u = [Fraction(min(max(m - 3, -before), after)) for m in range(7)]
            a, b = u[3], u[4]
            points = [_blossom(u, xs) for xs in ((a, a, b), (a, b, b), (b, b, b))]
            blocks[3 * before + after - 1] = np.array(points, dtype=float)
    third = 1 / 3
    blocks[_LINEAR, :, :2] = [[1 - third, third], [third, 1 - third], [0.0, 1.0]]
    blocks[_QUADRATIC, :, :3] = [[third, 1 - third, 0.0], [0.0, 1 - third, third],
                                 [0.0, 0.0, 1.0]]
    blocks.setflags(write=False)
    return blocks


def bezier_blocks() -> np.ndarray:
    """The (11, 3, 4) weights of every segment kind's handles and end on its four control
    points (read-only): cubic segments 3 min(s, 2) + min(k - s, 3) - 1 of k, then a stroke
    of two points and of three. The raster core makes its Beziers with them."""
    return _blocks()


def packed_beziers(points: np.ndarray, offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bezier points of packed strokes: stroke i's control points ``points[offsets[i]:
    offsets[i + 1]]`` become rows ``out[starts[i]:starts[i + 1]]`` of ``(out, starts)``.

    A stroke of k segments has 3 k + 1 rows (its start, then each segment's two handles and
    end); a one-point stroke keeps its one point.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    offsets = np.asarray(offsets, dtype=np.int64)
    lengths = np.diff(offsets)
    k = segment_counts(lengths)
    starts = offsets_from_lengths(3 * k + 1)
    out = np.empty((int(starts[-1]), 2))
    out[starts[:-1]] = points[offsets[:-1]]
    total = int(k.sum())
    if not total:
        return out, starts
    stroke = np.repeat(np.arange(len(lengths)), k)
    first_segment = np.cumsum(k) - k
    s = np.arange(total) - first_segment[stroke]
    n, ks = lengths[stroke], k[stroke]
    block = np.where(n == 2, _LINEAR, np.where(n == 3, _QUADRATIC,
                                               3 * np.minimum(s, 2) + np.minimum(ks - s, 3) - 1))
    base = offsets[stroke] + s
    last = offsets[stroke] + n - 1
    rows = starts[stroke] + 1 + 3 * s
    # Block by block, so that its weights are scalars: half the time of gathering each
    # segment's weights, and the same sums in the same order, so the same bits.
    for b, weights in enumerate(_blocks()):
        chosen = np.flatnonzero(block == b)
        if not len(chosen):
            continue
        # Short strokes weigh the columns past their end by zero; clip to stay in the stroke.
        end = last[chosen]
        control = [points[np.minimum(base[chosen] + q, end)] for q in range(4)]
        for r in range(3):
            value = weights[r, 0] * control[0]
            for q in range(1, 4):
                value = value + weights[r, q] * control[q]
            out[rows[chosen] + r] = value
    return out, starts


@cache
def handle_solvers() -> np.ndarray:
    """The (9, 2, 2) matrices that take a cubic segment's two handles back to the two control
    points they weigh, by block (``3 min(s, 2) + min(k - s, 3) - 1`` for segment s of k):
    the handles of segment s depend on control points s + 1 and s + 2 only."""
    solvers = np.linalg.inv(_blocks()[:_LINEAR, :2, 1:3])
    solvers.setflags(write=False)
    return solvers


def bezier_matrix(n_points: int) -> np.ndarray:
    """The (3 k + 1) x n matrix mapping n control points to the points of k cubic Beziers.

    Row 0 is the start point; rows 3 i + 1 .. 3 i + 3 are segment i's two handles and its end.
    Dense, so for small n (documentation and checks); conversions use :func:`packed_beziers`.
    """
    if n_points < 2:
        raise ValueError("a spline needs at least two control points")
    eye = np.eye(n_points)
    columns = [packed_beziers(eye[:, j].repeat(2), np.array([0, n_points]))[0][:, 0]
               for j in range(n_points)]
    return np.stack(columns, axis=1)


def to_beziers(points: np.ndarray) -> np.ndarray:
    """Bezier points, shape (m, 3 k + 1, 2), for m strokes of n control points, shape (m, n, 2)."""
    points = np.asarray(points, dtype=float)
    m, n = points.shape[:2]
    out, _ = packed_beziers(points.reshape(-1, 2), np.arange(m + 1, dtype=np.int64) * n)
    return out.reshape(m, -1, 2)


def sample_beziers(beziers: np.ndarray, samples: int) -> np.ndarray:
    """Points along Bezier chains: m x (3 k + 1) x 2 -> m x (k samples + 1) x 2, ``samples``
    evenly spaced parameters per segment from its start, then the chain's end."""
    t = np.linspace(0.0, 1.0, samples, endpoint=False)
    basis = np.stack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3], axis=1)
    k = (beziers.shape[1] - 1) // 3
    segments = beziers[:, 3 * np.arange(k)[:, None] + np.arange(4)]  # m x k x 4 x 2
    along = np.einsum("tc,mkcd->mktd", basis, segments).reshape(len(beziers), -1, 2)
    return np.concatenate([along, beziers[:, -1:]], axis=1)


def layer_beziers(layer: Layer, start: int = 0,
                  stop: int | None = None) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Strokes ``start:stop`` of a layer by control-point count: {n: (indices, Beziers)}.

    Indices count from ``start``; one-point strokes map to their single point (m x 1 x 2).
    """
    stop = len(layer) if stop is None else min(stop, len(layer))
    offsets = layer.offsets[start : stop + 1]
    out, starts = packed_beziers(layer.points[offsets[0] : offsets[-1]], offsets - offsets[0])
    lengths = np.diff(offsets)
    groups = {}
    for n in np.unique(lengths):
        index = np.nonzero(lengths == n)[0]
        width = int(starts[index[0] + 1] - starts[index[0]])
        rows = starts[index][:, None] + np.arange(width)[None, :]
        groups[int(n)] = (index, out[rows])
    return groups
