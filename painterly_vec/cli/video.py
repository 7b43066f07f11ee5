"""The video subcommand: its options, checks and progress around :mod:`painterly_vec.video.job`."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import TYPE_CHECKING

from ..base.text import printable
from ..export.option_table import BY_NAME
from .common import (
    PROG,
    add_engine_options,
    add_max_pixels,
    add_paint_options,
    check_folder,
    check_output,
    paint_settings,
    quiet_dask_logs,
)
from .emphasis import check_emphasis_file, emphasis_inputs
from .progress import Reporter

if TYPE_CHECKING:  # the video modules import OpenCV when they run, not when the CLI starts
    from ..video.frames import FrameSource
    from ..video.job import VideoJob, VideoSettings


# The table's --emphasis, over every frame.
EMPHASIS_HELP = BY_NAME["emphasis"].help.replace("over the photo", "over every frame")


def add_video_parser(commands) -> None:
    video = commands.add_parser("video", help="paint every frame of a video, coherent in time")
    video.add_argument("input", help="a video file, a folder of numbered images or a glob of them")
    video.add_argument("-o", "--output", required=True, type=Path,
                       help="the video to write: .mp4 (H.264), .webm (VP9), .mov (ProRes "
                            "422), .mkv (FFV1, lossless) or .avi (MJPEG), with the input's "
                            "sound")
    encoding = video.add_argument_group("encoding")
    encoding.add_argument("--codec", help="another codec the container holds: h264, hevc or "
                                          "av1 in .mp4; vp9 or av1 in .webm; prores, h264 or "
                                          "hevc in .mov; ffv1, h264, hevc, vp9 or av1 in .mkv")
    encoding.add_argument("--crf", type=int, metavar="N",
                          help="constant quality, lower is better (default: h264 15, hevc 22, "
                               "vp9 and av1 30)")
    encoding.add_argument("--preset", help="the encoder's speed (h264: ultrafast ... veryslow, "
                                           "default veryfast; hevc: the same, default medium; "
                                           "vp9: 0-8, default 4; av1: 0-13, default 8) or "
                                           "ProRes's profile (proxy, lt, standard, hq)")
    encoding.add_argument("--no-audio", action="store_true",
                          help="leave the input's sound out")
    add_paint_options(video, leave_out=("strokes", "refine"),
                      helps={"emphasis": EMPHASIS_HELP})
    video.add_argument("--svg-dir", type=Path, metavar="DIR",
                       help="write frame_000001.svg ... into DIR")
    video.add_argument("--png-dir", type=Path, metavar="DIR", help="write lossless PNG frames")
    video.add_argument("--coherence", default="flow",
                       help="how a frame follows the last: flow (default), paint-over or "
                            "independent")
    video.add_argument("--start", type=int, default=0, metavar="N",
                       help="skip the first N frames of the input")
    video.add_argument("--frames", type=int, metavar="N", help="paint at most N frames")
    video.add_argument("--resume", action="store_true",
                       help="go on with the unfinished job for this output, from its finished "
                            "segments")
    video.add_argument("--refit-colors", action="store_true",
                       help="give each frame's strokes the colours the frame has where they "
                            "show (their places as without)")
    video.add_argument("--keyframe-every", type=int, metavar="N",
                       help="start a fresh painting every N frames")
    video.add_argument("--segment", type=int, metavar="N",
                       help="paint a long shot in segments of N frames, in parallel, joined by "
                            "cross-fades (default: about 10 seconds of video; a clip under 40 s "
                            "in up to 4 segments of 2 s or more)")
    video.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    add_max_pixels(video)
    add_engine_options(video)


def cmd_video(args: argparse.Namespace) -> int:
    """The video subcommand: checks every option and output, then paints the job with its
    progress on a terminal and a summary line at the end."""
    from ..formats.codecs import Encoding
    from ..video.frames import FrameSource
    from ..video.job import VideoJob
    from ..video.painter import check_at_least

    encoding = Encoding(codec=args.codec, crf=args.crf, preset=args.preset,
                        audio=not args.no_audio)
    encoding.codec_for(args.output)  # before the frames are opened
    check_at_least("frames", args.frames, 1)
    settings = _settings(args)
    source = FrameSource(args.input, args.max_pixels)
    _prepare_outputs(args, source)
    if args.scheduler is not None:
        quiet_dask_logs()
    job = VideoJob(source, args.output, settings, encoding=encoding, svg_dir=args.svg_dir,
                   png_dir=args.png_dir, frames=args.frames, resume=args.resume,
                   workers=args.workers, scheduler=args.scheduler)
    reporter = Reporter(args.quiet)
    started = time.perf_counter()
    _run(job, reporter)
    elapsed = time.perf_counter() - started
    for note in dict.fromkeys(job.notes):
        reporter.note(f"{PROG}: warning: {note}")
    reporter.note(_summary(args, job, source.skipped, elapsed))
    return 0


def _settings(args: argparse.Namespace) -> VideoSettings:
    """The job's settings from the options (the style resolved and checked)."""
    from ..video.job import VideoSettings

    return VideoSettings(paint_settings(args), coherence=args.coherence,
                         keyframe_every=args.keyframe_every, start=args.start,
                         segment=args.segment, refit_colors=args.refit_colors)


