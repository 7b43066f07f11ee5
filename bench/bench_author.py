"""painterly_vec side by side with the paper's author's own program (hertzmann/painterJava).

Builds the Java program from a copy of its repository (``--java-repo``, the folder holding
``java/``), paints scikit-image's photographs with its four presets (``Batch.java``) under Xvfb,
and paints the same photos with the built-in styles. Prints strokes per layer and SSIM (grey,
scikit-image) to the photo for both, and the time of a whole Impressionist run of each.

    python bench/bench_author.py --java-repo PATH [--photos astronaut,chelsea,coffee]
        [--save-dir DIR] [--figure FILE.png] [--no-timing]

``--figure`` writes the README's picture: a crop of astronaut's face as the photo, the
author's program, painterly_vec and painterly_vec's text-literal reading paint it (Impressionist).

Skips with a message (exit 0) when ``javac``, ``java`` or ``xvfb-run`` is missing, or no copy of
the repository is given.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np
import skimage.data
from skimage.metrics import structural_similarity

import painterly_vec as pv
from painterly_vec.strokes.raster import render_painting

# The author's presets in the order Batch.java paints them, with the suffix of each output.
PRESETS = (("impressionist", "imp"), ("expressionist", "exp"), ("colorist-wash", "col"),
           ("pointillist", "poi"))
_STROKES = re.compile(r"^\s*(\d+) strokes,")


def grey_ssim(image: np.ndarray, photo: np.ndarray) -> float:
    """SSIM of two RGB images' greys (0..255)."""
    def grey(rgb: np.ndarray) -> np.ndarray:
        return cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2GRAY)
    return float(structural_similarity(grey(image), grey(photo), data_range=255))


def build_java(repo: Path, out: Path) -> None:
    sources = sorted(str(p) for p in (repo / "java").glob("*.java"))
    subprocess.run(["javac", "-nowarn", "-d", str(out), *sources], check=True,
                   capture_output=True)


def run_java(classes: Path, photo: Path, timeout: float = 300) -> tuple[dict, dict]:
    """Strokes per layer and seconds from start to each output, per preset suffix.

    The program keeps its windows open after the last file, so it is stopped once that is
    written."""
    started = time.perf_counter()
    process = subprocess.Popen(["xvfb-run", "-a", "java", "-cp", str(classes), "Batch",
                                photo.name], cwd=photo.parent, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, start_new_session=True)
    counts: dict[str, list[int]] = {}
    seconds: dict[str, float] = {}
    layer: list[int] = []
    try:
        assert process.stdout is not None
        for line in process.stdout:
            if match := _STROKES.match(line):
                layer.append(int(match.group(1)))
            elif line.startswith("Wrote "):
                suffix = line.strip().rsplit("-", 1)[1].removesuffix(".ppm")
                counts[suffix], layer = layer, []
                seconds[suffix] = time.perf_counter() - started
                if len(counts) == len(PRESETS):
                    break
            if time.perf_counter() - started > timeout:
                raise RuntimeError(f"the Java program took over {timeout} s")
    finally:
        os.killpg(process.pid, 15)
        process.wait()
    return counts, seconds


def command_seconds(workdir: Path, repeat: int = 3) -> float:
    """The fastest of ``repeat`` whole runs of the README's first command."""
    best = float("inf")
    for _ in range(repeat):
        started = time.perf_counter()
        subprocess.run([sys.executable, "-m", "painterly_vec", "paint", "--example",
                        "astronaut", "-o", "a.svg", "--png", "a.png"], cwd=workdir,
                       check=True, capture_output=True)
        best = min(best, time.perf_counter() - started)
    return best


def java_seconds(classes: Path, photo: Path, repeat: int = 3) -> float:
    """The fastest time from the start of the Java program to its Impressionist painting."""
    return min(run_java(classes, photo)[1]["imp"] for _ in range(repeat))


TEXT_READING = {"blur_kernel": "text", "cell_test": "text", "curve_filter": "text",
                "stop_test": "text", "canvas": "#ffffff"}
FACE = (slice(40, 296), slice(100, 356))  # rows, columns of astronaut's face and collar


