"""Hostile inputs: stated budgets, checked before the work, and one line for each refusal."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import struct
import sys
import zlib
from pathlib import Path

import cv2
import numpy as np
import pytest
from PIL import Image

import painterly_vec.base.files
import painterly_vec.base.input_files
import painterly_vec.base.limits
from painterly_vec.batch.tasks import paint_many
from painterly_vec.cli import main
from painterly_vec.errors import InputError
from painterly_vec.formats.images import image_header_size, read_image_bytes

from .limited import assert_one_line_error, run_limited

SVG_NS = "http://www.w3.org/2000/svg"


def png_claiming(width: int, height: int) -> bytes:
    """A PNG of a few bytes whose header claims ``width`` x ``height`` grey pixels."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(
            ">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b""))


def jpeg_claiming(width: int, height: int) -> bytes:
    """A small JPEG whose frame header is rewritten to claim ``width`` x ``height``."""
    data = bytearray(cv2.imencode(".jpg", np.full((8, 8, 3), 99, np.uint8))[1].tobytes())
    at = data.index(b"\xff\xc0")
    data[at + 5 : at + 9] = struct.pack(">HH", height, width)
    return bytes(data)


def one_line(capsys, code: int, expected: int, *words: str) -> str:
    err = capsys.readouterr().err
    assert code == expected and err.count("\n") == 1 and "Traceback" not in err, err
    for word in words:
        assert word in err, err
    return err


@pytest.fixture
def small_png(tmp_path) -> Path:
    path = tmp_path / "small.png"
    y, x = np.mgrid[0:16, 0:16]
    cv2.imwrite(str(path), np.stack([x * 15, y * 15, x * y], axis=-1).astype(np.uint8))
    return path


def test_huge_declared_images_are_refused_from_their_header(tmp_path):
    png, jpg = tmp_path / "huge.png", tmp_path / "huge.jpg"
    png.write_bytes(png_claiming(30000, 30000))
    jpg.write_bytes(jpeg_claiming(20000, 10000))
    assert len(png.read_bytes()) < 200
    results = run_limited([["paint", str(png), "-o", str(tmp_path / "a.svg")],
                           ["paint", str(jpg), "-o", str(tmp_path / "b.svg")]], tmp_path,
                          budget=2)
    assert_one_line_error(results[0], 1, "30000 x 30000", "900 megapixels",
                          "limit of 100 megapixels", "--max-pixels 900000000")
    assert_one_line_error(results[1], 1, "20000 x 10000", "--max-pixels 200000000")
    assert not list(tmp_path.glob("*.svg"))


@pytest.mark.parametrize("suffix", [".png", ".jpg", ".tif", ".webp", ".bmp", ".gif"])
def test_every_common_format_is_measured_before_decoding(tmp_path, suffix, monkeypatch,
                                                         capsys):
    path = tmp_path / f"in{suffix}"
    Image.new("RGB", (40, 30), (200, 90, 10)).save(path)
    assert image_header_size(path) == (40, 30)

    def no_decoding(*args, **kwargs):
        raise AssertionError("decoded although over the budget")

    monkeypatch.setattr(cv2, "imdecode", no_decoding)
    code = main(["paint", str(path), "-o", str(tmp_path / "a.svg"), "--max-pixels", "1199"])
    one_line(capsys, code, 1, "40 x 30 pixels (1,200 pixels)", "limit of 1,199 pixels",
             "--max-pixels 1200")


def test_max_pixels_raises_the_budget(small_png, tmp_path, capsys):
    out = tmp_path / "a.svg"
    assert main(["paint", str(small_png), "-o", str(out), "--max-pixels", "256", "-q"]) == 0
    assert out.exists()
    code = main(["paint", str(small_png), "-o", str(out), "--max-pixels", "255"])
    one_line(capsys, code, 1, "16 x 16")
    for bad in ("3", "1e9", "many", "-5"):
        code = main(["paint", str(small_png), "-o", str(out), "--max-pixels", bad])
        one_line(capsys, code, 2, "--max-pixels")


