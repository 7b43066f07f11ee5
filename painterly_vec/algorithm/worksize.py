"""The same look at any photo size: a working size.

Radii, grid and stroke lengths are in source pixels, so a 12-megapixel phone photo would be a
far finer painting than the same photo at 1,000 px, with millions of strokes that no
illustration tool opens. A photo whose longer side exceeds the working size is painted as the
photo scaled down to it (area-averaged), and the strokes are scaled back into the photo's own
coordinates: the SVG keeps the photo's size and view box.
"""

from __future__ import annotations

import numpy as np

from ..errors import OptionError, Setting, shown
from ..strokes.model import Layer, Painting

# The longer side a photo is painted at, by default: the size of the paper's photos and of
# scikit-image's, where the built-in styles' brushes of 2 to 8 pixels give the look of the
# paper's figures; a 4000 x 3000 photo at full size would take 200,000 to 7 million strokes.
WORK_SIZE = 1000
MIN_WORK_SIZE = 16


def check_work_size(work_size: int | None) -> None:
    """:class:`OptionError` unless ``work_size`` is None (full size) or a whole number of at
    least :data:`MIN_WORK_SIZE`."""
    if work_size is None:
        return
    if (isinstance(work_size, bool) or not isinstance(work_size, int)
            or work_size < MIN_WORK_SIZE):
        raise OptionError(Setting("work_size", shown(work_size)), " must be a whole number of "
                          f"pixels of at least {MIN_WORK_SIZE}, or full")


def parse_work_size(text: str) -> int | None:
    """A working size as typed: a number of pixels of at least :data:`MIN_WORK_SIZE`, or
    ``full`` (None); otherwise an :class:`OptionError` saying what the text is not (the
    front end names the option)."""
    if text.strip().lower() == "full":
        return None
    try:
        value = int(text)
        check_work_size(value)
    except (ValueError, OptionError):
        raise OptionError(f"{shown(text)} is not a number of pixels of at least {MIN_WORK_SIZE}, "
                          "nor full") from None
    return value


def work_shape(height: int, width: int, work_size: int | None) -> tuple[int, int] | None:
    """The (height, width) to paint a photo at, or None to paint it as it is."""
    check_work_size(work_size)
    longer = max(height, width)
    if work_size is None or longer <= work_size:
        return None
    factor = work_size / longer
    return max(1, round(height * factor)), max(1, round(width * factor))


def scale_layer(layer: Layer, fx: float, fy: float) -> Layer:
    """A layer's strokes stretched by (fx, fy); the brush by the larger, so coverage holds."""
    return Layer(radius=layer.radius * max(fx, fy), opacity=layer.opacity,
                 points=layer.points * np.array([fx, fy]), offsets=layer.offsets,
                 colors=layer.colors, ids=layer.ids)


def to_photo(painting: Painting, width: int, height: int) -> Painting:
    """A painting made at a working size, in the coordinates of the photo it stands for."""
    fx, fy = width / painting.width, height / painting.height
    return Painting(width=width, height=height, canvas=painting.canvas,
                    layers=tuple(scale_layer(layer, fx, fy) for layer in painting.layers))
