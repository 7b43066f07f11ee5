"""Stated budgets, checked before the work that would exceed them starts.

* Decoded pixels: an image is not decoded, and no PNG is drawn, with more than ``max_pixels``
  pixels (100 megapixels by default; ``max_pixels`` changes it). An image's size is read
  from its header first, so a small file that claims a huge size costs nothing, and a file
  larger than such an image can be (:func:`max_file_bytes`) is not read.
* Plot points: a plot (``fill_pen`` passes included) has at most :data:`MAX_PLOT_POINTS`
  points, and a stroke at most :data:`MAX_FILL_PASSES` passes, counted before any is made
  (``plot.passes.fill_point_count``).
* Stroke points: ``render`` takes stroke data of at most ``max_points`` points (10 million by
  default), counted in the file's text before it is parsed (:func:`count_json_points`).
* Strokes: a painting has at most ``max_strokes`` strokes (2 million by default), bounded
  before it is painted: a layer makes at most a stroke a cell of its grid
  (``algorithm.planner.stroke_bound``).
* Nesting: files are read without recursion deeper than Python's limit; a deeper file is
  refused as nested too deeply (see :func:`nested_too_deeply`).
* Brush radii: what cannot be seen is not drawn. A stroke that reaches every point of its
  page with a margin looks the same at any larger radius, so stroke data's radii are cut to
  :func:`visible_radius` and an SVG's to :func:`largest_visible_radius`; cairo's time and
  memory grow with the radius (1e50 took 17 s and 3.5 GB, 1e300 never ended).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, OptionError, Setting, shown

DEFAULT_MAX_PIXELS = 100_000_000
# Coordinates beyond this are refused: their Bezier points would overflow to infinity (1e308
# gives "Minf" in the SVG), and no canvas is a billion pixels across.
MAX_COORDINATE = 1e9
MAX_RADIUS = 1024.0  # a style's largest brush, in pixels
# Brushes of a style given as radii, and layers of stroke data: a layer is a pass over the
# image, and a few are a painting (the paper's have 2 or 3).
MAX_LAYERS = 256
# Pens of a pen file: every real set has tens; the choice of K compares each with each.
MAX_PENS = 256
# A style's smallest brush: a stroke half a pixel wide. Below, a layer paints a stroke on every
# pixel and shows nothing finer, and its blur and grid divide by (nearly) nothing.
MIN_RADIUS = 0.25
MAX_FILL_PASSES = 1000
MAX_PLOT_POINTS = 20_000_000
# Stroke data: about 9 s and 0.6 GB a million points to PNG here (README, "Limits").
DEFAULT_MAX_POINTS = 10_000_000
# Strokes a painting may make, bounded by its grids before it is painted: the built-in styles
# make at most 1.25 million (pointillist, 1000 x 1000 pixels); a stroke holds its points
# (16 bytes each) and about 20 bytes of its own, and its SVG about 35 bytes a point.
DEFAULT_MAX_STROKES = 2_000_000
# Refining's length: its moves are SECONDS times the rate, about what a core tries in a second
# on a 1000-pixel photo of 16,000 strokes (docs/benchmarks.md), so that --refine 10 takes about
# ten seconds there and elsewhere what it takes, with the same strokes; an hour at most.
REFINE_MOVES_PER_SECOND = 2000
MAX_REFINE_SECONDS = 3600.0
# What may follow a list's "[" when the list does not hold a number first: a point does.
_NOT_A_POINT = (b"[[", b"[{", b"[]", b'["', b"[t", b"[f", b"[n")


def _megapixels(count: int) -> str:
    return f"{count / 1e6:,.4g} megapixels" if count >= 1e6 else f"{count:,} pixels"


def check_max_pixels(value: int) -> int:
    """``max_pixels``: a whole number of pixels, at least 4 (a 2 x 2 image)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 4:
        raise OptionError(Setting("max_pixels", repr(value)),
                          " must be a whole number of pixels, 4 or more")
    return value


def parse_max_pixels(text: str) -> int:
    """``max_pixels`` as text, such as a command line gives it (digits, optionally grouped
    with _ or ,)."""
    cleaned = text.strip().replace("_", "").replace(",", "")
    if not (cleaned.isascii() and cleaned.isdigit() and int(cleaned) >= 4):
        raise OptionError(f"{text!r} is not a whole number of pixels, 4 or more")
    return int(cleaned)


def max_file_bytes(max_pixels: int) -> int:
    """The largest image file read into memory: an uncompressed 16-bit RGBA image of
    ``max_pixels`` pixels, and room for its headers."""
    return 8 * max_pixels + (16 << 20)


def check_input_pixels(width: int, height: int, what: str, max_pixels: int) -> None:
    """:class:`InputError` if an input of ``width`` x ``height`` pixels is over the budget."""
    count = int(width) * int(height)
    if count > max_pixels:
        raise InputError(f"{what} is {width} x {height} pixels ({_megapixels(count)}), more "
                         f"than the limit of {_megapixels(max_pixels)}; ",
                         Setting("max_pixels", str(count)), " allows it")


def check_output_pixels(width: int, height: int, what: str, max_pixels: int) -> None:
    """:class:`OptionError` if an output of ``width`` x ``height`` pixels is over the budget."""
    count = int(width) * int(height)
    if count > max_pixels:
        raise OptionError(f"{what} would be {width} x {height} pixels ({_megapixels(count)}), "
                          f"more than the limit of {_megapixels(max_pixels)}; lower ",
                          Setting("dpi"), ", or ", Setting("max_pixels", str(count)), " allows it")


