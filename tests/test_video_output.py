"""The painted video as people watch, hear and edit it: codecs by container, the input's sound
cut to the frames painted, its timing, its quality against the PNG frames, and Chromium
playing every MP4 and WebM we write."""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

import av
import cv2
import numpy as np
import pytest
from scipy.signal import correlate

from painterly_vec.cli import main
from painterly_vec.formats.video_output import VideoOutput

from .clips import (
    SAMPLE_RATE,
    decoded_frames,
    frame_times,
    make_clip,
    sound,
    streams,
    video_seconds,
)
from .limited import assert_one_line_error, run_limited

FPS = 25
START, FRAMES = 5, 20  # the span painted of the 30-frame clip


@pytest.fixture(scope="module")
def clip(tmp_path_factory) -> Path:
    """30 frames of 96 x 64 H.264 at 25 a second, with a chirp as AAC sound."""
    return make_clip(tmp_path_factory.mktemp("clip") / "clip.mp4")


# The tests of the painted clip run on one worker, which paints it once.
PAINTED = pytest.mark.xdist_group("painted clip")


@pytest.fixture(scope="module")
def painted(tmp_path_factory) -> Path:
    """A 320 x 240 clip's frames 5 to 24 painted into out.mp4, with their PNG frames."""
    folder = tmp_path_factory.mktemp("painted")
    source = make_clip(folder / "clip.mp4", size=(320, 240))
    assert main(["video", str(source), "-o", str(folder / "out.mp4"), "--png-dir",
                 str(folder / "png"), "--start", str(START), "--frames", str(FRAMES),
                 "--workers", "1", "-q"]) == 0
    return folder


