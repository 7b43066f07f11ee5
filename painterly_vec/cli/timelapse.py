"""``paint``'s options for watching the painting being made: a timelapse and an animated SVG."""

from __future__ import annotations

import argparse
import os
import secrets
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..base.files import real_path
from ..errors import PainterlyError
from .common import PROG, UsageError, check_output


def add_timelapse_options(parser: argparse.ArgumentParser) -> None:
    from ..export.timelapse import DEFAULT_HOLD, DEFAULT_SECONDS, MAX_SIDE

    group = parser.add_argument_group("watching it paint")
    group.add_argument("--timelapse", type=Path, metavar="OUT.mp4|OUT.gif",
                       help="also write a video of the strokes being painted, in their order")
    group.add_argument("--animated-svg", type=Path, metavar="OUT.svg",
                       help="also write an SVG that paints itself when a browser opens it")
    group.add_argument("--timelapse-seconds", type=float, metavar="S",
                       help="how long the strokes take to appear in the timelapse and the "
                            f"animated SVG (default {DEFAULT_SECONDS:g})")
    group.add_argument("--timelapse-hold", type=float, metavar="S",
                       help="how long the timelapse then shows the finished painting "
                            f"(default {DEFAULT_HOLD:g})")
    group.add_argument("--timelapse-size", type=int, metavar="PX",
                       help="the timelapse frames' longer side in pixels (default: the "
                            f"painting's, at most {MAX_SIDE})")


@dataclass(frozen=True)
class Watch:
    """The timelapse and animated SVG asked for, checked before the painting is made."""

    timelapse: Path | None
    animated_svg: Path | None
    seconds: float
    hold: float
    side: int | None

    @classmethod
    def from_args(cls, args: argparse.Namespace, inputs: Sequence[Path], width: int,
                  height: int, outputs: Sequence[Path] = ()) -> Watch:
        """:class:`OptionError` (or :class:`UsageError`) now, not after the painting; the
        animated SVG may not be one of the run's other ``outputs``."""
        from ..export.timelapse import DEFAULT_HOLD, DEFAULT_SECONDS, SUFFIXES, plan_timelapse
        from ..formats.svg_animation import check_seconds

        timelapse, animated = args.timelapse, args.animated_svg
        if timelapse is None:
            given = [flag for flag, value in (("--timelapse-hold", args.timelapse_hold),
                                              ("--timelapse-size", args.timelapse_size))
                     if value is not None]
            if animated is None and args.timelapse_seconds is not None:
                given.insert(0, "--timelapse-seconds")
            if given:
                raise UsageError(f"{given[0]} applies to a timelapse: give --timelapse"
                                 f"{' or --animated-svg' if 'seconds' in given[0] else ''}")
        watch = cls(timelapse, animated,
                    DEFAULT_SECONDS if args.timelapse_seconds is None else args.timelapse_seconds,
                    DEFAULT_HOLD if args.timelapse_hold is None else args.timelapse_hold,
                    args.timelapse_size)
        if timelapse is not None:
            if timelapse.suffix.lower() not in SUFFIXES:
                raise UsageError(f"--timelapse {str(timelapse)!r} must end in "
                                 f"{' or '.join(SUFFIXES)}")
            check_output(timelapse, timelapse.suffix.lower(), "--timelapse", inputs)
            plan_timelapse(width, height, timelapse.suffix, seconds=watch.seconds,
                           hold=watch.hold, side=watch.side)
        if animated is not None:
            check_output(animated, ".svg", "--animated-svg", inputs)
            if any(real_path(animated) == real_path(other) for other in outputs):
                raise UsageError(f"--animated-svg {str(animated)!r} is also the painting's "
                                 "SVG; give it a name of its own")
            check_seconds(watch.seconds)
        return watch

    @contextmanager
    def written(self, painting, *, quiet: bool,
                page: tuple[str, str] | None = None) -> Iterator[None]:
        """Make the timelapse and the animated SVG (at the printed size ``page``, the SVG's
        width and height, if given) in temporary files, then run the block (the run's other
        outputs) and rename them into place only if it ends well: like the other outputs, none
        is replaced unless all could be written."""
        made: list[tuple[Path, Path]] = []
        notes = []
        try:
            if self.timelapse is not None:
                from ..export.timelapse import FPS, named_for, write_timelapse

                made.append((_temporary(self.timelapse), self.timelapse))
                try:
                    plan = write_timelapse(painting, made[-1][0], seconds=self.seconds,
                                           hold=self.hold, side=self.side)
                except (OSError, PainterlyError) as error:
                    raise named_for(error, *made[-1]) from None
                held = f" + {plan.hold} held" if plan.hold else ""
                frames = "frame" if plan.drawing + plan.hold == 1 else "frames"
                notes.append(f"timelapse: {plan.drawing}{held} {frames} of {plan.width} x "
                             f"{plan.height} at {FPS} a second -> {self.timelapse}")
            if self.animated_svg is not None:
                from ..base.files import write_text_atomic
                from ..formats.svg_animation import animated_svg

                made.append((_temporary(self.animated_svg), self.animated_svg))
                width, height = page or (None, None)
                write_text_atomic(made[-1][0], animated_svg(painting, seconds=self.seconds,
                                                            width=width, height=height))
                notes.append(f"animated SVG, {self.seconds:g} s -> {self.animated_svg}")
            yield
            for temporary, target in made:
                os.replace(temporary, target)
        finally:
            for temporary, _ in made:
                temporary.unlink(missing_ok=True)
        for note in [] if quiet else notes:
            print(f"{PROG}: {note}", file=sys.stderr)


def _temporary(path: Path) -> Path:
    """A hidden name beside ``path``, with its suffix (the encoder picks its codec by it)."""
    return path.with_name(f".{path.name}.{secrets.token_hex(4)}.part{path.suffix}")
