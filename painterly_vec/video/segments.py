"""A video job cut into segments that paint in parallel, and the cross-fades that join them.

A segment starts at every scene cut (where a painting starts afresh anyway) and, within a long
shot, every ``length`` frames. Where a segment ends inside a shot it paints ``fade`` frames past
its end; over those frames the output fades from its painting to that of the next segment,
which starts fresh there. The plan depends only on the frames and the job's settings, so one
process and a hundred workers paint the same segments and give the same bytes.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import asdict, dataclass

import numpy as np

from ..strokes.model import Painting
from ..strokes.svg import document_head, painting_groups
from .cuts import CUT_HISTORY, scene_change


@dataclass(frozen=True)
class Segment:
    """Frames ``start`` to ``end`` (job frames from 0, end excluded) are this segment's own;
    it paints on to ``stop``, and its first ``fade_in`` frames fade in from the segment before."""

    index: int
    start: int
    end: int
    stop: int
    fade_in: int

    def as_dict(self) -> dict[str, int]:
        return asdict(self)


def scan_cuts(frames: Iterable[np.ndarray]) -> tuple[int, list[int], tuple[int, int]]:
    """The number of frames, the scene cuts among them (the frames that start a new shot, by
    the rule :class:`~painterly_vec.video.painter.VideoPainter` applies frame by frame) and
    the frames' size (width, height)."""
    cuts: list[int] = []
    recent: tuple[float, ...] = ()
    previous = None
    count = 0
    for count, frame in enumerate(frames, start=1):
        if previous is not None:
            change, cut = scene_change(previous, frame, recent)
            recent = (*recent, change)[-CUT_HISTORY:]
            if cut:
                cuts.append(count - 1)
        previous = frame
    size = (0, 0) if previous is None else (previous.shape[1], previous.shape[0])
    return count, cuts, size


# Within a shot, a segment of about this many seconds of video, unless the job says otherwise;
# a shorter clip is cut into up to SHORT_PIECES segments of at least MIN_SECONDS each, so that
# it paints on that many cores. The cut depends on the clip alone, never on the workers: every
# engine paints the same segments and gives the same bytes.
SEGMENT_SECONDS = 10
SHORT_PIECES = 4
MIN_SECONDS = 2


def segment_length(count: int, fps: float, asked: int | None = None) -> int:
    """The frames of a segment within a shot of a clip of ``count`` frames at ``fps``: as
    ``asked``, else about :data:`SEGMENT_SECONDS`, or less to cut a clip shorter than
    :data:`SHORT_PIECES` of them into as many pieces of :data:`MIN_SECONDS` or more as it holds
    (up to that many)."""
    if asked is not None:
        return asked
    full = max(1, round(SEGMENT_SECONDS * fps))
    pieces = min(SHORT_PIECES, max(1, count // max(1, round(MIN_SECONDS * fps))))
    return max(1, min(full, -(-count // pieces)))


def plan_segments(count: int, cuts: Iterable[int], length: int, fade: int) -> list[Segment]:
    """Segments covering ``count`` frames, one starting at each cut and, within a shot, after
    every ``length`` frames, unless a cut comes within ``fade`` frames of there (the segment
    then runs on to the cut). A segment that ends inside a shot paints the next ``fade``
    frames too, as far as there are, never across a cut."""
    if count < 1:
        return []
    cut_set = {c for c in cuts if 0 < c < count}
    starts = [0]
    for frame in range(1, count):
        if frame in cut_set or frame - starts[-1] >= length and not any(
                c in cut_set for c in range(frame + 1, frame + fade + 1)):
            starts.append(frame)
    ends = [*starts[1:], count]
    segments: list[Segment] = []
    for index, (start, end) in enumerate(zip(starts, ends, strict=True)):
        continues = end < count and end not in cut_set
        stop = min(end + fade, count) if continues else end
        fade_in = 0 if index == 0 or start in cut_set else min(segments[-1].stop, end) - start
        segments.append(Segment(index, start, end, stop, fade_in))
    return segments


def check_plan(segments: list[Segment]) -> list[Segment]:
    """``segments`` as read back from a job's plan, if they are what :func:`plan_segments`
    makes (one after another from frame 0, each fading in from the one before); otherwise a
    ValueError saying what is wrong."""
    if not segments:
        raise ValueError("it has no segments")
    for index, segment in enumerate(segments):
        start = 0 if index == 0 else segments[index - 1].end
        reach = 0 if index == 0 else segments[index - 1].stop - start
        if (segment.index != index or segment.start != start
                or not segment.start < segment.end <= segment.stop
                or not 0 <= segment.fade_in <= min(reach, segment.end - start)):
            raise ValueError(f"its segment {index + 1} is out of order")
    return segments


def fade_weight(segment: Segment, frame: int) -> float:
    """The weight of ``segment``'s own painting in one of its fade-in frames (0 < w < 1)."""
    return (frame - segment.start + 1) / (segment.fade_in + 1)


def blend(earlier: np.ndarray, later: np.ndarray, weight: float) -> np.ndarray:
    """``later`` over ``earlier`` at ``weight``, as the faded SVG renders (RGB uint8)."""
    mixed = earlier.astype(np.float32) * (1.0 - weight) + later.astype(np.float32) * weight
    return np.clip(np.rint(mixed), 0, 255).astype(np.uint8)


def faded_svg(earlier: Painting, later: Painting, weight: float) -> str:
    """The SVG of a fade frame: the later painting, and over it the earlier one in a group of
    opacity 1 - ``weight``. Both paint every pixel (their canvas rectangles), so this renders
    as the blend of the two renderings. The earlier painting's ids get a ``fade-`` prefix."""
    lines = [*document_head(later.width, later.height), *painting_groups(later),
             f'<g id="fade" opacity="{1.0 - weight:.4g}">',
             *painting_groups(earlier, prefix="fade-"), "</g>", "</svg>"]
    return "\n".join(lines) + "\n"
