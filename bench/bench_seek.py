"""Benchmark of a video segment's start: reaching frame k of a video file by grabbing every
frame before it, or by a seek (what a segment of an evenly timed video does).

Writes a 1280 x 720 pan in each codec the video command writes, then prints, per codec and
first frame, the seconds to the segment's first frame both ways and whether they are the same
frame. One thread. Run:

    python bench/bench_seek.py [--frames 300] [--size 1280x720]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import cv2

sys.path.insert(0, str(Path(__file__).parent))
from bench_video import pan_zoom  # noqa: E402

from painterly_vec.video.frames import FOURCC, FrameSource, VideoOutput  # noqa: E402


def first_frame(path: Path, item: int, seek: bool) -> tuple[float, bytes]:
    started = time.perf_counter()
    frame = next(FrameSource(path).frames(skip_items=item, seek=seek))
    return time.perf_counter() - started, frame.tobytes()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--size", default="1280x720")
    args = parser.parse_args()
    cv2.setNumThreads(1)
    size = tuple(int(v) for v in args.size.split("x"))
    frames = pan_zoom(size, args.frames)
    print(f"{size[0]} x {size[1]}, {args.frames} frames; seconds to a segment's first frame")
    print(f"{'codec':<6} {'frame':>6} {'grab':>7} {'seek':>7}  same frame  evenly timed")
    with tempfile.TemporaryDirectory() as folder:
        for suffix, codec in FOURCC.items():
            path = Path(folder) / f"pan{suffix}"
            with VideoOutput(path, 25.0, size) as video:
                for frame in frames:
                    video.write(frame)
            source = FrameSource(path)
            for _ in source.frames():
                pass
            for item in (args.frames // 3, args.frames - 10):
                grabbed, a = first_frame(path, item, seek=False)
                sought, b = first_frame(path, item, seek=True)
                print(f"{codec:<6} {item:>6} {grabbed:7.3f} {sought:7.3f}  {a == b!s:<10}  "
                      f"{source.evenly_timed}")


if __name__ == "__main__":
    main()
