"""Benchmark of scale-out: a batch of photos and a segmented video on 1 and 2 local workers and
on a 2-worker Dask LocalCluster (loopback only), checking that every run gives the same bytes.

Prints wall times, speedups, the peak memory of the largest worker, and the video's warping
error and error to source with and without segments. Every run is a fresh process. Run:

    python bench/bench_scale.py [--photos 8] [--width 1280] [--frames 96] [--size 640x360]
                                [--segment 48]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from bench_video import pan_zoom  # noqa: E402

PHOTOS = ("astronaut", "chelsea", "coffee", "rocket", "motorcycle_left", "astronaut",
          "chelsea", "coffee")


def make_photos(folder: Path, count: int, width: int) -> None:
    """``count`` photographs, scaled to ``width`` pixels wide (mirrored where repeated, so
    that no two are the same painting)."""
    from painterly_vec.formats.images import example_image

    for n in range(count):
        name = PHOTOS[n % len(PHOTOS)]
        image = example_image(name)
        if PHOTOS.index(name) < n:  # a repeat
            image = image[:, ::-1]
        height = round(image.shape[0] * width / image.shape[1])
        image = cv2.resize(image, (width, height), interpolation=cv2.INTER_CUBIC)
        cv2.imwrite(str(folder / f"{n:02d}_{name}.png"), image[..., ::-1])


def run(call: str) -> dict:
    """One run as its own process: wall time, the peak memory of the client process and of
    the largest worker (as the workers measured themselves), in MB."""
    code = ("import json, resource, sys, time\n"
            "from pathlib import Path\n"
            "from painterly_vec.batch.tasks import paint_many\n"
            "from painterly_vec.algorithm.settings import PaintSettings\n"
            "from painterly_vec.video.frames import FrameSource\n"
            "from painterly_vec.video.job import VideoJob, VideoSettings\n"
            "t = time.perf_counter()\n"
            f"worker_mb = {call}\n"
            "seconds = time.perf_counter() - t\n"
            "me = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024\n"
            "print(json.dumps({'seconds': seconds, 'client_mb': me, 'worker_mb': worker_mb}))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=False)
    if done.returncode != 0:
        raise SystemExit(f"run failed: {call}\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def batch_call(photos: Path, out: Path, engine: str) -> str:
    return f"paint_many([{str(photos)!r}], out_dir={str(out)!r}, {engine}).peak_worker_mb"


def video_call(clip: Path, out: Path, segment: int, engine: str) -> str:
    return ("(lambda job: (job.run(), job.peak_worker_mb)[1])("
            f"VideoJob(FrameSource({str(clip)!r}), Path({str(out / 'v.mkv')!r}), "
            f"VideoSettings(PaintSettings.parse('impressionist'), segment={segment}), "
            f"png_dir=Path({str(out / 'png')!r}), {engine}))")


def digest(folder: Path) -> str:
    sha = hashlib.sha256()
    for path in sorted(folder.rglob("*")):
        if path.is_file() and path.suffix != ".mkv":
            sha.update(path.name.encode() + path.read_bytes())
    return sha.hexdigest()[:12]


def video_frames_digest(path: Path) -> str:
    sha = hashlib.sha256()
    capture = cv2.VideoCapture(str(path))
    while True:
        ok, frame = capture.read()
        if not ok:
            return sha.hexdigest()[:12]
        sha.update(frame.tobytes())


def engines(cluster_address: str | None) -> list[tuple[str, str]]:
    runs = [("1 worker", "workers=1"), ("2 workers", "workers=2")]
    if cluster_address:
        runs.append(("Dask, 2 workers", f"scheduler={cluster_address!r}"))
    return runs


def report(title: str, results: list[tuple[str, dict, str]]) -> None:
    base = results[0][1]["seconds"]
    print(f"\n{title}")
    print(f"{'engine':<16} {'seconds':>8} {'speedup':>8} {'client MB':>10} {'worker MB':>10}"
          "  outputs")
    for name, figures, sums in results:
        print(f"{name:<16} {figures['seconds']:8.2f} {base / figures['seconds']:8.2f} "
              f"{figures['client_mb']:10.0f} {figures['worker_mb']:10.0f}  {sums}")
    same = len({sums for _, _, sums in results}) == 1
    print("same bytes on every engine" if same else "OUTPUTS DIFFER between engines")


def warping(frames: list[np.ndarray], folder: Path) -> tuple[float, float]:
    from painterly_vec.video.metrics import errors_to_source, warping_error

    outputs = [cv2.imread(str(p))[..., ::-1] for p in sorted(folder.glob("frame_*.png"))]
    return warping_error(frames, outputs), float(np.mean(errors_to_source(frames, outputs)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--photos", type=int, default=8)
    parser.add_argument("--width", type=int, default=1280, help="photo width in pixels")
    parser.add_argument("--frames", type=int, default=96)
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--segment", type=int, default=48)
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()
    size = tuple(int(v) for v in args.size.split("x"))
    work = Path(tempfile.mkdtemp(prefix="bench-scale-"))
    cluster = None
    try:
        if not args.no_dask:
            from distributed import LocalCluster

            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address="127.0.0.1:0")
        address = cluster.scheduler_address if cluster else None
        print(f"machine: {os.cpu_count()} cores; python {sys.version.split()[0]}")

        photos = work / "photos"
        photos.mkdir()
        make_photos(photos, args.photos, args.width)
        results = []
        for name, engine in engines(address):
            out = work / f"batch-{len(results)}"
            figures = run(batch_call(photos, out, engine))
            results.append((name, figures, digest(out)))
        report(f"batch: {args.photos} photos {args.width} px wide, Impressionist", results)

        frames = pan_zoom(size, args.frames)
        clip = work / "clip"
        clip.mkdir()
        for n, frame in enumerate(frames):
            cv2.imwrite(str(clip / f"f_{n:04d}.png"), frame[..., ::-1])
        results = []
        for name, engine in engines(address):
            out = work / f"video-{len(results)}"
            (out / "png").mkdir(parents=True)
            figures = run(video_call(clip, out, args.segment, engine))
            results.append((name, figures, f"{digest(out / 'png')} "
                                           f"{video_frames_digest(out / 'v.mkv')}"))
        report(f"video: {args.frames} frames {args.size}, flow, segments of {args.segment}",
               results)
        whole = work / "video-whole"
        (whole / "png").mkdir(parents=True)
        run(video_call(clip, whole, args.frames, "workers=1"))
        print(f"\n{'video':<28} {'warping error':>14} {'error to source':>16}")
        for name, folder in ((f"one segment of {args.frames}", whole / "png"),
                             (f"segments of {args.segment}", work / "video-0" / "png")):
            warp, source = warping(frames, folder)
            print(f"{name:<28} {warp:14.5f} {source:16.2f}")
    finally:
        if cluster is not None:
            cluster.close()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
