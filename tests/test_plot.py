"""Pens, plotting order and pen passes: properties that hold for any painting."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ElementTree

import cairosvg
import cv2
import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.errors import OptionError
from painterly_vec.plot.cut import cut_polylines, inside_page
from painterly_vec.plot.flatten import pen_down_lengths
from painterly_vec.plot.groups import plot_groups
from painterly_vec.plot.passes import fill_passes
from painterly_vec.plot.paths import Paths, layer_paths, pen_up_travel
from painterly_vec.plot.pens import Pen, assign_pens, load_pens, quantize_colors, to_lab
from painterly_vec.plot.route import plot_order
from painterly_vec.plot.visible import id_buffer, id_scale, visible_test
from painterly_vec.strokes.raster import CairoCanvas

from .exporting import export_svg, make_export

SVG = "{http://www.w3.org/2000/svg}"
INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"


def all_colors(painting):
    return np.concatenate([layer.colors for layer in painting.layers])


def test_kmeans_pens_are_seeded_and_near_the_strokes(impressionist):
    colors = all_colors(impressionist)
    pens = quantize_colors(colors, 5, seed=1)
    assert pens.shape == (5, 3) and len(np.unique(pens, axis=0)) == 5
    assert np.array_equal(pens, quantize_colors(colors, 5, seed=1))
    # More pens never fit the colours worse (mean Lab distance to the nearest pen).
    def spread(count):
        inks = quantize_colors(colors, count, seed=1)
        lab, ink_lab = to_lab(colors), to_lab(inks)
        return np.sqrt(((lab[:, None] - ink_lab[None]) ** 2).sum(-1)).min(1).mean()
    assert spread(8) < spread(3) < spread(1)


def test_more_pens_than_colours_is_refused():
    with pytest.raises(OptionError, match="more pens than the 2 distinct"):
        quantize_colors(np.array([[0, 0, 0], [255, 0, 0], [0, 0, 0]], np.uint8), 3)


def test_pen_file_and_nearest_pen(tmp_path):
    path = tmp_path / "pens.toml"
    path.write_text('[[pen]]\nname = "black"\ncolor = "#000000"\nwidth = "0.3mm"\n'
                    '[[pen]]\nname = "red"\ncolor = "#d02020"\nwidth = 0.8\n'
                    '[[pen]]\nname = "sky"\ncolor = "#80c0ff"\n')
    pens = load_pens(path)
    assert [p.name for p in pens] == ["black", "red", "sky"]
    assert [p.width_mm for p in pens] == [pytest.approx(0.3), pytest.approx(0.8), None]
    choice = assign_pens(np.array([[20, 10, 10], [250, 30, 40], [150, 200, 250]]), pens)
    assert choice.tolist() == [0, 1, 2]


@pytest.mark.parametrize(("text", "message"), [
    ("", "defines no pens"),
    ("pen = []", "defines no pens"),
    ('[[pen]]\nname = "x"\ncolor = "red"', "colour 'red' is not #rrggbb"),
    ('[[pen]]\ncolor = "#000000"\nwidth = "2ft"', "unknown unit"),
    ('[[pen]]\ncolor = "#000000"\nink = 3', "unknown key 'ink'"),
    ("[[pen]\n", "is not valid TOML"),
])
def test_bad_pen_files_name_the_problem(tmp_path, text, message):
    path = tmp_path / "pens.toml"
    path.write_text(text)
    with pytest.raises(OptionError, match=message):
        load_pens(path)


def test_reversed_strokes_draw_the_same_picture(impressionist):
    layer = impressionist.layers[1]
    paths = layer_paths(layer)
    back = paths.take(np.arange(len(paths)), np.ones(len(paths), bool))
    assert np.array_equal(back.starts, paths.ends)
    canvas_a, canvas_b = (CairoCanvas(impressionist.width, impressionist.height, scale=2)
                          for _ in range(2))
    canvas_a.draw_layer(layer)
    canvas_b.draw_layer(pv.Layer(layer.radius, 1.0, back.points, back.offsets, back.colors))
    difference = np.abs(canvas_a.to_rgb().astype(int) - canvas_b.to_rgb()).mean()
    assert difference < 0.05


def test_plot_order_keeps_every_stroke_and_cuts_travel(impressionist):
    for layer in impressionist.layers:
        paths = layer_paths(layer)
        ordered = plot_order(paths)
        greedy_only = plot_order(paths, budget=0)
        assert len(ordered) == len(paths)
        # The same strokes, each forwards or backwards.
        key = {tuple(np.round(paths.points[a:b], 6).ravel()): None
               for a, b in zip(paths.offsets[:-1], paths.offsets[1:], strict=True)}
        for a, b in zip(ordered.offsets[:-1], ordered.offsets[1:], strict=True):
            run = ordered.points[a:b]
            assert (tuple(np.round(run, 6).ravel()) in key
                    or tuple(np.round(run[::-1], 6).ravel()) in key)
        assert pen_up_travel(ordered) <= pen_up_travel(greedy_only)
        assert pen_up_travel(ordered) * 5 < pen_up_travel(paths)


def test_two_opt_reaches_the_straight_route():
    # Unit strokes along a line, shuffled and flipped: the best route has no pen-up travel
    # beyond the gaps, which nearest neighbour plus 2-opt must find.
    rng = np.random.default_rng(4)
    x = rng.permutation(40).astype(float) * 3
    flip = rng.random(40) < 0.5
    starts = np.stack([np.where(flip, x + 1, x), np.zeros(40)], 1)
    ends = np.stack([np.where(flip, x, x + 1), np.zeros(40)], 1)
    paths = Paths(np.stack([starts, ends], 1).reshape(-1, 2), np.arange(0, 81, 2),
                  np.zeros((40, 3), np.uint8), np.ones(40), splines=True)
    assert pen_up_travel(plot_order(paths)) == pytest.approx(39 * 2)


def coverage_mask(svg: str, width: int, height: int) -> np.ndarray:
    png = cairosvg.svg2png(bytestring=svg.encode(), output_width=width, output_height=height)
    image = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_UNCHANGED)
    if image.ndim == 3 and image.shape[2] == 4:
        return image[..., 3] > 127
    return np.ones(image.shape[:2], bool)  # written without alpha: every pixel opaque


@pytest.mark.parametrize("layer_index", [1, 2])
def test_fill_passes_cover_what_the_brush_covered(impressionist, layer_index):
    layer = impressionist.layers[layer_index]
    single = pv.Painting(impressionist.width, impressionist.height, (255, 255, 255), (layer,))
    scale = 4
    canvas = CairoCanvas(single.width, single.height, scale=scale)
    canvas.draw_layer(pv.Layer(layer.radius, 1.0, layer.points, layer.offsets, layer.colors))
    brush = canvas.bgra()[..., 3] > 127
    # Whole passes cover the layer; cut to what is visible they still cover all but the
    # slivers where one stroke's visible part meets another's.
    for visible_only, bound in ((False, 0.99), (True, 0.96)):
        export = make_export(single.width, single.height, fill_pen="0.3mm",
                             visible_only=visible_only)
        pen = coverage_mask(export_svg(export, single), single.width * scale, single.height * scale)
        assert (pen & brush).sum() / brush.sum() > bound
        assert (pen & ~brush).sum() / brush.sum() < 0.01


def test_fill_passes_are_one_pen_down_run_per_stroke(impressionist):
    paths = layer_paths(impressionist.layers[0])
    width = 1.5
    filled = fill_passes(paths, width)
    assert len(filled) == len(paths) and not filled.splines
    steps = np.linalg.norm(np.diff(filled.points, axis=0), axis=1)
    inside = np.ones(len(steps), bool)
    inside[filled.offsets[1:-1] - 1] = False  # the jumps between strokes
    # Consecutive points of a run are close: no pen-down jump across the stroke.
    assert steps[inside].max() < 2 * impressionist.layers[0].radius + width


@pytest.mark.slow
def test_pen_svg_has_one_layer_per_pen_with_its_ink_and_width(impressionist):
    export = make_export(impressionist.width, impressionist.height, pens="4",
                         size="100mm", fill_pen="0.4mm", plot_order=True,
                         visible_only=False)
    plot = export.build(impressionist)
    text, travel = plot.to_svg(), plot.travel
    root = ElementTree.fromstring(text.encode())
    groups = root.findall(f"{SVG}g")
    assert [g.get(f"{INKSCAPE}label").split()[0] for g in groups] == ["1", "2", "3", "4"]
    per_mm = impressionist.width / 100
    for group in groups:
        assert group.get("stroke").startswith("#")
        assert float(group.get("stroke-width")) == pytest.approx(0.4 * per_mm, abs=0.01)
        assert all(p.get("stroke") is None for p in group)
    # One run per stroke, but for a few strokes that the page's edge cuts in two.
    runs = sum(len(g) for g in groups)
    assert impressionist.stroke_count <= runs < 1.1 * impressionist.stroke_count
    assert travel.after * 5 < travel.before
    assert text == export_svg(export, impressionist)  # same input, same bytes


def test_vpype_reads_pen_layers_paths_page_and_travel(impressionist):
    import vpype  # a test dependency: a missing one must fail, not skip
    export = make_export(impressionist.width, impressionist.height, pens="5",
                         size="150mm", plot_order=True)
    plot = export.build(impressionist)
    text, travel = plot.to_svg(), plot.travel
    root = ElementTree.fromstring(text.encode())
    counts = {int(g.get(f"{INKSCAPE}label").split()[0]): len(g) for g in root.findall(f"{SVG}g")}
    # Strokes may reach a brush radius past the page's edge: read them uncut.
    document = vpype.read_multilayer_svg(io.StringIO(text), quantization=0.5, crop=False)
    assert {k: len(layer) for k, layer in document.layers.items()} == counts
    mm = 96 / 25.4
    w, h = document.page_size
    assert (w / mm, h / mm) == (pytest.approx(150, abs=0.01),
                                pytest.approx(150 * impressionist.height / impressionist.width,
                                              abs=0.01))
    vpype_travel = sum(layer.pen_up_length()[0] for layer in document.layers.values()) / mm
    assert vpype_travel == pytest.approx(travel.after, rel=0.01)


@pytest.mark.parametrize("options", [{"pens": "3"}, {"pens": "4", "fill_pen": "0.3mm"},
                                     {"fill_pen": "0.5mm", "plot_order": True}])
def test_plot_png_shows_what_its_svg_shows(impressionist, options):
    export = make_export(impressionist.width, impressionist.height, size="1in",
                         dpi=2 * impressionist.width, **options)
    text = export_svg(export, impressionist)
    png = export.encode(export.build(impressionist), ("png",))["png"]
    ours = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    png = cairosvg.svg2png(bytestring=text.encode(), output_width=ours.shape[1],
                           output_height=ours.shape[0], background_color="white")
    theirs = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    assert ours.shape[1] == 2 * impressionist.width
    assert np.abs(ours.astype(np.float32) - 255).mean() > 20
    assert np.abs(ours.astype(np.float32) - theirs).mean() < 1.5


def test_plot_order_alone_is_refused(impressionist):
    # Reordering a painting's own strokes would change which colour ends on top (see
    # tests/test_refill.py), so it takes a plot.
    with pytest.raises(OptionError, match="plot_order applies to plots"):
        make_export(impressionist.width, impressionist.height, plot_order=True)
    export = make_export(impressionist.width, impressionist.height, plot_order=True,
                         fill_pen="0.5mm")
    assert export.build(impressionist).travel is not None


def test_fill_passes_stay_on_the_page_and_join_along_its_edge(impressionist):
    pens = (Pen("black", (0, 0, 0)), Pen("white", (255, 255, 255)))
    groups, _ = plot_groups(impressionist, pens=pens, pen_width=0.6, units_per_mm=1.0,
                            fill=True, order=False)
    points = np.concatenate([g.paths.points for g in groups])
    assert points.min() >= 0 and points.max() <= impressionist.width
    ids = np.concatenate([g.paths.ids for g in groups])
    assert np.array_equal(np.unique(ids), np.arange(impressionist.stroke_count))
    inside = np.ones(impressionist.stroke_count, bool)  # strokes wholly on the page
    for number, layer in enumerate(impressionist.layers):
        first = sum(len(x) for x in impressionist.layers[:number])
        owner = np.repeat(np.arange(len(layer)), layer.lengths)
        off = ((layer.points < layer.radius) | (layer.points > impressionist.width
                                                - layer.radius)).any(axis=1)
        inside[first + np.unique(owner[off])] = False
    counts = np.bincount(ids, minlength=impressionist.stroke_count)
    assert (counts[inside] == 1).all()  # still one pen-down run each
    assert counts.sum() < 1.1 * impressionist.stroke_count


def test_pen_file_order_is_kept_and_counted_pens_go_lightest_first(impressionist, tmp_path):
    path = tmp_path / "pens.toml"
    path.write_text('[[pen]]\nname = "dark"\ncolor = "#202020"\n'
                    '[[pen]]\nname = "light"\ncolor = "#f0e0d0"\n')
    export = make_export(impressionist.width, impressionist.height, pens=str(path))
    root = ElementTree.fromstring(export_svg(export, impressionist).encode())
    assert [g.get(f"{INKSCAPE}label") for g in root.findall(f"{SVG}g")] == ["1 dark", "2 light"]
    export = make_export(impressionist.width, impressionist.height, pens="5")
    root = ElementTree.fromstring(export_svg(export, impressionist).encode())
    inks = np.array([[int(g.get("stroke")[i:i + 2], 16) for i in (1, 3, 5)]
                     for g in root.findall(f"{SVG}g")], np.uint8)
    lightness = to_lab(inks)[:, 0]
    assert np.all(np.diff(lightness) <= 0)


def test_visible_only_keeps_what_later_strokes_leave_visible(impressionist):
    pens = (Pen("black", (0, 0, 0)), Pen("red", (220, 40, 40)), Pen("white", (255, 255, 255)))
    options = {"pens": pens, "pen_width": 0.8, "units_per_mm": 1.0, "order": False}
    scale = id_scale(impressionist, 0.8)
    labels = id_buffer(impressionist, scale)
    on_top = np.bincount(labels.ravel(), minlength=impressionist.stroke_count + 1)[1:] > 0
    for fill in (False, True):
        whole, _ = plot_groups(impressionist, fill=fill, visible_only=False, **options)
        cut, _ = plot_groups(impressionist, fill=fill, visible_only=True, **options)
        ids = np.concatenate([g.paths.ids for g in cut])
        # Strokes wholly hidden are dropped; every point lies where its stroke is on top.
        assert not np.isin(np.nonzero(~on_top)[0], ids).any()
        for group in cut:
            owner = np.repeat(np.arange(len(group.paths)), np.diff(group.paths.offsets))
            inside = visible_test(labels, scale, group.paths.ids)(group.paths.points, owner)
            assert inside.mean() > 0.999  # cut ends are bisected onto the boundary
        length = sum(pen_down_lengths(g.paths).sum() for g in whole)
        kept = sum(pen_down_lengths(g.paths).sum() for g in cut)
        assert kept < 0.6 * length


def test_cut_polylines_places_cuts_on_the_boundary():
    line = Paths(np.array([[5.0, 1.0], [15.0, 1.0], [5.0, 30.0]]), np.array([0, 2, 3]),
                 np.zeros((2, 3), np.uint8), np.ones(2), splines=False, ids=np.array([0, 1]))
    cut = cut_polylines(line, inside_page(10, 20), step=np.inf)
    assert len(cut) == 1  # the dot off the page is gone
    assert np.allclose(cut.points, [[5, 1], [10, 1]], atol=1e-5)
    fine = cut_polylines(line, inside_page(10, 20), step=0.5)
    assert len(fine) == 1 and np.allclose(fine.points[[0, -1]], [[5, 1], [10, 1]], atol=1e-5)
    assert np.allclose(np.diff(fine.points[:, 0]).max(), 0.5)


@pytest.mark.slow
def test_vpype_crop_leaves_fill_passes_whole(impressionist):
    import vpype
    export = make_export(impressionist.width, impressionist.height, pens="3",
                         size="100mm", fill_pen="1.5mm", visible_only=False)
    text = export_svg(export, impressionist)
    root = ElementTree.fromstring(text.encode())
    counts = {int(g.get(f"{INKSCAPE}label").split()[0]): len(g) for g in root.findall(f"{SVG}g")}
    # Cropped to the page, as vpype reads by default: nothing of ours lies past it, or on its
    # edge. (A coarse quantization keeps the test fast; it does not change what is cropped.)
    document = vpype.read_multilayer_svg(io.StringIO(text), quantization=2.0)
    assert {k: len(layer) for k, layer in document.layers.items()} == counts
