"""G-code that plots, through vpype's own command line: ``gwrite --profile painterly`` (the
profile the plugin adds), read back move by move; and the plugin's pen set, refill and
AxiDraw options."""

from __future__ import annotations

import re

import numpy as np
import pytest
import vpype
import vpype_cli
from click.testing import CliRunner

import painterly_vec as pv

from .exporting import make_export

SIZE_MM = 64.0


def run(*args: str) -> None:
    result = CliRunner().invoke(vpype_cli.cli, [str(a) for a in args], catch_exceptions=False)
    assert result.exit_code == 0, result.output


def read_gcode(text: str) -> dict:
    """The G-code's moves, pen state and layers, as a controller would run them: Z <= 0 is pen
    down; G0 and G1 moves with their pen state; the layer comments and M0 pauses in order."""
    down, x, y = False, 0.0, 0.0
    moves, layers, pauses, units, absolute, lowered = [], [], [], None, None, 0
    for line in text.splitlines():
        if match := re.match(r"\(layer \d+: (.*)\)$", line):
            layers.append(match.group(1))
        code = re.sub(r"\(.*?\)", "", line).strip()
        if not code:
            continue
        word, *rest = code.split()
        values = {w[0]: float(w[1:]) for w in rest}
        if word == "G21":
            units = "mm"
        elif word == "G90":
            absolute = True
        elif word == "M0":
            pauses.append(len(moves))
        elif word in ("G0", "G1"):
            if "Z" in values:
                lowered += values["Z"] <= 0 and not down
                down = values["Z"] <= 0
            if "X" in values or "Y" in values:
                x, y = values.get("X", x), values.get("Y", y)
                moves.append((word, x, y, down))
        else:
            assert word == "M2", line
    return {"moves": moves, "layers": layers, "pauses": pauses, "units": units,
            "absolute": absolute, "lowered": lowered, "down_at_end": down}


def expected_groups(crop, **options):
    painting = pv.paint(crop, "impressionist", seed=0)
    export = make_export(64, 64, size=f"{SIZE_MM:g}mm", **options)
    return export.build(painting).groups


@pytest.mark.parametrize("options", [
    ["--pens", "3"],
    ["--pens", "stabilo-point-88:3", "--plot-order", "--refill", "150mm"],
    pytest.param(["--pens", "sakura-pigma-micron:2", "--fill-pen", "0.8mm", "--plot-order"],
                 marks=pytest.mark.slow),
])
def test_gcode_draws_only_pen_down_inside_the_page_pen_by_pen_in_plot_order(small, tmp_path,
                                                                            options):
    path, crop = small
    out = tmp_path / "plot.gcode"
    run("painterly", path, "--size", f"{SIZE_MM:g}mm", *options,
        "gwrite", "--profile", "painterly", out)
    gcode = read_gcode(out.read_text())
    assert gcode["units"] == "mm" and gcode["absolute"] and not gcode["down_at_end"]
    moves = gcode["moves"]
    # Every drawing move (G1) is made pen down, every travel (G0) pen up.
    assert moves and all(down == (word == "G1") for word, _, _, down in moves)
    xy = np.array([(x, y) for _, x, y, _ in moves])
    assert xy.min() >= -1e-3 and xy.max() <= SIZE_MM + 1e-3
    # The pens (and refill runs) in the plot's order, a pause before each.
    keys = {"--pens": "pens", "--fill-pen": "fill_pen", "--refill": "refill"}
    given = {keys[o]: v for o, v in zip(options, [*options[1:], None], strict=True)
             if o in keys}
    groups = expected_groups(crop, plot_order="--plot-order" in options, **given)
    assert gcode["layers"] == [g.title for g in groups]
    assert len(gcode["pauses"]) == len(groups)
    assert gcode["lowered"] == sum(len(g.paths) for g in groups)
    if "--refill" in options:
        assert len(groups) > 3 and all(" run " in g.title for g in groups)


def pauses(text: str) -> list[tuple[str, str]]:
    """Each pause's pen, as a person at the plotter reads it: the name and colour in the
    comment of its ``M0`` line (the only comment there: a name never closes it early)."""
    found = []
    for line in text.splitlines():
        if line.startswith("M0"):
            comments = re.findall(r"\(([^()]*)\)", line)
            assert re.sub(r"\([^()]*\)", "", line).strip() == "M0" and len(comments) == 1, line
            name, color = re.fullmatch(r"next pen: (.+), (#[0-9a-f]{6})", comments[0]).groups()
            found.append((name, color))
    return found


