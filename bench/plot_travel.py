"""Pen-up travel on astronaut (512 px, Impressionist): the painted order against plot order.

Prints, for brush layers and for pen sets, the travel in the random order of the paper and
after --plot-order (nearest neighbour, then 2-opt), with the time the ordering took.

    python bench/plot_travel.py
"""

from __future__ import annotations

import time

import painterly_vec as pv
from painterly_vec.export import Export
from painterly_vec.images import example_image


def main() -> None:
    painting = pv.paint(example_image("astronaut"), "impressionist", seed=0)
    print(f"astronaut, impressionist: {painting.stroke_count} strokes, printed 200 mm wide")
    for label, options in [("brush layers", {}), ("4 pens", {"pens": "4"}),
                           ("8 pens", {"pens": "8"}),
                           ("6 pens, fill 0.5 mm", {"pens": "6", "fill_pen": "0.5mm"})]:
        export = Export.from_options(painting.width, painting.height, size="200mm",
                                     plot_order=True, **options)
        started = time.perf_counter()
        _, travel = export.svg(painting)
        elapsed = time.perf_counter() - started
        print(f"{label:>22}: {travel.before / 1000:8.1f} m as painted -> "
              f"{travel.after / 1000:6.2f} m plotted ({travel.before / travel.after:5.1f}x "
              f"shorter), SVG in {elapsed:.1f} s")


if __name__ == "__main__":
    main()
