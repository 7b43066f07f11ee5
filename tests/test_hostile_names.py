"""Names from shared files (pens, styles) can smuggle nothing: no G-code outside a comment, no
broken SVG, no escape sequence to the terminal."""

from __future__ import annotations

import re
import xml.parsers.expat

import pytest
import vpype_cli
from click.testing import CliRunner

from painterly_vec.base.text import check_name, gcode_comment, printable
from painterly_vec.cli import main
from painterly_vec.errors import OptionError

INJECTION = "x)\nG0 X9999 Y9999\nM3 S1000\n(y"
CONTROL = ["\x00", "\x1b[31m", "\x07", "\r", "\n", "\x7f", "\x9b", "\u202e", "\u2028"]
# What could close a G-code comment or open one, with text that would run if it did.
COMMENT_BREAKERS = ["x) G0 X9999 Y9999 (y", "a ; M3 S1000", "((nested)) M3", "pen )"]


def pen_file(path, name: str):
    path.write_text(f"[[pen]]\nname = {toml_string(name)}\ncolor = \"#204080\"\n"
                    "width = \"0.5mm\"\n", encoding="utf-8")
    return path


def toml_string(text: str) -> str:
    """``text`` as a TOML basic string, every control character escaped."""
    body = "".join(f"\\u{ord(c):04X}" if ord(c) < 32 or 127 <= ord(c) < 160 or c in '"\\'
                   else c for c in text)
    return f'"{body}"'


def gcode_commands(text: str) -> list[str]:
    """The G-code's commands as a controller reads them: ``( ... )`` and ``;`` to the end of
    the line are comments (a ``(`` inside a comment opens nothing); an unclosed comment fails."""
    commands = []
    for line in text.splitlines():
        code, depth = [], False
        for character in line:
            if depth:
                depth = character != ")"
            elif character == "(":
                depth = True
            elif character == ";":
                break
            else:
                code.append(character)
        assert not depth, f"a comment left open: {line!r}"
        if "".join(code).strip():
            commands.append("".join(code).strip())
    return commands


@pytest.mark.parametrize("character", CONTROL)
def test_a_pen_name_with_a_control_character_is_refused_in_one_line(small, tmp_path, capsys,
                                                                     character):
    photo, _ = small
    pens = pen_file(tmp_path / "pens.toml", f"ink{character}blue")
    code = main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--size", "50mm",
                 "--pens", str(pens)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1, err
    assert "pens.toml', pen 1: name 'ink" in err and "holds a control character" in err
    assert all(c not in err for c in CONTROL if c != "\n") and "\x1b" not in err
    assert not (tmp_path / "a.svg").exists()


def test_the_g_code_injection_of_a_pen_name_is_refused_by_vpype_too(small, tmp_path):
    photo, _ = small
    pens = pen_file(tmp_path / "pens.toml", INJECTION)
    result = CliRunner().invoke(vpype_cli.cli, ["painterly", str(photo), "--size", "50mm",
                                                "--pens", str(pens), "gwrite", "--profile",
                                                "painterly", str(tmp_path / "out.gcode")])
    assert result.exit_code != 0 and "holds a control character" in result.output
    assert "Traceback" not in result.output and not (tmp_path / "out.gcode").exists()


@pytest.mark.parametrize("name", COMMENT_BREAKERS)
def test_a_pen_name_that_could_end_a_comment_stays_inside_it(small, tmp_path, name):
    photo, _ = small
    pens = pen_file(tmp_path / "pens.toml", name)
    out = tmp_path / "out.gcode"
    result = CliRunner().invoke(vpype_cli.cli, ["painterly", str(photo), "--size", "50mm",
                                                "--pens", str(pens), "gwrite", "--profile",
                                                "painterly", str(out)])
    assert result.exit_code == 0, result.output
    text = out.read_text()
    commands = gcode_commands(text)
    assert not any(re.match(r"M3\b", c) for c in commands)
    words = {c.split()[0] for c in commands}
    assert words <= {"G21", "G90", "G0", "G1", "M0", "M2"}, words
    xs = [float(w[1:]) for c in commands for w in c.split() if w.startswith("X")]
    assert max(xs) <= 50.0  # every move on the page
    assert f"(layer 1: 1 {gcode_comment(name)})" in text  # the layer's number, its name


@pytest.mark.parametrize("name", ['<b>"ink" & \'co\'', "Cool Gray (C3)"])
def test_a_pen_name_with_markup_characters_stays_text_in_the_svg(small, tmp_path, name):
    photo, _ = small
    pens = pen_file(tmp_path / "pens.toml", name)
    out = tmp_path / "plot.svg"
    assert main(["paint", str(photo), "-o", str(str(out)), "--size", "50mm", "--pens",
                 str(pens), "-q"]) == 0
    labels = []
    parser = xml.parsers.expat.ParserCreate()
    parser.StartElementHandler = lambda tag, attributes: labels.extend(attributes.values())
    parser.Parse(out.read_bytes(), True)  # well-formed, or this raises
    assert any(name in label for label in labels)


def test_a_style_name_with_an_escape_sequence_reaches_the_terminal_escaped(tmp_path, small,
                                                                          capsys):
    photo, _ = small
    style = tmp_path / "loud.toml"
    style.write_text('name = "loud\\u001B]0;pwned\\u0007"\n', encoding="utf-8")
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--style", str(style)]) == 0
    err = capsys.readouterr().err
    assert "\x1b" not in err and "\x07" not in err and err.count("\n") == 1
    assert "(loud\\x1b]0;pwned\\x07)" in err


def test_the_text_functions():
    assert printable("a\x1b[31mb\n\u202e") == "a\\x1b[31mb\\n\\u202e"
    assert gcode_comment("a(b)c;d\ne") == "a[b]c,d e"
    assert check_name("  plain name ", "name") == "plain name"
    with pytest.raises(OptionError, match=r"name 'a\\x00' holds a control character"):
        check_name("a\x00", "name")


def test_style_show_prints_a_layout_character_escaped(tmp_path, capsys):
    style = tmp_path / "odd.toml"
    style.write_text('description = "left \\u202e right \\u0085"\n', encoding="utf-8")
    assert main(["style", "show", str(style)]) == 0
    out = capsys.readouterr().out
    assert "\u202e" not in out and "\x85" not in out
    assert 'description = "left \\u202e right \\u0085"' in out
