"""``render`` of an SVG: its bytes, elements and points counted before it is parsed, a
painting's SVG drawn from its strokes read back, cairosvg kept to what it draws in time, and
SIGTERM taken at once."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time

import cv2
import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.base.forked import can_fork
from painterly_vec.base.limits import MAX_STROKE_POINTS
from painterly_vec.cli import main
from painterly_vec.export.convert import MAX_DRAWN_ELEMENTS
from painterly_vec.formats.strokes_json import painting_to_json
from painterly_vec.formats.svg_read import count_path_points
from painterly_vec.formats.svg_strokes import painting_from_svg
from painterly_vec.strokes.model import Layer, Painting
from painterly_vec.strokes.spline import packed_beziers

from .conftest import small_photo
from .limited import assert_one_line_error, run_limited, within

HEAD = ('<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" '
        'version="1.1" width="512" height="512" viewBox="0 0 512 512">\n')
GROUP = ('<g id="layer-1-brush-2" fill="none" stroke-width="4" stroke-linecap="round" '
         'stroke-linejoin="round">\n')


def polyline_svg(points: int) -> str:
    """One path of ``points`` points as M and L (not a painting's form; a plot's)."""
    return (HEAD + GROUP + '<path stroke="#ff0000" d="M1 1L' + "3 4 " * (points - 2)
            + '5 6"/>\n</g>\n</svg>\n')


def layer_of(lengths, rng, spread: float = 4.0) -> Layer:
    lengths = np.asarray(lengths)
    starts = rng.uniform(20, 490, (len(lengths), 2)).repeat(lengths, axis=0)
    points = np.clip(starts + rng.normal(0, spread, (int(lengths.sum()), 2)), 0, 512)
    return Layer(radius=2.0, opacity=0.8, points=points,
                 offsets=np.concatenate([[0], np.cumsum(lengths)]),
                 colors=rng.integers(0, 256, (len(lengths), 3)))


def painting_svg(lengths, seed: int = 0, spread: float = 4.0) -> tuple[Painting, str]:
    rng = np.random.default_rng(seed)
    painting = Painting(width=512, height=512, canvas=(250, 240, 230),
                        layers=(layer_of(lengths, rng, spread),))
    return painting, painting.to_svg()


def test_one_path_of_two_million_points_is_refused_in_one_line_quickly(tmp_path):
    """The issue's 8 MB SVG crashed cairosvg (SIGSEGV after 52 s at 3.8 GB)."""
    (tmp_path / "long.svg").write_text(polyline_svg(2_000_000))
    long_stroke = HEAD + GROUP + ('<path id="s-1-0" stroke="#ff0000" d="M1 1'
                                  + "C1 2 3 4 5 6" * 20_000 + '"/>\n</g>\n</svg>\n')
    (tmp_path / "curve.svg").write_text(long_stroke)
    results = run_limited([["render", str(tmp_path / name), "-o", str(tmp_path / "a.png")]
                           for name in ("long.svg", "curve.svg")], tmp_path, budget=20)
    assert_one_line_error(results[0], 1, "has a path of 2,000,000 points", "30,003")
    assert_one_line_error(results[1], 1, "a stroke of 20,003 control points",
                          f"{MAX_STROKE_POINTS:,}")
    assert not (tmp_path / "a.png").exists()


