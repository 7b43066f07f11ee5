"""--visible-only for a painting: the strokes later ones hide wholly left out, the picture kept."""

from __future__ import annotations

import json

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.cli import main
from painterly_vec.formats.images import read_image
from painterly_vec.strokes.raster import label_buffer
from painterly_vec.strokes.visible import SUPERSAMPLE, visible_painting

from .conftest import small_photo


@pytest.mark.parametrize("style", ["impressionist", "pointillist"])
@pytest.mark.parametrize("name", ["astronaut", "chelsea", "coffee"])
def test_the_pruned_painting_looks_like_the_whole_one_and_keeps_every_stroke_that_shows(
        name, style):
    whole = pv.paint(small_photo(name, 200), style, seed=0)
    pruned = visible_painting(whole)
    assert pruned.stroke_count < 0.7 * whole.stroke_count  # most end hidden
    difference = np.abs(pruned.render().astype(int) - whole.render().astype(int)).mean()
    assert difference < 0.5, difference
    # Every kept stroke is on top somewhere in the pruned painting's own id buffer.
    labels = label_buffer(pruned.layers, pruned.width, pruned.height, scale=SUPERSAMPLE)
    assert len(np.unique(labels[labels > 0])) == pruned.stroke_count
    # The kept strokes are the whole painting's, in its order.
    for kept, layer in zip(pruned.layers, whole.layers, strict=True):
        position = {int(i): n for n, i in enumerate(layer.ids)}
        order = [position[int(i)] for i in kept.ids]
        assert order == sorted(order)


def test_strokes_under_translucent_ones_are_kept():
    whole = pv.paint(small_photo("chelsea", 160), "expressionist", seed=0)
    assert visible_painting(whole) is whole  # opacity 0.7: every stroke shows through


def test_paint_visible_only_writes_the_pruned_painting_everywhere_and_says_so(small, tmp_path,
                                                                             capsys):
    photo, _ = small
    out = {kind: tmp_path / f"a.{kind}" for kind in ("svg", "json", "pdf", "png")}
    assert main(["paint", str(photo), "-o", str(out["svg"]), "--json", str(out["json"]),
                 "--pdf", str(out["pdf"]), "--png", str(out["png"]), "--visible-only"]) == 0
    err = capsys.readouterr().err
    whole = pv.paint(read_image(photo), "impressionist", seed=0)
    kept = visible_painting(whole)
    assert f"({whole.stroke_count - kept.stroke_count} hidden left out)" in err
    data = json.loads(out["json"].read_text())
    assert sum(len(layer["strokes"]) for layer in data["layers"]) == kept.stroke_count
    assert out["svg"].read_text().count("<path ") == kept.stroke_count
    assert out["pdf"].read_bytes().startswith(b"%PDF")
