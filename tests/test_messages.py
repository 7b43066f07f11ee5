"""What the command line says: the summary ``render`` prints, and the small wordings a person
meets first (a pen's one dip, a misspelt --set key, a PNG given as -o)."""

from __future__ import annotations

import re

import cv2
import numpy as np
import pytest

from painterly_vec.cli import main
from painterly_vec.plot.stats import PenStats, PlotStats


@pytest.fixture
def photo_file(tmp_path):
    y, x = np.mgrid[0:40, 0:56]
    image = np.stack([4 * x, 3 * y + 40, np.full_like(x, 90)], axis=-1).astype(np.uint8)
    (tmp_path / "in").mkdir()
    path = tmp_path / "in" / "photo.png"
    cv2.imwrite(str(path), image)
    return path


def run(capsys, *argv) -> tuple[int, str]:
    code = main([str(a) for a in argv])
    return code, capsys.readouterr().err


def test_render_says_what_it_wrote_as_paint_does(capsys, tmp_path, photo_file):
    data, svg = tmp_path / "photo.json", tmp_path / "photo.svg"
    assert run(capsys, "paint", photo_file, "-o", svg, "--json", data, "-q") == (0, "")
    code, err = run(capsys, "render", data, "-o", tmp_path / "photo.pdf")
    assert code == 0
    assert re.fullmatch(rf"painterly-vec: rendered {re.escape(str(data))} \(\d+ layers, \d+ "
                        rf"strokes\) in [\d.]+ s -> {re.escape(str(tmp_path / 'photo.pdf'))}\n",
                        err), err
    code, err = run(capsys, "render", svg, "-o", tmp_path / "again.png")
    assert code == 0 and err.startswith(f"painterly-vec: rendered {svg} in ")
    assert err.rstrip().endswith(f"-> {tmp_path / 'again.png'}")
    code, err = run(capsys, "render", data, "-o", tmp_path / "plot.svg", "--size", "50mm",
                    "--pens", "2")
    assert code == 0 and "(2 plot layers)" in err.splitlines()[0]
    assert run(capsys, "render", data, "-o", tmp_path / "quiet.pdf", "-q") == (0, "")


def test_one_dip_at_the_well_is_one_dip():
    pens = tuple(PenStats(n, f"pen {n}", "#000000", 0.5, 10, 10, 100.0, 50.0, runs=dips,
                          dips=dips) for n, dips in ((1, 1), (2, 3)))
    lines = PlotStats(pens, 50.0).lines()
    assert lines[1].endswith(", 1 dip at the well") and lines[2].endswith(", 3 dips at the well")


def test_a_misspelt_set_key_is_named_with_the_near_one(capsys, tmp_path, photo_file):
    code, err = run(capsys, "paint", photo_file, "-o", tmp_path / "a.svg",
                    "--set", "threshhold=50")
    assert code == 2 and err.count("\n") == 1
    assert "unknown key 'threshhold' (did you mean 'threshold'?); known keys: " in err
    code, err = run(capsys, "paint", photo_file, "-o", tmp_path / "a.svg", "--set", "zzzz=1")
    assert code == 2 and "did you mean" not in err  # nothing near: no guess


@pytest.mark.parametrize("kind", ["png", "pdf", "json"])
def test_an_output_of_another_kind_points_to_its_option(capsys, tmp_path, photo_file, kind):
    target = tmp_path / f"photo.{kind}"
    code, err = run(capsys, "paint", photo_file, "-o", target)
    assert code == 2 and err.count("\n") == 1 and not target.exists()
    assert err == (f"painterly-vec: error: -o {str(target)!r} must end in .svg; write the "
                   f"{kind.upper()} with --{kind} {target} (beside -o photo.svg)\n")


def test_the_readmes_wet_paint_example_plots_in_order_as_the_pens_page_does():
    from pathlib import Path

    root = Path(__file__).parent.parent
    wet = [[line for line in (root / page).read_text(encoding="utf-8").splitlines()
            if line.startswith("painterly-vec paint ") and "--refill" in line and "--well" in line]
           for page in ("README.md", "docs/pens.md")]
    assert wet[0] and wet[1] and all("--plot-order" in line for line in wet[0] + wet[1])


def test_renders_summary_shows_an_escape_in_a_file_name_as_text(capsys, tmp_path, photo_file):
    data = tmp_path / "loud\x1b[31m.json"
    assert run(capsys, "paint", photo_file, "-o", tmp_path / "a.svg", "--json", data, "-q") == \
        (0, "")
    code, err = run(capsys, "render", data, "-o", tmp_path / "a.pdf")
    assert code == 0 and "\x1b" not in err and "loud\\x1b[31m.json" in err


def test_a_video_of_one_frame_is_told_as_one_frame(capsys, tmp_path, photo_file):
    code, err = run(capsys, "video", photo_file, "-o", tmp_path / "one.mp4", "--workers", "1")
    assert code == 0, err
    assert "painted 1 frame in 1 segment (" in err.splitlines()[-1], err
