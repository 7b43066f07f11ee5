"""A studio painting's downloads and plot estimate, made by the library's export as the
``paint`` command makes them, so that a download holds the bytes the command would write."""

from __future__ import annotations

import base64
from collections.abc import Mapping
from typing import Any

from ..errors import OptionError, Setting
from ..export.option_table import studio_options
from ..export.options import OutputOptions
from ..export.outputs import Export, Plot
from ..formats.images import encode_png
from ..plot.pen_sets import builtin_pen_set_names
from ..plot.render import render_plot
from .jobs import Done, Held, typed_value

# Download kinds: (suffix, media type).
DOWNLOADS = {"svg": (".svg", "image/svg+xml"), "pdf": (".pdf", "application/pdf"),
         "png": (".png", "image/png"), "json": (".json", "application/json"),
         "plot": ("-plot.svg", "image/svg+xml"), "toml": (".toml", "application/toml")}
PREVIEW_SIDE = 480  # pixels across a pen's preview in the page


def _builtin_set(text: str) -> bool:
    """Whether ``text`` is a built-in pen set's key, with ":K" or not: never a file of this
    disk, which a pen file's name would be."""
    name, colon, count = text.partition(":")
    return name in builtin_pen_set_names() and (not colon or count.isdigit())


def export_options(done: Done, query: Mapping[str, str], *, plot: bool,
                   pen_files: Held | None = None) -> Export:
    """The export that ``paint``'s options make from the page's fields (see
    :func:`~painterly_vec.export.option_table.studio_options`): the printed size always, the
    plot's options if ``plot`` and a pen count, built-in set, pen file (held in ``pen_files``
    under the id ``pen_file``) or fill pen makes one. Empty values are options not given."""
    options: dict[str, Any] = {"max_pixels": done.max_pixels}
    options |= _typed(query, "print")
    if plot:
        given = _typed(query, "plot")
        count = given.get("pens")
        if count is not None and not (count.isdigit() or _builtin_set(count)):
            raise OptionError(Setting("pens", repr(count)), " must be a number of pens (1 or "
                              "more) or a built-in pen set, NAME or NAME:K")
        if query.get("pen_file", "").strip():
            given["pens"] = None if pen_files is None else pen_files.get(query["pen_file"])
            if given["pens"] is None:
                raise OptionError("that pen file is no longer held; load it again")
        # Without pens or a fill pen there is no plot: the page keeps the plot's other
        # fields (a speed, plot order) for when there is.
        if any(given.get(option.name) is not None for option in studio_options("plot")
               if option.makes_plot):
            options |= given
    painting = done.painting
    return Export.prepare(OutputOptions.parse(**options), painting.width, painting.height,
                          seed=done.settings.paint.seed,
                          radii=done.settings.paint.style.radii)


def _typed(query: Mapping[str, str], group: str) -> dict[str, Any]:
    """The page's fields of ``group`` as ``OutputOptions.parse`` takes them: a flag "on" or
    not, a toggle "auto", "on" or "off", a value read as the command line reads it (a length
    stays text) or None when empty."""
    given: dict[str, Any] = {}
    for option in studio_options(group):
        text = query.get(option.name, "").strip()
        if option.kind == "flag":
            given[option.name] = text == "on"
        elif option.kind == "toggle":
            given[option.name] = None if text in ("", "auto") else text == "on"
        else:
            given[option.name] = typed_value(option, text) if text else None
    return given


def download(done: Done, kind: str, query: Mapping[str, str],
             pen_files: Held | None = None) -> tuple[bytes, str, str]:
    """A download's bytes, file name and media type."""
    suffix, media = DOWNLOADS[kind]
    name = done.stem
    if kind == "toml":
        return done.settings.paint.style.to_toml().encode("utf-8"), name + suffix, media
    export = export_options(done, query, plot=kind == "plot", pen_files=pen_files)
    output = "svg" if kind == "plot" else kind
    return export.encode(export.build(done.painting), (output,))[output], name + suffix, media


def plot_estimate(done: Done, query: Mapping[str, str], pen_files: Held | None = None) -> dict:
    """The plot's statistics (per pen and in all), pen-up travel, and a PNG preview of each
    pen as a data URI, for the options in ``query``."""
    export = export_options(done, query, plot=True, pen_files=pen_files)
    plot = export.build(done.painting)
    if not isinstance(plot, Plot):
        return {"lines": [], "travel": None, "pens": []}
    travel = None if plot.travel is None else {"before_mm": plot.travel.before,
                                                 "after_mm": plot.travel.after}
    painting = done.painting
    scale = PREVIEW_SIDE / max(painting.width, painting.height)
    pens = []
    for group, pen in zip(plot.groups, plot.stats.pens, strict=True):
        png = encode_png(render_plot(painting, [group], scale=scale))
        pens.append({"number": pen.number, "name": pen.name, "color": pen.color,
                     "strokes": pen.strokes, "down_mm": pen.down_mm,
                     "seconds": pen.seconds(plot.stats.speed),
                     "preview": "data:image/png;base64," + base64.b64encode(png).decode()})
    return {"lines": plot.stats.lines(), "down_mm": plot.stats.down_mm,
            "seconds": plot.stats.seconds, "travel": travel, "pens": pens}