def test_declared_sizes_of_svg_json_and_png_output_are_budgeted(small_png, tmp_path):
    svg = tmp_path / "big.svg"
    svg.write_text(f'<svg xmlns="{SVG_NS}" width="30000" height="30000" '
                   'viewBox="0 0 30000 30000"></svg>')
    data = tmp_path / "big.json"
    data.write_text(json.dumps({"format": "painterly-vec-strokes", "version": 1,
                                "width": 30000, "height": 30000, "canvas": "#ffffff",
                                "layers": [{"radius": 2, "opacity": 1, "strokes": [
                                    {"points": [[1, 1], [5, 5]], "color": "#000000"}]}]}))
    results = run_limited([
        ["render", str(svg), "-o", str(tmp_path / "a.png")],
        ["render", str(data), "-o", str(tmp_path / "b.png")],
        ["paint", str(small_png), "-o", str(tmp_path / "c.svg"), "--png",
         str(tmp_path / "c.png"), "--size", "250mm", "--dpi", "2540"],
    ], tmp_path, budget=2)
    for result in results[:2]:
        assert_one_line_error(result, 2, "the PNG would be 30000 x 30000", "lower --dpi",
                              "--max-pixels 900000000")
    assert_one_line_error(results[2], 2, "the PNG would be 25000 x 25000")
    assert not any((tmp_path / name).exists() for name in ("a.png", "b.png", "c.png", "c.svg"))


def test_fill_passes_and_plot_points_are_bounded_before_the_work(small_png, tmp_path, capsys,
                                                                 monkeypatch):
    out = tmp_path / "a.svg"
    code = main(["paint", str(small_png), "-o", str(out), "--fill-pen", "0.001mm"])
    one_line(capsys, code, 2, "pen passes a stroke", "limit of 1,000", "wider --fill-pen")
    monkeypatch.setattr(painterly_vec.base.limits, "MAX_PLOT_POINTS", 1000)
    code = main(["paint", str(small_png), "-o", str(out), "--fill-pen", "0.5mm"])
    one_line(capsys, code, 2, "points, more than the limit of 1,000")
    assert not out.exists()


def _svg(body: str, size: str = 'width="10" height="10" viewBox="0 0 10 10"') -> str:
    return f'<svg xmlns="{SVG_NS}" {size}>{body}</svg>'


USE_BOMB = ('<defs><rect id="a0" width="1" height="1"/>'
            + "".join(f'<g id="a{i + 1}">' + f'<use href="#a{i}"/>' * 10 + "</g>"
                      for i in range(8)) + '</defs><use href="#a8"/>')
HOSTILE_SVGS = {
    "entity": ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY c "red">]>'
               + _svg('<g><rect width="5" height="5" fill="&c;"/></g>'), "document type"),
    "no-size": (_svg("<g/>", size=""), "it has no width"),
    "no-viewbox": (_svg("<g/>", size='width="10" height="10"'), "it has no viewBox"),
    # Scales cairo cannot invert: a page of 1e300 mm, a viewBox of 1e-300 or 1e300.
    "huge-page": (_svg('<g><path d="M0 0L5 5"/></g>', size='width="1e300mm" height="10mm" '
                       'viewBox="0 0 10 10"'), "not a length from 0.001 mm to 1e+06 mm"),
    "tiny-view": (_svg('<g><path d="M0 0L5 5"/></g>', size='width="10mm" height="10mm" '
                       'viewBox="0 0 1e-300 1e-300"'), "with a size of at least 0.001"),
    "huge-view": (_svg('<g><path d="M0 0L5 5"/></g>', size='width="10mm" height="10mm" '
                       'viewBox="0 0 1e300 1e300"'), "not four numbers of at most 1e+09"),
    "bad-viewbox": (_svg("<g/>", size='width="10" height="10" viewBox="0 0 0 10"'),
                    "its viewBox is '0 0 0 10', not four numbers of at most 1e+09 with a size "
                    "of at least 0.001"),
    "negative": (_svg("<g/>", size='width="-10" height="10" viewBox="0 0 10 10"'),
                 "width is '-10'"),
    "nested": (_svg("<g>" * 200_000 + "</g>" * 200_000), "a layer holds <g>"),
    "use-bomb": (_svg(USE_BOMB), "<defs> outside a layer"),
    "foreign": (_svg('<g><path d="M0 0L5 5" onclick="x()"/></g>'), "attribute 'onclick'"),
    "not-svg": ("<html/>", "not SVG"),
}


