"""Our SVG as other renderers see it: rsvg-convert and Inkscape must agree with cairosvg.

.ci/run installs both; elsewhere a missing tool skips its test, but under CI it fails, so that
a broken install cannot pass for a green run.
"""

from __future__ import annotations

import os
import shutil
import subprocess

import cairosvg
import cv2
import numpy as np
import pytest

import painterly_vec as pv

from .exporting import export_svg, make_export


def tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        if os.environ.get("CI"):
            pytest.fail(f"{name} is missing; .ci/run should have installed it")
        pytest.skip(f"{name} is not installed")
    return path


def decode(png: bytes) -> np.ndarray:
    return cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR).astype(np.float32)


RENDERERS = {
    "rsvg-convert": lambda exe, svg, out, w, h: [exe, "-w", str(w), "-h", str(h),
                                                  "-b", "white", "-o", str(out), str(svg)],
    "inkscape": lambda exe, svg, out, w, h: [exe, str(svg), "--export-type=png",
                                             f"--export-filename={out}",
                                             f"--export-width={w}", f"--export-height={h}",
                                             "--export-background=white",
                                             "--export-background-opacity=1"],
}


@pytest.fixture(scope="module")
def svgs(impressionist):
    made = {}
    for name, options in {"painting": {"size": "60mm"},
                          "pens": {"pens": "4", "plot_order": True, "fill_pen": "0.3mm"}}.items():
        export = make_export(impressionist.width, impressionist.height, **options)
        made[name] = export_svg(export, impressionist)
    # A coloured canvas showing between the finest strokes: the canvas layer must be drawn.
    made["canvas"] = canvas_painting(impressionist).to_svg()
    return made


def canvas_painting(painting: pv.Painting) -> pv.Painting:
    return pv.Painting(painting.width, painting.height, (40, 90, 160), painting.layers[-1:])


def test_the_canvas_is_drawn_as_our_own_renderer_draws_it(svgs, impressionist):
    painting = canvas_painting(impressionist)
    ours = painting.render(scale=2.0).astype(np.float32)[..., ::-1]
    theirs = decode(cairosvg.svg2png(bytestring=svgs["canvas"].encode(),
                                     output_width=ours.shape[1], output_height=ours.shape[0]))
    assert np.abs(ours - theirs).mean() < 2.0


@pytest.mark.parametrize("kind", ["painting", "pens", "canvas"])
@pytest.mark.parametrize("renderer", sorted(RENDERERS))
def test_other_renderers_draw_the_same_picture(svgs, impressionist, tmp_path, renderer, kind):
    exe = tool(renderer)
    w, h = 2 * impressionist.width, 2 * impressionist.height
    source, out = tmp_path / "in.svg", tmp_path / "out.png"
    source.write_text(svgs[kind])
    env = dict(os.environ, HOME=str(tmp_path))  # Inkscape writes its settings under HOME
    subprocess.run(RENDERERS[renderer](exe, source, out, w, h), check=True, env=env,
                   capture_output=True, timeout=120)
    theirs = decode(out.read_bytes())
    ours = decode(cairosvg.svg2png(bytestring=svgs[kind].encode(), output_width=w,
                                   output_height=h, background_color="white"))
    assert theirs.shape == ours.shape
    assert np.abs(ours - 255).mean() > 20  # a picture, not a blank page
    assert np.abs(theirs - ours).mean() < 2.0


TRUE_SIZE = {
    "rsvg-convert": lambda exe, svg, out: [exe, "-o", str(out), str(svg)],
    "inkscape": lambda exe, svg, out: [exe, str(svg), "--export-type=png",
                                       f"--export-filename={out}"],
}


@pytest.mark.parametrize("renderer", sorted(TRUE_SIZE))
def test_other_renderers_open_it_at_true_size(svgs, tmp_path, renderer):
    # Both render at 96 dots per inch by default: 60 mm is 227 pixels.
    exe = tool(renderer)
    source, out = tmp_path / "in.svg", tmp_path / "out.png"
    source.write_text(svgs["painting"])
    subprocess.run(TRUE_SIZE[renderer](exe, source, out), check=True, capture_output=True,
                   env=dict(os.environ, HOME=str(tmp_path)), timeout=120)
    assert decode(out.read_bytes()).shape[1] == round(60 / 25.4 * 96)


def test_the_comparison_sees_a_one_pixel_shift(svgs, impressionist):
    # The bound above must catch a real fault: the same SVG drawn one source pixel off.
    w, h = 2 * impressionist.width, 2 * impressionist.height
    text = svgs["painting"]
    box = f'viewBox="0 0 {impressionist.width}'
    shifted = text.replace(box, box.replace("0 0", "1 0"))
    assert shifted != text
    images = [decode(cairosvg.svg2png(bytestring=t.encode(), output_width=w, output_height=h,
                                      background_color="white")) for t in (text, shifted)]
    assert np.abs(images[0] - images[1]).mean() > 2.0


def test_the_pdf_drawn_from_the_strokes_shows_what_the_svg_shows(impressionist, tmp_path):
    """The PDF is drawn from the strokes, not from the SVG: Inkscape's reading of it must show
    what cairosvg shows of the SVG, on a page of another shape too (the painting fitted and
    centred, as the SVG's viewBox puts it)."""
    exe = tool("inkscape")
    w, h = impressionist.width, impressionist.height
    export = make_export(w, h, width=f"{2 * w}px", height=f"{h}px")  # a wide page
    pdf, out = tmp_path / "page.pdf", tmp_path / "page.png"
    svg = export.write(export.build(impressionist), {"pdf": pdf}, keep=("svg",))["svg"].decode()
    subprocess.run([exe, str(pdf), "--export-type=png", f"--export-filename={out}",
                    "--export-dpi=96", "--export-background=white",
                    "--export-background-opacity=1"], check=True, capture_output=True,
                   timeout=120)
    page = decode(out.read_bytes())
    expected = decode(cairosvg.svg2png(bytestring=svg.encode(), output_width=2 * w,
                                       output_height=h, background_color="white"))
    assert page.shape == expected.shape
    difference = np.abs(page - expected)
    assert difference.mean() < 2.0, difference.mean()
    margin = w // 2  # the page's middle holds the painting, not its left edge
    assert np.abs(page[:, margin : margin + w, ::-1].mean(axis=(0, 1)) -
                  impressionist.render().mean(axis=(0, 1))).max() < 2.0


def test_outputs_made_together_are_those_made_one_by_one(impressionist, monkeypatch):
    """The PNG's bottom band renders in a child process beside the other outputs: the same
    bytes, its errors the caller's."""
    export = make_export(impressionist.width, impressionist.height, size="80mm")
    kinds = ("svg", "png", "pdf", "json")
    together = export.encode(impressionist, kinds)
    assert list(together) == list(kinds)
    for kind in kinds:
        assert export.encode(impressionist, (kind,))[kind] == together[kind], kind

    def broken(*_args, **_options):
        raise MemoryError("no room for the PNG")

    import painterly_vec.strokes.raster as raster

    monkeypatch.setattr(raster, "layer_rows", broken)
    with pytest.raises(MemoryError, match="no room for the PNG"):
        export.encode(impressionist, kinds)
