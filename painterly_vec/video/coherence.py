"""Whole-layer operations that carry strokes from one video frame to the next.

Each works on a :class:`~painterly_vec.strokes.model.Layer`'s packed arrays in a few numpy steps:
moving control points with the optical flow, measuring how far a stroke's colour is from the
reference along it, finding the strokes that left the frame, and finding the strokes that no pixel
shows any more (from an id buffer: every stroke drawn opaque on the planner's guide canvas, which
has no antialiasing, in a colour that encodes its number). :func:`steadied` makes the blurred
reference that judges, from frame to frame, what changed.
"""

from __future__ import annotations

import math
from dataclasses import replace

import cv2
import numpy as np

from ..algorithm.painter import GUIDE_TOLERANCE
from ..algorithm.reference import Reference, to_features
from ..strokes.model import Layer
from ..strokes.raster import label_buffer
from ..style import Style
from .flow import sample

# A stroke seen through later ones with less weight than this counts as hidden. Strictly hidden
# (under half a grey level) would keep translucent strokes 5 to 8 deep: their count doubled in
# a few frames of a pan and new strokes flickered. At 22% an Expressionist stroke (alpha 0.7)
# is hidden under one stroke (21%), a Colorist Wash one (alpha 0.5) under two (12.5%).
HIDDEN_WEIGHT = 0.22
MAX_COVER_DEPTH = 12
# Flows shorter than this (pixels) are noise of the flow estimate: static regions stay still.
MIN_FLOW = 0.3


def advect(layer: Layer, flow: np.ndarray) -> Layer:
    """The layer with every control point moved by the flow under it (H x W x 2).

    Moves shorter than :data:`MIN_FLOW` are dropped so that still parts of the video keep their
    strokes exactly where they were.
    """
    if not len(layer):
        return layer
    motion = sample(flow, layer.points).astype(np.float64)
    motion[np.hypot(motion[:, 0], motion[:, 1]) < MIN_FLOW] = 0.0
    return Layer(radius=layer.radius, opacity=layer.opacity, points=layer.points + motion,
                 offsets=layer.offsets, colors=layer.colors, ids=layer.ids)


def _inside(points: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    height, width = shape
    x, y = points[:, 0], points[:, 1]
    return (x >= 0) & (x < width) & (y >= 0) & (y < height)


def in_frame(layer: Layer, shape: tuple[int, int]) -> np.ndarray:
    """Per stroke: does any of its control points lie inside the frame?"""
    if not len(layer):
        return np.zeros(0, dtype=bool)
    inside = _inside(layer.points, shape).astype(np.int64)
    return np.add.reduceat(inside, layer.offsets[:-1]) > 0


def longest_segment(layer: Layer) -> np.ndarray:
    """Per stroke, the longest distance between consecutive control points (0 for one point)."""
    if not len(layer):
        return np.zeros(0, dtype=np.float64)
    steps = np.zeros(len(layer.points))
    steps[:-1] = np.hypot(*np.diff(layer.points, axis=0).T)
    steps[layer.offsets[1:] - 1] = 0.0  # from a stroke's last point to the next stroke's first
    return np.maximum.reduceat(steps, layer.offsets[:-1])


def mismatch(layer: Layer, reference: Reference) -> np.ndarray:
    """Per stroke, the mean distance between its colour and the reference at its control points
    inside the frame (``inf`` for a stroke with none inside)."""
    if not len(layer):
        return np.zeros(0, dtype=np.float64)
    height, width = reference.shape
    points = layer.points
    inside = _inside(points, (height, width))
    cols = np.clip(points[:, 0].astype(np.int64), 0, width - 1)
    rows = np.clip(points[:, 1].astype(np.int64), 0, height - 1)
    colors = to_features(layer.colors.astype(np.float32)[None], reference.distance)[0]
    gap = reference.features_at(rows, cols) - np.repeat(colors, layer.lengths, axis=0)
    distances = np.sqrt(np.einsum("ij,ij->i", gap, gap)) * inside
    starts = layer.offsets[:-1]
    counts = np.add.reduceat(inside.astype(np.int64), starts)
    totals = np.add.reduceat(distances.astype(np.float64), starts)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, totals / np.maximum(counts, 1), np.inf)


