"""A painting's PNG made beside its other outputs: drawn in two bands of rows, the bottom one
in a forked child on the other core, or a plot's drawn in a thread, while the SVG text, the
stroke data and the PDF are made.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import numpy as np

from ..strokes.model import Painting


class Bands:
    """A painting's PNG drawn in its two bands of rows (see :func:`~..strokes.raster.band_rows`):
    the bottom one in a forked child started at once, the top one here when the PNG is asked
    for, after the SVG; one process draws both where no child can."""

    def __init__(self, painting: Painting, scale: float, dpi: float | None) -> None:
        from ..base.forked import Forked
        from ..strokes.raster import band_rows, render_rows

        self._painting, self._scale, self._dpi = painting, scale, dpi
        self._top, bottom = band_rows(max(1, round(painting.height * scale)))
        self._bottom = Forked(lambda: render_rows(painting, bottom, scale=scale).tobytes())

    def result(self) -> bytes:
        from ..formats.images import encode_png
        from ..strokes.raster import render_rows

        top = render_rows(self._painting, self._top, scale=self._scale)
        bottom = np.frombuffer(self._bottom.result(), np.uint8).reshape(-1, *top.shape[1:])
        return encode_png(np.concatenate([top, bottom]), self._dpi)

    def cancel(self) -> None:
        self._bottom.cancel()


class Background:
    """A function's result made in a thread of its own, started at once; its error, if it
    raised one, raised again by :meth:`result`."""

    def __init__(self, work: Callable[[], bytes]) -> None:
        self._result: bytes | None = None
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, args=(work,), daemon=True,
                                        name="png render")
        self._thread.start()

    def _run(self, work: Callable[[], bytes]) -> None:
        try:
            self._result = work()
        except BaseException as error:  # raised again in the caller's thread
            self._error = error

    def result(self) -> bytes:
        self._thread.join()
        if self._error is not None:
            raise self._error
        assert self._result is not None
        return self._result
