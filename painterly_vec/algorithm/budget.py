"""A stroke budget: about N strokes, for plotters, cutters and tools that have a limit.

The threshold T is searched geometrically from the style's own (more strokes below it, fewer
above); the first layer covers the canvas whatever T is, so where it alone would take more than
half the budget, the working size shrinks first. Every trial is a whole, seeded painting, so the
choice is deterministic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import OptionError, Setting, shown
from ..formats.images import as_rgb8
from ..strokes.model import Painting
from ..style import Style, load_style
from .emphasis import emphasis_map
from .painter import paint
from .planner import cell_count
from .worksize import MIN_WORK_SIZE, WORK_SIZE, work_shape

# The budget is met when the count is within this share of it; the search aims at half that.
BUDGET_TOLERANCE = 0.1
_ROUNDS = 24
MAX_THRESHOLD = 1e6  # the style's own limit: only the first layer paints


@dataclass(frozen=True)
class Budget:
    """What a stroke budget chose: the threshold and working size it painted with."""

    threshold: float
    work_size: int
    strokes: int


def paint_to_budget(image: np.ndarray, style: str | Path | Style, strokes: int, *,
                    seed: int = 0, work_size: int | None = WORK_SIZE,
                    emphasis: str | Path | np.ndarray | None = None
                    ) -> tuple[Painting, Budget]:
    """A painting of about ``strokes`` strokes (within 10%) and what was chosen for it.

    Parameters
    ----------
    image : ndarray
        H x W x 3 uint8 RGB.
    style : str, Path or Style
        The style; its threshold is where the search starts.
    strokes : int
        The budget.
    seed : int
        As for :func:`painterly_vec.paint`.
    work_size : int or None
        The largest working size the search may use (None: the photo's own).
    emphasis : "auto", path or ndarray, optional
        An emphasis map, as for :func:`painterly_vec.paint` (made once, for every trial).

    Returns
    -------
    (Painting, Budget)
        The painting closest to the budget and the threshold and working size that made it.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> image = rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)
    >>> painting, budget = paint_to_budget(image, "impressionist", 400)
    >>> abs(painting.stroke_count / 400 - 1) <= 0.1
    True
    """
    if isinstance(strokes, bool) or not isinstance(strokes, int) or strokes < 1:
        raise OptionError(Setting("strokes", shown(strokes)),
                          " must be a whole number of at least 1")
    style = load_style(style)
    if emphasis is not None and not isinstance(emphasis, np.ndarray):
        image = as_rgb8(image)
        emphasis = emphasis_map(emphasis, image)[0]
    height, width = np.shape(image)[:2]
    size = _search_size(height, width, style, strokes, work_size)
    painting, threshold = _search_threshold(image, style, strokes, seed=seed, size=size,
                                            emphasis=emphasis)
    return painting, Budget(threshold=threshold, work_size=size, strokes=painting.stroke_count)


def _search_size(height: int, width: int, style: Style, strokes: int,
                 work_size: int | None) -> int:
    """The working size every trial paints at: the largest allowed, shrunk where the first
    layer (which covers the canvas whatever the threshold) would take over half the budget."""
    longer = max(height, width)
    size = min(longer, work_size or longer)

    def first_layer(side: int) -> int:
        shape = work_shape(height, width, side) or (height, width)
        return cell_count(shape, style.radii[0], style.grid, style.cell_test)

    if first_layer(size) > strokes / 2:
        size = max(MIN_WORK_SIZE, math.floor(size * math.sqrt(strokes / 2 / first_layer(size))))
    return size


def _search_threshold(image: np.ndarray, style: Style, strokes: int, *, seed: int, size: int,
                      emphasis: np.ndarray | None) -> tuple[Painting, float]:
    """The painting nearest the budget, and its threshold, of a geometric search from the
    style's own threshold: doubled or halved until the budget is bracketed, then bisected."""
    threshold = max(style.threshold, 1.0)
    low, high = 0.0, math.inf  # thresholds seen to paint too many / too few strokes
    best: tuple[float, Painting, float] | None = None
    count = 0
    for _ in range(_ROUNDS):
        painting = paint(image, replace(style, threshold=threshold), seed=seed, work_size=size,
                         emphasis=emphasis)
        miss = painting.stroke_count / strokes - 1
        if best is None or abs(miss) < abs(best[0]):
            best = (miss, painting, threshold)
        if abs(miss) <= BUDGET_TOLERANCE / 2:
            break
        if miss > 0:
            low = threshold
        elif low == 0 and painting.stroke_count <= 1.01 * count:
            break  # a lower threshold no longer adds strokes: this size can paint no more
        else:
            high = threshold
        count = painting.stroke_count
        if high - low < 1e-3 * max(low, 1.0):
            break
        threshold = (min(threshold * 2, MAX_THRESHOLD) if high == math.inf
                     else threshold / 2 if low == 0 else math.sqrt(low * high))
    assert best is not None
    _, painting, threshold = best
    return painting, threshold
