"""Plots from the command line: statistics, render of stroke data with every plot option,
pen previews, and bad plot options refused on one line."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree

import cv2
import numpy as np
import pytest

from painterly_vec.cli import main

NS = {"plot": "urn:painterly-vec:plot-statistics", "svg": "http://www.w3.org/2000/svg"}


@pytest.fixture(scope="module")
def small(tmp_path_factory, astronaut):
    path = tmp_path_factory.mktemp("in") / "small.png"
    cv2.imwrite(str(path), np.ascontiguousarray(astronaut[20:84, 30:94, ::-1]))
    return path


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    return code, capsys.readouterr().err


def test_every_plot_prints_and_records_its_statistics(small, tmp_path, capsys):
    svg = tmp_path / "p.svg"
    code, err = run(capsys, "paint", small, "-o", svg, "--pens", "3", "--size", "64mm",
                    "--plot-order", "--speed", "25")
    assert code == 0
    whole = ElementTree.parse(svg).getroot().find("svg:metadata/plot:plot", NS)
    pens = whole.findall("plot:pen", NS)
    assert len(pens) == 3 and whole.get("speed-mm-per-s") == "25"
    down = sum(float(p.get("pen-down-mm")) for p in pens)
    assert down == pytest.approx(float(whole.get("pen-down-mm")), abs=0.2)
    assert sum(int(p.get("pen-lifts")) for p in pens) == int(whole.get("pen-lifts"))
    # The time: pen-down length at the speed, travel at three times it, 0.28 s a lift.
    seconds = (down / 25 + float(whole.get("pen-up-mm")) / 75
               + 0.28 * int(whole.get("pen-lifts")))
    assert float(whole.get("seconds")) == pytest.approx(seconds, rel=1e-3)
    line = re.search(r"plot: 3 pens, pen down ([\d.]+) (m|mm), .* (\d+) pen lifts, about", err)
    assert line and int(line.group(3)) == int(whole.get("pen-lifts"))
    assert len(re.findall(r"\n\S+: +pen \d ", err)) == 3  # a line per pen
    # The travel printed is vpype's measure: within each layer, from path end to path start.
    assert float(whole.get("pen-up-mm")) > 0


def test_render_of_stroke_data_takes_every_plot_option_and_gives_paints_bytes(small, tmp_path,
                                                                             capsys):
    pens = tmp_path / "pens.toml"
    pens.write_text('[[pen]]\nname = "ink"\ncolor = "#203040"\nwidth = "0.4mm"\n'
                    '[[pen]]\nname = "sky"\ncolor = "#a0c0f0"\n')
    for options in (["--pens", "3", "--seed", "5", "--plot-order", "--speed", "80"],
                    ["--pens", pens, "--fill-pen", "0.6mm", "--no-visible-only"],
                    ["--fill-pen", "0.6mm", "--plot-order"]):
        svg, data, again = tmp_path / "a.svg", tmp_path / "a.json", tmp_path / "b.svg"
        assert run(capsys, "paint", small, "-o", svg, "--json", data, "--size", "50mm", "-q",
                   *options)[0] == 0
        assert run(capsys, "render", data, "-o", again, "-q", *options)[0] == 0
        assert again.read_bytes() == svg.read_bytes()


def test_pen_previews_show_each_pen_alone(small, tmp_path, capsys):
    folder = tmp_path / "pens"
    code, _ = run(capsys, "paint", small, "-o", tmp_path / "p.svg", "--pens", "3", "-q",
                  "--pen-previews", folder, "--fill-pen", "0.5mm", "--size", "64mm")
    assert code == 0
    files = sorted(folder.iterdir())
    assert [f.name for f in files] == ["pen_1_pen-1.png", "pen_2_pen-2.png", "pen_3_pen-3.png"]
    inks = ElementTree.parse(tmp_path / "p.svg").getroot().findall("svg:g", NS)
    for path, group in zip(files, inks, strict=True):
        image = cv2.imread(str(path))[..., ::-1].reshape(-1, 3).astype(int)
        ink = [int(group.get("stroke")[i:i + 2], 16) for i in (1, 3, 5)]
        inked = np.abs(image - 255).sum(1) > 30
        assert 0.01 < inked.mean() < 0.99
        # Fully inked pixels are the pen's colour, nothing else.
        solid = np.abs(image - ink).sum(1) < 6
        assert solid.sum() > 0.5 * inked.sum()


def test_pen_previews_stay_within_the_pixel_budget(small, tmp_path, capsys):
    folder = tmp_path / "pens"
    # On a page this large the finest pen asks for 4096 pixels a side: more than allowed.
    code, _ = run(capsys, "paint", small, "-o", tmp_path / "p.svg", "--pens", "2", "-q",
                  "--pen-previews", folder, "--size", "4000mm", "--max-pixels", "1000000")
    assert code == 0
    for path in sorted(folder.iterdir()):
        height, width = cv2.imread(str(path)).shape[:2]
        assert 64 * 64 < width * height <= 1_000_000, (path.name, width, height)


@pytest.mark.parametrize(("options", "message"), [
    (["--speed", "0"], "--speed 0 must be from 0.1 to 10000 mm/s"),
    (["--speed", "nan"], "must be from 0.1 to 10000 mm/s"),
    (["--speed", "fast"], "argument --speed: 'fast' is not a number"),
    (["--pen-previews", "{dir}"], "--pen-previews applies to plots"),
    (["--pens", "2", "--pen-previews", "{file}"], "is a file, not a folder"),
])
def test_bad_plot_options_are_one_line_usage_errors(small, tmp_path, capsys, options,
                                                    message):
    (tmp_path / "file").write_text("")
    options = [o.format(dir=tmp_path / "previews", file=tmp_path / "file") for o in options]
    code, err = run(capsys, "paint", small, "-o", tmp_path / "out.svg", *options)
    assert code == 2 and err.count("\n") == 1 and message in err
    assert not (tmp_path / "out.svg").exists()


@pytest.mark.parametrize("options", [["--pens", "3"], ["--plot-order"], ["--speed", "30"],
                                     ["--refill", "100mm"], ["--axidraw"],
                                     ["--visible-only"], ["--pen-previews", "{dir}"]])
def test_render_of_an_svg_refuses_plot_options(small, tmp_path, capsys, options):
    svg = tmp_path / "a.svg"
    assert run(capsys, "paint", small, "-o", svg, "-q")[0] == 0
    options = [o.format(dir=tmp_path / "previews") for o in options]
    code, err = run(capsys, "render", svg, "-o", tmp_path / "a.png", *options)
    assert code == 2 and err.count("\n") == 1 and not (tmp_path / "previews").exists()
    assert f"{options[0]} needs the strokes: render the painting's stroke data" in err


def test_pen_previews_never_overwrite_the_input(small, tmp_path, capsys):
    source = tmp_path / "pen_1_pen-1.png"
    source.write_bytes(small.read_bytes())
    code, err = run(capsys, "paint", source, "-o", tmp_path / "p.svg", "--pens", "2",
                    "--pen-previews", tmp_path)
    assert code == 2 and "the input" in err and err.count("\n") == 1
    assert source.read_bytes() == small.read_bytes() and not (tmp_path / "p.svg").exists()
