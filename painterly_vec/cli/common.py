"""What the command's subcommands share: errors, the parser, style options, output checks."""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from ..base.files import creation_error, real_path
from ..base.text import printable
from ..errors import OptionError, PainterlyError
from ..export.option_table import FLAGS as TABLE_FLAGS
from ..export.option_table import Option
from ..export.option_table import options as table_options

if TYPE_CHECKING:
    from ..algorithm.settings import PaintSettings
    from ..export.options import OutputOptions

PROG = "painterly-vec"

# The flag of each setting a library message may name (errors.Setting): a library error is
# shown with these in place of the settings' own names.
FLAGS = {
    **TABLE_FLAGS, "pen_previews": "--pen-previews",
    "max_pixels": "--max-pixels", "max_points": "--max-points",
    "overrides": "--set", "override": "--set", "output": "-o",
    "coherence": "--coherence", "keyframe_every": "--keyframe-every", "start": "--start",
    "segment": "--segment", "resume": "--resume", "frames": "--frames",
    "workers": "--workers", "svg_dir": "--svg-dir", "png_dir": "--png-dir", "t": "--t",
    "scheduler": "--scheduler",
    "timelapse_seconds": "--timelapse-seconds", "timelapse_hold": "--timelapse-hold",
    "timelapse_size": "--timelapse-size",
    "codec": "--codec", "crf": "--crf", "preset": "--preset",
}


def error_text(error: BaseException) -> str:
    """An error's one-line message as the command line shows it: a library error's settings
    as flags (``dpi = 0`` as ``--dpi 0``), and whatever it quotes from a file or the command
    line with its control characters shown escaped."""
    return printable(error.text(FLAGS) if isinstance(error, PainterlyError) else str(error))


class UsageError(OptionError):
    """A command line that cannot be carried out as given (exit code 2)."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2, as argparse does
        # argparse takes a value that starts with "-" (as "-3mm") for an option. Its own
        # text, read here, is no library error (those name their settings as parts).
        missing = re.fullmatch(r"argument (--[\w-]+)(?:/\S+)?: expected one argument", message)
        if missing:
            message += f" (a value that starts with '-' is written {missing.group(1)}=VALUE)"
        raise UsageError(f"{message} (see {self.prog} --help)")


def _reader(option: Option) -> Callable[[str], Any]:
    """The option's reading of its text, for argparse: its error names no option (argparse
    puts the option's flag in front) and exits with 2."""
    def read(text: str) -> Any:
        try:
            return option.value(text)
        except OptionError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return read


def add_table_options(parser, group: str, *, leave_out: tuple[str, ...] = (),
                      only: tuple[str, ...] | None = None,
                      helps: Mapping[str, str] | None = None,
                      metavars: Mapping[str, str] | None = None) -> None:
    """The options of one group of :mod:`~painterly_vec.export.option_table` (but those left
    out; or ``only`` those named), as argparse options under their own names; ``helps`` and
    ``metavars`` replace an option's where a command reads it its own way (batch's
    ``--emphasis`` takes a folder)."""
    for option in table_options(group, leave_out=leave_out):
        if only is not None and option.name not in only:
            continue
        names = [option.short, option.flag] if option.short else [option.flag]
        text = (helps or {}).get(option.name, option.help).replace("%", "%%")
        metavar = (metavars or {}).get(option.name, option.metavar)
        if option.kind == "flag":
            parser.add_argument(*names, action="store_true", help=text)
        elif option.kind == "toggle":
            parser.add_argument(*names, action=argparse.BooleanOptionalAction, default=None,
                                help=text)
        elif option.kind == "repeat":
            parser.add_argument(*names, action="append", default=[], metavar=metavar,
                                help=text)
        else:
            parser.add_argument(*names, type=_reader(option), default=option.default,
                                metavar=metavar, help=text)


def add_paint_options(parser: argparse.ArgumentParser, *, leave_out: tuple[str, ...] = (),
                      only: tuple[str, ...] | None = None,
                      helps: Mapping[str, str] | None = None,
                      metavars: Mapping[str, str] | None = None) -> None:
    """How the photo is painted: ``--style``, ``--set``, ``--seed``, ``--work-size``,
    ``--emphasis`` and ``--strokes`` (but those left out, or only those named)."""
    add_table_options(parser, "paint", leave_out=leave_out, only=only, helps=helps,
                      metavars=metavars)


def add_print_options(parser: argparse.ArgumentParser) -> None:
    add_table_options(parser.add_argument_group("printed size"), "print")


def add_plot_options(parser: argparse.ArgumentParser, *, previews: bool = False) -> None:
    plot = parser.add_argument_group("pen plotters")
    add_table_options(plot, "plot")
    if previews:
        plot.add_argument("--pen-previews", type=Path, metavar="DIR",
                          help="write one PNG per pen into DIR: what that pen draws")


