"""Emphasis maps: where fine strokes go, from a painted mask, a file or the photo itself."""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.algorithm.emphasis import (
    STROKE_SLOPE,
    emphasis_map,
    face_boxes,
    fit_map,
    threshold_scale,
)
from painterly_vec.algorithm.planner import cell_count, plan_starts
from painterly_vec.algorithm.quality import coverage
from painterly_vec.cli import main
from painterly_vec.errors import InputError
from painterly_vec.video.painter import VideoPainter

from .limited import assert_one_line_error, run_limited
from .test_hostile import one_line, png_claiming

MASK = Path(__file__).parent / "data" / "emphasis-mask.png"  # brushed over astronaut's face


def mask() -> np.ndarray:
    return cv2.imread(str(MASK), cv2.IMREAD_GRAYSCALE)


def starts_per_pixel(painting: pv.Painting, inside: np.ndarray) -> tuple[float, float]:
    """Strokes per pixel that start inside and outside a mask."""
    starts = np.concatenate([layer.points[layer.offsets[:-1]] for layer in painting.layers])
    cols = np.clip(starts[:, 0].astype(int), 0, inside.shape[1] - 1)
    rows = np.clip(starts[:, 1].astype(int), 0, inside.shape[0] - 1)
    hits = inside[rows, cols]
    return hits.sum() / inside.sum(), (~hits).sum() / (~inside).sum()


@pytest.mark.parametrize("reading", ["author", "text"])
def test_a_painted_mask_puts_twice_the_strokes_per_pixel_inside(astronaut, reading):
    style = pv.load_style("impressionist").with_overrides({"cell_test": reading})
    inside = mask() > 127
    plain = starts_per_pixel(pv.paint(astronaut, style), inside)
    inner, outer = starts_per_pixel(pv.paint(astronaut, style, emphasis=mask()), inside)
    assert inner >= 2 * outer
    assert inner > plain[0] and outer < plain[1]  # the face gains, the rest loosens


def test_no_strength_paints_as_without_a_map(astronaut):
    style = replace(pv.load_style("impressionist"), emphasis=0.0)
    assert (pv.paint(astronaut, style, emphasis=mask()).to_svg()
            == pv.paint(astronaut, style).to_svg())


def test_an_all_black_map_still_paints_every_pixel(astronaut):
    black = np.zeros(astronaut.shape[:2], dtype=np.uint8)
    painting = pv.paint(astronaut, "impressionist", emphasis=black)
    assert coverage(painting) == 1.0
    assert painting.stroke_count < pv.paint(astronaut, "impressionist").stroke_count
    assert "all black" in " ".join(fit_map(black, 128, 128)[1])


@pytest.mark.parametrize("reading", ["author", "text"])
def test_the_threshold_scale_acts_per_cell(reading):
    difference = np.full((32, 32), 50.0, dtype=np.float32)
    scale = np.ones((32, 32), dtype=np.float32)
    scale[:, 16:] = 0.25  # T = 100 there is 25, under the difference
    _, ids = plan_starts(difference, 4, 1.0, 100.0, reading, scale)
    _, everywhere = plan_starts(difference, 4, 1.0, 25.0, reading)
    _, nowhere = plan_starts(difference, 4, 1.0, 100.0, reading)
    assert len(nowhere) == 0 and 0 < len(ids) < len(everywhere)
    assert set(ids) <= set(everywhere)
    # Bare canvas is painted whatever the scale: the first layer covers every cell.
    bare = np.full((32, 32), np.inf, dtype=np.float32)
    _, first = plan_starts(bare, 4, 1.0, 100.0, reading, np.full((32, 32), 1e6, np.float32))
    assert len(first) == cell_count((32, 32), 4, 1.0, reading)


