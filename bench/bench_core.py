"""Benchmark of the raster core against cairo: the antialiased render of a painting, both in
one run, interleaved.

Paints scikit-image's astronaut (512 x 512) and its coffee stretched to 1280 x 720 in the
Impressionist style, then draws each painting's layers onto an RGB canvas with cairo (the
reference) and with the raster core, in turn, and prints the best and the median seconds of
each, their ratio, and how far the core's pixels are from cairo's (mean grey levels, the share
of pixels over 10 levels off). Run:

    python bench/bench_core.py [--repeat 7] [--style impressionist] [--tolerance 0.1]

With ``--core-only`` it draws with the core alone, once a painting unless ``--repeat`` says
otherwise, for counting its instructions, which a loaded machine leaves repeatable:

    valgrind --tool=callgrind --toggle-collect=pv_draw_strokes \
        python bench/bench_core.py --core-only --only astronaut

With ``--lines`` it compares thin lines instead, as a plot's pens draw them: 300 black random
strokes of radius 0.5, 0.75 and 1 pixel on white, the core's render against cairo's.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np
from skimage import data, transform

import painterly_vec as pv
from painterly_vec.strokes.core import TOLERANCE, CoreCanvas
from painterly_vec.strokes.model import Layer, Painting
from painterly_vec.strokes.raster import CairoCanvas


def photos() -> dict[str, np.ndarray]:
    """The photos painted: astronaut as it is, coffee stretched to 1280 x 720."""
    coffee = transform.resize(data.coffee(), (720, 1280), anti_aliasing=True)
    return {"astronaut 512x512": data.astronaut(),
            "coffee 1280x720": (coffee * 255).round().astype(np.uint8)}


def render(kind: type, painting: pv.Painting, **options: float) -> tuple[float, np.ndarray]:
    """Seconds to draw every layer of the painting on a ``kind`` canvas, and its pixels."""
    started = time.perf_counter()
    canvas = kind(painting.width, painting.height, background=painting.canvas, **options)
    for layer in painting.layers:
        canvas.draw_layer(layer)
    pixels = canvas.to_rgb()
    return time.perf_counter() - started, pixels


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, help="runs of each (7, or 1 with --core-only)")
    parser.add_argument("--style", default="impressionist")
    parser.add_argument("--tolerance", type=float, default=TOLERANCE)
    parser.add_argument("--core-only", action="store_true",
                        help="draw with the core alone (cairo is not run)")
    parser.add_argument("--only", help="the painting whose name starts so (astronaut, coffee)")
    parser.add_argument("--lines", action="store_true",
                        help="compare thin lines with cairo's (no timing)")
    args = parser.parse_args()
    if args.lines:
        lines(args.tolerance)
        return
    if args.core_only:
        core_only(args)
        return
    args.repeat = args.repeat or 7
    print(f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
          f"best and median of {args.repeat}, interleaved")
    print(f"{'painting':18} {'strokes':>8} {'cairo s':>15} {'core s':>15} {'ratio':>6} "
          f"{'mean diff':>9} {'over 10':>8}")
    for name, photo in photos().items():
        if args.only and not name.startswith(args.only):
            continue
        painting = pv.paint(photo, args.style, seed=0)
        cairo_times, core_times = [], []
        for _ in range(args.repeat):
            seconds, reference = render(CairoCanvas, painting)
            cairo_times.append(seconds)
            seconds, drawn = render(CoreCanvas, painting, tolerance=args.tolerance)
            core_times.append(seconds)
        off = np.abs(drawn.astype(np.int16) - reference.astype(np.int16))
        print(f"{name:18} {painting.stroke_count:8,} "
              f"{min(cairo_times):6.3f} {statistics.median(cairo_times):6.3f}   "
              f"{min(core_times):6.3f} {statistics.median(core_times):6.3f}   "
              f"{min(cairo_times) / min(core_times):5.1f}x {off.mean():9.3f} "
              f"{(off.max(axis=-1) > 10).mean():8.3%}")


def core_only(args: argparse.Namespace) -> None:
    """The core's seconds alone (best of ``--repeat``, 1 unless given) for each painting."""
    for name, photo in photos().items():
        if args.only and not name.startswith(args.only):
            continue
        painting = pv.paint(photo, args.style, seed=0)
        seconds = min(render(CoreCanvas, painting, tolerance=args.tolerance)[0]
                      for _ in range(args.repeat or 1))
        print(f"{name:18} {painting.stroke_count:8,} strokes, core {seconds:6.3f} s")


def pen_lines(radius: float, count: int = 300, seed: int = 3) -> Painting:
    """Black random strokes of 2 to 11 control points (steps of 15 pixels) on white, 400 x 400."""
    rng = np.random.default_rng(seed)
    strokes = [rng.uniform(0, 400, 2) + np.cumsum(rng.normal(0, 15, (rng.integers(2, 12), 2)),
                                                  axis=0) for _ in range(count)]
    layer = Layer(radius=radius, opacity=1.0, points=np.concatenate(strokes),
                  offsets=np.concatenate([[0], np.cumsum([len(s) for s in strokes])]),
                  colors=np.zeros((count, 3), np.uint8))
    return Painting(width=400, height=400, canvas=(255, 255, 255), layers=(layer,))


def lines(tolerance: float) -> None:
    """How far the core's thin lines are from cairo's: grey levels on average and on the drawn
    pixels, the share of pixels over 10, and the ink (255 - level, summed), core / cairo."""
    print(f"{'radius':>6} {'mean diff':>9} {'on ink':>7} {'over 10':>8} {'ink':>7}")
    for radius in (0.5, 0.75, 1.0):
        painting = pen_lines(radius)
        core = render(CoreCanvas, painting, tolerance=tolerance)[1].astype(np.int16)
        cairo = render(CairoCanvas, painting)[1].astype(np.int16)
        off, ink = np.abs(core - cairo), (cairo < 255).any(axis=-1)
        share = (255 - core).sum() / (255 - cairo).sum()
        print(f"{radius:6} {off.mean():9.3f} {off[ink].mean():7.2f} "
              f"{(off.max(axis=-1) > 10).mean():8.3%} {share:7.4f}")


if __name__ == "__main__":
    main()
