"""The raster core's Python face: a layer's strokes drawn antialiased onto RGB in one call.

The compiled part (``_core.c``, built by ``_core_build.py``) draws each stroke as the SVG
does, its Bezier chain stroked with round caps and joins, a one-point stroke as its line
0.01 long, blended once at the layer's opacity (see the C file's notes on how). Everything
it is given is checked here first, its shapes, types, sizes and values, so that the C code
never reads or writes outside its arrays. The bytes are the same on every platform, in
bands of rows or whole; the call releases the GIL.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from .spline import bezier_blocks

try:
    from ._core import ffi, lib
except ImportError as error:  # a checkout used without its build
    raise ImportError("painterly_vec's raster core is not built: run `pip install .` (it needs "
                      f"a C compiler) ({error})") from None

if TYPE_CHECKING:
    from .model import Layer

MAX_SIDE = 32767  # pixels a side the core draws: its coordinates are C ints with room to spare
MAX_COORDINATE = 1e9  # source pixels from the origin: scaled, still far inside a double's range
DOT_LENGTH = 0.01  # a one-point stroke's line, as the SVG writes it (M x y h0.01)
# Device pixels a flattened curve may stray: at 0.25 the render keeps within the tests' bounds
# of cairo's at 0.1 (astronaut's 0.18 grey levels apart on average) with 0.7 of the pieces 0.1
# would make.
TOLERANCE = 0.25


def _finite(name: str, value: float, low: float, high: float, *, low_too: bool = False) -> float:
    """``value`` as a float, checked finite, above ``low`` (or at it, ``low_too``) and at most
    ``high``."""
    value = float(value)
    above = low <= value if low_too else low < value
    if not (np.isfinite(value) and above and value <= high):
        bound = "from" if low_too else "above"
        raise ValueError(f"{name} = {value!r} must be a finite number {bound} {low:g} and at "
                         f"most {high:g}")
    return value


def _array(name: str, value: np.ndarray, dtype: type, shape: tuple[int | None, ...]) -> None:
    if not isinstance(value, np.ndarray) or value.dtype != dtype:
        raise TypeError(f"{name} must be a numpy array of {np.dtype(dtype).name}")
    if value.ndim != len(shape) or any(want is not None and got != want
                                       for got, want in zip(value.shape, shape, strict=True)):
        wanted = " x ".join("n" if side is None else str(side) for side in shape)
        raise ValueError(f"{name} must be {wanted}, not {' x '.join(map(str, value.shape))}")
    if not value.flags.c_contiguous:
        raise ValueError(f"{name} must be C-contiguous")


def draw_strokes(rgb: np.ndarray, points: np.ndarray, offsets: np.ndarray,
                 colors: np.ndarray, *, radius: float, opacity: float,
                 scale: tuple[float, float] = (1.0, 1.0), first_row: float = 0.0,
                 first_column: float = 0.0, tolerance: float = TOLERANCE) -> None:
    """Draw strokes given as packed control points onto ``rgb`` in place, in their order.

    Parameters
    ----------
    rgb : numpy.ndarray
        The image, rows x width x 3 uint8, C-contiguous and writeable.
    points : numpy.ndarray
        P x 2 float64 control points in source pixels (C-contiguous): stroke i is rows
        ``offsets[i]:offsets[i + 1]``, a clamped uniform B-spline (one point: a disc).
    offsets : numpy.ndarray
        n + 1 int64 offsets into ``points``, rising from 0 to P.
    colors : numpy.ndarray
        n x 3 uint8, each stroke's RGB.
    radius : float
        The brush radius in source pixels.
    opacity : float
        0 to 1, each stroke's alpha.
    scale : tuple of float
        Device pixels per source pixel, across and down.
    first_row, first_column : float
        The device row and column that are ``rgb``'s first (a band or box of a larger image).
    tolerance : float
        Device pixels a flattened curve may stray from the curve.

    Raises
    ------
    TypeError, ValueError
        For arrays of another type or shape, or values out of range (nothing drawn).
    MemoryError
        When the core's scratch memory cannot be had.

    Examples
    --------
    >>> rgb = np.zeros((8, 8, 3), np.uint8)
    >>> draw_strokes(rgb, np.array([[4.0, 4.0]]), np.array([0, 1]),
    ...              np.array([[255, 255, 255]], np.uint8), radius=2.0, opacity=1.0)
    >>> int(rgb[4, 4, 0]), int(rgb[0, 0, 0])
    (255, 0)
    """
    _array("rgb", rgb, np.uint8, (None, None, 3))
    if not rgb.flags.writeable:
        raise ValueError("rgb must be writeable")
    rows, width = rgb.shape[:2]
    if not (0 < rows <= MAX_SIDE and 0 < width <= MAX_SIDE):
        raise InputError(f"the raster core draws images of 1 to {MAX_SIDE} pixels a side, not "
                         f"{width} x {rows}")
    _array("points", points, np.float64, (None, 2))
    _array("offsets", offsets, np.int64, (None,))
    count = len(offsets) - 1
    _array("colors", colors, np.uint8, (max(count, 0), 3))
    if count < 0 or offsets[0] != 0 or offsets[-1] != len(points):
        raise ValueError(f"offsets must run from 0 to the {len(points)} points")
    if count and not (np.diff(offsets) > 0).all():
        raise ValueError("offsets must rise: each stroke has a point at least")
    if len(points) and not (np.abs(points) <= MAX_COORDINATE).all():  # NaN fails too
        raise ValueError(f"points must be finite and within {MAX_COORDINATE:g} of the origin")
    radius = _finite("radius", radius, 0.0, MAX_COORDINATE)
    opacity = _finite("opacity", opacity, 0.0, 1.0, low_too=True)
    sx = _finite("scale", scale[0], 0.0, MAX_SIDE)
    sy = _finite("scale", scale[1], 0.0, MAX_SIDE)
    first_row = _finite("first_row", first_row, 0.0, MAX_SIDE, low_too=True)
    first_column = _finite("first_column", first_column, 0.0, MAX_SIDE, low_too=True)
    tolerance = _finite("tolerance", tolerance, 0.0, MAX_SIDE)
    if not count:
        return
    _draw(rgb, points, np.ascontiguousarray(offsets[:-1]), np.ascontiguousarray(offsets[1:]),
          colors, radius=radius, opacity=opacity, transform=(sx, sy, -first_column, -first_row),
          tolerance=tolerance)


def _draw(rgb: np.ndarray, points: np.ndarray, starts: np.ndarray, ends: np.ndarray,
          colors: np.ndarray, *, radius: float, opacity: float,
          transform: tuple[float, float, float, float], tolerance: float) -> None:
    """The core's call, on arguments already checked: stroke i is ``points[starts[i]:ends[i]]``
    drawn at device ``x sx + dx, y sy + dy`` (``transform`` is ``(sx, sy, dx, dy)``)."""
    sx, sy = transform[:2]
    alpha, premultiplied = _premultiplied(colors, opacity)
    status = lib.pv_draw_strokes(
        ffi.from_buffer("uint8_t[]", rgb, require_writable=True), rgb.shape[1], rgb.shape[0],
        ffi.from_buffer("double[]", points), ffi.from_buffer("int64_t[]", starts),
        ffi.from_buffer("int64_t[]", ends), len(starts),
        ffi.from_buffer("uint8_t[]", premultiplied), ffi.from_buffer("double[]", _BLOCKS),
        ffi.new("double[4]", list(transform)), radius * (sx + sy) / 2,
        pen_radius(radius * (sx + sy) / 2), DOT_LENGTH, alpha, tolerance)
    if status:
        raise MemoryError("the raster core could not have the memory to draw a stroke")


_BLOCKS = np.ascontiguousarray(bezier_blocks())


CAIRO_TOLERANCE = 0.1  # the cairo canvas's, which its round pen's polygon keeps within


def pen_radius(radius: float) -> float:
    """The radius of the circle of the area of cairo's round pen of this radius (device
    pixels), the polygon its discs are: the fewest vertices, an even number, on the circle
    that keep within its tolerance of it (cairo's ``_cairo_pen_vertices_needed``). A disc is
    drawn at this radius, so that a painting of dots keeps the weight it has in cairo.

    Examples
    --------
    >>> round(pen_radius(2.0), 4)  # 20 vertices
    1.9836
    """
    if radius <= CAIRO_TOLERANCE:
        return radius
    vertices = math.ceil(2 * math.pi / math.acos(1 - CAIRO_TOLERANCE / radius))
    vertices = max(4, vertices + vertices % 2)
    # Rounded, so that a last bit of the platform's sin does not move a pixel.
    return radius * round(math.sqrt(vertices / (2 * math.pi) * math.sin(2 * math.pi / vertices)),
                          9)


def _premultiplied(colors: np.ndarray, opacity: float) -> tuple[int, np.ndarray]:
    """The 8-bit alpha and premultiplied colours cairo makes of RGB at ``opacity``: each
    channel times the opacity as a 16-bit number, rounded, then its top 8 bits (so that
    translucent strokes piled up darken as they do in cairo's render)."""
    def eight_bits(value: np.ndarray | float) -> np.ndarray:
        return (np.floor(np.asarray(value) * 65535.0 + 0.5).astype(np.int64) >> 8)

    alpha = int(eight_bits(opacity))
    return alpha, np.ascontiguousarray(eight_bits(colors / 255.0 * opacity), np.uint8)


def draw_layer(rgb: np.ndarray, layer: Layer, *, scale: tuple[float, float] = (1.0, 1.0),
               first_row: float = 0.0, colors: np.ndarray | None = None,
               opacity: float | None = None, start: int = 0, stop: int | None = None,
               tolerance: float = TOLERANCE) -> None:
    """Draw a layer's strokes (those of ``start:stop``) onto ``rgb`` in place, as
    :func:`draw_strokes` draws them.

    Parameters
    ----------
    rgb : numpy.ndarray
        The image, rows x width x 3 uint8, C-contiguous and writeable.
    layer : Layer
        The strokes: their packed control points, radius, colours and opacity.
    scale, first_row, tolerance
        As :func:`draw_strokes` takes them.
    colors : numpy.ndarray, optional
        One RGB colour per stroke of the whole layer, in place of the layer's.
    opacity : float, optional
        In place of the layer's.
    start, stop : int
        The strokes drawn, ``layer``'s ``start:stop`` (all by default).

    Examples
    --------
    >>> from painterly_vec.strokes.model import Layer
    >>> layer = Layer(radius=2.0, opacity=1.0, points=np.array([[1.0, 4.0], [7.0, 4.0]]),
    ...               offsets=np.array([0, 2]), colors=np.array([[0, 0, 255]], np.uint8))
    >>> rgb = np.zeros((8, 8, 3), np.uint8)
    >>> draw_layer(rgb, layer)
    >>> rgb[4, 4].tolist(), rgb[0, 4].tolist()
    ([0, 0, 255], [0, 0, 0])
    """
    stop = len(layer) if stop is None else min(stop, len(layer))
    if start >= stop:
        return
    offsets = np.asarray(layer.offsets, np.int64)[start : stop + 1]
    colors = np.asarray(layer.colors if colors is None else colors)
    if len(colors) != len(layer):
        raise ValueError(f"{len(layer)} strokes need {len(layer)} colours, not {len(colors)}")
    draw_strokes(rgb, np.ascontiguousarray(layer.points[offsets[0] : offsets[-1]], np.float64),
                 np.ascontiguousarray(offsets - offsets[0]),
                 np.ascontiguousarray(colors[start:stop], np.uint8), radius=layer.radius,
                 opacity=layer.opacity if opacity is None else opacity, scale=scale,
                 first_row=first_row, tolerance=tolerance)


class CoreCanvas:
    """An RGB image that layers are painted onto by the core, antialiased, on a background.

    A ``width`` x ``height`` source is drawn at ``scale``, or stretched to ``size`` (pixels
    across, down); ``rows`` (start, stop) keeps only those rows of that image, with the bytes
    those rows have in the whole.

    Examples
    --------
    >>> from painterly_vec.strokes.model import Layer
    >>> dot = Layer(radius=3.0, opacity=0.5, points=np.array([[8.0, 8.0]]),
    ...             offsets=np.array([0, 1]), colors=np.array([[0, 0, 0]], np.uint8))
    >>> canvas = CoreCanvas(16, 16, background=(255, 255, 255), scale=2.0)
    >>> canvas.draw_layer(dot)
    >>> image = canvas.to_rgb()
    >>> image.shape, image[16, 16].tolist(), image[0, 0].tolist()
    ((32, 32, 3), [127, 127, 127], [255, 255, 255])
    """

    def __init__(self, width: int, height: int, *, background: tuple[int, int, int],
                 scale: float = 1.0, size: tuple[int, int] | None = None,
                 rows: tuple[int, int] | None = None, tolerance: float = TOLERANCE) -> None:
        self.width, full_height = size or (max(1, round(width * scale)),
                                           max(1, round(height * scale)))
        if max(self.width, full_height) > MAX_SIDE:
            raise InputError(f"the raster core draws images of at most {MAX_SIDE} pixels a "
                             f"side, not {self.width} x {full_height}")
        self._first, stop = rows or (0, full_height)
        self.height = stop - self._first
        self._scale = (self.width / width, full_height / height)
        self._tolerance = tolerance
        self._rgb = np.empty((self.height, self.width, 3), np.uint8)
        self._rgb[:] = np.asarray(background, np.uint8)

    def draw_layer(self, layer: Layer, *, colors: np.ndarray | None = None,
                   opacity: float | None = None, start: int = 0,
                   stop: int | None = None) -> None:
        """Paint a layer's strokes (those of ``start:stop``) in their order, in their colours
        and opacity or these (``colors`` one per stroke of the whole layer)."""
        if len(layer) and self.height:
            draw_layer(self._rgb, layer, scale=self._scale, first_row=self._first,
                       colors=colors, opacity=opacity, start=start, stop=stop,
                       tolerance=self._tolerance)

    def to_rgb(self) -> np.ndarray:
        """The image as H x W x 3 uint8 (a copy)."""
        return self._rgb.copy()
