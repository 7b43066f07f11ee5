"""Benchmark of a video job's last step: the client decoding the segments' lossless chunks and
encoding the output video (the fades between segments blended on the way).

Writes ``--segments`` chunks of ``--frames`` frames each, as painting workers do, then times
the job's encoder over them and prints frames a second. Run:

    python bench/bench_encode.py [--size 1920x1080] [--segments 4] [--frames 48]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

import cv2

sys.path.insert(0, str(Path(__file__).parent))
from bench_video import pan_zoom  # noqa: E402

from painterly_vec.video.encode import Encoder  # noqa: E402
from painterly_vec.video.frames import VideoOutput  # noqa: E402
from painterly_vec.video.parts import CHUNK_CODEC, chunk_path  # noqa: E402
from painterly_vec.video.segments import plan_segments  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1920x1080")
    parser.add_argument("--segments", type=int, default=4)
    parser.add_argument("--frames", type=int, default=48)
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    total = args.segments * args.frames
    segments = plan_segments(total, [], args.frames, 8)
    frames = pan_zoom((width, height), max(s.stop for s in segments))
    with tempfile.TemporaryDirectory() as folder:
        parts = Path(folder)
        for segment in segments:
            with VideoOutput(chunk_path(parts, segment), 25.0, (width, height),
                             codec=CHUNK_CODEC) as video:
                for frame in frames[segment.start : segment.stop]:
                    video.write(frame)
        # The encoder needs only these of its job; no SVG or PNG folders, so no fade files.
        job = SimpleNamespace(parts=parts, output=parts / "out.mp4", size=(width, height),
                              segments=segments, source=SimpleNamespace(fps=25.0),
                              svg_dir=None, png_dir=None)
        started = time.perf_counter()
        encoder = Encoder(job)
        try:
            encoder.add_finished()
            encoder.finish()
        finally:
            encoder.discard()
        elapsed = time.perf_counter() - started
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print(f"{width} x {height}, {args.segments} segments of {args.frames} frames, {cores} cores,"
          f" OpenCV {cv2.__version__}: {total} frames encoded in {elapsed:.2f} s, "
          f"{total / elapsed:.1f} frames a second")


if __name__ == "__main__":
    main()
