"""What a painting's outputs are asked to be: the printed page, the plot, the PNG's budget.

:meth:`OutputOptions.parse` reads the options as a person types them ("200mm", "stabilo:6"),
once, where they come in (the command line, the vpype plugin, the studio); the library takes
the typed value whole. Every check that needs no image is made when the value is made; the
checks against an image's size are :meth:`painterly_vec.export.outputs.Export.prepare`'s.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..base.limits import DEFAULT_MAX_PIXELS, check_max_pixels
from ..base.page import Length, PrintSize, check_dpi, parse_length, print_size
from ..errors import OptionError, Setting
from ..plot.axidraw import AxiDraw
from ..plot.pen_sets import PenPick, parse_pens
from ..plot.pens import DEFAULT_SPEED, MAX_SPEED, MIN_SPEED, Pen
from ..plot.refill import Refill

__all__ = ["OutputOptions", "PageOptions", "PlotOptions"]

Pens = int | tuple[Pen, ...] | PenPick


@dataclass(frozen=True)
class PageOptions:
    """The printed size asked for (see :func:`~painterly_vec.base.page.print_size`).

    Parameters
    ----------
    size : Length, optional
        The longer side.
    width, height : Length, optional
        One side (the other keeps the aspect), or both: the page.
    dpi : float, optional
        The PNG's dots per printed inch; alone, also the printed size (a source pixel a dot).

    Examples
    --------
    >>> page = PageOptions.parse(size="8in")
    >>> page.given, page.print_size(400, 300).attributes()
    (True, ('8in', '6in'))
    """

    size: Length | None = None
    width: Length | None = None
    height: Length | None = None
    dpi: float | None = None

    def __post_init__(self) -> None:
        if self.size is not None and (self.width is not None or self.height is not None):
            raise OptionError("give ", Setting("size"), " or ", Setting("width"), "/",
                              Setting("height"), ", not both")
        check_dpi(self.dpi)

    @classmethod
    def parse(cls, *, size: str | None = None, width: str | None = None,
              height: str | None = None, dpi: float | None = None) -> PageOptions:
        """Lengths as typed ("200mm", "8in"); :class:`OptionError` naming the one that is not.

        Parameters
        ----------
        size : str, optional
            The longer side.
        width, height : str, optional
            One side (the other keeps the aspect), or both: the page. Not with ``size``.
        dpi : float, optional
            The PNG's dots per printed inch; alone, also the printed size (a source pixel a
            dot).

        Returns
        -------
        PageOptions
            The lengths read, checked.
        """
        lengths = {name: None if text is None else parse_length(text, what=Setting(name))
                   for name, text in (("size", size), ("width", width), ("height", height))}
        return cls(**lengths, dpi=dpi)

    @property
    def given(self) -> bool:
        """Whether a printed size is asked for (``dpi`` alone only sets a PNG's resolution
        when the size comes from elsewhere, as a stroke file's recorded size)."""
        return any(side is not None for side in (self.size, self.width, self.height))

    def print_size(self, width_px: int, height_px: int) -> PrintSize | None:
        """The printed size of a ``width_px`` x ``height_px`` painting (None: in pixels).

        Parameters
        ----------
        width_px, height_px : int
            The painting's size in source pixels.

        Returns
        -------
        PrintSize or None
            The printed width and height in the unit given, or None when no size (and no
            ``dpi``) was asked for; :class:`OptionError` if a side would be too small or too
            large to write.
        """
        return print_size(width_px, height_px, size=self.size, width=self.width,
                          height=self.height, dpi=self.dpi)


@dataclass(frozen=True)
class PlotOptions:
    """How a painting becomes a pen plot (made by :meth:`OutputOptions.parse`).

    Parameters
    ----------
    pens : int, tuple of Pen, PenPick or None
        A pen count (colours found by k-means), pens of a set or file, K pens of a set
        chosen for the painting, or None (a layer a brush, each stroke in its own colour).
    fill_pen_mm : float, optional
        The width of the pen that fills each stroke with passes (None: centre lines).
    plot_order : bool
        Order each layer's strokes to shorten pen-up travel.
    speed : float
        The pen-down speed (mm/s) the plot's time is estimated at.
    visible_only : bool, optional
        Cut the paths to what later strokes leave visible (None: on for fill passes only,
        see :attr:`cuts_hidden`).
    refill : Refill, optional
        Cut each pen's plot into runs.
    axidraw : AxiDraw, optional
        Name the layers in AxiDraw's syntax.

    Examples
    --------
    >>> plot = PlotOptions(pens=4, fill_pen_mm=0.5)
    >>> plot.cuts_hidden, PlotOptions(pens=4).cuts_hidden
    (True, False)
    """

    pens: Pens | None = None
    fill_pen_mm: float | None = None
    plot_order: bool = False
    speed: float = DEFAULT_SPEED
    visible_only: bool | None = None
    refill: Refill | None = None
    axidraw: AxiDraw | None = None

    def __post_init__(self) -> None:
        check_speed(self.speed)

    @property
    def cuts_hidden(self) -> bool:
        """Whether the plot keeps only what later strokes leave visible: as asked, or by
        default for fill passes (which otherwise ink a place once per layer that covers it)."""
        return self.fill_pen_mm is not None if self.visible_only is None else self.visible_only


@dataclass(frozen=True)
class OutputOptions:
    """Everything about a painting's outputs but their file names; read from text by
    :meth:`parse`.

    Parameters
    ----------
    page : PageOptions
        The printed page.
    plot : PlotOptions, optional
        The plot (None: the painting is written as it is).
    max_pixels : int
        The most pixels a photo or map may decode to, and a PNG or pen preview may have.
    visible_only : bool
        A painting that is no plot leaves out the strokes later ones hide wholly (see
        :mod:`painterly_vec.strokes.visible`).

    Examples
    --------
    >>> options = OutputOptions.parse(size="200mm", pens="stabilo-point-88:4")
    >>> options.plot.pens.count, OutputOptions.parse().plot is None
    (4, True)
    """

    page: PageOptions = PageOptions()
    plot: PlotOptions | None = None
    max_pixels: int = DEFAULT_MAX_PIXELS
    visible_only: bool = False

    def __post_init__(self) -> None:
        check_max_pixels(self.max_pixels)

    @classmethod
    def parse(cls, *, size: str | None = None, width: str | None = None,
              height: str | None = None, dpi: float | None = None,
              pens: str | Pens | None = None, plot_order: bool = False,
              fill_pen: str | None = None, speed: float | None = None,
              visible_only: bool | None = None, refill: str | None = None,
              well: str | None = None, axidraw: bool = False, pen_height: float | None = None,
              max_pixels: int = DEFAULT_MAX_PIXELS) -> OutputOptions:
        """The options as the command line gives them, read and checked; :class:`OptionError`
        naming the first that cannot be used.

        Parameters
        ----------
        size, width, height : str, optional
            The printed size, as :meth:`PageOptions.parse` reads it.
        dpi : float, optional
            The PNG's dots per printed inch; alone, also the printed size (a source pixel a
            dot).
        pens : str, int, tuple of Pen or PenPick, optional
            A count ("6"), a built-in pen set or a TOML pen file, either optionally with
            ":K" (see :func:`~painterly_vec.plot.pen_sets.parse_pens`), or pens already read.
        plot_order : bool
            Order each layer's strokes to shorten pen-up travel (a plot's only).
        fill_pen : str, optional
            The fill pen's width, a length such as "0.5mm".
        speed : float, optional
            The pen-down speed in mm/s, from 0.1 to 10000 (a plot's only).
        visible_only : bool, optional
            Keep only what later strokes leave visible: a plot's paths cut to it (None: for
            fill passes only), or a painting's strokes that later ones hide wholly left out.
        refill : str, optional
            A length of pen-down a run (see :class:`~painterly_vec.plot.refill.Refill`).
        well : str, optional
            Where the ink well is, "X,Y" (with ``refill`` only).
        axidraw : bool
            Name the plot's layers for AxiDraw.
        pen_height : float, optional
            The pen's height in AxiDraw's layer names, in percent (with ``axidraw`` only).
        max_pixels : int
            The most pixels a photo or map may decode to, and a PNG or pen preview may have.

        Returns
        -------
        OutputOptions
            The options; a plot's when ``pens`` or ``fill_pen`` is given.
        """
        page = PageOptions.parse(size=size, width=width, height=height, dpi=dpi)
        pen_set = parse_pens(pens) if isinstance(pens, str) else pens
        fill = None if fill_pen is None else parse_length(fill_pen, what=Setting("fill_pen")).mm
        if speed is not None:
            check_speed(speed)
        plot = pen_set is not None or fill is not None
        for name, value in (("speed", speed), ("refill", refill), ("axidraw", axidraw)):
            if value is not None and value is not False and not plot:
                raise OptionError(Setting(name), " applies to plots: give ", Setting("pens"),
                                  " or ", Setting("fill_pen"))
        if plot_order and not plot:
            # Reordering a layer's strokes changes which colour ends on top where they overlap.
            raise OptionError(Setting("plot_order"), " applies to plots (give ", Setting("pens"),
                              " or ", Setting("fill_pen"), "): reordering a painting's strokes "
                              "would change which colour ends on top")
        # Without a plot, these refuse a well without refill and a pen height without axidraw.
        runs = Refill.from_options(refill, well)
        names = AxiDraw.from_options(axidraw, speed, pen_height)
        plotting = None if not plot else PlotOptions(
            pens=pen_set, fill_pen_mm=fill, plot_order=plot_order,
            speed=DEFAULT_SPEED if speed is None else float(speed), visible_only=visible_only,
            refill=runs, axidraw=names)
        return cls(page=page, plot=plotting, max_pixels=max_pixels,
                   visible_only=bool(visible_only) and not plot)


def check_speed(speed: float) -> None:
    """:class:`OptionError` unless ``speed`` is in [MIN_SPEED, MAX_SPEED] mm/s."""
    if not MIN_SPEED <= speed <= MAX_SPEED:  # also refuses nan
        raise OptionError(Setting("speed", f"{speed:g}"),
                          f" must be from {MIN_SPEED:g} to {MAX_SPEED:g} mm/s")
