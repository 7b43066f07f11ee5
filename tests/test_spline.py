"""The clamped uniform B-spline of a stroke and its exact Bezier form."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import BSpline

from painterly_vec.strokes.model import Layer
from painterly_vec.strokes.shape import segment_count
from painterly_vec.strokes.spline import (
    bezier_matrix,
    clamped_knots,
    layer_beziers,
    packed_beziers,
    sample_beziers,
    to_beziers,
)

SAMPLES = 16


def scipy_samples(points: np.ndarray) -> np.ndarray:
    """The clamped uniform B-spline over ``points``, sampled like :func:`sample_beziers`."""
    knots, degree = clamped_knots(len(points))
    spline = BSpline(knots, points, degree)
    segments = segment_count(len(points))
    u = np.concatenate([np.linspace(0, segments, segments * SAMPLES, endpoint=False),
                        [segments]]) * knots[-1] / segments
    return spline(u)


@pytest.mark.parametrize("n", range(2, 18))
def test_bezier_chain_equals_the_b_spline(n):
    rng = np.random.default_rng(n)
    points = rng.uniform(-100, 400, size=(n, 2))
    bezier = to_beziers(points[None])[0]
    assert len(bezier) == 3 * segment_count(n) + 1
    np.testing.assert_allclose(sample_beziers(bezier[None], SAMPLES)[0], scipy_samples(points),
                               rtol=0, atol=1e-9)


@pytest.mark.parametrize("n", range(2, 18))
def test_knots_are_clamped_and_uniform(n):
    knots, degree = clamped_knots(n)
    assert degree == min(3, n - 1)
    assert len(knots) == n + degree + 1
    assert np.all(knots[: degree + 1] == knots[0])
    assert np.all(knots[-degree - 1 :] == knots[-1])
    steps = np.diff(knots[degree : len(knots) - degree])
    np.testing.assert_allclose(steps, steps[0])


@pytest.mark.parametrize("n", range(2, 18))
def test_endpoints_are_interpolated(n):
    points = np.random.default_rng(100 + n).uniform(0, 50, size=(3, n, 2))
    beziers = to_beziers(points)
    np.testing.assert_allclose(beziers[:, 0], points[:, 0], atol=1e-12)
    np.testing.assert_allclose(beziers[:, -1], points[:, -1], atol=1e-12)


def test_segments_join_continuously_with_matching_tangents():
    points = np.random.default_rng(7).uniform(0, 50, size=(9, 2))
    bezier = to_beziers(points[None])[0]
    for joint in range(3, len(bezier) - 1, 3):
        incoming = bezier[joint] - bezier[joint - 1]
        outgoing = bezier[joint + 1] - bezier[joint]
        np.testing.assert_allclose(incoming, outgoing, atol=1e-9)  # C1 for uniform knots


def test_a_whole_layer_is_converted_at_once_like_one_by_one():
    points = np.random.default_rng(3).uniform(0, 50, size=(5, 6, 2))
    together = to_beziers(points)
    for stroke, bezier in zip(points, together, strict=True):
        np.testing.assert_allclose(to_beziers(stroke[None])[0], bezier, atol=1e-12)


def test_collinear_evenly_spaced_points_give_a_straight_stroke():
    points = np.stack([np.arange(8) * 4.0, np.full(8, 10.0)], axis=1)
    samples = sample_beziers(to_beziers(points[None]), SAMPLES)[0]
    np.testing.assert_allclose(samples[:, 1], 10.0, atol=1e-12)
    assert np.all(np.diff(samples[:, 0]) >= -1e-12)


def test_one_point_is_not_a_spline():
    with pytest.raises(ValueError):
        bezier_matrix(1)
    assert segment_count(1) == 0


def cox_de_boor_matrix(n: int) -> np.ndarray:
    """The conversion matrix the slow way: basis functions at four parameters per segment."""
    knots, degree = clamped_knots(n)
    s = np.array([0.0, 1 / 3, 2 / 3, 1.0])
    bernstein = np.stack([(1 - s) ** 3, 3 * s * (1 - s) ** 2, 3 * s**2 * (1 - s), s**3], axis=1)
    rows = [np.eye(n)[:1]]
    for seg in range(segment_count(n)):
        values = BSpline(knots, np.eye(n), degree)(seg + s)
        rows.append((np.linalg.inv(bernstein) @ values)[1:])
    return np.concatenate(rows)


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6, 7, 8, 9, 13, 40])
def test_the_banded_conversion_equals_the_dense_one(n):
    np.testing.assert_allclose(bezier_matrix(n), cox_de_boor_matrix(n), rtol=0, atol=1e-12)


def test_packed_strokes_of_mixed_lengths_convert_like_one_by_one():
    rng = np.random.default_rng(5)
    lengths = rng.integers(1, 12, size=40)
    offsets = np.concatenate([[0], np.cumsum(lengths)])
    points = rng.uniform(0, 99, size=(offsets[-1], 2))
    out, starts = packed_beziers(points, offsets)
    for i, n in enumerate(lengths):
        control = points[offsets[i] : offsets[i + 1]]
        expected = control if n == 1 else to_beziers(control[None])[0]
        np.testing.assert_allclose(out[starts[i] : starts[i + 1]], expected, atol=1e-12)
    layer = Layer(radius=1.0, opacity=1.0, points=points, offsets=offsets,
                  colors=np.zeros((40, 3)))
    for n, (index, beziers) in layer_beziers(layer, 5, 30).items():
        assert np.all(lengths[5:30][index] == n)
        np.testing.assert_allclose(beziers[0], out[starts[5 + index[0]] : starts[6 + index[0]]])
