"""The painterly-vec command, run in-process: outputs, and one clear line for every bad input."""

from __future__ import annotations

import os
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib
from pathlib import Path

import cv2
import numpy as np
import pytest

import painterly_vec.base.files
from painterly_vec.cli import main
from painterly_vec.style import builtin_style_names, interpolate, load_style, parse_style

SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def photo() -> np.ndarray:
    """A small RGB image with some structure: a bright disc on a ramp."""
    y, x = np.mgrid[0:40, 0:56]
    image = np.stack([4 * x, 3 * y + 40, np.full_like(x, 90)], axis=-1)
    image[np.hypot(x - 30, y - 20) < 10] = (230, 200, 40)
    return image.astype(np.uint8)


@pytest.fixture
def photo_file(tmp_path, photo) -> Path:
    path = tmp_path / "photo.png"
    cv2.imwrite(str(path), photo[..., ::-1])
    return path


def run(capsys, *argv) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(err: str) -> None:
    assert err.count("\n") == 1 and err.startswith("painterly-vec: error: "), err
    assert "Traceback" not in err


def files_in(folder: Path) -> set[str]:
    return {p.name for p in folder.iterdir()}


def test_paint_writes_svg_png_pdf_and_layer_pngs(capsys, tmp_path, photo_file, photo):
    layers = tmp_path / "layers"
    code, out, err = run(capsys, "paint", photo_file, "-o", tmp_path / "out.svg", "--png",
                         tmp_path / "out.png", "--pdf", tmp_path / "out.pdf", "--layers-dir",
                         layers, "--seed", 3)
    assert code == 0 and out == ""
    assert err.count("\n") == 1 and "3 layers" in err
    root = ET.parse(tmp_path / "out.svg").getroot()
    assert root.tag == f"{SVG}svg" and root.get("viewBox") == "0 0 56 40"
    assert cv2.imread(str(tmp_path / "out.png")).shape == photo.shape
    assert (tmp_path / "out.pdf").read_bytes().startswith(b"%PDF")
    assert sorted(files_in(layers)) == ["layer_1.png", "layer_2.png", "layer_3.png"]
    final = cv2.imread(str(layers / "layer_3.png"))
    np.testing.assert_array_equal(final, cv2.imread(str(tmp_path / "out.png")))


def test_paint_example_photo(capsys, tmp_path):
    code, _, err = run(capsys, "paint", "--example", "astronaut", "-o", tmp_path / "a.svg",
                       "--set", "radii=[32]", "-q")
    assert code == 0 and err == ""
    assert ET.parse(tmp_path / "a.svg").getroot().get("viewBox") == "0 0 512 512"


def test_svg_to_stdout(capsys, photo_file):
    code, out, err = run(capsys, "paint", photo_file, "-o", "-", "--style", "pointillist")
    assert code == 0
    root = ET.fromstring(out.encode("utf-8"))
    assert root.tag == f"{SVG}svg" and len(root.findall(f"{SVG}g")) == 1 + 2
    assert "stdout" in err


def test_same_seed_same_bytes_from_the_command_line(capsys, tmp_path, photo_file):
    for name in ("a.svg", "b.svg"):
        assert run(capsys, "paint", photo_file, "-o", tmp_path / name, "--seed", 9)[0] == 0
    assert (tmp_path / "a.svg").read_bytes() == (tmp_path / "b.svg").read_bytes()


def test_style_file_and_overrides_are_used(capsys, tmp_path, photo_file):
    style = tmp_path / "mine.toml"
    style.write_text('name = "Mine"\nradii = [6]\nthreshold = 30\n', encoding="utf-8")
    code, out, err = run(capsys, "paint", photo_file, "-o", "-", "--style", style,
                         "--set", "radii=5,3", "--set", "opacity=0.5")
    assert code == 0 and "(Mine)" in err
    groups = ET.fromstring(out.encode()).findall(f"{SVG}g")[1:]
    assert [g.get("stroke-width") for g in groups] == ["10", "6"]
    assert all(g.get("stroke-opacity") == "0.5" for g in groups)


