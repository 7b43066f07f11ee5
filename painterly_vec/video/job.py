"""A whole video job: frames in, painted frames out to a video, SVGs and PNGs, resumable.

The job is cut into segments (:mod:`.segments`) that paint on any engine, one process or a
cluster. Its work folder, ``.<output name>.parts`` beside the output, holds the plan (the
settings, the input it was made for and the segments) and, per finished segment, its frames
as a lossless chunk (HuffYUV) and the paintings of its fade frames. A segment's chunk appears
only once the segment is whole, so a job stopped in any way, ``kill -9`` included, goes on with
``resume`` from its finished segments. The video is encoded from the chunks, in order, as
they finish, into a temporary file that replaces the output only when whole: an old video
survives a failed run.

Workers read the input and write the SVG and PNG frames themselves, so every worker must see
the input, the output's folder and the SVG and PNG folders at the same paths (on one machine
they do; on a cluster, a shared folder). Decoded frames are far too large to ship.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import secrets
import shutil
import sys
from collections.abc import Callable
from dataclasses import dataclass
from itertools import islice
from pathlib import Path
from typing import Any

from ..algorithm.settings import PaintSettings, check_no_budget, check_no_refine
from ..base.files import file_identity, write_text_atomic
from ..errors import Setting, VideoError
from ..formats.codecs import Encoding
from ..formats.strokes_npz import save_painting
from ..formats.video_output import VideoOutput
from ..run.engine import Engine, EngineLost, peak_memory_mb
from .encode import Encoder, check_encodable
from .frames import FrameSource
from .painter import VideoPainter, check_at_least, check_coherence
from .parts import (
    FrameWatch,
    chunk_path,
    count_path,
    fade_path,
    kept_for_resume,
    nothing_kept,
    sweep,
    unwritten,
    write_frame,
)
from .segments import Segment, check_plan, plan_segments, scan_cuts, segment_length
from .timeline import Timeline

PLAN_NAME = "plan.json"
FADE_FRAMES = 8
# The least frame the painter takes (as a photo: see formats.images.convert_to_rgb8).
MIN_SIDE = 2
SegmentCallback = Callable[[int, int, int], None]


@dataclass(frozen=True)
class VideoSettings:
    """What a job paints with; a resumed job must use the same.

    ``segment`` is the longest run of frames one painting carries within a shot (None: about
    ten seconds of the video, less in a short clip: :func:`.segments.segment_length`);
    ``fade`` the frames of each cross-fade between two.
    """

    paint: PaintSettings
    coherence: str = "flow"
    keyframe_every: int | None = None
    start: int = 0
    segment: int | None = None
    fade: int = FADE_FRAMES
    refit_colors: bool = False

    def __post_init__(self) -> None:
        # Now, not in a worker once the job has started.
        check_coherence(self.coherence)
        check_no_budget(self.paint, "a video")
        check_no_refine(self.paint, "a video")
        for name, low in (("start", 0), ("keyframe_every", 1), ("segment", 1)):
            check_at_least(name, getattr(self, name), low)

    def fingerprint(self, segment: int) -> str:
        """The settings as a plan records them; with an emphasis map's file, that file's
        size and time of change too, so that a resume notices a changed map."""
        text = (f"seed={self.paint.seed}\ncoherence={self.coherence}\nkeyframe_every="
                f"{self.keyframe_every}\nstart={self.start}\nsegment={segment}\n"
                f"fade={self.fade}\n{self.paint.fingerprint()}")
        if isinstance(self.paint.emphasis, Path):
            text += f"\nemphasis map: {file_identity(self.paint.emphasis)}"
        if self.refit_colors:  # named only when on, so that older plans still resume
            text += "\nrefit_colors=True"
        return text


def input_identity(source: FrameSource) -> str:
    """What names the input: its full path, size and time of change (a folder or a glob: its
    images', as a digest), so that a resume notices another or a changed input."""
    path = Path(source.location)
    if path.is_file():
        return file_identity(path)
    digest = hashlib.sha256()
    for name in source.images:
        status = Path(name).stat()
        digest.update(f"{Path(name).name} {status.st_size} {status.st_mtime_ns}\n".encode())
    return f"{path.absolute()} {len(source.images)} images {digest.hexdigest()[:16]}"


@dataclass(frozen=True)
class SegmentTask:
    """What a worker needs to paint one segment: all paths, nothing decoded."""

    location: str
    settings: VideoSettings
    segment: Segment
    parts: str
    svg_dir: str | None
    png_dir: str | None
    fps: float
    max_pixels: int
    job_id: str
    first_item: int  # the input file (or video frame) number of the segment's first frame
    seek: bool  # a video found evenly timed: sought to its first frame, not read up to it


def paint_segment(task: SegmentTask) -> dict[str, float]:
    """Paint one segment (in a worker): its frames into a chunk, its SVG and PNG frames, and
    the paintings of the frames that fade. Returns its frame and stroke counts."""
    settings, segment, parts = task.settings, task.segment, Path(task.parts)
    painter = VideoPainter.from_settings(settings.paint, coherence=settings.coherence,
                                         keyframe_every=settings.keyframe_every,
                                         detect_cuts=False,
                                         refit_colors=settings.refit_colors)
    source = FrameSource(task.location, task.max_pixels)
    # Straight to the segment's first frame, known from the client's scan: the frames before
    # it are not read (a video is sought past them, or they are grabbed).
    frames = islice(source.frames(0, skip_items=task.first_item, seek=task.seek),
                    segment.stop - segment.start)
    chunk = chunk_path(parts, segment)
    partial = chunk.with_name(f".{chunk.stem}.{secrets.token_hex(4)}{chunk.suffix}")
    strokes = painted = 0
    video = None
    # Unbuffered: each byte is seen by the client's watch at once.
    counter = open(count_path(parts, segment), "wb", buffering=0)  # noqa: SIM115
    try:
        for frame_number, frame in enumerate(frames, start=segment.start):
            _check_still_ours(parts, task.job_id)
            result = painter.step(frame, render=False)
            image = result.painting.render()
            if video is None:
                video = VideoOutput(partial, task.fps, (image.shape[1], image.shape[0]),
                                    chunk=True)
            video.write(image)
            if frame_number < segment.end:  # its own frame, not the next one's fade
                counter.write(b".")
            painted += 1
            strokes += result.painting.stroke_count
            fades = (frame_number < segment.start + segment.fade_in
                     or frame_number >= segment.end)
            if fades:  # written once both segments are painted; the SVG needs the strokes
                if task.svg_dir is not None:
                    save_painting(fade_path(parts, segment, frame_number), result.painting)
                continue
            write_frame(task.svg_dir, task.png_dir, frame_number, result.painting.to_svg(),
                         image)
        if video is None or painted != segment.stop - segment.start:
            raise VideoError(f"input {task.location!r} ended at frame {segment.start + painted}"
                             f" of {segment.stop}; it changed since the job began")
        try:  # whole, or it is not renamed into place: a resume paints it again
            video.finish()
        except VideoError as error:
            raise kept_for_resume(error) from None
        _check_still_ours(parts, task.job_id)
        os.replace(partial, chunk)
    finally:
        counter.close()
        if video is not None:
            video.close()
        partial.unlink(missing_ok=True)
    return {"frames": segment.end - segment.start, "strokes": strokes,
            "peak_mb": peak_memory_mb()}


def _check_still_ours(parts: Path, job_id: str) -> None:
    """A :class:`VideoError` once the job's plan names another job: a worker left running by a
    client that was killed must not write into the job that replaced it."""
    try:
        current = json.loads((parts / PLAN_NAME).read_text(encoding="utf-8")).get("job")
    except (OSError, ValueError):
        current = None
    if current != job_id:
        raise VideoError("the job this segment belongs to was replaced or removed")


class VideoJob:
    """Paints ``source`` into ``output`` (and optional SVG and PNG folders).

    ``workers`` (default: every core), ``scheduler`` or ``executor`` choose the engine as for
    :class:`painterly_vec.run.engine.Engine`; every engine gives the same bytes.
    """

    def __init__(self, source: FrameSource, output: Path, settings: VideoSettings, *,
                 encoding: Encoding | None = None,
                 svg_dir: Path | None = None, png_dir: Path | None = None,
                 frames: int | None = None, resume: bool = False, workers: int | None = None,
                 scheduler: str | None = None, executor: Any = None) -> None:
        self.encoding = encoding or Encoding()
        self.encoding.codec_for(output)  # before any work, not when the video is written
        check_at_least("frames", frames, 1)
        Engine.check(workers=workers, scheduler=scheduler, executor=executor)
        self.source, self.output, self.settings = source, output, settings
        self.svg_dir, self.png_dir, self.limit, self.resume = svg_dir, png_dir, frames, resume
        self.engine_options = {"workers": workers, "scheduler": scheduler, "executor": executor}
        self.parts = output.with_name(f".{output.name}.parts")
        self.segments: list[Segment] = []
        self.done = 0  # frames finished, counting those of a resumed run
        self.painted = 0  # frames painted by this run
        self.cuts = 0
        self.strokes = 0  # strokes over the frames painted by this run
        self.peak_worker_mb = 0.0  # the most memory a process that painted segments held
        self.size = (0, 0)  # the frames' width and height
        self.job_id = secrets.token_hex(8)  # names this job's plan, read by its workers
        self.items: list[int] = []  # per segment, the input number of its first frame
        self.seekable = False  # whether segments seek to their first frame (see FrameSource)
        self.timeline: Timeline | None = None  # each frame's time, known once planned
        self.notes: list[str] = []  # what a person should hear of the outputs (sound dropped)

    @property
    def frame_count(self) -> int:
        return self.segments[-1].end if self.segments else 0

    def run(self, on_segment: SegmentCallback | None = None,
            on_skip: Callable[[int, str], None] | None = None,
            on_frames: Callable[[int], None] | None = None) -> None:
        """Paint every segment not yet finished, then write the video.

        ``on_segment(finished, total, frames)`` is called as segments finish; ``on_skip(frame,
        reason)`` for each unreadable input frame (found by the scan before painting);
        ``on_frames(frames)`` once painting begins and each time a frame is painted, wherever
        (from a thread of the job's: see :class:`~painterly_vec.video.parts.FrameWatch`).
        A run that fails before its first segment is finished leaves no parts folder behind.
        """
        try:
            self._run(on_segment, on_skip, on_frames)
        except BaseException as error:
            if self.resume or any(self.parts.glob("segment_*.nut")):
                raise
            self._remove_parts()
            told = nothing_kept(error)
            if told is error:
                raise
            raise told from None

    def _remove_parts(self) -> None:
        """The parts folder this job made, unless another job has taken it over since."""
        try:
            plan = json.loads((self.parts / PLAN_NAME).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            with contextlib.suppress(OSError):  # made, its plan not yet written: if empty
                self.parts.rmdir()
            return
        if isinstance(plan, dict) and plan.get("job") == self.job_id:
            shutil.rmtree(self.parts, ignore_errors=True)

    def _run(self, on_segment: SegmentCallback | None,
             on_skip: Callable[[int, str], None] | None,
             on_frames: Callable[[int], None] | None) -> None:
        self._plan(on_skip)
        for folder in (self.svg_dir, self.png_dir):
            if folder is not None:
                folder.mkdir(exist_ok=True)
        sweep(self.parts, (self.svg_dir, self.png_dir))  # a run killed before this one
        todo = [s for s in self.segments if not chunk_path(self.parts, s).is_file()]
        finished = len(self.segments) - len(todo)
        self.done = sum(s.end - s.start for s in self.segments
                        if chunk_path(self.parts, s).is_file())
        tasks = [(s.index, (self._task(s),)) for s in todo]
        encoder = Encoder(self)
        try:
            encoder.add_finished()  # a resumed job's segments, while the others paint
            with FrameWatch(self.parts, self.segments, on_frames), \
                    Engine(**self.engine_options) as engine:
                for outcome in engine.run(paint_segment, tasks):
                    if outcome.error is not None:
                        raise outcome.error
                    finished += 1
                    self.done += outcome.result["frames"]
                    self.painted += outcome.result["frames"]
                    self.strokes += outcome.result["strokes"]
                    self.peak_worker_mb = max(self.peak_worker_mb, outcome.result["peak_mb"])
                    encoder.add_finished()
                    if on_segment is not None:
                        on_segment(finished, len(self.segments), self.done)
            encoder.finish()
        except EngineLost as lost:
            if not finished and not self.resume:  # the parts go with the run: nothing to keep
                raise EngineLost(*lost.parts, "; no segment was finished") from None
            raise EngineLost(*lost.parts, f"; {finished} of {len(self.segments)} segments are "
                             "finished and kept (", Setting("resume"), " goes on from them)"
                             ) from None
        except OSError as error:  # a frame's outputs, here or in a worker
            raise unwritten(error) from None
        finally:
            encoder.discard()
        shutil.rmtree(self.parts, ignore_errors=True)

    def _task(self, segment: Segment) -> SegmentTask:
        return SegmentTask(self.source.location, self.settings, segment, str(self.parts),
                           None if self.svg_dir is None else str(self.svg_dir),
                           None if self.png_dir is None else str(self.png_dir), self.source.fps,
                           self.source.max_pixels, self.job_id, self.items[segment.index],
                           self.seekable)

    def _plan(self, on_skip: Callable[[int, str], None] | None) -> None:
        """The segments: read back when resuming, else from a scan of the frames."""
        settings = self.settings
        identity = input_identity(self.source)
        plan_file = self.parts / PLAN_NAME
        if self.resume:
            self._read_plan(plan_file, identity)
            check_encodable(self, self.size)
            return
        count, cuts, size, items, times = self._scan(on_skip)
        if min(size) < MIN_SIDE:
            raise VideoError(f"the frames of {self.source.location!r} are {size[0]} x {size[1]} "
                             f"pixels; a frame needs at least {MIN_SIDE} x {MIN_SIDE}")
        source = self.source
        self.timeline = Timeline.of(source.rate, source.time_base, source.start_time, times)
        check_encodable(self, size)
        length = segment_length(count, source.fps, settings.segment)
        fingerprint = settings.fingerprint(length)
        self.segments = plan_segments(count, cuts, length, settings.fade)
        self.items = [items[segment.start] for segment in self.segments]
        self.seekable = self.source.evenly_timed
        self.cuts = len(cuts)
        shutil.rmtree(self.parts, ignore_errors=True)  # an earlier job's leftovers
        self.parts.mkdir()
        self.size = size
        plan = {"fingerprint": fingerprint, "input": identity, "outputs": self._outputs(),
                "job": self.job_id, "size": list(size), "cuts": cuts, "items": self.items,
                "seekable": self.seekable, "timeline": self.timeline.as_dict(),
                "segments": [s.as_dict() for s in self.segments]}
        write_text_atomic(plan_file, json.dumps(plan, indent=1) + "\n")

    def _scan(self, on_skip: Callable[[int, str], None] | None
              ) -> tuple[int, list[int], tuple[int, int], list[int], list[int]]:
        """The frames' count, shot cuts and size, and each frame's file (or video frame)
        number and time, from one pass over the input."""
        items: list[int] = []
        times: list[int] = []

        def numbered(frames):
            for frame in frames:
                items.append(self.source.last_item)
                times.append(self.source.last_time)
                yield frame

        frames = self.source.frames(self.settings.start, on_skip)
        if self.limit is not None:
            frames = islice(frames, min(self.limit, sys.maxsize))  # more: every frame
        count, cuts, size = scan_cuts(numbered(frames))
        if count == 0:
            raise VideoError(f"input {self.source.location!r} has no frames after frame "
                             f"{self.settings.start}")
        return count, cuts, size, items, times

    def _read_plan(self, plan_file: Path, identity: str) -> None:
        if not plan_file.is_file():
            raise VideoError(f"nothing to resume: no unfinished job for {str(self.output)!r}")
        try:
            plan = json.loads(plan_file.read_text(encoding="utf-8"))
            segments = check_plan([Segment(**s) for s in plan["segments"]])
            cuts = list(plan["cuts"])
            width, height = (int(v) for v in plan["size"])
            items = [int(v) for v in plan["items"]]
            seekable = plan.get("seekable") is True
            timeline = Timeline.from_dict(plan["timeline"])
            if (min(width, height) < MIN_SIDE or width * height > self.source.max_pixels
                    or len(items) != len(segments) or min(items) < 0):
                raise ValueError("its size or frame numbers are out of range")
            if len(timeline.times) != segments[-1].end:
                raise ValueError(f"it times {len(timeline.times)} frames, not "
                                 f"{segments[-1].end}")
            length = segment_length(segments[-1].end, self.source.fps, self.settings.segment)
            same = (plan["fingerprint"] == self.settings.fingerprint(length),
                    plan["input"] == identity, plan["outputs"] == self._outputs())
        except (OSError, ValueError, KeyError, TypeError, ArithmeticError) as error:
            raise VideoError(f"cannot read the job's plan {str(plan_file)!r}: {error}; paint "
                             "again without ", Setting("resume")) from None
        if not same[1]:
            raise VideoError(f"the unfinished job for {str(self.output)!r} painted another "
                             f"input ({plan['input'].split(' ')[0]}); resume with that one")
        if not same[0]:
            raise VideoError(f"the unfinished job for {str(self.output)!r} was painted with "
                             "other settings (", Setting("style"), ", ", Setting("seed"), ", ",
                             Setting("coherence"), ", ", Setting("keyframe_every"), ", ",
                             Setting("start"), ", ", Setting("segment"), ", ",
                             Setting("emphasis"), " or the working size); resume with those")
        if not same[2]:
            raise VideoError(f"the unfinished job for {str(self.output)!r} was asked for "
                             "other outputs (", Setting("frames"), ", ", Setting("svg_dir"), ", ",
                             Setting("png_dir"), "); resume with those")
        self.segments, self.cuts = segments, len(cuts)
        self.size, self.items, self.seekable = (width, height), items, seekable
        self.timeline = timeline
        # A new id for the resumed job: workers of the stopped one, if any still run, stop.
        write_text_atomic(plan_file, json.dumps(plan | {"job": self.job_id}, indent=1) + "\n")

    def _outputs(self) -> dict[str, Any]:
        """What the job writes besides its video: a resume must write the same."""
        folders = {"svg_dir": self.svg_dir, "png_dir": self.png_dir}
        return {"frames": self.limit} | {key: None if folder is None else str(folder.absolute())
                                         for key, folder in folders.items()}
