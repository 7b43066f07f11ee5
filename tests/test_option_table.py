"""Every option is declared once: argparse, click, the studio's fields and errors all read the
table."""

from __future__ import annotations

import dataclasses
import inspect

import pytest

from painterly_vec.algorithm.settings import PaintSettings
from painterly_vec.cli.common import FLAGS
from painterly_vec.cli.main import _build_parser as build_parser
from painterly_vec.errors import OptionError
from painterly_vec.export.option_table import BY_NAME, OPTIONS, options, studio_options
from painterly_vec.export.options import OutputOptions


def command_actions(name: str) -> dict:
    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    return {flag: action for action in commands[name]._actions for flag in action.option_strings}


def test_every_option_is_a_setting_of_its_value_and_a_flag_errors_name():
    output_keywords = inspect.signature(OutputOptions.parse).parameters
    paint_fields = {field.name for field in dataclasses.fields(PaintSettings)} | {"set"}
    for option in OPTIONS:
        keywords = paint_fields if option.group == "paint" else output_keywords
        assert option.name in keywords, option.name
        assert FLAGS[option.name] == option.flag


@pytest.mark.parametrize("command, groups, leave_out", [
    ("paint", ("paint", "print", "plot"), ()),
    ("batch", ("paint", "print", "plot"), ("strokes", "emphasis")),
    ("render", ("print", "plot"), ()),
    ("video", ("paint",), ("strokes", "refine", "emphasis")),
])
def test_each_command_has_its_options_with_the_tables_help_and_default(command, groups,
                                                                       leave_out):
    actions = command_actions(command)
    for group in groups:
        for option in options(group, leave_out=leave_out):
            action = actions[option.flag]
            assert action.help.replace("%%", "%") == option.help, (command, option.name)
            if option.kind not in ("flag", "toggle", "repeat"):
                assert action.default == option.default, (command, option.name)
    if command in ("batch", "video"):  # their own words for where the map comes from
        assert actions["--emphasis"].help != BY_NAME["emphasis"].help
    if command == "video":
        assert "--strokes" not in actions and "--pens" not in actions


def test_the_vpype_plugin_has_the_options_with_the_same_help():
    from painterly_vec.cli.vpype_plugin import painterly as command

    params = {param.name: param for param in command.params}
    for option in OPTIONS:
        if option.name in ("width", "height", "dpi", "strokes"):
            assert option.name not in params  # vpype sets its own page; a budget repaints
            continue
        assert params[option.name].help.lower().startswith(option.help[:20].lower()), option.name


def test_a_value_is_read_as_the_table_says_and_its_error_names_the_value():
    assert BY_NAME["seed"].value("1_000") == 1000
    assert BY_NAME["work_size"].value("FULL") is None
    assert BY_NAME["work_size"].value("640") == 640
    assert BY_NAME["dpi"].value("300") == 300.0
    for name, text in (("seed", "-1"), ("work_size", "8"), ("dpi", "many"), ("strokes", "0"),
                       ("emphasis", " ")):
        with pytest.raises(OptionError) as error:
            BY_NAME[name].value(text)
        assert error.value.options == ()  # the front end names the option, once
        assert text.strip() == "" or repr(text) in str(error.value)


def test_the_studio_has_a_field_for_the_options_a_page_needs():
    fields = {option.name for option in studio_options()}
    assert fields == {"seed", "work_size", "refine", "size", "pens", "plot_order", "fill_pen",
                      "visible_only", "speed"}
    assert {option.name for option in OPTIONS if option.makes_plot} == {"pens", "fill_pen"}


@pytest.mark.parametrize("command", [
    ["paint", "--example", "astronaut", "-o", "out.svg"],
    ["render", "in.json", "-o", "out.svg", "--pens", "4"],
    ["batch", "in.png", "-o", "out"],
    ["video", "in.mp4", "-o", "out.mp4"],
])
def test_every_command_reads_a_seed_as_the_table_does(command, capsys):
    from painterly_vec.cli import main

    assert main([*command, "--seed", "-1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "argument --seed: '-1' is outside 0 .. 2^64 - 1" in err


def test_no_option_name_is_spelled_in_more_than_six_library_files():
    """An option's name lives in its table, its value and the code that uses it: not again in
    every front end. Names of one everyday word (style, size, seed) are the code's words too,
    so the count is of the names of two words and more."""
    import re
    from pathlib import Path

    package = Path(__file__).parents[1] / "painterly_vec"
    texts = [path.read_text(encoding="utf-8") for path in package.rglob("*")
             if path.suffix in (".py", ".js", ".html")]
    spelled = {option.name: sum(bool(re.search(rf"\b{option.name}\b", text)) for text in texts)
               for option in OPTIONS if "_" in option.name}
    assert {"work_size", "fill_pen", "plot_order", "visible_only"} <= set(spelled)
    assert max(spelled.values()) <= 6, spelled
