"""The raster core (strokes/_core.c through strokes/core.py): cairo's look, the same bytes in
bands or whole and on every platform (pinned checksums), and its face's checks."""

from __future__ import annotations

import hashlib
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from skimage import data

import painterly_vec as pv
from painterly_vec.errors import InputError
from painterly_vec.strokes import core
from painterly_vec.strokes.core import CoreCanvas, draw_strokes
from painterly_vec.strokes.model import Layer, Painting
from painterly_vec.strokes.raster import CairoCanvas, band_rows

from .conftest import small_photo
from .limited import run_limited


def drawn(kind: type, painting: Painting, **options) -> np.ndarray:
    canvas = kind(painting.width, painting.height, background=painting.canvas, **options)
    for layer in painting.layers:
        canvas.draw_layer(layer)
    return canvas.to_rgb()


def assert_looks_like_cairo(painting: Painting, mean: float = 0.5, **options) -> None:
    """Within ``mean`` grey levels of cairo's render on average, at most 1% of pixels over 10."""
    core = drawn(CoreCanvas, painting, **options).astype(np.int16)
    cairo = drawn(CairoCanvas, painting, **options).astype(np.int16)
    off = np.abs(core - cairo)
    assert off.mean() <= mean, f"{off.mean():.3f} grey levels from cairo's on average"
    assert (off.max(axis=-1) > 10).mean() <= 0.01


def test_astronauts_impressionist_painting_looks_as_cairo_draws_it():
    assert_looks_like_cairo(pv.paint(data.astronaut(), "impressionist", seed=0))


@pytest.mark.parametrize("style", ["circles", "pointillist", "colorist-wash", "expressionist",
                                   "soft-edges", "short-lines"])
def test_each_kind_of_stroke_looks_as_cairo_draws_it(style):
    """Discs, translucent strokes piled up, straight lines: at 256 pixels across."""
    assert_looks_like_cairo(pv.paint(small_photo("astronaut", 256), style, seed=0))


def spiral_layer(n: int = 4000, radius: float = 3.0, opacity: float = 0.6) -> Layer:
    t = np.linspace(0, 12 * np.pi, n)
    points = 100 + 90 * t[:, None] / t[-1] * np.stack([np.cos(t), np.sin(t)], axis=1)
    return Layer(radius=radius, opacity=opacity, points=points, offsets=[0, n],
                 colors=[[200, 40, 10]])


def test_a_long_translucent_stroke_crossing_itself_looks_as_cairo_draws_it():
    """Blended once: where the spiral's turns overlap, the stroke does not darken twice."""
    painting = Painting(width=200, height=200, canvas=(250, 250, 240),
                        layers=(spiral_layer(),))
    assert_looks_like_cairo(painting)
    assert_looks_like_cairo(painting, scale=1.7)


def turns_layer(radius: float) -> Layer:
    """Strokes with a corner each, of 2 to 170 degrees (a control point three times over), in
    12 headings: the corner's flattened joins turn every way, so that their outsides take
    every arc of the pen and their insides every way round a tight curl."""
    strokes = []
    for k, turn in enumerate(np.radians([2, 30, 90, 135, 160, 170])):
        for j, heading in enumerate(np.linspace(0, 2 * np.pi, 12, endpoint=False)):
            corner = np.array([20 + 40 * j, 20 + 40 * k], float)
            ways = np.array([heading + np.pi, heading + turn])
            ends = corner + 3 * radius * np.stack([np.cos(ways), np.sin(ways)], axis=1)
            strokes.append([ends[0], corner, corner, corner, ends[1]])
    return Layer(radius=radius, opacity=0.8, points=np.concatenate(strokes),
                 offsets=5 * np.arange(len(strokes) + 1),
                 colors=np.tile([[30, 60, 200]], (len(strokes), 1)).astype(np.uint8))


