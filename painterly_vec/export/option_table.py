"""Every option a person types, declared once: its name (the setting its errors name, and
the keyword of :class:`~painterly_vec.algorithm.settings.PaintSettings` or
:meth:`~.options.OutputOptions.parse`), its kind, how its text is read, its default, the
placeholder of its value, its help, and whether the studio's page has a field for it.

The command line's argparse options, the vpype plugin's click options, the studio's fields
and the words each front end's errors use for a setting (``--fill-pen``, "fill pen") are all
made from this table, so that a new option, or a changed help, is one entry here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..algorithm.worksize import WORK_SIZE, parse_work_size
from ..base.limits import DEFAULT_MAX_STROKES, MAX_REFINE_SECONDS, REFINE_MOVES_PER_SECOND
from ..base.seeding import parse_seed
from ..errors import OptionError, shown
from ..plot.pens import DEFAULT_PEN_MM, DEFAULT_SPEED, MAX_SPEED

KINDS = ("text", "number", "integer", "flag", "toggle", "repeat")


def _map(text: str) -> str:
    if not text.strip():  # Path("") would be the current folder
        raise OptionError("an empty value names no map: give a file or auto")
    return text


def _count(text: str) -> int:
    try:
        value = int(text.strip().replace("_", ""))
    except ValueError:
        value = 0
    if value < 1:
        raise OptionError(f"{shown(text)} is not a whole number of at least 1")
    return value


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not 0 <= value <= MAX_REFINE_SECONDS:  # NaN fails too
        raise OptionError(f"{shown(text)} is not a number of seconds from 0 to "
                          f"{MAX_REFINE_SECONDS:g}")
    return value


@dataclass(frozen=True)
class Option:
    """One option. ``kind`` is "text" (read by ``read``, else kept as typed), "number" (a
    float), "integer", "flag" (on when given), "toggle" (``--x`` / ``--no-x``, unset by
    default) or "repeat" (given any number of times); ``group`` is "paint", "print" or
    "plot"; ``makes_plot``: given, it makes the painting a plot; ``example`` is the studio
    field's placeholder (None: the page has no field), ``unit`` and ``high`` its unit and
    largest value, where it has them."""

    name: str
    help: str
    kind: str = "text"
    metavar: str | None = None
    group: str = "plot"
    read: Callable[[str], Any] | None = None
    default: Any = None
    short: str | None = None
    example: str | None = None
    makes_plot: bool = False
    unit: str | None = None
    high: float | None = None

    def __post_init__(self) -> None:
        assert self.kind in KINDS, self.kind

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")

    @property
    def label(self) -> str:
        """The setting as the studio's page names it."""
        return self.name.replace("_", " ")

    def value(self, text: str) -> Any:
        """The value of ``text`` as typed; :class:`OptionError` saying what it is not."""
        if self.read is not None:
            return self.read(text)
        if self.kind == "number":
            try:
                return float(text)
            except ValueError:
                raise OptionError(f"{shown(text)} is not a number") from None
        return text


