"""The command line's output options: what they write, and bad input refused before writing."""

from __future__ import annotations

import re

import cv2
import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.cli import main


@pytest.fixture(scope="module")
def photo(tmp_path_factory, astronaut):
    path = tmp_path_factory.mktemp("in") / "astronaut.png"
    cv2.imwrite(str(path), astronaut[..., ::-1])
    return path


@pytest.fixture(scope="module")
def flat(tmp_path_factory):
    path = tmp_path_factory.mktemp("in") / "flat.png"
    cv2.imwrite(str(path), np.full((48, 64, 3), 90, np.uint8))
    return path


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    return code, capsys.readouterr().err


def test_paint_writes_svg_json_pdf_png_and_render_converts_the_json(photo, tmp_path, capsys):
    svg, data = tmp_path / "a.svg", tmp_path / "a.json"
    code, _ = run(capsys, "paint", photo, "-o", svg, "--json", data, "--size", "100mm",
                  "--pdf", tmp_path / "a.pdf", "-q")
    assert code == 0 and (tmp_path / "a.pdf").stat().st_size > 0
    again = tmp_path / "again.svg"
    assert run(capsys, "render", data, "-o", again)[0] == 0  # the data keeps the print size
    assert again.read_bytes() == svg.read_bytes()
    assert run(capsys, "render", data, "-o", again, "--width", "50mm")[0] == 0
    assert 'width="50mm"' in again.read_text()
    png = tmp_path / "big.png"
    assert run(capsys, "render", svg, "-o", png, "--dpi", "254")[0] == 0
    assert cv2.imread(str(png)).shape[1] == 1000  # 100 mm at 10 dots per mm
    pdf = tmp_path / "from-svg.pdf"
    assert run(capsys, "render", svg, "-o", pdf)[0] == 0
    assert pdf.read_bytes()[:5] == b"%PDF-"


def test_plot_order_prints_the_travel_cut(photo, tmp_path, capsys):
    code, err = run(capsys, "paint", photo, "-o", tmp_path / "p.svg", "--pens", "4",
                    "--plot-order")
    assert code == 0
    travel = re.search(r"pen-up travel ([\d.]+) (m|mm) as painted -> ([\d.]+) (m|mm) in plot", err)
    metres = [float(travel.group(i)) / (1000 if travel.group(i + 1) == "mm" else 1)
              for i in (1, 3)]
    assert metres[0] > 5 * metres[1]


def bad_pen_file(tmp_path, text):
    path = tmp_path / "pens.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(("options", "message"), [
    (["--size", "2ft"], "unknown unit 'ft'"),
    (["--width", "10"], "needs a unit"),
    (["--fill-pen", "0.5furlong"], "unknown unit"),
    (["--pens", "{bad_colour}"], "colour '#12zz00' is not #rrggbb"),
    (["--pens", "{no_pens}"], "defines no pens"),
    (["--pens", "{missing}"], "does not exist"),
])
def test_bad_output_options_fail_on_one_line_and_write_nothing(photo, tmp_path, capsys,
                                                              options, message):
    files = {"bad_colour": bad_pen_file(tmp_path, '[[pen]]\nname = "ink"\ncolor = "#12zz00"\n'),
             "missing": tmp_path / "nope.toml"}
    files["no_pens"] = tmp_path / "empty.toml"
    files["no_pens"].write_text('title = "no pens here"\n')
    options = [o.format(**files) for o in options]
    out = tmp_path / "out"
    out.mkdir()
    code, err = run(capsys, "paint", photo, "-o", out / "a.svg", "--png", out / "a.png",
                    "--json", out / "a.json", *options)
    assert code != 0
    assert err.count("\n") == 1 and message in err
    assert list(out.iterdir()) == []


def test_more_pens_than_colours_fails_and_writes_nothing(flat, tmp_path, capsys):
    code, err = run(capsys, "paint", flat, "-o", tmp_path / "a.svg", "--pens", "3")
    assert code == 2 and err.count("\n") == 1 and "more pens than the 1 distinct" in err
    assert not (tmp_path / "a.svg").exists()


