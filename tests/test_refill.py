"""Refills (runs of at most so much pen-down, a paint well's dips), AxiDraw's layer names, and
``--plot-order`` refused where it would change the picture."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest
import vpype

from painterly_vec.cli import main
from painterly_vec.errors import OptionError
from painterly_vec.plot.flatten import pen_down_lengths
from painterly_vec.plot.paths import pen_up_travel
from painterly_vec.plot.refill import DIP_ID, split_runs

from .exporting import export_svg, make_export

SVG = "{http://www.w3.org/2000/svg}"
LABEL = "{http://www.inkscape.org/namespaces/inkscape}label"
NS = {"plot": "urn:painterly-vec:plot-statistics", "svg": "http://www.w3.org/2000/svg"}


def export(painting, **options):
    return make_export(painting.width, painting.height, size="100mm", **options)


def test_split_runs_never_passes_the_length_but_for_a_path_longer_than_it():
    lengths = np.array([3.0, 4.0, 2.0, 9.0, 1.0, 1.0, 12.0, 0.5])
    run = split_runs(lengths, 8.0)
    assert run.tolist() == [0, 0, 1, 2, 3, 3, 4, 5]
    totals = np.bincount(run, weights=lengths)
    assert all(total <= 8.0 or np.sum(run == k) == 1 for k, total in enumerate(totals))


@pytest.mark.slow
def test_without_a_well_each_run_is_a_layer_of_the_same_paths_in_plot_order(impressionist):
    whole = export(impressionist, pens="3", plot_order=True).build(impressionist).groups
    refilled = export(impressionist, pens="3", plot_order=True,
                      refill="150mm").build(impressionist).groups
    assert [g.number for g in refilled] == list(range(1, len(refilled) + 1))
    assert len(refilled) > len(whole)
    per_mm = export(impressionist, pens="3").units_per_mm
    for group in whole:
        runs = [g for g in refilled if g.pen == group.number]
        assert [g.run for g in runs] == [(k, len(runs)) for k in range(1, len(runs) + 1)]
        assert all(g.title == f"{g.number} {g.name} run {g.run[0]}/{g.run[1]}" for g in runs)
        # The same paths, in the same order, none cut.
        assert np.array_equal(np.concatenate([g.paths.points for g in runs]),
                              group.paths.points)
        for g in runs:
            down = pen_down_lengths(g.paths) / per_mm
            assert down.sum() <= 150 + 1e-9 or len(g.paths) == 1


def test_with_a_well_every_run_starts_with_a_dip_in_the_pens_layer(impressionist):
    plain = export(impressionist, pens="3", plot_order=True)
    wet = export(impressionist, pens="3", plot_order=True, refill="150mm", well="-10mm,20mm")
    dry_plot, wet_plot = plain.build(impressionist), wet.build(impressionist)
    whole, travel = dry_plot.groups, dry_plot.travel
    groups, wet_travel = wet_plot.groups, wet_plot.travel
    per_mm = plain.units_per_mm
    assert [g.number for g in groups] == [g.number for g in whole]
    for group, dry in zip(groups, whole, strict=True):
        paths = group.paths
        dips = np.nonzero(paths.ids == DIP_ID)[0]
        assert dips[0] == 0 and len(dips) >= 2
        centres = np.array([paths.points[paths.offsets[i]:paths.offsets[i + 1]].mean(axis=0)
                            for i in dips]) / per_mm
        assert np.allclose(centres, [-10, 20], atol=0.3)
        # Between dips, at most 150 mm of the pen's own paths, in the dry plot's order.
        bounds = np.append(dips, len(paths))
        lengths = pen_down_lengths(paths) / per_mm
        for start, stop in zip(bounds[:-1], bounds[1:], strict=True):
            assert lengths[start + 1 : stop].sum() <= 150 + 1e-9 or stop - start == 2
        strokes = paths.take(np.nonzero(paths.ids != DIP_ID)[0])
        assert np.array_equal(strokes.points, dry.paths.points)
    # The travel counts the trips to the well, and so do the statistics and the time.
    assert wet_travel.after > travel.after
    stats, dry_stats = wet_plot.stats, dry_plot.stats
    assert stats.up_mm == pytest.approx(wet_travel.after, rel=1e-6)
    assert stats.refills == sum(p.dips for p in stats.pens) > 0
    assert stats.seconds > dry_stats.seconds
    assert [p.strokes for p in stats.pens] == [p.strokes for p in dry_stats.pens]
    assert "refills" in stats.lines()[0] and "dips at the well" in stats.lines()[1]


def test_axidraw_names_pause_before_every_pen_and_run_and_vpype_reads_the_numbers(
        impressionist, tmp_path):
    plot = export(impressionist, pens="3", refill="200mm", axidraw=True, speed=44.2,
                  pen_height=35)
    text = export_svg(plot, impressionist)
    labels = [g.get(LABEL) for g in ElementTree.fromstring(text.encode()).findall(f"{SVG}g")]
    assert len(labels) > 3
    assert labels[0].startswith("1+S20+H35 ")
    for number, label in enumerate(labels[1:], start=2):
        assert re.fullmatch(rf"!{number}\+S20\+H35 \S.* run \d+/\d+|!{number}\+S20\+H35 .*",
                            label)
    path = tmp_path / "plot.svg"
    path.write_text(text)
    document = vpype.read_multilayer_svg(str(path), quantization=0.5)
    assert sorted(document.layers) == list(range(1, len(labels) + 1))
    assert [document.layers[n].property("vp_name") for n in sorted(document.layers)] == labels


def test_axidraw_without_speed_or_height_names_only_the_pauses(impressionist):
    text = export_svg(export(impressionist, pens="2", axidraw=True), impressionist)
    labels = [g.get(LABEL) for g in ElementTree.fromstring(text.encode()).findall(f"{SVG}g")]
    assert labels == ["1 pen 1", "!2 pen 2"]


@pytest.mark.parametrize(("options", "message"), [
    ({"refill": "100mm"}, "refill applies to plots: give pens or fill_pen"),
    ({"pens": "2", "well": "1,2"}, "well applies to refills"),
    ({"pens": "2", "refill": "100"}, "refill '100' needs a unit"),
    ({"pens": "2", "refill": "10mm", "well": "x,2"}, "'x' is not a length such as -20mm"),
    ({"pens": "2", "refill": "10mm", "well": "-1e300,0"}, "'-1e300' is more than 1000 m"),
    ({"pens": "2", "refill": "10mm", "well": "1mm"}, "must be X,Y"),
    ({"axidraw": True}, "axidraw applies to plots"),
    ({"pens": "2", "pen_height": 40}, "pen_height applies to AxiDraw layer names"),
    ({"pens": "2", "axidraw": True, "pen_height": 140}, "pen_height = 140 must be a percent"),
    ({"pens": "2", "axidraw": True, "speed": 500}, "speed = 500 mm/s is 226.3% of AxiDraw's"),
    ({"pens": "2", "axidraw": True, "speed": 1}, "is 0.5% of AxiDraw's top speed"),
    ({"plot_order": True}, "plot_order applies to plots (give pens or fill_pen): reordering"),
])
def test_bad_refill_and_axidraw_options_are_refused(impressionist, options, message):
    with pytest.raises(OptionError, match=re.escape(message)):
        export(impressionist, **options)


def test_more_layers_than_axidraw_numbers_are_refused(impressionist, monkeypatch):
    from painterly_vec.plot import axidraw

    monkeypatch.setattr(axidraw, "MAX_LAYER", 5)
    plot = export(impressionist, pens="2", refill="50mm", axidraw=True)
    with pytest.raises(OptionError, match="AxiDraw numbers at most 5 "):
        plot.build(impressionist)


def test_too_many_runs_are_refused(impressionist, monkeypatch):
    from painterly_vec.plot import refill

    monkeypatch.setattr(refill, "MAX_RUNS", 50)
    plot = export(impressionist, pens="1", refill="0.001mm")
    with pytest.raises(OptionError, match="runs; at most 50 "):
        plot.build(impressionist)


def test_plot_order_without_pens_is_refused_on_one_line_saying_why(tmp_path, capsys,
                                                                   astronaut):
    import cv2

    photo = tmp_path / "p.png"
    cv2.imwrite(str(photo), np.ascontiguousarray(astronaut[20:84, 30:94, ::-1]))
    assert main(["paint", str(photo), "-o", str(tmp_path / "p.svg"), "--plot-order"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--plot-order applies to plots (give --pens or " \
        "--fill-pen): reordering a painting's strokes would change which colour ends on " \
        "top" in err
    assert not (tmp_path / "p.svg").exists()


def test_reordering_a_painting_would_change_it(impressionist):
    """Why ``--plot-order`` alone is refused: the painting's strokes in plot order, drawn as
    they are, paint another picture."""
    from dataclasses import replace

    from painterly_vec.plot.paths import layer_paths
    from painterly_vec.plot.route import plot_order
    from painterly_vec.strokes.model import Layer, Painting

    layers = []
    for layer in impressionist.layers:
        ordered = plot_order(layer_paths(layer))
        layers.append(Layer(radius=layer.radius, opacity=layer.opacity, points=ordered.points,
                            offsets=ordered.offsets, colors=ordered.colors))
        assert pen_up_travel(ordered) < pen_up_travel(layer_paths(layer))
    reordered = replace(impressionist, layers=tuple(layers))
    assert isinstance(reordered, Painting)
    before, after = impressionist.render().astype(float), reordered.render().astype(float)
    assert (np.abs(before - after).max(axis=2) > 10).mean() > 0.05


def test_render_of_stroke_data_takes_the_refill_and_axidraw_options(tmp_path, capsys,
                                                                   astronaut):
    import cv2

    photo = tmp_path / "p.png"
    cv2.imwrite(str(photo), np.ascontiguousarray(astronaut[20:84, 30:94, ::-1]))
    options = ["--pens", "stabilo-point-88:3", "--size", "64mm", "--plot-order", "--refill",
               "120mm", "--well", "70mm,10mm", "--axidraw", "--speed", "30"]
    svg, data, again = tmp_path / "a.svg", tmp_path / "a.json", tmp_path / "b.svg"
    assert main(["paint", str(photo), "-o", str(svg), "--json", str(data), *options]) == 0
    assert main(["render", str(data), "-o", str(again), *options]) == 0
    assert svg.read_bytes() == again.read_bytes()
    whole = ElementTree.parse(svg).getroot().find("svg:metadata/plot:plot", NS)
    assert int(whole.get("refills")) == sum(int(p.get("dips"))
                                            for p in whole.findall("plot:pen", NS)) > 0
    assert "refills" in capsys.readouterr().err
