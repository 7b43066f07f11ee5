"""Benchmark of emphasis (``--emphasis auto``): strokes, the detail of faces, the map's time.

Per portrait, painted without a map and with the automatic one: the strokes, the grey SSIM to
the photo of each detected face's box (mean over the faces), the seconds of the automatic map
alone against those of paint(): as a single run pays them, its cascades loaded first ("map s"),
and with them already loaded, as a video's later frames or a batch worker's later photos pay
them ("warm s"); and the seconds of paint() given the map (best of ``--repeat``, the timings
interleaved).
Portraits: scikit-image's astronaut; the astronaut scaled to 1536 px (painted at the 1,000 px
working size, the map resized to it); six faces of scikit-image's LFW subset in a 3 x 2 grid.
Run:

    python bench/bench_emphasis.py [--style impressionist] [--repeat 3] [--figure FILE.png]
                                   [--video] [--frames 24]

``--video`` adds bench/bench_video.py's videos in the flow mode, without a map and with the
automatic one averaged over time: the warping error, the error to source and the strokes.

``--figure`` writes the picture in the README: astronaut's photo, painted without and with the
automatic map, and the map.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import cv2
import numpy as np
import skimage.data
from skimage.metrics import structural_similarity

import painterly_vec as pv
from painterly_vec.algorithm import emphasis as emphasis_module
from painterly_vec.algorithm.emphasis import emphasis_map, face_boxes


def cold_map(photo: np.ndarray) -> np.ndarray:
    """The automatic map as a single run makes it: the cascades loaded first."""
    emphasis_module._CASCADES.clear()  # the cascades the process has read
    return emphasis_map("auto", photo)[0]


def lfw_grid() -> np.ndarray:
    """Six LFW faces (25 x 25 grey, shipped with scikit-image) at 160 px, 3 x 2, as RGB."""
    faces = np.load(Path(skimage.data.__file__).parent / "lfw_subset.npy")[:6]
    big = [cv2.resize(np.rint(face * 255).astype(np.uint8), (160, 160),
                      interpolation=cv2.INTER_CUBIC) for face in faces]
    grid = np.vstack([np.hstack(big[:3]), np.hstack(big[3:])])
    return np.repeat(grid[..., None], 3, axis=2)


def portraits() -> dict[str, np.ndarray]:
    astronaut = skimage.data.astronaut()
    return {"astronaut": astronaut,
            "astronaut 1536 px": cv2.resize(astronaut, (1536, 1536),
                                            interpolation=cv2.INTER_CUBIC),
            "LFW faces 480 x 320": lfw_grid()}


def face_ssim(painting: pv.Painting, photo: np.ndarray, boxes: np.ndarray) -> float:
    """Mean grey SSIM between the rendered painting and the photo over the face boxes."""
    rendered = cv2.cvtColor(painting.render(), cv2.COLOR_RGB2GRAY)
    grey = cv2.cvtColor(photo, cv2.COLOR_RGB2GRAY)
    scores = [structural_similarity(grey[y : y + h, x : x + w], rendered[y : y + h, x : x + w],
                                    data_range=255) for x, y, w, h in boxes.tolist()]
    return float(np.mean(scores))


def best_seconds(runs: list, repeat: int) -> list[float]:
    """The fastest of ``repeat`` runs of each, taken in turn (so that a machine's load falls
    on all alike)."""
    times: list[list[float]] = [[] for _ in runs]
    for _ in range(repeat):
        for run, taken in zip(runs, times, strict=True):
            started = time.perf_counter()
            run()
            taken.append(time.perf_counter() - started)
    return [min(taken) for taken in times]


FIGURE = (slice(0, 256), slice(96, 352))  # rows, columns of astronaut's head and shoulders


def write_figure(path: Path, style: str) -> None:
    """Photo, without, with, the map: astronaut's head and shoulders, at full size."""
    photo = skimage.data.astronaut()
    emphasis, _ = emphasis_map("auto", photo)
    without = pv.paint(photo, style, seed=0).render()
    with_map = pv.paint(photo, style, seed=0, emphasis=emphasis).render()
    shown = np.repeat(emphasis[..., None], 3, axis=2)
    panels = [image[FIGURE] for image in (photo, without, with_map, shown)]
    cv2.imwrite(str(path), cv2.cvtColor(np.hstack(panels), cv2.COLOR_RGB2BGR),
                [cv2.IMWRITE_PNG_COMPRESSION, 9])


