"""The working size and the stroke budget: strokes and whole-command times.

A 4000 x 3000 photo (scikit-image's coffee, scaled up) against the same photo scaled to the
working size (1000 x 750), each painted by the whole command, with and without a PNG; then
``--strokes N`` on astronaut for a few budgets.

    python bench/bench_worksize.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import skimage.data

_SUMMARY = re.compile(r"= (\d+) strokes(?: \(([^)]*)\))?")


def run(args: list[str], cwd: Path, repeat: int) -> tuple[float, int, str]:
    """The fastest whole run of the command, its stroke count and the summary's note."""
    best, summary = float("inf"), ""
    for _ in range(repeat):
        started = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "painterly_vec", *args], cwd=cwd,
                              check=True, capture_output=True, text=True)
        best = min(best, time.perf_counter() - started)
        summary = done.stderr
    match = _SUMMARY.search(summary)
    assert match is not None, summary
    return best, int(match.group(1)), match.group(2) or ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}; best of {args.repeat}")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        big = cv2.resize(skimage.data.coffee(), (4000, 3000), interpolation=cv2.INTER_CUBIC)
        small = cv2.resize(big, (1000, 750), interpolation=cv2.INTER_AREA)
        for name, image in (("big.png", big), ("small.png", small)):
            cv2.imwrite(str(work / name), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
        print("| photo | outputs | strokes | whole command s |")
        print("| --- | --- | --- | --- |")
        for extra in ([], ["--png", "out.png"]):
            for name in ("big.png", "small.png"):
                seconds, strokes, _ = run(["paint", name, "-o", "out.svg", *extra], work,
                                          args.repeat)
                outputs = "SVG" + (" and PNG" if extra else "")
                print(f"| {name} | {outputs} | {strokes:,} | {seconds:.2f} |")
        print("\n| astronaut, --strokes | strokes | whole command s | chosen |")
        print("| --- | --- | --- | --- |")
        for budget in (3000, 10000, 50000, 200000):
            seconds, strokes, note = run(["paint", "--example", "astronaut", "-o", "out.svg",
                                          "--strokes", str(budget)], work, 1)
            print(f"| {budget:,} | {strokes:,} | {seconds:.2f} | {note} |")


if __name__ == "__main__":
    main()
