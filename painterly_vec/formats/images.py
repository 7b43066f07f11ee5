"""Reading images and bringing them to 8-bit RGB."""

from __future__ import annotations

import contextlib
import io
import os
import struct
import warnings
import zlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from ..base.input_files import open_regular_file, read_at_most
from ..base.limits import DEFAULT_MAX_PIXELS, check_input_pixels, max_file_bytes
from ..errors import InputError, Setting

EXAMPLES = ("astronaut", "chelsea", "coffee", "rocket", "motorcycle_left")
# The file types taken from folders and globs of images.
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm")


@contextlib.contextmanager
def _header(path: Path | BinaryIO) -> Iterator[Any]:
    """Pillow's reading of an image file's header, pixels not decoded (None if Pillow is
    missing or cannot make sense of it: OpenCV may still read the file, under its own limit of
    2^30 pixels). Pillow's own bomb check is off: ours names the size."""
    try:
        from PIL import Image
    except ImportError:  # Pillow comes with scikit-image; without it, no header check
        yield None
        return
    saved = Image.MAX_IMAGE_PIXELS
    Image.MAX_IMAGE_PIXELS = None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                opened = Image.open(path)
            except Exception:  # any header Pillow cannot read: let the decoder judge it
                opened = None
            if opened is None:
                yield None
            else:
                with opened:
                    yield opened
    finally:
        Image.MAX_IMAGE_PIXELS = saved


def image_header_size(path: Path | BinaryIO) -> tuple[int, int] | None:
    """An image file's (or in-memory file's) width and height from its header, without
    decoding its pixels; None when Pillow does not know the format."""
    with _header(path) as image:
        return None if image is None else (int(image.size[0]), int(image.size[1]))


def header_notes(path: Path | BinaryIO) -> list[str]:
    """What an image file's header says that painting it changes: several frames or pages (an
    animated GIF, PNG or WebP, a multi-page TIFF: the first is painted), or CMYK colours
    (converted to RGB). Empty when Pillow cannot read the header."""
    with _header(path) as image:
        notes = []
        try:
            if image is not None and image.mode == "CMYK":
                notes.append("CMYK, converted to RGB")
            if getattr(image, "is_animated", False):  # reads on into the file: may fail
                notes.append("animated (or of several pages): painting its first frame")
        except Exception:  # a header Pillow cannot read says nothing
            return []
        return notes


def as_rgb8(image: np.ndarray) -> np.ndarray:
    """An H x W x 3 uint8 RGB image from a grey, RGB or RGBA array of any common type.

    See :func:`convert_to_rgb8`; an 8-bit RGB array is returned as it is.
    """
    return convert_to_rgb8(image)[0]


