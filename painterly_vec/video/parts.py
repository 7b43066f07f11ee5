"""The files of a video job: each segment's lossless chunk, fade paintings and count of frames
painted in the job's parts folder, and each finished frame's SVG and PNG."""

from __future__ import annotations

import contextlib
import re
import threading
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

from ..base.files import os_reason, write_bytes_atomic, write_text_atomic
from ..errors import Setting, VideoError
from ..formats.images import encode_png
from .segments import Segment


def chunk_path(parts: Path, segment: Segment) -> Path:
    """A segment's frames, lossless (see :data:`.output.CHUNK_CODEC`)."""
    return parts / f"segment_{segment.index:05d}.nut"


def count_path(parts: Path, segment: Segment) -> Path:
    """A byte for each of a segment's own frames painted so far: the job's progress, read by
    the client wherever the segment runs (a worker process, a cluster's shared folder)."""
    return parts / f"segment_{segment.index:05d}.count"


def frames_painted(parts: Path, segments: list[Segment]) -> int:
    """The frames of ``segments`` painted so far: a finished segment's all, another's as its
    count says (at most its own frames: a worker of a stopped job may have counted on)."""
    total = 0
    for segment in segments:
        own = segment.end - segment.start
        if chunk_path(parts, segment).is_file():
            total += own
            continue
        with contextlib.suppress(OSError):  # no count: not begun
            total += min(own, count_path(parts, segment).stat().st_size)
    return total


# How often a job's watch reads its segments' counts.
WATCH_SECONDS = 0.2


class FrameWatch:
    """While in its ``with``, ``on_frames(count)`` hears the frames painted of a job's
    ``segments`` each time the count rises (once at the start, once more at the end), from a
    thread of its own that reads the counts every :data:`WATCH_SECONDS`: ``on_frames`` must
    be thread-safe."""

    def __init__(self, parts: Path, segments: list[Segment],
                 on_frames: Callable[[int], None] | None) -> None:
        self.parts, self.segments, self.on_frames = parts, segments, on_frames
        self.stopped = threading.Event()
        self.seen = -1
        self.thread = threading.Thread(target=self._watch, name="painterly-vec-frame-watch",
                                       daemon=True)

    def _watch(self) -> None:
        while True:
            self._read()
            if self.stopped.wait(WATCH_SECONDS):
                return

    def _read(self) -> None:
        assert self.on_frames is not None
        count = frames_painted(self.parts, self.segments)
        if count > self.seen:
            self.on_frames(count)
            self.seen = count

    def __enter__(self) -> FrameWatch:
        if self.on_frames is not None:
            for segment in self.segments:  # a stopped run's counts of unfinished segments
                if not chunk_path(self.parts, segment).is_file():
                    count_path(self.parts, segment).unlink(missing_ok=True)
            self.thread.start()
        return self

    def __exit__(self, *exception: object) -> None:
        self.stopped.set()
        if self.thread.is_alive():
            self.thread.join()
            self._read()  # the frames painted since the last read


_KEPT = "; the finished segments are kept: free space, then "


def kept_for_resume(error: VideoError) -> VideoError:
    """``error`` (a segment or the video not written whole) telling that the finished
    segments are kept for a resume once the cause, a full disk say, is put right."""
    return VideoError(*error.parts, _KEPT, Setting("resume"))


def nothing_kept(error: BaseException) -> BaseException:
    """``error`` of a run that finished no segment (its parts folder is taken away with it)
    telling so, in place of :func:`kept_for_resume`'s word; any other error as it is."""
    parts = error.parts if isinstance(error, VideoError) else ()
    if len(parts) < 2 or parts[-1] != Setting("resume") or not str(parts[-2]).endswith(_KEPT):
        return error
    return VideoError(*parts[:-2], str(parts[-2])[: -len(_KEPT)], "; no segment was finished")


def unwritten(error: OSError) -> VideoError:
    """A frame, fade painting or plan a job could not write, as :func:`kept_for_resume`."""
    where = f" {str(error.filename)!r}" if error.filename else ""
    return kept_for_resume(VideoError(f"cannot write{where}: {os_reason(error)}"))


# A frame's temporary, as base.files names it: ".frame_000007.svg.1a2b3c4d.tmp".
_FRAME_TEMPORARY = re.compile(r"\.frame_\d{6,}\.(svg|png)\.[0-9a-f]{8}\.tmp")


def sweep(parts: Path, folders: Iterable[Path | None]) -> None:
    """Take away what the processes of a stopped run left half written: killed hard (``kill
    -9``, or a worker ended with its client), a temporary is never renamed nor removed, and
    each resume would leave more (a segment's chunk is as large as its frames, lossless).
    The parts folder's hidden files (chunks and fade paintings being written) and the frame
    folders' temporary frames go; nothing else there is touched."""
    for partial in parts.glob(".segment_*"):
        partial.unlink(missing_ok=True)
    for folder in folders:
        for path in () if folder is None else folder.glob(".frame_*.tmp"):
            if _FRAME_TEMPORARY.fullmatch(path.name):
                path.unlink(missing_ok=True)


def fade_path(parts: Path, segment: Segment, frame: int) -> Path:
    return parts / f"segment_{segment.index:05d}_frame_{frame:06d}.npz"


def frame_name(number: int, suffix: str) -> str:
    """``frame_000001.svg`` for the first frame painted."""
    return f"frame_{number:06d}{suffix}"


def write_frame(svg_dir: str | None, png_dir: str | None, frame: int, svg: str,
                image: np.ndarray) -> None:
    """Frame ``frame`` (from 0)'s SVG and PNG, into the folders given."""
    if svg_dir is not None:
        write_text_atomic(Path(svg_dir) / frame_name(frame + 1, ".svg"), svg)
    if png_dir is not None:
        write_bytes_atomic(Path(png_dir) / frame_name(frame + 1, ".png"), encode_png(image))
