"""The README's first command, whole, on two cores and on one, beside the author's program.

    python bench/bench_command.py [--repeat 5] [--java-repo PATH] [--before PATH]

Prints the best and the median of ``--repeat`` runs (interleaved) of ``paint --example
astronaut -o a.svg --png a.png`` on both cores, pinned to one core (``taskset -c 0``: no child
process for the PNG's bottom band, the same bytes), and with the SVG alone; then the parts of
one run in process: ``paint()``, the SVG text, each band of the PNG's render. With
``--java-repo`` (a copy of hertzmann/painterJava) the author's program paints the same photo in
the same run (its Impressionist preset, start to its painting written, under Xvfb), and the
ratios follow. With ``--before`` (another checkout of this project, its files compiled) each
command also runs from that checkout, interleaved with this one's.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import skimage.data

import painterly_vec as pv
from painterly_vec.strokes.raster import band_rows, render_rows

sys.path.insert(0, str(Path(__file__).parent))
from bench_author import build_java, run_java  # noqa: E402

COMMAND = [sys.executable, "-m", "painterly_vec", "paint", "--example", "astronaut",
           "-o", "a.svg", "-q"]
RUNS = {"SVG + PNG, 2 cores": ([], COMMAND + ["--png", "a.png"]),
        "SVG + PNG, 1 core": (["taskset", "-c", "0"], COMMAND + ["--png", "a.png"]),
        "SVG alone": ([], COMMAND)}


def timed(work) -> float:
    started = time.perf_counter()
    work()
    return time.perf_counter() - started


def parts() -> None:
    photo = skimage.data.astronaut()
    seconds = timed(lambda: pv.paint(photo, "impressionist", seed=0))
    painting = pv.paint(photo, "impressionist", seed=0)
    print(f"paint(): {seconds:.3f} s ({painting.stroke_count:,} strokes)")
    print(f"SVG text: {timed(painting.to_svg):.3f} s")
    for name, rows in zip(("top", "bottom"), band_rows(painting.height), strict=True):
        print(f"PNG {name} band, rows {rows[0]}-{rows[1]}: "
              f"{timed(lambda rows=rows: render_rows(painting, rows)):.3f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--java-repo", type=Path, default=os.environ.get("PAINTERJAVA"))
    parser.add_argument("--before", type=Path, help="another checkout, run interleaved")
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}")
    java = (args.java_repo is not None and (args.java_repo / "java").is_dir()
            and all(shutil.which(tool) for tool in ("javac", "java", "xvfb-run")))
    runs = {name: (prefix, command, None) for name, (prefix, command) in RUNS.items()}
    if args.before is not None:
        before = {"PYTHONPATH": str(args.before.resolve())}
        runs |= {f"{name}, before": (prefix, command, before)
                 for name, (prefix, command) in RUNS.items()}
    seconds: dict[str, list[float]] = {name: [] for name in runs}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        if java:
            build_java(args.java_repo, work / "classes")
            photo = work / "astronaut.png"
            import cv2

            cv2.imwrite(str(photo), cv2.cvtColor(skimage.data.astronaut(), cv2.COLOR_RGB2BGR))
            seconds["author's program"] = []
        for _ in range(args.repeat):
            for name, (prefix, command, env) in runs.items():
                environment = os.environ | env if env else None
                seconds[name].append(timed(lambda argv=prefix + command, e=environment:
                                           subprocess.run(argv, cwd=work, check=True,
                                                          capture_output=True, env=e)))
            if java:
                seconds["author's program"].append(run_java(work / "classes", photo)[1]["imp"])
    author = min(seconds["author's program"]) if java else None
    for name, times in seconds.items():
        best = min(times)
        ratio = (f" ({best / author:.2f} of the author's)"
                 if author is not None and name != "author's program" else "")
        print(f"{name}: best {best:.2f} s{ratio}, median {statistics.median(times):.2f} s")
    parts()


if __name__ == "__main__":
    main()