def _prepare_outputs(args: argparse.Namespace, source: FrameSource) -> None:
    """Checks the output video, the emphasis file and the frame folders, and makes the
    folders: all are checked before any is made."""
    given = Path(args.input)
    check_output(args.output, args.output.suffix.lower(), "-o",
                 ([given] if given.exists() else []) + emphasis_inputs(args))
    check_emphasis_file(args)
    # Frames from a folder or a glob are image files: never write into their folders.
    folders = [(option, folder) for option, folder in
               (("--svg-dir", args.svg_dir), ("--png-dir", args.png_dir)) if folder is not None]
    for option, folder in folders:
        check_folder(folder, option, source.folders)
    for _, folder in folders:
        folder.mkdir(exist_ok=True)


def _run(job: VideoJob, reporter: Reporter) -> None:
    """Runs the job, its frames counted as they are painted (a line a segment off a terminal)
    and each unreadable frame warned of; an interrupt is raised again saying how much is
    finished and kept."""
    steps = [reporter.step("video: reading the frames (scene cuts, times)")]
    progress = reporter.count("video", "frames")

    def on_frames(done: int) -> None:
        steps[-1].close()
        progress.start(job.frame_count, done)
        progress.update(done)
        # What is left: the last fades, encoding, the sound (a log keeps its segment lines).
        if done == job.frame_count and reporter.terminal:
            progress.close()
            steps.append(reporter.step("video: every frame painted; encoding the video"))

    def on_segment(finished: int, total: int, frames: int) -> None:
        progress.update(frames)
        progress.milestone(f"segment {finished}/{total}")

    def on_skip(readable_before: int, reason: str) -> None:
        # Counted from 1 as the frame files are: the unreadable frame follows frame N.
        where = (f"after input frame {readable_before}" if readable_before
                 else "before the first input frame")
        reporter.note(f"{PROG}: warning: skipped an unreadable frame {where}: {reason}")

    try:
        job.run(on_segment, on_skip, on_frames)
    except KeyboardInterrupt:
        if not job.segments:  # stopped while the frames were scanned: no plan was written
            raise KeyboardInterrupt("interrupted before painting began") from None
        if not job.done and not job.resume:  # the job's parts were taken away with it
            raise KeyboardInterrupt("interrupted before a segment was finished; nothing is "
                                    "kept to resume") from None
        raise KeyboardInterrupt(f"interrupted; {job.done} of {job.frame_count} frames are "
                                "finished; --resume goes on from there") from None
    finally:
        steps[-1].close()
        progress.close()


def _summary(args: argparse.Namespace, job: VideoJob, skipped: int, elapsed: float) -> str:
    """The line a finished video job ends with: what it painted, how fast, where."""
    rate = job.painted / elapsed if elapsed > 0 else 0.0
    extras = "".join(f", {folder}" for folder in (args.svg_dir, args.png_dir) if folder)
    notes = f", {job.cuts} scene cuts" if job.cuts else ""
    notes += f", {skipped} unreadable frames skipped" if skipped else ""
    notes += f", at most {job.peak_worker_mb:.0f} MB a worker" if job.painted else ""
    mean = job.strokes / job.painted if job.painted else 0
    segments = f"{len(job.segments)} segment{'s' if len(job.segments) != 1 else ''}"
    frames = f"{job.painted} frame{'s' if job.painted != 1 else ''}"
    style = printable(job.settings.paint.style.name)
    return (f"{PROG}: painted {frames} in {segments} ({style}, {args.coherence}): "
            f"{mean:.0f} strokes per frame, {rate:.2f} frames/s{notes} -> {args.output}{extras}")
