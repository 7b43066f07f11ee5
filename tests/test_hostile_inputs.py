"""What a small input may cost: maps decoded at the size they are used at, stroke data held
to a byte cap and a point cap per stroke, PNGs drawn from strokes, degenerate radii refused."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from painterly_vec.base.limits import MAX_STROKE_POINTS, max_json_bytes
from painterly_vec.cli import main

from .limited import assert_one_line_error, run_limited


@pytest.mark.slow
@pytest.mark.parametrize("channels", [1, 4])
def test_a_100_megapixel_map_for_a_small_photo_stays_within_the_memory_limit(small, tmp_path,
                                                                               channels):
    photo, _ = small
    side = 10_000
    mask = np.zeros((side, side), np.uint8)
    mask[side // 4 : side // 2, side // 4 : side // 2] = 255
    image = mask if channels == 1 else np.dstack([mask, mask, mask, np.full_like(mask, 255)])
    cv2.imwrite(str(tmp_path / "map.png"), image)
    del mask, image
    [result] = run_limited([["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--emphasis",
                             str(tmp_path / "map.png"), "-q"]], tmp_path)
    assert result["code"] == 0, result  # under the 2 GB address space of tests/limited.py


def stroke_data(strokes: list[list[list[float]]], padding: int = 0) -> str:
    data = {"format": "painterly-vec-strokes", "version": 1, "width": 64, "height": 64,
            "canvas": "#ffffff", "layers": [{"radius": 2.0, "opacity": 1.0, "strokes": [
                {"points": points, "color": "#204080"} for points in strokes]}]}
    return json.dumps(data) + " " * padding


def test_stroke_data_longer_than_its_points_could_take_is_refused_unread(tmp_path):
    padded = tmp_path / "padded.json"
    padded.write_text(stroke_data([[[1, 1], [9, 9]]], padding=max_json_bytes(100)))
    [result] = run_limited([["render", str(padded), "-o", str(tmp_path / "a.png"),
                             "--max-points", "100"]], tmp_path)
    assert_one_line_error(result, 1, f"is more than {max_json_bytes(100):,} bytes",
                          "--max-points raises the limit")
    assert not (tmp_path / "a.png").exists()
    [result] = run_limited([["render", str(padded), "-o", str(tmp_path / "a.png"),
                             "--max-points", "1000"]], tmp_path)
    assert result["code"] == 0, result  # the budget raised: the same file renders


@pytest.mark.slow
def test_one_stroke_of_two_million_points_is_refused_in_one_line(tmp_path):
    long = [[float(i % 60), float(i % 50)] for i in range(2_000_000)]
    data = tmp_path / "long.json"
    data.write_text(stroke_data([[[1, 1]], long]))
    [result] = run_limited([["render", str(data), "-o", str(tmp_path / "a.png")]], tmp_path,
                           budget=30)
    assert_one_line_error(result, 1, "stroke 1 has 2,000,000 points",
                          f"the {MAX_STROKE_POINTS:,} of a style's longest stroke")


def test_a_png_from_stroke_data_is_drawn_from_the_strokes_not_from_svg_text(tmp_path,
                                                                          monkeypatch):
    from painterly_vec.export.outputs import Export

    data = tmp_path / "a.json"
    data.write_text(stroke_data([[[5, 5], [30, 40], [60, 10]]]))

    def no_svg(*_):
        raise AssertionError("the SVG text was built")

    monkeypatch.setattr(Export, "svg_text", no_svg)
    assert main(["render", str(data), "-o", str(tmp_path / "a.png")]) == 0
    assert cv2.imread(str(tmp_path / "a.png")).shape == (64, 64, 3)


@pytest.mark.parametrize("radii", ["[1e-300]", "[0.1]", "0", "[8, 1e-9]"])
def test_a_radius_under_a_quarter_pixel_is_refused_in_one_line(small, tmp_path, capsys, radii):
    photo, _ = small
    code = main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--set", f"radii={radii}"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "allowed: [0.25, 1024]" in err, err
    assert "Warning" not in err


def test_the_smallest_radius_paints_without_a_warning(small, tmp_path):
    photo, _ = small
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--set", "radii=[0.25]",
                 "-q"]) == 0


@pytest.mark.slow
def test_render_reads_an_svgz_as_its_svg_and_refuses_a_gzip_bomb(small, tmp_path):
    import gzip

    from painterly_vec.formats.svg_read import MAX_SVGZ_BYTES

    photo, _ = small
    svg = tmp_path / "a.svg"
    assert main(["paint", str(photo), "-o", str(svg), "-q"]) == 0
    packed = tmp_path / "a.svgz"
    packed.write_bytes(gzip.compress(svg.read_bytes()))
    assert main(["render", str(svg), "-o", str(tmp_path / "plain.png")]) == 0
    assert main(["render", str(packed), "-o", str(tmp_path / "packed.png")]) == 0
    plain, unpacked = (cv2.imread(str(tmp_path / f"{n}.png")) for n in ("plain", "packed"))
    assert np.array_equal(plain, unpacked)
    bomb = tmp_path / "bomb.svgz"
    with gzip.open(bomb, "wb", compresslevel=9) as file:
        for _ in range(MAX_SVGZ_BYTES // (1 << 20) + 1):
            file.write(b" " * (1 << 20))
    assert bomb.stat().st_size < 2 << 20
    [result] = run_limited([["render", str(bomb), "-o", str(tmp_path / "bomb.png")]], tmp_path)
    assert_one_line_error(result, 1, "unpacks to more than 512 MB")


# ---- A round of extremes: each case once gave a traceback or a wrong answer ----


def test_a_video_of_frames_too_small_for_optical_flow_alone_is_painted(tmp_path):
    """DIS needs 48 pixels on a side: such frames are padded for the flow, then painted."""
    folder = tmp_path / "tiny"
    folder.mkdir()
    rng = np.random.default_rng(0)
    for n in range(3):
        cv2.imwrite(str(folder / f"f_{n}.png"), rng.integers(0, 255, (11, 11, 3), np.uint8))
    assert main(["video", str(folder), "-o", str(tmp_path / "v.mkv"), "--workers", "1",
                 "-q"]) == 0
    assert (tmp_path / "v.mkv").stat().st_size > 0


@pytest.mark.parametrize(("args", "code", "words"), [
    (["batch", "{photo}", "-o", "{out}", "--workers", "2147483647"], 2,
     "--workers 2147483647 must be from 1 to 4,096"),
    (["paint", "{photo}", "-o", "{out}/a.svg", "--size", "50mm", "--pens", "2", "--speed",
      "5e-324"], 2, "--speed 4.94066e-324 must be from 0.1 to 10000 mm/s"),
    (["video", "{photo}", "-o", "{out}/v.mp4", "--codec", "h\x1b[31m264"], 2,
     "--codec h\\x1b[31m264 cannot be written"),
])
def test_extreme_options_are_one_line(small, tmp_path, args, code, words):
    photo, _ = small
    out = tmp_path / "out"
    out.mkdir()
    argv = [a.format(photo=photo, out=out) for a in args]
    [result] = run_limited([argv], tmp_path)
    assert_one_line_error(result, code, words)
    assert "\x1b" not in result["stderr"]


def test_budgets_raised_past_any_file_read_only_what_the_file_holds(small, tmp_path):
    photo, _ = small
    data = tmp_path / "a.json"
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--json", str(data),
                 "-q"]) == 0
    results = run_limited([
        ["paint", str(photo), "-o", str(tmp_path / "b.svg"), "--max-pixels", str(10**20), "-q"],
        ["render", str(data), "-o", str(tmp_path / "b.png"), "--max-points", str(10**12)]],
        tmp_path)
    assert [r["code"] for r in results] == [0, 0], results


def test_a_video_of_every_frame_asked_for_with_a_huge_frame_count(tmp_path):
    from .clips import make_clip

    clip = make_clip(tmp_path / "clip.mp4", frames=4, size=(32, 24))
    assert main(["video", str(clip), "-o", str(tmp_path / "v.mp4"), "--frames", str(2**63),
                 "--workers", "1", "-q"]) == 0


@pytest.mark.parametrize("change", [
    {"width": 10**400}, {"version": True}, {"layers": [{"radius": 10**400, "strokes": []}]}])
def test_stroke_data_with_numbers_no_float_holds_is_one_line(tmp_path, change):
    data = json.loads(stroke_data([[[1, 1], [9, 9]]])) | change
    path = tmp_path / "a.json"
    path.write_text(json.dumps(data))
    [result] = run_limited([["render", str(path), "-o", str(tmp_path / "a.png")]], tmp_path)
    assert result["code"] == 1 and result["stderr"].count("\n") == 1, result
    assert "Traceback" not in result["stderr"]


@pytest.mark.parametrize("attribute", ['stroke-opacity="abc"', 'fill-opacity="50%"'])
def test_an_svg_with_an_opacity_that_is_no_number_is_not_ours(tmp_path, attribute):
    svg = tmp_path / "m.svg"
    svg.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/'
                   'svg" version="1.1" width="64" height="64" viewBox="0 0 64 64">\n'
                   f'<g id="layer-1" stroke-width="4" {attribute}>\n<path id="a" '
                   'stroke="#ff0000" d="M1 1L30 30"/>\n</g>\n</svg>\n')
    [result] = run_limited([["render", str(svg), "-o", str(tmp_path / "m.png")]], tmp_path)
    assert_one_line_error(result, 1, "is not an SVG painterly-vec wrote", "not a number from 0")


def test_a_batch_names_a_file_with_escapes_in_its_name_escaped(small, tmp_path, capsys):
    folder = tmp_path / "in"
    folder.mkdir()
    (folder / "x\x1b]0;T\x07\x1b[2Jy.png").write_text("not an image")
    main(["batch", str(folder), "-o", str(tmp_path / "out"), "--workers", "1"])
    err = capsys.readouterr().err
    assert "\x1b" not in err and "\x07" not in err and "x\\x1b]0;T\\x07" in err


def test_files_of_too_many_pens_layers_or_brushes_are_one_line(small, tmp_path):
    photo, _ = small
    pens = tmp_path / "pens.toml"
    pens.write_text("".join(f'[[pen]]\nname = "p{n}"\ncolor = "#{n % 256:02x}2040"\n'
                            for n in range(300)))
    layers = tmp_path / "layers.json"
    data = json.loads(stroke_data([[[1, 1], [9, 9]]]))
    layers.write_text(json.dumps(data | {"layers": data["layers"] * 300}))
    style = tmp_path / "brushes.toml"
    style.write_text("radii = [" + ", ".join(str(1 + n / 10) for n in range(300)) + "]\n")
    results = run_limited([
        ["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--size", "50mm", "--pens",
         f"{pens}:6"],
        ["render", str(layers), "-o", str(tmp_path / "a.png")],
        ["paint", str(photo), "-o", str(tmp_path / "b.svg"), "--style", str(style)]], tmp_path)
    assert_one_line_error(results[0], 2, "defines 300 pens, more than the 256")
    assert_one_line_error(results[1], 1, "has 300 layers, more than the 256 of a painting")
    assert_one_line_error(results[2], 2, "radii holds 300 brushes, more than the 256")


@pytest.mark.parametrize(("shape", "options", "words"), [
    ((64, 64), ["--dpi", "200000"], "--dpi would print the painting 0.00032 x 0.00032 in"),
    ((64, 64), ["--dpi", "1e-300"], "--dpi would print the painting 6.4e+301"),
    ((64, 64), ["--size", "100000000mm"], "--size would print the painting 1e+08 x 1e+08 mm"),
    ((2, 4000), ["--size", "0.01mm"], "x 5e-06 mm; each side must be from 0.001 mm"),
])
def test_a_page_render_could_not_read_back_is_refused(tmp_path, shape, options, words):
    height, width = shape
    photo = tmp_path / "thin.png"
    cv2.imwrite(str(photo), np.full((height, width, 3), 128, np.uint8))
    [result] = run_limited([["paint", str(photo), "-o", str(tmp_path / "a.svg"), *options]],
                           tmp_path)
    assert_one_line_error(result, 2, words, "to 1 km")
    assert not (tmp_path / "a.svg").exists()


def test_the_largest_page_paint_writes_render_reads_back(small, tmp_path):
    photo, _ = small
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--size", "1000000mm",
                 "-q"]) == 0
    assert main(["render", str(tmp_path / "a.svg"), "-o", str(tmp_path / "a.pdf")]) == 0
