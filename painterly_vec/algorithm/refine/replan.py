"""The strokes refining frees spent again where the painting is farthest from the photo.

The freed strokes are shared among the layers as their shown strokes are (largest
remainders), so that each layer keeps its part of the painting. A layer's new strokes start
in the cells of its own grid (the planner's) whose error is largest, counting only the
pixels where that layer is on top or nothing is (a stroke added to a layer is drawn over it,
under the layers after it, and started over a larger brush's it would hide that one), at
the cell's pixel of largest error; they are traced as the
planner traces them, against that layer's reference and the canvas as it is, and drawn last
in their layer.
"""

from __future__ import annotations

import numpy as np

from ...style import Style
from ..planner import Grid
from ..reference import Reference, distance, to_features
from ..trace import trace_strokes
from .colors import Shown
from .strokes import Strokes


def shares(free: int, shown_counts: list[int]) -> list[int]:
    """``free`` strokes split in proportion to ``shown_counts`` by largest remainders (ties to
    the earlier layer).

    Examples
    --------
    >>> shares(10, [1, 1, 2])
    [3, 2, 5]
    """
    total = sum(shown_counts)
    if free <= 0 or total == 0:
        return [0] * len(shown_counts)
    exact = [free * count / total for count in shown_counts]
    parts = [int(value) for value in exact]
    order = sorted(range(len(exact)), key=lambda i: (-(exact[i] - parts[i]), i))
    for i in order[: free - sum(parts)]:
        parts[i] += 1
    return parts


def cell_starts(error: np.ndarray, eligible: np.ndarray, step: int,
                count: int) -> np.ndarray:
    """Up to ``count`` start points (x, y at pixel centres): in the ``step``-pixel cells of
    largest summed ``error`` over the ``eligible`` pixels, each at its largest such pixel."""
    grid = Grid.for_layer(error.shape, step, 1.0)
    cells = grid.cells(np.where(eligible, error, 0))
    sums = cells.sum(axis=(1, 3)).ravel()
    order = np.argsort(-sums, kind="stable")[:count]
    order = order[sums[order] > 0]
    rows, cols = np.divmod(order, grid.cols)
    chosen = cells[rows, :, cols, :].reshape(len(order), step * step)
    best = np.argmax(chosen, axis=-1)
    y = rows * grid.step - grid.offset + best // step
    x = cols * grid.step - grid.offset + best % step
    return np.column_stack([x + 0.5, y + 0.5]).astype(np.float64)


def difference(render: np.ndarray, reference: Reference, style: Style) -> np.ndarray:
    """|reference - canvas| per pixel of the working image, which the tracer stops on."""
    return distance(to_features(render.astype(np.float32), style.distance), reference.features)


def traced(strokes: Strokes, layer: int, starts: np.ndarray, reference: Reference,
           stops: np.ndarray, style: Style) -> tuple[np.ndarray, np.ndarray]:
    """Strokes of ``layer`` traced from ``starts`` (working pixels) as the planner traces
    them, against ``stops`` (:func:`difference`): their points in source pixels, and
    offsets."""
    points, offsets = trace_strokes(starts, reference, stops, strokes.device_radius(layer),
                                    style)
    return strokes.to_source(points), offsets


def replan(strokes: Strokes, free: int, seen: Shown, error: np.ndarray, render: np.ndarray,
           references: list[Reference], style: Style) -> int:
    """Add up to ``free`` strokes (the module's docstring says where); how many were added.
    ``references`` are the layers' references on the working image, ``render`` and
    ``error`` (per pixel) the working image and its squared error as they are now."""
    shown_counts = [int((counts > 0).sum()) for counts in seen.pixels]
    added = 0
    for number, (quota, reference) in enumerate(zip(shares(free, shown_counts), references,
                                                    strict=True)):
        if not quota:
            continue
        step = max(1, round(style.grid * strokes.device_radius(number)))
        eligible = np.isin(seen.layer, (-1, number))
        starts = cell_starts(error, eligible, step, quota)
        if not len(starts):
            continue
        points, offsets = traced(strokes, number, starts, reference,
                                 difference(render, reference, style), style)
        colors = reference.image[starts[:, 1].astype(np.int64), starts[:, 0].astype(np.int64)]
        strokes.add(number, points, offsets, colors)
        added += len(starts)
    return added
