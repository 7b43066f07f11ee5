"""Quality figures used by the tests and benchmarks."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from .model import Painting


def error_to_source(rendered: np.ndarray, source: np.ndarray) -> float:
    """Mean per-pixel Euclidean RGB distance (0..255 scale) between two H x W x 3 images."""
    diff = np.asarray(rendered, dtype=np.float64) - np.asarray(source, dtype=np.float64)
    return float(np.sqrt((diff * diff).sum(axis=-1)).mean())


def coverage(painting: Painting) -> float:
    """The fraction of pixels its strokes cover.

    The strokes are drawn opaque on black and on white: pixels that differ were not covered.
    """
    opaque = replace(painting, layers=tuple(replace(layer, opacity=1.0)
                                            for layer in painting.layers))
    black = opaque.render(background=(0, 0, 0))
    white = opaque.render(background=(255, 255, 255))
    return float(np.mean(np.all(black == white, axis=-1)))


def psnr(rendered: np.ndarray, source: np.ndarray) -> float:
    """Peak signal-to-noise ratio in dB of an RGB image against its source."""
    diff = np.asarray(rendered, dtype=np.float64) - np.asarray(source, dtype=np.float64)
    mse = float(np.mean(diff * diff))
    return float("inf") if mse == 0 else 10 * np.log10(255.0**2 / mse)


def warping_error(frames: Sequence[np.ndarray], outputs: Sequence[np.ndarray]) -> float:
    """Temporal warping error of a painted video, the mean over t of E_t.

    With F and B the DIS flows from input frame t-1 to t and back, E_t is the mean squared
    difference (colours in 0..1) between output t-1 and output t warped back by F, over the
    pixels of t-1 that are neither occluded (forward-backward test) nor on a motion boundary.
    """
    errors = frame_warping_errors(frames, outputs)
    return float(np.mean(errors)) if len(errors) else 0.0


def frame_warping_errors(frames: Sequence[np.ndarray], outputs: Sequence[np.ndarray]) -> list:
    """E_t for t = 1 .. n-1 (see :func:`warping_error`)."""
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


def errors_to_source(frames: Sequence[np.ndarray], outputs: Sequence[np.ndarray]) -> list:
    """:func:`error_to_source` of every frame."""
    return [error_to_source(o, f) for f, o in zip(frames, outputs, strict=True)]
