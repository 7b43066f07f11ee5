"""``render``: a painting we wrote, as stroke data or SVG, converted to SVG, PNG or PDF.

A painting's SVG is read back as its strokes (:mod:`painterly_vec.formats.svg_strokes`) and
drawn as stroke data is; our other SVGs (plots, fade frames) are drawn by cairosvg, within
an element and a path budget of their own. The files are made in a forked child where one can
be (:mod:`painterly_vec.base.forked`), this process waiting on its pipe: a SIGTERM or Ctrl-C
then ends the run at once, however long one call into cairo takes.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TypeVar
from xml.etree.ElementTree import Element

from ..base.files import write_all_atomic, write_bytes_atomic
from ..base.forked import Forked
from ..base.input_files import check_regular_file
from ..base.limits import (
    DEFAULT_MAX_PIXELS,
    DEFAULT_MAX_POINTS,
    MAX_STROKE_POINTS,
    check_max_pixels,
    check_max_points,
    check_output_pixels,
)
from ..base.page import CSS_DPI, check_dpi, parse_length
from ..errors import InputError, OptionError, Setting
from ..strokes.model import Painting
from ..strokes.raster import MAX_SIDE
from .option_table import options
from .options import OutputOptions, PageOptions
from .outputs import Drawing, Export

T = TypeVar("T")


def render_file(source: Path, target: Path, *, options: OutputOptions | None = None,
                seed: int = 0, pen_previews: Path | None = None,
                max_points: int = DEFAULT_MAX_POINTS) -> Drawing | None:
    """Convert a painting we wrote, as stroke data (.json) or SVG, to SVG, PNG or PDF.

    Parameters
    ----------
    source : Path
        Stroke data, which takes every option ``paint`` takes (the same options and seed give
        the same bytes as ``paint`` wrote) and keeps the printed size it records unless
        ``options`` give another; or an SVG, drawn as it is at its own size.
    target : Path
        The output; its suffix (.svg, .png, .pdf) is its kind.
    options : OutputOptions, optional
        The print and plot options; ``options.page.dpi`` sets a PNG's resolution, which may
        have at most ``options.max_pixels`` pixels.
    seed : int
        The seed of ``pens = N``'s colours, as given to ``paint``.
    pen_previews : Path, optional
        A folder for one PNG per pen of a plot.
    max_points : int
        Stroke data of more points is refused before it is parsed.

    Returns
    -------
    Painting, Plot or None
        What was drawn from stroke data (None for an SVG).

    Examples
    --------
    >>> import tempfile, numpy as np, painterly_vec as pv
    >>> from painterly_vec.formats.strokes_json import painting_to_json
    >>> folder = Path(tempfile.mkdtemp())
    >>> painting = pv.paint(np.full((24, 32, 3), 90, np.uint8), "pointillist")
    >>> _ = (folder / "a.json").write_text(painting_to_json(painting))
    >>> drawn = render_file(folder / "a.json", folder / "a.png")
    >>> drawn.stroke_count == painting.stroke_count, (folder / "a.png").is_file()
    (True, True)
    """
    source, target = Path(source), Path(target)
    options = options or OutputOptions()
    kind = target.suffix.lower()
    if kind not in (".svg", ".png", ".pdf"):
        raise OptionError(Setting("output"), f" {str(target)!r} must end in .svg, .png or .pdf")
    if source.suffix.lower() == ".json":
        from ..formats.strokes_json import read_strokes

        painting, recorded = read_strokes(source, check_max_points(max_points))
        return _draw(painting, recorded, target, options, seed, pen_previews)
    if source.suffix.lower() not in (".svg", ".svgz"):
        raise InputError(f"input {str(source)!r} must be a painting's .svg, .svgz or .json")
    check_regular_file(source)
    plot = options.plot
    if plot is not None or pen_previews is not None:
        raise needs_the_strokes("pen_previews" if plot is None
                                else "fill_pen" if plot.fill_pen_mm is not None else "pens")
    if kind == ".svg":
        raise OptionError(f"{str(source)!r} is an SVG already; render it to .png or .pdf")
    if options.page.given:
        raise OptionError("an SVG prints as large as it says; ", Setting("size"), ", ",
                          Setting("width"), " and ", Setting("height"), " apply to stroke data "
                          "(.json)")
    render_svg_file(source, target, dpi=options.page.dpi, max_pixels=options.max_pixels,
                    max_points=max_points)
    return None


def _draw(painting: Painting, recorded: tuple[str, str] | None, target: Path,
          options: OutputOptions, seed: int, pen_previews: Path | None) -> Drawing:
    """Draw a painting read back to ``target`` at its ``recorded`` printed size unless
    ``options`` give one; what was drawn."""
    if recorded and not options.page.given:
        width, height = recorded
        page = PageOptions.parse(width=width, height=height, dpi=options.page.dpi)
        options = replace(options, page=page)
    export = Export.prepare(options, painting.width, painting.height, seed=seed,
                            pen_previews=pen_previews is not None)
    drawing = export.build(painting)
    targets = {target.suffix.lower()[1:]: target}
    files = _made_apart(lambda: export.files(drawing, targets, pen_previews=pen_previews)[0])
    write_all_atomic(files, folders=[] if pen_previews is None else [Path(pen_previews)])
    return drawing


def _made_apart(work: Callable[[], T]) -> T:
    """``work()``'s value, made in a forked child where one can be, else here."""
    return pickle.loads(Forked(lambda: pickle.dumps(work(), pickle.HIGHEST_PROTOCOL)).result())


