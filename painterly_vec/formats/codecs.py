"""Which codecs a video file holds, by its suffix, and the encoding a person asks for.

Each output container has a default video codec that plays where people watch it (H.264 in
MP4 for browsers and phones, VP9 in WebM, ProRes 422 in MOV for editors, FFV1 in MKV,
lossless) and the others ``--codec`` may pick; its audio is copied when the container takes
the input's codec, else encoded with the container's own (AAC, Opus, PCM). The encoders are
FFmpeg's, through PyAV; each runs on a fixed number of threads so that the bytes of a video
never depend on the machine's core count.
"""

from __future__ import annotations

import contextlib
import importlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from ..errors import OptionError, Setting

# Threads of every encoder, whatever the machine: an encoder's bytes may depend on them.
ENCODER_THREADS = 2


def cpu_has(feature: str) -> bool:
    """Whether this machine's CPU has ``feature`` ("AVX512F"), as numpy found at its import
    (False where numpy does not say)."""
    for module in ("numpy._core._multiarray_umath", "numpy.core._multiarray_umath"):
        with contextlib.suppress(ImportError):
            features = getattr(importlib.import_module(module), "__cpu_features__", {})
            return bool(features.get(feature, False))
    return False


# x264's AVX-512 code makes bytes that vary from one encode of the same frames to the next,
# one in 20 to 40 at 96 x 64 and most in some processes at 318 x 238, on one thread or two (a
# sequence that repeats from process to process: it follows the memory x264 is handed, not
# the clock). With AVX-512 left out 2,200 of 2,200 agree, and 600 of 600 with its macroblock
# tree off; the tree saves 30 to 55 % of the bytes, so x264 is kept to AVX2, which every CPU
# with AVX-512 has: the bytes it makes on a CPU without.
X264_CPU = {"x264-params": "asm=AVX2"} if cpu_has("AVX512F") else {}


# x265's B-frames make an MP4 or MOV of one or two frames fail at random as it is written
# (FFmpeg: "not yet implemented, patches welcome"): 33 of 40 one-frame encodes at 64 x 64 and
# 65 x 67 failed, none of 120 of three frames, none of 40 without B-frames. A video shorter
# than this is encoded without them; longer ones keep them (13 % fewer bytes on a pan).
SHORT_FRAMES = 3


@dataclass(frozen=True)
class Codec:
    """A video codec as ``--codec`` names it, with FFmpeg's encoder and its settings.

    ``crf`` is the range of its constant-quality scale (lower is better) and its default, or
    None for a codec with no such scale (lossless FFV1, ProRes's profiles); ``presets`` are the
    speed (or profile) names ``--preset`` takes, ``preset`` the default, and ``preset_values``
    what a name means to the encoder where it is not the name itself.
    """

    name: str
    encoder: str
    pixel_format: str
    crf: tuple[int, int, int] | None = None  # lowest, highest, default
    presets: tuple[str, ...] = ()
    preset: str | None = None
    options: Mapping[str, str] = field(default_factory=dict)
    preset_option: str = "preset"
    preset_values: Mapping[str, str] = field(default_factory=dict)
    crf_option: str = "crf"  # the options the quality sets, comma-separated
    smallest: tuple[int, int] = (1, 1)  # the least width and height it encodes safely
    # What a video of fewer than SHORT_FRAMES frames is encoded with in place of ``options``.
    short_options: Mapping[str, str] | None = None

    def encoder_options(self, crf: int | None, preset: str | None,
                        frames: int | None = None) -> dict[str, str]:
        """FFmpeg's options for this codec at ``crf`` and ``preset`` (None: the defaults), for
        a video of ``frames`` frames (None: not known, taken to be many)."""
        short = frames is not None and frames < SHORT_FRAMES and self.short_options is not None
        chosen = dict(self.short_options if short and self.short_options else self.options)
        if self.crf is not None:
            for option in self.crf_option.split(","):
                chosen[option] = str(self.crf[2] if crf is None else crf)
        preset = preset or self.preset
        if preset is not None:
            chosen[self.preset_option] = self.preset_values.get(preset, preset)
        return chosen

    def check_size(self, width: int, height: int) -> None:
        """:class:`OptionError` naming ``codec`` if frames of ``width`` x ``height`` pixels
        are under the least it encodes safely (:attr:`smallest`)."""
        least_width, least_height = self.smallest
        if width < least_width or height < least_height:
            raise OptionError(Setting("codec", self.name), f" cannot encode {width} x {height}"
                              f" frames: it needs at least {least_width} x {least_height}")


def _numbers(low: int, high: int) -> tuple[str, ...]:
    return tuple(str(n) for n in range(low, high + 1))


_X26X_PRESETS = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow",
                 "slower", "veryslow")

