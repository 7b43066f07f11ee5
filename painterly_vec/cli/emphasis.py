"""What the commands check of ``--emphasis`` (declared in the option table) and
``--emphasis-out``, the map written out."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..base.files import real_path
from .common import UsageError, check_output


def add_emphasis_out(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--emphasis-out", type=Path, metavar="FILE.png",
                        help="write the emphasis map used (the photo's size) to edit or reuse")


def emphasis_inputs(args: argparse.Namespace) -> list[Path]:
    """The map file the options read, to be kept from being overwritten by any output."""
    return [Path(args.emphasis)] if args.emphasis not in (None, "auto") else []


def check_emphasis_options(args: argparse.Namespace, inputs: list[Path],
                           outputs: list[Path]) -> None:
    """Before any work: --emphasis-out is a writable .png that is no input and no other
    output, and has a map."""
    if args.emphasis_out is None:
        return
    if args.emphasis is None:
        raise UsageError("--emphasis-out writes the map of --emphasis: give --emphasis too")
    target = check_output(args.emphasis_out, ".png", "--emphasis-out", inputs)
    if any(real_path(target) == real_path(Path(other)) for other in outputs):
        raise UsageError(f"--emphasis-out {str(args.emphasis_out)!r} is also another output; "
                         "give the map a name of its own")


def check_emphasis_file(args: argparse.Namespace) -> None:
    """A map file that cannot be used fails now, in one line, not in every worker."""
    if args.emphasis not in (None, "auto"):
        from ..algorithm.emphasis import load_map

        load_map(Path(args.emphasis), args.max_pixels)
