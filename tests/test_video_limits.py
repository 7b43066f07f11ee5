"""A video job at the edges of what its parts take: codecs at tiny sizes, frames too thin for
optical flow, timestamps a container cannot hold, failed and damaged jobs, short clips.

Each case that once aborted the process, printed a traceback or left a folder behind runs in
a limited child (:mod:`tests.limited`), its exit code and one-line error asserted.
"""

from __future__ import annotations

import json
import os
from fractions import Fraction
from pathlib import Path

import av
import cv2
import numpy as np
import pytest
import skimage.data

from painterly_vec.cli import main
from painterly_vec.formats.codecs import CODECS, CONTAINERS

from .limited import assert_one_line_error, run_limited


def frame_folder(folder: Path, size: tuple[int, int], count: int = 3) -> Path:
    """``count`` frames of a pan over the astronaut at ``size`` (width, height), as PNGs."""
    folder.mkdir()
    width, height = size
    photo = cv2.resize(skimage.data.astronaut(), (width + count, height),
                       interpolation=cv2.INTER_AREA)
    for n in range(count):
        cv2.imwrite(str(folder / f"f_{n:04d}.png"), photo[:, n : n + width, ::-1])
    return folder


def timed_clip(path: Path, times_ms: list[int], size: tuple[int, int] = (32, 24)) -> Path:
    """A lossless clip (FFV1 in Matroska) whose frames are at ``times_ms``."""
    width, height = size
    rng = np.random.default_rng(0)
    with av.open(str(path), "w") as container:
        stream = container.add_stream("ffv1", rate=25)
        stream.width, stream.height, stream.pix_fmt = width, height, "bgr0"
        stream.codec_context.time_base = Fraction(1, 1000)
        for time in times_ms:
            rgb = rng.integers(0, 255, (height, width, 3), dtype=np.uint8)
            frame = av.VideoFrame.from_ndarray(rgb, format="rgb24").reformat(format="bgr0")
            frame.pts, frame.time_base = time, Fraction(1, 1000)
            container.mux(stream.encode(frame))
        container.mux(stream.encode(None))
    return path


def no_parts(folder: Path) -> bool:
    return not any(p.name.endswith(".parts") for p in folder.iterdir())


# ---- Codecs kept to the sizes they encode ----


def test_a_video_of_one_or_two_frames_encodes_as_hevc_every_time_in_a_child(tmp_path):
    """x265's B-frames made an MP4 of one or two frames fail at random (most encodes in some
    processes); such a video is encoded without them, and its probe is as short."""
    runs, counts = [], []
    for count in (1, 2):
        frames = frame_folder(tmp_path / f"frames_{count}", (64, 64), count)
        for n in range(4):
            runs.append(["video", str(frames), "-o", str(tmp_path / f"v{count}_{n}.mp4"),
                         "--codec", "hevc", "-q", "--workers", "1"])
            counts.append(count)
    results = run_limited(runs, tmp_path, timeout=300)
    for argv, count, result in zip(runs, counts, results, strict=True):
        assert result["code"] == 0, (argv, result["stderr"])
        with av.open(argv[3]) as video:
            assert sum(1 for _ in video.decode(video=0)) == count

