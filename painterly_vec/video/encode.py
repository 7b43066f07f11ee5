"""The video of a job, encoded by the client from the segments' chunks as they finish.

A thread decodes the next blocks of a lossless chunk (HuffYUV decodes 1080p at about 50
frames a second here) while the encoder writes the current one: one thread, reading each
chunk straight through. Each frame keeps its time from the input, and the input's sound over
the painted span is muxed beside the frames (:mod:`~painterly_vec.formats.sound`).
"""

from __future__ import annotations

import os
import secrets
from collections import deque
from collections.abc import Iterable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..base.files import write_failure
from ..errors import Setting, VideoError
from ..formats.codecs import SHORT_FRAMES, container_for
from ..formats.sound import Soundtrack
from ..formats.strokes_npz import load_painting
from ..formats.video_output import VideoOutput, chunk_frames, read_frames
from .parts import chunk_path, fade_path, kept_for_resume, write_frame
from .segments import Segment, blend, fade_weight, faded_svg

if TYPE_CHECKING:
    from .job import VideoJob

# Frames decoded at a time, and blocks decoded ahead of the one being encoded: at most
# (BLOCKS_AHEAD + 1) x BLOCK_FRAMES decoded frames are held (6 MB each at 1080p), and the
# frames a segment paints past its end until the next one fades in over them.
BLOCK_FRAMES = 8
BLOCKS_AHEAD = 2


def check_encodable(job: VideoJob, size: tuple[int, int]) -> None:
    """Fail now, not after painting, if the job's video or its chunks cannot be encoded: the
    codec's least size (:meth:`~painterly_vec.formats.codecs.Codec.check_size`), a frame of
    each written and read back, and the longest time between two frames, which an MP4 or AVI
    bounds (:meth:`~painterly_vec.formats.codecs.Container.longest_gap`)."""
    output, timeline = job.output, job.timeline
    assert timeline is not None  # the job is planned
    job.encoding.codec_for(output).check_size(*size)
    for suffix, chunk, what in ((output.suffix, False, ""), (".nut", True, " (its lossless "
                                                                          "segments)")):
        try:
            _probe(job, suffix, size, chunk)
        except VideoError:
            cause = write_failure(output.parent)
            raise VideoError(f"cannot encode {str(output)!r}{what} at {size[0]} x {size[1]} in "
                             f"{str(output.parent)!r}{'' if cause is None else ': ' + cause}"
                             ) from None
    times = np.asarray(timeline.times, np.int64)
    longest = container_for(output).longest_gap(timeline.time_base)
    if len(times) < 2 or longest is None:
        return
    after = int(np.argmax(np.diff(times)))
    gap = (times[after + 1] - times[after]) * timeline.time_base
    if gap > longest:
        raise VideoError(f"{str(output)!r} cannot hold the frames painted {after + 1} and "
                         f"{after + 2}, {float(gap):,.3f} s apart in the input: a "
                         f"{output.suffix} holds {float(longest):,.3f} s between two frames "
                         "timed so; paint the frames before the gap (",
                         Setting("frames", str(after + 1)), ") or into a .mkv")


def _probe(job: VideoJob, suffix: str, size: tuple[int, int], chunk: bool) -> None:
    """A black frame written to a file beside the output as the job's video will be (as
    short, or three frames long), read back, then removed."""
    timeline = job.timeline
    assert timeline is not None  # the job is planned
    probe = job.output.with_name(f".{job.output.stem}.{secrets.token_hex(4)}{suffix}")
    try:
        frames = min(len(timeline.times), SHORT_FRAMES)
        with VideoOutput(probe, timeline.rate, size, encoding=job.encoding, chunk=chunk,
                         frames=frames) as video:
            for _ in range(frames):
                video.write(np.zeros((size[1], size[0], 3), np.uint8))
            video.finish()
    finally:
        probe.unlink(missing_ok=True)


