"""Styles in between: the paper's Figure 7, interpolating two styles."""

from __future__ import annotations

import math
from dataclasses import fields, replace
from typing import Any

from ..errors import StyleError, shown
from .core import CHOICES, Style, brush_parameters, check_range, from_mapping


def interpolate(a: Style, b: Style, t: float) -> Style:
    """A style between ``a`` (t = 0) and ``b`` (t = 1), as in the paper's Figure 7.

    Numbers are interpolated linearly; brush radii one by one when both styles have as many,
    otherwise through (smallest radius, number of brushes, size ratio) with the number of
    brushes rounded up; stroke lengths are rounded to whole numbers, and choices (stroke shape,
    smoothing, distance and the readings) taken from the nearer style.

    Parameters
    ----------
    a, b : Style
        The styles at t = 0 and t = 1.
    t : float
        Where between them, in [0, 1].

    Returns
    -------
    Style
        The style at ``t``, validated as a style file is.

    Examples
    --------
    >>> from painterly_vec import load_style
    >>> a, b = load_style("impressionist"), load_style("expressionist")
    >>> interpolate(a, b, 0.0).threshold == a.threshold
    True
    >>> interpolate(a, b, 0.5).threshold == (a.threshold + b.threshold) / 2
    True
    """
    check_range("t", t, 0.0, 1.0, True, setting=True)
    data = _mixed_fields(a, b, t)
    data["name"] = f"{a.name} to {b.name} at {t:g}"
    data["description"] = f"Interpolated: {t:g} of the way from {a.name} to {b.name}."
    style = _validated(data, a, b, t)
    return replace(style, radii=tuple(round(r, 6) for r in style.radii))


def _mixed_fields(a: Style, b: Style, t: float) -> dict[str, Any]:
    """Every field of the style at ``t``, as a style file would give it: radii, or brush
    parameters when the two have different numbers of brushes."""

    def mix(x: float, y: float) -> float:
        return (1 - t) * x + t * y

    data: dict[str, Any] = {}
    for f in fields(Style):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name in ("name", "description", *CHOICES):
            data[f.name] = x if t < 0.5 else y
        elif f.name == "radii" and len(x) == len(y):
            data["radii"] = [mix(p, q) for p, q in zip(x, y, strict=True)]
        elif f.name == "radii":
            pa, pb = brush_parameters(x), brush_parameters(y)
            data["smallest_radius"] = mix(pa["smallest_radius"], pb["smallest_radius"])
            data["brushes"] = math.ceil(mix(pa["brushes"], pb["brushes"]) - 1e-9)
            data["size_ratio"] = mix(pa["size_ratio"], pb["size_ratio"])
        elif f.name == "canvas":
            data["canvas"] = tuple(round(mix(p, q)) for p, q in zip(x, y, strict=True))
        elif f.name in ("min_length", "max_length"):
            data[f.name] = round(mix(x, y))
        else:
            data[f.name] = round(mix(x, y), 6)
    return data


def _validated(data: dict[str, Any], a: Style, b: Style, t: float) -> Style:
    """The mixed fields checked as a style file is; an error in mixed brush parameters says
    how the two styles' radii became them."""
    try:
        return from_mapping(data, source=None)
    except StyleError as error:
        if "radii" in data:
            raise StyleError("interpolate: ", *error.parts) from None
        # The user gave radii: say how they became the brush parameters the error names.
        raise StyleError(f"interpolate: radii {shown(list(a.radii))} and {shown(list(b.radii))} "
                         f"differ in number, so they are mixed as smallest_radius, brushes and "
                         f"size_ratio, and at t = {t:g} ", *error.parts) from None
