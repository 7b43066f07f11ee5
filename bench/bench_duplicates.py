"""Strokes that earn their place, per style on three of scikit-image's photos: strokes, those
that repeat another of their layer (the same points and colour), SVG bytes, a 4-pen plot's
pen-down length at 200 mm and SSIM to the photo; then ``--visible-only``: the strokes kept,
SVG bytes, the antialiased render's seconds and its mean difference to the whole painting's.
Run:

    python bench/bench_duplicates.py [--photos astronaut,chelsea,coffee] [--styles all]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from skimage.metrics import structural_similarity

sys.path.insert(0, str(Path(__file__).parents[1]))

import painterly_vec as pv  # noqa: E402
from painterly_vec.export.options import OutputOptions  # noqa: E402
from painterly_vec.export.outputs import Export  # noqa: E402
from painterly_vec.formats.images import example_image  # noqa: E402
from painterly_vec.strokes.visible import visible_painting  # noqa: E402
from painterly_vec.style import builtin_style_names  # noqa: E402


def repeats(layer: pv.Layer) -> int:
    """The strokes of a layer that another of it has drawn already: the same points and
    colour."""
    seen: set[bytes] = set()
    count = 0
    for start, stop, color in zip(layer.offsets[:-1], layer.offsets[1:], layer.colors,
                                  strict=True):
        key = layer.points[start:stop].tobytes() + color.tobytes()
        count += key in seen
        seen.add(key)
    return count


def measure(photo: np.ndarray, style: str) -> dict[str, float]:
    started = time.perf_counter()
    painting = pv.paint(photo, style, seed=0)
    seconds = time.perf_counter() - started
    height, width = photo.shape[:2]
    export = Export.prepare(OutputOptions.parse(size="200mm", pens="4"), width, height, seed=0)
    plot = export.build(painting)
    image = painting.render()
    return {"strokes": painting.stroke_count,
            "repeats": sum(repeats(layer) for layer in painting.layers),
            "svg_bytes": len(painting.to_svg().encode()),
            "down_m": plot.stats.down_mm / 1000,
            "ssim": structural_similarity(photo, image, channel_axis=2, data_range=255),
            "seconds": seconds}


def pruned(photo: np.ndarray, style: str) -> dict[str, float]:
    painting = pv.paint(photo, style, seed=0)
    started = time.perf_counter()
    kept = visible_painting(painting)
    prune_seconds = time.perf_counter() - started
    timings, images = [], []
    for drawing in (painting, kept):
        started = time.perf_counter()
        images.append(drawing.render().astype(np.int16))
        timings.append(time.perf_counter() - started)
    return {"strokes": painting.stroke_count, "kept": kept.stroke_count,
            "svg": len(painting.to_svg().encode()), "svg_kept": len(kept.to_svg().encode()),
            "render": timings[0], "render_kept": timings[1], "prune": prune_seconds,
            "difference": float(np.abs(images[0] - images[1]).mean())}


def measured_cells(photo: np.ndarray, style: str) -> list[str]:
    found = measure(photo, style)
    return [f"{found['strokes']:,}", f"{found['repeats']:,}", f"{found['svg_bytes']:,}",
            f"{found['down_m']:.1f}", f"{found['ssim']:.4f}", f"{found['seconds']:.2f}"]


def pruned_cells(photo: np.ndarray, style: str) -> list[str]:
    r = pruned(photo, style)
    return [f"{r['strokes']:,}", f"{r['kept']:,}", f"{r['svg'] / 1e6:.1f}",
            f"{r['svg_kept'] / 1e6:.1f}", f"{r['render']:.2f}", f"{r['render_kept']:.2f}",
            f"{r['prune']:.2f}", f"{r['difference']:.2f}"]


def table(columns: list[str], photos: list[str], styles: list[str], cells) -> None:
    """A Markdown table, a row per photo and style, its cells from ``cells(photo, style)``."""
    print("| photo | style | " + " | ".join(columns) + " |")
    print("|" + " --- |" * (len(columns) + 2))
    for name in photos:
        photo = example_image(name)
        for style in styles:
            print(f"| {name} | {style} | " + " | ".join(cells(photo, style)) + " |", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--photos", default="astronaut,chelsea,coffee")
    parser.add_argument("--styles", default="all")
    args = parser.parse_args()
    photos = args.photos.split(",")
    styles = builtin_style_names() if args.styles == "all" else args.styles.split(",")
    table(["strokes", "repeats", "SVG bytes", "pen-down m (4 pens, 200 mm)", "SSIM to photo",
           "paint() s"], photos, styles, measured_cells)
    print("\n--visible-only:\n")
    table(["strokes", "kept", "SVG MB", "kept", "render s", "kept", "leaving out s",
           "mean difference, 0..255"], photos, styles, pruned_cells)


if __name__ == "__main__":
    main()
