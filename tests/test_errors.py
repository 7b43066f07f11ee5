"""Library errors speak the library's words (setting names); the command line gives its flags."""

from __future__ import annotations

import ast
import inspect
import pickle
from pathlib import Path

import cv2
import numpy as np
import pytest

import painterly_vec
from painterly_vec.algorithm.settings import PaintSettings
from painterly_vec.base.limits import check_output_pixels
from painterly_vec.base.page import check_dpi
from painterly_vec.batch.tasks import ImageResult
from painterly_vec.cli import main
from painterly_vec.cli.batch import _Progress
from painterly_vec.cli.common import FLAGS, error_text
from painterly_vec.errors import InputError, OptionError, Setting, StyleError
from painterly_vec.export.options import OutputOptions, PageOptions
from painterly_vec.formats.codecs import container_for
from painterly_vec.run.engine import EngineLost
from painterly_vec.style import load_style, parse_override
from painterly_vec.video.job import VideoSettings


@pytest.mark.parametrize("call, words, options", [
    (lambda: check_dpi(0), "dpi = 0 must be a positive number below 1,000,000,000", ("dpi",)),
    (lambda: check_dpi(2e9), "dpi = 2e+09 must be a positive number below 1,000,000,000", ("dpi",)),
    (lambda: PageOptions.parse(size="1mm", width="2mm"), "give size or width/height",
     ("size", "width", "height")),
    (lambda: PageOptions.parse(size="7"), "size '7' needs a unit", ("size",)),
    (lambda: OutputOptions.parse(speed=-1), "speed = -1 must be from 0.1 to", ("speed",)),
    (lambda: OutputOptions.parse(pens="0"), "pens = '0' must be a number of pens",
     ("pens",)),
    (lambda: OutputOptions.parse(speed=10), "speed applies to plots",
     ("speed", "pens", "fill_pen")),
    (lambda: check_output_pixels(10, 10, "the PNG", 50), "lower dpi, or max_pixels = 100",
     ("dpi", "max_pixels")),
    (lambda: load_style("impressionist").with_overrides({"opacity": 7}), "overrides: opacity",
     ("overrides",)),
    (lambda: parse_override("radii"), "override 'radii' is not of the form key=value",
     ("override",)),
    (lambda: VideoSettings(PaintSettings(load_style("impressionist")), coherence="still"),
     "coherence = 'still' must be one of", ("coherence",)),
    (lambda: VideoSettings(PaintSettings(load_style("impressionist")), start=-1),
     "start = -1 must be at least 0", ("start",)),
    (lambda: container_for(Path("clip.gif")), "output 'clip.gif' must end in .mp4",
     ("output",)),
])
def test_a_library_error_names_the_setting_not_a_flag(call, words, options):
    with pytest.raises(OptionError) as caught:
        call()
    message = str(caught.value)
    assert words in message and "--" not in message, message
    assert caught.value.options == options


@pytest.mark.parametrize("error", [
    OptionError(Setting("dpi", "0"), " is bad"),
    InputError("input 'dpi.png' is big; ", Setting("max_pixels", "9"), " allows it"),
    StyleError(Setting("overrides"), ": opacity = 7 is out of range"),
    EngineLost("the scheduler went away; ", Setting("resume"), " goes on"),
])
def test_an_error_renders_the_same_after_pickling_from_a_worker(error):
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error) and back.parts == error.parts
    assert back.options == error.options and str(back) == str(error)
    assert error_text(back) == error_text(error) != str(error)


def test_settings_are_named_by_a_table_and_the_rest_of_the_text_is_left_alone():
    error = InputError("input 'size.png' (a value \"dpi\", max_pixels = 3) is big; lower ",
                       Setting("dpi"), ", or ", Setting("max_pixels", "9"), " allows it; size")
    assert str(error) == ("input 'size.png' (a value \"dpi\", max_pixels = 3) is big; lower dpi, "
                          "or max_pixels = 9 allows it; size")
    assert error_text(error) == ("input 'size.png' (a value \"dpi\", max_pixels = 3) is big; "
                                 "lower --dpi, or --max-pixels 9 allows it; size")
    assert error.options == ("dpi", "max_pixels")
    assert error.text({"dpi": "DPI"}) == error.text().replace("lower dpi", "lower DPI")
    # A value is never read for a name, whatever it holds.
    assert error_text(OptionError(Setting("size", "'{dpi} size'"), " is bad")) == \
        "--size '{dpi} size' is bad"
    assert error_text(OptionError(Setting("no_flag", "1"), " is bad")) == "no_flag = 1 is bad"


