"""An SVG that paints itself: the painting's own SVG with its strokes fading in at their turn,
in painted order, layer by layer (CSS animations: no script, any browser).

The strokes are cut into at most :data:`MAX_STEPS` steps of painted order. A step's strokes in
a layer sit in a group of their own inside the layer's group, ``<g class="painterly-step"
style="animation-delay:96ms">``, that fades in over one step's time: a browser animates a few
hundred groups at ease, where an animation per stroke kept Chromium 5 s loading astronaut's
10,045 strokes (0.5 s without animations). The strokes are the SVG writer's own text, in its
order. Before its turn a group is transparent (``animation-fill-mode: both``); after it the
animation has no effect, so the last state is the painting.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..errors import OptionError, Setting
from ..strokes.model import Layer, Painting
from ..strokes.svg import layer_text, painting_to_svg

MAX_STEPS = 250
MAX_SECONDS = 3600.0
DEFAULT_SECONDS = 6.0
KEYFRAMES = "painterly-stroke"
STEP_CLASS = "painterly-step"


def stroke_delays(painting: Painting, seconds: float = DEFAULT_SECONDS) -> list[np.ndarray]:
    """Per layer, each stroke's delay in milliseconds: its step's start, steps evenly spread
    over ``seconds`` in painted order (the ``animation-delay`` of its step's group).

    Parameters
    ----------
    painting : Painting
        The painting that draws itself.
    seconds : float
        How long the drawing takes, in (0, :data:`MAX_SECONDS`].

    Returns
    -------
    list of ndarray
        Per layer, one int64 delay per stroke, in painted order; the strokes of one step
        share its delay.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv
    >>> layer = pv.Layer(radius=2.0, opacity=1.0, points=[[1, 1], [5, 5], [9, 1], [3, 7]],
    ...                  offsets=[0, 1, 2, 3, 4], colors=np.zeros((4, 3)))
    >>> painting = pv.Painting(width=10, height=10, canvas=(255, 255, 255), layers=(layer,))
    >>> stroke_delays(painting, seconds=2)[0].tolist()
    [0, 500, 1000, 1500]
    """
    steps = _steps(painting)
    step_ms = _step_ms(seconds, steps)
    total = painting.stroke_count
    first = 0
    delays = []
    for layer in painting.layers:
        index = np.arange(first, first + len(layer), dtype=np.int64)
        delays.append(index * steps // max(total, 1) * step_ms)
        first += len(layer)
    return delays


def _steps(painting: Painting) -> int:
    return max(1, min(MAX_STEPS, painting.stroke_count))


def check_seconds(seconds: float) -> float:
    """The drawing's time: :class:`OptionError` unless in (0, :data:`MAX_SECONDS`]."""
    seconds = float(seconds)
    if not (math.isfinite(seconds) and 0 < seconds <= MAX_SECONDS):
        raise OptionError(Setting("timelapse_seconds", f"{seconds:g}"),
                          f" must be in (0, {MAX_SECONDS:g}] seconds")
    return seconds


def _step_ms(seconds: float, steps: int) -> int:
    return max(1, round(1000 * check_seconds(seconds) / steps))


def timing_css(painting: Painting, seconds: float = DEFAULT_SECONDS) -> str:
    """The style sheet every step's group shares: the fade and its length."""
    return timing_css_text(_step_ms(seconds, _steps(painting)))


def timing_css_text(step_ms: int) -> str:
    """The style sheet for steps of ``step_ms`` milliseconds."""
    return (f"@keyframes {KEYFRAMES}{{from{{opacity:0}}}}\n"
            f".{STEP_CLASS}{{animation:{KEYFRAMES} {step_ms}ms linear both}}")


def _stepped(delays: list[np.ndarray]) -> Callable[[Layer, int], str]:
    """The markup inside a layer's group: its strokes as :func:`layer_text` writes them (one
    element a line), in a group per step that holds the step's delay."""
    def strokes(layer: Layer, number: int) -> str:
        lines = layer_text(layer, number).split("\n")
        times = delays[number - 1]
        starts = np.flatnonzero(np.diff(times, prepend=-1)).tolist()
        parts = []
        for first, stop in zip(starts, [*starts[1:], len(layer)], strict=True):
            parts.append(f'<g class="{STEP_CLASS}" style="animation-delay:{times[first]}ms">')
            parts += lines[first:stop]
            parts.append("</g>")
        return "\n".join(parts) + "\n"

    return strokes


def animated_svg(painting: Painting, *, seconds: float = DEFAULT_SECONDS,
                 width: str | None = None, height: str | None = None) -> str:
    """The painting's SVG drawing itself when a browser opens it (CSS animations, no script).

    Parameters
    ----------
    painting : Painting
        What is drawn, stroke by stroke in painted order.
    seconds : float
        How long the drawing takes (at most an hour); then the painting stays.
    width, height : str, optional
        The printed size (``"200mm"``), as :func:`~painterly_vec.strokes.svg.painting_to_svg`
        takes it; by default the painting's size in pixels.

    Returns
    -------
    str
        The SVG text: the painting's own SVG, its strokes in at most :data:`MAX_STEPS` timed
        groups.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv
    >>> painting = pv.paint(np.full((32, 48, 3), 90, np.uint8), "impressionist", seed=0)
    >>> text = animated_svg(painting, seconds=2)
    >>> text.count("<path") == painting.stroke_count and text.count('class="painterly-step"') <= 250
    True
    """
    return painting_to_svg(painting, width=width, height=height,
                           css=timing_css(painting, seconds),
                           strokes=_stepped(stroke_delays(painting, seconds)))
