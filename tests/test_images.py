"""Reading image files as a user's camera writes them."""

from __future__ import annotations

import struct

import cv2
import numpy as np
import pytest

from painterly_vec.formats.images import EXAMPLES, example_image, read_image


def _jpeg_with_orientation(image: np.ndarray, orientation: int) -> bytes:
    """A JPEG of ``image`` with an EXIF APP1 segment holding only the orientation tag."""
    ok, encoded = cv2.imencode(".jpg", image)
    assert ok
    entry = struct.pack(">HHIHH", 0x0112, 3, 1, orientation, 0)
    tiff = b"MM\x00\x2a" + struct.pack(">I", 8) + struct.pack(">H", 1) + entry + b"\0\0\0\0"
    app1 = b"Exif\x00\x00" + tiff
    data = encoded.tobytes()
    return data[:2] + b"\xff\xe1" + struct.pack(">H", len(app1) + 2) + app1 + data[2:]


def test_jpeg_exif_orientation_is_applied(tmp_path):
    # A landscape picture whose camera says "rotate 90 degrees clockwise to view".
    stored = np.zeros((20, 40, 3), np.uint8)
    stored[:, :20] = 255  # left half white
    path = tmp_path / "portrait.jpg"
    path.write_bytes(_jpeg_with_orientation(stored, 6))
    shown = read_image(path)
    assert shown.shape[:2] == (40, 20)
    # Rotated clockwise, the white left half becomes the top half.
    assert shown[:20].mean() > 200 and shown[20:].mean() < 50


def test_sample_types_are_brought_to_8_bit_rgb():
    from painterly_vec.formats.images import convert_to_rgb8

    white = np.ones((4, 4), bool)
    rgb, note = convert_to_rgb8(white)
    assert rgb.min() == 255 and "black and white" in note
    rgb, note = convert_to_rgb8(np.full((4, 4, 3), 0.5))
    assert np.all(rgb == 128) and note is None
    rgb, note = convert_to_rgb8(np.full((4, 4, 3), 200.0))
    assert np.all(rgb == 200) and "0..255" in note
    ramp = np.tile(np.arange(-100, 100, 50, dtype=np.int16), (4, 1))
    rgb, note = convert_to_rgb8(ramp)
    assert rgb[0, 0, 0] == 0 and rgb[0, -1, 0] == 255 and "stretched" in note


def test_signed_16_bit_tiff_is_read_and_painted(tmp_path, capsys):
    from painterly_vec.cli import main

    path = tmp_path / "signed.tiff"
    image = np.tile(np.linspace(-3000, 3000, 32).astype(np.int16), (24, 1))
    assert cv2.imwrite(str(path), image)
    assert read_image(path).dtype == np.int16
    assert main(["paint", str(path), "-o", str(tmp_path / "out.svg"), "-q"]) == 0
    assert (tmp_path / "out.svg").stat().st_size > 0


@pytest.mark.parametrize("name", EXAMPLES)
def test_every_bundled_example_loads_as_rgb(name):
    image = example_image(name)
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert min(image.shape[:2]) >= 256
