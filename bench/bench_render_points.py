"""Benchmark of ``render`` against the points of stroke data: time and peak memory.

Writes stroke data of random 10-point strokes (brush radius 3) on a 1000 x 1000 page, then
renders each to PNG in a child process and prints its wall time and peak resident memory. The
work is linear in the points, so ten times the points should cost about ten times as much. Run:

    python bench/bench_render_points.py [--points 1e6 1e7] [--output png]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

PER_STROKE = 10
PAGE = 1000


def write_strokes(path: Path, points: int, seed: int = 0) -> None:
    """Stroke data of ``points`` points in strokes of :data:`PER_STROKE`, as render reads it."""
    rng = np.random.default_rng(seed)
    count = points // PER_STROKE
    head = {"format": "painterly-vec-strokes", "version": 1, "width": PAGE, "height": PAGE,
            "canvas": "#ffffff"}
    with open(path, "w", encoding="utf-8") as file:
        file.write(json.dumps(head)[:-1] + ', "layers": [{"radius": 3.0, "opacity": 1.0, '
                   '"strokes": [\n')
        for first in range(0, count, 100_000):  # in blocks: the points never all in memory
            n = min(100_000, count - first)
            walk = rng.normal(0, 4, (n, PER_STROKE, 2)).cumsum(axis=1)
            points_of = np.round(rng.uniform(0, PAGE, (n, 1, 2)) + walk, 2).tolist()
            colors = rng.integers(0, 1 << 24, n).tolist()
            lines = (json.dumps({"points": p, "color": f"#{c:06x}"}, separators=(",", ":"))
                     for p, c in zip(points_of, colors, strict=True))
            file.write(("," if first else "") + ",\n".join(lines))
        file.write("\n]}]}\n")


def render(source: Path, target: Path) -> tuple[float, float]:
    """Seconds and peak megabytes of ``painterly-vec render`` in a child process."""
    started = time.perf_counter()
    child = subprocess.Popen([sys.executable, "-m", "painterly_vec", "render", str(source),
                              "-o", str(target), "-q"])
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - started
    if status != 0:
        raise SystemExit(f"render failed on {source} ({status})")
    return seconds, usage.ru_maxrss / 1024  # kilobytes on Linux


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=float, nargs="+", default=[1e6, 1e7])
    parser.add_argument("--output", choices=("png", "svg"), default="png")
    args = parser.parse_args()
    print(f"{'points':>12} {'JSON MB':>8} {'seconds':>8} {'peak MB':>8}")
    with tempfile.TemporaryDirectory() as folder:
        for points in (int(p) for p in args.points):
            source = Path(folder) / f"strokes_{points}.json"
            write_strokes(source, points)
            seconds, peak = render(source, Path(folder) / f"out.{args.output}")
            print(f"{points:>12,} {source.stat().st_size / 1e6:>8.0f} {seconds:>8.1f} "
                  f"{peak:>8.0f}", flush=True)
            source.unlink()


if __name__ == "__main__":
    main()
