"""Reading back an SVG that painterly-vec wrote, and refusing any other.

``render`` hands an SVG to cairosvg, which follows ``<use>`` references, nested groups,
entities, styles and images wherever a file leads it. Our SVGs (paintings and plots, see
:mod:`painterly_vec.strokes.svg` and :mod:`painterly_vec.plot.svg`) use none of that: a root with a
size and a viewBox, an optional ``sodipodi:namedview``, a plot's ``<metadata>``, then layer
groups of paths and circles, the canvas layer (its rectangle as an embedded SVG image of
exactly our form), in a video's fade frames one group of layers at an opacity, and in a
self-drawing SVG its style sheet and each layer's strokes in timed step groups (rendered in
their end state, the painting). Checking
that shape first, in one pass over at most four levels, bounds the work of any file to its
size and turns every other SVG into a one-line refusal.
"""

from __future__ import annotations

import base64
import gzip
import io
import math
import re
import xml.etree.ElementTree as ElementTree
import zlib
from pathlib import Path

import numpy as np

from ..base.input_files import read_regular_file
from ..base.limits import (
    DEFAULT_MAX_POINTS,
    MAX_LAYERS,
    check_input_points,
    largest_visible_radius,
    max_json_bytes,
    nested_too_deeply,
)
from ..base.page import MM_PER_UNIT, PAGE_MM
from ..errors import InputError, Setting
from .svg_animation import STEP_CLASS, timing_css_text

_SVG = "{http://www.w3.org/2000/svg}"
_INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"
_SODIPODI = "{http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd}"

_ROOT = {"version", "width", "height", "viewBox"}
_XLINK = "{http://www.w3.org/1999/xlink}"
_PLOT = "{urn:painterly-vec:plot-statistics}"

_GROUP = {"id", f"{_INKSCAPE}groupmode", f"{_INKSCAPE}label", "fill", "stroke", "stroke-width",
          "stroke-linecap", "stroke-linejoin", "stroke-opacity", "fill-opacity",
          f"{_SODIPODI}insensitive"}
_FADE = {"id", "opacity"}
_SHAPES = {"path": {"id", "stroke", "d"}, "circle": {"id", "cx", "cy", "r", "fill"},
           "rect": {"width", "height", "fill"},
           "image": {"width", "height", "preserveAspectRatio", f"{_XLINK}href"}}
# The canvas image: a data URI of one rectangle, as svg.canvas_markup writes it.
_CANVAS_URI = re.compile(r"data:image/svg\+xml;base64,([A-Za-z0-9+/=]{1,400})")
_CANVAS_SVG = re.compile(r'<svg xmlns="http://www.w3.org/2000/svg" width="\d+" height="\d+" '
                         r'viewBox="0 0 \d+ \d+"><rect width="\d+" height="\d+" '
                         r'fill="#[0-9a-f]{6}"/></svg>')
# The self-drawing SVG's style sheet and step groups, as formats.svg_animation writes them
# (its own text, a step's length in milliseconds in place of the placeholder).
_ANIMATION_CSS = re.compile(re.escape(timing_css_text(0)).replace("0ms", r"\d{1,10}ms"))
_STEP = {"class": re.compile(re.escape(STEP_CLASS)),
         "style": re.compile(r"animation-delay:\d{1,10}ms")}
_NAMEDVIEW = {"id", f"{_INKSCAPE}document-units", "units"}
_LENGTH = re.compile(r"\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*(mm|cm|in|pt|pc|px)?\s*")
# Our d attributes hold M, C, L and h commands and numbers, nothing else.
_PATH_DATA = re.compile(r"[MCLh0-9.eE+\- ]*")


def _local(tag: str) -> str:
    return tag[len(_SVG):] if tag.startswith(_SVG) else tag


def _not_ours(source: str, what: str) -> InputError:
    return InputError(f"{source} is not an SVG painterly-vec wrote ({what})")


# What a page (PAGE_MM, the pages paint writes) and its viewBox may measure: far past any
# print or plot, and inside what cairo can scale by (a page of 1e300 mm, or a viewBox of
# 1e-300, is a matrix it cannot invert).
VIEW_BOX = 1e9  # the largest size and offset of a side, in user units; the least is 1e-3


