"""The plot estimate of issue 37, whole, and what costs what inside it.

    python bench/bench_plot.py [--repeat 5] [--before PATH]

Prints the best and the median of ``--repeat`` runs of ``paint --example astronaut -o plot.svg
--size 200mm --pens 4 --plot-order --fill-pen 2mm``, in wall time and in CPU time (user +
system: the machine is shared, and the CPU time says what the command itself costs), with the
pen-up travel it reports; with ``--before`` (another checkout of this project) the same
command also runs from there, interleaved with this one's, and whether the two SVGs are the
same bytes. Then a profile of the plot's making in process (this checkout): the cumulative
seconds of its parts.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import platform
import pstats
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMAND = [sys.executable, "-m", "painterly_vec", "paint", "--example", "astronaut",
           "-o", "plot.svg", "--size", "200mm", "--pens", "4", "--plot-order",
           "--fill-pen", "2mm"]
# The parts of the plot's making, by the functions that do them.
PARTS = {"paint()": "paint", "pens chosen": "_pens", "fill passes": "fill_passes",
         "id buffer": "id_buffer", "visible cut": "cut_polylines",
         "nearest neighbour": "_nearest_neighbour", "2-opt": "two_opt",
         "plot SVG text": "svg_text"}


def run(work: Path, env: dict[str, str] | None) -> tuple[float, float, str]:
    """One run in ``work``: wall seconds, CPU seconds, its line of pen-up travel."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    done = subprocess.run(COMMAND, cwd=work, check=False, capture_output=True, text=True,
                          env=os.environ | env if env else None)
    wall = time.perf_counter() - started
    if done.returncode:
        sys.exit(f"{' '.join(COMMAND[1:])} failed in {work}: {done.stderr.strip()}")
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    travel = next((line for line in done.stderr.splitlines() if "pen-up travel" in line), "")
    return wall, cpu, travel.removeprefix("painterly-vec: ")


def parts() -> None:
    import painterly_vec as pv
    from painterly_vec.export.options import OutputOptions
    from painterly_vec.export.outputs import Export
    from painterly_vec.formats.images import example_image

    photo = example_image("astronaut")
    profile = cProfile.Profile()
    profile.enable()
    painting = pv.paint(photo, "impressionist", seed=0)
    options = OutputOptions.parse(size="200mm", pens="4", plot_order=True, fill_pen="2mm")
    export = Export.prepare(options, painting.width, painting.height, seed=0)
    export.svg_text(export.build(painting))
    profile.disable()
    stats = pstats.Stats(profile).stats  # type: ignore[attr-defined]
    print("in process, profiled (cumulative seconds, the profiler's cost included):")
    for label, function in PARTS.items():
        seconds = sum(value[3] for key, value in stats.items() if key[2] == function)
        print(f"  {label}: {seconds:.3f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--before", type=Path, help="another checkout, run interleaved")
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, load average {os.getloadavg()[0]:.1f} at the start")
    runs: dict[str, dict[str, str] | None] = {"this checkout": None}
    if args.before is not None:
        runs["before"] = {"PYTHONPATH": str(args.before.resolve())}
    with tempfile.TemporaryDirectory() as tmp:
        folders = {name: Path(tmp) / str(n) for n, name in enumerate(runs)}
        for folder in folders.values():
            folder.mkdir()
        figures: dict[str, list[tuple[float, float, str]]] = {name: [] for name in runs}
        for _ in range(args.repeat):
            for name, env in runs.items():
                figures[name].append(run(folders[name], env))
        for name, rows in figures.items():
            walls, cpus = [row[0] for row in rows], [row[1] for row in rows]
            print(f"{name}: wall best {min(walls):.2f} s, median {statistics.median(walls):.2f}"
                  f" s; CPU best {min(cpus):.2f} s, median {statistics.median(cpus):.2f} s; "
                  f"{rows[0][2]}")
        if args.before is not None:
            same = ((folders["this checkout"] / "plot.svg").read_bytes()
                    == (folders["before"] / "plot.svg").read_bytes())
            print(f"the two plot SVGs: {'the same bytes' if same else 'different'}")
    parts()


if __name__ == "__main__":
    main()