@pytest.mark.parametrize("name", HOSTILE_SVGS)
@pytest.mark.parametrize("suffix", [".pdf", ".png"])
def test_render_refuses_svgs_we_did_not_write(tmp_path, capsys, name, suffix):
    text, words = HOSTILE_SVGS[name]
    source = tmp_path / f"{name}.svg"
    source.write_text(text)
    target = tmp_path / f"out{suffix}"
    one_line(capsys, main(["render", str(source), "-o", str(target)]), 1, words)
    assert not target.exists()


def test_render_takes_our_own_svgs(small_png, tmp_path):
    for options in ([], ["--pens", "2", "--fill-pen", "0.8mm", "--size", "30mm"]):
        svg = tmp_path / "ours.svg"
        assert main(["paint", str(small_png), "-o", str(svg), "-q", *options]) == 0
        assert main(["render", str(svg), "-o", str(tmp_path / "ours.pdf")]) == 0
        assert main(["render", str(svg), "-o", str(tmp_path / "ours.png")]) == 0
        assert (tmp_path / "ours.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


STROKE = {"points": [[1, 1], [5, 5]], "color": "#000000"}


@pytest.mark.parametrize(("points", "words"), [
    ([[1e308, 1], [5, 5]], "finite and within 1e+09"),
    ([["1", 1], [5, 5]], "[x, y] numbers"),
    ([[10**400, 1], [5, 5]], "[x, y] numbers"),
    ([[float("nan"), 1], [5, 5]], "finite"),
    ([[True, 1.5], [5, 5]], "[x, y] numbers"),
])
def test_stroke_data_with_unusable_coordinates_is_refused(tmp_path, capsys, points, words):
    data = {"format": "painterly-vec-strokes", "version": 1, "width": 10, "height": 10,
            "canvas": "#ffffff", "layers": [{"radius": 2, "opacity": 1, "strokes": [
                STROKE, {"points": points, "color": "#000000"}]}]}
    source = tmp_path / "s.json"
    source.write_text(json.dumps(data))
    one_line(capsys, main(["render", str(source), "-o", str(tmp_path / "o.svg")]), 1, words)


def test_deeply_nested_files_are_refused_in_one_line(tmp_path, small_png, capsys):
    deep_json = tmp_path / "deep.json"
    deep_json.write_text("[" * 100_000 + "]" * 100_000)
    one_line(capsys, main(["render", str(deep_json), "-o", str(tmp_path / "o.svg")]), 1,
             "nested too deeply")
    deep_style = tmp_path / "deep.toml"
    deep_style.write_text("radii = " + "[" * 500 + "8" + "]" * 500 + "\n")
    one_line(capsys, main(["style", "show", str(deep_style)]), 2, "nested too deeply")
    deep_pens = tmp_path / "pens.toml"
    deep_pens.write_text("[[pen]]\nname = " + "[" * 500 + "]" * 500 + "\n")
    code = main(["paint", str(small_png), "-o", str(tmp_path / "o.svg"), "--pens",
                 str(deep_pens)])
    one_line(capsys, code, 2, "nested too deeply")
    code = main(["style", "show", "impressionist", "--set", "radii=" + "[" * 500 + "]" * 500])
    one_line(capsys, code, 2, "nested too deeply")


def test_standard_output_closed_is_one_line(small_png, monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdout", None)
    one_line(capsys, main(["paint", str(small_png), "-o", "-"]), 2, "standard output is closed")
    one_line(capsys, main(["style", "show", "impressionist"]), 2, "standard output is closed")


def test_seeds_outside_64_bits_are_refused(small_png, tmp_path, capsys):
    out = tmp_path / "a.svg"
    for seed in ("-1", str(2**64)):
        one_line(capsys, main(["paint", str(small_png), "-o", str(out), "--seed", seed]), 2,
                 "outside 0 .. 2^64 - 1")
    assert main(["paint", str(small_png), "-o", str(out), "--seed", str(2**64 - 1), "-q"]) == 0


def test_radii_with_the_brush_parameters_is_refused(tmp_path, capsys):
    code = main(["style", "show", "impressionist", "--set", "radii=5", "--set", "brushes=3"])
    one_line(capsys, code, 2, "radii and brushes both set the brushes")
    both = tmp_path / "both.toml"
    both.write_text("radii = [8]\nsmallest_radius = 2\nbrushes = 2\nsize_ratio = 2\n")
    one_line(capsys, main(["style", "show", str(both)]), 2,
             "radii and smallest_radius, brushes, size_ratio both set")
    # One brush key alone starts from the style's own radii, as before.
    assert main(["style", "show", "pointillist", "--set", "brushes=3"]) == 0
    assert "radii = [8, 4, 2]" in capsys.readouterr().out


def test_a_failing_second_output_leaves_every_output_as_it_was(small_png, tmp_path,
                                                               monkeypatch, capsys):
    svg, png = tmp_path / "a.svg", tmp_path / "a.png"
    svg.write_text("old")
    real_open = painterly_vec.base.files.os.open

    def failing_open(name, *args, **kwargs):
        if ".a.png." in str(name):
            raise OSError(28, "No space left on device")
        return real_open(name, *args, **kwargs)

    monkeypatch.setattr(painterly_vec.base.files.os, "open", failing_open)
    code = main(["paint", str(small_png), "-o", str(svg), "--png", str(png)])
    one_line(capsys, code, 1, "a.png", "No space left on device")
    assert svg.read_text() == "old" and not png.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.svg", "small.png"]  # no temporaries


def test_an_animated_image_is_painted_from_its_first_frame_with_a_note(tmp_path, capsys):
    frames = [Image.new("RGB", (20, 20), (40 * i, 90, 10)) for i in range(3)]
    path = tmp_path / "anim.gif"
    frames[0].save(path, save_all=True, append_images=frames[1:])
    assert main(["paint", str(path), "-o", str(tmp_path / "a.svg")]) == 0
    assert "painting its first frame" in capsys.readouterr().err
    frames[0].save(tmp_path / "still.gif")
    assert main(["paint", str(tmp_path / "still.gif"), "-o", str(tmp_path / "b.svg")]) == 0
    assert "first frame" not in capsys.readouterr().err


def test_interpolate_says_how_differing_radii_were_mixed(tmp_path, capsys):
    first, second = tmp_path / "a.toml", tmp_path / "b.toml"
    first.write_text("radii = [1024, 1]\n")
    second.write_text("radii = [4, 2, 1]\n")
    code = main(["interpolate", str(first), str(second), "--t", "0.3"])
    one_line(capsys, code, 2, "radii [1024.0, 1.0] and [4.0, 2.0, 1.0] differ in number",
             "size_ratio = 717.4 is out of range")


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
def test_an_output_folder_that_refuses_files_is_a_usage_error(small_png, capsys):
    # Permission bits say /proc is writable for root; creating a file there still fails.
    code = main(["paint", str(small_png), "-o", "/proc/x.svg"])
    one_line(capsys, code, 2, "folder '/proc' is not writable")


@pytest.fixture
def unreadable_inputs(tmp_path) -> dict[str, Path]:
    """A FIFO, a symbolic link loop and a link to nothing, named as images."""
    fifo, loop, broken = tmp_path / "fifo.png", tmp_path / "loop.png", tmp_path / "broken.png"
    os.mkfifo(fifo)
    os.symlink(loop.name, loop)
    os.symlink("nothing.png", broken)
    return {"fifo": fifo, "loop": loop, "broken": broken}


KIND_WORDS = {"/dev/zero": "'/dev/zero' is a character device, not a regular file",
              "fifo": "fifo.png' is a FIFO (named pipe), not a regular file",
              "loop": "loop.png' is a symbolic link loop",
              "broken": "broken.png' is a symbolic link to a missing file"}


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="needs /dev/zero")
def test_paint_refuses_inputs_that_are_not_regular_files_by_their_kind(tmp_path,
                                                                       unreadable_inputs):
    # Each would read without end or block for ever: the child is killed after 30 s.
    given = {"/dev/zero": Path("/dev/zero"), **unreadable_inputs}
    commands = [["paint", str(path), "-o", str(tmp_path / "a.svg")] for path in given.values()]
    results = run_limited(commands, tmp_path, timeout=30, budget=2)
    for name, result in zip(given, results, strict=True):
        assert_one_line_error(result, 1, KIND_WORDS[name])
    assert not (tmp_path / "a.svg").exists()


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="needs /dev/zero")
def test_batch_refuses_each_unusable_input_and_paints_the_rest(tmp_path, small_png,
                                                               unreadable_inputs):
    inputs = ["/dev/zero", *map(str, unreadable_inputs.values()), str(small_png)]
    out = tmp_path / "out"
    [result] = run_limited([["batch", *inputs, "-o", str(out), "--workers", "1", "-q"]],
                           tmp_path, timeout=30)
    lines = result["stderr"].splitlines()
    assert result["code"] == 1 and len(lines) == 4 and "Traceback" not in result["stderr"]
    for words in KIND_WORDS.values():
        assert any(words in line for line in lines), (words, lines)
    assert sorted(p.name for p in out.iterdir()) == ["small.svg"]


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="needs /dev/zero")
def test_settings_files_and_videos_are_refused_by_their_kind_and_size(tmp_path, small_png):
    """A style or pen file, and a video, that would block or read without end; a settings file
    over its stated limit (input_files.SETTINGS_FILE_BYTES, 1 MB)."""
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    zero = tmp_path / "zero.toml"
    os.symlink("/dev/zero", zero)
    big = tmp_path / "big.toml"
    big.write_text("# padding\n" * 200_000)
    paint = ["paint", str(small_png), "-o", str(tmp_path / "a.svg")]
    cases = [
        (paint + ["--style", str(fifo)], 2, "style file", "is a FIFO (named pipe)"),
        (paint + ["--style", str(zero)], 2, "style file", "is a character device"),
        (paint + ["--style", str(big)], 2, "style file", "is larger than 1 MB"),
        (paint + ["--pens", str(fifo)], 2, "pen file", "is a FIFO (named pipe)"),
        (paint + ["--pens", str(zero)], 2, "pen file", "is a character device"),
        (["video", str(fifo), "-o", str(tmp_path / "v.mp4")], 1, "is a FIFO (named pipe)"),
        (["video", "/dev/zero", "-o", str(tmp_path / "v.mp4")], 1, "is a character device"),
    ]
    results = run_limited([case[0] for case in cases], tmp_path, timeout=60, budget=5)
    for (_, code, *words), result in zip(cases, results, strict=True):
        assert_one_line_error(result, code, *words)
    assert not (tmp_path / "a.svg").exists() and not (tmp_path / "v.mp4").exists()


