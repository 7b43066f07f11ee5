"""Painterly rendering with curved brush strokes of multiple sizes, as layered vector art.

An implementation of Hertzmann, "Painterly Rendering with Curved Brush Strokes of Multiple
Sizes" (SIGGRAPH 1998), keeping every stroke as geometry and writing it as SVG.
"""

from .errors import InputError, PainterlyError, StyleError
from .model import Layer, Painting, Stroke
from .painter import paint
from .style import Style, interpolate, load_style

__all__ = [
    "InputError",
    "Layer",
    "Painting",
    "PainterlyError",
    "Stroke",
    "Style",
    "StyleError",
    "interpolate",
    "load_style",
    "paint",
]
__version__ = "0.1.0"
