"""Reading image files as a user's camera writes them."""

from __future__ import annotations

import struct

import cv2
import numpy as np

from painterly_vec.images import read_image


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
