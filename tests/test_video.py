"""The video mode: identity seeding, flow advection, pruning, coherence, the command line."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
import skimage.data

import painterly_vec as pv
from painterly_vec.algorithm.quality import coverage, error_to_source
from painterly_vec.algorithm.reference import build_reference
from painterly_vec.cli import main
from painterly_vec.errors import InputError
from painterly_vec.strokes.model import Layer
from painterly_vec.style import load_style
from painterly_vec.video.coherence import (
    MIN_FLOW,
    advect,
    cover_depth,
    in_frame,
    mismatch,
    revealed,
    steadied,
    visible,
)
from painterly_vec.video.flow import sample
from painterly_vec.video.metrics import warping_error
from painterly_vec.video.painter import PRUNE_MARGIN, VideoPainter, paint_video

SPEED = 2  # pixels per frame of the synthetic pan


@pytest.fixture(scope="module")
def wide() -> np.ndarray:
    """The astronaut photo, 200 x 200 pixels: room for small pans."""
    return cv2.resize(skimage.data.astronaut(), (200, 200), interpolation=cv2.INTER_AREA)


def pan(wide: np.ndarray, count: int, speed: int = SPEED, size=(96, 72)) -> list[np.ndarray]:
    """A camera moving right: the content moves ``speed`` pixels left every frame."""
    width, height = size
    return [wide[40 : 40 + height, 40 + speed * t : 40 + speed * t + width].copy()
            for t in range(count)]


def by_id(layer: Layer) -> dict[int, np.ndarray]:
    return {int(i): layer.points[a:b] for i, a, b in
            zip(layer.ids, layer.offsets[:-1], layer.offsets[1:], strict=True)}


def test_a_fresh_frame_has_exactly_the_strokes_of_paint(astronaut):
    result = VideoPainter("colorist-wash", seed=4, coherence="independent").step(astronaut)
    assert result.fresh
    assert result.painting.to_svg() == pv.paint(astronaut, "colorist-wash", seed=4).to_svg()


def test_frames_over_the_working_size_paint_as_paint_paints_them(astronaut):
    """A frame larger than the working size is painted scaled down to it, its strokes in the
    frame's coordinates; a carried frame stays in the frame's coordinates too."""
    fresh = VideoPainter("colorist-wash", seed=4, coherence="independent", work_size=64)
    assert fresh.step(astronaut, render=False).painting.to_svg() == pv.paint(
        astronaut, "colorist-wash", seed=4, work_size=64).to_svg()
    painter = VideoPainter("colorist-wash", seed=4, coherence="flow", work_size=64)
    first = painter.step(astronaut, render=False).painting
    second = painter.step(np.roll(astronaut, 3, axis=1)).painting
    assert (second.width, second.height) == (128, 128)
    assert second.layers[0].radius == first.layers[0].radius == 2 * load_style(
        "colorist-wash").radii[0]  # brushes of the 64-pixel frame, in 128-pixel coordinates
    assert painter.state.previous.shape == (64, 64, 3)  # carried at the working size
    with pytest.raises(InputError, match="128 x 128"):
        painter.step(astronaut[:100])


def test_a_fresh_coherent_frame_drops_only_the_strokes_its_layer_covers(astronaut):
    painted = pv.paint(astronaut, "impressionist", seed=1)
    result = VideoPainter("impressionist", seed=1).step(astronaut)
    for full, kept in zip(painted.layers, result.painting.layers, strict=True):
        shown = visible(full, painted.width, painted.height)
        assert 0 < len(kept) == shown.sum() < len(full)
        assert np.array_equal(kept.ids, full.ids[shown])
        assert np.array_equal(kept.points, np.concatenate(
            [p for p, s in zip(np.split(full.points, full.offsets[1:-1]), shown, strict=True)
             if s]))
    # Only antialiased edges of the dropped strokes could have shown: a few pixels in part.
    assert coverage(result.painting) > 0.999


def test_independent_frames_key_their_choices_by_stroke_identity(astronaut):
    # Change only the bottom right corner: far from it, the same cells get the same strokes,
    # jitter and relative drawing order.
    changed = astronaut.copy()
    changed[-30:, -30:] = (20, 200, 40)
    first, second = (pv.paint(image, "colorist-wash", seed=2) for image in (astronaut, changed))
    layer_a, layer_b = first.layers[0], second.layers[0]
    ids_b = set(layer_b.ids.tolist())
    common = [i for i in layer_a.ids.tolist() if i in ids_b]
    assert len(common) > 0.8 * len(layer_a)
    rank_a = {int(i): n for n, i in enumerate(layer_a.ids) if i in common}
    rank_b = {int(i): n for n, i in enumerate(layer_b.ids) if i in common}
    assert sorted(common, key=rank_a.get) == sorted(common, key=rank_b.get)
    color_a = dict(zip(layer_a.ids.tolist(), layer_a.colors.tolist(), strict=True))
    color_b = dict(zip(layer_b.ids.tolist(), layer_b.colors.tolist(), strict=True))
    points_a = by_id(layer_a)
    top = [i for i in common if points_a[i][:, 1].max() < 60]
    assert top and all(color_a[i] == color_b[i] for i in top)


def test_advection_moves_points_with_the_flow_and_ignores_tiny_flows():
    layer = Layer(radius=2.0, opacity=1.0, points=[[10.5, 10.5], [20.25, 30.75], [5.5, 6.5]],
                  offsets=[0, 2, 3], colors=[[1, 2, 3], [4, 5, 6]])
    flow = np.zeros((40, 40, 2), np.float32)
    flow[..., 0], flow[..., 1] = 1.5, -0.5
    assert np.allclose(advect(layer, flow).points, layer.points + [1.5, -0.5])
    flow[...] = MIN_FLOW / 2
    assert np.array_equal(advect(layer, flow).points, layer.points)


def test_flow_samples_many_points_bilinearly():
    field = np.zeros((30, 40, 2), np.float32)
    field[..., 0] = np.arange(40)[None, :]  # value = column
    field[..., 1] = np.arange(30)[:, None]  # value = row
    rng = np.random.default_rng(1)
    points = rng.uniform([0.5, 0.5], [39.5, 29.5], size=(40_000, 2))
    assert np.allclose(sample(field, points), points - 0.5, atol=1 / 32 + 1e-6)  # 5-bit remap


def test_a_pan_of_known_speed_moves_the_kept_strokes_by_that_speed(wide):
    frames = pan(wide, 3)
    painter = VideoPainter("impressionist", coherence="flow")
    before = painter.step(frames[0]).painting
    painter.step(frames[1])
    after = painter.step(frames[2]).painting
    shifts = []
    for old, new in zip(before.layers, after.layers, strict=True):
        old_points, new_points = by_id(old), by_id(new)
        for i in set(old_points) & set(new_points):
            inner = (old_points[i][:, 0] > 12) & (old_points[i][:, 0] < 84)
            shifts.append((new_points[i] - old_points[i])[inner])
    shifts = np.concatenate(shifts)
    assert len(shifts) > 200
    assert np.allclose(np.median(shifts, axis=0), [-2 * SPEED, 0], atol=0.25)
    assert np.mean(np.abs(shifts[:, 0] + 2 * SPEED) < 0.5) > 0.8


def test_a_still_background_keeps_its_strokes_exactly_where_they_were(wide):
    background = cv2.resize(skimage.data.chelsea(), (120, 80), interpolation=cv2.INTER_AREA)
    frames = []
    for t in range(3):
        frame = background.copy()
        frame[20:44, 10 + 3 * t : 34 + 3 * t] = wide[60:84, 60:84]  # a patch moving right
        frames.append(frame)
    painter = VideoPainter("impressionist", coherence="flow")
    before, _, after = (painter.step(f).painting for f in frames)
    still = 0
    for old, new in zip(before.layers, after.layers, strict=True):
        old_points, new_points = by_id(old), by_id(new)
        for i in set(old_points) & set(new_points):
            if old_points[i][:, 0].min() > 75:  # far right of the moving patch
                assert np.array_equal(old_points[i], new_points[i])
                still += 1
    assert still > 20


def test_strokes_that_leave_the_frame_are_recognised():
    layer = Layer(radius=2.0, opacity=1.0, points=[[-5, 3], [-1, 3], [5, 5], [50, 5]],
                  offsets=[0, 2, 4], colors=[[0, 0, 0], [0, 0, 0]])
    assert in_frame(layer, (10, 10)).tolist() == [False, True]


def test_a_stroke_covered_by_later_ones_of_its_layer_is_not_visible():
    layer = Layer(radius=3.0, opacity=1.0, points=[[10, 10], [10, 10], [30, 10]],
                  offsets=[0, 1, 2, 3], colors=[[9, 9, 9], [200, 0, 0], [0, 0, 200]])
    assert visible(layer, 40, 20).tolist() == [False, True, True]


def test_only_pixels_where_a_leaving_stroke_was_on_top_count_as_revealed():
    coarse = Layer(radius=3.0, opacity=1.0, points=[[10, 10], [30, 10]], offsets=[0, 1, 2],
                   colors=[[1, 1, 1], [2, 2, 2]])
    fine = Layer(radius=3.0, opacity=1.0, points=[[10, 10], [10, 10]], offsets=[0, 1, 2],
                 colors=[[3, 3, 3], [4, 4, 4]])
    # The first fine stroke lies wholly under the second: its leaving reveals nothing.
    first, second = revealed([coarse, fine], [np.array([False, True]),
                                              np.array([True, False])], 40, 20)
    assert first[10, 30] and not first[10, 10] and first.sum() == second.sum()


def test_a_translucent_stroke_shows_through_a_few_strokes_above_it():
    def stack(count: int, opacity: float) -> Layer:
        return Layer(radius=3.0, opacity=opacity, points=[[10, 10]] * count,
                     offsets=np.arange(count + 1), colors=[[9, 9, 9]] * count)

    # A stroke under k others shows with weight alpha (1 - alpha)^k; under 22% it is hidden.
    assert cover_depth(1.0) == 1 and cover_depth(0.7) == 1 and cover_depth(0.5) == 2
    assert visible(stack(3, 0.5), 20, 20).tolist() == [False, True, True]
    assert visible(stack(2, 0.5), 20, 20).all()


def test_strokes_whose_colour_no_longer_matches_are_pruned(astronaut):
    painter = VideoPainter("impressionist", coherence="paint-over")
    painter.step(astronaut)
    repainted = astronaut.copy()
    repainted[20:100, 20:100] = (255, 0, 255)
    result = painter.step(repainted)
    style = painter.style
    assert result.counts["pruned"] > 0 and result.counts["added"] > 0
    for layer, births in zip(result.painting.layers, painter.state.births, strict=True):
        old = layer.ids < (1 << 32)  # born in the first frame
        steady = steadied(build_reference(repainted, layer.radius, style), layer.radius, style)
        error = mismatch(layer, steady)
        limit = births + PRUNE_MARGIN * style.threshold
        assert np.all(error[old] <= limit[old])
        deep = [o and np.all((p > 30) & (p < 90))
                for p, o in zip(by_id(layer).values(), old, strict=True)]
        assert not any(deep)  # every old stroke inside the repainted square has left


@pytest.mark.parametrize("coherence", ["flow", "paint-over", "independent"])
def test_a_static_video_gives_byte_identical_svgs(astronaut, coherence):
    svgs = [p.to_svg() for p in paint_video([astronaut] * 4, "expressionist", seed=3,
                                            coherence=coherence)]
    assert svgs[0] == svgs[1] == svgs[2] == svgs[3]


def test_flow_halves_the_warping_error_of_independent_painting(wide):
    frames = pan(wide, 5)
    outputs = {}
    for mode in ("independent", "flow"):
        painter = VideoPainter("impressionist", coherence=mode)
        outputs[mode] = [painter.step(f).image for f in frames]
    independent = warping_error(frames, outputs["independent"])
    flow = warping_error(frames, outputs["flow"])
    assert flow <= 0.5 * independent
    source = [np.mean([error_to_source(o, f) for o, f in zip(outputs[m], frames, strict=True)])
              for m in ("independent", "flow")]
    assert source[1] <= 1.1 * source[0]


def test_refit_colors_keeps_the_strokes_and_coherence_and_brings_the_colours_closer(wide):
    frames = pan(wide, 5)
    plain, fitted = VideoPainter("impressionist"), VideoPainter("impressionist",
                                                               refit_colors=True)
    outputs: dict[str, list] = {"plain": [], "fitted": []}
    for frame in frames:
        a, b = plain.step(frame), fitted.step(frame)
        for one, two in zip(a.painting.layers, b.painting.layers, strict=True):
            assert np.array_equal(one.points, two.points) and np.array_equal(one.ids, two.ids)
        outputs["plain"].append(a.image)
        outputs["fitted"].append(b.image)
    errors = {name: np.mean([error_to_source(o, f) for o, f in zip(images, frames,
                                                                    strict=True)])
              for name, images in outputs.items()}
    assert errors["fitted"] < 0.9 * errors["plain"], errors
    warp = {name: warping_error(frames, images) for name, images in outputs.items()}
    assert warp["fitted"] <= 1.1 * warp["plain"], warp
    still = [p.to_svg() for p in paint_video([frames[0]] * 3, "impressionist")]
    painter = VideoPainter("impressionist", refit_colors=True)
    refit = [painter.step(frames[0]).painting.to_svg() for _ in range(3)]
    assert refit[0] == refit[1] == refit[2] != still[0]


def test_warping_error_is_zero_for_a_still_output_and_counts_flicker(wide):
    frames = pan(wide, 3)
    assert warping_error(frames, frames) < 1e-3
    rng = np.random.default_rng(0)
    noisy = [np.clip(f + rng.normal(0, 20, f.shape), 0, 255).astype(np.uint8) for f in frames]
    assert warping_error(frames, noisy) > 10 * warping_error(frames, frames)


def test_a_scene_cut_and_keyframes_start_fresh_paintings(astronaut, chelsea):
    cat = cv2.resize(chelsea, astronaut.shape[1::-1])
    painter = VideoPainter("impressionist")
    fresh = [painter.step(f).fresh for f in [astronaut] * 3 + [cat] * 2]
    assert fresh == [True, False, False, True, False]
    painter = VideoPainter("impressionist", keyframe_every=2)
    assert [painter.step(astronaut).fresh for _ in range(5)] == [True, False, True, False, True]


# The command line, in-process.

def write_frames(folder, frames) -> None:
    folder.mkdir()
    for n, frame in enumerate(frames, start=1):
        cv2.imwrite(str(folder / f"f_{n}.png"), frame[..., ::-1])


def count_frames(path) -> int:
    capture = cv2.VideoCapture(str(path))
    count = 0
    while capture.read()[0]:
        count += 1
    return count


def test_cli_ctrl_c_keeps_finished_segments_and_resume_finishes_the_same(
        tmp_path, wide, capsys, monkeypatch):
    write_frames(tmp_path / "in", pan(wide, 6, size=(48, 32)))
    whole, part = tmp_path / "whole", tmp_path / "part"
    common = ["--segment", "3", "--workers", "1"]
    assert main(["video", str(tmp_path / "in"), "-o", str(tmp_path / "a.mkv"), "--svg-dir",
                 str(whole), "--png-dir", str(tmp_path / "png"), *common]) == 0
    assert count_frames(tmp_path / "a.mkv") == 6
    assert len(list((tmp_path / "png").glob("frame_*.png"))) == 6
    (tmp_path / "b.mkv").write_bytes(b"an older video")

    step = VideoPainter.step
    calls = []

    def interrupted(self, frame, **options):
        calls.append(1)
        if len(calls) == 8:  # in the second segment: the first (6 frames with its fade) is done
            raise KeyboardInterrupt
        return step(self, frame, **options)

    monkeypatch.setattr(VideoPainter, "step", interrupted)
    assert main(["video", str(tmp_path / "in"), "-o", str(tmp_path / "b.mkv"), "--svg-dir",
                 str(part), *common]) == 130
    assert "--resume goes on" in capsys.readouterr().err
    assert (tmp_path / "b.mkv").read_bytes() == b"an older video"  # replaced only when whole
    assert sorted(p.name for p in part.glob("*.svg")) == ["frame_000001.svg", "frame_000002.svg",
                                                          "frame_000003.svg"]
    monkeypatch.setattr(VideoPainter, "step", step)
    assert main(["video", str(tmp_path / "in"), "-o", str(tmp_path / "b.mkv"), "--svg-dir",
                 str(part), "--resume", *common]) == 0
    assert count_frames(tmp_path / "b.mkv") == 6
    for n in range(1, 7):
        name = f"frame_{n:06d}.svg"
        assert (whole / name).read_text() == (part / name).read_text()
    assert "painted 3 frames" in capsys.readouterr().err
    assert not (tmp_path / ".b.mkv.parts").exists()


def test_cli_start_and_frames_pick_the_frames(tmp_path, wide):
    frames = pan(wide, 4, size=(48, 32))
    write_frames(tmp_path / "in", frames)
    assert main(["video", str(tmp_path / "in") + "/f_*.png", "-o", str(tmp_path / "o.mp4"),
                 "--svg-dir", str(tmp_path / "svg"), "--start", "2", "--frames", "1",
                 "--seed", "5", "--coherence", "independent", "-q"]) == 0
    assert [p.name for p in (tmp_path / "svg").glob("*.svg")] == ["frame_000001.svg"]
    assert (tmp_path / "svg" / "frame_000001.svg").read_text() == pv.paint(frames[2],
                                                                          seed=5).to_svg()


def test_cli_work_size_paints_frames_scaled_down(tmp_path, wide):
    frames = pan(wide, 2, size=(48, 32))
    write_frames(tmp_path / "in", frames)
    assert main(["video", str(tmp_path / "in") + "/f_*.png", "-o", str(tmp_path / "o.mp4"),
                 "--svg-dir", str(tmp_path / "svg"), "--frames", "1", "--work-size", "24",
                 "--coherence", "independent", "-q"]) == 0
    assert (tmp_path / "svg" / "frame_000001.svg").read_text() == pv.paint(
        frames[0], work_size=24).to_svg() != pv.paint(frames[0]).to_svg()


def test_cli_refit_colors_writes_the_frames_the_painter_makes_with_it(tmp_path, wide):
    frames = pan(wide, 2, size=(48, 32))
    write_frames(tmp_path / "in", frames)
    assert main(["video", str(tmp_path / "in") + "/f_*.png", "-o", str(tmp_path / "o.mp4"),
                 "--svg-dir", str(tmp_path / "svg"), "--frames", "1", "--refit-colors",
                 "-q"]) == 0
    painter = VideoPainter("impressionist", refit_colors=True, detect_cuts=False)
    assert (tmp_path / "svg" / "frame_000001.svg").read_text() == painter.step(
        frames[0]).painting.to_svg() != pv.paint(frames[0]).to_svg()


def test_cli_skips_an_unreadable_frame_with_a_warning(tmp_path, wide, capsys):
    write_frames(tmp_path / "in", pan(wide, 3, size=(48, 32)))
    (tmp_path / "in" / "f_2.png").write_bytes(b"not a png")
    assert main(["video", str(tmp_path / "in"), "-o", str(tmp_path / "o.avi")]) == 0
    err = capsys.readouterr().err
    assert "warning: skipped an unreadable frame after input frame 1" in err
    assert "1 unreadable frames skipped" in err
    assert count_frames(tmp_path / "o.avi") == 2


@pytest.mark.parametrize("case, code, message", [
    ("text", 1, "not a video"),
    ("empty", 1, "holds no images"),
    ("sizes", 1, "f_2.png' is 48 x 40 pixels but the first frame read is 48 x 32; frames "
                 "must keep one size"),
    ("wide", 1, "cannot encode"),
    ("suffix", 2, "must end in"),
    ("resume", 1, "nothing to resume"),
    ("missing", 1, "does not exist"),
    ("resume-without-svg-dir", 1, "nothing to resume"),
    ("png-dir-is-input", 2, "holds the input frames"),
    ("glob-folder", 2, "holds the input frames"),
    ("missing-with-svg-dir", 1, "does not exist"),
])
def test_cli_bad_inputs_give_one_line_errors(tmp_path, wide, capsys, case, code, message):
    output = tmp_path / ("o.gif" if case == "suffix" else "o.mp4")
    source = tmp_path / "in"
    extra = []
    if case == "text":
        source = tmp_path / "notes.mp4"
        source.write_text("hello")
    elif case == "empty":
        source.mkdir()
    elif case == "sizes":
        write_frames(source, [wide[:32, :48], wide[:40, :48]])
    elif case == "wide":
        write_frames(source, [np.zeros((4, 70000, 3), np.uint8)])
    elif case == "resume":
        write_frames(source, [wide[:32, :48]])
        extra = ["--resume", "--svg-dir", str(tmp_path / "svg")]
    elif case == "suffix":
        write_frames(source, [wide[:32, :48]])
    elif case == "missing":
        source = tmp_path / "nothing.mp4"
    elif case == "resume-without-svg-dir":
        write_frames(source, [wide[:32, :48]])
        extra = ["--resume"]
    elif case == "png-dir-is-input":
        write_frames(source, [wide[:32, :48]])
        extra = ["--png-dir", str(source)]
    elif case == "glob-folder":
        write_frames(source, [wide[:32, :48]])
        source = tmp_path / "i*" / "*.png"
        extra = ["--png-dir", str(tmp_path / "in")]
    elif case == "missing-with-svg-dir":
        source = tmp_path / "nothing.mp4"
        extra = ["--svg-dir", str(tmp_path)]
    assert main(["video", str(source), "-o", str(output), *extra]) == code
    err = capsys.readouterr().err.strip()
    assert message in err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
