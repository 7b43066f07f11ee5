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
from ..files import real_path
from ..images import EXAMPLES
from ..style import resolve_style
from .batch import add_batch_parser, cmd_batch
from .common import (
    PROG,
    Parser,
    UsageError,
    add_max_pixels,
    add_max_points,
    add_plot_options,
    add_print_options,
    add_style_options,
    add_work_size,
    check_folder,
    check_output,
    error_text,
    output_options,
)
from .emphasis import (
    add_emphasis_options,
    check_emphasis_options,
    emphasis_inputs,
    read_emphasis,
    write_emphasis,
)
from .studio import add_studio_parser, cmd_studio
from .timelapse import Watch, add_timelapse_options
from .video import add_video_parser, cmd_video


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
    add_print_options(paint)
    add_plot_options(paint, previews=True)
    add_work_size(paint)
    paint.add_argument("--strokes", type=int, metavar="N",
                       help="a stroke budget: paint about N strokes (within 10%%), choosing the "
                            "threshold (and, if it must, a smaller working size)")
    add_max_pixels(paint)
    add_timelapse_options(paint)
    add_emphasis_options(paint)

    render = commands.add_parser("render", help="turn a painting's .json into .svg, .png or "
                                 ".pdf, or its .svg into .png or .pdf")
    render.add_argument("input", type=Path, help="an SVG or stroke data (.json) we wrote")
    render.add_argument("-o", "--output", required=True, type=Path,
                        help="the .png, .pdf or .svg file to write")
    render.add_argument("--seed", type=int, default=0,
                        help="the seed of --pens N's colours, as given to paint (default 0)")
    render.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    add_print_options(render)
    add_plot_options(render, previews=True)
    add_max_pixels(render)
    add_max_points(render)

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
    add_batch_parser(commands)
    add_video_parser(commands)
    add_studio_parser(commands)
    return parser


def _version() -> str:
    from .. import __version__

    return __version__


def _read_input(args: argparse.Namespace):
    """The image to paint (8-bit RGB) and the name the summary gives it."""
    from ..images import decode_photo, example_image, read_image_bytes

    if args.input is None:
        return example_image(args.example), args.example
    # Read once: the frames are counted in these bytes, not in whatever the path is by then.
    data = read_image_bytes(args.input, args.max_pixels)
    image, note = decode_photo(data, str(args.input), args.max_pixels)
    if note and not args.quiet:
        print(f"{PROG}: note: {args.input} is {note}", file=sys.stderr)
    return image, args.input.name


class _LayerReport:
    """After each layer: progress on a terminal, and the painting so far as a PNG if asked."""

    def __init__(self, image_shape, style, total: int, show: bool, folder: Path | None):
        self.total, self.show, self.folder = total, show, folder
        self.canvas = None
        if folder is not None:
            from ..raster import CairoCanvas

            # One anti-aliased canvas, drawn on as the layers come, like the final render.
            self.canvas = CairoCanvas(image_shape[1], image_shape[0], background=style.canvas)

    def __call__(self, number: int, layer, reference) -> None:
        if self.show:
            sys.stderr.write(f"\rlayer {number}/{self.total}, brush {layer.radius:g}px: "
                             f"{len(layer)} strokes   ")
            sys.stderr.flush()
        if self.canvas is not None and self.folder is not None:
            from ..files import write_bytes_atomic
            from ..images import encode_png

            self.canvas.draw_layer(layer)
            self.folder.mkdir(exist_ok=True)
            write_bytes_atomic(self.folder / f"layer_{number}.png",
                               encode_png(self.canvas.to_rgb()))

    def replay(self, painting) -> None:
        """Report a painting made without reports (a budget's search paints many)."""
        for number, layer in enumerate(painting.layers, start=1):
            self(number, layer, None)

    def done(self) -> None:
        if self.show:
            sys.stderr.write("\r\033[K")


def _cmd_paint(args: argparse.Namespace) -> int:
    from ..export import Export, Plot, pen_preview_paths

    if (args.input is None) == (args.example is None):
        raise UsageError("give an INPUT image or --example NAME (one of them)")
    if args.output == "-":
        _stdout()  # before the work, not after it
    style = resolve_style(args.style, args.set)
    options = output_options(args)
    inputs = [args.input] if args.input is not None else []
    inputs += emphasis_inputs(args)
    outputs = _check_paint_outputs(args, style, inputs)
    image, name = _read_input(args)
    emphasis = read_emphasis(args, image)
    export = Export.prepare(options, image.shape[1], image.shape[0], seed=args.seed,
                            radii=style.radii, png=bool(outputs["png"]),
                            pen_previews=args.pen_previews is not None)
    watch = Watch.from_args(args, inputs, image.shape[1], image.shape[0],
                            [path for path in outputs.values() if path])
    report = _LayerReport(image.shape, style, len(style.radii),
                          show=not args.quiet and sys.stderr.isatty(), folder=args.layers_dir)
    painting, budget = _paint_or_budget(args, image, style, emphasis, report)
    report.done()

    drawing = export.build(painting)
    plot = drawing if isinstance(drawing, Plot) else None
    if args.pen_previews is not None and plot is not None:
        for preview in pen_preview_paths(args.pen_previews, plot.groups):
            if any(real_path(preview) == real_path(source) for source in inputs):
                raise UsageError(f"--pen-previews would write {str(preview)!r}, the input")
    with watch.written(painting, quiet=args.quiet):
        written = export.write(drawing, outputs, pen_previews=args.pen_previews)
    write_emphasis(args, emphasis)  # once the painting's outputs are in place
    if outputs["svg"] is None:
        _stdout().write(written["svg"].decode("utf-8"))
        sys.stdout.flush()
    if not args.quiet:
        scale = _scale_note(image.shape, args.work_size, budget)
        _print_summary(name, style, painting, time.perf_counter() - args.started, outputs,
                       plot and plot.travel, scale)
        _print_plot(plot)
    return 0


