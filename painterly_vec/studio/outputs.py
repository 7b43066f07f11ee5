"""A studio painting's downloads and plot estimate, made by the library's export as the
``paint`` command makes them, so that a download holds the bytes the command would write."""

from __future__ import annotations

import base64
from collections.abc import Mapping

from ..errors import OptionError, Setting
from ..export.options import OutputOptions
from ..export.outputs import Export, Plot
from ..formats.images import encode_png
from ..plot.pen_sets import builtin_pen_set_names
from ..plot.render import render_plot
from .jobs import Done, Held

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
    """The export that ``paint``'s options make: ``--size`` always, the plot's options
    (``--pens N`` or a pen file's pens, held in ``pen_files`` under the id ``pen_file``,
    ``--plot-order``, ``--fill-pen``, ``--visible-only``, ``--speed``) if ``plot``. Empty
    values are options not given."""
    def text(key: str) -> str | None:
        value = query.get(key, "").strip()
        return value or None

    painting = done.painting
    options: dict = {"size": text("size"), "max_pixels": done.max_pixels}
    if plot:
        count = text("pens")
        if count is not None and not (count.isdigit() or _builtin_set(count)):
            raise OptionError(Setting("pens", repr(count)), " must be a number of pens (1 or "
                              "more) or a built-in pen set, NAME or NAME:K")
        pens: str | tuple | None = count
        if text("pen_file") is not None:
            pens = None if pen_files is None else pen_files.get(query["pen_file"])
            if pens is None:
                raise OptionError("that pen file is no longer held; load it again")
        visible = text("visible_only")
        speed = text("speed")
        try:
            options["speed"] = None if speed is None else float(speed)
        except ValueError:
            raise OptionError(Setting("speed", repr(speed)),
                              " must be a number of mm/s") from None
        if pens is None and text("fill_pen") is None:
            options["speed"] = None  # the page keeps a speed for when pens are chosen
        options |= {"pens": pens, "plot_order": query.get("plot_order") == "on",
                    "fill_pen": text("fill_pen"),
                    "visible_only": None if visible in (None, "auto") else visible == "on"}
    return Export.prepare(OutputOptions.parse(**options), painting.width, painting.height,
                          seed=done.settings.paint.seed,
                          radii=done.settings.paint.style.radii)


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
