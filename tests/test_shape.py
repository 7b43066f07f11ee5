"""What a stroke's shape is: one point a disc, two or more a curve, and the style's choice."""

from __future__ import annotations

import json

import numpy as np
import pytest

from painterly_vec.errors import StyleError
from painterly_vec.plot.passes import fill_passes, fill_point_count
from painterly_vec.plot.paths import layer_paths
from painterly_vec.strokes.model import Layer
from painterly_vec.strokes.raster import CairoCanvas
from painterly_vec.strokes.shape import (
    STROKE_SHAPES,
    StrokeShape,
    disc_mask,
    disc_offsets,
    is_disc,
    segment_count,
    segment_counts,
)
from painterly_vec.strokes.svg import layer_markup, layer_text
from painterly_vec.style import Style, parse_style, style_fields, style_values


def test_one_point_is_a_disc_and_two_are_a_curve():
    assert is_disc(1) and not is_disc(2) and not is_disc(5)
    assert disc_mask([1, 2, 1, 4]).tolist() == [True, False, True, False]
    assert disc_mask(np.diff([0, 1, 3, 4])).tolist() == [True, False, True]
    assert disc_offsets(3).tolist() == [0, 1, 2, 3]


def test_segment_counts():
    lengths = [1, 2, 3, 4, 5, 17]
    assert [segment_count(n) for n in lengths] == [0, 1, 1, 1, 2, 14]
    assert segment_counts(lengths).tolist() == [0, 1, 1, 1, 2, 14]
    assert segment_counts(np.zeros(0, np.int64)).tolist() == []


# A disc, a two-point stroke (a line, raised to one cubic) and a five-point curve.
LAYER = Layer(radius=3.0, opacity=1.0,
              points=[[10.0, 10.0], [20.0, 10.0], [30.0, 20.0], [5.0, 30.0], [15.0, 35.0],
                      [25.0, 30.0], [35.0, 35.0], [40.0, 20.0]],
              offsets=[0, 1, 3, 8], colors=[[255, 0, 0], [0, 128, 0], [0, 0, 255]])


def test_a_disc_is_a_line_0_01_long_and_a_two_point_stroke_a_curve_in_the_svg():
    elements = layer_markup(LAYER, 1)
    assert elements == [
        '<path id="s-1-0" stroke="#ff0000" d="M10 10h0.01"/>',
        '<path id="s-1-1" stroke="#008000" d="M20 10C23.33 13.33 26.67 16.67 30 20"/>',
        '<path id="s-1-2" stroke="#0000ff" d="M5 30C15 35 20 32.5 25 32.5C30 32.5 35 35 40 20"/>']
    assert layer_text(LAYER, 1) == "".join(e + "\n" for e in elements)


def test_a_disc_and_a_curve_are_drawn_with_round_caps():
    canvas = CairoCanvas(48, 48, background=(255, 255, 255))
    canvas.draw_layer(LAYER)
    rgb = canvas.to_rgb()
    assert rgb[10, 10].tolist() == [255, 0, 0]  # the disc's centre
    assert rgb[10, 11].tolist() == [255, 0, 0]  # within its radius of 3
    assert rgb[10, 14].tolist() == [255, 255, 255]  # beyond it
    assert rgb[15, 25].tolist() == [0, 128, 0]  # along the two-point stroke


def test_fill_points_are_counted_as_fill_passes_makes_them():
    paths = layer_paths(LAYER)
    for width in (0.5, 1.0, 2.5, 7.0):
        made = fill_passes(paths, width)
        assert fill_point_count(paths.radii, paths.lengths, width) == len(made.points)
        for i, n in enumerate(paths.lengths.tolist()):
            one = fill_point_count(paths.radii[i : i + 1], [n], width)
            assert one == made.lengths[i]


def test_the_style_reads_its_stroke_shape_once_as_the_typed_choice():
    style = parse_style('stroke = "circle"\n', source="test")
    assert style.stroke is StrokeShape.CIRCLE
    assert Style(stroke="line").stroke is StrokeShape.LINE
    assert Style().stroke is StrokeShape.SPLINE
    assert Style(stroke="line") == Style(stroke=StrokeShape.LINE)
    # The TOML and JSON texts are those of before: plain strings.
    assert 'stroke = "circle"\n' in style.to_toml()
    assert parse_style(style.to_toml(), source="again") == style
    assert type(style_values(style)["stroke"]) is str
    assert json.dumps(style_values(style)["stroke"]) == '"circle"'
    field = next(f for f in style_fields() if f["name"] == "stroke")
    assert field["choices"] == ["spline", "circle", "line"] == list(STROKE_SHAPES)
    assert type(field["default"]) is str
    with pytest.raises(StyleError, match=r"stroke = 'dots' is not one of spline, circle, line"):
        Style(stroke="dots")


def test_the_spacing_of_traced_control_points():
    assert StrokeShape.SPLINE.spacing == 1.0  # the paper's step, R
    assert StrokeShape.LINE.spacing == 4.0  # two ends 2 R either side of the start
    assert StrokeShape.CIRCLE.spacing == 1.0
