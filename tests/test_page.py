"""Printed size: lengths, the SVG root, PDF pages at true size, PNGs at any resolution."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree
import zlib

import cv2
import numpy as np
import pytest

from painterly_vec.base.page import parse_length, raster_scale
from painterly_vec.errors import OptionError
from painterly_vec.export.options import PageOptions

from .exporting import export_svg, make_export

SVG = "{http://www.w3.org/2000/svg}"
INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"
SODIPODI = "{http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd}"


@pytest.mark.parametrize(("text", "mm"), [("200mm", 200), ("8in", 203.2), ("21cm", 210),
                                          ("72pt", 25.4), ("96px", 25.4), ("1.5E1mm", 15)])
def test_lengths_in_millimetres(text, mm):
    assert parse_length(text).mm == pytest.approx(mm)


@pytest.mark.parametrize("text", ["200", "2ft", "-3mm", "0mm", "mm", "ten mm"])
def test_bad_lengths_name_the_problem(text):
    with pytest.raises(OptionError, match="--size") as caught:
        parse_length(text, what="--size")
    assert "\n" not in str(caught.value)


def test_one_side_keeps_the_aspect_ratio():
    assert PageOptions.parse(size="200mm").print_size(400, 300).attributes() == ("200mm", "150mm")
    assert PageOptions.parse(size="8in").print_size(300, 400).attributes() == ("6in", "8in")
    assert PageOptions.parse(width="10cm").print_size(400, 300).attributes() == ("10cm", "7.5cm")
    assert PageOptions.parse(height="3in").print_size(400, 300).attributes() == ("4in", "3in")
    assert PageOptions.parse(dpi=300).print_size(600, 300).attributes() == ("2in", "1in")
    assert PageOptions().print_size(400, 300) is None


def test_svg_root_has_physical_size_and_source_viewbox(impressionist):
    export = make_export(impressionist.width, impressionist.height, size="200mm")
    root = ElementTree.fromstring(export_svg(export, impressionist).encode())
    w, h = impressionist.width, impressionist.height
    assert root.get("width") == "200mm"
    assert float(root.get("height")[:-2]) == pytest.approx(200 * h / w, abs=1e-3)
    assert root.get("viewBox") == f"0 0 {w} {h}"
    view = root.find(f"{SODIPODI}namedview")
    assert view is not None and view.get(f"{INKSCAPE}document-units") == "mm"
    # Layers sit directly under the root; no clipPath anywhere.
    groups = root.findall(f"{SVG}g")
    assert [g.get(f"{INKSCAPE}groupmode") for g in groups] == ["layer"] * len(groups)
    assert len({g.get("id") for g in groups}) == len(groups)
    assert root.find(f".//{SVG}clipPath") is None and root.find(f"{SVG}g/{SVG}g") is None


def test_pdf_has_the_printed_page_size_and_true_curves(impressionist, tmp_path):
    export = make_export(impressionist.width, impressionist.height, width="120mm")
    pdf = tmp_path / "p.pdf"
    export.write(export.build(impressionist), {"pdf": pdf})
    data = pdf.read_bytes()
    box = re.search(rb"/MediaBox \[ *0 0 ([\d.]+) ([\d.]+) *\]", data)
    pt_per_mm = 72 / 25.4
    assert float(box.group(1)) == pytest.approx(120 * pt_per_mm, abs=0.5)
    assert float(box.group(2)) == pytest.approx(
        120 * impressionist.height / impressionist.width * pt_per_mm, abs=0.5)
    streams = re.findall(rb"stream\r?\n(.*?)\r?\nendstream", data, re.S)
    content = b"".join(zlib.decompress(s) for s in streams if s[:1] == b"x")
    curves = re.findall(rb"(?:-?[\d.]+ ){6}c\b", content)
    assert len(curves) > impressionist.stroke_count
    # No time stamp: the same SVG gives the same bytes.
    assert b"/CreationDate (D:19700101000000Z)" in data
    export.write(export.build(impressionist), {"pdf": tmp_path / "again.pdf"})
    assert (tmp_path / "again.pdf").read_bytes() == data


def test_png_at_300_dpi_has_the_print_pixels(impressionist, tmp_path):
    export = make_export(impressionist.width, impressionist.height, size="1in",
                         dpi=300)
    png = tmp_path / "p.png"
    export.write(export.build(impressionist), {"png": png})
    image = cv2.imread(str(png))
    assert max(image.shape[:2]) == 300


def test_a_4x_render_downsampled_matches_the_1x_render(impressionist):
    small = impressionist.render().astype(np.float32)
    large = impressionist.render(scale=4)
    assert large.shape[:2] == (4 * impressionist.height, 4 * impressionist.width)
    down = cv2.resize(large, small.shape[1::-1], interpolation=cv2.INTER_AREA)
    assert np.abs(down - small).mean() < 2.0


def test_a_page_of_another_shape_is_scaled_by_its_tighter_side():
    # 160 x 120 pixels on a 200 x 50 mm page: the height fits, 120 px in 50 mm.
    page = PageOptions.parse(width="200mm", height="50mm").print_size(160, 120)
    assert page.units_per_mm(160, 120) == pytest.approx(120 / 50)
    # A PNG at 254 dpi (10 dots per mm) shows the painting 50 mm high: 500 dots.
    assert raster_scale(160, 120, page, 254) * 120 == pytest.approx(500)