def write_figure(path: Path, work: Path) -> None:
    """Photo, the author's program, ours, ours as the text reads: astronaut's face."""
    photo = skimage.data.astronaut()
    if not (work / "astronaut-imp.ppm").exists():
        cv2.imwrite(str(work / "astronaut.png"), cv2.cvtColor(photo, cv2.COLOR_RGB2BGR))
        run_java(work / "classes", work / "astronaut.png")
    author = cv2.cvtColor(cv2.imread(str(work / "astronaut-imp.ppm")), cv2.COLOR_BGR2RGB)
    style = pv.load_style("impressionist")
    ours = render_painting(pv.paint(photo, style, seed=0))
    text = render_painting(pv.paint(photo, style.with_overrides(TEXT_READING), seed=0))
    panels = [image[FACE] for image in (photo, author, ours, text)]
    cv2.imwrite(str(path), cv2.cvtColor(np.hstack(panels), cv2.COLOR_RGB2BGR))


def paint_counting_starts(photo: np.ndarray, style: str) -> tuple[pv.Painting, list[int]]:
    """The painting, and per layer the starts its cells chose before each start pixel was
    kept once: what the author's program, which draws a repeated start again, paints."""
    from painterly_vec.algorithm import painter

    planned: list[int] = []
    once = painter._last_at_each_start

    def counted(starts: np.ndarray, width: int) -> np.ndarray:
        planned.append(len(starts))
        return once(starts, width)

    painter._last_at_each_start = counted
    try:
        return pv.paint(photo, style, seed=0), planned
    finally:
        painter._last_at_each_start = once


def fmt(counts: list[int]) -> str:
    return " + ".join(f"{c:,}" for c in counts)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--java-repo", type=Path, default=os.environ.get("PAINTERJAVA"),
                        help="a copy of github.com/hertzmann/painterJava (the folder with java/)")
    parser.add_argument("--photos", default="astronaut,chelsea,coffee")
    parser.add_argument("--save-dir", type=Path, help="keep both paintings here as PNG")
    parser.add_argument("--figure", type=Path, help="write the four-way picture of the face here")
    parser.add_argument("--no-timing", action="store_true")
    args = parser.parse_args()
    missing = [tool for tool in ("javac", "java", "xvfb-run") if shutil.which(tool) is None]
    if missing or args.java_repo is None or not (args.java_repo / "java").is_dir():
        reason = (f"{', '.join(missing)} not found" if missing
                  else "no copy of hertzmann/painterJava given (--java-repo)")
        print(f"bench_author: skipped: {reason}")
        return
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        build_java(args.java_repo, work / "classes")
        print("| photo | style | painterly_vec strokes | its cells' starts, repeats too | "
              "author's strokes | fine layers, starts / author's | SSIM ours | "
              "SSIM author's |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for name in args.photos.split(","):
            photo = getattr(skimage.data, name)()
            path = work / f"{name}.png"
            cv2.imwrite(str(path), cv2.cvtColor(photo, cv2.COLOR_RGB2BGR))
            counts, _ = run_java(work / "classes", path)
            for style, suffix in PRESETS:
                painting, planned = paint_counting_starts(photo, style)
                ours = [len(layer) for layer in painting.layers]
                rendered = render_painting(painting)
                theirs_image = cv2.cvtColor(cv2.imread(str(work / f"{name}-{suffix}.ppm")),
                                            cv2.COLOR_BGR2RGB)
                # Like with like: the author's program draws every start its cells choose,
                # repeats too; ours draws each start once.
                ratios = ", ".join(f"{a / b:.2f}" for a, b in
                                   zip(planned[1:], counts[suffix][1:], strict=True))
                print(f"| {name} | {style} | {fmt(ours)} | {fmt(planned)} | "
                      f"{fmt(counts[suffix])} | {ratios} | "
                      f"{grey_ssim(rendered, photo):.3f} | "
                      f"{grey_ssim(theirs_image, photo):.3f} |")
                if args.save_dir:
                    args.save_dir.mkdir(parents=True, exist_ok=True)
                    for who, image in (("ours", rendered), ("author", theirs_image)):
                        cv2.imwrite(str(args.save_dir / f"{name}-{style}-{who}.png"),
                                    cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
        if args.figure:
            write_figure(args.figure, work)
        if not args.no_timing:
            ours_s = command_seconds(work)
            theirs_s = java_seconds(work / "classes", work / "astronaut.png")
            print(f"astronaut Impressionist, whole command, best of 3: painterly_vec "
                  f"{ours_s:.2f} s (paint --example astronaut -o a.svg --png a.png), the "
                  f"author's program {theirs_s:.2f} s (start to its painting written)")


if __name__ == "__main__":
    main()
