"""The same look at any photo size (a working size) and a stroke budget."""

from __future__ import annotations

import re

import cv2
import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.algorithm.budget import paint_to_budget
from painterly_vec.algorithm.quality import coverage
from painterly_vec.algorithm.worksize import work_shape
from painterly_vec.cli import main
from painterly_vec.errors import OptionError

from .conftest import small_photo


@pytest.fixture(scope="module")
def large() -> np.ndarray:
    """A 240 x 160 photo: 'large' against a working size of 96."""
    return small_photo("coffee", 240)


def test_a_photo_larger_than_the_work_size_paints_as_scaled_to_it(large):
    painting = pv.paint(large, "impressionist", seed=2, work_size=96)
    small = cv2.resize(large, (96, 64), interpolation=cv2.INTER_AREA)
    expected = pv.paint(small, "impressionist", seed=2, work_size=None)
    assert (painting.width, painting.height) == (240, 160)  # the photo's own size and view box
    assert 'viewBox="0 0 240 160"' in painting.to_svg()
    for ours, theirs in zip(painting.layers, expected.layers, strict=True):
        assert ours.radius == pytest.approx(theirs.radius * 2.5)
        np.testing.assert_allclose(ours.points, theirs.points * 2.5)
        np.testing.assert_array_equal(ours.colors, theirs.colors)
    first = pv.Painting(painting.width, painting.height, painting.canvas, painting.layers[:1])
    assert coverage(first) == 1.0


def test_photos_up_to_the_work_size_and_full_paint_every_pixel(large):
    at_size = pv.paint(large, "impressionist", seed=2, work_size=240)
    full = pv.paint(large, "impressionist", seed=2, work_size=None)
    assert at_size.to_svg() == full.to_svg()
    coarser = pv.paint(large, "impressionist", seed=2, work_size=120)
    assert coarser.stroke_count < 0.5 * full.stroke_count


@pytest.mark.parametrize("bad", [0, 15, 2.5, True, "1000"])
def test_a_work_size_out_of_range_is_refused(bad):
    with pytest.raises(OptionError, match="work_size"):
        work_shape(100, 100, bad)


@pytest.mark.parametrize("budget", [300, 1500])
def test_a_stroke_budget_is_met_within_ten_percent_and_repeats(large, budget):
    painting, chosen = paint_to_budget(large, "impressionist", budget, seed=1)
    assert abs(painting.stroke_count / budget - 1) <= 0.1
    assert chosen.strokes == painting.stroke_count
    again, _ = paint_to_budget(large, "impressionist", budget, seed=1)
    assert again.to_svg() == painting.to_svg()
    assert (painting.width, painting.height) == (240, 160)


def test_a_budget_below_the_first_layer_shrinks_the_working_size(large):
    # The first layer alone paints 31 x 21 cells of 8 px at full size: 651 strokes.
    painting, chosen = paint_to_budget(large, "impressionist", 200, seed=1)
    assert chosen.work_size < 240
    assert abs(painting.stroke_count / 200 - 1) <= 0.1


def test_cli_says_when_a_photo_was_painted_at_a_working_size(capsys, tmp_path, large):
    photo = tmp_path / "photo.png"
    cv2.imwrite(str(photo), large[..., ::-1])
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--work-size", "96"]) == 0
    err = capsys.readouterr().err
    assert "painted at a working size of 96 x 64" in err
    assert main(["paint", str(photo), "-o", str(tmp_path / "b.svg"), "--work-size", "full",
                 "--strokes", "1600"]) == 0
    err = capsys.readouterr().err
    count = int(re.search(r"= (\d+) strokes \(budget: threshold [\d.]+\)", err).group(1))
    assert abs(count / 1600 - 1) <= 0.1
    assert "working size" not in err
    assert main(["paint", str(photo), "-o", str(tmp_path / "c.svg"), "--work-size", "9"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--work-size" in err and "at least 16" in err
