"""A painting's SVG read back as its strokes, for ``render`` to draw as it draws stroke data.

A painting's SVG (:func:`painterly_vec.strokes.svg.painting_to_svg`, the self-drawing SVG's
end state too) holds each stroke as the exact Bezier form of its B-spline, rounded to two
decimals. The handles of each Bezier segment depend on two control points only (see
:mod:`painterly_vec.strokes.spline`), by a 2 x 2 weight of the segment's place in the stroke,
so the control points come back from the handles with one solve a segment, for a whole layer
at once: a painting of 23,114 strokes is read in a fraction of a second, where an SVG
renderer took seconds (0.8 ms an element) and a parsed element tree of it a few KB a stroke.

A stroke of one Bezier segment comes back as that segment's four points (a spline of two or
three points draws the same curve), a disc as its one point. Our other SVGs (plots, a video's
fade frames, older files with circles) are not paintings here: ``render`` draws them as SVG.
"""

from __future__ import annotations

import base64
import re
import xml.etree.ElementTree as ElementTree

import numpy as np

from ..base.limits import MAX_STROKE_POINTS
from ..errors import InputError
from ..strokes.model import Layer, Painting
from ..strokes.packed import offsets_from_lengths
from ..strokes.spline import handle_solvers

_SVG = "{http://www.w3.org/2000/svg}"
_XLINK_HREF = "{http://www.w3.org/1999/xlink}href"
_NUMBER = r"-?[0-9]+(?:\.[0-9]+)?"
# A stroke's d as strokes.svg writes it: a disc, or M and C segments of six numbers.
_STROKE = re.compile(rf"M{_NUMBER} {_NUMBER}(?:h0\.01|(?:C{_NUMBER}(?: {_NUMBER}){{5}})+)")
_COLOR = re.compile(r"#[0-9a-f]{6}")
_CANVAS_FILL = re.compile(rb'fill="#([0-9a-f]{6})"')
_BOX = re.compile(r"0 0 ([1-9][0-9]{0,8}) ([1-9][0-9]{0,8})")
_CHUNK = 4096  # strokes read in one step: a signal is taken between two
# What a painting's layer group says of how its strokes are drawn.
_PAINTED = {"fill": "none", "stroke-linecap": "round", "stroke-linejoin": "round"}


def painting_from_svg(root: ElementTree.Element, source: str
                      ) -> tuple[Painting, tuple[str, str]] | None:
    """The painting in a painting's SVG (checked by
    :func:`~painterly_vec.formats.svg_read.check_our_svg`) and its printed width and height,
    or None for our SVGs that are not a painting's (drawn as SVG).

    :class:`InputError` if a stroke has more control points than stroke data may
    (:data:`~painterly_vec.base.limits.MAX_STROKE_POINTS`).
    """
    box = _BOX.fullmatch(root.get("viewBox", ""))
    if box is None:
        return None
    canvas, layers = (255, 255, 255), list[Layer]()
    for group in root:
        if group.tag in (f"{_SVG}style", "{http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd}"
                                         "namedview"):
            continue
        if group.tag != f"{_SVG}g" or group.get("id") == "fade":
            return None
        if group.get("id") == "canvas":
            color = _canvas_color(group)
            if color is None or layers:  # a canvas over strokes is not ours
                return None
            canvas = color
            continue
        layer = _layer(group, source)
        if layer is None:
            return None
        layers.append(layer)
    width, height = int(box.group(1)), int(box.group(2))
    size = _with_unit(root.get("width", "")), _with_unit(root.get("height", ""))
    return Painting(width=width, height=height, canvas=canvas, layers=tuple(layers)), size


def _with_unit(length: str) -> str:
    """An SVG length with its unit: a bare number is in pixels."""
    length = length.strip()
    return length + "px" if length[-1:].isdigit() or length[-1:] == "." else length


