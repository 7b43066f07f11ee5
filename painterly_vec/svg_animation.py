"""An SVG that paints itself: the painting's own SVG with a style sheet that fades each stroke
in at its turn, in painted order, layer by layer (CSS animations: no script, any browser).

The strokes are cut into at most :data:`MAX_STEPS` steps of painted order; a step's strokes
fade in together, over one step's time, one step after the other. A step is one CSS rule per
layer it touches, ``#<layer id>>:nth-child(n+K)``: from stroke K of that layer on, until a later
rule takes over, so the paths themselves stay as the SVG writer writes them and the style
sheet stays small (a few kilobytes) whatever the number of strokes. Before its turn a stroke
is transparent (``animation-fill-mode: both``); after it, the animation has no effect, so
the last state is the painting.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import OptionError
from .model import Painting
from .svg import layer_attributes, painting_to_svg

MAX_STEPS = 250
MAX_SECONDS = 3600.0
DEFAULT_SECONDS = 6.0
KEYFRAMES = "painterly-stroke"


def stroke_delays(painting: Painting, seconds: float = DEFAULT_SECONDS) -> list[np.ndarray]:
    """Per layer, each stroke's delay in milliseconds: its step's start, steps evenly spread
    over ``seconds`` in painted order (what the style sheet gives each stroke)."""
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
        raise OptionError(f"timelapse_seconds = {seconds:g} must be in (0, {MAX_SECONDS:g}] "
                          "seconds", options=("timelapse_seconds",))
    return seconds


def _step_ms(seconds: float, steps: int) -> int:
    return max(1, round(1000 * check_seconds(seconds) / steps))


def timing_css(painting: Painting, seconds: float = DEFAULT_SECONDS) -> str:
    """The style sheet that makes the painting's SVG draw itself in ``seconds``."""
    step_ms = _step_ms(seconds, _steps(painting))
    rules = [f"@keyframes {KEYFRAMES}{{from{{opacity:0}}}}",
             f"path,circle{{animation:{KEYFRAMES} {step_ms}ms linear both}}"]
    for number, (layer, delays) in enumerate(zip(painting.layers,
                                                 stroke_delays(painting, seconds),
                                                 strict=True), start=1):
        if not len(layer):
            continue
        layer_id = layer_attributes(layer, number)["id"]
        # A rule where the delay changes: at the layer's first stroke and at each new step.
        starts = np.flatnonzero(np.diff(delays, prepend=-1))
        rules += [f"#{layer_id}>:nth-child(n+{k + 1}){{animation-delay:{delay}ms}}"
                  for k, delay in zip(starts.tolist(), delays[starts].tolist(), strict=True)]
    return "\n".join(rules)


def animated_svg(painting: Painting, *, seconds: float = DEFAULT_SECONDS,
                 width: str | None = None, height: str | None = None) -> str:
    """The painting's SVG (as :func:`~painterly_vec.svg.painting_to_svg` writes it, printed
    size ``width`` x ``height`` if given) drawing itself in ``seconds`` when a browser opens it.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv
    >>> painting = pv.paint(np.full((32, 48, 3), 90, np.uint8), "impressionist", seed=0)
    >>> text = animated_svg(painting, seconds=2)
    >>> strokes = text.count("<path") + text.count("<circle")
    >>> "@keyframes" in text and strokes == painting.stroke_count
    True
    """
    return painting_to_svg(painting, width=width, height=height,
                           css=timing_css(painting, seconds))
