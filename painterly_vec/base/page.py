"""Printed size: physical lengths, the SVG's width/height, and resolutions in dots per inch.

An SVG keeps its ``viewBox`` in source pixels whatever its printed size, so strokes never move;
the printed size is only the root's ``width`` and ``height``. Without one, a source pixel is a
CSS pixel (1/96 inch), which is how browsers, cairosvg, rsvg-convert and Inkscape read a
unit-less size.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..errors import OptionError, Setting, shown

# Millimetres per unit, as CSS defines the absolute units.
MM_PER_UNIT = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72, "pc": 25.4 / 6,
               "px": 25.4 / 96}
CSS_DPI = 96.0
_LENGTH = re.compile(r"^\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*([a-zA-Z]*)\s*$")


@dataclass(frozen=True)
class Length:
    """A physical length: a positive value in one of the CSS absolute units."""

    value: float
    unit: str

    @property
    def mm(self) -> float:
        return self.value * MM_PER_UNIT[self.unit]

    def __str__(self) -> str:
        return f"{_number(self.value)}{self.unit}"


def parse_length(text: str, *, what: str | Setting = "length",
                 default_unit: str | None = None) -> Length:
    """A length such as ``"200mm"``, ``"8in"`` or ``"21cm"`` (units: mm, cm, in, pt, pc, px).

    A bare number takes ``default_unit`` if one is given. Raises :class:`OptionError` with a
    one-line message naming ``what`` (a setting, such as ``Setting("size")``, or words) otherwise.

    Examples
    --------
    >>> parse_length("8in").mm
    203.2
    """
    match = _LENGTH.match(str(text))
    if match is None:
        raise OptionError(what, f" {shown(text)} is not a length such as 200mm or 8in")
    value, unit = float(match.group(1)), match.group(2).lower() or default_unit
    if unit is None:
        raise OptionError(what, f" {shown(text)} needs a unit: one of {', '.join(MM_PER_UNIT)}")
    if unit not in MM_PER_UNIT:
        raise OptionError(what, f" {shown(text)}: unknown unit {shown(unit)}; use one of "
                          f"{', '.join(MM_PER_UNIT)}")
    # Sizes are written with three decimals: smaller ones would be printed as 0.
    if not (0.001 <= value < 1e9):
        raise OptionError(what, f" {shown(text)} must be at least 0.001 {unit} and less than "
                          f"1e9 {unit}")
    return Length(value, unit)


@dataclass(frozen=True)
class PrintSize:
    """The printed width and height of a painting, in one unit."""

    width: float
    height: float
    unit: str

    @property
    def width_mm(self) -> float:
        return self.width * MM_PER_UNIT[self.unit]

    def attributes(self) -> tuple[str, str]:
        """The root's ``width`` and ``height``, e.g. ``("200mm", "150mm")``."""
        return f"{_number(self.width)}{self.unit}", f"{_number(self.height)}{self.unit}"

    @property
    def height_mm(self) -> float:
        return self.height * MM_PER_UNIT[self.unit]

    def units_per_mm(self, source_width: int, source_height: int) -> float:
        """Source pixels (SVG user units) per printed millimetre.

        On a page of another shape the painting is fitted inside it (SVG's default "meet"),
        so the tighter side sets the scale.
        """
        return max(source_width / self.width_mm, source_height / self.height_mm)

    def pixels(self, dpi: float) -> tuple[int, int]:
        """The pixel size of a raster of this print at ``dpi`` dots per inch."""
        inches = MM_PER_UNIT[self.unit] / 25.4
        return (max(1, round(self.width * inches * dpi)), max(1, round(self.height * inches * dpi)))


def print_size(width_px: int, height_px: int, *, size: Length | None = None,
               width: Length | None = None, height: Length | None = None,
               dpi: float | None = None) -> PrintSize | None:
    """The printed size asked for, keeping the source's aspect ratio unless both sides are given.

    ``size`` sets the longer side; ``width`` or ``height`` alone set that side; both set the
    page (the painting is centred in it, as SVG does by default); ``dpi`` alone prints source
    pixels at that many per inch. None when nothing is asked (the size stays in pixels).

    Examples
    --------
    >>> print_size(400, 300, size=Length(200, "mm")).attributes()
    ('200mm', '150mm')
    """
    if size is not None:
        scale = size.value / max(width_px, height_px)
        found, given = PrintSize(width_px * scale, height_px * scale, size.unit), "size"
    elif width is not None and height is not None:
        found = PrintSize(width.value, height.mm / MM_PER_UNIT[width.unit], width.unit)
        given = "width"
    elif width is not None:
        found = PrintSize(width.value, width.value * height_px / width_px, width.unit)
        given = "width"
    elif height is not None:
        found = PrintSize(height.value * width_px / height_px, height.value, height.unit)
        given = "height"
    elif dpi is not None:
        found, given = PrintSize(width_px / dpi, height_px / dpi, "in"), "dpi"
    else:
        return None
    _check_page(found, given)
    return found


# What a printed side may measure: as written, at least 0.001 of its unit (the SVG keeps three
# decimals), and at most PAGE_MM[1]; ``render`` reads back exactly these pages.
PAGE_MM = (0.001, 1e6)


def _check_page(page: PrintSize, given: str) -> None:
    """:class:`OptionError` naming the setting ``given`` if a side of ``page`` would be written
    as nothing or is larger than any page."""
    for side in (page.width, page.height):
        if side < 0.001 or side * MM_PER_UNIT[page.unit] > PAGE_MM[1]:
            raise OptionError(Setting(given), f" would print the painting {page.width:.4g} x "
                              f"{page.height:.4g} {page.unit}; each side must be from 0.001 "
                              f"{page.unit} to {PAGE_MM[1] / 1e6:g} km")


MAX_DPI = 1e9  # beyond any printer; it also keeps the scale's arithmetic finite


def check_dpi(dpi: float | None) -> None:
    """Refuse a ``dpi`` that is not a positive number below :data:`MAX_DPI`."""
    if dpi is not None and not (0 < dpi < MAX_DPI):
        raise OptionError(Setting("dpi", f"{dpi:g}"),
                          f" must be a positive number below {MAX_DPI:,.0f}")


def raster_scale(width_px: int, height_px: int, size: PrintSize | None,
                 dpi: float | None) -> float:
    """How many raster pixels per source pixel a PNG of the painting at ``dpi`` has.

    Without a printed size a source pixel is 1/96 inch; without ``dpi`` the scale is 1.
    """
    if dpi is None:
        return 1.0
    if size is None:
        return dpi / CSS_DPI
    return dpi / MM_PER_UNIT["in"] / size.units_per_mm(width_px, height_px)


def _number(value: float) -> str:
    text = f"{value:.3f}".rstrip("0").rstrip(".")
    return text or "0"
