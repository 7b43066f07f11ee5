"""Properties of the whole algorithm on real photographs."""

from __future__ import annotations

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.algorithm.quality import coverage, error_to_source
from painterly_vec.style import builtin_style_names

from .conftest import small_photo


@pytest.mark.parametrize("style", ["impressionist", "expressionist", "colorist-wash",
                                   "pointillist", "circles", "short-lines", "soft-edges"])
def test_first_layer_covers_every_pixel(astronaut, style):
    painting = pv.paint(astronaut, style, seed=3)
    first = pv.Painting(painting.width, painting.height, painting.canvas, painting.layers[:1])
    assert coverage(first) == 1.0


def test_error_to_reference_falls_layer_by_layer(astronaut):
    errors = []

    def record(number, layer, reference):
        errors.append(reference)

    painting = pv.paint(astronaut, "impressionist", seed=0, on_layer=record)
    values = [error_to_source(painting.render(layers=i + 1), ref.image)
              for i, ref in enumerate(errors)]
    # Each layer is judged against its own (sharper) reference; the finer brush must close
    # part of the gap that the coarser one left against that same reference.
    for i in range(1, len(errors)):
        before = error_to_source(painting.render(layers=i), errors[i].image)
        assert values[i] < before


def test_huge_threshold_paints_only_the_first_layer(astronaut):
    style = pv.load_style("impressionist").with_overrides({"threshold": 1e5})
    painting = pv.paint(astronaut, style)
    assert len(painting.layers[0]) > 0
    assert all(len(layer) == 0 for layer in painting.layers[1:])


def test_same_seed_same_bytes_other_seed_other_order(astronaut):
    first = pv.paint(astronaut, "colorist-wash", seed=5).to_svg()
    again = pv.paint(astronaut, "colorist-wash", seed=5).to_svg()
    other = pv.paint(astronaut, "colorist-wash", seed=6).to_svg()
    assert first == again
    assert first != other


@pytest.mark.parametrize("style", builtin_style_names())
def test_strokes_stay_inside_the_image_grown_by_the_radius(astronaut, style):
    # Control points stay in the image, so the B-spline (inside their convex hull) drawn with
    # a brush of radius R stays inside the image grown by R.
    painting = pv.paint(astronaut, style)
    for layer in painting.layers:
        x, y = layer.points[:, 0], layer.points[:, 1]
        assert x.min() >= 0 and x.max() <= painting.width
        assert y.min() >= 0 and y.max() <= painting.height


def test_grey_and_rgba_inputs_are_accepted(astronaut):
    grey = astronaut.mean(axis=2).astype(np.uint8)
    rgba = np.dstack([astronaut, np.full(astronaut.shape[:2], 255, np.uint8)])
    assert pv.paint(grey).stroke_count > 0
    assert pv.paint(rgba).to_svg() == pv.paint(astronaut).to_svg()


def stroke_set(layer: pv.Layer) -> set:
    return {(tuple(np.round(s.points, 6).ravel()), s.color) for s in layer.strokes}


def test_other_seed_changes_only_the_order_of_a_layers_strokes(astronaut):
    # All strokes of a layer are planned against the canvas before it, so the order of
    # drawing cannot change the first layer's strokes.
    first = pv.paint(astronaut, "impressionist", seed=1).layers[0]
    second = pv.paint(astronaut, "impressionist", seed=2).layers[0]
    assert stroke_set(first) == stroke_set(second)
    assert not np.array_equal(first.points, second.points)


def test_stroke_colour_is_the_reference_colour_at_its_start(astronaut):
    references = {}

    def keep(number, layer, reference):
        references[number] = reference

    painting = pv.paint(astronaut, "impressionist", on_layer=keep)
    for number, layer in enumerate(painting.layers, start=1):
        image = references[number].image
        starts = layer.points[layer.offsets[:-1]].astype(int)
        expected = np.rint(image[starts[:, 1], starts[:, 0]])
        np.testing.assert_array_equal(layer.colors, expected)


def test_control_points_of_painted_strokes_are_r_apart(impressionist):
    for layer in impressionist.layers:
        for stroke in layer.strokes:
            steps = np.hypot(*np.diff(stroke.points, axis=0).T)
            np.testing.assert_allclose(steps, layer.radius, rtol=1e-9)


def test_stroke_lengths_respect_max_length(painted):
    for name in ("impressionist", "expressionist", "pointillist"):
        style = pv.load_style(name)
        for layer in painted(name).layers:
            assert layer.lengths.max() <= style.max_length + 1


def test_each_layers_reference_is_freed_before_the_next_is_made(astronaut, monkeypatch):
    import weakref

    import painterly_vec.algorithm.painter as painter

    made: list[weakref.ref] = []

    def build(*args, **kwargs):
        assert all(ref() is None for ref in made), "an earlier layer's reference is still held"
        reference = build_reference(*args, **kwargs)
        made.append(weakref.ref(reference))
        return reference

    build_reference = painter.build_reference
    monkeypatch.setattr(painter, "build_reference", build)
    painting = pv.paint(astronaut[:96, :128], "impressionist")
    assert len(made) == len(painting.layers) == 3


def test_chunks_of_a_layer_join_in_order_and_the_list_is_emptied():
    from painterly_vec.algorithm.painter import _joined

    parts = [pv.Layer(radius=2.0, opacity=1.0, points=np.arange(2 * n, dtype=float).reshape(n, 2)
                      + 100 * i, offsets=[0, n], colors=[[i, i, i]], ids=[i])
             for i, n in enumerate((3, 1, 2))]
    expected = pv.Layer.concatenate(parts)
    chunks = list(parts)
    joined = _joined(chunks)
    assert chunks == []
    for name in ("points", "offsets", "colors", "ids"):
        np.testing.assert_array_equal(getattr(joined, name), getattr(expected, name))


def test_chunks_of_strokes_change_nothing(monkeypatch):
    import skimage.data

    import painterly_vec.algorithm.painter as painter
    import painterly_vec.algorithm.planner as planner

    crop = skimage.data.astronaut()[:256, :256]
    chunked = pv.paint(crop, "pointillist", seed=3)  # over 16,000 strokes a layer
    assert max(len(layer) for layer in chunked.layers) > 4 * painter._CHUNK
    monkeypatch.setattr(painter, "_CHUNK", 10**9)
    monkeypatch.setattr(planner, "_CHUNK", 10**9)
    assert pv.paint(crop, "pointillist", seed=3).to_svg() == chunked.to_svg()


@pytest.mark.parametrize("style", builtin_style_names())
def test_no_layer_draws_a_start_twice(style):
    """Neighbouring cells of the author's grid may choose the same pixel: one stroke from it."""
    for name in ("astronaut", "chelsea", "coffee"):
        painting = pv.paint(small_photo(name, 160), style, seed=0)
        for layer in painting.layers:
            firsts = layer.points[layer.offsets[:-1]]
            strokes = {layer.points[a:b].tobytes() for a, b in
                       zip(layer.offsets[:-1], layer.offsets[1:], strict=True)}
            assert len(np.unique(firsts, axis=0)) == len(layer) == len(strokes), (name, style)


def test_the_start_kept_is_the_one_drawn_last(monkeypatch):
    from painterly_vec.algorithm import painter

    starts = np.array([[0.5, 0.5], [3.5, 1.5], [0.5, 0.5], [2.5, 2.5], [3.5, 1.5]])
    assert painter._last_at_each_start(starts, 8).tolist() == [2, 3, 4]
