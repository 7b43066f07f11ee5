"""``paint``'s options for watching the painting being made: a timelapse and an animated SVG."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ..base.files import real_path
from .common import UsageError, check_output

if TYPE_CHECKING:
    from ..export.timelapse import Timelapse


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
    """The timelapse and animated SVG asked for (the strokes of both drawn in ``seconds``),
    checked before the painting is made."""

    timelapse: Timelapse | None
    animated_svg: Path | None
    seconds: float

    @classmethod
    def from_args(cls, args: argparse.Namespace, inputs: Sequence[Path], width: int,
                  height: int, outputs: Sequence[Path] = ()) -> Watch:
        """:class:`OptionError` (or :class:`UsageError`) now, not after the painting; the
        animated SVG may not be one of the run's other ``outputs``."""
        from ..export.timelapse import DEFAULT_HOLD, DEFAULT_SECONDS, SUFFIXES, Timelapse
        from ..formats.svg_animation import check_seconds

        path, animated = args.timelapse, args.animated_svg
        if path is None:
            given = [flag for flag, value in (("--timelapse-hold", args.timelapse_hold),
                                              ("--timelapse-size", args.timelapse_size))
                     if value is not None]
            if animated is None and args.timelapse_seconds is not None:
                given.insert(0, "--timelapse-seconds")
            if given:
                raise UsageError(f"{given[0]} applies to a timelapse: give --timelapse"
                                 f"{' or --animated-svg' if 'seconds' in given[0] else ''}")
        seconds = DEFAULT_SECONDS if args.timelapse_seconds is None else args.timelapse_seconds
        timelapse = None
        if path is not None:
            if path.suffix.lower() not in SUFFIXES:
                raise UsageError(f"--timelapse {str(path)!r} must end in "
                                 f"{' or '.join(SUFFIXES)}")
            check_output(path, path.suffix.lower(), "--timelapse", inputs)
            hold = DEFAULT_HOLD if args.timelapse_hold is None else args.timelapse_hold
            timelapse = Timelapse(path, seconds, hold, args.timelapse_size)
            timelapse.plan(width, height)  # its budgets, checked now
        if animated is not None:
            check_output(animated, ".svg", "--animated-svg", inputs)
            if any(real_path(animated) == real_path(other) for other in outputs):
                raise UsageError(f"--animated-svg {str(animated)!r} is also the painting's "
                                 "SVG; give it a name of its own")
            check_seconds(seconds)
        return cls(timelapse, animated, seconds)

    def notes(self, plan) -> list[str]:
        """What the run says of the timelapse (its ``plan``) and the animated SVG written."""
        from ..export.timelapse import FPS

        notes = []
        if self.timelapse is not None and plan is not None:
            held = f" + {plan.hold} held" if plan.hold else ""
            frames = "frame" if plan.drawing + plan.hold == 1 else "frames"
            notes.append(f"timelapse: {plan.drawing}{held} {frames} of {plan.width} x "
                         f"{plan.height} at {FPS} a second -> {self.timelapse.path}")
        if self.animated_svg is not None:
            notes.append(f"animated SVG, {self.seconds:g} s -> {self.animated_svg}")
        return notes
