"""The painterly-vec command: argument parsing and calls into the library, nothing more."""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path

from ..errors import OptionError, PainterlyError
from ..style import resolve_style
from .batch import add_batch_parser, cmd_batch
from .common import (
    PROG,
    Parser,
    UsageError,
    check_output,
    error_text,
    stdout,
)
from .paint import add_paint_parser, add_render_parser, cmd_paint, cmd_render
from .studio import add_studio_parser, cmd_studio
from .video import add_video_parser, cmd_video


def _build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog=PROG, description="Paint photographs as layered, curved brush strokes "
                     "in resolution-independent SVG.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                     parser_class=Parser)

    add_paint_parser(commands)
    add_render_parser(commands)
    commands.add_parser("styles", help="list the built-in styles")

    pens = commands.add_parser("pens", help="list the built-in pen sets, or show one")
    pens_commands = pens.add_subparsers(dest="pens_command", metavar="ACTION",
                                        parser_class=Parser)
    pens_show = pens_commands.add_parser("show", help="print a pen set as its pen file")
    pens_show.add_argument("set", metavar="NAME", help="a built-in pen set")

    style = commands.add_parser("style", help="show a style's parameters")
    style_commands = style.add_subparsers(dest="style_command", required=True, metavar="ACTION",
                                          parser_class=Parser)
    show = style_commands.add_parser("show", help="print a style as TOML")
    show.add_argument("style", help="a built-in style name or a .toml file")
    show.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                      help="override a parameter (repeatable)")

    mix = commands.add_parser("interpolate", help="a style between two others (Figure 7)")
    mix.add_argument("first", help="the style at t = 0")
    mix.add_argument("second", help="the style at t = 1")
    mix.add_argument("--t", type=float, default=0.5, help="where between them (default 0.5)")
    mix.add_argument("-o", "--output", default="-", help="the TOML file to write (default: -)")
    mix.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    add_batch_parser(commands)
    add_video_parser(commands)
    add_studio_parser(commands)
    return parser


def _version() -> str:
    from .. import __version__

    return __version__

def _cmd_styles(args: argparse.Namespace) -> int:
    from ..style import builtin_style_names, load_style

    _print_listing({name: load_style(name).description for name in builtin_style_names()})
    return 0


def _cmd_pens(args: argparse.Namespace) -> int:
    from ..plot.pen_sets import builtin_pen_set_names, load_pen_set, pen_set_text

    if args.pens_command == "show":
        stdout().write(pen_set_text(args.set))
        return 0
    _print_listing({name: load_pen_set(name).description for name in builtin_pen_set_names()})
    return 0


def _print_listing(descriptions: dict[str, str]) -> None:
    """One line each: a name, padded to the longest, and its description."""
    width = max(len(name) for name in descriptions)
    for name, description in descriptions.items():
        print(f"{name:<{width}}  {description}")


def _cmd_style_show(args: argparse.Namespace) -> int:
    stdout().write(resolve_style(args.style, args.set).to_toml())
    return 0


def _cmd_interpolate(args: argparse.Namespace) -> int:
    from ..base.files import write_text_atomic
    from ..style import interpolate, load_style

    text = interpolate(load_style(args.first), load_style(args.second), args.t).to_toml()
    if args.output == "-":
        stdout().write(text)
    else:
        styles = [Path(name) for name in (args.first, args.second) if Path(name).is_file()]
        target = check_output(Path(args.output), ".toml", "-o", styles)
        write_text_atomic(target, text)
        if not args.quiet:
            print(f"{PROG}: wrote the style at t = {args.t:g} between {args.first} and "
                  f"{args.second} -> {target}", file=sys.stderr)
    return 0


_COMMANDS = {"paint": cmd_paint, "styles": _cmd_styles, "style": _cmd_style_show,
             "pens": _cmd_pens,
             "interpolate": _cmd_interpolate, "render": cmd_render, "batch": cmd_batch,
             "video": cmd_video, "studio": cmd_studio}


def _stop_on_sigterm() -> None:
    """SIGTERM stops a run as Ctrl-C does: finished outputs kept, temporary files removed."""
    def stop(signum, frame):
        raise KeyboardInterrupt

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, stop)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 done, 1 failed, 2 usage error)."""
    _stop_on_sigterm()
    started = time.perf_counter()  # the summary gives the whole run's time
    try:
        args, extras = _build_parser().parse_known_args(argv)
        args.started = started
        if extras:  # argparse would point to the main --help, not the command's
            command = " ".join(filter(None, (args.command, getattr(args, "style_command", None),
                                             getattr(args, "pens_command", None))))
            raise UsageError(f"unrecognized arguments: {' '.join(extras)} "
                             f"(see {PROG} {command} --help)")
        return _COMMANDS[args.command](args)
    except OptionError as error:  # usage, style and other option errors
        print(f"{PROG}: error: {error_text(error)}", file=sys.stderr)
        return 2
    except PainterlyError as error:
        print(f"{PROG}: error: {error_text(error)}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # the reader of -o - went away: not worth a message
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except RecursionError:  # a reader that recursed into a file nested too deeply
        print(f"{PROG}: error: an input is nested too deeply to read", file=sys.stderr)
        return 1
    except MemoryError:
        print(f"{PROG}: error: out of memory; try a smaller image", file=sys.stderr)
        return 1
    except OSError as error:
        where = f" {error.filename!r}" if error.filename else ""
        print(f"{PROG}: error:{where} {error.strerror or error}", file=sys.stderr)
        return 1
    except SystemExit as done:  # --help and --version
        return done.code if isinstance(done.code, int) else 0
    except KeyboardInterrupt as stop:
        print(f"{PROG}: {str(stop) or 'interrupted; finished outputs were kept'}", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