def span_of(clip: Path) -> np.ndarray:
    """The input's sound over the frames painted."""
    samples = sound(clip)
    return samples[START * SAMPLE_RATE // FPS : (START + FRAMES) * SAMPLE_RATE // FPS]


def assert_same_sound(output: np.ndarray, expected: np.ndarray) -> None:
    """The output's sound is the expected one, in sync within one frame, as long within one."""
    frame = SAMPLE_RATE // FPS
    assert abs(len(output) - len(expected)) <= frame, (len(output), len(expected))
    scores = correlate(output, expected, mode="full", method="fft")
    lag = int(np.argmax(scores)) - (len(expected) - 1)
    peak = scores.max() / (np.linalg.norm(output) * np.linalg.norm(expected))
    assert abs(lag) <= frame and peak > 0.9, (lag, peak)


@PAINTED
def test_the_mp4_is_h264_in_bt709_with_its_index_first(painted):
    out = painted / "out.mp4"
    assert streams(out) == [("video", "h264"), ("audio", "aac")]
    with av.open(str(out)) as container:
        context = container.streams.video[0].codec_context
        assert (context.pix_fmt, context.width, context.height) == ("yuv420p", 320, 240)
        assert (context.colorspace, context.color_primaries, context.color_trc) == (1, 1, 1)
    data = out.read_bytes()
    assert data.index(b"moov") < data.index(b"mdat")  # +faststart: plays while it downloads


@PAINTED
def test_the_sound_is_the_painted_span_and_lasts_as_long_as_the_picture(painted):
    out = painted / "out.mp4"
    assert abs(video_seconds(out) - FRAMES / FPS) < 1 / FPS
    assert_same_sound(sound(out), span_of(painted / "clip.mp4"))


@PAINTED
def test_the_mp4_is_within_2_grey_levels_of_the_png_frames_at_under_half_a_bit_a_pixel(
        painted):
    pngs = [cv2.imread(str(p))[..., ::-1] for p in sorted((painted / "png").glob("*.png"))]
    frames = decoded_frames(painted / "out.mp4")
    assert len(frames) == len(pngs) == FRAMES
    grey = np.array([0.299, 0.587, 0.114])
    grey_levels = np.mean([np.abs((a.astype(float) - b) @ grey).mean()
                           for a, b in zip(frames, pngs, strict=True)])
    # Each of R, G and B: colour at half resolution (4:2:0, what every player takes) alone
    # costs 1.75 levels on these strokes' edges.
    channels = np.mean([np.abs(a.astype(int) - b).mean() for a, b in zip(frames, pngs,
                                                                         strict=True)])
    with av.open(str(painted / "out.mp4")) as container:
        video_bytes = sum(p.size for p in container.demux(video=0))
    bits_a_pixel = 8 * video_bytes / (320 * 240 * FRAMES)
    assert grey_levels < 2.0 and channels < 2.75 and bits_a_pixel < 0.5, (
        grey_levels, channels, bits_a_pixel)


@pytest.mark.parametrize(("suffix", "codec", "expected"), [
    (".webm", None, [("video", "vp9"), ("audio", "opus")]),
    (".mov", None, [("video", "prores"), ("audio", "aac")]),
    (".mkv", None, [("video", "ffv1"), ("audio", "aac")]),
    (".mp4", "av1", [("video", "av1"), ("audio", "aac")]),
])
def test_each_container_holds_its_codec_and_the_cut_sound(clip, tmp_path, suffix, codec,
                                                          expected):
    out = tmp_path / f"out{suffix}"
    extra = [] if codec is None else ["--codec", codec]
    assert main(["video", str(clip), "-o", str(out), "--start", str(START), "--frames",
                 str(FRAMES), "--workers", "1", "-q", *extra]) == 0
    found = [(kind, "av1" if name == "libdav1d" else name) for kind, name in streams(out)]
    assert found == expected
    assert abs(video_seconds(out) - FRAMES / FPS) < 1 / FPS
    assert_same_sound(sound(out), span_of(clip))


def test_no_audio_and_a_silent_input_give_a_silent_video(clip, tmp_path):
    silent = make_clip(tmp_path / "silent.mp4", frames=6, sound=False)
    for source, extra in ((clip, ["--no-audio"]), (silent, [])):
        out = tmp_path / f"out-{source.stem}.mp4"
        assert main(["video", str(source), "-o", str(out), "--frames", "6", "--workers", "1",
                     "-q", *extra]) == 0
        assert streams(out) == [("video", "h264")]


def test_a_variable_frame_rate_keeps_its_timing(tmp_path):
    clip = make_clip(tmp_path / "phone.mp4", frames=12, size=(48, 32), durations_ms=(20, 40))
    out = tmp_path / "out.mp4"
    assert main(["video", str(clip), "-o", str(out), "--start", "2", "--workers", "1",
                 "-q"]) == 0
    expected = frame_times(clip)[2:]
    assert np.allclose(frame_times(out), np.subtract(expected, expected[0]), atol=1e-3)
    assert abs(len(sound(out)) / SAMPLE_RATE - (0.36 - 0.04)) < 1 / FPS


@pytest.mark.slow
def test_one_worker_two_workers_and_a_resume_give_the_same_bytes(clip, tmp_path, monkeypatch):
    from painterly_vec.video.painter import VideoPainter

    def run(name: str, *extra: str) -> int:
        return main(["video", str(clip), "-o", str(tmp_path / name), "--segment", "8", "-q",
                     *extra])

    assert run("one.mp4", "--workers", "1") == 0
    assert run("two.mp4", "--workers", "2") == 0
    step, calls = VideoPainter.step, []

    def stop_in_the_second_segment(self, frame, **options):
        calls.append(1)
        if len(calls) > 20:  # the first segment (8 frames and 8 to fade over) and 4 more
            raise KeyboardInterrupt
        return step(self, frame, **options)

    monkeypatch.setattr(VideoPainter, "step", stop_in_the_second_segment)
    assert run("resumed.mp4", "--workers", "1") == 130
    monkeypatch.undo()
    assert run("resumed.mp4", "--workers", "1", "--resume") == 0
    one = (tmp_path / "one.mp4").read_bytes()
    assert one == (tmp_path / "two.mp4").read_bytes() == (tmp_path / "resumed.mp4").read_bytes()
    assert_same_sound(sound(tmp_path / "one.mp4"), sound(clip))


def test_sound_that_cannot_be_decoded_is_left_out_and_said_so(clip, tmp_path):
    broken = tmp_path / "broken.mp4"
    with av.open(str(clip)) as source, av.open(str(broken), "w") as target:
        video = target.add_stream_from_template(source.streams.video[0])
        audio = target.add_stream_from_template(source.streams.audio[0])
        for packet in source.demux():
            if packet.dts is None:
                continue
            if packet.stream.type == "audio":  # the same timing, noise for the bytes
                noise = av.Packet(np.random.default_rng(0).bytes(packet.size))
                noise.pts, noise.dts, noise.time_base = packet.pts, packet.dts, packet.time_base
                noise.stream = audio
                target.mux(noise)
            else:
                packet.stream = video
                target.mux(packet)
    [result] = run_limited([["video", str(broken), "-o", str(tmp_path / "out.webm"),
                             "--frames", "6", "--workers", "1"]], tmp_path)
    assert result["code"] == 0 and "Traceback" not in result["stderr"], result
    assert "warning: a packet of audio stream 1 could not be decoded" in result["stderr"]
    assert streams(tmp_path / "out.webm")[0] == ("video", "vp9")


@pytest.mark.parametrize(("extra", "words"), [
    (["--codec", "vp9"], "--codec vp9 cannot be written to a .mp4 file, which holds h264, "
                         "hevc, av1"),
    (["--codec", "theora"], "the codecs are h264"),
    (["--crf", "99"], "--crf 99 must be from 0 to 51 for h264"),
    (["--preset", "turbo"], "--preset turbo must be one of ultrafast, superfast"),
])
def test_bad_encoding_options_are_one_line_before_any_work(clip, tmp_path, extra, words):
    [result] = run_limited([["video", str(clip), "-o", str(tmp_path / "out.mp4"), *extra]],
                           tmp_path)
    assert_one_line_error(result, 2, words)
    assert not list(tmp_path.glob("*.mp4")) and not list(tmp_path.glob(".out*"))


def test_a_crf_on_a_lossless_codec_is_refused(clip, tmp_path):
    [result] = run_limited([["video", str(clip), "-o", str(tmp_path / "out.mkv"), "--crf",
                             "10"]], tmp_path)
    assert_one_line_error(result, 2, "--crf 10 does not apply to ffv1")


@pytest.fixture(scope="module")
def browser():
    from .studio_harness import CHROMIUM

    try:
        from playwright import sync_api
    except ImportError:
        sync_api = None
    if sync_api is None or not shutil.which(CHROMIUM):
        if os.environ.get("CI"):
            pytest.fail("chromium or playwright is missing; .ci/run should have installed it")
        pytest.skip("chromium or playwright is not installed")
    with sync_api.sync_playwright() as playwright:
        launched = playwright.chromium.launch(
            executable_path=CHROMIUM,
            args=["--no-sandbox", "--autoplay-policy=no-user-gesture-required"])
        yield launched
        launched.close()


def played(browser, video: Path) -> dict:
    """What Chromium's <video> makes of a file: its state, error, width and, once it has
    played a moment, the bytes of sound it decoded."""
    page = browser.new_page()
    try:
        html = video.with_name(f"{video.name}.html")
        html.write_text(f'<video src="{video.name}" preload="auto"></video>')
        page.goto(html.as_uri())
        page.wait_for_function("() => { const v = document.querySelector('video'); "
                               "return v.readyState >= 2 || v.error; }", timeout=15_000)
        page.evaluate("() => document.querySelector('video').play().catch(() => {})")
        page.wait_for_timeout(400)
        return page.evaluate("""() => { const v = document.querySelector('video');
            return {ready: v.readyState, error: v.error && v.error.code, width: v.videoWidth,
                    duration: v.duration, sound: v.webkitAudioDecodedByteCount}; }""")
    finally:
        page.close()


@PAINTED
def test_chromium_plays_every_mp4_and_webm_we_write_with_its_sound(browser, painted, clip,
                                                                   small, tmp_path):
    webm = tmp_path / "out.webm"
    assert main(["video", str(clip), "-o", str(webm), "--frames", "12", "--workers", "1",
                 "-q"]) == 0
    timelapse = tmp_path / "timelapse.mp4"
    photo, _ = small
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--timelapse",
                 str(timelapse), "--timelapse-seconds", "1", "-q"]) == 0
    assert streams(timelapse) == [("video", "h264")]
    for video, width, sounds in ((painted / "out.mp4", 320, True), (webm, 96, True),
                                 (timelapse, 64, False)):
        seen = played(browser, video)
        assert seen["ready"] >= 2 and seen["error"] is None and seen["width"] == width, seen
        assert (seen["sound"] > 0) == sounds, (video.name, seen)


