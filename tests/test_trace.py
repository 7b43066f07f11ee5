"""makeSplineStroke and the simpler stroke shapes on synthetic images with known gradients."""

from __future__ import annotations

import numpy as np
import pytest

from painterly_vec.algorithm.reference import LUMINANCE, Reference, luminance_gradient
from painterly_vec.algorithm.trace import trace_lines, trace_splines, trace_strokes
from painterly_vec.style import Style

SIZE = 64


def reference_of(image: np.ndarray) -> Reference:
    """A reference that is the image itself (no blur, not rounded), distances in RGB."""
    image = np.asarray(image, dtype=np.float32)
    return Reference(image=np.clip(np.rint(image), 0, 255).astype(np.uint8),
                     gradient=luminance_gradient(image @ LUMINANCE), features=image,
                     distance="rgb")


def grey(luminance: np.ndarray) -> np.ndarray:
    return np.repeat(np.asarray(luminance, dtype=np.float32)[..., None], 3, axis=2)


def grid(size: int = SIZE) -> tuple[np.ndarray, np.ndarray]:
    y, x = np.mgrid[0:size, 0:size].astype(np.float64)
    return x, y


def unpainted(size: int = SIZE) -> np.ndarray:
    return np.full((size, size), np.inf, dtype=np.float32)


def strokes(points: np.ndarray, offsets: np.ndarray) -> list[np.ndarray]:
    return [points[a:b] for a, b in zip(offsets[:-1], offsets[1:], strict=True)]


def trace_one(reference, start, radius, difference=None, **style):
    style = Style(**{"min_length": 0, "max_length": 16, **style})
    difference = unpainted(reference.shape[0]) if difference is None else difference
    points, offsets = trace_splines(np.array([start], dtype=float), reference, difference,
                                    radius, style)
    return strokes(points, offsets)[0]


def turns(stroke: np.ndarray) -> np.ndarray:
    """The angle (radians) between consecutive steps of a stroke."""
    steps = np.diff(stroke, axis=0)
    angles = np.arctan2(steps[:, 1], steps[:, 0])
    return np.abs(np.angle(np.exp(1j * np.diff(angles))))


X, Y = grid()
RAMP_X = reference_of(grey(2.0 * X))  # isocontours are vertical lines
DIAGONAL = reference_of(grey(1.5 * X + 1.0 * Y))  # isocontours: 1.5 x + y = const
CENTRE = SIZE / 2
RADIAL = reference_of(grey(3.0 * np.hypot(X + 0.5 - CENTRE, Y + 0.5 - CENTRE)))  # circles


@pytest.mark.parametrize("radius", [2.0, 3.0, 4.0])
def test_stroke_follows_a_vertical_isocontour_with_points_r_apart(radius):
    stroke = trace_one(RAMP_X, (20.5, 2.5), radius, max_length=8)
    assert len(stroke) == 9
    np.testing.assert_allclose(stroke[:, 0], 20.5, atol=1e-9)
    np.testing.assert_allclose(np.hypot(*np.diff(stroke, axis=0).T), radius, atol=1e-9)


def test_stroke_is_normal_to_a_diagonal_gradient():
    stroke = trace_one(DIAGONAL, (10.5, 10.5), 3.0, max_length=10)
    gradient = np.array([1.5, 1.0]) / np.hypot(1.5, 1.0)
    assert len(stroke) > 5
    # float32 gradients: each step's direction is good to about 1e-7.
    np.testing.assert_allclose((stroke - stroke[0]) @ gradient, 0.0, atol=1e-5)
    np.testing.assert_allclose(np.hypot(*np.diff(stroke, axis=0).T), 3.0, atol=1e-9)


def test_stroke_on_a_radial_image_goes_round_the_centre():
    stroke = trace_one(RADIAL, (CENTRE + 0.5, 12.5), 2.0, max_length=12)
    assert len(stroke) == 13
    distances = np.hypot(stroke[:, 0] - CENTRE, stroke[:, 1] - CENTRE)
    # Each straight step of R along the tangent moves out to sqrt(r^2 + R^2), no further.
    assert np.all(np.diff(distances) > 0)
    assert distances[-1] < np.sqrt(distances[0] ** 2 + 12 * 2.0**2) + 1.0
    angle = np.unwrap(np.arctan2(stroke[:, 1] - CENTRE, stroke[:, 0] - CENTRE))
    assert np.all(np.diff(angle) * np.sign(angle[-1] - angle[0]) > 0)


def test_max_length_stops_the_stroke():
    for max_length in (0, 1, 5, 12):
        assert len(trace_one(RAMP_X, (20.5, 2.5), 4.0, max_length=max_length)) == max_length + 1


