"""Benchmark of the video mode: the three coherence modes on videos built from bundled photos.

Prints, per video and mode: the temporal warping error, the error to source, the strokes per
frame and the seconds per frame (painting and rendering, one thread); the last row of each
video is flow with ``--refit-colors``. Run:

    python bench/bench_video.py [--size 640x360] [--frames 24] [--style impressionist]
"""

from __future__ import annotations

import os

# One core: no BLAS or OpenCV worker threads (set before numpy and cv2 load).
for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import argparse  # noqa: E402
import time  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
import skimage.data  # noqa: E402

from painterly_vec.video.metrics import errors_to_source, warping_error  # noqa: E402
from painterly_vec.video.painter import COHERENCE_MODES, VideoPainter  # noqa: E402


def _photo(name: str) -> np.ndarray:
    image = getattr(skimage.data, name)()
    return image if image.ndim == 3 else np.repeat(image[..., None], 3, axis=2)


def pan_zoom(size: tuple[int, int], count: int) -> list[np.ndarray]:
    """A camera panning right and zooming in slowly over the astronaut photo."""
    width, height = size
    photo = _photo("astronaut")
    frames = []
    for t in range(count):
        scale = 1.6 * (1 + 0.004 * t) * width / photo.shape[1]
        # The window's centre moves 2 output pixels a frame to the right.
        cx = photo.shape[1] * 0.35 + 2.0 * t / scale
        cy = photo.shape[0] * 0.45
        matrix = np.array([[scale, 0, width / 2 - scale * cx],
                           [0, scale, height / 2 - scale * cy]], dtype=np.float64)
        frames.append(cv2.warpAffine(photo, matrix, (width, height), flags=cv2.INTER_LINEAR,
                                     borderMode=cv2.BORDER_REFLECT))
    return frames


def moving_object(size: tuple[int, int], count: int) -> list[np.ndarray]:
    """The coffee cup, cut out as a disc, sliding over the still cat photo."""
    width, height = size
    background = cv2.resize(_photo("chelsea"), (width, height), interpolation=cv2.INTER_AREA)
    side = height // 2
    cup = cv2.resize(_photo("coffee")[40:380, 120:460], (side, side),
                     interpolation=cv2.INTER_AREA)
    yy, xx = np.mgrid[0:side, 0:side]
    disc = (np.hypot(yy - side / 2 + 0.5, xx - side / 2 + 0.5) < side / 2)[..., None]
    frames = []
    for t in range(count):
        x = round(width * 0.1 + 3 * t)
        y = round(height * 0.25 + 1 * t)
        frame = background.copy()
        window = frame[y : y + side, x : x + side]
        frame[y : y + side, x : x + side] = np.where(disc[: window.shape[0], : window.shape[1]],
                                                     cup[: window.shape[0], : window.shape[1]],
                                                     window)
        frames.append(frame)
    return frames


def static(size: tuple[int, int], count: int) -> list[np.ndarray]:
    """One photo (the rocket) repeated."""
    frame = cv2.resize(_photo("rocket"), size, interpolation=cv2.INTER_AREA)
    return [frame] * count


VIDEOS = {"pan+zoom": pan_zoom, "moving object": moving_object, "static": static}


def run(frames: list[np.ndarray], style: str, mode: str, refit_colors: bool = False) -> dict:
    painter = VideoPainter(style, seed=0, coherence=mode, refit_colors=refit_colors)
    outputs, counts, svgs = [], [], []
    started, cpu = time.perf_counter(), time.process_time()
    for frame in frames:
        result = painter.step(frame)
        outputs.append(result.image)
        counts.append(result.painting.stroke_count)
        svgs.append(result.painting.to_svg())
    elapsed = time.perf_counter() - started
    cpu = time.process_time() - cpu
    return {"warp": warping_error(frames, outputs),
            "source": float(np.mean(errors_to_source(frames, outputs))),
            "strokes": float(np.mean(counts)), "spf": elapsed / len(frames),
            "cpu": cpu / len(frames),
            "identical": all(s == svgs[1] for s in svgs[1:])}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--frames", type=int, default=24)
    parser.add_argument("--style", default="impressionist")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):  # one core, as bench_paint.py does
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    cv2.setNumThreads(1)
    size = tuple(int(v) for v in args.size.split("x"))
    print(f"{args.style}, {size[0]} x {size[1]}, {args.frames} frames, one thread. Seconds per "
          "frame (wall clock and CPU) cover painting, rendering and the SVG text.")
    print(f"{'video':<14} {'mode':<12} {'warp err':>9} {'vs indep':>8} {'err src':>8} "
          f"{'vs indep':>8} {'strokes':>8} {'vs indep':>8} {'s/frame':>8} {'cpu s':>6}  same SVG")
    for name, build in VIDEOS.items():
        frames = build(size, args.frames)
        base = None
        for mode, refit in [(mode, False) for mode in COHERENCE_MODES] + [("flow", True)]:
            r = run(frames, args.style, mode, refit)
            base = base or r
            ratio = r["warp"] / base["warp"] if base["warp"] else float("nan")
            label = f"{mode}+colors" if refit else mode
            print(f"{name:<14} {label:<12} {r['warp']:9.5f} {ratio:8.2f} {r['source']:8.2f} "
                  f"{r['source'] / base['source']:8.3f} {r['strokes']:8.0f} "
                  f"{r['strokes'] / base['strokes']:8.2f} {r['spf']:8.3f} {r['cpu']:6.3f}  "
                  f"{'yes' if r['identical'] else 'no'}")


if __name__ == "__main__":
    main()
