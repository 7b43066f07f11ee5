"""The painterly-vec command: argument parsing and calls into the library, nothing more."""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from .cli_common import (
    PROG,
    Parser,
    UsageError,
    add_style_options,
    check_folder,
    check_output,
    resolve_style,
)
from .cli_video import add_video_parser, cmd_video
from .errors import InputError, OptionError, PainterlyError
from .images import EXAMPLES


def _build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog=PROG, description="Paint photographs as layered, curved brush strokes "
                     "in resolution-independent SVG.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                     parser_class=Parser)

    paint = commands.add_parser("paint", help="paint an image into an SVG")
    paint.add_argument("input", nargs="?", type=Path, help="the photograph to paint")
    paint.add_argument("--example", metavar="NAME", choices=EXAMPLES,
                       help="paint a photograph bundled with scikit-image instead "
                            f"({', '.join(EXAMPLES)})")
    paint.add_argument("-o", "--output", required=True,
                       help="the SVG file to write, or - for standard output")
    add_style_options(paint)
    paint.add_argument("--png", type=Path, metavar="FILE", help="also write a PNG preview")
    paint.add_argument("--pdf", type=Path, metavar="FILE",
                       help="also write a PDF of the SVG's printed size")
    paint.add_argument("--json", type=Path, metavar="FILE",
                       help="also write the strokes as data (render turns it into any output)")
    paint.add_argument("--layers-dir", type=Path, metavar="DIR",
                       help="write a PNG of the painting after each layer into DIR")
    paint.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    _add_print_options(paint)
    _add_max_pixels(paint)
    plot = paint.add_argument_group("pen plotters")
    plot.add_argument("--pens", metavar="N|FILE",
                      help="one layer per pen: N pen colours found in the strokes, or a TOML "
                           "file of [[pen]] tables (name, color, width)")
    plot.add_argument("--plot-order", action="store_true",
                      help="order each layer's strokes to shorten pen-up travel")
    plot.add_argument("--fill-pen", metavar="WIDTH",
                      help="draw each stroke as parallel passes of a pen this wide (e.g. 0.5mm)")

    render = commands.add_parser("render", help="convert a painting's .svg or .json to "
                                 ".png, .pdf or .svg")
    render.add_argument("input", type=Path, help="an SVG or stroke data (.json) we wrote")
    render.add_argument("-o", "--output", required=True, type=Path,
                        help="the .png, .pdf or .svg file to write")
    _add_print_options(render)
    _add_max_pixels(render)

    commands.add_parser("styles", help="list the built-in styles")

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
    add_video_parser(commands)
    return parser


def _add_print_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("printed size")
    group.add_argument("--size", metavar="LENGTH",
                       help="print the longer side this long, e.g. 200mm or 8in")
    group.add_argument("--width", metavar="LENGTH",
                       help="print this wide (alone, keeps the aspect; with --height, the page)")
    group.add_argument("--height", metavar="LENGTH",
                       help="print this high (alone, keeps the aspect)")
    group.add_argument("--dpi", type=float, metavar="N",
                       help="dots per printed inch: the PNG's resolution; alone, it also sets "
                            "the printed size (a source pixel per dot)")


def _add_max_pixels(parser: argparse.ArgumentParser) -> None:
    from .limits import DEFAULT_MAX_PIXELS, parse_max_pixels

    def max_pixels(text: str) -> int:
        try:
            return parse_max_pixels(text)
        except OptionError as error:  # argparse names the option and exits with 2
            raise argparse.ArgumentTypeError(str(error)) from None

    parser.add_argument("--max-pixels", type=max_pixels, default=DEFAULT_MAX_PIXELS,
                        metavar="N", help="refuse to decode or draw images of more pixels "
                        f"than N (default {DEFAULT_MAX_PIXELS:,})")


def _version() -> str:
    from . import __version__

    return __version__


def _read_input(args: argparse.Namespace):
    """The image to paint (8-bit RGB) and the name the summary gives it."""
    from .images import convert_to_rgb8, example_image, read_image

    if args.input is None:
        return example_image(args.example), args.example
    stored = read_image(args.input, args.max_pixels)
    try:
        image, note = convert_to_rgb8(stored)
    except InputError as error:
        raise InputError(f"input {str(args.input)!r}: {error}") from None
    from .limits import image_is_animated

    if image_is_animated(args.input):
        frames = "animated (or of several pages): painting its first frame"
        note = f"{note}; {frames}" if note else frames
    if note and not args.quiet:
        print(f"{PROG}: note: {args.input} is {note}", file=sys.stderr)
    return image, args.input.name


class _LayerReport:
    """After each layer: progress on a terminal, and the painting so far as a PNG if asked."""

    def __init__(self, image_shape, style, total: int, show: bool, folder: Path | None):
        self.total, self.show, self.folder = total, show, folder
        self.canvas = None
        if folder is not None:
            from .raster import CairoCanvas

            # One anti-aliased canvas, drawn on as the layers come, like the final render.
            self.canvas = CairoCanvas(image_shape[1], image_shape[0], background=style.canvas)

    def __call__(self, number: int, layer, reference) -> None:
        if self.show:
            sys.stderr.write(f"\rlayer {number}/{self.total}, brush {layer.radius:g}px: "
                             f"{len(layer)} strokes   ")
            sys.stderr.flush()
        if self.canvas is not None:
            from .io import write_bytes_atomic

            self.canvas.draw_layer(layer)
            self.folder.mkdir(exist_ok=True)
            write_bytes_atomic(self.folder / f"layer_{number}.png",
                               encode_png(self.canvas.to_rgb()))

    def done(self) -> None:
        if self.show:
            sys.stderr.write("\r\033[K")


