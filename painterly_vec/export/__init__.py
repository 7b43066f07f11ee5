"""A painting's outputs: the options for them, the painting or its pen plot as the outputs draw it,
the files, a timelapse of it being painted, and conversions of what we wrote.

``Export``, ``Plot``, ``OutputOptions``, ``PageOptions``, ``PlotOptions``, ``render_file`` and
the pipeline from a photo to its files (``Photo``, ``read_photo``, ``paint_photo``,
``Painted``, ``Targets``, ``write_painted``) are importable from here; they load on first use.
"""

from importlib import import_module
from typing import TYPE_CHECKING

_EXPORTS = {"Export": "outputs", "Plot": "outputs", "OutputOptions": "options",
            "PageOptions": "options", "PlotOptions": "options", "render_file": "convert",
            **dict.fromkeys(("Photo", "read_photo", "paint_photo", "Painted", "Targets",
                             "Written", "write_painted"), "pipeline")}
__all__ = ["Export", "OutputOptions", "PageOptions", "Painted", "Photo", "Plot", "PlotOptions",
           "Targets", "Written", "paint_photo", "read_photo", "render_file", "write_painted"]

if TYPE_CHECKING:
    from .convert import render_file
    from .options import OutputOptions, PageOptions, PlotOptions
    from .outputs import Export, Plot
    from .pipeline import (
        Painted,
        Photo,
        Targets,
        Written,
        paint_photo,
        read_photo,
        write_painted,
    )


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
