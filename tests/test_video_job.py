"""Segmented video jobs: the same bytes on every engine, cross-fades, hard stops and resumes."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import cairosvg
import cv2
import numpy as np
import pytest
import skimage.data

from painterly_vec.cli import main
from painterly_vec.errors import VideoError
from painterly_vec.video.segments import Segment, blend, plan_segments, scan_cuts

from .limited import assert_one_line_error, run_limited
from .test_hostile import png_claiming

SIZE = (48, 32)


@pytest.fixture(scope="module")
def clip(tmp_path_factory) -> Path:
    """A 20-frame pan over the astronaut, then a cut to the cat's negative for 6 frames."""
    folder = tmp_path_factory.mktemp("clip")
    astronaut = cv2.resize(skimage.data.astronaut(), (160, 160), interpolation=cv2.INTER_AREA)
    cat = cv2.resize(skimage.data.chelsea(), SIZE, interpolation=cv2.INTER_AREA)
    width, height = SIZE
    frames = [astronaut[30 : 30 + height, 20 + t : 20 + t + width] for t in range(20)]
    frames += [255 - np.roll(cat, t, axis=1) for t in range(6)]
    for n, frame in enumerate(frames, start=1):
        cv2.imwrite(str(folder / f"f_{n:03d}.png"), frame[..., ::-1])
    return folder


def video_frames(path: Path) -> list[np.ndarray]:
    capture = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, frame = capture.read()
        if not ok:
            return frames
        frames.append(frame)


def paint_job(clip: Path, out: Path, *extra: str) -> dict[str, bytes]:
    """Run the video command; the bytes of its SVG and PNG frames and its decoded video."""
    out.mkdir(exist_ok=True)
    code = main(["video", str(clip), "-o", str(out / "v.mkv"), "--svg-dir", str(out / "svg"),
                 "--png-dir", str(out / "png"), "--segment", "8", "-q", *extra])
    assert code == 0
    return paint_job_files(out)


@pytest.fixture(scope="module")
def one_process(clip, tmp_path_factory) -> dict[str, bytes]:
    return paint_job(clip, tmp_path_factory.mktemp("one"), "--workers", "1")


def test_segments_start_at_cuts_and_fade_only_inside_shots():
    segments = plan_segments(26, [20], length=8, fade=3)
    assert [(s.start, s.end, s.stop, s.fade_in) for s in segments] == [
        (0, 8, 11, 0), (8, 16, 19, 3), (16, 20, 20, 3), (20, 26, 26, 0)]
    assert plan_segments(5, [], length=8, fade=3) == [Segment(0, 0, 5, 5, 0)]
    # No boundary within a fade of a cut: the segment runs on to it, and no fade crosses it.
    near = plan_segments(30, [18], length=8, fade=3)
    assert [(s.start, s.end, s.stop, s.fade_in) for s in near] == [
        (0, 8, 11, 0), (8, 18, 18, 3), (18, 26, 29, 0), (26, 30, 30, 3)]
    for segment in plan_segments(40, [9, 17, 31], length=4, fade=8):
        assert not any(segment.start < c < segment.stop for c in (9, 17, 31))


def test_the_scan_finds_the_cut(clip):
    frames = [cv2.imread(str(p))[..., ::-1] for p in sorted(clip.iterdir())]
    count, cuts, size = scan_cuts(frames)
    assert (count, cuts, size) == (26, [20], SIZE)


def test_every_frame_is_written_once_with_a_fade_inside_the_shot(one_process):
    assert sum(k.startswith("svg/") for k in one_process) == 26
    assert sum(k.startswith("video/") for k in one_process) == 26
    # The segments are kept losslessly: the video's frames are the PNG frames, exactly.
    for n in (0, 12, 25):
        png = cv2.imdecode(np.frombuffer(one_process[f"png/frame_{n + 1:06d}.png"], np.uint8),
                           cv2.IMREAD_COLOR)
        assert png.tobytes() == one_process[f"video/{n}"]
    fades = [k for k in one_process if k.startswith("svg/") and b'id="fade"' in one_process[k]]
    # Segments start at frame 9 (fading in over 8 frames) and at the cut, 21; none at 17, a
    # fade's length before the cut.
    assert fades == [f"svg/frame_{n:06d}.svg" for n in range(9, 17)]


