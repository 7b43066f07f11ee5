"""Benchmark of paint(): time per stage, strokes per layer, peak memory, SVG size.

Runs on one core (the process pins itself to one CPU and OpenCV to one thread) over
scikit-image's astronaut (512 x 512) in every built-in style, and a 1920 x 1080 photograph in the
Impressionist style. Times are the best of ``--repeat`` runs.

    python bench/bench_paint.py [--repeat 3] [--styles impressionist,pointillist]
"""

from __future__ import annotations

import argparse
import os
import platform
import time
import tracemalloc

import cv2
import numpy as np
import skimage.data

import painterly_vec as pv
from painterly_vec.algorithm.quality import error_to_source, psnr
from painterly_vec.style import builtin_style_names


def full_hd() -> np.ndarray:
    """A 1920 x 1080 photograph: scikit-image's coffee, scaled up (no download)."""
    return cv2.resize(skimage.data.coffee(), (1920, 1080), interpolation=cv2.INTER_CUBIC)


def timed_paint(image: np.ndarray, style: str, repeat: int) -> tuple[pv.Painting, dict, float]:
    """The painting, the per-stage seconds of the fastest run, and that run's total."""
    best: tuple[float, dict] | None = None
    for _ in range(repeat):
        stages: dict[str, float] = {}
        started = time.perf_counter()
        painting = pv.paint(image, style, seed=0, timings=stages)
        total = time.perf_counter() - started
        if best is None or total < best[0]:
            best = (total, stages)
    assert best is not None
    return painting, best[1], best[0]


def peak_memory(image: np.ndarray, style: str) -> int:
    """Peak bytes of Python and numpy allocations during paint(), plus cairo's canvas."""
    tracemalloc.start()
    pv.paint(image, style, seed=0)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak + 4 * image.shape[0] * image.shape[1]


def stroke_bytes(painting: pv.Painting) -> int:
    return sum(layer.points.nbytes + layer.offsets.nbytes + layer.colors.nbytes
               + layer.ids.nbytes for layer in painting.layers)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--styles", default=",".join(builtin_style_names()))
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    cv2.setNumThreads(1)

    cases = [("astronaut 512x512", skimage.data.astronaut(), s) for s in args.styles.split(",")]
    cases.append(("coffee 1920x1080", full_hd(), "impressionist"))
    print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, one used; "
          f"Python {platform.python_version()}, numpy {np.__version__}, OpenCV {cv2.__version__}")
    header = (f"{'image':<18} {'style':<14} {'paint s':>8} {'ref':>6} {'plan':>6} {'render':>6}"
              f" {'strokes per layer':<22} {'PSNR dB':>7} {'err':>5} {'mem x':>6} {'svg MB':>7}"
              f" {'svg s':>6}")
    print(header)
    print("-" * len(header))
    pv.paint(skimage.data.astronaut()[:64, :64], "impressionist")  # warm up imports and caches
    for label, image, style in cases:
        painting, stages, total = timed_paint(image, style, args.repeat)
        started = time.perf_counter()
        svg = painting.to_svg()
        svg_seconds = time.perf_counter() - started
        rendered = painting.render()
        memory = peak_memory(image, style)
        budget_ratio = (memory - stroke_bytes(painting)) / image.nbytes
        counts = "+".join(str(len(layer)) for layer in painting.layers)
        print(f"{label:<18} {style:<14} {total:8.3f} {stages['reference']:6.3f}"
              f" {stages['planning']:6.3f} {stages['rendering']:6.3f} {counts:<22}"
              f" {psnr(rendered, image):7.2f} {error_to_source(rendered, image):5.1f}"
              f" {budget_ratio:6.1f} {len(svg.encode()) / 1e6:7.2f} {svg_seconds:6.2f}")
    print("\nmem x: peak memory during paint() less the strokes, in units of the image's RGB "
          "bytes; err: mean RGB distance to the source (0..255).")


if __name__ == "__main__":
    main()
