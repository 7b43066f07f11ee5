"""The reference image of one layer: the source blurred for the brush, its gradients, distances.

Two readings of the blur (the style's ``blur_kernel``):

* "author", the author's program (``IntImage.gaussianBlur``), which made the paper's figures: a
  standard deviation s = f_sigma R / 6, taps exp(-(x - c)^2 / (2 pi s^2)) (an effective sigma
  of sqrt(pi) s, 0.148 R at f_sigma = 0.5) over max(3, int(8 s)) pixels, normalized, and no
  blur at all when the 3-tap kernel's end tap is under 0.01 (R = 2 at f_sigma = 0.5);
* "text", the paper's text: a Gaussian of sigma = f_sigma R.

Either may be replaced by Perona-Malik diffusion of the same extent (the paper's footnote 3).
Stroke directions come from the Sobel gradient of its luminance L = 0.30 R + 0.59 G + 0.11 B
(footnote 6), on the 0..255 scale. Colour distances are Euclidean, in RGB (0..255) or in CIE
LUV scaled so that L spans 0..255 like the RGB channels (footnote 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ..style import Style

LUMINANCE = np.array([0.30, 0.59, 0.11], dtype=np.float32)
# Perona-Malik: time step per iteration and edge sensitivity (grey levels). OpenCV's scheme
# moves each pixel towards its 8 neighbours, which is stable for steps up to 1/8.
DIFFUSION_STEP = 0.1
DIFFUSION_EDGE = 12.0
# Beyond this sigma, diffusion runs on a proportionally smaller image (at most 27 iterations).
MAX_DIFFUSION_SIGMA = 4.0
LUV_SCALE = 2.55


@dataclass(frozen=True, eq=False)
class Reference:
    """One layer's reference: colours, gradient and the colour space distances are taken in."""

    image: np.ndarray  # H x W x 3 uint8 RGB: the smoothed source, rounded
    gradient: np.ndarray  # 2 x H x W float32: d/dx and d/dy of luminance, Sobel scale
    features: np.ndarray  # H x W x 3: the image in the distance's colour space
    distance: str

    @property
    def shape(self) -> tuple[int, int]:
        return self.image.shape[:2]

    def features_at(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Colours at some pixels in the distance's colour space, N x 3 float32."""
        return self.features[rows, cols].astype(np.float32)

    def gradient_at(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """The luminance gradient at some pixels, N x 2 float64."""
        return self.gradient[:, rows, cols].T.astype(np.float64)


def author_taps(radius: float, blur: float) -> np.ndarray | None:
    """The author's blur kernel for a brush of ``radius`` (None: the image is kept as is)."""
    std = blur * radius / 6  # "to make the blurFac consistent with the previous version"
    if std <= 0:
        return None
    length = max(3, int(8 * std))
    taps = np.exp(-((np.arange(length) - length // 2) ** 2) / (2 * math.pi * std * std))
    taps /= taps.sum()
    return None if length == 3 and taps[0] < 0.01 else taps.astype(np.float32)


def blur_sigma(radius: float, style: Style) -> float:
    """The standard deviation of the reference's blur for a brush of ``radius``."""
    if style.blur_kernel == "text":
        return style.blur * radius
    if author_taps(radius, style.blur) is None:
        return 0.0
    return math.sqrt(math.pi) * style.blur * radius / 6


def smooth(source: np.ndarray, sigma: float, method: str = "gaussian",
           taps: np.ndarray | None = None) -> np.ndarray:
    """The source (H x W x 3 uint8) smoothed to about ``sigma`` pixels, as float32 0..255.

    ``taps``, when given, is the separable kernel of a Gaussian blur (anchored at its middle
    tap, as the author's convolution is) in place of one of ``sigma``.
    """
    if method == "diffusion" and sigma > 0:
        return _diffuse(source, sigma).astype(np.float32)
    image = source.astype(np.float32)
    if taps is not None:
        cv2.sepFilter2D(image, -1, taps, taps, dst=image, borderType=cv2.BORDER_REFLECT)
    elif sigma > 0:
        cv2.GaussianBlur(image, (0, 0), sigmaX=sigma, sigmaY=sigma, dst=image,
                         borderType=cv2.BORDER_REFLECT)
    return image


def _diffuse(source: np.ndarray, sigma: float) -> np.ndarray:
    """Perona-Malik diffusion that spreads like a Gaussian of ``sigma`` (uint8 in and out)."""
    if sigma > MAX_DIFFUSION_SIGMA:
        # The iterations grow with sigma^2: diffuse a smaller image instead and scale it back.
        height, width = source.shape[:2]
        factor = sigma / MAX_DIFFUSION_SIGMA
        size = (max(2, round(width / factor)), max(2, round(height / factor)))
        small = cv2.resize(source, size, interpolation=cv2.INTER_AREA)
        return cv2.resize(_diffuse(small, MAX_DIFFUSION_SIGMA), (width, height),
                          interpolation=cv2.INTER_LINEAR)
    # With unit weights, an iteration over 8 neighbours spreads like a Gaussian of
    # variance 6 * step along each axis.
    iterations = max(1, math.ceil(sigma * sigma / (6 * DIFFUSION_STEP)))
    # From its second iteration on, OpenCV reads black outside the image: pad by
    # reflection farther than that can travel (a pixel per iteration), then crop.
    pad = iterations
    padded = cv2.copyMakeBorder(np.ascontiguousarray(source), pad, pad, pad, pad,
                                cv2.BORDER_REFLECT)
    # OpenCV's edge sensitivity is on the 0..1 scale (per channel of a grey edge).
    smoothed = cv2.ximgproc.anisotropicDiffusion(
        padded, DIFFUSION_STEP, DIFFUSION_EDGE / 255.0, iterations)
    return smoothed[pad:-pad, pad:-pad]


def to_features(rgb: np.ndarray, distance: str) -> np.ndarray:
    """RGB (0..255) in the colour space that ``distance`` measures in (RGB comes back as is)."""
    if distance == "luv":
        return cv2.cvtColor(np.ascontiguousarray(rgb, dtype=np.float32) / 255.0,
                            cv2.COLOR_RGB2Luv) * LUV_SCALE
    return rgb


def luminance_gradient(luminance: np.ndarray) -> np.ndarray:
    """Sobel gradient (d/dx, d/dy) of a float32 luminance image, 2 x H x W."""
    gradient = np.empty((2, *luminance.shape), dtype=np.float32)
    for axis, (dx, dy) in enumerate(((1, 0), (0, 1))):
        cv2.Sobel(luminance, cv2.CV_32F, dx, dy, dst=gradient[axis], ksize=3,
                  borderType=cv2.BORDER_REPLICATE)
    return gradient


def build_reference(source: np.ndarray, radius: float, style: Style) -> Reference:
    """The reference image for the layer of brush ``radius``."""
    taps = author_taps(radius, style.blur) if style.blur_kernel == "author" else None
    smoothed = smooth(source, blur_sigma(radius, style), style.smoothing, taps)
    luminance = smoothed @ LUMINANCE
    image = np.clip(np.rint(smoothed, out=smoothed), 0, 255, out=smoothed).astype(np.uint8)
    del smoothed  # the float image is the largest array here: free it before the gradient
    return Reference(image=image, gradient=luminance_gradient(luminance),
                     features=to_features(image, style.distance), distance=style.distance)


def distance(a: np.ndarray, b: np.ndarray, *, scratch: bool = False) -> np.ndarray:
    """Euclidean distance over the last axis (colours already in one feature space).

    With ``scratch``, ``a`` (float32) is overwritten to save a copy of a whole image.
    """
    if scratch:
        diff = np.subtract(a, b, out=a, dtype=np.float32)
    else:
        diff = np.asarray(a, dtype=np.float32) - np.asarray(b, dtype=np.float32)
    return np.sqrt(np.einsum("...c,...c->...", diff, diff))