def test_two_workers_and_a_dask_cluster_give_the_same_bytes(clip, one_process, tmp_path):
    assert paint_job(clip, tmp_path / "two", "--workers", "2") == one_process
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address="127.0.0.1:0") as cluster:
        assert paint_job(clip, tmp_path / "dask", "--scheduler",
                         cluster.scheduler_address) == one_process


def test_a_fade_frame_svg_renders_as_its_blended_png(one_process):
    svg = one_process["svg/frame_000012.svg"]
    drawn = cv2.imdecode(np.frombuffer(cairosvg.svg2png(bytestring=svg), np.uint8),
                         cv2.IMREAD_COLOR).astype(np.int16)
    png = cv2.imdecode(np.frombuffer(one_process["png/frame_000012.png"], np.uint8),
                       cv2.IMREAD_COLOR).astype(np.int16)
    # The PNG is drawn by the raster core, the SVG here by cairo: on frames of 48 x 32 the
    # strokes' edges are most of the picture, so the bound is test_raster's for cairosvg.
    assert np.abs(drawn - png).mean() < 1.0
    assert np.array_equal(blend(np.zeros((1, 1, 3), np.uint8), np.full((1, 1, 3), 200, np.uint8),
                                0.25), np.full((1, 1, 3), 50, np.uint8))


def test_kill_9_then_resume_gives_the_same_bytes(clip, one_process, tmp_path):
    out = tmp_path / "out"
    (out / "svg").mkdir(parents=True)
    (out / "v.mkv").write_bytes(b"an older video")
    args = [str(clip), "-o", str(out / "v.mkv"), "--svg-dir", str(out / "svg"), "--png-dir",
            str(out / "png"), "--segment", "8", "-q", "--workers", "1"]
    script = f"import sys; from painterly_vec.cli import main; sys.exit(main(['video', *{args}]))"
    child = subprocess.Popen([sys.executable, "-c", script], start_new_session=True)
    parts = out / ".v.mkv.parts"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and child.poll() is None:
        if parts.is_dir() and any(p.name.startswith("segment_") and p.suffix == ".nut"
                                  for p in parts.iterdir()):
            break
        time.sleep(0.01)
    os.killpg(child.pid, signal.SIGKILL)
    child.wait()
    # Stopped after its first segment: the old video is whole, the finished segment kept.
    assert (out / "v.mkv").read_bytes() == b"an older video"
    assert (parts / "segment_00000.nut").is_file()
    assert main(["video", *args, "--resume"]) == 0
    assert paint_job_files(out) == one_process
    assert sorted(p.name for p in out.iterdir()) == ["png", "svg", "v.mkv"]  # nothing left


def paint_job_files(out: Path) -> dict[str, bytes]:
    files = {f"{p.parent.name}/{p.name}": p.read_bytes()
             for p in sorted((out / "svg").iterdir()) + sorted((out / "png").iterdir())
             if not p.name.startswith(".")}
    return files | {f"video/{n}": f.tobytes() for n, f in enumerate(video_frames(out / "v.mkv"))}


def stop_after_the_first_segment(monkeypatch, frames: int = 16) -> None:
    """Ctrl-C once the first segment's ``frames`` (with those it fades over) are painted: a
    job stopped before it would leave nothing to resume."""
    from painterly_vec.video.painter import VideoPainter

    step, calls = VideoPainter.step, []

    def stop(self, frame, **options):
        calls.append(1)
        if len(calls) > frames:
            raise KeyboardInterrupt
        return step(self, frame, **options)

    monkeypatch.setattr(VideoPainter, "step", stop)


def test_resume_refuses_another_input_and_other_settings(clip, tmp_path, capsys, monkeypatch):
    stop_after_the_first_segment(monkeypatch)
    out = tmp_path / "v.mkv"
    assert main(["video", str(clip), "-o", str(out), "--workers", "1", "-q", "--segment",
                 "8"]) == 130
    monkeypatch.undo()
    other = tmp_path / "other"
    other.mkdir()
    for p in sorted(clip.iterdir())[:4]:
        (other / p.name).write_bytes(p.read_bytes())
    capsys.readouterr()
    assert main(["video", str(other), "-o", str(out), "--resume", "--workers", "1",
                 "--segment", "8"]) == 1
    assert "painted another input" in capsys.readouterr().err
    assert main(["video", str(clip), "-o", str(out), "--resume", "--seed", "3", "--segment",
                 "8"]) == 1
    assert "other settings" in capsys.readouterr().err


