"""Colours as ``#rrggbb`` text, the one form every file of ours writes them in."""

from __future__ import annotations

import re
from collections.abc import Iterable

_HEX = re.compile(r"#([0-9a-fA-F]{6})")


def hex_color(color: Iterable[int]) -> str:
    """``#rrggbb`` of an RGB colour in 0..255."""
    return "#{:02x}{:02x}{:02x}".format(*(int(c) for c in color))


def rgb(color: Iterable[float]) -> tuple[int, int, int]:
    """An RGB colour of three numbers as three ints, each rounded to the nearest."""
    r, g, b = (int(round(c)) for c in color)
    return r, g, b


def parse_hex(text: object) -> tuple[int, int, int] | None:
    """The RGB colour of ``#rrggbb``, or None if it is not one."""
    match = _HEX.fullmatch(text) if isinstance(text, str) else None
    if match is None:
        return None
    digits = match.group(1)
    return int(digits[0:2], 16), int(digits[2:4], 16), int(digits[4:6], 16)
