"""Painting -> SVG that plotter, print and illustration tools take as it is.

The root has width/height and a viewBox in source pixels. Each brush layer is one ``<g>``
directly under ``<svg>``: an Inkscape layer labelled with its number first ("1 brush 8px"), with a
unique id, carrying what its strokes share (stroke width 2 R, round caps and joins, no fill, the
layer's opacity as stroke-opacity so that strokes blend one by one, as painted).
Each stroke is a ``<path>`` of M and C commands (its B-spline's exact Bezier form) with its
colour; a one-point stroke is a path 0.01 long, which round caps draw as a disc of radius R and
vpype reads as a dot (a ``<circle>`` it reads as a ring, and its page crop cuts rings at the
edge). Coordinates have at most two decimals.

The markup is built as text: a painting has up to hundreds of thousands of elements, and an
element tree costs about twenty times as much time for the same bytes.
"""

from __future__ import annotations

import base64
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from ..base.hexcolors import hex_color
from .shape import disc_mask, is_disc
from .spline import layer_beziers, packed_beziers

if TYPE_CHECKING:  # value types only: model imports this module to draw itself
    from .model import Layer, Painting

SVG_NS = "http://www.w3.org/2000/svg"
INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
SODIPODI_NS = "http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"


DOT = "h0.01"  # what follows a one-point stroke's M: a line round caps draw as its disc


def fmt_size(value: float) -> str:
    """A brush size: six significant digits, so that even tiny brushes keep their width."""
    return f"{value:.6g}"


def fmt(value: float) -> str:
    """A number with at most two decimals and no trailing zeros."""
    text = f"{value:.2f}".rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def rounded(values: np.ndarray) -> list:
    # Adding 0.0 turns -0.0 into 0.0; tolist gives the shortest repr of each rounded float.
    return (np.round(values, 2) + 0.0).tolist()


def path_data(beziers: np.ndarray) -> list[str]:
    """The ``d`` attribute of each stroke from its Bezier points (m x (3 k + 1) x 2)."""
    segments = (beziers.shape[1] - 1) // 3
    # Every number is followed by a space or "C", so whole numbers drop their ".0" in one pass.
    template = ("M{} {} " + "C{} {} {} {} {} {} " * segments).replace(" C", "C")
    return [template.format(*numbers).replace(".0 ", " ").replace(".0C", "C").rstrip()
            for numbers in rounded(beziers.reshape(len(beziers), -1))]


def layer_markup(layer: Layer, number: int, prefix: str = "") -> list[str]:
    """The elements of a layer's strokes, in drawing order, with ids ``s-<layer>-<n>`` (after
    ``prefix``).

    One ``str.format`` per stroke: the reference form of :func:`layer_text`, which writes the
    same text and falls back to this for coordinates it does not format (not finite, huge).
    """
    elements = [""] * len(layer)
    colors = [hex_color(c) for c in layer.colors.tolist()]
    for n, (index, beziers) in layer_beziers(layer).items():
        data = ([f"M{fmt(x)} {fmt(y)}{DOT}" for x, y in rounded(beziers[:, 0])] if is_disc(n)
                else path_data(beziers))
        for i, d in zip(index.tolist(), data, strict=True):
            elements[i] = f'<path id="{prefix}s-{number}-{i}" stroke="{colors[i]}" d="{d}"/>'
    return elements


# Text is assembled as bytes in numpy: each piece (a stroke's opening up to its first
# coordinate, or one Bezier point with what follows it) is a row of a zero-padded byte matrix,
# and dropping the zeros leaves the text. str.format per stroke wrote about 20 MB a second.
_TEXT_CHUNK = 8192  # strokes per block, so the padded matrices stay a few megabytes
_MAX_HUNDREDTHS = 10**15  # beyond this float repr turns to exponents: left to layer_markup
_HEX = np.frombuffer(b"0123456789abcdef", dtype=np.uint8)


def _const(text: str, rows: int) -> np.ndarray:
    return np.broadcast_to(np.frombuffer(text.encode("ascii"), dtype=np.uint8),
                           (rows, len(text)))


def _pad(matrix: np.ndarray, width: int) -> np.ndarray:
    return np.pad(matrix, ((0, 0), (0, width - matrix.shape[1])))