def test_render_refuses_a_file_that_is_not_ours(tmp_path, capsys):
    other = tmp_path / "other.json"
    other.write_text('{"type": "FeatureCollection", "features": []}')
    code, err = run(capsys, "render", other, "-o", tmp_path / "x.png")
    assert code == 1 and err.count("\n") == 1 and "not a painterly-vec stroke file" in err
    text = tmp_path / "notes.svg"
    text.write_text("just words")
    code, err = run(capsys, "render", text, "-o", tmp_path / "x.png")
    assert code == 1 and err.count("\n") == 1 and "not an SVG file" in err
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("option", [["--size", "200"], ["--dpi", "0"], ["--pens", "0"],
                                    ["--size", "200mm", "--width", "100mm"]])
def test_bad_option_values_are_usage_errors(tmp_path, capsys, option):


    source = tmp_path / "in.png"
    cv2.imwrite(str(source), np.full((16, 16, 3), 128, np.uint8))
    code = main(["paint", str(source), "-o", str(tmp_path / "out.svg"), *option])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "out.svg").exists()


@pytest.mark.parametrize("option", [["--pens", "²"], ["--pens", "3.0"], ["--pens", "-2"]])
def test_bad_pen_counts_are_usage_errors(tmp_path, capsys, option):


    source = tmp_path / "in.png"
    cv2.imwrite(str(source), np.full((16, 16, 3), 128, np.uint8))
    assert main(["paint", str(source), "-o", str(tmp_path / "out.svg"), *option]) == 2
    assert "number of pens" in capsys.readouterr().err


def test_render_refuses_a_png_larger_than_cairo_draws(tmp_path, capsys):


    source = tmp_path / "in.png"
    cv2.imwrite(str(source), np.full((16, 16, 3), 128, np.uint8))
    svg = tmp_path / "p.svg"
    assert main(["paint", str(source), "-o", str(svg), "--size", "100mm", "-q"]) == 0
    assert main(["render", str(svg), "-o", str(tmp_path / "big.png"), "--dpi", "200000"]) == 2
    err = capsys.readouterr().err
    assert "too large" in err and err.count("\n") == 1
    assert not (tmp_path / "big.png").exists()


@pytest.mark.parametrize("option", [["--dpi", "inf"], ["--dpi", "-5"], ["--size", "1e-5mm"],
                                    ["--size", "1e400mm"]])
def test_sizes_and_resolutions_out_of_range_are_refused(tmp_path, capsys, option):
    source = tmp_path / "in.png"
    cv2.imwrite(str(source), np.full((16, 16, 3), 128, np.uint8))
    code = main(["paint", str(source), "-o", str(tmp_path / "o.svg"), "--png",
                 str(tmp_path / "o.png"), *option])
    assert code == 2 and capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "o.svg").exists()


def test_layer_previews_never_overwrite_the_input(tmp_path, capsys):
    folder = tmp_path / "layers"
    folder.mkdir()
    source = folder / "layer_1.png"
    cv2.imwrite(str(source), np.full((16, 16, 3), 128, np.uint8))
    before = source.read_bytes()
    code = main(["paint", str(source), "-o", str(tmp_path / "o.svg"), "--layers-dir",
                 str(folder)])
    assert code == 2 and "the input" in capsys.readouterr().err
    assert source.read_bytes() == before


@pytest.mark.parametrize(("options", "dpi"), [
    (["--dpi", "300"], 300.0), (["--size", "100mm", "--dpi", "150"], 150.0),
    (["--size", "64mm"], 25.4), ([], None)])  # 64 pixels on 64 mm: 25.4 a printed inch
def test_the_png_records_its_printed_resolution(small, tmp_path, options, dpi):
    from PIL import Image

    photo, _ = small
    png = tmp_path / "a.png"
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--png", str(png), "-q",
                 *options]) == 0
    with Image.open(png) as image:
        found = image.info.get("dpi")
    if dpi is None:
        assert found is None
    else:
        # PNG counts whole pixels a metre: within half of one, 0.0127 a printed inch.
        assert found is not None and abs(found[0] - dpi) < 0.013 and found[0] == found[1]


