"""Refining's ladder: PSNR and SSIM against the photo after each step, with its seconds.

Four of scikit-image's photographs, the longer side resized to 1200 pixels, are painted in a
style at about 4,000 and 16,000 strokes (a stroke budget, ``--strokes``), then refined for
``--seconds`` (the moves that many seconds buy at the stated rate). Each step's PSNR is of
the working image (the photo as the painting was made); the first and last lines also give
PSNR and SSIM of the painting drawn at the photo's size. The relaxation's rate, in moves a
second of this machine, is what ``REFINE_MOVES_PER_SECOND`` is set from.

    python bench/bench_refine.py [--seconds 10] [--strokes 4000 16000] [--photos astronaut]
        [--figure FILE.png --java-repo PATH]

``--figure`` writes the pictures docs/benchmarks.md shows, a face, fur and a sky (astronaut,
chelsea, rocket at their own sizes, painted as ``paint --example NAME`` paints them): the
photo, the author's program (hertzmann/painterJava, built and run under Xvfb as
bench_author.py does), painterly_vec, and painterly_vec with ``--refine`` of ``--seconds``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np
import skimage.data
from skimage.metrics import structural_similarity

import painterly_vec as pv
from painterly_vec.algorithm.refine import MOVES_PER_SECOND, Step, refine, refine_moves

PHOTOS = ("astronaut", "chelsea", "coffee", "rocket")
SIDE = 1200


def photo(name: str) -> np.ndarray:
    image = getattr(skimage.data, name)()
    scale = SIDE / max(image.shape[:2])
    size = (round(image.shape[1] * scale), round(image.shape[0] * scale))
    return cv2.resize(image, size, interpolation=cv2.INTER_AREA if scale < 1 else
                      cv2.INTER_CUBIC)


def measured(painting: pv.Painting, image: np.ndarray) -> str:
    render = painting.render()
    error = np.mean((render.astype(np.float64) - image) ** 2)
    ssim = structural_similarity(render, image, channel_axis=2)
    return f"{10 * np.log10(255.0**2 / error):6.2f} dB / SSIM {ssim:.3f} (photo size)"


def ladder(name: str, strokes: int, seconds: float, style: str) -> None:
    image = photo(name)
    started = time.perf_counter()
    settings = pv.PaintSettings.parse(style, strokes=strokes, work_size=None)
    painting, budget = settings.paint(image)
    painted = time.perf_counter() - started
    print(f"\n{name} {image.shape[1]} x {image.shape[0]}, {style}, budget {strokes:,}: "
          f"{painting.stroke_count:,} strokes painted in {painted:.2f} s; "
          f"{measured(painting, image)}")
    clock = [time.perf_counter()]
    moves = refine_moves(seconds)

    def step(done: Step) -> None:
        now = time.perf_counter()
        spent = now - clock[-1]
        rate = f"  ({moves / spent:,.0f} moves a second)" if done.name == "relaxed" else ""
        print(f"  {done.name:22s} {done.strokes:7,d} strokes {done.psnr:6.2f} dB  "
              f"+{spent:6.2f} s{rate}")
        clock.append(now)

    refined = refine(painting, image, seconds, style=settings.style, seed=settings.seed,
                     shape=settings.work_shape(*image.shape[:2], budget), on_step=step)
    total = time.perf_counter() - clock[0]
    print(f"  refined in {total:.2f} s ({moves:,} moves); {measured(refined, image)}")


# Rows, columns of each photo's crop: astronaut's face, chelsea's fur, rocket's sky.
CROPS = {"astronaut": (slice(40, 296), slice(100, 356)),
         "chelsea": (slice(30, 286), slice(60, 316)),
         "rocket": (slice(0, 256), slice(0, 256))}


def write_figure(path: Path, java_repo: Path, seconds: float) -> None:
    """Per crop, a row: the photo, the author's program, ours, ours refined."""
    from bench_author import build_java, run_java

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        build_java(java_repo, work / "classes")
        for name, crop in CROPS.items():
            image = getattr(skimage.data, name)()
            source = work / f"{name}.png"
            cv2.imwrite(str(source), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
            run_java(work / "classes", source)
            author = cv2.cvtColor(cv2.imread(str(work / f"{name}-imp.ppm")), cv2.COLOR_BGR2RGB)
            painting = pv.paint(image, "impressionist", seed=0)
            refined = refine(painting, image, seconds, style="impressionist", seed=0)
            rows.append(np.hstack([picture[crop] for picture in
                                   (image, author, painting.render(), refined.render())]))
    cv2.imwrite(str(path), cv2.cvtColor(np.vstack(rows), cv2.COLOR_RGB2BGR))
    print(f"wrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--strokes", type=int, nargs="+", default=[4000, 16000])
    parser.add_argument("--photos", nargs="+", default=list(PHOTOS), choices=PHOTOS)
    parser.add_argument("--style", default="impressionist")
    parser.add_argument("--figure", type=Path, help="write the side-by-side pictures here")
    parser.add_argument("--java-repo", type=Path, help="a copy of hertzmann/painterJava")
    args = parser.parse_args()
    if args.figure:
        if args.java_repo is None:
            parser.error("--figure needs --java-repo")
        write_figure(args.figure, args.java_repo, args.seconds)
        return
    print(f"{MOVES_PER_SECOND:,} moves a second of --refine")
    for name in args.photos:
        for strokes in args.strokes:
            ladder(name, strokes, args.seconds, args.style)


if __name__ == "__main__":
    main()
