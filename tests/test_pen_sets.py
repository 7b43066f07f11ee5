"""Built-in pen sets, ``--pens SET`` and ``--pens SET:K``: the K pens chosen by CIEDE2000."""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.cli import main
from painterly_vec.errors import OptionError
from painterly_vec.plot.pen_sets import (
    PenPick,
    builtin_pen_set_names,
    load_pen_set,
    parse_pens,
    pen_set_path,
    pen_set_text,
)
from painterly_vec.plot.pens import load_pens, to_lab
from painterly_vec.plot.pick import choose_pens, mean_difference, preview

from .conftest import small_photo
from .exporting import export_svg, make_export

SVG = "{http://www.w3.org/2000/svg}"


def test_at_least_four_real_sets_ship_each_naming_its_source_and_honest_about_it():
    names = builtin_pen_set_names()
    assert len(names) >= 4
    assert {"stabilo-point-88", "staedtler-triplus-fineliner", "sakura-pigma-micron"} <= set(
        names)
    for name in names:
        pen_set = load_pen_set(name)
        assert pen_set.description and pen_set.source and pen_set.name
        assert len(pen_set.pens) >= 12, name
        assert len({p.name for p in pen_set.pens}) == len(pen_set.pens), name
        assert len({p.color for p in pen_set.pens}) == len(pen_set.pens), name
        assert all(p.width_mm and 0.1 <= p.width_mm <= 5 for p in pen_set.pens), name
        text = pen_set_text(name)
        assert "published colour chart" in text and "approximat" in text, name
        # Lightest ink first: the order the pens plot in.
        lightness = to_lab(np.array([p.color for p in pen_set.pens]))[:, 0]
        assert np.all(np.diff(lightness) <= 0), name
        # The file is an ordinary pen file.
        assert load_pens(pen_set_path(name)) == pen_set.pens


@pytest.mark.parametrize(("text", "expected"), [
    ("4", 4), (" 12 ", 12), ("stabilo-point-88", 18), ("Stabilo Point 88", 18),
    ("stabilo_point_88:99", 18)])
def test_pens_takes_a_count_or_a_whole_set(text, expected):
    pens = parse_pens(text)
    assert (pens if isinstance(pens, int) else len(pens)) == expected


def test_pens_set_colon_k_asks_for_a_choice(tmp_path):
    pick = parse_pens("sakura-pigma-micron:5")
    assert isinstance(pick, PenPick) and pick.count == 5
    assert pick.pens == load_pen_set("sakura-pigma-micron").pens
    path = tmp_path / "mine.toml"
    path.write_text("".join(f'[[pen]]\nname = "p{i}"\ncolor = "#{i:02x}2040"\n'
                            for i in range(4)))
    pick = parse_pens(f"{path}:2")
    assert isinstance(pick, PenPick) and pick.count == 2 and len(pick.pens) == 4


@pytest.mark.parametrize(("text", "message"), [
    ("0", "must be a number of pens"), ("-2", "must be a number of pens"),
    ("nope", "unknown pen set 'nope'; built-in sets: copic-ciao"),
    ("stabilo-point-88:0", "choose at least one pen"),
    ("../x", "must be a number of pens, a built-in pen set, or a .toml pen file"),
    ("missing.toml:3", "does not exist"),
])
def test_bad_pens_are_refused(text, message):
    with pytest.raises(OptionError, match=message.replace(".", r"\.").replace("(", r"\(")):
        parse_pens(text)


def test_the_choice_beats_the_first_k_pens_and_kmeans_snapped_and_is_deterministic(
        impressionist):
    pens = load_pen_set("staedtler-triplus-fineliner").pens
    choice = choose_pens(impressionist, pens, 5, seed=1)
    assert len(choice.pens) == 5 and list(choice.index) == sorted(choice.index)
    assert choice.difference <= choice.first and choice.difference <= choice.kmeans
    assert choice.difference < choice.first - 1  # the lightest five paint a photo poorly
    assert choose_pens(impressionist, pens, 5, seed=1) == choice
    # The sum over colours is the mean CIEDE2000 of the preview image itself.
    scale = min(1.0, 256 / max(impressionist.width, impressionist.height))
    painting = impressionist.render(scale=scale)
    image = preview(impressionist, choice.pens, scale=scale)
    assert mean_difference(painting, image) == pytest.approx(choice.difference, rel=1e-6)
    # No other five of the set do better by a single swap.
    for out in choice.index:
        for into in set(range(len(pens))) - set(choice.index):
            swapped = tuple(pens[i] for i in sorted(set(choice.index) - {out} | {into}))
            other = mean_difference(painting, preview(impressionist, swapped, scale=scale))
            assert other >= choice.difference - 1e-6


def test_one_pen_of_a_set_is_the_single_pen_nearest_the_painting(impressionist):
    pens = load_pen_set("stabilo-point-88").pens
    choice = choose_pens(impressionist, pens, 1)
    scale = min(1.0, 256 / max(impressionist.width, impressionist.height))
    painting = impressionist.render(scale=scale)
    alone = [mean_difference(painting, preview(impressionist, (pen,), scale=scale))
             for pen in pens]
    assert len(choice.pens) == 1 and choice.pens[0] == pens[int(np.argmin(alone))]
    assert choice.difference == pytest.approx(min(alone), rel=1e-6)


