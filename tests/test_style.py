"""Styles: the paper's values, brush sizes, interpolation, TOML round trips and validation."""

from __future__ import annotations

import pytest

from painterly_vec.errors import StyleError
from painterly_vec.style import (
    Style,
    brush_radii,
    builtin_style_names,
    interpolate,
    load_style,
    parse_override,
    parse_style,
)

# The paper's section 3.2, with the symbols its text lost restored.
PAPER = {
    "impressionist": dict(threshold=100, radii=(8, 4, 2), curvature=1, blur=0.5, opacity=1,
                          grid=1, min_length=4, max_length=16),
    "expressionist": dict(threshold=50, radii=(8, 4, 2), curvature=0.25, blur=0.5, opacity=0.7,
                          grid=1, min_length=10, max_length=16, jitter_v=0.5),
    "colorist-wash": dict(threshold=200, radii=(8, 4, 2), curvature=1, blur=0.5, opacity=0.5,
                          grid=1, min_length=4, max_length=16, jitter_r=0.3, jitter_g=0.3,
                          jitter_b=0.3),
    "pointillist": dict(threshold=100, radii=(4, 2), curvature=1, blur=0.5, opacity=1,
                        grid=0.5, min_length=0, max_length=0, jitter_v=1, jitter_h=0.3),
}
JITTERS = ("jitter_h", "jitter_s", "jitter_v", "jitter_r", "jitter_g", "jitter_b")


@pytest.mark.parametrize("name", sorted(PAPER))
def test_paper_styles_have_the_papers_values(name):
    style = load_style(name)
    expected = {**dict.fromkeys(JITTERS, 0), **PAPER[name]}
    assert {key: getattr(style, key) for key in expected} == expected
    assert style.stroke == "spline" and style.smoothing == "gaussian"


def test_every_builtin_style_loads_and_describes_itself():
    names = builtin_style_names()
    assert set(PAPER) <= set(names)
    for name in names:
        style = load_style(name)
        assert style.name and style.description
        assert style.radii == tuple(sorted(style.radii, reverse=True))


@pytest.mark.parametrize(("smallest", "count", "ratio", "radii"),
                         [(2, 3, 2, (8, 4, 2)), (2, 2, 2, (4, 2)), (1.5, 1, 2, (1.5,)),
                          (3, 3, 1.5, (6.75, 4.5, 3))])
def test_brush_sizes_from_smallest_radius_count_and_ratio(smallest, count, ratio, radii):
    text = f"smallest_radius = {smallest}\nbrushes = {count}\nsize_ratio = {ratio}\n"
    assert parse_style(text).radii == pytest.approx(radii)
    assert sorted(brush_radii(smallest, count, ratio), reverse=True) == pytest.approx(radii)


def test_radii_list_is_sorted_largest_first_without_duplicates():
    assert parse_style("radii = [2, 8, 4, 8]").radii == (8.0, 4.0, 2.0)


def test_figure_7_halfway_between_colorist_wash_and_pointillist():
    wash, dots = load_style("colorist-wash"), load_style("pointillist")
    mid = interpolate(wash, dots, 0.5)
    assert mid.radii == (8.0, 4.0, 2.0)  # 2.5 brushes rounded up to 3, R1 = 2, ratio 2
    for key in ("threshold", "opacity", "grid", "curvature", "blur", *JITTERS):
        assert getattr(mid, key) == pytest.approx((getattr(wash, key) + getattr(dots, key)) / 2)
    assert (mid.min_length, mid.max_length) == (2, 8)


def test_interpolation_ends_are_the_styles_themselves():
    wash, dots = load_style("colorist-wash"), load_style("pointillist")
    for t, same in ((0.0, wash), (1.0, dots)):
        end = interpolate(wash, dots, t)
        for key in ("threshold", "radii", "opacity", "grid", "min_length", "max_length"):
            assert getattr(end, key) == pytest.approx(getattr(same, key))


def test_interpolation_outside_0_1_is_refused():
    with pytest.raises(StyleError, match="t"):
        interpolate(Style(), Style(), 1.5)


@pytest.mark.parametrize("name", builtin_style_names())
def test_to_toml_round_trips(name):
    style = load_style(name)
    assert parse_style(style.to_toml()) == style


@pytest.mark.parametrize("text", ['Two\nlines', 'say "hi" \\ back', "tab\there\r\n",
                                  "bell \x07 del \x7f", "é ü 😀"])
def test_to_toml_round_trips_any_name_and_description(text):
    style = Style(name=text, description=f"{text} -- described")
    assert parse_style(style.to_toml()) == style


def test_multi_line_description_from_a_file_round_trips():
    style = parse_style('description = """First line.\nSecond line."""\n')
    assert style.description == "First line.\nSecond line."
    assert parse_style(style.to_toml()) == style