def _cmd_paint(args: argparse.Namespace) -> int:
    from .export import Export
    from .painter import paint

    if (args.input is None) == (args.example is None):
        raise UsageError("give an INPUT image or --example NAME (one of them)")
    if args.output == "-":
        _stdout()  # before the work, not after it
    style = resolve_style(args.style, args.set)
    inputs = [args.input] if args.input is not None else []
    outputs = {
        "svg": None if args.output == "-" else check_output(Path(args.output), ".svg", "-o",
                                                             inputs),
        "png": args.png and check_output(args.png, ".png", "--png", inputs),
        "pdf": args.pdf and check_output(args.pdf, ".pdf", "--pdf", inputs),
        "json": args.json and check_output(args.json, ".json", "--json", inputs),
    }
    if args.layers_dir is not None:
        check_folder(args.layers_dir, "--layers-dir")
        for n in range(1, len(style.radii) + 1):
            preview = args.layers_dir / f"layer_{n}.png"
            if any(preview.resolve() == source.resolve() for source in inputs):
                raise UsageError(f"--layers-dir would write {str(preview)!r}, the input")

    image, name = _read_input(args)
    export = Export.from_options(image.shape[1], image.shape[0], size=args.size,
                                 width=args.width, height=args.height, dpi=args.dpi,
                                 pens=args.pens, plot_order=args.plot_order,
                                 fill_pen=args.fill_pen, seed=args.seed,
                                 max_pixels=args.max_pixels)
    if outputs["png"]:
        export.png_scale(image.shape[1], image.shape[0])  # before painting, not after
    export.check_fill(image.shape[1], image.shape[0], style.radii)
    report = _LayerReport(image.shape, style, len(style.radii),
                          show=not args.quiet and sys.stderr.isatty(), folder=args.layers_dir)
    started = time.perf_counter()
    painting = paint(image, style, seed=args.seed, on_layer=report)
    elapsed = time.perf_counter() - started
    report.done()

    svg, travel = export.write(painting, **outputs)
    if outputs["svg"] is None:
        _stdout().write(svg)
        sys.stdout.flush()
    if not args.quiet:
        _print_summary(name, style, painting, elapsed, outputs, travel)
    return 0


def _print_summary(name, style, painting, elapsed, outputs, travel) -> None:
    counts = " + ".join(str(len(layer)) for layer in painting.layers)
    written = ", ".join(str(p) for p in outputs.values() if p) or "stdout"
    print(f"{PROG}: painted {name} ({style.name}): {len(painting.layers)} layers, "
          f"{counts} = {painting.stroke_count} strokes in {elapsed:.2f} s -> {written}",
          file=sys.stderr)
    if travel is not None:
        cut = travel.before / travel.after if travel.after else float("inf")
        print(f"{PROG}: pen-up travel {_distance(travel.before)} as painted -> "
              f"{_distance(travel.after)} in plot order ({cut:.1f}x shorter)", file=sys.stderr)


def _distance(mm: float) -> str:
    return f"{mm / 1000:.1f} m" if mm >= 999.5 else f"{mm:.0f} mm"


def encode_png(rgb) -> bytes:
    """PNG bytes of an H x W x 3 RGB uint8 image."""
    from .images import encode_png as encode

    return encode(rgb)


def _stdout():
    """Standard output, or a usage error when it is closed (Python then sets it to None)."""
    if sys.stdout is None:
        raise UsageError("standard output is closed, so the output cannot be written there")
    return sys.stdout


def _cmd_render(args: argparse.Namespace) -> int:
    from .export import render_file

    if args.output.suffix.lower() not in (".svg", ".png", ".pdf"):
        raise UsageError(f"-o {str(args.output)!r} must end in .svg, .png or .pdf")
    target = check_output(args.output, args.output.suffix.lower(), "-o", [args.input])
    render_file(args.input, target, size=args.size, width=args.width, height=args.height,
                dpi=args.dpi, max_pixels=args.max_pixels)
    return 0


def _cmd_styles(args: argparse.Namespace) -> int:
    from .style import builtin_style_names, load_style

    names = builtin_style_names()
    width = max(len(n) for n in names)
    for name in names:
        style = load_style(name)
        print(f"{name:<{width}}  {style.description}")
    return 0


def _cmd_style_show(args: argparse.Namespace) -> int:
    _stdout().write(resolve_style(args.style, args.set).to_toml())
    return 0


def _cmd_interpolate(args: argparse.Namespace) -> int:
    from .io import write_text_atomic
    from .style import interpolate, load_style

    text = interpolate(load_style(args.first), load_style(args.second), args.t).to_toml()
    if args.output == "-":
        _stdout().write(text)
    else:
        styles = [Path(name) for name in (args.first, args.second) if Path(name).is_file()]
        write_text_atomic(check_output(Path(args.output), ".toml", "-o", styles), text)
    return 0


_COMMANDS = {"paint": _cmd_paint, "styles": _cmd_styles, "style": _cmd_style_show,
             "interpolate": _cmd_interpolate, "render": _cmd_render, "video": cmd_video}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 done, 1 failed, 2 usage error)."""
    try:
        args = _build_parser().parse_args(argv)
        return _COMMANDS[args.command](args)
    except OptionError as error:  # usage, style and other option errors
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    except PainterlyError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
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
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted; finished outputs were kept", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