# The options of stroke data only: a plot's, in the order an error names the first given.
PLOT_KEYWORDS = (*(option.name for option in options("plot")), "pen_previews")


def needs_the_strokes(name: str) -> OptionError:
    """The error for a plot option ``name`` given with an SVG to render."""
    return OptionError(Setting(name), " needs the strokes: render the painting's stroke data "
                       "(.json) rather than its SVG")


# What cairosvg draws of our other SVGs: about 0.8 ms and 3.3 KB an element (200,000 small
# paths took 155 s), and a path's points in one call into cairo (2 million segments in one
# path crashed it after 52 s at 3.8 GB).
MAX_DRAWN_ELEMENTS = 50_000
MAX_DRAWN_PATH_POINTS = 3 * MAX_STROKE_POINTS


def render_svg_file(source: Path, target: Path, *, dpi: float | None = None,
                    max_pixels: int = DEFAULT_MAX_PIXELS,
                    max_points: int = DEFAULT_MAX_POINTS) -> None:
    """Convert an SVG we wrote to PNG (at ``dpi`` of its printed size, 96 by default, on white
    paper, at most ``max_pixels`` pixels) or PDF; an SVG of more than ``max_points`` points
    (counted before it is parsed) is refused."""
    check_dpi(dpi)
    check_max_pixels(max_pixels)
    check_max_points(max_points)
    from ..formats.svg_read import read_our_svg
    from ..formats.svg_strokes import painting_from_svg

    text, root = read_our_svg(Path(source), max_points)
    read = painting_from_svg(root, repr(str(source)))
    if read is not None:
        painting, (width, height) = read
        del text, root
        try:  # the SVG's own size, which the page check above read with exponents too
            page = PageOptions.parse(width=width, height=height, dpi=dpi)
        except OptionError:
            raise InputError(f"{str(source)!r} has no usable size ({width!r} x "
                             f"{height!r})") from None
        _draw(painting, None, Path(target), OutputOptions(page=page, max_pixels=max_pixels),
              0, None)
        return
    _check_drawn(root, source)
    suffix = Path(target).suffix.lower()
    if suffix == ".pdf":
        from ..formats.pdf import svg_to_pdf

        write_bytes_atomic(target, _made_apart(lambda: svg_to_pdf(text.decode("utf-8"))))
        return
    sizes = []
    for key in ("width", "height"):
        value = root.get(key)
        try:
            length = parse_length(value or "", what=key, default_unit="px")
        except OptionError:
            raise InputError(f"{str(source)!r} has no usable {key} ({value!r})") from None
        sizes.append(max(1, round(length.mm / 25.4 * (dpi or CSS_DPI))))
    if max(sizes) > MAX_SIDE:
        raise OptionError(f"a {sizes[0]} x {sizes[1]} PNG is too large; cairo draws at most "
                          f"{MAX_SIDE} pixels a side (lower ", Setting("dpi"), ")")
    check_output_pixels(sizes[0], sizes[1], "the PNG", max_pixels)

    def png() -> bytes:
        import cairosvg

        return cairosvg.svg2png(bytestring=text, output_width=sizes[0],
                                output_height=sizes[1], background_color="white")

    write_bytes_atomic(target, _made_apart(png))


def _check_drawn(root: Element, source: Path) -> None:
    """:class:`InputError` if an SVG that is not a painting's is more than cairosvg draws."""
    from ..formats.svg_read import count_path_points

    elements = sum(1 for _ in root.iter())
    if elements > MAX_DRAWN_ELEMENTS:
        raise InputError(f"{str(source)!r} holds {elements:,} elements, more than the "
                         f"{MAX_DRAWN_ELEMENTS:,} an SVG that is not a painting's is drawn with; "
                         "render its stroke data (.json) instead")
    for path in root.iter("{http://www.w3.org/2000/svg}path"):
        points = count_path_points(b" " + path.get("d", "").encode("ascii"))
        if points > MAX_DRAWN_PATH_POINTS:
            raise InputError(f"{str(source)!r} has a path of {points:,} points, more than the "
                             f"{MAX_DRAWN_PATH_POINTS:,} of our longest stroke's; render its "
                             "stroke data (.json) instead")
