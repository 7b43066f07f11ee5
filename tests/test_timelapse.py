"""The timelapse: strokes drawn in painted order, ending on the painting as its PNG shows it."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from PIL import Image

import painterly_vec as pv
from painterly_vec.cli import main
from painterly_vec.cli.common import error_text
from painterly_vec.errors import OptionError
from painterly_vec.export.timelapse import (
    FPS,
    MAX_FRAMES,
    MAX_SIDE,
    plan_timelapse,
    timelapse_frames,
    write_timelapse,
)

from .conftest import small_photo

# Lossy encoders, stated: mean |difference| (0..255) of the last frame to the painting's PNG.
# A GIF maps the painting to 254 of its colours (and its canvas exactly): about 2.3 here. An
# MP4 is H.264 with 4:2:0 colour (a stroke's edge shares its chroma with its neighbours):
# about 3.7 on the last drawing frame of this small painting; the frame before the last
# drawing frame is 14.5 away.
GIF_TOLERANCE = 4.0
MP4_TOLERANCE = 5.0


@pytest.fixture(scope="module")
def painting() -> pv.Painting:
    photo = small_photo("astronaut", 96)[16:80]  # 96 x 64
    return pv.paint(photo, "impressionist", seed=0)


def gif_frames(path) -> tuple[list[np.ndarray], list[int]]:
    with Image.open(path) as gif:
        frames, durations = [], []
        for index in range(gif.n_frames):
            gif.seek(index)
            frames.append(np.asarray(gif.convert("RGB")).astype(np.int16))
            durations.append(gif.info["duration"])
    return frames, durations


def mp4_frames(path) -> list[np.ndarray]:
    capture = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, bgr = capture.read()
        if not ok:
            break
        frames.append(bgr[..., ::-1].astype(np.int16))
    capture.release()
    return frames


@pytest.mark.parametrize("style", ["impressionist", "colorist-wash", "pointillist"])
def test_frames_draw_the_strokes_in_painted_order_and_end_on_the_render(painting, style):
    # Colorist Wash's strokes are translucent, Pointillist's dots are discs.
    if style != "impressionist":
        painting = pv.paint(small_photo("astronaut", 96)[16:80], style, seed=0)
    plan = plan_timelapse(painting.width, painting.height, ".gif", seconds=1.2, hold=0)
    frames = [frame.copy() for frame in timelapse_frames(painting, plan)]
    assert len(frames) == plan.drawing == 30
    assert np.array_equal(frames[-1], painting.render())  # drawn on one canvas, bit for bit
    # Frame i is the painting cut after its first N i / n strokes, layer by layer.
    sizes = np.cumsum([len(layer) for layer in painting.layers])
    for i in (1, 7, 15, 22):
        count = painting.stroke_count * i // plan.drawing
        layers = []
        for layer, end in zip(painting.layers, sizes, strict=True):
            keep = max(0, min(len(layer), count - (end - len(layer))))
            layers.append(layer.take(np.arange(keep)))
        cut = pv.Painting(painting.width, painting.height, painting.canvas, tuple(layers))
        assert np.array_equal(frames[i - 1], cut.render()), i
    # It comes closer to the painting as it goes.
    away = [np.abs(f.astype(int) - frames[-1]).mean() for f in frames]
    assert away[0] > away[len(frames) // 2] > away[-2] > away[-1] == 0


def test_gif_ends_on_the_png_and_holds_it(painting, tmp_path):
    path = tmp_path / "t.gif"
    plan = write_timelapse(painting, path, seconds=1.0, hold=1.5)
    frames, durations = gif_frames(path)
    assert len(frames) == plan.drawing == FPS
    assert durations[:-1] == [1000 // FPS] * (FPS - 1) and durations[-1] == 1000 // FPS + 1500
    reference = painting.render().astype(np.int16)
    assert frames[-1].shape == reference.shape
    assert np.abs(frames[-1] - reference).mean() < GIF_TOLERANCE
    # The tolerance sees a wrong frame: one half way, still unfinished.
    assert np.abs(frames[len(frames) // 2] - reference).mean() > GIF_TOLERANCE
    # The canvas keeps its colour exactly where it still shows.
    first = next(timelapse_frames(painting, plan))
    bare = (first == painting.canvas).all(axis=-1)
    assert bare.any() and (frames[0][bare] == painting.canvas).all()
    again = tmp_path / "again.gif"
    write_timelapse(painting, again, seconds=1.0, hold=1.5)
    assert again.read_bytes() == path.read_bytes()


def test_mp4_has_the_frames_asked_for_and_ends_on_the_png(painting, tmp_path):
    path = tmp_path / "t.mp4"
    plan = write_timelapse(painting, path, seconds=0.8, hold=0.4)
    frames = mp4_frames(path)
    assert (plan.drawing, plan.hold) == (20, 10)
    assert len(frames) == 30
    reference = painting.render().astype(np.int16)
    assert np.abs(frames[-1] - reference).mean() < MP4_TOLERANCE
    assert np.abs(frames[plan.drawing - 1] - reference).mean() < MP4_TOLERANCE
    assert np.abs(frames[plan.drawing // 2] - reference).mean() > MP4_TOLERANCE
    assert not list(tmp_path.glob(".*"))  # no temporary left
    write_timelapse(painting, tmp_path / "again.mp4", seconds=0.8, hold=0.4)
    assert (tmp_path / "again.mp4").read_bytes() == path.read_bytes()


def test_frame_size_is_bounded_and_even_for_mp4():
    assert (plan_timelapse(95, 63, ".mp4").width, plan_timelapse(95, 63, ".mp4").height) \
        == (96, 64)
    assert (plan_timelapse(95, 63, ".gif").width, plan_timelapse(95, 63, ".gif").height) \
        == (95, 63)
    big = plan_timelapse(4000, 3000, ".mp4")
    assert (big.width, big.height) == (MAX_SIDE, 960)
    small = plan_timelapse(4000, 3000, ".gif", side=256)
    assert (small.width, small.height) == (256, 192)


def test_frames_too_small_for_a_thin_painting_are_refused_not_stretched():
    with pytest.raises(OptionError) as caught:
        plan_timelapse(500, 3, ".gif", side=2)
    assert error_text(caught.value) == ("--timelapse-size 2 would draw a 500 x 3 painting "
                                        "0.012 pixels across; give at least 167")
    thin = plan_timelapse(500, 3, ".gif", side=167)
    assert (thin.width, thin.height) == (167, 1)
    with pytest.raises(OptionError, match="a painting this thin has no timelapse"):
        plan_timelapse(3000, 1, ".mp4")


def test_a_smaller_frame_is_the_painting_scaled(painting, tmp_path):
    plan = write_timelapse(painting, tmp_path / "t.gif", seconds=0.2, hold=0, side=48)
    frames, _ = gif_frames(tmp_path / "t.gif")
    assert frames[-1].shape == (32, 48, 3) == (plan.height, plan.width, 3)
    reference = painting.render(scale=0.5).astype(np.int16)
    assert np.abs(frames[-1] - reference).mean() < GIF_TOLERANCE


@pytest.mark.parametrize(("options", "words"), [
    ({"seconds": 0}, "timelapse_seconds = 0 must be a positive"),
    ({"seconds": float("nan")}, "timelapse_seconds = nan"),
    ({"hold": -1}, "timelapse_hold = -1 must be a non-negative"),
    ({"seconds": 100, "hold": 21}, f"most {MAX_FRAMES:,}"),
    ({"side": MAX_SIDE + 1}, f"from 2 to {MAX_SIDE}"),
    ({"side": 1.5}, "must be a whole number"),
])
@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_bad_options_are_refused_before_any_frame(options, words, suffix):
    with pytest.raises(OptionError, match=words):
        plan_timelapse(96, 64, suffix, **options)


def test_the_frame_count_bound_is_the_one_stated():
    seconds = MAX_FRAMES / FPS
    assert plan_timelapse(96, 64, ".mp4", seconds=seconds - 1, hold=1).frames == MAX_FRAMES
    with pytest.raises(OptionError):
        plan_timelapse(96, 64, ".mp4", seconds=seconds, hold=0.04)


def test_cli_timelapse_ends_on_the_png_it_writes(tmp_path, capsys, painting):
    photo = tmp_path / "in.png"
    cv2.imwrite(str(photo), small_photo("astronaut", 96)[16:80, :, ::-1])
    png, gif = tmp_path / "a.png", tmp_path / "a.gif"
    code = main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--png", str(png),
                 "--timelapse", str(gif), "--timelapse-seconds", "0.4",
                 "--timelapse-hold", "1"])
    assert code == 0, capsys.readouterr().err
    assert "timelapse: 10 frames of 96 x 64" in capsys.readouterr().err
    frames, durations = gif_frames(gif)
    assert len(frames) == 10 and durations[-1] == 1040
    written = cv2.imread(str(png))[..., ::-1].astype(np.int16)
    assert np.abs(frames[-1] - written).mean() < GIF_TOLERANCE
    assert not list(tmp_path.glob(".*"))  # the temporaries were renamed or removed


@pytest.mark.parametrize(("argv", "words"), [
    (["--timelapse", "{tmp}/t.avi"], "--timelapse '{tmp}/t.avi' must end in .mp4 or .gif"),
    (["--timelapse", "{tmp}/t.gif", "--timelapse-seconds", "0"],
     "--timelapse-seconds 0 must be a positive number of seconds"),
    (["--timelapse", "{tmp}/t.mp4", "--timelapse-seconds", "200"], "at most 3,000"),
    (["--timelapse", "{tmp}/t.mp4", "--timelapse-size", "9999"], "--timelapse-size 9999"),
    (["--timelapse-hold", "1"], "--timelapse-hold applies to a timelapse"),
    (["--timelapse-seconds", "1"], "give --timelapse or --animated-svg"),
    (["--timelapse", "{tmp}/in.png"], "must end in .mp4 or .gif"),
    (["--timelapse", "{tmp}/no/t.gif"], "does not exist"),
    (["--animated-svg", "{tmp}/a.svg"], "--animated-svg '{tmp}/a.svg' is also the painting's"),
])
def test_cli_refuses_bad_timelapse_options_in_one_line(tmp_path, capsys, argv, words):
    photo = tmp_path / "in.png"
    cv2.imwrite(str(photo), np.full((24, 32, 3), 90, np.uint8))
    argv = [a.format(tmp=tmp_path) for a in argv]
    code = main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), *argv])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and words.format(tmp=tmp_path) in err, err
    assert not (tmp_path / "a.svg").exists()  # refused before painting


@pytest.mark.parametrize(("size", "named"), [
    ("120k", "a.svg"),  # room for the timelapse (about 40 KB), not for the SVG beside it
    ("8k", "a.gif"),  # no room for the timelapse itself
    ("8k", "a.mp4"),
])
def test_a_full_disk_leaves_no_output_and_names_the_file(tmp_path, capsys, size, named):
    from .disk import small_disk

    photo = tmp_path / "in.png"
    cv2.imwrite(str(photo), small_photo("astronaut", 96)[16:80, :, ::-1])
    video = "a.mp4" if named == "a.mp4" else "a.gif"
    with small_disk(tmp_path / "disk", size) as disk:
        code = main(["paint", str(photo), "-o", str(disk / "a.svg"), "-q", "--timelapse",
                     str(disk / video), "--timelapse-seconds", "0.4"])
        err = capsys.readouterr().err
        assert code == 1 and err.count("\n") == 1, err
        assert str(disk / named) in err and "space" in err, err
        assert not list(disk.iterdir())  # neither output, no temporary


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_memory_does_not_grow_with_the_frames(painting, tmp_path, suffix):
    # numpy's arrays are traced: frames kept until the end would add a frame's bytes each.
    import tracemalloc

    peaks = []
    for seconds in (0.4, 4.0):  # 10 frames, then 100
        tracemalloc.start()
        try:
            plan = write_timelapse(painting, tmp_path / f"t{suffix}", seconds=seconds, hold=0,
                                   side=320)
            peaks.append(tracemalloc.get_traced_memory()[1])
        finally:
            tracemalloc.stop()
    frame = plan.width * plan.height * 3
    assert plan.drawing == 100 and peaks[1] < peaks[0] + 2 * frame, (peaks, frame)


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_a_painting_without_strokes_shows_its_canvas(tmp_path, suffix):
    bare = pv.Painting(40, 30, (10, 200, 60), (pv.Layer.empty(8.0, 1.0),))
    plan = write_timelapse(bare, tmp_path / f"t{suffix}", seconds=0.2, hold=0.2)
    frames = gif_frames(tmp_path / "t.gif")[0] if suffix == ".gif" else mp4_frames(
        tmp_path / "t.mp4")
    assert len(frames) == plan.frames
    assert np.abs(frames[-1] - np.array(bare.canvas)).max() <= (0 if suffix == ".gif" else 3)


def test_the_input_is_never_the_timelapse(tmp_path, capsys):
    photo = tmp_path / "in.gif"
    Image.fromarray(np.full((24, 32, 3), 90, np.uint8)).save(photo)
    before = photo.read_bytes()
    code = main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--timelapse", str(photo)])
    assert code == 2 and "is the input; refusing to overwrite it" in capsys.readouterr().err
    assert photo.read_bytes() == before