def paint_settings(args: argparse.Namespace) -> PaintSettings:
    """How a command's photo or frames are painted (its options of the table's paint group),
    read once."""
    from ..algorithm.settings import PaintSettings

    given = {option.name: getattr(args, option.name) for option in table_options("paint")
             if hasattr(args, option.name)}
    return PaintSettings.parse(given.pop("style"), given.pop("set"), **given)


def output_options(args: argparse.Namespace) -> OutputOptions:
    """The print and plot options of a command line (see :func:`add_print_options`,
    :func:`add_plot_options` and :func:`add_max_pixels`), read and checked once: each flag's
    value goes to the keyword of ``OutputOptions.parse`` of its name."""
    import inspect

    from ..export.options import OutputOptions

    # Every command that calls this has all of parse's flags, under parse's names.
    keywords = inspect.signature(OutputOptions.parse).parameters
    return OutputOptions.parse(**{key: getattr(args, key) for key in keywords})


def add_max_points(parser: argparse.ArgumentParser) -> None:
    from ..base.limits import DEFAULT_MAX_POINTS

    def max_points(text: str) -> int:
        cleaned = text.strip().replace("_", "").replace(",", "")
        if not (cleaned.isascii() and cleaned.isdigit() and int(cleaned) >= 1):
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of points, "
                                             "1 or more")
        return int(cleaned)

    parser.add_argument("--max-points", type=max_points, default=DEFAULT_MAX_POINTS,
                        metavar="N", help="refuse stroke data of more points than N "
                        f"(default {DEFAULT_MAX_POINTS:,})")


def add_max_pixels(parser: argparse.ArgumentParser) -> None:
    from ..base.limits import DEFAULT_MAX_PIXELS, parse_max_pixels

    def max_pixels(text: str) -> int:
        try:
            return parse_max_pixels(text)
        except OptionError as error:  # argparse names the option and exits with 2
            raise argparse.ArgumentTypeError(str(error)) from None

    parser.add_argument("--max-pixels", type=max_pixels, default=DEFAULT_MAX_PIXELS,
                        metavar="N", help="refuse to decode or draw images of more pixels "
                        f"than N (default {DEFAULT_MAX_PIXELS:,})")


def add_engine_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("where the work runs")
    engine = group.add_mutually_exclusive_group()
    engine.add_argument("--workers", type=int, metavar="N",
                        help="local worker processes (default: every core; 1: this process)")
    engine.add_argument("--scheduler", metavar="ADDRESS",
                        help="a running Dask scheduler, e.g. tcp://10.0.0.5:8786 "
                             '(needs pip install "painterly-vec[dask]")')


def quiet_dask_logs() -> None:
    """Silence Dask's own log lines in the client (a lost scheduler's reconnect tracebacks):
    the command reports what went wrong in one line of its own."""
    import logging

    try:
        import distributed  # noqa: F401  (its import sets the levels this replaces)
    except ImportError:  # the engine says how to install it
        return
    for name, logger in list(logging.root.manager.loggerDict.items()):
        if name.split(".")[0] in ("distributed", "tornado") and isinstance(logger,
                                                                           logging.Logger):
            logger.setLevel(logging.CRITICAL + 1)


def _check_parent(path: Path, option: str) -> None:
    parent = path.parent
    if parent.is_dir():
        return
    what = "is a file, not a folder" if parent.exists() else "does not exist"
    raise UsageError(f"{option} {str(path)!r}: folder {str(parent)!r} {what}")


def check_output(path: Path, suffix: str, option: str, inputs: Sequence[Path]) -> Path:
    """An output file with the right suffix, in a writable folder, that is none of the inputs."""
    if path.suffix.lower() != suffix:
        raise UsageError(f"{option} {str(path)!r} must end in {suffix}")
    _check_parent(path, option)
    if path.is_dir():
        raise UsageError(f"{option} {str(path)!r} is a folder")
    if not os.access(path.parent, os.W_OK | os.X_OK) or creation_error(path.parent):
        raise UsageError(f"{option} {str(path)!r}: folder {str(path.parent)!r} is not writable")
    for source in inputs:
        if real_path(path) == real_path(source):
            raise UsageError(f"{option} {str(path)!r} is the input; refusing to overwrite it")
    return path


def check_folder(path: Path, option: str, inputs: Sequence[Path] = ()) -> Path:
    """An output folder that can be made or written, and holds none of the inputs."""
    if path.exists() and not path.is_dir():
        raise UsageError(f"{option} {str(path)!r} is a file, not a folder")
    _check_parent(path, option)
    writable = path if path.is_dir() else path.parent
    if not os.access(writable, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {str(path)!r}: folder {str(writable)!r} is not writable")
    for source in inputs:
        if real_path(path) == real_path(source):
            raise UsageError(f"{option} {str(path)!r} holds the input frames; "
                             "refusing to write into it")
    return path


def stdout():
    """Standard output, or a usage error when it is closed (Python then sets it to None)."""
    if sys.stdout is None:
        raise UsageError("standard output is closed, so the output cannot be written there")
    return sys.stdout
