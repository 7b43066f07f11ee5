"""The export ``paint`` makes, for tests: options as typed on the command line."""

from __future__ import annotations

from painterly_vec.export.options import OutputOptions
from painterly_vec.export.outputs import Export
from painterly_vec.strokes.model import Painting


def make_export(width_px: int, height_px: int, /, *, seed: int = 0, **options) -> Export:
    """The export of a ``width_px`` x ``height_px`` image with ``options`` as
    :meth:`OutputOptions.parse` reads them."""
    return Export.prepare(OutputOptions.parse(**options), width_px, height_px, seed=seed)


def export_svg(export: Export, painting: Painting) -> str:
    """The SVG ``paint -o`` writes of ``painting`` under ``export``."""
    return export.svg_text(export.build(painting))
