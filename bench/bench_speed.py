"""The figures of the README's "Speed and memory": whole command, paint(), rasterization, SVG.

On one core (the process and the commands it starts are pinned to one CPU, OpenCV to one
thread); every time is the best of ``--repeat`` runs, so that a busy neighbour on another core
counts as little as it can.

- the whole command ``painterly-vec paint --example astronaut -o a.svg --png a.png``, as a new
  process (interpreter start and imports included);
- ``paint()`` of astronaut, Impressionist;
- the anti-aliased render of that painting (``Painting.render()``) against drawing the same
  layers on the planner's guide canvas (not anti-aliased);
- SVG writing in MB a second for three styles, and svgwrite's time for the same document
  (if svgwrite is installed: it is not a dependency, only the yardstick the README quotes).

    python bench/bench_speed.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import compileall
import os
import platform
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np
import skimage.data

import painterly_vec as pv
from painterly_vec.algorithm.painter import guide_canvas
from painterly_vec.base.hexcolors import hex_color
from painterly_vec.strokes.spline import layer_beziers
from painterly_vec.strokes.svg import (
    fmt,
    fmt_size,
    layer_attributes,
    path_data,
    rounded,
)


def best_of(repeat: int, run: Callable[[], object]) -> float:
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        run()
        times.append(time.perf_counter() - started)
    return min(times)


def whole_command(repeat: int, cpu: int) -> float:
    # An installed package has its bytecode; a checkout may hold stale or none (and
    # PYTHONDONTWRITEBYTECODE would keep it so), which would time the compiler. This writes
    # the checkout's __pycache__ folders.
    compileall.compile_dir(Path(pv.__file__).parent, quiet=1)
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder)
        command = [sys.executable, "-m", "painterly_vec", "paint", "--example", "astronaut",
                   "-o", str(out / "a.svg"), "--png", str(out / "a.png")]

        def run() -> None:
            subprocess.run(command, check=True, capture_output=True,
                           preexec_fn=lambda: os.sched_setaffinity(0, {cpu}))

        return best_of(repeat, run)


def guide_time(painting: pv.Painting) -> None:
    canvas = guide_canvas(painting.width, painting.height)
    for layer in painting.layers:
        canvas.draw_layer(layer)


def svgwrite_inputs(painting: pv.Painting) -> list[tuple[dict, list[tuple[str, dict]]]]:
    """Per layer, its group's attributes and each element's name and attributes as text."""
    layers = []
    for number, layer in enumerate(painting.layers, start=1):
        group = {key.replace("-", "_"): value
                 for key, value in layer_attributes(layer, number).items() if ":" not in key}
        colors = [hex_color(c) for c in layer.colors.tolist()]
        elements: list = [None] * len(layer)
        for n, (index, beziers) in layer_beziers(layer).items():
            if n == 1:
                for i, (x, y) in zip(index.tolist(), rounded(beziers[:, 0]), strict=True):
                    elements[i] = ("circle", {"id": f"s-{number}-{i}",
                                              "center": (fmt(x), fmt(y)),
                                              "r": fmt_size(layer.radius), "fill": colors[i]})
            else:
                for i, d in zip(index.tolist(), path_data(beziers), strict=True):
                    elements[i] = ("path", {"id": f"s-{number}-{i}", "stroke": colors[i],
                                            "d": d})
        layers.append((group, elements))
    return layers


def svgwrite_document(painting: pv.Painting,
                      layers: list[tuple[dict, list[tuple[str, dict]]]]) -> str:
    """The same document built as svgwrite elements from text made beforehand, so that the
    time is svgwrite's own: its element tree and its serialization."""
    import svgwrite

    drawing = svgwrite.Drawing(size=(painting.width, painting.height), debug=False)
    for attributes, elements in layers:
        group = drawing.g(**attributes)
        for name, values in elements:
            group.add(getattr(drawing, name)(**values))
        drawing.add(group)
    return drawing.tostring()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    cpu = sorted(os.sched_getaffinity(0))[-1] if hasattr(os, "sched_setaffinity") else 0
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {cpu})
    cv2.setNumThreads(1)
    print(f"# {platform.machine()}, {os.cpu_count()} cores, one used; Python "
          f"{platform.python_version()}, numpy {np.__version__}, OpenCV {cv2.__version__}; "
          f"best of {args.repeat}")

    print(f"whole command (paint --example astronaut -o a.svg --png a.png): "
          f"{whole_command(args.repeat, cpu):.3f} s")

    image = skimage.data.astronaut()
    pv.paint(image[:64, :64])  # warm up imports and caches
    painting = pv.paint(image, "impressionist")
    print(f"paint() astronaut impressionist: "
          f"{best_of(args.repeat, lambda: pv.paint(image, 'impressionist')):.3f} s")
    render = best_of(args.repeat, painting.render)
    guide = best_of(args.repeat, lambda: guide_time(painting))
    print(f"render (anti-aliased) {render:.3f} s, guide canvas {guide:.3f} s, "
          f"ratio {render / guide:.2f}")

    for style in ("impressionist", "expressionist", "pointillist"):
        styled = painting if style == "impressionist" else pv.paint(image, style)
        size = len(styled.to_svg()) / 1e6
        seconds = best_of(args.repeat, styled.to_svg)
        line = f"SVG {style}: {size:.1f} MB in {seconds:.3f} s, {size / seconds:.0f} MB/s"
        try:
            import svgwrite  # noqa: F401
        except ImportError:
            print(line + " (svgwrite not installed)")
            continue
        inputs = svgwrite_inputs(styled)
        other = best_of(max(1, args.repeat // 2),
                        lambda s=styled, i=inputs: svgwrite_document(s, i))
        print(line + f"; svgwrite alone {other:.2f} s ({size / other:.0f} MB/s)")


if __name__ == "__main__":
    main()
