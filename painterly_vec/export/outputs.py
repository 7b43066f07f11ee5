"""A painting's outputs: SVG (for print, for a plotter or as it is), PNG, PDF and stroke data.

:meth:`Export.prepare` checks a painting's :class:`~painterly_vec.export.options.OutputOptions`
against the image's size, every problem before any painting starts; :meth:`Export.build` makes
what the outputs draw, the painting itself or a :class:`Plot`; :meth:`Export.encode` and
:meth:`Export.write` make the outputs' bytes from it, so that the PNG and PDF show what the SVG
shows.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from ..base.files import write_all_atomic
from ..base.hexcolors import rgb
from ..base.limits import check_fill_passes, check_output_pixels, scale_within
from ..base.page import CSS_DPI, PrintSize, raster_scale
from ..errors import OptionError, Setting
from ..plot.groups import PlotGroup
from ..plot.passes import fill_pass_counts
from ..plot.paths import Travel
from ..plot.pen_sets import PenPick
from ..plot.pens import DEFAULT_PEN_MM, Pen, quantize_colors
from ..plot.stats import PlotStats
from ..strokes.model import Painting
from ..strokes.raster import MAX_SIDE
from .options import OutputOptions, PlotOptions
from .png import Background, Bands

__all__ = ["KINDS", "Export", "Plot"]

KINDS = ("svg", "png", "pdf", "json")  # the outputs a painting has, by suffix
PREVIEW_PIXELS_PER_PEN = 4.0
PREVIEW_SIDE = 4096


@dataclass(frozen=True, eq=False)
class Plot:
    """A painting as a pen plot, as :meth:`Export.build` makes it.

    Parameters
    ----------
    painting : Painting
        What is plotted.
    groups : tuple of PlotGroup
        The plotter layers, in source pixels, in plotting order.
    page : PrintSize or None
        The printed page.
    units_per_mm : float
        Source pixels per printed millimetre.
    travel : Travel or None
        The pen-up travel in millimetres before and after plot order (None without it).
    stats : PlotStats
        What the plot costs: pen-down length and time, per pen and in all.
    idle : tuple of Pen
        The pens given that no stroke takes (another pen is nearer every stroke's colour).
    asked : int, optional
        For ``pens = SET:K``, the K asked for.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv
    >>> painting = pv.paint(np.full((24, 32, 3), 90, np.uint8), "pointillist")
    >>> export = Export.prepare(OutputOptions.parse(pens="1", size="40mm"), 32, 24)
    >>> plot = export.build(painting)
    >>> [group.name for group in plot.groups], plot.pen_notes()
    (['pen 1'], [])
    """

    painting: Painting
    groups: tuple[PlotGroup, ...]
    page: PrintSize | None
    units_per_mm: float
    travel: Travel | None
    stats: PlotStats
    idle: tuple[Pen, ...] = ()
    asked: int | None = None

    def pen_notes(self) -> list[str]:
        """What a person who named the pens should hear: those that draw nothing, or why fewer
        than the K asked for draw.

        Returns
        -------
        list of str
            A sentence per note; empty when every pen given (or K asked for) draws.
        """
        from ..base.text import printable

        notes = []
        if self.idle:
            names = ", ".join(printable(pen.name) for pen in self.idle)
            takes = "takes" if len(self.idle) == 1 else "take"
            notes.append(f"{len(self.idle)} of the pens {takes} no stroke ({names}): "
                         "another pen is nearer every stroke's colour")
        drawn = len({group.name for group in self.groups})
        if self.asked is not None and drawn < self.asked:
            notes.append(f"{drawn} of the {self.asked} pens asked for draw: any other pen of "
                         f"the set would take no stroke (one of these {drawn} is nearer every "
                         "visible stroke's colour)")
        return notes

    def to_svg(self) -> str:
        """The plot's SVG: one layer per pen (or run), its statistics in the metadata.

        Returns
        -------
        str
            The SVG document, at the printed page's size when there is one.
        """
        from ..plot.svg import plot_to_svg

        width, height = self.page.attributes() if self.page else (None, None)
        return plot_to_svg(self.painting, list(self.groups), width=width, height=height,
                           metadata=self.stats.metadata())

    def render(self, scale: float = 1.0) -> np.ndarray:
        """The plot drawn in its pens on white paper: H x W x 3 uint8 RGB.

        Parameters
        ----------
        scale : float
            Output pixels per source pixel.

        Returns
        -------
        ndarray
            round(H scale) x round(W scale) x 3 uint8 RGB (at least a pixel a side).
        """
        from ..plot.render import render_plot

        return render_plot(self.painting, list(self.groups), scale=scale)


Drawing = Painting | Plot


@dataclass(frozen=True, eq=False)
class Export:
    """The outputs of one painting; made by :meth:`prepare`, which checks them first.

    Parameters
    ----------
    options : OutputOptions
        The print and plot options.
    width, height : int
        The painting's size in source pixels.
    seed : int
        Chooses the colours of ``pens = N`` and the swaps of ``pens = SET:K``.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv
    >>> painting = pv.paint(np.full((24, 32, 3), 90, np.uint8), "pointillist")
    >>> export = Export.prepare(OutputOptions.parse(size="40mm"), 32, 24, png=True)
    >>> export.page.attributes(), sorted(export.encode(export.build(painting), ["svg", "png"]))
    (('40mm', '30mm'), ['png', 'svg'])
    """

    options: OutputOptions
    width: int
    height: int
    seed: int = 0

    @classmethod
    def prepare(cls, options: OutputOptions, width: int, height: int, *, seed: int = 0,
                radii: Sequence[float] = (), png: bool = False,
                pen_previews: bool = False) -> Export:
        """The export of a ``width`` x ``height`` image, checked before it is painted:
        :class:`OptionError` if pen previews are asked of a painting that is no plot, if the
        PNG (when ``png`` or ``pen_previews``) would be too large, or if the fill pen is too
        thin for the style's brushes ``radii``.

        Parameters
        ----------
        options : OutputOptions
            The print and plot options.
        width, height : int
            The image's size in pixels.
        seed : int
            Chooses the colours of ``pens = N`` and the swaps of ``pens = SET:K``.
        radii : sequence of float
            The style's brush radii, to check the fill pen against (empty: not checked).
        png, pen_previews : bool
            Whether a PNG, or pen previews, will be asked for (their size is then checked).

        Returns
        -------
        Export
            The checked export.
        """
        export = cls(options, width, height, seed)
        _ = export.page  # raises if the printed page cannot be written
        if pen_previews and options.plot is None:
            raise _previews_need_a_plot()
        if png or pen_previews:
            _ = export.png_scale  # raises if cairo cannot draw so large
        export._check_fill(radii)
        return export

    @cached_property
    def page(self) -> PrintSize | None:
        """The printed size (None: a source pixel is a CSS pixel)."""
        return self.options.page.print_size(self.width, self.height)

    @property
    def units_per_mm(self) -> float:
        """Source pixels per printed millimetre (a source pixel is 1/96 inch by default)."""
        if self.page is None:
            return CSS_DPI / 25.4
        return self.page.units_per_mm(self.width, self.height)

    @cached_property
    def png_scale(self) -> float:
        """PNG pixels per source pixel; :class:`OptionError` if cairo cannot draw that big or
        the PNG would have more than ``max_pixels`` pixels."""
        scale = raster_scale(self.width, self.height, self.page, self.options.page.dpi)
        side = round(max(self.width, self.height) * scale)
        if side > MAX_SIDE:
            raise OptionError(f"a PNG {side} pixels across is too large; cairo draws at most "
                              f"{MAX_SIDE} pixels a side (lower ", Setting("dpi"), ")")
        # The size CairoCanvas will make (it rounds each side and keeps at least one pixel).
        check_output_pixels(max(1, round(self.width * scale)),
                            max(1, round(self.height * scale)), "the PNG",
                            self.options.max_pixels)
        return scale

    @property
    def png_dpi(self) -> float | None:
        """The PNG's pixels a printed inch, when a printed size or resolution is given."""
        if self.page is None and self.options.page.dpi is None:
            return None
        return self.png_scale * self.units_per_mm * 25.4

    def _check_fill(self, radii: Sequence[float]) -> None:
        """:class:`OptionError` if the fill pen is too thin for the brushes (more than
        ``limits.MAX_FILL_PASSES`` passes a stroke). Pens of a pen file that give their own
        width are checked when the plot is made."""
        plot = self.options.plot
        if plot is None or plot.fill_pen_mm is None or not radii:
            return
        widest = max(radii)
        passes = fill_pass_counts(np.array([widest]), plot.fill_pen_mm * self.units_per_mm)
        check_fill_passes(int(passes[0]), widest)

    def build(self, painting: Painting) -> Drawing:
        """What the outputs draw: the painting itself, or its :class:`Plot`.

        Parameters
        ----------
        painting : Painting
            The painting of the image this export was prepared for (of its size, or a
            ``ValueError``).

        Returns
        -------
        Painting or Plot
            The painting (only its visible strokes with ``visible_only``), or its pen plot
            when the options give one.
        """
        if (painting.width, painting.height) != (self.width, self.height):
            raise ValueError(f"a {painting.width} x {painting.height} painting given to the "
                             f"export of a {self.width} x {self.height} image")
        plot = self.options.plot
        if plot is None:
            if self.options.visible_only:
                from ..strokes.visible import visible_painting

                return visible_painting(painting)
            return painting
        from ..plot.groups import plot_groups
        from ..plot.stats import plot_stats

        per_mm = self.units_per_mm
        pen_width = (plot.fill_pen_mm or DEFAULT_PEN_MM) * per_mm
        pens = self._pens(painting, plot)
        groups, travel = plot_groups(painting, pens=pens,
                                     pen_width=pen_width, units_per_mm=per_mm,
                                     fill=plot.fill_pen_mm is not None, order=plot.plot_order,
                                     visible_only=plot.cuts_hidden, refill=plot.refill)
        if plot.axidraw is not None:
            groups = plot.axidraw.name_groups(groups)
        if travel is not None:
            travel = Travel(travel.before / per_mm, travel.after / per_mm)
        drawn = {group.name for group in groups}
        idle = tuple(pen for pen in pens or () if pen.name not in drawn)
        asked = plot.pens.count if isinstance(plot.pens, PenPick) else None
        return Plot(painting, tuple(groups), self.page, per_mm, travel,
                    plot_stats(groups, per_mm, plot.speed), idle, asked)

    def _pens(self, painting: Painting, plot: PlotOptions) -> tuple[Pen, ...] | None:
        """The plot's pens: found in the strokes' colours, chosen from a set, or as given."""
        if isinstance(plot.pens, int):
            colors = [layer.colors for layer in painting.layers]
            found = quantize_colors(np.concatenate(colors) if colors else np.zeros((0, 3)),
                                    plot.pens, seed=self.seed)
            return tuple(Pen(f"pen {i + 1}", rgb(color)) for i, color in enumerate(found.tolist()))
        if isinstance(plot.pens, PenPick):
            from ..plot.pick import choose_pens

            return choose_pens(painting, plot.pens.pens, plot.pens.count, seed=self.seed).pens
        return plot.pens

    def svg_text(self, drawing: Drawing) -> str:
        """The SVG of a painting at the printed size, or of a plot.

        Parameters
        ----------
        drawing : Painting or Plot
            What :meth:`build` gave.

        Returns
        -------
        str
            The SVG document.
        """
        if isinstance(drawing, Plot):
            return drawing.to_svg()
        width, height = self.page.attributes() if self.page else (None, None)
        return drawing.to_svg(width=width, height=height)

    def start_png(self, canvas: tuple[int, int, int]) -> Bands | None:
        """The PNG's :class:`Bands`, started before painting (on a ``canvas`` coloured
        ground) to be given each layer as it is painted, when the PNG draws the painting
        itself; None when it draws a plot or the visible strokes, made after painting.

        Parameters
        ----------
        canvas : tuple of int
            The painting's canvas colour, RGB 0..255.

        Returns
        -------
        Bands or None
            The bands to :meth:`~painterly_vec.export.png.Bands.add` each layer to, or None.
        """
        if self.options.plot is not None or self.options.visible_only:
            return None
        return Bands(self.width, self.height, canvas, self.png_scale, self.png_dpi)

    def encode(self, drawing: Drawing, kinds: Sequence[str] = ("svg",), *,
               bands: Bands | None = None) -> dict[str, bytes]:
        """The bytes of each output in ``kinds`` ("svg", "png", "pdf", "json"), by kind;
        the PNG from ``bands`` when they were started before painting (see
        :meth:`start_png`).

        Parameters
        ----------
        drawing : Painting or Plot
            What :meth:`build` gave.
        kinds : sequence of str
            The outputs to make; another kind is a ``ValueError``.
        bands : Bands, optional
            The PNG's bands, fed the layers as they were painted.

        Returns
        -------
        dict of str to bytes
            Each output's bytes, in the order of ``kinds``.
        """
        from ..formats.images import encode_png

        unknown = set(kinds) - set(KINDS)
        if unknown:
            raise ValueError(f"unknown outputs {sorted(unknown)}; the kinds are {KINDS}")
        outputs: dict[str, bytes] = {}
        made: Background | Bands | None = None
        if "png" in kinds:
            scale, dpi = self.png_scale, self.png_dpi  # here: an error is the caller's
            made = bands or (Bands.of(drawing, scale, dpi) if isinstance(drawing, Painting) else
                             Background(lambda: encode_png(drawing.render(scale=scale),
                                                           dpi)))
        try:
            outputs |= self._encode_text(drawing, kinds)
        except BaseException:
            if isinstance(made, Bands):
                made.cancel()
            raise
        if made is not None:
            outputs["png"] = made.result()
        return {kind: outputs[kind] for kind in kinds}

    def _encode_text(self, drawing: Drawing, kinds: Sequence[str]) -> dict[str, bytes]:
        """The SVG, stroke data and PDF among ``kinds``."""
        painting = drawing.painting if isinstance(drawing, Plot) else drawing
        outputs: dict[str, bytes] = {}
        plot_pdf = "pdf" in kinds and isinstance(drawing, Plot)
        svg = self.svg_text(drawing) if "svg" in kinds or plot_pdf else ""
        if "svg" in kinds:
            outputs["svg"] = svg.encode("utf-8")
        if "json" in kinds:
            from ..formats.strokes_json import painting_to_json

            size = self.page.attributes() if self.page else None
            outputs["json"] = painting_to_json(painting, size=size).encode("utf-8")
        if "pdf" in kinds:
            from ..formats.pdf import painting_pdf, svg_to_pdf

            # A painting is drawn from its strokes; a plot (millions of pass points) from its SVG.
            outputs["pdf"] = (svg_to_pdf(svg) if isinstance(drawing, Plot)
                              else painting_pdf(drawing, self.page))
        return outputs

    def files(self, drawing: Drawing, targets: Mapping[str, Path | None], *,
              pen_previews: Path | None = None, keep: Sequence[str] = (),
              bands: Bands | None = None) -> tuple[list[tuple[Path, bytes]], dict[str, bytes]]:
        """The files (path, bytes) of the outputs that ``targets`` names by kind (None: not
        asked), with a plot one PNG per pen in the folder ``pen_previews``; and the bytes of
        each output made, those written and the kinds in ``keep``, made but not written (the
        SVG for standard output). Nothing else is made: a PNG from stroke data builds no SVG
        text.

        Parameters
        ----------
        drawing : Painting or Plot
            What :meth:`build` gave.
        targets : mapping of str to Path or None
            Each output's path by kind; None: not written.
        pen_previews : Path, optional
            The folder of one PNG per pen (a plot's only: otherwise an
            :class:`OptionError`).
        keep : sequence of str
            Kinds made but not written.
        bands : Bands, optional
            The PNG's, started before painting.

        Returns
        -------
        files : list of (Path, bytes)
            What to write where.
        outputs : dict of str to bytes
            The bytes of each output made, by kind.
        """
        wanted = {kind: Path(path) for kind, path in targets.items() if path is not None}
        outputs = self.encode(drawing, tuple(dict.fromkeys([*wanted, *keep])), bands=bands)
        files = [(path, outputs[kind]) for kind, path in wanted.items()]
        if pen_previews is not None:
            if not isinstance(drawing, Plot):
                raise _previews_need_a_plot()
            files += self._pen_previews(drawing, Path(pen_previews))
        return files, outputs

    def write(self, drawing: Drawing, targets: Mapping[str, Path | None], *,
              pen_previews: Path | None = None, keep: Sequence[str] = ()) -> dict[str, bytes]:
        """Write the :meth:`files` of ``targets`` (the folder ``pen_previews`` made if it is
        missing, and taken away again if the write fails); returns the bytes of each output
        made.

        Every output is made, then written to a temporary file, before any is renamed into
        place: a failure to make or write one leaves every old output as it was.

        Parameters
        ----------
        drawing : Painting or Plot
            What :meth:`build` gave.
        targets : mapping of str to Path or None
            Each output's path by kind ("svg", "png", "pdf", "json"); None: not written.
        pen_previews : Path, optional
            The folder of one PNG per pen, for a plot.
        keep : sequence of str
            Kinds made but not written (the SVG for standard output).

        Returns
        -------
        dict of str to bytes
            The bytes of each output made, by kind.
        """
        files, outputs = self.files(drawing, targets, pen_previews=pen_previews, keep=keep)
        write_all_atomic(files, folders=[] if pen_previews is None else [Path(pen_previews)])
        return outputs

    def _pen_previews(self, plot: Plot, folder: Path) -> list[tuple[Path, bytes]]:
        """``pen_<n>_<name>.png`` per pen: what that pen draws, in its ink, at its width, on
        white paper, at ``dpi``; without it, at least 4 pixels to a pen's width (up to 4096
        pixels a side and within ``max_pixels``), so that lines show as drawn rather than as
        a tint."""
        from ..formats.images import encode_png
        from ..plot.render import render_plot

        scale = self.png_scale
        if self.options.page.dpi is None and plot.groups:
            finest = min(group.width for group in plot.groups)
            side = max(self.width, self.height)
            within = scale_within(self.width, self.height, self.options.max_pixels)
            scale = max(scale, min(PREVIEW_PIXELS_PER_PEN / finest, PREVIEW_SIDE / side,
                                   within))
        return [(path, encode_png(render_plot(plot.painting, [group], scale=scale)))
                for path, group in zip(pen_preview_paths(folder, plot.groups), plot.groups,
                                       strict=True)]


def _previews_need_a_plot() -> OptionError:
    return OptionError(Setting("pen_previews"), " applies to plots: give ", Setting("pens"),
                       " or ", Setting("fill_pen"))


def pen_preview_paths(folder: Path, groups: Sequence[PlotGroup]) -> list[Path]:
    """Where ``pen_previews`` puts each pen's PNG: ``pen_<number>_<name>.png``."""
    from ..base.text import slug

    return [Path(folder) / f"pen_{group.number}_{slug(group.layer_name)}.png"
            for group in groups]
