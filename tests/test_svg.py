"""The SVG file: structure that Inkscape, plotters and printers rely on."""

from __future__ import annotations

import base64
import io
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.strokes.shape import segment_count
from painterly_vec.strokes.spline import to_beziers

SVG = "{http://www.w3.org/2000/svg}"
INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"
SODIPODI = "{http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd}"
XLINK = "{http://www.w3.org/1999/xlink}"
NUMBER = r"-?\d+(?:\.\d+)?"
PATH_D = re.compile(rf"M{NUMBER} {NUMBER}(?:C{NUMBER}(?: {NUMBER}){{5}})+")
DISC_D = re.compile(rf"M{NUMBER} {NUMBER}h0\.01")
STYLES = ["impressionist", "colorist-wash", "pointillist", "short-lines", "circles"]


def parse(painting: pv.Painting, **options) -> ET.Element:
    return ET.fromstring(painting.to_svg(**options).encode("utf-8"))


def layer_groups(root: ET.Element) -> list[ET.Element]:
    return [g for g in root if g.tag == f"{SVG}g" and g.get("id") != "canvas"]


def numbers(d: str) -> np.ndarray:
    return np.array([float(v) for v in re.findall(NUMBER, d)])


@pytest.fixture(scope="module", params=STYLES)
def painting(request, painted) -> pv.Painting:
    return painted(request.param)


def test_root_has_size_and_viewbox_in_source_pixels(painting):
    root = parse(painting)
    assert root.tag == f"{SVG}svg"
    assert (root.get("width"), root.get("height")) == (str(painting.width), str(painting.height))
    assert root.get("viewBox") == f"0 0 {painting.width} {painting.height}"


def test_physical_size_keeps_the_viewbox(impressionist):
    root = parse(impressionist, width="200mm", height="200mm")
    assert (root.get("width"), root.get("height")) == ("200mm", "200mm")
    assert root.get("viewBox") == f"0 0 {impressionist.width} {impressionist.height}"


def test_one_inkscape_layer_per_brush_directly_under_svg(painting):
    root = parse(painting)
    groups = layer_groups(root)
    assert len(groups) == len(painting.layers)
    assert all(child.tag == f"{SVG}g" for child in root)
    ids = [g.get("id") for g in root.iter() if g.get("id") is not None]
    assert len(ids) == len(set(ids))
    for number, group in enumerate(groups, start=1):
        assert group.get(f"{INKSCAPE}groupmode") == "layer"
        assert re.match(r"\d+", group.get(f"{INKSCAPE}label")).group() == str(number)
        assert not any(child.tag == f"{SVG}g" for child in group)


def test_background_is_a_locked_canvas_coloured_image_in_its_own_first_group(painting):
    first = parse(painting)[0]
    assert first.get("id") == "canvas"
    assert first.get(f"{SODIPODI}insensitive") == "true"  # Inkscape shows the layer locked
    (image,) = list(first)
    assert image.tag == f"{SVG}image"
    assert (image.get("width"), image.get("height")) == (str(painting.width),
                                                         str(painting.height))
    uri = image.get(f"{XLINK}href")
    inner = ET.fromstring(base64.b64decode(uri.split(",", 1)[1]))
    (rect,) = list(inner)
    assert rect.get("fill") == "#{:02x}{:02x}{:02x}".format(*painting.canvas)
    assert (rect.get("width"), rect.get("height")) == (str(painting.width),
                                                         str(painting.height))
    assert len(parse(painting, background=False)) == len(painting.layers)


@pytest.mark.parametrize("style", ["impressionist", "circles"])
@pytest.mark.parametrize("crop", [True, False])
def test_vpype_reads_exactly_the_brush_layers_a_path_a_stroke(painted, style, crop):
    import vpype

    painting = painted(style)
    text = painting.to_svg(width="100mm", height="100mm")
    # A disc is a dot (a ring would be cut in two by the page crop at the edge).
    document = vpype.read_multilayer_svg(io.StringIO(text), quantization=1.0, crop=crop)
    assert sorted(document.layers) == list(range(1, len(painting.layers) + 1))
    px_per_unit = 100 / 25.4 * 96 / painting.width
    for number, layer in enumerate(painting.layers, start=1):
        lines = document.layers[number]
        assert len(lines) == len(layer)  # every stroke, and no canvas outline
        assert lines.property("vp_name") == f"{number} brush {layer.radius:g}px"
        assert lines.property("vp_pen_width") == pytest.approx(
            2 * layer.radius * px_per_unit, rel=1e-3)
        dots = np.diff(layer.offsets) == 1
        lengths = np.array([np.abs(np.diff(line)).sum() for line in lines])
        assert (lengths[dots] < 0.02 * px_per_unit).all()


