"""Rasterizing strokes with cairo: the canvas the planner compares against, and previews;
the antialiased render (the PNG) is drawn by the raster core (:mod:`.core`), in its bands.

Strokes are drawn exactly as the SVG describes them: each one is its B-spline's Bezier chain,
stroked with width 2 R, round caps and joins, in its colour at the layer's opacity; a one-point
stroke is the SVG's line 0.01 long, whose round caps make its disc. A whole layer's path data is
built in one numpy buffer laid out as cairo's ``cairo_path_data_t`` array, so each stroke costs
three calls into cairo (append its slice, set its colour, stroke).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from .cairo_lib import ffi, lib
from .core import CoreCanvas
from .shape import disc_mask, segment_counts
from .spline import packed_beziers

if TYPE_CHECKING:  # value types only: model imports this module to draw itself
    from .model import Layer, Painting

DOT_LENGTH = 0.01  # a one-point stroke's line, as the SVG writes it (M x y h0.01)


def _path_buffer(layer: Layer, start: int, stop: int) -> tuple[np.ndarray, np.ndarray]:
    """cairo path data for strokes ``start:stop`` of a layer, and each one's first row.

    A stroke of k Bezier segments takes 2 + 4 k rows of 16 bytes (a MOVE_TO header and point,
    then a CURVE_TO header and three points per segment); a disc takes a MOVE_TO its centre and
    a LINE_TO 0.01 to the right, as the SVG writes it.
    Built from the packed Bezier points in a few array operations, so the cost is linear in
    the number of points whatever the strokes' lengths.
    """
    offsets = layer.offsets[start : stop + 1]
    beziers, bezier_starts = packed_beziers(layer.points[offsets[0] : offsets[-1]],
                                            offsets - offsets[0])
    lengths = np.diff(offsets)
    k, disc = segment_counts(lengths), disc_mask(lengths)
    rows_per_stroke = np.where(disc, 4, 2 + 4 * k)
    starts = np.concatenate([[0], np.cumsum(rows_per_stroke)]).astype(np.int64)
    data = np.zeros((int(starts[-1]), 2), dtype=np.float64)
    headers = data.view(np.int32).reshape(-1, 4)
    # Bezier row l of a stroke (0 its start, 3 j + 1 .. 3 j + 3 segment j's) goes to data row
    # 1 + l, moved down by the headers before it: the MOVE_TO's point and j + 1 CURVE_TOs.
    stroke = np.repeat(np.arange(len(lengths)), np.diff(bezier_starts))
    local = np.arange(len(beziers)) - bezier_starts[stroke]
    segment = np.maximum(local - 1, 0) // 3
    data[starts[stroke] + 1 + local + segment + (local > 0)] = beziers
    headers[starts[:-1], 0] = lib.CAIRO_PATH_MOVE_TO
    headers[starts[:-1], 1] = 2
    discs = starts[:-1][disc]
    headers[discs + 2, 0] = lib.CAIRO_PATH_LINE_TO
    headers[discs + 2, 1] = 2
    data[discs + 3] = data[discs + 1] + (DOT_LENGTH, 0.0)
    curve = np.repeat(np.arange(len(lengths)), k)
    j = np.arange(int(k.sum())) - (np.cumsum(k) - k)[curve]
    headers[starts[curve] + 2 + 4 * j, 0] = lib.CAIRO_PATH_CURVE_TO
    headers[starts[curve] + 2 + 4 * j, 1] = 4
    return data, starts


_CHUNK = 512
MAX_SIDE = 32767
# draw_layer fills cairo_path_t structs {int status; data pointer; int num_data} as int64s.
assert ffi.sizeof("cairo_path_t") == 24 and ffi.offsetof("cairo_path_t", "num_data") == 16
_ANTIALIAS = {"default": lib.CAIRO_ANTIALIAS_DEFAULT, "fast": lib.CAIRO_ANTIALIAS_FAST,
              "none": lib.CAIRO_ANTIALIAS_NONE}


class CairoDrawing:
    """Strokes drawn onto a cairo surface as the SVG draws them: round caps and joins, each
    stroke blended in its turn. ``scale`` is surface units per source pixel and ``offset``
    where the source's origin lies; the background fills the surface, or only the source's
    ``area`` (width, height) when given."""

    def __init__(self, surface: Any, scale: tuple[float, float], *,
                 offset: tuple[float, float] = (0.0, 0.0),
                 background: tuple[int, int, int] | None = None, antialias: str = "default",
                 tolerance: float = 0.1, area: tuple[int, int] | None = None) -> None:
        self._surface = ffi.gc(surface, lib.cairo_surface_destroy)
        self._context = ffi.gc(lib.cairo_create(self._surface), lib.cairo_destroy)
        if lib.cairo_status(self._context) != lib.CAIRO_STATUS_SUCCESS:
            raise MemoryError("cairo cannot make a surface to draw on")
        cr = self._context
        lib.cairo_translate(cr, *offset)
        lib.cairo_scale(cr, *scale)
        lib.cairo_set_line_cap(cr, lib.CAIRO_LINE_CAP_ROUND)
        lib.cairo_set_line_join(cr, lib.CAIRO_LINE_JOIN_ROUND)
        lib.cairo_set_antialias(cr, _ANTIALIAS[antialias])
        lib.cairo_set_tolerance(cr, tolerance)
        if background is not None:
            lib.cairo_set_source_rgb(cr, *(c / 255 for c in background))
            if area is None:
                lib.cairo_paint(cr)
            else:
                lib.cairo_rectangle(cr, 0.0, 0.0, *area)
                lib.cairo_fill(cr)

    def finish(self) -> None:
        """End the page and write out a document surface (PDF); no drawing after this."""
        lib.cairo_show_page(self._context)
        lib.cairo_surface_finish(self._surface)

    def draw_layer(self, layer: Layer, *, colors: np.ndarray | None = None,
                   opacity: float | None = None, start: int = 0,
                   stop: int | None = None) -> None:
        """Paint a layer's strokes (those of ``start:stop``) in their order, in their colours
        and opacity or in these (``colors`` one per stroke of the whole layer)."""
        stop = len(layer) if stop is None else min(stop, len(layer))
        if start >= stop:
            return
        colors = layer.colors if colors is None else colors
        opacity = layer.opacity if opacity is None else opacity
        if len(colors) != len(layer):
            raise ValueError(f"{len(layer)} strokes need {len(layer)} colours, not {len(colors)}")
        lib.cairo_set_line_width(self._context, 2 * layer.radius)
        # In chunks, so that the path data in flight stays small whatever the layer's size.
        for first in range(start, stop, _CHUNK):
            last = min(first + _CHUNK, stop)
            data, starts = _path_buffer(layer, first, last)
            self.stroke_paths(data, starts, colors[first:last], opacity)

    def stroke_paths(self, data: np.ndarray, starts: np.ndarray, colors: np.ndarray,
                     opacity: float = 1.0, width: float | None = None) -> None:
        """Stroke paths given as cairo path data, one after the other, each in its colour.

        ``data`` is a (rows x 2) float64 array laid out as ``cairo_path_data_t``; path i is
        rows ``starts[i]:starts[i + 1]``. ``width`` (source pixels) replaces the line width.
        """
        cr = self._context
        count = len(starts) - 1
        if width is not None:
            lib.cairo_set_line_width(cr, width)
        # One cairo_path_t per path, pointing into the shared buffer, filled by numpy.
        paths = ffi.new("cairo_path_t[]", count)
        fields = np.frombuffer(ffi.buffer(paths), dtype=np.int64).reshape(count, 3)
        fields[:, 0] = lib.CAIRO_STATUS_SUCCESS
        fields[:, 1] = int(ffi.cast("intptr_t", ffi.from_buffer(data))) + 16 * starts[:-1]
        fields[:, 2] = np.diff(starts)
        red, green, blue = (np.asarray(colors) / 255.0).T.tolist()
        append, set_rgba = lib.cairo_append_path, lib.cairo_set_source_rgba
        stroke = lib.cairo_stroke
        for i in range(count):
            append(cr, paths + i)
            set_rgba(cr, red[i], green[i], blue[i], opacity)
            stroke(cr)


class CairoCanvas(CairoDrawing):
    """A cairo ARGB image that layers are painted onto, read back as numpy arrays.

    A ``width`` x ``height`` source is drawn at ``scale``, or stretched to ``size`` (pixels
    across, down), as a video's even sides need; ``rows`` (start, stop) keeps only those rows
    of that image.
    """

    def __init__(self, width: int, height: int, *, scale: float = 1.0,
                 background: tuple[int, int, int] | None = None,
                 antialias: str = "default", tolerance: float = 0.1,
                 size: tuple[int, int] | None = None,
                 rows: tuple[int, int] | None = None) -> None:
        self.width, full_height = size or (max(1, round(width * scale)),
                                           max(1, round(height * scale)))
        if max(self.width, full_height) > MAX_SIDE:
            raise InputError(f"cairo draws images of at most {MAX_SIDE} pixels a side, not "
                             f"{self.width} x {full_height}")
        start, stop = rows or (0, full_height)
        self.height = stop - start
        surface = lib.cairo_image_surface_create(lib.CAIRO_FORMAT_ARGB32, self.width, self.height)
        try:
            super().__init__(surface, (self.width / width, full_height / height),
                             offset=(0.0, -float(start)), background=background,
                             antialias=antialias, tolerance=tolerance)
        except MemoryError:
            raise MemoryError(f"cairo cannot make a {self.width} x {self.height} image") from None

    def bgra(self) -> np.ndarray:
        """The surface's premultiplied pixels, H x W x 4 uint8 in B, G, R, A order.

        A view of cairo's memory: valid until the next drawing call; copy it to keep it.
        """
        lib.cairo_surface_flush(self._surface)
        stride = lib.cairo_image_surface_get_stride(self._surface)
        pointer = lib.cairo_image_surface_get_data(self._surface)
        raw = np.frombuffer(ffi.buffer(pointer, stride * self.height), dtype=np.uint8)
        return raw.reshape(self.height, stride // 4, 4)[:, : self.width]

    def labels(self) -> np.ndarray:
        """Each pixel's colour as a 24-bit number, H x W uint32 (unsigned: convert before
        subtracting), as :func:`label_buffer` reads its labels. cairo keeps an ARGB pixel as
        one native-endian 32-bit word."""
        lib.cairo_surface_flush(self._surface)
        stride = lib.cairo_image_surface_get_stride(self._surface)
        pointer = lib.cairo_image_surface_get_data(self._surface)
        words = np.frombuffer(ffi.buffer(pointer, stride * self.height), dtype=np.uint32)
        return words.reshape(self.height, stride // 4)[:, : self.width] & 0xFFFFFF

    def to_rgb(self) -> np.ndarray:
        """The canvas as H x W x 3 uint8 (unpainted pixels black unless a background was set)."""
        return np.ascontiguousarray(self.bgra()[..., 2::-1])


MAX_LABELS = (1 << 24) - 1


def label_buffer(layers: Sequence[Layer], width: int, height: int, *, scale: float = 1.0,
                 tolerance: float = 0.1, size: tuple[int, int] | None = None) -> np.ndarray:
    """Per pixel, 1 + the number of the last stroke drawn over it (0: none), the layers'
    strokes numbered one after the other: drawn opaque, without antialiasing, in colours that
    encode the numbers. H x W uint32 (of the canvas at ``scale``, or stretched to ``size``,
    pixels across and down)."""
    total = sum(len(layer) for layer in layers)
    if total > MAX_LABELS:
        raise OverflowError(f"an id buffer holds at most {MAX_LABELS:,} strokes, not {total:,}")
    canvas = CairoCanvas(width, height, scale=scale, antialias="none", tolerance=tolerance,
                         size=size)
    first = 1  # label 0 is the bare canvas
    for layer in layers:
        labels = np.arange(first, first + len(layer), dtype=np.int64)
        colors = (np.stack([labels >> 16, labels >> 8, labels], axis=-1) & 0xFF).astype(np.uint8)
        canvas.draw_layer(layer, colors=colors, opacity=1.0)
        first += len(layer)
    return canvas.labels()


def composite(bgra: np.ndarray, background: tuple[int, int, int]) -> tuple[np.ndarray,
                                                                          np.ndarray]:
    """Premultiplied BGRA pixels over ``background``: RGB float32 (0..255) and painted mask."""
    alpha = bgra[..., 3]
    rgb = bgra[..., 2::-1].astype(np.float32)
    seen_through = alpha < 255
    if seen_through.any():
        weight = (255 - alpha[seen_through]).astype(np.float32) / 255.0
        rgb[seen_through] += weight[:, None] * np.asarray(background, dtype=np.float32)
    return rgb, alpha > 0


# The render is drawn in two bands of fixed rows, each drawing only the strokes that reach
# it (its time about halves), so that the bands can be drawn in two processes at once. The
# rows split at the same place however the bands are drawn, and the core's pixels depend on
# their own coordinates only, so the bytes are the same on any number of cores.
TOP_BAND = 0.25  # of the rows; the other process draws the rest, from the first layer painted on


def band_rows(height: int) -> tuple[tuple[int, int], tuple[int, int]]:
    """The rows of the top and the bottom band of an image ``height`` pixels high."""
    split = max(0, min(height, round(height * TOP_BAND)))
    return (0, split), (split, height)


def _reaching(layer: Layer, low: float, high: float) -> Layer:
    """The strokes of a layer that come within rows ``low`` to ``high`` (source pixels), in
    their order: a B-spline keeps within its control points, the brush within R of them."""
    if not len(layer):
        return layer
    ys = layer.points[:, 1]
    top = np.minimum.reduceat(ys, layer.offsets[:-1])
    bottom = np.maximum.reduceat(ys, layer.offsets[:-1])
    reach = layer.radius + 1.0
    return layer.take(np.flatnonzero((bottom + reach >= low) & (top - reach <= high)))


def render_rows(painting: Painting, rows: tuple[int, int], *, scale: float = 1.0,
                background: tuple[int, int, int] | None = None,
                layers: int | None = None) -> np.ndarray:
    """Rows ``rows`` (start, stop) of the painting's render at ``scale``: R x W x 3 uint8."""
    return layer_rows(painting.layers[:layers], painting.width, painting.height, rows,
                      scale=scale,
                      background=painting.canvas if background is None else background)