def _canvas_color(group: ElementTree.Element) -> tuple[int, int, int] | None:
    """The colour of the canvas rectangle our writers embed as an image."""
    if len(group) != 1 or group[0].tag != f"{_SVG}image":
        return None
    uri = group[0].get(_XLINK_HREF, "")
    fill = _CANVAS_FILL.search(base64.b64decode(uri.partition(",")[2]))
    if fill is None:
        return None
    red, green, blue = bytes.fromhex(fill.group(1).decode("ascii"))
    return red, green, blue


def _layer(group: ElementTree.Element, source: str) -> Layer | None:
    """A layer group's strokes, or None if it is not a painting's layer."""
    if "stroke" in group.attrib or "stroke-width" not in group.attrib:
        return None  # a plot's pen group
    if float(group.get("stroke-width", "")) <= 0:
        return None  # no brush of ours: cairosvg draws it (as nothing)
    if any(group.get(key) != value for key, value in _PAINTED.items()):
        return None
    paths = [shape for child in group for shape in (child if child.tag == f"{_SVG}g" else
                                                     (child,))]
    if any(path.tag != f"{_SVG}path" for path in paths):
        return None
    data = [path.get("d", "") for path in paths]
    colors = [path.get("stroke", "") for path in paths]
    for start in range(0, len(paths), _CHUNK):
        if not (all(map(_STROKE.fullmatch, data[start : start + _CHUNK]))
                and all(map(_COLOR.fullmatch, colors[start : start + _CHUNK]))):
            return None
    points, lengths = _control_points(data, source)
    rgb = np.frombuffer(bytes.fromhex("".join(colors).replace("#", "")), dtype=np.uint8)
    return Layer(radius=float(group.get("stroke-width", "")) / 2,
                 opacity=float(group.get("stroke-opacity", "1")), points=points,
                 offsets=offsets_from_lengths(lengths), colors=rgb.reshape(-1, 3))


def _control_points(data: list[str], source: str) -> tuple[np.ndarray, np.ndarray]:
    """The control points of strokes written as these d attributes (checked), packed, and
    each stroke's count of them."""
    segments = np.fromiter(map(str.count, data, ["C"] * len(data)), dtype=np.int64,
                           count=len(data))
    lengths = np.where(segments == 0, 1, segments + 3)
    if len(lengths) and lengths.max() > MAX_STROKE_POINTS:
        raise InputError(f"{source} has a stroke of {int(lengths.max()):,} control points, more "
                         f"than the {MAX_STROKE_POINTS:,} of a style's longest stroke")
    starts = offsets_from_lengths(np.where(segments == 0, 1, 3 * segments + 1))
    beziers = np.concatenate([np.zeros(0)] + [
        np.fromstring(" ".join(data[i : i + _CHUNK]).replace("h0.01", "").replace("M", " ")
                      .replace("C", " "), sep=" ") for i in range(0, len(data), _CHUNK)])
    beziers = beziers.reshape(-1, 2)
    assert len(beziers) == starts[-1], "the d attributes were checked"
    offsets = offsets_from_lengths(lengths)
    points = np.empty((int(offsets[-1]), 2))
    points[offsets[:-1]] = beziers[starts[:-1]]  # the first point
    points[offsets[1:] - 1] = beziers[starts[1:] - 1]  # the last (a disc's one)
    # Segment s of a stroke of k gives its middle control points s + 1 and s + 2 from its
    # handles; each stroke keeps point s + 1 of every segment and s + 2 of its last.
    stroke = np.repeat(np.arange(len(data)), segments)
    s = np.arange(len(stroke)) - (np.cumsum(segments) - segments)[stroke]
    k = segments[stroke]
    block = 3 * np.minimum(s, 2) + np.minimum(k - s, 3) - 1
    first = starts[stroke] + 3 * s + 1
    handles = np.stack([beziers[first], beziers[first + 1]], axis=1)  # S x 2 x 2
    middle = np.einsum("sij,sjd->sid", handle_solvers()[block], handles)
    points[offsets[stroke] + s + 1] = middle[:, 0]
    last = s == k - 1
    points[offsets[stroke[last]] + s[last] + 2] = middle[last, 1]
    return points, lengths
