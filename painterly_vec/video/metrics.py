"""A painted video's quality figures, used by the tests and benchmarks: the temporal warping
error and each frame's error to source.

Always report the warping error of a video beside its error to source: a frozen video has a
low warping error and is useless.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..algorithm.quality import error_to_source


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
