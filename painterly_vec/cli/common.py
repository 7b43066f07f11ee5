"""What the command's subcommands share: errors, the parser, style options, output checks."""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from ..base.files import creation_error, real_path
from ..base.text import printable
from ..errors import OptionError, PainterlyError
from ..export.option_table import FLAGS as OUTPUT_FLAGS

if TYPE_CHECKING:
    from ..algorithm.settings import PaintSettings
    from ..export.options import OutputOptions

PROG = "painterly-vec"

# The flag of each setting a library message may name (errors.Setting): a library error is
# shown with these in place of the settings' own names.
FLAGS = {
    **OUTPUT_FLAGS, "pen_previews": "--pen-previews",
    "max_pixels": "--max-pixels", "max_points": "--max-points",
    "overrides": "--set", "override": "--set", "output": "-o",
    "coherence": "--coherence", "keyframe_every": "--keyframe-every", "start": "--start",
    "segment": "--segment", "resume": "--resume", "frames": "--frames",
    "workers": "--workers", "svg_dir": "--svg-dir", "png_dir": "--png-dir", "t": "--t",
    "strokes": "--strokes", "work_size": "--work-size", "scheduler": "--scheduler",
    "timelapse_seconds": "--timelapse-seconds", "timelapse_hold": "--timelapse-hold",
    "timelapse_size": "--timelapse-size",
    "emphasis": "--emphasis", "style": "--style", "seed": "--seed",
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


def add_style_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-s", "--style", default="impressionist",
                        help="a built-in style name or a .toml file (default: impressionist)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a style parameter, e.g. --set threshold=50 (repeatable)")
    parser.add_argument("--seed", type=_seed, default=0,
                        help="the random seed for stroke order and jitter (default 0)")


def _add_table_options(group, table_group: str) -> None:
    """The options of one group of :mod:`~painterly_vec.export.option_table`, as argparse
    options under their own names."""
    from ..export.option_table import options

    for option in options(table_group):
        if option.kind == "flag":
            group.add_argument(option.flag, action="store_true", help=option.help)
        elif option.kind == "toggle":
            group.add_argument(option.flag, action=argparse.BooleanOptionalAction, default=None,
                               help=option.help)
        else:
            group.add_argument(option.flag, metavar=option.metavar, help=option.help,
                               type=float if option.kind == "number" else None)


def add_print_options(parser: argparse.ArgumentParser) -> None:
    _add_table_options(parser.add_argument_group("printed size"), "print")


def add_plot_options(parser: argparse.ArgumentParser, *, previews: bool = False) -> None:
    plot = parser.add_argument_group("pen plotters")
    _add_table_options(plot, "plot")
    if previews:
        plot.add_argument("--pen-previews", type=Path, metavar="DIR",
                          help="write one PNG per pen into DIR: what that pen draws")


def paint_settings(args: argparse.Namespace) -> PaintSettings:
    """How a command's photo or frames are painted (``--style``, ``--set``, ``--seed``,
    ``--work-size``, and ``--emphasis`` and ``--strokes`` where it has them), read once."""
    from ..algorithm.settings import PaintSettings
    from ..style import resolve_style

    return PaintSettings(resolve_style(args.style, args.set), args.seed, args.work_size,
                         getattr(args, "emphasis", None), getattr(args, "strokes", None))


def output_options(args: argparse.Namespace) -> OutputOptions:
    """The print and plot options of a command line (see :func:`add_print_options`,
    :func:`add_plot_options` and :func:`add_max_pixels`), read and checked once: each flag's
    value goes to the keyword of ``OutputOptions.parse`` of its name."""
    import inspect

    from ..export.options import OutputOptions

    # Every command that calls this has all of parse's flags, under parse's names.
    keywords = inspect.signature(OutputOptions.parse).parameters
    return OutputOptions.parse(**{key: getattr(args, key) for key in keywords})


def add_refill_options(plot) -> None:
    """Refills and AxiDraw layer names: the plot options of brushes and paint."""
    plot.add_argument("--refill", metavar="LENGTH",
                      help="cut each pen's plot into runs of at most this much pen-down, "
                           "e.g. 300mm (a stroke is never cut)")
    plot.add_argument("--well", metavar="X,Y",
                      help="with --refill: dip at a paint well here (mm from the painting's "
                           "top-left corner) before each run; without, each run is a layer")
    plot.add_argument("--axidraw", action="store_true",
                      help="name layers in AxiDraw's syntax: a pause (!) before each pen "
                           "change or refill, +S from --speed, +H from --pen-height")
    plot.add_argument("--pen-height", type=float, metavar="PERCENT",
                      help="with --axidraw: the pen-down height, 0 to 100 (AxiDraw's +H)")


def work_size_value(text: str) -> int | None:
    """``--work-size``'s value: a number of pixels (checked as the library checks it) or
    ``full`` (None); ValueError with the sentence to show otherwise."""
    from ..algorithm.worksize import MIN_WORK_SIZE, check_work_size

    if text.strip().lower() == "full":
        return None
    try:
        value = int(text)
        check_work_size(value)
    except (ValueError, OptionError):
        raise ValueError(f"{text!r} is not a number of pixels of at least {MIN_WORK_SIZE}, "
                         "nor full") from None
    return value


def add_work_size(parser: argparse.ArgumentParser) -> None:
    from ..algorithm.worksize import WORK_SIZE

    def work_size(text: str) -> int | None:
        try:
            return work_size_value(text)
        except ValueError as error:  # argparse names the option and exits with 2
            raise argparse.ArgumentTypeError(str(error)) from None

    parser.add_argument("--work-size", type=work_size, default=WORK_SIZE, metavar="PX|full",
                        help="paint an image (or frame) whose longer side is larger as if "
                             "scaled to PX pixels, the strokes in its own coordinates; full "
                             f"paints every pixel (default {WORK_SIZE})")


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


def duration(seconds: float) -> str:
    """h:mm:ss of a number of seconds."""
    seconds = round(seconds)
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


def _seed(text: str) -> int:
    from ..base.seeding import parse_seed

    try:
        return parse_seed(text)
    except OptionError as error:  # argparse names the option and exits with 2
        raise argparse.ArgumentTypeError(str(error)) from None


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