def test_chromium_refuses_mpeg4_part_2_as_the_check_of_the_check(browser, tmp_path):
    old = tmp_path / "old.mp4"
    writer = cv2.VideoWriter(str(old), cv2.VideoWriter_fourcc(*"mp4v"), FPS, (96, 64))
    for _ in range(5):
        writer.write(np.full((64, 96, 3), 128, np.uint8))
    writer.release()
    assert played(browser, old)["error"] == 4  # MEDIA_ERR_SRC_NOT_SUPPORTED


def test_a_long_soundtrack_is_cut_to_the_span_within_the_memory_limit(tmp_path):
    clip = make_clip(tmp_path / "long.mp4", frames=10, size=(48, 32), sound_seconds=120)
    out = tmp_path / "out.webm"  # transcoded: every packet read is decoded
    [result] = run_limited([["video", str(clip), "-o", str(out), "--frames", "6",
                             "--workers", "1", "-q"]], tmp_path)
    assert result["code"] == 0 and result["stderr"] == "", result
    assert abs(len(sound(out)) / SAMPLE_RATE - 6 / FPS) < 1 / FPS


@pytest.mark.parametrize(("audio", "suffix", "expected"), [
    (("pcm_s16le", 192000, "5.1"), ".mp4", ("aac", 48000, 2)),  # AAC takes neither
    (("flac", 44100, "mono"), ".webm", ("opus", 48000, 1)),
])
def test_sound_an_encoder_cannot_take_as_it_is_is_converted(tmp_path, audio, suffix, expected):
    clip = make_clip(tmp_path / "clip.mkv", frames=8, size=(48, 32), audio=audio)
    out = tmp_path / f"out{suffix}"
    assert main(["video", str(clip), "-o", str(out), "--workers", "1", "-q"]) == 0
    with av.open(str(out)) as container:
        context = container.streams.audio[0].codec_context
        found = (context.name, context.sample_rate, len(context.layout.channels))
    assert found == expected
    span = 8 * SAMPLE_RATE // FPS
    assert_same_sound(sound(out)[:span], sound(clip)[:span])