def test_render_refuses_a_fifo_by_its_kind(tmp_path, capsys):
    for name, target in (("fifo.json", "o.svg"), ("fifo.svg", "o.png")):
        os.mkfifo(tmp_path / name)
        with alarm(5):
            code = main(["render", str(tmp_path / name), "-o", str(tmp_path / target)])
        one_line(capsys, code, 1, f"{name}' is a FIFO (named pipe), not a regular file")


@contextlib.contextmanager
def alarm(seconds: int):
    """Fail, rather than hang, when what runs inside blocks for ``seconds``."""
    def expired(signum, frame):
        raise TimeoutError(f"blocked for {seconds} s")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def test_a_fifo_swapped_in_after_the_check_is_refused_not_waited_on(tmp_path, monkeypatch):
    fifo = tmp_path / "late.png"
    os.mkfifo(fifo)
    # As though the check of the path had seen the regular file that was there before.
    monkeypatch.setattr(painterly_vec.base.input_files, "check_regular_file", lambda path: None)
    with alarm(5), pytest.raises(InputError, match=r"is a FIFO \(named pipe\), not a regular"):
        read_image_bytes(fifo)


def test_an_image_replaced_by_a_fifo_during_a_batch_fails_alone(tmp_path, small_png):
    second = tmp_path / "second.png"
    second.write_bytes(small_png.read_bytes())

    def replace_second(result) -> None:
        if result.source.name == "small.png":  # painted: the second is read next
            second.unlink()
            os.mkfifo(second)

    with alarm(20):
        report = paint_many([small_png, second], out_dir=tmp_path / "out", workers=1,
                            on_image=replace_second)
    assert [r.status for r in report.results] == ["painted", "failed"]
    assert "is a FIFO (named pipe)" in report.results[1].error