def _check_paint_outputs(args: argparse.Namespace, style, inputs: list[Path]) -> dict:
    """Before any work: every output ``paint`` writes is a writable file of its kind that is no
    input (and the emphasis map no other output); the outputs by kind (None: not asked)."""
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
            if any(real_path(preview) == real_path(source) for source in inputs):
                raise UsageError(f"--layers-dir would write {str(preview)!r}, the input")
    if args.pen_previews is not None:
        check_folder(args.pen_previews, "--pen-previews", inputs)
    check_emphasis_options(args, inputs, [path for path in (*outputs.values(), args.timelapse,
                                                            args.animated_svg) if path])
    return outputs


def _paint_or_budget(args: argparse.Namespace, image, style, emphasis, report):
    """The painting, and the budget it was held to (None without ``--strokes``)."""
    from ..painter import paint

    if args.strokes is None:
        return paint(image, style, seed=args.seed, work_size=args.work_size, on_layer=report,
                     emphasis=emphasis), None
    from ..budget import paint_to_budget

    painting, budget = paint_to_budget(image, style, args.strokes, seed=args.seed,
                                       work_size=args.work_size, emphasis=emphasis)
    report.replay(painting)
    return painting, budget


def _scale_note(shape, work_size, budget) -> str:
    """What the summary says of the size the photo was painted at and of a budget."""
    from ..worksize import work_shape

    height, width = shape[:2]
    notes = []
    if budget is not None:
        notes.append(f"budget: threshold {budget.threshold:.4g}")
        work_size = budget.work_size
    painted = work_shape(height, width, work_size)
    if painted is not None:
        notes.append(f"painted at a working size of {painted[1]} x {painted[0]}")
    return f" ({'; '.join(notes)})" if notes else ""


def _print_plot(plot) -> None:
    if plot is not None:
        for line in plot.stats.lines():
            print(f"{PROG}: {line}", file=sys.stderr)


def _print_summary(name, style, painting, elapsed, outputs, travel, scale="") -> None:
    counts = " + ".join(str(len(layer)) for layer in painting.layers)
    written = ", ".join(str(p) for p in outputs.values() if p) or "stdout"
    print(f"{PROG}: painted {name} ({style.name}): {len(painting.layers)} layers, "
          f"{counts} = {painting.stroke_count} strokes{scale} in {elapsed:.2f} s -> {written}",
          file=sys.stderr)
    _print_travel(travel)


def _print_travel(travel) -> None:
    if travel is not None:
        cut = travel.before / travel.after if travel.after else float("inf")
        print(f"{PROG}: pen-up travel {_distance(travel.before)} as painted -> "
              f"{_distance(travel.after)} in plot order ({cut:.1f}x shorter)", file=sys.stderr)


def _distance(mm: float) -> str:
    return f"{mm / 1000:.1f} m" if mm >= 999.5 else f"{mm:.0f} mm"


def _stdout():
    """Standard output, or a usage error when it is closed (Python then sets it to None)."""
    if sys.stdout is None:
        raise UsageError("standard output is closed, so the output cannot be written there")
    return sys.stdout


def _cmd_render(args: argparse.Namespace) -> int:
    from ..convert import render_file
    from ..export import Plot

    # render_file refuses an output of another kind; here only the folder and the input.
    target = check_output(args.output, args.output.suffix.lower(), "-o", [args.input])
    if args.pen_previews is not None:
        check_folder(args.pen_previews, "--pen-previews", [args.input])
    drawing = render_file(args.input, target, options=output_options(args), seed=args.seed,
                          pen_previews=args.pen_previews, max_points=args.max_points)
    if isinstance(drawing, Plot) and not args.quiet:
        _print_travel(drawing.travel)
        _print_plot(drawing)
    return 0


def _cmd_styles(args: argparse.Namespace) -> int:
    from ..style import builtin_style_names, load_style

    _print_listing({name: load_style(name).description for name in builtin_style_names()})
    return 0


def _cmd_pens(args: argparse.Namespace) -> int:
    from ..plot.pen_sets import builtin_pen_set_names, load_pen_set, pen_set_text

    if args.pens_command == "show":
        _stdout().write(pen_set_text(args.set))
        return 0
    _print_listing({name: load_pen_set(name).description for name in builtin_pen_set_names()})
    return 0


def _print_listing(descriptions: dict[str, str]) -> None:
    """One line each: a name, padded to the longest, and its description."""
    width = max(len(name) for name in descriptions)
    for name, description in descriptions.items():
        print(f"{name:<{width}}  {description}")


def _cmd_style_show(args: argparse.Namespace) -> int:
    _stdout().write(resolve_style(args.style, args.set).to_toml())
    return 0


def _cmd_interpolate(args: argparse.Namespace) -> int:
    from ..files import write_text_atomic
    from ..style import interpolate, load_style

    text = interpolate(load_style(args.first), load_style(args.second), args.t).to_toml()
    if args.output == "-":
        _stdout().write(text)
    else:
        styles = [Path(name) for name in (args.first, args.second) if Path(name).is_file()]
        write_text_atomic(check_output(Path(args.output), ".toml", "-o", styles), text)
    return 0


_COMMANDS = {"paint": _cmd_paint, "styles": _cmd_styles, "style": _cmd_style_show,
             "pens": _cmd_pens,
             "interpolate": _cmd_interpolate, "render": _cmd_render, "batch": cmd_batch,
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
