"""The paint and render subcommands: a photograph painted into its outputs, and a painting we
wrote turned into another output."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ..base.files import real_path
from ..base.text import printable
from ..formats.images import EXAMPLES
from .common import (
    PROG,
    UsageError,
    add_max_pixels,
    add_max_points,
    add_paint_options,
    add_plot_options,
    add_print_options,
    check_folder,
    check_output,
    output_options,
    paint_settings,
    stdout,
)
from .emphasis import add_emphasis_out, check_emphasis_options, emphasis_inputs
from .progress import Reporter
from .timelapse import Watch, add_timelapse_options


def add_paint_parser(commands) -> None:
    paint = commands.add_parser("paint", help="paint an image into an SVG")
    paint.add_argument("input", nargs="?", type=Path, help="the photograph to paint")
    paint.add_argument("--example", metavar="NAME", choices=EXAMPLES,
                       help="paint a photograph bundled with scikit-image instead "
                            f"({', '.join(EXAMPLES)})")
    paint.add_argument("-o", "--output", required=True,
                       help="the SVG file to write, or - for standard output")
    add_paint_options(paint)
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
    add_max_pixels(paint)
    add_timelapse_options(paint)
    add_emphasis_out(paint)


def add_render_parser(commands) -> None:
    render = commands.add_parser("render", help="turn a painting's .json into .svg, .png or "
                                 ".pdf, or its .svg into .png or .pdf")
    render.add_argument("input", type=Path, help="an SVG or stroke data (.json) we wrote")
    render.add_argument("-o", "--output", required=True, type=Path,
                        help="the .png, .pdf or .svg file to write")
    add_paint_options(render, only=("seed",),
                      helps={"seed": "the seed of --pens N's colours, as given to paint "
                                     "(default 0)"})
    render.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    add_print_options(render)
    add_plot_options(render, previews=True)
    add_max_pixels(render)
    add_max_points(render)


def _read_photo(args: argparse.Namespace):
    """The photo to paint and the name the summary gives it; its note said."""
    from ..export.pipeline import Photo, read_photo
    from ..formats.images import example_image, read_image_bytes

    if args.input is None:
        return Photo(example_image(args.example), args.example), args.example
    # Read once: the frames are counted in these bytes, not in whatever the path is by then.
    photo = read_photo(read_image_bytes(args.input, args.max_pixels), str(args.input),
                       args.max_pixels)
    if photo.note and not args.quiet:
        _note(f"{args.input} is {photo.note}")
    return photo, args.input.name


def _note(text: str) -> None:
    print(f"{PROG}: note: {text}", file=sys.stderr)


def cmd_paint(args: argparse.Namespace) -> int:
    from ..export.outputs import Plot, pen_preview_paths
    from ..export.pipeline import Targets, paint_photo, write_painted

    if (args.input is None) == (args.example is None):
        raise UsageError("give an INPUT image or --example NAME (one of them)")
    if args.output == "-":
        stdout()  # before the work, not after it
    settings = paint_settings(args)
    style = settings.style
    options = output_options(args)
    inputs = [args.input] if args.input is not None else []
    inputs += emphasis_inputs(args)
    outputs = _check_paint_outputs(args, style, inputs)
    photo, name = _read_photo(args)
    watch = Watch.from_args(args, inputs, photo.width, photo.height,
                            [path for path in outputs.values() if path])
    reporter = Reporter(args.quiet)
    progress = reporter.count("painting", "layers", len(style.radii))

    def on_layer(number: int, layer, reference) -> None:
        progress.update(number, f"brush {layer.radius:g}px: {len(layer)} strokes")

    with reporter.steps(after=progress) as steps:
        painted = paint_photo(photo, settings, options, png=bool(outputs["png"]),
                              pen_previews=args.pen_previews is not None,
                              layer_pngs=args.layers_dir is not None, on_layer=on_layer,
                              on_note=None if args.quiet else _note, on_step=steps)

    painting, drawing = painted.painting, painted.drawing
    plot = drawing if isinstance(drawing, Plot) else None
    if args.pen_previews is not None and plot is not None:
        for preview in pen_preview_paths(args.pen_previews, plot.groups):
            if any(real_path(preview) == real_path(source) for source in inputs):
                raise UsageError(f"--pen-previews would write {str(preview)!r}, the input")
    targets = Targets(outputs, pen_previews=args.pen_previews, layers=args.layers_dir,
                      emphasis_map=args.emphasis_out, timelapse=watch.timelapse,
                      animated_svg=watch.animated_svg, seconds=watch.seconds)
    with reporter.steps() as steps:
        written = write_painted(painted, targets, on_step=steps,
                                keep=("svg",) if outputs["svg"] is None else ())
    if not args.quiet:
        for note in watch.notes(written.timelapse):
            print(f"{PROG}: {note}", file=sys.stderr)
    if outputs["svg"] is None:
        stdout().write(written.outputs["svg"].decode("utf-8"))
        sys.stdout.flush()
    if not args.quiet:
        scale = _scale_note(photo, settings, painted.budget)
        extras = (args.timelapse, args.animated_svg, args.emphasis_out, args.layers_dir,
                  args.pen_previews if plot is not None else None)
        if not isinstance(drawing, Plot) and drawing is not painting:  # --visible-only
            hidden = f"{painting.stroke_count - drawing.stroke_count} hidden left out"
            scale = f"{scale[:-1]}; {hidden})" if scale else f" ({hidden})"
        _print_summary(name, style, painting, time.perf_counter() - args.started,
                       [*outputs.values(), *extras], plot and plot.travel, scale)
        _print_plot(plot)
    return 0


def _check_paint_outputs(args: argparse.Namespace, style, inputs: list[Path]) -> dict:
    """Before any work: every output ``paint`` writes is a writable file of its kind that is no
    input (and the emphasis map no other output); the outputs by kind (None: not asked)."""
    kind = Path(args.output).suffix.lower()[1:]
    if args.output != "-" and kind in ("png", "pdf", "json"):
        raise UsageError(f"-o {args.output!r} must end in .svg; write the {kind.upper()} "
                         f"with --{kind} {args.output} (beside -o {Path(args.output).stem}.svg)")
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


def _scale_note(photo, settings, budget) -> str:
    """What the summary says of the size the photo was painted at and of a budget."""
    notes = []
    if budget is not None:
        notes.append(f"budget: threshold {budget.threshold:.4g}")
    if settings.refine:
        from ..algorithm.refine import refine_moves

        notes.append(f"refined with {refine_moves(settings.refine):,} moves")
    painted = settings.work_shape(photo.height, photo.width, budget)
    if painted is not None:
        notes.append(f"painted at a working size of {painted[1]} x {painted[0]}")
    return f" ({'; '.join(notes)})" if notes else ""


def _print_plot(plot) -> None:
    if plot is not None:
        for line in plot.stats.lines():
            print(f"{PROG}: {line}", file=sys.stderr)
        for note in plot.pen_notes():
            _note(note)


def _print_summary(name, style, painting, elapsed, outputs, travel, scale="") -> None:
    """The line a painting ends with, naming every file and folder written (``outputs``, None
    for those not asked)."""
    counts = " + ".join(str(len(layer)) for layer in painting.layers)
    written = ", ".join(str(p) for p in outputs if p) or "stdout"
    print(f"{PROG}: painted {name} ({printable(style.name)}): {len(painting.layers)} layers, "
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


def cmd_render(args: argparse.Namespace) -> int:
    from ..export.convert import PLOT_KEYWORDS, needs_the_strokes, render_file
    from ..export.outputs import Plot

    # render_file refuses an output of another kind; here only the folder and the input.
    target = check_output(args.output, args.output.suffix.lower(), "-o", [args.input])
    if args.pen_previews is not None:
        check_folder(args.pen_previews, "--pen-previews", [args.input])
    # An SVG, before its plot options are read as a plot's.
    if args.input.suffix.lower() in (".svg", ".svgz"):
        given = [key for key in PLOT_KEYWORDS if getattr(args, key) not in (None, False)]
        if given:
            raise needs_the_strokes(given[0])
    options = output_options(args)
    with Reporter(args.quiet).step(f"making the {target.suffix[1:].upper()}"):
        drawing = render_file(args.input, target, options=options, seed=args.seed,
                              pen_previews=args.pen_previews, max_points=args.max_points)
    if not args.quiet:
        written = ", ".join(str(p) for p in (target, args.pen_previews) if p)
        strokes = "" if drawing is None else f" ({_count(drawing)})"
        # Paths as text the terminal shows, never as escape sequences it obeys.
        print(printable(f"{PROG}: rendered {args.input}{strokes} in "
                        f"{time.perf_counter() - args.started:.2f} s -> {written}"),
              file=sys.stderr)
    if isinstance(drawing, Plot) and not args.quiet:
        _print_travel(drawing.travel)
        _print_plot(drawing)
    return 0


def _count(drawing) -> str:
    """A rendered drawing's size in words: a painting's layers and strokes, a plot's pens."""
    from ..export.outputs import Plot

    if isinstance(drawing, Plot):
        groups = len(drawing.groups)
        return f"{groups} plot layer{'s' if groups != 1 else ''}"
    return f"{len(drawing.layers)} layers, {drawing.stroke_count} strokes"
