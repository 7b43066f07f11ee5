"""Reading images and bringing them to 8-bit RGB."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from .errors import InputError

EXAMPLES = ("astronaut", "chelsea", "coffee", "rocket", "motorcycle_left")


def as_rgb8(image: np.ndarray) -> np.ndarray:
    """An H x W x 3 uint8 RGB copy of a grey, RGB or RGBA image (8-bit, 16-bit or float 0..1).

    RGBA is composited over white; 16-bit values are scaled to 8 bits.
    """
    array = np.asarray(image)
    if array.ndim == 3 and array.shape[2] == 1:
        array = array[..., 0]
    if array.ndim not in (2, 3) or (array.ndim == 3 and array.shape[2] not in (3, 4)):
        raise InputError(f"an image must be H x W, H x W x 3 or H x W x 4, not {array.shape}")
    if array.shape[0] < 2 or array.shape[1] < 2:
        raise InputError(f"the image is {array.shape[1]} x {array.shape[0]} pixels; "
                         "it needs at least 2 x 2")
    if array.dtype == np.uint8 and array.ndim == 3 and array.shape[2] == 3:
        return np.array(array)
    if array.dtype == np.uint8:
        values = array.astype(np.float32)
    elif array.dtype == np.uint16:
        values = array.astype(np.float32) / 257.0
    elif np.issubdtype(array.dtype, np.floating):
        values = np.clip(np.nan_to_num(array.astype(np.float32)), 0.0, 1.0) * 255.0
    elif array.dtype == np.bool_ or np.issubdtype(array.dtype, np.integer):
        values = np.clip(array, 0, 255).astype(np.float32)
    else:
        raise InputError(f"cannot paint an image of type {array.dtype}")
    if values.ndim == 2:
        values = np.repeat(values[..., None], 3, axis=2)
    elif values.shape[2] == 4:
        alpha = values[..., 3:] / 255.0
        values = values[..., :3] * alpha + 255.0 * (1.0 - alpha)
    return np.clip(np.rint(values), 0, 255).astype(np.uint8)


def describe_conversion(image: np.ndarray) -> str | None:
    """A short note on what :func:`as_rgb8` does to this image, or None if it is 8-bit RGB."""
    notes = []
    if image.dtype == np.uint16:
        notes.append("16-bit, reduced to 8 bits")
    if image.ndim == 2 or (image.ndim == 3 and image.shape[2] == 1):
        notes.append("grey, painted as RGB")
    elif image.ndim == 3 and image.shape[2] == 4:
        notes.append("RGBA, composited over white")
    return "; ".join(notes) or None


def read_image(path: Path) -> np.ndarray:
    """The image at ``path`` as stored (grey, RGB or RGBA; 8 or 16 bits), channels in RGB order."""
    if not path.exists():
        raise InputError(f"input {str(path)!r} does not exist")
    if path.is_dir():
        raise InputError(f"input {str(path)!r} is a folder, not an image")
    try:
        data = np.fromfile(path, dtype=np.uint8)
    except OSError as error:
        raise InputError(f"cannot read {str(path)!r}: {error.strerror or error}") from None
    if data.size == 0:
        raise InputError(f"input {str(path)!r} is empty")
    # JPEG has no alpha and often an EXIF orientation, which only the colour mode applies.
    is_jpeg = data[:3].tobytes() == b"\xff\xd8\xff"
    try:
        image = cv2.imdecode(data, cv2.IMREAD_COLOR if is_jpeg else cv2.IMREAD_UNCHANGED)
    except cv2.error as error:  # e.g. a header that claims more pixels than OpenCV allows
        raise InputError(f"input {str(path)!r} cannot be decoded: {error.err}") from None
    if image is None:
        raise InputError(f"input {str(path)!r} is not an image OpenCV can read "
                         "(or the file is corrupt)")
    if image.ndim == 3 and image.shape[2] == 3:
        image = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
    elif image.ndim == 3 and image.shape[2] == 4:
        image = cv2.cvtColor(image, cv2.COLOR_BGRA2RGBA)
    if image.shape[0] < 2 or image.shape[1] < 2:
        raise InputError(f"input {str(path)!r} is {image.shape[1]} x {image.shape[0]} pixels; "
                         "it needs at least 2 x 2")
    return image


def example_image(name: str) -> np.ndarray:
    """One of the photographs that scikit-image ships (no download), as RGB."""
    import skimage.data

    if name not in EXAMPLES:
        raise InputError(f"unknown example {name!r}; choose one of {', '.join(EXAMPLES)}")
    return as_rgb8(getattr(skimage.data, name)())
