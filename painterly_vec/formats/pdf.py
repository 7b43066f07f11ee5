"""A painting as PDF, drawn by cairo's PDF backend from the strokes themselves.

The strokes are the raster's (:class:`~painterly_vec.strokes.raster.CairoDrawing`): each one its
B-spline's Bezier chain, kept as curves, so the PDF shows what the SVG shows without the SVG
being parsed again (for the 29,045 strokes of astronaut in Impressionist, 2.1 s against
cairosvg's 16.1 s, nearly all of it cairo writing the file: ``bench/bench_outputs.py``).
Plots, whose SVG is their only form, still go through cairosvg (:func:`svg_to_pdf`).
"""

from __future__ import annotations

import re

from ..base.page import PrintSize
from ..strokes.cairo_lib import ffi, lib
from ..strokes.model import Painting
from ..strokes.raster import CairoDrawing

PT_PER_MM = 72 / 25.4
PT_PER_CSS_PX = 0.75  # an SVG without a printed size: 96 pixels to the inch


def painting_pdf(painting: Painting, size: PrintSize | None = None) -> bytes:
    """A one-page PDF of the painting at its printed size (by default a point per 0.75
    source pixel, as an SVG without units prints), fitted and centred on a page of another
    shape as the SVG's viewBox is."""
    w, h = painting.width, painting.height
    if size is None:
        page = (w * PT_PER_CSS_PX, h * PT_PER_CSS_PX)
    else:
        page = (size.width_mm * PT_PER_MM, size.height_mm * PT_PER_MM)
    scale = min(page[0] / w, page[1] / h)
    chunks: list[bytes] = []

    def take(closure, data, length):
        chunks.append(bytes(ffi.buffer(data, length)))
        return lib.CAIRO_STATUS_SUCCESS

    writer = ffi.callback("cairo_write_func_t", take)
    surface = lib.cairo_pdf_surface_create_for_stream(writer, ffi.NULL, *page)
    drawing = CairoDrawing(surface, (scale, scale),
                           offset=((page[0] - w * scale) / 2, (page[1] - h * scale) / 2),
                           background=painting.canvas, area=(w, h))
    for layer in painting.layers:
        drawing.draw_layer(layer)
    drawing.finish()
    return stamp_free(b"".join(chunks))


def stamp_free(pdf: bytes) -> bytes:
    """cairo stamps the time of writing into a PDF; it is replaced by a fixed date of the same
    length (so the cross-reference offsets stay right), and the same drawing gives the same
    bytes."""
    return re.sub(rb"/CreationDate \(D:\d{14}Z\)", b"/CreationDate (D:19700101000000Z)", pdf,
                  count=1)


def svg_to_pdf(svg: str) -> bytes:
    """A PDF of an SVG at its printed size, curves kept as curves (cairosvg)."""
    import cairosvg

    return stamp_free(cairosvg.svg2pdf(bytestring=svg.encode("utf-8")))
