"""Pens: pen files, and the pen each stroke takes (k-means in CIE Lab, or the nearest ink)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..base.hexcolors import parse_hex
from ..base.input_files import read_settings_file, settings_table
from ..base.limits import MAX_PENS
from ..base.page import parse_length
from ..base.text import check_name
from ..errors import InputError, OptionError, Setting, shown

# A pen's defaults and bounds: its width, and its pen-down speed (what a plot's time is
# estimated at, and AxiDraw's +S).
DEFAULT_PEN_MM = 0.5
DEFAULT_SPEED = 50.0  # mm/s: AxiDraw's default pen-down speed
MAX_SPEED = 10_000.0  # mm/s
MIN_SPEED = 0.1  # mm/s: a plot of a kilometre then takes four months, still a time to print


@dataclass(frozen=True)
class Pen:
    """A plotter pen: a name, an ink colour (RGB 0..255) and a line width in millimetres.

    ``width_mm`` None means the width is set elsewhere (the fill pen's, or the default).
    """

    name: str
    color: tuple[int, int, int]
    width_mm: float | None = None

    def __post_init__(self) -> None:
        check_name(self.name, "pen name")  # whoever made it: an SVG or G-code names it


def parse_color(text, where: str) -> tuple[int, int, int]:
    """An ``#rrggbb`` colour as an RGB tuple; :class:`OptionError` naming ``where`` otherwise."""
    color = parse_hex(text)
    if color is None:
        raise OptionError(f"{where}: colour {shown(text)} is not #rrggbb")
    return color


def load_pens(path: Path) -> tuple[Pen, ...]:
    """The pens of a TOML file: ``[[pen]]`` tables with ``name``, ``color`` and ``width``.

    ``width`` is a length such as ``"0.3mm"`` or a number of millimetres, and may be left out.

    Examples
    --------
    A file for two pens::

        [[pen]]
        name = "black"
        color = "#000000"
        width = "0.3mm"

        [[pen]]
        name = "red"
        color = "#d02020"
    """
    path = Path(path)
    try:
        text = read_settings_file(path, "pen file")
    except InputError as error:
        raise OptionError(str(error)) from None
    return pens_from_toml(text, f"pen file {str(path)!r}")


def pens_from_toml(text: str, source: str = "pen file") -> tuple[Pen, ...]:
    """The pens of a pen file's TOML text (see :func:`load_pens`); ``source`` names the file
    in messages."""
    tables = settings_table(text, source, OptionError).get("pen")
    if not isinstance(tables, list) or not tables:
        raise OptionError(f"{source} defines no pens (it needs [[pen]] tables)")
    if len(tables) > MAX_PENS:
        raise OptionError(f"{source} defines {len(tables):,} pens, more than the {MAX_PENS} a "
                          "pen file may hold")
    pens = []
    for number, table in enumerate(tables, start=1):
        where = f"{source}, pen {number}"
        if not isinstance(table, dict):
            raise OptionError(f"{where} is {shown(table)}, not a table of name, color and width")
        unknown = set(table) - {"name", "color", "width"}
        if unknown:
            raise OptionError(f"{where}: unknown key {shown(sorted(unknown)[0])} "
                             "(a pen has name, color, width)")
        name = table.get("name", f"pen {number}")
        if not isinstance(name, str) or not name.strip():
            raise OptionError(f"{where}: name must be a non-empty string")
        name = check_name(name, f"{where}: name")
        color = parse_color(table.get("color"), f"{where} ({name})" if "name" in table else where)
        width = table.get("width")
        if width is not None:
            if isinstance(width, bool) or not isinstance(width, int | float | str):
                raise OptionError(f"{where} ({name}): width {shown(width)} is not a length")
            width = parse_length(str(width), what=f"{where} ({name}) width",
                                 default_unit="mm").mm
        pens.append(Pen(name=name, color=color, width_mm=width))
    return tuple(pens)


def to_lab(rgb: np.ndarray) -> np.ndarray:
    """CIE L*a*b* (L in 0..100) of RGB colours (m x 3, 0..255)."""
    import cv2  # here, so that reading a pen file does not load OpenCV

    values = np.asarray(rgb, dtype=np.float32).reshape(1, -1, 3) / 255.0
    return cv2.cvtColor(values, cv2.COLOR_RGB2Lab)[0].astype(np.float64)


def _from_lab(lab: np.ndarray) -> np.ndarray:
    import cv2

    rgb = cv2.cvtColor(lab.astype(np.float32).reshape(1, -1, 3), cv2.COLOR_Lab2RGB)[0]
    return np.clip(np.rint(rgb * 255.0), 0, 255).astype(np.uint8)


def quantize_colors(colors: np.ndarray, count: int, *, seed: int = 0,
                    iterations: int = 50) -> np.ndarray:
    """``count`` pen colours (count x 3 uint8) for stroke colours, by k-means in CIE Lab.

    Each distinct colour weighs as many strokes as have it; centres start by k-means++ from
    ``np.random.default_rng(seed)``. Raises :class:`OptionError` when there are fewer distinct
    colours than pens.
    """
    unique, weights = np.unique(np.asarray(colors, np.uint8).reshape(-1, 3), axis=0,
                                return_counts=True)
    if count < 1:
        raise OptionError(Setting("pens", str(count)), ": a plot needs at least one pen")
    if count > len(unique):
        raise OptionError(Setting("pens", str(count)), f": more pens than the {len(unique)} "
                          "distinct stroke colours of the painting")
    lab, weights = to_lab(unique), weights.astype(np.float64)
    rng = np.random.default_rng(seed)
    chosen = [lab[rng.choice(len(lab), p=weights / weights.sum())]]
    for _ in range(1, count):
        gap = np.min(((lab[:, None] - np.array(chosen)[None]) ** 2).sum(-1), axis=1) * weights
        chosen.append(lab[rng.choice(len(lab), p=gap / gap.sum())])
    centres = np.array(chosen)
    for _ in range(iterations):
        label = np.argmin(((lab[:, None] - centres[None]) ** 2).sum(-1), axis=1)
        totals = np.zeros_like(centres)
        np.add.at(totals, label, lab * weights[:, None])
        mass = np.bincount(label, weights=weights, minlength=count)
        moved = np.where(mass[:, None] > 0, totals / np.maximum(mass, 1e-12)[:, None], centres)
        if np.allclose(moved, centres, atol=1e-6):
            break
        centres = moved
    # Lightest first: plotted in that order, dark inks go over light ones, as a painter's
    # dark details go over the broad light strokes.
    return _from_lab(centres[np.argsort(-centres[:, 0], kind="stable")])


def assign_pens(colors: np.ndarray, pens: tuple[Pen, ...]) -> np.ndarray:
    """For each colour (m x 3), the index of the pen whose ink is nearest in CIE Lab."""
    lab = to_lab(colors)
    inks = to_lab(np.array([p.color for p in pens]))
    return np.argmin(((lab[:, None] - inks[None]) ** 2).sum(-1), axis=1)
