"""Dense optical flow between video frames, and what the video mode and the metrics need of it.

Flow fields are H x W x 2 float32 arrays of (dx, dy) in pixels: the flow F from frame a to frame
b moves the centre of pixel (row, col) of a to (col + 0.5 + dx, row + 0.5 + dy) in b. They come
from OpenCV's DIS optical flow on the frames' luminance.
"""

from __future__ import annotations

import cv2
import numpy as np

# DIS "medium": about 10 ms for a 640 x 360 pair on one core, and far steadier than "fast".
DIS_PRESET = cv2.DISOPTICAL_FLOW_PRESET_MEDIUM
# Forward-backward consistency: |F + B(x+F)|^2 > 0.01 (|F|^2 + |B(x+F)|^2) + 0.5 is occluded.
CONSISTENCY_RATIO = 0.01
CONSISTENCY_SLACK = 0.5
# Motion boundaries: |grad B|^2 > 0.01 |B|^2 + 0.002 (Ruder et al.'s rule, where the
# forward-backward test above comes from).
BOUNDARY_RATIO = 0.01
BOUNDARY_SLACK = 0.002
_SAMPLE_ROW = 4096


def grey(frame: np.ndarray) -> np.ndarray:
    """The luminance of an RGB uint8 frame as uint8, which DIS works on."""
    return cv2.cvtColor(np.ascontiguousarray(frame), cv2.COLOR_RGB2GRAY)


# DIS picks its pyramid from the frame's sides; under this many pixels on a side it falls
# back to choosing its patch size from the width alone, which fails (a 1000 x 1 frame) or
# crashes the process (100 x 8). A smaller frame is padded with its edges to this for DIS
# (every size from 48 x 48 up was tried), and the flow cut back to the frame.
MIN_FLOW_SIDE = 48


def optical_flow(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """DIS optical flow from ``first`` to ``second`` (RGB uint8 or grey uint8), H x W x 2, at
    any size: frames under :data:`MIN_FLOW_SIDE` pixels on a side are padded with their edges
    for it."""
    a = first if first.ndim == 2 else grey(first)
    b = second if second.ndim == 2 else grey(second)
    height, width = a.shape
    padding = ((0, max(0, MIN_FLOW_SIDE - height)), (0, max(0, MIN_FLOW_SIDE - width)))
    if padding[0][1] or padding[1][1]:
        a, b = np.pad(a, padding, mode="edge"), np.pad(b, padding, mode="edge")
    # OpenCV's stubs lack this factory, and calc's None (make the output) is what it documents.
    flow = cv2.DISOpticalFlow_create(DIS_PRESET).calc(a, b, None)  # type: ignore[attr-defined]
    return np.ascontiguousarray(flow[:height, :width])


def warp(image: np.ndarray, flow: np.ndarray) -> np.ndarray:
    """``image`` sampled at x + flow(x): with the flow from frame b to frame a, frame a's image
    brought into frame b's place (bilinear, edges replicated)."""
    height, width = flow.shape[:2]
    xs, ys = np.meshgrid(np.arange(width, dtype=np.float32), np.arange(height, dtype=np.float32))
    return cv2.remap(np.ascontiguousarray(image), xs + flow[..., 0], ys + flow[..., 1],
                     interpolation=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)


def sample(field: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Bilinear samples (N x C) of an H x W x C field at points (N x 2, x and y in pixels)."""
    count = len(points)
    if not count:
        return np.zeros((0, field.shape[2]), dtype=np.float32)
    # remap wants maps under 32767 on a side: lay the points out in rows of _SAMPLE_ROW.
    rows = -(-count // _SAMPLE_ROW)
    maps = np.zeros((2, rows * _SAMPLE_ROW), dtype=np.float32)
    maps[:, :count] = (points - 0.5).T
    values = cv2.remap(np.ascontiguousarray(field), maps[0].reshape(rows, -1),
                       maps[1].reshape(rows, -1), interpolation=cv2.INTER_LINEAR,
                       borderMode=cv2.BORDER_REPLICATE)
    return values.reshape(rows * _SAMPLE_ROW, -1)[:count]


def occluded(forward: np.ndarray, backward: np.ndarray) -> np.ndarray:
    """Pixels of frame a (bool H x W) with no trustworthy match in frame b.

    ``forward`` is the flow a -> b, ``backward`` the flow b -> a. A pixel is occluded when the two
    disagree, |F + B(x + F)|^2 > 0.01 (|F|^2 + |B(x + F)|^2) + 0.5, when it lands outside b, or
    on a motion boundary of the forward flow.
    """
    back = warp(backward, forward)
    total = forward + back
    lhs = np.einsum("...c,...c->...", total, total)
    rhs = CONSISTENCY_RATIO * (np.einsum("...c,...c->...", forward, forward)
                               + np.einsum("...c,...c->...", back, back)) + CONSISTENCY_SLACK
    height, width = forward.shape[:2]
    xs = np.arange(width)[None, :] + 0.5 + forward[..., 0]
    ys = np.arange(height)[:, None] + 0.5 + forward[..., 1]
    outside = (xs < 0) | (xs > width) | (ys < 0) | (ys > height)
    return (lhs > rhs) | outside | motion_boundaries(forward)


def motion_boundaries(flow: np.ndarray) -> np.ndarray:
    """Where the flow changes sharply (bool H x W)."""
    gradient = np.zeros(flow.shape[:2], dtype=np.float32)
    for c in range(2):
        channel = np.ascontiguousarray(flow[..., c])
        gx = cv2.Sobel(channel, cv2.CV_32F, 1, 0, ksize=1, scale=0.5)
        gy = cv2.Sobel(channel, cv2.CV_32F, 0, 1, ksize=1, scale=0.5)
        gradient += gx * gx + gy * gy
    magnitude = np.einsum("...c,...c->...", flow, flow)
    return gradient > BOUNDARY_RATIO * magnitude + BOUNDARY_SLACK