def _check_size(root: ElementTree.Element, source: str) -> float:
    """Check the root's size and viewBox; the largest brush radius its page can show."""
    for key in ("width", "height"):
        value = root.get(key)
        match = _LENGTH.fullmatch(value or "")
        mm = float(match.group(1)) * MM_PER_UNIT[match.group(2) or "px"] if match else math.nan
        if not PAGE_MM[0] <= mm <= PAGE_MM[1]:
            raise _not_ours(source, f"it has no {key}" if value is None
                            else f"its {key} is {value!r}, not a length from "
                                 f"{PAGE_MM[0]:g} mm to {PAGE_MM[1]:g} mm")
    box = (root.get("viewBox") or "").split()
    try:
        numbers = [float(v) for v in box]
    except ValueError:
        numbers = []
    if len(numbers) != 4 or not all(abs(v) <= VIEW_BOX for v in numbers) or \
            not (numbers[2] >= 1e-3 and numbers[3] >= 1e-3):
        box_text = root.get("viewBox")
        raise _not_ours(source, "it has no viewBox" if box_text is None
                        else f"its viewBox is {box_text!r}, not four numbers of at most "
                             f"{VIEW_BOX:g} with a size of at least 0.001")
    return largest_visible_radius(abs(numbers[0]) + numbers[2], abs(numbers[1]) + numbers[3])


def _check_radius(element: ElementTree.Element, key: str, halved: bool, largest: float,
                  source: str) -> None:
    """A circle's r or a layer's stroke-width: a number that reaches no further than the page
    needs (cairo's time grows with it; a radius of 1e300 never finishes drawing)."""
    value = element.get(key)
    if value is None:
        return
    try:
        number = float(value) / (2 if halved else 1)
    except ValueError:
        number = math.nan
    if not 0 <= number <= largest:  # also nan and inf
        raise _not_ours(source, f"a <{_local(element.tag)}> has {key} {value!r}, not a number "
                        f"from 0 to {(2 if halved else 1) * largest:.2g}, the most its page shows")


# Attributes whose value is a number from 0 to 1, as ours write them (0.7, 1).
_FRACTIONS = {"opacity", "stroke-opacity", "fill-opacity"}
_FRACTION = re.compile(r"(?:0|1|0?\.[0-9]+|1\.0*)")


def _check_attributes(element: ElementTree.Element, allowed: set[str], source: str) -> None:
    for key, value in element.attrib.items():
        if key not in allowed:
            raise _not_ours(source, f"<{_local(element.tag)}> has an attribute {key!r}")
        if key in _FRACTIONS and not _FRACTION.fullmatch(value):
            raise _not_ours(source, f"<{_local(element.tag)}> has {key}={value!r}, not a "
                            "number from 0 to 1")


# Bytes handed to the XML parser at a time: a signal (Ctrl-C, SIGTERM) is taken between two.
_PARSE_CHUNK = 1 << 20


def _parse(data: bytes) -> ElementTree.Element:
    """Parse with no document type at all, a chunk at a time. Ours have none, and only a
    document type can declare entities (billion laughs) and external files; in the UTF-8 an
    SVG must be here, one is always the bytes ``<!DOCTYPE``, so refusing those leaves expat
    (the C parser, five times quicker than defusedxml's Python one) nothing to expand."""
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        raise ValueError("a document type")
    parser = ElementTree.XMLParser()
    for start in range(0, len(data), _PARSE_CHUNK):
        parser.feed(data[start : start + _PARSE_CHUNK])
    return parser.close()


