"""The print and plot options are declared once: argparse, click and errors all read the table."""

from __future__ import annotations

import inspect

from painterly_vec.cli.common import FLAGS
from painterly_vec.cli.main import _build_parser as build_parser
from painterly_vec.export.option_table import OPTIONS
from painterly_vec.export.options import OutputOptions


def test_every_option_is_a_keyword_of_the_options_and_a_flag_errors_name():
    keywords = inspect.signature(OutputOptions.parse).parameters
    for option in OPTIONS:
        assert option.name in keywords, option.name
        assert FLAGS[option.name] == option.flag


def test_paint_batch_and_render_have_every_option_with_its_help():
    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("paint", "batch", "render"):
        actions = {flag: action for action in commands[name]._actions
                   for flag in action.option_strings}
        for option in OPTIONS:
            assert actions[option.flag].help == option.help, (name, option.name)


def test_the_vpype_plugin_has_the_plot_options_and_size_with_the_same_help():
    from painterly_vec.cli.vpype_plugin import painterly as command

    params = {param.name: param for param in command.params}
    for option in OPTIONS:
        if option.name in ("width", "height", "dpi"):
            assert option.name not in params  # vpype sets its own page
            continue
        assert params[option.name].help.lower().startswith(option.help[:20].lower()), option.name
