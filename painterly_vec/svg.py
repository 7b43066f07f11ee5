"""Painting -> SVG that plotter, print and illustration tools take as it is.

The root has width/height and a viewBox in source pixels. Each brush layer is one ``<g>``
directly under ``<svg>``: an Inkscape layer labelled with its number first ("1 brush 8px"), with a
unique id, carrying what its strokes share (stroke width 2 R, round caps and joins, no fill, the
layer's opacity as stroke-opacity and fill-opacity so that strokes blend one by one, as painted).
Each stroke is a ``<path>`` of M and C commands (its B-spline's exact Bezier form) with its
colour; a one-point stroke is a ``<circle>`` of radius R. Coordinates have at most two decimals.

The markup is built as text: a painting has up to hundreds of thousands of elements, and an
element tree costs about twenty times as much time for the same bytes.
"""

from __future__ import annotations

import base64
from xml.sax.saxutils import quoteattr

import numpy as np

from .hexcolors import hex_color
from .model import Layer, Painting
from .spline import layer_beziers

SVG_NS = "http://www.w3.org/2000/svg"
INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
SODIPODI_NS = "http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"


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


def layer_markup(layer: Layer, number: int) -> list[str]:
    """The elements of a layer's strokes, in drawing order, with ids ``s-<layer>-<n>``."""
    elements = [""] * len(layer)
    colors = [hex_color(c) for c in layer.colors.tolist()]
    radius = fmt_size(layer.radius)
    for n, (index, beziers) in layer_beziers(layer).items():
        if n == 1:
            for i, (x, y) in zip(index.tolist(), rounded(beziers[:, 0]), strict=True):
                elements[i] = (f'<circle id="s-{number}-{i}" cx="{fmt(x)}" cy="{fmt(y)}" '
                               f'r="{radius}" fill="{colors[i]}"/>')
        else:
            for i, d in zip(index.tolist(), path_data(beziers), strict=True):
                elements[i] = f'<path id="s-{number}-{i}" stroke="{colors[i]}" d="{d}"/>'
    return elements


def attributes_text(attributes: dict[str, str]) -> str:
    return " ".join(f"{key}={quoteattr(str(value))}" for key, value in attributes.items())


def layer_attributes(layer: Layer, number: int) -> dict[str, str]:
    """What a layer's strokes share, set once on its group."""
    radius = fmt_size(layer.radius)
    attributes = {
        "id": f"layer-{number}-brush-{radius.replace('.', '_')}",
        "inkscape:groupmode": "layer",
        "inkscape:label": f"{number} brush {radius}px",
        "fill": "none",
        "stroke-width": fmt_size(2 * layer.radius),
        "stroke-linecap": "round",
        "stroke-linejoin": "round",
    }
    if layer.opacity < 1:
        opacity = f"{layer.opacity:.4g}"
        attributes |= {"stroke-opacity": opacity, "fill-opacity": opacity}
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


def canvas_markup(width: int, height: int, color: tuple[int, int, int]) -> list[str]:
    """The canvas: a locked Inkscape layer showing a rectangle of the canvas colour.

    The rectangle is an SVG image (a data URI) rather than a ``<rect>``: plotter tools read
    every shape of a layer as lines to draw (vpype took it into layer 1, merging away that
    layer's pen width and name), and they ignore images, while renderers and editors draw it
    as the vector rectangle it is. Inkscape reads the image only through ``xlink:href``.
    """
    inner = (f'<svg xmlns="{SVG_NS}" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}"><rect width="{width}" height="{height}" '
             f'fill="{hex_color(color)}"/></svg>')
    uri = "data:image/svg+xml;base64," + base64.b64encode(inner.encode("ascii")).decode("ascii")
    return ['<g id="canvas" inkscape:groupmode="layer" inkscape:label="canvas" '
            'sodipodi:insensitive="true">',
            f'<image xmlns:xlink="{XLINK_NS}" width="{width}" height="{height}" '
            f'preserveAspectRatio="none" xlink:href="{uri}"/>', "</g>"]


def painting_to_svg(painting: Painting, *, width: str | None = None, height: str | None = None,
                    background: bool = True) -> str:
    """SVG text of a painting.

    ``width`` and ``height`` (e.g. "200mm") set the printed size; by default they are the
    source's size in pixels. ``background`` adds a rectangle of the canvas colour in a first
    group of its own.
    """
    w, h = painting.width, painting.height
    parts = document_head(w, h, width=width, height=height)
    if background:
        parts += canvas_markup(w, h, painting.canvas)
    for number, layer in enumerate(painting.layers, start=1):
        parts.append(f"<g {attributes_text(layer_attributes(layer, number))}>")
        parts += layer_markup(layer, number)
        parts.append("</g>")
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
