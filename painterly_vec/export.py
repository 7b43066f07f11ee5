"""A painting's outputs: SVG (for print, for a plotter or as it is), PNG, PDF and stroke data.

:meth:`Export.from_options` checks every output option before any work is done (a bad unit or
pen file fails then, and nothing is written); :meth:`Export.write` then makes the outputs from
one SVG text, so that the PDF, and the PNG of a plot, show exactly what the SVG shows.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import OptionError, Setting
from .files import write_all_atomic
from .hexcolors import rgb
from .limits import (
    DEFAULT_MAX_PIXELS,
    check_fill_passes,
    check_max_pixels,
    check_output_pixels,
    fill_pass_counts,
)
from .model import Painting
from .page import CSS_DPI, PrintSize, parse_length, print_size, raster_scale
from .plot.axidraw import AxiDraw
from .plot.paths import Travel
from .plot.pen_sets import PenPick, parse_pens
from .plot.pens import DEFAULT_PEN_MM, Pen, quantize_colors
from .plot.refill import Refill
from .plot.stats import DEFAULT_SPEED, MAX_SPEED, PlotStats
from .raster import MAX_SIDE

__all__ = ["Built", "Export"]

PREVIEW_PIXELS_PER_PEN = 4.0
PREVIEW_SIDE = 4096


@dataclass(frozen=True, eq=False)
class Built:
    """A painting's SVG text as an export makes it, with what it found on the way: the pen-up
    travel (mm, None without plot order), the plot's statistics (None unless a plot) and what
    the SVG draws (a painting, or a plot's groups)."""

    text: str
    travel: Travel | None
    stats: PlotStats | None
    drawing: Painting | list

    @property
    def groups(self) -> list:
        """The plot's groups: none when the SVG draws the painting itself."""
        return [] if isinstance(self.drawing, Painting) else self.drawing


@dataclass(frozen=True)
class Export:
    """How a painting is written: printed size, PNG resolution, pens and plotting options.

    ``pens`` is a pen count (colours found by k-means), a pen set, a :class:`PenPick` (K pens
    of a set, chosen for the painting), or None; ``fill_pen_mm`` the
    width of the pen that fills each stroke with passes (None: strokes drawn as centre lines);
    ``speed`` the pen-down speed (mm/s) a plot's time is estimated at; ``visible_only`` cuts
    a plot's paths to what later strokes leave visible (None: on for fill passes only, see
    :attr:`cuts_hidden`); ``refill`` cuts each pen's plot into runs; ``axidraw`` names the
    layers in AxiDraw's syntax.
    """

    size: PrintSize | None = None
    dpi: float | None = None
    pens: int | tuple[Pen, ...] | PenPick | None = None
    plot_order: bool = False
    fill_pen_mm: float | None = None
    seed: int = 0
    speed: float = DEFAULT_SPEED
    visible_only: bool | None = None
    max_pixels: int = DEFAULT_MAX_PIXELS
    refill: Refill | None = None
    axidraw: AxiDraw | None = None

    @classmethod
    def from_options(cls, width_px: int, height_px: int, *, size: str | None = None,
                     width: str | None = None, height: str | None = None,
                     dpi: float | None = None, pens: str | int | tuple | PenPick | None = None,
                     plot_order: bool = False, fill_pen: str | None = None,
                     seed: int = 0, speed: float | None = None,
                     visible_only: bool | None = None,
                     max_pixels: int = DEFAULT_MAX_PIXELS, refill: str | None = None,
                     well: str | None = None, axidraw: bool = False,
                     pen_height: float | None = None) -> Export:
        """Output options as given on the command line, checked; :class:`OptionError` if not.

        ``pens`` is a count ("6"), a built-in pen set or a TOML pen file, either optionally
        with ":K" (see :func:`~painterly_vec.plot.pen_sets.parse_pens`), or pens already
        read; ``fill_pen`` a length such as "0.5mm"; ``speed`` in mm/s, in (0, 10000];
        ``max_pixels`` bounds the PNG's pixels; ``refill`` a length of pen-down a run,
        ``well`` "X,Y" (see :class:`~painterly_vec.plot.refill.Refill`); ``axidraw`` and
        ``pen_height`` (percent) name layers for AxiDraw.
        """
        page = print_size(width_px, height_px, size=size, width=width, height=height, dpi=dpi)
        pen_set = read_pens_option(pens) if isinstance(pens, str) else pens
        fill = None if fill_pen is None else parse_length(fill_pen, what=Setting("fill_pen")).mm
        if speed is not None and not 0 < speed <= MAX_SPEED:  # also refuses nan
            raise OptionError(Setting("speed", f"{speed:g}"),
                              f" must be in (0, {MAX_SPEED:g}] mm/s")
        plot = pen_set is not None or fill is not None
        for name, value in (("visible_only", visible_only), ("refill", refill),
                            ("axidraw", axidraw)):
            if value and not plot:
                raise OptionError(Setting(name), " applies to plots: give ", Setting("pens"),
                                  " or ", Setting("fill_pen"))
        if plot_order and not plot:
            # Reordering a layer's strokes changes which colour ends on top where they overlap.
            raise OptionError(Setting("plot_order"), " applies to plots (give ", Setting("pens"),
                              " or ", Setting("fill_pen"), "): reordering a painting's strokes "
                              "would change which colour ends on top")
        return cls(size=page, dpi=dpi, pens=pen_set, plot_order=plot_order, fill_pen_mm=fill,
                   seed=seed, speed=DEFAULT_SPEED if speed is None else float(speed),
                   visible_only=visible_only, max_pixels=check_max_pixels(max_pixels),
                   refill=Refill.from_options(refill, well),
                   axidraw=AxiDraw.from_options(axidraw, speed, pen_height))

    @property
    def is_plot(self) -> bool:
        return self.pens is not None or self.fill_pen_mm is not None

    def check_pen_previews(self, pen_previews: Path | None) -> None:
        """:class:`OptionError` if pen previews are asked of an export that has no pens."""
        if pen_previews is not None and not self.is_plot:
            raise OptionError(Setting("pen_previews"), " applies to plots: give ",
                              Setting("pens"), " or ", Setting("fill_pen"))

    @property
    def cuts_hidden(self) -> bool:
        """Whether the plot keeps only what later strokes leave visible: as asked, or by
        default for fill passes (which otherwise ink a place once per layer that covers it)."""
        if not self.is_plot:
            return False
        return self.fill_pen_mm is not None if self.visible_only is None else self.visible_only

    def units_per_mm(self, painting: Painting) -> float:
        """Source pixels per printed millimetre (a source pixel is 1/96 inch by default)."""
        if self.size is None:
            return CSS_DPI / 25.4
        return self.size.units_per_mm(painting.width, painting.height)

    def svg(self, painting: Painting) -> tuple[str, Travel | None]:
        """The SVG text, and the pen-up travel in millimetres (None without ``plot_order``)."""
        built = self.build(painting)
        return built.text, built.travel

    def build(self, painting: Painting) -> Built:
        """The SVG text with the travel, statistics and drawing found making it."""
        width, height = self.size.attributes() if self.size else (None, None)
        if not self.is_plot:
            return Built(painting.to_svg(width=width, height=height), None, None, painting)
        from .plot.stats import plot_stats
        from .plot.svg import plot_to_svg

        groups, travel = self.plot_groups(painting)
        per_mm = self.units_per_mm(painting)
        stats = plot_stats(groups, per_mm, self.speed)
        text = plot_to_svg(painting, groups, width=width, height=height,
                           metadata=stats.metadata())
        return Built(text, travel, stats, groups)

    def plot_groups(self, painting: Painting) -> tuple[list, Travel | None]:
        """The plotter layers (:class:`~painterly_vec.plot.groups.PlotGroup`, in source
        pixels) these options make of the painting, and the pen-up travel in millimetres."""
        from .plot.groups import plot_groups

        pens = self.pens
        if isinstance(pens, int):
            colors = [layer.colors for layer in painting.layers]
            found = quantize_colors(np.concatenate(colors) if colors else np.zeros((0, 3)),
                                    pens, seed=self.seed)
            pens = tuple(Pen(f"pen {i + 1}", rgb(color))
                         for i, color in enumerate(found.tolist()))
        elif isinstance(pens, PenPick):
            from .plot.pick import choose_pens

            pens = choose_pens(painting, pens.pens, pens.count, seed=self.seed).pens
        per_mm = self.units_per_mm(painting)
        pen_width = (self.fill_pen_mm or DEFAULT_PEN_MM) * per_mm
        groups, travel = plot_groups(painting, pens=pens, pen_width=pen_width,
                                     units_per_mm=per_mm, fill=self.fill_pen_mm is not None,
                                     order=self.plot_order, visible_only=self.cuts_hidden,
                                     refill=self.refill)
        if self.axidraw is not None:
            groups = self.axidraw.name_groups(groups)
        if travel is not None:
            travel = Travel(travel.before / per_mm, travel.after / per_mm)
        return groups, travel

    def png_scale(self, width_px: int, height_px: int) -> float:
        """PNG pixels per source pixel; :class:`OptionError` if cairo cannot draw that big or
        the PNG would have more than ``max_pixels`` pixels."""
        scale = raster_scale(width_px, height_px, self.size, self.dpi)
        side = round(max(width_px, height_px) * scale)
        if side > MAX_SIDE:
            raise OptionError(f"a PNG {side} pixels across is too large; cairo draws at most "
                              f"{MAX_SIDE} pixels a side (lower ", Setting("dpi"), ")")
        # The size CairoCanvas will make (it rounds each side and keeps at least one pixel).
        check_output_pixels(max(1, round(width_px * scale)), max(1, round(height_px * scale)),
                            "the PNG", self.max_pixels)
        return scale

    def check_fill(self, width_px: int, height_px: int, radii: Sequence[float]) -> None:
        """Before painting: :class:`OptionError` if the fill pen is too thin for the brushes
        (more than ``limits.MAX_FILL_PASSES`` passes a stroke). Pens of a pen file that give
        their own width are checked when the plot is made."""
        if self.fill_pen_mm is None or not radii:
            return
        if self.size is None:
            per_mm = CSS_DPI / 25.4
        else:
            per_mm = self.size.units_per_mm(width_px, height_px)
        widest = max(radii)
        passes = fill_pass_counts(np.array([widest]), self.fill_pen_mm * per_mm)
        check_fill_passes(int(passes[0]), widest)

    def png(self, painting: Painting, drawing: Painting | list | None = None) -> bytes:
        """PNG bytes at ``dpi`` of the printed size, showing what the SVG shows: the painting's
        strokes (in plot order if asked), or a plot's pens and passes on white paper.

        ``drawing`` is what :meth:`build` found, if it is at hand.
        """
        from .images import encode_png

        scale = self.png_scale(painting.width, painting.height)
        if drawing is None:
            drawing = self.build(painting).drawing
        if isinstance(drawing, Painting):
            return encode_png(drawing.render(scale=scale))
        from .plot.render import render_plot

        return encode_png(render_plot(painting, drawing, scale=scale))

    def pdf(self, built: Built) -> bytes:
        """The PDF of what :meth:`build` made: a painting drawn from its strokes, a plot
        from its SVG."""
        from .pdf import painting_pdf, svg_to_pdf

        if isinstance(built.drawing, Painting):
            return painting_pdf(built.drawing, self.size)
        return svg_to_pdf(built.text)

    def encode(self, painting: Painting, *, png: bool = False, pdf: bool = False,
               json: bool = False,
               built: Built | None = None) -> tuple[dict[str, bytes], Travel | None]:
        """The bytes of the SVG and of each other output asked for, by suffix ("svg", "png",
        "pdf", "json"), and the pen-up travel. ``built`` is what :meth:`build` made of this
        painting, if it is at hand."""
        built = built or self.build(painting)
        outputs = {"svg": built.text.encode("utf-8")}
        if json:
            from .strokes_json import painting_to_json

            size = self.size.attributes() if self.size else None
            outputs["json"] = painting_to_json(painting, size=size).encode("utf-8")
        if png:
            outputs["png"] = self.png(painting, built.drawing)
        if pdf:
            outputs["pdf"] = self.pdf(built)
        return outputs, built.travel

    def write(self, painting: Painting, *, svg: Path | None = None, png: Path | None = None,
              pdf: Path | None = None, json: Path | None = None,
              pen_previews: Path | None = None,
              built: Built | None = None) -> tuple[str, Travel | None]:
        """Write the outputs asked for; returns the SVG text and the pen-up travel.

        ``pen_previews`` is a folder for one PNG per pen of a plot (made if missing);
        ``built`` what :meth:`build` made of this painting, if it is at hand. Every output is
        made, then written to a temporary file, before any is renamed into place: a failure to
        make or write one leaves every old output as it was.
        """
        built = built or self.build(painting)
        targets = {"svg": svg, "json": json, "png": png, "pdf": pdf}
        outputs, travel = self.encode(painting, png=png is not None, pdf=pdf is not None,
                                      json=json is not None, built=built)
        files = [(path, outputs[kind]) for kind, path in targets.items() if path is not None]
        self.check_pen_previews(pen_previews)
        if pen_previews is not None:
            files += self._pen_previews(painting, built.groups, Path(pen_previews))
            Path(pen_previews).mkdir(exist_ok=True)
        write_all_atomic(files)
        return built.text, travel

    def _pen_previews(self, painting: Painting, groups: list,
                      folder: Path) -> list[tuple[Path, bytes]]:
        """``pen_<n>_<name>.png`` per pen: what that pen draws, in its ink, at its width, on
        white paper, at ``dpi``; without it, at least 4 pixels to a pen's width (up to 4096
        pixels a side), so that lines show as drawn rather than as a tint."""
        from .images import encode_png
        from .plot.render import render_plot

        scale = self.png_scale(painting.width, painting.height)
        if self.dpi is None and groups:
            finest = min(group.width for group in groups)
            side = max(painting.width, painting.height)
            scale = max(scale, min(PREVIEW_PIXELS_PER_PEN / finest, PREVIEW_SIDE / side))
        return [(path, encode_png(render_plot(painting, [group], scale=scale)))
                for path, group in zip(pen_preview_paths(folder, groups), groups, strict=True)]


def pen_preview_paths(folder: Path, groups: list) -> list[Path]:
    """Where ``pen_previews`` puts each pen's PNG: ``pen_<number>_<name>.png``."""
    from .plot.svg import slug

    return [Path(folder) / f"pen_{group.number}_{slug(group.layer_name)}.png"
            for group in groups]


def read_pens_option(text: str) -> int | tuple[Pen, ...] | PenPick:
    """``pens``: a pen count ("6"), a built-in pen set or the pens of a TOML pen file, either
    optionally with ":K", K of its pens chosen for the painting."""
    return parse_pens(text)
