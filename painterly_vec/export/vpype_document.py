"""A painting's plot as a vpype Document: one vpype layer per pen (or brush), in plot order.

The layers are numbered and named as in our plot SVG, with the pen's colour, width and name
as the layer's ``vp_color``, ``vp_pen_width`` and ``vp_name`` (the name as the SVG's label has
it, nothing in it that could end a G-code comment; also ``painterly_gcode_name``, which
earlier profiles read); the page is the painting's printed size. Brush layers, whose
strokes keep their own colours, get their strokes' mean colour. vpype is an optional
dependency (``pip install "painterly-vec[vpype]"``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import vpype as vp

from ..algorithm.settings import LayerCallback, PaintSettings
from ..base.page import CSS_DPI
from ..base.text import gcode_comment
from ..plot.paths import Paths
from .outputs import Drawing, Plot

if TYPE_CHECKING:
    from .pipeline import StepCallback

CSS_PX_PER_MM = CSS_DPI / 25.4  # vpype's unit is the CSS pixel
# The layer's name as our G-code profile writes it in its comments (see cli/gcode.toml).
GCODE_NAME = "painterly_gcode_name"


def plot_document(drawing: Drawing) -> vp.Document:
    """The plot's groups as vpype layers, in CSS pixels (vpype's unit) at the printed size."""
    if not isinstance(drawing, Plot):
        raise TypeError("plot_document needs a Plot: an export whose options have a plot")
    scale = CSS_PX_PER_MM / drawing.units_per_mm
    document = vp.Document()
    document.page_size = (drawing.painting.width * scale, drawing.painting.height * scale)
    for group in drawing.groups:
        document.add(_lines(group.paths, scale), group.number, with_metadata=False)
        layer = document.layers[group.number]
        color = (group.color if group.color is not None
                 else tuple(np.rint(group.paths.colors.mean(axis=0)).astype(int).tolist()))
        layer.set_property(vp.METADATA_FIELD_COLOR, vp.Color(*color))
        layer.set_property(vp.METADATA_FIELD_PEN_WIDTH, group.width * scale)
        layer.set_property(vp.METADATA_FIELD_NAME, gcode_comment(group.title))
        layer.set_property(GCODE_NAME, gcode_comment(group.title))
    return document


def _lines(paths: Paths, scale: float) -> vp.LineCollection:
    """Pen paths (source pixels) as vpype lines (CSS pixels); a dot as a line 0.01 long,
    which plotter tools keep (they drop lines of no length), as the SVG has it."""
    from ..plot.flatten import to_polylines

    lines = to_polylines(paths)
    points = (lines.points[:, 0] + 1j * lines.points[:, 1]) * scale
    bounds = lines.offsets.tolist()
    collection = vp.LineCollection()
    for start, stop in zip(bounds[:-1], bounds[1:], strict=True):
        line = points[start:stop]
        collection.append(line if len(line) > 1 else np.array([line[0], line[0] + 0.01]))
    return collection


def painterly_document(image: Path, settings: PaintSettings, *,
                       on_note: Callable[[str], None] | None = None,
                       on_layer: LayerCallback | None = None,
                       on_step: StepCallback | None = None, **plot: Any) -> vp.Document:
    """The painting of ``image`` with ``settings`` as a vpype Document of plotter layers, in
    plotting order.

    ``plot`` holds the print and plot options as typed (the keywords of
    :meth:`~painterly_vec.export.options.OutputOptions.parse`, named in
    :mod:`~painterly_vec.export.option_table`); ``on_note(text)`` hears what was done to the
    photo and the map on the way, as ``paint`` says it; ``on_layer`` and ``on_step`` hear the
    layers painted and the plot being made, as :func:`.pipeline.paint_photo`'s do. Raises
    :class:`OptionError` for bad options and :class:`InputError` for an unusable image.
    """
    from ..formats.images import read_image_bytes
    from .options import OutputOptions, PlotOptions
    from .pipeline import paint_photo, read_photo

    options = OutputOptions.parse(**plot)
    if options.plot is None:  # vpype takes lines: without pens, a layer a brush
        options = replace(options, plot=PlotOptions(visible_only=options.visible_only or None),
                          visible_only=False)
    photo = read_photo(read_image_bytes(Path(image), options.max_pixels), str(image),
                       options.max_pixels)
    if photo.note and on_note is not None:
        on_note(photo.note)
    painted = paint_photo(photo, settings, options, on_note=on_note, on_layer=on_layer,
                          on_step=on_step)
    return plot_document(painted.drawing)
