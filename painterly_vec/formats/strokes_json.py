"""A painting's strokes as JSON data, for scripts that edit them and render them again.

The file holds what the SVG shows, before it becomes Bezier markup::

    {"format": "painterly-vec-strokes", "version": 1,
     "width": 512, "height": 512, "canvas": "#ffffff",
     "print": {"width": "200mm", "height": "200mm"},
     "layers": [{"radius": 8.0, "opacity": 1.0,
                 "strokes": [{"points": [[x, y], ...], "color": "#rrggbb"}, ...]}, ...]}

``points`` are a stroke's B-spline control points in source pixels (the SVG's path is the
exact Bezier form of that spline), ``color`` its colour, and layers go from the first painted
(largest brush) to the last, strokes in drawing order. ``print``, the printed size the SVG was
given, is there only if one was. Numbers are written at full precision, so a painting read
back renders to the same bytes.
"""

from __future__ import annotations

import gc
import json
import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from itertools import chain
from pathlib import Path

import numpy as np

from ..base.hexcolors import hex_color, parse_hex
from ..base.input_files import read_regular_file
from ..base.limits import (
    DEFAULT_MAX_POINTS,
    MAX_COORDINATE,
    MAX_LAYERS,
    MAX_STROKE_POINTS,
    check_input_points,
    count_json_points,
    max_json_bytes,
    nested_too_deeply,
    visible_radius,
)
from ..base.page import parse_length
from ..errors import InputError, OptionError, Setting, shown
from ..strokes.model import Layer, Painting
from ..strokes.packed import offsets_from_lengths

FORMAT = "painterly-vec-strokes"
VERSION = 1


def painting_to_dict(painting: Painting, *, size: tuple[str, str] | None = None) -> dict:
    """The painting as plain JSON-ready data (see the module docstring for the layout).

    ``size`` is the printed width and height, e.g. ``("200mm", "150mm")``, if there is one.
    """
    layers = []
    for layer in painting.layers:
        points = layer.points.tolist()
        bounds = layer.offsets.tolist()
        colors = [hex_color(c) for c in layer.colors.tolist()]
        strokes = [{"points": points[a:b], "color": color}
                   for a, b, color in zip(bounds[:-1], bounds[1:], colors, strict=True)]
        layers.append({"radius": layer.radius, "opacity": layer.opacity, "strokes": strokes})
    data = {"format": FORMAT, "version": VERSION, "width": painting.width,
            "height": painting.height, "canvas": hex_color(painting.canvas)}
    if size is not None:
        data["print"] = {"width": size[0], "height": size[1]}
    return data | {"layers": layers}


def painting_to_json(painting: Painting, *, size: tuple[str, str] | None = None) -> str:
    """The painting as JSON text: one line per stroke, so that diffs and editors stay readable."""
    data = painting_to_dict(replace(painting, layers=()), size=size)
    del data["layers"]
    # One join of every piece at the end: the text is made once, not copied layer by layer.
    pieces = [json.dumps(data)[:-1], ', "layers": [\n']
    for number, layer in enumerate(painting.layers):
        shared = json.dumps({"radius": layer.radius, "opacity": layer.opacity})[:-1]
        pieces += [",\n" if number else "", shared, ', "strokes": [\n']
        for start in range(0, len(layer), _JSON_CHUNK):
            pieces += [",\n" if start else "", _strokes_text(layer, start)]
        pieces.append("\n]}")
    pieces.append("\n]}\n")
    return "".join(pieces)


# Strokes made into Python lists at a time: a point as lists and floats takes about 200 bytes
# (a layer at once held 779 MB for the 3.57 million points of 262,144 strokes), its text 38.
_JSON_CHUNK = 8192


def _strokes_text(layer: Layer, start: int) -> str:
    """The lines of strokes ``start`` to ``start + _JSON_CHUNK`` of a layer, one encoder call
    for them all, without the newline after the last."""
    offsets = layer.offsets[start : start + _JSON_CHUNK + 1]
    points = layer.points[offsets[0] : offsets[-1]].tolist()
    bounds = (offsets - offsets[0]).tolist()
    colors = [hex_color(c) for c in layer.colors[start : start + _JSON_CHUNK].tolist()]
    strokes = [{"points": points[a:b], "color": color}
               for a, b, color in zip(bounds[:-1], bounds[1:], colors, strict=True)]
    text = json.dumps(strokes, separators=(",", ":"))[1:-1]
    return text.replace('},{"points"', '},\n{"points"')