def test_the_scale_runs_from_twice_t_on_black_to_a_sixteenth_on_white():
    # Dark enough that the strokes estimated, mean(scale^-STROKE_SLOPE), are under 1: as it is.
    levels = np.array([[0] * 16 + [51] + [255]], dtype=np.uint8)
    assert np.allclose(threshold_scale(levels, 1.0, (1, 18)), [[2.0] * 16 + [1.0] + [1 / 16]])
    assert np.allclose(threshold_scale(levels, 0.0, (1, 18)), 1.0)
    # A brighter map moves strokes rather than adding them: raised evenly until the estimate
    # is 1 (all white is no map), black still 32 times white.
    assert np.array_equal(threshold_scale(np.full((2, 2), 255, np.uint8), 1.0, (2, 2)),
                          np.ones((2, 2)))
    for row in ([0] * 4 + [51] * 5 + [255], [0, 255, 255, 255]):
        bright = threshold_scale(np.array([row], np.uint8), 1.0, (1, len(row)))
        assert np.isclose(np.mean(bright ** -STROKE_SLOPE), 1)
        assert np.isclose(bright[0, 0] / bright[0, -1], 32)


def test_a_map_follows_the_photo_to_the_working_size(astronaut):
    big = cv2.resize(astronaut, (256, 256), interpolation=cv2.INTER_CUBIC)
    inside = cv2.resize(mask(), (256, 256)) > 127
    painting = pv.paint(big, "impressionist", work_size=128, emphasis=mask())
    inner, outer = starts_per_pixel(painting, inside)
    assert painting.width == 256 and inner >= 2 * outer


def test_auto_finds_astronauts_face_and_is_deterministic():
    import skimage.data

    photo = skimage.data.astronaut()
    [(x, y, w, h)] = face_boxes(photo).tolist()
    assert 170 < x + w / 2 < 280 and 60 < y + h / 2 < 170  # her face, in the photo's pixels
    first, notes = emphasis_map("auto", photo)
    assert notes == [] and first.shape == photo.shape[:2] and first.dtype == np.uint8
    assert np.array_equal(first, emphasis_map("auto", photo)[0])
    middle = first[y + h // 4 : y + 3 * h // 4, x + w // 4 : x + 3 * w // 4]
    assert middle.min() > 200 and np.median(first) < 64


def test_maps_made_in_threads_at_once_are_those_made_one_by_one(chelsea):
    from concurrent.futures import ThreadPoolExecutor

    import skimage.data

    # A face found by the frontal cascade; none, so that the profile one searches too.
    photos = [skimage.data.astronaut(), chelsea] * 4
    alone = [emphasis_map("auto", photo)[0] for photo in photos]
    with ThreadPoolExecutor(3) as pool:
        together = list(pool.map(lambda photo: emphasis_map("auto", photo)[0], photos))
    assert all(np.array_equal(a, b) for a, b in zip(alone, together, strict=True))


def test_auto_on_a_photo_without_faces_is_saliency_alone(chelsea):
    emphasis, _ = emphasis_map("auto", chelsea)
    assert not len(face_boxes(chelsea))
    assert 0 < emphasis.max() <= round(0.6 * 255) + 1


def test_the_map_written_out_paints_the_same_strokes(tmp_path, capsys):
    out, again, written = tmp_path / "a.svg", tmp_path / "b.svg", tmp_path / "map.png"
    assert main(["paint", "--example", "coffee", "--work-size", "128", "-o", str(out),
                 "--emphasis", "auto", "--emphasis-out", str(written), "-q"]) == 0
    stored = cv2.imread(str(written), cv2.IMREAD_UNCHANGED)
    assert stored.shape == (400, 600) and stored.dtype == np.uint8
    assert main(["paint", "--example", "coffee", "--work-size", "128", "-o", str(again),
                 "--emphasis", str(written), "-q"]) == 0
    assert out.read_bytes() == again.read_bytes()
    assert capsys.readouterr().err == ""


def test_stroke_data_renders_the_strokes_as_painted(tmp_path, astronaut):
    photo, data, svg = tmp_path / "photo.png", tmp_path / "a.json", tmp_path / "a.svg"
    cv2.imwrite(str(photo), astronaut[..., ::-1])
    assert main(["paint", str(photo), "-o", str(svg), "--json", str(data), "-q",
                 "--emphasis", str(MASK)]) == 0
    rendered = tmp_path / "again.svg"
    assert main(["render", str(data), "-o", str(rendered)]) == 0
    assert rendered.read_bytes() == svg.read_bytes()


def test_odd_maps_get_a_note_and_a_whole_painting(tmp_path, capsys):
    photo, wide, black = tmp_path / "photo.png", tmp_path / "wide.png", tmp_path / "black.png"
    cv2.imwrite(str(photo), np.full((40, 40, 3), 120, np.uint8))
    cv2.imwrite(str(wide), np.full((10, 30), 255, np.uint8))
    cv2.imwrite(str(black), np.zeros((20, 20), np.uint8))
    for given, words in ((wide, "is 30 x 10, another shape than the photo's 40 x 40: "
                                "stretched to fit"),
                         (black, "is all black: no emphasis anywhere")):
        assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"),
                     "--emphasis", str(given)]) == 0
        note, summary = capsys.readouterr().err.splitlines()
        assert words in note and "painted photo.png" in summary