def colour_along_contour() -> Reference:
    """Luminance rises with x; hue changes with y at constant luminance."""
    x, y = grid()
    red = 100 + 2 * x + 0.59 * y
    green = 100 + 2 * x - 0.30 * y
    blue = 100 + 2 * x
    return reference_of(np.stack([red, green, blue], axis=-1))


def test_colour_rule_stops_just_after_min_length_where_canvas_is_closer():
    reference = colour_along_contour()
    assert abs(reference.gradient[1][5:-5, 5:-5]).max() < 1e-3  # no luminance change in y
    canvas_matches = np.zeros((SIZE, SIZE), dtype=np.float32)  # canvas equals the reference
    for min_length in (3, 7):
        stroke = trace_one(reference, (20.5, 2.5), 3.0, canvas_matches, min_length=min_length,
                           stop_test="text")
        assert len(stroke) == min_length + 1
        # The author tests the next point and leaves it out: min_length points in all.
        stroke = trace_one(reference, (20.5, 2.5), 3.0, canvas_matches, min_length=min_length)
        assert len(stroke) == min_length
    # At i = 1 the stroke is at its start, where its colour gap is 0: it cannot stop there.
    assert len(trace_one(reference, (20.5, 2.5), 3.0, canvas_matches, min_length=0,
                         stop_test="text")) == 2
    assert len(trace_one(reference, (20.5, 2.5), 3.0, canvas_matches, min_length=0)) == 1


def test_colour_rule_lets_the_stroke_grow_where_canvas_is_worse():
    reference = colour_along_contour()
    canvas_far = np.full((SIZE, SIZE), 200.0, dtype=np.float32)
    stroke = trace_one(reference, (20.5, 2.5), 3.0, canvas_far, min_length=2, max_length=12)
    assert len(stroke) == 13


def test_colour_rule_compares_against_the_stroke_colour_not_the_previous_point():
    # Colour changes by 2 per pixel along the stroke: after k steps of R = 3 the gap to the
    # stroke colour is 6 k, while the gap to the previous point is always 6.
    x, y = grid()
    reference = reference_of(np.stack([100 + 2 * x + 2 * 0.59 * y, 100 + 2 * x - 2 * 0.30 * y,
                                       100 + 2 * x], axis=-1))
    gap_per_step = 3.0 * np.hypot(2 * 0.59, 2 * 0.30)
    canvas = np.full((SIZE, SIZE), 2.5 * gap_per_step, dtype=np.float32)
    stroke = trace_one(reference, (20.5, 2.5), 3.0, canvas, max_length=12, stop_test="text")
    assert len(stroke) == 4  # stops at the first point whose gap exceeds 2.5 steps' worth
    # The author's test leaves that point out.
    assert len(trace_one(reference, (20.5, 2.5), 3.0, canvas, max_length=12)) == 3


@pytest.mark.parametrize(("slope", "grows"), [(1 / 64, False), (3 / 64, True)])
def test_vanishing_gradient_rule_uses_raw_sobel_scale(slope, grows):
    # The 3 x 3 Sobel of a ramp of slope s is 8 s, so R |grad| = 4 * 8 s is 0.5 or 1.5.
    stroke = trace_one(reference_of(grey(100 + slope * X)), (20.5, 2.5), 4.0)
    assert (len(stroke) > 1) == grows


def test_stroke_stops_where_the_gradient_vanishes():
    # Along column 20 the luminance is constant; its x slope is 2 above row 30 and 0 below.
    flat_below = reference_of(grey(100 + np.where(Y < 30, 2.0, 0.0) * (X - 20)))
    stroke = trace_one(flat_below, (20.5, 2.5), 3.0)
    np.testing.assert_allclose(stroke[:, 0], 20.5)
    assert 1 < len(stroke) < 17
    assert 29 <= stroke[-1, 1] < 30 + 3


@pytest.mark.parametrize("start_y", [SIZE - 10.5, SIZE - 4.5, SIZE - 0.5])
def test_stroke_ends_before_leaving_the_image(start_y):
    stroke = trace_one(RAMP_X, (20.5, start_y), 4.0)  # heads down (+y) along the ramp
    assert np.all((stroke >= 0) & (stroke < SIZE))
    assert stroke[-1, 1] + 4.0 >= SIZE
    assert np.all(np.diff(stroke[:, 1]) > 0)


def test_curvature_filter_smooths_turns_on_a_radial_image():
    start = (CENTRE + 0.5, 8.5)
    sharp = turns(trace_one(RADIAL, start, 2.0, max_length=10, curvature=1.0))
    smooth = turns(trace_one(RADIAL, start, 2.0, max_length=10, curvature=0.25))
    assert len(sharp) == len(smooth) == 9
    assert smooth.mean() < 0.7 * sharp.mean()
    assert smooth[0] < sharp[0]


