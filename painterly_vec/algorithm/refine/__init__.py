"""Refining a painting: at most its strokes, closer to the photo.

The planner paints greedily, layer by layer, and never revisits a stroke; refining does, in
four steps, on the photo at the working size:

1. the strokes hidden at every pixel are dropped (:mod:`.colors`);
2. every colour is fitted to the photo where its stroke shows (:mod:`.colors`);
3. the strokes so freed are planned again where the error is largest, each layer getting
   its share (:mod:`.replan`);
4. relaxation: moves tried one by one, each kept when it lowers the error (:mod:`.relax`).

New strokes hide old ones: the first three steps are repeated while they free strokes. The
colours and the new strokes are kept only if they lower the painting's error, and every move
only if it does; the strokes the moves leave hidden are dropped at the end. A painting holds
only so many strokes that show at once (astronaut's brushes: about 13,000 of its 23,114), so
a refined painting may keep fewer than it had: never a stroke that is hidden at every pixel.
``seconds`` sets the count of moves at a stated rate, :data:`MOVES_PER_SECOND`, never from
the clock: the same photo, style, seed and seconds give the same strokes on any machine.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from ...base.limits import MAX_REFINE_SECONDS, REFINE_MOVES_PER_SECOND, check_refine
from ...errors import InputError
from ...formats.images import as_rgb8
from ...strokes.model import Painting
from ...strokes.raster import MAX_LABELS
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
# What refining holds a pixel of the working image for each layer (its reference, the
# tracer's stop map, the image under it and the id buffer's share): measured 35 bytes at
# 1500 x 1500 and with 60 brushes; a painting that would hold more than the bound is
# refused before it is refined (docs/limits.md).
LAYER_BYTES_PER_PIXEL = 35
MAX_REFINE_BYTES = 4 << 30
# The last drop of hidden strokes reads an id buffer at twice the working size: a stroke
# hidden at every pixel centre but showing at its edge would move the render if dropped.
FINAL_SUPERSAMPLE = 2.0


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
    """``painting`` refined toward ``image`` with at most its strokes (the module's docstring
    says how).

    Parameters
    ----------
    painting : Painting
        The painting of ``image``, as :func:`~painterly_vec.paint` made it.
    image : ndarray
        The photo, of the painting's size: H x W x 3 uint8 RGB (grey, RGBA and 16-bit
        images are converted).
    seconds : float
        The relaxation's length, as moves (:func:`refine_moves`); 0 leaves the painting as
        it is. Above 0 the first three steps are taken whatever the moves: they cost about
        as much as painting again (docs/benchmarks.md#refining).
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
        ``on_moves(done, total)`` as the moves are tried, and with ``done`` 0 between the
        steps before them (it may raise to stop the refining).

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
    seconds = check_refine(seconds)
    image = as_rgb8(image)
    size = (painting.width, painting.height) if shape is None else (shape[1], shape[0])
    _check(painting, image, size)
    if seconds == 0 or not painting.stroke_count:
        return painting
    style = load_style(style)
    moves = refine_moves(seconds)

    def tick() -> None:  # between the steps: a progress bar or the studio may stop here
        if on_moves is not None:
            on_moves(0, moves)

    tick()
    target = image if shape is None else cv2.resize(image, size, interpolation=cv2.INTER_AREA)
    target = np.ascontiguousarray(target, np.uint8)
    strokes = Strokes(painting, size)
    budget = painting.stroke_count

    def told(name: str, render: np.ndarray) -> np.ndarray:
        if on_step is not None:
            error = squared_error(render, target).sum()
            on_step(Step(name, strokes.count, float(error) / target.size))
        tick()
        return render

    render = told("painted", strokes.render())
    references = [build_reference(target, strokes.device_radius(number), style)
                  for number in range(len(strokes.layers))]
    seen = shown(strokes)
    for _ in range(REPLANS):
        if drop_hidden(strokes, seen):
            render = told("hidden dropped", strokes.render())
        render = told("colours refit", fit_colors(strokes, seen, target, render))
        free = budget - strokes.count
        if free <= budget * SPENT:
            break
        planned = _replan(strokes, free, seen, render, target, references, style)
        if planned is None:
            break
        render, seen = planned
        told("re-planned", render)
    if strokes.count:
        relaxation = Relaxation(strokes, target, references, style, budget, seen)
        tick()
        relaxation.run(moves, seed,
                       None if on_moves is None else lambda done: on_moves(done, moves))
        told("relaxed", relaxation.render)
    # A move may have left a stroke under others: dropped, as the first step drops them,
    # read here finer, so that a stroke that shows only at its edge stays.
    if drop_hidden(strokes, shown(strokes, supersample=FINAL_SUPERSAMPLE)):
        told("hidden dropped", strokes.render())
    return strokes.painting()


def _check(painting: Painting, image: np.ndarray, size: tuple[int, int]) -> None:
    """:class:`InputError` for a photo of another size than the painting, or a painting
    too large to refine at ``size`` (width, height)."""
    if image.shape[:2] != (painting.height, painting.width):
        raise InputError(f"the photo is {image.shape[1]} x {image.shape[0]}, the painting "
                         f"{painting.width} x {painting.height}")
    if painting.stroke_count > MAX_LABELS:
        raise InputError(f"refining reads at most {MAX_LABELS:,} strokes, not "
                         f"{painting.stroke_count:,}")
    held = LAYER_BYTES_PER_PIXEL * size[0] * size[1] * len(painting.layers)
    if held > MAX_REFINE_BYTES:
        raise InputError(f"refining {len(painting.layers)} layers at {size[0]} x {size[1]} "
                         f"would hold {held / 2**30:.1f} GB (about {LAYER_BYTES_PER_PIXEL} "
                         f"bytes a pixel a layer), more than {MAX_REFINE_BYTES / 2**30:g} GB: "
                         "fewer brushes or a smaller working size refine")


def _replan(strokes: Strokes, free: int, seen: Shown, render: np.ndarray, target: np.ndarray,
            references: list, style: Style) -> tuple[np.ndarray, Shown] | None:
    """``free`` strokes planned again and every colour refit, kept if that lowers the error:
    the render and what shows then, else None."""
    before = strokes.snapshot()
    error = squared_error(render, target)
    replan(strokes, free, seen, error, render, references, style)
    seen = shown(strokes)
    planned = fit_colors(strokes, seen, target, strokes.render(), rounds=1)
    if squared_error(planned, target).sum() < error.sum():
        return planned, seen
    strokes.restore(before)
    return None