@pytest.mark.slow
def test_each_codec_encodes_from_its_least_size_in_a_child(tmp_path):
    """Each codec the command offers, at its least size and just above, and at sizes that
    aborted the process (x265 at 34 x 18, SVT-AV1 at 8 x 8) refused in one line."""
    suffixes = {name: next(s for s, c in CONTAINERS.items() if name in c.codecs)
                for name in CODECS}
    runs, expected = [], []
    for name, codec in CODECS.items():
        least = tuple(max(2, side) for side in codec.smallest)
        for width, height in {least, (least[0] + 1, least[1] + 3)}:
            frames = frame_folder(tmp_path / f"{name}_{width}x{height}", (width, height))
            out = tmp_path / f"{name}_{width}x{height}{suffixes[name]}"
            runs.append(["video", str(frames), "-o", str(out), "--codec", name, "-q",
                         "--workers", "1"])
            expected.append(None)
    for name, size in (("hevc", (34, 18)), ("hevc", (36, 24)), ("av1", (8, 8))):
        frames = frame_folder(tmp_path / f"refused_{name}_{size[0]}", size)
        runs.append(["video", str(frames), "-o", str(tmp_path / f"r_{name}.mp4"), "--codec",
                     name, "--workers", "1"])
        least = CODECS[name].smallest
        expected.append(f"--codec {name} cannot encode {size[0]} x {size[1]} frames: it "
                        f"needs at least {least[0]} x {least[1]}")
    for argv, result, words in zip(runs, run_limited(runs, tmp_path, timeout=300), expected,
                                   strict=True):
        if words is None:
            assert result["code"] == 0, (argv, result["stderr"])
            assert Path(argv[3]).stat().st_size > 0
        else:
            assert_one_line_error(result, 2, words)
            assert not Path(argv[3]).exists()
    assert no_parts(tmp_path)


# ---- Optical flow at the working size ----

def test_frames_too_thin_for_flow_at_the_working_size_paint_in_a_child(tmp_path):
    """16000 x 16 is painted at 1000 x 1, which DIS refused (a traceback); 100 x 8 crashed
    the process inside DIS."""
    runs = []
    for size in ((16000, 16), (100, 8), (11, 11), (1000, 11)):
        frames = frame_folder(tmp_path / f"in_{size[0]}x{size[1]}", size)
        runs.append(["video", str(frames), "-o", str(tmp_path / f"{size[0]}x{size[1]}.mkv"),
                     "--workers", "1", "-q"])
    for argv, result in zip(runs, run_limited(runs, tmp_path, timeout=300), strict=True):
        assert result["code"] == 0 and result["stderr"] == "", (argv, result)
        with av.open(argv[3]) as container:
            assert sum(1 for _ in container.decode(video=0)) == 3