CODECS = {codec.name: codec for codec in (
    # On painted frames x264's "veryfast" makes files no larger than "medium" at the same
    # quality, twice as fast (27 frames a second at 1080p here: bench/bench_encode.py); at
    # crf 15 a painted 320 x 240 clip's grey levels are 1.7 from its PNG frames at 0.3 bits a
    # pixel (docs/video.md).
    Codec("h264", "libx264", "yuv420p", (0, 51, 15), _X26X_PRESETS, "veryfast", X264_CPU),
    # x265 corrupts its memory and aborts the process (on any thread count, as it frees it)
    # at many sizes under its 64-pixel block: 33 to 40 wide and 15 to 31 high; every size
    # tried from 64 x 64 up encodes.
    Codec("hevc", "libx265", "yuv420p", (0, 51, 22), _X26X_PRESETS, "medium",
          {"x265-params": "log-level=error", "tag": "hvc1"}, smallest=(64, 64),
          short_options={"x265-params": "log-level=error:bframes=0", "tag": "hvc1"}),
    # SVT-AV1 aborts the process on frames of 8 x 8 and under; 16 x 16 leaves a margin.
    Codec("av1", "libsvtav1", "yuv420p", (1, 63, 30), _numbers(0, 13), "8", smallest=(16, 16)),
    Codec("vp9", "libvpx-vp9", "yuv420p", (0, 63, 30), _numbers(0, 8), "4",
          {"b": "0", "row-mt": "1", "deadline": "good"}, preset_option="cpu-used"),
    Codec("prores", "prores_ks", "yuv422p10le", None, ("proxy", "lt", "standard", "hq"),
          "standard", preset_option="profile",
          preset_values={"proxy": "0", "lt": "1", "standard": "2", "hq": "3"}),
    Codec("ffv1", "ffv1", "bgr0", None, options={"level": "3", "g": "1"}),
    # MJPEG's quantizer, held fixed (its lowest and highest the same): a constant quality.
    Codec("mjpeg", "mjpeg", "yuvj420p", (2, 31, 3), crf_option="qmin,qmax"),
)}


@dataclass(frozen=True)
class Container:
    """An output suffix's container: FFmpeg's format, its video codecs (the first the
    default), the audio codecs it takes as they are (None: any) and the one it encodes to;
    ``most_ticks`` the most ticks of its clock between two frames it holds (None: no bound),
    its clock ``mp4_clock`` (see :meth:`longest_gap`) or the frames' time base."""

    format: str
    codecs: tuple[str, ...]
    audio_copied: tuple[str, ...] | None
    audio_encoder: str
    options: Mapping[str, str] = field(default_factory=dict)
    most_ticks: int | None = None
    mp4_clock: bool = False

    def longest_gap(self, time_base: Fraction) -> Fraction | None:
        """The most seconds between two frames timed in ``time_base`` that this container
        holds (None: no bound). An MP4's clock ticks at the time base's denominator, doubled
        until it is 10,000 or more, as FFmpeg sets it."""
        if self.most_ticks is None:
            return None
        clock = Fraction(time_base.denominator) if self.mp4_clock else 1 / time_base
        while self.mp4_clock and clock < 10_000:
            clock *= 2
        return self.most_ticks / clock


# About half of what FFmpeg's muxers take between two frames: an MP4 2^31 ticks, or 2^30
# where H.264's reordered frames' offsets count too (black frames); an AVI 60,000, a little
# less where the gap falls early. Measured on this FFmpeg.
MP4_TICKS = 1 << 29
AVI_TICKS = 30_000

CONTAINERS = {
    # +faststart: the index first, so that a browser plays the file while it downloads.
    ".mp4": Container("mp4", ("h264", "hevc", "av1"), ("aac", "mp3", "opus", "flac", "alac"),
                      "aac", {"movflags": "+faststart"}, MP4_TICKS, mp4_clock=True),
    ".webm": Container("webm", ("vp9", "av1"), ("opus", "vorbis"), "libopus"),
    ".mov": Container("mov", ("prores", "h264", "hevc"), ("aac", "alac", "pcm_s16le",
                                                          "pcm_s24le"), "aac",
                      {"movflags": "+faststart"}, MP4_TICKS, mp4_clock=True),
    ".mkv": Container("matroska", ("ffv1", "h264", "hevc", "vp9", "av1"), None, "flac"),
    ".avi": Container("avi", ("mjpeg",), ("mp3", "pcm_s16le"), "pcm_s16le",
                      most_ticks=AVI_TICKS),
}


@dataclass(frozen=True)
class Encoding:
    """How a video is encoded: a codec its container holds (None: the container's default),
    a constant-quality ``crf`` in the codec's range and a ``preset``, each None for the
    codec's default; ``audio`` False drops the input's sound."""

    codec: str | None = None
    crf: int | None = None
    preset: str | None = None
    audio: bool = True

    def codec_for(self, path: Path) -> Codec:
        """The codec of a video written to ``path``, checked against its container and the
        codec's quality and preset settings (:class:`OptionError` naming the setting)."""
        container = container_for(path)
        name = container.codecs[0] if self.codec is None else self.codec
        if name not in container.codecs:
            known = "" if name in CODECS else f"; the codecs are {', '.join(CODECS)}"
            raise OptionError(Setting("codec", name), f" cannot be written to a {path.suffix} "
                              f"file, which holds {', '.join(container.codecs)}{known}")
        codec = CODECS[name]
        if self.crf is not None:
            if codec.crf is None:
                raise OptionError(Setting("crf", str(self.crf)), f" does not apply to {name}, "
                                  "which has no quality scale")
            low, high, _ = codec.crf
            if not low <= self.crf <= high:
                raise OptionError(Setting("crf", str(self.crf)), f" must be from {low} to "
                                  f"{high} for {name} (lower is better)")
        if self.preset is not None and not codec.presets:
            raise OptionError(Setting("preset", self.preset), f" does not apply to {name}, "
                              "which has no presets")
        if self.preset is not None and self.preset not in codec.presets:
            raise OptionError(Setting("preset", self.preset),
                              f" must be one of {', '.join(codec.presets)} for {name}")
        return codec

    def options(self, path: Path, frames: int | None = None) -> dict[str, str]:
        """FFmpeg's encoder options for a video of ``frames`` frames (None: not known)
        written to ``path``."""
        return self.codec_for(path).encoder_options(self.crf, self.preset, frames)


def container_for(path: Path) -> Container:
    """The container of a video file named ``path``; :class:`OptionError` for a suffix with
    none."""
    suffix = Path(path).suffix.lower()
    if suffix not in CONTAINERS:
        raise OptionError(Setting("output"), f" {str(path)!r} must end in "
                          f"{', '.join(CONTAINERS)}")
    return CONTAINERS[suffix]