def test_the_summary_names_every_output_and_says_each_pen_once(small, tmp_path, capsys):
    photo, _ = small
    outputs = {"-o": tmp_path / "a.svg", "--png": tmp_path / "a.png",
               "--emphasis-out": tmp_path / "map.png", "--timelapse": tmp_path / "t.gif",
               "--animated-svg": tmp_path / "animated.svg"}
    args = [item for flag, path in outputs.items() for item in (flag, str(path))]
    assert main(["paint", str(photo), *args, "--emphasis", "auto", "--size", "50mm",
                 "--pens", "2", "--timelapse-seconds", "1"]) == 0
    err = capsys.readouterr().err
    summary = next(line for line in err.splitlines() if " strokes in " in line)
    assert all(str(path) in summary for path in outputs.values()), summary
    assert "pen 1 pen 1" not in err and "  pen 1 (#" in err


def test_a_batch_with_nothing_to_paint_gives_no_rate(small, tmp_path, capsys):
    photo, _ = small
    out = tmp_path / "out"
    assert main(["batch", str(photo), "-o", str(out), "--workers", "1"]) == 0
    assert "images/s" in capsys.readouterr().err
    assert main(["batch", str(photo), "-o", str(out), "--workers", "1"]) == 0
    err = capsys.readouterr().err
    assert "0 painted, 1 skipped" in err and "images/s" not in err


def test_every_file_a_run_writes_is_written_with_the_others_or_not_at_all(small, tmp_path,
                                                                          capsys, monkeypatch):
    import painterly_vec.export.timelapse as timelapse

    photo, _ = small
    layers, emphasis = tmp_path / "layers", tmp_path / "map.png"
    written = [tmp_path / "a.svg", tmp_path / "a.png", emphasis, tmp_path / "t.gif",
               tmp_path / "self.svg"]
    command = ["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--png", str(tmp_path / "a.png"),
               "--layers-dir", str(layers), "--emphasis", "auto", "--emphasis-out",
               str(emphasis), "--timelapse", str(tmp_path / "t.gif"), "--animated-svg",
               str(tmp_path / "self.svg"), "--timelapse-seconds", "0.2", "-q"]
    encode = timelapse.encode_timelapse

    def disk_full_halfway(painting, path, plan, hold, on_frame=None):  # fails after some frames
        path.write_bytes(b"GIF89a")
        raise OSError(28, "No space left on device", str(path))

    with monkeypatch.context() as patched:
        patched.setattr(timelapse, "encode_timelapse", disk_full_halfway)
        assert main(command) == 1
    err = capsys.readouterr().err
    assert "No space left" in err and "t.gif" in err and ".tmp" not in err
    assert not any(path.exists() for path in written) and not layers.exists()
    assert list(tmp_path.iterdir()) == []  # no temporary, nor the folder made for the layers
    assert timelapse.encode_timelapse is encode
    assert main(command) == 0  # and with room, all of them
    assert sorted(p.name for p in layers.iterdir()) == ["layer_1.png", "layer_2.png",
                                                        "layer_3.png"]
    assert all(path.is_file() for path in written)


def test_a_write_that_fails_takes_away_the_pen_previews_folder_it_made(small, tmp_path):
    from painterly_vec.export import Export, OutputOptions

    _, crop = small
    export = Export.prepare(OutputOptions.parse(pens="2"), crop.shape[1], crop.shape[0],
                            pen_previews=True)
    plot = export.build(pv.paint(crop, "impressionist"))
    previews = tmp_path / "pens"
    with pytest.raises(OSError):  # the SVG's folder is missing
        export.write(plot, {"svg": tmp_path / "missing" / "a.svg"}, pen_previews=previews)
    assert list(tmp_path.iterdir()) == []
    export.write(plot, {"svg": tmp_path / "a.svg"}, pen_previews=previews)
    assert len(list(previews.iterdir())) == 2 and (tmp_path / "a.svg").is_file()