@pytest.mark.parametrize("pens", ["3", "stabilo-point-88:3", "cool-gray"])
def test_every_pause_names_the_pen_and_its_colour_from_the_plugin_and_from_a_plot_svg(
        small, tmp_path, pens):
    from painterly_vec.base.hexcolors import hex_color
    from painterly_vec.cli import main

    path, crop = small
    if pens == "cool-gray":  # a name that holds the characters of a comment
        (tmp_path / "gray.toml").write_text('[[pen]]\nname = "Cool Gray (C3)"\ncolor = '
                                            '"#8a8d8f"\n[[pen]]\nname = "Ink; black"\n'
                                            'color = "#1c1c1c"\n', encoding="utf-8")
        pens = str(tmp_path / "gray.toml")
    plugin, read = tmp_path / "plugin.gcode", tmp_path / "read.gcode"
    run("painterly", path, "--size", f"{SIZE_MM:g}mm", "--pens", pens, "--plot-order",
        "gwrite", "--profile", "painterly", plugin)
    svg = tmp_path / "plot.svg"
    assert main(["paint", str(path), "-o", str(svg), "--size", f"{SIZE_MM:g}mm", "--pens",
                 pens, "--plot-order", "-q"]) == 0
    run("read", svg, "gwrite", "--profile", "painterly", read)
    groups = expected_groups(crop, pens=pens, plot_order=True)
    expected = [(g.title.replace("(", "[").replace(")", "]").replace(";", ","),
                 hex_color(g.color)) for g in groups]
    assert len(expected) >= 2 and all(name.startswith(f"{n} ") for n, (name, _) in
                                      enumerate(expected, start=1))
    assert pauses(plugin.read_text()) == expected
    assert pauses(read.read_text()) == expected
    if pens.endswith("gray.toml"):
        assert ("1 Cool Gray [C3]", "#8a8d8f") in expected


def test_y_points_up_from_the_pages_bottom_as_machines_have_it(small, tmp_path):
    path, _ = small
    svg, out = tmp_path / "plot.svg", tmp_path / "plot.gcode"
    run("painterly", path, "--size", f"{SIZE_MM:g}mm", "--pens", "1", "write", svg,
        "gwrite", "--profile", "painterly", out)
    document = vpype.read_multilayer_svg(str(svg), quantization=0.1)
    first = document.layers[1].lines[0][0] / (96 / 25.4)
    _, x, y, _ = read_gcode(out.read_text())["moves"][0]
    assert (x, y) == pytest.approx((first.real, SIZE_MM - first.imag), abs=2e-3)


def test_one_file_per_pen_with_forlayer_and_settings_with_d(small, tmp_path):
    path, _ = small
    run("painterly", path, "--size", f"{SIZE_MM:g}mm", "--pens", "3", "forlayer", "gwrite",
        "--profile", "painterly", "-d", "pen_up", "M5", "-d", "pen_down", "M3 S1000",
        "-d", "feed", "1200", str(tmp_path / "pen_%_lid%.gcode"), "end")
    files = sorted(tmp_path.glob("pen_*.gcode"))
    assert [f.name for f in files] == ["pen_1.gcode", "pen_2.gcode", "pen_3.gcode"]
    for number, file in enumerate(files, start=1):
        text = file.read_text()
        assert re.findall(r"\(layer \d+: (\d+) ", text) == [str(number)]
        assert "M3 S1000" in text and "M5" in text and "Z" not in text
        assert all(line.endswith("F1200") for line in text.splitlines()
                   if line.startswith("G1 X"))


def test_a_profile_of_the_same_name_already_configured_is_kept():
    from painterly_vec.cli.vpype_plugin import add_gcode_profiles

    profiles = vpype.config_manager.config["gwrite"]
    ours = profiles["painterly"]
    try:
        profiles["painterly"] = {"segment": "mine"}
        add_gcode_profiles()
        assert profiles["painterly"] == {"segment": "mine"}
    finally:
        profiles["painterly"] = ours
    assert "pen_down" in ours["default_values"]


def test_the_plugin_takes_pen_sets_refills_a_well_and_axidraw_names(small):
    path, crop = small
    document = vpype_cli.execute(
        f"painterly {path} --size 64mm --pens tombow-dual-brush:3 --plot-order --refill 300mm "
        "--well 70mm,5mm --axidraw --speed 30 --pen-height 20")
    groups = expected_groups(crop, pens="tombow-dual-brush:3", plot_order=True,
                             refill="300mm", well="70mm,5mm", axidraw=True, speed=30,
                             pen_height=20)
    names = [document.layers[n].property("vp_name") for n in sorted(document.layers)]
    assert names == [g.title for g in groups]
    assert names[0].startswith("1+S14+H20 ") and all(n.startswith("!") for n in names[1:])
    # A dip at the well (70 mm, 5 mm) opens the pen's layer.
    first = document.layers[1].lines[0] / (96 / 25.4)
    assert np.abs(first.mean() - complex(70, 5)) < 0.3
    assert len(document.layers[1]) == len(groups[0].paths)


@pytest.mark.parametrize(("options", "message"), [
    (["--plot-order"], "--plot-order applies to plots"),
    (["--pens", "2", "--well", "1,1"], "--well applies to refills"),
    (["--pens", "crayons:3"], "unknown pen set 'crayons'"),
])
def test_the_plugins_bad_options_are_usage_errors(small, options, message):
    path, _ = small
    result = CliRunner().invoke(vpype_cli.cli, ["painterly", str(path), *options, "stat"])
    assert result.exit_code == 2 and message in result.output
    assert "Traceback" not in result.output
