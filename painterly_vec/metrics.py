"""Quality figures used by the tests and benchmarks."""

from __future__ import annotations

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
