"""A painting's PNG made beside its other work: drawn in two bands of rows, the bottom one in
a forked child on the other core as the layers are painted, or a plot's drawn in a thread,
while the SVG text, the stroke data and the PDF are made.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterable, Sequence

import numpy as np

from ..strokes.model import Layer, Painting


class Bands:
    """A painting's PNG drawn in its two bands of rows (see :func:`~..strokes.raster.band_rows`).

    The bottom band is drawn in a forked child started at once. Started before painting, the
    child is sent each layer as it is :meth:`add`-ed and draws it while the later layers are
    painted; started by :meth:`of` for a painting already made, it shares the painting's
    memory (nothing is sent). The top band is drawn here when the PNG is asked for, after the
    SVG. One process draws both where no child can; the bytes are the same either way. A child
    whose PNG is never asked for is ended when its ``Bands`` is dropped.
    """

    def __init__(self, width: int, height: int, canvas: tuple[int, int, int], scale: float,
                 dpi: float | None, layers: Sequence[Layer] | None = None) -> None:
        from ..base.forked import Fed, Forked
        from ..strokes.raster import band_rows, layer_rows

        self._size, self._canvas, self._scale, self._dpi = (width, height), canvas, scale, dpi
        self._top, bottom = band_rows(max(1, round(height * scale)))

        def bottom_rows(layers: Iterable[Layer]) -> bytes:
            return layer_rows(layers, width, height, bottom, scale=scale,
                              background=canvas).tobytes()

        self._fed: Fed[Layer] | None = None
        self._bottom: Fed[Layer] | Forked
        if layers is None:
            self._fed = self._bottom = Fed(bottom_rows)
            self._layers: Sequence[Layer] = self._fed.sent
        else:
            self._bottom, self._layers = Forked(lambda: bottom_rows(layers)), layers
        self._png: bytes | None = None

    @classmethod
    def of(cls, painting: Painting, scale: float, dpi: float | None) -> Bands:
        """The bands of a painting already made."""
        return cls(painting.width, painting.height, painting.canvas, scale, dpi,
                   layers=painting.layers)

    def add(self, layer: Layer) -> None:
        """Draw the painting's next layer (bands started before painting)."""
        if self._fed is None:
            raise ValueError("the bands of a painting already made take no more layers")
        self._fed.send(layer)

    def result(self) -> bytes:
        """The PNG (made once: asked again, the same bytes)."""
        if self._png is None:
            from ..formats.images import encode_png
            from ..strokes.raster import layer_rows

            top = layer_rows(self._layers, *self._size, self._top, scale=self._scale,
                             background=self._canvas)
            bottom = np.frombuffer(self._bottom.result(), np.uint8).reshape(-1, *top.shape[1:])
            self._png = encode_png(np.concatenate([top, bottom]), self._dpi)
        return self._png

    def cancel(self) -> None:
        self._bottom.cancel()


class LayerPngs:
    """The painting after each layer as a PNG: one antialiased canvas of the photo's size
    (``width`` x ``height`` on a ``canvas`` coloured ground), drawn on as the layers come, as
    the final render draws them."""

    def __init__(self, width: int, height: int, canvas: tuple[int, int, int]) -> None:
        from ..strokes.core import CoreCanvas

        self.canvas = CoreCanvas(width, height, background=canvas)
        self.pngs: list[bytes] = []

    def add(self, layer: Layer) -> None:
        from ..formats.images import encode_png

        self.canvas.draw_layer(layer)
        self.pngs.append(encode_png(self.canvas.to_rgb()))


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