def cover_depth(opacity: float) -> int:
    """How many strokes of this opacity on top hide the one below (see HIDDEN_WEIGHT).

    A stroke under k others shows with weight alpha (1 - alpha)^k.
    """
    if opacity >= 1.0:
        return 1
    depth = math.log(HIDDEN_WEIGHT / opacity) / math.log(1.0 - opacity)
    return min(MAX_COVER_DEPTH, max(1, math.ceil(depth)))


def _top_labels(layer: Layer, width: int, height: int) -> np.ndarray:
    """Per pixel of the guide canvas, 1 + the number of the layer's last stroke over it (0:
    none)."""
    return label_buffer([layer], width, height, tolerance=GUIDE_TOLERANCE)


def _top_strokes(layer: Layer, width: int, height: int) -> np.ndarray:
    """Per stroke: is it the last one drawn over at least one pixel of the guide canvas?"""
    counts = np.bincount(_top_labels(layer, width, height).ravel(), minlength=len(layer) + 1)
    return counts[1:] > 0


def visible(layer: Layer, width: int, height: int) -> np.ndarray:
    """Per stroke: does it show in at least one pixel of its own layer?

    Only the layer's own later strokes can cover a stroke there. An opaque stroke shows where it
    is on top; a translucent one also through up to :func:`cover_depth` strokes above it, found
    by peeling: the strokes on top are taken away and the rest drawn again, that many times
    (a stroke k deep at some pixel is on top by the k-th peel). Dropping the strokes that do not
    show leaves the layer covering exactly the same pixels, so the canvas that later frames plan
    against gets no holes from it.
    """
    shown = np.zeros(len(layer), dtype=bool)
    remaining = np.arange(len(layer))
    for _ in range(cover_depth(layer.opacity)):
        if not len(remaining):
            break
        keep = np.zeros(len(layer), dtype=bool)
        keep[remaining] = True
        top = _top_strokes(layer.take(keep), width, height)
        shown[remaining[top]] = True
        remaining = remaining[~top]
    return shown


def revealed(layers: list[Layer], leaving: list[np.ndarray], width: int,
             height: int) -> list[np.ndarray]:
    """Per layer, the pixels (bool H x W) where a leaving stroke of it or of a layer before it
    was on top of its layer: there the layer's canvas shows something else once it has left.

    ``leaving`` holds a bool per stroke of each layer.
    """
    masks, total = [], np.zeros((height, width), dtype=bool)
    for layer, gone in zip(layers, leaving, strict=True):
        if gone.any():
            top = _top_labels(layer, width, height)
            total = total | np.concatenate([[False], gone])[top]
        masks.append(total)
    return masks


def start_moved(layer: Layer, moved: np.ndarray) -> np.ndarray:
    """Per stroke: whether the reference changed under its first point, where its colour came
    from (a stroke born matching badly along its path would otherwise outlive any change)."""
    height, width = moved.shape
    starts = layer.points[layer.offsets[:-1]]
    cols = np.clip(starts[:, 0].astype(np.int64), 0, width - 1)
    rows = np.clip(starts[:, 1].astype(np.int64), 0, height - 1)
    return moved[rows, cols]


def steadied(reference: Reference, radius: float, style: Style) -> Reference:
    """The reference whose colours judge, from frame to frame, what changed and which strokes
    still match: blurred as the paper's text blurs (sigma = f_sigma R, at least R / 2); a text
    reading's reference is that already.

    The author's references are nearly sharp (R = 2 paints against the frame itself), and a sharp
    texture moved by the flow differs from the next frame at every edge by a pixel's
    misalignment: judged on it, strokes would leave and be repainted every frame.
    """
    if style.blur_kernel == "text":
        return reference
    sigma = max(style.blur, 0.5) * radius
    features = cv2.GaussianBlur(np.asarray(reference.features, dtype=np.float32), (0, 0), sigma,
                                borderType=cv2.BORDER_REFLECT)
    return replace(reference, features=features)
