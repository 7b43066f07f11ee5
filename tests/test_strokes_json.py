"""Stroke data: the same strokes as the SVG, read back to the same bytes, and edits that show."""

from __future__ import annotations

import json

import numpy as np
import pytest

from painterly_vec.errors import InputError
from painterly_vec.formats.strokes_json import (
    FORMAT,
    painting_from_dict,
    painting_to_json,
    print_size_from_dict,
    read_painting,
    read_strokes,
)
from painterly_vec.strokes.model import Painting


def test_json_holds_the_strokes_the_svg_shows(impressionist):
    data = json.loads(painting_to_json(impressionist))
    assert data["format"] == FORMAT and data["version"] == 1
    assert (data["width"], data["height"]) == (impressionist.width, impressionist.height)
    assert [len(layer["strokes"]) for layer in data["layers"]] == [
        len(layer) for layer in impressionist.layers]
    first = impressionist.layers[0]
    stroke = data["layers"][0]["strokes"][0]
    assert np.array_equal(np.array(stroke["points"]), first.points[: first.offsets[1]])
    assert stroke["color"] == "#{:02x}{:02x}{:02x}".format(*first.colors[0])
    assert data["layers"][0]["radius"] == first.radius


def test_read_back_renders_to_the_same_svg_bytes(impressionist, tmp_path):
    path = tmp_path / "strokes.json"
    path.write_text(painting_to_json(impressionist))
    again = read_painting(path)
    assert again.to_svg() == impressionist.to_svg()
    assert np.array_equal(again.render(), impressionist.render())


def test_the_printed_size_is_kept_with_the_strokes(impressionist, tmp_path):
    path = tmp_path / "strokes.json"
    path.write_text(painting_to_json(impressionist, size=("200mm", "150mm")))
    assert json.loads(path.read_text())["print"] == {"width": "200mm", "height": "150mm"}
    assert read_strokes(path)[1] == ("200mm", "150mm")
    path.write_text(painting_to_json(impressionist))
    assert read_strokes(path)[1] is None


def test_an_edit_in_the_data_shows_in_the_render(impressionist):
    data = json.loads(painting_to_json(impressionist))
    for layer in data["layers"]:
        for stroke in layer["strokes"]:
            stroke["color"] = "#ff0000"
    red = painting_from_dict(data).render()
    assert (red.reshape(-1, 3) == [255, 0, 0]).all(axis=1).mean() > 0.99


@pytest.mark.parametrize(("change", "message"), [
    ({"format": "something-else"}, "not a painterly-vec stroke file"),
    ({"version": 9}, "version 9"),
    ({"width": 0}, "width"),
    ({"canvas": "white"}, "canvas"),
    ({"layers": {}}, "layers must be a list"),
    ({"print": {"width": "10 furlongs", "height": "2mm"}}, "print width"),
    ({"print": "A4"}, "print must be an object"),
])
def test_data_that_is_not_ours_is_refused(impressionist, change, message):
    data = json.loads(painting_to_json(impressionist)) | change
    with pytest.raises(InputError, match=message):
        painting_from_dict(data)
        print_size_from_dict(data)


def test_bad_strokes_are_named(impressionist):
    data = json.loads(painting_to_json(impressionist))
    data["layers"][1]["strokes"][3]["points"] = [[1, 2, 3]]
    with pytest.raises(InputError, match="layer 2 stroke 3: points"):
        painting_from_dict(data)
    data = json.loads(painting_to_json(impressionist))
    data["layers"][0]["strokes"][0]["color"] = "#12345"
    with pytest.raises(InputError, match="layer 1 stroke 0: colour"):
        painting_from_dict(data)


@pytest.mark.parametrize("points, colour", [
    (lambda points: [[p] for p in points], "#102030"),  # every point wrapped once more
    (lambda points: [[10**400, 1]], "#102030"),
    (lambda points: points, "102030"),  # a colour without its #
])
def test_every_stroke_of_a_layer_is_checked(impressionist, points, colour):
    data = json.loads(painting_to_json(impressionist))
    for stroke in data["layers"][0]["strokes"]:
        stroke["points"] = points(stroke["points"])
        stroke["color"] = colour
    with pytest.raises(InputError, match="layer 1 stroke 0"):
        painting_from_dict(data)


def test_a_file_that_is_not_json_is_refused(tmp_path):
    path = tmp_path / "x.json"
    path.write_text("<svg/>")
    with pytest.raises(InputError, match="is not JSON"):
        read_painting(path)


def test_stroke_data_is_parsed_without_the_cyclic_collector(tmp_path, monkeypatch):
    """Each collection walks every list decoded so far: with it, a million points took 13 s
    to parse and ten million did not finish."""
    import gc
    import json

    import painterly_vec.formats.strokes_json as strokes_json

    seen = []
    loads = json.loads

    def watched(text):
        seen.append(gc.isenabled())
        return loads(text)

    monkeypatch.setattr(strokes_json.json, "loads", watched)
    path = tmp_path / "p.json"
    path.write_text(strokes_json.painting_to_json(Painting(4, 4, (255, 255, 255), ())))
    assert gc.isenabled()
    strokes_json.read_painting(path)
    assert seen == [False] and gc.isenabled()