def test_shared_attributes_are_on_the_group(painting):
    for layer, group in zip(painting.layers, layer_groups(parse(painting)), strict=True):
        assert float(group.get("stroke-width")) == pytest.approx(2 * layer.radius, abs=0.01)
        assert group.get("stroke-linecap") == "round"
        assert group.get("stroke-linejoin") == "round"
        assert group.get("fill") == "none"
        if layer.opacity < 1:
            assert float(group.get("stroke-opacity")) == pytest.approx(layer.opacity)
            assert group.get("fill-opacity") is None  # no stroke is filled
        else:
            assert group.get("stroke-opacity") is None
        for element in group:
            assert element.get("stroke-width") is None and element.get("opacity") is None


def test_one_path_per_stroke_of_m_and_c_a_disc_a_line_0_01_long(painting):
    for layer, group in zip(painting.layers, layer_groups(parse(painting)), strict=True):
        elements = list(group)
        assert len(elements) == len(layer)
        for stroke, element in zip(layer.strokes, elements, strict=True):
            assert element.tag == f"{SVG}path"
            assert element.get("stroke") == "#{:02x}{:02x}{:02x}".format(*stroke.color)
            if len(stroke.points) == 1:  # round caps of the group's width 2 R: its disc
                assert DISC_D.fullmatch(element.get("d")), element.get("d")
            else:
                assert PATH_D.fullmatch(element.get("d")), element.get("d")
                assert element.get("d").count("C") == segment_count(len(stroke.points))


def test_path_data_is_the_exact_bezier_form_to_two_decimals(impressionist):
    group = layer_groups(parse(impressionist))[1]
    for stroke, element in zip(impressionist.layers[1].strokes, group, strict=True):
        if len(stroke.points) > 1:
            expected = to_beziers(stroke.points[None])[0].ravel()
            np.testing.assert_allclose(numbers(element.get("d")), expected, atol=0.0051)


def test_discs_sit_on_their_points():
    painting = pv.paint(np.full((24, 24, 3), 90, np.uint8), "pointillist")
    group = layer_groups(parse(painting))[0]
    for stroke, dot in zip(painting.layers[0].strokes, group, strict=True):
        x, y, length = numbers(dot.get("d"))
        np.testing.assert_allclose((x, y), stroke.points[0], atol=0.0051)
        assert length == 0.01


def test_strokes_are_written_in_drawing_order(impressionist):
    layer = impressionist.layers[0]
    group = layer_groups(parse(impressionist))[0]
    starts = [numbers(element.get("d"))[:2] for element in group]
    np.testing.assert_allclose(starts, layer.points[layer.offsets[:-1]], atol=0.0051)


def test_same_seed_gives_the_same_bytes(astronaut, tmp_path):
    first, second = tmp_path / "a.svg", tmp_path / "b.svg"
    pv.paint(astronaut, "expressionist", seed=11).to_svg(first)
    pv.paint(astronaut, "expressionist", seed=11).to_svg(second)
    assert first.read_bytes() == second.read_bytes()


def test_numbers_are_compact(impressionist):
    text = impressionist.to_svg()
    assert "clipPath" not in text
    for d in re.findall(r' d="([^"]*)"', text):
        for number in re.findall(r"[-\d.]+", d):
            assert not re.fullmatch(r"-?\d+\.\d*0|-0|-?\d+\.\d{3,}|-?\d+\.", number), number


def test_to_svg_writes_a_file_or_a_text_stream(impressionist, tmp_path):
    import io

    stream = io.StringIO()
    text = impressionist.to_svg(stream)
    impressionist.to_svg(tmp_path / "out.svg")
    assert stream.getvalue() == text == (tmp_path / "out.svg").read_text(encoding="utf-8")


@pytest.mark.parametrize("value", ["plain", 'say "hi"', "it's", """both ' and " here""",
                                   "a < b & c > d", "tab\there\nnew\rline", ""])
def test_attribute_values_are_quoted_as_the_standard_library_quotes_them(value):
    from xml.sax.saxutils import quoteattr

    from painterly_vec.strokes.svg import quote_attribute

    assert quote_attribute(value) == quoteattr(value)
    element = ET.fromstring(f"<g name={quote_attribute(value)}/>")
    assert element.get("name") == value