@pytest.mark.parametrize("radius", [1.5, 4.0])
def test_sharp_turns_every_way_look_as_cairo_draws_them(radius):
    """Every join's outside drawn, its inside filled: the outline's arcs and corners at sharp
    turns (0.04 grey levels from cairo's on average at most, 71 at most in a pixel, where the
    two draw the inside of a tight turn in their own ways)."""
    painting = Painting(width=480, height=240, canvas=(255, 255, 255),
                        layers=(turns_layer(radius),))
    for scale in (1.0, 1.7):
        assert_looks_like_cairo(painting, mean=0.1, scale=scale)
        core = drawn(CoreCanvas, painting, scale=scale).astype(np.int16)
        assert np.abs(core - drawn(CairoCanvas, painting, scale=scale)).max() <= 100


def small_painting() -> Painting:
    """A few of each kind: discs, two- and three-point strokes, curves, translucent, at edges."""
    rng = np.random.default_rng(7)
    layers = []
    for radius, opacity in ((6.0, 1.0), (2.5, 0.55), (1.0, 0.8)):
        lengths = rng.integers(1, 9, 40)
        starts = rng.uniform(-5, 70, (40, 2))
        steps = rng.normal(0, radius, (int(lengths.sum()), 2))
        points = np.repeat(starts, lengths, axis=0) + np.cumsum(steps, axis=0) - np.repeat(
            np.cumsum(steps, axis=0)[np.cumsum(lengths) - lengths], lengths, axis=0)
        layers.append(Layer(radius=radius, opacity=opacity, points=points,
                            offsets=np.concatenate([[0], np.cumsum(lengths)]),
                            colors=rng.integers(0, 256, (40, 3)).astype(np.uint8)))
    return Painting(width=64, height=48, canvas=(255, 243, 221), layers=tuple(layers))


# The bytes of small_painting()'s render at scale 1 and 1.5 (SHA-256): the same on every
# platform and compiler (IEEE doubles without contraction, integers after the coverage).
PINNED = {1.0: "d93a311dd3f82415", 1.5: "44e970cff6f5c1b1"}


@pytest.mark.parametrize("scale", sorted(PINNED))
def test_a_small_render_has_its_pinned_bytes(scale):
    pixels = drawn(CoreCanvas, small_painting(), scale=scale)
    assert hashlib.sha256(pixels.tobytes()).hexdigest()[:16] == PINNED[scale]