def video_rows(style: str, frames: int) -> None:
    from bench_video import VIDEOS

    from painterly_vec.video.metrics import errors_to_source, warping_error
    from painterly_vec.video.painter import VideoPainter

    print(f"{'video (flow)':<16}{'warp err':>9}{'with':>9}{'ratio':>7}{'err src':>8}"
          f"{'with':>7}{'strokes':>8}{'with':>7}")
    for name in ("pan+zoom", "moving object"):
        clip = VIDEOS[name]((640, 360), frames)
        figures = []
        for emphasis in (None, "auto"):
            painter = VideoPainter(style, seed=0, emphasis=emphasis)
            steps = [painter.step(frame) for frame in clip]
            outputs = [step.image for step in steps]
            figures.append((warping_error(clip, outputs),
                            float(np.mean(errors_to_source(clip, outputs))),
                            float(np.mean([step.painting.stroke_count for step in steps]))))
        (warp, source, strokes), (warp_e, source_e, strokes_e) = figures
        print(f"{name:<16}{warp:>9.5f}{warp_e:>9.5f}{warp_e / warp:>7.3f}{source:>8.2f}"
              f"{source_e:>7.2f}{strokes:>8.0f}{strokes_e:>7.0f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--style", default="impressionist")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--figure", type=Path, help="write the README's picture here")
    parser.add_argument("--video", action="store_true", help="add the video figures")
    parser.add_argument("--frames", type=int, default=24, help="frames per video")
    args = parser.parse_args()
    print(f"style {args.style}; SSIM: grey, over the detected faces' boxes; time: best of "
          f"{args.repeat}, OpenCV with {cv2.getNumThreads()} threads")
    print(f"{'portrait':<22}{'faces':>6}{'strokes':>9}{'with':>8}{'ratio':>7}"
          f"{'SSIM':>7}{'with':>7}{'gain':>7}{'paint s':>9}{'map s':>7}{'share':>7}"
          f"{'warm s':>7}{'share':>7}{'given s':>8}")
    for name, photo in portraits().items():
        boxes = face_boxes(photo)
        emphasis, _ = emphasis_map("auto", photo)
        without = pv.paint(photo, args.style, seed=0)
        with_map = pv.paint(photo, args.style, seed=0, emphasis=emphasis)
        paint_s, map_s, warm_s, given_s = best_seconds(
            [lambda p=photo: pv.paint(p, args.style, seed=0),
             lambda p=photo: cold_map(p),
             lambda p=photo: emphasis_map("auto", p),
             lambda p=photo, e=emphasis: pv.paint(p, args.style, seed=0, emphasis=e)],
            args.repeat)
        plain = face_ssim(without, photo, boxes) if len(boxes) else float("nan")
        sharp = face_ssim(with_map, photo, boxes) if len(boxes) else float("nan")
        print(f"{name:<22}{len(boxes):>6}{without.stroke_count:>9}{with_map.stroke_count:>8}"
              f"{with_map.stroke_count / without.stroke_count:>7.3f}{plain:>7.3f}{sharp:>7.3f}"
              f"{sharp - plain:>+7.3f}{paint_s:>9.3f}{map_s:>7.3f}{map_s / paint_s:>7.1%}"
              f"{warm_s:>7.3f}{warm_s / paint_s:>7.1%}{given_s:>8.3f}")
    if args.video:
        video_rows(args.style, args.frames)
    if args.figure is not None:
        write_figure(args.figure, args.style)
        print(f"wrote {args.figure}")


if __name__ == "__main__":
    main()
