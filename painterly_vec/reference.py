"""The reference image of one layer: the source blurred for the brush, its gradients, distances.

The reference is the source convolved with a Gaussian of sigma = f_sigma * R (or smoothed by
Perona-Malik diffusion of the same extent, the paper's footnote 3). Stroke directions come from
the Sobel gradient of its luminance L = 0.30 R + 0.59 G + 0.11 B (footnote 6), on the 0..255
scale. Colour distances are Euclidean, in RGB (0..255) or in CIE LUV scaled so that L spans
0..255 like the RGB channels (footnote 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from .style import Style

LUMINANCE = np.array([0.30, 0.59, 0.11], dtype=np.float32)
# Perona-Malik: time step per iteration and edge sensitivity (grey levels).
DIFFUSION_STEP = 0.2
DIFFUSION_EDGE = 12.0
LUV_SCALE = 2.55


@dataclass(frozen=True, eq=False)
class Reference:
    """One layer's reference: colours, gradient and the colour space distances are taken in."""

    image: np.ndarray  # H x W x 3 float32, RGB 0..255
    features: np.ndarray  # H x W x 3 float32, the image in the distance's colour space
    gradient: np.ndarray  # H x W x 2 float32, (d/dx, d/dy) of luminance, Sobel scale
    distance: str

    @property
    def shape(self) -> tuple[int, int]:
        return self.image.shape[:2]


def blur_sigma(radius: float, style: Style) -> float:
    """The standard deviation of the reference's blur for a brush of ``radius``."""
    return style.blur * radius


def smooth(source: np.ndarray, sigma: float, method: str = "gaussian") -> np.ndarray:
    """The source (H x W x 3 uint8) smoothed to about ``sigma`` pixels, as float32 0..255."""
    if sigma <= 0:
        return source.astype(np.float32)
    if method == "diffusion":
        # Diffusion for time t spreads like a Gaussian of sigma^2 = 2 t.
        iterations = max(1, math.ceil(sigma * sigma / (2 * DIFFUSION_STEP)))
        smoothed = cv2.ximgproc.anisotropicDiffusion(
            np.ascontiguousarray(source), DIFFUSION_STEP, DIFFUSION_EDGE, iterations)
        return smoothed.astype(np.float32)
    return cv2.GaussianBlur(source.astype(np.float32), (0, 0), sigmaX=sigma, sigmaY=sigma,
                            borderType=cv2.BORDER_REFLECT)


def to_features(rgb: np.ndarray, distance: str) -> np.ndarray:
    """RGB (float32 0..255) in the colour space that ``distance`` measures in."""
    if distance == "luv":
        return cv2.cvtColor(np.ascontiguousarray(rgb, dtype=np.float32) / 255.0,
                            cv2.COLOR_RGB2Luv) * LUV_SCALE
    return np.asarray(rgb, dtype=np.float32)


def luminance_gradient(image: np.ndarray) -> np.ndarray:
    """Sobel gradient (d/dx, d/dy) of the luminance of an RGB float image, H x W x 2."""
    lum = image @ LUMINANCE
    gx = cv2.Sobel(lum, cv2.CV_32F, 1, 0, ksize=3, borderType=cv2.BORDER_REPLICATE)
    gy = cv2.Sobel(lum, cv2.CV_32F, 0, 1, ksize=3, borderType=cv2.BORDER_REPLICATE)
    return np.stack([gx, gy], axis=-1)


def build_reference(source: np.ndarray, radius: float, style: Style) -> Reference:
    """The reference image for the layer of brush ``radius``."""
    image = smooth(source, blur_sigma(radius, style), style.smoothing)
    return Reference(image=image, features=to_features(image, style.distance),
                     gradient=luminance_gradient(image), distance=style.distance)


def distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Euclidean distance over the last axis (colours already in one feature space)."""
    diff = np.asarray(a, dtype=np.float32) - np.asarray(b, dtype=np.float32)
    return np.sqrt(np.einsum("...c,...c->...", diff, diff))