def test_resume_notices_an_emphasis_map_changed_since(clip, tmp_path, capsys, monkeypatch):
    first = cv2.imread(str(sorted(clip.iterdir())[0]))
    mask = tmp_path / "mask.png"
    cv2.imwrite(str(mask), np.full(first.shape[:2], 255, np.uint8))
    out = tmp_path / "v.mkv"
    command = ["video", str(clip), "-o", str(out), "--workers", "1", "-q", "--emphasis",
               str(mask), "--segment", "8"]
    stop_after_the_first_segment(monkeypatch)
    assert main(command) == 130
    monkeypatch.undo()
    cv2.imwrite(str(mask), np.zeros(first.shape[:2], np.uint8))  # another map, the same name
    capsys.readouterr()
    assert main([*command, "--resume"]) == 1
    err = capsys.readouterr().err
    assert "other settings" in err and "--emphasis" in err, err


def test_frames_over_the_pixel_budget_are_refused_before_decoding(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    for n in range(3):
        (folder / f"f_{n}.png").write_bytes(png_claiming(30000, 30000))
    results = run_limited([["video", str(folder), "-o", str(tmp_path / "v.mkv"), "-q",
                            "--workers", "1"]], tmp_path, budget=10)
    assert_one_line_error(results[0], 1, "30000 x 30000", "--max-pixels")
    assert not (tmp_path / "v.mkv").exists()


def test_frames_of_odd_size_keep_every_pixel(clip, tmp_path):
    odd = tmp_path / "odd"
    odd.mkdir()
    for n, path in enumerate(sorted(clip.iterdir())[:12]):
        cv2.imwrite(str(odd / f"f_{n:02d}.png"), cv2.imread(str(path))[:31, :47])
    out = tmp_path / "out"
    paint_job(odd, out, "--workers", "1", "--segment", "5")
    sizes = {cv2.imread(str(p)).shape[:2] for p in (out / "png").iterdir()}
    assert sizes == {(31, 47)}  # the fade frames too, made from the lossless segments


def test_resume_refuses_changed_frames_of_a_folder_and_other_outputs(clip, tmp_path, capsys,
                                                                     monkeypatch):
    from painterly_vec.video.painter import VideoPainter

    frames = tmp_path / "frames"
    frames.mkdir()
    for path in sorted(clip.iterdir())[:10]:
        (frames / path.name).write_bytes(path.read_bytes())
    calls = []
    step = VideoPainter.step

    def stop_later(self, frame, **options):
        calls.append(1)
        if len(calls) == 12:  # in the second segment
            raise KeyboardInterrupt
        return step(self, frame, **options)

    monkeypatch.setattr(VideoPainter, "step", stop_later)
    out = tmp_path / "v.mkv"
    base = ["video", str(frames), "-o", str(out), "--workers", "1", "--segment", "5"]
    assert main([*base, "-q"]) == 130
    monkeypatch.undo()
    capsys.readouterr()
    assert main([*base, "--resume", "--frames", "6"]) == 1
    assert "other outputs (--frames, --svg-dir, --png-dir)" in capsys.readouterr().err
    assert main([*base, "--resume", "--svg-dir", str(tmp_path / "svg")]) == 1
    assert "--svg-dir" in capsys.readouterr().err
    first = sorted(frames.iterdir())[0]
    first.write_bytes(sorted(clip.iterdir())[-1].read_bytes())  # a frame changed since
    assert main([*base, "--resume"]) == 1
    assert "painted another input" in capsys.readouterr().err


def test_a_worker_of_a_replaced_job_writes_nothing(tmp_path):
    from painterly_vec.video.job import PLAN_NAME, _check_still_ours

    (tmp_path / PLAN_NAME).write_text('{"job": "new"}')
    _check_still_ours(tmp_path, "new")
    with pytest.raises(VideoError, match="replaced"):
        _check_still_ours(tmp_path, "old")
    (tmp_path / PLAN_NAME).unlink()
    with pytest.raises(VideoError, match="replaced"):
        _check_still_ours(tmp_path, "new")


def test_ctrl_c_while_the_frames_are_scanned_says_there_is_nothing_to_resume(
        clip, tmp_path, capsys, monkeypatch):
    import painterly_vec.video.job as job

    def interrupted(frames):
        raise KeyboardInterrupt

    monkeypatch.setattr(job, "scan_cuts", interrupted)
    assert main(["video", str(clip), "-o", str(tmp_path / "v.mkv"), "--workers", "1"]) == 130
    assert "before painting began" in capsys.readouterr().err


def test_a_segment_reads_only_its_own_frames(clip, tmp_path, monkeypatch):
    import painterly_vec.video.frames as frames

    reads = []
    imread = cv2.imread

    def counted(name, *args):
        reads.append(name)
        return imread(name, *args)

    monkeypatch.setattr(frames.cv2, "imread", counted)
    assert main(["video", str(clip), "-o", str(tmp_path / "v.mkv"), "--segment", "8",
                 "--workers", "1", "-q"]) == 0
    painted = sum(s.stop - s.start for s in plan_segments(26, [20], length=8, fade=8))
    assert len(reads) == 26 + painted  # the scan, then each segment's frames once


@pytest.fixture(scope="module")
def clip_video(clip, tmp_path_factory) -> Path:
    """The clip as an MPEG-4 video at 25 frames a second."""
    path = tmp_path_factory.mktemp("clip_video") / "clip.mp4"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 25, SIZE)
    for name in sorted(clip.iterdir()):
        writer.write(cv2.imread(str(name)))
    writer.release()
    return path