def test_a_preset_on_a_codec_without_presets_is_refused(clip, tmp_path):
    [result] = run_limited([["video", str(clip), "-o", str(tmp_path / "out.mkv"), "--preset",
                             "fast"]], tmp_path)
    assert_one_line_error(result, 2, "--preset fast does not apply to ffv1, which has no presets")


@pytest.mark.slow
def test_the_same_frames_at_the_same_times_encode_to_the_same_bytes(tmp_path):
    """x264's AVX-512 code gave other bytes for about one encode in 20 to 40 of the same frames
    (the flake of the test above, which checks its frames and times the same)."""
    with av.open(str(make_clip(tmp_path / "clip.mp4", size=(318, 238)))) as source:
        stream = source.streams.video[0]
        frames = [(frame.to_ndarray(format="rgb24"), frame.pts)
                  for frame in source.decode(stream)]
        rate, time_base = stream.average_rate, stream.time_base
    digests = set()
    for _ in range(60):
        with VideoOutput(tmp_path / "out.mp4", rate, (318, 238), time_base=time_base) as video:
            for rgb, time in frames:
                video.write(rgb, time)
            video.finish()
        digests.add(hashlib.sha256((tmp_path / "out.mp4").read_bytes()).hexdigest())
    assert len(digests) == 1
