"""Progress as a person sees it: the command run on a pseudo-terminal (``pty``) counts the
video's frames as they are painted, in worker processes too, and a timelapse's; a log gets a
plain line a segment; ``-q`` shows nothing; the outputs are the same bytes either way."""

from __future__ import annotations

import os
import pty
import re
import subprocess
import sys

import pytest

from .clips import make_clip

FRAMES, SEGMENT = 36, 12
COMMAND = [sys.executable, "-m", "painterly_vec"]


def on_terminal(*args, program: tuple[str, ...] = tuple(COMMAND)) -> tuple[int, str]:
    """Run the command with a pseudo-terminal as its standard streams (as a shell would, its
    size unset): its exit code and everything it showed."""
    control, terminal = pty.openpty()
    child = subprocess.Popen([*program, *map(str, args)], stdin=terminal, stdout=terminal,
                             stderr=terminal, close_fds=True)
    os.close(terminal)
    shown = b""
    while True:
        try:
            chunk = os.read(control, 65536)
        except OSError:  # EIO: the child closed its side
            break
        if not chunk:
            break
        shown += chunk
    os.close(control)
    return child.wait(), shown.decode()


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    return make_clip(tmp_path_factory.mktemp("clip") / "clip.mp4", frames=FRAMES,
                     size=(160, 96), sound=False)


def counts(shown: str) -> list[tuple[int, str, str]]:
    """The frames done, frames a second and time left of each progress line drawn."""
    return [(int(done), rate, left) for done, rate, left in
            re.findall(rf"video: (\d+)/{FRAMES} frames, (\S+) frames/s, (\S+) left", shown)]


