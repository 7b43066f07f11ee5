"""Plots of astronaut (512 px, Impressionist, printed 200 mm wide).

Prints, for pen sets, the pen-up travel in the random order of the paper
and after --plot-order (nearest neighbour, then 2-opt), with the time the ordering took; then,
for 4 pens as centre lines and as 0.5 mm fill passes, with and without --visible-only, the
plot's statistics, its SVG's size, and the time and peak memory of ``vpype read`` of it (in a
process of its own).

    python bench/plot_travel.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import painterly_vec as pv
from painterly_vec.export.options import OutputOptions
from painterly_vec.export.outputs import Export
from painterly_vec.formats.images import example_image


def main() -> None:
    painting = pv.paint(example_image("astronaut"), "impressionist", seed=0)
    print(f"astronaut, impressionist: {painting.stroke_count} strokes, printed 200 mm wide")
    for label, options in [("4 pens", {"pens": "4"}),
                           ("8 pens", {"pens": "8"}),
                           ("6 pens, fill 0.5 mm", {"pens": "6", "fill_pen": "0.5mm"})]:
        export = _export(painting, plot_order=True, **options)
        started = time.perf_counter()
        plot = export.build(painting)
        plot.to_svg()
        travel = plot.travel
        elapsed = time.perf_counter() - started
        print(f"{label:>22}: {travel.before / 1000:8.1f} m as painted -> "
              f"{travel.after / 1000:6.2f} m plotted ({travel.before / travel.after:5.1f}x "
              f"shorter), SVG in {elapsed:.1f} s")
    print("4 pens, plot order; vpype read in a process of its own:")
    for label, options in [("centre lines", {}), ("centre lines, visible", {"visible_only": True}),
                           ("fill 0.5 mm, all", {"fill_pen": "0.5mm", "visible_only": False}),
                           ("fill 0.5 mm, visible", {"fill_pen": "0.5mm"})]:
        export = _export(painting, pens="4", plot_order=True, **options)
        started = time.perf_counter()
        plot = export.build(painting)
        text = plot.to_svg()
        elapsed = time.perf_counter() - started
        seconds, megabytes, paths = _vpype_read(text)
        stats = plot.stats
        print(f"{label:>22}: pen down {stats.down_mm / 1000:7.1f} m, pen up "
              f"{stats.up_mm / 1000:5.1f} m, {stats.lifts:6d} lifts, {stats.seconds / 3600:5.1f} h "
              f"at {stats.speed:g} mm/s; SVG {len(text) / 1e6:5.1f} MB in {elapsed:4.1f} s; "
              f"vpype read {seconds:5.1f} s, {megabytes:5.0f} MB peak, {paths} paths")


def _vpype_read(text: str) -> tuple[float, float, int]:
    """Seconds and peak resident megabytes of ``vpype.read_multilayer_svg`` of the SVG text
    (vpype's defaults: 0.1 mm quantization, cropped to the page), and the paths it read."""
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "plot.svg")
        with open(path, "w", encoding="utf-8") as file:
            file.write(text)
        # VmHWM, not ru_maxrss: Linux carries ru_maxrss over from the parent across exec.
        code = ("import re, sys, time, vpype\n"
                "t = time.perf_counter()\n"
                "d = vpype.read_multilayer_svg(sys.argv[1], quantization=0.1 * 96 / 25.4)\n"
                "s = time.perf_counter() - t\n"
                "kb = re.search(r'VmHWM:\\s+(\\d+)', open('/proc/self/status').read())[1]\n"
                "print(s, int(kb) / 1024, sum(len(layer) for layer in d.layers.values()))\n")
        out = subprocess.run([sys.executable, "-c", code, path], check=True,
                             capture_output=True, text=True).stdout.split()
    return float(out[0]), float(out[1]), int(out[2])


def _export(painting, **options) -> Export:
    """The export of a plot printed 200 mm wide with these options, as typed."""
    return Export.prepare(OutputOptions.parse(size="200mm", **options), painting.width,
                          painting.height)


if __name__ == "__main__":
    main()

