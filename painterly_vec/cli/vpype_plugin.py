"""``vpype painterly``: paint a photograph and hand vpype its plotter layers, no SVG between.

Registered through the ``vpype.plugins`` entry point (``pip install "painterly-vec[vpype]"``)::

    vpype painterly photo.jpg --size 200mm --pens 4 linemerge linesort write out.svg
    vpype painterly photo.jpg --size 200mm --pens 4 gwrite --profile painterly out.gcode

One vpype layer per pen (or per brush without ``--pens``), numbered as in our plot SVG, with
the pen's colour, width and name as the layer's ``vp_color``, ``vp_pen_width`` and
``vp_name``; the page is the painting's printed size. Brush layers, whose strokes keep their
own colours, get their strokes' mean colour.

Loading the plugin adds the G-code profiles of ``gcode.toml`` beside this module to vpype's
configuration (as vpype-gcode adds its own), so that ``gwrite --profile painterly`` works;
a profile of that name already configured (``~/.vpype.toml``) is kept.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
import vpype as vp
import vpype_cli

from ..errors import InputError, OptionError
from ..export.option_table import Option
from ..export.option_table import options as table_options
from .common import error_text
from .progress import Reporter

GCODE_PROFILES = Path(__file__).with_name("gcode.toml")


def add_gcode_profiles(path: Path = GCODE_PROFILES) -> None:
    """Add the gwrite profiles of ``path`` to vpype's configuration, but for those that it
    has already."""
    import tomllib

    profiles = tomllib.loads(path.read_text(encoding="utf-8")).get("gwrite", {})
    configured = vp.config_manager.config.setdefault("gwrite", {})
    for name, profile in profiles.items():
        configured.setdefault(name, profile)


add_gcode_profiles()


class _Table(click.ParamType):
    """An option of :mod:`~painterly_vec.export.option_table` whose text the table reads."""

    def __init__(self, option: Option) -> None:
        self.option = option
        self.name = option.label

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        if not isinstance(value, str):  # a default, already a value
            return value
        try:
            return self.option.value(value)
        except OptionError as error:
            self.fail(str(error), param, ctx)


class _OptionsAfterImage(click.Command):
    """A command whose options may follow its IMAGE, up to the next command of the pipeline.

    vpype parses a command's options only before its arguments (the rest of the line belongs
    to the next commands), so ``painterly photo.jpg --pens 4`` would hand ``--pens`` to vpype.
    Our own options after IMAGE are moved in front of it; the first other word ends them.
    """

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        flags: set[str] = set()
        valued: set[str] = set()
        for param in self.get_params(ctx):
            if isinstance(param, click.Option):
                names = param.opts + param.secondary_opts
                (flags if param.is_flag else valued).update(names)
        front: list[str] = []
        image: list[str] = []
        i = 0
        while i < len(args):
            token = args[i]
            if token in valued and i + 1 < len(args):
                front += args[i : i + 2]
                i += 2
            elif token in flags or token in valued or token.split("=", 1)[0] in valued:
                front.append(token)
                i += 1
            elif not image and not token.startswith("-"):
                image.append(token)
                i += 1
            else:
                break
        return super().parse_args(ctx, front + image + args[i:])


def _table_options(command: Any) -> Any:
    """The options of :mod:`~painterly_vec.export.option_table` as click options: all but
    ``--strokes`` (a budget paints several times) and ``--width``, ``--height`` and ``--dpi``
    (vpype sets its own page)."""
    for option in reversed(table_options(leave_out=("strokes", "width", "height", "dpi"))):
        text = option.help[0].upper() + option.help[1:] + "."
        names = [option.short, option.flag] if option.short else [option.flag]
        if option.kind == "flag":
            made = click.option(*names, is_flag=True, help=text)
        elif option.kind == "toggle":
            made = click.option(f"{option.flag}/--no-{option.flag[2:]}", default=None,
                                help=text)
        elif option.kind == "repeat":
            made = click.option(*names, multiple=True, metavar=option.metavar, help=text)
        else:
            made = click.option(*names, metavar=option.metavar, help=text,
                                type=_Table(option), default=option.default)
        command = made(command)
    return command


@click.command(cls=_OptionsAfterImage)
@click.argument("image", type=click.Path(path_type=Path))
@_table_options
@vpype_cli.global_processor
def painterly(document: vp.Document, image: Path, **given: Any) -> vp.Document:
    """Paint IMAGE with curved brush strokes (Hertzmann 1998), a layer per pen or brush."""
    from ..algorithm.settings import PaintSettings
    from ..export.vpype_document import painterly_document

    paint = {option.name: given.pop(option.name) for option in table_options("paint")
             if option.name in given}
    reporter = Reporter(name="painterly")
    try:
        settings = PaintSettings.parse(paint.pop("style"), paint.pop("set"), **paint)
        progress = reporter.count("painting", "layers", len(settings.style.radii))
        with reporter.steps(after=progress) as steps:
            painted = painterly_document(
                image, settings, on_note=lambda text: reporter.note(f"painterly: note: {text}"),
                on_layer=lambda number, layer, reference: progress.update(
                    number, f"brush {layer.radius:g}px: {len(layer)} strokes"),
                on_step=steps, **given)
    except OptionError as error:
        raise click.UsageError(error_text(error)) from None
    except InputError as error:
        raise click.ClickException(error_text(error)) from None
    except OSError as error:
        raise click.ClickException(f"{image}: {error.strerror or error}") from None
    document.extend(painted)
    return document


painterly.help_group = "Plugins"  # type: ignore[attr-defined]  # vpype reads it, click has none