def test_unusable_maps_and_options_are_one_line(tmp_path, capsys):
    garbage, out = tmp_path / "garbage.png", tmp_path / "a.svg"
    garbage.write_bytes(b"not an image at all")
    paint = ["paint", "--example", "astronaut", "-o", str(out)]
    one_line(capsys, main([*paint, "--emphasis", str(garbage)]), 1,
             "emphasis map", "garbage.png' is not an image OpenCV can read")
    one_line(capsys, main([*paint, "--emphasis", str(tmp_path / "none.png")]), 1,
             "emphasis map", "none.png' does not exist")
    one_line(capsys, main([*paint, "--emphasis-out", str(tmp_path / "m.png")]), 2,
             "--emphasis-out writes the map of --emphasis")
    one_line(capsys, main([*paint, "--emphasis", str(garbage), "--emphasis-out",
                           str(garbage)]), 2, "is the input; refusing to overwrite it")
    one_line(capsys, main([*paint, "--emphasis", "auto", "--emphasis-out",
                           str(tmp_path / "m.jpg")]), 2, "--emphasis-out", "must end in .png")
    one_line(capsys, main([*paint, "--emphasis", "auto", "--emphasis-out",
                           str(tmp_path / "p.png"), "--png", str(tmp_path / "p.png")]), 2,
             "--emphasis-out", "is also another output")
    assert not out.exists() and not (tmp_path / "p.png").exists()
    # A run that fails after painting leaves no map behind either.
    one_line(capsys, main([*paint, "--work-size", "60", "--emphasis", "auto", "--emphasis-out",
                           str(tmp_path / "m.png"), "--pens", "100000"]), 2, "more pens")
    assert not (tmp_path / "m.png").exists()
    with pytest.raises(InputError, match="an image must be"):
        emphasis_map(np.zeros((4, 4, 5)), np.zeros((4, 4, 3), np.uint8))


def test_a_mask_painted_on_a_transparent_layer_emphasizes_where_it_was_painted(tmp_path,
                                                                              astronaut):
    layer = np.zeros((128, 128, 4), np.uint8)  # transparent black and white strokes
    layer[..., :3] = 255
    layer[..., 3] = mask()
    path = tmp_path / "layer.png"
    cv2.imwrite(str(path), layer)
    emphasis, _ = emphasis_map(path, astronaut)
    assert np.abs(emphasis.astype(int) - mask()).max() <= 1


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_hostile_maps_are_refused_within_the_input_budget(tmp_path):
    huge, fifo = tmp_path / "huge.png", tmp_path / "fifo.png"
    huge.write_bytes(png_claiming(30000, 30000))
    os.mkfifo(fifo)
    paint = ["paint", "--example", "astronaut", "-o", str(tmp_path / "a.svg"), "--emphasis"]
    results = run_limited([[*paint, str(huge)], [*paint, str(fifo)],
                           [*paint, str(huge), "--max-pixels", "1000"]], tmp_path,
                          timeout=30, budget=5)
    assert_one_line_error(results[0], 1, "emphasis map", "30000 x 30000",
                          "limit of 100 megapixels")
    assert_one_line_error(results[1], 1, "emphasis map", "is a FIFO (named pipe)")
    assert_one_line_error(results[2], 1, "emphasis map", "limit of 1,000 pixels")
    assert not (tmp_path / "a.svg").exists()


def test_a_fresh_video_frame_is_painted_as_paint_paints_it(astronaut):
    painter = VideoPainter("impressionist", seed=2, coherence="independent", emphasis="auto")
    assert (painter.step(astronaut, render=False).painting.to_svg()
            == pv.paint(astronaut, "impressionist", seed=2, emphasis="auto").to_svg())
    fixed = VideoPainter("impressionist", coherence="independent", emphasis=MASK)
    assert (fixed.step(astronaut, render=False).painting.to_svg()
            == pv.paint(astronaut, "impressionist", emphasis=MASK).to_svg())