def test_the_points_and_elements_are_counted_before_the_svg_is_parsed(tmp_path):
    _, text = painting_svg([4] * 3000)
    cut = text[: len(text) // 2]  # no end: a parser would fail on it, the count does not
    (tmp_path / "cut.svg").write_text(cut)
    points = count_path_points(cut.encode())
    assert 3000 * 4 / 2 < points <= 3000 * 4  # half the file's Bezier points, ids not counted
    elements = HEAD + GROUP + "<g/>" * 70_000
    (tmp_path / "many.svg").write_text(elements)
    (tmp_path / "big.svg").write_text(HEAD + " " * ((1 << 20) + 1000))
    results = run_limited([
        ["render", str(tmp_path / "cut.svg"), "-o", str(tmp_path / "a.png"),
         "--max-points", "1000"],
        ["render", str(tmp_path / "many.svg"), "-o", str(tmp_path / "a.png"),
         "--max-points", "1000"],
        ["render", str(tmp_path / "big.svg"), "-o", str(tmp_path / "a.png"),
         "--max-points", "10"]], tmp_path, budget=20)
    assert_one_line_error(results[0], 1, f"holds {points:,} points", "limit of 1,000",
                          f"--max-points {points}")
    assert_one_line_error(results[1], 1, "holds 70,00", "elements", "--max-points")
    assert_one_line_error(results[2], 1, "more than 1,049,536 bytes", "--max-points")
    assert not (tmp_path / "a.png").exists()


@pytest.mark.slow
def test_200000_small_strokes_of_a_painting_render_from_their_strokes(tmp_path):
    """cairosvg took 155 s and 688 MB; as strokes, a few seconds within 2 GB."""
    painting, text = painting_svg(np.tile([1, 2, 4, 5], 50_000), spread=2.0)
    (tmp_path / "many.svg").write_text(text)
    (tmp_path / "many.json").write_text(painting_to_json(painting))
    results = run_limited([["render", str(tmp_path / "many.svg"), "-o",
                            str(tmp_path / "svg.png")],
                           ["render", str(tmp_path / "many.json"), "-o",
                            str(tmp_path / "json.png")]], tmp_path, budget=60)
    assert [r["code"] for r in results] == [0, 0], results
    drawn = cv2.imread(str(tmp_path / "svg.png")).astype(float)
    assert np.abs(drawn - cv2.imread(str(tmp_path / "json.png"))).mean() < 0.5


def test_an_svg_that_is_no_painting_is_drawn_within_cairosvgs_budget(tmp_path):
    few = HEAD + GROUP + '<path stroke="#ff0000" d="M10 10L500 500"/>\n' * 10 + "</g>\n</svg>\n"
    many = (HEAD + GROUP + '<path stroke="#ff0000" d="M1 1L2 2"/>\n' * (MAX_DRAWN_ELEMENTS + 1)
            + "</g>\n</svg>\n")
    (tmp_path / "few.svg").write_text(few)
    (tmp_path / "many.svg").write_text(many)
    results = run_limited([["render", str(tmp_path / name), "-o", str(tmp_path / out)]
                           for name, out in (("few.svg", "few.png"), ("many.svg", "many.png"))],
                          tmp_path, budget=20)
    assert results[0]["code"] == 0, results[0]
    image = cv2.imread(str(tmp_path / "few.png"))
    assert tuple(image[256, 256]) == (0, 0, 255) and tuple(image[5, 500]) == (255, 255, 255)
    assert_one_line_error(results[1], 1, f"{MAX_DRAWN_ELEMENTS + 3:,} elements",
                          "render its stroke data")


def test_a_paintings_svg_reads_back_as_its_strokes_and_draws_as_its_stroke_data(tmp_path):
    painting = pv.paint(small_photo("astronaut", 160), "impressionist", seed=3)
    svg, data = tmp_path / "a.svg", tmp_path / "a.json"
    svg.write_text(painting.to_svg(width="60mm", height="60mm"))
    data.write_text(painting_to_json(painting, size=("60mm", "60mm")))
    from painterly_vec.formats.svg_read import read_our_svg

    read, size = painting_from_svg(read_our_svg(svg)[1], "a.svg")
    assert size == ("60mm", "60mm") and read.canvas == painting.canvas
    for layer, back in zip(painting.layers, read.layers, strict=True):
        assert (back.radius, back.opacity, len(back)) == (layer.radius, layer.opacity,
                                                          len(layer))
        assert np.array_equal(back.colors, layer.colors)
        # The same curves: their Bezier points within the SVG's rounding.
        written = packed_beziers(layer.points, layer.offsets)[0]
        assert np.abs(packed_beziers(back.points, back.offsets)[0] - written).max() <= 0.02
    assert np.abs(read.render().astype(float) - painting.render()).mean() < 0.2
    # The command draws it so, without cairosvg (imported, it costs 0.4 s), to the same size.
    code = ("import sys; from painterly_vec.cli import main; "
            f"code = main(['render', {str(svg)!r}, '-o', {str(tmp_path / 'svg.png')!r}, "
            "'--dpi', '150']); print(code, 'cairosvg' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.split() == ["0", "False"], done
    assert main(["render", str(data), "-o", str(tmp_path / "json.png"), "--dpi", "150"]) == 0
    from_svg = cv2.imread(str(tmp_path / "svg.png")).astype(float)
    from_data = cv2.imread(str(tmp_path / "json.png")).astype(float)
    assert from_svg.shape == from_data.shape == (354, 354, 3)
    assert np.abs(from_svg - from_data).mean() < 0.2


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forked drawing")
def test_render_takes_sigterm_at_once_while_the_core_draws_long_strokes(tmp_path):
    """Strokes of 10,001 points that cross the page, drawn at 600 dpi, take the raster
    core seconds a call (about 12 s for the eight): the parent waits on the child that
    draws, so SIGTERM ends it within a second."""
    if not can_fork():
        pytest.skip("this process cannot fork here (one core, or other threads)")
    _, text = painting_svg([MAX_STROKE_POINTS] * 8, spread=400.0)
    (tmp_path / "long.svg").write_text(text)
    run = subprocess.Popen([sys.executable, "-m", "painterly_vec.cli.main", "render",
                            str(tmp_path / "long.svg"), "-o", str(tmp_path / "a.png"),
                            "--dpi", "600"],
                           stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(4)  # started, read, drawing (about 8 s more)
        assert run.poll() is None, run.stderr.read()
        run.send_signal(signal.SIGTERM)
        with within(1):
            run.wait()
        assert run.returncode == 130, run.stderr.read()
        assert "interrupted" in run.stderr.read()
        assert os.listdir(tmp_path) == ["long.svg"]
    finally:
        run.kill()
        run.wait()


def test_a_paintings_svg_of_a_size_no_page_takes_is_refused_in_one_line(tmp_path):
    _, text = painting_svg([4] * 10)
    (tmp_path / "tiny.svg").write_text(text.replace('width="512" height="512"',
                                                    'width="0.0001in" height="0.0001in"'))
    [result] = run_limited([["render", str(tmp_path / "tiny.svg"), "-o",
                             str(tmp_path / "a.png")]], tmp_path)
    assert_one_line_error(result, 1, "has no usable size ('0.0001in' x '0.0001in')")


def test_a_paintings_svg_with_brushes_of_no_width_renders_as_nothing_drawn(tmp_path):
    photo = tmp_path / "p.png"
    cv2.imwrite(str(photo), small_photo("chelsea", 48)[..., ::-1])
    svg = tmp_path / "p.svg"
    assert main(["paint", str(photo), "-o", str(svg), "-q"]) == 0
    text = svg.read_text(encoding="utf-8")
    bare = tmp_path / "bare.svg"
    bare.write_text(re.sub(r'stroke-width="[^"]*"', 'stroke-width="0"', text), encoding="utf-8")
    result = run_limited([["render", str(bare), "-o", str(tmp_path / "bare.png")]], tmp_path)[0]
    assert result["code"] == 0 and "Traceback" not in result["stderr"], result
    drawn = cv2.imread(str(tmp_path / "bare.png"))
    assert drawn is not None and len(np.unique(drawn.reshape(-1, 3), axis=0)) <= 2
