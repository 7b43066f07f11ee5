"""The painterly-vec command: argument parsing and calls into the library, nothing more."""

from __future__ import annotations

import argparse
import glob
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from .errors import InputError, OptionError, PainterlyError
from .images import EXAMPLES

PROG = "painterly-vec"


class UsageError(OptionError):
    """A command line that cannot be carried out as given (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as argparse does
        raise UsageError(f"{message} (see {self.prog} --help)")


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog=PROG, description="Paint photographs as layered, curved brush strokes "
                     "in resolution-independent SVG.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                     parser_class=_Parser)

    paint = commands.add_parser("paint", help="paint an image into an SVG")
    paint.add_argument("input", nargs="?", type=Path, help="the photograph to paint")
    paint.add_argument("--example", metavar="NAME", choices=EXAMPLES,
                       help="paint a photograph bundled with scikit-image instead "
                            f"({', '.join(EXAMPLES)})")
    paint.add_argument("-o", "--output", required=True,
                       help="the SVG file to write, or - for standard output")
    _add_style_options(paint)
    paint.add_argument("--png", type=Path, metavar="FILE", help="also write a PNG preview")
    paint.add_argument("--pdf", type=Path, metavar="FILE",
                       help="also write a PDF of the SVG's printed size")
    paint.add_argument("--json", type=Path, metavar="FILE",
                       help="also write the strokes as data (render turns it into any output)")
    paint.add_argument("--layers-dir", type=Path, metavar="DIR",
                       help="write a PNG of the painting after each layer into DIR")
    paint.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    _add_print_options(paint)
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

    commands.add_parser("styles", help="list the built-in styles")

    style = commands.add_parser("style", help="show a style's parameters")
    style_commands = style.add_subparsers(dest="style_command", required=True, metavar="ACTION",
                                          parser_class=_Parser)
    show = style_commands.add_parser("show", help="print a style as TOML")
    show.add_argument("style", help="a built-in style name or a .toml file")
    show.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                      help="override a parameter (repeatable)")

    mix = commands.add_parser("interpolate", help="a style between two others (Figure 7)")
    mix.add_argument("first", help="the style at t = 0")
    mix.add_argument("second", help="the style at t = 1")
    mix.add_argument("--t", type=float, default=0.5, help="where between them (default 0.5)")
    mix.add_argument("-o", "--output", default="-", help="the TOML file to write (default: -)")
    _add_video_parser(commands)
    return parser


def _add_style_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-s", "--style", default="impressionist",
                        help="a built-in style name or a .toml file (default: impressionist)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a style parameter, e.g. --set threshold=50 (repeatable)")
    parser.add_argument("--seed", type=int, default=0,
                        help="the random seed for stroke order and jitter (default 0)")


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


def _version() -> str:
    from . import __version__

    return __version__


def resolve_style(name: str, assignments: Sequence[str]):
    """The style named on the command line with its ``--set`` overrides applied."""
    from .style import load_style, parse_override

    style = load_style(name)
    if assignments:
        style = style.with_overrides(dict(parse_override(a) for a in assignments))
    return style


def _check_output(path: Path, suffix: str, option: str, inputs: Sequence[Path]) -> Path:
    if path.suffix.lower() != suffix:
        raise UsageError(f"{option} {str(path)!r} must end in {suffix}")
    if not path.parent.is_dir():
        raise UsageError(f"{option} {str(path)!r}: folder {str(path.parent)!r} does not exist")
    if path.is_dir():
        raise UsageError(f"{option} {str(path)!r} is a folder")
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {str(path)!r}: folder {str(path.parent)!r} is not writable")
    for source in inputs:
        if path.resolve() == source.resolve():
            raise UsageError(f"{option} {str(path)!r} is the input; refusing to overwrite it")
    return path


def _check_folder(path: Path, option: str, inputs: Sequence[Path] = ()) -> Path:
    """An output folder that can be made or written, and holds none of the inputs."""
    if path.exists() and not path.is_dir():
        raise UsageError(f"{option} {str(path)!r} is a file, not a folder")
    if not path.parent.is_dir():
        raise UsageError(f"{option} {str(path)!r}: folder {str(path.parent)!r} does not exist")
    writable = path if path.is_dir() else path.parent
    if not os.access(writable, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {str(path)!r}: folder {str(writable)!r} is not writable")
    for source in inputs:
        if path.resolve() == source.resolve():
            raise UsageError(f"{option} {str(path)!r} holds the input frames; "
                             "refusing to write into it")
    return path


def _read_input(args: argparse.Namespace):
    """The image to paint (8-bit RGB) and the name the summary gives it."""
    from .images import convert_to_rgb8, example_image, read_image

    if args.input is None:
        return example_image(args.example), args.example
    stored = read_image(args.input)
    try:
        image, note = convert_to_rgb8(stored)
    except InputError as error:
        raise InputError(f"input {str(args.input)!r}: {error}") from None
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
    style = resolve_style(args.style, args.set)
    inputs = [args.input] if args.input is not None else []
    outputs = {
        "svg": None if args.output == "-" else _check_output(Path(args.output), ".svg", "-o",
                                                             inputs),
        "png": args.png and _check_output(args.png, ".png", "--png", inputs),
        "pdf": args.pdf and _check_output(args.pdf, ".pdf", "--pdf", inputs),
        "json": args.json and _check_output(args.json, ".json", "--json", inputs),
    }
    if args.layers_dir is not None:
        _check_folder(args.layers_dir, "--layers-dir")
        for n in range(1, len(style.radii) + 1):
            preview = args.layers_dir / f"layer_{n}.png"
            if any(preview.resolve() == source.resolve() for source in inputs):
                raise UsageError(f"--layers-dir would write {str(preview)!r}, the input")

    image, name = _read_input(args)
    export = Export.from_options(image.shape[1], image.shape[0], size=args.size,
                                 width=args.width, height=args.height, dpi=args.dpi,
                                 pens=args.pens, plot_order=args.plot_order,
                                 fill_pen=args.fill_pen, seed=args.seed)
    if outputs["png"]:
        export.png_scale(image.shape[1], image.shape[0])  # before painting, not after
    report = _LayerReport(image.shape, style, len(style.radii),
                          show=not args.quiet and sys.stderr.isatty(), folder=args.layers_dir)
    started = time.perf_counter()
    painting = paint(image, style, seed=args.seed, on_layer=report)
    elapsed = time.perf_counter() - started
    report.done()

    svg, travel = export.write(painting, **outputs)
    if outputs["svg"] is None:
        sys.stdout.write(svg)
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


def _cmd_render(args: argparse.Namespace) -> int:
    from .export import render_file

    if args.output.suffix.lower() not in (".svg", ".png", ".pdf"):
        raise UsageError(f"-o {str(args.output)!r} must end in .svg, .png or .pdf")
    target = _check_output(args.output, args.output.suffix.lower(), "-o", [args.input])
    render_file(args.input, target, size=args.size, width=args.width, height=args.height,
                dpi=args.dpi)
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
    sys.stdout.write(resolve_style(args.style, args.set).to_toml())
    return 0


def _cmd_interpolate(args: argparse.Namespace) -> int:
    from .io import write_text_atomic
    from .style import interpolate, load_style

    text = interpolate(load_style(args.first), load_style(args.second), args.t).to_toml()
    if args.output == "-":
        sys.stdout.write(text)
    else:
        styles = [Path(name) for name in (args.first, args.second) if Path(name).is_file()]
        write_text_atomic(_check_output(Path(args.output), ".toml", "-o", styles), text)
    return 0


def _add_video_parser(commands) -> None:
    video = commands.add_parser("video", help="paint every frame of a video, coherent in time")
    video.add_argument("input", help="a video file, a folder of numbered images or a glob of them")
    video.add_argument("-o", "--output", required=True, type=Path,
                       help="the video to write: .mp4 (mp4v), .avi (MJPG), .mkv (FFV1, "
                            "lossless) or .webm (VP8)")
    _add_style_options(video)
    video.add_argument("--svg-dir", type=Path, metavar="DIR",
                       help="write frame_000001.svg ... (and the state --resume needs) into DIR")
    video.add_argument("--png-dir", type=Path, metavar="DIR", help="write lossless PNG frames")
    video.add_argument("--coherence", choices=("flow", "paint-over", "independent"),
                       default="flow", help="how a frame follows the last (default: flow)")
    video.add_argument("--start", type=int, default=0, metavar="N",
                       help="skip the first N frames of the input")
    video.add_argument("--frames", type=int, metavar="N", help="paint at most N frames")
    video.add_argument("--resume", action="store_true",
                       help="continue after the last finished frame in --svg-dir")
    video.add_argument("--keyframe-every", type=int, metavar="N",
                       help="start a fresh painting every N frames")
    video.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def _cmd_video(args: argparse.Namespace) -> int:
    from .videoio import FOURCC, FrameSource
    from .videojob import VideoJob, VideoSettings

    for option, value, low in (("--start", args.start, 0), ("--frames", args.frames, 1),
                               ("--keyframe-every", args.keyframe_every, 1)):
        if value is not None and value < low:
            raise UsageError(f"{option} {value} must be at least {low}")
    if args.resume and args.svg_dir is None:
        raise UsageError("--resume needs the --svg-dir of the run it continues")
    suffix = args.output.suffix.lower()
    if suffix not in FOURCC:
        raise UsageError(f"-o {str(args.output)!r} must end in {', '.join(FOURCC)}")
    given = Path(args.input)
    is_glob = not given.exists() and any(c in args.input for c in "*?[")
    if not given.exists() and not is_glob:
        raise InputError(f"input {args.input!r} does not exist")
    inputs = [given] if given.exists() else []
    _check_output(args.output, suffix, "-o", inputs)
    # Frames from a folder or a glob are image files: never write into their folders.
    if is_glob:
        frame_folders = sorted({Path(match).parent for match in glob.glob(args.input)})
    else:
        frame_folders = [] if given.is_file() else [given]
    folders = [(option, folder) for option, folder in
               (("--svg-dir", args.svg_dir), ("--png-dir", args.png_dir)) if folder is not None]
    for option, folder in folders:
        _check_folder(folder, option, frame_folders)
    settings = VideoSettings(style=resolve_style(args.style, args.set), seed=args.seed,
                             coherence=args.coherence, keyframe_every=args.keyframe_every,
                             start=args.start)
    source = FrameSource(args.input)
    for _, folder in folders:
        folder.mkdir(exist_ok=True)
    job = VideoJob(source, args.output, settings, svg_dir=args.svg_dir, png_dir=args.png_dir,
                   frames=args.frames, resume=args.resume)
    show = not args.quiet and sys.stderr.isatty()
    limits = [n for n in (source.frame_count and max(0, source.frame_count - args.start),
                          args.frames) if n]
    total = min(limits) if limits else None
    started = time.perf_counter()
    first_done: list[int] = []

    def on_frame(number: int, result) -> None:
        first_done.append(number)
        if show:
            rate = len(first_done) / (time.perf_counter() - started)
            left = f", {_duration((total - number) / rate)} left" if total else ""
            sys.stderr.write(f"\rframe {number}/{total or '?'}: {rate:.2f} frames/s{left}\033[K")
            sys.stderr.flush()

    def on_skip(position: int, reason: str) -> None:
        if not args.quiet:
            print(f"\n{PROG}: warning: skipped frame {position}: {reason}" if show else
                  f"{PROG}: warning: skipped frame {position}: {reason}", file=sys.stderr)

    job.run(on_frame, on_skip)
    elapsed = time.perf_counter() - started
    if show:
        sys.stderr.write("\r\033[K")
    if not args.quiet:
        painted = len(first_done)
        rate = painted / elapsed if elapsed > 0 else 0.0
        extras = "".join(f", {folder}" for folder in (args.svg_dir, args.png_dir) if folder)
        notes = f", {job.cuts} scene cuts" if job.cuts else ""
        notes += f", {source.skipped} unreadable frames skipped" if source.skipped else ""
        mean = job.strokes / painted if painted else 0
        print(f"{PROG}: painted {painted} frames ({settings.style.name}, {args.coherence}): "
              f"{mean:.0f} strokes per frame, {rate:.2f} frames/s{notes} -> "
              f"{args.output}{extras}", file=sys.stderr)
    return 0


def _duration(seconds: float) -> str:
    seconds = round(seconds)
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


_COMMANDS = {"paint": _cmd_paint, "styles": _cmd_styles, "style": _cmd_style_show,
             "interpolate": _cmd_interpolate, "render": _cmd_render, "video": _cmd_video}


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