def test_a_file_or_value_named_as_a_setting_keeps_its_name(tmp_path):
    called = tmp_path / "size.png"
    with pytest.raises(OptionError) as caught:
        OutputOptions.parse(pens=str(called)[:-4] + ".toml:0", size="dpi")
    assert "size.png" not in str(caught.value)  # the size is read first
    assert error_text(caught.value) == "--size 'dpi' is not a length such as 200mm or 8in"
    with pytest.raises(OptionError) as caught:
        container_for(called)
    assert error_text(caught.value) == (f"-o {str(called)!r} must end in .mp4, .webm, .mov, "
                                        ".mkv, .avi")


def test_a_failed_batch_image_is_shown_with_flags(capsys):
    error = InputError("input 'max_pixels.png' is big; ", Setting("max_pixels", "9"), " allows it")
    progress = _Progress(1, quiet=True)
    progress(ImageResult(Path("max_pixels.png"), "failed", error=str(error),
                         error_parts=error.parts))
    progress(ImageResult(Path("b.png"), "failed", error="b.png: cannot write 'b.svg'"))
    assert capsys.readouterr().err.splitlines() == [
        "painterly-vec: error: input 'max_pixels.png' is big; --max-pixels 9 allows it",
        "painterly-vec: error: b.png: cannot write 'b.svg'"]


def _settings_named_by_the_library() -> set[str]:
    """Every setting name a raise site writes as ``Setting("name", ...)``, and the names
    passed through a variable (the callers' literal names, found the same way)."""
    names = set()
    for path in Path(painterly_vec.__file__).parent.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id == "Setting" and node.args
                    and isinstance(node.args[0], ast.Constant)):
                names.add(node.args[0].value)
    return names


def _plot_keywords() -> set[str]:
    """What render_file names in "... needs the strokes": the output options and pen_previews."""
    return set(inspect.signature(OutputOptions.parse).parameters) | {"pen_previews"}


# Names given to Setting through a variable: check_at_least's (video), the timelapse's
# seconds, check_range's with setting=True (interpolate's t), the options' "applies to plots".
VARIABLE_NAMES = {"frames", "keyframe_every", "start", "segment", "timelapse_seconds",
                  "timelapse_hold", "t", "visible_only", "speed", "refill", "axidraw"}
# Library settings the command line has no flag for, shown in the library's words: none.
SHOWN_AS_IS: set[str] = set()


def test_every_setting_a_library_error_names_has_a_flag():
    named = _settings_named_by_the_library() | VARIABLE_NAMES | _plot_keywords()
    assert {"dpi", "overrides", "resume", "t"} <= named  # the walk finds them
    assert named - SHOWN_AS_IS <= set(FLAGS), sorted(named - set(FLAGS))
    assert not SHOWN_AS_IS & set(FLAGS)


def test_the_command_line_shows_flags(capsys, tmp_path):
    image = tmp_path / "in.png"
    cv2.imwrite(str(image), np.full((8, 8, 3), 128, np.uint8))
    cases = [
        (["paint", image, "-o", tmp_path / "o.svg", "--dpi", "0"], "--dpi 0 must be"),
        (["paint", image, "-o", tmp_path / "o.svg", "--set", "opacity=7"], "--set: opacity"),
        (["render", image, "-o", tmp_path / "o.txt"], "-o "),
        (["render", tmp_path / "painted.svg", "-o", tmp_path / "o.png", "--size", "5mm"],
         "as large as it says; --size, --width and --height apply"),
        (["video", str(image), "-o", tmp_path / "o.mp4", "--coherence", "still"],
         "--coherence 'still' must be one of"),
        (["video", str(image), "-o", tmp_path / "o.mp4", "--segment", "0"],
         "--segment 0 must be at least 1"),
        (["video", str(image), "-o", tmp_path / "o.mp4", "--frames", "0"],
         "--frames 0 must be at least 1"),
        (["video", str(image), "-o", tmp_path / "o.gif"], "o.gif' must end in .mp4"),
        (["batch", image, "-o", tmp_path / "out", "--workers", "0"],
         "--workers 0 must be from 1 to 4,096"),
        (["paint", image, "-o", tmp_path / "o.svg", "--pen-previews", tmp_path],
         "--pen-previews applies to plots: give --pens or --fill-pen"),
    ]
    assert main(["paint", str(image), "-o", str(tmp_path / "painted.svg"), "-q"]) == 0
    for argv, words in cases:
        code = main([str(a) for a in argv])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and words in err, (argv, err)


def test_the_studio_names_settings_by_its_page_labels():
    from painterly_vec.algorithm.worksize import check_work_size
    from painterly_vec.studio.jobs import error_message

    with pytest.raises(OptionError) as caught:
        OutputOptions.parse(speed=10)
    assert error_message(caught.value) == "speed applies to plots: give pens or fill pen"
    with pytest.raises(OptionError) as caught:
        check_work_size(3)
    assert error_message(caught.value).startswith("work size 3 must be a whole number")
    assert error_message(ValueError("plain")) == "plain"
