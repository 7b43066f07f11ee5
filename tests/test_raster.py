"""Comparison tests: cairo's canvas, the SVG as another renderer draws it, and the source."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import cairosvg
import cv2
import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.algorithm.quality import error_to_source
from painterly_vec.strokes.raster import CairoCanvas

TOLERANCE = 1.0  # mean absolute difference, grey levels
STYLES = ["impressionist", "expressionist", "colorist-wash", "pointillist", "circles",
          "short-lines", "soft-edges"]

# Recorded bounds (like earcut's expected.json): error_to_source of the 128 px astronaut
# painted with seed 0, as measured when the bound was set, plus a margin of about 8%.
# Measured with the author's readings: impressionist 52.1, expressionist 70.2, colorist-wash
# 51.6, pointillist 72.8, circles 33.9, short-lines 52.9, soft-edges 51.5.
ERROR_BOUNDS = {
    "impressionist": 56.5,
    "expressionist": 76.0,
    "colorist-wash": 56.0,
    "pointillist": 78.5,
    "circles": 36.5,
    "short-lines": 57.0,
    "soft-edges": 55.5,
}


def svg_to_rgb(svg: str) -> np.ndarray:
    """The SVG rendered by CairoSVG, as H x W x 3 uint8 RGB."""
    png = cairosvg.svg2png(bytestring=svg.encode("utf-8"))
    image = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_UNCHANGED)
    if image.ndim == 3 and image.shape[2] == 4:
        image = cv2.cvtColor(image, cv2.COLOR_BGRA2RGBA)
        alpha = image[..., 3:] / 255.0
        return np.rint(image[..., :3] * alpha + 255 * (1 - alpha)).astype(np.uint8)
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


def compare(actual: np.ndarray, expected: np.ndarray, tolerance: float = TOLERANCE,
            save_to=None) -> tuple[bool, float]:
    """Whether two RGB images agree to ``tolerance`` (mean absolute difference) and by how much.

    On disagreement, a difference image (amplified 4 times) is written to ``save_to``.
    """
    if actual.shape != expected.shape:
        return False, float("inf")
    diff = np.abs(actual.astype(np.float64) - expected.astype(np.float64))
    mad = float(diff.mean())
    ok = mad < tolerance
    if not ok and save_to is not None:
        picture = np.clip(diff * 4, 0, 255).astype(np.uint8)
        cv2.imwrite(str(save_to), np.hstack([actual, expected, picture])[..., ::-1])
    return ok, mad


@pytest.mark.parametrize("style", STYLES)
def test_svg_rendered_by_cairosvg_matches_the_canvas(painted, style, tmp_path):
    painting = painted(style)
    diff_file = tmp_path / f"{style}-svg-vs-render.png"
    ok, mad = compare(svg_to_rgb(painting.to_svg()), painting.render(), save_to=diff_file)
    assert ok, f"mean absolute difference {mad:.3f}; see {diff_file}"


@pytest.mark.parametrize("style", STYLES)
def test_painting_approximates_its_source_within_the_recorded_bound(painted, astronaut, style):
    error = error_to_source(painted(style).render(), astronaut)
    assert error < ERROR_BOUNDS[style]


def test_bound_holds_on_the_flipped_photo(astronaut):
    flipped = astronaut[:, ::-1].copy()
    error = error_to_source(pv.paint(flipped, "impressionist").render(), flipped)
    assert error < ERROR_BOUNDS["impressionist"]


def test_error_to_source_tells_a_painting_from_another_image(impressionist, astronaut):
    own = error_to_source(impressionist.render(), astronaut)
    other = error_to_source(impressionist.render(), astronaut[::-1])
    assert other > 1.5 * own


def shifted(painting: pv.Painting, dx: float, dy: float) -> pv.Painting:
    layers = tuple(replace(layer, points=layer.points + [dx, dy]) for layer in painting.layers)
    return replace(painting, layers=layers)


def recoloured(painting: pv.Painting) -> pv.Painting:
    layers = tuple(replace(layer, colors=layer.colors[:, ::-1]) for layer in painting.layers)
    return replace(painting, layers=layers)


@pytest.mark.parametrize("wrong", [lambda p: shifted(p, 3, 0), lambda p: shifted(p, 0, -2),
                                   recoloured], ids=["shift-x", "shift-y", "bgr"])
def test_comparison_catches_a_wrong_painting(impressionist, wrong, tmp_path):
    diff_file = tmp_path / "wrong.png"
    ok, mad = compare(svg_to_rgb(wrong(impressionist).to_svg()), impressionist.render(),
                      save_to=diff_file)
    assert not ok and mad > 2 * TOLERANCE
    assert diff_file.exists()


def test_comparison_catches_a_wrong_size(impressionist):
    ok, _ = compare(impressionist.render(scale=0.5), impressionist.render())
    assert not ok


def test_render_at_double_scale_downsamples_to_the_same_picture(impressionist):
    big = impressionist.render(scale=2.0)
    assert big.shape == (2 * impressionist.height, 2 * impressionist.width, 3)
    small = cv2.resize(big, (impressionist.width, impressionist.height),
                       interpolation=cv2.INTER_AREA)
    ok, mad = compare(small, impressionist.render(), tolerance=3.0)
    assert ok, mad


def test_render_of_the_first_layers_only(impressionist):
    first = impressionist.render(layers=1)
    assert not np.array_equal(first, impressionist.render())
    only = replace(impressionist, layers=impressionist.layers[:1])
    np.testing.assert_array_equal(first, only.render())


def test_background_shows_only_where_strokes_are_translucent(painted):
    wash = painted("colorist-wash")
    on_black = wash.render(background=(0, 0, 0)).astype(int)
    on_white = wash.render(background=(255, 255, 255)).astype(int)
    # Opacity 0.5 and at least one stroke everywhere: the background shows by at most half.
    assert np.all(on_white - on_black <= 128 + 1)
    assert np.all(on_white >= on_black)


def test_own_cairo_bindings_agree_with_cairocffi():
    import cairocffi

    from painterly_vec.strokes.cairo_lib import ffi, lib

    names = [name for name in dir(lib) if name.startswith("CAIRO_")]
    assert names and all(getattr(lib, n) == getattr(cairocffi.cairo, n) for n in names)
    assert ffi.sizeof("cairo_path_t") == cairocffi.ffi.sizeof("cairo_path_t")
    assert ffi.sizeof("cairo_path_data_t") == cairocffi.ffi.sizeof("cairo_path_data_t")


def test_compiled_cairo_declarations_are_the_source_declarations(tmp_path):
    import cairocffi
    import cffi

    from painterly_vec.strokes import _cairo_decls, cairo_lib

    if cairo_lib.ffi is cairocffi.ffi:
        pytest.skip("cairo is found here only by cairocffi, whose declarations are used")
    assert cairo_lib.ffi is _cairo_decls.ffi  # nothing parsed at start
    shipped = Path(_cairo_decls.__file__).read_text()
    assert cairo_lib.write_compiled(tmp_path).read_text() == shipped, (
        f"cffi {cffi.__version__} compiles the declarations otherwise: run "
        "python -m painterly_vec.strokes.cairo_lib")


def test_discs_are_drawn_as_svg_renderers_draw_them(painted):
    """A one-point stroke is the SVG's line 0.01 long in round caps: cairosvg strokes it, and
    so does the cairo canvas (the guide canvas's), to the pixel; the raster core's render
    within half a grey level."""
    painting = painted("pointillist")
    assert all((np.diff(layer.offsets) == 1).all() for layer in painting.layers)
    canvas = CairoCanvas(painting.width, painting.height, background=painting.canvas)
    for layer in painting.layers:
        canvas.draw_layer(layer)
    svg = svg_to_rgb(painting.to_svg())
    ok, mad = compare(svg, canvas.to_rgb(), tolerance=0.01)
    assert ok, f"mean absolute difference {mad:.4f}"
    ok, mad = compare(svg, painting.render(), tolerance=0.5)
    assert ok, f"mean absolute difference {mad:.4f}"

