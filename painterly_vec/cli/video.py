"""The video subcommand: its options, checks and progress around :mod:`painterly_vec.video.job`."""

from __future__ import annotations

import argparse
import glob
import sys
import time
from pathlib import Path

from ..errors import InputError
from .common import (
    PROG,
    UsageError,
    add_style_options,
    check_folder,
    check_output,
    duration,
    resolve_style,
)


def add_video_parser(commands) -> None:
    video = commands.add_parser("video", help="paint every frame of a video, coherent in time")
    video.add_argument("input", help="a video file, a folder of numbered images or a glob of them")
    video.add_argument("-o", "--output", required=True, type=Path,
                       help="the video to write: .mp4 (mp4v), .avi (MJPG), .mkv (FFV1, "
                            "lossless) or .webm (VP8)")
    add_style_options(video)
    video.add_argument("--svg-dir", type=Path, metavar="DIR",
                       help="write frame_000001.svg ... (and the state --resume needs) into DIR")
    video.add_argument("--png-dir", type=Path, metavar="DIR", help="write lossless PNG frames")
    video.add_argument("--coherence", choices=("flow", "paint-over", "independent"),
                       default="flow", help="how a frame follows the last (default: flow)")
    video.add_argument("--start", type=int, default=0, metavar="N",
                       help="skip the first N frames of the input")
    video.add_argument("--frames", type=int, metavar="N", help="paint at most N frames")
    video.add_argument("--resume", action="store_true",
                       help="continue after the last finished frame in --svg-dir")
    video.add_argument("--keyframe-every", type=int, metavar="N",
                       help="start a fresh painting every N frames")
    video.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def cmd_video(args: argparse.Namespace) -> int:
    from ..video.frames import FOURCC, FrameSource
    from ..video.job import VideoJob, VideoSettings

    for option, value, low in (("--start", args.start, 0), ("--frames", args.frames, 1),
                               ("--keyframe-every", args.keyframe_every, 1)):
        if value is not None and value < low:
            raise UsageError(f"{option} {value} must be at least {low}")
    if args.resume and args.svg_dir is None:
        raise UsageError("--resume needs the --svg-dir of the run it continues")
    suffix = args.output.suffix.lower()
    if suffix not in FOURCC:
        raise UsageError(f"-o {str(args.output)!r} must end in {', '.join(FOURCC)}")
    given = Path(args.input)
    is_glob = not given.exists() and any(c in args.input for c in "*?[")
    if not given.exists() and not is_glob:
        raise InputError(f"input {args.input!r} does not exist")
    inputs = [given] if given.exists() else []
    check_output(args.output, suffix, "-o", inputs)
    # Frames from a folder or a glob are image files: never write into their folders.
    if is_glob:
        frame_folders = sorted({Path(match).parent for match in glob.glob(args.input)})
    else:
        frame_folders = [] if given.is_file() else [given]
    folders = [(option, folder) for option, folder in
               (("--svg-dir", args.svg_dir), ("--png-dir", args.png_dir)) if folder is not None]
    for option, folder in folders:
        check_folder(folder, option, frame_folders)
    settings = VideoSettings(style=resolve_style(args.style, args.set), seed=args.seed,
                             coherence=args.coherence, keyframe_every=args.keyframe_every,
                             start=args.start)
    source = FrameSource(args.input)
    for option, folder in folders:
        if not (args.resume and option == "--svg-dir"):  # a resumed run's folder has its state
            folder.mkdir(exist_ok=True)
    job = VideoJob(source, args.output, settings, svg_dir=args.svg_dir, png_dir=args.png_dir,
                   frames=args.frames, resume=args.resume)
    show = not args.quiet and sys.stderr.isatty()
    limits = [n for n in (source.frame_count and max(0, source.frame_count - args.start),
                          args.frames) if n]
    total = min(limits) if limits else None
    started = time.perf_counter()
    first_done: list[int] = []

    def on_frame(number: int, result) -> None:
        first_done.append(number)
        if show:
            rate = len(first_done) / (time.perf_counter() - started)
            left = f", {duration((total - number) / rate)} left" if total else ""
            sys.stderr.write(f"\rframe {number}/{total or '?'}: {rate:.2f} frames/s{left}\033[K")
            sys.stderr.flush()

    def on_skip(position: int, reason: str) -> None:
        if not args.quiet:
            print(f"\n{PROG}: warning: skipped frame {position}: {reason}" if show else
                  f"{PROG}: warning: skipped frame {position}: {reason}", file=sys.stderr)

    job.run(on_frame, on_skip)
    elapsed = time.perf_counter() - started
    if show:
        sys.stderr.write("\r\033[K")
    if not args.quiet:
        painted = len(first_done)
        rate = painted / elapsed if elapsed > 0 else 0.0
        extras = "".join(f", {folder}" for folder in (args.svg_dir, args.png_dir) if folder)
        notes = f", {job.cuts} scene cuts" if job.cuts else ""
        notes += f", {source.skipped} unreadable frames skipped" if source.skipped else ""
        mean = job.strokes / painted if painted else 0
        print(f"{PROG}: painted {painted} frames ({settings.style.name}, {args.coherence}): "
              f"{mean:.0f} strokes per frame, {rate:.2f} frames/s{notes} -> "
              f"{args.output}{extras}", file=sys.stderr)
    return 0
