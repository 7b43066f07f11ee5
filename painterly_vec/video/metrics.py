"""Quality figures used by the tests and benchmarks.

Always report the warping error of a video beside its error to source: a frozen video has a
low warping error and is useless.
"""

from __future__ import annotations

from collections.abc import Sequence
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


def warping_error(frames: Sequence[np.ndarray], outputs: Sequence[np.ndarray]) -> float:
    """Temporal warping error of a painted video, the mean over t of E_t.

    With F and B the DIS flows from input frame t-1 to t and back, E_t is the mean squared
    difference (colours in 0..1) between output t-1 and output t warped back by F, over the
    pixels of t-1 that are neither occluded (forward-backward test) nor on a motion boundary.

    Parameters
    ----------
    frames : sequence of ndarray
        The input frames, H x W x 3 uint8 RGB.
    outputs : sequence of ndarray
        The painted frames, one per input frame, of the same size.

    Returns
    -------
    float
        0 for a video whose outputs follow its motion exactly; up to 1.

    Examples
    --------
    >>> import numpy as np
    >>> frames = [np.full((16, 16, 3), 100, np.uint8)] * 3
    >>> warping_error(frames, frames)
    0.0
    """
    errors = frame_warping_errors(frames, outputs)
    return float(np.mean(errors)) if len(errors) else 0.0


def frame_warping_errors(frames: Sequence[np.ndarray],
                         outputs: Sequence[np.ndarray]) -> list[float]:
    """E_t for t = 1 .. n-1 (see :func:`warping_error`).

    Parameters
    ----------
    frames, outputs : sequence of ndarray
        As :func:`warping_error` takes them.

    Returns
    -------
    list of float
        One E_t per pair of frames, leaving out pairs with no valid pixel.

    Examples
    --------
    >>> import numpy as np
    >>> frames = [np.full((16, 16, 3), 100, np.uint8)] * 2
    >>> outputs = [np.zeros((16, 16, 3), np.uint8), np.full((16, 16, 3), 255, np.uint8)]
    >>> frame_warping_errors(frames, outputs)
    [1.0]
    """
    from .flow import occluded, optical_flow, warp

    if len(frames) != len(outputs):
        raise ValueError(f"{len(frames)} input frames but {len(outputs)} outputs")
    errors = []
    for t in range(1, len(frames)):
        forward = optical_flow(frames[t - 1], frames[t])
        backward = optical_flow(frames[t], frames[t - 1])
        valid = ~occluded(forward, backward)
        if not valid.any():
            continue
        earlier = np.asarray(outputs[t - 1], dtype=np.float32) / 255.0
        later = warp(np.asarray(outputs[t], dtype=np.float32) / 255.0, forward)
        squared = ((later - earlier) ** 2).mean(axis=-1)
        errors.append(float(squared[valid].mean()))
    return errors


def errors_to_source(frames: Sequence[np.ndarray], outputs: Sequence[np.ndarray]) -> list[float]:
    """:func:`error_to_source` of every frame.

    Parameters
    ----------
    frames, outputs : sequence of ndarray
        The sources and the painted frames, pair by pair.

    Returns
    -------
    list of float
        One error per frame.

    Examples
    --------
    >>> import numpy as np
    >>> black = np.zeros((2, 2, 3), np.uint8)
    >>> errors_to_source([black, black], [black, black + 10])
    [0.0, 17.320508075688775]
    """
    return [error_to_source(o, f) for f, o in zip(frames, outputs, strict=True)]
