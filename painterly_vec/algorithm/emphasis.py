"""Emphasis: where a painting spends its fine strokes.

The paper places detail where the source has "spatial energy" and leaves other choices of
emphasis to semantic interpretation or to a human user (section 2.1). An emphasis map is a grey
image over the photo, white where detail matters most. It scales the threshold of every grid
cell (see :mod:`.planner`): the style's ``emphasis`` strength s makes a cell of
emphasis e (0 black .. 1 white) paint at T * 2^(s (LOOSEN (1 - e) - SHARPEN e)): at s = 1, twice
T on black and T / 16 on white, T itself at e = 0.2. The background, which is most of a photo,
loosens a little and pays for the few cells that sharpen much. Where that would add strokes
(faces filling the frame), the thresholds are raised evenly until the strokes estimated as
T^-STROKE_SLOPE per cell are those without a map, so that emphasis moves strokes rather than
adds them. The first layer still covers every pixel, as bare canvas is infinitely far from any
reference.

A map is held as 8-bit grey at the photo's size, so that the map written out
(``--emphasis-out``) paints the same strokes when it is read back. ``auto`` finds it in the
photo: faces from the Haar cascades inside OpenCV's wheel (frontal, or where it finds none,
profile both ways round) and spectral-residual saliency from opencv-contrib, combined and
smoothed, on a copy of at most :data:`ANALYSIS_SIDE` pixels (so its time does not grow with the
photo).
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import cv2
import numpy as np

from ..base.limits import DEFAULT_MAX_PIXELS
from ..errors import InputError
from ..formats.images import convert_to_rgb8, decode_image, read_image_bytes

# log2 of the threshold's factor on black, and of its inverse on white, at strength 1. Measured
# on astronaut in Impressionist (bench/bench_emphasis.py): 1 and 4 paint the face's features
# with fewer strokes than no map (2% before the raising below, 7% with it); at 1 and 3 the face
# is coarser, and less than 1 costs strokes over the whole background.
LOOSEN = 1.0
SHARPEN = 4.0
# Strokes fall about as T^-STROKE_SLOPE: painted at 2^(+-1/2) T, astronaut has 0.79 and 1.21
# times the strokes (a slope of 0.6), the LFW grid 0.72 and 1.39 (0.95). A map's thresholds are
# raised until that estimate is the count without a map. A geometric mean of T (a slope of 0)
# let the LFW grid, faces nearly everywhere, paint 31% more strokes: a cell loosened gives back
# fewer strokes than one sharpened as much takes. At 0.5 it paints 13% more, at 1 the face
# detail gained falls by a third.
STROKE_SLOPE = 0.7
# The analysis copy's longer side: its smallest face sought (below) is the cascades' 20-pixel
# window, and the cascades' time grows with its pixels.
ANALYSIS_SIDE = 200
# Faces: the frontal and profile cascades OpenCV ships (alt2 is the smallest frontal one, and
# the quickest to load); a face smaller than this share of the analysis copy's shorter side is
# not looked for (smaller ones take most of the time).
FRONTAL = "haarcascade_frontalface_alt2.xml"
PROFILE = "haarcascade_profileface.xml"
FACE_SCALE_STEP = 1.3
FACE_NEIGHBOURS = 4
MIN_FACE_SHARE = 1 / 10
# Saliency counts for at most this much emphasis: a detected face is worth more.
SALIENCY_WEIGHT = 0.6
# The map's smoothing, as a share of the analysis copy's longer side.
SMOOTHING = 0.02


def threshold_scale(emphasis: np.ndarray, strength: float,
                    shape: tuple[int, int]) -> np.ndarray:
    """The threshold's factor per pixel of a grid of ``shape`` (height, width) from an 8-bit
    map (any size of the same aspect ratio), at ``strength`` in [0, 1]."""
    height, width = shape
    if emphasis.shape != (height, width):
        emphasis = cv2.resize(emphasis, (width, height), interpolation=cv2.INTER_AREA)
    level = emphasis.astype(np.float32) * np.float32(1 / 255)
    exponent = np.float32(strength) * (LOOSEN - (LOOSEN + SHARPEN) * level)
    # Raised evenly until mean(scale^-STROKE_SLOPE) is at most 1: strokes held at about the
    # count without a map. Measured from the lowest exponent, so that a uniform map is 1 exactly.
    lowest = float(exponent.min())
    spread = np.exp2(np.float64(-STROKE_SLOPE) * (exponent - np.float32(lowest)))
    exponent += np.float32(max(0.0, np.log2(spread.mean()) / STROKE_SLOPE - lowest))
    return np.exp2(exponent)


def as_map(image: np.ndarray) -> np.ndarray:
    """An emphasis map (H x W uint8) from a grey, RGB or RGBA array of any type that
    :func:`~painterly_vec.formats.images.convert_to_rgb8` takes (floats as 0..1). Transparent is no
    emphasis: a mask painted on a transparent layer emphasizes where it was painted."""
    array = np.asarray(image)
    if array.dtype in (np.uint8, np.uint16) and (array.ndim == 2 or array.shape[2] in (3, 4)):
        return _decoded_as_map(array)
    if array.ndim == 3 and array.shape[2] in (2, 4):  # grey or RGB with alpha: over black
        colour, alpha = array[..., :-1], array[..., -1]
        grey = as_map(colour).astype(np.float32)
        opaque = convert_to_rgb8(alpha)[0][..., 0].astype(np.float32) / 255
        return np.rint(grey * opaque).astype(np.uint8)
    rgb, _ = convert_to_rgb8(array)
    return cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)


def _decoded_as_map(array: np.ndarray) -> np.ndarray:
    """:func:`as_map` of an image as files decode (8 or 16 bits, grey, RGB or RGBA), with no
    copy larger than a grey one: a 100-megapixel map costs about what its decoded pixels do.
    Each channel is brought to 8 bits before the grey is taken, as the general path does."""

    def eight_bits(channel: np.ndarray) -> np.ndarray:  # x / 257, rounded: as convert_to_rgb8
        return channel if channel.dtype == np.uint8 else cv2.convertScaleAbs(channel,
                                                                              alpha=1 / 257)

    if array.ndim == 2:
        return np.ascontiguousarray(eight_bits(array))
    colour = cv2.merge([eight_bits(np.ascontiguousarray(array[..., c])) for c in range(3)])
    grey = cv2.cvtColor(colour, cv2.COLOR_RGB2GRAY)
    del colour
    if array.shape[2] == 4:  # over black: transparent is no emphasis
        alpha = eight_bits(np.ascontiguousarray(array[..., 3]))
        grey = cv2.multiply(grey, alpha, scale=1 / 255)
    return grey


def fit_map(emphasis: np.ndarray, height: int, width: int,
            name: str = "the emphasis map") -> tuple[np.ndarray, list[str]]:
    """The map resized to the photo's size, and notes on what was odd about it: another
    aspect ratio (stretched to fit), no emphasis anywhere."""
    notes = []
    map_height, map_width = emphasis.shape
    # A map of the same shape at another size rounds its height to within a pixel.
    if abs(map_height - map_width * height / width) > 1 and \
            abs(map_width - map_height * width / height) > 1:
        notes.append(f"{name} is {map_width} x {map_height}, another shape than the photo's "
                     f"{width} x {height}: stretched to fit")
    if not emphasis.any():
        notes.append(f"{name} is all black: no emphasis anywhere, every cell at the most "
                     "loose threshold")
    if emphasis.shape != (height, width):
        shrink = map_height * map_width > height * width
        emphasis = cv2.resize(emphasis, (width, height),
                              interpolation=cv2.INTER_AREA if shrink else cv2.INTER_LINEAR)
    return emphasis, notes


def read_map(path: Path, height: int, width: int,
             max_pixels: int = DEFAULT_MAX_PIXELS) -> tuple[np.ndarray, list[str]]:
    """The emphasis map in an image file, fitted to a photo of ``height`` x ``width`` (see
    :func:`fit_map`); the file is bound by ``max_pixels`` as the photo is."""
    return fit_map(load_map(path, max_pixels), height, width, f"emphasis map {str(path)!r}")


def load_map(path: Path, max_pixels: int = DEFAULT_MAX_PIXELS) -> np.ndarray:
    """The emphasis map in an image file, at its own size (see :func:`read_map`)."""
    return decode_map(read_map_bytes(path, max_pixels), str(path), max_pixels)


def read_map_bytes(path: Path, max_pixels: int = DEFAULT_MAX_PIXELS) -> bytes:
    """A map file's bytes, refused as a photo's would be (beyond the budget, not a file) before
    it is read whole; for a batch, whose caller reads the maps and its workers decode them."""
    with _named_map(str(path)):
        return read_image_bytes(path, max_pixels)


def decode_map(data: bytes, name: str, max_pixels: int = DEFAULT_MAX_PIXELS) -> np.ndarray:
    """The emphasis map in the bytes of the image file ``name``, at its own size: what
    :func:`load_map` gives for that file."""
    with _named_map(name):
        return as_map(decode_image(data, name, max_pixels))


@contextmanager
def _named_map(name: str) -> Iterator[None]:
    """An :class:`InputError` about ``name`` says it is the emphasis map."""
    said = f"emphasis map {name!r}"
    try:
        yield
    except InputError as error:  # "input 'x.png' is empty": say which input
        renamed = error.replaced(f"input {name!r}", said)
        parts = renamed.parts if said in str(renamed) else (f"{said}: ", *error.parts)
        raise InputError(*parts) from None


# The cascades as read (their XML takes longer to read than a search of a small photo), kept
# for every later map of the process: a video's frames, a batch worker's photos, the studio's
# paintings (each in a thread of its own). A CascadeClassifier keeps its working buffers in
# itself, so a search holds its cascade's lock.
_CASCADES: dict[str, tuple[cv2.CascadeClassifier, threading.Lock]] = {}
_READING = threading.Lock()


def _cascade(name: str) -> tuple[cv2.CascadeClassifier, threading.Lock]:
    """OpenCV's bundled cascade ``name``, read once per process, and the lock of its use."""
    with _READING:
        if name not in _CASCADES:
            folder = cv2.data.haarcascades  # type: ignore[attr-defined]  # not in OpenCV's stubs
            cascade = cv2.CascadeClassifier(folder + name)
            if cascade.empty():
                raise InputError("OpenCV's face cascades are missing from its installation")
            _CASCADES[name] = cascade, threading.Lock()
        return _CASCADES[name]


