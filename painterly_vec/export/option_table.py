"""The print and plot options, each declared once: its name (the keyword of
:meth:`~.options.OutputOptions.parse`, and the setting its errors name), its kind, the
placeholder of its value and its help.

The command line's argparse options (``paint``, ``batch``, ``render``) and the vpype plugin's
click options are made from this table, and the flag an error names (``--fill-pen``) is the
option's own, so that a new option, or a changed help, is one line here.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Option:
    """One output option: ``kind`` is "text", "number" (a float), "flag" (on when given) or
    "toggle" (``--x`` / ``--no-x``, unset by default); ``group`` is "print" or "plot"."""

    name: str
    help: str
    kind: str = "text"
    metavar: str | None = None
    group: str = "plot"

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")


OPTIONS = (
    Option("size", "print the longer side this long, e.g. 200mm or 8in", metavar="LENGTH",
           group="print"),
    Option("width", "print this wide (alone, keeps the aspect; with --height, the page)",
           metavar="LENGTH", group="print"),
    Option("height", "print this high (alone, keeps the aspect)", metavar="LENGTH",
           group="print"),
    Option("dpi", "dots per printed inch: the PNG's resolution; alone, it also sets the printed "
           "size (a source pixel per dot)", kind="number", metavar="N", group="print"),
    Option("pens", "one layer per pen: N pen colours found in the strokes, a built-in pen set "
           "(painterly-vec pens) or a TOML file of [[pen]] tables; SET:K plots the K pens of "
           "the set that paint the image best", metavar="N|SET[:K]|FILE[:K]"),
    Option("plot_order", "order each layer's strokes to shorten pen-up travel", kind="flag"),
    Option("fill_pen", "draw each stroke as parallel passes of a pen this wide (e.g. 0.5mm)",
           metavar="WIDTH"),
    Option("visible_only", "plot only what later strokes leave visible (default: on with "
           "--fill-pen, off for centre lines); without a plot, write the painting without the "
           "strokes later ones hide wholly", kind="toggle"),
    Option("speed", "pen-down speed in mm/s: the plot time's estimate and, with --axidraw, its "
           "+S (default 50, as AxiDraw's)", kind="number", metavar="MM_PER_S"),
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


def options(group: str | None = None, *, leave_out: tuple[str, ...] = ()) -> list[Option]:
    """The options of ``group`` ("print", "plot"; None: all), in the table's order."""
    return [option for option in OPTIONS
            if group in (None, option.group) and option.name not in leave_out]