def check_our_svg(data: bytes, source: str) -> ElementTree.Element:
    """The root of SVG text (UTF-8) laid out as painterly-vec writes it; :class:`InputError`
    if not.

    ``source`` names the file in messages.
    """
    try:
        root = _parse(data)
    except ElementTree.ParseError as error:
        raise InputError(f"{source} is not an SVG file ({error})") from None
    except RecursionError:
        raise nested_too_deeply(source) from None
    except ValueError:  # a document type, entities, external references
        raise _not_ours(source, "it has a document type or entity declarations") from None
    if root.tag != f"{_SVG}svg":
        raise InputError(f"{source} is XML but not SVG (its root is {root.tag!r})")
    _check_attributes(root, _ROOT, source)
    largest = _check_size(root, source)
    for child in root:
        if child.tag == f"{_SODIPODI}namedview":
            _check_attributes(child, _NAMEDVIEW, source)
            if len(child):
                raise _not_ours(source, "its namedview has children")
        elif child.tag == f"{_SVG}metadata":
            _check_metadata(child, source)
        elif child.tag == f"{_SVG}style":
            if child.attrib or len(child) or not _ANIMATION_CSS.fullmatch(child.text or ""):
                raise _not_ours(source, "its <style> is not the self-drawing SVG's timing")
        elif child.tag == f"{_SVG}g" and child.get("id") == "fade":
            _check_attributes(child, _FADE, source)
            for layer in child:
                if layer.tag != f"{_SVG}g":
                    raise _not_ours(source, f"its fade group holds <{_local(layer.tag)}>")
                _check_layer(layer, source, largest)
        elif child.tag == f"{_SVG}g":
            _check_layer(child, source, largest)
        else:
            raise _not_ours(source, f"it has <{_local(child.tag)}> outside a layer")
    return root


def _check_layer(group: ElementTree.Element, source: str, largest: float) -> None:
    _check_attributes(group, _GROUP, source)
    _check_radius(group, "stroke-width", True, largest, source)
    for shape in group:
        if shape.tag == f"{_SVG}g" and _is_step(shape):
            for inner in shape:
                _check_shape(inner, source, largest)
        else:
            _check_shape(shape, source, largest)


def _is_step(group: ElementTree.Element) -> bool:
    """Whether a group inside a layer is one of the self-drawing SVG's timed steps."""
    return (set(group.attrib) == set(_STEP)
            and all(_STEP[key].fullmatch(value) for key, value in group.attrib.items()))


def _check_shape(shape: ElementTree.Element, source: str, largest: float) -> None:
    """One stroke, or the canvas image, as our writers make it."""
    name = _local(shape.tag)
    if name not in _SHAPES or not shape.tag.startswith(_SVG):
        raise _not_ours(source, f"a layer holds <{name}>")
    _check_attributes(shape, _SHAPES[name], source)
    if len(shape):
        raise _not_ours(source, f"a <{name}> has children")
    if name == "circle":
        _check_radius(shape, "r", False, largest, source)
    if name == "path" and not _PATH_DATA.fullmatch(shape.get("d", "")):
        raise _not_ours(source, "a path has commands it never writes")
    if name == "image" and not _is_canvas_image(shape.get(f"{_XLINK}href", "")):
        raise _not_ours(source, "an image is not its canvas rectangle")


def _is_canvas_image(uri: str) -> bool:
    """Whether an image's data is the canvas rectangle we embed, and so refers to nothing."""
    match = _CANVAS_URI.fullmatch(uri)
    if match is None:
        return False
    try:
        inner = base64.b64decode(match.group(1), validate=True).decode("ascii")
    except (ValueError, UnicodeDecodeError):
        return False
    return _CANVAS_SVG.fullmatch(inner) is not None


def _check_metadata(metadata: ElementTree.Element, source: str) -> None:
    """A plot's statistics: plot elements two deep, with attributes and no text."""
    for element in metadata:
        if not element.tag.startswith(_PLOT):
            raise _not_ours(source, f"its metadata holds <{_local(element.tag)}>")
        for entry in element:
            if not entry.tag.startswith(_PLOT) or len(entry):
                raise _not_ours(source, "its metadata nests deeper than a plot's statistics")


# The most an .svgz may hold once unpacked: more than any painting's SVG (the Expressionist
# astronaut is 22 MB), far less than a gzip bomb would make of a small file.
MAX_SVGZ_BYTES = 512 << 20


