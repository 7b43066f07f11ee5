"""Refining: the same strokes closer to the photo, the same bytes for a seed, the error never
rising, no hidden stroke kept, the budget and each layer's share held, the style's brushes."""

from __future__ import annotations

import subprocess
import sys

import cv2
import numpy as np
import pytest
from skimage.metrics import structural_similarity

import painterly_vec as pv
from painterly_vec.algorithm.reference import build_reference
from painterly_vec.algorithm.refine import (
    FINAL_SUPERSAMPLE,
    MOVES_PER_SECOND,
    Step,
    refine,
    refine_moves,
)
from painterly_vec.algorithm.refine.relax import Relaxation
from painterly_vec.algorithm.refine.strokes import Strokes
from painterly_vec.cli import main
from painterly_vec.errors import OptionError
from painterly_vec.strokes.raster import label_buffer
from painterly_vec.video.painter import VideoPainter

from .conftest import small_photo
from .limited import assert_one_line_error, run_limited
from .test_raster import compare, svg_to_rgb


@pytest.fixture(scope="module")
def photo() -> np.ndarray:
    return small_photo("astronaut", 160)


@pytest.fixture(scope="module")
def painting(photo) -> pv.Painting:
    return pv.paint(photo, "impressionist", seed=3)


@pytest.fixture(scope="module")
def refined(photo, painting) -> tuple[pv.Painting, list[Step]]:
    steps: list[Step] = []
    return refine(painting, photo, 1.0, seed=3, on_step=steps.append), steps


def psnr(image: np.ndarray, photo: np.ndarray) -> float:
    error = np.mean((image.astype(np.float64) - photo) ** 2)
    return 10 * np.log10(255.0**2 / error)


def test_refining_brings_the_same_strokes_closer_to_the_photo(photo, painting, refined):
    after = refined[0]
    before_db, after_db = psnr(painting.render(), photo), psnr(after.render(), photo)
    assert after_db > before_db + 3.0, (before_db, after_db)
    ssim = [structural_similarity(p.render(), photo, channel_axis=2) for p in (painting, after)]
    assert ssim[1] > ssim[0] + 0.05, ssim


def test_the_error_never_rises_from_a_step_to_the_next_once_the_hidden_are_dropped(refined):
    steps = refined[1]
    names = [step.name for step in steps]
    assert names[0] == "painted" and "colours refit" in names and "relaxed" in names
    # Dropping a stroke hidden at every pixel centre may move an antialiased edge a little;
    # every other step is kept only when it lowers the error.
    judged = [(a, b) for a, b in zip(steps, steps[1:], strict=False)
              if b.name != "hidden dropped"]
    assert all(b.mse <= a.mse for a, b in judged), [(s.name, s.mse) for s in steps]


def test_the_relaxation_never_raises_the_error_and_its_canvas_stays_the_render(photo,
                                                                               painting):
    strokes = Strokes(painting, (painting.width, painting.height))
    style = pv.load_style("impressionist")
    references = [build_reference(photo, held.radius, style) for held in strokes.layers]
    relaxation = Relaxation(strokes, photo, references, style, painting.stroke_count)
    totals = [relaxation.total]
    relaxation.run(1500, seed=5, on_round=lambda done: totals.append(relaxation.total),
                   round_moves=300)
    assert len(totals) == 6 and all(b <= a for a, b in zip(totals, totals[1:], strict=False))
    assert totals[-1] < totals[0]
    assert sum(relaxation.kept.values()) > 0
    # The points the moves left unread are taken back: the pool holds the kept strokes'.
    live = sum(int((held.ends - held.starts)[: held.count][held.alive[: held.count]].sum())
               for held in strokes.layers)
    assert strokes.pool.size <= 2 * live + 4096
    # Each kept move redrew only its boxes: the canvas is still the whole painting's render,
    # but for a grey level where an edge crosses a box's side (the core clips it there).
    again = strokes.render()
    apart = np.abs(relaxation.render.astype(np.int64) - again)
    assert apart.max() <= 1 and (apart > 0).mean() < 0.002
    gap = relaxation.render.astype(np.int64) - photo
    assert relaxation.total == int((gap * gap).sum())


def test_no_stroke_hidden_at_every_pixel_is_kept(refined):
    after = refined[0]
    opaque = [layer for layer in after.layers if layer.opacity >= 1.0]
    # Read at twice the size, as the last drop reads it: a stroke that shows only at its
    # antialiased edge is kept.
    labels = label_buffer(opaque, after.width, after.height, scale=FINAL_SUPERSAMPLE)
    assert set(np.unique(labels)) >= set(range(1, sum(map(len, opaque)) + 1))


def shown_per_layer(painting: pv.Painting) -> list[int]:
    """How many strokes of each layer are on top at a pixel centre at least."""
    labels = np.unique(label_buffer(painting.layers, painting.width, painting.height))
    firsts = np.cumsum([1] + [len(layer) for layer in painting.layers])
    return [int(((labels >= a) & (labels < b)).sum()) for a, b in zip(firsts, firsts[1:],
                                                                       strict=False)]