@pytest.fixture()
def grabs(monkeypatch) -> list[int]:
    """Counts the frames OpenCV grabs (through the real capture, which does the work)."""
    import painterly_vec.video.frames as frames

    counted: list[int] = []
    capture = cv2.VideoCapture

    class CountedCapture:
        def __init__(self, *args) -> None:
            self.capture = capture(*args)

        def grab(self) -> bool:
            counted.append(1)
            return self.capture.grab()

        def __getattr__(self, name: str):
            return getattr(self.capture, name)

    monkeypatch.setattr(frames.cv2, "VideoCapture", CountedCapture)
    return counted


def test_an_evenly_timed_video_is_sought_to_a_segments_first_frame(clip_video, grabs):
    from painterly_vec.video.frames import FrameSource

    source = FrameSource(clip_video)
    every = [frame.tobytes() for frame in source.frames()]
    assert len(every) == 26 and source.evenly_timed
    for first in (1, 13, 25):
        frames = FrameSource(clip_video).frames(skip_items=first, seek=True)
        assert [frame.tobytes() for frame in frames] == every[first:]
    assert grabs == []
    frames = FrameSource(clip_video).frames(skip_items=13)  # without seek: every frame grabbed
    assert [frame.tobytes() for frame in frames] == every[13:] and len(grabs) == 13


def test_a_seek_past_the_end_grabs_its_way_there_and_finds_nothing(clip_video, grabs):
    from painterly_vec.video.frames import FrameSource

    with pytest.raises(VideoError, match="no readable frames"):
        list(FrameSource(clip_video).frames(skip_items=40, seek=True))
    assert len(grabs) == 40


def test_a_video_file_job_paints_what_a_folder_of_its_frames_paints(clip_video, tmp_path,
                                                                   grabs):
    decoded = tmp_path / "decoded"
    decoded.mkdir()
    for n, frame in enumerate(video_frames(clip_video), start=1):
        cv2.imwrite(str(decoded / f"f_{n:03d}.png"), frame)
    # One worker paints in this process, where the grabs are counted: the segments that start
    # inside the video seek there.
    from_video = paint_job(clip_video, tmp_path / "video", "--workers", "1")
    assert grabs == []
    assert sum(k.startswith("svg/") for k in from_video) == 26
    assert from_video == paint_job(decoded, tmp_path / "folder", "--workers", "1")


@pytest.mark.parametrize("confirmed", ["neither", "the frame before only"])
def test_a_seek_that_time_does_not_confirm_grabs_instead(clip_video, grabs, monkeypatch,
                                                         confirmed):
    from painterly_vec.video.frames import FrameSource

    every = [frame.tobytes() for frame in FrameSource(clip_video).frames()]
    # OpenCV's seek lands right here; these stand in for a video where it lands elsewhere:
    # before the first frame read, or on that frame.
    monkeypatch.setattr(FrameSource, "_at_time_of",
                        lambda self, capture, index: confirmed != "neither" and index == 12)
    frames = FrameSource(clip_video).frames(skip_items=13, seek=True)
    assert [frame.tobytes() for frame in frames] == every[13:] and len(grabs) == 13