@pytest.mark.slow
def test_a_video_on_a_terminal_counts_frames_before_its_first_segment_ends(clip, tmp_path):
    out = tmp_path / "painted.mp4"
    code, shown = on_terminal("video", clip, "-o", out, "--segment", SEGMENT, "--workers", 2,
                              "--png-dir", tmp_path / "two")
    assert code == 0, shown
    seen = counts(shown)
    # A count below a segment's frames: drawn while no segment had finished (each worker's
    # frames are counted as they are painted, not when its segment ends).
    assert any(0 < done < SEGMENT for done, _, _ in seen), shown
    assert [done for done, _, _ in seen] == sorted(done for done, _, _ in seen)
    assert all(re.fullmatch(r"\d+\.\d\d", rate) and re.fullmatch(r"[\d:]+", left)
               for done, rate, left in seen if done), seen
    assert "\rpainterly-vec: video: reading the frames" in shown
    assert "\rpainterly-vec: video: every frame painted; encoding the video ..." in shown
    assert shown.rstrip().endswith(f"-> {out}, {tmp_path / 'two'}") and "in 3 segments" in shown
    # Off a terminal: a plain line a segment, no line redrawn; the same frames on one worker
    # (compared as PNGs: the H.264 encoder's bytes are not this test's).
    logged = tmp_path / "logged.mp4"
    run = subprocess.run([*COMMAND, "video", str(clip), "-o", str(logged), "--segment",
                          str(SEGMENT), "--workers", "1", "--png-dir", str(tmp_path / "one")],
                         capture_output=True, text=True, check=True)
    assert "\r" not in run.stderr
    lines = run.stderr.splitlines()
    assert [re.search(r"\(segment (\d)/3\)$", line).group(1) for line in lines[:-1]] == \
        ["1", "2", "3"], lines
    assert lines[-1].endswith(f"-> {logged}, {tmp_path / 'one'}")
    assert counts(run.stderr)[-1][0] == FRAMES
    frames = sorted(p.name for p in (tmp_path / "one").iterdir())
    assert len(frames) == FRAMES and frames == sorted(p.name for p in (tmp_path / "two").iterdir())
    assert all((tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes()
               for name in frames)


def test_quiet_shows_nothing_on_a_terminal(clip, tmp_path, small):
    code, shown = on_terminal("video", clip, "-o", tmp_path / "q.mp4", "--frames", 4, "-q")
    assert (code, shown) == (0, "")
    photo, _ = small
    code, shown = on_terminal("paint", photo, "-o", tmp_path / "q.svg", "--timelapse",
                              tmp_path / "q.gif", "--pdf", tmp_path / "q.pdf", "-q")
    assert (code, shown) == (0, "") and (tmp_path / "q.gif").is_file()


def test_paint_on_a_terminal_says_it_makes_the_pdf_and_counts_the_timelapse(small, tmp_path):
    photo, _ = small
    code, shown = on_terminal("paint", photo, "-o", tmp_path / "a.svg", "--pdf",
                              tmp_path / "a.pdf", "--timelapse", tmp_path / "a.mp4",
                              "--timelapse-seconds", 4)
    assert code == 0, shown
    assert "\rpainterly-vec: painting: 0/3 layers" in shown
    assert "\rpainterly-vec: making the PDF ..." in shown
    drawn = [int(n) for n in re.findall(r"\rpainterly-vec: timelapse: (\d+)/100 frames", shown)]
    assert drawn and drawn[0] == 0 and drawn == sorted(drawn), shown
    # Each redrawn line is cleared before the lines that stay.
    assert re.search(r"\r +\rpainterly-vec: timelapse: 100 \+ 50 held frames of 64 x 64", shown)


def test_the_vpype_plugin_on_a_terminal_counts_its_layers_and_names_the_plot(small, tmp_path):
    photo, _ = small
    vpype = os.path.join(os.path.dirname(sys.executable), "vpype")
    code, shown = on_terminal("painterly", photo, "--size", "50mm", "--pens", 3, "--plot-order",
                              "write", tmp_path / "out.svg", program=(vpype,))
    assert code == 0, shown
    assert "\rpainterly: painting: 0/3 layers" in shown
    assert "\rpainterly: making the plot (pens, cuts, plotting order) ..." in shown
    assert (tmp_path / "out.svg").is_file()


def test_render_on_a_terminal_names_what_it_makes_then_says_what_it_wrote(small, tmp_path):
    photo, _ = small
    data = tmp_path / "a.json"
    assert on_terminal("paint", photo, "-o", tmp_path / "a.svg", "--json", data, "-q") == (0, "")
    code, shown = on_terminal("render", data, "-o", tmp_path / "a.pdf")
    assert code == 0, shown
    assert re.match(r"\rpainterly-vec: making the PDF \.\.\.\r +\rpainterly-vec: rendered ",
                    shown), shown


def test_a_job_counts_its_frames_as_painted_and_a_resumed_one_from_its_finished_segments(
        tmp_path):
    from painterly_vec.algorithm.settings import PaintSettings
    from painterly_vec.video.frames import FrameSource
    from painterly_vec.video.job import VideoJob, VideoSettings

    clip = make_clip(tmp_path / "short.mp4", frames=24, sound=False)
    settings = VideoSettings(PaintSettings.parse("impressionist"), segment=8)
    out = tmp_path / "out.mp4"

    class Stop(Exception):
        pass

    def stop_after_the_first(finished: int, total: int, frames: int) -> None:
        raise Stop

    heard: list[int] = []
    job = VideoJob(FrameSource(str(clip)), out, settings, workers=1)
    with pytest.raises(Stop):
        job.run(stop_after_the_first, on_frames=heard.append)
    assert heard[0] == 0 and heard == sorted(set(heard)) and heard[-1] == 8
    assert not out.exists()
    heard.clear()
    job = VideoJob(FrameSource(str(clip)), out, settings, workers=1, resume=True)
    job.run(on_frames=heard.append)
    # From the finished segment's 8 frames, each count higher than the last, to all 24.
    assert heard[0] == 8 and heard == sorted(set(heard)) and heard[-1] == 24, heard
    assert out.is_file() and not job.parts.exists()


def test_a_batch_on_a_terminal_counts_its_images(small, tmp_path):
    photo, _ = small
    (tmp_path / "in").mkdir()
    for name in ("a.png", "b.png"):
        (tmp_path / "in" / name).write_bytes(photo.read_bytes())
    code, shown = on_terminal("batch", tmp_path / "in", "-o", tmp_path / "out", "--workers", 1)
    assert code == 0, shown
    drawn = re.findall(r"\rpainterly-vec: batch: (\d)/2 images, (\S+) images/s", shown)
    assert drawn[0] == ("0", "?") and drawn == sorted(drawn), shown
    assert "batch: 2 painted, 0 skipped" in shown.splitlines()[-1]


@pytest.mark.slow
def test_refining_on_a_terminal_counts_its_moves_at_their_own_rate(tmp_path):
    code, shown = on_terminal("paint", "--example", "astronaut", "-o", tmp_path / "a.svg",
                              "--refine", 2)
    assert code == 0, shown
    assert "\rpainterly-vec: refining: 0/4000 moves" in shown
    lines = [(int(done), float(rate)) for done, rate in
             re.findall(r"refining: (\d+)/4000 moves, ([\d.]+) moves/s", shown)]
    assert len(lines) >= 2 and [done for done, _ in lines] == sorted(done for done, _ in lines)
    # The clock starts with the moves: the steps before them do not slow the first rate.
    assert lines[0][1] > 0.3 * lines[-1][1], lines
    assert "(refined with 4,000 moves)" in shown