def test_paint_does_not_read_a_file_too_large_for_the_budget(tmp_path, capsys):
    big = tmp_path / "big.png"
    with big.open("wb") as file:
        file.truncate(8 * 1000 + (16 << 20) + 1)  # sparse: no disk, yet over the limit
    code = main(["paint", str(big), "-o", str(tmp_path / "a.svg"), "--max-pixels", "1000"])
    one_line(capsys, code, 1, "big.png' is 16 MiB, more than an image of the pixel budget",
             "--max-pixels raises both")


def _strokes(radius: float, points: list) -> dict:
    return {"format": "painterly-vec-strokes", "version": 1, "width": 10, "height": 10,
            "canvas": "#ffffff", "layers": [{"radius": radius, "opacity": 1, "strokes": [
                {"points": points, "color": "#ff0000"}]}]}


def test_render_draws_a_huge_radius_as_the_page_shows_it(tmp_path):
    # A disc on the page, a curve across it, a disc whose centre is far off the page: each
    # covers the page whole, at the radius asked and at one just large enough to.
    shapes = {"disc": ([[5, 5]], 1000), "curve": ([[2, 2], [8, 8]], 1000),
              "far": ([[-5000, 5]], 5020)}
    commands = []
    for name, (points, enough) in shapes.items():
        for radius, tag in ((1e300, "huge"), (1e50, "large"), (enough, "enough")):
            source = tmp_path / f"{name}-{tag}.json"
            source.write_text(json.dumps(_strokes(radius, points)))
            commands += [["render", str(source), "-o", str(source.with_suffix(suffix))]
                         for suffix in (".png", ".pdf", ".svg")]
    results = run_limited(commands, tmp_path, timeout=60, budget=5)
    assert all(r["code"] == 0 for r in results), results
    for name in shapes:
        enough = cv2.imread(str(tmp_path / f"{name}-enough.png"))
        assert (enough == [0, 0, 255]).all()  # all red
        for tag in ("huge", "large"):
            assert np.array_equal(cv2.imread(str(tmp_path / f"{name}-{tag}.png")), enough)
    assert 'stroke-width="2048"' in (tmp_path / "disc-huge.svg").read_text()
    # The SVG written is one render takes back.
    assert main(["render", str(tmp_path / "disc-huge.svg"), "-o", str(tmp_path / "d.png")]) == 0


