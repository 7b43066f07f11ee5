"""makeSplineStroke for all of a layer's start points at once.

Every stroke of a layer advances together: positions, last directions and the set of strokes
still growing are numpy arrays, and each step is a handful of vectorized operations. The stop
rules are the paper's:

* the stroke has ``max_length`` points after its start;
* past ``min_length`` points, the canvas is already closer to the reference than the stroke's
  colour is (``|ref - canvas| < |ref - strokeColor|``): with the style's ``stop_test`` "text",
  at the current point before each step (the paper's pseudocode, which keeps that point); with
  "author", at the next control point, which is left out when it fails (``Painter.doLayer``:
  a stroke stops short of paint that is already right, and has at least ``min_length`` points);
* the gradient vanishes there (R |grad L| < 1 on the 0..255 Sobel scale);
* the next control point would leave the image.

The curvature filter D'_i = f_c D_i + (1 - f_c) D'_(i-1) has two readings (the style's
``curve_filter``): the paper's text filters unit normals; the author's program (``Painter.doLayer``)
filters the normals at their gradient's length, so that a strong edge steers the stroke and
weak, noisy gradients barely bend it.
"""

from __future__ import annotations

from typing import assert_never

import numpy as np

from ..strokes.packed import offsets_from_lengths
from ..strokes.shape import DISC_POINTS, StrokeShape, disc_mask, disc_offsets
from ..style import Style
from .reference import Reference


def _pixels(points: np.ndarray, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Row and column of the pixel under each point."""
    height, width = shape
    cols = np.clip(points[:, 0].astype(np.int64), 0, width - 1)
    rows = np.clip(points[:, 1].astype(np.int64), 0, height - 1)
    return rows, cols


def _pack(points: np.ndarray, lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Padded per-stroke points (m x L x 2) and lengths to packed points and offsets."""
    keep = np.arange(points.shape[1])[None, :] < lengths[:, None]
    offsets = offsets_from_lengths(lengths)
    return points[keep], offsets


def _unit_normals(gradient: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors normal to the gradient (-gy, gx) and the gradient magnitudes."""
    magnitude = np.hypot(gradient[:, 0], gradient[:, 1])
    safe = np.where(magnitude > 0, magnitude, 1.0)
    normals = np.stack([-gradient[:, 1], gradient[:, 0]], axis=-1) / safe[:, None]
    return normals, magnitude


def _canvas_is_closer(rows: np.ndarray, cols: np.ndarray, stroke_colors: np.ndarray,
                      reference: Reference, difference: np.ndarray) -> np.ndarray:
    """The colour stop test at some pixels: |ref - canvas| < |ref - strokeColor|."""
    gap = np.linalg.norm(reference.features_at(rows, cols) - stroke_colors, axis=-1)
    return difference[rows, cols] < gap


def trace_splines(starts: np.ndarray, reference: Reference, difference: np.ndarray,
                  radius: float, style: Style) -> tuple[np.ndarray, np.ndarray]:
    """Control points (packed) and offsets of curved strokes from ``starts`` (N x 2).

    ``difference`` is |reference - canvas| per pixel, with the canvas as it was before the layer.
    """
    shape = reference.shape
    height, width = shape
    count = len(starts)
    # Each step's new points, kept per step: memory follows the points traced, not
    # strokes x max_length (which a long max_length would make gigabytes).
    steps = [(np.arange(count), starts.astype(np.float64))]
    lengths = np.ones(count, dtype=np.int64)
    rows, cols = _pixels(starts, shape)
    stroke_colors = reference.features_at(rows, cols)

    active = np.arange(count)
    position = starts.astype(np.float64)
    last = np.zeros((count, 2))
    spacing = StrokeShape.SPLINE.spacing * radius
    weighted = style.curve_filter == "author" and style.curvature != 1  # else the same path
    look_ahead = style.stop_test == "author"
    for step in range(1, style.max_length + 1):
        if not len(active):
            break
        rows, cols = _pixels(position, shape)
        normals, magnitude = _unit_normals(reference.gradient_at(rows, cols))
        if weighted:
            normals *= magnitude[:, None]
        growing = radius * magnitude >= 1.0
        if not look_ahead and step > style.min_length:
            growing &= ~_canvas_is_closer(rows, cols, stroke_colors[active], reference,
                                          difference)
        # Of the two normals, take the one within 90 degrees of the last direction.
        flip = np.einsum("ij,ij->i", last, normals) < 0
        normals[flip] *= -1
        # The first step follows the normal; the filter then runs at full strength.
        direction = normals if step == 1 else style.curvature * normals + (
            1 - style.curvature) * last
        norm = np.hypot(direction[:, 0], direction[:, 1])
        growing &= norm > 1e-12
        unit = direction / np.where(norm > 0, norm, 1.0)[:, None]
        nxt = position + spacing * unit
        growing &= (nxt[:, 0] >= 0) & (nxt[:, 0] < width) & (nxt[:, 1] >= 0) & (nxt[:, 1] < height)
        if look_ahead and step >= style.min_length:
            growing &= ~_canvas_is_closer(*_pixels(nxt, shape), stroke_colors[active],
                                          reference, difference)

        active, position = active[growing], nxt[growing]
        last = (direction if weighted else unit)[growing]
        steps.append((active, position))
        lengths[active] = step + 1
    offsets = offsets_from_lengths(lengths)
    points = np.empty((int(offsets[-1]), 2))
    for step, (which, where) in enumerate(steps):
        points[offsets[which] + step] = where
    return points, offsets


def trace_lines(starts: np.ndarray, reference: Reference,
                radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Straight strokes 4 R long, centred on the start and normal to the gradient (Figure 3b).

    Each half is cut short where it would leave the image; where the gradient vanishes the
    stroke is a single dab (a disc).
    """
    rows, cols = _pixels(starts, reference.shape)
    normals, magnitude = _unit_normals(reference.gradient_at(rows, cols))
    height, width = reference.shape
    half = StrokeShape.LINE.spacing * radius / 2
    ends = np.stack([starts + _reach(starts, sign * normals, half, (width, height))[:, None]
                     * sign * normals for sign in (-1.0, 1.0)], axis=1)
    # Rounding may put an end a hair outside the image: the ends stay within it.
    np.clip(ends, 0, (width, height), out=ends)
    lengths = np.where(radius * magnitude >= 1.0, 2, DISC_POINTS)
    disc = disc_mask(lengths)
    ends[disc, 0] = starts[disc]
    return _pack(ends, lengths)


def _reach(starts: np.ndarray, directions: np.ndarray, limit: float,
           size: tuple[int, int]) -> np.ndarray:
    """How far each ray from ``starts`` along unit ``directions`` stays inside the image."""
    reach = np.full(len(starts), float(limit))
    for axis, extent in enumerate(size):
        d = directions[:, axis]
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(d > 0, (extent - starts[:, axis]) / d, -starts[:, axis] / d)
        reach = np.where(d != 0, np.minimum(reach, room), reach)
    return reach


def trace_strokes(starts: np.ndarray, reference: Reference, difference: np.ndarray,
                  radius: float, style: Style) -> tuple[np.ndarray, np.ndarray]:
    """Control points and offsets of one layer's strokes in the style's stroke shape."""
    match style.stroke:
        case StrokeShape.CIRCLE:
            return starts.astype(np.float64), disc_offsets(len(starts))
        case StrokeShape.LINE:
            return trace_lines(starts, reference, radius)
        case StrokeShape.SPLINE:
            return trace_splines(starts, reference, difference, radius, style)
    assert_never(style.stroke)
