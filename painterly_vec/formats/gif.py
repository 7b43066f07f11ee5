"""An animated GIF written frame by frame, so that only one frame is held at a time.

OpenCV's video writer has no GIF codec and Pillow's ``save_all`` keeps every frame until the
end; Pillow's GIF plugin also gives the header and each frame's bytes apart
(``getheader``, ``getdata``), and those are written as the frames come.

Every frame is mapped to one palette, found from a picture that holds the animation's colours
(a timelapse's: its painting) plus colours that must be exact (its canvas), each pixel to the
nearest colour without dithering, so that what does not change between frames keeps its
indices. A frame after the
first is written as the rectangle around what changed, its unchanged pixels transparent (the
earlier frame shows through; they compress to almost nothing).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import BinaryIO

import numpy as np
from PIL import GifImagePlugin, Image

# Indices 0..253 the picture's colours, 254 an exact colour (the canvas), 255 transparency.
_FOUND = 254
_TRANSPARENT = 255


class GifWriter:
    """RGB frames of ``size`` (across, down) appended to an open binary file, each shown
    ``delay`` seconds (GIF counts hundredths), in the colours of ``palette_source`` (an RGB
    picture of any size) and the ``exact`` ones; :meth:`finish` writes the trailer."""

    def __init__(self, file: BinaryIO, size: tuple[int, int], palette_source: np.ndarray,
                 exact: Sequence[tuple[int, int, int]] = ()) -> None:
        if len(exact) > _TRANSPARENT - _FOUND:
            raise ValueError(f"a GIF palette keeps at most {_TRANSPARENT - _FOUND} exact colours")
        found = Image.fromarray(palette_source).quantize(_FOUND, Image.Quantize.MEDIANCUT,
                                                         dither=Image.Dither.NONE)
        colors = (found.getpalette() or [])[: 3 * _FOUND]
        colors += [0] * (3 * _FOUND - len(colors))
        for color in exact:
            colors += list(color)
        colors += [0] * (3 * 256 - len(colors))
        self._palette = Image.new("P", (1, 1))
        self._palette.putpalette(colors)
        self.file = file
        self.size = size
        self.written = 0
        self._previous: np.ndarray | None = None

    def _indices(self, rgb: np.ndarray) -> np.ndarray:
        # Each pixel to its nearest palette colour: an exact colour to itself.
        image = Image.fromarray(np.ascontiguousarray(rgb)).quantize(
            palette=self._palette, dither=Image.Dither.NONE)
        return np.asarray(image)

    def write(self, rgb: np.ndarray, delay: float) -> None:
        if (rgb.shape[1], rgb.shape[0]) != self.size:
            raise ValueError(f"frame of {rgb.shape[1]} x {rgb.shape[0]} pixels does not fit "
                             f"the {self.size[0]} x {self.size[1]} GIF")
        indices = self._indices(rgb)
        info = {"duration": round(delay * 100) * 10, "disposal": 1}
        if self._previous is None:
            frame = self._frame(indices)
            header, _ = GifImagePlugin.getheader(frame, info={"loop": 0})
            self.file.write(b"".join(header))
            offset = (0, 0)
        else:
            changed = indices != self._previous
            rows, columns = np.flatnonzero(changed.any(axis=1)), np.flatnonzero(changed.any(0))
            if not len(rows):  # nothing changed: one transparent pixel keeps the frame's time
                rows = columns = np.zeros(1, dtype=np.intp)
            box = (slice(rows[0], rows[-1] + 1), slice(columns[0], columns[-1] + 1))
            part = np.where(changed[box], indices[box], _TRANSPARENT).astype(np.uint8)
            frame, offset = self._frame(part), (int(columns[0]), int(rows[0]))
            info["transparency"] = _TRANSPARENT
        chunks = GifImagePlugin.getdata(frame, offset, **info)
        self.file.write(b"".join(chunks))
        # Pillow returns a list held by a class it makes at each call, which only the cycle
        # collector frees: emptied here, a frame's bytes do not stay until it runs.
        chunks.clear()
        self._previous = indices
        self.written += 1

    def _frame(self, indices: np.ndarray) -> Image.Image:
        frame = Image.fromarray(indices, mode="P")
        frame.putpalette(self._palette.getpalette() or [])
        return frame

    def finish(self) -> None:
        self.file.write(b";")
