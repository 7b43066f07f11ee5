"""Colour jitter: per-stroke offsets of at most j / 2 of each component's range."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.algorithm.jitter import jitter_colors
from painterly_vec.style import Style

COLOURS = np.random.default_rng(0).integers(40, 216, size=(500, 3)).astype(np.float32)
U = np.random.default_rng(1).uniform(size=(500, 6))


def hsv(rgb: np.ndarray) -> np.ndarray:
    return cv2.cvtColor((np.asarray(rgb, np.float32) / 255.0)[None], cv2.COLOR_RGB2HSV)[0]


def test_no_jitter_keeps_the_colours():
    np.testing.assert_array_equal(jitter_colors(COLOURS, Style(), U), COLOURS)


@pytest.mark.parametrize("j", [0.1, 0.3])
def test_rgb_jitter_moves_each_channel_by_at_most_half_j_of_255(j):
    style = Style(jitter_r=j, jitter_g=j, jitter_b=j)
    change = jitter_colors(COLOURS, style, U).astype(float) - COLOURS
    assert np.abs(change).max() <= j / 2 * 255 + 0.5
    assert np.abs(change).max() > 0.8 * j / 2 * 255  # the whole range is used
    np.testing.assert_allclose(change, np.rint(COLOURS + 255 * j * (U[:, 3:] - 0.5)) - COLOURS,
                               atol=1)


def test_value_jitter_changes_value_only():
    before, after = hsv(COLOURS), hsv(jitter_colors(COLOURS, Style(jitter_v=0.4), U))
    assert np.abs(after[:, 2] - before[:, 2]).max() <= 0.2 + 2 / 255
    assert np.abs(after[:, 2] - before[:, 2]).max() > 0.15
    grey = before[:, 1] > 0.2  # hue is defined and survives 8-bit rounding
    hue_change = np.abs((after[grey, 0] - before[grey, 0] + 180) % 360 - 180)
    assert np.median(hue_change) < 3


def test_hue_jitter_wraps_round_the_wheel():
    style = Style(jitter_h=1.0)
    before, after = hsv(COLOURS), hsv(jitter_colors(COLOURS, style, U))
    vivid = before[:, 1] > 0.3
    hue_change = (after[vivid, 0] - before[vivid, 0] + 180) % 360 - 180
    expected = (360 * (U[vivid, 0] - 0.5) + 180) % 360 - 180
    assert np.median(np.abs(hue_change - expected)) < 3


def test_jitter_results_are_clamped():
    extremes = np.array([[0, 0, 0], [255, 255, 255]], dtype=np.float32)
    jittered = jitter_colors(extremes, Style(jitter_r=1, jitter_v=1),
                             np.array([[0.5, 0.5, 0.0, 0.0, 0.5, 0.5], [0.5, 0.5, 1.0, 1.0, 0.5,
                                                                        0.5]]))
    assert jittered.dtype == np.uint8
    np.testing.assert_array_equal(jittered, extremes)


@pytest.mark.parametrize("style", [Style(jitter_v=0.5), Style(jitter_h=0.3),
                                   Style(jitter_r=0.3)])
def test_no_strokes_to_jitter(style):
    empty = np.zeros((0, 3), dtype=np.float32)
    assert jitter_colors(empty, style, np.zeros((0, 6))).shape == (0, 3)


@pytest.mark.parametrize("name", ["expressionist", "pointillist", "colorist-wash"])
def test_jittered_style_with_empty_later_layers_paints(astronaut, name):
    style = pv.load_style(name).with_overrides({"threshold": 1e6})
    painting = pv.paint(astronaut[:48, :48], style)
    assert len(painting.layers[0]) > 0
    assert all(len(layer) == 0 for layer in painting.layers[1:])
    assert painting.to_svg().count("<g ") == 1 + len(painting.layers)