def _unpacked(data: bytes, source: str, most: int) -> bytes:
    """The SVG in a gzipped file, read up to :data:`MAX_SVGZ_BYTES` and ``most`` bytes (an
    SVG over its points budget is refused by :func:`check_svg_budget`)."""
    try:
        with gzip.GzipFile(fileobj=io.BytesIO(data)) as packed:
            text = packed.read(min(MAX_SVGZ_BYTES, most) + 1)
    except (OSError, EOFError, zlib.error) as error:
        raise InputError(f"{source} is not a gzipped SVG ({error})") from None
    if len(text) > MAX_SVGZ_BYTES:
        raise InputError(f"{source} unpacks to more than {MAX_SVGZ_BYTES >> 20} MB, more than "
                         "any painting's SVG")
    return text


# An SVG's budget is stroke data's (``max_points``): as many bytes a point (ours writes at most
# about 80, a one-point stroke with its id and colour), at most an element a point besides
# the root, layers and the self-drawing SVG's step groups (250 a layer), and the points of
# its paths, counted in the bytes before any parsing (a parsed element costs about 0.3 KB).
max_svg_bytes = max_json_bytes
ELEMENTS_BESIDE_POINTS = 256 * MAX_LAYERS
# A number of path data starts after one of these (M, C, L, a space, or a sign after them);
# ids ("s-1-2"), colours, sizes and opacities start after a quote, "#", a letter or a minus
# after a digit, so they are not counted as points.
_PATH_LEAD = np.zeros(256, dtype=bool)
_PATH_LEAD[list(b"MCL ")] = True
_SIGN = np.zeros(256, dtype=bool)
_SIGN[list(b"+-")] = True
_DIGIT = np.zeros(256, dtype=bool)
_DIGIT[list(b"0123456789.")] = True
_COUNT_CHUNK = 1 << 23


def count_path_points(data: bytes) -> int:
    """The points of an SVG's path data (half its numbers that follow M, C, L or a space, or
    a sign after them), counted in its bytes a chunk at a time, without parsing it."""
    numbers = 0
    for start in range(0, len(data), _COUNT_CHUNK):
        head = max(0, start - 2)  # the two bytes before the chunk lead its first number
        chunk = np.frombuffer(data[head : start + _COUNT_CHUNK], dtype=np.uint8)
        digit, lead = _DIGIT[chunk], _PATH_LEAD[chunk]
        led = lead[1:-1] | (_SIGN[chunk[1:-1]] & lead[:-2])
        numbers += int(np.count_nonzero(digit[2:] & ~digit[1:-1] & led))
    return numbers // 2


def check_svg_budget(data: bytes, source: str, max_points: int) -> None:
    """:class:`InputError` if an SVG's bytes, elements or path points are more than an SVG
    of ``max_points`` points holds; counted before it is parsed."""
    most = max_svg_bytes(max_points)
    if len(data) > most:
        raise InputError(f"{source} is more than {most:,} bytes, more than an SVG of "
                         f"{max_points:,} points takes; ", Setting("max_points"),
                         " raises the limit")
    elements = data.count(b"<")
    if elements > max_points + ELEMENTS_BESIDE_POINTS:
        raise InputError(f"{source} holds {elements:,} elements, more than the limit of "
                         f"{max_points + ELEMENTS_BESIDE_POINTS:,} (its points and "
                         f"{ELEMENTS_BESIDE_POINTS:,}); ", Setting("max_points", str(elements)),
                         " allows it")
    check_input_points(count_path_points(data), source, max_points)


def read_our_svg(path: Path, max_points: int = DEFAULT_MAX_POINTS
                 ) -> tuple[bytes, ElementTree.Element]:
    """The bytes and root of an SVG file painterly-vec wrote, as it is or gzipped (``.svgz``);
    :class:`InputError` if not, or if it is larger than ``max_points`` points take (its bytes,
    elements and points counted before it is parsed, see :func:`check_svg_budget`)."""
    source = repr(str(path))
    most = max_svg_bytes(max_points)
    data = read_regular_file(Path(path), most)
    if Path(path).suffix.lower() == ".svgz":
        data = _unpacked(data, source, most)
    check_svg_budget(data, source, max_points)
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError(f"{source} is not an SVG file ({error})") from None
    return data, check_our_svg(data, source)