def layer_rows(layers: Iterable[Layer], width: int, height: int, rows: tuple[int, int], *,
               scale: float, background: tuple[int, int, int]) -> np.ndarray:
    """Rows ``rows`` of the render of a ``width`` x ``height`` painting's ``layers``, drawn
    as they come (an iterator may yield each layer once it is painted) by the raster core."""
    if rows[1] <= rows[0]:  # no canvas without rows
        for _ in layers:  # taken all the same: a sender waits on none
            pass
        return np.zeros((0, max(1, round(width * scale)), 3), np.uint8)

    def canvas() -> CoreCanvas:
        return CoreCanvas(width, height, scale=scale, rows=rows, background=background)

    drawn = None  # made with the first layer: no surface held while a painting is made
    y_scale = max(1, round(height * scale)) / height
    for layer in layers:
        if drawn is None:
            drawn = canvas()
        drawn.draw_layer(_reaching(layer, rows[0] / y_scale, rows[1] / y_scale))
    return (drawn or canvas()).to_rgb()


def render_painting(painting: Painting, *, scale: float = 1.0,
                    background: tuple[int, int, int] | None = None,
                    layers: int | None = None) -> np.ndarray:
    """A painting (optionally its first ``layers`` layers) as H x W x 3 uint8 RGB."""
    if scale <= 0:
        raise ValueError(f"scale = {scale!r} must be positive")
    height = max(1, round(painting.height * scale))
    return np.concatenate([render_rows(painting, rows, scale=scale, background=background,
                                       layers=layers) for rows in band_rows(height)])