def _color(value, where: str) -> tuple[int, int, int]:
    color = parse_hex(value)
    if color is not None:
        return color
    raise InputError(f"{where}: colour {shown(value)} is not #rrggbb")


def _number(value, where: str, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or \
            not math.isfinite(_as_float(value)):
        raise InputError(f"{where} must be a number, not {shown(value)}")
    if positive and not value > 0:
        raise InputError(f"{where} must be positive, not {shown(value)}")
    return float(value)


def _as_float(value: int | float) -> float:
    """A JSON number as a float: an integer of hundreds of digits is infinite."""
    try:
        return float(value)
    except OverflowError:
        return math.inf


def painting_from_dict(data, source: str = "the stroke data") -> Painting:
    """A painting from data laid out as :func:`painting_to_dict` writes it.

    Raises :class:`InputError` naming the first problem found.
    """
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise InputError(f"{source} is not a painterly-vec stroke file "
                         f'(no "format": "{FORMAT}")')
    if type(data.get("version")) is not int or data["version"] != VERSION:
        raise InputError(f"{source} has version {shown(data.get('version'))}; this painterly-vec "
                         f"reads version {VERSION}")
    size = []
    for key in ("width", "height"):
        value = data.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or \
                not 1 <= value <= MAX_COORDINATE:
            raise InputError(f"{source}: {key} must be a whole number of pixels from 1 to "
                             f"{MAX_COORDINATE:,.0f}, not {shown(value)}")
        size.append(value)
    canvas = _color(data.get("canvas"), f"{source}: canvas")
    if not isinstance(data.get("layers"), list):
        raise InputError(f"{source}: layers must be a list")
    if len(data["layers"]) > MAX_LAYERS:
        raise InputError(f"{source} has {len(data['layers']):,} layers, more than the "
                         f"{MAX_LAYERS} of a painting")
    layers = []
    for n, entry in enumerate(data["layers"], start=1):
        where = f"{source}: layer {n}"
        if not isinstance(entry, dict) or not isinstance(entry.get("strokes"), list):
            raise InputError(f"{where} must have a list of strokes")
        radius = _number(entry.get("radius"), f"{where} radius", positive=True)
        opacity = _number(entry.get("opacity", 1.0), f"{where} opacity")
        if not 0 < opacity <= 1:
            raise InputError(f"{where} opacity must be in (0, 1], not {shown(opacity)}")
        layers.append(_visible(_layer(entry["strokes"], radius, opacity, where), *size))
    return Painting(width=size[0], height=size[1], canvas=canvas, layers=tuple(layers))


def _layer(strokes: list, radius: float, opacity: float, where: str) -> Layer:
    """The layer of some strokes' data: all checked at once, one by one only to name an error."""
    try:
        lengths = [len(stroke["points"]) for stroke in strokes]
        # No dtype: numbers only give an integer or float array ("1" would be read as 1).
        flat = list(chain.from_iterable(s["points"] for s in strokes))
        points = np.array(flat) if strokes else np.zeros((0, 2))
        colors = [parse_hex(stroke["color"]) for stroke in strokes]
        valid = (points.ndim == 2 and points.shape[1] == 2 and min(lengths, default=1) >= 1
                 and points.dtype.kind in "iuf" and len(points) == sum(lengths)
                 and bool(np.all(np.abs(points) <= MAX_COORDINATE)) and None not in colors
                 and not _has_booleans(flat))
        points = points.astype(np.float64)
    except (TypeError, ValueError, KeyError, OverflowError):
        valid = False
    if valid and max(lengths, default=0) > MAX_STROKE_POINTS:
        longest = int(np.argmax(lengths))
        raise InputError(f"{where} stroke {longest} has {lengths[longest]:,} points, more than "
                         f"the {MAX_STROKE_POINTS:,} of a style's longest stroke")
    if valid:
        return Layer(radius=radius, opacity=opacity, points=points,
                     offsets=offsets_from_lengths(lengths),
                     colors=np.array(colors, dtype=np.uint8).reshape(-1, 3))
    return _layer_one_by_one(strokes, radius, opacity, where)


def _visible(layer: Layer, width: int, height: int) -> Layer:
    """The layer with its radius cut to what draws the same pixels on the page: a radius of
    1e300 would never finish drawing."""
    radius = visible_radius(layer.radius, layer.points, width, height)
    if radius == layer.radius:
        return layer
    return Layer(radius=radius, opacity=layer.opacity, points=layer.points,
                 offsets=layer.offsets, colors=layer.colors)


def _has_booleans(points: list) -> bool:
    """Whether [x, y] pairs hold true or false, which numpy would silently take as 1 and 0."""
    return any(type(x) is bool or type(y) is bool for x, y in points)


def _layer_one_by_one(strokes: list, radius: float, opacity: float, where: str) -> Layer:
    points, lengths, colors = [], [], []
    for i, stroke in enumerate(strokes):
        at = f"{where} stroke {i}"
        if not isinstance(stroke, dict):
            raise InputError(f"{at} must be an object with points and color")
        try:
            array = np.asarray(stroke.get("points"))
        except (TypeError, ValueError, OverflowError):
            array = np.zeros((0, 0))
        if array.ndim != 2 or array.shape[1] != 2 or len(array) < 1 or \
                array.dtype.kind not in "iuf" or _has_booleans(stroke["points"]):
            raise InputError(f"{at}: points must be a list of one or more [x, y] numbers")
        if not np.all(np.abs(array) <= MAX_COORDINATE):
            raise InputError(f"{at}: points must be finite and within {MAX_COORDINATE:g} "
                             "pixels of the origin")
        if len(array) > MAX_STROKE_POINTS:
            raise InputError(f"{at} has {len(array):,} points, more than the "
                             f"{MAX_STROKE_POINTS:,} of a style's longest stroke")
        points.append(array)
        lengths.append(len(array))
        colors.append(_color(stroke.get("color"), at))
    return Layer(radius=radius, opacity=opacity,
                 points=np.concatenate(points) if points else np.zeros((0, 2)),
                 offsets=offsets_from_lengths(lengths),
                 colors=np.array(colors, dtype=np.uint8).reshape(-1, 3))


def print_size_from_dict(data: dict, source: str = "the stroke data") -> tuple[str, str] | None:
    """The printed width and height the data records (checked), or None."""
    if "print" not in data:
        return None
    entry = data["print"]
    if not isinstance(entry, dict):
        raise InputError(f"{source}: print must be an object with width and height")
    sizes = []
    for key in ("width", "height"):
        value = entry.get(key)
        try:
            parse_length(value if isinstance(value, str) else repr(value),
                         what=f"{source}: print {key}")
        except OptionError as error:  # here the length is the file's, not an option's
            raise InputError(str(error)) from None
        sizes.append(str(value))  # a length as text: parse_length took it
    return sizes[0], sizes[1]


@contextmanager
def _collector_paused() -> Iterator[None]:
    """No cyclic garbage collection meanwhile: decoding makes a list per point, and each
    collection walks every one made so far, so parsing took time growing as the square of the
    points (a million: 13 s of 20). Decoded JSON holds no cycles for it to find."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def read_strokes(path: Path, max_points: int = DEFAULT_MAX_POINTS
                 ) -> tuple[Painting, tuple[str, str] | None]:
    """The painting in a stroke file written by :func:`painting_to_json`, and its printed size
    (None if it has none). A file of more than ``max_points`` points is refused unparsed."""
    path = Path(path)
    most = max_json_bytes(max_points)
    text = read_regular_file(path, most)
    if len(text) > most:
        raise InputError(f"{str(path)!r} is more than {most:,} bytes, more than stroke data of "
                         f"{max_points:,} points takes; ", Setting("max_points"),
                         " raises the limit")
    check_input_points(count_json_points(text), repr(str(path)), max_points)
    with _collector_paused():
        try:
            data = json.loads(text.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as error:
            raise InputError(f"{str(path)!r} is not JSON ({error})") from None
        except RecursionError:  # the decoder recurses into nested lists and objects
            raise nested_too_deeply(repr(str(path))) from None
        del text
        painting = painting_from_dict(data, repr(str(path)))
        return painting, print_size_from_dict(data, repr(str(path)))


def read_painting(path: Path, max_points: int = DEFAULT_MAX_POINTS) -> Painting:
    """The painting in a stroke file written by :func:`painting_to_json`."""
    return read_strokes(path, max_points)[0]
