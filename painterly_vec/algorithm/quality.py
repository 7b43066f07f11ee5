"""How near a painting is to its photograph: the error to source, PSNR and coverage, the
figures the tests and benchmarks quote of a still.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..strokes.model import Painting


def error_to_source(rendered: np.ndarray, source: np.ndarray) -> float:
    """Mean per-pixel Euclidean RGB distance between two images.

    Parameters
    ----------
    rendered, source : ndarray
        H x W x 3 images of one size, colours in 0..255.

    Returns
    -------
    float
        The mean distance, 0 (equal) to 255 * sqrt(3) (black against white).

    Examples
    --------
    >>> import numpy as np
    >>> black, grey = np.zeros((2, 2, 3), np.uint8), np.full((2, 2, 3), 10, np.uint8)
    >>> round(error_to_source(grey, black), 3)
    17.321
    """
    diff = np.asarray(rendered, dtype=np.float64) - np.asarray(source, dtype=np.float64)
    return float(np.sqrt((diff * diff).sum(axis=-1)).mean())


def coverage(painting: Painting) -> float:
    """The fraction of pixels its strokes cover.

    The strokes are drawn opaque on black and on white: pixels that differ were not covered.

    Parameters
    ----------
    painting : Painting
        The painting to measure.

    Returns
    -------
    float
        From 0 (bare canvas) to 1 (every pixel under a stroke).

    Examples
    --------
    >>> import numpy as np
    >>> from painterly_vec.strokes.model import Layer
    >>> disc = Layer(radius=100.0, opacity=1.0, points=[[4.0, 4.0]], offsets=[0, 1],
    ...              colors=[[255, 0, 0]])
    >>> coverage(Painting(width=8, height=8, canvas=(255, 255, 255), layers=(disc,)))
    1.0
    >>> coverage(Painting(width=8, height=8, canvas=(255, 255, 255), layers=()))
    0.0
    """
    opaque = replace(painting, layers=tuple(replace(layer, opacity=1.0)
                                            for layer in painting.layers))
    black = opaque.render(background=(0, 0, 0))
    white = opaque.render(background=(255, 255, 255))
    return float(np.mean(np.all(black == white, axis=-1)))


def psnr(rendered: np.ndarray, source: np.ndarray) -> float:
    """Peak signal-to-noise ratio of an RGB image against its source.

    Parameters
    ----------
    rendered, source : ndarray
        H x W x 3 images of one size, colours in 0..255.

    Returns
    -------
    float
        In decibels; infinite for equal images.

    Examples
    --------
    >>> import numpy as np
    >>> black, grey = np.zeros((2, 2, 3), np.uint8), np.full((2, 2, 3), 255, np.uint8)
    >>> psnr(grey, black), psnr(black, black)
    (0.0, inf)
    """
    diff = np.asarray(rendered, dtype=np.float64) - np.asarray(source, dtype=np.float64)
    mse = float(np.mean(diff * diff))
    return float("inf") if mse == 0 else float(10 * np.log10(255.0**2 / mse))
