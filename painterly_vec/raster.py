"""Rasterizing strokes with cairo: the canvas the planner compares against, and previews.

Strokes are drawn exactly as the SVG describes them: each one is its B-spline's Bezier chain,
stroked with width 2 R, round caps and joins, in its colour at the layer's opacity; a one-point
stroke is a zero-length segment, which cairo draws as a disc of radius R. A whole layer's path
data is built in one numpy buffer laid out as cairo's ``cairo_path_data_t`` array, so each
stroke costs three calls into cairo (append its slice, set its colour, stroke).
"""

from __future__ import annotations

import numpy as np
from cairocffi import cairo as lib
from cairocffi import ffi

from .model import Layer, Painting
from .spline import segment_count, to_beziers


def layer_beziers(layer: Layer) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """The layer's strokes grouped by control-point count: {n: (stroke indices, Beziers)}.

    One-point strokes map to their single point (m x 1 x 2).
    """
    lengths = layer.lengths
    groups = {}
    for n in np.unique(lengths):
        index = np.nonzero(lengths == n)[0]
        rows = layer.offsets[index][:, None] + np.arange(n)[None, :]
        points = layer.points[rows]
        groups[int(n)] = (index, points if n == 1 else to_beziers(points))
    return groups


def _path_buffer(layer: Layer) -> tuple[np.ndarray, np.ndarray]:
    """cairo path data for every stroke of a layer, and each stroke's first row (plus the end).

    A stroke of k Bezier segments takes 2 + 4 k rows of 16 bytes (a MOVE_TO header and point,
    then a CURVE_TO header and three points per segment); a disc takes a MOVE_TO and a LINE_TO
    to the same point.
    """
    lengths = layer.lengths
    segments = np.array([segment_count(int(n)) for n in range(int(lengths.max(initial=1)) + 1)])
    rows_per_stroke = np.where(lengths == 1, 4, 2 + 4 * segments[lengths])
    starts = np.concatenate([[0], np.cumsum(rows_per_stroke)]).astype(np.int64)
    data = np.zeros((int(starts[-1]), 2), dtype=np.float64)
    headers = data.view(np.int32).reshape(-1, 4)
    for n, (index, beziers) in layer_beziers(layer).items():
        first = starts[index][:, None]
        if n == 1:
            point_rows = first + np.array([1, 3])
            header_rows = first + np.array([0, 2])
            kinds, sizes = [lib.CAIRO_PATH_MOVE_TO, lib.CAIRO_PATH_LINE_TO], [2, 2]
            data[point_rows] = beziers
        else:
            k = segment_count(n)
            pattern = [1] + [3 + 4 * j + q for j in range(k) for q in range(3)]
            point_rows = first + np.array(pattern)
            header_rows = first + np.array([0] + [2 + 4 * j for j in range(k)])
            kinds = [lib.CAIRO_PATH_MOVE_TO] + [lib.CAIRO_PATH_CURVE_TO] * k
            sizes = [2] + [4] * k
            data[point_rows] = beziers
        headers[header_rows, 0] = kinds
        headers[header_rows, 1] = sizes
    return data, starts


class CairoCanvas:
    """A cairo ARGB image that layers are painted onto, read back as numpy arrays."""

    def __init__(self, width: int, height: int, *, scale: float = 1.0,
                 background: tuple[int, int, int] | None = None) -> None:
        self.width = max(1, round(width * scale))
        self.height = max(1, round(height * scale))
        surface = lib.cairo_image_surface_create(lib.CAIRO_FORMAT_ARGB32, self.width, self.height)
        self._surface = ffi.gc(surface, lib.cairo_surface_destroy)
        self._context = ffi.gc(lib.cairo_create(self._surface), lib.cairo_destroy)
        if lib.cairo_status(self._context) != lib.CAIRO_STATUS_SUCCESS:
            raise MemoryError(f"cairo cannot make a {self.width} x {self.height} image")
        cr = self._context
        lib.cairo_scale(cr, self.width / width, self.height / height)
        lib.cairo_set_line_cap(cr, lib.CAIRO_LINE_CAP_ROUND)
        lib.cairo_set_line_join(cr, lib.CAIRO_LINE_JOIN_ROUND)
        if background is not None:
            lib.cairo_set_source_rgb(cr, *(c / 255 for c in background))
            lib.cairo_paint(cr)

    def draw_layer(self, layer: Layer) -> None:
        """Paint a layer's strokes in their order."""
        if not len(layer):
            return
        cr = self._context
        data, starts = _path_buffer(layer)
        base = ffi.cast("cairo_path_data_t *", ffi.from_buffer(data))
        path = ffi.new("cairo_path_t *")
        path.status = lib.CAIRO_STATUS_SUCCESS
        lib.cairo_set_line_width(cr, 2 * layer.radius)
        colors = (layer.colors / 255.0).tolist()
        append, set_rgba = lib.cairo_append_path, lib.cairo_set_source_rgba
        stroke = lib.cairo_stroke
        alpha = layer.opacity
        for first, rows, (r, g, b) in zip(starts[:-1].tolist(), np.diff(starts).tolist(), colors,
                                          strict=True):
            path.data = base + first
            path.num_data = rows
            append(cr, path)
            set_rgba(cr, r, g, b, alpha)
            stroke(cr)

    def rgba(self) -> np.ndarray:
        """Premultiplied colour and alpha, H x W x 4 float32 in 0..1 (a view is not kept)."""
        lib.cairo_surface_flush(self._surface)
        stride = lib.cairo_image_surface_get_stride(self._surface)
        pointer = lib.cairo_image_surface_get_data(self._surface)
        raw = np.frombuffer(ffi.buffer(pointer, stride * self.height), dtype=np.uint8)
        bgra = raw.reshape(self.height, stride // 4, 4)[:, : self.width]
        return bgra[..., [2, 1, 0, 3]].astype(np.float32) / 255.0

    def composite(self, background: tuple[int, int, int]) -> tuple[np.ndarray, np.ndarray]:
        """The canvas over ``background`` (H x W x 3 float32, 0..255) and where it is painted."""
        rgba = self.rgba()
        alpha = rgba[..., 3:]
        rgb = rgba[..., :3] * 255.0 + (1.0 - alpha) * np.asarray(background, dtype=np.float32)
        return rgb, alpha[..., 0] > 0

    def to_rgb(self) -> np.ndarray:
        """The canvas as H x W x 3 uint8 (unpainted pixels black unless a background was set)."""
        return np.clip(np.rint(self.rgba()[..., :3] * 255.0), 0, 255).astype(np.uint8)


def render_painting(painting: Painting, *, scale: float = 1.0,
                    background: tuple[int, int, int] | None = None,
                    layers: int | None = None) -> np.ndarray:
    """A painting (optionally its first ``layers`` layers) as H x W x 3 uint8 RGB."""
    if scale <= 0:
        raise ValueError(f"scale = {scale!r} must be positive")
    canvas = CairoCanvas(painting.width, painting.height, scale=scale,
                         background=painting.canvas if background is None else background)
    for layer in painting.layers[:layers]:
        canvas.draw_layer(layer)
    return canvas.to_rgb()