def convert_to_rgb8(image: np.ndarray) -> tuple[np.ndarray, str | None]:
    """The image as H x W x 3 uint8 RGB, and a short note on what was done to it (or None).

    Grey becomes RGB, RGBA is composited over white, 16-bit is scaled to 8 bits, booleans
    become black and white, floats are read as 0..1 (or as 0..255 if any value exceeds 1) and
    other integers are stretched to 0..255 when they leave that range.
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
        return np.ascontiguousarray(array), None
    values, note = _to_0_255(array)
    notes = [note] if note else []
    if values.ndim == 2:
        values = np.repeat(values[..., None], 3, axis=2)
        notes.append("grey, painted as RGB")
    elif values.shape[2] == 4:
        alpha = values[..., 3:] / 255.0
        values = values[..., :3] * alpha + 255.0 * (1.0 - alpha)
        notes.append("transparent, composited over white")
    rgb = np.clip(np.rint(values), 0, 255).astype(np.uint8)
    return rgb, "; ".join(notes) or None


def _to_0_255(array: np.ndarray) -> tuple[np.ndarray, str | None]:
    """Values as float32 on the 0..255 scale, and a note when the scale had to be guessed."""
    if array.dtype == np.uint8:
        return array.astype(np.float32), None
    if array.dtype == np.uint16:
        return array.astype(np.float32) / 257.0, "16-bit, reduced to 8 bits"
    if array.dtype == np.bool_:
        return array.astype(np.float32) * 255.0, "black and white"
    if np.issubdtype(array.dtype, np.floating):
        values = np.nan_to_num(array.astype(np.float32), nan=0.0, posinf=1.0, neginf=0.0)
        if values.max() <= 1.0:
            return np.clip(values, 0.0, 1.0) * 255.0, None
        return np.clip(values, 0.0, 255.0), "floating point above 1, read as 0..255"
    if np.issubdtype(array.dtype, np.integer):
        low, high = int(array.min()), int(array.max())
        if low >= 0 and high <= 255:
            return array.astype(np.float32), None
        span = max(high - low, 1)
        return ((array.astype(np.float64) - low) * (255.0 / span)).astype(np.float32), \
            f"{array.dtype} values, stretched to 0..255"
    raise InputError(f"cannot paint an image of type {array.dtype}")


def read_image(path: Path, max_pixels: int = DEFAULT_MAX_PIXELS) -> np.ndarray:
    """The image at ``path`` as stored (grey, RGB or RGBA, any sample type), in RGB order.

    Its size is read from the header first: :class:`InputError`, before any decoding, if it
    has more than ``max_pixels`` pixels (see :func:`read_image_bytes` for the file itself).
    """
    return decode_image(read_image_bytes(path, max_pixels), str(path), max_pixels)


def read_image_bytes(path: Path, max_pixels: int = DEFAULT_MAX_PIXELS) -> bytes:
    """The bytes of the image file at ``path``: a regular file (a FIFO or a device is refused
    by its kind, unread) of at most :func:`~painterly_vec.base.limits.max_file_bytes` bytes."""
    most = max_file_bytes(max_pixels)
    with open_regular_file(path) as file:
        size = os.fstat(file.fileno()).st_size
        if size > most:
            raise _too_large(path, size, most)
        try:
            data = read_at_most(file, most)  # no more, should the file grow while it is read
        except OSError as error:
            raise InputError(f"cannot read {str(path)!r}: {error.strerror or error}") from None
    if len(data) > most:
        raise _too_large(path, len(data), most)
    return data


def _too_large(path: Path, size: int, most: int) -> InputError:
    return InputError(f"input {str(path)!r} is {size / 2**20:,.0f} MiB, more than an image of "
                      f"the pixel budget needs ({most / 2**20:,.0f} MiB; ", Setting("max_pixels"),
                      " raises both)")


def decode_image(data: bytes | np.ndarray, name: str,
                 max_pixels: int = DEFAULT_MAX_PIXELS) -> np.ndarray:
    """The image encoded in ``data`` (the bytes of a file called ``name``), as in
    :func:`read_image`, its size checked from its header before it is decoded."""
    data = np.frombuffer(data, dtype=np.uint8) if isinstance(data, bytes) else data
    if data.size == 0:
        raise InputError(f"input {name!r} is empty")
    size = image_header_size(io.BytesIO(data.tobytes()))
    if size is not None:
        check_input_pixels(*size, f"input {name!r}", max_pixels)
    # JPEG has no alpha and often an EXIF orientation, which only the colour mode applies.
    import cv2

    # A corrupt file is our one-line error; OpenCV's own warnings about it would add lines.
    cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)

    is_jpeg = data[:3].tobytes() == b"\xff\xd8\xff"
    try:
        image = cv2.imdecode(data, cv2.IMREAD_COLOR if is_jpeg else cv2.IMREAD_UNCHANGED)
    except cv2.error as error:  # e.g. a header that claims more pixels than OpenCV allows
        raise InputError(f"input {name!r} cannot be decoded: {error.err}") from None
    if image is None:
        raise InputError(f"input {name!r} is not an image OpenCV can read "
                         "(or the file is corrupt)")
    check_input_pixels(image.shape[1], image.shape[0], f"input {name!r}", max_pixels)
    # OpenCV's channel order is BGR(A); slicing works for every sample type it reads.
    if image.ndim == 3 and image.shape[2] == 3:
        image = image[..., ::-1]
    elif image.ndim == 3 and image.shape[2] == 4:
        image = image[..., [2, 1, 0, 3]]
    return np.ascontiguousarray(image)


def decode_photo(data: bytes, name: str,
                 max_pixels: int = DEFAULT_MAX_PIXELS) -> tuple[np.ndarray, str]:
    """The photograph in an image file's ``data`` as 8-bit RGB, ready to paint, and a note on
    what was done to it on the way ("" if nothing): :func:`decode_image`, then
    :func:`convert_to_rgb8`, with what the header says (several frames, CMYK)."""
    stored = decode_image(data, name, max_pixels)
    try:
        image, note = convert_to_rgb8(stored)
    except InputError as error:
        raise InputError(f"input {name!r}: ", *error.parts) from None
    return image, "; ".join([*header_notes(io.BytesIO(data)), *([note] if note else [])])


def example_image(name: str) -> np.ndarray:
    """One of the photographs that scikit-image ships (no download), as RGB."""
    if name not in EXAMPLES:
        raise InputError(f"unknown example {name!r}; choose one of {', '.join(EXAMPLES)}")
    import skimage.data

    # The PNGs are read with OpenCV, which painting loads anyway: scikit-image's reader brings
    # its I/O plugins and SciPy, about 0.15 s of a 1 s command. PNG is lossless, so the pixels
    # are the same; the JPEG (rocket) stays with scikit-image, whose decoder may round apart.
    png = Path(skimage.data.__file__).parent / f"{name}.png"
    if png.is_file():  # 8-bit RGB, all four; read without the header check (Pillow, 10 ms)
        import cv2

        bgr = cv2.imdecode(np.fromfile(png, dtype=np.uint8), cv2.IMREAD_COLOR)
        if bgr is not None:
            return as_rgb8(bgr[..., ::-1])
    if name == "motorcycle_left":  # the left view of scikit-image's stereo pair
        return as_rgb8(skimage.data.stereo_motorcycle()[0])
    return as_rgb8(getattr(skimage.data, name)())


def encode_png(rgb: np.ndarray, dpi: float | None = None) -> bytes:
    """PNG bytes of an H x W x 3 RGB uint8 image; with ``dpi``, its resolution recorded (a
    ``pHYs`` chunk, in pixels a metre), so that it prints at its size."""
    import cv2

    ok, data = cv2.imencode(".png", np.ascontiguousarray(rgb[..., ::-1]))
    if not ok:
        raise InputError("could not encode the PNG")
    png = data.tobytes()
    if dpi is None:
        return png
    per_metre = round(dpi / 0.0254)
    body = b"pHYs" + struct.pack(">IIB", per_metre, per_metre, 1)  # unit 1: the metre
    chunk = struct.pack(">I", 9) + body + struct.pack(">I", zlib.crc32(body))
    after_header = 8 + 25  # the signature, then IHDR (length, type, 13 bytes, CRC)
    return png[:after_header] + chunk + png[after_header:]
