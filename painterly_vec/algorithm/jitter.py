"""Colour jitter (the paper's j_h, j_s, j_v, j_r, j_g, j_b).

Each factor j moves its component by a uniform offset j * (u - 0.5) of the component's whole
range: hue by up to j / 2 of the colour wheel (wrapping), saturation and value by up to j / 2 of
0..1, red, green and blue by up to j / 2 of 0..255; results are clamped. HSV jitter comes first.
"""

from __future__ import annotations

import cv2
import numpy as np

from ..style import Style


def jitter_colors(colors: np.ndarray, style: Style, u: np.ndarray) -> np.ndarray:
    """Jittered colours (m x 3 uint8) from colours (m x 3, 0..255) and uniforms u (m x 6)."""
    rgb = np.asarray(colors, dtype=np.float32).reshape(-1, 3)
    if not len(rgb):  # cvtColor refuses empty images
        return np.zeros((0, 3), dtype=np.uint8)
    offsets = (u.astype(np.float32) - 0.5) * np.array(
        [style.jitter_h, style.jitter_s, style.jitter_v,
         style.jitter_r, style.jitter_g, style.jitter_b], dtype=np.float32)
    if (style.jitter_h or style.jitter_s or style.jitter_v) and len(rgb):
        hsv = cv2.cvtColor((rgb / 255.0)[None], cv2.COLOR_RGB2HSV)[0]
        hsv[:, 0] = np.mod(hsv[:, 0] + 360.0 * offsets[:, 0], 360.0)
        hsv[:, 1:] = np.clip(hsv[:, 1:] + offsets[:, 1:3], 0.0, 1.0)
        rgb = cv2.cvtColor(hsv[None], cv2.COLOR_HSV2RGB)[0] * 255.0
    rgb = rgb + 255.0 * offsets[:, 3:]
    return np.clip(np.rint(rgb), 0, 255).astype(np.uint8)
