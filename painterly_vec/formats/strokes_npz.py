"""A painting's exact arrays as a NumPy ``.npz`` file: what a resumable job keeps of a painting
between processes (a video segment's last frames, faded into the next), read back bit for bit.

Unlike stroke data (:mod:`painterly_vec.formats.strokes_json`), which rounds to what a print needs
and is for people and other programs, this keeps every float and every stroke id, and is read
only from files this package wrote.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..base.files import write_bytes_atomic
from ..strokes.model import Layer, Painting


def save_painting(path: Path, painting: Painting) -> None:
    """A painting's exact strokes, for the frame that fades it into the next segment."""
    arrays: dict[str, np.ndarray] = {
        "size": np.array([painting.width, painting.height]),
        "canvas": np.array(painting.canvas, dtype=np.int64),
        "radii": np.array([layer.radius for layer in painting.layers], dtype=np.float64),
        "opacity": np.array([layer.opacity for layer in painting.layers], dtype=np.float64),
    }
    for i, layer in enumerate(painting.layers):
        arrays |= {f"points_{i}": layer.points, f"offsets_{i}": layer.offsets,
                   f"colors_{i}": layer.colors, f"ids_{i}": layer.ids}
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)  # type: ignore[arg-type]  # numpy's stub types its kwargs badly
    write_bytes_atomic(path, buffer.getvalue())


def load_painting(path: Path) -> Painting:
    """The painting :func:`save_painting` wrote."""
    with np.load(path, allow_pickle=False) as data:
        layers = tuple(
            Layer(radius=float(radius), opacity=float(opacity), points=data[f"points_{i}"],
                  offsets=data[f"offsets_{i}"], colors=data[f"colors_{i}"], ids=data[f"ids_{i}"])
            for i, (radius, opacity) in enumerate(zip(data["radii"], data["opacity"],
                                                      strict=True)))
        width, height = (int(v) for v in data["size"])
        red, green, blue = (int(v) for v in data["canvas"])
    return Painting(width=width, height=height, canvas=(red, green, blue), layers=layers)
