"""The value types: strokes kept as geometry, packed per layer."""

from __future__ import annotations

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.formats.images import as_rgb8


def strokes() -> list[pv.Stroke]:
    return [pv.Stroke(points=np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 5.0]]), color=(10, 20, 30),
                      radius=4.0, opacity=0.5),
            pv.Stroke(points=np.array([[7.0, 8.0]]), color=(200, 100, 0), radius=4.0,
                      opacity=0.5)]


def test_layer_from_strokes_gives_them_back():
    layer = pv.Layer.from_strokes(strokes())
    assert len(layer) == 2 and layer.radius == 4.0 and layer.opacity == 0.5
    np.testing.assert_array_equal(layer.lengths, [3, 1])
    for given, back in zip(strokes(), layer.strokes, strict=True):
        np.testing.assert_array_equal(back.points, given.points)
        assert back.color == given.color and back.radius == given.radius


def test_layer_arrays_are_read_only():
    layer = pv.Layer.from_strokes(strokes())
    with pytest.raises(ValueError):
        layer.points[0, 0] = 99.0


@pytest.mark.parametrize(("offsets", "colors"), [([0, 2], [[0, 0, 0]]), ([0, 4, 4],
                                                 [[0, 0, 0]] * 2), ([1, 4], [[0, 0, 0]])])
def test_inconsistent_layer_arrays_are_refused(offsets, colors):
    with pytest.raises(ValueError):
        pv.Layer(radius=2.0, opacity=1.0, points=np.zeros((4, 2)), offsets=offsets,
                 colors=colors)


def test_empty_layer_needs_radius_and_opacity():
    with pytest.raises(ValueError):
        pv.Layer.from_strokes([])
    assert len(pv.Layer.from_strokes([], radius=2.0, opacity=1.0)) == 0


def test_painting_counts_its_strokes(impressionist):
    assert impressionist.stroke_count == sum(len(layer.strokes) for layer in impressionist.layers)
    assert impressionist.stroke_count > 0


@pytest.mark.parametrize(("image", "expected"), [
    (np.full((3, 4), 7, np.uint8), np.full((3, 4, 3), 7)),
    (np.full((3, 4, 1), 7, np.uint8), np.full((3, 4, 3), 7)),
    (np.full((3, 4, 3), 0.5, np.float32), np.full((3, 4, 3), 128)),
    (np.full((3, 4, 3), 257 * 9, np.uint16), np.full((3, 4, 3), 9)),
    (np.dstack([np.zeros((3, 4, 3), np.uint8), np.zeros((3, 4), np.uint8)]),
     np.full((3, 4, 3), 255)),  # fully transparent black: white
    (np.dstack([np.zeros((3, 4, 3), np.uint8), np.full((3, 4), 255, np.uint8)]),
     np.zeros((3, 4, 3))),
])
def test_images_are_brought_to_8_bit_rgb(image, expected):
    rgb = as_rgb8(image)
    assert rgb.dtype == np.uint8
    np.testing.assert_array_equal(rgb, expected)


@pytest.mark.parametrize("shape", [(1, 5, 3), (5, 1), (4, 4, 2), (4, 4, 3, 1), (0, 0, 3)])
def test_unusable_image_shapes_are_input_errors(shape):
    with pytest.raises(pv.InputError):
        pv.paint(np.zeros(shape, np.uint8))


def test_take_picks_strokes_by_position_or_mask():
    layer = pv.Layer(radius=1.0, opacity=1.0, points=np.arange(12.0).reshape(6, 2),
                     offsets=[0, 1, 3, 6], colors=np.zeros((3, 3)))
    assert len(layer.take([])) == 0
    assert layer.take([-1]).lengths.tolist() == [3]
    assert layer.take([2, 0]).points.tolist() == [[6, 7], [8, 9], [10, 11], [0, 1]]
    assert layer.take(np.array([True, False, True])).lengths.tolist() == [1, 3]
    assert pv.Layer.concatenate([layer, layer.take([1])]).lengths.tolist() == [1, 2, 3, 2]
