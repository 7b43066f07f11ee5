"""A style's parameters described for a front end (the studio builds its controls from this),
and a style's values as JSON."""

from __future__ import annotations

from dataclasses import fields
from typing import Any

from ..base.hexcolors import hex_color
from .core import (
    CHOICES,
    FLOAT_KEYS,
    MAX_RADIUS,
    MIN_RADIUS,
    RANGES,
    Style,
    as_mapping,
    parse_color,
)


def style_fields() -> list[dict[str, Any]]:
    """Every parameter of a :class:`Style` as a front end shows it.

    Parameters
    ----------
    None

    Returns
    -------
    list of dict
        Each parameter's ``name``, its ``kind`` ("number", "integer", "choice", "radii",
        "color" or "text"), the default, and the range (``low``, ``high``,
        ``low_inclusive``) or the ``choices`` that validation holds it to.

    Examples
    --------
    >>> next(f for f in style_fields() if f["name"] == "opacity")["low_inclusive"]
    False
    """
    described = []
    for f in fields(Style):
        entry: dict[str, Any] = {"name": f.name, "default": _json_value(f.name, f.default)}
        if f.name in RANGES:
            low, high, low_inclusive = RANGES[f.name]
            kind = "number" if f.name in FLOAT_KEYS else "integer"
            entry |= {"kind": kind, "low": low, "high": high, "low_inclusive": low_inclusive}
        elif f.name in CHOICES:
            entry |= {"kind": "choice", "choices": list(CHOICES[f.name])}
        elif f.name == "radii":
            entry |= {"kind": "radii", "low": MIN_RADIUS, "high": MAX_RADIUS,
                      "low_inclusive": True}
        elif f.name == "canvas":
            entry["kind"] = "color"
        else:
            entry["kind"] = "text"
        described.append(entry)
    return described


def style_values(style: Style) -> dict[str, Any]:
    """A style's parameters as JSON values, which ``Style().with_overrides`` takes back.

    Parameters
    ----------
    style : Style
        The style.

    Returns
    -------
    dict
        Each parameter's value: radii a list, the canvas ``"#rrggbb"``.

    Examples
    --------
    >>> from painterly_vec.style import load_style
    >>> values = style_values(load_style("impressionist"))
    >>> values["radii"], values["canvas"]
    ([8.0, 4.0, 2.0], '#fff3dd')
    """
    return {key: _json_value(key, value) for key, value in as_mapping(style).items()}


def _json_value(key: str, value: Any) -> Any:
    if key == "canvas":
        return hex_color(parse_color(value, key))
    if isinstance(value, str):  # a choice such as the stroke shape: its text
        return str(value)
    return list(value) if isinstance(value, tuple) else value