def _search(name: str, grey: np.ndarray, side: int,
            flipped: bool = False) -> list[tuple[int, int, int, int]]:
    """The boxes (x, y, w, h) the cascade ``name`` finds in a grey image, at least ``side``
    pixels; ``flipped``: in its mirror image, given in the image's own pixels."""
    view = np.ascontiguousarray(grey[:, ::-1]) if flipped else grey
    cascade, lock = _cascade(name)
    with lock:
        boxes = cascade.detectMultiScale(view, FACE_SCALE_STEP, FACE_NEIGHBOURS,
                                         minSize=(side, side))
    width = grey.shape[1]
    return [(width - x - w if flipped else x, y, w, h)
            for x, y, w, h in np.reshape(boxes, (-1, 4)).tolist()]


def find_faces(grey: np.ndarray) -> np.ndarray:
    """Face boxes (x, y, w, h) found in a grey image, sorted: frontal ones, or where there are
    none, profiles facing either way (two more searches, the costlier cascade)."""
    side = max(8, round(min(grey.shape) * MIN_FACE_SHARE))
    found = _search(FRONTAL, grey, side)
    if not found:
        found = _search(PROFILE, grey, side) + _search(PROFILE, grey, side, flipped=True)
    return np.array(sorted(found), dtype=np.int64).reshape(-1, 4)