class Encoder:
    """The job's video, encoded from the segments' chunks in order as soon as each and those
    before it are finished (while later ones still paint), into a file in the parts folder that
    :meth:`finish` renames over the output; the fade frames' outputs are written on the way."""

    def __init__(self, job: VideoJob) -> None:
        self.job = job
        # In the parts folder, beside the output: a hard stop leaves nothing outside it, and
        # the rename stays within one file system.
        self.target = job.parts / f"video{job.output.suffix}"
        self.width, self.height = job.size
        assert job.timeline is not None  # the job is planned
        self.timeline = job.timeline
        self.video: VideoOutput | None = None
        self.next = 0  # the first segment not yet encoded
        self.held: dict[int, np.ndarray] = {}  # the last segment's frames past its end
        # One thread, so that a chunk's blocks are read in order from one open capture.
        self._decoder = ThreadPoolExecutor(1, thread_name_prefix="decode")
        self._reading: tuple[Segment, Any, Any] | None = None  # the decoder thread's own

    def add_finished(self) -> None:
        segments = self.job.segments
        ready = self.next
        while ready < len(segments) and chunk_path(self.job.parts, segments[ready]).is_file():
            ready += 1
        blocks = ((segment, first) for segment in segments[self.next : ready]
                  for first in range(0, segment.stop - segment.start, BLOCK_FRAMES))
        for (segment, first), frames in self._decoded(blocks):
            for frame, image in enumerate(frames, start=segment.start + first):
                self._add(segment, frame, image)
            if segment.start + first + len(frames) == segment.stop:
                self.next = segment.index + 1  # this segment is encoded whole

    def _decoded(self, blocks: Iterable[tuple[Segment, int]]
                 ) -> Iterator[tuple[tuple[Segment, int], list[np.ndarray]]]:
        """Each block with its frames, in order, the next ones decoding meanwhile."""
        pending: deque[tuple[tuple[Segment, int], Future]] = deque()
        try:
            for block in blocks:
                pending.append((block, self._decoder.submit(self._read, *block)))
                if len(pending) > BLOCKS_AHEAD:
                    done, future = pending.popleft()
                    yield done, future.result()
            while pending:
                done, future = pending.popleft()
                yield done, future.result()
        finally:  # stopped early: the blocks not yet decoded are not wanted
            for _, future in pending:
                future.cancel()

    def _read(self, segment: Segment, first: int) -> list[np.ndarray]:
        """The block of a segment's chunk from its frame ``first`` (counted in the segment),
        RGB, without the chunk's padding. In the decoder thread, block after block."""
        damaged = VideoError(f"segment {segment.index + 1} of the job is damaged; paint it "
                             "again without ", Setting("resume"))
        if first == 0:
            self._close_chunk()
            try:  # a chunk of nothing, or of other bytes, is no video at all
                container = read_frames(chunk_path(self.job.parts, segment))
            except VideoError:
                raise damaged from None
            self._reading = (segment, container, chunk_frames(container))
        assert self._reading is not None and self._reading[0] == segment
        frames = self._reading[2]
        count = min(BLOCK_FRAMES, segment.stop - segment.start - first)
        block = []
        for _ in range(count):
            rgb = next(frames, None)
            if rgb is None or rgb.shape[:2] != (self.height, self.width):
                raise damaged
            block.append(rgb)
        if first + count == segment.stop - segment.start:
            self._close_chunk()
        return block

    def _close_chunk(self) -> None:
        if self._reading is not None:
            self._reading[1].close()
            self._reading = None

    def _add(self, segment: Segment, frame: int, image: np.ndarray) -> None:
        if frame >= segment.end:
            self.held[frame] = image
            return
        if frame < segment.start + segment.fade_in:
            image = self._fade(segment, frame, self.held.pop(frame), image)
        if self.video is None:
            self.video = self._open(image)
        self.video.write(image, self.timeline.times[frame])

    def _open(self, image: np.ndarray) -> VideoOutput:
        """The output video, its sound the input's over the frames painted (if asked for)."""
        job, timeline = self.job, self.timeline
        sound = None
        if job.encoding.audio and not job.source.images:
            sound = Soundtrack(job.source.location, timeline.start, timeline.end, job.notes)
        return VideoOutput(self.target, timeline.rate, (image.shape[1], image.shape[0]),
                           encoding=job.encoding, time_base=timeline.time_base, sound=sound,
                           frames=len(timeline.times))

    def _fade(self, segment: Segment, frame: int, earlier_image: np.ndarray,
              later_image: np.ndarray) -> np.ndarray:
        weight = fade_weight(segment, frame)
        image = blend(earlier_image, later_image, weight)
        job = self.job
        svg = ""
        if job.svg_dir is not None:
            before = job.segments[segment.index - 1]
            svg = faded_svg(load_painting(fade_path(job.parts, before, frame)),
                            load_painting(fade_path(job.parts, segment, frame)), weight)
        write_frame(None if job.svg_dir is None else str(job.svg_dir),
                    None if job.png_dir is None else str(job.png_dir), frame, svg, image)
        return image

    def finish(self) -> None:
        if self.video is None or self.next < len(self.job.segments):
            raise VideoError("the job's segments are not all finished")
        try:
            self.video.finish()
        except VideoError as error:
            raise kept_for_resume(error) from None
        os.replace(self.target, self.job.output)
        self._decoder.shutdown()

    def discard(self) -> None:
        """Close and remove the temporary video (nothing is left once it was renamed)."""
        self._decoder.shutdown(wait=True, cancel_futures=True)
        self._close_chunk()
        if self.video is not None:
            self.video.close()
        Path(self.target).unlink(missing_ok=True)
