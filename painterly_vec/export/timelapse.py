"""A painting being made, as a video: its strokes drawn in their painted order, layer by layer.

The frames come from one canvas of the raster core that each frame draws its next strokes
onto, so a frame costs its own strokes, not the whole painting's; the last drawing frame is
the painting as :meth:`~painterly_vec.strokes.model.Painting.render` draws it. An MP4 goes
through the video mode's encoder (:mod:`~painterly_vec.formats.video_output`: H.264 at its
defaults); a GIF through :class:`~painterly_vec.formats.gif.GifWriter`.

Budgets: at most :data:`MAX_FRAMES` frames (two minutes at :data:`FPS` frames a second) and
:data:`MAX_SIDE` pixels on a frame's longer side; one frame is held at a time, so memory does
not grow with the frame count.
"""

from __future__ import annotations

import math
import os
import secrets
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import OptionError, PainterlyError, Setting

if TYPE_CHECKING:  # the writers import OpenCV, Pillow and the core when they run, not the CLI
    from ..strokes.core import CoreCanvas
    from ..strokes.model import Painting

FPS = 25
MAX_FRAMES = 3000
MAX_SIDE = 1280
DEFAULT_SECONDS = 6.0
DEFAULT_HOLD = 2.0
SUFFIXES = (".mp4", ".gif")
PALETTE_SIDE = 256


@dataclass(frozen=True)
class TimelapsePlan:
    """A timelapse's frame size and counts: ``drawing`` frames, the last one the whole
    painting, then that frame held for ``hold`` frames (an MP4 repeats it; a GIF shows its
    last frame that much longer)."""

    width: int
    height: int
    drawing: int
    hold: int

    @property
    def frames(self) -> int:
        return self.drawing + self.hold


def _seconds(value: float, name: str, *, positive: bool) -> float:
    value = float(value)
    if not (math.isfinite(value) and (value > 0 if positive else value >= 0)):
        kind = "positive" if positive else "non-negative"
        raise OptionError(Setting(name, f"{value:g}"), f" must be a {kind} number of seconds")
    return value


def plan_timelapse(width: int, height: int, suffix: str, *, seconds: float = DEFAULT_SECONDS,
                   hold: float = DEFAULT_HOLD, side: int | None = None) -> TimelapsePlan:
    """The frames of a ``width`` x ``height`` painting's timelapse, checked against the
    budgets (:class:`OptionError` if over one). ``side`` is the frame's longer side in pixels
    (default: the painting's, up to :data:`MAX_SIDE`); an MP4's sides are made even."""
    suffix = suffix.lower()
    if suffix not in SUFFIXES:
        raise OptionError(f"a timelapse must end in {' or '.join(SUFFIXES)}, not {suffix!r}")
    seconds = _seconds(seconds, "timelapse_seconds", positive=True)
    hold = _seconds(hold, "timelapse_hold", positive=False)
    longest = max(width, height)
    if side is None:
        side = min(longest, MAX_SIDE)
    elif isinstance(side, bool) or not isinstance(side, int) or not 2 <= side <= MAX_SIDE:
        raise OptionError(Setting("timelapse_size", repr(side)),
                          f" must be a whole number of pixels from 2 to {MAX_SIDE}")
    _check_shorter_side(width, height, side)
    sides = [max(1, round(n * side / longest)) for n in (width, height)]
    if suffix == ".mp4":  # the encoder's 4:2:0 colour needs even sides
        sides = [max(2, 2 * round(n / 2)) for n in sides]
    drawing = max(1, round(seconds * FPS))
    # A GIF holds its last frame by that frame's delay rather than by repeating it, but the
    # budget counts the hold alike: two minutes in all (a GIF's delay stops at 655.35 s).
    held = round(hold * FPS)
    if drawing + held > MAX_FRAMES:
        raise OptionError(Setting("timelapse_seconds"), f" {seconds:g} + ",
                          Setting("timelapse_hold"), f" {hold:g} make {drawing + held:,} frames "
                          f"at {FPS} a second; a timelapse has at most {MAX_FRAMES:,} "
                          f"({MAX_FRAMES // FPS} s)")
    return TimelapsePlan(sides[0], sides[1], drawing, held if suffix == ".mp4" else 0)