def test_the_stroke_budget_each_layers_share_and_brushes_are_held(painting, refined):
    after = refined[0]
    before = shown_per_layer(painting)
    assert sum(before) < after.stroke_count <= painting.stroke_count
    style = pv.load_style("impressionist")
    for old, new, shown_before in zip(painting.layers, after.layers, before, strict=True):
        assert new.radius == old.radius and new.opacity == old.opacity
        # Each layer's share of the strokes that show: the large brushes keep theirs.
        share, kept = shown_before / sum(before), len(new) / after.stroke_count
        assert abs(kept - share) < 0.2 * share + 0.005, (share, kept)
        assert len(new) >= 0.75 * shown_before
        assert new.lengths.max() <= style.max_length + 1
    assert "stroke-linecap=\"round\"" in after.to_svg()


def test_a_stroke_over_a_flat_colour_takes_that_colour():
    photo = np.empty((48, 64, 3), np.uint8)
    photo[:] = (40, 120, 200)
    under = pv.Layer(radius=80.0, opacity=1.0, points=[[32, 24]], offsets=[0, 1],
                     colors=[[0, 0, 0]])
    layer = pv.Layer(radius=6.0, opacity=1.0,
                     points=[[8, 8], [30, 10], [56, 12], [10, 30], [50, 40], [32, 24]],
                     offsets=[0, 3, 5, 6], colors=[[250, 10, 10], [10, 250, 10], [0, 0, 0]])
    painting = pv.Painting(width=64, height=48, canvas=(255, 255, 255), layers=(under, layer))
    after = refine(painting, photo, 0.01)
    assert len(after.layers[1]) >= 1
    for kept in after.layers:
        assert np.abs(kept.colors.astype(int) - (40, 120, 200)).max() <= 1
    assert np.abs(after.render().astype(int) - (40, 120, 200)).max() <= 1


def test_a_translucent_stroke_takes_the_colour_whose_blend_is_the_photo():
    photo = np.empty((32, 32, 3), np.uint8)
    photo[:] = (100, 150, 200)
    layer = pv.Layer(radius=40.0, opacity=0.5, points=[[16, 16]], offsets=[0, 1],
                     colors=[[0, 0, 0]])
    painting = pv.Painting(width=32, height=32, canvas=(0, 0, 0), layers=(layer,))
    after = refine(painting, photo, 0.01)
    # Over a black canvas at opacity 0.5, the colour whose blend is the photo is twice it.
    assert np.abs(after.layers[0].colors[0].astype(int) - (200, 255, 255)).max() <= 2
    assert np.abs(after.render().astype(int) - (100, 127, 127)).max() <= 2


def test_the_same_bytes_twice_from_the_cli_and_the_api_and_on_one_core(photo, tmp_path):
    source = tmp_path / "photo.png"
    cv2.imwrite(str(source), photo[..., ::-1])
    command = [sys.executable, "-m", "painterly_vec", "paint", str(source), "--refine",
               "0.4", "--seed", "7", "-q"]
    subprocess.run([*command, "-o", str(tmp_path / "a.svg")], check=True)
    subprocess.run(["taskset", "-c", "0", *command, "-o", str(tmp_path / "b.svg")],
                   check=True)
    settings = pv.PaintSettings.parse("impressionist", seed=7, refine=0.4)
    api = settings.paint(photo)[0].to_svg()
    first = (tmp_path / "a.svg").read_text(encoding="utf-8")
    assert first == (tmp_path / "b.svg").read_text(encoding="utf-8") == api
    assert first != pv.paint(photo, "impressionist", seed=7).to_svg()


def test_a_refined_paintings_files_all_draw_the_refined_strokes(photo, tmp_path):
    source = tmp_path / "photo.png"
    cv2.imwrite(str(source), photo[..., ::-1])
    out = {kind: tmp_path / f"a.{kind}" for kind in ("svg", "png", "json")}
    assert main(["paint", str(source), "--refine", "0.3", "-o", str(out["svg"]), "--png",
                 str(out["png"]), "--json", str(out["json"]), "-q"]) == 0
    refined, _ = pv.PaintSettings.parse(refine=0.3).paint(photo)
    png = cv2.cvtColor(cv2.imread(str(out["png"])), cv2.COLOR_BGR2RGB)
    assert np.array_equal(png, refined.render())
    assert compare(svg_to_rgb(out["svg"].read_text(encoding="utf-8")), png)[0]
    assert main(["render", str(out["json"]), "-o", str(tmp_path / "b.png"), "-q"]) == 0
    assert np.array_equal(cv2.imread(str(tmp_path / "b.png")), cv2.imread(str(out["png"])))


