"""``--pens SET:6``: the six pens chosen against the set's first six and k-means snapped to it.

For scikit-image's photographs painted Impressionist (seed 0) and every built-in pen set, the
mean CIEDE2000 of the plot's preview (each place in the ink of the pen of the stroke on top,
white paper elsewhere; see painterly_vec/plot/pick.py) to the painting, for: the set's first
6 pens, k-means colours (seed 0) snapped to the set, the 6 chosen, and the whole set; with the
time the choice took. The choice is made on a preview at most 256 pixels a side; the last
columns measure the same three choices on full-size previews. ``--figures`` also writes
docs/pens-choice.png and docs/pens-stacking.png.

    python bench/bench_pens.py [--figures]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

import painterly_vec as pv
from painterly_vec.export.options import OutputOptions
from painterly_vec.export.outputs import Export
from painterly_vec.formats.images import encode_png, example_image
from painterly_vec.plot.pen_sets import builtin_pen_set_names, load_pen_set
from painterly_vec.plot.pick import choose_pens, mean_difference, preview, snapped_kmeans

IMAGES = ("astronaut", "chelsea", "coffee", "rocket")
COUNT = 6
DOCS = Path(__file__).parent.parent / "docs"


def main(figures: bool) -> None:
    print(f"mean CIEDE2000 of the preview to the painting, {COUNT} pens of each set")
    print(f"{'image':>9} {'set':>28} | {'first 6':>7} {'k-means':>7} {'chosen':>7} "
          f"{'all':>6} | {'time':>6} | full size: {'first':>6} {'k-means':>7} {'chosen':>6}")
    wins = []
    for name in IMAGES:
        painting = pv.paint(example_image(name), "impressionist", seed=0)
        rendered = painting.render()
        colors = np.concatenate([layer.colors for layer in painting.layers])
        for key in builtin_pen_set_names():
            pens = load_pen_set(key).pens
            started = time.perf_counter()
            choice = choose_pens(painting, pens, COUNT, seed=0)
            elapsed = time.perf_counter() - started
            whole = choose_pens(painting, pens, len(pens)).difference
            snapped = snapped_kmeans(colors, pens, COUNT, 0)
            full = [mean_difference(rendered, preview(painting, tuple(pens[i] for i in index)))
                    for index in (range(COUNT), snapped, choice.index)]
            wins.append(full[2] <= min(full[:2]))
            print(f"{name:>9} {key:>28} | {choice.first:7.2f} {choice.kmeans:7.2f} "
                  f"{choice.difference:7.2f} {whole:6.2f} | {elapsed:5.2f}s | "
                  f"{'':>10} {full[0]:6.2f} {full[1]:7.2f} {full[2]:6.2f}")
    print(f"chosen best at full size too: {sum(wins)} of {len(wins)}")
    if figures:
        write_figures()


def _labelled(image: np.ndarray, text: str) -> np.ndarray:
    import cv2

    band = np.full((28, image.shape[1], 3), 255, np.uint8)
    cv2.putText(band, text, (6, 19), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    return np.concatenate([image, band])


def write_figures() -> None:
    import cv2

    painting = pv.paint(example_image("astronaut"), "impressionist", seed=0)
    rendered = painting.render()
    pens = load_pen_set("stabilo-point-88").pens
    colors = np.concatenate([layer.colors for layer in painting.layers])
    choice = choose_pens(painting, pens, COUNT, seed=0)
    panels = [_labelled(rendered, "painting")]
    for label, index in (("chosen 6", choice.index), ("first 6", range(COUNT)),
                         ("k-means snapped", snapped_kmeans(colors, pens, COUNT, 0))):
        image = preview(painting, tuple(pens[i] for i in index))
        panels.append(_labelled(image, f"{label}: dE {mean_difference(rendered, image):.1f}"))
    figure = np.concatenate(panels, axis=1)
    figure = cv2.resize(figure, (figure.shape[1] // 2, figure.shape[0] // 2),
                        interpolation=cv2.INTER_AREA)
    (DOCS / "pens-choice.png").write_bytes(encode_png(figure))

    # How a plot by pens stacks colours: the face, 6 pens as 0.4 mm fill passes.
    crop = np.ascontiguousarray(example_image("astronaut")[40:232, 140:332])
    face = pv.paint(crop, "impressionist", seed=0)
    shown = face.render(scale=4)
    panels = [_labelled(shown, "painting")]
    for label, visible in (("by pens, stacked", False), ("by pens, visible only", True)):
        options = OutputOptions.parse(size="50mm", pens="stabilo-point-88:6", fill_pen="0.4mm",
                                      visible_only=visible, dpi=4 * 96 * 192 / (50 / 25.4 * 96))
        export = Export.prepare(options, face.width, face.height)
        png = export.encode(export.build(face), ("png",))["png"]
        image = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
        image = cv2.resize(image[..., ::-1], shown.shape[1::-1], interpolation=cv2.INTER_AREA)
        panels.append(_labelled(image, f"{label}: dE {mean_difference(shown, image):.1f}"))
    figure = np.concatenate(panels, axis=1)
    figure = cv2.resize(figure, (figure.shape[1] // 2, figure.shape[0] // 2),
                        interpolation=cv2.INTER_AREA)
    (DOCS / "pens-stacking.png").write_bytes(encode_png(figure))
    print(f"wrote {DOCS / 'pens-choice.png'} and {DOCS / 'pens-stacking.png'}")


if __name__ == "__main__":
    main("--figures" in sys.argv[1:])
