"""``render``: a painting we wrote, as stroke data or SVG, converted to SVG, PNG or PDF."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .errors import InputError, OptionError, Setting
from .export import Built, Export
from .files import write_bytes_atomic
from .input_files import check_regular_file
from .limits import (
    DEFAULT_MAX_PIXELS,
    DEFAULT_MAX_POINTS,
    check_max_pixels,
    check_max_points,
    check_output_pixels,
)
from .page import CSS_DPI, check_dpi, parse_length
from .raster import MAX_SIDE


def render_file(source: Path, target: Path, *, size: str | None = None,
                width: str | None = None, height: str | None = None,
                dpi: float | None = None, seed: int = 0, pen_previews: Path | None = None,
                max_pixels: int = DEFAULT_MAX_PIXELS, max_points: int = DEFAULT_MAX_POINTS,
                **plot: Any) -> Built | None:
    """Convert a painting we wrote, as stroke data (.json) or SVG, to SVG, PNG or PDF.

    The output's kind follows its suffix. Stroke data keeps the printed size it records unless
    given a new one, and takes every plot option ``paint`` takes (``plot``, the keywords of
    :meth:`Export.from_options`: the same options and seed give the same bytes as ``paint``
    wrote); an SVG keeps its own size and can only be drawn as it is. ``dpi`` sets the
    resolution of a PNG, which may have at most ``max_pixels`` pixels. Stroke data of more
    than ``max_points`` points is refused before it is parsed. Returns what was built from
    stroke data.
    """
    source, target = Path(source), Path(target)
    kind = target.suffix.lower()
    if kind not in (".svg", ".png", ".pdf"):
        raise OptionError(Setting("output"), f" {str(target)!r} must end in .svg, .png or .pdf")
    if source.suffix.lower() == ".json":
        from .strokes_json import read_strokes

        painting, recorded = read_strokes(source, check_max_points(max_points))
        if recorded and not (size or width or height):
            width, height = recorded
        export = Export.from_options(painting.width, painting.height, size=size, width=width,
                                     height=height, dpi=dpi, seed=seed, max_pixels=max_pixels,
                                     **plot)
        export.check_pen_previews(pen_previews)
        outputs = {".svg": "svg", ".png": "png", ".pdf": "pdf"}
        built = export.build(painting)
        export.write(painting, built=built, pen_previews=pen_previews,
                     **{outputs[kind]: target})
        return built
    if source.suffix.lower() != ".svg":
        raise InputError(f"input {str(source)!r} must be a painting's .svg or .json")
    check_regular_file(source)
    # False and None are a plot option's "not asked for" (plot_order, axidraw; the others).
    given = [option for option, value in {**plot, "pen_previews": pen_previews}.items()
             if value is not None and value is not False]
    if given:
        raise OptionError(Setting(given[0]), " needs the strokes: render the painting's stroke "
                          "data (.json) rather than its SVG")
    if kind == ".svg":
        raise OptionError(f"{str(source)!r} is an SVG already; render it to .png or .pdf")
    if size or width or height:
        raise OptionError("an SVG prints as large as it says; ", Setting("size"), ", ",
                          Setting("width"), " and ", Setting("height"), " apply to stroke data "
                          "(.json)")
    render_svg_file(source, target, dpi=dpi, max_pixels=max_pixels)
    return None


def render_svg_file(source: Path, target: Path, *, dpi: float | None = None,
                    max_pixels: int = DEFAULT_MAX_PIXELS) -> None:
    """Convert an SVG to PNG (at ``dpi`` of its printed size, 96 by default, on white paper,
    at most ``max_pixels`` pixels) or PDF."""
    check_dpi(dpi)
    check_max_pixels(max_pixels)
    from .svg_read import read_our_svg

    text, root = read_our_svg(Path(source))
    suffix = Path(target).suffix.lower()
    if suffix == ".pdf":
        from .pdf import svg_to_pdf

        write_bytes_atomic(target, svg_to_pdf(text))
        return
    import cairosvg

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
    write_bytes_atomic(target, cairosvg.svg2png(bytestring=text.encode("utf-8"),
                                                output_width=sizes[0], output_height=sizes[1],
                                                background_color="white"))