OPTIONS = (
    Option("style", "a built-in style name or a .toml file (default: impressionist)",
           group="paint", default="impressionist", short="-s"),
    Option("set", "override a style parameter, e.g. --set threshold=50 (repeatable)",
           kind="repeat", metavar="KEY=VALUE", group="paint"),
    Option("seed", "the random seed of every random choice: stroke order, jitter, pen colours "
           "(default 0)",
           group="paint", read=parse_seed, default=0, example="0"),
    Option("work_size", "paint an image (or frame) whose longer side is larger as if scaled "
           "to PX pixels, the strokes in its own coordinates; full paints every pixel "
           f"(default {WORK_SIZE})", metavar="PX|full", group="paint", read=parse_work_size,
           default=WORK_SIZE, example="px or full"),
    Option("emphasis", "where to spend fine strokes: a grey image over the photo (white: most "
           "detail), or auto for faces and salient regions; the style's emphasis setting "
           "(0..1, default 1) says how strongly", metavar="FILE|auto", group="paint",
           read=_map),
    Option("strokes", "a stroke budget: paint about N strokes (within 10%), choosing the "
           "threshold (and, if it must, a smaller working size)", kind="integer",
           metavar="N", group="paint", read=_count),
    Option("max_strokes", "refuse a painting that could make more than N strokes (a stroke a "
           "cell of each layer's grid, counted before painting; default "
           f"{DEFAULT_MAX_STROKES:,})", kind="integer", metavar="N", group="paint",
           read=_count, default=DEFAULT_MAX_STROKES),
    Option("refine", "after painting, spend SECONDS of moves bringing the strokes closer to "
           "the photo (at most as many; hidden ones spent again, colours fitted, strokes "
           f"moved where that lowers the error; {REFINE_MOVES_PER_SECOND:,} moves a second, "
           "the same strokes on any machine; default 0)", kind="number", metavar="SECONDS",
           group="paint", read=_seconds, default=0.0, example="0", unit="s",
           high=MAX_REFINE_SECONDS),
    Option("size", "print the longer side this long, e.g. 200mm or 8in", metavar="LENGTH",
           group="print", example="e.g. 200mm"),
    Option("width", "print this wide (alone, keeps the aspect; with --height, the page)",
           metavar="LENGTH", group="print"),
    Option("height", "print this high (alone, keeps the aspect)", metavar="LENGTH",
           group="print"),
    Option("dpi", "dots per printed inch: the PNG's resolution; alone, it also sets the printed "
           "size (a source pixel per dot)", kind="number", metavar="N", group="print"),
    Option("pens", "one layer per pen: N pen colours found in the strokes, a built-in pen set "
           "(painterly-vec pens) or a TOML file of [[pen]] tables; SET:K plots the K pens of "
           "the set that paint the image best", metavar="N|SET[:K]|FILE[:K]",
           example="none, N or a pen set[:K]", makes_plot=True),
    Option("plot_order", "order each layer's strokes to shorten pen-up travel", kind="flag",
           example=""),
    Option("fill_pen", "draw each stroke as parallel passes of a pen this wide (e.g. 0.5mm)",
           metavar="WIDTH", example=f"e.g. {DEFAULT_PEN_MM:g}mm", makes_plot=True),
    Option("visible_only", "plot only what later strokes leave visible (default: on with "
           "--fill-pen, off for centre lines); without a plot, write the painting without the "
           "strokes later ones hide wholly", kind="toggle", example=""),
    Option("speed", "pen-down speed in mm/s: the plot time's estimate and, with --axidraw, its "
           f"+S (default {DEFAULT_SPEED:g}, as AxiDraw's)", kind="number", metavar="MM_PER_S",
           example=f"{DEFAULT_SPEED:g}", unit="mm/s", high=MAX_SPEED),
    Option("refill", "cut each pen's plot into runs of at most this much pen-down, e.g. 300mm "
           "(a stroke is never cut)", metavar="LENGTH"),
    Option("well", "with --refill: dip at a paint well here (mm from the painting's top-left "
           "corner) before each run; without, each run is a layer", metavar="X,Y"),
    Option("axidraw", "name layers in AxiDraw's syntax: a pause (!) before each pen change or "
           "refill, +S from --speed, +H from --pen-height", kind="flag"),
    Option("pen_height", "with --axidraw: the pen-down height, 0 to 100 (AxiDraw's +H)",
           kind="number", metavar="PERCENT"),
)
BY_NAME = {option.name: option for option in OPTIONS}
FLAGS = {option.name: option.flag for option in OPTIONS}
# The studio's words for the settings whose label is not their name.
LABELS = {option.name: option.label for option in OPTIONS if option.label != option.name}


def options(group: str | None = None, *, leave_out: tuple[str, ...] = ()) -> list[Option]:
    """The options of ``group`` ("paint", "print", "plot"; None: all), in the table's order."""
    return [option for option in OPTIONS
            if group in (None, option.group) and option.name not in leave_out]


def studio_options(group: str | None = None) -> list[Option]:
    """The options of ``group`` the studio's page has a field for, in the table's order."""
    return [option for option in options(group) if option.example is not None]


def described(option: Option) -> dict[str, Any]:
    """What a page needs to make the option's field and read it, as JSON."""
    return {"name": option.name, "flag": option.flag, "label": option.label,
            "kind": option.kind, "group": option.group, "help": option.help,
            "example": option.example, "default": option.default,
            "makes_plot": option.makes_plot, "unit": option.unit, "high": option.high}