def _int_bytes(values: np.ndarray) -> np.ndarray:
    """Decimal digits of non-negative integers, right-aligned, leading zeros as 0 bytes."""
    top = int(values.max()) if len(values) else 0
    powers = 10 ** np.arange(len(str(top)) - 1, -1, -1, dtype=np.int64)
    digits = (values[:, None] // powers) % 10 + ord("0")
    shown = (values[:, None] >= powers) | (powers == 1)  # the units digit always shows
    return np.where(shown, digits, 0).astype(np.uint8)


def _number_bytes(hundredths: np.ndarray) -> np.ndarray:
    """``fmt`` of non-negative values given in integer hundredths: digits, at most two
    decimals (the sign is written apart)."""
    whole, fraction = np.divmod(hundredths, 100)
    tenths, last = np.divmod(fraction, 10)
    tail = np.stack([np.where(fraction > 0, ord("."), 0), np.where(fraction > 0, tenths + 48, 0),
                     np.where(last > 0, last + 48, 0)], axis=1).astype(np.uint8)
    return np.concatenate([_int_bytes(whole), tail], axis=1)


_number_table = np.zeros((0, 4), dtype=np.uint8)


def _numbers_bytes(hundredths: np.ndarray) -> np.ndarray:
    """:func:`_number_bytes` of |values|, looked up in a table of every value up to the largest
    when that table is smaller than the values (coordinates repeat: a 4K image has 384,000
    hundredths across, an Expressionist layer millions of coordinates)."""
    global _number_table
    top = int(hundredths.max(initial=0))
    if top >= len(hundredths):
        return _number_bytes(hundredths)
    if top >= len(_number_table):
        size = max(top + 1, 2 * len(_number_table))
        _number_table = _number_bytes(np.arange(size, dtype=np.int64))
    return _number_table[hundredths]


def _colors_bytes(colors: np.ndarray) -> np.ndarray:
    """``#rrggbb`` of each RGB row."""
    nibbles = np.stack([colors >> 4, colors & 15], axis=2).reshape(len(colors), 6)
    return np.concatenate([_const("#", len(colors)), _HEX[nibbles]], axis=1)


def _openings(number: int, start: int, stop: int, colors: np.ndarray,
              prefix: str) -> np.ndarray:
    """Each stroke's text up to its first coordinate: ``<path id="s-L-N" stroke="#rrggbb"
    d="M``."""
    m = stop - start
    ids = _int_bytes(np.arange(start, stop, dtype=np.int64))
    return np.concatenate([_const(f'<path id="{prefix}s-{number}-', m), ids,
                           _const('" stroke="', m), colors, _const('" d="M', m)], axis=1)


def _point_texts(hundredths: np.ndarray, starts: np.ndarray, local: np.ndarray,
                 disc: np.ndarray) -> np.ndarray:
    """Each Bezier point's text: x, a space, y, then what follows it: "C" before a segment, a
    space inside one, the closing after a path's last point; a disc's centre has nothing after
    it (its line and closing are a row of their own)."""
    rows = len(hundredths)
    x, y = _numbers_bytes(np.abs(hundredths[:, 0])), _numbers_bytes(np.abs(hundredths[:, 1]))
    middle = _const(" ", rows)
    after = np.zeros((rows, 4), dtype=np.uint8)
    after[:, 0] = ord(" ")
    after[local % 3 == 0, 0] = ord("C")
    after[starts[1:] - 1] = np.frombuffer(b'"/>\n', dtype=np.uint8)
    after[starts[:-1][disc]] = 0
    return np.concatenate([np.where(hundredths[:, :1] < 0, ord("-"), 0).astype(np.uint8), x,
                           middle, np.where(hundredths[:, 1:] < 0, ord("-"), 0).astype(np.uint8),
                           y, after], axis=1)


def _strokes_bytes(layer: Layer, number: int, start: int, stop: int,
                   prefix: str) -> bytes | None:
    """The text of strokes ``start:stop``, each element followed by a newline."""
    offsets = layer.offsets[start : stop + 1]
    beziers, starts = packed_beziers(layer.points[offsets[0] : offsets[-1]],
                                     offsets - offsets[0])
    # np.round(x, 2) is rint(x * 100) / 100, and repr of that is these hundredths' decimal.
    scaled = np.rint(beziers * 100)
    if not (np.isfinite(scaled).all() and np.abs(scaled).max(initial=0) < _MAX_HUNDREDTHS):
        return None
    m, rows = stop - start, len(beziers)
    disc = disc_mask(np.diff(offsets))
    colors = _colors_bytes(layer.colors[start:stop])
    stroke = np.repeat(np.arange(m), np.diff(starts))
    heads = _openings(number, start, stop, colors, prefix)
    points = _point_texts(scaled.astype(np.int64), starts, np.arange(rows) - starts[stroke],
                          disc)
    closings = _const(f'{DOT}"/>\n', int(disc.sum()))
    # Per stroke: its opening in two rows (so the matrix stays about as narrow as a point's
    # text), its points, and a row for what closes a disc (empty for a path).
    width = max(-(-heads.shape[1] // 2), points.shape[1], closings.shape[1])
    text = np.zeros((3 * m + rows, width), dtype=np.uint8)
    opening = starts[:-1] + 3 * np.arange(m)
    heads = _pad(heads, 2 * width)
    text[opening] = heads[:, :width]
    text[opening + 1] = heads[:, width:]
    text[np.arange(rows) + 3 * stroke + 2, : points.shape[1]] = points
    text[(opening + 2 + np.diff(starts))[disc], : closings.shape[1]] = closings
    return text[text != 0].tobytes()


def layer_text(layer: Layer, number: int, prefix: str = "") -> str:
    """The elements of a layer's strokes as :func:`layer_markup` gives them, each followed by
    a newline, formatted with a few array operations per block of strokes."""
    blocks = []
    for start in range(0, len(layer), _TEXT_CHUNK):
        block = _strokes_bytes(layer, number, start, min(start + _TEXT_CHUNK, len(layer)),
                               prefix)
        if block is None:
            return "".join(element + "\n" for element in layer_markup(layer, number, prefix))
        blocks.append(block.decode("ascii"))  # each block's bytes freed as it is made
    return "".join(blocks)


_ESCAPES = str.maketrans({"&": "&amp;", "<": "&lt;", ">": "&gt;", "\n": "&#10;",
                          "\r": "&#13;", "\t": "&#9;"})


def quote_attribute(value: str) -> str:
    """An XML attribute value with its quotes, as ``xml.sax.saxutils.quoteattr`` writes it
    (which would cost its urllib imports, 15 ms, at every start)."""
    text = value.translate(_ESCAPES)
    if '"' not in text:
        return f'"{text}"'
    if "'" not in text:
        return f"'{text}'"
    return '"' + text.replace('"', "&quot;") + '"'


def attributes_text(attributes: dict[str, str]) -> str:
    return " ".join(f"{key}={quote_attribute(str(value))}" for key, value in attributes.items())


def layer_attributes(layer: Layer, number: int, prefix: str = "") -> dict[str, str]:
    """What a layer's strokes share, set once on its group (its id after ``prefix``)."""
    radius = fmt_size(layer.radius)
    attributes = {
        "id": f"{prefix}layer-{number}-brush-{radius.replace('.', '_')}",
        "inkscape:groupmode": "layer",
        "inkscape:label": f"{number} brush {radius}px",
        "fill": "none",
        "stroke-width": fmt_size(2 * layer.radius),
        "stroke-linecap": "round",
        "stroke-linejoin": "round",
    }
    if layer.opacity < 1:
        opacity = f"{layer.opacity:.4g}"
        attributes["stroke-opacity"] = opacity
    return attributes


def document_head(width_px: int, height_px: int, *, width: str | None = None,
                  height: str | None = None) -> list[str]:
    """The XML declaration and the ``<svg>`` root, with Inkscape's document units if printed.

    The viewBox is in source pixels; ``width`` and ``height`` (e.g. "200mm") set the printed
    size, and then a ``sodipodi:namedview`` names their unit so that Inkscape opens the file
    at that size and measures in that unit. A size in pixels needs none (Inkscape's default).
    """
    width, height = width or str(width_px), height or str(height_px)
    root = {
        "xmlns": SVG_NS, "xmlns:inkscape": INKSCAPE_NS, "xmlns:sodipodi": SODIPODI_NS,
        "version": "1.1", "width": width, "height": height,
        "viewBox": f"0 0 {width_px} {height_px}",
    }
    parts = ['<?xml version="1.0" encoding="UTF-8"?>', f"<svg {attributes_text(root)}>"]
    units = width.lstrip("0123456789.")
    if units and units != "px":
        view = {"id": "namedview", "inkscape:document-units": units, "units": units}
        parts.append(f"<sodipodi:namedview {attributes_text(view)}/>")
    return parts


XLINK_NS = "http://www.w3.org/1999/xlink"


def canvas_markup(width: int, height: int, color: tuple[int, int, int],
                  prefix: str = "") -> list[str]:
    """The canvas: a locked Inkscape layer showing a rectangle of the canvas colour (its id
    after ``prefix``).

    The rectangle is an SVG image (a data URI) rather than a ``<rect>``: plotter tools read
    every shape of a layer as lines to draw (vpype took it into layer 1, merging away that
    layer's pen width and name), and they ignore images, while renderers and editors draw it
    as the vector rectangle it is. Inkscape reads the image only through ``xlink:href``.
    """
    inner = (f'<svg xmlns="{SVG_NS}" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}"><rect width="{width}" height="{height}" '
             f'fill="{hex_color(color)}"/></svg>')
    uri = "data:image/svg+xml;base64," + base64.b64encode(inner.encode("ascii")).decode("ascii")
    return [f'<g id="{prefix}canvas" inkscape:groupmode="layer" inkscape:label="canvas" '
            'sodipodi:insensitive="true">',
            f'<image xmlns:xlink="{XLINK_NS}" width="{width}" height="{height}" '
            f'preserveAspectRatio="none" xlink:href="{uri}"/>', "</g>"]


def layer_group(layer: Layer, number: int,
                strokes: Callable[[Layer, int], str] | None = None, prefix: str = "") -> str:
    """A layer's ``<g>`` element with its strokes (their text by ``strokes``, by default
    :func:`layer_text`), as :func:`painting_to_svg` writes it; every id after ``prefix``."""
    opening = f"<g {attributes_text(layer_attributes(layer, number, prefix))}>\n"
    if not len(layer):
        return opening + "</g>"
    text = strokes(layer, number) if strokes is not None else layer_text(layer, number, prefix)
    # The strokes' text ends in its newline: joined as it is, not copied without it.
    return "".join([opening, text, "</g>"])


def painting_to_svg(painting: Painting, *, width: str | None = None, height: str | None = None,
                    background: bool = True, css: str | None = None,
                    strokes: Callable[[Layer, int], str] | None = None) -> str:
    """SVG text of a painting.

    ``width`` and ``height`` (e.g. "200mm") set the printed size; by default they are the
    source's size in pixels. ``background`` adds a rectangle of the canvas colour in a first
    group of its own. ``css`` is a style sheet put in a ``<style>`` before the layers;
    ``strokes(layer, number)`` the markup inside a layer's group (by default
    :func:`layer_text`: its strokes, each followed by a newline).
    """
    parts = document_head(painting.width, painting.height, width=width, height=height)
    if css is not None:
        if "<" in css or "&" in css:
            raise ValueError("a style sheet in SVG may not hold '<' or '&'")
        parts.append(f"<style>{css}</style>")
    parts += painting_groups(painting, background=background, strokes=strokes)
    parts += ["</svg>", ""]  # the last newline by the join: the text is made once
    return "\n".join(parts)


def painting_groups(painting: Painting, *, background: bool = True,
                    strokes: Callable[[Layer, int], str] | None = None,
                    prefix: str = "") -> list[str]:
    """The lines of a painting's groups under the root: the canvas (if ``background``), then
    a group per layer; every id after ``prefix``."""
    parts = (canvas_markup(painting.width, painting.height, painting.canvas, prefix)
             if background else [])
    return parts + [layer_group(layer, number, strokes, prefix)
                    for number, layer in enumerate(painting.layers, start=1)]