def face_boxes(image: np.ndarray) -> np.ndarray:
    """The faces found in an RGB uint8 image, as boxes (x, y, w, h) in its pixels."""
    _, grey, factor = _analysis_copy(image)
    return np.rint(find_faces(grey) / factor).astype(np.int64)


def auto_emphasis(image: np.ndarray) -> np.ndarray:
    """The automatic emphasis map of an RGB uint8 image, at the image's size."""
    height, width = image.shape[:2]
    small, grey, _ = _analysis_copy(image)
    level = np.maximum(face_map(find_faces(grey), grey.shape),
                       SALIENCY_WEIGHT * saliency(small))
    sigma = SMOOTHING * max(grey.shape)
    level = cv2.GaussianBlur(level, (0, 0), sigma, borderType=cv2.BORDER_REFLECT)
    level = cv2.resize(level, (width, height), interpolation=cv2.INTER_LINEAR)
    return np.clip(np.rint(level * 255), 0, 255).astype(np.uint8)


def _analysis_copy(image: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """The image at most :data:`ANALYSIS_SIDE` pixels long, its equalized grey (which the
    cascades were trained on) and the factor it was scaled by."""
    height, width = image.shape[:2]
    factor = min(1.0, ANALYSIS_SIDE / max(height, width))
    size = (max(2, round(width * factor)), max(2, round(height * factor)))
    small = cv2.resize(image, size, interpolation=cv2.INTER_AREA) if factor < 1 else image
    grey = cv2.equalizeHist(cv2.cvtColor(small, cv2.COLOR_RGB2GRAY))
    return small, grey, size[0] / width


def face_map(boxes: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """1 over each face (an ellipse a little larger than its box, which runs from the brows
    to the mouth), fading out over a fifth of the face's width."""
    level = np.zeros(shape, dtype=np.float32)
    for x, y, w, h in boxes.tolist():
        face = np.zeros(shape, dtype=np.float32)
        centre = (round(x + w / 2), round(y + 0.45 * h))
        cv2.ellipse(face, centre, (round(0.6 * w), round(0.8 * h)), 0, 0, 360, 1.0, -1)
        soft = cv2.GaussianBlur(face, (0, 0), 0.2 * w)
        np.maximum(level, soft / max(float(soft.max()), 1e-6), out=level)
    return level


def saliency(rgb: np.ndarray) -> np.ndarray:
    """Spectral-residual saliency (Hou and Zhang 2007) in 0..1, its 99th percentile at 1."""
    # opencv-contrib's module, which OpenCV's type stubs leave out.
    detector = cv2.saliency.StaticSaliencySpectralResidual_create()  # type: ignore[attr-defined]
    ok, found = detector.computeSaliency(np.ascontiguousarray(rgb[..., ::-1]))
    if not ok:
        return np.zeros(rgb.shape[:2], dtype=np.float32)
    found = np.asarray(found, dtype=np.float32)
    top = float(np.percentile(found, 99))
    return np.clip(found / top, 0, 1) if top > 0 else np.zeros_like(found)


def emphasis_map(spec: str | Path | np.ndarray, image: np.ndarray, *,
                 max_pixels: int = DEFAULT_MAX_PIXELS) -> tuple[np.ndarray, list[str]]:
    """The emphasis map (H x W uint8, the image's size) that ``spec`` names, and notes on it.

    Parameters
    ----------
    spec : "auto", str, Path or ndarray
        ``"auto"`` (found in ``image``: faces and salient regions), an image file's path, or
        an array (grey, RGB or RGBA; floats as 0..1), resized to the image when it is
        another size.
    image : ndarray
        The photo the map is for, H x W x 3 uint8 RGB.
    max_pixels : int
        A map file of more pixels is refused (from its header) before it is decoded.

    Returns
    -------
    emphasis : ndarray
        H x W uint8, white where the finest strokes go.
    notes : list of str
        What was odd about a given map (another aspect ratio, stretched to fit; all black);
        empty for ``"auto"``.

    Examples
    --------
    >>> import numpy as np
    >>> image = np.zeros((20, 30, 3), np.uint8)
    >>> found, notes = emphasis_map(np.ones((10, 15)), image)
    >>> found.shape, int(found.min()), notes
    ((20, 30), 255, [])
    """
    height, width = image.shape[:2]
    if isinstance(spec, np.ndarray):
        return fit_map(as_map(spec), height, width)
    if isinstance(spec, str) and spec == "auto":
        return auto_emphasis(image), []
    return read_map(Path(spec), height, width, max_pixels)


def encode_map(emphasis: np.ndarray) -> bytes:
    """PNG bytes of an emphasis map (8-bit grey)."""
    ok, data = cv2.imencode(".png", emphasis)
    if not ok:
        raise InputError("could not encode the emphasis map as PNG")
    return data.tobytes()