def _check_shorter_side(width: int, height: int, side: int) -> None:
    """:class:`OptionError` if frames ``side`` pixels long would make the painting's shorter
    side less than a pixel: it would be stretched to one, and the picture distorted."""
    longest, shortest = max(width, height), min(width, height)
    if shortest * side >= longest:
        return
    needed = math.ceil(longest / shortest)
    what = (f"give at least {needed}" if needed <= MAX_SIDE
            else f"a painting this thin has no timelapse (frames are at most {MAX_SIDE} long)")
    raise OptionError(Setting("timelapse_size", str(side)), f" would draw a {width} x {height} "
                      f"painting {shortest * side / longest:.2g} pixels across; {what}")


def timelapse_frames(painting: Painting, plan: TimelapsePlan) -> Iterator[np.ndarray]:
    """The drawing frames, RGB uint8: frame i (from 1) shows the first N i / n of the N
    strokes in painted order, so the last one is the whole painting (as its render). Each
    frame is an array of its own; the canvas draws only the strokes new to it.

    Parameters
    ----------
    painting : Painting
        The painting being drawn.
    plan : TimelapsePlan
        The frames' size and the number n of drawing frames (its held frames are not
        yielded), as :func:`plan_timelapse` or :meth:`Timelapse.plan` make it.

    Yields
    ------
    ndarray
        Each drawing frame in turn, ``plan.height`` x ``plan.width`` x 3 uint8 RGB.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv
    >>> painting = pv.paint(np.full((24, 32, 3), 90, np.uint8), "pointillist")
    >>> plan = plan_timelapse(32, 24, ".gif", seconds=0.2, hold=0)
    >>> [frame.shape for frame in timelapse_frames(painting, plan)]
    [(24, 32, 3), (24, 32, 3), (24, 32, 3), (24, 32, 3), (24, 32, 3)]
    """
    canvas = _canvas(painting, plan)
    layers = [layer for layer in painting.layers if len(layer)]
    counts = painting.stroke_count * np.arange(1, plan.drawing + 1) // plan.drawing
    layer, drawn = 0, 0  # the layer being drawn, and its strokes already drawn
    done = 0  # strokes drawn in all
    for count in counts.tolist():
        while done < count:
            take = min(count - done, len(layers[layer]) - drawn)
            canvas.draw_layer(layers[layer], start=drawn, stop=drawn + take)
            drawn += take
            done += take
            if drawn == len(layers[layer]):
                layer, drawn = layer + 1, 0
        yield canvas.to_rgb()


@dataclass(frozen=True)
class Timelapse:
    """A timelapse asked for: its file (``.mp4`` or ``.gif``), how long the strokes take to
    appear, how long the finished painting is held, and the frames' longer side (None: the
    painting's, at most :data:`MAX_SIDE`)."""

    path: Path
    seconds: float = DEFAULT_SECONDS
    hold: float = DEFAULT_HOLD
    side: int | None = None

    def plan(self, width: int, height: int) -> TimelapsePlan:
        """The frames of a ``width`` x ``height`` painting's timelapse; :class:`OptionError`
        if over a budget."""
        return plan_timelapse(width, height, Path(self.path).suffix, seconds=self.seconds,
                              hold=self.hold, side=self.side)


def encode_timelapse(painting: Painting, path: Path, plan: TimelapsePlan,
                     hold: float = DEFAULT_HOLD,
                     on_frame: Callable[[int], None] | None = None) -> None:
    """Encode the timelapse that ``plan`` makes into ``path`` itself (its suffix picks the
    kind); :func:`write_timelapse` writes it whole instead, through a temporary.
    ``on_frame(n)`` hears each of the ``plan.drawing`` frames drawn, from 1."""
    frames = _counted(timelapse_frames(painting, plan), on_frame)
    if Path(path).suffix.lower() == ".gif":
        _write_gif(painting, plan, Path(path), hold, frames)
    else:
        _write_mp4(plan, Path(path), frames)


