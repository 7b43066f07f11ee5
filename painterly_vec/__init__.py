"""Painterly rendering with curved brush strokes of multiple sizes, as layered vector art.

An implementation of Hertzmann, "Painterly Rendering with Curved Brush Strokes of Multiple
Sizes" (SIGGRAPH 1998), keeping every stroke as geometry and writing it as SVG.
"""

import typing as _typing
from importlib import import_module as _import_module

# Names are imported on first use, so that commands which never paint skip OpenCV and cairo.
_EXPORTS = {
    "InputError": "errors", "OptionError": "errors", "PainterlyError": "errors",
    "StyleError": "errors",
    "Layer": "strokes.model", "Painting": "strokes.model", "Stroke": "strokes.model",
    "paint": "algorithm.painter", "paint_many": "batch.tasks", "refine": "algorithm.refine",
    "PaintSettings": "algorithm.settings",
    "Style": "style", "interpolate": "style", "load_style": "style",
    "paint_video": "video.painter",
    "write_timelapse": "export.timelapse", "animated_svg": "formats.svg_animation",
}
__all__ = [
    "InputError", "Layer", "OptionError", "PaintSettings", "Painting", "PainterlyError",
    "Stroke", "Style",
    "StyleError",
    "animated_svg", "interpolate", "load_style", "paint", "paint_many", "paint_video",
    "refine", "write_timelapse",
]
__version__ = "0.1.0"

if _typing.TYPE_CHECKING:
    from .algorithm.painter import paint
    from .algorithm.refine import refine
    from .algorithm.settings import PaintSettings
    from .batch.tasks import paint_many
    from .errors import InputError, OptionError, PainterlyError, StyleError
    from .export.timelapse import write_timelapse
    from .formats.svg_animation import animated_svg
    from .strokes.model import Layer, Painting, Stroke
    from .style import Style, interpolate, load_style
    from .video.painter import paint_video


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'painterly_vec' has no attribute {name!r}")
    value = getattr(_import_module(f".{_EXPORTS[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The public names once each, loaded or not, and the module's own dunders."""
    return sorted({*__all__, *(name for name in globals() if name.startswith("__"))})