def test_existing_output_is_replaced_whole(capsys, tmp_path, photo_file):
    target = tmp_path / "out.svg"
    target.write_text("old and much longer than nothing " * 1000, encoding="utf-8")
    assert run(capsys, "paint", photo_file, "-o", target, "--png", tmp_path / "out.png")[0] == 0
    assert target.read_text(encoding="utf-8").rstrip().endswith("</svg>")
    assert "old and much" not in target.read_text(encoding="utf-8")
    assert files_in(tmp_path) == {"photo.png", "out.svg", "out.png"}  # no temporary files


def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "keep.svg"
    target.write_bytes(b"old")

    def broken_replace(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(painterly_vec.base.files.os, "replace", broken_replace)
    with pytest.raises(OSError):
        painterly_vec.base.files.write_bytes_atomic(target, b"new")
    assert target.read_bytes() == b"old"
    assert files_in(tmp_path) == {"keep.svg"}


def test_a_failed_write_takes_away_only_the_folders_it_made(tmp_path):
    from painterly_vec.base.files import write_all_atomic

    kept, made = tmp_path / "kept", tmp_path / "made"
    kept.mkdir()
    files = [(kept / "a.png", b"a"), (made / "b.png", b"b"), (tmp_path / "no" / "c.svg", b"c")]
    with pytest.raises(OSError):  # the last file's folder is missing
        write_all_atomic(files, folders=[kept, made, made])
    assert files_in(tmp_path) == {"kept"} and files_in(kept) == set()
    with pytest.raises(FileNotFoundError):  # a folder that cannot be made: none is kept
        write_all_atomic(files[:2], folders=[made, tmp_path / "no" / "deeper"])
    assert files_in(tmp_path) == {"kept"}
    write_all_atomic(files[:2], folders=[kept, made, made])  # a folder named twice
    assert files_in(made) == {"b.png"} and files_in(kept) == {"a.png"}

def test_written_files_get_ordinary_permissions(capsys, tmp_path, photo_file):
    assert run(capsys, "paint", photo_file, "-o", tmp_path / "out.svg")[0] == 0
    mask = os.umask(0)
    os.umask(mask)
    assert (tmp_path / "out.svg").stat().st_mode & 0o777 == 0o666 & ~mask


def write_image(path: Path, image: np.ndarray) -> None:
    cv2.imwrite(str(path), image)


@pytest.mark.parametrize(("kind", "make", "note"), [
    ("grey", lambda p: p.mean(axis=2).astype(np.uint8), "grey"),
    ("rgba", lambda p: np.dstack([p[..., ::-1], np.full(p.shape[:2], 200, np.uint8)]),
     "transparent"),
    ("16-bit", lambda p: p[..., ::-1].astype(np.uint16) * 257, "16-bit"),
    ("16-bit grey", lambda p: p[..., 0].astype(np.uint16) * 257, "16-bit"),
])
def test_other_image_kinds_are_painted_with_a_note(capsys, tmp_path, photo, kind, make, note):
    source = tmp_path / "in.png"
    write_image(source, make(photo))
    code, _, err = run(capsys, "paint", source, "-o", tmp_path / "out.svg")
    assert code == 0
    notes = [line for line in err.splitlines() if "note:" in line]
    assert len(notes) == 1 and note in notes[0]
    assert ET.parse(tmp_path / "out.svg").getroot().get("viewBox") == "0 0 56 40"


def test_16_bit_image_paints_like_its_8_bit_version(capsys, tmp_path, photo):
    cv2.imwrite(str(tmp_path / "deep.png"), photo[..., ::-1].astype(np.uint16) * 257)
    cv2.imwrite(str(tmp_path / "flat.png"), photo[..., ::-1])
    assert run(capsys, "paint", tmp_path / "deep.png", "-o", tmp_path / "deep.svg")[0] == 0
    assert run(capsys, "paint", tmp_path / "flat.png", "-o", tmp_path / "flat.svg")[0] == 0
    assert (tmp_path / "deep.svg").read_bytes() == (tmp_path / "flat.svg").read_bytes()


def make_bad_input(tmp_path: Path, kind: str, photo: np.ndarray) -> Path:
    path = tmp_path / "in.png"
    if kind == "missing":
        return tmp_path / "missing.png"
    if kind == "folder":
        path.mkdir()
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "text":
        path.write_text("this is not an image\n", encoding="utf-8")
    elif kind == "truncated":
        ok, data = cv2.imencode(".png", photo)
        path.write_bytes(data.tobytes()[:80])
    elif kind == "huge-header":
        path.write_bytes(png_claiming(100_000, 100_000))
    elif kind == "one-pixel":
        cv2.imwrite(str(path), photo[:1, :1])
    elif kind == "one-row":
        cv2.imwrite(str(path), photo[:1])
    elif kind == "unreadable":
        cv2.imwrite(str(path), photo)
        path.chmod(0)
    return path


BAD_INPUTS = ["missing", "folder", "empty", "text", "truncated", "huge-header", "one-pixel",
              "one-row", "unreadable"]


def png_claiming(width: int, height: int) -> bytes:
    """A small PNG file whose header claims ``width`` x ``height`` RGB pixels."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(b"\x00" * 64)) + chunk(b"IEND", b""))


@pytest.mark.parametrize("kind", BAD_INPUTS)
def test_bad_input_gives_one_line_and_writes_nothing(capsys, tmp_path, photo, kind):
    if kind == "unreadable" and os.geteuid() == 0:
        pytest.skip("permissions do not stop root from reading")
    source = make_bad_input(tmp_path, kind, photo)
    before = files_in(tmp_path)
    code, out, err = run(capsys, "paint", source, "-o", tmp_path / "out.svg", "--png",
                         tmp_path / "out.png", "--layers-dir", tmp_path / "layers")
    assert code == 1 and out == ""
    assert_one_line_error(err)
    assert str(source.name) in err
    assert files_in(tmp_path) == before


@pytest.mark.parametrize("argv", [
    ["-o", "{tmp}/no/such/folder/out.svg"],
    ["-o", "{tmp}/out.svg", "--png", "{tmp}/no/such/out.png"],
    ["-o", "{tmp}/out.svg", "--pdf", "{tmp}/no/such/out.pdf"],
    ["-o", "{tmp}/out.svg", "--layers-dir", "{tmp}/no/such/layers"],
    ["-o", "{tmp}/out.svg", "--png", "{input}"],
    ["-o", "{tmp}/out.svg", "--layers-dir", "{input}"],
    ["-o", "{tmp}/out.txt"],
    ["-o", "{tmp}/out.svg", "--png", "{tmp}/out.jpg"],
    ["-o", "{tmp}"],
    ["-o", "{tmp}/out.svg", "--style", "cubist"],
    ["-o", "{tmp}/out.svg", "--style", "{tmp}/missing.toml"],
    ["-o", "{tmp}/out.svg", "--style", "{tmp}/bad.toml"],
    ["-o", "{tmp}/out.svg", "--style", "{tmp}/unknown-key.toml"],
    ["-o", "{tmp}/out.svg", "--set", "threshold"],
    ["-o", "{tmp}/out.svg", "--set", "opacity=3"],
    ["-o", "{tmp}/out.svg", "--set", "strokes=circle"],
    ["-o", "{tmp}/out.svg", "--set", "min_length=long"],
    ["-o", "{tmp}/out.svg", "--seed", "abc"],
    ["-o", "{tmp}/out.svg", "--example", "astronaut"],
    ["-o", "{tmp}/out.svg", "--no-such-option"],
], ids=lambda argv: " ".join(argv[2:]) or argv[1])
def test_usage_and_style_errors_exit_2_with_one_line(capsys, tmp_path, photo_file, argv):
    (tmp_path / "bad.toml").write_text("threshold = = 3\n", encoding="utf-8")
    (tmp_path / "unknown-key.toml").write_text("treshold = 3\n", encoding="utf-8")
    before = files_in(tmp_path)
    argv = [a.format(tmp=tmp_path, input=photo_file) for a in argv]
    code, out, err = run(capsys, "paint", photo_file, *argv)
    assert code == 2 and out == ""
    assert_one_line_error(err)
    assert files_in(tmp_path) == before


@pytest.mark.parametrize("argv, words", [
    (["-o", "{input}/out.svg"], "folder '{input}' is a file, not a folder"),
    (["-o", "{tmp}/no/out.svg"], "folder '{tmp}/no' does not exist"),
    (["-o", "{tmp}/out.svg", "--no-such-option"], "(see painterly-vec paint --help)"),
    (["-o", "{tmp}/out.svg", "--size", "-3mm"], "starts with '-' is written --size=VALUE"),
])
def test_usage_errors_say_what_is_wrong(capsys, tmp_path, photo_file, argv, words):
    argv = [a.format(tmp=tmp_path, input=photo_file) for a in argv]
    code, _, err = run(capsys, "paint", photo_file, *argv)
    assert code == 2 and words.format(tmp=tmp_path, input=photo_file) in err


def test_output_equal_to_input_is_refused(capsys, tmp_path, photo):
    source = tmp_path / "picture.svg"  # a PNG under an SVG name
    ok, data = cv2.imencode(".png", photo)
    source.write_bytes(data.tobytes())
    code, _, err = run(capsys, "paint", source, "-o", source)
    assert code == 2
    assert_one_line_error(err)
    assert "input" in err
    assert source.read_bytes() == data.tobytes()


def test_style_errors_name_the_key_value_and_range(capsys, photo_file):
    code, _, err = run(capsys, "paint", photo_file, "-o", "-", "--set", "opacity=3")
    assert code == 2 and "opacity" in err and "3" in err and "(0, 1]" in err


def test_error_keeps_an_existing_output(capsys, tmp_path, photo_file):
    target = tmp_path / "out.svg"
    target.write_bytes(b"precious")
    code, _, _ = run(capsys, "paint", photo_file, "-o", target, "--set", "threshold=-1")
    assert code == 2 and target.read_bytes() == b"precious"


def test_styles_lists_every_builtin_style_on_one_line(capsys):
    code, out, _ = run(capsys, "styles")
    lines = out.splitlines()
    assert code == 0
    assert [line.split()[0] for line in lines] == builtin_style_names()
    assert all(len(line.split()) > 1 for line in lines)


@pytest.mark.parametrize("name", ["impressionist", "pointillist", "soft-edges"])
def test_style_show_prints_toml_that_loads_back(capsys, name):
    code, out, _ = run(capsys, "style", "show", name)
    assert code == 0 and parse_style(out) == load_style(name)


def test_style_show_applies_overrides(capsys):
    code, out, _ = run(capsys, "style", "show", "impressionist", "--set", "threshold=12")
    assert code == 0 and parse_style(out).threshold == 12


def test_interpolate_writes_the_halfway_style(capsys, tmp_path):
    target = tmp_path / "mid.toml"
    code, out, _ = run(capsys, "interpolate", "colorist-wash", "pointillist", "--t", "0.5",
                       "-o", target)
    assert code == 0 and out == ""
    expected = interpolate(load_style("colorist-wash"), load_style("pointillist"), 0.5)
    assert load_style(target) == expected
    assert load_style(target).radii == (8.0, 4.0, 2.0)


def test_interpolated_style_file_paints(capsys, tmp_path, photo_file):
    target = tmp_path / "mid.toml"
    code, _, err = run(capsys, "interpolate", "impressionist", "expressionist", "-o", target)
    assert code == 0 and err.count("\n") == 1 and str(target) in err and "t = 0.5" in err
    assert run(capsys, "interpolate", "impressionist", "expressionist", "-o", target,
               "-q")[2] == ""
    assert run(capsys, "paint", photo_file, "-o", "-", "--style", target)[0] == 0


def test_interpolate_out_of_range_is_a_style_error(capsys):
    code, _, err = run(capsys, "interpolate", "impressionist", "pointillist", "--t", "2")
    assert code == 2 and "--t 2.0 is out of range; allowed: [0, 1]" in err
    assert_one_line_error(err)


def test_python_dash_m_help():
    result = subprocess.run([sys.executable, "-m", "painterly_vec", "--help"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0
    for command in ("paint", "styles", "style", "interpolate"):
        assert command in result.stdout
    assert result.stderr == ""
