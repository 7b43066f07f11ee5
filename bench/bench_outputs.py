"""Benchmark of a painting's outputs: the seconds each takes once the strokes are painted.

Paints a photo of scikit-image once, then times the SVG text, the PNG, the PDF drawn from the
strokes (what ``--pdf`` writes) and, beside it, the same PDF made by cairosvg from the SVG.
Run:

    python bench/bench_outputs.py [--image astronaut] [--style impressionist] [--repeat 3]
"""

from __future__ import annotations

import argparse
import platform
import time

from skimage import data

import painterly_vec as pv
from painterly_vec.export.options import OutputOptions
from painterly_vec.export.outputs import Export
from painterly_vec.formats.pdf import svg_to_pdf


def best_of(repeat: int, work) -> tuple[float, int]:
    """The fastest of ``repeat`` runs, in seconds, and the size of what it made."""
    times, size = [], 0
    for _ in range(repeat):
        started = time.perf_counter()
        size = len(work())
        times.append(time.perf_counter() - started)
    return min(times), size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--image", default="astronaut")
    parser.add_argument("--style", default="impressionist")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    photo = getattr(data, args.image)()
    painting = pv.paint(photo, args.style, seed=0)
    export = Export.prepare(OutputOptions(), painting.width, painting.height)
    svg = export.svg_text(painting)
    print(f"{args.image} in {args.style}: {painting.stroke_count} strokes; "
          f"{platform.processor() or platform.machine()}, Python {platform.python_version()}")
    outputs = {
        "SVG text": lambda: export.svg_text(painting),
        "PNG": lambda: export.encode(painting, ("png",)),
        "PDF from the strokes": lambda: export.encode(painting, ("pdf",)),
        "PDF through cairosvg": lambda: svg_to_pdf(svg),
    }
    for name, work in outputs.items():
        seconds, size = best_of(args.repeat, work)
        print(f"  {name:22} {seconds:6.2f} s  {size / 1e6:6.2f} MB")


if __name__ == "__main__":
    main()
