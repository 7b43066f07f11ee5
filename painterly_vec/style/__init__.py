"""Painting styles (the paper's section 3): a frozen, validated set of parameters.

A style is loaded from a small TOML file. Brush sizes are given either as an explicit list
(``radii = [8, 4, 2]``) or as the paper's three parameters (``smallest_radius``, ``brushes``,
``size_ratio``). :mod:`.core` holds the value and its checks, :mod:`.files` the TOML files,
:mod:`.mix` interpolation and :mod:`.fields` the description a front end builds controls from.
"""

from .core import (
    DISTANCES,
    JITTERS,
    MAX_RADIUS,
    READINGS,
    SMOOTHINGS,
    STROKE_SHAPES,
    Style,
    brush_parameters,
    brush_radii,
    parse_color,
)
from .fields import style_fields, style_values
from .files import (
    builtin_style_names,
    builtin_style_text,
    load_style,
    parse_override,
    parse_style,
    resolve_style,
)
from .mix import interpolate

__all__ = ["DISTANCES", "JITTERS", "MAX_RADIUS", "READINGS", "SMOOTHINGS", "STROKE_SHAPES",
           "Style", "brush_parameters", "brush_radii", "builtin_style_names",
           "builtin_style_text", "interpolate", "load_style", "parse_color", "parse_override",
           "parse_style", "resolve_style", "style_fields", "style_values"]