def test_flow_comes_out_at_the_frames_size_and_finds_a_shift():
    from painterly_vec.video.flow import MIN_FLOW_SIDE, optical_flow

    photo = cv2.cvtColor(skimage.data.astronaut(), cv2.COLOR_RGB2GRAY)
    strip = np.ascontiguousarray(photo[200 : 200 + MIN_FLOW_SIDE // 2, 100:300])
    moved = np.roll(strip, 2, axis=1)
    flow = optical_flow(strip, moved)
    assert flow.shape == (*strip.shape, 2) and flow.flags.c_contiguous
    # Away from the edges the strip moved 2 pixels right.
    assert abs(float(np.median(flow[:, 40:-40, 0])) - 2.0) < 0.5


# ---- Timestamps a container cannot hold ----

def test_a_gap_an_mp4_cannot_hold_is_refused_before_painting_in_a_child(tmp_path):
    clip = timed_clip(tmp_path / "gap.mkv", [0, 40, 40 + 10**9])
    out = tmp_path / "painted.mp4"
    base = ["video", str(clip), "-o", str(out), "--workers", "1"]
    gap, resume, mkv, avi = run_limited([base, [*base, "--resume"],
                                         ["video", str(clip), "-o", str(tmp_path / "p.mkv"),
                                          "--workers", "1", "-q"],
                                         ["video", str(clip), "-o", str(tmp_path / "p.avi"),
                                          "--workers", "1", "-q"]], tmp_path)
    assert_one_line_error(gap, 1, "cannot hold the frames painted 2 and 3, 1,000,000.000 s "
                          "apart", "a .mp4 holds 33,554.432 s", "(--frames 2)")
    assert_one_line_error(resume, 1, "nothing to resume")
    assert mkv["code"] == 0, mkv  # Matroska holds it
    assert_one_line_error(avi, 1, "a .avi holds 30.000 s between two frames")
    assert not out.exists() and no_parts(tmp_path)


def test_frames_of_one_time_are_timed_one_tick_apart_in_a_child(tmp_path):
    """The MP4, MOV and AVI muxers refused them once every frame was painted ("invalid
    argument; the finished segments are kept: free space, then --resume", for ever)."""
    clip = timed_clip(tmp_path / "repeated.mkv", [0, 40, 40, 80, 120, 120, 200])
    outs = [tmp_path / f"painted{suffix}" for suffix in (".mp4", ".mov", ".avi", ".mkv")]
    results = run_limited([["video", str(clip), "-o", str(out), "--workers", "1", "-q"]
                           for out in outs], tmp_path)
    for out, result in zip(outs, results, strict=True):
        assert result["code"] == 0 and not result["stderr"], result
        with av.open(str(out)) as container:
            times = [frame.time for frame in container.decode(video=0)]
        assert len(times) == 7 and all(np.diff(times) > 0), times
        assert times[1] == pytest.approx(0.04, abs=0.002)
        assert times[-1] == pytest.approx(0.2, abs=0.002)
    assert no_parts(tmp_path)


def test_an_mp4_holds_a_gap_just_under_its_stated_bound(tmp_path):
    longest = CONTAINERS[".mp4"].longest_gap(Fraction(1, 1000))
    assert longest is not None
    gap = int(longest * 1000)
    clip = timed_clip(tmp_path / "gap.mkv", [0, 40, 40 + gap, 80 + gap])
    out = tmp_path / "painted.mp4"
    assert main(["video", str(clip), "-o", str(out), "--workers", "1", "-q"]) == 0
    with av.open(str(out)) as container:
        times = [frame.time for frame in container.decode(video=0)]
    assert times[2] - times[0] == pytest.approx(gap / 1000 + 0.04, abs=0.01)


# ---- Failed and damaged jobs ----

def test_a_job_that_fails_before_its_first_segment_leaves_no_parts_in_a_child(tmp_path):
    one = frame_folder(tmp_path / "one", (1, 1))
    [result] = run_limited([["video", str(one), "-o", str(tmp_path / "v.mkv")]], tmp_path)
    assert_one_line_error(result, 1, "are 1 x 1 pixels; a frame needs at least 2 x 2")
    assert no_parts(tmp_path)


def test_a_segment_that_fails_before_any_finished_takes_the_parts_away(tmp_path, monkeypatch,
                                                                       capsys):
    from painterly_vec.errors import VideoError
    from painterly_vec.video.painter import VideoPainter

    def fail(self, frame, **options):
        raise VideoError("the painter failed")

    frames = frame_folder(tmp_path / "in", (24, 16))
    monkeypatch.setattr(VideoPainter, "step", fail)
    assert main(["video", str(frames), "-o", str(tmp_path / "v.mkv"), "--workers", "1"]) == 1
    assert "the painter failed" in capsys.readouterr().err
    assert no_parts(tmp_path)


@pytest.mark.parametrize(("change", "words"), [
    ({"timeline": {"rate": "0"}}, "its rate is 0 and its time base 1/25; both must be above 0"),
    ({"timeline": {"times": [0, 2, 1]}}, "its frames' times are not in order from 0"),
    ({"timeline": {"rate": "1e400"}}, "is beyond FFmpeg's fractions"),
    ({"timeline": {"time_base": "1/4294967296"}}, "is beyond FFmpeg's fractions"),
    ({"segments": [{"start": 3}]}, "its segment 1 is out of order"),
    ({"items": []}, "its size or frame numbers are out of range"),
    ({"size": [100000, 100000]}, "its size or frame numbers are out of range"),
])
def test_a_damaged_plan_is_one_line_in_a_child(tmp_path, monkeypatch, change, words):
    from painterly_vec.video.painter import VideoPainter

    step, calls = VideoPainter.step, []

    def stop_after_the_first_segment(self, frame, **options):
        calls.append(1)
        if len(calls) > 9:  # the first segment: its 3 frames and the 6 it fades over
            raise KeyboardInterrupt
        return step(self, frame, **options)

    frames = frame_folder(tmp_path / "in", (24, 16), count=9)
    out = tmp_path / "v.mkv"
    args = ["video", str(frames), "-o", str(out), "--segment", "3", "--workers", "1", "-q"]
    monkeypatch.setattr(VideoPainter, "step", stop_after_the_first_segment)
    assert main(args) == 130
    monkeypatch.undo()
    plan_file = tmp_path / ".v.mkv.parts" / "plan.json"
    plan = json.loads(plan_file.read_text())
    for key, value in change.items():
        if isinstance(value, dict):
            plan[key].update(value)
        elif key == "segments":
            plan[key][0].update(value[0])
        else:
            plan[key] = value
    plan_file.write_text(json.dumps(plan))
    [result] = run_limited([[*args, "--resume"]], tmp_path)
    assert_one_line_error(result, 1, "cannot read the job's plan", words,
                          "paint again without --resume")
    assert not out.exists()


# ---- A short clip in segments ----

def test_a_short_clip_is_cut_by_its_length_alone():
    from painterly_vec.video.segments import segment_length

    assert segment_length(125, 25) == 63  # 5 s: two segments of 2.5 s
    assert segment_length(49, 25) == 49  # under 4 s: one
    assert segment_length(500, 25) == 125  # 20 s: four of 5 s
    assert segment_length(5000, 25) == 250  # long: 10 s each
    assert segment_length(125, 25, asked=8) == 8


@pytest.mark.slow
def test_a_short_clip_on_two_workers_paints_two_segments_the_same_bytes(tmp_path):
    from painterly_vec.algorithm.settings import PaintSettings
    from painterly_vec.video.frames import FrameSource
    from painterly_vec.video.job import VideoJob, VideoSettings
    from painterly_vec.video.metrics import warping_error

    from .clips import decoded_frames

    frames = frame_folder(tmp_path / "in", (48, 32), count=100)  # 4 s at 25 frames a second
    settings = VideoSettings(PaintSettings.parse("impressionist", seed=1))
    outputs = {}
    for workers in (2, 1):
        job = VideoJob(FrameSource(frames), tmp_path / f"w{workers}.mkv", settings,
                       workers=workers)
        job.run()
        assert [(s.start, s.end) for s in job.segments] == [(0, 50), (50, 100)]
        assert job.painted == 100
        outputs[workers] = (tmp_path / f"w{workers}.mkv").read_bytes()
    assert outputs[1] == outputs[2]
    # The seam, cross-faded, keeps the warping error near a single segment's.
    single = VideoJob(FrameSource(frames), tmp_path / "single.mkv",
                      VideoSettings(settings.paint, segment=100), workers=1)
    single.run()
    source = [cv2.imread(str(p))[..., ::-1] for p in sorted((tmp_path / "in").iterdir())]
    split = warping_error(source, decoded_frames(tmp_path / "w2.mkv"))
    whole = warping_error(source, decoded_frames(tmp_path / "single.mkv"))
    assert split <= 1.25 * whole, (split, whole)


def test_ctrl_c_in_the_first_segment_says_nothing_is_kept(tmp_path, monkeypatch, capsys):
    from .test_video_job import stop_after_the_first_segment

    frames = frame_folder(tmp_path / "in", (24, 16), count=9)
    stop_after_the_first_segment(monkeypatch, frames=2)
    assert main(["video", str(frames), "-o", str(tmp_path / "v.mkv"), "--segment", "3",
                 "--workers", "1"]) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nothing is kept to resume" in err, err
    assert no_parts(tmp_path)


def test_a_full_disk_in_the_first_segment_does_not_offer_a_resume(tmp_path, monkeypatch, capsys):
    import errno

    import painterly_vec.video.job as job

    def full(*args, **options):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(tmp_path / "png" / "f.png"))

    frames = frame_folder(tmp_path / "in", (24, 16))
    monkeypatch.setattr(job, "write_frame", full)
    assert main(["video", str(frames), "-o", str(tmp_path / "v.mkv"), "--png-dir",
                 str(tmp_path / "png"), "--workers", "1"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no space left on device; no segment was finished" in err
    assert "--resume" not in err and no_parts(tmp_path)