def test_a_plot_of_set_colon_k_uses_the_chosen_pens(impressionist):
    export = make_export(impressionist.width, impressionist.height,
                         pens="stabilo-point-88:4", size="100mm")
    root = ElementTree.fromstring(export_svg(export, impressionist).encode())
    chosen = choose_pens(impressionist, load_pen_set("stabilo-point-88").pens, 4)
    strokes = [g.get("stroke") for g in root.findall(f"{SVG}g")]
    inks = ["#{:02x}{:02x}{:02x}".format(*p.color) for p in chosen.pens]
    assert strokes and set(strokes) <= set(inks)
    assert strokes == [ink for ink in inks if ink in strokes]  # in the set's order


def test_the_pens_command_lists_and_shows_the_sets(capsys):
    assert main(["pens"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == builtin_pen_set_names()
    assert all("STABILO point 88: 18 fineliners, 0.4 mm" in line for line in lines
               if line.startswith("stabilo"))
    assert main(["pens", "show", "copic-ciao"]) == 0
    assert capsys.readouterr().out == pen_set_text("copic-ciao")
    assert main(["pens", "show", "crayons"]) == 2
    assert "unknown pen set 'crayons'" in capsys.readouterr().err


def test_paint_with_a_set_colon_k(tmp_path, capsys, astronaut):
    import cv2

    photo = tmp_path / "p.png"
    cv2.imwrite(str(photo), np.ascontiguousarray(astronaut[20:84, 30:94, ::-1]))
    svg = tmp_path / "p.svg"
    assert main(["paint", str(photo), "-o", str(svg), "--pens", "tombow-dual-brush:3",
                 "--size", "64mm"]) == 0
    err = capsys.readouterr().err
    labels = [g.get("{http://www.inkscape.org/namespaces/inkscape}label")
              for g in ElementTree.parse(svg).getroot().findall(f"{SVG}g")]
    names = {p.name for p in load_pen_set("tombow-dual-brush").pens}
    assert 1 <= len(labels) <= 3 and all(label.split(" ", 1)[1] in names for label in labels)
    assert "2.00 mm" in err  # the set's width


@pytest.mark.parametrize("name", builtin_pen_set_names())
def test_k_pens_of_a_set_are_k_pens_numbered_from_1_without_a_gap_or_fewer_said_why(name):
    from painterly_vec.export.options import OutputOptions
    from painterly_vec.export.outputs import Export

    for photo in ("chelsea", "coffee"):
        painting = pv.paint(small_photo(photo, 160), "impressionist", seed=0)
        options = OutputOptions.parse(size="100mm", pens=f"{name}:6", axidraw=True)
        plot = Export.prepare(options, painting.width, painting.height).build(painting)
        numbers = [group.number for group in plot.groups]
        assert numbers == list(range(1, len(numbers) + 1)), (photo, numbers)
        assert not plot.idle
        drawn = {group.name for group in plot.groups}
        notes = plot.pen_notes()
        if len(drawn) < 6:  # only when no other pen of the set is nearest any colour on top
            assert notes == [f"{len(drawn)} of the 6 pens asked for draw: any other pen of the "
                             f"set would take no stroke (one of these {len(drawn)} is nearer "
                             "every visible stroke's colour)"]
        else:
            assert len(drawn) == 6 and notes == []
        assert plot.groups[0].title.startswith("1 ")  # AxiDraw's layer numbers too


def test_fewer_pens_draw_only_when_no_other_pen_of_the_set_is_nearest_a_colour(tmp_path):
    from painterly_vec.export.options import OutputOptions
    from painterly_vec.export.outputs import Export

    # Strokes of three colours; a set of a red, a green, a blue and three pens each farther
    # from every one of those colours than one of the first three.
    colors = [(250, 10, 10), (10, 240, 10), (10, 10, 250)]
    strokes = [pv.Stroke(np.array([[10.0 + 30 * i, 20.0], [25.0 + 30 * i, 60.0]]), color,
                         radius=6.0, opacity=1.0) for i, color in enumerate(colors)]
    painting = pv.Painting(100, 80, (255, 255, 255), (pv.Layer.from_strokes(strokes),))
    inks = {"red": "#ff0000", "grey": "#808080", "green": "#00ff00", "blue": "#0000ff",
            "white": "#ffffff", "black": "#000000"}
    path = tmp_path / "six.toml"
    path.write_text("".join(f'[[pen]]\nname = "{name}"\ncolor = "{ink}"\n'
                            for name, ink in inks.items()))
    pens = load_pens(path)
    assert [pen.name for pen in choose_pens(painting, pens, 5).pens] == ["red", "green", "blue"]
    assert len(choose_pens(painting, pens, 2).pens) == 2
    options = OutputOptions.parse(size="50mm", pens=f"{path}:5")
    plot = Export.prepare(options, painting.width, painting.height).build(painting)
    assert [group.name for group in plot.groups] == ["red", "green", "blue"]
    assert plot.pen_notes() == ["3 of the 5 pens asked for draw: any other pen of the set "
                                "would take no stroke (one of these 3 is nearer every visible "
                                "stroke's colour)"]
