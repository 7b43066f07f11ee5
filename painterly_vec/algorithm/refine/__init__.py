"""Refining a painting: the same number of strokes, closer to the photo.

The planner paints greedily, layer by layer, and never revisits a stroke; refining does, in
four steps, on the photo at the working size:

1. the strokes hidden at every pixel are dropped (:mod:`.colors`);
2. every colour is fitted to the photo where its stroke shows (:mod:`.colors`);
3. the strokes so freed are planned again where the error is largest, each layer getting
   its share (:mod:`.replan`);
4. relaxation: moves tried one by one, each kept when it lowers the error (:mod:`.relax`).

New strokes hide old ones: the first three steps are repeated while they free strokes. The
colours and the new strokes are kept only if they lower the painting's error, and every move
only if it does; the strokes the moves leave hidden are dropped at the end. ``seconds`` sets
the count of moves at a stated rate, :data:`MOVES_PER_SECOND`, never from the clock: the
same photo, style, seed and seconds give the same strokes on any machine.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from ...base.limits import MAX_REFINE_SECONDS, REFINE_MOVES_PER_SECOND
from ...strokes.model import Painting
from ...style import Style, load_style
from ..reference import build_reference
from .colors import Shown, drop_hidden, fit_colors, shown, squared_error
from .relax import Relaxation
from .replan import replan
from .strokes import Strokes

__all__ = ["MAX_REFINE_SECONDS", "MOVES_PER_SECOND", "Step", "refine", "refine_moves"]

MOVES_PER_SECOND = REFINE_MOVES_PER_SECOND
# New strokes hide old ones, which are dropped and planned again: up to REPLANS times, until
# at most SPENT of the strokes are left to plan.
REPLANS = 4
SPENT = 0.02


@dataclass(frozen=True)
class Step:
    """A step of refining done: its name, the strokes after it and the mean squared error
    (per channel, 0..255 levels) of the working image against the photo."""

    name: str
    strokes: int
    mse: float

    @property
    def psnr(self) -> float:
        """The peak signal-to-noise ratio in dB."""
        return float("inf") if self.mse == 0 else 10 * np.log10(255.0**2 / self.mse)


def refine_moves(seconds: float) -> int:
    """The moves ``seconds`` of refining buy.

    Examples
    --------
    >>> refine_moves(10)
    20000
    """
    return round(seconds * MOVES_PER_SECOND)


def refine(painting: Painting, image: np.ndarray, seconds: float, *,
           style: str | Style = "impressionist", seed: int = 0,
           shape: tuple[int, int] | None = None,
           on_step: Callable[[Step], None] | None = None,
           on_moves: Callable[[int, int], None] | None = None) -> Painting:
    """``painting`` refined toward ``image``, its stroke count kept (the module's docstring
    says how).

    Parameters
    ----------
    painting : Painting
        The painting of ``image``, as :func:`~painterly_vec.paint` made it.
    image : ndarray
        The photo, H x W x 3 uint8 RGB, of the painting's size.
    seconds : float
        The relaxation's length, as moves (:func:`refine_moves`); 0 leaves the painting as
        it is.
    style : str or Style
        The painting's style: new strokes are traced as it traces them.
    seed : int
        Keys the moves' random choices.
    shape : tuple of int, optional
        The (height, width) the photo is compared at, as
        :meth:`~painterly_vec.PaintSettings.work_shape` gives the working size's (None: its
        own size).
    on_step : callable, optional
        ``on_step(step)`` after each step, with its :class:`Step`.
    on_moves : callable, optional
        ``on_moves(done, total)`` as the moves are tried.

    Returns
    -------
    Painting
        The refined painting: its layers, their brushes and order, at most as many strokes.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv
    >>> photo = np.zeros((32, 48, 3), np.uint8)
    >>> photo[:, 24:] = 200
    >>> painting = pv.paint(photo, "impressionist")
    >>> refined = refine(painting, photo, 0.1)
    >>> refined.stroke_count <= painting.stroke_count
    True
    """
    if not (0 <= seconds <= MAX_REFINE_SECONDS):  # NaN fails too
        raise ValueError(f"refine = {seconds!r} must be 0 to {MAX_REFINE_SECONDS:g} seconds")
    if image.shape[:2] != (painting.height, painting.width):
        raise ValueError(f"the photo is {image.shape[1]} x {image.shape[0]}, the painting "
                         f"{painting.width} x {painting.height}")
    if seconds == 0 or not painting.stroke_count:
        return painting
    style = load_style(style)
    moves = refine_moves(seconds)
    if on_moves is not None:
        on_moves(0, moves)
    size = (painting.width, painting.height) if shape is None else (shape[1], shape[0])
    target = image if shape is None else cv2.resize(image, size, interpolation=cv2.INTER_AREA)
    target = np.ascontiguousarray(target, np.uint8)
    strokes = Strokes(painting, size)
    budget = painting.stroke_count

    def told(name: str, render: np.ndarray) -> np.ndarray:
        if on_step is not None:
            error = squared_error(render, target).sum()
            on_step(Step(name, strokes.count, float(error) / target.size))
        return render

    render = told("painted", strokes.render())
    references = [build_reference(target, held.radius * sum(strokes.scale) / 2, style)
                  for held in strokes.layers]
    for _ in range(REPLANS):
        seen = shown(strokes)
        if drop_hidden(strokes, seen):
            render = told("hidden dropped", strokes.render())
        render = told("colours refit", fit_colors(strokes, seen, target, render))
        free = budget - strokes.count
        if free <= budget * SPENT:
            break
        planned = _replan(strokes, free, seen, render, target, references, style)
        if planned is None:
            break
        render = told("re-planned", planned)
    relaxation = Relaxation(strokes, target, references, style, budget)
    relaxation.run(moves, seed, None if on_moves is None else lambda done: on_moves(done, moves))
    told("relaxed", relaxation.render)
    # A move may have left a stroke under others: dropped, as the first step drops them.
    if drop_hidden(strokes, shown(strokes)):
        told("hidden dropped", strokes.render())
    return strokes.painting()


def _replan(strokes: Strokes, free: int, seen: Shown, render: np.ndarray, target: np.ndarray,
            references: list, style: Style) -> np.ndarray | None:
    """``free`` strokes planned again and every colour refit, kept if that lowers the error:
    the render then, else None."""
    before = strokes.snapshot()
    error = squared_error(render, target)
    replan(strokes, free, seen, error, render, references, style)
    planned = fit_colors(strokes, shown(strokes), target, strokes.render(), rounds=1)
    if squared_error(planned, target).sum() < error.sum():
        return planned
    strokes.restore(before)
    return None
