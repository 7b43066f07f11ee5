"""The batch subcommand: many photographs, every core or a Dask cluster, one line per problem."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..base.text import printable
from ..errors import in_words
from .common import (
    FLAGS,
    PROG,
    add_engine_options,
    add_max_pixels,
    add_paint_options,
    add_plot_options,
    add_print_options,
    output_options,
    paint_settings,
    quiet_dask_logs,
)
from .progress import Reporter

EMPHASIS_HELP = ("where to spend fine strokes: auto for each image's faces and salient "
                 "regions, or a folder of grey maps, DIR/<name>.png (or another image type) "
                 "over each image <name>.* (white: most detail)")


def add_batch_parser(commands) -> None:
    batch = commands.add_parser("batch", help="paint many images, on every core or a cluster")
    batch.add_argument("inputs", nargs="+", metavar="INPUT",
                       help="image files, folders of images, or globs of them")
    batch.add_argument("-o", "--output", required=True, type=Path, metavar="OUT_DIR",
                       help="the folder for OUT_DIR/<name>.svg (and .png, .pdf, .json)")
    add_paint_options(batch, leave_out=("strokes",), helps={"emphasis": EMPHASIS_HELP},
                      metavars={"emphasis": "auto|DIR"})
    for kind, what in (("png", "a PNG preview"), ("pdf", "a PDF of the printed size"),
                       ("json", "the strokes as data")):
        batch.add_argument(f"--{kind}", action="store_true", help=f"also write {what}")
    batch.add_argument("--force", action="store_true",
                       help="paint images whose outputs exist too (default: skip them)")
    batch.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    add_print_options(batch)
    add_plot_options(batch)
    add_max_pixels(batch)
    add_engine_options(batch)


def cmd_batch(args: argparse.Namespace) -> int:
    from ..batch.inputs import collect_images
    from ..batch.tasks import paint_many
    from ..run.engine import Engine

    settings = paint_settings(args)
    Engine.check(workers=args.workers, scheduler=args.scheduler)
    options = output_options(args)  # every print and plot option checked before an image is read
    sources = collect_images(args.inputs)
    if args.scheduler is not None:
        quiet_dask_logs()
    progress = _Progress(len(sources), args.quiet)
    report = paint_many(sources, settings, out_dir=args.output, png=args.png, pdf=args.pdf,
                        json=args.json, options=options, workers=args.workers,
                        scheduler=args.scheduler, force=args.force, on_image=progress)
    progress.done()
    if report.stopped is not None:
        print(f"{PROG}: error: {report.stopped}; {report.unfinished} images not painted (run "
              "it again: finished images are skipped)", file=sys.stderr)
    if not args.quiet:
        painted = report.count("painted")
        rate = painted / report.seconds if report.seconds > 0 else 0.0
        # A rate and a worker's memory only where something was painted.
        work = (f" ({rate:.2f} images/s, at most {report.peak_worker_mb:.0f} MB a worker)"
                if painted else "")
        print(f"{PROG}: batch: {painted} painted, {report.count('skipped')} "
              f"skipped (outputs exist), {report.failed} failed in {report.seconds:.1f} s"
              f"{work} -> "
              f"{args.output}", file=sys.stderr)
    return 1 if report.failed or report.stopped is not None else 0


class _Progress:
    """A line per failed image, and per note on a painted one (what was done to the photo or
    its map, as ``paint`` says it); the images done, images per second and time left, as
    :mod:`.progress` shows them (an error is shown with ``-q`` too)."""

    def __init__(self, total: int, quiet: bool) -> None:
        self.reporter, self.errors = Reporter(quiet), Reporter()
        self.count = self.reporter.count("batch", "images", total)
        self.seen = 0

    def __call__(self, result) -> None:
        self.seen += 1
        if result.status == "failed":
            message = (in_words(result.error_parts, FLAGS) if result.error_parts
                       else result.error)
            (self.errors if self.reporter.quiet else self.reporter).note(
                f"{PROG}: error: {printable(message)}")
        if result.status == "painted" and result.note:
            self.reporter.note(f"{PROG}: note: {printable(f'{result.source}: {result.note}')}")
        self.count.update(self.seen)

    def done(self) -> None:
        self.count.close()
