"""Benchmark of the video's encoders: frames a second, bits a pixel and the difference to the
painted frames, for every codec at 720p and 1080p, and the job's last step (the client
decoding the segments' lossless chunks and encoding the output from them).

The frames are painted (Impressionist, the video mode's flow coherence) from a camera panning
and zooming over the astronaut, so the encoders see what a job hands them. Run:

    python bench/bench_encode.py [--sizes 1280x720,1920x1080] [--frames 24]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from fractions import Fraction
from pathlib import Path
from types import SimpleNamespace

import av
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from bench_video import pan_zoom  # noqa: E402

from painterly_vec.formats.codecs import CONTAINERS, Encoding  # noqa: E402
from painterly_vec.formats.video_output import VideoOutput  # noqa: E402
from painterly_vec.video.encode import Encoder  # noqa: E402
from painterly_vec.video.painter import VideoPainter  # noqa: E402
from painterly_vec.video.parts import chunk_path  # noqa: E402
from painterly_vec.video.segments import plan_segments  # noqa: E402
from painterly_vec.video.timeline import Timeline  # noqa: E402

GREY = np.array([0.299, 0.587, 0.114])


def painted_frames(size: tuple[int, int], count: int) -> tuple[list[np.ndarray], float]:
    painter = VideoPainter("impressionist", seed=0)
    started = time.perf_counter()
    frames = [painter.step(frame, render=False).painting.render()
              for frame in pan_zoom(size, count)]
    return frames, (time.perf_counter() - started) / count


def encode(frames: list[np.ndarray], path: Path, encoding: Encoding) -> dict[str, float]:
    height, width = frames[0].shape[:2]
    started = time.perf_counter()
    with VideoOutput(path, 25, (width, height), encoding=encoding) as video:
        for frame in frames:
            video.write(frame)
        video.finish()
    elapsed = time.perf_counter() - started
    with av.open(str(path)) as container:
        decoded = [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]
    with av.open(str(path)) as container:
        video_bytes = sum(p.size for p in container.demux(video=0))
    pairs = list(zip(decoded, frames, strict=True))
    return {"fps": len(frames) / elapsed,
            "bpp": 8 * video_bytes / (width * height * len(frames)),
            "bytes_a_frame": video_bytes / len(frames),
            "channels": float(np.mean([np.abs(a.astype(int) - b).mean() for a, b in pairs])),
            "grey": float(np.mean([np.abs((a.astype(float) - b) @ GREY).mean()
                                   for a, b in pairs]))}


def job_encoder(frames: list[np.ndarray], folder: Path, segments: int) -> float:
    """Frames a second of the job's encoder over ``segments`` chunks of the frames."""
    height, width = frames[0].shape[:2]
    plan = plan_segments(len(frames), [], max(1, len(frames) // segments), 0)
    for segment in plan:
        with VideoOutput(chunk_path(folder, segment), 25, (width, height), chunk=True) as chunk:
            for frame in frames[segment.start : segment.stop]:
                chunk.write(frame)
            chunk.finish()
    # The encoder needs only these of its job; no SVG or PNG folders, so no fade files.
    timeline = Timeline.of(Fraction(25), Fraction(1, 25), 0.0, list(range(len(frames))))
    job = SimpleNamespace(parts=folder, output=folder / "out.mp4", size=(width, height),
                          segments=plan, source=SimpleNamespace(images=[]), svg_dir=None,
                          png_dir=None, timeline=timeline, encoding=Encoding(audio=False),
                          notes=[])
    started = time.perf_counter()
    encoder = Encoder(job)
    try:
        encoder.add_finished()
        encoder.finish()
    finally:
        encoder.discard()
    return len(frames) / (time.perf_counter() - started)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1280x720,1920x1080")
    parser.add_argument("--frames", type=int, default=24)
    args = parser.parse_args()
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print(f"{cores} cores, PyAV {av.__version__}, {args.frames} painted frames a size")
    pairs = [(suffix, codec) for suffix, container in CONTAINERS.items()
             for codec in container.codecs[:1]] + [(".mp4", "hevc"), (".mp4", "av1")]
    for size_text in args.sizes.split(","):
        size = tuple(int(v) for v in size_text.split("x"))
        frames, paint_seconds = painted_frames(size, args.frames)
        print(f"\n{size[0]} x {size[1]}: painting {paint_seconds:.2f} s a frame "
              f"({1 / paint_seconds:.2f} frames a second on one core)")
        print("| codec | container | frames a second | bits a pixel | grey levels off | "
              "R, G, B levels off | 10 s at 25 fps |")
        print("| --- | --- | --- | --- | --- | --- | --- |")
        with tempfile.TemporaryDirectory() as folder:
            for suffix, codec in pairs:
                found = encode(frames, Path(folder) / f"out{suffix}", Encoding(codec=codec))
                print(f"| {codec} | {suffix} | {found['fps']:.1f} | {found['bpp']:.3f} | "
                      f"{found['grey']:.2f} | {found['channels']:.2f} | "
                      f"{found['bytes_a_frame'] * 250 / 1e6:.1f} MB |")
            rate = job_encoder(frames, Path(folder), segments=3)
        print(f"the job's encoder (3 HuffYUV chunks decoded, H.264 encoded): {rate:.1f} "
              "frames a second")


if __name__ == "__main__":
    main()
