"""Golden outputs: stored bytes of the SVG, plot SVG and stroke data, compared byte for byte.

A change of any byte fails here, with a diff of the first lines that differ. When a change is
meant, rewrite the files with ``pytest --update-golden`` and say why in the commit.
"""

from __future__ import annotations

import difflib
from pathlib import Path

import numpy as np
import pytest
import skimage.data

import painterly_vec as pv
from painterly_vec.formats.strokes_json import painting_to_json
from painterly_vec.style import builtin_style_names

from .exporting import export_svg, make_export

GOLDEN = Path(__file__).parent / "data" / "golden"


def crop() -> np.ndarray:
    """32 x 24 pixels of the astronaut's face and suit: colours, edges and flat parts."""
    return np.ascontiguousarray(skimage.data.astronaut()[100:124, 180:212])


def check_golden(name: str, text: str, update: bool) -> None:
    path = GOLDEN / name
    if update:
        path.write_bytes(text.encode("utf-8"))
        return
    if not path.exists():
        pytest.fail(f"no golden file {name}: run pytest --update-golden")
    stored = path.read_bytes().decode("utf-8")
    if stored != text:
        diff = difflib.unified_diff(stored.splitlines(), text.splitlines(), "golden", "now",
                                    lineterm="", n=1)
        pytest.fail(f"{name} differs from its golden file:\n" + "\n".join(list(diff)[:40]))


@pytest.fixture(scope="module")
def update(request) -> bool:
    return request.config.getoption("--update-golden")


@pytest.mark.parametrize("style", builtin_style_names())
def test_svg_of_every_style(style, update):
    painting = pv.paint(crop(), style, seed=3)
    check_golden(f"{style}.svg", painting.to_svg(), update)


def test_svg_of_the_papers_text_reading(update):
    # The paper read as its text says: sigma = f_sigma R, the mean of g x g cells against T,
    # unit normals in the curvature filter, the stop test before each step, a white canvas.
    style = pv.load_style("expressionist").with_overrides(
        {"blur_kernel": "text", "cell_test": "text", "curve_filter": "text", "stop_test": "text",
         "canvas": "#ffffff"})
    check_golden("expressionist-text.svg", pv.paint(crop(), style, seed=3).to_svg(), update)


def test_plot_svg_with_pens_order_and_fill(update):
    painting = pv.paint(crop(), "impressionist", seed=3)
    export = make_export(painting.width, painting.height, size="40mm", pens="3",
                         plot_order=True, fill_pen="0.8mm", seed=3)
    check_golden("plot.svg", export_svg(export, painting), update)


def test_stroke_data(update):
    painting = pv.paint(crop(), "expressionist", seed=3)
    check_golden("strokes.json", painting_to_json(painting, size=("32mm", "24mm")), update)


def test_a_changed_byte_fails(tmp_path, monkeypatch):
    name = "impressionist.svg"
    stored = (GOLDEN / name).read_text(encoding="utf-8")
    at = stored.index(' d="M') + 5
    changed = stored[:at] + ("1" if stored[at] != "1" else "2") + stored[at + 1:]
    with pytest.raises(pytest.fail.Exception, match="differs from its golden file"):
        check_golden(name, changed, update=False)
    check_golden(name, stored, update=False)  # and the stored text itself passes