def test_interpolated_style_round_trips_through_a_file(tmp_path):
    mid = interpolate(load_style("colorist-wash"), load_style("pointillist"), 0.5)
    path = tmp_path / "mid.toml"
    path.write_text(mid.to_toml(), encoding="utf-8")
    assert load_style(path) == mid
    assert load_style(str(path)) == mid


@pytest.mark.parametrize(("text", "words"), [
    ("thresold = 100", ["thresold", "threshold"]),
    ("threshold = -5", ["threshold", "-5", "[0, 1e+06]"]),
    ("opacity = 1.5", ["opacity", "1.5", "(0, 1]"]),
    ("opacity = 0", ["opacity", "0", "(0, 1]"]),
    ("curvature = 3", ["curvature", "3", "(0, 2]"]),
    ("radii = [8, -4]", ["radii", "-4", "[0.25, 1024]"]),
    ("jitter_h = 2", ["jitter_h", "2", "[0, 1]"]),
    ("threshold = 'high'", ["threshold", "high", "[0, 1e+06]"]),
    ("opacity = true", ["opacity", "True", "(0, 1]"]),
    ("min_length = 2.5", ["min_length", "2.5", "[0, 10000]"]),
    ("max_length = 'long'", ["max_length", "long", "[0, 10000]"]),
    ("stroke = 'brush'", ["stroke", "brush", "spline, circle, line"]),
    ("smoothing = 'median'", ["smoothing", "median", "gaussian, diffusion"]),
    ("distance = 'lab'", ["distance", "lab", "rgb, luv"]),
    ("canvas = 'beige'", ["canvas", "beige", "#rrggbb"]),
    ("min_length = 20\nmax_length = 10", ["min_length", "20", "max_length", "10"]),
    ("smallest_radius = 2\nbrushes = 0\nsize_ratio = 2", ["brushes", "0", "[1, 16]"]),
    ("name = 5", ["name", "5"]),
])
def test_bad_style_is_refused_with_key_value_and_range(text, words):
    with pytest.raises(StyleError) as caught:
        parse_style(text, source="my.toml")
    message = str(caught.value)
    assert "\n" not in message and message.startswith("my.toml")
    for word in words:
        assert word in message


def test_invalid_toml_is_a_style_error():
    with pytest.raises(StyleError, match="not valid TOML"):
        parse_style("threshold = = 3", source="broken.toml")


def test_unknown_style_name_lists_the_builtin_styles():
    with pytest.raises(StyleError, match="impressionist"):
        load_style("cubist")


def test_missing_style_file_is_a_style_error(tmp_path):
    with pytest.raises(StyleError, match="does not exist"):
        load_style(tmp_path / "nope.toml")


@pytest.mark.parametrize(("assignment", "key", "value"), [
    ("radii=8,4,2", "radii", [8, 4, 2]),
    ("radii=[8, 4]", "radii", [8, 4]),
    ("threshold=50", "threshold", 50),
    ("opacity = 0.5", "opacity", 0.5),
    ("stroke=circle", "stroke", "circle"),
    ("stroke='line'", "stroke", "line"),
    ("canvas=#fff3dd", "canvas", "#fff3dd"),
])
def test_parse_override(assignment, key, value):
    assert parse_override(assignment) == (key, value)


@pytest.mark.parametrize("assignment", ["threshold", "=5", " = 5"])
def test_parse_override_needs_key_and_value(assignment):
    with pytest.raises(StyleError, match="key=value"):
        parse_override(assignment)


def test_overrides_apply_and_are_validated():
    style = load_style("impressionist")
    changed = style.with_overrides(dict([parse_override("radii=8,4,2,1"),
                                         parse_override("threshold=20")]))
    assert changed.radii == (8.0, 4.0, 2.0, 1.0) and changed.threshold == 20.0
    assert style.threshold == 100.0  # the original is unchanged
    with pytest.raises(StyleError, match="^overrides: opacity") as caught:
        style.with_overrides({"opacity": 7})
    assert "--" not in str(caught.value) and caught.value.options == ("overrides",)


def test_overriding_one_brush_parameter_keeps_the_others():
    style = load_style("impressionist").with_overrides({"brushes": 4})
    assert style.radii == (16.0, 8.0, 4.0, 2.0)


def test_style_is_frozen():
    with pytest.raises(AttributeError):
        Style().threshold = 3  # type: ignore[misc]


@pytest.mark.parametrize("key", ["blur_kernel", "cell_test", "curve_filter", "stop_test"])
def test_readings_default_to_the_authors_program_and_refuse_others(key):
    assert getattr(load_style("impressionist"), key) == "author"
    assert load_style("impressionist").canvas == (255, 243, 221)
    assert getattr(Style(**{key: "text"}), key) == "text"
    with pytest.raises(StyleError, match=f"{key} = 'mean' is not one of author, text"):
        Style(**{key: "mean"})