def _counted(frames: Iterator[np.ndarray],
             on_frame: Callable[[int], None] | None) -> Iterator[np.ndarray]:
    for number, frame in enumerate(frames, start=1):
        yield frame
        if on_frame is not None:  # once encoded: the next one is being drawn
            on_frame(number)


def write_timelapse(painting: Painting, path: str | Path, *, seconds: float = DEFAULT_SECONDS,
                    hold: float = DEFAULT_HOLD, side: int | None = None) -> TimelapsePlan:
    """Write a timelapse of ``painting`` being painted, its strokes appearing in painted order.

    Parameters
    ----------
    painting : Painting
        What is painted.
    path : str or Path
        An ``.mp4`` (H.264, as ``video`` writes it) or a ``.gif``, written whole (a temporary
        file renamed over it).
    seconds : float
        The drawing's length, at :data:`FPS` frames a second.
    hold : float
        How long the finished painting is held after it.
    side : int, optional
        The frames' longer side in pixels (at most 1,280; by default the painting's own).

    Returns
    -------
    TimelapsePlan
        The plan followed: the frames' ``width`` and ``height``, and the ``drawing`` and
        ``hold`` frame counts.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv, tempfile, pathlib
    >>> painting = pv.paint(np.full((32, 48, 3), 90, np.uint8), "impressionist", seed=0)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     plan = write_timelapse(painting, pathlib.Path(folder) / "t.gif", seconds=1, hold=0)
    >>> plan.drawing, plan.width, plan.height
    (25, 48, 32)
    """
    path = Path(path)
    plan = plan_timelapse(painting.width, painting.height, path.suffix, seconds=seconds,
                          hold=hold, side=side)
    temporary = path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp{path.suffix}")
    try:
        encode_timelapse(painting, temporary, plan, hold)
        os.replace(temporary, path)
    except (OSError, PainterlyError) as error:
        raise named_for(error, temporary, path) from None
    finally:
        temporary.unlink(missing_ok=True)
    return plan


def named_for(error: OSError | PainterlyError, temporary: Path,
              path: Path) -> OSError | PainterlyError:
    """The error of writing ``temporary``, naming ``path`` instead (what the user asked for)."""
    if isinstance(error, OSError):
        return OSError(error.errno, error.strerror, str(path))
    return error.replaced(str(temporary), str(path))


def _write_mp4(plan: TimelapsePlan, target: Path, frames: Iterator[np.ndarray]) -> None:
    from ..formats.video_output import VideoOutput

    video = VideoOutput(target, FPS, (plan.width, plan.height))
    try:
        for frame in frames:
            video.write(frame)
        for _ in range(plan.hold):
            video.write(frame)
        video.finish()
    finally:
        video.close()


def _write_gif(painting: Painting, plan: TimelapsePlan, target: Path, hold: float,
               frames: Iterator[np.ndarray]) -> None:
    from ..formats.gif import GifWriter
    from ..strokes.core import CoreCanvas

    # The palette: the painting's colours (from its render, at most PALETTE_SIDE pixels
    # across: enough to find 254 colours, a fraction of the drawing's cost), its canvas exact.
    scale = min(1.0, PALETTE_SIDE / max(painting.width, painting.height))
    last = CoreCanvas(painting.width, painting.height, scale=scale, background=painting.canvas)
    for layer in painting.layers:
        last.draw_layer(layer)
    with open(target, "xb") as file:
        writer = GifWriter(file, (plan.width, plan.height), last.to_rgb(),
                           exact=[painting.canvas])
        del last
        for number, frame in enumerate(frames, start=1):
            writer.write(frame, 1 / FPS + (hold if number == plan.drawing else 0.0))
        writer.finish()
        file.flush()
        os.fsync(file.fileno())


def _canvas(painting: Painting, plan: TimelapsePlan) -> CoreCanvas:
    """A canvas of the frames' size: the painting's own (as its PNG is drawn) or stretched."""
    from ..strokes.core import CoreCanvas

    size = (plan.width, plan.height)
    return CoreCanvas(painting.width, painting.height, background=painting.canvas,
                      size=None if size == (painting.width, painting.height) else size)