def test_refine_moves_come_from_the_seconds_at_the_stated_rate():
    assert refine_moves(0) == 0
    assert refine_moves(10) == 10 * MOVES_PER_SECOND
    assert refine_moves(0.5) == MOVES_PER_SECOND // 2


@pytest.mark.parametrize("value", ["-1", "abc", "nan", "1e9"])
def test_a_bad_refine_is_one_line_naming_it(tmp_path, value):
    result, = run_limited([["paint", "--example", "astronaut", "-o", str(tmp_path / "a.svg"),
                            "--refine", value]], tmp_path)
    assert_one_line_error(result, 2, "--refine")
    assert not (tmp_path / "a.svg").exists()


def test_refining_is_refused_where_it_does_not_apply():
    with pytest.raises(OptionError, match="refine"):
        pv.PaintSettings(refine=-2.0)
    with pytest.raises(OptionError, match="refine.*video"):
        VideoPainter.from_settings(pv.PaintSettings(refine=1.0))


@pytest.mark.slow
def test_refining_astronaut_keeps_within_the_memory_limit(tmp_path):
    result, = run_limited([["paint", "--example", "astronaut", "-o", str(tmp_path / "a.svg"),
                            "--refine", "1", "-q"]], tmp_path)
    assert result["code"] == 0, result
    assert (tmp_path / "a.svg").stat().st_size > 100_000


def test_a_painting_of_many_layers_keeps_its_last_layers_strokes():
    # 130 layers: the id buffer's layer numbers must hold more than 127.
    photo = np.full((24, 24, 3), 100, np.uint8)
    layers = tuple(pv.Layer(radius=3.0, opacity=1.0, points=[[12.0, 12.0]], offsets=[0, 1],
                            colors=[[0, 0, 0]]) for _ in range(130))
    painting = pv.Painting(width=24, height=24, canvas=(255, 255, 255), layers=layers)
    after = refine(painting, photo, 0.01)
    # The last layer's stroke is the one that shows: kept, and the budget freed is its.
    assert len(after.layers[-1]) >= 1 and after.stroke_count <= 130
    assert not any(len(layer) for layer in after.layers[:-1])
    assert np.abs(after.render().astype(int) - 100).max() <= 1


def test_a_painting_whose_strokes_all_hide_is_refined_to_nothing_without_a_fault():
    photo = np.full((32, 48, 3), 90, np.uint8)
    layer = pv.Layer(radius=0.01, opacity=1.0, points=[[4.3, 4.3], [10.3, 10.3]],
                     offsets=[0, 2], colors=[[0, 0, 0]])
    painting = pv.Painting(width=48, height=32, canvas=(255, 255, 255), layers=(layer,))
    assert refine(painting, photo, 0.2).stroke_count <= 1


def test_lines_stay_their_styles_length(photo):
    style = pv.load_style("short-lines")
    painting = pv.paint(photo, style)
    after = refine(painting, photo, 0.5, style=style)
    for before, layer in zip(painting.layers, after.layers, strict=True):
        lengths = [np.hypot(*np.diff(points, axis=0).T).sum() for points in
                   (layer.points[a:b] for a, b in zip(layer.offsets[:-1], layer.offsets[1:],
                                                      strict=True))]
        longest = max(np.hypot(*np.diff(before.points[a:b], axis=0).T).sum()
                      for a, b in zip(before.offsets[:-1], before.offsets[1:], strict=True))
        assert max(lengths) <= longest + 1e-6


def test_the_api_checks_what_it_is_given(photo, painting):
    grey = cv2.cvtColor(photo, cv2.COLOR_RGB2GRAY)
    assert refine(painting, grey, 0.01).stroke_count <= painting.stroke_count
    for seconds in ("1", True, -1.0, float("nan")):
        with pytest.raises(OptionError, match="refine"):
            refine(painting, photo, seconds)
    with pytest.raises(pv.InputError, match="the photo is"):
        refine(painting, photo[:10], 0.1)


def test_a_painting_too_large_to_refine_is_refused_before_it_is_refined():
    layers = tuple(pv.Layer(radius=4.0, opacity=1.0, points=[[8.0, 8.0]], offsets=[0, 1],
                            colors=[[0, 0, 0]]) for _ in range(256))
    painting = pv.Painting(width=1000, height=1000, canvas=(255, 255, 255), layers=layers)
    photo = np.zeros((1000, 1000, 3), np.uint8)
    with pytest.raises(pv.InputError, match="refining 256 layers at 1000 x 1000 would hold"):
        refine(painting, photo, 1.0)


def test_the_summary_says_how_many_moves_refined_it(photo, tmp_path, capsys):
    source = tmp_path / "photo.png"
    cv2.imwrite(str(source), photo[..., ::-1])
    assert main(["paint", str(source), "--refine", "0.05", "-o", str(tmp_path / "a.svg")]) == 0
    assert "(refined with 100 moves)" in capsys.readouterr().err