@pytest.mark.parametrize(("body", "words"), [
    ('<g><circle cx="5" cy="5" r="1e300" fill="#ff0000"/></g>', "<circle> has r '1e300'"),
    ('<g stroke-width="1e50"><path stroke="#ff0000" d="M2 2C3 3 5 5 8 8"/></g>',
     "<g> has stroke-width '1e50'"),
    ('<g stroke-width="nan"/>', "<g> has stroke-width 'nan'"),
])
def test_render_refuses_an_svg_radius_beyond_what_its_page_shows(tmp_path, body, words):
    source = tmp_path / "wide.svg"
    source.write_text(_svg(body))
    [result] = run_limited([["render", str(source), "-o", str(tmp_path / "o.png")]], tmp_path,
                           timeout=30, budget=2)
    assert_one_line_error(result, 1, words, "the most its page shows")
    assert not (tmp_path / "o.png").exists()


def strokes_of(points: int, per_stroke: int = 10) -> str:
    """Stroke data of ``points`` points, spaced as a hand might write them."""
    stroke = {"points": [[1.5, 2]] * per_stroke, "color": "#102030"}
    strokes = [stroke] * (points // per_stroke)
    return json.dumps({"format": "painterly-vec-strokes", "version": 1, "width": 20,
                       "height": 20, "canvas": "#ffffff",
                       "layers": [{"radius": 2.0, "strokes": strokes}]}, indent=1)


def test_render_refuses_stroke_data_over_the_points_budget_before_parsing(tmp_path):
    source = tmp_path / "many.json"
    source.write_text(strokes_of(200_000))
    commands = [["render", str(source), "-o", str(tmp_path / f"{n}.png"), "--max-points", n]
                for n in ("199999", "200000")]
    over, at = run_limited(commands, tmp_path, timeout=60, budget=[2, 60])  # counted, not parsed
    assert_one_line_error(over, 1, "200,000 points", "limit of 199,999", "--max-points 200000")
    assert at["code"] == 0 and (tmp_path / "200000.png").is_file()
    assert not (tmp_path / "199999.png").exists()
    from painterly_vec.base.limits import DEFAULT_MAX_POINTS, count_json_points

    assert DEFAULT_MAX_POINTS == 10_000_000
    assert count_json_points(source.read_bytes()) == 200_000
    assert count_json_points(b'{"a": [ [ -1 , 2], [3e2,4]], "b": [ ], "c": ["[", {"d": []}]}') == 2


def test_small_messages_say_what_they_mean(capsys, tmp_path):
    photo = tmp_path / "cmyk.jpg"
    Image.fromarray(np.full((24, 32, 3), 120, np.uint8)).convert("CMYK").save(photo)
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg")]) == 0
    assert "note: " in (err := capsys.readouterr().err) and "CMYK, converted to RGB" in err
    assert main(["paint", str(photo), "-o", str(tmp_path / "b.svg"), "--size", "1e9mm"]) == 2
    assert "less than 1e9 mm" in capsys.readouterr().err
    pens = tmp_path / "pens.toml"
    pens.write_text('[[pen]]\ncolor = "#zz0000"\n', encoding="utf-8")
    assert main(["paint", str(photo), "-o", str(tmp_path / "c.svg"), "--pens", str(pens)]) == 2
    assert f"pen file {str(pens)!r}, pen 1: colour '#zz0000'" in capsys.readouterr().err


def test_a_command_over_its_time_budget_is_stopped_and_reported(tmp_path):
    # What the budgets above stand on: the child's alarm stops a command that runs long.
    slow, quick = run_limited([["paint", "--example", "astronaut", "-o", str(tmp_path / "a.svg")],
                               ["styles"]], tmp_path, budget=[0.05, 30])
    assert slow["code"] == "over its budget of 0.05 s"
    assert quick["code"] == 0
    assert not (tmp_path / "a.svg").exists()  # stopped before its output was committed