def scale_within(width: int, height: int, max_pixels: int) -> float:
    """A scale at which a ``width`` x ``height`` image, each side rounded, has at most
    ``max_pixels`` pixels: the root of (width s + 1/2)(height s + 1/2) = max_pixels, which
    bounds the rounded sides' product. (A side is drawn at least one pixel wide, so below
    a pixel a side the caller's own size, already checked, is the floor.)"""
    half_sum = (width + height) / 2
    return (math.sqrt(half_sum**2 - 4 * width * height * (0.25 - max_pixels)) - half_sum) \
        / (2 * width * height)


def check_fill_passes(passes: int, radius: float) -> None:
    """:class:`OptionError` if a brush of ``radius`` would need more than the allowed passes."""
    if passes > MAX_FILL_PASSES:
        raise OptionError(f"filling brushes of radius {radius:g} px would take {passes:,} pen "
                          f"passes a stroke, more than the limit of {MAX_FILL_PASSES:,}; use a "
                          "wider ", Setting("fill_pen"), " or a smaller ", Setting("size"))


def check_plot_points(count: int) -> None:
    """:class:`OptionError` if a plot would have more than :data:`MAX_PLOT_POINTS` points."""
    if count > MAX_PLOT_POINTS:
        raise OptionError(f"the plot's pen passes would have {count:,} points, more than the "
                          f"limit of {MAX_PLOT_POINTS:,}; use a wider ", Setting("fill_pen"),
                          " or a smaller ", Setting("size"))


def count_json_points(text: bytes) -> int:
    """The [x, y] points of stroke data's JSON text, counted without parsing it: its lists that
    start with a number (exact for any file :mod:`~painterly_vec.formats.strokes_json` reads)."""
    compact = text.translate(None, b" \t\r\n")
    return compact.count(b"[") - sum(compact.count(pair) for pair in _NOT_A_POINT)


def check_input_points(count: int, what: str, max_points: int) -> None:
    """:class:`InputError` if stroke data of ``count`` points is over the budget."""
    if count > max_points:
        raise InputError(f"{what} holds {count:,} points, more than the limit of "
                         f"{max_points:,}; ", Setting("max_points", str(count)), " allows it")


# The most control points one stroke of stroke data may have: a style's longest stroke
# (max_length = 10,000 steps from its first point). A longer one, one random walk of two
# million points, took cairo over a minute to fill.
MAX_STROKE_POINTS = 10_001
# Stroke data's bytes a point may take: ours writes a point in at most 40 (two coordinates of
# 17 digits within 1e9, "[-999999999.9999999,-999999999.9999999],"), a one-point stroke in 80
# with its colour and brackets; a file longer for its points budget is refused unread.
JSON_BYTES_A_POINT = 96
JSON_BYTES_BASE = 1 << 20


def max_json_bytes(max_points: int) -> int:
    """The most bytes of stroke data read for a budget of ``max_points`` points."""
    return JSON_BYTES_BASE + JSON_BYTES_A_POINT * max_points


def check_max_points(value: int) -> int:
    """``max_points``: a whole number of points, 1 or more."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise OptionError(Setting("max_points", repr(value)),
                          " must be a whole number of points, 1 or more")
    return value


def check_max_strokes(value: int) -> int:
    """``max_strokes``: a whole number of strokes, 1 or more."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise OptionError(Setting("max_strokes", repr(value)),
                          " must be a whole number of strokes, 1 or more")
    return value


def check_refine(seconds: object) -> float:
    """``seconds`` of refining as a float, or :class:`OptionError` naming the setting."""
    if isinstance(seconds, bool) or not isinstance(seconds, int | float) \
            or not 0 <= seconds <= MAX_REFINE_SECONDS:  # NaN fails too
        raise OptionError(Setting("refine", shown(seconds)), " must be a number of seconds from "
                          f"0 to {MAX_REFINE_SECONDS:g}")
    return float(seconds)


def _round_up(value: float) -> float:
    """``value`` rounded up to two significant digits, which an SVG writes exactly."""
    if not math.isfinite(value):  # a viewBox near the float limit: no bound to round
        return value
    step = 10.0 ** (math.floor(math.log10(value)) - 1)
    return math.ceil(value / step) * step


def _page_reach(farthest: float, width: float, height: float) -> float:
    """The radius past which a stroke ``farthest`` from each of a page's points covers the
    page whole: that distance and the page's diagonal as a margin (antialiasing and cairo's
    flattening, a fraction of a pixel, stay outside the page), and at least a style's largest
    brush, so that no painting painterly-vec makes is changed."""
    return max(MAX_RADIUS, _round_up(farthest + math.hypot(width, height)))


def visible_radius(radius: float, points: np.ndarray, width: float, height: float) -> float:
    """``radius``, or a smaller one that draws the same pixels on a ``width`` x ``height``
    page, for strokes through these control points (P x 2, source pixels).

    Every point of the page is within the farthest distance from a control point to a corner
    of each stroke (a stroke starts in its control points' hull), so beyond that a stroke
    covers the whole page at either radius.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    across = np.maximum(np.abs(points), np.abs(points - [width, height]))
    farthest = float(np.hypot(across[:, 0], across[:, 1]).max(initial=0.0))
    return min(radius, _page_reach(farthest, width, height))


def largest_visible_radius(width: float, height: float) -> float:
    """The largest radius :func:`visible_radius` gives on such a page, whatever the points
    (within :data:`MAX_COORDINATE` of the origin): a file that asks more is not ours."""
    return _page_reach(math.hypot(MAX_COORDINATE + width, MAX_COORDINATE + height), width,
                       height)


def nested_too_deeply(what: str) -> InputError:
    """The error for a file whose nesting reached Python's recursion limit."""
    return InputError(f"{what} is nested too deeply to read")