@pytest.mark.parametrize("scale", [1.0, 0.37, 2.5])
def test_rows_drawn_in_bands_are_the_bytes_of_rows_drawn_whole(scale):
    painting = pv.paint(small_photo("astronaut", 160), "colorist-wash", seed=0)
    whole = drawn(CoreCanvas, painting, scale=scale)
    height = len(whole)
    for splits in (band_rows(height), ((0, 1), (1, height // 3), (height // 3, height))):
        bands = [drawn(CoreCanvas, painting, scale=scale, rows=rows) for rows in splits]
        assert np.array_equal(np.concatenate(bands), whole)


def test_bands_drawn_on_threads_at_once_are_the_bytes_of_one():
    """The core releases the GIL: two threads draw at once, into their own rows."""
    painting = pv.paint(small_photo("astronaut", 160), "impressionist", seed=0)
    whole = drawn(CoreCanvas, painting)
    bands: dict[tuple[int, int], np.ndarray] = {}

    def band(rows: tuple[int, int]) -> None:
        bands[rows] = drawn(CoreCanvas, painting, rows=rows)

    threads = [threading.Thread(target=band, args=(rows,)) for rows in band_rows(len(whole))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert np.array_equal(np.concatenate([bands[rows] for rows in sorted(bands)]), whole)


def one_disc() -> dict:
    return {"rgb": np.zeros((8, 8, 3), np.uint8), "points": np.array([[4.0, 4.0]]),
            "offsets": np.array([0, 1]), "colors": np.array([[255, 0, 0]], np.uint8),
            "radius": 2.0, "opacity": 1.0}


@pytest.mark.parametrize(("change", "error", "words"), [
    ({"rgb": np.zeros((8, 8, 4), np.uint8)}, ValueError, "rgb must be n x n x 3"),
    ({"rgb": np.zeros((8, 8, 3), np.float32)}, TypeError, "rgb must be a numpy array of uint8"),
    ({"rgb": np.zeros((8, 8, 3), np.uint8)[:, ::2]}, ValueError, "C-contiguous"),
    ({"rgb": np.zeros((0, 8, 3), np.uint8)}, InputError, "1 to 32767 pixels a side"),
    ({"points": np.array([[4.0, np.nan]])}, ValueError, "points must be finite"),
    ({"points": np.array([[4.0, 1e12]])}, ValueError, "within 1e+09"),
    ({"points": np.array([[4, 4]])}, TypeError, "points must be a numpy array of float64"),
    ({"offsets": np.array([0, 2])}, ValueError, "offsets must run from 0 to the 1 points"),
    ({"offsets": np.array([0, 1, 1]),
      "colors": np.zeros((2, 3), np.uint8)}, ValueError, "offsets must rise"),
    ({"colors": np.zeros((2, 3), np.uint8)}, ValueError, "colors must be 1 x 3"),
    ({"radius": 0.0}, ValueError, "radius = 0.0 must be a finite number above 0"),
    ({"opacity": 1.5}, ValueError, "opacity = 1.5"),
    ({"opacity": float("nan")}, ValueError, "opacity = nan"),
    ({"opacity": -0.1}, ValueError, "opacity = -0.1 must be a finite number from 0 and at most 1"),
    ({"first_row": -2.0}, ValueError, "first_row = -2.0 must be a finite number from 0"),
])
def test_the_face_refuses_what_the_core_cannot_draw_before_drawing(change, error, words):
    arguments = {**one_disc(), **change}
    before = arguments["rgb"].copy()
    with pytest.raises(error, match=words.replace("+", r"\+")):
        draw_strokes(arguments.pop("rgb"), arguments.pop("points"), arguments.pop("offsets"),
                     arguments.pop("colors"), **arguments)
    assert np.array_equal(arguments.get("rgb", before), before)


def test_a_read_only_image_is_refused():
    arguments = one_disc()
    arguments["rgb"].setflags(write=False)
    with pytest.raises(ValueError, match="writeable"):
        draw_strokes(arguments.pop("rgb"), arguments.pop("points"), arguments.pop("offsets"),
                     arguments.pop("colors"), **arguments)


def test_strokes_far_off_the_image_and_huge_brushes_draw_within_it():
    rgb = np.zeros((16, 16, 3), np.uint8)
    points = np.array([[-1e8, -1e8], [1e8, 1e8], [8.0, 8.0], [8.0, -9e8], [9e8, 8.0]])
    draw_strokes(rgb, points, np.array([0, 2, 3, 5]), np.full((3, 3), 255, np.uint8),
                 radius=1e6, opacity=1.0)
    assert (rgb == 255).all()


def test_a_png_is_drawn_within_the_memory_and_time_limits(tmp_path):
    """Under RLIMIT_AS and RLIMIT_CPU: the core's scratch memory is 32 rows of the image's cells."""
    out = tmp_path / "a.png"
    [result] = run_limited([["paint", "--example", "astronaut", "-o", str(tmp_path / "a.svg"),
                             "--png", str(out), "--quiet"]], tmp_path)
    assert result["code"] == 0, result["stderr"]
    assert out.stat().st_size > 100_000


def test_the_build_script_run_in_a_checkout_builds_the_module_and_keeps_the_source(tmp_path):
    """cffi names the wrapper it writes as the module, strokes/_core.c: built in the checkout,
    the script once wrote it over the core's source."""
    source = Path(core.__file__).parent
    strokes = tmp_path / "painterly_vec" / "strokes"
    strokes.mkdir(parents=True)
    for name in ("_core.c", "_core_build.py"):
        shutil.copy(source / name, strokes / name)
    subprocess.run([sys.executable, str(strokes / "_core_build.py")], cwd=tmp_path, check=True,
                   capture_output=True)
    assert (strokes / "_core.c").read_bytes() == (source / "_core.c").read_bytes()
    assert [path.name.split(".")[0] for path in strokes.glob("_core.*") if path.suffix != ".c"] \
        == ["_core"]