def test_a_video_with_an_undecodable_frame_is_not_evenly_timed(tmp_path):
    from painterly_vec.video.frames import FrameSource

    path = tmp_path / "noise.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 25, SIZE)
    noise = np.random.default_rng(0).integers(0, 256, (26, SIZE[1], SIZE[0], 3), np.uint8)
    for frame in noise:
        writer.write(frame)
    writer.release()
    source = FrameSource(path)
    assert len(list(source.frames())) == 26 and source.evenly_timed
    data = bytearray(path.read_bytes())
    jpegs = [i for i in range(len(data) - 2) if data[i : i + 3] == b"\xff\xd8\xff"]
    data[jpegs[12] : jpegs[12] + 300] = bytes(300)  # frame 12's JPEG headers
    path.write_bytes(bytes(data))
    skipped: list[int] = []
    source = FrameSource(path)
    assert len(list(source.frames(on_skip=lambda position, _: skipped.append(position)))) == 25
    assert skipped == [12] and not source.evenly_timed


def test_a_resume_takes_away_what_a_killed_run_left_half_written(clip, tmp_path, monkeypatch):
    """kill -9 of the client (its workers end with it) leaves each file being written as its
    temporary: a chunk in the parts folder (as large as its frames), a frame in --svg-dir.
    Every resume left more of them."""
    stop_after_the_first_segment(monkeypatch)
    out, svg = tmp_path / "v.mkv", tmp_path / "svg"
    args = ["video", str(clip), "-o", str(out), "--segment", "8", "--workers", "1", "-q",
            "--svg-dir", str(svg)]
    assert main(args) == 130
    monkeypatch.undo()
    parts = tmp_path / ".v.mkv.parts"
    left = [parts / ".segment_00001.1a2b3c4d.nut", parts / ".segment_00001_frame_000020.npz"
            ".5e6f7a8b.tmp", svg / ".frame_000012.svg.9c0d1e2f.tmp"]
    kept = [svg / ".frame_notes.tmp", svg / "frame_000099.svg", tmp_path / ".segment_x.nut"]
    for path in left + kept:
        path.write_bytes(b"half written")
    stop_after_the_first_segment(monkeypatch, frames=4)  # a resume stopped in its turn
    assert main([*args, "--resume"]) == 130
    monkeypatch.undo()
    assert (parts / "plan.json").is_file() and not any(path.exists() for path in left)
    for path in left:
        path.write_bytes(b"half written")
    [result] = run_limited([[*args, "--resume"]], tmp_path)
    assert result["code"] == 0, result
    assert out.is_file() and not parts.exists()
    assert not any(path.exists() for path in left)
    assert all(path.read_bytes() == b"half written" for path in kept)


