"""A painting's strokes bounded before it is painted (``max_strokes``): a layer makes at most a
stroke a cell of its grid, so pixels, radii and grid give the bound; every front end that
paints (paint, batch, the library, the studio) refuses a painting over it in one line."""

from __future__ import annotations

import json
import urllib.request

import cv2
import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.algorithm.planner import stroke_bound
from painterly_vec.base.limits import DEFAULT_MAX_STROKES
from painterly_vec.errors import OptionError
from painterly_vec.style import builtin_style_names, load_style

from .limited import assert_one_line_error, run_limited


def test_no_painting_makes_more_strokes_than_its_bound():
    image = np.random.default_rng(1).integers(0, 256, (40, 56, 3), dtype=np.uint8)
    for name in builtin_style_names():
        style = load_style(name).with_overrides({"threshold": 0})
        bound = stroke_bound((40, 56), style.radii, style.grid, style.cell_test, 10**9)
        painting = pv.paint(image, style, work_size=None)
        assert 0 < painting.stroke_count <= bound, name


def test_every_built_in_style_is_within_the_default_at_the_default_working_size():
    for name in builtin_style_names():
        style = load_style(name)
        stroke_bound((1000, 1000), style.radii, style.grid, style.cell_test,
                     DEFAULT_MAX_STROKES)


def test_the_library_refuses_before_painting():
    image = np.zeros((512, 512, 3), np.uint8)
    painted = []
    with pytest.raises(OptionError, match=r"may make 262,144 strokes .* limit of 100,000"):
        pv.paint(image, load_style("impressionist").with_overrides({"radii": [0.25]}),
                 max_strokes=100_000, on_layer=lambda *layer: painted.append(layer))
    assert not painted
    settings = pv.PaintSettings(load_style("impressionist").with_overrides({"radii": [0.25]}),
                                max_strokes=100_000)
    with pytest.raises(OptionError, match="max_strokes = 262144 allows it"):
        settings.paint(image)
    with pytest.raises(OptionError, match="max_strokes = 0 must be a whole number"):
        pv.PaintSettings(max_strokes=0)


def test_many_brushes_are_named_by_their_range_in_the_refusal():
    radii = [8 - i / 32 for i in range(225)]
    with pytest.raises(OptionError) as refused:
        stroke_bound((512, 512), radii, 1.0, "author", 2_000_000)
    assert "brushes of radius 8 to 1 (225 brushes) may make" in str(refused.value)
    assert len(str(refused.value)) < 300


def test_paint_and_batch_refuse_in_one_line_before_painting(tmp_path):
    """The issue's case made 262,144 strokes at 1.25 GB; over a bound given, it is refused in
    a moment, in a child under 2 GB."""
    photo = tmp_path / "in" / "p.png"
    photo.parent.mkdir()
    cv2.imwrite(str(photo), np.random.default_rng(0).integers(0, 256, (512, 512, 3),
                                                              dtype=np.uint8))
    heavy = ["--set", "radii=[0.25]", "--set", "threshold=0", "--max-strokes", "200000"]
    results = run_limited([
        ["paint", "--example", "astronaut", *heavy, "-o", str(tmp_path / "a.svg"), "--json",
         str(tmp_path / "a.json")],
        ["batch", str(photo.parent), "-o", str(tmp_path / "out"), *heavy],
        ["paint", str(photo), "--max-strokes", "0", "-o", str(tmp_path / "a.svg")],
        ["paint", str(photo), "--max-strokes", "86402", "-o", str(tmp_path / "b.svg"), "-q"],
    ], tmp_path, budget=30)
    assert_one_line_error(results[0], 2, "may make 262,144 strokes", "limit of 200,000",
                          "--max-strokes 262144 allows it", "working size")
    assert results[1]["code"] != 0 and "may make 262,144 strokes" in results[1]["stderr"]
    assert "Traceback" not in results[1]["stderr"]
    assert_one_line_error(results[2], 2, "--max-strokes", "at least 1")
    assert results[3]["code"] == 0, results[3]  # the bound itself is allowed
    assert not (tmp_path / "a.svg").exists() and not (tmp_path / "a.json").exists()
    assert (tmp_path / "b.svg").is_file()


def test_the_studio_page_hears_of_the_bound_as_an_error():
    pytest.importorskip("uvicorn")
    from .studio_harness import studio_server

    photo = cv2.imencode(".png", np.random.default_rng(0).integers(
        0, 256, (1500, 1500, 3), dtype=np.uint8))[1].tobytes()
    with studio_server() as (url, process):
        with urllib.request.urlopen(urllib.request.Request(url + "api/photo?name=big.png",
                                                           data=photo), timeout=60) as answer:
            held = json.loads(answer.read())
        settings = json.dumps({"photo": held["id"], "style": {"radii": [0.25]}, "seed": 0,
                               "work_size": "full"}).encode()
        with urllib.request.urlopen(urllib.request.Request(url + "api/paint", data=settings),
                                    timeout=60) as response:
            events = [json.loads(line) for line in response.read().splitlines()]
    assert [event["type"] for event in events][-1] == "error", events
    assert not any(event["type"] == "layer" for event in events)
    assert "may make 2,250,000 strokes" in events[-1]["message"], events[-1]
    assert "Traceback" not in process.rest


def test_a_video_frame_is_held_to_the_bound_of_its_settings():
    from painterly_vec.video.painter import VideoPainter

    settings = pv.PaintSettings("impressionist", max_strokes=1000)
    painter = VideoPainter.from_settings(settings)
    with pytest.raises(OptionError, match=r"64 x 48 pixels .* may make 1,0\d\d strokes"):
        painter.step(np.zeros((48, 64, 3), np.uint8))
    assert VideoPainter.from_settings(pv.PaintSettings("impressionist")).step(
        np.zeros((48, 64, 3), np.uint8)).painting.stroke_count > 0


@pytest.mark.slow
def test_the_text_of_many_strokes_is_made_without_copies_of_it_or_a_list_a_point():
    """A point as Python lists and floats took about 200 bytes while stroke data was written
    (5.8 times its text), and the SVG's text was copied three times over."""
    import tracemalloc

    from painterly_vec.formats.strokes_json import painting_to_json

    image = np.random.default_rng(2).integers(0, 256, (160, 160, 3), dtype=np.uint8)
    style = load_style("impressionist").with_overrides({"radii": [0.25], "threshold": 0})
    painting = pv.paint(image, style)
    assert painting.stroke_count > 20_000
    # Before: 5.7 and 3.0 times the text (the SVG's over a few layers: each block of 8,192
    # strokes is formatted in about 40 MB of arrays, whatever the painting's size).
    layered = pv.Painting(painting.width, painting.height, painting.canvas,
                          painting.layers * 6)
    for write, most in ((pv.Painting.to_svg, 2.5), (painting_to_json, 3.5)):
        tracemalloc.start()
        try:
            text = write(layered)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert peak < most * len(text), (write, peak / len(text))
