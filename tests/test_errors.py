"""Library errors speak the library's words (setting names); the command line gives its flags."""

from __future__ import annotations

import pickle
from pathlib import Path

import cv2
import numpy as np
import pytest

from painterly_vec.cli import main
from painterly_vec.cli.common import in_flags
from painterly_vec.errors import OptionError
from painterly_vec.limits import check_output_pixels
from painterly_vec.options import OutputOptions, PageOptions
from painterly_vec.page import check_dpi
from painterly_vec.style import load_style, parse_override
from painterly_vec.video.frames import check_video_path
from painterly_vec.video.job import VideoSettings


@pytest.mark.parametrize("call, words, options", [
    (lambda: check_dpi(0), "dpi = 0 must be a positive number", ("dpi",)),
    (lambda: PageOptions.parse(size="1mm", width="2mm"), "give size or width/height",
     ("size", "width", "height")),
    (lambda: PageOptions.parse(size="7"), "size '7' needs a unit", ("size",)),
    (lambda: OutputOptions.parse(speed=-1), "speed = -1 must be in", ("speed",)),
    (lambda: OutputOptions.parse(pens="0"), "pens = '0' must be a number of pens",
     ("pens",)),
    (lambda: OutputOptions.parse(visible_only=True), "visible_only applies to plots",
     ("visible_only", "pens", "fill_pen")),
    (lambda: check_output_pixels(10, 10, "the PNG", 50), "lower dpi, or max_pixels = 100",
     ("dpi", "max_pixels")),
    (lambda: load_style("impressionist").with_overrides({"opacity": 7}), "overrides: opacity",
     ("overrides",)),
    (lambda: parse_override("radii"), "override 'radii' is not of the form key=value",
     ("override",)),
    (lambda: VideoSettings(style=load_style("impressionist"), coherence="still"),
     "coherence = 'still' must be one of", ("coherence",)),
    (lambda: VideoSettings(style=load_style("impressionist"), start=-1),
     "start = -1 must be at least 0", ("start",)),
    (lambda: check_video_path(Path("clip.gif")), "output 'clip.gif' must end in .mp4",
     ("output",)),
])
def test_a_library_error_names_the_setting_not_a_flag(call, words, options):
    with pytest.raises(OptionError) as caught:
        call()
    message = str(caught.value)
    assert words in message and "--" not in message, message
    assert caught.value.options == options


def test_the_setting_names_survive_pickling_from_a_worker():
    error = pickle.loads(pickle.dumps(OptionError("dpi = 0 is bad", options=("dpi",))))
    assert type(error) is OptionError and error.options == ("dpi",)


def test_flags_replace_the_first_naming_and_never_a_quoted_path():
    assert in_flags("lower dpi, or max_pixels = 9 allows it", ("dpi", "max_pixels")) == \
        "lower --dpi, or --max-pixels 9 allows it"
    assert in_flags("pens = 5: more pens than colours", ("pens",)) == \
        "--pens 5: more pens than colours"
    assert in_flags("job for '/tmp/start.mp4': start or segment", ("start",)) == \
        "job for '/tmp/start.mp4': --start or segment"
    assert in_flags("size is not a flag here", ()) == "size is not a flag here"
    assert in_flags("use a smaller size.", ("size",)) == "use a smaller --size."
    assert in_flags("size.png is big; lower size", ("size",)) == "size.png is big; lower --size"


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
         "--workers 0 must be at least 1"),
        (["paint", image, "-o", tmp_path / "o.svg", "--pen-previews", tmp_path],
         "--pen-previews applies to plots: give --pens or --fill-pen"),
    ]
    assert main(["paint", str(image), "-o", str(tmp_path / "painted.svg"), "-q"]) == 0
    for argv, words in cases:
        code = main([str(a) for a in argv])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and words in err, (argv, err)