@pytest.mark.parametrize("damage", [
    lambda chunk: chunk[: len(chunk) // 2],
    lambda chunk: b"",  # no video at all: FFmpeg would not open these (a traceback)
    lambda chunk: b"not a chunk" * 100,
], ids=["cut short", "empty", "other bytes"])
def test_a_damaged_segment_stops_the_resume_with_one_line(clip, tmp_path, monkeypatch, damage):
    stop_after_the_first_segment(monkeypatch)  # its 8 frames and 8 more to fade over
    out = tmp_path / "v.mkv"
    args = ["video", str(clip), "-o", str(out), "--segment", "8", "--workers", "1", "-q"]
    assert main(args) == 130
    monkeypatch.undo()
    chunk = tmp_path / ".v.mkv.parts" / "segment_00000.nut"
    chunk.write_bytes(damage(chunk.read_bytes()))
    [result] = run_limited([[*args, "--resume"]], tmp_path)
    assert_one_line_error(result, 1, "segment 1 of the job is damaged")
    assert not out.exists()



@pytest.mark.parametrize(("size", "svg", "chunks", "cut_short"), [
    # Room for the first segment's chunk (16 frames, 40 KB), not the second's.
    ("60k", False, ["segment_00000.nut"], ".segment_00001."),
    # Room for every chunk and fade painting, not for the video made from them.
    ("400k", True, [f"segment_0000{n}.nut" for n in range(3)], "video.mkv"),
])
def test_a_full_disk_is_named_and_resume_after_freeing_space_gives_the_same_bytes(
        clip, one_process, tmp_path, capsys, size, svg, chunks, cut_short):
    from .disk import resize_disk, small_disk

    out = tmp_path / "out"
    (out / "svg").mkdir(parents=True)
    with small_disk(tmp_path / "disk", size) as disk:
        args = ["video", str(clip), "-o", str(disk / "v.mkv"), "--png-dir", str(out / "png"),
                "--segment", "8", "-q", "--workers", "1"]
        args += ["--svg-dir", str(out / "svg")] if svg else []
        assert main(args) == 1
        err = capsys.readouterr().err
        parts = disk / ".v.mkv.parts"
        assert err.count("\n") == 1 and "Traceback" not in err, err
        assert "no space left on device" in err and str(parts / cut_short) in err, err
        assert "--resume" in err
        # Only whole segments are kept: one cut short is not renamed into place.
        kept = sorted(p.name for p in parts.iterdir() if p.suffix == ".nut")
        assert kept == chunks and not any(p.name.startswith(".") for p in parts.iterdir())
        assert len(video_frames(parts / "segment_00000.nut")) == 16
        assert not (disk / "v.mkv").exists()
        resize_disk(disk, "4m")
        assert main([*args, "--resume"]) == 0
        frames = {f"video/{n}": f.tobytes() for n, f in enumerate(video_frames(disk / "v.mkv"))}
        assert sorted(p.name for p in disk.iterdir()) == ["v.mkv"]  # the parts removed
    files = {f"{p.parent.name}/{p.name}": p.read_bytes()
             for p in sorted((out / "svg").iterdir()) + sorted((out / "png").iterdir())}
    expected = one_process if svg else {k: v for k, v in one_process.items()
                                        if not k.startswith("svg/")}
    assert files | frames == expected


def test_a_fade_frame_is_both_paintings_with_every_id_once():
    import xml.etree.ElementTree as ElementTree

    import painterly_vec as pv
    from painterly_vec.video.segments import faded_svg

    photo = np.full((24, 32, 3), 90, np.uint8)
    photo[:, 16:] = (200, 40, 40)
    earlier, later = pv.paint(photo, "impressionist", seed=1), pv.paint(photo, "pointillist")
    root = ElementTree.fromstring(faded_svg(earlier, later, 0.25))
    ids = [element.get("id") for element in root.iter() if element.get("id")]
    assert len(ids) == len(set(ids))
    fade = root.find("{http://www.w3.org/2000/svg}g[@id='fade']")
    assert fade is not None and fade.get("opacity") == "0.75"
    paths = "{http://www.w3.org/2000/svg}path"
    assert len(fade.findall(f".//{paths}")) == earlier.stroke_count
    assert len(root.findall(f".//{paths}")) == earlier.stroke_count + later.stroke_count


def test_a_jobs_fingerprint_reads_as_the_plans_written_before():
    """A resume compares the plan's fingerprint: its text must not move between versions."""
    from painterly_vec.algorithm.settings import PaintSettings
    from painterly_vec.video.job import VideoSettings

    paint = PaintSettings.parse("impressionist", seed=3, work_size=640)
    text = VideoSettings(paint, coherence="paint-over").fingerprint(2)
    assert text == ("seed=3\ncoherence=paint-over\nkeyframe_every=None\nstart=0\nsegment=2\n"
                    f"fade=8\nwork_size=640\n{paint.style.to_toml()}")
    auto = PaintSettings.parse("impressionist", emphasis="auto")
    assert "\nwork_size=1000\nemphasis=auto\n" in VideoSettings(auto).fingerprint(1)


def test_a_stroke_budget_is_refused_for_a_video_not_left_unused():
    from painterly_vec.algorithm.settings import PaintSettings
    from painterly_vec.errors import OptionError
    from painterly_vec.video.job import VideoSettings
    from painterly_vec.video.painter import VideoPainter

    budget = PaintSettings.parse("impressionist", strokes=500)
    for make in (VideoSettings, VideoPainter.from_settings):
        with pytest.raises(OptionError, match=r"strokes = 500 applies to one photo .*, not "
                                              "to a video"):
            make(budget)
