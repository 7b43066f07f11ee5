"""One paint settings value: parsed once, checked when made, painting as paint() does."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.batch.tasks import BatchSettings
from painterly_vec.errors import OptionError
from painterly_vec.studio.jobs import Settings
from painterly_vec.video.job import VideoSettings


def test_it_paints_as_paint_does(astronaut):
    settings = pv.PaintSettings.parse("expressionist", ("threshold=60",), seed="3",
                                      work_size=64)
    assert settings.style == pv.load_style("expressionist").with_overrides({"threshold": 60})
    painting, budget = settings.paint(astronaut)
    expected = pv.paint(astronaut, settings.style, seed=3, work_size=64)
    assert budget is None and painting.to_svg() == expected.to_svg()


def test_a_stroke_budget_paints_about_that_many_and_reports_each_kept_layer(astronaut):
    reported = []
    settings = pv.PaintSettings(pv.load_style("impressionist"), strokes=400)
    painting, budget = settings.paint(astronaut, on_layer=lambda n, layer, _: reported.append(n))
    assert budget is not None and abs(painting.stroke_count - 400) <= 40
    assert reported == list(range(1, len(painting.layers) + 1))


@pytest.mark.parametrize(("values", "words"), [
    ({"seed": "3"}, "seed = '3' must be a whole number"),
    ({"seed": True}, "seed = True must be a whole number"),
    ({"seed": -1}, r"seed = -1 must be a whole number in 0 \.\. 2\^64 - 1"),
    ({"seed": 2**64}, "seed = 18446744073709551616 must be a whole number in 0"),
    ({"style": 3}, "style = 3 must be a style's name, its TOML file or a Style"),
    ({"work_size": 4}, "work_size = 4 must be a whole number of pixels of at least 16"),
    ({"strokes": 0}, "strokes = 0 must be a whole number of at least 1"),
    ({"emphasis": 3}, "emphasis = 3 must be auto or a map's file"),
    ({"emphasis": " "}, "emphasis = ' ' must be auto or a map's file"),
])
def test_a_bad_value_is_refused_when_made_naming_its_setting(values, words):
    with pytest.raises(OptionError, match=words) as caught:
        pv.PaintSettings(**values)
    assert caught.value.options == (next(iter(values)),)


def test_a_style_given_by_name_is_loaded_and_parse_names_what_it_refuses():
    assert pv.PaintSettings("pointillist") == pv.PaintSettings(pv.load_style("pointillist"))
    assert pv.PaintSettings.parse("pointillist", "radii=4").style.radii == (4.0,)
    with pytest.raises(pv.StyleError, match="unknown style 'expresionist'"):
        pv.PaintSettings("expresionist")
    with pytest.raises(OptionError, match=r"^seed = '-1' must be a whole number in 0") as caught:
        pv.PaintSettings.parse(seed="-1")
    assert caught.value.options == ("seed",)


def test_a_map_named_as_text_is_a_path_and_auto_stays_auto():
    assert pv.PaintSettings(emphasis="map.png").emphasis == Path("map.png")
    assert pv.PaintSettings(emphasis="auto").emphasis == "auto"
    assert pv.PaintSettings() == pv.PaintSettings(pv.Style(), 0)  # a value: equal, hashable
    assert hash(pv.PaintSettings()) == hash(pv.PaintSettings())


def test_batch_video_and_studio_settings_hold_one(astronaut):
    settings = pv.PaintSettings(pv.load_style("pointillist"), seed=5)
    assert BatchSettings(settings).paint is settings
    assert VideoSettings(settings).paint is settings
    page = Settings.from_json({"photo": "p", "style": {"threshold": 60}, "seed": "5",
                               "work_size": "full", "emphasis": "auto"})
    assert page.paint == pv.PaintSettings(pv.Style().with_overrides({"threshold": 60}), 5,
                                          None, "auto")
    with pytest.raises(OptionError, match="must be None or 'auto'"):
        BatchSettings(pv.PaintSettings(emphasis="maps/"))
    assert np.array_equal(BatchSettings(settings).paint.paint(astronaut[:32, :32])[0].render(),
                          pv.paint(astronaut[:32, :32], "pointillist", seed=5).render())


@pytest.mark.parametrize("field", ["seed", "work_size"])
def test_the_pages_long_value_is_told_in_one_short_line(field):
    with pytest.raises(OptionError) as error:
        Settings.from_json({"style": {}, field: "9" * 300_000 + "x"})
    message = str(error.value)
    assert message.startswith(f"{field}: '999") and len(message) < 200 and "\n" not in message