def test_a_face_missed_for_a_frame_fades_rather_than_vanishes():
    import skimage.data

    photo = cv2.resize(skimage.data.astronaut(), (256, 256), interpolation=cv2.INTER_AREA)
    [(x, y, w, h)] = face_boxes(photo).tolist()
    hidden = photo.copy()
    hidden[y : y + h, x : x + w] = np.median(photo, axis=(0, 1))  # no face to find
    painter = VideoPainter("impressionist", coherence="independent", emphasis="auto")
    painter.step(photo, render=False)
    face = (slice(y + h // 4, y + 3 * h // 4), slice(x + w // 4, x + 3 * w // 4))
    found = painter.state.emphasis
    assert found is not None and found[face].min() > 200
    painter.step(hidden, render=False)
    alone = emphasis_map("auto", hidden)[0]
    assert alone[face].max() < 150  # found in this frame alone, the face would be gone
    assert painter.state.emphasis[face].min() > 150


def test_the_video_command_takes_a_map_and_refuses_a_bad_one_in_one_line(tmp_path, astronaut,
                                                                         capsys):
    folder = tmp_path / "in"
    folder.mkdir()
    small = cv2.resize(astronaut, (64, 64), interpolation=cv2.INTER_AREA)
    for n in (1, 2):
        cv2.imwrite(str(folder / f"f_{n}.png"), small[..., ::-1])
    video = ["video", str(folder), "-o", str(tmp_path / "o.mkv"), "--workers", "1", "-q",
             "--coherence", "independent"]
    assert main([*video, "--emphasis", "auto", "--svg-dir", str(tmp_path / "svg")]) == 0
    assert (tmp_path / "svg" / "frame_000001.svg").read_text() == pv.paint(
        small, emphasis="auto").to_svg()
    garbage = tmp_path / "garbage.png"
    garbage.write_bytes(b"nothing")
    one_line(capsys, main([*video, "--emphasis", str(garbage)]), 1,
             "emphasis map", "garbage.png' is not an image OpenCV can read")


def test_a_stroke_budget_is_met_with_the_strokes_where_the_map_is(astronaut):
    from painterly_vec.algorithm.budget import paint_to_budget

    painting, _ = paint_to_budget(astronaut, "impressionist", 1500, emphasis=MASK)
    assert abs(painting.stroke_count / 1500 - 1) <= 0.1
    inner, outer = starts_per_pixel(painting, mask() > 127)
    assert inner >= 2 * outer


def test_a_map_file_too_large_for_the_budget_is_not_read(tmp_path, capsys):
    big = tmp_path / "big.png"
    with big.open("wb") as file:
        file.truncate(8 * 1000 + (16 << 20) + 1)  # sparse: no disk, yet over the limit
    photo = tmp_path / "photo.png"
    cv2.imwrite(str(photo), np.full((20, 20, 3), 99, np.uint8))
    code = main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--emphasis", str(big),
                 "--max-pixels", "1000"])
    one_line(capsys, code, 1, "emphasis map", "big.png' is 16 MiB, more than an image of the "
             "pixel budget", "--max-pixels raises both")


def test_a_batch_finds_each_images_map_as_paint_does(tmp_path, astronaut, chelsea):
    folder = tmp_path / "in"
    folder.mkdir()
    for name, image in (("a", astronaut), ("c", chelsea)):
        cv2.imwrite(str(folder / f"{name}.png"), image[..., ::-1])
    out = tmp_path / "out"
    assert main(["batch", str(folder), "-o", str(out), "--workers", "1", "-q",
                 "--emphasis", "auto"]) == 0
    for name, image in (("a", astronaut), ("c", chelsea)):
        assert (out / f"{name}.svg").read_text() == pv.paint(image, emphasis="auto").to_svg()
    with pytest.raises(pv.OptionError, match="emphasis = 'map.png' must be 'auto' or a folder"):
        pv.paint_many([], pv.PaintSettings(emphasis="map.png"), out_dir=tmp_path / "never")