def test_direction_sign_keeps_going_where_the_gradient_flips():
    # Luminance rises with x above the middle and falls with x below: the gradient reverses,
    # so the raw normal would turn back; the stroke must go straight on instead.
    flipped = reference_of(grey(np.where(Y < CENTRE, 100 + (X - CENTRE), 100 - (X - CENTRE))))
    stroke = trace_one(flipped, (CENTRE + 0.5, 4.5), 3.0)
    steps = np.diff(stroke, axis=0)
    assert stroke[-1, 1] > CENTRE + 6
    assert np.all(np.einsum("ij,ij->i", steps[1:], steps[:-1]) >= 0)


def test_many_strokes_traced_together_equal_each_traced_alone():
    starts = np.array([[10.5, 10.5], [40.5, 20.5], [30.5, 50.5], [5.5, 60.5]])
    style = Style(min_length=2, max_length=10, curvature=0.5)
    difference = np.random.default_rng(1).uniform(0, 40, (SIZE, SIZE)).astype(np.float32)
    together = strokes(*trace_splines(starts, RADIAL, difference, 3.0, style))
    for start, stroke in zip(starts, together, strict=True):
        alone = strokes(*trace_splines(start[None], RADIAL, difference, 3.0, style))[0]
        np.testing.assert_array_equal(alone, stroke)


def test_line_strokes_are_4r_long_centred_and_normal_to_the_gradient():
    starts = np.array([[20.5, 20.5], [40.5, 30.5]])
    points, offsets = trace_lines(starts, DIAGONAL, 3.0)
    gradient = np.array([1.5, 1.0]) / np.hypot(1.5, 1.0)
    for start, line in zip(starts, strokes(points, offsets), strict=True):
        assert len(line) == 2
        np.testing.assert_allclose(np.linalg.norm(line[1] - line[0]), 12.0, atol=1e-9)
        np.testing.assert_allclose(line.mean(axis=0), start, atol=1e-9)
        np.testing.assert_allclose((line[1] - line[0]) @ gradient, 0.0, atol=1e-4)


def test_line_stroke_is_a_dab_where_the_gradient_vanishes():
    points, offsets = trace_lines(np.array([[20.5, 20.5]]), reference_of(grey(np.full(
        (SIZE, SIZE), 80.0))), 3.0)
    np.testing.assert_array_equal(points, [[20.5, 20.5]])


def test_circle_strokes_have_one_point_at_the_start():
    starts = np.array([[3.5, 4.5], [20.5, 30.5], [60.5, 1.5]])
    style = Style(stroke="circle")
    points, offsets = trace_strokes(starts, RADIAL, unpainted(), 4.0, style)
    np.testing.assert_array_equal(np.diff(offsets), 1)
    np.testing.assert_array_equal(points, starts)


def test_a_large_layer_painted_in_chunks_equals_one_pass(monkeypatch):
    import painterly_vec.algorithm.painter as painter

    rng = np.random.default_rng(0)
    style = Style(min_length=2, max_length=10, grid=0.5, jitter_v=0.4)
    difference = rng.uniform(200, 400, (SIZE, SIZE)).astype(np.float32)
    whole = painter.paint_layer(RADIAL, difference, 2.0, style, seed=3, number=1)
    monkeypatch.setattr(painter, "_CHUNK", 500)
    chunked = painter.paint_layer(RADIAL, difference, 2.0, style, seed=3, number=1)
    assert len(whole) > 4 * 500
    for name in ("points", "offsets", "colors", "ids"):
        np.testing.assert_array_equal(getattr(chunked, name), getattr(whole, name))


def test_author_filter_lets_a_strong_edge_steer_past_weak_gradients():
    # A steep x ramp above row 20 (normal: down the column), a faint y ramp below it (normal:
    # sideways). Unit normals (the text) turn the stroke sideways within a few steps; the
    # author's normals at their gradient's length keep the strong edge's heading.
    image = grey(np.where(Y < 20, 100 + 4.0 * X, 100 + 4.0 * 20 + 0.2 * Y))
    reference = reference_of(image)
    paths = {reading: trace_one(reference, (20.5, 4.5), 2.0, max_length=16, curvature=0.25,
                                curve_filter=reading) for reading in ("author", "text")}
    assert len(paths["author"]) == len(paths["text"]) == 17
    below = {reading: path[path[:, 1] > 22] for reading, path in paths.items()}
    sideways = {reading: np.abs(np.diff(p[:, 0])).sum() / np.abs(np.diff(p[:, 1])).sum()
                for reading, p in below.items() if len(p) > 2}
    assert sideways["author"] < 0.5 and sideways["text"] > 1.0  # still down; turned sideways
