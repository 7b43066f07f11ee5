"""``vpype painterly``: the plugin run by vpype itself, in-process through its command line."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree

import pytest
import vpype
import vpype_cli
from click.testing import CliRunner

import painterly_vec as pv
from painterly_vec.cli import main

from .exporting import export_svg, make_export

SVG = "{http://www.w3.org/2000/svg}"
INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"
PX_PER_MM = 96 / 25.4


def test_one_layer_per_pen_with_its_colour_width_and_name_on_the_page(small):
    path, crop = small
    document = vpype_cli.execute(f"painterly {path} --size 64mm --pens 3 --seed 2")
    # The same plot as our own SVG writes it.
    painting = pv.paint(crop, "impressionist", seed=2)
    export = make_export(64, 64, size="64mm", pens="3", seed=2)
    root = ElementTree.fromstring(export_svg(export, painting).encode())
    groups = root.findall(f"{SVG}g")
    assert sorted(document.layers) == [1, 2, 3]
    for number, group in zip(sorted(document.layers), groups, strict=True):
        layer = document.layers[number]
        assert len(layer) == len(group)
        assert layer.property("vp_name") == group.get(f"{INKSCAPE}label")
        assert layer.property("vp_color") == vpype.Color(group.get("stroke"))
        assert layer.property("vp_pen_width") == pytest.approx(0.5 * PX_PER_MM)
    assert document.page_size == pytest.approx((64 * PX_PER_MM, 64 * PX_PER_MM))
    lo_x, lo_y, hi_x, hi_y = document.bounds()
    assert lo_x >= 0 and lo_y >= 0 and hi_x <= 64 * PX_PER_MM and hi_y <= 64 * PX_PER_MM


def test_without_pens_a_layer_per_brush(small):
    path, _ = small
    document = vpype_cli.execute(f"painterly {path} --style short-lines --set radii=4,2")
    assert [document.layers[n].property("vp_name") for n in sorted(document.layers)] == [
        "1 brush 4px", "2 brush 2px"]
    assert document.layers[2].property("vp_pen_width") == pytest.approx(4.0)  # 2R, 1 px a px


def test_work_size_paints_a_larger_image_as_paint_does(small):
    path, crop = small
    document = vpype_cli.execute(f"painterly {path} --work-size 32 --style short-lines")
    painting = pv.paint(crop, "short-lines", seed=0, work_size=32)
    assert painting.stroke_count != pv.paint(crop, "short-lines", seed=0).stroke_count
    assert [len(document.layers[n]) for n in sorted(document.layers)] == [
        len(layer) for layer in painting.layers]
    assert document.page_size == pytest.approx((64, 64))  # the photo's size, not the work's


def test_emphasis_paints_as_paint_does_with_the_same_map(small):
    path, crop = small
    document = vpype_cli.execute(f"painterly {path} --emphasis auto --style short-lines")
    painting = pv.paint(crop, "short-lines", seed=0, emphasis="auto")
    assert painting.stroke_count != pv.paint(crop, "short-lines", seed=0).stroke_count
    assert [len(document.layers[n]) for n in sorted(document.layers)] == [
        len(layer) for layer in painting.layers]


def test_refine_paints_as_paint_refines(small):
    path, crop = small
    document = vpype_cli.execute(f"painterly {path} --refine 0.3 --seed 4")
    painting, _ = pv.PaintSettings.parse(seed=4, refine=0.3).paint(crop)
    counts = [len(document.layers[n]) for n in sorted(document.layers)]
    assert counts == [len(layer) for layer in painting.layers]
    assert counts != [len(layer) for layer in pv.paint(crop, seed=4).layers]


def test_a_pipeline_to_svg_and_hpgl_through_vpypes_own_writers(small, tmp_path):
    path, _ = small
    svg, hpgl = tmp_path / "out.svg", tmp_path / "out.hpgl"
    runner = CliRunner()
    result = runner.invoke(vpype_cli.cli, [
        "painterly", str(path), "--size", "64mm", "--pens", "2", "--fill-pen", "0.8mm",
        "linemerge", "linesort", "write", str(svg)], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    document = vpype.read_multilayer_svg(str(svg), quantization=0.5)
    assert sorted(document.layers) == [1, 2]
    assert document.layers[1].property("vp_pen_width") == pytest.approx(0.8 * PX_PER_MM, rel=1e-4)
    result = runner.invoke(vpype_cli.cli, [
        "painterly", str(path), "--size", "64mm", "--pens", "2", "linesort",
        "write", "--device", "hp7475a", "--page-size", "a4", "--center", str(hpgl)],
        catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert hpgl.read_text().startswith("IN;") and "SP2;" in hpgl.read_text()


@pytest.mark.parametrize(("options", "code", "message"), [
    (["--pens", "0"], 2, "--pens '0' must be a number of pens"),
    (["--size", "20ft"], 2, "unknown unit"),
    (["--set", "threshold=-3"], 2, "threshold"),
    (["--work-size", "8"], 2, "'8' is not a number of pixels of at least 16, nor full"),
    (["--emphasis", "no-such-map.png"], 1, "no-such-map.png' does not exist"),
])
def test_bad_options_are_usage_errors(small, options, code, message):
    path, _ = small
    result = CliRunner().invoke(vpype_cli.cli, ["painterly", str(path), *options, "stat"])
    assert result.exit_code == code and message in result.output
    assert "Traceback" not in result.output


def test_an_unreadable_image_fails_with_exit_1(tmp_path):
    broken = tmp_path / "broken.png"
    broken.write_bytes(b"not a png")
    result = CliRunner().invoke(vpype_cli.cli, ["painterly", str(broken), "stat"])
    assert result.exit_code == 1 and "is not an image" in result.output


def test_visible_only_without_pens_plots_the_brush_layers_cut_to_what_shows(small):
    path, _ = small
    counts = []
    for extra in ([], ["--visible-only"]):
        result = CliRunner().invoke(vpype_cli.cli, ["painterly", str(path), *extra, "stat"])
        assert result.exit_code == 0, result.output
        totals = result.output[result.output.index("Totals"):]
        counts.append(int(re.search(r"Path count: (\d+)", totals).group(1)))
    assert counts[1] < counts[0]


def test_it_says_what_paint_says_of_the_photo(small, tmp_path, capsys):
    from PIL import Image

    _, crop = small
    frames = [Image.fromarray(crop), Image.fromarray(crop[::-1].copy())]
    animated = tmp_path / "two.gif"
    frames[0].save(animated, save_all=True, append_images=frames[1:], duration=100)
    result = CliRunner().invoke(vpype_cli.cli, ["painterly", str(animated), "--style",
                                                "short-lines", "stat"])
    assert result.exit_code == 0, result.output
    assert main(["paint", str(animated), "-o", str(tmp_path / "a.svg"), "--style",
                 "short-lines"]) == 0
    said = capsys.readouterr().err
    assert "painting its first frame" in said  # paint says it, and so does the plugin
    assert "painterly: note:" in result.stderr and "painting its first frame" in result.stderr
